//! The measurements behind `bench`: wall-clock medians over repeated runs, single-threaded unless
//! stated, using the simulator's own constants.

use std::sync::Arc;

use nalgebra::Vector3;
use serde::Serialize;

use nac_sim::Result;
use nac_sim::experiment::baseball::{BaseballExperiment, BaseballSummary, ExplorationKind};
use nac_sim::experiment::cartpole::CartPoleExperiment;
use nac_sim::experiment::toy::ToyExperiment;
use nac_sim::experiment::{self, Experiment, RunOptions, run_and_summarize};
use nac_sim::learn::{Algorithm, StepRule};
use nac_sim::record::{BaseballRecorder, Recorder, RecordingTarget, log_single_swing};
use nac_sim::rng::Purpose;
use nac_sim::sim::flight::{FlightState, RPM, fly_adaptive, fly_to_ground};
use nac_sim::sim::scene::Scene;
use nac_sim::sim::swing::{
    FLIGHT_DT, FLIGHT_SAMPLE_EVERY, FLIGHT_SAMPLE_INTERVAL, MAX_FLIGHT_TIME, SwingSim,
};
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};
use nac_sim::train::{Observers, Streams, rollouts, thread_pool};

use super::figures::{Figures, median, timed};

/// The swing simulation: physics steps per second, rollout time, flight time, recording cost and
/// size.
pub fn swing(repeats: usize, figures: &mut Figures) -> Result<()> {
    let setup = SwingSetup::load(SwingConfig::default())?;
    let repeats = repeats.max(1);
    let params = setup.dmp.param_vector();
    let step_rates = (0..repeats)
        .map(|_| held_step_rate(&setup))
        .collect::<Result<Vec<_>>>()?;
    figures.samples(
        "swing.steps_per_second",
        "physics steps per second (full scene, arm still)",
        "steps/s",
        step_rates,
    );
    let mut rollout_ms = Vec::with_capacity(repeats);
    let mut physics_steps = 0;
    for _ in 0..repeats {
        let (s, r) = timed(|| run_swing(&setup, &params, false));
        physics_steps = r?.outcome.physics_steps;
        rollout_ms.push(s * 1e3);
    }
    figures.samples(
        "swing.rollout_ms",
        "one swing rollout including the flight",
        "ms",
        rollout_ms,
    );
    figures.single(
        "swing.rollout_physics_steps",
        "physics steps of that rollout",
        "steps",
        physics_steps as f64,
    );
    let flight = (0..repeats).map(|_| flight_ms(&setup, true)).collect();
    figures.samples(
        "swing.flight_ms",
        "free flight to the ground (40 m/s, 30°, 2000 rpm), adaptive",
        "ms",
        flight,
    );
    let flight_rk4 = (0..repeats).map(|_| flight_ms(&setup, false)).collect();
    figures.samples(
        "swing.flight_rk4_ms",
        "the same flight by fixed-step RK4 at 1 ms",
        "ms",
        flight_rk4,
    );
    let mut recorded_ms = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let (s, r) = timed(|| record_swing(&setup, &params, RecordingTarget::Memory));
        r?;
        recorded_ms.push(s * 1e3);
    }
    figures.samples(
        "swing.recorded_rollout_ms",
        "swing recorded and logged (memory sink)",
        "ms",
        recorded_ms,
    );
    let dir = std::env::temp_dir().join(format!("nac-sim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| nac_sim::Error::io(&dir, e))?;
    let path = dir.join("swing.rrd");
    let recorded = record_swing(&setup, &params, RecordingTarget::File(path.clone()));
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_dir_all(&dir);
    recorded?;
    figures.single(
        "swing.recording_kib",
        "one-swing recording",
        "KiB",
        bytes as f64 / 1024.0,
    );
    Ok(())
}

/// Physics steps per second of the full scene with the arm held at its start.
fn held_step_rate(setup: &SwingSetup) -> Result<f64> {
    let config = &setup.config;
    let scene = Scene::build(&config.scene, &setup.robot, &setup.dmp.start)?;
    let mut sim = SwingSim::new(scene, &config.scene, &config.control, false);
    let hold = setup.dmp.start.clone();
    let zero = vec![0.0; setup.dof()];
    let steps = 1000;
    let (s, r) = timed(|| (0..steps).try_for_each(|_| sim.control_step(&hold, &zero)));
    r?;
    Ok(steps as f64 / s)
}

/// Milliseconds of one free flight to the ground (40 m/s, 30°, 2000 rpm of backspin): with the
/// adaptive integration the swing uses (`adaptive`) or fixed-step RK4 at 1 ms.
fn flight_ms(setup: &SwingSetup, adaptive: bool) -> f64 {
    let scene = &setup.config.scene;
    let projectile = scene.projectile();
    let a = 30f64.to_radians();
    let start = FlightState {
        position: scene.ball_rest(),
        velocity: Vector3::new(40.0 * a.cos(), 0.0, 40.0 * a.sin()),
        spin: Vector3::new(0.0, -2000.0 * RPM, 0.0),
    };
    let (s, landing) = timed(|| {
        if adaptive {
            fly_adaptive(&projectile, start, MAX_FLIGHT_TIME, FLIGHT_SAMPLE_INTERVAL)
        } else {
            fly_to_ground(
                &projectile,
                start,
                FLIGHT_DT,
                MAX_FLIGHT_TIME,
                FLIGHT_SAMPLE_EVERY,
            )
        }
    });
    std::hint::black_box(landing);
    s * 1e3
}

/// One swing of `params`, recorded and logged to `target` as `swing.rrd` is.
fn record_swing(setup: &Arc<SwingSetup>, params: &[f64], target: RecordingTarget) -> Result<()> {
    let result = run_swing(setup, params, true)?;
    let recorder = Recorder::open("nac-sim bench", target)?;
    log_single_swing(&recorder.stream, setup, &result)?;
    recorder.finish()
}

/// How one learning run of a convergence benchmark ended.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceRun {
    /// Seed (initial policy and noise).
    pub seed: u64,
    /// When the target was first met: simulated minutes (cart-pole) or episodes (toy); `None`
    /// when it was not met within the budget (or the run diverged).
    pub reached: Option<f64>,
    /// Whether the run ended in a diverged simulation.
    pub diverged: bool,
}

