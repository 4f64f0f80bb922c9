//! The headline job: learn the T-ball swing with episodic NAC (or a vanilla gradient), starting
//! from the imitation-initialised primitive; the learned policy is saved so that `swing --policy`
//! replays it exactly.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, Within, check_range};
use crate::experiment::{Experiment, Finished, StatsOf, validate_learning};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::saved::{PolicyFile, PrimitiveFile};
use crate::sim::swing::SwingOutcome;
use crate::tasks::baseball::{
    Baseball, BaseballStats, SwingConfig, SwingSetup, ThetaLayout, mean_swing,
};
use crate::train::{CurvePoint, TrainConfig};

/// Where the exploration noise enters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ExplorationKind {
    /// Gaussian noise on the forcing term every control period (the paper's).
    Action,
    /// Gaussian noise on the weights, drawn once per swing.
    Parameter,
}

impl ExplorationKind {
    /// Its name on the command line and in configurations.
    pub fn name(self) -> &'static str {
        match self {
            ExplorationKind::Parameter => "parameter",
            ExplorationKind::Action => "action",
        }
    }
}

/// What a baseball configuration says that its defaults depend on: the exploration (σ's default
/// is per kind).
#[derive(Clone, Copy, Debug, Default, Deserialize)]
pub struct BaseballPreset {
    /// The exploration asked for; `None`: the algorithm's (parameter for PoWER and CMA-ES, action
    /// otherwise).
    pub exploration: Option<ExplorationKind>,
}

/// The duration of the shipped arm's demonstration (s), against which exploration σ is stated.
pub const REFERENCE_DURATION_S: f64 = 0.736;

/// The range a learned per-joint σ is kept within, as multiples of the initial `sigma`.
pub const LEARNED_SIGMA_RANGE: [f64; 2] = [0.01, 4.0];

/// A baseball learning run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaseballExperiment {
    /// The swing: scene, controller, primitive, demonstration, effort cost.
    pub swing: SwingConfig,
    /// Where exploration enters. Default action: with isotropic parameter noise the Fisher matrix
    /// is I/σ², so the natural gradient is the vanilla one, while per-step action noise gives eNAC
    /// the primitive's phase-dependent Fisher matrix (docs/learning.md).
    pub exploration: ExplorationKind,
    /// Exploration σ: on each weight (parameter) or on each forcing value (action), in the
    /// forcing term's units (rad) for a primitive as long as the shipped demonstration
    /// ([`REFERENCE_DURATION_S`]); a primitive of duration τ explores with σ·√(τ / 0.736 s), so
    /// that the noise integrated over a swing, and the natural step an update takes, mean the same
    /// whatever its duration. Default for action exploration 20 (eNAC) or 10 (the vanilla
    /// gradients), 3 for parameter exploration.
    pub sigma: f64,
    /// Learn the exploration's σ, one per joint, as the paper's Gaussian policy can: log σ in θ,
    /// stepped by the natural gradient with its Fisher block, within [`LEARNED_SIGMA_RANGE`] of
    /// `sigma` (action noise: [`Sigma::PerAction`]; parameter noise: one σ per joint's weights,
    /// [`Exploration::LearnedParameter`]). Gradient learners only. Default false: under per-step
    /// action noise log σ's Fisher information is 2 per control step, so a natural step moves σ
    /// by about 1 % (docs/notes/2026-12-23-enac-on-the-baseball-task.md).
    pub learn_sigma: bool,
    /// Learn the primitive's duration too, as an episodic parameter (its logarithm, explored by
    /// `duration_sigma` per swing, within a quarter to twice the demonstration's), for every
    /// learner alike: a slow arm's generated demonstration is slowed to half its joints' speed
    /// limits, and the learner can take that back; the shipped arm's learned swings are 10–20 %
    /// faster than its demonstration. Default true: on the shipped arm it raises every
    /// learner's 600-episode distance (docs/notes/2026-12-23-enac-on-the-baseball-task.md).
    pub learn_duration: bool,
    /// Search along each step with [`ENAC_LINE_SEARCH`] (eNAC) or [`ARM_LINE_SEARCH`] (the
    /// others) when `train.line_search` is left empty and
    /// step halving is on: on ten arms from example-robot-data with generated demonstrations,
    /// seed 1, 300 episodes, it raises all ten carries by at least half (docs/robots.md), and on
    /// the shipped arm it is part of eNAC's defaults (docs/learning.md). Default true.
    pub arm_line_search: bool,
    /// Standard deviation of the log-duration's draw per swing. Default 0.1.
    pub duration_sigma: f64,
    /// Learn the primitive's goal too: an offset per joint from the imitation's goal (rad), an
    /// episodic parameter explored by `goal_sigma` per swing, within
    /// ±[`GOAL_OFFSET_MAX_RAD`](crate::tasks::baseball::GOAL_OFFSET_MAX_RAD); for every learner
    /// alike. Default false: on the shipped arm it does not lift eNAC, and it sends some of
    /// PoWER's seeds onto the tee (docs/notes/2026-12-23-enac-on-the-baseball-task.md).
    pub learn_goal: bool,
    /// Standard deviation of each goal offset's draw per swing (rad). Default 0.02 (of 0.02,
    /// 0.05 and 0.1 on the shipped arm: at 0.05 a third of PoWER's exploring swings strike the
    /// tee and 3 of 10 seeds end on it).
    pub goal_sigma: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run. Default 600 episodes in updates of 4 rollouts (eNAC; 20 for the others), seed 1,
    /// with step halving and the line search for the gradient learners.
    pub train: TrainConfig,
    /// Record the mean policy's swing every this many updates (and always the first and the
    /// last). Default 20 (the default run's 84 updates of 8 swings each: 6 swings side by side).
    pub record_every: usize,
}

