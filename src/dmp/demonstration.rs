//! A demonstrated movement: joint angles over time, read from JSON.
//!
//! ```json
//! { "description": "…", "joint_names": ["a", "b"], "time_s": [0.0, 0.002, …],
//!   "positions_rad": [[0.1, 0.2], [0.1, 0.21], …] }
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Joint angles sampled over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Demonstration {
    /// What was demonstrated and how the file was made.
    #[serde(default)]
    pub description: String,
    /// One name per joint, in the column order of `positions_rad`.
    pub joint_names: Vec<String>,
    /// Sample times (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// One row per sample, one angle per joint (rad).
    pub positions_rad: Vec<Vec<f64>>,
}

impl Demonstration {
    /// Reads and checks a demonstration file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::assets::read_text(path)?;
        let demo: Demonstration = serde_json::from_str(&text).map_err(|e| Error::Json {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        demo.validate().map_err(|message| Error::Json {
            path: PathBuf::from(path),
            message,
        })?;
        Ok(demo)
    }

    /// Checks shape, finiteness and monotonic time.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let n = self.joint_names.len();
        if n == 0 {
            return Err("joint_names is empty".into());
        }
        if self.time_s.len() < 3 {
            return Err(format!(
                "needs at least 3 samples, has {}",
                self.time_s.len()
            ));
        }
        if self.positions_rad.len() != self.time_s.len() {
            return Err(format!(
                "time_s has {} samples but positions_rad has {}",
                self.time_s.len(),
                self.positions_rad.len()
            ));
        }
        for (k, row) in self.positions_rad.iter().enumerate() {
            if row.len() != n {
                return Err(format!(
                    "positions_rad[{k}] has {} angles, expected {n}",
                    row.len()
                ));
            }
            if !row.iter().all(|v| v.is_finite()) {
                return Err(format!("positions_rad[{k}] has a non-finite angle"));
            }
        }
        if !self.time_s.iter().all(|t| t.is_finite()) {
            return Err("time_s has a non-finite entry".into());
        }
        if let Some(k) = self.time_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "time_s is not strictly increasing at sample {}",
                k + 1
            ));
        }
        Ok(())
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    /// Checks that the columns are exactly `names`, in order.
    pub fn check_joints(&self, names: &[String], path: &Path) -> Result<()> {
        if self.joint_names != names {
            return Err(Error::Json {
                path: path.to_path_buf(),
                message: format!(
                    "demonstrates joints [{}] but the robot's joints are [{}]",
                    self.joint_names.join(", "),
                    names.join(", ")
                ),
            });
        }
        Ok(())
    }
}
