//! Episodic Natural Actor-Critic (Peters & Schaal 2008, Table 2, Eq. 12).
//!
//! Each trajectory gives one regression row `[ψᵢᵀ, 1] · [w; J] = Rᵢ` with
//! `ψᵢ = Σₜ γᵗ ∇θ log π(uₜ|xₜ)` (plus the score of a per-episode parameter draw) and
//! `Rᵢ = Σₜ γᵗ rₜ`. With the compatible approximation the natural gradient is w; J is the
//! baseline. The regression is carried as its sufficient statistics, Table 2's
//! `Φ = Σᵢ cᵢ φ̂ᵢφ̂ᵢᵀ` and `b = Σᵢ cᵢ φ̂ᵢ Rᵢ` with `φ̂ᵢ = [ψᵢ; 1]`, so that rollouts accumulate across
//! batches at a fixed cost of (dim θ + 1)² numbers; `[w; J] = Φ⁺b` (pseudo-inverse with a rank
//! check) needs dim θ + 1 independent rows. Optionally the actor waits until the angle between w
//! and the estimate τ batches earlier is at most ε; after an actor step the statistics are scaled
//! by the forgetting factor β (0: start afresh). Optionally the rows of rollouts the task scored
//! with a penalty instead of a measurement are left out ([`Enac::excluding_penalised`]).

use std::collections::VecDeque;

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::learn::{Diagnostics, Learner, StepRule, Update, angle_deg, check_batch};
use crate::rollout::Trajectory;

/// The regression's sufficient statistics.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnacStatistics {
    /// Φ = Σ cᵢ φ̂ᵢφ̂ᵢᵀ, (dim θ + 1)², empty before the first row.
    pub phi: DMatrix<f64>,
    /// b = Σ cᵢ φ̂ᵢ Rᵢ.
    pub b: DVector<f64>,
    /// Rows added since the statistics were last cleared (whatever their weights).
    pub rows: usize,
}

impl EnacStatistics {
    /// Adds the row (ψ, R) with weight 1.
    pub fn add(&mut self, psi: &DVector<f64>, r: f64) {
        self.add_weighted(psi, r, 1.0);
    }

    /// Adds the row (ψ, R) with weight `c`.
    pub fn add_weighted(&mut self, psi: &DVector<f64>, r: f64, c: f64) {
        let d = psi.len();
        if self.phi.nrows() != d + 1 {
            self.phi = DMatrix::zeros(d + 1, d + 1);
            self.b = DVector::zeros(d + 1);
            self.rows = 0;
        }
        let mut row = DVector::zeros(d + 1);
        row.rows_mut(0, d).copy_from(psi);
        row[d] = 1.0;
        self.phi.ger(c, &row, &row, 1.0);
        self.b.axpy(c * r, &row, 1.0);
        self.rows += 1;
    }

    /// Scales every row's weight by `beta` (0 clears).
    pub fn forget(&mut self, beta: f64) {
        if beta == 0.0 {
            *self = Self::default();
        } else {
            self.phi *= beta;
            self.b *= beta;
        }
    }

    /// The Fisher estimate Σ cᵢψᵢψᵢᵀ / Σ cᵢ (the top-left block of Φ over its corner).
    pub fn fisher(&self) -> DMatrix<f64> {
        let d = self.phi.nrows().saturating_sub(1);
        let total = if d == 0 { 0.0 } else { self.phi[(d, d)] };
        if total > 0.0 {
            self.phi.view((0, 0), (d, d)) / total
        } else {
            DMatrix::zeros(d, d)
        }
    }
}

/// The eNAC learner.
#[derive(Clone, Debug)]
pub struct Enac {
    step: StepRule,
    convergence_deg: Option<f64>,
    lag: usize,
    forgetting: f64,
    exclude_penalised: bool,
    statistics: EnacStatistics,
    history: VecDeque<DVector<f64>>,
}

/// eNAC's statistics between batches.
#[derive(serde::Serialize, serde::Deserialize)]
struct EnacState {
    statistics: EnacStatistics,
    history: Vec<DVector<f64>>,
}

/// The least-squares solution of eNAC's regression.
#[derive(Clone, Debug, PartialEq)]
pub struct EnacSolution {
    /// The natural gradient estimate w.
    pub w: DVector<f64>,
    /// The baseline J.
    pub j: f64,
}

impl Enac {
    /// eNAC with step rule `step`, optional convergence angle (deg) and lag τ, and forgetting β.
    pub fn new(step: StepRule, convergence_deg: Option<f64>, lag: usize, forgetting: f64) -> Self {
        Self {
            step,
            convergence_deg,
            lag: lag.max(1),
            forgetting,
            exclude_penalised: false,
            statistics: EnacStatistics::default(),
            history: VecDeque::new(),
        }
    }

    /// Leaves trajectories the task scored with a penalty ([`Trajectory::penalised`]) out of the
    /// regression: their return is a constant, not the value of the swing, and fitted as one it
    /// tilts w away from wherever the penalty lies (issue 20: the tee beside the best swing).
    pub fn excluding_penalised(mut self, exclude: bool) -> Self {
        self.exclude_penalised = exclude;
        self
    }

    /// Solves `min Σᵢ cᵢ ([ψᵢᵀ, 1][w; J] − Rᵢ)²` for rows (ψᵢ, Rᵢ, cᵢ).
    pub fn solve(rows: &[(DVector<f64>, f64, f64)]) -> Result<EnacSolution> {
        let mut s = EnacStatistics::default();
        for (psi, r, c) in rows {
            s.add_weighted(psi, *r, *c);
        }
        Self::solve_statistics(&s)
    }

