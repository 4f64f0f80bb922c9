//! Learners: a batch of trajectories in, a parameter step and its diagnostics out. One file per
//! learner; none knows which task produced the trajectories.
//!
//! - [`enac::Enac`]: episodic Natural Actor-Critic (Table 2, Eq. 12).
//! - [`lstdq::LstdQ`]: LSTD-Q(λ) Natural Actor-Critic (Table 1).
//! - [`gpomdp::Gpomdp`], [`reinforce::Reinforce`]: vanilla policy gradients with per-component
//!   variance-optimal baselines.
//! - [`power::Power`], [`cmaes::Cmaes`]: the search-distribution learners DMP users run (PoWER,
//!   separable CMA-ES), from parameter draws and returns alone.
//! - [`analytic_lqr`]: exact return, gradient, Fisher matrix and natural gradient of LQRs.

pub mod analytic_lqr;
pub mod cmaes;
pub mod enac;
pub mod gpomdp;
pub mod lstdq;
pub mod power;
pub mod reinforce;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, Within, check_positive, check_range};
use crate::rollout::Trajectory;

/// The algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
#[value(rename_all = "lower")]
pub enum Algorithm {
    /// Episodic Natural Actor-Critic.
    Enac,
    /// LSTD-Q(λ) Natural Actor-Critic (needs per-step action noise and critic features).
    Lstdq,
    /// GPOMDP with a time- and component-wise optimal baseline.
    Gpomdp,
    /// Episodic REINFORCE with a component-wise optimal baseline.
    Reinforce,
    /// PoWER (needs parameter exploration).
    Power,
    /// Separable CMA-ES (needs parameter exploration).
    Cmaes,
}

impl Algorithm {
    /// Every algorithm, in the order help texts list them.
    pub const ALL: &'static [Algorithm] = &[
        Algorithm::Enac,
        Algorithm::Lstdq,
        Algorithm::Gpomdp,
        Algorithm::Reinforce,
        Algorithm::Power,
        Algorithm::Cmaes,
    ];

    /// The gradient learners (those that take a step rule).
    pub const GRADIENTS: &'static [Algorithm] = &[
        Algorithm::Enac,
        Algorithm::Lstdq,
        Algorithm::Gpomdp,
        Algorithm::Reinforce,
    ];

    /// The learners of episodic tasks without critic features (baseball, the motor-primitive toy).
    pub const EPISODIC: &'static [Algorithm] = &[
        Algorithm::Enac,
        Algorithm::Gpomdp,
        Algorithm::Reinforce,
        Algorithm::Power,
        Algorithm::Cmaes,
    ];

    /// Whether it learns from parameter draws only (and so needs parameter exploration).
    pub fn needs_parameter_exploration(self) -> bool {
        matches!(self, Algorithm::Power | Algorithm::Cmaes)
    }

    /// Parses a name as printed by [`Algorithm::name`], accepting only those in `allowed`; the
    /// error lists them.
    pub fn parse_among(name: &str, allowed: &[Algorithm]) -> std::result::Result<Self, String> {
        allowed
            .iter()
            .copied()
            .find(|a| a.name() == name)
            .ok_or_else(|| {
                format!(
                    "unknown algorithm '{name}' (one of {})",
                    Self::names(allowed)
                )
            })
    }

    /// The names of `algorithms`, comma-separated.
    pub fn names(algorithms: &[Algorithm]) -> String {
        algorithms
            .iter()
            .map(|a| a.name())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Its name on the command line and in summaries.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Enac => "enac",
            Algorithm::Lstdq => "lstdq",
            Algorithm::Gpomdp => "gpomdp",
            Algorithm::Reinforce => "reinforce",
            Algorithm::Power => "power",
            Algorithm::Cmaes => "cmaes",
        }
    }

    /// Whether it follows the natural gradient.
    pub fn is_natural(self) -> bool {
        matches!(self, Algorithm::Enac | Algorithm::Lstdq)
    }
}

/// How a gradient estimate g becomes a parameter step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StepRule {
    /// Δθ = α g.
    Fixed {
        /// Learning rate α.
        alpha: f64,
    },
    /// Δθ = ε g / √(gᵀ F̂ g): a step of fixed length ε in the Fisher metric (F̂ estimated from the
    /// batch's scores), i.e. a fixed KL divergence ≈ ε²/2 between successive policies.
    Normalized {
        /// Step length ε in the Fisher metric.
        epsilon: f64,
    },
}

