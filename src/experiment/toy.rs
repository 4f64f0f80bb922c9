//! The motor-primitive toy of the paper's Fig. 4: θ = w, f ~ N(wᵀφ, σ²) per step.

use serde::{Deserialize, Serialize};

use crate::error::{Result, Within, check_range};
use crate::experiment::{
    Experiment, ExperimentResult, Figures, Finished, NoPreset, learner_and_train_accessors,
    validate_learning,
};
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
                exploration_backoff: None,
                line_search: Vec::new(),
            },
            threshold: 0.05,
        }
    }
}

/// What a toy run reports besides the curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ToyFigures {
    /// The cost the run must reach: J* + threshold · (J₀ − J*).
    pub cost_threshold: f64,
    /// Exploring episodes after which the mean policy's cost first fell to the threshold; null
    /// if never.
    pub episodes_to_threshold: Option<usize>,
    /// The final mean policy's cost.
    pub final_cost: Option<f64>,
    /// J₀, the initial policy's cost.
    pub initial_cost: f64,
    /// J*, the optimum's cost.
    pub optimal_cost: f64,
}

impl Figures for ToyFigures {}

impl Experiment for ToyExperiment {
    type Task = MotorToy;
    type Summary = ExperimentResult<ToyFigures>;
    const NAME: &'static str = "toy";
    const ALGORITHMS: &'static [Algorithm] = Algorithm::EPISODIC;
    const DEFAULT_ALGORITHM: Algorithm = Algorithm::Enac;

    type Preset = NoPreset;

    fn defaults_for(algorithm: Algorithm, _preset: &NoPreset) -> Self {
        Self::preset(algorithm)
    }
    learner_and_train_accessors!();

    fn validate(&self) -> Result<()> {
        validate_learning(self)?;
        self.toy.validate().within("toy")?;
        check_range("threshold", self.threshold, 0.0, 1.0)
    }

    fn build(&self) -> Result<(MotorToy, Policy)> {
        let task = MotorToy::new(self.toy.clone()).within("toy")?;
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
    fn summarize(&self, finished: &Finished<Self>) -> Result<ExperimentResult<ToyFigures>> {
        let task = &finished.task;
        let j0 = task.cost(&finished.initial.theta);
        let (_, j_star) = task.optimum();
        let threshold = j_star + self.threshold * (j0 - j_star);
        let curve = &finished.run.curve;
        let reached = curve
            .iter()
            .find(|p| -p.evaluation_return <= threshold)
            .map(|p| p.episodes);
        let extra = ToyFigures {
            cost_threshold: threshold,
            episodes_to_threshold: reached,
            final_cost: curve.last().map(|p| -p.evaluation_return),
            initial_cost: j0,
            optimal_cost: j_star,
        };
        Ok(ExperimentResult::of(self, finished, extra))
    }
}
