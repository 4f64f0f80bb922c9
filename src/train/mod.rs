//! The one learning loop: every task, every learner.
//!
//! Per update u: evaluate the current mean policy (no exploration; the same evaluation streams
//! every update, so that the curve compares policies on equal terms), run a batch of exploring
//! rollouts in parallel, hand their trajectories to the learner, apply its step, tell the
//! observers. Rollout i of update u draws from `stream(seed, Rollout, [u, i])`, evaluation k from
//! `stream(seed, Evaluation, [k])`; results are collected in index order, so they are
//! bit-identical for any number of threads. "Episodes" counts exploring rollouts only.
//!
//! The loop owns the run's lifecycle: observers hear [`Observer::on_start`] once (fresh or
//! resumed), [`Observer::on_update`] after every update and [`Observer::on_finish`] once, with the
//! final evaluation when the run completed. The state between updates is a [`Run`], whose
//! [`RunState`] serialises exactly, so any run can be checkpointed and resumed bit-identically.

mod observer;
mod stop;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, Within, check_range};
use crate::learn::{Diagnostics, Learner, LearnerState, Update};
use crate::policy::Policy;
use crate::rng::{Purpose, stream};
use crate::rollout::{Rollout, Task, TaskStats, Trajectory, run_episode_in};

pub use observer::{FinishContext, Observer, Observers, StartContext, UpdateContext};
pub use stop::StopRequest;

/// How long and how wide a learning run is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Exploring episodes to run, rounded up to whole updates of [`Self::rollouts`]. Default 1000.
    pub episodes: usize,
    /// Exploring rollouts per update (the batch). Default 20.
    pub rollouts: usize,
    /// Master seed. Default 1.
    pub seed: u64,
    /// Mean-policy rollouts per evaluation (0: none). Default 1.
    pub evaluation_rollouts: usize,
    /// Step halving: when the mean policy evaluates worse than the best policy so far, the run
    /// returns to that policy and halves the steps that follow (doubling them again, up to the
    /// learner's own, after each improvement). For deterministic evaluations (the swing), where
    /// a worse evaluation is a worse policy; gradient learners only. Default false.
    pub step_halving: bool,
    /// Under step halving, also scale the exploration's σ by this factor (in (0, 1)) at each
    /// rejection, and have the learner drop what it carries (rows taken at the rejected policies
    /// and at the old σ): exploration that narrows where exploring swings fall off a cliff
    /// beside the best policy (the baseball task's tee). Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exploration_backoff: Option<f64>,
    /// Line search along each step (needs step halving): the mean policy is evaluated at the
    /// step times each of these factors, in parallel, and the run moves to the best of them if
    /// it beats the best policy so far, else stays (a rejection: the learner drops its rows, so
    /// that the next step is estimated from new swings at the policy held). Its evaluation swings count as
    /// episodes, and the run starts no update once its swings reach [`Self::episodes`] (the last
    /// update may pass it by its batch and search). Default none (the
    /// step is applied whole and judged at the next update).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub line_search: Vec<f64>,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            episodes: 1000,
            rollouts: 20,
            seed: 1,
            evaluation_rollouts: 1,
            step_halving: false,
            exploration_backoff: None,
            line_search: Vec::new(),
        }
    }
}

/// The smallest factor step halving cuts a learner's steps to: 1/16, so that after a run of
/// rejections fresh estimates still move the policy measurably.
pub const MIN_STEP_SCALE: f64 = 1.0 / 16.0;

/// Largest number of exploring episodes a run may ask for.
pub const MAX_EPISODES: usize = 100_000_000;

impl TrainConfig {
    /// Updates the run takes: ⌈episodes / rollouts⌉.
    pub fn updates(&self) -> usize {
        self.episodes.div_ceil(self.rollouts.max(1))
    }

