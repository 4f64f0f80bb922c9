//! The T-ball swing as an episodic task: the policy's actions are the primitive's forcing terms,
//! one per joint and control period; the features are the primitive's φ(x). With parameter
//! exploration the policy perturbs the weights once per swing (Θ̃ ~ N(Θ, σ²I)); with action
//! exploration it adds Gaussian noise to the forcing term every control period (the paper's).
//!
//! Reward: the flight distance along the field (m), given at the last step, minus
//! `effort_cost · Σⱼ q̈_des,j² Δt` every step; a miss instead returns `−miss_cost · gap` with gap
//! the closest the bat came to the ball (m), so that the return has no cliff at the contact
//! boundary; a swing that strikes its own body, the ground or the tee before the ball returns
//! `−strike_cost`, below any near miss. The weights are learned, and optionally the duration
//! ([`Baseball::learning_duration`]) and the goal ([`Baseball::learning_goal`]); the start stays
//! the imitation's. Discount 1. A swing whose simulation diverges (non-finite
//! state, or a joint or the ball faster than 1000 rad/s or m/s) ends at once with return 0 and is
//! flagged in its outcome, so that it never feeds NaN to the learner.

pub mod accuracy;
pub mod demo;
mod load;
pub mod mount;
pub mod swing;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::policy::{Exploration, Policy, Sigma};
use crate::rng::{Purpose, Rng, stream};
use crate::rollout::{TaskStats, run_episode};
use crate::sim::swing::SwingOutcome;
use crate::tasks::{Step, Task};

pub use swing::{SwingConfig, SwingEpisode, SwingResult, SwingSetup};

/// The baseball task.
pub struct Baseball {
    setup: Arc<SwingSetup>,
    record: bool,
    learns_duration: bool,
    learns_goal: bool,
}

/// The range of the primitive's duration a learned duration may take, as a multiple of the
/// demonstration's: from four times faster to twice as slow (the episodic parameter is its
/// natural logarithm, clamped into this range).
pub const DURATION_SCALE_RANGE: [f64; 2] = [0.25, 2.0];

/// The largest offset a learned goal may take from the imitation's, per joint (rad).
pub const GOAL_OFFSET_MAX_RAD: f64 = 0.5;

/// A swing in progress.
pub struct BaseballState {
    episode: Option<SwingEpisode>,
    result: Option<SwingResult>,
}

impl BaseballState {
    /// The swing while it runs (`None` once it ended).
    pub fn episode(&self) -> Option<&SwingEpisode> {
        self.episode.as_ref()
    }

    /// The finished swing's result, once it ended.
    pub fn result(&self) -> Option<&SwingResult> {
        self.result.as_ref()
    }
}

impl Baseball {
    /// The task over `setup`; with `record` every swing keeps its trace (for replays).
    pub fn new(setup: Arc<SwingSetup>, record: bool) -> Self {
        Self {
            setup,
            record,
            learns_duration: false,
            learns_goal: false,
        }
    }

    /// The task with the primitive's goal offset per joint an episodic parameter too (rad from
    /// the imitation's goal, after the log-duration when that is learned too), within
    /// ±[`GOAL_OFFSET_MAX_RAD`].
    pub fn learning_goal(mut self) -> Self {
        self.learns_goal = true;
        self
    }

    /// The task whose policies' θ is laid out by `layout` (its episodic parameters: the
    /// log-duration, the goal offsets).
    pub fn with_layout(setup: Arc<SwingSetup>, record: bool, layout: &ThetaLayout) -> Self {
        let mut task = Self::new(setup, record);
        task.learns_duration = layout.duration;
        task.learns_goal = layout.goal;
        task
    }

    /// How this task lays out a policy's θ.
    pub fn layout(&self) -> ThetaLayout {
        ThetaLayout::new(&self.setup, self.learns_duration, self.learns_goal)
    }

    /// The task with the primitive's duration an episodic parameter too: its logarithm relative
    /// to the demonstration's (0: the demonstration's duration), within
    /// [`DURATION_SCALE_RANGE`].
    pub fn learning_duration(mut self) -> Self {
        self.learns_duration = true;
        self
    }

