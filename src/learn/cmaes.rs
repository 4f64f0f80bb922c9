//! Separable CMA-ES (sep-CMA-ES: Ros & Hansen, PPSN 2008; the update of Hansen's tutorial,
//! arXiv:1604.00772, with a diagonal covariance): an evolution strategy over the policy's mean
//! parameters, the baseline DMP users run beside policy gradients (Stulp & Sigaud, ICML 2012).
//!
//! The policy's parameter exploration is the search distribution N(m, σ² diag C): the learner
//! ranks each batch by return, moves the mean to the weighted mean of the best half, and adapts
//! σ (cumulative step-size adaptation) and C (rank-one and rank-μ updates), which it hands back
//! as the new per-parameter exploration σ·√C. The step is CMA-ES's own; the configured step rule
//! does not apply. A diagonal C keeps the cost linear in dim θ (56 here) and, with the sep-CMA
//! learning rates ×(n + 2)/3, learns it in a few hundred episodes.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::power::require_parameter_draws;
use crate::learn::{Diagnostics, Learner, LearnerState, Update, check_batch};
use crate::policy::{Exploration, Policy};
use crate::rollout::Trajectory;

/// The CMA-ES learner.
#[derive(Clone, Debug, Default)]
pub struct Cmaes {
    state: Option<CmaState>,
}

/// CMA-ES's state between updates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CmaState {
    /// Global step size σ.
    sigma: f64,
    /// Diagonal of C.
    c: DVector<f64>,
    /// Evolution path of σ.
    p_sigma: DVector<f64>,
    /// Evolution path of C.
    p_c: DVector<f64>,
    /// Generations so far.
    generation: u64,
}

impl Cmaes {
    /// CMA-ES; its state starts from the policy's exploration when the run starts.
    pub fn new() -> Self {
        Self::default()
    }
}

/// The recombination weights of the best μ = ⌊λ/2⌋ of λ, and μ_eff.
fn weights(lambda: usize) -> (Vec<f64>, f64) {
    let mu = (lambda / 2).max(1);
    let raw: Vec<f64> = (1..=mu)
        .map(|i| (mu as f64 + 0.5).ln() - (i as f64).ln())
        .collect();
    let sum: f64 = raw.iter().sum();
    let w: Vec<f64> = raw.iter().map(|x| x / sum).collect();
    let mu_eff = 1.0 / w.iter().map(|x| x * x).sum::<f64>();
    (w, mu_eff)
}