    /// Checks the fields, and step halving against `learner`, naming the bad field relative to
    /// the run's configuration (`rollouts`).
    pub fn validate(&self, learner: &dyn Learner) -> Result<()> {
        check_range("episodes", self.episodes as f64, 1.0, MAX_EPISODES as f64)?;
        check_range("rollouts", self.rollouts as f64, 1.0, MAX_EPISODES as f64)?;
        check_range(
            "evaluation_rollouts",
            self.evaluation_rollouts as f64,
            0.0,
            100_000.0,
        )?;
        if self.step_halving && self.evaluation_rollouts == 0 {
            return Err(Error::invalid(
                "step_halving",
                "needs evaluation rollouts to compare policies",
            ));
        }
        if let Some(factor) = self.exploration_backoff {
            check_range("exploration_backoff", factor, 1e-3, 0.999)?;
            if !self.step_halving {
                return Err(Error::invalid(
                    "exploration_backoff",
                    "acts on step halving's rejections: turn step_halving on",
                ));
            }
        }
        if !self.line_search.is_empty() {
            if !self.step_halving {
                return Err(Error::invalid(
                    "line_search",
                    "judges steps against the best policy: turn step_halving on",
                ));
            }
            if self.line_search.len() > 64 {
                return Err(Error::invalid("line_search", "at most 64 factors"));
            }
            for &factor in &self.line_search {
                check_range("line_search", factor, 1e-6, 1e6)?;
            }
        }
        if self.step_halving && !learner.takes_steps() {
            return Err(Error::invalid(
                "step_halving",
                format!(
                    "{} moves its own search distribution; step halving is for gradient learners",
                    learner.name()
                ),
            ));
        }
        Ok(())
    }

    /// Checks that an update's rollouts are enough for `learner` at dim θ = `dim` (known once
    /// the task is built).
    pub fn check_batch(&self, learner: &dyn Learner, dim: usize) -> Result<()> {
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
#[serde(bound = "S: TaskStats")]
pub struct CurvePoint<S> {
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
    /// Under step halving, the return of a policy that evaluated worse than the best and was
    /// rejected for it (the point's own return is then the best policy's, which the run went
    /// back to).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejected_return: Option<f64>,
    /// θ of the evaluated policy, kept for policies of at most 20 parameters.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<f64>,
    /// What the task records of this update's outcomes.
    #[serde(default, skip_serializing_if = "TaskStats::is_empty")]
    pub stats: S,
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

/// A run between updates: the policy, the learner and the counters.
pub struct Run<S> {
    /// The current policy.
    pub policy: Policy,
    /// The learner, with the statistics it carries between updates.
    pub learner: Box<dyn Learner>,
    /// Updates applied so far; also the random-stream position (update u's rollouts draw from
    /// `(seed, Rollout, [u, i])`).
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// Simulated steps of exploring rollouts so far.
    pub steps: usize,
    /// The curve so far.
    pub curve: Vec<CurvePoint<S>>,
    /// The best evaluated policy so far and its mean return.
    pub best: Option<(Policy, f64)>,
    /// The factor on the learner's steps (1 unless step halving cut it).
    pub step_scale: f64,
}

/// The evaluation of the policy a run holds after step halving's decision, and the return of a
/// policy it rejected.
type Decision<O> = (Vec<Rollout<O>>, Option<f64>);

/// A [`Run`] as data: what a checkpoint holds, enough to continue the run bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound = "S: TaskStats")]
pub struct RunState<S> {
    /// The policy after `update` updates.
    pub policy: Policy,
    /// The learner's statistics ([`Learner::state`]).
    pub learner: LearnerState,
    /// Updates applied.
    pub update: usize,
    /// Exploring episodes so far.
    pub episodes: usize,
    /// Exploring steps so far.
    pub steps: usize,
    /// The curve so far: one point per update applied.
    pub curve: Vec<CurvePoint<S>>,
    /// The best evaluated policy so far and its mean return.
    #[serde(default)]
    pub best: Option<(Policy, f64)>,
    /// The factor on the learner's steps.
    #[serde(default = "unit")]
    pub step_scale: f64,
}

fn unit() -> f64 {
    1.0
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
            // Each worker's episodes run in one state, reset in place (the same bits as new).
            .map_init(
                || None,
                |slot, i| {
                    let mut indices = streams.prefix.to_vec();
                    indices.push(i as u64);
                    let mut rng = stream(streams.seed, streams.purpose, &indices);
                    run_episode_in(task, policy, &mut rng, noise, slot)
                },
            )
            .collect()
    })
}

fn stats_of<T: Task>(
    task: &T,
    evaluation: &[Rollout<T::Outcome>],
    batch: &[Rollout<T::Outcome>],
) -> T::Stats {
    let e: Vec<&T::Outcome> = evaluation.iter().map(|r| &r.outcome).collect();
    let b: Vec<&T::Outcome> = batch.iter().map(|r| &r.outcome).collect();
    task.stats(&e, &b)
}

impl<S: TaskStats> Run<S> {
    /// A fresh run.
    pub fn new(policy: Policy, learner: Box<dyn Learner>) -> Self {
        Self {
            policy,
            learner,
            update: 0,
            episodes: 0,
            steps: 0,
            curve: Vec::new(),
            best: None,
            step_scale: 1.0,
        }
    }

