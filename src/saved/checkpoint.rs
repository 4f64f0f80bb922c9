//! A run's checkpoint: written after every update into its run folder, enough to continue the run
//! bit-identically and to keep the outputs the run started with.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::files::{RunOutputs, VersionedFile};
use crate::rollout::TaskStats;
use crate::train::RunState;

/// A checkpoint: the configuration `C` of an experiment and its run state.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(deserialize = "C: DeserializeOwned, S: TaskStats")
)]
pub struct Checkpoint<C, S: TaskStats> {
    /// The experiment's name, e.g. `baseball`.
    pub experiment: String,
    /// The effective configuration of the run.
    pub config: C,
    /// The run after its last update: policy, learner statistics, counters and curve.
    pub run: RunState<S>,
    /// Wall time spent so far (s).
    pub wall_s: f64,
    /// Rerun recording id shared by all parts of the run.
    pub recording_id: Option<String>,
    /// Where the run writes its outputs.
    pub outputs: RunOutputs,
}

impl<C: Serialize + DeserializeOwned, S: TaskStats> VersionedFile for Checkpoint<C, S> {
    const FORMAT: &'static str = "nac-sim checkpoint";
    const VERSION: u32 = 2;

    fn check(&self) -> std::result::Result<(), String> {
        let run = &self.run;
        if run.curve.len() != run.update {
            return Err(format!(
                "holds {} curve points for {} updates",
                run.curve.len(),
                run.update
            ));
        }
        if !run.policy.theta.iter().all(|v| v.is_finite()) {
            return Err("its policy's parameters are not all finite".into());
        }
        Ok(())
    }
}