/// The step factors the vanilla gradients (GPOMDP, REINFORCE) search along each step by default
/// ([`BaseballExperiment::arm_line_search`]): the set measured on the ten test arms
/// (docs/robots.md); four factors cost four swings a step.
pub const ARM_LINE_SEARCH: [f64; 4] = [8.0, 2.0, 1.0, 0.25];

/// The step factors eNAC searches along each step by default: of fourteen sets measured on the
/// shipped arm over seeds 1–30 at 600 episodes, the one with the best median and the farthest at
/// 200 episodes (docs/notes/2026-12-23-enac-on-the-baseball-task.md); three factors cost three
/// swings a step. GPOMDP loses with longer steps, so the vanilla gradients keep
/// [`ARM_LINE_SEARCH`].
pub const ENAC_LINE_SEARCH: [f64; 3] = [32.0, 8.0, 2.0];

impl Default for BaseballExperiment {
    fn default() -> Self {
        Self::preset(Algorithm::Enac, ExplorationKind::Action)
    }
}

impl BaseballExperiment {
    /// Defaults tuned for `algorithm` and `exploration`.
    pub fn preset(algorithm: Algorithm, exploration: ExplorationKind) -> Self {
        // A fixed step length in the Fisher metric for every algorithm, so that they differ only
        // in direction: ε = 1 (action noise: best of 0.25, 0.5 and 1; parameter noise: steadier
        // than 2), σ = 10 on the forcing terms (of 10, 25, 50, 100) or 3 on the weights (of 3, 5,
        // 10), each by the mean swing's distance after 500 episodes over seeds 1 and 2.
        let step = StepRule::Normalized { epsilon: 1.0 };
        // eNAC carries its ridge-regularised regression across updates of 4 rollouts with
        // forgetting β = 0.9, exploring with σ = 20: of batches of 3 to 10, σ 10 to 25 and β 0.8
        // to 0.95, the best median distance over seeds 1–30 at 600 episodes (the dated note
        // docs/notes/2026-12-23-enac-on-the-baseball-task.md); the other learners update every
        // 20 rollouts (vanilla gradients: better than 100 at 600 episodes, seeds 1 and 2;
        // CMA-ES: λ = 20 ≈ its default 4 + 3 ln 56). Every gradient learner backs off by step
        // halving.
        let (rollouts, forgetting, action_sigma) = match algorithm {
            Algorithm::Enac => (4, 0.9, 20.0),
            _ => (20, 0.0, 10.0),
        };
        Self {
            swing: SwingConfig::default(),
            exploration,
            sigma: match exploration {
                ExplorationKind::Parameter => 3.0,
                ExplorationKind::Action => action_sigma,
            },
            learner: LearnerConfig {
                algorithm,
                step,
                forgetting,
                // A tee strike's −10 says the swing failed, not how good it was; fitted as a
                // return it turns w away from the tee, beside which the best swing lies (w
                // ascends the mean swing there only without those rows: examples/enac_stall.rs).
                exclude_penalised: algorithm == Algorithm::Enac,
                ..LearnerConfig::default()
            },
            train: TrainConfig {
                episodes: 600,
                rollouts,
                seed: 1,
                evaluation_rollouts: 1,
                step_halving: !algorithm.needs_parameter_exploration(),
                exploration_backoff: None,
                line_search: Vec::new(),
            },
            record_every: 20,
            learn_sigma: false,
            learn_duration: true,
            arm_line_search: true,
            duration_sigma: 0.1,
            learn_goal: false,
            goal_sigma: 0.02,
        }
    }

