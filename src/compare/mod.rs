//! Comparing learners over many seeds: every (algorithm, seed) pair of a [`CompareSpec`] is one
//! learning run with the algorithm's tuned defaults and the same exploring-episode budget; the
//! runs are summarised per algorithm with medians and interquartile ranges ([`table`]).
//!
//! A comparison can be split into shards: shard K of N runs the pairs whose index is K − 1 modulo
//! N and writes one [`PairFile`] per pair; [`merge`] reads the shards back and gives exactly the
//! unsharded result, since every run is deterministic in its seed and the summary depends only
//! on the pairs' results, taken in the spec's order.

pub mod plot;
pub mod table;

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::experiment::baseball::BaseballExperiment;
use crate::experiment::cartpole::CartPoleExperiment;
use crate::experiment::toy::ToyExperiment;
use crate::experiment::{self, CheckpointTarget, Experiment, RunOptions};
use crate::files::{self, RunLock, VersionedFile};
use crate::learn::Algorithm;
use crate::train::{MAX_EPISODES, Observers, StopRequest, thread_pool};

pub use table::{AlgorithmRow, Band, CompareTable, summarize};

/// The tasks a comparison can run; every fact of a task (name, algorithms, score, default
/// length, how a run goes) is its experiment's (`with_experiment!`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum CompareTask {
    /// The T-ball swing ([`BaseballExperiment`]).
    Baseball,
    /// The paper's motor-primitive toy ([`ToyExperiment`]).
    Toy,
    /// The paper's cart-pole ([`CartPoleExperiment`]).
    Cartpole,
}

/// Evaluates `$body` with `$e` the experiment type of the [`CompareTask`] `$task`.
macro_rules! with_experiment {
    ($task:expr, $e:ident => $body:expr) => {
        match $task {
            CompareTask::Baseball => {
                type $e = BaseballExperiment;
                $body
            }
            CompareTask::Toy => {
                type $e = ToyExperiment;
                $body
            }
            CompareTask::Cartpole => {
                type $e = CartPoleExperiment;
                $body
            }
        }
    };
}

impl CompareTask {
    /// Its name on the command line: its experiment's.
    pub fn name(self) -> &'static str {
        with_experiment!(self, E => E::NAME)
    }

    /// The algorithms the task can run.
    pub fn algorithms(self) -> &'static [Algorithm] {
        with_experiment!(self, E => E::ALGORITHMS)
    }

    /// What the score is, with its unit.
    pub fn score_label(self) -> &'static str {
        with_experiment!(self, E => E::SCORE_LABEL)
    }

    /// Whether the score is a distance in metres (its experiment's `SCORE_IN_METRES`).
    pub fn score_in_metres(self) -> bool {
        with_experiment!(self, E => E::SCORE_IN_METRES)
    }

    /// The default length of a comparison of `algorithms` (exploring episodes): the longest of
    /// their default runs, so that each learner gets at least its own default budget.
    pub fn default_episodes(self, algorithms: &[Algorithm]) -> usize {
        with_experiment!(self, E => algorithms
            .iter()
            .map(|&a| E::defaults_for(a, &Default::default()).train().episodes)
            .max()
            .unwrap_or(0))
    }
}

/// What a comparison runs.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The task.
    pub task: CompareTask,
    /// The algorithms, in the table's order.
    pub algorithms: Vec<Algorithm>,
    /// The seeds, each run with every algorithm.
    pub seeds: Vec<u64>,
    /// Exploring episodes per run (rounded up to whole updates of the algorithm's batch).
    pub episodes: usize,
}

/// One (algorithm, seed) run of a comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pair {
    /// Its index in the spec's order (algorithm-major).
    pub index: usize,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// The seed.
    pub seed: u64,
}