impl StepRule {
    /// Checks the rule's number, naming it `alpha` or `epsilon`.
    pub fn validate(&self) -> Result<()> {
        match self {
            StepRule::Fixed { alpha } => check_positive("alpha", *alpha),
            StepRule::Normalized { epsilon } => check_positive("epsilon", *epsilon),
        }
    }

    /// The step for direction `g` given the Fisher estimate `fisher`.
    pub fn step(&self, g: &DVector<f64>, fisher: &DMatrix<f64>) -> DVector<f64> {
        match self {
            StepRule::Fixed { alpha } => g * *alpha,
            StepRule::Normalized { epsilon } => {
                let norm2 = (g.transpose() * fisher * g)[0];
                if norm2 > 0.0 && norm2.is_finite() {
                    g * (epsilon / norm2.sqrt())
                } else {
                    DVector::zeros(g.len())
                }
            }
        }
    }
}

/// Configuration of a learner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerConfig {
    /// Which algorithm. Default eNAC.
    pub algorithm: Algorithm,
    /// Step rule. Default normalised, ε = 0.1.
    pub step: StepRule,
    /// Natural learners: update the actor only when the angle between the gradient estimate and
    /// the one `convergence_lag` batches earlier is at most this (deg); `null` updates every
    /// batch (eNAC only; LSTD-Q always tests). Default null.
    pub convergence_angle_deg: Option<f64>,
    /// τ of the angle test (batches). Default 1.
    pub convergence_lag: usize,
    /// Forgetting factor β applied to the statistics after an actor update (0 = start afresh).
    /// Default 0.
    pub forgetting: f64,
    /// LSTD-Q's eligibility λ. Default 0.
    pub lambda: f64,
    /// eNAC: leave out of the regression the rollouts the task scored with a penalty in place of
    /// a measurement (a swing that struck the tee before the ball), so that w fits the return
    /// where it is a smooth function of θ. Default false (the baseball preset turns it on).
    pub exclude_penalised: bool,
    /// eNAC: ridge-regularise the regression, its penalty chosen by generalized
    /// cross-validation, and step from the second rollout on instead of waiting for dim θ + 1
    /// ([`enac::Enac::solve_ridge`]). Default (null): off, except where an experiment turns it
    /// on (the baseball task, for an arm with a generated demonstration).
    pub ridge: Option<bool>,
}

impl Default for LearnerConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Enac,
            step: StepRule::Normalized { epsilon: 0.1 },
            convergence_angle_deg: None,
            convergence_lag: 1,
            forgetting: 0.0,
            lambda: 0.0,
            exclude_penalised: false,
            ridge: None,
        }
    }
}

impl LearnerConfig {
    /// Checks the fields, naming the bad one relative to the learner's configuration
    /// (`step.epsilon`).
    pub fn validate(&self) -> Result<()> {
        self.step.validate().within("step")?;
        if let Some(a) = self.convergence_angle_deg {
            check_range("convergence_angle_deg", a, 0.0, 180.0)?;
        }
        if self.convergence_lag == 0 {
            return Err(Error::invalid("convergence_lag", "must be >= 1"));
        }
        check_range("forgetting", self.forgetting, 0.0, 1.0)?;
        if self.exclude_penalised && self.algorithm != Algorithm::Enac {
            return Err(Error::invalid(
                "exclude_penalised",
                format!(
                    "is eNAC's (its regression's rows), not {}'s",
                    self.algorithm.name()
                ),
            ));
        }
        if self.ridge == Some(true) && self.algorithm != Algorithm::Enac {
            return Err(Error::invalid(
                "ridge",
                format!(
                    "is eNAC's (its regression), not {}'s",
                    self.algorithm.name()
                ),
            ));
        }
        check_range("lambda", self.lambda, 0.0, 1.0)
    }

