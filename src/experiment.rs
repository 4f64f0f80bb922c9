//! The paper's small experiments as configured learning runs: the LQR (Fig. 1), the cart-pole
//! (Fig. 3) and the motor-primitive toy (Fig. 4). Each configuration holds the task, the initial
//! policy, the learner and the run; [`defaults_for`](LqrExperiment::defaults_for) gives the
//! learner settings tuned per algorithm (learning rates from sweeps, documented in the README).

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::learn::{Algorithm, LearnerConfig, StepRule};
use crate::policy::{Exploration, Policy, Sigma};
use crate::rng::{Purpose, stream, uniform};
use crate::tasks::Task;
use crate::tasks::cartpole::{CartPole, CartPoleConfig};
use crate::tasks::lqr::{Lqr, LqrConfig};
use crate::tasks::motor_toy::{MotorToy, MotorToyConfig};
use crate::train::{CurvePoint, Observer, Run, TrainConfig};

/// What the command line needs of a small experiment.
pub trait Experiment: Serialize + serde::de::DeserializeOwned {
    /// Its task.
    type Task: Task;
    /// The command's name.
    const NAME: &'static str;
    /// The algorithm it uses unless told otherwise.
    const DEFAULT_ALGORITHM: Algorithm;
    /// Defaults with the learner tuned for `algorithm`.
    fn defaults_for(algorithm: Algorithm) -> Self;
    /// The learner's configuration.
    fn learner_mut(&mut self) -> &mut LearnerConfig;
    /// The run's configuration.
    fn train_mut(&mut self) -> &mut TrainConfig;
    /// Checks the configuration by building the task and the initial policy.
    fn check(&self) -> Result<()>;
    /// Runs it.
    fn run(
        &self,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer<Self::Task>],
    ) -> Result<ExperimentResult>;
}

macro_rules! experiment {
    ($ty:ty, $task:ty, $name:literal, $default:expr) => {
        impl Experiment for $ty {
            type Task = $task;
            const NAME: &'static str = $name;
            const DEFAULT_ALGORITHM: Algorithm = $default;
            fn defaults_for(algorithm: Algorithm) -> Self {
                <$ty>::defaults_for(algorithm)
            }
            fn learner_mut(&mut self) -> &mut LearnerConfig {
                &mut self.learner
            }
            fn train_mut(&mut self) -> &mut TrainConfig {
                &mut self.train
            }
            fn check(&self) -> Result<()> {
                self.build().map(|_| ())
            }
            fn run(
                &self,
                pool: &rayon::ThreadPool,
                observers: &mut [&mut dyn Observer<$task>],
            ) -> Result<ExperimentResult> {
                <$ty>::run(self, pool, observers)
            }
        }
    };
}

experiment!(LqrExperiment, Lqr, "lqr", Algorithm::Enac);
experiment!(CartPoleExperiment, CartPole, "cartpole", Algorithm::Lstdq);
experiment!(ToyExperiment, MotorToy, "toy", Algorithm::Enac);

/// What a finished experiment reports.
#[derive(Clone, Debug, Serialize)]
pub struct ExperimentResult {
    /// Task name.
    pub task: &'static str,
    /// Algorithm name.
    pub algorithm: &'static str,
    /// Master seed.
    pub seed: u64,
    /// Exploring episodes used.
    pub episodes: usize,
    /// Simulated steps of exploring rollouts.
    pub steps: usize,
    /// Simulated time (s).
    pub simulated_s: f64,
    /// The learning curve.
    pub curve: Vec<CurvePoint>,
    /// Initial θ.
    pub initial_parameters: Vec<f64>,
    /// Final θ.
    pub final_parameters: Vec<f64>,
    /// Final mean-policy return.
    pub final_return: f64,
    /// Task-specific figures (optimum, errors).
    pub extra: serde_json::Value,
}

fn finish(
    run: &Run,
    task: &'static str,
    algorithm: Algorithm,
    train: &TrainConfig,
    dt: f64,
    initial: Vec<f64>,
    extra: serde_json::Value,
) -> ExperimentResult {
    ExperimentResult {
        task,
        algorithm: algorithm.name(),
        seed: train.seed,
        episodes: run.episodes,
        steps: run.steps,
        simulated_s: run.steps as f64 * dt,
        curve: run.curve.clone(),
        initial_parameters: initial,
        final_parameters: run.policy.theta.clone(),
        final_return: run.curve.last().map_or(f64::NAN, |p| p.evaluation_return),
        extra,
    }
}

/// The scalar LQR of Fig. 1: θ = (k, σ), u ~ N(k x, σ²).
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
    /// The run.
    pub train: TrainConfig,
}

impl Default for LqrExperiment {
    fn default() -> Self {
        Self::defaults_for(Algorithm::Enac)
    }
}