    /// Continues the run saved as `state` with `learner` (configured as when it was saved).
    pub fn resume(state: RunState<S>, mut learner: Box<dyn Learner>) -> Result<Self> {
        if state.curve.len() != state.update {
            return Err(Error::invalid(
                "checkpoint",
                format!(
                    "holds {} curve points for {} updates",
                    state.curve.len(),
                    state.update
                ),
            ));
        }
        learner.restore(state.learner)?;
        Ok(Self {
            policy: state.policy,
            learner,
            update: state.update,
            episodes: state.episodes,
            steps: state.steps,
            curve: state.curve,
            best: state.best,
            step_scale: state.step_scale,
        })
    }

    /// The run as data, for a checkpoint.
    pub fn state(&self) -> Result<RunState<S>> {
        Ok(RunState {
            policy: self.policy.clone(),
            learner: self.learner.state(),
            update: self.update,
            episodes: self.episodes,
            steps: self.steps,
            curve: self.curve.clone(),
            best: self.best.clone(),
            step_scale: self.step_scale,
        })
    }

    fn evaluate<T: Task<Stats = S>>(
        &self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<Rollout<T::Outcome>>> {
        rollouts(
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
        )
    }

    /// Evaluates the current policy and, under step halving, decides on it: a policy worse than
    /// the best so far is dropped for the best (re-evaluated) and the step scale halved; a better
    /// one becomes the best and the scale doubles (up to 1). Returns the evaluation of the policy
    /// the run holds and the return of a rejected one.
    fn evaluate_and_decide<T: Task<Stats = S>>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
    ) -> Result<Decision<T::Outcome>> {
        let gamma = task.discount();
        let evaluation = self.evaluate(task, config, pool)?;
        let r = mean_return(&evaluation, gamma);
        match &self.best {
            Some((best, best_r)) if config.step_halving && (r.is_nan() || r < *best_r) => {
                self.policy = best.clone();
                self.back_off(config);
                self.step_scale = (self.step_scale * 0.5).max(MIN_STEP_SCALE);
                Ok((self.evaluate(task, config, pool)?, Some(r)))
            }
            Some((_, best_r)) if r.is_nan() || r <= *best_r => Ok((evaluation, None)),
            _ => {
                if self.best.is_some() && config.step_halving {
                    self.step_scale = (self.step_scale * 2.0).min(1.0);
                }
                if r.is_finite() {
                    self.best = Some((self.policy.clone(), r));
                }
                Ok((evaluation, None))
            }
        }
    }

