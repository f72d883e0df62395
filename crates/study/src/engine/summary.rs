//! `summary.json`: the study header every kind shares, then the kind's own
//! summary; helpers to group records by variant and digest them.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::output::{write_atomic, SUMMARY};
use super::record::Record;
use crate::error::StudyError;
use crate::file::StudyKind;
use crate::kinds::kind::Kind;
use crate::study::common::{Common, Variant};

/// The whole `summary.json`.
#[derive(Serialize)]
struct SummaryFile<'a, S> {
    study: &'a str,
    kind: StudyKind,
    case_count: usize,
    errors: usize,
    #[serde(flatten)]
    body: &'a S,
}

/// Summarises `records` and writes `summary.json` into `dir`.
pub(crate) fn write_summary<K: Kind>(
    dir: &Path,
    kind: &K,
    common: &Common,
    records: &[Record<K::Body>],
) -> Result<(), StudyError> {
    let body = kind.summarise(common, records);
    let file = SummaryFile {
        study: &common.name,
        kind: K::KIND,
        case_count: records.len(),
        errors: records.iter().filter(|r| r.failed()).count(),
        body: &body,
    };
    let text = serde_json::to_string_pretty(&file).map_err(|e| {
        StudyError::Request(format!("internal: the summary does not serialise: {e}"))
    })? + "\n";
    write_atomic(&dir.join(SUMMARY), text.as_bytes())
}

/// The header of one variant's summary.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct VariantHeader {
    /// Index of the variant.
    pub variant: usize,
    /// Its buoy's label.
    pub buoy: String,
    /// Its swept parameters.
    pub parameters: BTreeMap<String, f64>,
    /// Records of the variant.
    pub cases: usize,
}

/// A variant's summary: the header, then the kind's digest.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct VariantSummary<D> {
    /// Which variant.
    #[serde(flatten)]
    pub header: VariantHeader,
    /// The kind's digest.
    #[serde(flatten)]
    pub digest: D,
}

/// The records of each variant, in plan order (every variant listed, also
/// those without records).
pub(crate) fn by_variant<'r, B>(
    common: &'r Common,
    records: &'r [Record<B>],
) -> Vec<(&'r Variant, Vec<&'r Record<B>>)> {
    let mut groups: Vec<Vec<&Record<B>>> = vec![Vec::new(); common.variants.len()];
    for r in records {
        if let Some(g) = groups.get_mut(r.header.variant) {
            g.push(r);
        }
    }
    common.variants.iter().zip(groups).collect()
}

/// Summaries of every variant: `digest(variant, its records)` after the
/// shared header.
pub(crate) fn per_variant<B, D>(
    common: &Common,
    records: &[Record<B>],
    mut digest: impl FnMut(&Variant, &[&Record<B>]) -> D,
) -> Vec<VariantSummary<D>> {
    by_variant(common, records)
        .into_iter()
        .map(|(v, rs)| VariantSummary {
            header: VariantHeader {
                variant: v.index,
                buoy: v.buoy_name.clone(),
                parameters: v.parameters.iter().cloned().collect(),
                cases: rs.len(),
            },
            digest: digest(v, &rs),
        })
        .collect()
}

/// The mean of the finite values, `None` when there are none.
pub(crate) fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Where a value peaks: (omega, value).
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct Peak {
    /// Frequency of the peak, rad/s.
    pub omega_rad_s: f64,
    /// The peak value.
    pub value: f64,
}

/// The largest finite value of `(omega, value)` pairs.
pub(crate) fn peak(points: impl IntoIterator<Item = (f64, f64)>) -> Option<Peak> {
    points
        .into_iter()
        .filter(|p| p.1.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(omega_rad_s, value)| Peak { omega_rad_s, value })
}
