//! Episodic tasks, one file each. A task owns its dynamics, reward and termination; it knows
//! nothing of the learner. Its policy features φ(x) feed a [`crate::policy::Policy`]; its critic
//! features (optional) feed value-function learners such as LSTD-Q.

pub mod baseball;
pub mod cartpole;
pub mod lqr;
pub mod motor_toy;

use crate::error::Result;
use crate::rng::Rng;

/// What one step returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Reward of the step.
    pub reward: f64,
    /// Whether the episode ended (before its time limit).
    pub terminal: bool,
}

/// An episodic task.
pub trait Task: Sync {
    /// The state of an episode in progress.
    type State: Send;
    /// What an episode leaves behind besides its rewards (e.g. the ball's flight).
    type Outcome: Send + Clone;

    /// Short name, e.g. `cartpole`.
    fn name(&self) -> &'static str;
    /// Number of policy features, dim φ(x).
    fn feature_dim(&self) -> usize;
    /// Number of actions.
    fn action_dim(&self) -> usize;
    /// Number of critic (state-value) features; 0 when the task offers none.
    fn critic_dim(&self) -> usize {
        0
    }
    /// Time limit (steps).
    fn horizon(&self) -> usize;
    /// Discount factor γ of the return.
    fn discount(&self) -> f64;
    /// Simulated seconds per step.
    fn dt(&self) -> f64;
    /// A start state.
    fn reset(&self, rng: &mut Rng) -> Result<Self::State>;
    /// Policy features φ(x) into `out`.
    fn features(&self, state: &Self::State, out: &mut [f64]);
    /// Critic features of the state into `out` (length [`Self::critic_dim`]).
    fn critic_features(&self, _state: &Self::State, _out: &mut [f64]) {}
    /// Applies `action`.
    fn step(&self, state: &mut Self::State, action: &[f64], rng: &mut Rng) -> Result<Step>;
    /// Ends the episode.
    fn finish(&self, state: Self::State) -> Result<Self::Outcome>;
}
