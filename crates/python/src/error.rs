//! spamd's errors as Python exceptions: bad input is `spamd.SpamdError`
//! (a `ValueError`) carrying `field`, `value` and `rule` where the Rust
//! error has them; a failure while working (I/O, a computation that could
//! not be done) is `spamd.SpamdFailure` (a `RuntimeError`); a panic, a bug,
//! is caught before it crosses into Python and raised as `SpamdFailure`
//! saying so. The classes are defined in Python (`spamd/_errors.py`) so
//! they have ordinary attributes and docstrings.

use pyo3::prelude::*;
use spamd_model::ModelError;
use spamd_optimise::constrained::ConstrainedError;
use spamd_optimise::OptimiseError;
use spamd_study::StudyError;

/// The exception `class_name` of `spamd._errors` called with `args`, as a
/// `PyErr`; if even that fails (the package is broken), that error.
fn raise<'py>(
    py: Python<'py>,
    class_name: &str,
    args: impl FnOnce(&Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>>,
) -> PyErr {
    let made = py
        .import("spamd._errors")
        .and_then(|m| m.getattr(class_name))
        .and_then(|class| args(&class));
    match made {
        Ok(exception) => PyErr::from_value(exception),
        Err(e) => e,
    }
}

/// `SpamdError(message, field, value, rule)`.
fn input_error(
    py: Python<'_>,
    message: String,
    field: Option<String>,
    value: Option<PyValue>,
    rule: Option<String>,
) -> PyErr {
    raise(py, "SpamdError", |class| {
        let value = match value {
            None => py.None().into_bound(py),
            Some(PyValue::Real(x)) => x.into_pyobject(py)?.into_any(),
            Some(PyValue::Text(t)) => t.into_pyobject(py)?.into_any(),
        };
        class.call1((message, field, value, rule))
    })
}

/// The value an error reports: a number, or the text as written.
pub enum PyValue {
    /// A number.
    Real(f64),
    /// Text (a study file's value as written).
    Text(String),
}

/// `SpamdError(message, field, value, rule)` for a numeric value.
pub fn spamd_error(py: Python<'_>, field: &str, value: f64, rule: &str) -> PyErr {
    let message = format!("{field}: {rule}, got {}", spamd_model::error::Shown(value));
    input_error(
        py,
        message,
        Some(field.to_string()),
        Some(PyValue::Real(value)),
        Some(rule.to_string()),
    )
}

/// `SpamdError(message, field, value, rule)` for a value shown as text.
pub fn spamd_error_text(py: Python<'_>, field: &str, value: &str, rule: &str) -> PyErr {
    let message = format!("{field}: {rule}, got {value}");
    input_error(
        py,
        message,
        Some(field.to_string()),
        Some(PyValue::Text(value.to_string())),
        Some(rule.to_string()),
    )
}

/// `SpamdError(message)` without field, value or rule.
pub fn spamd_error_message(py: Python<'_>, message: String) -> PyErr {
    input_error(py, message, None, None, None)
}

/// `SpamdFailure(message)`: valid input that could not be carried out.
pub fn spamd_failure(py: Python<'_>, message: String) -> PyErr {
    raise(py, "SpamdFailure", |class| class.call1((message,)))
}

/// A model error; `rename` maps the model's field to the Python keyword.
pub fn model_error(py: Python<'_>, e: ModelError, rename: &dyn Fn(&str) -> String) -> PyErr {
    match e {
        ModelError::InvalidInput { field, value, rule } => {
            spamd_error(py, &rename(field), value, &rule)
        }
        other => spamd_error_message(py, other.to_string()),
    }
}

/// An optimiser error, its field renamed by `rename`.
pub fn optimise_error(py: Python<'_>, e: OptimiseError, rename: &dyn Fn(&str) -> String) -> PyErr {
    match e {
        OptimiseError::InvalidInput { field, value, rule } => {
            spamd_error(py, &rename(field), value, &rule)
        }
        OptimiseError::Model(m) => model_error(py, m, rename),
    }
}

/// A constrained-solve error, its field renamed by `rename`.
pub fn constrained_error(
    py: Python<'_>,
    e: ConstrainedError,
    rename: &dyn Fn(&str) -> String,
) -> PyErr {
    match e {
        ConstrainedError::InvalidLimit { field, value, rule }
        | ConstrainedError::InvalidSetting { field, value, rule } => {
            spamd_error(py, &rename(field), value, &rule)
        }
        ConstrainedError::Model(m) => model_error(py, m, rename),
    }
}

/// A study error: one located error gives its JSON path as `field` (after
/// `prefix`), its value as written and its rule; several, the first's
/// (all of them in the message); an output-folder or I/O failure is a
/// `SpamdFailure`.
pub fn study_error(py: Python<'_>, e: StudyError, prefix: &str) -> PyErr {
    if !e.is_input() {
        return spamd_failure(py, e.to_string());
    }
    let message = e.to_string();
    let field = |path: &str| match (prefix.is_empty(), path) {
        (true, p) => p.to_string(),
        (false, "$") | (false, "") => prefix.to_string(),
        (false, p) => format!("{prefix}.{}", p.trim_start_matches("$.")),
    };
    match e.errors().first() {
        Some(StudyError::Invalid {
            path, value, rule, ..
        }) => input_error(
            py,
            message,
            Some(field(path)),
            Some(PyValue::Text(value.clone())),
            Some(rule.clone()),
        ),
        Some(StudyError::Parse {
            path, message: m, ..
        }) => input_error(py, message, Some(field(path)), None, Some(m.clone())),
        _ => spamd_error_message(py, message),
    }
}

/// Runs `work` with the GIL released, a panic caught as a `SpamdFailure`
/// (a bug: it must never unwind into the interpreter).
pub fn detached<T: Send, E: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, E> + Send,
) -> PyResult<Result<T, E>> {
    let outcome = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
    outcome.map_err(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        spamd_failure(
            py,
            format!("spamd: internal error (a bug; please report it): {what}"),
        )
    })
}