impl CompareSpec {
    /// Checks the spec, naming the bad option.
    pub fn validate(&self) -> Result<()> {
        if self.algorithms.is_empty() {
            return Err(Error::invalid("algos", "names no algorithm"));
        }
        for a in &self.algorithms {
            if !self.task.algorithms().contains(a) {
                return Err(Error::invalid(
                    "algos",
                    format!(
                        "{} cannot run {} (one of {})",
                        self.task.name(),
                        a.name(),
                        self.task
                            .algorithms()
                            .iter()
                            .map(|a| a.name())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        let mut seen = self.algorithms.clone();
        seen.sort_by_key(|a| a.name());
        seen.dedup();
        if seen.len() != self.algorithms.len() {
            return Err(Error::invalid("algos", "names an algorithm twice"));
        }
        if self.seeds.is_empty() {
            return Err(Error::invalid("seeds", "must be at least 1"));
        }
        if self.episodes == 0 || self.episodes > MAX_EPISODES {
            return Err(Error::invalid(
                "episodes",
                format!("must be in [1, {MAX_EPISODES}]"),
            ));
        }
        Ok(())
    }

    /// The algorithms' names, comma-separated.
    pub fn algorithm_names(&self) -> String {
        Algorithm::names(&self.algorithms)
    }

    /// Every pair, algorithm-major.
    pub fn pairs(&self) -> Vec<Pair> {
        self.algorithms
            .iter()
            .flat_map(|&algorithm| self.seeds.iter().map(move |&seed| (algorithm, seed)))
            .enumerate()
            .map(|(index, (algorithm, seed))| Pair {
                index,
                algorithm,
                seed,
            })
            .collect()
    }

    /// The pairs of shard `k` of `n` (1-based): those whose index is k − 1 modulo n.
    pub fn shard(&self, k: usize, n: usize) -> Result<Vec<Pair>> {
        if n == 0 || k == 0 || k > n {
            return Err(Error::invalid("shard", format!("{k}/{n}: needs 1 ≤ K ≤ N")));
        }
        Ok(self
            .pairs()
            .into_iter()
            .filter(|p| p.index % n == k - 1)
            .collect())
    }
}

/// The learning curve of one pair: the mean policy's score after each update.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairFile {
    /// The comparison it belongs to.
    pub spec: CompareSpec,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// The seed.
    pub seed: u64,
    /// Exploring rollouts per update of the algorithm's defaults.
    pub rollouts: usize,
    /// Exploring episodes before each curve point.
    pub episodes: Vec<usize>,
    /// The mean policy's score at each point (distance in m, or return).
    #[serde(with = "crate::json::nan_as_null_vec")]
    pub score: Vec<f64>,
    /// Why the run failed (its simulation diverged), with no curve; `None` for a finished run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl VersionedFile for PairFile {
    const FORMAT: &'static str = "nac-sim compare run";
    const VERSION: u32 = 1;
    fn check(&self) -> std::result::Result<(), String> {
        if self.episodes.len() != self.score.len()
            || (self.score.is_empty() && self.failure.is_none())
        {
            return Err("episodes and score differ in length or are empty".into());
        }
        Ok(())
    }
}

/// The file of `pair` in the comparison folder `dir`.
pub fn pair_path(dir: &Path, algorithm: Algorithm, seed: u64) -> PathBuf {
    dir.join("runs")
        .join(format!("{}_seed{seed:04}.json", algorithm.name()))
}

/// How a pair's result came about in this invocation of a comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairStart {
    /// Run from its first update.
    Fresh,
    /// Resumed from the checkpoint an interrupted invocation left after update `update`.
    Resumed {
        /// The last update of the checkpoint.
        update: usize,
    },
    /// Finished by an earlier invocation: its file was read back, nothing ran.
    FinishedBefore,
}

/// The run directory of `pair` in the comparison folder `dir` while it runs: its lock and its
/// checkpoint after every update, removed once the pair's file is written.
pub fn partial_dir(dir: &Path, algorithm: Algorithm, seed: u64) -> PathBuf {
    dir.join("partial")
        .join(format!("{}_seed{seed:04}", algorithm.name()))
}

/// The configuration of `pair`'s run: the algorithm's tuned defaults, the spec's length, the
/// pair's seed.
fn pair_config<E: Experiment>(spec: &CompareSpec, pair: Pair) -> E {
    let mut config = E::defaults_for(pair.algorithm, &Default::default());
    config.train_mut().episodes = spec.episodes;
    config.train_mut().seed = pair.seed;
    config
}

/// The checkpoint in `run_dir` of an earlier, interrupted run of `config`, if there is one (a
/// checkpoint of another configuration, or one that does not load, is started over).
fn resumable<E: Experiment>(config: &E, run_dir: &Path) -> Option<experiment::CheckpointOf<E>> {
    if !files::checkpoint_path(run_dir).exists() {
        return None;
    }
    let checkpoint = experiment::load_checkpoint::<E>(run_dir).ok()?;
    let same =
        serde_json::to_value(&checkpoint.config).ok()? == serde_json::to_value(config).ok()?;
    same.then_some(checkpoint)
}

/// Runs `pair` of `spec` in its run directory under `dir` (locked; resumed from its checkpoint
/// if an earlier invocation was interrupted); `None` when `stop` ended it before its last
/// update (its checkpoint is kept).
fn run_one<E: Experiment>(
    spec: &CompareSpec,
    pair: Pair,
    dir: &Path,
    stop: &StopRequest,
) -> Result<Option<(PairFile, PairStart)>> {
    let config: E = pair_config(spec, pair);
    let run_dir = partial_dir(dir, pair.algorithm, pair.seed);
    let (lock, _stale) = RunLock::acquire(&run_dir)?;
    let resume = resumable(&config, &run_dir);
    let start = resume
        .as_ref()
        .map_or(PairStart::Fresh, |c| PairStart::Resumed {
            update: c.run.update,
        });
    let pool = thread_pool(1)?;
    let mut file = PairFile {
        spec: spec.clone(),
        algorithm: pair.algorithm,
        seed: pair.seed,
        rollouts: config.train().rollouts,
        episodes: Vec::new(),
        score: Vec::new(),
        failure: None,
    };
    let options = RunOptions {
        checkpoints: Some(CheckpointTarget {
            dir: run_dir.clone(),
            ..Default::default()
        }),
        resume,
    };
    let mut stop_observer = stop.clone();
    match experiment::run(
        &config,
        &pool,
        options,
        Observers::new().with(&mut stop_observer),
    ) {
        Ok(finished) if !finished.complete => return Ok(None),
        Ok(finished) => {
            let curve = &finished.run.curve;
            file.episodes = curve.iter().map(|p| p.episodes).collect();
            file.score = curve.iter().map(|p| E::score(p).1).collect();
        }
        // A learner that drives the simulation unstable has failed on this seed: a result of
        // the comparison, not an error of it.
        Err(e @ Error::Divergence(_)) => file.failure = Some(e.to_string()),
        Err(e) => return Err(e),
    }
    files::save_owned(&pair_path(dir, pair.algorithm, pair.seed), &file)?;
    // The result is safe; the run directory goes (its lock last).
    let _ = std::fs::remove_file(files::checkpoint_path(&run_dir));
    let _ = std::fs::remove_file(lock.path());
    drop(lock);
    let _ = std::fs::remove_dir(&run_dir);
    let _ = std::fs::remove_dir(dir.join("partial"));
    Ok(Some((file, start)))
}

/// The file of `pair` that an earlier invocation of the comparison `spec` finished in `dir`, if
/// any (a file of another spec, or one that does not load, is run again and overwritten).
fn finished_before(spec: &CompareSpec, dir: &Path, pair: Pair) -> Option<PairFile> {
    let path = pair_path(dir, pair.algorithm, pair.seed);
    if !path.exists() {
        return None;
    }
    let file: PairFile = files::load(&path).ok()?;
    (file.spec == *spec && file.algorithm == pair.algorithm && file.seed == pair.seed)
        .then_some(file)
}

/// Writes `runs` into `dir/runs` (a merged comparison holds its runs as an unsharded one does).
pub fn save_runs(dir: &Path, runs: &[PairFile]) -> Result<()> {
    let folder = dir.join("runs");
    std::fs::create_dir_all(&folder).map_err(|e| Error::io(&folder, e))?;
    for file in runs {
        files::save_owned(&pair_path(dir, file.algorithm, file.seed), file)?;
    }
    Ok(())
}

/// Runs `pair` of `spec` in the comparison folder `dir` (see [`run_pairs`]); `None` when `stop`
/// ended it early.
pub fn run_pair(
    spec: &CompareSpec,
    pair: Pair,
    dir: &Path,
    stop: &StopRequest,
) -> Result<Option<(PairFile, PairStart)>> {
    with_experiment!(spec.task, E => run_one::<E>(spec, pair, dir, stop))
}

/// Runs `pairs` of `spec` in parallel on `threads` workers (one run per worker), writing each
/// pair's file into `dir/runs` as it finishes and calling `done` with it and how it started;
/// returns the files in the pairs' order.
///
/// Every run checkpoints after each update in its own run directory, `dir/partial/<pair>`
/// (locked while it runs), so that the same command run again, after an interruption, skips
/// the pairs whose file `dir` holds for the same spec and resumes the others from their
/// checkpoints. Every run is deterministic in its seed and a resumed run continues bit for
/// bit, so the result is that of an uninterrupted comparison. Once `stop` is requested, running
/// pairs end after their current update, no new one starts, and the call returns
/// [`Error::Interrupted`].
pub fn run_pairs(
    spec: &CompareSpec,
    pairs: &[Pair],
    threads: usize,
    dir: &Path,
    stop: &StopRequest,
    done: &(dyn Fn(&PairFile, PairStart) + Sync),
) -> Result<Vec<PairFile>> {
    spec.validate()?;
    let runs = dir.join("runs");
    std::fs::create_dir_all(&runs).map_err(|e| Error::io(&runs, e))?;
    let pool = thread_pool(threads)?;
    let files: Vec<Option<PairFile>> = pool.install(|| {
        pairs
            .par_iter()
            .map(|&pair| {
                if let Some(file) = finished_before(spec, dir, pair) {
                    done(&file, PairStart::FinishedBefore);
                    return Ok(Some(file));
                }
                if stop.signal().is_some() {
                    return Ok(None);
                }
                let ran = run_pair(spec, pair, dir, stop)?;
                Ok(ran.map(|(file, start)| {
                    done(&file, start);
                    file
                }))
            })
            .collect::<Result<_>>()
    })?;
    let left = files.iter().filter(|f| f.is_none()).count();
    if left > 0 {
        return Err(Error::Interrupted {
            signal: stop.signal().unwrap_or(2),
            resume: format!(
                "{left} of {} runs unfinished, checkpointed in {}; run the same command again to resume",
                pairs.len(),
                dir.join("partial").display()
            ),
        });
    }
    Ok(files.into_iter().flatten().collect())
}

/// Reads the pair files of the comparison folders `dirs` (shards of one comparison) and
/// returns its spec and every pair's file in the spec's order; every pair must be present
/// exactly once, and every file must belong to the same spec.
pub fn merge(dirs: &[PathBuf]) -> Result<(CompareSpec, Vec<PairFile>)> {
    let mut found: Vec<(PathBuf, PairFile)> = Vec::new();
    for dir in dirs {
        let runs = dir.join("runs");
        let entries = std::fs::read_dir(&runs).map_err(|e| Error::io(&runs, e))?;
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        paths.sort();
        for path in paths {
            let file: PairFile = files::load(&path)?;
            found.push((path, file));
        }
    }
    let Some((first_path, first)) = found.first() else {
        return Err(Error::invalid(
            "merge",
            format!(
                "no runs found in {}",
                dirs.iter()
                    .map(|d| d.join("runs").display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    };
    let spec = first.spec.clone();
    spec.validate()?;
    let mut ordered: Vec<Option<PairFile>> = vec![None; spec.pairs().len()];
    for (path, file) in &found {
        if file.spec != spec {
            return Err(Error::invalid(
                "merge",
                format!(
                    "{} belongs to another comparison than {}",
                    path.display(),
                    first_path.display()
                ),
            ));
        }
        let index = spec
            .pairs()
            .into_iter()
            .find(|p| p.algorithm == file.algorithm && p.seed == file.seed)
            .map(|p| p.index)
            .ok_or_else(|| {
                Error::invalid(
                    "merge",
                    format!("{} is not a pair of its spec", path.display()),
                )
            })?;
        if ordered[index].is_some() {
            return Err(Error::invalid(
                "merge",
                format!(
                    "{} {} seed {} is present twice",
                    path.display(),
                    file.algorithm.name(),
                    file.seed
                ),
            ));
        }
        ordered[index] = Some(file.clone());
    }
    let missing: Vec<String> = spec
        .pairs()
        .into_iter()
        .filter(|p| ordered[p.index].is_none())
        .map(|p| format!("{} seed {}", p.algorithm.name(), p.seed))
        .collect();
    if !missing.is_empty() {
        return Err(Error::invalid(
            "merge",
            format!("missing runs: {}", missing.join(", ")),
        ));
    }
    Ok((spec, ordered.into_iter().flatten().collect()))
}
