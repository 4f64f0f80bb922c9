//! In-process benchmarks: wall-clock medians over repeated runs, single-threaded unless stated.
//! The `bench` command prints them; the README quotes them.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;
use serde::Serialize;

use crate::error::Result;
use crate::record::{Recorder, RecordingTarget, log_field, log_swing};
use crate::sim::flight::fly_to_ground;
use crate::sim::scene::Scene;
use crate::sim::swing::SwingSim;
use crate::swing::{SwingSetup, run_swing};

/// Median of `values` (sorted in place).
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Figures of the swing simulation.
#[derive(Clone, Debug, Serialize)]
pub struct SwingBench {
    /// Repetitions behind each median.
    pub repeats: usize,
    /// Physics steps per second of the full scene (arm, bat, ball, tee, ground), arm holding still.
    pub steps_per_second: f64,
    /// Median wall time of one complete imitation swing, flight included (ms).
    pub rollout_ms: f64,
    /// Physics steps of that swing.
    pub rollout_physics_steps: usize,
    /// Median wall time of integrating a 40 m/s, 30° free flight to the ground (ms).
    pub flight_ms: f64,
    /// Median wall time of one swing with its trace recorded and logged to memory (ms).
    pub recorded_rollout_ms: f64,
    /// Size of a one-swing `.rrd` file (bytes).
    pub recording_bytes: u64,
}

/// Measures the swing simulation with `repeats` repetitions per figure.
pub fn swing(setup: &Arc<SwingSetup>, repeats: usize) -> Result<SwingBench> {
    let repeats = repeats.max(1);
    let config = &setup.config;
    let mut step_rates = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let scene = Scene::build(&config.scene, &setup.robot, &setup.dmp.start)?;
        let mut sim = SwingSim::new(scene, &config.scene, &config.control, false);
        let hold = setup.dmp.start.clone();
        let zero = vec![0.0; setup.dof()];
        let steps = 1000;
        let t = Instant::now();
        for _ in 0..steps {
            sim.control_step(&hold, &zero)?;
        }
        step_rates.push(steps as f64 / t.elapsed().as_secs_f64());
    }
    let mut rollouts = Vec::with_capacity(repeats);
    let mut physics_steps = 0;
    for _ in 0..repeats {
        let t = Instant::now();
        let result = run_swing(setup, &setup.dmp.weights, false)?;
        rollouts.push(t.elapsed().as_secs_f64() * 1e3);
        physics_steps = result.outcome.physics_steps;
    }
    let projectile = config.scene.projectile();
    let mut flights = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let a = 30f64.to_radians();
        let t = Instant::now();
        let landing = fly_to_ground(
            &projectile,
            config.scene.ball_rest(),
            Vector3::new(40.0 * a.cos(), 0.0, 40.0 * a.sin()),
            1e-3,
            30.0,
            10,
        );
        flights.push(t.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(landing);
    }
    let mut recorded = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let t = Instant::now();
        let result = run_swing(setup, &setup.dmp.weights, true)?;
        let recorder = Recorder::open("nac-sim bench", RecordingTarget::Memory)?;
        log_field(&recorder.stream, &config.scene)?;
        log_swing(&recorder.stream, "swing", setup, &result)?;
        recorder.finish()?;
        recorded.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let dir = std::env::temp_dir().join(format!("nac-sim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| crate::Error::io(&dir, e))?;
    let path = dir.join("swing.rrd");
    let result = run_swing(setup, &setup.dmp.weights, true)?;
    let recorder = Recorder::open("nac-sim bench", RecordingTarget::File(path.clone()))?;
    log_field(&recorder.stream, &config.scene)?;
    log_swing(&recorder.stream, "swing", setup, &result)?;
    recorder.finish()?;
    let recording_bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_dir_all(&dir);
    Ok(SwingBench {
        repeats,
        steps_per_second: median(&mut step_rates),
        rollout_ms: median(&mut rollouts),
        rollout_physics_steps: physics_steps,
        flight_ms: median(&mut flights),
        recorded_rollout_ms: median(&mut recorded),
        recording_bytes,
    })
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

fn best(candidates: Vec<AlgorithmConvergence>) -> Option<AlgorithmConvergence> {
    candidates.into_iter().min_by(|a, b| {
        b.reached.cmp(&a.reached).then(
            a.median
                .unwrap_or(f64::INFINITY)
                .total_cmp(&b.median.unwrap_or(f64::INFINITY)),
        )
    })
}

/// Cart-pole (Fig. 3): simulated minutes until ‖K − K*‖/‖K*‖ ≤ 5 % from `seeds` random initial
/// policies, for LSTD-Q NAC and GPOMDP, each at its best α of a grid, within `budget_min`
/// simulated minutes per run.
pub fn cartpole_convergence(
    seeds: u64,
    budget_min: f64,
    pool: &rayon::ThreadPool,
) -> Result<Vec<AlgorithmConvergence>> {
    use crate::experiment::CartPoleExperiment;
    use crate::learn::{Algorithm, StepRule};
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
                let mut e = CartPoleExperiment::defaults_for(algorithm);
                e.learner.step = StepRule::Fixed { alpha };
                e.train.seed = seed;
                e.train.evaluation_rollouts = 0;
                let episode_min = e.cartpole.horizon as f64 / e.cartpole.rate_hz / 60.0;
                e.train.updates = ((budget_min / episode_min) as usize / e.train.rollouts).max(1);
                let r = e.run(pool, &mut [])?;
                Ok(r.extra["converged_at_simulated_s"]
                    .as_f64()
                    .map(|s| s / 60.0))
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
    use crate::experiment::ToyExperiment;
    use crate::learn::{Algorithm, StepRule};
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
                let mut e = ToyExperiment::defaults_for(algorithm);
                e.learner.step = StepRule::Fixed { alpha };
                e.train.seed = seed;
                e.train.rollouts = rollouts;
                e.train.updates = (budget / rollouts).max(1);
                e.threshold = threshold;
                let r = e.run(pool, &mut [])?;
                Ok(r.extra["episodes_to_threshold"].as_f64())
            },
        )?;
        out.extend(swept);
    }
    Ok(out)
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
                Err(crate::Error::Divergence(_)) => (None, true),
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
    Ok(best(candidates))
}

