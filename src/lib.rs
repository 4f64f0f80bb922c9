//! # nac-sim
//!
//! The *Natural Actor-Critic* (Peters & Schaal, Neurocomputing 2008) reproduced and extended: a 7-DOF
//! anthropomorphic arm loaded from URDF swings a bat at a ball on a tee, simulated by Rapier; Dynamic
//! Movement Primitives generate its joint trajectories; episodic NAC learns their weights.
//!
//! ## Features
//! - [`sim`]: URDF loading with validation ([`sim::urdf`]), one Rapier multibody per robot keeping
//!   limits, efforts, damping and friction ([`sim::robot`]), the T-ball scene ([`sim::scene`]),
//!   swing physics with bat–ball contact and drag flight ([`sim::swing`], [`sim::flight`]).
//! - [`dmp`]: discrete DMPs (Ijspeert et al. 2013) with imitation learning.
//! - [`policy`], [`rollout`], [`train`]: linear-Gaussian policies, typed rollouts, the one learning
//!   loop (parallel, bit-identical for any thread count).
//! - [`learn`]: eNAC, LSTD-Q(λ) NAC, GPOMDP, REINFORCE, analytic LQR quantities.
//! - [`tasks`]: LQR, cart-pole, motor-primitive toy, baseball; [`experiment`] and [`baseball`] wire
//!   them into runs; [`record`] writes Rerun recordings and JSON; [`bench`] measures.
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
