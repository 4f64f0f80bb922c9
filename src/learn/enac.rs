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
use crate::learn::{Diagnostics, Learner, LearnerState, StepRule, Update, angle_deg, check_batch};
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
    /// Σ cᵢ Rᵢ², for the residual a regularised solve is scored by (0 in statistics saved
    /// before it was kept).
    #[serde(default)]
    pub rr: f64,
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
            self.rr = 0.0;
        }
        let mut row = DVector::zeros(d + 1);
        row.rows_mut(0, d).copy_from(psi);
        row[d] = 1.0;
        self.phi.ger(c, &row, &row, 1.0);
        self.b.axpy(c * r, &row, 1.0);
        self.rr += c * r * r;
        self.rows += 1;
    }

    /// Scales every row's weight by `beta` (0 clears).
    pub fn forget(&mut self, beta: f64) {
        if beta == 0.0 {
            *self = Self::default();
        } else {
            self.phi *= beta;
            self.b *= beta;
            self.rr *= beta;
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
    ridge: bool,
    statistics: EnacStatistics,
    history: VecDeque<DVector<f64>>,
}

/// eNAC's statistics between batches.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnacState {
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
            ridge: false,
            statistics: EnacStatistics::default(),
            history: VecDeque::new(),
        }
    }

    /// Leaves trajectories the task scored with a penalty ([`Trajectory::penalised`]) out of the
    /// regression: their return is a constant, not the value of the swing, and fitted as one it
    /// tilts w away from wherever the penalty lies (the baseball task's tee, beside the best
    /// swing).
    pub fn excluding_penalised(mut self, exclude: bool) -> Self {
        self.exclude_penalised = exclude;
        self
    }

    /// Solves the regression by [`Enac::solve_ridge`] instead of the plain least squares, and
    /// so steps from its second row on rather than waiting for dim θ + 1 (a 13-joint chain's
    /// primitive has 105 unknowns: 11 batches of 10 per estimate, all of them lost when a line
    /// search rejects the step).
    pub fn with_ridge(mut self, ridge: bool) -> Self {
        self.ridge = ridge;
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
        let mut equilibrated = s.phi.clone();
        let scale = equilibrate(&mut equilibrated);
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

/// Scales the symmetric `m` to D m D with D = diag(m)^(-1/2) (0 where a diagonal entry is not
/// positive), in place, and returns D's diagonal: Φ's columns differ in scale as 1/σ² does.
fn equilibrate(m: &mut DMatrix<f64>) -> DVector<f64> {
    let n = m.nrows();
    let scale = DVector::from_iterator(
        n,
        (0..n).map(|k| {
            let v = m[(k, k)];
            if v > 0.0 { 1.0 / v.sqrt() } else { 0.0 }
        }),
    );
    for i in 0..n {
        for k in 0..n {
            m[(i, k)] *= scale[i] * scale[k];
        }
    }
    scale
}

/// The ridge penalties [`Enac::solve_ridge`] scores, relative to the equilibrated regression's
/// mean eigenvalue (1): 0 and 10⁻⁶ to 10³ in 64 log-spaced steps.
const RIDGE_GRID: (f64, f64, usize) = (-6.0, 3.0, 64);

/// A ridge solution of eNAC's regression.
#[derive(Clone, Debug, PartialEq)]
pub struct RidgeSolution {
    /// w and J.
    pub solution: EnacSolution,
    /// The penalty λ generalized cross-validation chose, relative to the equilibrated
    /// regression's mean eigenvalue (0: the plain least-squares estimate).
    pub lambda: f64,
}

impl Enac {
    /// Solves the regression with a ridge penalty λ‖D⁻¹w‖² on w (D equilibrates the scores'
    /// columns; J is not penalised), λ chosen by generalized cross-validation (Golub, Heath &
    /// Wahba 1979, Technometrics 21(2)): the λ of least `n·RSS(λ) / (n − df(λ))²` with
    /// n = Σ cᵢ and df the fit's degrees of freedom. With rows to spare it is the paper's
    /// estimate or close to it; with fewer rows than unknowns (a long chain's first batches)
    /// it still gives an estimate, which tends to the baseline-corrected vanilla gradient
    /// Σ cᵢ ψᵢ (Rᵢ − J̄) as λ grows. Needs two rows.
    pub fn solve_ridge(s: &EnacStatistics) -> Result<RidgeSolution> {
        Self::solve_ridge_if_scorable(s)?.ok_or_else(|| Error::Learner {
            learner: "enac",
            message: format!(
                "no ridge penalty leaves degrees of freedom to score ({} rows)",
                s.rows
            ),
        })
    }

    /// [`Self::solve_ridge`], or `None` when generalized cross-validation has no penalty to score
    /// because the rows' weight, Σ cᵢ, leaves no degree of freedom beyond the fit's (two rows
    /// forgotten by β a few times: the learner then waits for new rows).
    fn solve_ridge_if_scorable(s: &EnacStatistics) -> Result<Option<RidgeSolution>> {
        let d = s.phi.nrows().saturating_sub(1);
        let n = if d == 0 { 0.0 } else { s.phi[(d, d)] };
        if s.rows < 2 || d == 0 || n <= 0.0 {
            return Err(Error::Learner {
                learner: "enac",
                message: format!("a ridge estimate needs two rollouts, has {}", s.rows),
            });
        }
        // J eliminated: the scores and returns centred on their weighted means.
        let sum_psi = s.phi.view((0, d), (d, 1)).column(0).into_owned();
        let sum_r = s.b[d];
        let mut centred = s.phi.view((0, 0), (d, d)).into_owned();
        centred.ger(-1.0 / n, &sum_psi, &sum_psi, 1.0);
        let mut moment = s.b.rows(0, d).into_owned();
        moment.axpy(-sum_r / n, &sum_psi, 1.0);
        let spread = s.rr - sum_r * sum_r / n;
        let scale = equilibrate(&mut centred);
        let moment = moment.component_mul(&scale);
        let eigen = centred.symmetric_eigen();
        let values: Vec<f64> = eigen.eigenvalues.iter().map(|e| e.max(0.0)).collect();
        let projected = eigen.eigenvectors.transpose() * &moment;
        let largest = values.iter().copied().fold(0.0, f64::max);
        if !largest.is_finite() || largest <= 0.0 {
            return Err(Error::Learner {
                learner: "enac",
                message: "the scores do not vary across rollouts".into(),
            });
        }
        let floor = largest * 1e-13 * d as f64;
        // GCV of penalty λ (relative to the mean eigenvalue, trace / d = 1 for unit diagonals).
        let mean_value = values.iter().sum::<f64>() / d as f64;
        let score = |lambda: f64| -> Option<f64> {
            let l = lambda * mean_value;
            let mut rss = spread;
            let mut df = 1.0;
            for (e, q) in values.iter().zip(projected.iter()) {
                if *e <= floor && l == 0.0 {
                    continue;
                }
                rss -= q * q * (e + 2.0 * l) / ((e + l) * (e + l));
                df += e / (e + l);
            }
            let left = n - df;
            (left > 0.5).then(|| n * rss.max(0.0) / (left * left))
        };
        let (lo, hi, steps) = RIDGE_GRID;
        let Some(lambda) = std::iter::once(0.0)
            .chain((0..steps).map(|k| 10f64.powf(lo + (hi - lo) * k as f64 / (steps - 1) as f64)))
            .filter_map(|l| score(l).filter(|g| g.is_finite()).map(|g| (l, g)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(l, _)| l)
        else {
            return Ok(None);
        };
        let l = lambda * mean_value;
        let coefficients = DVector::from_iterator(
            d,
            values.iter().zip(projected.iter()).map(|(e, q)| {
                if *e <= floor && l == 0.0 {
                    0.0
                } else {
                    q / (e + l)
                }
            }),
        );
        let w = (&eigen.eigenvectors * coefficients).component_mul(&scale);
        let j = (sum_r - sum_psi.dot(&w)) / n;
        if !w.iter().all(|v| v.is_finite()) || !j.is_finite() {
            return Err(Error::Learner {
                learner: "enac",
                message: "the ridge regression gave a non-finite solution".into(),
            });
        }
        Ok(Some(RidgeSolution {
            solution: EnacSolution { w, j },
            lambda,
        }))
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
        } else if self.ridge {
            2
        } else {
            dim + 1
        }
    }

    fn state(&self) -> LearnerState {
        LearnerState::Enac(EnacState {
            statistics: self.statistics.clone(),
            history: self.history.iter().cloned().collect(),
        })
    }

    fn restore(&mut self, state: LearnerState) -> Result<()> {
        match state {
            LearnerState::Enac(s) => {
                self.statistics = s.statistics;
                self.history = s.history.into();
                Ok(())
            }
            LearnerState::None => Ok(()),
            other => Err(other.not_for("enac")),
        }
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
        let needed = if self.ridge { 2 } else { d + 1 };
        // Still collecting rows for a first estimate: too few, or (ridge) too little weight left
        // after forgetting for cross-validation to score a penalty.
        let rows = self.statistics.rows;
        let collecting = || Update {
            step: None,
            gradient: DVector::zeros(d),
            exploration: None,
            diagnostics: Diagnostics {
                trajectories: rows,
                ..Diagnostics::default()
            },
        };
        if self.statistics.rows < needed {
            return Ok(collecting());
        }
        let solution = if self.ridge {
            match Self::solve_ridge_if_scorable(&self.statistics)? {
                Some(ridge) => ridge.solution,
                None => return Ok(collecting()),
            }
        } else {
            Self::solve_statistics(&self.statistics)?
        };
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
