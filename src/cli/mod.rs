//! Parsing, configuration and reporting for each command; the library does the work.
//!
//! Every command's effective configuration is a serde struct: defaults, then `--config FILE`
//! (JSON, unknown keys rejected), then command-line flags; `--print-config` prints it as JSON
//! and exits.

mod baseball;
mod bench;
mod config;
mod experiments;
mod swing;

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use serde::Serialize;

use nac_sim::learn::Algorithm;
use nac_sim::record::{DEFAULT_VIEWER, RecordingTarget};

#[derive(Parser, Debug)]
#[command(
    name = "nac-sim",
    version,
    about = "Natural Actor-Critic (Peters & Schaal 2008): a URDF arm learns a baseball swing in Rapier, recorded to Rerun"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Learn the swing with episodic NAC (the main job): prints progress and a report, writes
    /// baseball.rrd and baseball_policy.json.
    Baseball(baseball::BaseballArgs),
    /// Simulate one swing of the imitation-initialised primitive (or a saved policy) and report
    /// the ball's flight.
    Swing(swing::SwingArgs),
    /// The paper's scalar LQR (Fig. 1): learn u ~ N(k x, σ²); `--field` writes the vanilla and
    /// natural gradient fields over (k, σ).
    Lqr(experiments::LqrArgs),
    /// The paper's cart-pole (Fig. 3): learn u ~ N(K x, σ²) with NAC or vanilla gradients.
    Cartpole(experiments::ExperimentArgs),
    /// The paper's single-DOF motor primitive (Fig. 4).
    Toy(experiments::ExperimentArgs),
    /// Measure speed and size (see `bench --help`).
    Bench(bench::BenchArgs),
}

/// Options every command shares.
#[derive(Args, Debug, Clone)]
pub struct Common {
    /// JSON configuration file; command-line flags override it.
    #[arg(long, value_name = "PATH")]
    pub config: Option<PathBuf>,
    /// Print the effective configuration as JSON and exit.
    #[arg(long)]
    pub print_config: bool,
    /// Write a JSON summary here.
    #[arg(long, value_name = "PATH")]
    pub summary: Option<PathBuf>,
    /// Stream the recording to a running Rerun viewer [default address: rerun+http://127.0.0.1:9876/proxy].
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = DEFAULT_VIEWER)]
    pub connect: Option<String>,
}

/// Options of the learning commands.
#[derive(Args, Debug, Clone)]
pub struct LearnArgs {
    /// Learning algorithm [default: the task's own: lstdq for cartpole, enac otherwise].
    #[arg(long, value_enum)]
    pub algo: Option<Algorithm>,
    /// Master seed of all random streams.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Exploring episodes to run (rounded up to whole updates).
    #[arg(long)]
    pub episodes: Option<usize>,
    /// Exploring rollouts per update.
    #[arg(long)]
    pub rollouts: Option<usize>,
    /// Step length: α of a fixed step or ε of a normalised one (the learner's rule stays).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub step_size: Option<f64>,
    /// Worker threads for rollouts (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// Runs the command line.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Baseball(args) => baseball::run(args),
        Command::Swing(args) => swing::run(args),
        Command::Lqr(args) => experiments::lqr(args),
        Command::Cartpole(args) => experiments::cartpole(args),
        Command::Toy(args) => experiments::toy(args),
        Command::Bench(args) => bench::run(args),
    }
}

/// Prints `config` as JSON when asked; returns whether it did.
pub fn print_config(common: &Common, config: &impl Serialize) -> Result<bool> {
    if common.print_config {
        println!("{}", serde_json::to_string_pretty(config)?);
    }
    Ok(common.print_config)
}

/// Where a recording goes: the viewer if `--connect`, else the file if one is given.
pub fn recording_target(common: &Common, rrd: Option<&Path>) -> Option<RecordingTarget> {
    if let Some(address) = &common.connect {
        Some(RecordingTarget::Viewer(address.clone()))
    } else {
        rrd.map(|p| RecordingTarget::File(p.to_path_buf()))
    }
}
