//! The typed record of one case, as one line of `results.jsonl`: a header
//! shared by every kind, then either the kind's body or the error message
//! of a case that failed at run time.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::records::Descriptors;
use crate::study::common::{Infeasibility, InfeasibleVariant, Variant};

/// Version of the record layout this build writes. Version 2 renamed the
/// overloaded `status` to `drag_status` (regular-wave records),
/// `simulation_status` (time-domain records) and `error` (failed cases);
/// version 3 calls the sea-state RCW `rcw` (was `capture_width_ratio`);
/// version 4 adds the records of infeasible designs (`"feasible": false`
/// and the rule in `infeasible`), which older builds cannot read; version 5
/// adds the design's `descriptors` to the header and calls a design
/// optimisation's `structural_mass_kg` descriptor `mass_kg` (and
/// `results.csv` gives the generic counterpart rows of its own).
pub const RECORD_VERSION: u32 = 5;

/// Fields every record starts with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Header {
    /// Position in the plan: the identity of the case.
    pub case: usize,
    /// Index of the variant (buoy and design-grid point).
    pub variant: usize,
    /// The buoy's label.
    pub buoy: String,
    /// The swept parameters of the variant, by name.
    pub parameters: BTreeMap<String, f64>,
    /// The cost proxies of the variant's design, for a kind whose case is
    /// the variant's design ([`crate::kinds::Kind::HEADER_DESCRIPTORS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub descriptors: Option<Descriptors>,
}

impl Header {
    /// The header of case `case` of `variant`, with the design's
    /// descriptors if `describe`.
    pub fn new(case: usize, variant: &Variant, describe: bool) -> Self {
        Self {
            case,
            variant: variant.index,
            buoy: variant.buoy_name.clone(),
            parameters: variant.parameters.iter().cloned().collect(),
            descriptors: describe.then(|| Descriptors::of(&variant.buoy)),
        }
    }

    /// The header of case `case` of the infeasible variant `variant`, with
    /// the design's descriptors if `describe` (they need no rule met).
    pub fn infeasible(case: usize, variant: &InfeasibleVariant, describe: bool) -> Self {
        Self {
            case,
            variant: variant.index,
            buoy: variant.buoy_name.clone(),
            parameters: variant.parameters.iter().cloned().collect(),
            descriptors: describe.then_some(variant.descriptors),
        }
    }
}

/// One case's record.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Record<B> {
    /// The shared header.
    #[serde(flatten)]
    pub header: Header,
    /// The result, or why there is none.
    #[serde(flatten)]
    pub outcome: Outcome<B>,
}

/// A case's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub(crate) enum Outcome<B> {
    /// The case failed at run time (validation should make this rare).
    Failed {
        /// What went wrong.
        error: String,
    },
    /// The case's design is infeasible (a design-grid point that breaks a
    /// rule of the model): nothing was computed.
    Infeasible {
        /// Always `false`.
        feasible: NotFeasible,
        /// The rule the design breaks.
        infeasible: Infeasibility,
        /// What says which case of the variant this is (its frequency or
        /// sea state), as the kind's records name it.
        #[serde(flatten)]
        at: serde_json::Map<String, serde_json::Value>,
    },
    /// The kind's result fields.
    Done(B),
}

/// The `feasible` field of an infeasible design's record: written `false`,
/// and only `false` is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NotFeasible;

impl Serialize for NotFeasible {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bool(false)
    }
}

impl<'de> Deserialize<'de> for NotFeasible {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match bool::deserialize(d)? {
            false => Ok(NotFeasible),
            true => Err(serde::de::Error::custom("expected false")),
        }
    }
}

impl<B> Record<B> {
    /// The body, unless the case failed or its design is infeasible.
    pub fn body(&self) -> Option<&B> {
        match &self.outcome {
            Outcome::Done(b) => Some(b),
            Outcome::Failed { .. } | Outcome::Infeasible { .. } => None,
        }
    }

    /// True if the case failed.
    pub fn failed(&self) -> bool {
        matches!(self.outcome, Outcome::Failed { .. })
    }
}

/// The first non-finite number of a serialised body (serde_json writes NaN
/// and infinities as `null`; optional fields are skipped when absent, so
/// any `null` is a non-finite number), as its dotted path.
pub(crate) fn first_null(v: &serde_json::Value, prefix: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(prefix.to_string()),
        serde_json::Value::Object(m) => m.iter().find_map(|(k, x)| {
            first_null(
                x,
                &if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                },
            )
        }),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null(x, &format!("{prefix}[{i}]"))),
        _ => None,
    }
}
