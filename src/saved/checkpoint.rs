//! A run's checkpoint: written after every update into its run folder, enough to continue the run
//! bit-identically and to keep the outputs the run started with.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::files::VersionedFile;
use crate::rollout::TaskStats;
use crate::train::RunState;

/// The outputs of a run, kept in its checkpoints so that a resumed run writes where the original
/// would have (absolute paths), within the rule of [`crate::files::outputs`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOutputs {
    /// The `.rrd` recording (none: not recorded to a file).
    pub recording: Option<PathBuf>,
    /// The Rerun viewer the run streamed to, if any.
    pub viewer: Option<String>,
    /// The JSON summary.
    pub summary: Option<PathBuf>,
    /// The learned policy file (baseball).
    pub policy: Option<PathBuf>,
    /// The SHA-256 (hex) of each output file as this run last wrote it, by path: what a resumed
    /// run may overwrite outside its run directory. Empty in checkpoints of nac-sim 0.1.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub written: BTreeMap<PathBuf, String>,
}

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

/// The checkpoint file of a run folder.
pub fn checkpoint_path(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoint.json")
}
