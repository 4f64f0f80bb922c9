//! The cart-pole of the paper's Fig. 3: θ = (K, η), u ~ N(K x, σ²), σ = 0.1 + 1/(1 + exp η).

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Result, Within, check_range};
use crate::experiment::{
    Experiment, ExperimentResult, Figures, Finished, NoPreset, learner_and_train_accessors,
    validate_learning,
};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::rng::{Purpose, stream, uniform};
use crate::tasks::Task;
use crate::tasks::cartpole::{CartPole, CartPoleConfig};
use crate::train::TrainConfig;

/// The optimal gain K the paper reports (Sec. 4.1, Fig. 3).
pub const PAPER_GAIN: [f64; 4] = [5.71, 11.3, -82.1, -21.6];

/// What a cart-pole run reports besides the curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CartPoleFigures {
    /// Simulated time (s) after which the gain first came within the tolerance of K*; null if
    /// never.
    pub converged_at_simulated_s: Option<f64>,
    /// ‖K − K*‖ / ‖K*‖ of the final policy.
    #[serde(with = "crate::json::nan_as_null")]
    pub final_gain_error: f64,
    /// The final policy's σ (N).
    pub final_sigma: Option<f64>,
    /// K*, the discrete Riccati gain of the task.
    pub optimal_gain: [f64; 4],
    /// The gain the paper reports, [`PAPER_GAIN`].
    pub paper_gain: [f64; 4],
}

impl Figures for CartPoleFigures {}

/// The cart-pole experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CartPoleExperiment {
    /// The system.
    pub cartpole: CartPoleConfig,
    /// Initial gain; `null` draws K = K* ∘ u, uᵢ ~ U(initial_scale) from the seed. Default null.
    pub initial_gain: Option<[f64; 4]>,
    /// Range of the random initial gain's factors. Default [0.5, 1.5].
    pub initial_scale: [f64; 2],
    /// Initial σ (N). Default 0.6.
    pub initial_sigma: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run. Default LSTD-Q: 300 episodes of one rollout; otherwise 1000 in updates of 10.
    pub train: TrainConfig,
    /// A gain counts as converged within this relative distance of K*, ‖K − K*‖ / ‖K*‖. Default 0.05.
    pub tolerance: f64,
}

impl Default for CartPoleExperiment {
    fn default() -> Self {
        Self::preset(Algorithm::Lstdq)
    }
}

impl CartPoleExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn preset(algorithm: Algorithm) -> Self {
        let (step, rollouts, angle) = match algorithm {
            Algorithm::Lstdq => (StepRule::Fixed { alpha: 30.0 }, 1, Some(10.0)),
            Algorithm::Enac => (StepRule::Fixed { alpha: 0.01 }, 10, None),
            _ => (StepRule::Fixed { alpha: 0.01 }, 10, None),
        };
        Self {
            cartpole: CartPoleConfig::default(),
            initial_gain: None,
            initial_scale: [0.5, 1.5],
            initial_sigma: 0.6,
            learner: LearnerConfig {
                algorithm,
                step,
                convergence_angle_deg: angle,
                ..LearnerConfig::default()
            },
            train: TrainConfig {
                episodes: if rollouts == 1 { 300 } else { 1000 },
                rollouts,
                seed: 1,
                evaluation_rollouts: 1,
                step_halving: false,
                exploration_backoff: None,
                line_search: Vec::new(),
            },
            tolerance: 0.05,
        }
    }

    /// ‖K − K*‖ / ‖K*‖.
    pub fn gain_error(gain: &[f64], optimum: &[f64; 4]) -> f64 {
        let k = DVector::from_row_slice(&gain[..4]);
        let o = DVector::from_row_slice(optimum);
        (k - &o).norm() / o.norm()
    }
}

impl Experiment for CartPoleExperiment {
    type Task = CartPole;
    type Summary = ExperimentResult<CartPoleFigures>;
    const NAME: &'static str = "cartpole";
    const ALGORITHMS: &'static [Algorithm] = Algorithm::GRADIENTS;
    const DEFAULT_ALGORITHM: Algorithm = Algorithm::Lstdq;

    type Preset = NoPreset;

    fn defaults_for(algorithm: Algorithm, _preset: &NoPreset) -> Self {
        Self::preset(algorithm)
    }
    learner_and_train_accessors!();

    fn validate(&self) -> Result<()> {
        validate_learning(self)?;
        self.cartpole.validate().within("cartpole")?;
        let [lo, hi] = self.initial_scale;
        check_range("initial_scale[0]", lo, -10.0, 10.0)?;
        check_range("initial_scale[1]", hi, lo, 10.0)?;
        check_range("tolerance", self.tolerance, 1e-6, 10.0)?;
        for (i, v) in self.initial_gain.iter().flatten().enumerate() {
            check_range(&format!("initial_gain[{i}]"), *v, -1e4, 1e4)?;
        }
        Ok(())
    }

    fn build(&self) -> Result<(CartPole, Policy)> {
        let task = CartPole::new(self.cartpole.clone()).within("cartpole")?;
        let optimum = task.optimal_gain()?;
        let [lo, hi] = self.initial_scale;
        let gain = match self.initial_gain {
            Some(k) => k,
            None => {
                let mut rng = stream(self.train.seed, Purpose::Init, &[]);
                optimum.map(|k| k * uniform(&mut rng, lo, hi))
            }
        };
        let policy = Policy::new(
            1,
            4,
            gain.to_vec(),
            Exploration::Action {
                sigma: Sigma::Logistic { floor: 0.1 },
            },
            self.initial_sigma,
        )?;
        Ok((task, policy))
    }

    /// Extras: K*, the paper's K, the final gain error, σ, and the simulated time (s) after which
    /// the gain first came within [`CartPoleExperiment::tolerance`] of K* (null if never).
    fn summarize(&self, finished: &Finished<Self>) -> Result<ExperimentResult<CartPoleFigures>> {
        let optimum = finished.task.optimal_gain()?;
        let dt = finished.task.dt();
        // Point u + 1 holds the policy after update u and the experience it took.
        let converged_at_s = finished
            .run
            .curve
            .iter()
            .skip(1)
            .find(|p| {
                p.parameters.len() >= 4
                    && Self::gain_error(&p.parameters, &optimum) <= self.tolerance
            })
            .map(|p| p.steps as f64 * dt);
        let run = &finished.run;
        let extra = CartPoleFigures {
            converged_at_simulated_s: converged_at_s,
            final_gain_error: Self::gain_error(&run.policy.theta, &optimum),
            final_sigma: run.policy.sigma().map(|s| s.0),
            optimal_gain: optimum,
            paper_gain: PAPER_GAIN,
        };
        Ok(ExperimentResult::of(self, finished, extra))
    }
}
