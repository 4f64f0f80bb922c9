//! Linear-Gaussian policies: parameters θ, exploration, sampling and ∇θ log π.
//!
//! The mean action is linear in task features, `μ(x) = Θ φ(x)` with Θ (actions × features)
//! stored row-major in θ. Exploration is either
//! - on the actions, every step: `u ~ N(Θ φ(x), σ² I)`, where σ may itself be learned (the
//!   entries of θ after Θ: one σ under two parameterisations, or one log σ per action,
//!   [`Sigma`]); or
//! - on the parameters, once per episode: `Θ̃ ~ N(Θ, diag(s²))`, then `u = Θ̃ φ(x)`.
//!
//! A policy may also carry episodic parameters η (the last entries of θ), drawn once per episode
//! as `η̃ ~ N(η, diag(s_η²))` whatever the exploration of Θ and handed to the task when the
//! episode begins (the baseball swing's log-duration): the mixed policy's score is the actions'
//! (or Θ̃'s) plus η̃'s.
//!
//! The policy knows nothing of what θ means to a task.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::rng::{Rng, standard_normal};

/// Bound on the logistic σ's parameter η (see [`Policy::apply`]).
pub const ETA_LIMIT: f64 = 15.0;

/// How the action noise's standard deviation σ is set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Sigma {
    /// σ is fixed (not a parameter).
    Fixed {
        /// Standard deviation, in action units.
        sigma: f64,
    },
    /// σ is the last parameter itself; kept above `floor` by the learner's step.
    Direct {
        /// Smallest σ allowed.
        floor: f64,
    },
    /// σ = floor + 1 / (1 + exp η), η the last parameter (the paper's cart-pole).
    Logistic {
        /// σ as η → ∞.
        floor: f64,
    },
    /// One σⱼ = exp ρⱼ per action, the ρⱼ the parameters after Θ: the paper's Gaussian policy
    /// learning its exploration per degree of freedom, log-parameterised so that a step changes
    /// σ by the same factor at any scale (ρⱼ's Fisher information is 2 per noisy step, whatever
    /// σ). Each σⱼ is kept within [`min`, `max`] by the learner's step.
    PerAction {
        /// Smallest σ allowed.
        min: f64,
        /// Largest σ allowed.
        max: f64,
    },
}

/// Where the exploration noise enters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Exploration {
    /// Gaussian noise on every action.
    Action {
        /// Its standard deviation.
        sigma: Sigma,
    },
    /// Gaussian noise on the mean parameters, drawn once per episode.
    Parameter {
        /// Standard deviation per mean parameter; one value applies to all.
        sigma: Vec<f64>,
    },
    /// Gaussian noise on the mean parameters, drawn once per episode, with one σⱼ = exp ρⱼ per
    /// action shared by that action's weights (a joint's, in a primitive), the ρⱼ the parameters
    /// after Θ: a search distribution whose Fisher matrix is diag(1/σ², 2·features), so that the
    /// natural gradient steps the mean in units of its own spread and narrows (or widens) each
    /// spread by a factor per step (the natural evolution strategies' separable Gaussian). Each
    /// σⱼ is kept within [`min`, `max`].
    LearnedParameter {
        /// Smallest σ allowed.
        min: f64,
        /// Largest σ allowed.
        max: f64,
    },
}

/// A linear-Gaussian policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Policy {
    /// Number of actions.
    pub action_dim: usize,
    /// Number of features per action.
    pub feature_dim: usize,
    /// θ: Θ row-major (action_dim · feature_dim entries), then σ's parameters if σ is learned,
    /// then the episodic parameters η.
    pub theta: Vec<f64>,
    /// How it explores.
    pub exploration: Exploration,
    /// The standard deviation of each episodic parameter's draw (one per η; none by default).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub episodic_sigma: Vec<f64>,
}

/// What a policy draws at the start of an episode.
#[derive(Clone, Debug)]
pub struct EpisodeDraw {
    /// The mean parameters acted with this episode (Θ̃ under parameter noise, else Θ).
    pub gains: Vec<f64>,
    /// The episodic parameters of this episode (η̃; η without noise).
    pub episodic: Vec<f64>,
    /// ∇θ log p(Θ̃, η̃) of the draw (zero without noise).
    pub score: DVector<f64>,
}