/// One algorithm's results at its best learning rate.
#[derive(Clone, Debug, Serialize)]
pub struct AlgorithmConvergence {
    /// Algorithm name.
    pub algorithm: &'static str,
    /// The learning rate (fixed α) chosen from the grid: the one with the most runs reaching the
    /// target, ties broken by the median.
    pub alpha: f64,
    /// Runs at that α.
    pub runs: Vec<ConvergenceRun>,
    /// Runs that reached the target.
    pub reached: usize,
    /// Median over runs, counting runs that did not reach it as +∞ (so `None` if half failed).
    pub median: Option<f64>,
    /// Largest value among runs that reached the target.
    pub max_reached: Option<f64>,
    /// The budget per run (same unit).
    pub budget: f64,
}

fn summarise(
    algorithm: &'static str,
    alpha: f64,
    runs: Vec<ConvergenceRun>,
    budget: f64,
) -> AlgorithmConvergence {
    let mut values: Vec<f64> = runs
        .iter()
        .map(|r| r.reached.unwrap_or(f64::INFINITY))
        .collect();
    let m = median(&mut values);
    AlgorithmConvergence {
        algorithm,
        alpha,
        reached: runs.iter().filter(|r| r.reached.is_some()).count(),
        median: m.is_finite().then_some(m),
        max_reached: runs.iter().filter_map(|r| r.reached).reduce(f64::max),
        runs,
        budget,
    }
}

/// Runs `run(α, seed)` (when the target was reached, or `None`) for every α and seeds 1..=`seeds`,
/// counting diverged runs as not reaching it, and keeps the best α.
fn sweep(
    algorithm: &'static str,
    alphas: &[f64],
    seeds: u64,
    budget: f64,
    run: impl Fn(f64, u64) -> Result<Option<f64>>,
) -> Result<Option<AlgorithmConvergence>> {
    let mut candidates = Vec::new();
    for &alpha in alphas {
        let mut runs = Vec::new();
        for seed in 1..=seeds {
            let (reached, diverged) = match run(alpha, seed) {
                Ok(reached) => (reached, false),
                Err(nac_sim::Error::Divergence(_)) => (None, true),
                Err(e) => return Err(e),
            };
            runs.push(ConvergenceRun {
                seed,
                reached,
                diverged,
            });
        }
        candidates.push(summarise(algorithm, alpha, runs, budget));
    }
    Ok(candidates.into_iter().min_by(|a, b| {
        b.reached.cmp(&a.reached).then(
            a.median
                .unwrap_or(f64::INFINITY)
                .total_cmp(&b.median.unwrap_or(f64::INFINITY)),
        )
    }))
}