    /// Runs updates until `config.updates()` are done or an observer asks to stop, then evaluates
    /// the final policy (when all updates are done) and tells the observers that the run
    /// finished. Returns whether the run is complete.
    pub fn train<T: Task<Stats = S>>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
        observers: &mut Observers<'_, T>,
    ) -> Result<bool> {
        config.validate(self.learner.as_ref()).within("train")?;
        config
            .check_batch(self.learner.as_ref(), self.policy.dim())
            .within("train")?;
        self.learner.start(&self.policy)?;
        let gamma = task.discount();
        let updates = config.updates();
        observers.start(&StartContext {
            task,
            config,
            run: self,
        })?;
        while !self.is_done(config, updates) {
            let (evaluation, rejected_return) = self.evaluate_and_decide(task, config, pool)?;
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
            let evaluated = self.policy.clone();
            let (update, searched, searched_rejection) = if config.line_search.is_empty() {
                (self.learn_from(&batch, gamma)?, 0, None)
            } else {
                let r0 = mean_return(&evaluation, gamma);
                self.learn_by_line_search(task, config, pool, &batch, r0)?
            };
            self.curve.push(CurvePoint {
                update: self.update,
                episodes: self.episodes,
                steps: self.steps,
                evaluation_return: mean_return(&evaluation, gamma),
                batch_return: mean_return(&batch, gamma),
                diagnostics: update.diagnostics,
                applied: update.step.is_some(),
                rejected_return: rejected_return.or(searched_rejection),
                parameters: kept(&evaluated),
                stats: stats_of(task, &evaluation, &batch),
            });
            self.episodes += batch.len() + searched;
            self.steps += batch.iter().map(|r| r.trajectory.len()).sum::<usize>();
            self.update += 1;
            observers.update(&UpdateContext {
                task,
                config,
                evaluated: &evaluated,
                evaluation: &evaluation,
                batch: &batch,
                run: self,
            })?;
            if observers.stop_requested() && !self.is_done(config, updates) {
                observers.finish(&FinishContext {
                    task,
                    config,
                    run: self,
                    complete: false,
                    final_point: None,
                    evaluation: &[],
                })?;
                return Ok(false);
            }
        }
        self.finish(task, config, pool, observers)?;
        Ok(true)
    }

    /// Whether the run has taken its `updates` updates or, under a line search, spent its
    /// budget of `config.episodes` swings (exploring and searched).
    fn is_done(&self, config: &TrainConfig, updates: usize) -> bool {
        self.update >= updates
            || (!config.line_search.is_empty() && self.episodes >= config.episodes)
    }

    /// After a rejection, under [`TrainConfig::exploration_backoff`]: narrows the exploration of
    /// the policy held and of the best, and has the learner drop what it carries.
    fn back_off(&mut self, config: &TrainConfig) {
        if let Some(factor) = config.exploration_backoff {
            self.policy.scale_exploration(factor);
            if let Some((best, _)) = self.best.as_mut() {
                best.scale_exploration(factor);
            }
            self.learner.rejected();
        }
    }

    /// The learner's update from `batch`, its new exploration (if any) set on the policy, its
    /// step not yet applied.
    fn digest<O>(&mut self, batch: &[Rollout<O>], gamma: f64) -> Result<Update> {
        let trajectories: Vec<&Trajectory> = batch.iter().map(|r| &r.trajectory).collect();
        let update = self.learner.update(&trajectories, gamma)?;
        if let Some(sigma) = update.exploration.clone() {
            self.policy.set_parameter_sigma(sigma)?;
        }
        Ok(update)
    }

    /// The learner's update from `batch`, applied to the policy: its step (scaled by step
    /// halving) and its new exploration, if any.
    fn learn_from<O>(&mut self, batch: &[Rollout<O>], gamma: f64) -> Result<Update> {
        let update = self.digest(batch, gamma)?;
        if let Some(step) = &update.step {
            if self.step_scale == 1.0 {
                self.policy.apply(step)?;
            } else {
                self.policy.apply(&(step * self.step_scale))?;
            }
        }
        Ok(update)
    }

