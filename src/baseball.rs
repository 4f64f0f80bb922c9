//! The headline job: learn the T-ball swing with episodic NAC (or a vanilla gradient), starting
//! from the imitation-initialised primitive; save the learned policy so that `swing --policy`
//! replays it exactly.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::dmp::{Dmp, DmpConfig};
use crate::error::{Error, Result, check_range};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::record::write_json_atomically;
use crate::rng::{Purpose, stream};
use crate::rollout::run_episode;
use crate::swing::{SwingConfig, SwingResult, SwingSetup};
use crate::tasks::baseball::Baseball;
use crate::train::{Observer, Run, TrainConfig, UpdateContext};

/// Where the exploration noise enters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ExplorationKind {
    /// Gaussian noise on the weights, drawn once per swing.
    Parameter,
    /// Gaussian noise on the forcing term every control period (the paper's).
    Action,
}

/// A baseball learning run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaseballConfig {
    /// The swing: scene, controller, primitive, demonstration, effort cost.
    pub swing: SwingConfig,
    /// Where exploration enters. Default action: with isotropic parameter noise the Fisher matrix
    /// is I/σ², so the natural gradient is the vanilla one, while per-step action noise gives eNAC
    /// the primitive's phase-dependent Fisher matrix (32.6 m against 21.0 m after 3000 episodes,
    /// README).
    pub exploration: ExplorationKind,
    /// Exploration σ: on each weight (parameter) or on each forcing value (action), in the
    /// forcing term's units (rad). Default 100 for action, 15 for parameter exploration.
    pub sigma: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run.
    pub train: TrainConfig,
    /// Record the mean policy's swing every this many updates (and always the first and the
    /// last). Default 5.
    pub record_every: usize,
}

impl Default for BaseballConfig {
    fn default() -> Self {
        Self::defaults_for(Algorithm::Enac, ExplorationKind::Action)
    }
}

impl BaseballConfig {
    /// Defaults tuned for `algorithm` and `exploration`.
    pub fn defaults_for(algorithm: Algorithm, exploration: ExplorationKind) -> Self {
        // A fixed step length in the Fisher metric for every algorithm, so that they differ only
        // in direction: ε = 1 with action noise, 2 with parameter noise (best of 0.5, 1, 2).
        let step = StepRule::Normalized {
            epsilon: match exploration {
                ExplorationKind::Action => 1.0,
                ExplorationKind::Parameter => 2.0,
            },
        };
        Self {
            swing: SwingConfig::default(),
            exploration,
            sigma: match exploration {
                ExplorationKind::Parameter => 15.0,
                ExplorationKind::Action => 100.0,
            },
            learner: LearnerConfig {
                algorithm,
                step,
                ..LearnerConfig::default()
            },
            train: TrainConfig {
                updates: 30,
                rollouts: 100,
                seed: 1,
                evaluation_rollouts: 1,
            },
            record_every: 5,
        }
    }

    /// Checks what the parts do not check themselves.
    pub fn validate(&self) -> Result<()> {
        self.swing.validate()?;
        self.learner.validate()?;
        check_range("sigma", self.sigma, 1e-9, 1e6)?;
        if self.learner.algorithm == Algorithm::Lstdq {
            return Err(Error::invalid(
                "learner.algorithm",
                "lstdq needs critic features the baseball task does not have; use enac, gpomdp or reinforce",
            ));
        }
        if self.record_every == 0 {
            return Err(Error::invalid("record_every", "must be at least 1"));
        }
        Ok(())
    }

    /// The initial policy for the primitive `dmp`: its imitation weights and the exploration.
    pub fn initial_policy(&self, dmp: &Dmp) -> Result<Policy> {
        let gains: Vec<f64> = (0..dmp.dof())
            .flat_map(|j| (0..dmp.basis.len()).map(move |i| (j, i)))
            .map(|(j, i)| dmp.weights[(j, i)])
            .collect();
        let exploration = match self.exploration {
            ExplorationKind::Parameter => Exploration::Parameter {
                sigma: vec![self.sigma],
            },
            ExplorationKind::Action => Exploration::Action {
                sigma: Sigma::Fixed { sigma: self.sigma },
            },
        };
        Policy::new(dmp.dof(), dmp.basis.len(), gains, exploration, 0.0)
    }
}

