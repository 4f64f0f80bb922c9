//! Episodic REINFORCE (Williams 1992) with the component-wise variance-optimal baseline:
//!
//! ```text
//! g_h = ⟨ ψ_h (R − b_h) ⟩,   ψ = Σₜ ∇θ log π(uₜ|xₜ) (+ a parameter draw's score),
//! R = Σₜ γᵗ rₜ,              b_h = ⟨ ψ_h² R ⟩ / ⟨ ψ_h² ⟩
//! ```

use nalgebra::DVector;

use crate::error::Result;
use crate::learn::{Learner, StepRule, Update, check_batch, vanilla_update};
use crate::rollout::Trajectory;

/// The REINFORCE learner.
#[derive(Clone, Debug)]
pub struct Reinforce {
    step: StepRule,
}

impl Reinforce {
    /// REINFORCE with step rule `step`.
    pub fn new(step: StepRule) -> Self {
        Self { step }
    }

    /// The gradient estimate of a batch.
    pub fn gradient(batch: &[&Trajectory], gamma: f64) -> DVector<f64> {
        let d = batch[0].dim;
        let rows: Vec<(DVector<f64>, f64)> = batch
            .iter()
            .map(|t| (t.discounted_score(1.0), t.discounted_return(gamma)))
            .collect();
        let mut grad = DVector::zeros(d);
        for h in 0..d {
            let (num, den) = rows.iter().fold((0.0, 0.0), |(n, m), (psi, r)| {
                (n + psi[h] * psi[h] * r, m + psi[h] * psi[h])
            });
            let b = if den > 0.0 { num / den } else { 0.0 };
            grad[h] = rows.iter().map(|(psi, r)| psi[h] * (r - b)).sum::<f64>() / rows.len() as f64;
        }
        grad
    }
}

impl Learner for Reinforce {
    fn name(&self) -> &'static str {
        "reinforce"
    }

    fn min_batch(&self, _dim: usize) -> usize {
        2
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        check_batch("reinforce", batch, 2)?;
        Ok(vanilla_update(
            Self::gradient(batch, gamma),
            &self.step,
            batch,
            gamma,
        ))
    }
}