/// Cart-pole (Fig. 3): simulated minutes until ‖K − K*‖/‖K*‖ ≤ 5 % from `seeds` random initial
/// policies, for LSTD-Q NAC and GPOMDP, each at its best α of a grid, within `budget_min`
/// simulated minutes per run.
pub fn cartpole_convergence(
    seeds: u64,
    budget_min: f64,
    pool: &rayon::ThreadPool,
) -> Result<Vec<AlgorithmConvergence>> {
    let mut out = Vec::new();
    for (algorithm, alphas) in [
        (Algorithm::Lstdq, vec![10.0, 30.0]),
        (Algorithm::Gpomdp, vec![1e-3, 3e-3, 1e-2, 3e-2]),
    ] {
        let swept = sweep(
            algorithm.name(),
            &alphas,
            seeds,
            budget_min,
            |alpha, seed| {
                let mut e = CartPoleExperiment::preset(algorithm);
                e.learner.step = StepRule::Fixed { alpha };
                e.train.seed = seed;
                e.train.evaluation_rollouts = 0;
                let episode_min = e.cartpole.horizon as f64 / e.cartpole.rate_hz / 60.0;
                let updates = ((budget_min / episode_min) as usize / e.train.rollouts).max(1);
                e.train.episodes = updates * e.train.rollouts;
                let r = run_and_summarize(&e, pool)?;
                Ok(r.extra.converged_at_simulated_s.map(|s| s / 60.0))
            },
        )?;
        out.extend(swept);
    }
    Ok(out)
}

/// Motor-primitive toy (Fig. 4): episodes until the mean policy's cost falls to
/// J* + `threshold`·(J₀ − J*), for eNAC and GPOMDP at their best α of a grid, over `seeds` seeds,
/// within `budget` episodes per run.
pub fn toy_episodes(
    seeds: u64,
    threshold: f64,
    budget: usize,
    pool: &rayon::ThreadPool,
) -> Result<Vec<AlgorithmConvergence>> {
    let mut out = Vec::new();
    for (algorithm, alphas, rollouts) in [
        (Algorithm::Enac, vec![10.0, 30.0, 100.0], 30),
        (Algorithm::Gpomdp, vec![10.0, 30.0, 100.0, 300.0], 10),
    ] {
        let swept = sweep(
            algorithm.name(),
            &alphas,
            seeds,
            budget as f64,
            |alpha, seed| {
                let mut e = ToyExperiment::preset(algorithm);
                e.learner.step = StepRule::Fixed { alpha };
                e.train.seed = seed;
                e.train.rollouts = rollouts;
                e.train.episodes = (budget / rollouts).max(1) * rollouts;
                e.threshold = threshold;
                let r = run_and_summarize(&e, pool)?;
                Ok(r.extra.episodes_to_threshold.map(|e| e as f64))
            },
        )?;
        out.extend(swept);
    }
    Ok(out)
}

/// Baseball learning: throughput at one and two threads over `repeats` batches of the default
/// size, update times with recording on and off; with `runs`, full default-length runs of eNAC,
/// GPOMDP and REINFORCE with action exploration and of eNAC and GPOMDP with parameter
/// exploration.
pub fn baseball(
    repeats: usize,
    runs: bool,
    figures: &mut Figures,
) -> Result<Vec<(String, BaseballSummary)>> {
    let config = BaseballExperiment::default();
    rollout_rates(&config, repeats, figures)?;
    update_times(&config, figures)?;
    let mut summaries = Vec::new();
    if runs {
        let pool = thread_pool(2)?;
        for (label, algorithm, exploration) in [
            ("enac, action", Algorithm::Enac, ExplorationKind::Action),
            ("gpomdp, action", Algorithm::Gpomdp, ExplorationKind::Action),
            (
                "reinforce, action",
                Algorithm::Reinforce,
                ExplorationKind::Action,
            ),
            (
                "enac, parameter",
                Algorithm::Enac,
                ExplorationKind::Parameter,
            ),
            (
                "gpomdp, parameter",
                Algorithm::Gpomdp,
                ExplorationKind::Parameter,
            ),
        ] {
            let c = BaseballExperiment::preset(algorithm, exploration);
            summaries.push((label.to_string(), run_and_summarize(&c, &pool)?));
        }
    }
    Ok(summaries)
}

