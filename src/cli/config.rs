//! Effective configurations: defaults, then a JSON file deep-merged over them (unknown keys
//! rejected by the structs' `deny_unknown_fields`), then command-line flags.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use nac_sim::{Error, Result};

/// Reads a JSON file into a value.
pub fn read_json(path: &Path) -> Result<Value> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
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

/// `defaults` with the file at `path` (if any) merged over them.
pub fn layered<T: Serialize + DeserializeOwned>(defaults: &T, path: Option<&Path>) -> Result<T> {
    let Some(path) = path else {
        return serde_json::from_value(
            serde_json::to_value(defaults).map_err(|e| json_error(None, e))?,
        )
        .map_err(|e| json_error(None, e));
    };
    let mut base = serde_json::to_value(defaults).map_err(|e| json_error(None, e))?;
    merge(&mut base, read_json(path)?);
    serde_json::from_value(base).map_err(|e| json_error(Some(path), e))
}

fn json_error(path: Option<&Path>, e: serde_json::Error) -> Error {
    Error::Json {
        path: path.map_or_else(|| "<defaults>".into(), Path::to_path_buf),
        message: e.to_string(),
    }
}

/// The string at `pointer` (e.g. `/learner/algorithm`) of the file at `path`, if any.
pub fn peek(path: Option<&Path>, pointer: &str) -> Result<Option<String>> {
    let Some(path) = path else { return Ok(None) };
    Ok(read_json(path)?
        .pointer(pointer)
        .and_then(|v| v.as_str().map(str::to_string)))
}
