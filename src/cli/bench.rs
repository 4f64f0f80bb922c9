//! `bench`: measured speed and size figures.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::record::write_json_atomically;
use nac_sim::swing::{SwingConfig, SwingSetup};

#[derive(Args, Debug)]
pub struct BenchArgs {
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
    /// The swing simulation: physics steps per second, rollout wall time, recording size.
    Swing,
}

pub fn run(args: BenchArgs) -> Result<()> {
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
