//! The typed record of one case, as one line of `results.jsonl`: a header
//! shared by every kind, then either the kind's body or the error message
//! of a case that failed at run time.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::kinds::kind::Kind;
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

/// What a record line says besides its body: the header, and the fields
/// of a failed case (`error`) or an infeasible design (`feasible` false).
/// Read in one pass that skips the body's fields unparsed.
#[derive(Deserialize)]
struct LineHead {
    case: usize,
    variant: usize,
    buoy: String,
    parameters: BTreeMap<String, f64>,
    #[serde(default)]
    descriptors: Option<Descriptors>,
    #[serde(default)]
    error: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    feasible: Option<serde_json::Value>,
}

impl<B: serde::de::DeserializeOwned> Record<B> {
    /// The record of a JSON line, as deserialising it would give, but a
    /// body (the common case) read by `body` straight from the line (its
    /// fields there, the header's ignored) without the buffering of the
    /// flattened, untagged layout (the whole record copied once per field
    /// group and per variant tried).
    pub fn from_line(
        line: &[u8],
        body: impl FnOnce(&[u8]) -> Result<B, serde_json::Error>,
    ) -> Result<Self, serde_json::Error> {
        let head: LineHead = serde_json::from_slice(line)?;
        if head.error.is_some() || head.feasible == Some(serde_json::Value::Bool(false)) {
            return serde_json::from_slice(line);
        }
        Ok(Self {
            header: Header {
                case: head.case,
                variant: head.variant,
                buoy: head.buoy,
                parameters: head.parameters,
                descriptors: head.descriptors,
            },
            outcome: Outcome::Done(body(line)?),
        })
    }
}

/// The record of a line of `kind`'s results ([`Record::from_line`] with the
/// kind's [`Kind::read_body`]).
pub(crate) fn read_record<K: Kind>(
    kind: &K,
    line: &[u8],
) -> Result<Record<K::Body>, serde_json::Error> {
    Record::from_line(line, |l| kind.read_body(l))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A body with a nested object, as the kinds' bodies have.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Body {
        power_w: f64,
        generic: BTreeMap<String, f64>,
    }

    /// [`Record::from_line`] reads every outcome as deserialising the
    /// line does: a body, a failed case and an infeasible design.
    #[test]
    fn prop_record_from_line_matches_the_derived_layout() {
        let lines = [
            r#"{"case":3,"variant":1,"buoy":"spamd","parameters":{"buoy.radius_m":5.0},"power_w":1.5,"generic":{"power_w":2.0}}"#,
            r#"{"case":4,"variant":1,"buoy":"spamd","parameters":{},"error":"the result is not finite: power_w"}"#,
            r#"{"case":5,"variant":2,"buoy":"spamd","parameters":{"buoy.radius_m":3.0},"feasible":false,"infeasible":{"field":"buoy.offset_radius_m","value":4.5,"rule":"must be <= radius_m"},"omega_rad_s":0.5}"#,
        ];
        for line in lines {
            let derived: Record<Body> = serde_json::from_str(line).unwrap();
            let fast =
                Record::<Body>::from_line(line.as_bytes(), |l| serde_json::from_slice(l)).unwrap();
            assert_eq!(
                serde_json::to_string(&fast).unwrap(),
                serde_json::to_string(&derived).unwrap(),
                "{line}"
            );
            assert_eq!(fast.failed(), derived.failed(), "{line}");
        }
    }
}