    /// The duration scale of episodic parameter `eta`: exp η within [`DURATION_SCALE_RANGE`].
    pub fn duration_scale(eta: f64) -> f64 {
        eta.exp()
            .clamp(DURATION_SCALE_RANGE[0], DURATION_SCALE_RANGE[1])
    }

    /// The duration scale `policy` swings with, when this task learns the duration.
    pub fn learned_duration_scale(&self, policy: &Policy) -> Option<f64> {
        if self.learns_duration {
            policy
                .episodic()
                .first()
                .map(|eta| Self::duration_scale(*eta))
        } else {
            None
        }
    }

    /// The goal offsets (rad, per joint, clamped as a swing applies them) of `policy`, when this
    /// task learns the goal.
    pub fn learned_goal_offset(&self, policy: &Policy) -> Option<Vec<f64>> {
        if !self.learns_goal {
            return None;
        }
        let offsets = policy
            .episodic()
            .get(usize::from(self.learns_duration)..)
            .unwrap_or(&[]);
        Some(offsets.iter().map(|g| Self::goal_offset(*g)).collect())
    }

    /// The goal offset of episodic parameter `g` (rad): `g` within ±[`GOAL_OFFSET_MAX_RAD`].
    pub fn goal_offset(g: f64) -> f64 {
        g.clamp(-GOAL_OFFSET_MAX_RAD, GOAL_OFFSET_MAX_RAD)
    }

    /// The swing setup.
    pub fn setup(&self) -> &Arc<SwingSetup> {
        &self.setup
    }
}

/// What the learning curve keeps of a baseball update: the mean swing and the exploring batch.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BaseballStats {
    /// The mean policy's flight distance (m).
    pub distance_m: f64,
    /// Whether the mean swing hit the ball.
    pub contact: bool,
    /// Whether it landed fair.
    pub fair: bool,
    /// Exit speed of the mean swing (m/s).
    pub exit_speed_mps: f64,
    /// Launch angle of the mean swing (deg).
    pub launch_angle_deg: f64,
    /// Mean flight distance of the exploring swings (m); NaN (null) without a batch.
    #[serde(with = "crate::json::nan_as_null")]
    pub batch_distance_m: f64,
    /// Exploring swings that missed the ball.
    pub batch_misses: usize,
    /// Exploring swings whose simulation diverged (scored as misses); 0 in files from before it
    /// was counted.
    #[serde(default)]
    pub batch_diverged: usize,
    /// Exploring swings that struck the batter's own body before the ball.
    pub batch_self_collisions: usize,
    /// Exploring swings that struck the ground before the ball.
    pub batch_ground_strikes: usize,
    /// Exploring swings that struck the tee before the ball.
    pub batch_tee_strikes: usize,
    /// What the mean swing struck before the ball, if anything (`self_collision`, …).
    pub strike: Option<String>,
    /// Largest |q̇|/q̇_max of the mean swing's joints.
    pub max_joint_speed_ratio: f64,
}

impl TaskStats for BaseballStats {}