    /// The exploration σ the policy of `setup` acts with (see [`Self::sigma`]).
    pub fn effective_sigma(&self, setup: &SwingSetup) -> f64 {
        if setup.dmp.tau == REFERENCE_DURATION_S {
            self.sigma
        } else {
            self.sigma * (setup.dmp.tau / REFERENCE_DURATION_S).sqrt()
        }
    }

    /// The run's size in words: `N updates × R rollouts`, or with a line search, whose swings
    /// count in the budget and end the run before its updates are all taken, `E swings in
    /// updates of R rollouts and a line search of K`.
    pub fn run_size(&self) -> String {
        let train = self.effective_train();
        if train.line_search.is_empty() {
            format!("{} updates × {} rollouts", train.updates(), train.rollouts)
        } else {
            format!(
                "{} swings in updates of {} rollouts and a line search of {}",
                train.episodes,
                train.rollouts,
                train.line_search.len() * train.evaluation_rollouts
            )
        }
    }

    /// The run's settings as a Markdown list, for the recording's text panel, as the run applies
    /// them (the line search, the ridge); with the `setup` built, whether its demonstration was
    /// generated.
    pub fn settings_markdown(&self, setup: Option<&SwingSetup>) -> String {
        let step = match self.learner.step {
            StepRule::Fixed { alpha } => format!("fixed, α = {alpha}"),
            StepRule::Normalized { epsilon } => format!("ε = {epsilon} in the Fisher metric"),
        };
        let mut text = format!(
            "- learner: {} ({step})\n- exploration: {}, σ = {}\n- {}, seed {}\n- arm: {}\n- demonstration: {}",
            self.learner.algorithm.name(),
            self.exploration.name(),
            self.sigma,
            self.run_size(),
            self.train.seed,
            self.swing.scene.urdf.display(),
            match setup {
                Some(s) if s.generated_demo => "generated for this arm".to_string(),
                _ => self.swing.demonstration.display().to_string(),
            },
        );
        let ridge = self.effective_learner().ridge;
        if ridge == Some(true) {
            text.push_str(
                "\n- eNAC's regression: ridge, its penalty by generalized cross-validation",
            );
        }
        let train = self.effective_train();
        if !train.line_search.is_empty() {
            text.push_str(&format!(
                "\n- line search along each step: factors {:?}",
                train.line_search
            ));
        }
        text
    }

    /// The initial policy for the primitive of `setup`: its imitation weights, the exploration,
    /// and the log-duration 0 when the duration is learned.
    pub fn initial_policy(&self, setup: &SwingSetup) -> Result<Policy> {
        let dmp = &setup.dmp;
        let sigma = self.effective_sigma(setup);
        let exploration = match self.exploration {
            ExplorationKind::Parameter if self.learn_sigma => Exploration::LearnedParameter {
                min: sigma * LEARNED_SIGMA_RANGE[0],
                max: sigma * LEARNED_SIGMA_RANGE[1],
            },
            ExplorationKind::Parameter => Exploration::Parameter { sigma: vec![sigma] },
            ExplorationKind::Action if self.learn_sigma => Exploration::Action {
                sigma: Sigma::PerAction {
                    min: sigma * LEARNED_SIGMA_RANGE[0],
                    max: sigma * LEARNED_SIGMA_RANGE[1],
                },
            },
            ExplorationKind::Action => Exploration::Action {
                sigma: Sigma::Fixed { sigma },
            },
        };
        let policy = Policy::new(
            dmp.dof(),
            dmp.basis.len(),
            dmp.param_vector(),
            exploration,
            sigma,
        )?;
        let mut initial = Vec::new();
        let mut sigmas = Vec::new();
        if self.learn_duration {
            initial.push(0.0);
            sigmas.push(self.duration_sigma);
        }
        if self.learn_goal {
            initial.extend(std::iter::repeat_n(0.0, dmp.dof()));
            sigmas.extend(std::iter::repeat_n(self.goal_sigma, dmp.dof()));
        }
        if initial.is_empty() {
            Ok(policy)
        } else {
            policy.with_episodic(initial, sigmas)
        }
    }