/// The primitive's fixed part, as saved with a policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveFile {
    /// Constants.
    pub config: DmpConfig,
    /// Duration τ (s).
    pub tau: f64,
    /// Start per joint (rad).
    pub start: Vec<f64>,
    /// Goal per joint (rad).
    pub goal: Vec<f64>,
}

/// A learned swing policy on disk: everything `swing --policy` needs to replay it exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyFile {
    /// Always `nac-sim policy`.
    pub format: String,
    /// File format version (1).
    pub version: u32,
    /// The robot's actuated joints, in order.
    pub joint_names: Vec<String>,
    /// The swing configuration it was learned in (scene, controller, demonstration, effort cost).
    pub swing: SwingConfig,
    /// The primitive's start, goal, duration and constants.
    pub primitive: PrimitiveFile,
    /// The policy: θ (the weights, joints × basis, row-major) and its exploration.
    pub policy: Policy,
    /// Updates it took, and exploring episodes.
    pub update: usize,
    /// Exploring episodes it took.
    pub episodes: usize,
    /// Its mean swing's flight distance when saved (m).
    pub flight_distance_m: f64,
}

const POLICY_FORMAT: &str = "nac-sim policy";

impl PolicyFile {
    /// Writes the file atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        write_json_atomically(path, self)
    }

    /// Reads and checks a policy file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let bad = |message: String| Error::Json {
            path: path.to_path_buf(),
            message,
        };
        let file: PolicyFile = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
        if file.format != POLICY_FORMAT || file.version != 1 {
            return Err(bad(format!(
                "is not a nac-sim policy file of version 1 (format '{}', version {})",
                file.format, file.version
            )));
        }
        let p = &file.primitive;
        let dof = file.joint_names.len();
        if p.start.len() != dof || p.goal.len() != dof {
            return Err(bad(format!("its primitive does not have {dof} joints")));
        }
        let expected = dof * p.config.basis_count;
        if file.policy.action_dim != dof
            || file.policy.feature_dim != p.config.basis_count
            || file.policy.gain_dim() != expected
            || file.policy.theta.len() < expected
        {
            return Err(bad(format!(
                "its policy has {} parameters for {} × {} but the primitive needs {dof} joints × {} basis functions = {expected}",
                file.policy.theta.len(),
                file.policy.action_dim,
                file.policy.feature_dim,
                p.config.basis_count
            )));
        }
        if !file.policy.theta.iter().all(|v| v.is_finite()) {
            return Err(bad("its parameters are not all finite".into()));
        }
        Ok(file)
    }

    /// The primitive with the policy's mean weights.
    pub fn primitive(&self) -> Result<Dmp> {
        let p = &self.primitive;
        let mut dmp = Dmp::new(p.config.clone(), p.tau, p.start.clone(), p.goal.clone())?;
        dmp.weights = weights_of(&self.policy);
        Ok(dmp)
    }
}

/// The policy's mean gains as a joints × basis matrix.
pub fn weights_of(policy: &Policy) -> DMatrix<f64> {
    DMatrix::from_row_slice(policy.action_dim, policy.feature_dim, policy.gains())
}

/// One point of the baseball learning curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseballPoint {
    /// Updates applied.
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// The mean policy's flight distance (m).
    pub distance_m: f64,
    /// The mean policy's return (distance minus effort cost).
    #[serde(rename = "return")]
    pub ret: f64,
    /// Whether the mean swing hit the ball, and fair.
    pub contact: bool,
    /// Whether it landed fair.
    pub fair: bool,
    /// Exit speed (m/s) and launch angle (deg) of the mean swing.
    pub exit_speed_mps: f64,
    /// Launch angle (deg).
    pub launch_angle_deg: f64,
    /// Mean flight distance of the update's exploring swings (m); null for the final point.
    #[serde(with = "crate::json::nan_as_null")]
    pub batch_distance_m: f64,
    /// Exploring swings of the update that missed the ball.
    pub batch_misses: usize,
    /// Exploring swings of the update whose simulation diverged (scored as misses).
    #[serde(default)]
    pub batch_diverged: usize,
    /// ‖Δθ‖ of the update.
    pub step_norm: f64,
    /// ‖w‖ (or ‖g‖) of the update.
    pub gradient_norm: f64,
    /// Convergence angle (deg), if known.
    pub angle_deg: Option<f64>,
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
    /// Worker threads.
    pub threads: usize,
    /// Where exploration entered.
    pub exploration: ExplorationKind,
    /// Exploration σ.
    pub sigma: f64,
    /// Updates applied.
    pub updates: usize,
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
    /// Best mean-policy flight distance of the run (m), and at which update.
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
    /// The learning curve.
    pub curve: Vec<BaseballPoint>,
}

