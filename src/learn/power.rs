//! PoWER, Policy learning by Weighting Exploration with the Returns (Kober & Peters, NIPS 2008;
//! Machine Learning 84, 2011, Algorithm 4), in its episodic form with parameter exploration:
//!
//! ```text
//! θ ← θ + Σᵢ qᵢ (θ̃ᵢ − θ) / Σᵢ qᵢ        over the `memory` best rollouts seen so far
//! ```
//!
//! (importance sampling: rollouts of earlier updates count, measured from the current mean).
//! PoWER needs reward-like, positive weights; the returns here are costs of any sign and scale,
//! so, as in PI^BB and the DMP libraries' PoWER, they are exponentiated:
//! `qᵢ = exp(h (Rᵢ − R_max) / (R_max − R_min))` with sharpness h = 10 over the kept rollouts.
//! The step is PoWER's own; the configured step rule does not apply.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::{Diagnostics, Learner, LearnerState, Update, check_batch};
use crate::rollout::Trajectory;

/// Rollouts PoWER keeps for its importance sampling (Kober & Peters keep the best 10).
pub const POWER_MEMORY: usize = 10;
/// Sharpness h of the exponentiated returns.
pub const POWER_SHARPNESS: f64 = 10.0;

/// The PoWER learner.
#[derive(Clone, Debug, Default)]
pub struct Power {
    state: PowerState,
}

/// PoWER's statistics between updates.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerState {
    /// Σ of the steps taken so far: a rollout's draw is kept as `offset + ε`, so that it can be
    /// measured from any later mean.
    offset: Option<DVector<f64>>,
    /// The best rollouts so far: (position, discounted return), best first.
    kept: Vec<(DVector<f64>, f64)>,
}

impl Power {
    /// PoWER with the constants above.
    pub fn new() -> Self {
        Self::default()
    }
}

/// Whether a trajectory carries a parameter draw (PoWER and CMA-ES learn from nothing else).
pub fn require_parameter_draws(learner: &'static str, batch: &[&Trajectory]) -> Result<()> {
    if batch
        .iter()
        .any(|t| t.perturbation.iter().all(|v| *v == 0.0))
    {
        return Err(Error::Learner {
            learner,
            message: "learns from parameter draws: use parameter exploration".into(),
        });
    }
    Ok(())
}

impl Learner for Power {
    fn name(&self) -> &'static str {
        "power"
    }

    fn takes_steps(&self) -> bool {
        false
    }

    fn min_batch(&self, _dim: usize) -> usize {
        1
    }

    fn state(&self) -> LearnerState {
        LearnerState::Power(self.state.clone())
    }

    fn restore(&mut self, state: LearnerState) -> Result<()> {
        match state {
            LearnerState::Power(s) => {
                self.state = s;
                Ok(())
            }
            LearnerState::None => Ok(()),
            other => Err(other.not_for("power")),
        }
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        let d = check_batch("power", batch, 1)?;
        require_parameter_draws("power", batch)?;
        let offset = self
            .state
            .offset
            .get_or_insert_with(|| DVector::zeros(d))
            .clone();
        let batch_mean = batch
            .iter()
            .map(|t| t.discounted_return(gamma))
            .sum::<f64>()
            / batch.len() as f64;
        for t in batch {
            self.state
                .kept
                .push((&offset + &t.perturbation, t.discounted_return(gamma)));
        }
        // Best first; a stable sort keeps equal returns in rollout order.
        self.state.kept.sort_by(|a, b| b.1.total_cmp(&a.1));
        self.state.kept.truncate(POWER_MEMORY);
        let best = self.state.kept[0].1;
        let worst = self.state.kept[self.state.kept.len() - 1].1;
        let spread = best - worst;
        let mut step = DVector::zeros(d);
        let mut total = 0.0;
        for (position, r) in &self.state.kept {
            let q = if spread > 0.0 {
                (POWER_SHARPNESS * (r - best) / spread).exp()
            } else {
                1.0
            };
            step.axpy(q, &(position - &offset), 1.0);
            total += q;
        }
        step /= total;
        if !step.iter().all(|v| v.is_finite()) {
            return Err(Error::Learner {
                learner: "power",
                message: "non-finite step".into(),
            });
        }
        self.state.offset = Some(&offset + &step);
        Ok(Update {
            diagnostics: Diagnostics {
                gradient_norm: step.norm(),
                step_norm: step.norm(),
                angle_deg: None,
                value_estimate: Some(batch_mean),
                trajectories: self.state.kept.len(),
            },
            gradient: step.clone(),
            step: Some(step),
            exploration: None,
        })
    }
}