impl Learner for Cmaes {
    fn name(&self) -> &'static str {
        "cmaes"
    }

    fn takes_steps(&self) -> bool {
        false
    }

    fn min_batch(&self, _dim: usize) -> usize {
        2
    }

    fn start(&mut self, policy: &Policy) -> Result<()> {
        if self.state.is_some() {
            return Ok(());
        }
        let Exploration::Parameter { sigma } = &policy.exploration else {
            return Err(Error::Learner {
                learner: "cmaes",
                message: "adapts parameter exploration: use parameter exploration".into(),
            });
        };
        // The initial covariance is the policy's own exploration: σ on each weight (one value for
        // all, or one each) and each episodic parameter's own σ (a log-duration's 0.1, not the
        // weights' 3: sharing theirs sent a learned duration to its bound in one generation).
        let n = policy.dim();
        let gains = policy.gain_dim();
        let s = |i: usize| {
            if i >= gains && sigma.len() < n {
                policy.episodic_sigma[i - gains]
            } else if sigma.len() == 1 {
                sigma[0]
            } else {
                sigma[i]
            }
        };
        self.state = Some(CmaState {
            sigma: 1.0,
            c: DVector::from_iterator(n, (0..n).map(|i| s(i) * s(i))),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            generation: 0,
        });
        Ok(())
    }

    fn state(&self) -> LearnerState {
        self.state
            .clone()
            .map_or(LearnerState::None, LearnerState::Cmaes)
    }

    fn restore(&mut self, state: LearnerState) -> Result<()> {
        match state {
            LearnerState::Cmaes(s) => {
                self.state = Some(s);
                Ok(())
            }
            LearnerState::None => {
                self.state = None;
                Ok(())
            }
            other => Err(other.not_for("cmaes")),
        }
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        let n = check_batch("cmaes", batch, 2)?;
        require_parameter_draws("cmaes", batch)?;
        let st = self.state.as_mut().ok_or_else(|| Error::Learner {
            learner: "cmaes",
            message: "updated before the run started".into(),
        })?;
        if st.c.len() != n {
            return Err(Error::Learner {
                learner: "cmaes",
                message: format!("state of dimension {} for dim θ = {n}", st.c.len()),
            });
        }
        let lambda = batch.len();
        let (w, mu_eff) = weights(lambda);
        let nf = n as f64;
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let sep = (nf + 2.0) / 3.0;
        let c_1 = (sep * 2.0 / ((nf + 1.3).powi(2) + mu_eff)).min(1.0);
        let c_mu = (sep * 2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff))
            .min(1.0 - c_1)
            .max(0.0);
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));

        let returns: Vec<f64> = batch.iter().map(|t| t.discounted_return(gamma)).collect();
        let mut order: Vec<usize> = (0..lambda).collect();
        order.sort_by(|&a, &b| returns[b].total_cmp(&returns[a]));
        let sqrt_c = st.c.map(f64::sqrt);
        let ys: Vec<DVector<f64>> = order[..w.len()]
            .iter()
            .map(|&i| &batch[i].perturbation / st.sigma)
            .collect();
        let mut y_w = DVector::zeros(n);
        for (wi, y) in w.iter().zip(&ys) {
            y_w.axpy(*wi, y, 1.0);
        }
        let step = &y_w * st.sigma;
        st.p_sigma = &st.p_sigma * (1.0 - c_sigma)
            + y_w.component_div(&sqrt_c) * (c_sigma * (2.0 - c_sigma) * mu_eff).sqrt();
        let norm_ps = st.p_sigma.norm();
        st.generation += 1;
        let decay = 1.0 - (1.0 - c_sigma).powi(2 * st.generation as i32);
        let h_sigma = norm_ps / decay.max(1e-300).sqrt() < (1.4 + 2.0 / (nf + 1.0)) * chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        st.p_c = &st.p_c * (1.0 - c_c) + &y_w * (h * (c_c * (2.0 - c_c) * mu_eff).sqrt());
        let mut rank_mu = DVector::zeros(n);
        for (wi, y) in w.iter().zip(&ys) {
            rank_mu += y.component_mul(y) * *wi;
        }
        let c_old = st.c.clone();
        st.c = &c_old * (1.0 - c_1 - c_mu)
            + (st.p_c.component_mul(&st.p_c) + &c_old * ((1.0 - h) * c_c * (2.0 - c_c))) * c_1
            + rank_mu * c_mu;
        st.sigma *= ((c_sigma / d_sigma) * (norm_ps / chi_n - 1.0)).exp();
        let exploration: Vec<f64> = st.c.iter().map(|c| st.sigma * c.sqrt()).collect();
        if !exploration
            .iter()
            .chain(step.iter())
            .all(|v| v.is_finite() && v.abs() < 1e12)
            || exploration.iter().any(|s| *s <= 0.0)
        {
            return Err(Error::Learner {
                learner: "cmaes",
                message: "the search distribution degenerated".into(),
            });
        }
        Ok(Update {
            diagnostics: Diagnostics {
                gradient_norm: y_w.norm(),
                step_norm: step.norm(),
                angle_deg: None,
                value_estimate: Some(returns.iter().sum::<f64>() / lambda as f64),
                trajectories: lambda,
            },
            gradient: y_w,
            step: Some(step),
            exploration: Some(exploration),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search distribution starts as the policy's exploration: the weights' σ on the weights
    /// and each episodic parameter's own σ on it, whether the weights' σ is one value or one each.
    #[test]
    fn the_initial_covariance_is_the_policys_exploration_episodic_parameters_included() {
        for sigma in [vec![3.0], vec![3.0, 2.0, 1.0, 4.0]] {
            let policy = Policy::new(
                2,
                2,
                vec![0.0; 4],
                Exploration::Parameter {
                    sigma: sigma.clone(),
                },
                3.0,
            )
            .unwrap()
            .with_episodic(vec![0.0, 0.0], vec![0.1, 0.02])
            .unwrap();
            let mut cmaes = Cmaes::new();
            cmaes.start(&policy).unwrap();
            let c = &cmaes.state.as_ref().unwrap().c;
            let weights: Vec<f64> = (0..4).map(|i| sigma[i % sigma.len()].powi(2)).collect();
            assert_eq!(c.as_slice()[..4], weights[..], "{sigma:?}");
            assert!(
                (c[4] - 0.01).abs() < 1e-15 && (c[5] - 0.0004).abs() < 1e-15,
                "{c}"
            );
        }
    }
}
