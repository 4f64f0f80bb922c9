//! The documents nac-sim saves that know its tasks and runs: a learned swing policy
//! ([`PolicyFile`], with its primitive, [`PrimitiveFile`]) and a run's checkpoint
//! ([`Checkpoint`]). Each is a [`crate::files::VersionedFile`], written and read through
//! [`crate::files`], which sits below every task.

mod checkpoint;
mod policy;

pub use checkpoint::Checkpoint;
pub use policy::{PolicyFile, PrimitiveFile};
