//! Exact quantities of linear-quadratic problems, for checking the learners.
//!
//! - [`ScalarLqr`]: `x' = a x + b u`, reward `−(q x² + r u²)`, `E(x₀²) = p₀`, policy
//!   `u ~ N(k x, σ²)`, θ = (k, σ): the expected return J over a horizon H (or infinite, γ < 1), its
//!   gradient, the Fisher matrix `F = Σₜ γᵗ E[∇log π ∇log πᵀ]` and the natural gradient F⁻¹∇J.
//!   With γ = 1 this F is eNAC's regression matrix in expectation, so eNAC estimates F⁻¹∇J.
//! - [`DeterministicLq`]: a deterministic n-state LQR under u = K x from a fixed start, with the
//!   exact gradient of its return with respect to K (forward sensitivities).

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

use crate::error::{Error, Result};

/// A scalar LQR under a Gaussian policy u ~ N(k x, σ²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarLqr {
    /// Dynamics x' = a x + b u.
    pub a: f64,
    /// Input gain.
    pub b: f64,
    /// State cost weight.
    pub q: f64,
    /// Action cost weight.
    pub r: f64,
    /// E(x₀²).
    pub p0: f64,
    /// Horizon in steps; `None` for an infinite horizon (needs γ < 1).
    pub horizon: Option<usize>,
    /// Discount γ.
    pub gamma: f64,
}

/// J, ∇J and F at one (k, σ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrAnalysis {
    /// Expected return J.
    pub j: f64,
    /// ∇J = (∂J/∂k, ∂J/∂σ).
    pub gradient: Vector2<f64>,
    /// Fisher matrix in (k, σ).
    pub fisher: Matrix2<f64>,
    /// Σₜ γᵗ E(xₜ²) (the discounted state second moment).
    pub state_moment: f64,
}

impl LqrAnalysis {
    /// The natural gradient F⁻¹∇J.
    pub fn natural_gradient(&self) -> Vector2<f64> {
        self.fisher
            .try_inverse()
            .map_or(Vector2::zeros(), |f| f * self.gradient)
    }
}

impl ScalarLqr {
    /// The paper's example as the `lqr` task runs it: x' = x + u, cost x² + 0.1u², E(x₀²) = 1,
    /// 20 steps, γ = 1.
    pub fn paper() -> Self {
        Self {
            a: 1.0,
            b: 1.0,
            q: 1.0,
            r: 0.1,
            p0: 1.0,
            horizon: Some(20),
            gamma: 1.0,
        }
    }

    /// J, ∇J and F at (k, σ); an error when the infinite-horizon return diverges.
    pub fn analyse(&self, k: f64, sigma: f64) -> Result<LqrAnalysis> {
        let m = self.a + self.b * k;
        let steps = match self.horizon {
            Some(h) => h,
            None => {
                if !(self.gamma < 1.0 && self.gamma * m * m < 1.0) {
                    return Err(Error::invalid(
                        "k",
                        format!(
                            "the infinite-horizon return diverges at k = {k} (γ m² = {})",
                            self.gamma * m * m
                        ),
                    ));
                }
                // Until γᵗ falls below 1e-16 of its start.
                ((1e-16f64).ln() / self.gamma.ln()).ceil() as usize + 1
            }
        };
        let (mut p, mut dpk, mut dps) = (self.p0, 0.0, 0.0);
        let (mut j, mut djk, mut djs) = (0.0, 0.0, 0.0);
        let (mut fk, mut fs, mut moment) = (0.0, 0.0, 0.0);
        let mut g = 1.0;
        let c = self.q + self.r * k * k;
        for _ in 0..steps {
            j -= g * (c * p + self.r * sigma * sigma);
            djk -= g * (2.0 * self.r * k * p + c * dpk);
            djs -= g * (c * dps + 2.0 * self.r * sigma);
            fk += g * p / (sigma * sigma);
            fs += g * 2.0 / (sigma * sigma);
            moment += g * p;
            let next = m * m * p + self.b * self.b * sigma * sigma;
            let next_dk = 2.0 * m * self.b * p + m * m * dpk;
            let next_ds = m * m * dps + 2.0 * self.b * self.b * sigma;
            p = next;
            dpk = next_dk;
            dps = next_ds;
            g *= self.gamma;
        }
        Ok(LqrAnalysis {
            j,
            gradient: Vector2::new(djk, djs),
            fisher: Matrix2::new(fk, 0.0, 0.0, fs),
            state_moment: moment,
        })
    }

