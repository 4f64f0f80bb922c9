//! Experiments: configured learning runs of one task each — the paper's LQR (Fig. 1), cart-pole
//! (Fig. 3) and motor-primitive toy (Fig. 4), and the baseball swing — behind one trait,
//! [`Experiment`], and one driver, [`run`].
//!
//! A configuration holds the task, the initial policy, the learner and the run's length;
//! [`Experiment::defaults_for`] gives the learner settings tuned per algorithm. The driver builds
//! the task and the policy, restores a checkpoint when resuming, writes a checkpoint after every
//! update when given a run folder, and hands the finished run to [`Experiment::summarize`].

pub mod baseball;
pub mod cartpole;
pub mod lqr;
pub mod toy;

use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result, Within};
use crate::files::{self, RunOutputs, checkpoint_path};
use crate::learn::{Algorithm, LearnerConfig};
use crate::policy::Policy;
use crate::rollout::Task;
use crate::saved::Checkpoint;
use crate::train::{CurvePoint, Observer, Observers, Run, TrainConfig, UpdateContext};

/// The statistics type of an experiment's task.
pub type StatsOf<E> = <<E as Experiment>::Task as Task>::Stats;

/// A checkpoint of an experiment `E`.
pub type CheckpointOf<E> = Checkpoint<E, StatsOf<E>>;

/// A configured learning run of one task.
pub trait Experiment: Clone + Serialize + DeserializeOwned {
    /// Its task.
    type Task: Task;
    /// What `--summary` writes of a finished (or interrupted) run.
    type Summary: Serialize + DeserializeOwned;
    /// The command's name, e.g. `cartpole`.
    const NAME: &'static str;
    /// The algorithms it can run.
    const ALGORITHMS: &'static [Algorithm];
    /// The algorithm it uses unless told otherwise.
    const DEFAULT_ALGORITHM: Algorithm;

    /// What the user's configuration says that the defaults depend on besides the algorithm
    /// (baseball: the exploration), read leniently from the configuration (other keys are
    /// ignored here and checked when the configuration is merged).
    type Preset: DeserializeOwned + Default;
    /// What the summary's curve reports as the score, with its unit, e.g. `flight distance (m)`.
    const SCORE_LABEL: &'static str = "return";
    /// Whether the score is a distance in metres, never below 0 for a run that went anywhere
    /// (drawn as a distance: on a field, with a metre axis). Default false: a return.
    const SCORE_IN_METRES: bool = false;

    /// Defaults with the learner tuned for `algorithm` and `preset`.
    fn defaults_for(algorithm: Algorithm, preset: &Self::Preset) -> Self;
    /// The learner's configuration.
    fn learner(&self) -> &LearnerConfig;
    /// The learner's configuration, to change.
    fn learner_mut(&mut self) -> &mut LearnerConfig;
    /// The run's length and width.
    fn train(&self) -> &TrainConfig;
    /// The run's length and width, to change.
    fn train_mut(&mut self) -> &mut TrainConfig;
    /// Builds the task and the initial policy (deterministic in the configuration and seed).
    fn build(&self) -> Result<(Self::Task, Policy)>;
    /// The run's settings: [`Self::train`] unless the experiment fills in
    /// what the configuration left to the task (the baseball swing searches along its steps,
    /// [`baseball::BaseballExperiment::arm_line_search`]).
    fn effective_train(&self) -> TrainConfig {
        self.train().clone()
    }
    /// The learner's settings: [`Self::learner`] unless the experiment fills
    /// in what the configuration left to the task (eNAC's ridge on the baseball task).
    fn effective_learner(&self) -> LearnerConfig {
        self.learner().clone()
    }
    /// `algorithm` if this experiment runs it, else an error naming `field` and listing those it
    /// runs.
    fn check_algorithm(field: &str, algorithm: Algorithm) -> Result<Algorithm> {
        if Self::ALGORITHMS.contains(&algorithm) {
            return Ok(algorithm);
        }
        Err(Error::invalid(
            field,
            format!(
                "{} cannot learn {} (it takes {})",
                algorithm.name(),
                Self::NAME,
                Algorithm::names(Self::ALGORITHMS)
            ),
        ))
    }
    /// Checks every field of the configuration (without building the task), naming the bad one
    /// as the user wrote it (`swing.scene.tee_height`).
    fn validate(&self) -> Result<()>;
    /// The summary of a finished (or interrupted) run.
    fn summarize(&self, finished: &Finished<Self>) -> Result<Self::Summary>;
    /// The figure progress reports for a curve point: (label, value, unit), e.g.
    /// `("distance", 6.7, " m")`. Default: the mean policy's return.
    fn score(point: &CurvePoint<StatsOf<Self>>) -> (&'static str, f64, &'static str) {
        ("return", point.evaluation_return, "")
    }
}

/// The preset of an experiment whose defaults depend on the algorithm alone.
#[derive(Clone, Copy, Debug, Default, serde::Deserialize)]
pub struct NoPreset {}

