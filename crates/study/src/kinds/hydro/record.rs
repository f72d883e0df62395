//! The record body and summary of a hydro study.

use serde::{Deserialize, Serialize};

use crate::file::NoFields;
use crate::records::HydroFields;

/// Coefficients at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct HydroBody {
    /// The coefficients.
    #[serde(flatten)]
    pub coefficients: HydroFields,
    /// Multipole truncation order used (absent for a table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truncation_order: Option<usize>,
}

/// The summary: every variant's digest.
pub(crate) type HydroSummary = crate::engine::summary::PerVariant<NoFields>;