    /// The policy file of the best policy a finished run evaluated (by return; the final policy
    /// when nothing was evaluated), with its flight distance measured afresh.
    pub fn best_policy_file(&self, finished: &Finished<Self>) -> Result<PolicyFile> {
        let mut file = self.policy_file(finished);
        if let Some((policy, _)) = &finished.run.best {
            let setup = finished.task.setup();
            let curve = &finished.run.curve;
            let at = curve.iter().find(|p| {
                p.evaluation_return == finished.run.best.as_ref().map_or(f64::NAN, |b| b.1)
            });
            let layout = finished.task.layout();
            file.flight_distance_m = mean_swing(setup, &layout, policy, false)?
                .outcome
                .flight_distance_m;
            file.policy = policy.clone();
            if let Some(p) = at {
                file.update = p.update;
                file.episodes = p.episodes;
            }
        }
        Ok(file)
    }

    /// The policy file of a finished run's final policy.
    pub fn policy_file(&self, finished: &Finished<Self>) -> PolicyFile {
        let setup = finished.task.setup();
        let run = &finished.run;
        PolicyFile {
            joint_names: setup.joint_names.clone(),
            swing: setup.config.clone(),
            primitive: PrimitiveFile::of(&setup.dmp),
            policy: run.policy.clone(),
            update: run.update,
            episodes: run.episodes,
            flight_distance_m: run.curve.last().map_or(f64::NAN, |p| p.stats.distance_m),
            episodic: Some(finished.task.layout().episodic()),
        }
    }
}

impl Experiment for BaseballExperiment {
    type Task = Baseball;
    type Summary = BaseballSummary;
    const NAME: &'static str = "baseball";
    const ALGORITHMS: &'static [Algorithm] = Algorithm::EPISODIC;
    const DEFAULT_ALGORITHM: Algorithm = Algorithm::Enac;

    const SCORE_LABEL: &'static str = "flight distance (m)";
    const SCORE_IN_METRES: bool = true;
    type Preset = BaseballPreset;

    fn defaults_for(algorithm: Algorithm, preset: &BaseballPreset) -> Self {
        let exploration = preset.exploration.unwrap_or({
            if algorithm.needs_parameter_exploration() {
                ExplorationKind::Parameter
            } else {
                ExplorationKind::Action
            }
        });
        Self::preset(algorithm, exploration)
    }
    fn learner(&self) -> &LearnerConfig {
        &self.learner
    }
    fn learner_mut(&mut self) -> &mut LearnerConfig {
        &mut self.learner
    }
    fn train(&self) -> &TrainConfig {
        &self.train
    }
    fn train_mut(&mut self) -> &mut TrainConfig {
        &mut self.train
    }

    fn validate(&self) -> Result<()> {
        validate_learning(self)?;
        self.swing.validate().within("swing")?;
        check_range("sigma", self.sigma, 1e-9, 1e6)?;
        if self.learner.algorithm.needs_parameter_exploration()
            && self.exploration != ExplorationKind::Parameter
        {
            return Err(Error::invalid(
                "exploration",
                format!(
                    "{} learns from parameter draws: use parameter exploration",
                    self.learner.algorithm.name()
                ),
            ));
        }
        if self.learn_sigma && self.learner.algorithm.needs_parameter_exploration() {
            return Err(Error::invalid(
                "learn_sigma",
                format!(
                    "{} adapts its own exploration: set it false",
                    self.learner.algorithm.name()
                ),
            ));
        }
        if self.record_every == 0 {
            return Err(Error::invalid("record_every", "must be at least 1"));
        }
        check_range("duration_sigma", self.duration_sigma, 1e-4, 2.0)?;
        check_range("goal_sigma", self.goal_sigma, 1e-4, 1.0)
    }

