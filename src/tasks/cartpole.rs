//! The cart-pole of the paper's Section 4.1.
//!
//! State x = [cart position (m), cart velocity (m/s), pole angle θ (rad), pole rate (rad/s)], θ
//! measured from upright and positive when the pole leans towards −x; action u = horizontal force
//! on the cart (N), positive towards +x, held for one 1/60 s step (zero-order hold, integrated by
//! RK4 integration steps). The pole is a point mass m at distance l from the pivot (massless rod).
//! Reward −(xᵀQx + uᵀRu) per step, Q = diag(1.25, 1, 12, 0.25), R = 0.01, discount 0.99. When
//! |θ| > π/6 or |x| > 1.5 m the system is reset to a fresh start state and the episode goes on
//! (a continuing task with resets, as in the paper).
//!
//! Conventions found by reproducing the paper's optimum (see [`CartPole::optimal_gain`]): with
//! this point-mass pole, zero-order-hold dynamics at 60 Hz, γ = 0.99 and the per-step cost above,
//! a discrete Riccati iteration gives u = K x with K = [5.77, 11.22, −82.24, −21.34], within 1.2 %
//! of the paper's [5.71, 11.3, −82.1, −21.6]. A rod pole (inertia ⅓ m (2l)² about the pivot) or
//! another discount misses it by 25 % or more.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::control::discrete_riccati;
use crate::error::{Error, Result, check_range};
use crate::rng::{Rng, uniform};
use crate::tasks::lqr::quadratic_features;
use crate::tasks::{NoStats, Step, Task};

/// Physical constants and the cost. SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CartPoleConfig {
    /// Distance from the pivot to the pole's mass (m). Default 0.75.
    pub pole_length: f64,
    /// Pole mass (kg). Default 0.15.
    pub pole_mass: f64,
    /// Cart mass (kg). Default 1.0.
    pub cart_mass: f64,
    /// Gravity (m/s²). Default 9.81.
    pub gravity: f64,
    /// Control rate (Hz). Default 60.
    pub rate_hz: f64,
    /// RK4 integration steps per control step. Default 10.
    #[serde(alias = "substeps")]
    pub integration_steps: usize,
    /// Diagonal of Q. Default [1.25, 1, 12, 0.25].
    pub q: [f64; 4],
    /// R. Default 0.01.
    pub r: f64,
    /// Discount γ. Default 0.99.
    pub discount: f64,
    /// Steps per episode. Default 600 (10 s).
    pub horizon: usize,
    /// |θ| beyond which the system is reset (rad). Default π/6.
    pub angle_limit: f64,
    /// |x| beyond which the system is reset (m). Default 1.5.
    pub position_limit: f64,
    /// Start states are uniform in ±this box: [m, m/s, rad, rad/s]. Default [0.5, 0.5, 0.1, 0.3].
    pub start_box: [f64; 4],
}

impl Default for CartPoleConfig {
    fn default() -> Self {
        Self {
            pole_length: 0.75,
            pole_mass: 0.15,
            cart_mass: 1.0,
            gravity: 9.81,
            rate_hz: 60.0,
            integration_steps: 10,
            q: [1.25, 1.0, 12.0, 0.25],
            r: 0.01,
            discount: 0.99,
            horizon: 600,
            angle_limit: std::f64::consts::FRAC_PI_6,
            position_limit: 1.5,
            start_box: [0.5, 0.5, 0.1, 0.3],
        }
    }
}

