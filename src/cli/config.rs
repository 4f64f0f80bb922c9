//! Effective configurations: defaults, then a JSON file deep-merged over them (unknown keys
//! rejected by the structs' `deny_unknown_fields`), then command-line flags. The file is read
//! once (it may be a pipe).

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use nac_sim::{Error, Result};

/// A configuration file, read.
pub struct ConfigFile {
    path: PathBuf,
    value: Value,
}

/// Reads the configuration file at `path`, if any.
pub fn load(path: Option<&Path>) -> Result<Option<ConfigFile>> {
    let Some(path) = path else { return Ok(None) };
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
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

/// The string at `pointer` (e.g. `/learner/algorithm`) of the file, if any.
pub fn peek(file: Option<&ConfigFile>, pointer: &str) -> Option<String> {
    file?
        .value
        .pointer(pointer)
        .and_then(|v| v.as_str().map(str::to_string))
}