/// Checks an experiment's learner and run: the algorithm is one it runs, and the `learner` and
/// `train` fields (named `learner.…`, `train.…`).
pub fn validate_learning<E: Experiment>(experiment: &E) -> Result<()> {
    E::check_algorithm("learner.algorithm", experiment.learner().algorithm)?;
    let learner = experiment.learner().build()?;
    experiment
        .train()
        .validate(learner.as_ref())
        .within("train")
}

/// A run that ended, complete or interrupted.
pub struct Finished<E: Experiment> {
    /// The task it ran.
    pub task: E::Task,
    /// The policy it started from.
    pub initial: Policy,
    /// The run: final policy, learner, counters and curve (with the final evaluation's point
    /// when complete).
    pub run: Run<StatsOf<E>>,
    /// Whether all updates ran.
    pub complete: bool,
    /// Wall time of the learning (s), summed over resumed parts.
    pub wall_s: f64,
    /// Worker threads of this part of the run.
    pub threads: usize,
}

/// Where a run keeps its checkpoints, and what each holds besides the run.
#[derive(Clone, Debug, Default)]
pub struct CheckpointTarget {
    /// The run folder; `checkpoint.json` is written there after every update.
    pub dir: PathBuf,
    /// The Rerun recording id shared by all parts of the run.
    pub recording_id: Option<String>,
    /// The run's outputs, kept for a resumed run.
    pub outputs: RunOutputs,
}

/// How a run starts and where it keeps its checkpoints.
pub struct RunOptions<E: Experiment> {
    /// Write a checkpoint after every update (none: no checkpoints).
    pub checkpoints: Option<CheckpointTarget>,
    /// Continue from this checkpoint instead of starting afresh.
    pub resume: Option<CheckpointOf<E>>,
}

impl<E: Experiment> Default for RunOptions<E> {
    fn default() -> Self {
        Self {
            checkpoints: None,
            resume: None,
        }
    }
}

/// Writes a checkpoint after every update.
struct Checkpointer<'a, E: Experiment> {
    experiment: &'a E,
    target: &'a CheckpointTarget,
    wall_before: f64,
    start: Instant,
}

impl<E: Experiment> Observer<E::Task> for Checkpointer<'_, E> {
    fn on_update(&mut self, c: &UpdateContext<'_, E::Task>) -> Result<()> {
        let checkpoint = Checkpoint {
            experiment: E::NAME.to_string(),
            config: self.experiment.clone(),
            run: c.run.state()?,
            wall_s: self.wall_before + self.start.elapsed().as_secs_f64(),
            recording_id: self.target.recording_id.clone(),
            outputs: self.target.outputs.clone(),
        };
        files::save_owned(&checkpoint_path(&self.target.dir), &checkpoint)
    }
}

/// Loads the checkpoint of the run folder `dir` for experiment `E`, checking that it is one.
pub fn load_checkpoint<E: Experiment>(dir: &std::path::Path) -> Result<CheckpointOf<E>> {
    let path = checkpoint_path(dir);
    let wrong = |other: &str| Error::Json {
        path: path.clone(),
        message: format!("is a checkpoint of a {other} run, not of {}", E::NAME),
    };
    // Name another experiment's checkpoint before its configuration fails to parse as ours.
    if let Some(other) = files::peek_str(&path, "/experiment")?
        && other != E::NAME
    {
        return Err(wrong(&other));
    }
    let checkpoint: CheckpointOf<E> = files::load(&path)?;
    if checkpoint.experiment != E::NAME {
        return Err(wrong(&checkpoint.experiment));
    }
    checkpoint.config.validate().map_err(|e| Error::Json {
        path: path.clone(),
        message: format!("holds a configuration nac-sim refuses: {e}"),
    })?;
    Ok(checkpoint)
}

/// An experiment's task and initial policy, built once from its configuration.
pub struct Built<E: Experiment> {
    /// The task.
    pub task: E::Task,
    /// The policy the run starts from.
    pub initial: Policy,
}

/// Validates `experiment`'s fields and builds its task and initial policy (the one load of a
/// run: a robot, its mount and demonstration).
pub fn build<E: Experiment>(experiment: &E) -> Result<Built<E>> {
    experiment.validate()?;
    let (task, initial) = experiment.build()?;
    Ok(Built { task, initial })
}

/// Runs `experiment` on `pool`: builds it, then [`run_built`].
pub fn run<'a, E: Experiment>(
    experiment: &'a E,
    pool: &rayon::ThreadPool,
    options: RunOptions<E>,
    observers: Observers<'a, E::Task>,
) -> Result<Finished<E>> {
    run_built(experiment, build(experiment)?, pool, options, observers)
}