impl CartPoleConfig {
    /// Checks the fields, naming the bad one relative to this struct.
    pub fn validate(&self) -> Result<()> {
        check_range("pole_length", self.pole_length, 1e-3, 100.0)?;
        check_range("pole_mass", self.pole_mass, 1e-6, 1e3)?;
        check_range("cart_mass", self.cart_mass, 1e-6, 1e3)?;
        check_range("gravity", self.gravity, 0.0, 100.0)?;
        check_range("rate_hz", self.rate_hz, 1.0, 1e4)?;
        if !(1..=1000).contains(&self.integration_steps) {
            return Err(Error::invalid("integration_steps", "must be in [1, 1000]"));
        }
        for (i, q) in self.q.iter().enumerate() {
            check_range(&format!("q[{i}]"), *q, 0.0, 1e6)?;
        }
        check_range("r", self.r, 1e-9, 1e6)?;
        check_range("discount", self.discount, 0.0, 1.0)?;
        if !(1..=10_000_000).contains(&self.horizon) {
            return Err(Error::invalid("horizon", "must be in [1, 10000000]"));
        }
        check_range(
            "angle_limit",
            self.angle_limit,
            1e-3,
            std::f64::consts::FRAC_PI_2,
        )?;
        check_range("position_limit", self.position_limit, 1e-3, 100.0)?;
        for (i, s) in self.start_box.iter().enumerate() {
            check_range(&format!("start_box[{i}]"), *s, 0.0, 10.0)?;
        }
        Ok(())
    }
}

/// The cart-pole task.
#[derive(Clone, Debug)]
pub struct CartPole {
    /// The configuration.
    pub config: CartPoleConfig,
}

/// The state of a cart-pole episode.
#[derive(Clone, Debug)]
pub struct CartPoleState {
    /// [x, ẋ, θ, θ̇].
    pub x: [f64; 4],
    /// Resets so far (failures).
    pub failures: usize,
}

impl CartPole {
    /// Builds the task.
    pub fn new(config: CartPoleConfig) -> Result<Self> {
        config.validate()?;
        Ok(Self { config })
    }

    /// Time derivative of the state under force `u`.
    fn derivative(&self, s: &[f64; 4], u: f64) -> [f64; 4] {
        let c = &self.config;
        let (m, mc, l, g) = (c.pole_mass, c.cart_mass, c.pole_length, c.gravity);
        // Physical angle p (towards +x) is −θ.
        let (p, pd) = (-s[2], -s[3]);
        let (sin, cos) = p.sin_cos();
        let total = m + mc;
        let temp = (u + m * l * pd * pd * sin) / total;
        let pdd = (g * sin - cos * temp) / (l * (1.0 - m * cos * cos / total));
        let xdd = temp - m * l * pdd * cos / total;
        [s[1], xdd, s[3], -pdd]
    }

    /// One control step of 1/rate seconds under constant force `u` (RK4 integration steps).
    pub fn advance(&self, s: &[f64; 4], u: f64) -> [f64; 4] {
        let h = 1.0 / (self.config.rate_hz * self.config.integration_steps as f64);
        let mut x = *s;
        for _ in 0..self.config.integration_steps {
            let add = |a: &[f64; 4], k: &[f64; 4], f: f64| {
                [
                    a[0] + f * k[0],
                    a[1] + f * k[1],
                    a[2] + f * k[2],
                    a[3] + f * k[3],
                ]
            };
            let k1 = self.derivative(&x, u);
            let k2 = self.derivative(&add(&x, &k1, h / 2.0), u);
            let k3 = self.derivative(&add(&x, &k2, h / 2.0), u);
            let k4 = self.derivative(&add(&x, &k3, h), u);
            for i in 0..4 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x
    }

    /// The step map linearised about the upright equilibrium (central differences): A (4 × 4), B (4 × 1).
    pub fn linearization(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let e = 1e-6;
        let mut a = DMatrix::zeros(4, 4);
        for i in 0..4 {
            let mut plus = [0.0; 4];
            plus[i] = e;
            let minus = plus.map(|v| -v);
            let (p, m) = (self.advance(&plus, 0.0), self.advance(&minus, 0.0));
            for r in 0..4 {
                a[(r, i)] = (p[r] - m[r]) / (2.0 * e);
            }
        }
        let (p, m) = (self.advance(&[0.0; 4], e), self.advance(&[0.0; 4], -e));
        let b = DMatrix::from_fn(4, 1, |r, _| (p[r] - m[r]) / (2.0 * e));
        (a, b)
    }

    /// The optimal linear gain K (u = K x) of the linearised, discounted problem, by discrete
    /// Riccati iteration.
    pub fn optimal_gain(&self) -> Result<[f64; 4]> {
        let (a, b) = self.linearization();
        let q = DMatrix::from_diagonal(&DVector::from_row_slice(&self.config.q));
        let r = DMatrix::from_element(1, 1, self.config.r);
        let (k, _) = discrete_riccati(&a, &b, &q, &r, self.config.discount)?;
        Ok([k[(0, 0)], k[(0, 1)], k[(0, 2)], k[(0, 3)]])
    }

    fn start_state(&self, rng: &mut Rng) -> [f64; 4] {
        self.config.start_box.map(|s| uniform(rng, -s, s))
    }

    /// Whether `s` is outside the limits.
    pub fn failed(&self, s: &[f64; 4]) -> bool {
        s[2].abs() > self.config.angle_limit || s[0].abs() > self.config.position_limit
    }
}

impl Task for CartPole {
    type State = CartPoleState;
    /// Number of resets (failures) in the episode.
    type Outcome = usize;
    type Stats = NoStats;