    /// The learner this configures (its fields checked, named as `learner.…`).
    pub fn build(&self) -> Result<Box<dyn Learner>> {
        self.validate().within("learner")?;
        Ok(match self.algorithm {
            Algorithm::Enac => Box::new(
                enac::Enac::new(
                    self.step,
                    self.convergence_angle_deg,
                    self.convergence_lag,
                    self.forgetting,
                )
                .excluding_penalised(self.exclude_penalised)
                .with_ridge(self.ridge.unwrap_or(false)),
            ),
            Algorithm::Lstdq => Box::new(lstdq::LstdQ::new(
                self.step,
                self.convergence_angle_deg.unwrap_or(1.0),
                self.forgetting,
                self.lambda,
            )),
            Algorithm::Gpomdp => Box::new(gpomdp::Gpomdp::new(self.step)),
            Algorithm::Reinforce => Box::new(reinforce::Reinforce::new(self.step)),
            Algorithm::Power => Box::new(power::Power::new()),
            Algorithm::Cmaes => Box::new(cmaes::Cmaes::new()),
        })
    }
}

/// What a learner reports about an update.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// ‖g‖ of the gradient estimate (natural for natural learners).
    pub gradient_norm: f64,
    /// ‖Δθ‖ of the step taken (0 when no step).
    pub step_norm: f64,
    /// Angle between this estimate and the one τ batches earlier (deg), if known.
    pub angle_deg: Option<f64>,
    /// The learner's estimate of the expected return J (eNAC's offset), if it has one.
    pub value_estimate: Option<f64>,
    /// Trajectories the estimate rests on.
    pub trajectories: usize,
}

/// An update: the step (none while a natural learner's estimate has not converged) and diagnostics.
#[derive(Clone, Debug)]
pub struct Update {
    /// Δθ, if the actor is to move.
    pub step: Option<DVector<f64>>,
    /// The gradient estimate the step follows.
    pub gradient: DVector<f64>,
    /// New per-parameter σ of parameter exploration, for learners that adapt the search
    /// distribution (CMA-ES); `None` keeps it.
    pub exploration: Option<Vec<f64>>,
    /// Diagnostics.
    pub diagnostics: Diagnostics,
}

/// A learner.
pub trait Learner: Send {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The fewest trajectories per batch it can work with, for dim θ = `dim`.
    fn min_batch(&self, dim: usize) -> usize;
    /// Prepares for a run that starts (or resumes) with `policy`; learners that shape the
    /// exploration (CMA-ES) read it here. Default: nothing.
    fn start(&mut self, _policy: &crate::policy::Policy) -> Result<()> {
        Ok(())
    }
    /// The run went back to an earlier policy (step halving rejected the current one): what the
    /// learner carries from rollouts of policies since then no longer describes the policy it
    /// will step. Default: nothing to drop.
    fn rejected(&mut self) {}
    /// Whether its updates are steps along an estimate, which may be scaled (gradient learners),
    /// rather than moves of its own search distribution (PoWER, CMA-ES). Default true.
    fn takes_steps(&self) -> bool {
        true
    }
    /// Digests a batch; `gamma` is the task's discount.
    fn update(&mut self, batch: &[&Trajectory], gamma: f64) -> Result<Update>;
    /// The statistics it carries between batches, for a checkpoint. Default: none.
    fn state(&self) -> LearnerState {
        LearnerState::None
    }
    /// Restores statistics saved by [`Learner::state`]; none leaves it as new, another
    /// learner's are refused. Default: none carried.
    fn restore(&mut self, state: LearnerState) -> Result<()> {
        match state {
            LearnerState::None => Ok(()),
            other => Err(other.not_for(self.name())),
        }
    }
}

/// What a learner carries between batches, as a checkpoint holds it: its own statistics, or
/// none. Written without a tag, as the learner's fields (null for none), as checkpoints always
/// held them; no two learners' statistics have the same fields, so reading one back finds its
/// learner's variant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LearnerState {
    /// Nothing carried (REINFORCE, GPOMDP; CMA-ES before its first generation).
    None,
    /// eNAC's regression statistics and recent estimates.
    Enac(enac::EnacState),
    /// LSTD-Q(λ)'s A, b and last estimate.
    Lstdq(lstdq::LstdState),
    /// PoWER's kept rollouts.
    Power(power::PowerState),
    /// CMA-ES's step size, covariance and evolution paths.
    Cmaes(cmaes::CmaState),
}