    /// The run's settings: [`Self::train`], with the line search of [`Self::arm_line_search`]
    /// filled in where it applies.
    fn effective_train(&self) -> TrainConfig {
        let mut train = self.train.clone();
        if self.arm_line_search && train.step_halving && train.line_search.is_empty() {
            // σ stays at each rejection: halving it (`exploration_backoff` 0.5) leaves the human
            // body at 1.33× its imitation's carry instead of 2.20× (measured on the arms' table).
            train.line_search = match self.learner.algorithm {
                Algorithm::Enac => ENAC_LINE_SEARCH.to_vec(),
                _ => ARM_LINE_SEARCH.to_vec(),
            };
        }
        train
    }

    /// The learner's settings: [`Self::learner`], with eNAC's `ridge` (left null) on. A long
    /// chain's primitive has more unknowns than the plain regression can afford to wait for: the
    /// human body's 105 took 106 swings per estimate, all lost at a rejected step, and reached
    /// 1.12× and 1.46× at seeds 2 and 3; on the shipped arm the ridge lets eNAC update every 4
    /// swings.
    fn effective_learner(&self) -> LearnerConfig {
        let mut learner = self.learner.clone();
        if learner.ridge.is_none() && learner.algorithm == Algorithm::Enac {
            learner.ridge = Some(true);
        }
        learner
    }

    fn build(&self) -> Result<(Baseball, Policy)> {
        let setup = SwingSetup::load(self.swing.clone()).within("swing")?;
        let policy = self.initial_policy(&setup)?;
        let layout = ThetaLayout::new(&setup, self.learn_duration, self.learn_goal);
        let task = Baseball::with_layout(setup, false, &layout);
        Ok((task, policy))
    }

    fn summarize(&self, finished: &Finished<Self>) -> Result<BaseballSummary> {
        let setup = finished.task.setup();
        let layout = finished.task.layout();
        let initial_swing = mean_swing(setup, &layout, &finished.initial, false)?.outcome;
        let final_swing = mean_swing(setup, &layout, &finished.run.policy, false)?.outcome;
        let curve: Vec<BaseballPoint> = finished.run.curve.iter().map(BaseballPoint::of).collect();
        let first = curve.first().map_or(f64::NAN, |p| p.stats.distance_m);
        let last = curve.last().map_or(f64::NAN, |p| p.stats.distance_m);
        let (best_update, best) = curve
            .iter()
            .map(|p| (p.update, p.stats.distance_m))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        Ok(BaseballSummary {
            task: Self::NAME.into(),
            algorithm: self.learner.algorithm.name().into(),
            seed: self.train.seed,
            threads: finished.threads,
            exploration: self.exploration,
            sigma: self.sigma,
            effective_sigma: self.effective_sigma(setup),
            duration_scale: finished.task.learned_duration_scale(&finished.run.policy),
            duration_s: setup.dmp.tau
                * finished
                    .task
                    .learned_duration_scale(&finished.run.policy)
                    .unwrap_or(1.0),
            goal_offset_rad: finished.task.learned_goal_offset(&finished.run.policy),
            updates: finished.run.update,
            line_search: self.effective_train().line_search,
            ridge: self.effective_learner().ridge.unwrap_or(false),
            rollouts: self.train.rollouts,
            episodes: finished.run.episodes,
            initial_distance_m: first,
            final_distance_m: last,
            best_distance_m: best,
            best_update,
            wall_s: finished.wall_s,
            complete: finished.complete,
            diverged_rollouts: curve.iter().map(|p| p.stats.batch_diverged).sum(),
            rejected_policies: finished
                .run
                .curve
                .iter()
                .filter(|p| p.rejected_return.is_some())
                .count(),
            self_collisions: curve.iter().map(|p| p.stats.batch_self_collisions).sum(),
            ground_strikes: curve.iter().map(|p| p.stats.batch_ground_strikes).sum(),
            tee_strikes: curve.iter().map(|p| p.stats.batch_tee_strikes).sum(),
            max_joint_speed_ratio: curve
                .iter()
                .map(|p| p.stats.max_joint_speed_ratio)
                .fold(0.0, f64::max),
            initial_swing,
            final_swing,
            curve,
        })
    }

    fn score(point: &CurvePoint<StatsOf<Self>>) -> (&'static str, f64, &'static str) {
        ("distance", point.stats.distance_m, " m")
    }
}

