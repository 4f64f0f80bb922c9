//! The one learning loop: every task, every learner.
//!
//! Per update u: evaluate the current mean policy (no exploration; the same evaluation streams
//! every update, so that the curve compares policies on equal terms), run a batch of exploring
//! rollouts in parallel, hand their trajectories to the learner, apply its step, tell the
//! observers. Rollout i of update u draws from `stream(seed, Rollout, [u, i])`, evaluation k from
//! `stream(seed, Evaluation, [k])`; results are collected in index order, so they are
//! bit-identical for any number of threads. "Episodes" counts exploring rollouts only.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::{Diagnostics, Learner};
use crate::policy::Policy;
use crate::rng::{Purpose, stream};
use crate::rollout::{Rollout, Trajectory, run_episode};
use crate::tasks::Task;

/// How long and how wide a learning run is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Policy updates. Default 50.
    pub updates: usize,
    /// Exploring rollouts per update. Default 20.
    pub rollouts: usize,
    /// Master seed. Default 1.
    pub seed: u64,
    /// Mean-policy rollouts per evaluation (0: none). Default 1.
    pub evaluation_rollouts: usize,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            updates: 50,
            rollouts: 20,
            seed: 1,
            evaluation_rollouts: 1,
        }
    }
}

impl TrainConfig {
    /// Checks the fields against the learner's needs for dim θ = `dim`.
    pub fn validate(&self, learner: &dyn Learner, dim: usize) -> Result<()> {
        if self.updates == 0 {
            return Err(Error::invalid("updates", "must be at least 1"));
        }
        if self.rollouts == 0 {
            return Err(Error::invalid("rollouts", "must be at least 1"));
        }
        let min = learner.min_batch(dim);
        if self.rollouts < min {
            return Err(Error::invalid(
                "rollouts",
                format!(
                    "{} needs at least {min} rollouts per update for dim θ = {dim}, got {}",
                    learner.name(),
                    self.rollouts
                ),
            ));
        }
        Ok(())
    }
}

/// One point of the learning curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Updates applied before this point (0: the initial policy).
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// Simulated steps of exploring rollouts so far (the experience learned from).
    pub steps: usize,
    /// Mean discounted return of the mean policy's evaluation rollouts (NaN without evaluation).
    #[serde(rename = "return", with = "crate::json::nan_as_null")]
    pub evaluation_return: f64,
    /// Mean discounted return of the update's exploring batch (NaN for the final point).
    #[serde(with = "crate::json::nan_as_null")]
    pub batch_return: f64,
    /// The learner's diagnostics of the update that follows this point (default for the final point).
    pub diagnostics: Diagnostics,
    /// Whether the actor moved at this update.
    pub applied: bool,
    /// θ of the evaluated policy, kept for policies of at most 20 parameters.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<f64>,
}

/// Largest dim θ whose parameters are kept in the curve.
const CURVE_PARAMETERS: usize = 20;

fn kept(policy: &Policy) -> Vec<f64> {
    if policy.dim() <= CURVE_PARAMETERS {
        policy.theta.clone()
    } else {
        Vec::new()
    }
}

/// What observers see after each update.
pub struct UpdateContext<'a, T: Task> {
    /// The task.
    pub task: &'a T,
    /// Index of the update just applied (0-based), or `updates` for the final evaluation.
    pub update: usize,
    /// The curve point recorded for the policy before this update.
    pub point: &'a CurvePoint,
    /// The policy evaluated at that point (before the update).
    pub evaluated: &'a Policy,
    /// Its evaluation rollouts.
    pub evaluation: &'a [Rollout<T::Outcome>],
    /// The exploring batch (empty for the final point).
    pub batch: &'a [Rollout<T::Outcome>],
    /// The policy after the update.
    pub policy: &'a Policy,
    /// The learner after the update (for checkpoints of its statistics).
    pub learner: &'a dyn Learner,
    /// The curve so far, this point included.
    pub curve: &'a [CurvePoint],
    /// Exploring episodes so far, this update's included.
    pub episodes: usize,
    /// Exploring steps so far, this update's included.
    pub steps: usize,
}

/// An observer of the learning loop (no-op defaults).
pub trait Observer<T: Task> {
    /// Called after every update, and once more for the final policy.
    fn on_update(&mut self, _context: &UpdateContext<'_, T>) -> Result<()> {
        Ok(())
    }
    /// Whether the run should stop after the current update.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// The state of a run that can be continued: the policy, the learner and the counters.
pub struct Run {
    /// The current policy.
    pub policy: Policy,
    /// The learner.
    pub learner: Box<dyn Learner>,
    /// Updates applied so far.
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// Simulated steps of exploring rollouts so far.
    pub steps: usize,
    /// The curve so far.
    pub curve: Vec<CurvePoint>,
}

/// Mean discounted return of rollouts (NaN for none).
pub fn mean_return<O>(rollouts: &[Rollout<O>], gamma: f64) -> f64 {
    if rollouts.is_empty() {
        return f64::NAN;
    }
    rollouts
        .iter()
        .map(|r| r.trajectory.discounted_return(gamma))
        .sum::<f64>()
        / rollouts.len() as f64
}

/// Names a family of random streams: `(seed, purpose, [prefix.., i])` for rollout i.
#[derive(Clone, Copy, Debug)]
pub struct Streams<'a> {
    /// Master seed.
    pub seed: u64,
    /// What the streams are for.
    pub purpose: Purpose,
    /// Indices before the rollout's own (e.g. the update).
    pub prefix: &'a [u64],
}