    fn name(&self) -> &'static str {
        "cartpole"
    }
    fn feature_dim(&self) -> usize {
        4
    }
    fn action_dim(&self) -> usize {
        1
    }
    fn critic_dim(&self) -> usize {
        11
    }
    fn horizon(&self) -> usize {
        self.config.horizon
    }
    fn discount(&self) -> f64 {
        self.config.discount
    }
    fn dt(&self) -> f64 {
        1.0 / self.config.rate_hz
    }
    fn reset(&self, rng: &mut Rng) -> Result<CartPoleState> {
        Ok(CartPoleState {
            x: self.start_state(rng),
            failures: 0,
        })
    }
    fn features(&self, state: &CartPoleState, out: &mut [f64]) {
        out.copy_from_slice(&state.x);
    }
    fn critic_features(&self, state: &CartPoleState, out: &mut [f64]) {
        quadratic_features(&state.x, out);
    }
    fn step(&self, state: &mut CartPoleState, action: &[f64], rng: &mut Rng) -> Result<Step> {
        let c = &self.config;
        let x = &state.x;
        let u = action[0];
        let cost = (0..4).map(|i| c.q[i] * x[i] * x[i]).sum::<f64>() + c.r * u * u;
        let next = self.advance(x, u);
        if !next.iter().all(|v| v.is_finite()) {
            return Err(Error::Divergence(format!(
                "cart-pole state {next:?} after force {u} N"
            )));
        }
        state.x = if self.failed(&next) {
            state.failures += 1;
            self.start_state(rng)
        } else {
            next
        };
        Ok(Step {
            reward: -cost,
            terminal: false,
        })
    }
    fn finish(&self, state: &mut CartPoleState) -> Result<usize> {
        Ok(state.failures)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn riccati_gain_reproduces_the_papers_optimum() {
        let k = CartPole::new(CartPoleConfig::default())
            .unwrap()
            .optimal_gain()
            .unwrap();
        let paper = [5.71, 11.3, -82.1, -21.6];
        for i in 0..4 {
            let rel = (k[i] - paper[i]).abs() / paper[i].abs();
            assert!(rel < 0.015, "K[{i}] = {} vs the paper's {}", k[i], paper[i]);
        }
    }

    #[test]
    fn the_optimal_gain_balances_the_pole() {
        let task = CartPole::new(CartPoleConfig::default()).unwrap();
        let k = task.optimal_gain().unwrap();
        let mut s = [0.4, 0.0, 0.08, 0.0];
        for _ in 0..600 {
            let u = (0..4).map(|i| k[i] * s[i]).sum();
            s = task.advance(&s, u);
            assert!(!task.failed(&s));
        }
        assert!(
            s.iter().all(|v| v.abs() < 1e-3),
            "settles upright at the origin: {s:?}"
        );
    }
}
