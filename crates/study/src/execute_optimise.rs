//! Optimisation cases (tether sweep, frequency sweep, design sweep): wired
//! once the optimiser crate lands; until then such cases record an error.

use serde_json::{Map, Value};
use spamd_model::HydroCoefficients;

use crate::domain::{Study, Variant};
use crate::plan::Case;

/// Runs an optimisation case.
pub fn run(
    _study: &Study,
    _case: &Case,
    _v: &Variant,
    _h: &HydroCoefficients,
) -> Result<Map<String, Value>, String> {
    Err("optimisation studies need the optimiser crate".into())
}
