//! `nac_sim.learn`: the command line's learning loop (`nac-sim baseball`, `toy`, `cartpole`,
//! `lqr`) from Python, with its configuration layering, checkpoints and run-directory lock.
//! Ctrl-C stops the run after the current update, once its checkpoint is written, and raises
//! `KeyboardInterrupt`.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use nac_sim::config::LearnOverrides;
use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::experiment::cartpole::CartPoleExperiment;
use nac_sim::experiment::lqr::LqrExperiment;
use nac_sim::experiment::toy::ToyExperiment;
use nac_sim::experiment::{self, CheckpointTarget, Experiment, RunOptions};
use nac_sim::files::RunLock;
use nac_sim::learn::Algorithm;
use nac_sim::rollout::Task;
use nac_sim::train::{Observer, Observers, StopRequest, UpdateContext};

use crate::convert::{config_file, to_python};
use crate::{InputError, to_py};

/// Stops the run at the first update after Python saw a signal (Ctrl-C), keeping the error to
/// raise.
struct PythonSignals {
    stop: StopRequest,
    raised: Option<PyErr>,
}

impl<T: Task> Observer<T> for PythonSignals {
    fn on_update(&mut self, _context: &UpdateContext<'_, T>) -> nac_sim::Result<()> {
        if self.raised.is_none()
            && let Err(e) = Python::attach(|py| py.check_signals())
        {
            self.raised = Some(e);
            self.stop.request(2);
        }
        Ok(())
    }
    fn stop_requested(&self) -> bool {
        self.raised.is_some()
    }
}

/// What `learn` gives back: the curve, the final policy and the summary.
struct Learned {
    episodes: Vec<usize>,
    score: Vec<f64>,
    score_label: String,
    theta: Vec<f64>,
    summary: serde_json::Value,
}

fn run<E: Experiment + Send + Sync>(
    py: Python<'_>,
    file: Option<&nac_sim::config::ConfigFile>,
    overrides: &LearnOverrides,
    threads: usize,
    run_dir: PathBuf,
) -> PyResult<Learned> {
    let config: E =
        nac_sim::config::experiment(file, overrides, |_| {}, |_| Ok(())).map_err(to_py)?;
    let (_lock, _stale) = RunLock::acquire(&run_dir).map_err(to_py)?;
    let pool = nac_sim::train::thread_pool(threads).map_err(to_py)?;
    let mut signals = PythonSignals {
        stop: StopRequest::new(),
        raised: None,
    };
    let options = RunOptions {
        checkpoints: Some(CheckpointTarget {
            dir: run_dir.clone(),
            ..Default::default()
        }),
        resume: None,
    };
    let outcome = py.detach(|| -> nac_sim::Result<(usize, Learned)> {
        let observers = Observers::new().with(&mut signals);
        let finished = experiment::run(&config, &pool, options, observers)?;
        let summary = config.summarize(&finished)?;
        let curve = &finished.run.curve;
        let learned = Learned {
            episodes: curve.iter().map(|p| p.episodes).collect(),
            score: curve.iter().map(|p| E::score(p).1).collect(),
            score_label: curve.first().map_or_else(String::new, |p| {
                let (label, _, unit) = E::score(p);
                format!("{label} ({unit})")
            }),
            theta: finished.run.policy.theta.clone(),
            summary: serde_json::to_value(&summary)
                .map_err(|e| nac_sim::Error::Internal(e.to_string()))?,
        };
        Ok((finished.run.update, learned))
    });
    if let Some(raised) = signals.raised.take() {
        let update = outcome.as_ref().map_or(0, |(update, _)| *update);
        let message = format!(
            "interrupted after update {update}: checkpoint in {} (continue with nac-sim {} --resume {})",
            nac_sim::files::checkpoint_path(&run_dir).display(),
            E::NAME,
            run_dir.display()
        );
        let interrupt = pyo3::exceptions::PyKeyboardInterrupt::new_err(message);
        interrupt.set_cause(py, Some(raised));
        return Err(interrupt);
    }
    Ok(outcome.map_err(to_py)?.1)
}

