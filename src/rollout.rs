//! Episodic tasks and running one episode of a task under a policy into a typed record.
//!
//! A [`Task`] owns its dynamics, reward and termination; it knows nothing of the learner. Its
//! policy features φ(x) feed a [`Policy`]; its critic features (optional) feed value-function
//! learners such as LSTD-Q. [`run_episode`] is the one place where a task meets a policy: learning,
//! evaluation and replays all go through it.

use std::fmt::Debug;

use nalgebra::DVector;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};
use crate::policy::Policy;
use crate::rng::Rng;

/// What one step returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Reward of the step.
    pub reward: f64,
    /// Whether the episode ended (before its time limit).
    pub terminal: bool,
}

/// What a task records about the rollouts of one update besides their returns (e.g. flight
/// distances); part of the learning curve and of checkpoints.
pub trait TaskStats:
    Clone + Debug + PartialEq + Serialize + DeserializeOwned + Send + Sync + Default
{
    /// Whether there is nothing to record (then the curve leaves the field out).
    fn is_empty(&self) -> bool {
        false
    }
}

/// The statistics of a task that records none.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoStats {}

impl TaskStats for NoStats {
    fn is_empty(&self) -> bool {
        true
    }
}

/// An episodic task.
pub trait Task: Sync {
    /// The state of an episode in progress.
    type State: Send;
    /// What an episode leaves behind besides its rewards (e.g. the ball's flight).
    type Outcome: Send + Sync + Clone;
    /// What the learning curve keeps of an update's outcomes.
    type Stats: TaskStats;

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
    /// Puts `state`, an earlier episode's, back to a start state in place, reusing its storage:
    /// the same state, bit for bit and with the same draws from `rng`, as [`Self::reset`].
    /// Default: `*state = self.reset(rng)?`.
    fn reset_in_place(&self, state: &mut Self::State, rng: &mut Rng) -> Result<()> {
        *state = self.reset(rng)?;
        Ok(())
    }
    /// Number of episodic parameters the task takes once per episode (see
    /// [`crate::policy`]). Default 0.
    fn episodic_dim(&self) -> usize {
        0
    }
    /// Begins the episode of `state` with the episodic parameters `episodic` (as many as
    /// [`Self::episodic_dim`]), before its first step. Default: nothing to do.
    fn begin(&self, _state: &mut Self::State, _episodic: &[f64]) -> Result<()> {
        Ok(())
    }
    /// Policy features φ(x) into `out`.
    fn features(&self, state: &Self::State, out: &mut [f64]);
    /// Critic features of the state into `out` (length [`Self::critic_dim`]).
    fn critic_features(&self, _state: &Self::State, _out: &mut [f64]) {}
    /// Applies `action`.
    fn step(&self, state: &mut Self::State, action: &[f64], rng: &mut Rng) -> Result<Step>;
    /// Ends the episode, leaving `state` to [`Self::reset_in_place`].
    fn finish(&self, state: &mut Self::State) -> Result<Self::Outcome>;
    /// Whether `outcome`'s return is a penalty standing in for a measurement the episode did not
    /// give (a swing that struck the tee before the ball: −strike cost, whatever the swing was
    /// like). A learner fitting the return as a smooth function of the policy may leave such
    /// episodes out (eNAC's `exclude_penalised`). Default false.
    fn penalised(&self, _outcome: &Self::Outcome) -> bool {
        false
    }
    /// The statistics of one update: the mean policy's `evaluation` outcomes and the exploring
    /// `batch`'s (empty for the final evaluation).
    fn stats(&self, _evaluation: &[&Self::Outcome], _batch: &[&Self::Outcome]) -> Self::Stats {
        Self::Stats::default()
    }
}

/// One episode: what the policy saw and did, what it earned, and its scores ∇θ log π.
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// dim θ.
    pub dim: usize,
    /// Policy features φ(x_t), one row of `feature_dim` per step.
    pub features: Vec<f64>,
    /// Actions u_t, one row of `action_dim` per step.
    pub actions: Vec<f64>,
    /// Rewards r_t.
    pub rewards: Vec<f64>,
    /// ∇θ log π(u_t|x_t), one row of `dim` per step; empty without action noise.
    pub step_scores: Vec<f64>,
    /// ∇θ log p of the episode's parameter draw (zero without parameter noise).
    pub episode_score: DVector<f64>,
    /// The episode's parameter draw relative to the mean, Θ̃ − Θ (zero without parameter noise;
    /// what search-distribution learners such as PoWER and CMA-ES learn from).
    pub perturbation: DVector<f64>,
    /// Critic features of x_0 … x_T, one row of `critic_dim` per state; empty when the task has none.
    pub critic_features: Vec<f64>,
    /// Critic features per state.
    pub critic_dim: usize,
    /// Whether the episode ended by termination rather than its time limit.
    pub terminated: bool,
    /// Whether the task scored the episode with a penalty in place of a measurement (see
    /// [`Task::penalised`]): its return says that the episode failed, not how well it did.
    pub penalised: bool,
}

impl Trajectory {
    /// Number of steps.
    pub fn len(&self) -> usize {
        self.rewards.len()
    }

    /// Whether no step was taken.
    pub fn is_empty(&self) -> bool {
        self.rewards.is_empty()
    }

    /// The score of step `t` (empty slice without action noise).
    pub fn step_score(&self, t: usize) -> &[f64] {
        if self.step_scores.is_empty() {
            &[]
        } else {
            &self.step_scores[t * self.dim..(t + 1) * self.dim]
        }
    }

    /// Σₜ γᵗ rₜ.
    pub fn discounted_return(&self, gamma: f64) -> f64 {
        let mut g = 1.0;
        let mut sum = 0.0;
        for r in &self.rewards {
            sum += g * r;
            g *= gamma;
        }
        sum
    }

