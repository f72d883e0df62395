//! Errors for bad input. Non-convergence is never an error: it is a status
//! carried by the result (see [`crate::drag::DragStatus`]).

use thiserror::Error;

/// A value as a message shows it: plain for everyday magnitudes, in
/// exponent form for extreme ones (1e308 rather than 309 digits).
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e9).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// Everything the model rejects. Each variant names the field, the value and
/// the rule it broke.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A scalar input outside its allowed range (non-finite, non-positive, ...).
    #[error("{field}: {rule}, got {}", Shown(*value))]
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

/// Checks `value` is finite and in `[lo, hi]`; the rule names the range
/// and why it exists (`why`), so a result is finite or the input refused.
pub(crate) fn within(
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    why: &str,
) -> Result<f64, ModelError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ModelError::InvalidInput {
            field,
            value,
            rule: format!("must be finite and in [{lo:e}, {hi:e}] ({why})"),
        })
    }
}

/// Physical ranges of inputs, wide enough for any real device and sea,
/// narrow enough that every result stays finite in f64.
pub mod ranges {
    /// Largest |PTO stiffness|, N/m.
    pub const MAX_PTO_STIFFNESS_N_M: f64 = 1e10;
    /// Largest PTO damping, N s/m.
    pub const MAX_PTO_DAMPING_N_S_M: f64 = 1e10;
    /// Shortest tether, m.
    pub const MIN_TETHER_LENGTH_M: f64 = 1e-3;
    /// Largest wave amplitude, m.
    pub const MAX_WAVE_AMPLITUDE_M: f64 = 100.0;
    /// Water density range, kg/m^3.
    pub const RHO_KG_M3: (f64, f64) = (1.0, 1e5);
    /// Gravity range, m/s^2.
    pub const G_M_S2: (f64, f64) = (1e-2, 1e3);
    /// Largest Morison drag coefficient.
    pub const MAX_DRAG_COEFFICIENT: f64 = 100.0;
    /// Lowest wave frequency, rad/s (a period of about 6000 s).
    pub const MIN_OMEGA_RAD_S: f64 = 1e-3;
    /// Sphere radius range, m.
    pub const RADIUS_M: (f64, f64) = (1e-2, 1e3);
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
