//! # nac-sim
//!
//! The *Natural Actor-Critic* (Peters & Schaal, Neurocomputing 2008) reproduced and extended: a 7-DOF
//! anthropomorphic arm loaded from URDF swings a bat at a ball on a tee, simulated by Rapier; Dynamic
//! Movement Primitives generate its joint trajectories; episodic NAC learns their parameters.
//!
//! Units are SI throughout (m, kg, s, rad unless a name says `_deg`); the world is Z-up with gravity
//! (0, 0, −9.81) m/s². Physics runs in f32 (Rapier's), learning in f64.

pub mod baseball;
pub mod bench;
pub mod dmp;
pub mod error;
pub mod experiment;
pub mod json;
pub mod learn;
pub mod policy;
pub mod record;
pub mod rng;
pub mod rollout;
pub mod sim;
pub mod swing;
pub mod tasks;
pub mod train;

pub use error::{Error, Result};
