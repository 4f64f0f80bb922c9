//! The T-ball swing as an episodic task: the policy's actions are the primitive's forcing terms,
//! one per joint and control period; the features are the primitive's φ(x). With parameter
//! exploration the policy perturbs the weights once per swing (Θ̃ ~ N(Θ, σ²I)); with action
//! exploration it adds Gaussian noise to the forcing term every control period (the paper's).
//!
//! Reward: the flight distance along the field (m), given at the last step, minus
//! `effort_cost · Σⱼ q̈_des,j² Δt` every step; a miss instead returns `−miss_cost · gap` with gap
//! the closest the bat came to the ball (m), so that the return has no cliff at the contact
//! boundary. Only the weights are learned; start, goal and
//! duration stay those of the imitation. Discount 1. A swing whose simulation diverges (non-finite
//! state, or a joint or the ball faster than 1000 rad/s or m/s) ends at once with return 0 and is
//! flagged in its outcome, so that it never feeds NaN to the learner.

use std::sync::Arc;

use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::sim::swing::SwingOutcome;
use crate::swing::{SwingEpisode, SwingResult, SwingSetup};
use crate::tasks::{Step, Task};

/// The baseball task.
pub struct Baseball {
    setup: Arc<SwingSetup>,
    record: bool,
}

/// A swing in progress.
pub struct BaseballState {
    episode: Option<SwingEpisode>,
    result: Option<SwingResult>,
}

impl Baseball {
    /// The task over `setup`; with `record` every swing keeps its trace (for replays).
    pub fn new(setup: Arc<SwingSetup>, record: bool) -> Self {
        Self { setup, record }
    }

    /// The swing setup.
    pub fn setup(&self) -> &Arc<SwingSetup> {
        &self.setup
    }
}

impl Task for Baseball {
    type State = BaseballState;
    type Outcome = SwingResult;

    fn name(&self) -> &'static str {
        "baseball"
    }
    fn feature_dim(&self) -> usize {
        self.setup.basis_count()
    }
    fn action_dim(&self) -> usize {
        self.setup.dof()
    }
    fn horizon(&self) -> usize {
        self.setup.episode_steps
    }
    fn discount(&self) -> f64 {
        1.0
    }
    fn dt(&self) -> f64 {
        self.setup.control_period
    }
    fn reset(&self, _rng: &mut Rng) -> Result<BaseballState> {
        Ok(BaseballState {
            episode: Some(SwingEpisode::new(self.setup.clone(), self.record)?),
            result: None,
        })
    }
    fn features(&self, state: &BaseballState, out: &mut [f64]) {
        if let Some(e) = &state.episode {
            e.features(out);
        }
    }
    fn step(&self, state: &mut BaseballState, action: &[f64], _rng: &mut Rng) -> Result<Step> {
        let Some(episode) = state.episode.as_mut() else {
            return Err(Error::invalid("baseball", "step after the swing ended"));
        };
        let effort = match episode.step(action) {
            Ok(effort) => effort,
            Err(Error::Divergence(_)) => {
                // A swing whose physics blew up scores as a miss; the learner sees a finite return.
                let steps = episode.sim().physics_steps();
                state.episode = None;
                state.result = Some(SwingResult {
                    outcome: SwingOutcome::diverged(steps),
                    effort: 0.0,
                    trace: None,
                });
                return Ok(Step {
                    reward: 0.0,
                    terminal: true,
                });
            }
            Err(e) => return Err(e),
        };
        let mut reward = -self.setup.config.effort_cost * effort;
        if episode.done()
            && let Some(episode) = state.episode.take()
        {
            let steps = episode.sim().physics_steps();
            let result = match episode.finish() {
                Ok(result) => result,
                Err(Error::Divergence(_)) => SwingResult {
                    outcome: SwingOutcome::diverged(steps),
                    effort: 0.0,
                    trace: None,
                },
                Err(e) => return Err(e),
            };
            let o = &result.outcome;
            reward += if o.contact {
                o.flight_distance_m
            } else if o.closest_gap_m.is_finite() {
                -self.setup.config.miss_cost * o.closest_gap_m
            } else {
                0.0
            };
            state.result = Some(result);
        }
        Ok(Step {
            reward,
            terminal: state.result.is_some(),
        })
    }
    fn finish(&self, state: BaseballState) -> Result<SwingResult> {
        match (state.result, state.episode) {
            (Some(r), _) => Ok(r),
            (None, Some(episode)) => episode.finish(),
            (None, None) => Err(Error::invalid("baseball", "no swing to finish")),
        }
    }
}
