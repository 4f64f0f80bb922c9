//! A user's program on nac-sim's library: the shipped arm's imitation swing, its flight
//! distance printed in metres.

use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};

fn main() -> Result<(), nac_sim::Error> {
    let setup = SwingSetup::load(SwingConfig::default())?;
    let swing = run_swing(&setup, &setup.dmp.param_vector(), false)?;
    println!("{:.4}", swing.outcome.flight_distance_m);
    Ok(())
}
