//! The motor-primitive toy of the paper's Fig. 4: θ = w, f ~ N(wᵀφ, σ²) per step.

use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};
use crate::experiment::{Experiment, ExperimentResult, Finished, learner_and_train_accessors};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::tasks::motor_toy::{MotorToy, MotorToyConfig};
use crate::train::TrainConfig;

/// The motor-primitive toy experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ToyExperiment {
    /// The task.
    pub toy: MotorToyConfig,
    /// Action noise σ on the forcing term (rad). Default 1. PoWER and CMA-ES explore the weights
    /// instead, with this σ on each.
    pub sigma: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run. Default 3000 episodes in updates of 30.
    pub train: TrainConfig,
    /// Cost threshold as the fraction of the possible improvement left: J ≤ J* + this·(J₀ − J*).
    /// Default 0.05.
    pub threshold: f64,
}

impl Default for ToyExperiment {
    fn default() -> Self {
        Self::preset(Algorithm::Enac)
    }
}

impl ToyExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn preset(algorithm: Algorithm) -> Self {
        let alpha = match algorithm {
            Algorithm::Enac | Algorithm::Lstdq => 30.0,
            _ => 100.0,
        };
        Self {
            toy: MotorToyConfig::default(),
            sigma: 1.0,
            learner: LearnerConfig {
                algorithm,
                step: StepRule::Fixed { alpha },
                ..LearnerConfig::default()
            },
            train: TrainConfig {
                episodes: 3000,
                rollouts: 30,
                seed: 1,
                evaluation_rollouts: 1,
                step_halving: false,
            },
            threshold: 0.05,
        }
    }
}

impl Experiment for ToyExperiment {
    type Task = MotorToy;
    type Summary = ExperimentResult;
    const NAME: &'static str = "toy";
    const ALGORITHMS: &'static [Algorithm] = Algorithm::EPISODIC;
    const DEFAULT_ALGORITHM: Algorithm = Algorithm::Enac;

    fn defaults_for(algorithm: Algorithm, _preset: &serde_json::Value) -> Result<Self> {
        Ok(Self::preset(algorithm))
    }
    learner_and_train_accessors!();

    fn build(&self) -> Result<(MotorToy, Policy)> {
        let task = MotorToy::new(self.toy.clone())?;
        check_range("threshold", self.threshold, 0.0, 1.0)?;
        let n = self.toy.dmp.basis_count;
        let policy = Policy::new(
            1,
            n,
            vec![0.0; n],
            if self.learner.algorithm.needs_parameter_exploration() {
                Exploration::Parameter {
                    sigma: vec![self.sigma],
                }
            } else {
                Exploration::Action {
                    sigma: Sigma::Fixed { sigma: self.sigma },
                }
            },
            0.0,
        )?;
        Ok((task, policy))
    }

    /// Extras: J₀, J*, the threshold and the episodes at which the mean policy's cost first fell
    /// to it (null if never).
    fn summarize(&self, finished: &Finished<Self>) -> Result<ExperimentResult> {
        let task = &finished.task;
        let j0 = task.cost(&finished.initial.theta);
        let (_, j_star) = task.optimum();
        let threshold = j_star + self.threshold * (j0 - j_star);
        let curve = &finished.run.curve;
        let reached = curve
            .iter()
            .find(|p| -p.evaluation_return <= threshold)
            .map(|p| p.episodes);
        let extra = serde_json::json!({
            "initial_cost": j0,
            "optimal_cost": j_star,
            "cost_threshold": threshold,
            "episodes_to_threshold": reached,
            "final_cost": curve.last().map(|p| -p.evaluation_return),
        });
        Ok(ExperimentResult::of(self, finished, extra))
    }
}