/// Exploring rollouts per second of the default batch on one and two threads, and the parallel
/// efficiency.
fn rollout_rates(config: &BaseballExperiment, repeats: usize, figures: &mut Figures) -> Result<()> {
    let built = experiment::build(config)?;
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let pool = thread_pool(threads)?;
        let mut samples = Vec::new();
        for r in 0..repeats.max(1) {
            let (s, batch) = timed(|| {
                rollouts(
                    &built.task,
                    &built.initial,
                    &pool,
                    Streams {
                        seed: 1,
                        purpose: Purpose::Fixture,
                        prefix: &[r as u64],
                    },
                    config.train.rollouts,
                    true,
                )
            });
            samples.push(batch?.len() as f64 / s);
        }
        rates.push(figures.samples(
            &format!("baseball.rollouts_per_second_{threads}"),
            &format!("rollouts per second, {threads} thread(s)"),
            "rollouts/s",
            samples,
        ));
    }
    figures.single(
        "baseball.parallel_efficiency",
        "parallel efficiency of the rollouts at 2 threads",
        "%",
        100.0 * rates[1] / (2.0 * rates[0]),
    );
    Ok(())
}

/// The time of one update of a three-update run on two threads, without and with the mean swing
/// recorded after every update.
fn update_times(config: &BaseballExperiment, figures: &mut Figures) -> Result<()> {
    let pool = thread_pool(2)?;
    let mut short = config.clone();
    short.train.episodes = 3 * short.train.rollouts;
    let (s, r) = timed(|| experiment::run(&short, &pool, RunOptions::default(), Observers::new()));
    r?;
    figures.single(
        "baseball.update_s",
        &format!(
            "one update ({} rollouts), recording off",
            short.train.rollouts
        ),
        "s",
        s / 3.0,
    );
    let recorder = Recorder::open("nac-sim bench", RecordingTarget::Memory)?;
    let mut observer =
        BaseballRecorder::new(recorder.stream.clone(), 1, config.settings_markdown(None))?;
    let (s, r) = timed(|| {
        experiment::run(
            &short,
            &pool,
            RunOptions::default(),
            Observers::new().with(&mut observer),
        )
    });
    r?;
    recorder.finish()?;
    figures.single(
        "baseball.recorded_update_s",
        "one update, mean swing recorded",
        "s",
        s / 3.0,
    );
    Ok(())
}

/// Peak resident set size of this process (MiB), if the kernel reports it.
pub fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Runs the default baseball configuration `factor` times as long, recorded to a file.
pub fn long_run(factor: usize, figures: &mut Figures) -> Result<()> {
    let mut config = BaseballExperiment::default();
    config.train.episodes *= factor.max(1);
    let pool = thread_pool(2)?;
    let dir = std::env::temp_dir().join(format!("nac-sim-long-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| nac_sim::Error::io(&dir, e))?;
    let path = dir.join("long.rrd");
    let recorder = Recorder::open("nac-sim bench", RecordingTarget::File(path.clone()))?;
    let mut observer = BaseballRecorder::new(
        recorder.stream.clone(),
        config.record_every,
        config.settings_markdown(None),
    )?;
    let finished = experiment::run(
        &config,
        &pool,
        RunOptions::default(),
        Observers::new().with(&mut observer),
    )?;
    recorder.finish()?;
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_dir_all(&dir);
    let s = config.summarize(&finished)?;
    figures.single(
        "long.episodes",
        "exploring episodes",
        "episodes",
        s.episodes as f64,
    );
    figures.single("long.wall_s", "wall time", "s", s.wall_s);
    figures.single(
        "long.peak_memory_mib",
        "peak memory of the process",
        "MiB",
        peak_memory_mib().unwrap_or(f64::NAN),
    );
    figures.single("long.recording_mb", "recording", "MB", bytes as f64 / 1e6);
    figures.single(
        "long.final_distance_m",
        "final distance",
        "m",
        s.final_distance_m,
    );
    figures.single(
        "long.best_distance_m",
        "best distance",
        "m",
        s.best_distance_m,
    );
    Ok(())
}
