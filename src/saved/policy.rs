//! A learned swing policy on disk: everything `swing --policy` needs to replay it exactly.

use serde::{Deserialize, Serialize};

use crate::dmp::{Dmp, DmpConfig};
use crate::error::Result;
use crate::files::VersionedFile;
use crate::policy::Policy;
use crate::tasks::baseball::{EpisodicParameters, SwingConfig, SwingSetup, ThetaLayout};

/// The primitive's fixed part, as saved with a policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveFile {
    /// Constants.
    pub config: DmpConfig,
    /// Duration τ (s).
    pub tau: f64,
    /// Start per joint (rad).
    pub start: Vec<f64>,
    /// Goal per joint (rad).
    pub goal: Vec<f64>,
}

impl PrimitiveFile {
    /// The fixed part of `dmp`.
    pub fn of(dmp: &Dmp) -> Self {
        Self {
            config: dmp.config.clone(),
            tau: dmp.tau,
            start: dmp.start.clone(),
            goal: dmp.goal.clone(),
        }
    }
}

/// A learned swing policy (`nac-sim policy`, version 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyFile {
    /// The robot's actuated joints, in order.
    pub joint_names: Vec<String>,
    /// The swing configuration it was learned in (scene, controller, demonstration, effort cost).
    pub swing: SwingConfig,
    /// The primitive's start, goal, duration and constants.
    pub primitive: PrimitiveFile,
    /// The policy: θ (the weights, joints × basis, joint-major) and its exploration.
    pub policy: Policy,
    /// Updates it took.
    pub update: usize,
    /// Exploring episodes it took.
    pub episodes: usize,
    /// Its mean swing's flight distance when saved (m).
    pub flight_distance_m: f64,
    /// Which episodic parameters follow the weights in θ; absent in files of nac-sim 0.2,
    /// whose layout is inferred from their count ([`ThetaLayout::inferred`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub episodic: Option<EpisodicParameters>,
}

impl PolicyFile {
    /// How its θ is laid out on the primitive of `setup`: as the file says, or inferred.
    pub fn layout(&self, setup: &SwingSetup) -> Result<ThetaLayout> {
        match self.episodic {
            Some(episodic) => Ok(ThetaLayout::of_episodic(setup, episodic)),
            None => ThetaLayout::inferred(setup, self.policy.episodic_dim()),
        }
    }
}

impl VersionedFile for PolicyFile {
    const FORMAT: &'static str = "nac-sim policy";
    const VERSION: u32 = 1;

    fn check(&self) -> std::result::Result<(), String> {
        let p = &self.primitive;
        let dof = self.joint_names.len();
        if p.start.len() != dof || p.goal.len() != dof {
            return Err(format!("its primitive does not have {dof} joints"));
        }
        let expected = dof * p.config.basis_count;
        if self.policy.action_dim != dof
            || self.policy.feature_dim != p.config.basis_count
            || self.policy.gain_dim() != expected
            || self.policy.theta.len() < expected
        {
            return Err(format!(
                "its policy has {} parameters for {} × {} but the primitive needs {dof} joints × {} basis functions = {expected}",
                self.policy.theta.len(),
                self.policy.action_dim,
                self.policy.feature_dim,
                p.config.basis_count
            ));
        }
        let layout = expected + self.policy.sigma_dim() + self.policy.episodic_dim();
        if self.policy.theta.len() != layout {
            return Err(format!(
                "its policy has {} parameters, but its layout needs {layout}: {expected} weights, {} of the exploration's σ and {} episodic",
                self.policy.theta.len(),
                self.policy.sigma_dim(),
                self.policy.episodic_dim()
            ));
        }
        if !self.policy.theta.iter().all(|v| v.is_finite()) {
            return Err("its parameters are not all finite".into());
        }
        Ok(())
    }
}

impl PolicyFile {
    /// The primitive with the policy's mean weights.
    pub fn primitive(&self) -> Result<Dmp> {
        let p = &self.primitive;
        let mut dmp = Dmp::new(p.config.clone(), p.tau, p.start.clone(), p.goal.clone())?;
        dmp.set_param_vector(self.policy.gains())?;
        Ok(dmp)
    }
}
