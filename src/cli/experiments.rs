//! `lqr`, `cartpole`, `toy`: the paper's small experiments.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::Result as LibResult;
use nac_sim::experiment::cartpole::CartPoleExperiment;
use nac_sim::experiment::lqr::{LqrExperiment, field_csv};
use nac_sim::experiment::toy::ToyExperiment;
use nac_sim::experiment::{Experiment, ExperimentResult, Figures, Finished};
use nac_sim::files::write_atomically;
use nac_sim::record::{CurveLogger, Recorder, log_gradient_field, send_learning_layout};
use nac_sim::rollout::NoStats;
use nac_sim::train::Observers;

use super::learning::{Command, Prepared, prepare};
use super::{ConfigArgs, LearnArgs, RecordArgs, RunArgs, config};

#[derive(Args, Debug)]
pub struct ExperimentArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    #[command(flatten)]
    pub learn: LearnArgs,
    #[command(flatten)]
    pub record: RecordArgs,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Args, Debug)]
pub struct LqrArgs {
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Also write the vanilla and natural gradient fields over (k, σ) (Fig. 1) as CSV here.
    #[arg(long, value_name = "PATH", num_args = 0..=1, default_missing_value = "lqr_field.csv")]
    pub field: Option<PathBuf>,
}

fn report<X: Figures>(result: &ExperimentResult<X>) {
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
    for (label, value) in result.extra.lines() {
        println!("  {label:<26}{value}");
    }
}

/// Runs a small experiment: configuration (or checkpoint), recording of its curves, report and
/// summary; `before_close` may log more into the recording (`with_field`: the LQR's gradient
/// fields, which get a view). Returns the run and its result, or `None` after `--print-config`.
fn experiment<E, X>(
    args: &ExperimentArgs,
    with_field: bool,
    before_close: impl FnOnce(&E, &Finished<E>, Option<&Recorder>) -> LibResult<()>,
) -> Result<Option<(Prepared<E>, ExperimentResult<X>)>>
where
    E: Experiment<Summary = ExperimentResult<X>>,
    E::Task: nac_sim::rollout::Task<Stats = NoStats>,
    X: Figures,
{
    let command = Command {
        name: E::NAME,
        config: &args.config,
        record: &args.record,
        learn: &args.learn,
        run: &args.run,
        policy_out: None,
    };
    let fresh = || config::experiment::<E>(&args.config, &args.learn, |_| {}, |_| Ok(()));
    let Some(mut prepared) = prepare::<E>(&command, fresh)? else {
        return Ok(None);
    };
    let recorder = prepared.open_recorder("nac-sim")?;
    if let Some(r) = &recorder {
        send_learning_layout(&r.stream, E::NAME, with_field)?;
    }
    let mut logger = recorder
        .as_ref()
        .map(|r| CurveLogger::new(r.stream.clone(), E::NAME))
        .transpose()?;
    let finished = {
        let mut observers = Observers::new();
        if let Some(l) = logger.as_mut() {
            observers.push(l);
        }
        prepared.execute(observers)?
    };
    before_close(&prepared.config, &finished, recorder.as_ref())?;
    let result = prepared.conclude(&finished, recorder, None)?;
    report(&result);
    prepared.print_outputs();
    Ok(Some((prepared, result)))
}

pub fn lqr(args: LqrArgs) -> Result<()> {
    let with_field = args.field.is_some();
    let log_field =
        |lqr: &LqrExperiment, finished: &Finished<LqrExperiment>, r: Option<&Recorder>| {
            let Some(r) = r.filter(|_| with_field) else {
                return Ok(());
            };
            let path: Vec<[f64; 2]> = finished
                .run
                .curve
                .iter()
                .filter(|p| p.parameters.len() >= 2)
                .map(|p| [p.parameters[0], p.parameters[1]])
                .collect();
            log_gradient_field(&r.stream, &lqr.gradient_field(), &path)
        };
    let Some((prepared, _)) =
        experiment::<LqrExperiment, _>(&args.experiment, with_field, log_field)?
    else {
        return Ok(());
    };
    if let Some(path) = &args.field {
        let field = prepared.config.gradient_field();
        write_atomically(path, field_csv(&field).as_bytes())?;
        println!(
            "  gradient fields     {} ({} points)",
            path.display(),
            field.len()
        );
    }
    Ok(())
}

pub fn cartpole(args: ExperimentArgs) -> Result<()> {
    experiment::<CartPoleExperiment, _>(&args, false, |_, _, _| Ok(())).map(|_| ())
}

pub fn toy(args: ExperimentArgs) -> Result<()> {
    experiment::<ToyExperiment, _>(&args, false, |_, _, _| Ok(())).map(|_| ())
}
