//! Python values to and from the JSON values of spamd's records and study
//! objects, and the keyword dictionaries the Python wrappers pass in.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};

use crate::error::{spamd_error, spamd_error_text};

/// A JSON value as the Python object `json.loads` would give (dicts,
/// lists, floats, ints, strings, bools, None).
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(x)) => PyFloat::new(py, x).into_any(),
            (None, None) => PyFloat::new(py, f64::NAN).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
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

/// A record as a Python dict, through its JSON form (the names and layout
/// of the CLI's `--json`). A record that does not serialise is a bug.
pub fn record_to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    record: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(record).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!(
            "spamd: a record failed to serialise: {e}"
        ))
    })?;
    to_python(py, &value)
}

/// A Python object (dict, list, str, number, bool, None) as a JSON value,
/// for a study's buoy object or a whole study. `at` names it in errors.
/// Infinite floats become `"inf"` / `"-inf"`, as study files write an
/// infinite water depth; NaN is refused.
pub fn from_python(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                spamd_error_text(
                    obj.py(),
                    at,
                    &k.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                    "keys must be strings",
                )
            })?;
            let value = from_python(&v, &join(at, &key))?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            items.push(from_python(&item?, &format!("{at}[{i}]"))?);
        }
        return Ok(Value::Array(items));
    }
    // Floats, and numbers of other types (numpy scalars) through __float__.
    if let Ok(x) = obj.extract::<f64>() {
        if x.is_nan() {
            return Err(spamd_error(obj.py(), at, x, "must be a number, not NaN"));
        }
        if x.is_infinite() {
            return Ok(Value::from(if x > 0.0 { "inf" } else { "-inf" }));
        }
        return Ok(Number::from_f64(x).map_or(Value::Null, Value::Number));
    }
    Err(spamd_error_text(
        obj.py(),
        at,
        &obj.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
        "must be a dict, list, str, number, bool or None (a JSON value)",
    ))
}

/// `at.key`, or `key` at the top.
fn join(at: &str, key: &str) -> String {
    if at.is_empty() {
        key.to_string()
    } else {
        format!("{at}.{key}")
    }
}

/// The keyword arguments a wrapper passed, read once each: unknown keys
/// are refused by [`Kwargs::finish`], so a misspelt keyword is an error
/// naming it rather than a silently ignored input.
pub struct Kwargs<'py> {
    dict: Bound<'py, PyDict>,
    read: Vec<String>,
}

impl<'py> Kwargs<'py> {
    /// Wraps `dict`.
    pub fn new(dict: Bound<'py, PyDict>) -> Self {
        Self {
            dict,
            read: Vec::new(),
        }
    }

    /// The interpreter.
    pub fn py(&self) -> Python<'py> {
        self.dict.py()
    }

    /// The raw value of `key`, `None` when absent or None.
    pub fn any(&mut self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.read.push(key.to_string());
        Ok(self.dict.get_item(key)?.filter(|v| !v.is_none()))
    }

    /// The float `key`, `None` when absent or None.
    pub fn f64(&mut self, key: &str) -> PyResult<Option<f64>> {
        match self.any(key)? {
            None => Ok(None),
            Some(v) => v.extract::<f64>().map(Some).map_err(|_| {
                spamd_error_text(
                    self.py(),
                    key,
                    &v.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                    "must be a number",
                )
            }),
        }
    }

    /// The float `key`, required.
    pub fn f64_required(&mut self, key: &str) -> PyResult<f64> {
        self.f64(key)?
            .ok_or_else(|| spamd_error_text(self.py(), key, "None", "is required"))
    }

    /// The string `key`, `None` when absent or None.
    pub fn str(&mut self, key: &str) -> PyResult<Option<String>> {
        match self.any(key)? {
            None => Ok(None),
            Some(v) => v.extract::<String>().map(Some).map_err(|_| {
                spamd_error_text(
                    self.py(),
                    key,
                    &v.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                    "must be a string",
                )
            }),
        }
    }

    /// The bool `key`, `default` when absent or None.
    pub fn bool(&mut self, key: &str, default: bool) -> PyResult<bool> {
        match self.any(key)? {
            None => Ok(default),
            Some(v) => v.extract::<bool>().map_err(|_| {
                spamd_error_text(
                    self.py(),
                    key,
                    &v.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                    "must be True or False",
                )
            }),
        }
    }

    /// The list of floats `key`, `None` when absent or None.
    pub fn f64s(&mut self, key: &str) -> PyResult<Option<Vec<f64>>> {
        match self.any(key)? {
            None => Ok(None),
            Some(v) => {
                let mut out = Vec::new();
                for item in v.try_iter()? {
                    let item = item?;
                    out.push(item.extract::<f64>().map_err(|_| {
                        spamd_error_text(
                            self.py(),
                            key,
                            &item.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                            "must be a sequence of numbers",
                        )
                    })?);
                }
                Ok(Some(out))
            }
        }
    }

    /// Refuses any key not read.
    pub fn finish(self) -> PyResult<()> {
        for (k, _) in self.dict.iter() {
            let key: String = k.extract()?;
            if !self.read.contains(&key) {
                return Err(spamd_error_text(
                    self.py(),
                    &key,
                    "given",
                    "is not an argument of this function",
                ));
            }
        }
        Ok(())
    }
}