/// Runs `count` rollouts of `task` under `policy` in parallel on `pool`, rollout i drawing from
/// its stream in `streams`; `noise` false acts with the mean policy.
pub fn rollouts<T: Task>(
    task: &T,
    policy: &Policy,
    pool: &rayon::ThreadPool,
    streams: Streams<'_>,
    count: usize,
    noise: bool,
) -> Result<Vec<Rollout<T::Outcome>>> {
    pool.install(|| {
        (0..count)
            .into_par_iter()
            .map(|i| {
                let mut indices = streams.prefix.to_vec();
                indices.push(i as u64);
                let mut rng = stream(streams.seed, streams.purpose, &indices);
                run_episode(task, policy, &mut rng, noise)
            })
            .collect()
    })
}

impl Run {
    /// A fresh run.
    pub fn new(policy: Policy, learner: Box<dyn Learner>) -> Self {
        Self {
            policy,
            learner,
            update: 0,
            episodes: 0,
            steps: 0,
            curve: Vec::new(),
        }
    }

    fn evaluate<T: Task>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<Rollout<T::Outcome>>> {
        let evaluation = rollouts(
            task,
            &self.policy,
            pool,
            Streams {
                seed: config.seed,
                purpose: Purpose::Evaluation,
                prefix: &[],
            },
            config.evaluation_rollouts,
            false,
        )?;
        Ok(evaluation)
    }

    /// Tells the observers about the last curve point.
    fn notify<T: Task>(
        &self,
        task: &T,
        observers: &mut [&mut dyn Observer<T>],
        evaluated: &Policy,
        evaluation: &[Rollout<T::Outcome>],
        batch: &[Rollout<T::Outcome>],
    ) -> Result<()> {
        let Some(point) = self.curve.last() else {
            return Ok(());
        };
        let context = UpdateContext {
            task,
            update: point.update,
            point,
            evaluated,
            evaluation,
            batch,
            policy: &self.policy,
            learner: self.learner.as_ref(),
            curve: &self.curve,
            episodes: self.episodes,
            steps: self.steps,
        };
        for o in observers.iter_mut() {
            o.on_update(&context)?;
        }
        Ok(())
    }

    /// Runs updates until `config.updates` are done or an observer asks to stop; then evaluates
    /// the final policy (when all updates are done). Returns whether the run is complete.
    pub fn train<T: Task>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer<T>],
    ) -> Result<bool> {
        config.validate(self.learner.as_ref(), self.policy.dim())?;
        let gamma = task.discount();
        while self.update < config.updates {
            let evaluation = self.evaluate(task, config, pool)?;
            let batch = rollouts(
                task,
                &self.policy,
                pool,
                Streams {
                    seed: config.seed,
                    purpose: Purpose::Rollout,
                    prefix: &[self.update as u64],
                },
                config.rollouts,
                true,
            )?;
            let batch_steps: usize = batch.iter().map(|r| r.trajectory.len()).sum();
            self.episodes += batch.len();
            self.steps += batch_steps;
            let trajectories: Vec<&Trajectory> = batch.iter().map(|r| &r.trajectory).collect();
            let update = self.learner.update(&trajectories, gamma)?;
            let evaluated = self.policy.clone();
            if let Some(step) = &update.step {
                self.policy.apply(step)?;
            }
            self.curve.push(CurvePoint {
                update: self.update,
                episodes: self.episodes - batch.len(),
                steps: self.steps - batch_steps,
                evaluation_return: mean_return(&evaluation, gamma),
                batch_return: mean_return(&batch, gamma),
                diagnostics: update.diagnostics,
                applied: update.step.is_some(),
                parameters: kept(&evaluated),
            });
            self.update += 1;
            self.notify(task, observers, &evaluated, &evaluation, &batch)?;
            if observers.iter().any(|o| o.stop_requested()) && self.update < config.updates {
                return Ok(false);
            }
        }
        if self.curve.last().is_none_or(|p| p.update < self.update) {
            let evaluation = self.evaluate(task, config, pool)?;
            self.curve.push(CurvePoint {
                update: self.update,
                episodes: self.episodes,
                steps: self.steps,
                evaluation_return: mean_return(&evaluation, gamma),
                batch_return: f64::NAN,
                diagnostics: Diagnostics::default(),
                applied: false,
                parameters: kept(&self.policy),
            });
            self.notify(task, observers, &self.policy, &evaluation, &[])?;
        }
        Ok(true)
    }
}

/// A thread pool of `threads` workers (0: one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::invalid("threads", e.to_string()))
}