impl Task for Baseball {
    type State = BaseballState;
    type Outcome = SwingResult;
    type Stats = BaseballStats;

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
        if self.learns_duration {
            (self.setup.episode_steps as f64 * DURATION_SCALE_RANGE[1]).ceil() as usize + 1
        } else {
            self.setup.episode_steps
        }
    }
    fn episodic_dim(&self) -> usize {
        usize::from(self.learns_duration)
            + if self.learns_goal {
                self.setup.dof()
            } else {
                0
            }
    }
    fn begin(&self, state: &mut BaseballState, episodic: &[f64]) -> Result<()> {
        if episodic.is_empty() {
            return Ok(());
        }
        let (scale, offsets) = if self.learns_duration {
            (Self::duration_scale(episodic[0]), &episodic[1..])
        } else {
            (1.0, episodic)
        };
        let offsets: Vec<f64> = offsets.iter().map(|g| Self::goal_offset(*g)).collect();
        match state.episode.as_mut() {
            Some(episode) => episode.adjust(scale, &offsets)?,
            None => {
                state.episode = Some(SwingEpisode::adjusted(
                    self.setup.clone(),
                    self.record,
                    scale,
                    &offsets,
                )?)
            }
        }
        Ok(())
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
    /// The last swing's simulation restarted in place; after a swing that diverged (its
    /// simulation dropped), a new one.
    fn reset_in_place(&self, state: &mut BaseballState, rng: &mut Rng) -> Result<()> {
        state.result = None;
        match state.episode.as_mut() {
            Some(episode) => episode.restart(self.record),
            None => *state = self.reset(rng)?,
        }
        Ok(())
    }
    fn features(&self, state: &BaseballState, out: &mut [f64]) {
        if let Some(e) = &state.episode {
            e.features(out);
        }
    }
    fn step(&self, state: &mut BaseballState, action: &[f64], _rng: &mut Rng) -> Result<Step> {
        let Some(episode) = state.episode.as_mut().filter(|_| state.result.is_none()) else {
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
        if episode.done() {
            let result = episode.take_result();
            let o = &result.outcome;
            reward += if o.struck() {
                -self.setup.config.strike_cost
            } else if o.contact {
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
    fn finish(&self, state: &mut BaseballState) -> Result<SwingResult> {
        match (state.result.take(), state.episode.as_mut()) {
            (Some(r), _) => Ok(r),
            (None, Some(episode)) => Ok(episode.take_result()),
            (None, None) => Err(Error::invalid("baseball", "no swing to finish")),
        }
    }
    /// A swing that struck its body, the ground or the tee before the ball (−strike cost) or whose
    /// simulation diverged (0): the return says it failed, not how far it would have carried.
    fn penalised(&self, result: &SwingResult) -> bool {
        result.outcome.struck() || result.outcome.diverged
    }
    fn stats(&self, evaluation: &[&SwingResult], batch: &[&SwingResult]) -> BaseballStats {
        let mean = evaluation.first().map(|r| &r.outcome);
        BaseballStats {
            distance_m: mean.map_or(f64::NAN, |o| o.flight_distance_m),
            contact: mean.is_some_and(|o| o.contact),
            fair: mean.is_some_and(|o| o.fair),
            exit_speed_mps: mean.map_or(f64::NAN, |o| o.exit_speed_mps),
            launch_angle_deg: mean.map_or(f64::NAN, |o| o.launch_angle_deg),
            batch_distance_m: if batch.is_empty() {
                f64::NAN
            } else {
                batch
                    .iter()
                    .map(|r| r.outcome.flight_distance_m)
                    .sum::<f64>()
                    / batch.len() as f64
            },
            batch_misses: batch.iter().filter(|r| !r.outcome.contact).count(),
            batch_diverged: batch.iter().filter(|r| r.outcome.diverged).count(),
            batch_self_collisions: batch.iter().filter(|r| r.outcome.self_collision).count(),
            batch_ground_strikes: batch.iter().filter(|r| r.outcome.ground_strike).count(),
            batch_tee_strikes: batch.iter().filter(|r| r.outcome.tee_strike).count(),
            strike: mean
                .and_then(|o| o.strike.as_ref())
                .map(|s| s.kind.name().to_string()),
            max_joint_speed_ratio: mean.map_or(f64::NAN, |o| o.max_joint_speed_ratio),
        }
    }
}

/// The mean swing of `policy`, its θ laid out by `layout` (no exploration), run exactly as the
/// learning loop evaluates it; `record` keeps its trace.
pub fn mean_swing(
    setup: &Arc<SwingSetup>,
    layout: &ThetaLayout,
    policy: &Policy,
    record: bool,
) -> Result<SwingResult> {
    if policy.episodic_dim() != layout.episodic_dim() {
        return Err(Error::invalid(
            "policy",
            format!(
                "{} episodic parameters where its layout has {}",
                policy.episodic_dim(),
                layout.episodic_dim()
            ),
        ));
    }
    let task = Baseball::with_layout(setup.clone(), record, layout);
    // The swing draws nothing without exploration; the evaluation stream is passed for form.
    let mut rng = stream(0, Purpose::Evaluation, &[0]);
    Ok(run_episode(&task, policy, &mut rng, false)?.outcome)
}

/// A policy whose mean weights are `params` (the layout of [`crate::dmp::Dmp::param_vector`]) on
/// the primitive of `setup`; it explores nowhere near a swing, it is for [`mean_swing`].
pub fn weights_policy(setup: &SwingSetup, params: &[f64]) -> Result<Policy> {
    Policy::new(
        setup.dof(),
        setup.basis_count(),
        params.to_vec(),
        Exploration::Action {
            sigma: Sigma::Fixed { sigma: 1.0 },
        },
        0.0,
    )
}

/// The mean swing with the primitive's weights set to `params` (joint-major, see
/// [`crate::dmp::Dmp::param_vector`]); `record` keeps its trace.
pub fn run_swing(setup: &Arc<SwingSetup>, params: &[f64], record: bool) -> Result<SwingResult> {
    Ok(scored_swing(setup, params, record)?.0)
}

/// Which episodic parameters follow a swing policy's weights in θ, as a policy file records
/// them (`"episodic": {"log_duration": true, "goal_offsets": false}`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodicParameters {
    /// The log-duration relative to the demonstration's.
    pub log_duration: bool,
    /// One goal offset per joint (rad).
    pub goal_offsets: bool,
}

/// How the learners' θ of a swing is laid out: the primitive's weights (joint-major, see
/// [`crate::dmp::Dmp::param_vector`]), then the episodic parameters: the log-duration relative to
/// the demonstration's when the duration is learned, then one goal offset per joint (rad) when
/// the goal is learned. The `baseball` command's default learns the duration and not the goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ThetaLayout {
    /// Driven joints.
    pub dof: usize,
    /// Basis functions per joint.
    pub basis: usize,
    /// Whether θ ends with the log-duration (before any goal offsets).
    pub duration: bool,
    /// Whether θ ends with one goal offset per joint.
    pub goal: bool,
}

impl ThetaLayout {
    /// The layout for the primitive of `setup`.
    pub fn new(setup: &SwingSetup, duration: bool, goal: bool) -> Self {
        Self {
            dof: setup.dof(),
            basis: setup.basis_count(),
            duration,
            goal,
        }
    }

    /// The layout whose episodic parameters `episodic` names.
    pub fn of_episodic(setup: &SwingSetup, episodic: EpisodicParameters) -> Self {
        Self::new(setup, episodic.log_duration, episodic.goal_offsets)
    }

    /// The layout of a policy with `episodic_dim` episodic parameters on the primitive of
    /// `setup`, for files that do not say which they are (policy files of nac-sim 0.2): none; 1,
    /// the log-duration; the arm's dof, the goal offsets; one more, both. A one-joint arm's
    /// single parameter could be either, and is refused.
    pub fn inferred(setup: &SwingSetup, episodic_dim: usize) -> Result<Self> {
        let dof = setup.dof();
        let (duration, goal) = match episodic_dim {
            0 => (false, false),
            1 if dof == 1 => {
                return Err(Error::invalid(
                    "policy",
                    "one episodic parameter on a one-joint swing: the log-duration or the goal offset? The file does not say (give it \"episodic\")",
                ));
            }
            1 => (true, false),
            d if d == dof => (false, true),
            d if d == dof + 1 => (true, true),
            d => {
                return Err(Error::invalid(
                    "policy",
                    format!(
                        "{d} episodic parameters: a swing of {dof} joints takes 0, 1 (the log-duration), {dof} (goal offsets) or {} (both)",
                        dof + 1
                    ),
                ));
            }
        };
        Ok(Self::new(setup, duration, goal))
    }

    /// Its episodic parameters, as a policy file records them.
    pub fn episodic(&self) -> EpisodicParameters {
        EpisodicParameters {
            log_duration: self.duration,
            goal_offsets: self.goal,
        }
    }

    /// Entries of θ.
    pub fn dim(&self) -> usize {
        self.weights().end + self.episodic_dim()
    }

    /// Where the weights are in θ.
    pub fn weights(&self) -> std::ops::Range<usize> {
        0..self.dof * self.basis
    }

    /// Episodic parameters at θ's end.
    pub fn episodic_dim(&self) -> usize {
        usize::from(self.duration) + if self.goal { self.dof } else { 0 }
    }

    /// Where the log-duration is in θ, if it is learned.
    pub fn log_duration(&self) -> Option<usize> {
        self.duration.then_some(self.weights().end)
    }

    /// Where the goal offsets are in θ, if they are learned.
    pub fn goal_offsets(&self) -> Option<std::ops::Range<usize>> {
        let start = self.weights().end + usize::from(self.duration);
        self.goal.then_some(start..start + self.dof)
    }

    /// A name per entry of θ: `weight[JOINT][k]`, `log_duration`, `goal_offset[JOINT]`.
    pub fn names(&self, joint_names: &[String]) -> Vec<String> {
        let mut names = Vec::with_capacity(self.dim());
        for joint in joint_names.iter().take(self.dof) {
            names.extend((0..self.basis).map(|k| format!("weight[{joint}][{k}]")));
        }
        if self.duration {
            names.push("log_duration".into());
        }
        if self.goal {
            names.extend(joint_names.iter().map(|j| format!("goal_offset[{j}]")));
        }
        names
    }

    /// θ where learning starts: the imitation's weights, the demonstration's duration (0) and
    /// goal (0).
    pub fn imitation(&self, setup: &SwingSetup) -> Vec<f64> {
        let mut theta = setup.dmp.param_vector();
        theta.resize(self.dim(), 0.0);
        theta
    }

    /// The mean policy with parameters `theta` (checked against [`Self::dim`] and for
    /// finiteness), for [`scored_theta`].
    fn policy(&self, setup: &SwingSetup, theta: &[f64]) -> Result<Policy> {
        if theta.len() != self.dim() {
            return Err(Error::invalid(
                "theta",
                format!(
                    "{} values; this swing has {} ({} joints × {} basis functions{}{})",
                    theta.len(),
                    self.dim(),
                    self.dof,
                    self.basis,
                    if self.duration {
                        ", the log-duration"
                    } else {
                        ""
                    },
                    if self.goal {
                        ", a goal offset per joint"
                    } else {
                        ""
                    },
                ),
            ));
        }
        if let Some(i) = theta.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid("theta", format!("theta[{i}] is not finite")));
        }
        let weights = weights_policy(setup, &theta[self.weights()])?;
        let episodic = theta[self.weights().end..].to_vec();
        if episodic.is_empty() {
            Ok(weights)
        } else {
            let sigmas = vec![1.0; episodic.len()];
            weights.with_episodic(episodic, sigmas)
        }
    }
}