impl LearnerState {
    /// The learner whose statistics these are (`none` for none).
    pub fn learner(&self) -> &'static str {
        match self {
            LearnerState::None => "none",
            LearnerState::Enac(_) => "enac",
            LearnerState::Lstdq(_) => "lstdq",
            LearnerState::Power(_) => "power",
            LearnerState::Cmaes(_) => "cmaes",
        }
    }

    /// The error of restoring these statistics into `learner`, whose they are not.
    pub fn not_for(&self, learner: &'static str) -> Error {
        Error::Learner {
            learner,
            message: format!(
                "cannot restore its statistics: the checkpoint holds {}'s",
                self.learner()
            ),
        }
    }
}

/// The update of a vanilla learner: step `rule` along the gradient estimate `g`.
pub fn vanilla_update(
    g: DVector<f64>,
    rule: &StepRule,
    batch: &[&Trajectory],
    gamma: f64,
) -> Update {
    let step = rule.step(&g, &fisher_estimate(batch, gamma));
    Update {
        diagnostics: Diagnostics {
            gradient_norm: g.norm(),
            step_norm: step.norm(),
            angle_deg: None,
            value_estimate: None,
            trajectories: batch.len(),
        },
        gradient: g,
        step: Some(step),
        exploration: None,
    }
}

/// Angle between two vectors (deg); 90° when either is zero.
pub fn angle_deg(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let (na, nb) = (a.norm(), b.norm());
    if na == 0.0 || nb == 0.0 {
        return 90.0;
    }
    (a.dot(b) / (na * nb)).clamp(-1.0, 1.0).acos().to_degrees()
}

/// F̂ = mean of ψψᵀ over the batch, with ψ the discounted score sum of each trajectory.
pub fn fisher_estimate(batch: &[&Trajectory], gamma: f64) -> DMatrix<f64> {
    let d = batch.first().map_or(0, |t| t.dim);
    let mut f = DMatrix::zeros(d, d);
    for t in batch {
        let psi = t.discounted_score(gamma);
        f.ger(1.0, &psi, &psi, 1.0);
    }
    if !batch.is_empty() {
        f /= batch.len() as f64;
    }
    f
}

/// Checks that the batch has trajectories of one dimension and at least `min` of them.
pub fn check_batch(learner: &'static str, batch: &[&Trajectory], min: usize) -> Result<usize> {
    if batch.len() < min {
        return Err(Error::Learner {
            learner,
            message: format!(
                "needs at least {min} trajectories per batch, got {}",
                batch.len()
            ),
        });
    }
    let d = batch[0].dim;
    if batch.iter().any(|t| t.dim != d) {
        return Err(Error::Learner {
            learner,
            message: "trajectories of different parameter dimensions in one batch".into(),
        });
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::{Exploration, Policy};

    /// Every learner's statistics, new and (CMA-ES) after its start, read back from their JSON
    /// as the same learner's: no two learners' fields overlap. Another learner's are refused.
    #[test]
    fn each_learners_statistics_read_back_as_its_own() {
        let policy = Policy::new(
            2,
            3,
            vec![0.5; 6],
            Exploration::Parameter { sigma: vec![0.1] },
            0.1,
        )
        .unwrap();
        for &algorithm in Algorithm::ALL {
            let config = LearnerConfig {
                algorithm,
                ..LearnerConfig::default()
            };
            let mut learner = config.build().unwrap();
            learner.start(&policy).unwrap();
            let state = learner.state();
            let json = serde_json::to_string(&state).unwrap();
            let back: LearnerState = serde_json::from_str(&json).unwrap();
            assert_eq!(back, state, "{}: {json}", learner.name());
            let expected = match algorithm {
                Algorithm::Reinforce | Algorithm::Gpomdp => "none",
                other => other.name(),
            };
            assert_eq!(back.learner(), expected, "{json}");
            learner.restore(back).unwrap();
        }
        let mut enac = LearnerConfig::default().build().unwrap();
        let cmaes = LearnerConfig {
            algorithm: Algorithm::Cmaes,
            ..LearnerConfig::default()
        };
        let mut cma = cmaes.build().unwrap();
        cma.start(&policy).unwrap();
        let e = enac.restore(cma.state()).unwrap_err().to_string();
        assert!(e.contains("enac") && e.contains("cmaes's"), "{e}");
    }
}
