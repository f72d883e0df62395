//! Errors for bad input. Non-convergence is never an error: it is a status
//! carried by the result (see [`crate::drag::DragStatus`]).

use thiserror::Error;

/// Everything the model rejects. Each variant names the field, the value and
/// the rule it broke.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A scalar input outside its allowed range (non-finite, non-positive, ...).
    #[error("{field}: {rule}, got {value}")]
    InvalidInput {
        /// Name of the offending field, e.g. `radius_m`.
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The rule it broke, e.g. `must be finite and > 0`.
        rule: String,
    },
    /// A physically inconsistent design (no static balance, unstable, does not fit).
    #[error("invalid design: {0}")]
    InvalidDesign(String),
    /// A frequency outside the range a coefficient source covers.
    #[error("omega_rad_s: {omega_rad_s} is outside the coefficient range [{min_rad_s}, {max_rad_s}] rad/s")]
    OutOfRange {
        /// The requested frequency, rad/s.
        omega_rad_s: f64,
        /// Lowest frequency covered, rad/s.
        min_rad_s: f64,
        /// Highest frequency covered, rad/s.
        max_rad_s: f64,
    },
    /// A coefficient table that cannot be used (too few rows, unsorted, bad JSON...).
    #[error("coefficient table: {0}")]
    InvalidTable(String),
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidInput {
            field,
            value,
            rule: "must be finite and > 0".into(),
        })
    }
}

/// Checks `value` is finite and non-negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidInput {
            field,
            value,
            rule: "must be finite and >= 0".into(),
        })
    }
}

/// Checks `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::InvalidInput {
            field,
            value,
            rule: "must be finite".into(),
        })
    }
}