/// One point of the baseball learning curve: the mean swing and the exploring batch (flat in the
/// JSON, beside the update's counters and diagnostics).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseballPoint {
    /// Updates applied.
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// The mean swing and the exploring batch.
    #[serde(flatten)]
    pub stats: BaseballStats,
    /// The mean policy's return (distance minus effort cost).
    #[serde(rename = "return")]
    pub ret: f64,
    /// ‖Δθ‖ of the update.
    pub step_norm: f64,
    /// ‖w‖ (or ‖g‖) of the update.
    pub gradient_norm: f64,
    /// Convergence angle (deg), if known.
    pub angle_deg: Option<f64>,
}

impl BaseballPoint {
    /// The point of a learning-curve point.
    pub fn of(p: &CurvePoint<BaseballStats>) -> Self {
        Self {
            update: p.update,
            episodes: p.episodes,
            stats: p.stats.clone(),
            ret: p.evaluation_return,
            step_norm: p.diagnostics.step_norm,
            gradient_norm: p.diagnostics.gradient_norm,
            angle_deg: p.diagnostics.angle_deg,
        }
    }
}

/// The JSON summary of a baseball run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BaseballSummary {
    /// Always `baseball`.
    pub task: String,
    /// Learner.
    pub algorithm: String,
    /// Master seed.
    pub seed: u64,
    /// Worker threads (results do not depend on it).
    pub threads: usize,
    /// Where exploration entered.
    pub exploration: ExplorationKind,
    /// Exploration σ.
    pub sigma: f64,
    /// The σ the policy explored with (σ scaled to the primitive's duration).
    #[serde(default)]
    pub effective_sigma: f64,
    /// The learned duration as a multiple of the demonstration's; absent when not learned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_scale: Option<f64>,
    /// The final policy's swing duration (s).
    #[serde(default)]
    pub duration_s: f64,
    /// The learned goal's offset from the imitation's, per joint (rad); absent when not learned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_offset_rad: Option<Vec<f64>>,
    /// Updates applied.
    pub updates: usize,
    /// The step factors the run searched along each step (`train.line_search`, or
    /// [`ENAC_LINE_SEARCH`] or [`ARM_LINE_SEARCH`] by [`BaseballExperiment::arm_line_search`]);
    /// absent without a search.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub line_search: Vec<f64>,
    /// Whether eNAC's regression was ridge-regularised (`learner.ridge`, or on by
    /// [`Experiment::effective_learner`]); absent when not.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ridge: bool,
    /// Exploring rollouts per update.
    pub rollouts: usize,
    /// Exploring episodes in all.
    pub episodes: usize,
    /// Flight distance of the imitation swing (m).
    #[serde(with = "crate::json::nan_as_null")]
    pub initial_distance_m: f64,
    /// Flight distance of the final mean policy (m).
    #[serde(with = "crate::json::nan_as_null")]
    pub final_distance_m: f64,
    /// Best mean-policy flight distance of the run (m).
    #[serde(with = "crate::json::nan_as_null")]
    pub best_distance_m: f64,
    /// Update of the best distance.
    pub best_update: usize,
    /// Wall time of the learning (s), summed over resumed parts.
    pub wall_s: f64,
    /// Whether all updates ran (false for the summary of an interrupted run).
    pub complete: bool,
    /// Exploring swings whose simulation diverged, in all.
    pub diverged_rollouts: usize,
    /// Policies step halving rejected for evaluating worse than the best so far.
    #[serde(default)]
    pub rejected_policies: usize,
    /// Exploring swings that struck the body before the ball, in all.
    pub self_collisions: usize,
    /// Exploring swings that struck the ground before the ball, in all.
    pub ground_strikes: usize,
    /// Exploring swings that struck the tee before the ball, in all.
    pub tee_strikes: usize,
    /// Largest |q̇|/q̇_max of any mean swing of the run (≤ 1.02: the limits hold).
    pub max_joint_speed_ratio: f64,
    /// The imitation swing in full: bat and exit speed, launch, spin, impact point, strikes and
    /// each joint's peak speed ratio, torque ratio and mechanical power.
    pub initial_swing: SwingOutcome,
    /// The final mean policy's swing, in the same terms.
    pub final_swing: SwingOutcome,
    /// The learning curve.
    pub curve: Vec<BaseballPoint>,
}
