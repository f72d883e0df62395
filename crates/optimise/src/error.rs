//! Invalid input to the passive and sea-state optimisers. Non-convergence is
//! never an error: it is a [`Status`](crate::passive::Status) in the result.

use spamd_model::ModelError;

/// Invalid input to the optimiser.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimiseError {
    /// The model rejected the input (buoy, hydro, wave, PTO values).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An optimiser input outside its allowed range.
    #[error("{field}: {rule}, got {value}")]
    InvalidInput {
        /// The offending field, e.g. `tether.min`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule it broke.
        rule: String,
    },
}

/// An [`OptimiseError::InvalidInput`] for `field`.
pub(crate) fn invalid(field: &'static str, value: f64, rule: &str) -> OptimiseError {
    OptimiseError::InvalidInput {
        field,
        value,
        rule: rule.to_string(),
    }
}