/// Figures of baseball learning.
#[derive(Clone, Debug, Serialize)]
pub struct BaseballBench {
    /// Exploring rollouts per second with one worker thread.
    pub rollouts_per_second_1: f64,
    /// Exploring rollouts per second with two worker threads.
    pub rollouts_per_second_2: f64,
    /// rollouts_per_second_2 / (2 · rollouts_per_second_1).
    pub parallel_efficiency: f64,
    /// Wall time of one update of the default run (s), recording off, two threads.
    pub update_s: f64,
    /// Wall time of one update with the mean swing recorded and logged (s).
    pub recorded_update_s: f64,
    /// Learning runs with the default budget: (label, summary).
    pub runs: Vec<(String, crate::baseball::BaseballSummary)>,
}

/// Measures baseball learning: throughput at one and two threads over `repeats` batches of the
/// default size, update times with recording on and off, and full default-length runs of eNAC,
/// GPOMDP and REINFORCE with action exploration, and of eNAC and GPOMDP with parameter
/// exploration.
pub fn baseball(repeats: usize, runs: bool) -> Result<BaseballBench> {
    use crate::baseball::{BaseballConfig, ExplorationKind, learn};
    use crate::learn::Algorithm;
    use crate::rng::Purpose;
    use crate::tasks::baseball::Baseball;
    use crate::train::{Streams, rollouts, thread_pool};

    let config = BaseballConfig::default();
    let setup = SwingSetup::load(config.swing.clone())?;
    let task = Baseball::new(setup.clone(), false);
    let policy = config.initial_policy(&setup.dmp)?;
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let pool = thread_pool(threads)?;
        let mut samples = Vec::new();
        for r in 0..repeats.max(1) {
            let t = Instant::now();
            let batch = rollouts(
                &task,
                &policy,
                &pool,
                Streams {
                    seed: 1,
                    purpose: Purpose::Fixture,
                    prefix: &[r as u64],
                },
                config.train.rollouts,
                true,
            )?;
            samples.push(batch.len() as f64 / t.elapsed().as_secs_f64());
        }
        rates.push(median(&mut samples));
    }
    let pool = thread_pool(2)?;
    let mut short = config.clone();
    short.train.updates = 3;
    let t = Instant::now();
    learn(&short, &setup, &pool, 2, Default::default(), &mut [])?;
    let update_s = t.elapsed().as_secs_f64() / 3.0;
    let recorder = Recorder::open("nac-sim bench", RecordingTarget::Memory)?;
    let mut observer =
        crate::record::BaseballRecorder::new(recorder.stream.clone(), setup.clone(), 1)?;
    let t = Instant::now();
    learn(
        &short,
        &setup,
        &pool,
        2,
        Default::default(),
        &mut [&mut observer],
    )?;
    let recorded_update_s = t.elapsed().as_secs_f64() / 3.0;
    recorder.finish()?;

    let mut summaries = Vec::new();
    if runs {
        let runs = [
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
        ];
        for (label, algorithm, exploration) in runs {
            let c = BaseballConfig::defaults_for(algorithm, exploration);
            let learned = learn(&c, &setup, &pool, 2, Default::default(), &mut [])?;
            summaries.push((label.to_string(), learned.summary));
        }
    }
    Ok(BaseballBench {
        rollouts_per_second_1: rates[0],
        rollouts_per_second_2: rates[1],
        parallel_efficiency: rates[1] / (2.0 * rates[0]),
        update_s,
        recorded_update_s,
        runs: summaries,
    })
}