impl Policy {
    /// A policy with mean gains `gains` (row-major, actions × features) and `exploration`; a
    /// learned σ starts at `sigma0` (ignored otherwise).
    pub fn new(
        action_dim: usize,
        feature_dim: usize,
        gains: Vec<f64>,
        exploration: Exploration,
        sigma0: f64,
    ) -> Result<Self> {
        if gains.len() != action_dim * feature_dim || action_dim == 0 || feature_dim == 0 {
            return Err(Error::invalid(
                "policy",
                format!(
                    "{} gains for {action_dim} actions × {feature_dim} features",
                    gains.len()
                ),
            ));
        }
        let mut theta = gains;
        match &exploration {
            Exploration::Action { sigma } => match sigma {
                Sigma::Fixed { sigma } => positive("exploration.sigma", *sigma)?,
                Sigma::Direct { floor } => {
                    positive("exploration.floor", *floor)?;
                    if !(sigma0.is_finite() && sigma0 > *floor) {
                        return Err(Error::invalid(
                            "sigma",
                            format!(
                                "initial σ {sigma0} must be finite and above the floor {floor}"
                            ),
                        ));
                    }
                    theta.push(sigma0);
                }
                Sigma::Logistic { floor } => {
                    positive("exploration.floor", *floor)?;
                    let excess = sigma0 - floor;
                    if !(excess > 0.0 && excess < 1.0) {
                        return Err(Error::invalid(
                            "sigma",
                            format!("initial σ {sigma0} must lie in ({floor}, {})", floor + 1.0),
                        ));
                    }
                    // σ − floor = 1/(1+e^η)  ⇒  η = ln(1/excess − 1).
                    theta.push((1.0 / excess - 1.0).ln());
                }
                Sigma::PerAction { min, max } => {
                    theta.extend(log_sigmas(*min, *max, sigma0, action_dim)?);
                }
            },
            Exploration::LearnedParameter { min, max } => {
                theta.extend(log_sigmas(*min, *max, sigma0, action_dim)?);
            }
            Exploration::Parameter { sigma } => {
                if sigma.len() != 1 && sigma.len() != theta.len() {
                    return Err(Error::invalid(
                        "exploration.sigma",
                        format!("needs 1 or {} values, got {}", theta.len(), sigma.len()),
                    ));
                }
                for s in sigma {
                    positive("exploration.sigma", *s)?;
                }
            }
        }
        Ok(Self {
            action_dim,
            feature_dim,
            theta,
            exploration,
            episodic_sigma: Vec::new(),
        })
    }

    /// The policy with episodic parameters appended to θ: initial values `initial`, each drawn
    /// per episode with standard deviation `sigma` (positive, finite).
    pub fn with_episodic(mut self, initial: Vec<f64>, sigma: Vec<f64>) -> Result<Self> {
        if initial.len() != sigma.len() || !initial.iter().all(|v| v.is_finite()) {
            return Err(Error::invalid(
                "episodic",
                format!(
                    "{} finite initial values for {} standard deviations",
                    initial.len(),
                    sigma.len()
                ),
            ));
        }
        for s in &sigma {
            positive("episodic_sigma", *s)?;
        }
        self.theta.extend(initial);
        self.episodic_sigma.extend(sigma);
        Ok(self)
    }

    /// Number of episodic parameters.
    pub fn episodic_dim(&self) -> usize {
        self.episodic_sigma.len()
    }

    /// Index in θ of the first episodic parameter.
    fn episodic_start(&self) -> usize {
        self.theta.len() - self.episodic_dim()
    }

    /// The mean episodic parameters η.
    pub fn episodic(&self) -> &[f64] {
        &self.theta[self.episodic_start()..]
    }

    /// What an episode acts with when the policy does not explore: Θ and η.
    pub fn mean_draw(&self) -> EpisodeDraw {
        EpisodeDraw {
            gains: self.gains().to_vec(),
            episodic: self.episodic().to_vec(),
            score: DVector::zeros(self.dim()),
        }
    }