/// Runs the learning loop of `task` (`baseball`, `toy`, `cartpole` or `lqr`) with `algo` (its
/// default if `None`) as `nac-sim TASK` would with `--config config --algo algo --episodes
/// episodes --seed seed --rollouts rollouts --step-size step_size --threads threads --run-dir
/// run_dir` (checkpoints after every update, default `<task>_run`). Returns a dict: `episodes`
/// and `score` (the learning curve: exploring episodes and the mean policy's score after each
/// update), `score_label`, `theta` (the final policy's parameters) and `summary` (what
/// `--summary` writes). `batter` (`arm` or `human`, baseball only) is `--batter`: the shipped
/// batter's scene over the configuration's.
#[pyfunction]
#[pyo3(signature = (task="baseball", algo=None, episodes=None, seed=None, config=None, rollouts=None, step_size=None, threads=None, run_dir=None, batter=None))]
#[allow(clippy::too_many_arguments)]
pub fn learn<'py>(
    py: Python<'py>,
    task: &str,
    algo: Option<&str>,
    episodes: Option<u64>,
    seed: Option<u64>,
    config: Option<&Bound<'py, PyAny>>,
    rollouts: Option<u64>,
    step_size: Option<f64>,
    threads: Option<usize>,
    run_dir: Option<PathBuf>,
    batter: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let algo = algo
        .map(|name| Algorithm::parse_among(name, Algorithm::ALL))
        .transpose()
        .map_err(|m| InputError::new_err(format!("algo: {m}")))?;
    if step_size.is_some_and(|s| !s.is_finite()) {
        return Err(InputError::new_err("step_size must be finite"));
    }
    let overrides = LearnOverrides {
        algo,
        seed,
        episodes,
        rollouts,
        step_size,
    };
    let file = match batter {
        None => config_file(config)?,
        Some(name) if task == "baseball" => Some(with_batter(config_file(config)?, name)?),
        Some(_) => {
            return Err(InputError::new_err(format!(
                "batter: the {task} task has no batter (only baseball)"
            )));
        }
    };
    let run_dir = run_dir.unwrap_or_else(|| format!("{task}_run").into());
    let threads = threads.unwrap_or(0);
    let learned = match task {
        "baseball" => run::<BaseballExperiment>(py, file.as_ref(), &overrides, threads, run_dir),
        "toy" => run::<ToyExperiment>(py, file.as_ref(), &overrides, threads, run_dir),
        "cartpole" => run::<CartPoleExperiment>(py, file.as_ref(), &overrides, threads, run_dir),
        "lqr" => run::<LqrExperiment>(py, file.as_ref(), &overrides, threads, run_dir),
        other => Err(InputError::new_err(format!(
            "task: unknown task '{other}' (one of baseball, toy, cartpole, lqr)"
        ))),
    }?;
    let out = PyDict::new(py);
    out.set_item("episodes", learned.episodes)?;
    out.set_item("score", PyArray1::from_vec(py, learned.score))?;
    out.set_item("score_label", learned.score_label)?;
    out.set_item("theta", PyArray1::from_vec(py, learned.theta))?;
    out.set_item("summary", to_python(py, &learned.summary)?)?;
    Ok(out)
}

/// The baseball configuration `file` with the shipped batter `name` dressed over its scene (as
/// `nac-sim baseball --config FILE --batter NAME`).
fn with_batter(
    file: Option<nac_sim::config::ConfigFile>,
    name: &str,
) -> PyResult<nac_sim::config::ConfigFile> {
    let experiment: BaseballExperiment =
        nac_sim::config::layered(&BaseballExperiment::default(), file.as_ref()).map_err(to_py)?;
    let scene = experiment.swing.scene.with_batter(name).map_err(to_py)?;
    let scene = serde_json::to_value(&scene).map_err(|e| InputError::new_err(e.to_string()))?;
    let (mut value, source) = match file {
        Some(f) => (f.value().clone(), f.source().to_path_buf()),
        None => (serde_json::json!({}), PathBuf::from("<config>")),
    };
    let Some(map) = value.as_object_mut() else {
        return Err(InputError::new_err("config: expected a JSON object"));
    };
    let swing = map.entry("swing").or_insert_with(|| serde_json::json!({}));
    let Some(swing) = swing.as_object_mut() else {
        return Err(InputError::new_err("config: swing must be a JSON object"));
    };
    swing.insert("scene".into(), scene);
    Ok(nac_sim::config::ConfigFile::from_value(value, source))
}