    /// Solves `Φ [w; J] = b` by the pseudo-inverse of Φ, refusing a rank below dim θ + 1.
    pub fn solve_statistics(s: &EnacStatistics) -> Result<EnacSolution> {
        let d = s.phi.nrows().saturating_sub(1);
        if s.rows < d + 1 || d == 0 {
            return Err(Error::Learner {
                learner: "enac",
                message: format!(
                    "needs at least dim θ + 1 = {} rollouts for its regression, has {}",
                    d + 1,
                    s.rows
                ),
            });
        }
        // Equilibrate first (Φ's columns differ in scale as 1/σ² does), then the pseudo-inverse
        // of D Φ D with D = diag(Φ)^(-1/2): [w; J] = D (DΦD)⁺ D b.
        let scale = DVector::from_iterator(
            d + 1,
            (0..=d).map(|k| {
                let v = s.phi[(k, k)];
                if v > 0.0 { 1.0 / v.sqrt() } else { 0.0 }
            }),
        );
        let mut equilibrated = s.phi.clone();
        for i in 0..=d {
            for k in 0..=d {
                equilibrated[(i, k)] *= scale[i] * scale[k];
            }
        }
        let eigen = equilibrated.symmetric_eigen();
        let largest = eigen.eigenvalues.max();
        // Φ squares the rows' singular values: a relative 1e-10 on those is 1e-20 here, below
        // f64's resolution, so the cut is at Φ's own round-off.
        let tolerance = largest * 1e-13 * (d + 1) as f64;
        let rank = eigen.eigenvalues.iter().filter(|e| **e > tolerance).count();
        if largest.is_nan() || largest <= 0.0 || rank < d + 1 {
            return Err(Error::Learner {
                learner: "enac",
                message: format!(
                    "the regression is rank-deficient (rank {rank} of {}): the scores do not vary enough across rollouts",
                    d + 1
                ),
            });
        }
        let qtb = eigen.eigenvectors.transpose() * s.b.component_mul(&scale);
        let inverted = DVector::from_iterator(
            d + 1,
            qtb.iter().zip(eigen.eigenvalues.iter()).map(|(q, e)| q / e),
        );
        let solution = (&eigen.eigenvectors * inverted).component_mul(&scale);
        if !solution.iter().all(|v| v.is_finite()) {
            return Err(Error::Learner {
                learner: "enac",
                message: "the regression gave a non-finite solution".into(),
            });
        }
        Ok(EnacSolution {
            w: solution.rows(0, d).into_owned(),
            j: solution[d],
        })
    }
}

impl Learner for Enac {
    fn name(&self) -> &'static str {
        "enac"
    }

    /// One rollout when statistics carry over between batches (an angle test or β > 0): the
    /// actor waits until dim θ + 1 rows are in. Otherwise every batch must be solvable alone.
    fn min_batch(&self, dim: usize) -> usize {
        if self.convergence_deg.is_some() || self.forgetting > 0.0 {
            1
        } else {
            dim + 1
        }
    }

    fn state(&self) -> Result<serde_json::Value> {
        crate::learn::encode_state(
            "enac",
            &EnacState {
                statistics: self.statistics.clone(),
                history: self.history.iter().cloned().collect(),
            },
        )
    }

    fn restore(&mut self, state: serde_json::Value) -> Result<()> {
        let s: EnacState = crate::learn::decode_state("enac", state)?;
        self.statistics = s.statistics;
        self.history = s.history.into();
        Ok(())
    }

    /// Drops the regression's rows: they were taken at policies the run has left.
    fn rejected(&mut self) {
        self.statistics = EnacStatistics::default();
        self.history.clear();
    }

    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update> {
        check_batch("enac", batch, 1)?;
        for t in batch {
            if self.exclude_penalised && t.penalised {
                continue;
            }
            self.statistics
                .add(&t.discounted_score(gamma), t.discounted_return(gamma));
        }
        let d = batch[0].dim;
        if self.statistics.rows < d + 1 {
            // Still collecting rows for a first estimate.
            return Ok(Update {
                step: None,
                gradient: DVector::zeros(d),
                exploration: None,
                diagnostics: Diagnostics {
                    trajectories: self.statistics.rows,
                    ..Diagnostics::default()
                },
            });
        }
        let solution = Self::solve_statistics(&self.statistics)?;
        let w = solution.w;
        let angle = (self.history.len() >= self.lag)
            .then(|| angle_deg(&w, &self.history[self.history.len() - self.lag]));
        self.history.push_back(w.clone());
        while self.history.len() > self.lag {
            self.history.pop_front();
        }
        let converged = match self.convergence_deg {
            None => true,
            Some(eps) => angle.is_some_and(|a| a <= eps),
        };
        let trajectories = self.statistics.rows;
        let step = if converged {
            let step = self.step.step(&w, &self.statistics.fisher());
            // Forget: β = 0 starts afresh, otherwise old rows count β times less.
            self.statistics.forget(self.forgetting);
            self.history.clear();
            Some(step)
        } else {
            None
        };
        Ok(Update {
            diagnostics: Diagnostics {
                gradient_norm: w.norm(),
                step_norm: step.as_ref().map_or(0.0, |s| s.norm()),
                angle_deg: angle,
                value_estimate: Some(solution.j),
                trajectories,
            },
            gradient: w,
            step,
            exploration: None,
        })
    }
}
