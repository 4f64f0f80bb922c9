//! GPOMDP (Baxter & Bartlett 2001) with the time- and component-wise variance-optimal baseline of
//! Peters & Schaal (2008):
//!
//! ```text
//! g_h = ⟨ Σₜ cₜ,ₕ (γᵗ rₜ − bₜ,ₕ) ⟩,   cₜ = Σ_{k≤t} ∇θ log π(u_k|x_k),
//! bₜ,ₕ = ⟨ cₜ,ₕ² γᵗ rₜ ⟩ / ⟨ cₜ,ₕ² ⟩
//! ```
//!
//! where ⟨·⟩ averages over the batch; a per-episode parameter draw's score counts at k = 0.

use nalgebra::DVector;

use crate::error::Result;
use crate::learn::{Learner, StepRule, Update, check_batch, vanilla_update};
use crate::rollout::Trajectory;

/// The GPOMDP learner.
#[derive(Clone, Debug)]
pub struct Gpomdp {
    step: StepRule,
}

impl Gpomdp {
    /// GPOMDP with step rule `step`.
    pub fn new(step: StepRule) -> Self {
        Self { step }
    }

    /// The gradient estimate of a batch.
    pub fn gradient(batch: &[&Trajectory], gamma: f64) -> DVector<f64> {
        let d = batch[0].dim;
        let horizon = batch.iter().map(|t| t.len()).max().unwrap_or(0);
        // First pass: the baselines' numerators and denominators per step and component.
        let mut num = vec![0.0; horizon * d];
        let mut den = vec![0.0; horizon * d];
        for t in batch {
            for_each_step(t, gamma, &mut |step, c, r| {
                for h in 0..d {
                    let c2 = c[h] * c[h];
                    num[step * d + h] += c2 * r;
                    den[step * d + h] += c2;
                }
            });
        }
        let mut grad = DVector::zeros(d);
        for t in batch {
            for_each_step(t, gamma, &mut |step, c, r| {
                for h in 0..d {
                    let den = den[step * d + h];
                    let b = if den > 0.0 {
                        num[step * d + h] / den
                    } else {
                        0.0
                    };
                    grad[h] += c[h] * (r - b);
                }
            });
        }
        grad / batch.len() as f64
    }
}

/// Calls `f(t, c_t, γᵗ r_t)` for every step of `t`, with c_t the cumulative score.
fn for_each_step(t: &Trajectory, gamma: f64, f: &mut dyn FnMut(usize, &[f64], f64)) {
    let mut c = t.episode_score.clone();
    let mut g = 1.0;
    for step in 0..t.len() {
        for (ci, si) in c.iter_mut().zip(t.step_score(step)) {
            *ci += si;
        }
        f(step, c.as_slice(), g * t.rewards[step]);
        g *= gamma;
    }
}

impl Learner for Gpomdp {
    fn name(&self) -> &'static str {
        "gpomdp"
    }

    fn min_batch(&self, _dim: usize) -> usize {
        2
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        check_batch("gpomdp", batch, 2)?;
        Ok(vanilla_update(
            Self::gradient(batch, gamma),
            &self.step,
            batch,
            gamma,
        ))
    }
}
