//! The record body of a per-frequency optimum (frequency, tether and
//! design sweeps).

use serde::{Deserialize, Serialize};
use spamd_optimise::passive::Regime;

use crate::records::OptimumFields;

/// One optimum of a variant at one frequency, with its generic pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct OptimumBody {
    /// The buoy's optimum.
    #[serde(flatten)]
    pub optimum: OptimumFields,
    /// Operating regime (L free only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regime: Option<Regime>,
    /// RCW / RCW of the generic counterpart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// The generic counterpart's optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic: Option<OptimumFields>,
}
