//! Invalid input to the constrained sub-problems. Non-convergence and
//! infeasibility are never errors: they are a
//! [`SolveStatus`](super::SolveStatus) in the result.

use spamd_model::ModelError;
use thiserror::Error;

use crate::error::OptimiseError;

/// Invalid input to a constrained solve.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConstrainedError {
    /// A limit outside its allowed range.
    #[error("{field}: {rule}, got {value}")]
    InvalidLimit {
        /// The limit's field name, e.g. `max_stroke_m`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule it broke.
        rule: String,
    },
    /// A setting or tether range outside its allowed range.
    #[error("{field}: {rule}, got {value}")]
    InvalidSetting {
        /// The field name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule it broke.
        rule: String,
    },
    /// The model rejected an input (wave, tether length, coefficients).
    #[error(transparent)]
    Model(#[from] ModelError),
}

impl ConstrainedError {
    /// An error of [`Limits::validate`](super::Limits::validate): a bad
    /// limit, whose field names the limit.
    pub(crate) fn from_limit(e: ModelError) -> Self {
        match e {
            ModelError::InvalidInput { field, value, rule } => {
                ConstrainedError::InvalidLimit { field, value, rule }
            }
            other => ConstrainedError::Model(other),
        }
    }
}

impl From<OptimiseError> for ConstrainedError {
    /// An invalid tether range or length (the only optimiser input the
    /// constrained solves share) is an invalid setting.
    fn from(e: OptimiseError) -> Self {
        match e {
            OptimiseError::InvalidInput { field, value, rule } => {
                ConstrainedError::InvalidSetting { field, value, rule }
            }
            OptimiseError::Model(m) => ConstrainedError::Model(m),
        }
    }
}