    /// Infinite horizon: V(x) = −P x² − const under gain k; P = (q + r k²) / (1 − γ (a + b k)²).
    pub fn value_coefficient(&self, k: f64) -> f64 {
        let m = self.a + self.b * k;
        (self.q + self.r * k * k) / (1.0 - self.gamma * m * m)
    }

    /// Infinite horizon: the gain that is greedy with respect to Q of gain k (Bradtke's policy
    /// improvement), `−γ P a b / (r + γ P b²)`.
    pub fn greedy_gain(&self, k: f64) -> f64 {
        let p = self.value_coefficient(k);
        -self.gamma * p * self.a * self.b / (self.r + self.gamma * p * self.b * self.b)
    }

    /// Infinite horizon: the learning rate at which one natural-gradient step on k lands exactly
    /// on the greedy gain: α = 1 / (2 σ² (r + γ P b²)) — one over the curvature −∂²Q/∂u² times 2σ².
    pub fn greedy_learning_rate(&self, k: f64, sigma: f64) -> f64 {
        let p = self.value_coefficient(k);
        1.0 / (2.0 * sigma * sigma * (self.r + self.gamma * p * self.b * self.b))
    }
}

/// One point of the gradient fields of Fig. 1.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FieldPoint {
    /// Gain k.
    pub k: f64,
    /// Exploration σ.
    pub sigma: f64,
    /// Expected return J.
    pub j: f64,
    /// Vanilla gradient ∇J = (∂J/∂k, ∂J/∂σ).
    pub vanilla: [f64; 2],
    /// Natural gradient F⁻¹∇J.
    pub natural: [f64; 2],
}

impl ScalarLqr {
    /// The vanilla and natural gradient fields on an `nk` × `ns` grid over k ∈ `k_range`,
    /// σ ∈ `sigma_range`; points where the return diverges are left out.
    pub fn gradient_field(
        &self,
        k_range: [f64; 2],
        sigma_range: [f64; 2],
        nk: usize,
        ns: usize,
    ) -> Vec<FieldPoint> {
        let at = |r: [f64; 2], i: usize, n: usize| {
            if n <= 1 {
                r[0]
            } else {
                r[0] + (r[1] - r[0]) * i as f64 / (n - 1) as f64
            }
        };
        let mut out = Vec::with_capacity(nk * ns);
        for i in 0..nk {
            for j in 0..ns {
                let (k, sigma) = (at(k_range, i, nk), at(sigma_range, j, ns));
                if let Ok(a) = self.analyse(k, sigma) {
                    let n = a.natural_gradient();
                    out.push(FieldPoint {
                        k,
                        sigma,
                        j: a.j,
                        vanilla: [a.gradient[0], a.gradient[1]],
                        natural: [n[0], n[1]],
                    });
                }
            }
        }
        out
    }
}

/// A deterministic LQR `x' = A x + B u` under u = K x from a fixed x₀; reward −(xᵀQx + uᵀRu).
#[derive(Clone, Debug, PartialEq)]
pub struct DeterministicLq {
    /// A (n × n).
    pub a: DMatrix<f64>,
    /// B (n × m).
    pub b: DMatrix<f64>,
    /// Q (n × n).
    pub q: DMatrix<f64>,
    /// R (m × m).
    pub r: DMatrix<f64>,
    /// x₀.
    pub x0: DVector<f64>,
    /// Steps.
    pub horizon: usize,
    /// Discount γ.
    pub gamma: f64,
}

