//! The canonical system's phase and the normalised Gaussian basis over it.

/// Normalised Gaussian basis functions over the phase x ∈ (0, 1], centred at equal steps of time.
#[derive(Clone, Debug, PartialEq)]
pub struct Basis {
    /// Phase decay α_x of the canonical system.
    pub alpha_x: f64,
    /// Centres cᵢ in phase: cᵢ = exp(−α_x · i / (n − 1)), so equally spaced in t/τ ∈ [0, 1].
    pub centers: Vec<f64>,
    /// Inverse squared widths hᵢ, set so that neighbouring Gaussians cross at about half height.
    pub widths: Vec<f64>,
}

impl Basis {
    /// `count` ≥ 1 basis functions for phase decay `alpha_x` > 0.
    pub fn new(count: usize, alpha_x: f64) -> Self {
        let count = count.max(1);
        let centers: Vec<f64> = (0..count)
            .map(|i| {
                let s = if count == 1 {
                    0.0
                } else {
                    i as f64 / (count - 1) as f64
                };
                (-alpha_x * s).exp()
            })
            .collect();
        let mut widths: Vec<f64> = centers
            .windows(2)
            .map(|w| {
                let d = (w[0] - w[1]).abs();
                // exp(-h (d/2)²) = 1/2 at mid-point: h = 4 ln 2 / d².
                4.0 * std::f64::consts::LN_2 / (d * d)
            })
            .collect();
        let last = widths.last().copied().unwrap_or(1.0);
        widths.push(last);
        Self {
            alpha_x,
            centers,
            widths,
        }
    }

    /// Number of basis functions.
    pub fn len(&self) -> usize {
        self.centers.len()
    }

    /// Whether there are no basis functions (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.centers.is_empty()
    }

    /// Phase at time `t` (s) of a movement of duration `tau` (s).
    pub fn phase(&self, t: f64, tau: f64) -> f64 {
        (-self.alpha_x * t / tau).exp()
    }

    /// The features φᵢ(x) = ψᵢ(x) x / Σⱼ ψⱼ(x) into `out` (length [`Self::len`]).
    pub fn features(&self, x: f64, out: &mut [f64]) {
        let mut sum = 0.0;
        for (o, (c, h)) in out.iter_mut().zip(self.centers.iter().zip(&self.widths)) {
            let d = x - c;
            *o = (-h * d * d).exp();
            sum += *o;
        }
        // The nearest Gaussian never underflows for x in (0, 1], but guard the tails anyway.
        let scale = if sum > 1e-300 { x / sum } else { 0.0 };
        for o in out.iter_mut() {
            *o *= scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn features_are_normalised_times_phase() {
        let b = Basis::new(10, 4.6);
        let mut f = vec![0.0; 10];
        for &x in &[1.0, 0.5, 0.1, 0.0101] {
            b.features(x, &mut f);
            let sum: f64 = f.iter().sum();
            assert!((sum - x).abs() < 1e-12, "x = {x}: sum {sum}");
            assert!(f.iter().all(|v| *v >= 0.0));
        }
        // The first basis function dominates at the start, the last at the end.
        b.features(1.0, &mut f);
        assert!(f[0] > f[1]);
        b.features(b.phase(1.0, 1.0), &mut f);
        assert!(f[9] > f[8]);
    }
}