impl BaseballSummary {
    /// The same summary without the wall time (for comparing runs).
    pub fn without_wall_time(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            o.remove("wall_s");
            o.remove("threads");
        }
        v
    }
}

/// A run's state after an update, as saved in its run folder: enough to continue it exactly.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// Always `nac-sim checkpoint`.
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// The effective configuration of the run.
    pub config: BaseballConfig,
    /// Rerun recording id shared by all parts of the run.
    pub recording_id: String,
    /// The policy after `update` updates.
    pub policy: Policy,
    /// The learner's statistics.
    pub learner: serde_json::Value,
    /// Updates applied; also the random-stream position: update u's rollouts draw from the
    /// streams (seed, rollout, [u, i]).
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// Exploring steps so far.
    pub steps: usize,
    /// The learning loop's curve so far.
    pub curve: Vec<crate::train::CurvePoint>,
    /// The baseball curve so far.
    pub baseball_curve: Vec<BaseballPoint>,
    /// Wall time spent so far (s).
    pub wall_s: f64,
}

const CHECKPOINT_FORMAT: &str = "nac-sim checkpoint";

/// The checkpoint file of a run folder.
pub fn checkpoint_path(run_dir: &Path) -> std::path::PathBuf {
    run_dir.join("checkpoint.json")
}

impl Checkpoint {
    /// Reads the checkpoint of the run folder `run_dir`.
    pub fn load(run_dir: &Path) -> Result<Self> {
        let path = checkpoint_path(run_dir);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let bad = |message: String| Error::Json {
            path: path.clone(),
            message,
        };
        let c: Checkpoint = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
        if c.format != CHECKPOINT_FORMAT || c.version != 1 {
            return Err(bad("is not a nac-sim checkpoint of version 1".into()));
        }
        if c.curve.len() != c.update || c.baseball_curve.len() != c.update {
            return Err(bad(format!(
                "holds {} curve points for {} updates",
                c.curve.len(),
                c.update
            )));
        }
        c.config.validate()?;
        Ok(c)
    }
}

/// Collects the baseball curve and, with a run folder, checkpoints after every update.
struct Bookkeeper<'a> {
    points: Vec<BaseballPoint>,
    config: &'a BaseballConfig,
    run_dir: Option<&'a Path>,
    recording_id: &'a str,
    wall_before: f64,
    start: Instant,
    diverged: usize,
}

impl Observer<Baseball> for Bookkeeper<'_> {
    fn on_update(&mut self, c: &UpdateContext<'_, Baseball>) -> Result<()> {
        let Some(eval) = c.evaluation.first() else {
            return Ok(());
        };
        let o = &eval.outcome.outcome;
        let batch = c.batch;
        let n = batch.len() as f64;
        let diverged = batch.iter().filter(|r| r.outcome.outcome.diverged).count();
        self.diverged += diverged;
        self.points.push(BaseballPoint {
            update: c.point.update,
            episodes: c.point.episodes,
            distance_m: o.flight_distance_m,
            ret: c.point.evaluation_return,
            contact: o.contact,
            fair: o.fair,
            exit_speed_mps: o.exit_speed_mps,
            launch_angle_deg: o.launch_angle_deg,
            batch_distance_m: batch
                .iter()
                .map(|r| r.outcome.outcome.flight_distance_m)
                .sum::<f64>()
                / n,
            batch_misses: batch.iter().filter(|r| !r.outcome.outcome.contact).count(),
            batch_diverged: diverged,
            step_norm: c.point.diagnostics.step_norm,
            gradient_norm: c.point.diagnostics.gradient_norm,
            angle_deg: c.point.diagnostics.angle_deg,
        });
        if let Some(dir) = self.run_dir.filter(|_| !batch.is_empty()) {
            let checkpoint = Checkpoint {
                format: CHECKPOINT_FORMAT.into(),
                version: 1,
                config: self.config.clone(),
                recording_id: self.recording_id.to_string(),
                policy: c.policy.clone(),
                learner: c.learner.state(),
                update: c.update + 1,
                episodes: c.episodes,
                steps: c.steps,
                curve: c.curve.to_vec(),
                baseball_curve: self.points.clone(),
                wall_s: self.wall_before + self.start.elapsed().as_secs_f64(),
            };
            write_json_atomically(&checkpoint_path(dir), &checkpoint)?;
        }
        Ok(())
    }
}

