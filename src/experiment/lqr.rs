//! The scalar LQR of the paper's Fig. 1: θ = (k, σ), u ~ N(k x, σ²); also the vanilla and natural
//! gradient fields over (k, σ).

use serde::{Deserialize, Serialize};

use crate::control::discrete_riccati;
use crate::error::{Error, Result, Within, check_range};
use crate::experiment::{
    Experiment, ExperimentResult, Figures, Finished, NoPreset, learner_and_train_accessors,
    validate_learning,
};
use crate::learn::analytic_lqr::{FieldPoint, ScalarLqr};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::tasks::lqr::{Lqr, LqrConfig};
use crate::train::TrainConfig;

/// The scalar LQR experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LqrExperiment {
    /// The system.
    pub lqr: LqrConfig,
    /// Initial gain k. Default −0.1.
    pub initial_gain: f64,
    /// Initial σ. Default 0.8.
    pub initial_sigma: f64,
    /// Smallest σ. Default 0.05.
    pub sigma_floor: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run. Default 2000 episodes in updates of 20, 50 evaluation rollouts.
    pub train: TrainConfig,
}

impl Default for LqrExperiment {
    fn default() -> Self {
        Self::preset(Algorithm::Enac)
    }
}

impl LqrExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn preset(algorithm: Algorithm) -> Self {
        let step = match algorithm {
            Algorithm::Enac | Algorithm::Lstdq => StepRule::Normalized { epsilon: 0.5 },
            _ => StepRule::Fixed { alpha: 0.02 },
        };
        Self {
            lqr: LqrConfig::default(),
            initial_gain: -0.1,
            initial_sigma: 0.8,
            sigma_floor: 0.05,
            learner: LearnerConfig {
                algorithm,
                step,
                convergence_angle_deg: (algorithm == Algorithm::Lstdq).then_some(5.0),
                ..LearnerConfig::default()
            },
            train: TrainConfig {
                episodes: 2000,
                rollouts: 20,
                seed: 1,
                evaluation_rollouts: 50,
                step_halving: false,
                exploration_backoff: None,
                line_search: Vec::new(),
            },
        }
    }

    /// The analytic model of the configured system, for the gradient fields.
    pub fn analytic(&self) -> ScalarLqr {
        ScalarLqr {
            a: self.lqr.a[0],
            b: self.lqr.b[0],
            q: self.lqr.q[0],
            r: self.lqr.r[0],
            p0: self.lqr.start_mean[0].powi(2) + self.lqr.start_std[0].powi(2),
            horizon: Some(self.lqr.horizon),
            gamma: self.lqr.discount,
        }
    }

    /// The vanilla and natural gradient fields over k ∈ [−1.8, 0], σ ∈ [0.05, 1] (Fig. 1).
    pub fn gradient_field(&self) -> Vec<FieldPoint> {
        self.analytic()
            .gradient_field([-1.8, 0.0], [0.05, 1.0], 19, 20)
    }
}

/// The gradient fields as CSV: `k,sigma,J,dJ_dk,dJ_dsigma,natural_k,natural_sigma`.
pub fn field_csv(field: &[FieldPoint]) -> String {
    let mut csv = String::from("k,sigma,J,dJ_dk,dJ_dsigma,natural_k,natural_sigma\n");
    for p in field {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            p.k, p.sigma, p.j, p.vanilla[0], p.vanilla[1], p.natural[0], p.natural[1]
        ));
    }
    csv
}

/// What an LQR run reports besides the curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LqrFigures {
    /// The discounted infinite-horizon optimal gain k* (discrete Riccati); null if none.
    pub infinite_horizon_optimal_gain: Option<f64>,
}

impl Figures for LqrFigures {}

impl Experiment for LqrExperiment {
    type Task = Lqr;
    type Summary = ExperimentResult<LqrFigures>;
    const NAME: &'static str = "lqr";
    const ALGORITHMS: &'static [Algorithm] = Algorithm::GRADIENTS;
    const DEFAULT_ALGORITHM: Algorithm = Algorithm::Enac;

    type Preset = NoPreset;

    fn defaults_for(algorithm: Algorithm, _preset: &NoPreset) -> Self {
        Self::preset(algorithm)
    }
    learner_and_train_accessors!();

    fn validate(&self) -> Result<()> {
        validate_learning(self)?;
        self.lqr.validate().within("lqr")?;
        if self.lqr.states != 1 || self.lqr.actions != 1 {
            return Err(Error::invalid(
                "lqr.states",
                "the lqr experiment is scalar (states = actions = 1)",
            ));
        }
        check_range("initial_gain", self.initial_gain, -100.0, 100.0)
    }

    fn build(&self) -> Result<(Lqr, Policy)> {
        let task = Lqr::new(self.lqr.clone()).within("lqr")?;
        let policy = Policy::new(
            1,
            1,
            vec![self.initial_gain],
            Exploration::Action {
                sigma: Sigma::Direct {
                    floor: self.sigma_floor,
                },
            },
            self.initial_sigma,
        )?;
        Ok((task, policy))
    }

    fn summarize(&self, finished: &Finished<Self>) -> Result<ExperimentResult<LqrFigures>> {
        let (a, b) = (self.lqr.a[0], self.lqr.b[0]);
        let one = |v: f64| nalgebra::DMatrix::from_element(1, 1, v);
        let riccati = discrete_riccati(
            &one(a),
            &one(b),
            &one(self.lqr.q[0]),
            &one(self.lqr.r[0]),
            self.lqr.discount.min(1.0 - 1e-12),
        )
        .map(|(k, _)| k[(0, 0)])
        .ok();
        let extra = LqrFigures {
            infinite_horizon_optimal_gain: riccati,
        };
        Ok(ExperimentResult::of(self, finished, extra))
    }
}
