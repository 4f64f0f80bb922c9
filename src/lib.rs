//! # nac-sim
//!
//! The *Natural Actor-Critic* (Peters & Schaal, Neurocomputing 2008) reproduced and extended: a 7-DOF
//! anthropomorphic arm loaded from URDF swings a bat at a ball on a tee, simulated by Rapier; Dynamic
//! Movement Primitives generate its joint trajectories; episodic NAC learns their weights.
//!
//! ## Layout, by concept
//! Data flows one way: configuration → [`experiment`] (task, policy, learner) → [`train`]
//! (rollouts in parallel, update) → observers ([`record`], checkpoints, progress). Modules are
//! layered, and a module names only modules below it (checked by `tests/it/layers.rs`): error,
//! json, rng, files, assets, control, policy, dmp, sim, rollout, learn, tasks, train, saved,
//! experiment, compare, record, config; the binary's `cli` above all.
//! - [`sim`]: the physical world — URDF loading with validation ([`sim::urdf`]) and its meshes
//!   ([`sim::mesh`]), one Rapier multibody per robot with torque- and speed-limited actuators
//!   (Hill-type for the shipped arm; [`sim::robot`], [`sim::actuator`]), the T-ball scene
//!   ([`sim::scene`]), swing physics ([`sim::swing`]) with the bat–ball impact ([`sim::impact`])
//!   and strikes ([`sim::strikes`], with the link pairs an SRDF or the rest pose leave out,
//!   [`sim::srdf`]), inverse kinematics ([`sim::ik`]), the
//!   ball's flight ([`sim::flight`]). Knows nothing of learning.
//! - [`dmp`]: discrete DMPs (Ijspeert et al. 2013) with imitation learning.
//! - [`policy`]: linear-Gaussian policies, exploration, ∇θ log π.
//! - [`rollout`]: the [`rollout::Task`] trait and the one episode runner every rollout goes through
//!   (learning, evaluation, replay).
//! - [`tasks`]: LQR, cart-pole, motor-primitive toy, and baseball (the task, its swing episode and
//!   the demonstration generator for any arm).
//! - [`learn`]: eNAC, LSTD-Q(λ) NAC, GPOMDP, REINFORCE, PoWER, sep-CMA-ES, analytic LQR quantities.
//! - [`train`]: the one learning loop (parallel, bit-identical for any thread count), its
//!   observers (start, update, finish) and its serialisable run state.
//! - [`experiment`]: configured runs of each task behind one trait, checkpointed and resumable.
//! - [`compare`]: learners over many seeds, sharded and merged; the table and its plot.
//! - [`files`]: atomic writes, the versioned JSON loader, the summary; [`saved`]: the formats
//!   that know tasks and runs (policy files, checkpoints); [`control`]: the Riccati solution.
//! - [`record`]: Rerun recordings of swings, runs and comparisons, with their layouts.
//! - [`error`], [`rng`], [`json`]: the error type with exit codes; seeded streams; JSON helpers.
//!
//! ## Units
//! SI throughout: m, kg, s, rad (rad/s, N·m, N·m·s/rad) unless a name says `_deg`; the world is Z-up
//! with gravity (0, 0, −9.81) m/s², the tee at the origin and the field along +X. Physics runs in f32
//! (Rapier's), learning in f64. Every random draw comes from a seeded stream ([`rng`]).
//!
//! ## Limitations
//! The shipped arm alone, from a fixed shoulder (no trunk rotation, legs or second arm); no wind;
//! the arm's recoil from the impact is not applied; concave collision meshes collide as convex
//! parts (V-HACD); prismatic joints are held at zero by their motors, floating and planar joints
//! held at their zero pose; the primitive's goal is not learned by default (its
//! weights and its duration are); the learned swing settles on the tee's edge with the wrists
//! at their torque caps (docs/learning.md); LSTD-Q's actor steps between batches.
//!
//! ## Files
//! The shipped arm, its demonstration and the MuJoCo script are compiled in ([`assets`]): the
//! library, the binary and the Python wheel need no file of the checkout. As a dependency the
//! library builds with the vendored Rapier's `[patch.crates-io]` entry repeated in the
//! dependent's manifest (docs/architecture.md, "nac-sim as a dependency").

pub mod assets;
pub mod compare;
pub mod config;
pub mod control;
pub mod dmp;
pub mod error;
pub mod experiment;
pub mod files;
pub mod json;
pub mod learn;
mod panic_guard;
pub mod policy;
pub mod record;
pub mod rng;
pub mod rollout;
pub mod saved;
pub mod sim;
pub mod tasks;
pub mod train;

pub use error::{Error, Result};
