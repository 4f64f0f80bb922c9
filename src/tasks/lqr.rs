//! A linear-quadratic regulator: `x' = A x + B u`, reward `−(xᵀQx + uᵀRu)`, start `x₀ ~ N(μ₀,
//! diag(s₀²))`, a fixed horizon. The default is the paper's scalar example: `x' = x + u`, cost
//! `x² + 0.1 u²`, `x₀ ~ N(0, 1)`, 20 steps, γ = 1; with a policy `u ~ N(k x, σ²)` its analytic
//! return, gradient and Fisher matrix are in [`crate::learn::analytic_lqr`].

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::rng::{Rng, standard_normal};
use crate::tasks::{NoStats, Step, Task};

/// The system and its cost. Matrices are row-major.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LqrConfig {
    /// State dimension n. Default 1.
    pub states: usize,
    /// Action dimension m. Default 1.
    pub actions: usize,
    /// A (n × n). Default `[1]`.
    pub a: Vec<f64>,
    /// B (n × m). Default `[1]`.
    pub b: Vec<f64>,
    /// Q (n × n), positive semi-definite. Default `[1]`.
    pub q: Vec<f64>,
    /// R (m × m), positive definite. Default `[0.1]`.
    pub r: Vec<f64>,
    /// Mean start state μ₀. Default `[0]`.
    pub start_mean: Vec<f64>,
    /// Standard deviation of the start state per component, s₀ (0 = a fixed start). Default `[1]`.
    pub start_std: Vec<f64>,
    /// Steps per episode. Default 20.
    pub horizon: usize,
    /// Discount γ. Default 1.
    pub discount: f64,
}

impl Default for LqrConfig {
    fn default() -> Self {
        Self {
            states: 1,
            actions: 1,
            a: vec![1.0],
            b: vec![1.0],
            q: vec![1.0],
            r: vec![0.1],
            start_mean: vec![0.0],
            start_std: vec![1.0],
            horizon: 20,
            discount: 1.0,
        }
    }
}

/// The LQR task.
#[derive(Clone, Debug)]
pub struct Lqr {
    /// The configuration.
    pub config: LqrConfig,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
}

/// The state of an LQR episode.
#[derive(Clone, Debug)]
pub struct LqrState {
    /// The state vector.
    pub x: DVector<f64>,
}

impl LqrConfig {
    /// Checks the matrices' sizes and values, naming the bad field relative to this struct.
    pub fn validate(&self) -> Result<()> {
        let (n, m) = (self.states, self.actions);
        if !(1..=100).contains(&n) || !(1..=100).contains(&m) {
            return Err(Error::invalid("states/actions", "must be in [1, 100]"));
        }
        let matrix = |field: &str, v: &[f64], rows: usize, cols: usize| {
            if v.len() != rows * cols || !v.iter().all(|x| x.is_finite()) {
                return Err(Error::invalid(
                    field,
                    format!(
                        "needs {} finite numbers ({rows} × {cols}), got {}",
                        rows * cols,
                        v.len()
                    ),
                ));
            }
            Ok(DMatrix::from_row_slice(rows, cols, v))
        };
        matrix("a", &self.a, n, n)?;
        matrix("b", &self.b, n, m)?;
        matrix("q", &self.q, n, n)?;
        let r = matrix("r", &self.r, m, m)?;
        matrix("start_mean", &self.start_mean, n, 1)?;
        matrix("start_std", &self.start_std, n, 1)?;
        if self.start_std.iter().any(|s| *s < 0.0) {
            return Err(Error::invalid("start_std", "must be >= 0"));
        }
        if r.cholesky().is_none() {
            return Err(Error::invalid("r", "must be symmetric positive definite"));
        }
        if !(1..=1_000_000).contains(&self.horizon) {
            return Err(Error::invalid(
                "horizon",
                format!("must be in [1, 1000000], got {}", self.horizon),
            ));
        }
        check_range("discount", self.discount, 0.0, 1.0)
    }
}

impl Lqr {
    /// Builds the task, checking the matrices' sizes and values.
    pub fn new(config: LqrConfig) -> Result<Self> {
        config.validate()?;
        let (n, m) = (config.states, config.actions);
        let matrix = |v: &[f64], rows, cols| DMatrix::from_row_slice(rows, cols, v);
        let a = matrix(&config.a, n, n);
        let b = matrix(&config.b, n, m);
        let q = matrix(&config.q, n, n);
        let r = matrix(&config.r, m, m);
        Ok(Self { config, a, b, q, r })
    }

    /// A, B, Q, R.
    pub fn matrices(&self) -> (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>) {
        (&self.a, &self.b, &self.q, &self.r)
    }
}

impl Task for Lqr {
    type State = LqrState;
    type Outcome = ();
    type Stats = NoStats;

    fn name(&self) -> &'static str {
        "lqr"
    }
    fn feature_dim(&self) -> usize {
        self.config.states
    }
    fn action_dim(&self) -> usize {
        self.config.actions
    }
    fn critic_dim(&self) -> usize {
        let n = self.config.states;
        n * (n + 1) / 2 + 1
    }
    fn horizon(&self) -> usize {
        self.config.horizon
    }
    fn discount(&self) -> f64 {
        self.config.discount
    }
    fn dt(&self) -> f64 {
        1.0
    }
    fn reset(&self, rng: &mut Rng) -> Result<LqrState> {
        let c = &self.config;
        let x = DVector::from_iterator(
            c.states,
            (0..c.states).map(|i| c.start_mean[i] + c.start_std[i] * standard_normal(rng)),
        );
        Ok(LqrState { x })
    }
    fn features(&self, state: &LqrState, out: &mut [f64]) {
        out.copy_from_slice(state.x.as_slice());
    }
    fn critic_features(&self, state: &LqrState, out: &mut [f64]) {
        quadratic_features(state.x.as_slice(), out);
    }
    fn step(&self, state: &mut LqrState, action: &[f64], _rng: &mut Rng) -> Result<Step> {
        let u = DVector::from_column_slice(action);
        let x = &state.x;
        let cost = (x.transpose() * &self.q * x)[0] + (u.transpose() * &self.r * &u)[0];
        state.x = &self.a * x + &self.b * u;
        Ok(Step {
            reward: -cost,
            terminal: false,
        })
    }
    fn finish(&self, _state: &mut LqrState) -> Result<()> {
        Ok(())
    }
}

/// The monomials xᵢxⱼ (i ≤ j) and a constant 1 into `out` (length n(n+1)/2 + 1).
pub fn quadratic_features(x: &[f64], out: &mut [f64]) {
    let mut k = 0;
    for i in 0..x.len() {
        for j in i..x.len() {
            out[k] = x[i] * x[j];
            k += 1;
        }
    }
    out[k] = 1.0;
}
