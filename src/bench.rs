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