    /// The learner's update from `batch`, its step searched along (see
    /// [`TrainConfig::line_search`]) from the policy held, whose mean return is `r0`: the run
    /// moves to the best factor's policy if it beats both `r0` and the best so far, else stays
    /// and, under [`TrainConfig::exploration_backoff`], narrows its exploration and has the
    /// learner drop its rows. Returns the update, the evaluation swings run and, when the run
    /// stayed, the best factor's return.
    fn learn_by_line_search<T: Task<Stats = S>>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
        batch: &[Rollout<T::Outcome>],
        r0: f64,
    ) -> Result<(Update, usize, Option<f64>)> {
        let gamma = task.discount();
        let update = self.digest(batch, gamma)?;
        let Some(step) = &update.step else {
            return Ok((update, 0, None));
        };
        let mut candidates = Vec::with_capacity(config.line_search.len());
        for &factor in &config.line_search {
            let mut candidate = self.policy.clone();
            candidate.apply(&(step * factor))?;
            candidates.push(candidate);
        }
        // Every candidate's evaluations at once (step halving guarantees at least one each),
        // candidate k's i-th on evaluation stream i, as the loop's own evaluations.
        let per = config.evaluation_rollouts;
        let evaluations = pool.install(|| {
            (0..candidates.len() * per)
                .into_par_iter()
                .map_init(
                    || None,
                    |slot, k| {
                        let mut rng = stream(config.seed, Purpose::Evaluation, &[(k % per) as u64]);
                        run_episode_in(task, &candidates[k / per], &mut rng, false, slot)
                    },
                )
                .collect::<Result<Vec<_>>>()
        })?;
        let means: Vec<f64> = evaluations
            .chunks(per)
            .map(|c| mean_return(c, gamma))
            .collect();
        let best_so_far = self.best.as_ref().map_or(r0, |(_, r)| r.max(r0));
        let winner = means
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_finite())
            .max_by(|a, b| a.1.total_cmp(b.1));
        let rejected = match winner {
            Some((k, &r)) if r > best_so_far => {
                self.policy = candidates[k].clone();
                None
            }
            _ => {
                // The rows' estimate proposed a step no factor made better: the next is
                // estimated afresh at the policy held (a narrowed σ, if any, as well).
                self.back_off(config);
                self.learner.rejected();
                Some(winner.map_or(f64::NAN, |(_, &r)| r))
            }
        };
        Ok((update, candidates.len() * per, rejected))
    }

    /// Evaluates the final policy (deciding on the last step), tells the observers that the run
    /// finished complete, and adds the final point to the curve.
    fn finish<T: Task<Stats = S>>(
        &mut self,
        task: &T,
        config: &TrainConfig,
        pool: &rayon::ThreadPool,
        observers: &mut Observers<'_, T>,
    ) -> Result<()> {
        let gamma = task.discount();
        let (evaluation, rejected_return) = self.evaluate_and_decide(task, config, pool)?;
        let final_point = CurvePoint {
            update: self.update,
            episodes: self.episodes,
            steps: self.steps,
            evaluation_return: mean_return(&evaluation, gamma),
            batch_return: f64::NAN,
            diagnostics: Diagnostics::default(),
            applied: false,
            rejected_return,
            parameters: kept(&self.policy),
            stats: stats_of(task, &evaluation, &[]),
        };
        observers.finish(&FinishContext {
            task,
            config,
            run: self,
            complete: true,
            final_point: Some(&final_point),
            evaluation: &evaluation,
        })?;
        self.curve.push(final_point);
        Ok(())
    }
}

/// A thread pool of `threads` workers (0: one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::environment(format!("a pool of {threads} threads"), e))
}
