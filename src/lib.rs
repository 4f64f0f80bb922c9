//! # nac-sim
//!
//! The *Natural Actor-Critic* (Peters & Schaal, Neurocomputing 2008) reproduced and extended: a 7-DOF
//! anthropomorphic arm loaded from URDF swings a bat at a ball on a tee, simulated by Rapier; Dynamic
//! Movement Primitives generate its joint trajectories; episodic NAC learns their weights.
//!
//! ## Layout, by concept
//! - [`sim`]: the physical world — URDF loading with validation ([`sim::urdf`]), one Rapier
//!   multibody per robot keeping limits, efforts, damping and friction ([`sim::robot`]), the T-ball
//!   scene ([`sim::scene`]), swing physics with bat–ball contact ([`sim::swing`]) and the ball's
//!   flight ([`sim::flight`]). Knows nothing of learning.
//! - [`dmp`]: discrete DMPs (Ijspeert et al. 2013) with imitation learning.
//! - [`policy`]: linear-Gaussian policies, exploration, ∇θ log π.
//! - [`rollout`]: the [`rollout::Task`] trait and the one episode runner every rollout goes through.
//! - [`tasks`]: LQR, cart-pole, motor-primitive toy, and baseball (the swing episode beside its
//!   task).
//! - [`learn`]: eNAC, LSTD-Q(λ) NAC, GPOMDP, REINFORCE, analytic LQR quantities.
//! - [`train`]: the one learning loop (parallel, bit-identical for any thread count), its
//!   observers and its serialisable run state.
//! - [`experiment`]: configured runs of each task behind one trait, checkpointed and resumable.
//! - [`files`]: atomic writes and the versioned JSON files (policy, checkpoint, summary).
//! - [`record`]: Rerun recordings of swings and learning curves.
//!
//! ## Units
//! SI throughout: m, kg, s, rad (rad/s, N·m, N·m·s/rad) unless a name says `_deg`; the world is Z-up
//! with gravity (0, 0, −9.81) m/s², the tee at the origin and the field along +X. Physics runs in f32
//! (Rapier's), learning in f64. Every random draw comes from a seeded stream ([`rng`]).
//!
//! ## Limitations
//! No Magnus lift or wind; no bat–tee contact (a flexible tee) and no self-collision of the arm;
//! collision meshes, prismatic, floating and planar joints and `<mimic>` are rejected; only DMP
//! weights are learned; LSTD-Q's actor steps between batches.

#![warn(missing_docs)]

pub mod compare;
pub mod dmp;
pub mod error;
pub mod experiment;
pub mod files;
pub mod json;
pub mod learn;
pub mod policy;
pub mod record;
pub mod rng;
pub mod rollout;
pub mod sim;
pub mod tasks;
pub mod train;

pub use error::{Error, Result};