/// A long learning run's footprint.
#[derive(Clone, Debug, Serialize)]
pub struct LongRun {
    /// Updates run (10× the default).
    pub updates: usize,
    /// Exploring episodes.
    pub episodes: usize,
    /// Wall time (s).
    pub wall_s: f64,
    /// Peak resident memory of the process (MiB), from /proc/self/status (VmHWM).
    pub peak_memory_mib: f64,
    /// Size of its recording (bytes).
    pub recording_bytes: u64,
    /// Final and best mean-policy distance (m).
    pub final_distance_m: f64,
    /// Best mean-policy distance (m).
    pub best_distance_m: f64,
}

/// Peak resident set size of this process (MiB), if the kernel reports it.
pub fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Runs the default baseball configuration `factor` times as long, recorded to a file.
pub fn long_run(factor: usize) -> Result<LongRun> {
    use crate::baseball::{BaseballConfig, learn};
    let mut config = BaseballConfig::default();
    config.train.updates *= factor.max(1);
    let setup = SwingSetup::load(config.swing.clone())?;
    let pool = crate::train::thread_pool(2)?;
    let dir = std::env::temp_dir().join(format!("nac-sim-long-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| crate::Error::io(&dir, e))?;
    let path = dir.join("long.rrd");
    let recorder = Recorder::open("nac-sim bench", RecordingTarget::File(path.clone()))?;
    let mut observer = crate::record::BaseballRecorder::new(
        recorder.stream.clone(),
        setup.clone(),
        config.record_every,
    )?;
    let learned = learn(
        &config,
        &setup,
        &pool,
        2,
        Default::default(),
        &mut [&mut observer],
    )?;
    recorder.finish()?;
    let recording_bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_dir_all(&dir);
    let s = learned.summary;
    Ok(LongRun {
        updates: s.updates,
        episodes: s.episodes,
        wall_s: s.wall_s,
        peak_memory_mib: peak_memory_mib().unwrap_or(f64::NAN),
        recording_bytes,
        final_distance_m: s.final_distance_m,
        best_distance_m: s.best_distance_m,
    })
}
