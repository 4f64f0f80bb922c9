//! `lqr`, `cartpole`, `toy`: the paper's small experiments.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use rerun::{Arrows2D, Color, LineStrips2D, Points2D};

use nac_sim::experiment::{
    CartPoleExperiment, Experiment, ExperimentResult, LqrExperiment, ToyExperiment,
};
use nac_sim::learn::analytic_lqr::ScalarLqr;
use nac_sim::learn::{Algorithm, StepRule};
use nac_sim::record::{CurveLogger, Recorder, write_atomically, write_json_atomically};
use nac_sim::train::thread_pool;
use nac_sim::{Error, Result as LibResult};

use super::{Common, LearnArgs, config, print_config, recording_target};

#[derive(Args, Debug)]
pub struct ExperimentArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub learn: LearnArgs,
    /// Write a Rerun recording of the learning curves here.
    #[arg(long, value_name = "PATH")]
    pub rrd: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct LqrArgs {
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Also write the vanilla and natural gradient fields over (k, σ) (Fig. 1) as CSV here.
    #[arg(long, value_name = "PATH", num_args = 0..=1, default_missing_value = "lqr_field.csv")]
    pub field: Option<PathBuf>,
}

/// The algorithm to use: the flag, else the configuration file's, else the task's default.
fn algorithm(
    args: &ExperimentArgs,
    file: Option<&config::ConfigFile>,
    default: Algorithm,
) -> LibResult<Algorithm> {
    if let Some(a) = args.learn.algo {
        return Ok(a);
    }
    match config::peek(file, "/learner/algorithm") {
        None => Ok(default),
        Some(name) => {
            serde_json::from_value(serde_json::Value::String(name.clone())).map_err(|_| {
                Error::invalid(
                    "learner.algorithm",
                    format!("unknown algorithm '{name}' (enac, lstdq, gpomdp, reinforce)"),
                )
            })
        }
    }
}

/// Applies the learning flags to the experiment's learner and run.
fn apply_flags<E: Experiment>(
    args: &LearnArgs,
    algorithm: Algorithm,
    cfg: &mut E,
) -> LibResult<()> {
    let learner = cfg.learner_mut();
    learner.algorithm = algorithm;
    if let Some(x) = args.step_size {
        if !(x.is_finite() && x > 0.0) {
            return Err(Error::invalid(
                "--step-size",
                format!("must be a finite number > 0, got {x}"),
            ));
        }
        learner.step = match learner.step {
            StepRule::Fixed { .. } => StepRule::Fixed { alpha: x },
            StepRule::Normalized { .. } => StepRule::Normalized { epsilon: x },
        };
    }
    learner.validate()?;
    let train = cfg.train_mut();
    if let Some(seed) = args.seed {
        train.seed = seed;
    }
    if let Some(rollouts) = args.rollouts {
        if rollouts == 0 {
            return Err(Error::invalid("--rollouts", "must be at least 1"));
        }
        train.rollouts = rollouts;
    }
    if let Some(episodes) = args.episodes {
        if episodes == 0 {
            return Err(Error::invalid("--episodes", "must be at least 1"));
        }
        train.updates = episodes.div_ceil(train.rollouts);
    }
    Ok(())
}

fn report(result: &ExperimentResult) {
    println!(
        "{} with {} (seed {})",
        result.task, result.algorithm, result.seed
    );
    println!("  episodes            {}", result.episodes);
    println!(
        "  experience          {} steps, {:.1} s simulated ({:.2} min)",
        result.steps,
        result.simulated_s,
        result.simulated_s / 60.0
    );
    let first = result
        .curve
        .first()
        .map_or(f64::NAN, |p| p.evaluation_return);
    println!(
        "  mean-policy return  {:.4} → {:.4}",
        first, result.final_return
    );
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "  parameters          [{}] → [{}]",
        fmt(&result.initial_parameters),
        fmt(&result.final_parameters)
    );
    if let serde_json::Value::Object(extra) = &result.extra {
        for (k, v) in extra {
            println!("  {:<26}{v}", k.replace('_', " "));
        }
    }
}

fn outputs(args: &ExperimentArgs, result: &ExperimentResult) -> LibResult<()> {
    report(result);
    if let Some(path) = &args.common.summary {
        write_json_atomically(path, result)?;
    }
    Ok(())
}

fn open_recorder(args: &ExperimentArgs) -> LibResult<Option<Recorder>> {
    recording_target(&args.common, args.rrd.as_deref())
        .map(|t| Recorder::open("nac-sim", t))
        .transpose()
}