    /// Whether `other` has this policy's shape: the same actions and features, the same number
    /// of parameters and of episodic parameters, the same kind of exploration (a checkpoint's
    /// policy must have its run's shape to resume it).
    pub fn same_shape(&self, other: &Policy) -> bool {
        self.action_dim == other.action_dim
            && self.feature_dim == other.feature_dim
            && self.theta.len() == other.theta.len()
            && self.episodic_sigma.len() == other.episodic_sigma.len()
            && std::mem::discriminant(&self.exploration)
                == std::mem::discriminant(&other.exploration)
    }

    /// Number of parameters, dim θ.
    pub fn dim(&self) -> usize {
        self.theta.len()
    }

    /// Number of mean parameters (entries of Θ).
    pub fn gain_dim(&self) -> usize {
        self.action_dim * self.feature_dim
    }

    /// The mean gains Θ (row-major).
    pub fn gains(&self) -> &[f64] {
        &self.theta[..self.gain_dim()]
    }

    /// Whether actions are noisy every step.
    pub fn has_action_noise(&self) -> bool {
        matches!(self.exploration, Exploration::Action { .. })
    }

    /// The action noise's σ and dσ/d(its parameter); `None` without action noise. Per-action σ
    /// gives their geometric mean (and 0: no one parameter).
    pub fn sigma(&self) -> Option<(f64, f64)> {
        match &self.exploration {
            Exploration::Action { sigma } => Some(match sigma {
                Sigma::Fixed { sigma } => (*sigma, 0.0),
                Sigma::Direct { .. } => (self.theta[self.gain_dim()], 1.0),
                Sigma::Logistic { floor } => {
                    let eta = self.theta[self.gain_dim()];
                    let s = 1.0 / (1.0 + eta.exp());
                    (floor + s, -s * (1.0 - s))
                }
                Sigma::PerAction { .. } => {
                    let logs = self.sigma_parameters();
                    ((logs.iter().sum::<f64>() / logs.len() as f64).exp(), 0.0)
                }
            }),
            Exploration::Parameter { .. } | Exploration::LearnedParameter { .. } => None,
        }
    }

    /// Each action's noise σ (empty without action noise).
    pub fn action_sigmas(&self) -> Vec<f64> {
        match &self.exploration {
            Exploration::Action {
                sigma: Sigma::PerAction { .. },
            } => self.sigma_parameters().iter().map(|r| r.exp()).collect(),
            Exploration::Action { .. } => {
                let s = self.sigma().map_or(0.0, |s| s.0);
                vec![s; self.action_dim]
            }
            Exploration::Parameter { .. } | Exploration::LearnedParameter { .. } => Vec::new(),
        }
    }

    /// Each mean parameter's draw σ under parameter exploration (empty under action noise).
    pub fn parameter_sigmas(&self) -> Vec<f64> {
        match &self.exploration {
            Exploration::Parameter { sigma } => (0..self.gain_dim())
                .map(|i| Self::parameter_sigma(sigma, i))
                .collect(),
            Exploration::LearnedParameter { .. } => {
                let k = self.feature_dim;
                (0..self.gain_dim())
                    .map(|i| self.sigma_parameters()[i / k].exp())
                    .collect()
            }
            Exploration::Action { .. } => Vec::new(),
        }
    }

    /// Number of σ's parameters in θ (after Θ): 0 when σ is fixed or there is no action noise.
    pub fn sigma_dim(&self) -> usize {
        match &self.exploration {
            Exploration::Action {
                sigma: Sigma::Direct { .. } | Sigma::Logistic { .. },
            } => 1,
            Exploration::Action {
                sigma: Sigma::PerAction { .. },
            } => self.action_dim,
            Exploration::LearnedParameter { .. } => self.action_dim,
            _ => 0,
        }
    }

    /// σ's parameters in θ.
    fn sigma_parameters(&self) -> &[f64] {
        let i = self.gain_dim();
        &self.theta[i..i + self.sigma_dim()]
    }

    /// Whether σ is a learned parameter.
    pub fn learns_sigma(&self) -> bool {
        self.sigma_dim() > 0
    }