    /// The episode's score plus Σₜ γᵗ ∇θ log π(uₜ|xₜ) (eNAC's regressor).
    pub fn discounted_score(&self, gamma: f64) -> DVector<f64> {
        let mut sum = self.episode_score.clone();
        if !self.step_scores.is_empty() {
            let mut g = 1.0;
            for row in self.step_scores.chunks_exact(self.dim) {
                for (s, v) in sum.iter_mut().zip(row) {
                    *s += g * v;
                }
                g *= gamma;
            }
        }
        sum
    }

    /// Critic features of state `t` (0 ≤ t ≤ len).
    pub fn critic(&self, t: usize) -> &[f64] {
        &self.critic_features[t * self.critic_dim..(t + 1) * self.critic_dim]
    }
}

/// A finished episode: its trajectory and the task's outcome.
#[derive(Clone, Debug)]
pub struct Rollout<O> {
    /// The numbers learners use.
    pub trajectory: Trajectory,
    /// What the task reports.
    pub outcome: O,
}

impl Trajectory {
    /// An empty trajectory of an episode of `horizon` steps of a task with (features, actions,
    /// critic features) `dims` under `policy`'s draw `draw`, with room for every step.
    fn start(
        policy: &Policy,
        draw: &crate::policy::EpisodeDraw,
        horizon: usize,
        (k, m, c): (usize, usize, usize),
        action_noise: bool,
    ) -> Self {
        let d = policy.dim();
        Trajectory {
            dim: d,
            features: Vec::with_capacity(horizon * k),
            actions: Vec::with_capacity(horizon * m),
            rewards: Vec::with_capacity(horizon),
            step_scores: Vec::with_capacity(if action_noise { horizon * d } else { 0 }),
            episode_score: draw.score.clone(),
            perturbation: {
                let episodic = d - draw.episodic.len();
                DVector::from_iterator(
                    d,
                    (0..d).map(|i| {
                        if i >= episodic {
                            draw.episodic[i - episodic] - policy.theta[i]
                        } else {
                            draw.gains
                                .get(i)
                                .zip(policy.gains().get(i))
                                .map_or(0.0, |(a, b)| a - b)
                        }
                    }),
                )
            },
            critic_features: Vec::with_capacity((horizon + 1) * c),
            critic_dim: c,
            terminated: false,
            penalised: false,
        }
    }
}

/// Runs one episode of `task` under `policy`, drawing all noise from `rng`. With `noise` false
/// the policy acts with its mean (no exploration, zero scores).
pub fn run_episode<T: Task>(
    task: &T,
    policy: &Policy,
    rng: &mut Rng,
    noise: bool,
) -> Result<Rollout<T::Outcome>> {
    run_episode_in(task, policy, rng, noise, &mut None)
}

/// [`run_episode`] in the state `slot` holds, an earlier episode's, reset in place
/// ([`Task::reset_in_place`]); an empty slot gets a new one and keeps it for the next episode.
/// The rollout is the same, bit for bit, either way.
pub fn run_episode_in<T: Task>(
    task: &T,
    policy: &Policy,
    rng: &mut Rng,
    noise: bool,
    slot: &mut Option<T::State>,
) -> Result<Rollout<T::Outcome>> {
    if policy.feature_dim != task.feature_dim()
        || policy.action_dim != task.action_dim()
        || policy.episodic_dim() != task.episodic_dim()
    {
        return Err(Error::invalid(
            "policy",
            format!(
                "has {} actions × {} features and {} episodic parameters, task {} needs {} × {} and {}",
                policy.action_dim,
                policy.feature_dim,
                policy.episodic_dim(),
                task.name(),
                task.action_dim(),
                task.feature_dim(),
                task.episodic_dim()
            ),
        ));
    }
    let (k, m, d, c) = (
        task.feature_dim(),
        task.action_dim(),
        policy.dim(),
        task.critic_dim(),
    );
    let horizon = task.horizon();
    let state = match slot {
        Some(state) => {
            task.reset_in_place(state, rng)?;
            state
        }
        None => slot.insert(task.reset(rng)?),
    };
    let draw = if noise {
        policy.begin_episode(rng)
    } else {
        policy.mean_draw()
    };
    task.begin(state, &draw.episodic)?;
    let action_noise = noise && policy.has_action_noise();
    let mut tr = Trajectory::start(policy, &draw, horizon, (k, m, c), action_noise);
    let mut phi = vec![0.0; k];
    let mut u = vec![0.0; m];
    let mut score = vec![0.0; d];
    let mut critic = vec![0.0; c];
    for _ in 0..horizon {
        task.features(state, &mut phi);
        if c > 0 {
            task.critic_features(state, &mut critic);
            tr.critic_features.extend_from_slice(&critic);
        }
        if action_noise {
            policy.act(&draw, &phi, rng, &mut u, &mut score);
            tr.step_scores.extend_from_slice(&score);
        } else {
            Policy::mean_action(&draw.gains, &phi, &mut u);
        }
        let step = task.step(state, &u, rng)?;
        if !step.reward.is_finite() {
            return Err(Error::Divergence(format!(
                "task {} gave reward {} at step {}",
                task.name(),
                step.reward,
                tr.rewards.len()
            )));
        }
        tr.features.extend_from_slice(&phi);
        tr.actions.extend_from_slice(&u);
        tr.rewards.push(step.reward);
        if step.terminal {
            tr.terminated = true;
            break;
        }
    }
    if c > 0 {
        task.critic_features(state, &mut critic);
        tr.critic_features.extend_from_slice(&critic);
    }
    let outcome = task.finish(state)?;
    tr.penalised = task.penalised(&outcome);
    Ok(Rollout {
        trajectory: tr,
        outcome,
    })
}
