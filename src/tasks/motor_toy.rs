//! The single-DOF motor primitive of the paper's Fig. 4: a DMP moves one joint from 0 to the goal
//! g; the policy's action is the forcing term, `f_t ~ N(wᵀφ(x_t), σ²)`, and the cost is
//! `Σ_t c₁ q̇_t² + c₂ (q_N − g)²` (c₁ = 1, c₂ = 1000). Weights start at zero.
//!
//! The primitive is linear in its forcing terms, so the expected cost is quadratic in w (the action
//! noise adds a constant): [`MotorToy::optimum`] finds the best weights exactly by least squares.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::dmp::{Dmp, DmpConfig, DmpState};
use crate::error::{Error, Result, Within, check_range};
use crate::rng::Rng;
use crate::tasks::{NoStats, Step, Task};

/// The toy's constants.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorToyConfig {
    /// Goal g (rad). Default 1.
    pub goal: f64,
    /// Movement duration τ (s); the episode lasts exactly τ. Default 0.5.
    pub duration: f64,
    /// Control step (s). Default 0.01.
    pub dt: f64,
    /// Velocity cost c₁ (per (rad/s)² per step). Default 1.
    pub c1: f64,
    /// Goal cost c₂ (per rad²). Default 1000.
    pub c2: f64,
    /// The primitive's constants (10 basis functions by default).
    pub dmp: DmpConfig,
}

impl Default for MotorToyConfig {
    fn default() -> Self {
        Self {
            goal: 1.0,
            duration: 0.5,
            dt: 0.01,
            c1: 1.0,
            c2: 1000.0,
            dmp: DmpConfig {
                basis_count: 10,
                ..DmpConfig::default()
            },
        }
    }
}

/// The motor-primitive toy.
#[derive(Clone, Debug)]
pub struct MotorToy {
    /// The configuration.
    pub config: MotorToyConfig,
    dmp: Dmp,
    steps: usize,
}

impl MotorToyConfig {
    /// Checks the fields, naming the bad one relative to this struct (`dmp.basis_count`).
    pub fn validate(&self) -> Result<()> {
        check_range("goal", self.goal, -100.0, 100.0)?;
        check_range("duration", self.duration, 1e-3, 100.0)?;
        check_range("dt", self.dt, 1e-5, self.duration)?;
        check_range("c1", self.c1, 0.0, 1e9)?;
        check_range("c2", self.c2, 0.0, 1e9)?;
        if (self.duration / self.dt).round() < 1.0 {
            return Err(Error::invalid("dt", "leaves no step"));
        }
        self.dmp.validate().within("dmp")
    }
}

impl MotorToy {
    /// Builds the task.
    pub fn new(config: MotorToyConfig) -> Result<Self> {
        config.validate()?;
        let steps = (config.duration / config.dt).round() as usize;
        let dmp = Dmp::new(
            config.dmp.clone(),
            config.duration,
            vec![0.0],
            vec![config.goal],
        )?;
        Ok(Self { config, dmp, steps })
    }

    /// Cost of the noise-free movement with weights `w`.
    pub fn cost(&self, w: &[f64]) -> f64 {
        let (v, end) = self.response(w);
        self.config.c1 * v.iter().map(|x| x * x).sum::<f64>()
            + self.config.c2 * (end - self.config.goal).powi(2)
    }

    /// Velocities after each step and the final position of the noise-free movement.
    fn response(&self, w: &[f64]) -> (Vec<f64>, f64) {
        let mut state = self.dmp.initial_state();
        let mut phi = vec![0.0; self.dmp.basis.len()];
        let mut v = Vec::with_capacity(self.steps);
        for _ in 0..self.steps {
            self.dmp.features(&state, &mut phi);
            let f: f64 = phi.iter().zip(w).map(|(p, w)| p * w).sum();
            self.dmp.step(&mut state, &[f], self.config.dt);
            v.push(state.z[0] / self.dmp.tau);
        }
        (v, state.y[0])
    }

    /// The cost-minimising weights and their cost, by least squares on the linear response.
    pub fn optimum(&self) -> (Vec<f64>, f64) {
        let n = self.dmp.basis.len();
        let zero = vec![0.0; n];
        let (v0, end0) = self.response(&zero);
        let rows = self.steps + 1;
        let mut design = DMatrix::zeros(rows, n);
        let mut target = DVector::zeros(rows);
        let (s1, s2) = (self.config.c1.sqrt(), self.config.c2.sqrt());
        for i in 0..n {
            let mut unit = zero.clone();
            unit[i] = 1.0;
            let (v, end) = self.response(&unit);
            for t in 0..self.steps {
                design[(t, i)] = s1 * (v[t] - v0[t]);
            }
            design[(self.steps, i)] = s2 * (end - end0);
        }
        for t in 0..self.steps {
            target[t] = -s1 * v0[t];
        }
        target[self.steps] = s2 * (self.config.goal - end0);
        let w: Vec<f64> = design
            .svd(true, true)
            .solve(&target, 1e-12)
            .map(|w| w.iter().copied().collect())
            .unwrap_or(zero);
        let cost = self.cost(&w);
        (w, cost)
    }
}

impl Task for MotorToy {
    type State = DmpState;
    type Outcome = ();
    type Stats = NoStats;

    fn name(&self) -> &'static str {
        "toy"
    }
    fn feature_dim(&self) -> usize {
        self.dmp.basis.len()
    }
    fn action_dim(&self) -> usize {
        1
    }
    fn horizon(&self) -> usize {
        self.steps
    }
    fn discount(&self) -> f64 {
        1.0
    }
    fn dt(&self) -> f64 {
        self.config.dt
    }
    fn reset(&self, _rng: &mut Rng) -> Result<DmpState> {
        Ok(self.dmp.initial_state())
    }
    fn features(&self, state: &DmpState, out: &mut [f64]) {
        self.dmp.features(state, out);
    }
    fn step(&self, state: &mut DmpState, action: &[f64], _rng: &mut Rng) -> Result<Step> {
        self.dmp.step(state, action, self.config.dt);
        let v = state.z[0] / self.dmp.tau;
        let mut cost = self.config.c1 * v * v;
        let last = (state.t / self.config.dt).round() as usize >= self.steps;
        if last {
            cost += self.config.c2 * (state.y[0] - self.config.goal).powi(2);
        }
        Ok(Step {
            reward: -cost,
            terminal: false,
        })
    }
    fn finish(&self, _state: &mut DmpState) -> Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimum_beats_zero_weights_and_is_a_minimum() {
        let toy = MotorToy::new(MotorToyConfig::default()).unwrap();
        let n = toy.feature_dim();
        let j0 = toy.cost(&vec![0.0; n]);
        let (w, j) = toy.optimum();
        assert!(j < 0.7 * j0, "optimum {j} vs zero weights {j0}");
        for i in 0..n {
            for h in [-1e-2, 1e-2] {
                let mut p = w.clone();
                p[i] += h;
                assert!(toy.cost(&p) >= j - 1e-9, "not a minimum along weight {i}");
            }
        }
    }
}
