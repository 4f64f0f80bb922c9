//! Optimal control of linear systems, the reference the tasks and the checks share: the gain of
//! a discounted linear-quadratic regulator by the discrete Riccati equation. Knows no task and no
//! learner.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// The optimal gain K (u = K x) and value matrix P (V = −xᵀPx) of the discounted LQR
/// `x' = A x + B u`, cost `xᵀQx + uᵀRu`, by iterating the discrete Riccati equation.
pub fn discrete_riccati(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    gamma: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let mut p = q.clone();
    let gain = |p: &DMatrix<f64>| -> Result<DMatrix<f64>> {
        let lhs = r + b.transpose() * p * b * gamma;
        let rhs = b.transpose() * p * a * gamma;
        lhs.lu()
            .solve(&rhs)
            .map(|k| -k)
            .ok_or_else(|| Error::invalid("lqr", "R + γ BᵀPB is singular"))
    };
    for _ in 0..1_000_000 {
        let k = gain(&p)?;
        let closed = a + b * &k;
        let next = q + k.transpose() * r * &k + closed.transpose() * &p * &closed * gamma;
        if !next.iter().all(|v| v.is_finite()) {
            break;
        }
        let change = (&next - &p).abs().max();
        p = next;
        if change <= 1e-12 * p.abs().max().max(1.0) {
            return Ok((gain(&p)?, p));
        }
    }
    Err(Error::invalid(
        "lqr",
        "the Riccati iteration does not converge (no stabilising gain?)",
    ))
}