impl LqrExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn defaults_for(algorithm: Algorithm) -> Self {
        let step = match algorithm {
            Algorithm::Enac | Algorithm::Lstdq => StepRule::Normalized { epsilon: 0.5 },
            Algorithm::Gpomdp | Algorithm::Reinforce => StepRule::Fixed { alpha: 0.02 },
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
                updates: 100,
                rollouts: 20,
                seed: 1,
                evaluation_rollouts: 50,
            },
        }
    }

    /// The task and the initial policy.
    pub fn build(&self) -> Result<(Lqr, Policy)> {
        if self.lqr.states != 1 || self.lqr.actions != 1 {
            return Err(Error::invalid(
                "lqr.states",
                "the lqr experiment is scalar (states = actions = 1)",
            ));
        }
        check_range("initial_gain", self.initial_gain, -100.0, 100.0)?;
        let task = Lqr::new(self.lqr.clone())?;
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

    /// Runs it.
    pub fn run(
        &self,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer<Lqr>],
    ) -> Result<ExperimentResult> {
        let (task, policy) = self.build()?;
        let initial = policy.theta.clone();
        let mut run = Run::new(policy, self.learner.build()?);
        run.train(&task, &self.train, pool, observers)?;
        let (a, b) = (self.lqr.a[0], self.lqr.b[0]);
        let riccati = crate::learn::analytic_lqr::discrete_riccati(
            &nalgebra::DMatrix::from_element(1, 1, a),
            &nalgebra::DMatrix::from_element(1, 1, b),
            &nalgebra::DMatrix::from_element(1, 1, self.lqr.q[0]),
            &nalgebra::DMatrix::from_element(1, 1, self.lqr.r[0]),
            self.lqr.discount.min(1.0 - 1e-12),
        )
        .map(|(k, _)| k[(0, 0)])
        .ok();
        let extra = serde_json::json!({ "infinite_horizon_optimal_gain": riccati });
        Ok(finish(
            &run,
            "lqr",
            self.learner.algorithm,
            &self.train,
            1.0,
            initial,
            extra,
        ))
    }
}

/// The cart-pole of Fig. 3: θ = (K, η), u ~ N(K x, σ²), σ = 0.1 + 1/(1 + exp η).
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
    /// The run.
    pub train: TrainConfig,
    /// A gain counts as converged within this relative distance of K*, ‖K − K*‖ / ‖K*‖. Default 0.05.
    pub tolerance: f64,
}

impl Default for CartPoleExperiment {
    fn default() -> Self {
        Self::defaults_for(Algorithm::Lstdq)
    }
}

impl CartPoleExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn defaults_for(algorithm: Algorithm) -> Self {
        let (step, rollouts, angle) = match algorithm {
            Algorithm::Lstdq => (StepRule::Fixed { alpha: 30.0 }, 1, Some(10.0)),
            Algorithm::Enac => (StepRule::Fixed { alpha: 0.01 }, 10, None),
            Algorithm::Gpomdp | Algorithm::Reinforce => (StepRule::Fixed { alpha: 0.01 }, 10, None),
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
                updates: if rollouts == 1 { 300 } else { 100 },
                rollouts,
                seed: 1,
                evaluation_rollouts: 1,
            },
            tolerance: 0.05,
        }
    }

    /// The task and the initial policy.
    pub fn build(&self) -> Result<(CartPole, Policy, [f64; 4])> {
        let task = CartPole::new(self.cartpole.clone())?;
        let optimum = task.optimal_gain()?;
        let [lo, hi] = self.initial_scale;
        check_range("initial_scale[0]", lo, -10.0, 10.0)?;
        check_range("initial_scale[1]", hi, lo, 10.0)?;
        check_range("tolerance", self.tolerance, 1e-6, 10.0)?;
        let gain = match self.initial_gain {
            Some(k) => {
                for (i, v) in k.iter().enumerate() {
                    check_range(&format!("initial_gain[{i}]"), *v, -1e4, 1e4)?;
                }
                k
            }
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
        Ok((task, policy, optimum))
    }

    /// ‖K − K*‖ / ‖K*‖.
    pub fn gain_error(gain: &[f64], optimum: &[f64; 4]) -> f64 {
        let k = DVector::from_row_slice(&gain[..4]);
        let o = DVector::from_row_slice(optimum);
        (k - &o).norm() / o.norm()
    }

    /// Runs it; the result's extras hold K*, the final gain error and the simulated time (s) at
    /// which the gain first came within [`Self::tolerance`] (null if never).
    pub fn run(
        &self,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer<CartPole>],
    ) -> Result<ExperimentResult> {
        let (task, policy, optimum) = self.build()?;
        let initial = policy.theta.clone();
        let mut tracker = ConvergenceTracker {
            optimum,
            tolerance: self.tolerance,
            dt: 1.0 / self.cartpole.rate_hz,
            converged_at_s: None,
        };
        let mut run = Run::new(policy, self.learner.build()?);
        {
            let mut all: Vec<&mut dyn Observer<CartPole>> = vec![&mut tracker];
            for o in observers.iter_mut() {
                all.push(&mut **o);
            }
            run.train(&task, &self.train, pool, &mut all)?;
        }
        let extra = serde_json::json!({
            "optimal_gain": optimum,
            "paper_gain": [5.71, 11.3, -82.1, -21.6],
            "final_gain_error": Self::gain_error(&run.policy.theta, &optimum),
            "converged_at_simulated_s": tracker.converged_at_s,
            "final_sigma": run.policy.sigma().map(|s| s.0),
        });
        Ok(finish(
            &run,
            "cartpole",
            self.learner.algorithm,
            &self.train,
            tracker.dt,
            initial,
            extra,
        ))
    }
}

