//! Observers of the simulation and of learning: Rerun recordings and JSON summaries.
//!
//! Entity layout: `world` (Z-up view coordinates, the static field and tee), `world/<swing>/…`
//! one subtree per recorded swing (robot bodies, ball, its path and landing point, joint plots),
//! `learning/…` the learning curves on the `update` timeline. Swings play on the `sim_time`
//! timeline; all swings of a recording share it, so an early and a late swing can be compared
//! side by side.

mod baseball_log;
mod learning;
mod recorder;
mod summary;
mod swing_log;

pub use baseball_log::BaseballRecorder;
pub use learning::CurveLogger;
pub use recorder::{DEFAULT_VIEWER, Recorder, RecordingTarget};
pub use summary::{write_atomically, write_json_atomically};
pub use swing_log::{log_field, log_swing};
