//! The record body of a per-frequency optimum (frequency, tether and
//! design sweeps).

use serde::{Deserialize, Serialize};
use spamd_model::{LimitName, LimitValue};
use spamd_optimise::admissible::Headline;
use spamd_optimise::passive::Regime;

use crate::engine::csv::{CsvError, CsvRows};
use crate::records::OptimumFields;

/// The unconstrained optimum, kept beside a constrained headline for
/// comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct UnconstrainedFields {
    /// Its mean power, W.
    pub power_w: f64,
    /// Its RCW.
    pub rcw: f64,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// The limits it violates.
    pub violated: Vec<LimitName>,
}

/// One optimum of a variant at one frequency, with its generic pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct OptimumBody {
    /// The buoy's optimum under the limits (the headline).
    #[serde(flatten)]
    pub optimum: OptimumFields,
    /// The headline meets every limit.
    pub admissible: bool,
    /// The limits the headline misses (empty when admissible).
    pub violated: Vec<LimitName>,
    /// Every limit at the headline (value, bound, ratio; SI units: m, rad,
    /// N).
    pub limit_checks: Vec<LimitValue>,
    /// Whether the headline is the unconstrained optimum (it meets the
    /// limits) or the constrained search's.
    pub headline: Headline,
    /// The unconstrained optimum when it violates a limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unconstrained: Option<UnconstrainedFields>,
    /// Operating regime (L free only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regime: Option<Regime>,
    /// RCW / RCW of the generic counterpart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// The generic counterpart's optimum under the same limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic: Option<OptimumFields>,
    /// Whether the generic counterpart's optimum meets the limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic_admissible: Option<bool>,
}

/// The fields of a generic counterpart's row of `results.csv` beyond its
/// optimum.
#[derive(Serialize)]
struct GenericExtra {
    /// Whether its optimum meets the limits (the record's
    /// `generic_admissible`, in the design row's `admissible` column).
    #[serde(skip_serializing_if = "Option::is_none")]
    admissible: Option<bool>,
}

impl OptimumBody {
    /// Its rows of `results.csv`: the buoy's (with `q`), then the generic
    /// counterpart's optimum at the same frequency, if compared.
    pub(crate) fn csv_rows(&self, rows: &mut CsvRows<'_>) -> Result<(), CsvError> {
        rows.design(self, &["generic", "generic_admissible"])?;
        if let Some(g) = &self.generic {
            let extra = GenericExtra {
                admissible: self.generic_admissible,
            };
            rows.generic(g, &extra)?;
        }
        Ok(())
    }
}
