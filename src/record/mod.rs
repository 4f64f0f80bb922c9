//! Observers of the simulation and of learning that write Rerun recordings.
//!
//! Entity layout ([`paths`], used by the loggers and the layouts alike): `world` (Z-up view
//! coordinates, the static field and tee), `world/<swing>/…` one subtree per recorded swing
//! (robot bodies, ball, its path and landing point, joint plots), `field/…` the field from above,
//! `chart/…` and `learning/…` the learning curves, `lqr_field/…` the LQR's gradient fields.
//! Swings play on the `sim_time` timeline; all swings of a recording share it, so an early and a
//! late swing can be compared side by side.

mod baseball_log;
mod chart;
mod compare_log;
mod curves;
mod field_map;
mod layouts;
mod lqr_field;
pub mod paths;
mod recorder;
mod swing_log;
pub mod swing_report;

pub use baseball_log::BaseballRecorder;
pub use compare_log::log_comparison;
pub use curves::CurveLogger;
pub use field_map::{log_landings, log_track, reach_for};
pub use layouts::{
    send_baseball_layout, send_flight_layout, send_learning_layout, send_swing_layout,
};
pub use lqr_field::log_gradient_field;
pub use recorder::{DEFAULT_VIEWER, Recorder, RecordingTarget};
pub use swing_log::{SIM_TIME, log_field, log_single_swing, log_swing};
