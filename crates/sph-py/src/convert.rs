//! Conversions between Python objects, TOML and JSON, and numpy arrays.

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};
use pyo3::IntoPyObjectExt;
use sph_core::ConfigError;

/// The file label of scenarios built from a Python dict.
pub const DICT_FILE: &str = "<dict>";

/// A [`ConfigError`] about `key` of a dict-built scenario (no line: the TOML text is generated).
pub fn dict_error(file: &str, key: &str, message: impl Into<String>) -> ConfigError {
    ConfigError {
        file: file.to_string(),
        line: None,
        key: if key.is_empty() { None } else { Some(key.to_string()) },
        message: message.into(),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// Convert a Python value to TOML. `None` inside a mapping means "key absent" (`Ok(None)`);
/// numpy arrays and scalars go through their `tolist()`.
pub fn py_to_toml(obj: &Bound<'_, PyAny>, path: &str) -> Result<Option<toml::Value>, ConfigError> {
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj
            .extract::<i64>()
            .map(|i| Some(toml::Value::Integer(i)))
            .map_err(|_| dict_error(DICT_FILE, path, "integer out of the 64-bit range"));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_cow().map_err(|e| dict_error(DICT_FILE, path, e.to_string()))?;
        return Ok(Some(toml::Value::String(s.into_owned())));
    }
    if let Ok(map) = obj.cast::<PyMapping>() {
        let mut table = toml::Table::new();
        let items = map.items().map_err(|e| dict_error(DICT_FILE, path, e.to_string()))?;
        for item in items.iter() {
            let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) =
                item.extract().map_err(|e: PyErr| dict_error(DICT_FILE, path, e.to_string()))?;
            let Ok(k) = k.extract::<String>() else {
                return Err(dict_error(DICT_FILE, path, format!("keys must be strings, got {}", type_name(&k))));
            };
            let sub = join(path, &k);
            if let Some(value) = py_to_toml(&v, &sub)? {
                table.insert(k, value);
            }
        }
        return Ok(Some(toml::Value::Table(table)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter().map_err(|e| dict_error(DICT_FILE, path, e.to_string()))?.enumerate() {
            let item = item.map_err(|e| dict_error(DICT_FILE, path, e.to_string()))?;
            let sub = format!("{path}[{i}]");
            match py_to_toml(&item, &sub)? {
                Some(v) => out.push(v),
                None => return Err(dict_error(DICT_FILE, &sub, "None is not allowed in a list")),
            }
        }
        return Ok(Some(toml::Value::Array(out)));
    }
    if obj.hasattr("tolist").unwrap_or(false) {
        // numpy arrays and numpy scalars.
        let plain = obj.call_method0("tolist").map_err(|e| dict_error(DICT_FILE, path, e.to_string()))?;
        if !plain.is(obj) {
            return py_to_toml(&plain, path);
        }
    }
    Err(dict_error(
        DICT_FILE,
        path,
        format!(
            "a value of type `{}` cannot be written in a scenario (use str, int, float, bool, list or dict)",
            type_name(obj)
        ),
    ))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// The TOML text of a scenario given as a Python mapping.
pub fn dict_to_toml_text(d: &Bound<'_, PyDict>) -> Result<String, ConfigError> {
    match py_to_toml(d.as_any(), "")? {
        Some(toml::Value::Table(t)) => {
            toml::to_string(&t).map_err(|e| dict_error(DICT_FILE, "", format!("cannot be written as TOML: {e}")))
        }
        _ => Err(dict_error(DICT_FILE, "", "a scenario must be a mapping")),
    }
}

/// A JSON value as the matching Python object (dict, list, int, float, str, bool, None).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let dict = PyDict::new(py);
            for (k, x) in o {
                dict.set_item(k, json_to_py(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// An array-like as float64 values in row-major order, with its shape. A value that numpy cannot
/// read as float64 is a [`ConfigError`] about `key`.
pub fn float_array(obj: &Bound<'_, PyAny>, file: &str, key: &str) -> Result<(Vec<usize>, Vec<f64>), ConfigError> {
    let py = obj.py();
    let bad = |e: PyErr| dict_error(file, key, format!("cannot be read as an array of float64: {e}"));
    let arr = py.import("numpy").and_then(|np| np.call_method1("asarray", (obj, "float64"))).map_err(bad)?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(e.into()))?;
    let shape = arr.shape().to_vec();
    let ro = arr.readonly();
    let values: Vec<f64> = ro.as_array().iter().copied().collect();
    Ok((shape, values))
}
