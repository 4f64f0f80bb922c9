//! How far a swing's simulation is from a converged one: the same swings under two physics
//! settings (typically the default and a reference with many more solver substeps), compared in
//! their outcomes and joint trajectories.
//!
//! Rapier integrates the arm with `scene.solver_iterations` substeps per physics step; its error
//! falls with the substep (docs/benchmarks.md, "Accuracy"), and the motor-row drive at 64 substeps
//! follows Pinocchio's continuous-law reference to 0.003 rad (`tests/it/driven_dynamics.rs`), so
//! it stands for the converged swing.

use std::sync::Arc;

use serde::Serialize;

use crate::error::Result;
use crate::rng::{Purpose, standard_normal, stream};
use crate::tasks::baseball::{SwingSetup, run_swing};

/// The largest differences over a set of swings between a setting and its reference.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SwingErrors {
    /// Swings compared.
    pub swings: usize,
    /// Swings that hit the ball under one setting and not under the other.
    pub contact_mismatches: usize,
    /// Bat speed at the impact (m/s).
    pub bat_speed_mps: f64,
    /// Exit speed (m/s).
    pub exit_speed_mps: f64,
    /// Launch angle (deg).
    pub launch_angle_deg: f64,
    /// Spray angle (deg).
    pub spray_angle_deg: f64,
    /// Backspin (rpm).
    pub backspin_rpm: f64,
    /// Flight distance (m).
    pub distance_m: f64,
    /// Any joint's angle at the same instant, up to the first impact of either swing (swings
    /// that miss under both settings are not compared: their follow-through into the joint
    /// limits is chaotic) (rad).
    pub joint_rad: f64,
}

/// Compares the swings of the weight vectors `swings` under `setup` and `reference` (which must
/// have the same control rate, so that their traces share instants).
pub fn swing_errors(
    setup: &Arc<SwingSetup>,
    reference: &Arc<SwingSetup>,
    swings: &[Vec<f64>],
) -> Result<SwingErrors> {
    let mut e = SwingErrors {
        swings: swings.len(),
        ..SwingErrors::default()
    };
    for params in swings {
        let fast = run_swing(setup, params, true)?;
        let fine = run_swing(reference, params, true)?;
        let (a, b) = (&fast.outcome, &fine.outcome);
        if a.contact != b.contact {
            e.contact_mismatches += 1;
        } else if a.contact {
            let worse = |x: &mut f64, d: f64| *x = x.max(d.abs());
            worse(&mut e.bat_speed_mps, a.bat_speed_mps - b.bat_speed_mps);
            worse(&mut e.exit_speed_mps, a.exit_speed_mps - b.exit_speed_mps);
            worse(
                &mut e.launch_angle_deg,
                a.launch_angle_deg - b.launch_angle_deg,
            );
            worse(
                &mut e.spray_angle_deg,
                a.spray_angle_deg - b.spray_angle_deg,
            );
            worse(&mut e.backspin_rpm, a.backspin_rpm - b.backspin_rpm);
            worse(&mut e.distance_m, a.flight_distance_m - b.flight_distance_m);
        }
        if let (Some(ta), Some(tb)) = (&fast.trace, &fine.trace) {
            // Rows at the same instants (row i at i·dt): the reference's every k-th row.
            let k = ((setup.config.scene.dt / reference.config.scene.dt).round() as usize).max(1);
            let horizon = [a.contact_time_s, b.contact_time_s]
                .into_iter()
                .flatten()
                .fold(
                    f64::NEG_INFINITY,
                    |m, t| if m.is_finite() { m.min(t) } else { t },
                );
            for (i, qa) in ta.q.iter().enumerate() {
                if ta.time[i] > horizon {
                    break;
                }
                let Some(qb) = tb.q.get(i * k) else {
                    break;
                };
                for (x, y) in qa.iter().zip(qb) {
                    e.joint_rad = e.joint_rad.max((x - y).abs());
                }
            }
        }
    }
    Ok(e)
}

/// The imitation's weights and `count − 1` swings around them, each weight perturbed by
/// N(0, `scale`²) from a fixture stream of `seed`: a set of hits, near misses and strikes like
/// those a learning run explores.
pub fn swing_set(setup: &SwingSetup, count: usize, scale: f64, seed: u64) -> Vec<Vec<f64>> {
    let base = setup.dmp.param_vector();
    let mut swings = vec![base.clone()];
    for i in 1..count {
        let mut rng = stream(seed, Purpose::Fixture, &[i as u64]);
        swings.push(
            base.iter()
                .map(|w| w + scale * standard_normal(&mut rng))
                .collect(),
        );
    }
    swings
}