impl DeterministicLq {
    /// The return and its gradient with respect to K (row-major, m · n entries).
    pub fn return_and_gradient(&self, k: &DMatrix<f64>) -> (f64, DVector<f64>) {
        let (n, m) = (self.a.nrows(), self.b.ncols());
        let closed = &self.a + &self.b * k;
        let cost = &self.q + k.transpose() * &self.r * k;
        let mut x = self.x0.clone();
        // Sensitivities ∂x/∂K_p, one column per entry p = (i, j) of K.
        let mut s = DMatrix::<f64>::zeros(n, m * n);
        let mut j = 0.0;
        let mut grad = DVector::zeros(m * n);
        let mut g = 1.0;
        for _ in 0..self.horizon {
            j -= g * (x.transpose() * &cost * &x)[0];
            let cx = &cost * &x;
            let rkx = &self.r * k * &x;
            for p in 0..m * n {
                let (i, jj) = (p / n, p % n);
                // d(xᵀ(Q + KᵀRK)x)/dK_p = 2 xᵀ(Q + KᵀRK) s_p + 2 x_j (R K x)_i.
                let ds = 2.0 * cx.dot(&s.column(p)) + 2.0 * x[jj] * rkx[i];
                grad[p] -= g * ds;
            }
            let mut next_s = &closed * &s;
            for p in 0..m * n {
                let (i, jj) = (p / n, p % n);
                let mut col = next_s.column_mut(p);
                col.axpy(x[jj], &self.b.column(i), 1.0);
            }
            s = next_s;
            x = &closed * &x;
            g *= self.gamma;
        }
        (j, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_gradient_matches_finite_differences() {
        for lqr in [
            ScalarLqr::paper(),
            ScalarLqr {
                horizon: None,
                gamma: 0.9,
                ..ScalarLqr::paper()
            },
        ] {
            let (k, s) = (-0.6, 0.4);
            let an = lqr.analyse(k, s).unwrap();
            let h = 1e-6;
            let dk =
                (lqr.analyse(k + h, s).unwrap().j - lqr.analyse(k - h, s).unwrap().j) / (2.0 * h);
            let ds =
                (lqr.analyse(k, s + h).unwrap().j - lqr.analyse(k, s - h).unwrap().j) / (2.0 * h);
            assert!(
                (dk - an.gradient[0]).abs() < 1e-5 * dk.abs().max(1.0),
                "{dk} vs {}",
                an.gradient[0]
            );
            assert!(
                (ds - an.gradient[1]).abs() < 1e-5 * ds.abs().max(1.0),
                "{ds} vs {}",
                an.gradient[1]
            );
        }
    }

    #[test]
    fn deterministic_gradient_matches_finite_differences() {
        let lq = DeterministicLq {
            a: DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]),
            b: DMatrix::from_row_slice(2, 1, &[0.005, 0.1]),
            q: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.1]),
            r: DMatrix::from_row_slice(1, 1, &[0.01]),
            x0: DVector::from_row_slice(&[1.0, 0.5]),
            horizon: 50,
            gamma: 0.98,
        };
        let k = DMatrix::from_row_slice(1, 2, &[-2.0, -1.5]);
        let (_, grad) = lq.return_and_gradient(&k);
        for p in 0..2 {
            let h = 1e-6;
            let (mut kp, mut km) = (k.clone(), k.clone());
            kp[p] += h;
            km[p] -= h;
            let fd = (lq.return_and_gradient(&kp).0 - lq.return_and_gradient(&km).0) / (2.0 * h);
            assert!(
                (fd - grad[p]).abs() < 1e-5 * fd.abs().max(1.0),
                "K{p}: {fd} vs {}",
                grad[p]
            );
        }
    }

    #[test]
    fn riccati_gain_is_stationary_for_the_return() {
        let a = DMatrix::from_row_slice(1, 1, &[1.0]);
        let b = DMatrix::from_row_slice(1, 1, &[1.0]);
        let q = DMatrix::from_row_slice(1, 1, &[1.0]);
        let r = DMatrix::from_row_slice(1, 1, &[0.1]);
        let (k, _) = crate::control::discrete_riccati(&a, &b, &q, &r, 0.9).unwrap();
        let lqr = ScalarLqr {
            horizon: None,
            gamma: 0.9,
            ..ScalarLqr::paper()
        };
        let grad = lqr.analyse(k[(0, 0)], 0.1).unwrap().gradient[0];
        assert!(grad.abs() < 1e-8, "∂J/∂k = {grad} at the Riccati gain {k}");
    }
}