    /// Replaces the per-parameter σ of parameter exploration: one value, one per mean parameter,
    /// or one per parameter of θ (mean parameters, then episodic ones), each positive and finite.
    pub fn set_parameter_sigma(&mut self, mut sigma: Vec<f64>) -> Result<()> {
        let Exploration::Parameter { .. } = &self.exploration else {
            return Err(Error::invalid(
                "exploration",
                "the learner adapts parameter exploration, but the policy explores in its actions",
            ));
        };
        let (gains, all) = (self.gain_dim(), self.dim());
        if sigma.len() != 1 && sigma.len() != gains && sigma.len() != all {
            return Err(Error::invalid(
                "exploration.sigma",
                format!("needs 1, {gains} or {all} values, got {}", sigma.len()),
            ));
        }
        for s in &sigma {
            positive("exploration.sigma", *s)?;
        }
        if sigma.len() == all && all > gains {
            self.episodic_sigma = sigma.split_off(gains);
        }
        self.exploration = Exploration::Parameter { sigma };
        Ok(())
    }

    /// Parameter-noise standard deviation of mean parameter `i`.
    fn parameter_sigma(sigma: &[f64], i: usize) -> f64 {
        if sigma.len() == 1 { sigma[0] } else { sigma[i] }
    }

    /// Draws what the episode acts with.
    pub fn begin_episode(&self, rng: &mut Rng) -> EpisodeDraw {
        let mut score = DVector::zeros(self.dim());
        let gains = match &self.exploration {
            Exploration::Parameter { sigma } => self
                .gains()
                .iter()
                .enumerate()
                .map(|(i, g)| {
                    let s = Self::parameter_sigma(sigma, i);
                    let e = s * standard_normal(rng);
                    score[i] = e / (s * s);
                    g + e
                })
                .collect(),
            Exploration::LearnedParameter { .. } => {
                let (n, k) = (self.gain_dim(), self.feature_dim);
                (0..n)
                    .map(|i| {
                        let s = self.theta[n + i / k].exp();
                        let e = s * standard_normal(rng);
                        score[i] = e / (s * s);
                        // d/dρ log N(Θ̃; Θ, e^{2ρ}) = Σ over the action's weights of e²/σ² − 1.
                        score[n + i / k] += e * e / (s * s) - 1.0;
                        self.theta[i] + e
                    })
                    .collect()
            }
            Exploration::Action { .. } => self.gains().to_vec(),
        };
        let start = self.episodic_start();
        let episodic = self
            .episodic_sigma
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let e = s * standard_normal(rng);
                score[start + k] = e / (s * s);
                self.theta[start + k] + e
            })
            .collect();
        EpisodeDraw {
            gains,
            episodic,
            score,
        }
    }

    /// The mean action Θφ (with the episode's gains) into `action`.
    pub fn mean_action(gains: &[f64], features: &[f64], action: &mut [f64]) {
        let k = features.len();
        for (a, row) in action.iter_mut().zip(gains.chunks_exact(k)) {
            *a = row.iter().zip(features).map(|(g, f)| g * f).sum();
        }
    }

    /// Samples an action for `features` into `action` and, under action noise, writes
    /// ∇θ log π(u|x) into `score` (length dim θ; left untouched otherwise).
    pub fn act(
        &self,
        draw: &EpisodeDraw,
        features: &[f64],
        rng: &mut Rng,
        action: &mut [f64],
        score: &mut [f64],
    ) {
        Self::mean_action(&draw.gains, features, action);
        let Some((sigma, dsigma)) = self.sigma() else {
            return;
        };
        let k = self.feature_dim;
        if let Exploration::Action {
            sigma: Sigma::PerAction { .. },
        } = &self.exploration
        {
            let first = self.gain_dim();
            for (j, a) in action.iter_mut().enumerate() {
                let sigma = self.theta[first + j].exp();
                let e = sigma * standard_normal(rng);
                *a += e;
                for (i, f) in features.iter().enumerate() {
                    score[j * k + i] = e * f / (sigma * sigma);
                }
                // d/dρ log N(u; μ, e^{2ρ}) = e²/σ² − 1.
                score[first + j] = e * e / (sigma * sigma) - 1.0;
            }
            return;
        }
        let mut sq = 0.0;
        for (j, a) in action.iter_mut().enumerate() {
            let e = sigma * standard_normal(rng);
            *a += e;
            sq += e * e;
            for (i, f) in features.iter().enumerate() {
                score[j * k + i] = e * f / (sigma * sigma);
            }
        }
        if self.learns_sigma() {
            let m = self.action_dim as f64;
            // d/dσ log N(u; μ, σ²I) = Σ e²/σ³ − m/σ.
            score[self.gain_dim()] = (sq / sigma.powi(3) - m / sigma) * dsigma;
        }
    }

    /// Scales the exploration's σ by `factor` (positive): a fixed σ or parameter σ directly, a
    /// learned log σ by adding ln factor (within its bounds); σ learned through the logistic or
    /// directly is left to the learner.
    pub fn scale_exploration(&mut self, factor: f64) {
        let i = self.gain_dim();
        let n = self.sigma_dim();
        match &mut self.exploration {
            Exploration::Action {
                sigma: Sigma::Fixed { sigma },
            } => *sigma *= factor,
            Exploration::Parameter { sigma } => sigma.iter_mut().for_each(|s| *s *= factor),
            Exploration::Action {
                sigma: Sigma::PerAction { min, max },
            }
            | Exploration::LearnedParameter { min, max } => {
                let (lo, hi) = (min.ln(), max.ln());
                for rho in &mut self.theta[i..i + n] {
                    *rho = (*rho + factor.ln()).clamp(lo, hi);
                }
            }
            Exploration::Action { .. } => {}
        }
    }

    /// Applies a step Δθ, keeping a directly parameterised σ above its floor and per-action σ
    /// within their bounds.
    pub fn apply(&mut self, delta: &DVector<f64>) -> Result<()> {
        if delta.len() != self.dim() || !delta.iter().all(|d| d.is_finite()) {
            return Err(Error::Divergence(format!(
                "parameter step of length {} with non-finite entries or wrong size (dim θ = {})",
                delta.len(),
                self.dim()
            )));
        }
        for (t, d) in self.theta.iter_mut().zip(delta.iter()) {
            *t += d;
        }
        let i = self.gain_dim();
        match &self.exploration {
            Exploration::Action {
                sigma: Sigma::Direct { floor },
            } => self.theta[i] = self.theta[i].max(*floor),
            // Beyond |η| = 15 the logistic is flat to 3e-7: η's score vanishes and the
            // regressions lose rank, so η stays within ±15.
            Exploration::Action {
                sigma: Sigma::Logistic { .. },
            } => self.theta[i] = self.theta[i].clamp(-ETA_LIMIT, ETA_LIMIT),
            Exploration::Action {
                sigma: Sigma::PerAction { min, max },
            }
            | Exploration::LearnedParameter { min, max } => {
                let (lo, hi) = (min.ln(), max.ln());
                let n = self.sigma_dim();
                for rho in &mut self.theta[i..i + n] {
                    *rho = rho.clamp(lo, hi);
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// `count` learned log σ, each starting at ln `sigma0`, after checking that `sigma0` lies in the
/// learned range [`min`, `max`] (`min` > 0).
fn log_sigmas(min: f64, max: f64, sigma0: f64, count: usize) -> Result<Vec<f64>> {
    positive("exploration.min", min)?;
    if !(max.is_finite() && max >= min && sigma0 >= min && sigma0 <= max) {
        return Err(Error::invalid(
            "sigma",
            format!("initial σ {sigma0} must lie in [{min}, {max}]"),
        ));
    }
    Ok(vec![sigma0.ln(); count])
}

fn positive(field: &str, v: f64) -> Result<()> {
    crate::error::check_positive(field, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, stream};

    /// The score's expectation is zero and it matches a finite difference of log π.
    #[test]
    fn action_score_is_the_gradient_of_log_density() {
        for (sigma, params) in [
            (Sigma::Logistic { floor: 0.1 }, 5),
            (
                Sigma::PerAction {
                    min: 0.01,
                    max: 4.0,
                },
                6,
            ),
        ] {
            let policy = Policy::new(
                2,
                2,
                vec![0.5, -1.0, 2.0, 0.1],
                Exploration::Action { sigma },
                0.4,
            )
            .unwrap();
            assert_eq!(policy.dim(), params);
            let features = [0.7, -0.3];
            let mut rng = stream(3, Purpose::Fixture, &[]);
            let draw = policy.begin_episode(&mut rng);
            let mut u = [0.0; 2];
            let mut score = vec![0.0; params];
            policy.act(&draw, &features, &mut rng, &mut u, &mut score);
            let log_density = |p: &Policy| {
                let sigmas = p.action_sigmas();
                let mut mu = [0.0; 2];
                Policy::mean_action(p.gains(), &features, &mut mu);
                (0..2)
                    .map(|j| -0.5 * ((u[j] - mu[j]) / sigmas[j]).powi(2) - sigmas[j].ln())
                    .sum::<f64>()
            };
            for (i, s) in score.iter().enumerate() {
                let h = 1e-6;
                let (mut plus, mut minus) = (policy.clone(), policy.clone());
                plus.theta[i] += h;
                minus.theta[i] -= h;
                let fd = (log_density(&plus) - log_density(&minus)) / (2.0 * h);
                assert!((fd - s).abs() < 1e-6, "θ{i}: {fd} vs {s}");
            }
        }
    }

    /// Per-action σ starts at σ₀ for every action and stays within its bounds.
    #[test]
    fn per_action_sigma_is_bounded() {
        let mut policy = Policy::new(
            2,
            1,
            vec![0.0, 0.0],
            Exploration::Action {
                sigma: Sigma::PerAction { min: 0.5, max: 2.0 },
            },
            1.0,
        )
        .unwrap();
        assert_eq!(policy.action_sigmas(), vec![1.0, 1.0]);
        policy
            .apply(&DVector::from_vec(vec![0.0, 0.0, -5.0, 0.3]))
            .unwrap();
        let s = policy.action_sigmas();
        assert!(
            (s[0] - 0.5).abs() < 1e-12 && (s[1] - 0.3f64.exp()).abs() < 1e-12,
            "{s:?}"
        );
        assert!(
            Policy::new(
                1,
                1,
                vec![0.0],
                Exploration::Action {
                    sigma: Sigma::PerAction { min: 0.5, max: 2.0 }
                },
                3.0
            )
            .is_err()
        );
    }

    #[test]
    fn parameter_score_is_the_gradient_of_the_draw_density() {
        let policy = Policy::new(
            1,
            3,
            vec![1.0, 2.0, 3.0],
            Exploration::Parameter {
                sigma: vec![0.1, 0.2, 0.5],
            },
            0.0,
        )
        .unwrap();
        let mut rng = stream(4, Purpose::Fixture, &[]);
        let draw = policy.begin_episode(&mut rng);
        for i in 0..3 {
            let s = [0.1, 0.2, 0.5][i];
            let expected = (draw.gains[i] - policy.theta[i]) / (s * s);
            assert!((draw.score[i] - expected).abs() < 1e-12);
        }
    }

    /// Learned per-action parameter σ: the draw's score is ∇ log N(Θ̃; Θ, σ²) in Θ and in each
    /// action's log σ (finite differences of the log density).
    #[test]
    fn learned_parameter_score_is_the_gradient_of_the_draw_density() {
        let policy = Policy::new(
            2,
            2,
            vec![1.0, 2.0, 3.0, -1.0],
            Exploration::LearnedParameter {
                min: 0.01,
                max: 5.0,
            },
            0.3,
        )
        .unwrap();
        assert_eq!(policy.dim(), 6);
        let mut rng = stream(5, Purpose::Fixture, &[]);
        let draw = policy.begin_episode(&mut rng);
        let log_density = |p: &Policy| {
            p.gains()
                .iter()
                .zip(p.parameter_sigmas())
                .zip(&draw.gains)
                .map(|((m, s), g)| -0.5 * ((g - m) / s).powi(2) - s.ln())
                .sum::<f64>()
        };
        for i in 0..policy.dim() {
            let h = 1e-6;
            let (mut plus, mut minus) = (policy.clone(), policy.clone());
            plus.theta[i] += h;
            minus.theta[i] -= h;
            let fd = (log_density(&plus) - log_density(&minus)) / (2.0 * h);
            assert!(
                (fd - draw.score[i]).abs() < 1e-5,
                "θ{i}: {fd} vs {}",
                draw.score[i]
            );
        }
        let mut narrowed = policy.clone();
        narrowed.scale_exploration(0.5);
        assert!((narrowed.parameter_sigmas()[3] - 0.15).abs() < 1e-12);
    }
}
