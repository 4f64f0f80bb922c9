//! Imitation learning: fit a primitive's weights to a demonstration by ridge regression.

use nalgebra::DMatrix;

use crate::dmp::demonstration::Demonstration;
use crate::dmp::primitive::{Dmp, DmpConfig};
use crate::error::{Error, Result};

/// Fits a primitive to `demo`: y₀ and g are the first and last samples, τ the duration, and the
/// weights solve `min Σₖ (φ(xₖ)ᵀ w − f_target,ₖ)² + λ |w|²` per joint, where
/// `f_target = τ² ÿ − α_z (β_z (g − y) − τ ẏ)` with ẏ, ÿ from central differences of the samples.
pub fn fit_weights(demo: &Demonstration, config: DmpConfig) -> Result<Dmp> {
    demo.validate()
        .map_err(|m| Error::invalid("demonstration", m))?;
    let rows = &demo.positions_rad;
    let n = rows.len();
    let t0 = demo.time_s[0];
    let tau = demo.duration();
    let start = rows[0].clone();
    let goal = rows[n - 1].clone();
    let mut dmp = Dmp::new(config, tau, start, goal)?;
    let dof = dmp.dof();
    let nb = dmp.basis.len();

    let mut phi = DMatrix::<f64>::zeros(n, nb);
    let mut target = DMatrix::<f64>::zeros(n, dof);
    let mut row = vec![0.0; nb];
    let c = dmp.config.clone();
    for k in 0..n {
        let t = demo.time_s[k] - t0;
        dmp.basis.features(dmp.basis.phase(t, tau), &mut row);
        for (i, v) in row.iter().enumerate() {
            phi[(k, i)] = *v;
        }
        for j in 0..dof {
            let (yd, ydd) = derivatives(&demo.time_s, rows, k, j);
            target[(k, j)] =
                tau * tau * ydd - c.alpha_z * (c.beta_z * (dmp.goal[j] - rows[k][j]) - tau * yd);
        }
    }
    let gram = phi.transpose() * &phi;
    let lambda = c.ridge * gram.trace() / nb as f64;
    let regularised = &gram + DMatrix::<f64>::identity(nb, nb) * lambda;
    let rhs = phi.transpose() * target;
    let solution = regularised
        .cholesky()
        .ok_or_else(|| Error::invalid("demonstration", "the imitation regression is singular"))?
        .solve(&rhs);
    dmp.weights = solution.transpose();
    Ok(dmp)
}

/// First and second derivative of joint `j` at sample `k` by (one-sided at the ends) differences on
/// a possibly non-uniform grid; the demonstration starts and ends at rest.
fn derivatives(t: &[f64], rows: &[Vec<f64>], k: usize, j: usize) -> (f64, f64) {
    let n = t.len();
    if k == 0 || k == n - 1 {
        return (0.0, 0.0);
    }
    let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
    let (y0, y1, y2) = (rows[k - 1][j], rows[k][j], rows[k + 1][j]);
    let d0 = (y1 - y0) / h0;
    let d1 = (y2 - y1) / h1;
    let yd = (d0 * h1 + d1 * h0) / (h0 + h1);
    let ydd = 2.0 * (d1 - d0) / (h0 + h1);
    (yd, ydd)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A minimum-jerk movement from 0 to 1 rad in 0.5 s, sampled at 2 ms.
    fn min_jerk_demo() -> Demonstration {
        let n = 251;
        let time_s: Vec<f64> = (0..n).map(|k| k as f64 * 0.002).collect();
        let positions_rad = time_s
            .iter()
            .map(|t| {
                let s = t / 0.5;
                vec![10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5), 0.3]
            })
            .collect();
        Demonstration {
            description: "min-jerk".into(),
            joint_names: vec!["a".into(), "b".into()],
            time_s,
            positions_rad,
        }
    }

    #[test]
    fn imitation_reproduces_the_demonstration() {
        let demo = min_jerk_demo();
        let config = DmpConfig {
            basis_count: 20,
            ..DmpConfig::default()
        };
        let dmp = fit_weights(&demo, config).unwrap();
        let (q, _) = dmp.rollout(1e-3, 500);
        let mut worst: f64 = 0.0;
        for k in (1..500).step_by(10) {
            let t = (k + 1) as f64 * 1e-3;
            let s: f64 = t / 0.5;
            let expected = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            worst = worst.max((q[k][0] - expected).abs());
            assert!((q[k][1] - 0.3).abs() < 1e-9);
        }
        // 20 basis functions reproduce a 1 rad min-jerk reach within 1 % of its amplitude.
        assert!(worst < 0.01, "worst deviation {worst} rad");
    }
}
