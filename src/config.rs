//! Effective configurations: defaults, then a JSON document deep-merged over them (unknown keys
//! rejected by the structs' `deny_unknown_fields`), then overrides (the command line's flags,
//! or a Python caller's keywords), set on the typed configuration. A file is read once (it may
//! be a pipe). The command line and the Python package both go through here, so a key means
//! the same and fails the same everywhere.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::{Error, Result};
use crate::experiment::Experiment;
use crate::learn::{Algorithm, StepRule};

/// A configuration document, read: from a file, or given as a value (named in errors by
/// `path`, e.g. `<dict>`).
pub struct ConfigFile {
    path: PathBuf,
    value: Value,
}

impl ConfigFile {
    /// A configuration given as a JSON value; `source` names it in errors.
    pub fn from_value(value: Value, source: impl Into<PathBuf>) -> Self {
        Self {
            path: source.into(),
            value,
        }
    }

    /// The configuration's JSON value.
    pub fn value(&self) -> &Value {
        &self.value
    }

    /// Where it came from (a file's path, or the name given to [`Self::from_value`]).
    pub fn source(&self) -> &Path {
        &self.path
    }
}

/// What a learning run's caller may set over its configuration (the command line's
/// `--algo`, `--seed`, `--episodes`, `--rollouts`, `--step-size`).
#[derive(Clone, Debug, Default)]
pub struct LearnOverrides {
    /// The algorithm.
    pub algo: Option<Algorithm>,
    /// The master seed.
    pub seed: Option<u64>,
    /// Exploring episodes.
    pub episodes: Option<u64>,
    /// Rollouts per update.
    pub rollouts: Option<u64>,
    /// The step size (α, or ε of a normalised step).
    pub step_size: Option<f64>,
}

/// Reads the configuration file at `path`, if any.
pub fn load(path: Option<&Path>) -> Result<Option<ConfigFile>> {
    let Some(path) = path else { return Ok(None) };
    let text = crate::files::read_text(path)?;
    let value = serde_json::from_str(&text).map_err(|e| Error::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(Some(ConfigFile {
        path: path.to_path_buf(),
        value,
    }))
}

/// Merges `over` into `base`: objects key by key, anything else replaced.
pub fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Object(b), Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (_, Value::Null) => {}
        (slot, v) => *slot = v,
    }
}

/// `defaults` with `file` (if any) merged over them.
pub fn layered<T: Serialize + DeserializeOwned>(
    defaults: &T,
    file: Option<&ConfigFile>,
) -> Result<T> {
    let fail = |path: Option<&Path>, e: serde_json::Error| Error::Json {
        path: path.map_or_else(|| "<defaults>".into(), Path::to_path_buf),
        message: e.to_string(),
    };
    let mut base = serde_json::to_value(defaults).map_err(|e| fail(None, e))?;
    if let Some(f) = file {
        merge(&mut base, f.value.clone());
    }
    serde_json::from_value(base).map_err(|e| fail(file.map(|f| f.path.as_path()), e))
}

/// The part of a configuration that names the algorithm, read leniently (other keys ignored).
#[derive(Default, serde::Deserialize)]
struct AlgorithmPreset {
    #[serde(default)]
    learner: LearnerPreset,
}

#[derive(Default, serde::Deserialize)]
struct LearnerPreset {
    algorithm: Option<String>,
}

/// A configuration file's value read leniently as `T` (absent: `T`'s default); its path in
/// errors.
fn lenient<T: DeserializeOwned + Default>(file: Option<&ConfigFile>) -> Result<T> {
    match file {
        None => Ok(T::default()),
        Some(f) => serde_json::from_value(f.value.clone()).map_err(|e| Error::Json {
            path: f.path.clone(),
            message: e.to_string(),
        }),
    }
}

/// The effective configuration of a fresh run of `E`: the defaults for the chosen algorithm and
/// preset (the file's, then `preset_flags`), the file merged over them, the command's own `flags`,
/// then the learning overrides; validated.
pub fn experiment<E: Experiment>(
    file: Option<&ConfigFile>,
    learn: &LearnOverrides,
    preset_flags: impl FnOnce(&mut E::Preset),
    flags: impl FnOnce(&mut E) -> Result<()>,
) -> Result<E> {
    let mut preset: E::Preset = lenient(file)?;
    preset_flags(&mut preset);
    let algorithm = match learn.algo {
        Some(a) => E::check_algorithm("--algo", a)?,
        None => match lenient::<AlgorithmPreset>(file)?.learner.algorithm {
            None => E::DEFAULT_ALGORITHM,
            Some(name) => {
                let algorithm = Algorithm::parse_among(&name, Algorithm::ALL)
                    .map_err(|m| Error::invalid("learner.algorithm", m))?;
                E::check_algorithm("learner.algorithm", algorithm)?
            }
        },
    };
    let defaults = E::defaults_for(algorithm, &preset);
    let mut cfg: E = layered(&defaults, file)?;
    cfg.learner_mut().algorithm = algorithm;
    flags(&mut cfg)?;
    if let Some(x) = learn.step_size {
        let learner = cfg.learner_mut();
        learner.step = match learner.step {
            StepRule::Fixed { .. } => StepRule::Fixed { alpha: x },
            StepRule::Normalized { .. } => StepRule::Normalized { epsilon: x },
        };
    }
    let train = cfg.train_mut();
    if let Some(seed) = learn.seed {
        train.seed = seed;
    }
    if let Some(rollouts) = learn.rollouts {
        train.rollouts = rollouts as usize;
    }
    if let Some(episodes) = learn.episodes {
        train.episodes = episodes as usize;
    }
    cfg.validate()?;
    Ok(cfg)
}
