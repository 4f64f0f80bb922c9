//! Parsing, configuration and reporting for each command; the library does the work.
//!
//! Every command's effective configuration is a serde struct: defaults, then `--config FILE`
//! (JSON, unknown keys rejected), then command-line flags; `--print-config` prints it as JSON
//! and exits.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use serde::Serialize;
use serde::de::DeserializeOwned;

use nac_sim::record::{Recorder, RecordingTarget, log_field, log_swing, write_json_atomically};
use nac_sim::swing::{SwingConfig, SwingSetup, run_swing};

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
    /// Simulate one swing of the imitation-initialised primitive (or a saved policy) and report
    /// the ball's flight.
    Swing(SwingArgs),
    /// Measure speed and size: `bench swing` (physics steps per second, rollout wall time,
    /// recording size).
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
struct BenchArgs {
    /// What to measure.
    #[arg(value_enum, default_value = "swing")]
    what: BenchTarget,
    /// Repetitions per figure (medians are reported).
    #[arg(long, default_value_t = 30)]
    repeats: usize,
    /// Write the figures as JSON here.
    #[arg(long, value_name = "PATH")]
    summary: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum BenchTarget {
    /// The swing simulation.
    Swing,
}

/// Options every command shares.
#[derive(Args, Debug, Clone)]
struct Common {
    /// JSON configuration file; command-line flags override it.
    #[arg(long, value_name = "PATH")]
    config: Option<PathBuf>,
    /// Print the effective configuration as JSON and exit.
    #[arg(long)]
    print_config: bool,
    /// Write a JSON summary here.
    #[arg(long, value_name = "PATH")]
    summary: Option<PathBuf>,
    /// Stream to a running Rerun viewer instead of a file [default address: rerun+http://127.0.0.1:9876/proxy].
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = nac_sim::record::DEFAULT_VIEWER)]
    connect: Option<String>,
    /// Write no recording.
    #[arg(long, conflicts_with = "connect")]
    no_rrd: bool,
}

#[derive(Args, Debug)]
struct SwingArgs {
    #[command(flatten)]
    common: Common,
    /// Rerun recording to write.
    #[arg(long, value_name = "PATH", default_value = "swing.rrd")]
    rrd: PathBuf,
    /// Another robot's URDF file (its bat/end link is named by --end-link or the configuration).
    #[arg(long, value_name = "PATH")]
    urdf: Option<PathBuf>,
    /// The link that holds the bat.
    #[arg(long, value_name = "NAME")]
    end_link: Option<String>,
    /// Turn air drag off.
    #[arg(long)]
    no_drag: bool,
}

/// Runs the command line.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Swing(args) => swing(args),
        Command::Bench(args) => bench(args),
    }
}

/// Loads `T` from `path` (JSON), or its default without a path.
fn load_config<T: DeserializeOwned + Default>(path: Option<&Path>) -> nac_sim::Result<T> {
    let Some(path) = path else {
        return Ok(T::default());
    };
    let text = std::fs::read_to_string(path).map_err(|e| nac_sim::Error::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| nac_sim::Error::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Prints `config` as JSON when asked; returns whether it did.
fn print_config(common: &Common, config: &impl Serialize) -> Result<bool> {
    if common.print_config {
        println!("{}", serde_json::to_string_pretty(config)?);
    }
    Ok(common.print_config)
}

/// Where the recording of a command goes, if anywhere.
fn recording_target(common: &Common, rrd: &Path) -> Option<RecordingTarget> {
    if common.no_rrd {
        None
    } else if let Some(address) = &common.connect {
        Some(RecordingTarget::Viewer(address.clone()))
    } else {
        Some(RecordingTarget::File(rrd.to_path_buf()))
    }
}

fn swing(args: SwingArgs) -> Result<()> {
    let mut config: SwingConfig = load_config(args.common.config.as_deref())?;
    if let Some(urdf) = &args.urdf {
        config.scene.urdf = urdf.clone();
    }
    if let Some(end_link) = &args.end_link {
        config.scene.end_link = end_link.clone();
    }
    if args.no_drag {
        config.scene.drag.enabled = false;
    }
    config.validate()?;
    if print_config(&args.common, &config)? {
        return Ok(());
    }
    let setup = SwingSetup::load(config)?;
    let target = recording_target(&args.common, &args.rrd);
    let recorder = target
        .map(|t| Recorder::open("nac-sim swing", t))
        .transpose()?;
    let result = run_swing(&setup, &setup.dmp.weights, recorder.is_some())?;
    let o = &result.outcome;
    println!(
        "swing of {} ({} joints), imitation-initialised primitive",
        setup.urdf_path().display(),
        setup.dof()
    );
    println!(
        "  contact          {}",
        if o.contact { "yes" } else { "no (miss)" }
    );
    println!(
        "  flight distance  {:.2} m ({})",
        o.flight_distance_m,
        if o.fair { "fair" } else { "foul or miss" }
    );
    println!("  exit speed       {:.2} m/s", o.exit_speed_mps);
    println!("  launch angle     {:.1} deg", o.launch_angle_deg);
    println!("  bat speed        {:.2} m/s at contact", o.bat_speed_mps);
    println!(
        "  landing point    ({:.2}, {:.2}) m",
        o.landing_point_m[0], o.landing_point_m[1]
    );
    if let Some(recorder) = recorder {
        log_field(&recorder.stream, &setup.config.scene)?;
        log_swing(&recorder.stream, "swing", &setup, &result)?;
        recorder.finish()?;
        if !args.common.no_rrd && args.common.connect.is_none() {
            println!("  recording        {}", args.rrd.display());
        }
    }
    if let Some(path) = &args.common.summary {
        write_json_atomically(
            path,
            &serde_json::json!({
                "command": "swing",
                "urdf": setup.urdf_path(),
                "flight_distance_m": o.flight_distance_m,
                "exit_speed_mps": o.exit_speed_mps,
                "launch_angle_deg": o.launch_angle_deg,
                "contact": o.contact,
                "fair": o.fair,
                "landing_point_m": o.landing_point_m,
                "spray_angle_deg": o.spray_angle_deg,
                "bat_speed_mps": o.bat_speed_mps,
                "landing_time_s": o.landing_time_s,
                "effort": result.effort,
                "physics_steps": o.physics_steps,
            }),
        )?;
    }
    Ok(())
}

fn bench(args: BenchArgs) -> Result<()> {
    match args.what {
        BenchTarget::Swing => {
            let setup = SwingSetup::load(SwingConfig::default())?;
            let b = nac_sim::bench::swing(&setup, args.repeats)?;
            println!(
                "swing benchmark, medians of {} repetitions, one thread",
                b.repeats
            );
            println!(
                "  physics steps per second (full scene)  {:.0}",
                b.steps_per_second
            );
            println!(
                "  one swing rollout incl. flight         {:.2} ms ({} physics steps)",
                b.rollout_ms, b.rollout_physics_steps
            );
            println!(
                "  free flight to the ground (40 m/s)     {:.3} ms",
                b.flight_ms
            );
            println!(
                "  swing recorded and logged              {:.2} ms",
                b.recorded_rollout_ms
            );
            println!(
                "  one-swing recording                    {:.0} KB",
                b.recording_bytes as f64 / 1024.0
            );
            if let Some(path) = &args.summary {
                write_json_atomically(path, &b)?;
            }
        }
    }
    Ok(())
}