/// How a learning run starts and where it keeps its checkpoints.
#[derive(Default)]
pub struct RunOptions {
    /// Run folder for checkpoints (none: no checkpoints).
    pub run_dir: Option<std::path::PathBuf>,
    /// Continue from this checkpoint instead of starting afresh.
    pub resume: Option<Checkpoint>,
    /// Rerun recording id of the run (kept across resumed parts).
    pub recording_id: String,
}

/// The outcome of a learning run.
pub struct Learned {
    /// The summary (complete, or the run so far when interrupted).
    pub summary: BaseballSummary,
    /// The policy file of the last policy.
    pub policy_file: PolicyFile,
}

/// Learns the swing configured by `config`, with `threads` workers on `pool`; `observers` see
/// every update (recording, progress, interrupts). An observer's stop request ends the run after
/// the current update, with `summary.complete` false.
pub fn learn(
    config: &BaseballConfig,
    setup: &Arc<SwingSetup>,
    pool: &rayon::ThreadPool,
    threads: usize,
    options: RunOptions,
    observers: &mut [&mut dyn Observer<Baseball>],
) -> Result<Learned> {
    config.validate()?;
    let task = Baseball::new(setup.clone(), false);
    let mut learner = config.learner.build()?;
    let (mut run, points, wall_before) = match options.resume {
        Some(c) => {
            learner.restore(c.learner)?;
            let mut run = Run::new(c.policy, learner);
            run.update = c.update;
            run.episodes = c.episodes;
            run.steps = c.steps;
            run.curve = c.curve;
            (run, c.baseball_curve, c.wall_s)
        }
        None => (
            Run::new(config.initial_policy(&setup.dmp)?, learner),
            Vec::new(),
            0.0,
        ),
    };
    if let Some(dir) = &options.run_dir {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let diverged = points.iter().map(|p| p.batch_diverged).sum();
    let mut books = Bookkeeper {
        points,
        config,
        run_dir: options.run_dir.as_deref(),
        recording_id: &options.recording_id,
        wall_before,
        start: Instant::now(),
        diverged,
    };
    let complete = {
        let mut all: Vec<&mut dyn Observer<Baseball>> = vec![&mut books];
        for o in observers.iter_mut() {
            all.push(&mut **o);
        }
        run.train(&task, &config.train, pool, &mut all)?
    };
    let wall_s = books.wall_before + books.start.elapsed().as_secs_f64();
    let points = books.points;
    let first = points.first().map_or(f64::NAN, |p| p.distance_m);
    let last = points.last().map_or(f64::NAN, |p| p.distance_m);
    let (best_update, best) = points
        .iter()
        .map(|p| (p.update, p.distance_m))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let summary = BaseballSummary {
        task: "baseball".into(),
        algorithm: config.learner.algorithm.name().into(),
        seed: config.train.seed,
        threads,
        exploration: config.exploration,
        sigma: config.sigma,
        updates: run.update,
        rollouts: config.train.rollouts,
        episodes: run.episodes,
        initial_distance_m: first,
        final_distance_m: last,
        best_distance_m: best,
        best_update,
        wall_s,
        complete,
        diverged_rollouts: books.diverged,
        curve: points,
    };
    let policy_file = PolicyFile {
        format: POLICY_FORMAT.into(),
        version: 1,
        joint_names: setup.joint_names.clone(),
        swing: setup.config.clone(),
        primitive: PrimitiveFile {
            config: setup.dmp.config.clone(),
            tau: setup.dmp.tau,
            start: setup.dmp.start.clone(),
            goal: setup.dmp.goal.clone(),
        },
        policy: run.policy.clone(),
        update: run.update,
        episodes: run.episodes,
        flight_distance_m: last,
    };
    Ok(Learned {
        summary,
        policy_file,
    })
}

/// Replays the mean swing of `policy` on `setup` exactly as the learner evaluated it, with its
/// trace recorded.
pub fn replay(setup: &Arc<SwingSetup>, policy: &Policy) -> Result<SwingResult> {
    let task = Baseball::new(setup.clone(), true);
    let mut rng = stream(0, Purpose::Evaluation, &[0]);
    Ok(run_episode(&task, policy, &mut rng, false)?.outcome)
}
