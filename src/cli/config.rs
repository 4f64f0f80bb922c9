//! Effective configurations: defaults, then a JSON file deep-merged over them (unknown keys
//! rejected by the structs' `deny_unknown_fields`), then command-line flags, set on the typed
//! configuration. The file is read once (it may be a pipe).

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use nac_sim::experiment::Experiment;
use nac_sim::learn::{Algorithm, StepRule};
use nac_sim::{Error, Result};

use super::{ConfigArgs, LearnArgs};

/// A configuration file, read.
pub struct ConfigFile {
    path: PathBuf,
    value: Value,
}

/// Reads the configuration file at `path`, if any.
pub fn load(path: Option<&Path>) -> Result<Option<ConfigFile>> {
    let Some(path) = path else { return Ok(None) };
    let text = nac_sim::files::read_text(path)?;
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

/// `defaults` with the `--config` file of `args` (if any) merged over them: the configuration
/// of a command that is not a learning run.
pub fn with_file<T: Serialize + DeserializeOwned>(defaults: &T, args: &ConfigArgs) -> Result<T> {
    let file = load(args.config.as_deref())?;
    layered(defaults, file.as_ref())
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
/// then the learning flags; validated.
pub fn experiment<E: Experiment>(
    args: &ConfigArgs,
    learn: &LearnArgs,
    preset_flags: impl FnOnce(&mut E::Preset),
    flags: impl FnOnce(&mut E) -> Result<()>,
) -> Result<E> {
    let file = load(args.config.as_deref())?;
    let mut preset: E::Preset = lenient(file.as_ref())?;
    preset_flags(&mut preset);
    let algorithm = match learn.algo {
        Some(a) => E::check_algorithm("--algo", a)?,
        None => match lenient::<AlgorithmPreset>(file.as_ref())?.learner.algorithm {
            None => E::DEFAULT_ALGORITHM,
            Some(name) => {
                let algorithm = Algorithm::parse_among(&name, Algorithm::ALL)
                    .map_err(|m| Error::invalid("learner.algorithm", m))?;
                E::check_algorithm("learner.algorithm", algorithm)?
            }
        },
    };
    let defaults = E::defaults_for(algorithm, &preset);
    let mut cfg: E = layered(&defaults, file.as_ref())?;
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
