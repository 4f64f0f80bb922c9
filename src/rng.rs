//! Seeded random streams.
//!
//! One master seed drives a run. Every use of randomness draws from its own stream, named by a
//! purpose and indexed (e.g. update and rollout index), so results never depend on thread count or
//! scheduling: `stream(seed, Purpose::Rollout, &[update, rollout])`. Streams are ChaCha8 generators
//! whose 256-bit key mixes the seed, the purpose and the indices through SplitMix64.
//! Nothing is ever seeded from the operating system.

use rand::{RngExt as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The generator every random draw in nac-sim comes from.
pub type Rng = ChaCha8Rng;

/// What a random stream is used for; part of the stream's key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Exploration noise and resets of one rollout.
    Rollout = 1,
    /// Initial policy parameters (random initial policies in benchmarks).
    Init = 2,
    /// Test fixtures and benchmarks' synthetic data.
    Fixture = 3,
    /// Mean-policy evaluation rollouts (start states of stochastic tasks).
    Evaluation = 4,
    /// Starting points of deterministic searches (inverse-kinematics restarts).
    Search = 5,
}

/// SplitMix64: a bijective mixer, used to spread seeds and indices over the key.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The stream for `purpose` and `indices` under the master `seed`.
pub fn stream(seed: u64, purpose: Purpose, indices: &[u64]) -> Rng {
    let mut state = splitmix64(seed ^ splitmix64(purpose as u64));
    for &index in indices {
        state = splitmix64(state ^ splitmix64(index.wrapping_add(0x632B_E59B_D9B4_E019)));
    }
    let mut key = [0u8; 32];
    for (i, chunk) in key.chunks_exact_mut(8).enumerate() {
        state = splitmix64(state.wrapping_add(i as u64));
        chunk.copy_from_slice(&state.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

/// One standard normal draw (Box-Muller on two uniform draws in (0, 1]).
pub fn standard_normal(rng: &mut Rng) -> f64 {
    // 53-bit uniforms; `1 - u` keeps the logarithm's argument in (0, 1].
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// One uniform draw in `[low, high)`.
pub fn uniform(rng: &mut Rng, low: f64, high: f64) -> f64 {
    low + (high - low) * rng.random::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4)
            .map(|_| stream(7, Purpose::Rollout, &[1, 2]).random())
            .collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let mut s1 = stream(7, Purpose::Rollout, &[1, 2]);
        let mut s2 = stream(7, Purpose::Rollout, &[2, 1]);
        let mut s3 = stream(8, Purpose::Rollout, &[1, 2]);
        let mut s4 = stream(7, Purpose::Init, &[1, 2]);
        let x1: u64 = s1.random();
        assert_ne!(x1, s2.random::<u64>());
        assert_ne!(x1, s3.random::<u64>());
        assert_ne!(x1, s4.random::<u64>());
    }

    #[test]
    fn standard_normal_has_unit_moments() {
        let mut rng = stream(1, Purpose::Fixture, &[]);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.015, "variance {var}");
    }
}
