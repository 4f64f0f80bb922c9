//! JSON values to Python objects and back: configurations arrive as dicts (through Python's
//! `json`, so that what `json` cannot write is refused as it would be in a file), summaries
//! leave as dicts.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use crate::InputError;

/// `value` as a Python object: dicts, lists, floats, ints, strings, bools and `None`.
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A Python object (dict, list, number, …) as JSON, through `json.dumps` (NaN and infinity
/// refused, as in a configuration file).
pub fn from_python(object: &Bound<'_, PyAny>) -> PyResult<Value> {
    let json = object.py().import("json")?;
    let kwargs = PyDict::new(object.py());
    kwargs.set_item("allow_nan", false)?;
    let text: String = json
        .call_method("dumps", (object,), Some(&kwargs))
        .map_err(|e| InputError::new_err(format!("config: {e}")))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| InputError::new_err(format!("config: {e}")))
}

/// A configuration given as a dict, or as the path of a JSON file (`str` or `os.PathLike`).
pub fn config_file(
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<nac_sim::config::ConfigFile>> {
    let Some(config) = config else {
        return Ok(None);
    };
    if config.is_none() {
        return Ok(None);
    }
    if config.is_instance_of::<PyDict>() {
        return Ok(Some(nac_sim::config::ConfigFile::from_value(
            from_python(config)?,
            "<config dict>",
        )));
    }
    let path: std::path::PathBuf = config
        .extract()
        .map_err(|_| InputError::new_err("config: expected a dict or the path of a JSON file"))?;
    nac_sim::config::load(Some(&path)).map_err(crate::to_py)
}
