//! LSTD-Q(λ) Natural Actor-Critic (Peters & Schaal 2008, Table 1).
//!
//! Per step: `φ̂ₜ = [φ(xₜ); ∇θ log π(uₜ|xₜ)]`, `φ̃ₜ = [φ(xₜ₊₁); 0]`, `z ← λz + φ̂ₜ`,
//! `A ← A + z (φ̂ₜ − γ φ̃ₜ)ᵀ`, `b ← b + z rₜ`; then `[v; w] = A⁻¹ b`. When the angle between w and
//! the previous estimate is at most ε the actor steps along w and the statistics are forgotten by
//! β (`z, A, b ← β z, β A, β b`). φ are the task's critic features; the trace starts afresh with
//! each trajectory, and a terminal state's φ̃ is zero. The actor steps between batches.

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::learn::{
    Diagnostics, Learner, LearnerState, StepRule, Update, angle_deg, check_batch, fisher_estimate,
};
use crate::rollout::Trajectory;

/// The LSTD-Q(λ) NAC learner.
#[derive(Clone, Debug)]
pub struct LstdQ {
    step: StepRule,
    epsilon_deg: f64,
    forgetting: f64,
    lambda: f64,
    a: Option<DMatrix<f64>>,
    b: Option<DVector<f64>>,
    previous: Option<DVector<f64>>,
}

impl LstdQ {
    /// LSTD-Q(λ) NAC with step rule `step`, angle criterion ε (deg), forgetting β and trace λ.
    pub fn new(step: StepRule, epsilon_deg: f64, forgetting: f64, lambda: f64) -> Self {
        Self {
            step,
            epsilon_deg,
            forgetting,
            lambda,
            a: None,
            b: None,
            previous: None,
        }
    }

    fn accumulate(&mut self, t: &Trajectory, gamma: f64) -> Result<()> {
        let (c, d) = (t.critic_dim, t.dim);
        if c == 0 {
            return Err(Error::Learner {
                learner: "lstdq",
                message: "the task offers no critic features".into(),
            });
        }
        if t.step_scores.is_empty() {
            return Err(Error::Learner {
                learner: "lstdq",
                message: "needs per-step action noise (exploration on the actions)".into(),
            });
        }
        let n = c + d;
        let a = self.a.get_or_insert_with(|| DMatrix::zeros(n, n));
        let b = self.b.get_or_insert_with(|| DVector::zeros(n));
        let mut z = DVector::<f64>::zeros(n);
        let mut hat = DVector::<f64>::zeros(n);
        let mut diff = DVector::<f64>::zeros(n);
        for step in 0..t.len() {
            hat.rows_mut(0, c).copy_from_slice(t.critic(step));
            hat.rows_mut(c, d).copy_from_slice(t.step_score(step));
            let last = step + 1 == t.len();
            diff.copy_from(&hat);
            if !(last && t.terminated) {
                let next = t.critic(step + 1);
                for i in 0..c {
                    diff[i] -= gamma * next[i];
                }
            }
            z *= self.lambda;
            z += &hat;
            a.ger(1.0, &z, &diff, 1.0);
            b.axpy(t.rewards[step], &z, 1.0);
        }
        Ok(())
    }
}

/// LSTD-Q's statistics between batches.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LstdState {
    a: Option<DMatrix<f64>>,
    b: Option<DVector<f64>>,
    previous: Option<DVector<f64>>,
}

impl Learner for LstdQ {
    fn name(&self) -> &'static str {
        "lstdq"
    }

    fn state(&self) -> LearnerState {
        LearnerState::Lstdq(LstdState {
            a: self.a.clone(),
            b: self.b.clone(),
            previous: self.previous.clone(),
        })
    }

    fn restore(&mut self, state: LearnerState) -> Result<()> {
        match state {
            LearnerState::Lstdq(s) => {
                self.a = s.a;
                self.b = s.b;
                self.previous = s.previous;
                Ok(())
            }
            LearnerState::None => Ok(()),
            other => Err(other.not_for("lstdq")),
        }
    }

    fn min_batch(&self, _dim: usize) -> usize {
        1
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        let d = check_batch("lstdq", batch, 1)?;
        for t in batch {
            self.accumulate(t, gamma)?;
        }
        let (Some(a), Some(b)) = (&self.a, &self.b) else {
            return Err(Error::Learner {
                learner: "lstdq",
                message: "no statistics".into(),
            });
        };
        let c = a.nrows() - d;
        let Some(solution) = a.clone().lu().solve(b) else {
            // Not enough data for an invertible A yet: keep collecting.
            return Ok(Update {
                step: None,
                gradient: DVector::zeros(d),
                exploration: None,
                diagnostics: Diagnostics::default(),
            });
        };
        let w = solution.rows(c, d).into_owned();
        if !w.iter().all(|v| v.is_finite()) {
            return Err(Error::Learner {
                learner: "lstdq",
                message: "the critic's solution is not finite".into(),
            });
        }
        let angle = self.previous.as_ref().map(|p| angle_deg(&w, p));
        self.previous = Some(w.clone());
        let step = if angle.is_some_and(|a| a <= self.epsilon_deg) {
            let step = self.step.step(&w, &fisher_estimate(batch, gamma));
            if let (Some(a), Some(b)) = (&mut self.a, &mut self.b) {
                *a *= self.forgetting;
                *b *= self.forgetting;
            }
            if self.forgetting == 0.0 {
                self.a = None;
                self.b = None;
            }
            self.previous = None;
            Some(step)
        } else {
            None
        };
        Ok(Update {
            diagnostics: Diagnostics {
                gradient_norm: w.norm(),
                step_norm: step.as_ref().map_or(0.0, |s| s.norm()),
                angle_deg: angle,
                value_estimate: Some(solution[c - 1]),
                trajectories: batch.len(),
            },
            gradient: w,
            step,
            exploration: None,
        })
    }
}