/// Runs the `built` `experiment` on `pool`: afresh, or from `options.resume`; with a checkpoint
/// after every update when `options.checkpoints` names a folder. `observers` see the run after
/// the driver's own; one asking to stop ends the run after the current update, incomplete.
pub fn run_built<'a, E: Experiment>(
    experiment: &'a E,
    built: Built<E>,
    pool: &rayon::ThreadPool,
    options: RunOptions<E>,
    observers: Observers<'a, E::Task>,
) -> Result<Finished<E>> {
    let Built { task, initial } = built;
    let learner = experiment.effective_learner().build()?;
    let (mut run, wall_before) = match options.resume {
        Some(c) => {
            let held = std::iter::once(&c.run.policy).chain(c.run.best.as_ref().map(|(p, _)| p));
            for policy in held {
                if !initial.same_shape(policy) {
                    return Err(Error::invalid(
                        "checkpoint",
                        format!(
                            "holds a policy of {} parameters ({} × {} gains) where this run's \
                             configuration makes one of {} ({} × {})",
                            policy.dim(),
                            policy.action_dim,
                            policy.feature_dim,
                            initial.dim(),
                            initial.action_dim,
                            initial.feature_dim
                        ),
                    ));
                }
            }
            (Run::resume(c.run, learner)?, c.wall_s)
        }
        None => (Run::new(initial.clone(), learner), 0.0),
    };
    let start = Instant::now();
    let complete = {
        let mut checkpointer = options.checkpoints.as_ref().map(|target| Checkpointer {
            experiment,
            target,
            wall_before,
            start,
        });
        if let Some(target) = &options.checkpoints {
            std::fs::create_dir_all(&target.dir).map_err(|e| Error::io(&target.dir, e))?;
        }
        let mut all = Observers::new();
        if let Some(c) = checkpointer.as_mut() {
            all.push(c);
        }
        all.extend(observers);
        run.train(&task, &experiment.effective_train(), pool, &mut all)?
    };
    Ok(Finished {
        task,
        initial,
        run,
        complete,
        wall_s: wall_before + start.elapsed().as_secs_f64(),
        threads: pool.current_num_threads(),
    })
}

/// The task-specific figures of a small experiment's result (its optimum, errors, thresholds):
/// a struct whose fields are in alphabetical order (as the summary writes them).
pub trait Figures: Clone + std::fmt::Debug + Serialize + DeserializeOwned {
    /// The figures as (label, JSON value) lines for the command's report: each field, its name
    /// with spaces.
    fn lines(&self) -> Vec<(String, String)> {
        match serde_json::to_value(self) {
            Ok(serde_json::Value::Object(fields)) => fields
                .iter()
                .map(|(k, v)| (k.replace('_', " "), v.to_string()))
                .collect(),
            _ => Vec::new(),
        }
    }
}

/// What a finished small experiment (lqr, cartpole, toy) reports.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
#[serde(bound = "X: Figures")]
pub struct ExperimentResult<X> {
    /// Task name.
    pub task: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Master seed.
    pub seed: u64,
    /// Exploring episodes used.
    pub episodes: usize,
    /// Simulated steps of exploring rollouts.
    pub steps: usize,
    /// Simulated time (s).
    pub simulated_s: f64,
    /// The learning curve.
    pub curve: Vec<CurvePoint<crate::rollout::NoStats>>,
    /// Initial θ.
    pub initial_parameters: Vec<f64>,
    /// Final θ.
    pub final_parameters: Vec<f64>,
    /// Final mean-policy return.
    #[serde(with = "crate::json::nan_as_null")]
    pub final_return: f64,
    /// Whether all updates ran (false for the summary of an interrupted run).
    pub complete: bool,
    /// Task-specific figures (optimum, errors).
    pub extra: X,
}

impl<X: Figures> ExperimentResult<X> {
    /// The common part of a small experiment's result; `extra` holds its own figures.
    pub fn of<E: Experiment<Task = T>, T: Task<Stats = crate::rollout::NoStats>>(
        experiment: &E,
        finished: &Finished<E>,
        extra: X,
    ) -> Self {
        let run = &finished.run;
        ExperimentResult {
            task: E::NAME.to_string(),
            algorithm: experiment.learner().algorithm.name().to_string(),
            seed: experiment.train().seed,
            episodes: run.episodes,
            steps: run.steps,
            simulated_s: run.steps as f64 * finished.task.dt(),
            curve: run.curve.clone(),
            initial_parameters: finished.initial.theta.clone(),
            final_parameters: run.policy.theta.clone(),
            final_return: run.curve.last().map_or(f64::NAN, |p| p.evaluation_return),
            complete: finished.complete,
            extra,
        }
    }
}

/// Runs `experiment` afresh without checkpoints or observers and returns its summary.
pub fn run_and_summarize<E: Experiment>(
    experiment: &E,
    pool: &rayon::ThreadPool,
) -> Result<E::Summary> {
    let finished = run(experiment, pool, RunOptions::default(), Observers::new())?;
    experiment.summarize(&finished)
}

/// The accessors every experiment configuration with `learner` and `train` fields has.
macro_rules! learner_and_train_accessors {
    () => {
        fn learner(&self) -> &crate::learn::LearnerConfig {
            &self.learner
        }
        fn learner_mut(&mut self) -> &mut crate::learn::LearnerConfig {
            &mut self.learner
        }
        fn train(&self) -> &crate::train::TrainConfig {
            &self.train
        }
        fn train_mut(&mut self) -> &mut crate::train::TrainConfig {
            &mut self.train
        }
    };
}
pub(crate) use learner_and_train_accessors;