/// Runs a small experiment: configuration (defaults, file, flags), recording, report, summary.
fn experiment<E: Experiment>(
    args: &ExperimentArgs,
) -> Result<Option<(E, ExperimentResult, Option<Recorder>)>> {
    let file = config::load(args.common.config.as_deref())?;
    let algo = algorithm(args, file.as_ref(), E::DEFAULT_ALGORITHM)?;
    let mut cfg: E = config::layered(&E::defaults_for(algo), file.as_ref())?;
    apply_flags(&args.learn, algo, &mut cfg)?;
    cfg.check()?;
    if print_config(&args.common, &cfg)? {
        return Ok(None);
    }
    let pool = thread_pool(args.learn.threads)?;
    let recorder = open_recorder(args)?;
    let result = match &recorder {
        Some(r) => {
            let mut logger = CurveLogger::new(r.stream.clone(), E::NAME)?;
            cfg.run(&pool, &mut [&mut logger])?
        }
        None => cfg.run(&pool, &mut [])?,
    };
    outputs(args, &result)?;
    Ok(Some((cfg, result, recorder)))
}

pub fn lqr(args: LqrArgs) -> Result<()> {
    let Some((cfg, result, recorder)) = experiment::<LqrExperiment>(&args.experiment)? else {
        return Ok(());
    };
    if let Some(path) = &args.field {
        let lqr = ScalarLqr {
            a: cfg.lqr.a[0],
            b: cfg.lqr.b[0],
            q: cfg.lqr.q[0],
            r: cfg.lqr.r[0],
            p0: cfg.lqr.start_mean[0].powi(2) + cfg.lqr.start_std[0].powi(2),
            horizon: Some(cfg.lqr.horizon),
            gamma: cfg.lqr.discount,
        };
        let field = lqr.gradient_field([-1.8, 0.0], [0.05, 1.0], 19, 20);
        write_field(path, &field)?;
        println!(
            "  gradient fields     {} ({} points)",
            path.display(),
            field.len()
        );
        if let Some(r) = &recorder {
            log_field(r, &field, &result)?;
        }
    }
    if let Some(r) = recorder {
        r.finish()?;
    }
    Ok(())
}

pub fn cartpole(args: ExperimentArgs) -> Result<()> {
    finish_recording(experiment::<CartPoleExperiment>(&args)?)
}

pub fn toy(args: ExperimentArgs) -> Result<()> {
    finish_recording(experiment::<ToyExperiment>(&args)?)
}

fn finish_recording<E>(run: Option<(E, ExperimentResult, Option<Recorder>)>) -> Result<()> {
    if let Some((_, _, Some(r))) = run {
        r.finish()?;
    }
    Ok(())
}

fn write_field(path: &Path, field: &[nac_sim::learn::analytic_lqr::FieldPoint]) -> LibResult<()> {
    let mut csv = String::from("k,sigma,J,dJ_dk,dJ_dsigma,natural_k,natural_sigma\n");
    for p in field {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            p.k, p.sigma, p.j, p.vanilla[0], p.vanilla[1], p.natural[0], p.natural[1]
        ));
    }
    write_atomically(path, csv.as_bytes())
}

/// Logs the fields as unit arrows (as in Fig. 1) and the learning path in (k, σ).
fn log_field(
    r: &Recorder,
    field: &[nac_sim::learn::analytic_lqr::FieldPoint],
    result: &ExperimentResult,
) -> LibResult<()> {
    let err = |e: rerun::RecordingStreamError| Error::Recording {
        path: "lqr_field".into(),
        message: e.to_string(),
    };
    let unit = |v: [f64; 2]| {
        let n = v[0].hypot(v[1]);
        if n > 0.0 {
            [(0.04 * v[0] / n) as f32, (0.04 * v[1] / n) as f32]
        } else {
            [0.0, 0.0]
        }
    };
    let origins: Vec<[f32; 2]> = field.iter().map(|p| [p.k as f32, p.sigma as f32]).collect();
    for (name, color, pick) in [
        ("vanilla", Color::from_rgb(220, 80, 60), 0usize),
        ("natural", Color::from_rgb(60, 120, 220), 1usize),
    ] {
        let vectors: Vec<[f32; 2]> = field
            .iter()
            .map(|p| unit(if pick == 0 { p.vanilla } else { p.natural }))
            .collect();
        r.stream
            .log_static(
                format!("lqr_field/{name}_gradient"),
                &Arrows2D::from_vectors(vectors)
                    .with_origins(origins.clone())
                    .with_colors([color]),
            )
            .map_err(err)?;
    }
    let path: Vec<[f32; 2]> = result
        .curve
        .iter()
        .filter(|p| p.parameters.len() >= 2)
        .map(|p| [p.parameters[0] as f32, p.parameters[1] as f32])
        .collect();
    let ends: Vec<[f32; 2]> = path
        .first()
        .into_iter()
        .chain(path.last())
        .copied()
        .collect();
    r.stream
        .log_static(
            "lqr_field/start_and_end",
            &Points2D::new(ends).with_radii([0.02]),
        )
        .map_err(err)?;
    r.stream
        .log_static("lqr_field/learned", &LineStrips2D::new([path]))
        .map_err(err)?;
    Ok(())
}