/// The mean swing of the learners' θ laid out by `layout`, with its return (the learners'
/// objective, as [`scored_swing`]); `record` keeps its trace. With the log-duration 0 and no goal
/// offsets it is [`scored_swing`] of the weights, bit for bit.
pub fn scored_theta(
    setup: &Arc<SwingSetup>,
    layout: &ThetaLayout,
    theta: &[f64],
    record: bool,
) -> Result<(SwingResult, f64)> {
    let policy = layout.policy(setup, theta)?;
    let task = Baseball::with_layout(setup.clone(), record, layout);
    let mut rng = stream(0, Purpose::Evaluation, &[0]);
    let rollout = run_episode(&task, &policy, &mut rng, false)?;
    let ret = rollout.trajectory.rewards.iter().sum();
    Ok((rollout.outcome, ret))
}

/// [`run_swing`] with its return, the learners' objective: the flight distance (m), or the
/// strike or miss cost, less the effort cost (`SwingConfig::effort_cost` · effort).
pub fn scored_swing(
    setup: &Arc<SwingSetup>,
    params: &[f64],
    record: bool,
) -> Result<(SwingResult, f64)> {
    let task = Baseball::new(setup.clone(), record);
    let mut rng = stream(0, Purpose::Evaluation, &[0]);
    let rollout = run_episode(&task, &weights_policy(setup, params)?, &mut rng, false)?;
    let ret = rollout.trajectory.rewards.iter().sum();
    Ok((rollout.outcome, ret))
}
