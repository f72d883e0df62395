//! `summary.json`: the study header every kind shares, then the kind's own
//! summary; helpers to group records by variant and digest them.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::error::StudyError;
use crate::file::StudyKind;
use crate::study::common::{Common, Infeasibility, InfeasibleVariant, Variant};

/// The whole `summary.json`.
#[derive(Serialize)]
struct SummaryFile<'a, S> {
    study: &'a str,
    kind: StudyKind,
    case_count: usize,
    errors: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    infeasible_designs: &'a Option<InfeasibleDesigns>,
    #[serde(flatten)]
    body: &'a S,
}

/// The text of `summary.json`: the shared header (with the infeasible
/// designs of a design grid, when it has some), then the kind's summary.
pub(crate) fn summary_text<S: Serialize>(
    kind: StudyKind,
    common: &Common,
    case_count: usize,
    errors: usize,
    infeasible: &Option<InfeasibleDesigns>,
    summary: &S,
) -> Result<String, StudyError> {
    let file = SummaryFile {
        study: &common.name,
        kind,
        case_count,
        errors,
        infeasible_designs: infeasible,
        body: summary,
    };
    Ok(serde_json::to_string_pretty(&file).map_err(|e| {
        StudyError::Failure(format!("internal: the summary does not serialise: {e}"))
    })? + "\n")
}

/// The infeasible designs of a study's grid in `summary.json`: how many of
/// all, and each with its rule (none of them is ranked or digested).
#[derive(Debug, Clone, Serialize)]
pub(crate) struct InfeasibleDesigns {
    /// How many designs are infeasible.
    pub count: usize,
    /// How many designs (variants) the study has.
    pub of: usize,
    /// Each infeasible design, in variant order.
    pub designs: Vec<InfeasibleDesign>,
}

impl InfeasibleDesigns {
    /// The infeasible designs of `common` (`None` when it has none), as the
    /// digester found them.
    pub fn of(common: &Common, designs: Vec<InfeasibleDesign>) -> Option<Self> {
        (!common.infeasible.is_empty()).then(|| Self {
            count: common.infeasible.len(),
            of: common.variant_count(),
            designs,
        })
    }

    /// The line under the terminal table: the count and the first rule.
    pub fn note(&self) -> Option<String> {
        let first = self.designs.first()?;
        let at: Vec<String> = first
            .parameters
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        Some(format!(
            "infeasible designs: {} of {} (recorded with their rule, not run or ranked); the first, {} at {}: {}",
            self.count,
            self.of,
            first.buoy,
            at.join(", "),
            first.infeasible
        ))
    }
}

/// One infeasible design.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct InfeasibleDesign {
    /// Index of the variant.
    pub variant: usize,
    /// Its buoy's label.
    pub buoy: String,
    /// Its swept parameters.
    pub parameters: BTreeMap<String, f64>,
    /// Records of the variant.
    pub cases: usize,
    /// The rule it breaks.
    pub infeasible: Infeasibility,
}

impl InfeasibleDesign {
    /// The entry of `v` with `cases` records.
    pub fn of(v: &InfeasibleVariant, cases: usize) -> Self {
        Self {
            variant: v.index,
            buoy: v.buoy_name.clone(),
            parameters: v.parameters.iter().cloned().collect(),
            cases,
            infeasible: v.reason.clone(),
        }
    }
}

/// A kind's summary that is just every variant's digest.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct PerVariant<D> {
    /// Per variant, in variant order.
    pub variants: Vec<VariantSummary<D>>,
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

impl VariantHeader {
    /// The header of `v` with `cases` records.
    pub fn of(v: &Variant, cases: usize) -> Self {
        Self {
            variant: v.index,
            buoy: v.buoy_name.clone(),
            parameters: v.parameters.iter().cloned().collect(),
            cases,
        }
    }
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