/// Notes the simulated time at which the gain first comes within tolerance of K*.
struct ConvergenceTracker {
    optimum: [f64; 4],
    tolerance: f64,
    dt: f64,
    converged_at_s: Option<f64>,
}

impl Observer<CartPole> for ConvergenceTracker {
    fn on_update(&mut self, c: &crate::train::UpdateContext<'_, CartPole>) -> Result<()> {
        if self.converged_at_s.is_none()
            && CartPoleExperiment::gain_error(&c.policy.theta, &self.optimum) <= self.tolerance
        {
            let after = c.point.steps + c.batch.iter().map(|r| r.trajectory.len()).sum::<usize>();
            self.converged_at_s = Some(after as f64 * self.dt);
        }
        Ok(())
    }
}

/// The motor-primitive toy of Fig. 4: θ = w, f ~ N(wᵀφ, σ²) per step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ToyExperiment {
    /// The task.
    pub toy: MotorToyConfig,
    /// Action noise σ on the forcing term (rad). Default 1.
    pub sigma: f64,
    /// The learner.
    pub learner: LearnerConfig,
    /// The run.
    pub train: TrainConfig,
    /// Cost threshold as the fraction of the possible improvement left: J ≤ J* + this·(J₀ − J*).
    /// Default 0.05.
    pub threshold: f64,
}

impl Default for ToyExperiment {
    fn default() -> Self {
        Self::defaults_for(Algorithm::Enac)
    }
}

impl ToyExperiment {
    /// Defaults with the learner tuned for `algorithm`.
    pub fn defaults_for(algorithm: Algorithm) -> Self {
        let alpha = match algorithm {
            Algorithm::Enac | Algorithm::Lstdq => 30.0,
            Algorithm::Gpomdp | Algorithm::Reinforce => 100.0,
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
                updates: 100,
                rollouts: 30,
                seed: 1,
                evaluation_rollouts: 1,
            },
            threshold: 0.05,
        }
    }

    /// The task and the initial policy (zero weights).
    pub fn build(&self) -> Result<(MotorToy, Policy)> {
        let task = MotorToy::new(self.toy.clone())?;
        check_range("threshold", self.threshold, 0.0, 1.0)?;
        let n = self.toy.dmp.basis_count;
        let policy = Policy::new(
            1,
            n,
            vec![0.0; n],
            Exploration::Action {
                sigma: Sigma::Fixed { sigma: self.sigma },
            },
            0.0,
        )?;
        Ok((task, policy))
    }

    /// Runs it; extras hold J₀, J*, the threshold and the episodes at which the mean policy's
    /// cost first fell to it (null if never).
    pub fn run(
        &self,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer<MotorToy>],
    ) -> Result<ExperimentResult> {
        let (task, policy) = self.build()?;
        let initial = policy.theta.clone();
        let j0 = task.cost(&initial);
        let (_, j_star) = task.optimum();
        let threshold = j_star + self.threshold * (j0 - j_star);
        let mut run = Run::new(policy, self.learner.build()?);
        run.train(&task, &self.train, pool, observers)?;
        let reached = run
            .curve
            .iter()
            .find(|p| -p.evaluation_return <= threshold)
            .map(|p| p.episodes);
        let extra = serde_json::json!({
            "initial_cost": j0,
            "optimal_cost": j_star,
            "cost_threshold": threshold,
            "episodes_to_threshold": reached,
            "final_cost": run.curve.last().map(|p| -p.evaluation_return),
        });
        Ok(finish(
            &run,
            "toy",
            self.learner.algorithm,
            &self.train,
            self.toy.dt,
            initial,
            extra,
        ))
    }
}
