//! Summaries of sea-state records: the power and capture-width matrices
//! over (Hs, T), the annual energy at the site (MWh/yr) with each cell's
//! mean power capped at the rated power, and the capacity factor, for the
//! buoy and its generic counterpart; designs ranked by annual energy.

use std::collections::BTreeMap;

use serde::Serialize;
use spamd_model::sea::PeriodKind;
use spamd_model::sea::{annual_energy, AnnualEnergy};
use spamd_model::DragStatus;
use spamd_optimise::passive::Status;

use super::record::{SeaBody, SeaOptimumFields};
use super::section::{SeaSet, SeaStudy};
use crate::engine::summary::VariantSummary;
use crate::engine::table::{header_label, kw, Cell, SummaryTable};
use crate::engine::Record;

/// Rows Hs x columns T; `None` where a cell has no result.
pub(crate) type Matrix = Vec<Vec<Option<f64>>>;

/// The annual energy of one buoy at the site.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct EnergyFields {
    /// Annual energy, MWh/yr.
    pub annual_energy_mwh: f64,
    /// Mean power over the year (capped cells), W.
    pub mean_power_w: f64,
    /// Mean power over the year without the cap, W.
    pub uncapped_mean_power_w: f64,
    /// Mean power / rated power, if rated.
    pub capacity_factor: Option<f64>,
    /// Occurrence probability of the cells with a result.
    pub covered_probability: f64,
}

impl From<&AnnualEnergy> for EnergyFields {
    fn from(e: &AnnualEnergy) -> Self {
        Self {
            annual_energy_mwh: e.annual_energy_mwh,
            mean_power_w: e.mean_power_w,
            uncapped_mean_power_w: e.uncapped_mean_power_w,
            capacity_factor: e.capacity_factor,
            covered_probability: e.covered_probability,
        }
    }
}

/// One buoy's matrices and annual energy.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Matrices {
    /// Mean power per cell, W.
    pub power_matrix_w: Matrix,
    /// Capture-width ratio per cell.
    pub rcw_matrix: Matrix,
    /// Optimal tether length per cell, m.
    pub tether_length_matrix_m: Matrix,
    /// Annual energy (with an occurrence table): a sea state whose setting
    /// does not meet the limits counts as zero power (the device would be
    /// held in survival mode there).
    pub annual: Option<EnergyFields>,
    /// Sea states whose setting does not meet the limits.
    pub inadmissible_cells: usize,
    /// Their occurrence probability (with an occurrence table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inadmissible_probability: Option<f64>,
}

/// One variant's digest.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SeaDigest {
    /// Rows: Hs, m (empty for spectrum files).
    pub hs_m: Vec<f64>,
    /// Columns: periods, s (empty for spectrum files).
    pub periods_s: Vec<f64>,
    /// Whether the periods are Tp or Te.
    pub period: PeriodKind,
    /// The spectrum files' labels, the matrices' columns (one row).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub spectra: Vec<String>,
    /// Rated power, W.
    pub rated_power_w: Option<f64>,
    /// The buoy's matrices.
    #[serde(flatten)]
    pub matrices: Matrices,
    /// The generic counterpart's matrices.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub generic: Option<Matrices>,
    /// Annual energy / generic annual energy.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub annual_energy_ratio_vs_generic: Option<f64>,
    /// Sea states whose optimiser or drag fixed point did not converge.
    pub not_converged: usize,
}

fn matrices<'a>(
    sea: &SeaStudy,
    cells: impl Iterator<Item = (usize, usize, &'a SeaOptimumFields)> + Clone,
) -> Matrices {
    let m = |get: fn(&SeaOptimumFields) -> f64| {
        let mut out: Matrix = vec![vec![None; sea.columns()]; sea.rows()];
        for (i, j, o) in cells.clone() {
            if let Some(c) = out.get_mut(i).and_then(|row| row.get_mut(j)) {
                *c = Some(get(o));
            }
        }
        out
    };
    let power = m(|o| o.power_w);
    let admissible_power = m(|o| if o.admissible { o.power_w } else { 0.0 });
    let annual = sea
        .diagram
        .as_ref()
        .map(|d| EnergyFields::from(&annual_energy(&admissible_power, d, sea.rated_power_w)));
    let inadmissible: Vec<(usize, usize)> = cells
        .clone()
        .filter(|(_, _, o)| !o.admissible)
        .map(|(i, j, _)| (i, j))
        .collect();
    let inadmissible_probability = sea.diagram.as_ref().map(|d| {
        inadmissible
            .iter()
            .filter_map(|&(i, j)| d.probability.get(i).and_then(|r| r.get(j)))
            .fold(0.0, |a, p| a + p)
    });
    Matrices {
        rcw_matrix: m(|o| o.rcw),
        tether_length_matrix_m: m(|o| o.tether_length_m),
        power_matrix_w: power,
        annual,
        inadmissible_cells: inadmissible.len(),
        inadmissible_probability,
    }
}

/// The digest of one variant's sea-state records.
pub(crate) fn sea_digest(sea: &SeaStudy, records: &[&Record<SeaBody>]) -> SeaDigest {
    let done: Vec<&SeaBody> = records.iter().filter_map(|r| r.body()).collect();
    let mine = matrices(
        sea,
        done.iter().map(|b| (b.cell.row, b.cell.column, &b.optimum)),
    );
    let has_generic = done.iter().any(|b| b.generic.is_some());
    let generic = has_generic.then(|| {
        matrices(
            sea,
            done.iter()
                .filter_map(|b| Some((b.cell.row, b.cell.column, b.generic.as_ref()?))),
        )
    });
    let ratio = match (&mine.annual, generic.as_ref().and_then(|g| g.annual)) {
        (Some(a), Some(b)) if has_generic => Some(a.annual_energy_mwh / b.annual_energy_mwh),
        _ => None,
    };
    let (hs_m, periods_s, period) = sea
        .axes()
        .map(|(h, p, k)| (h.to_vec(), p.to_vec(), k))
        .unwrap_or((Vec::new(), Vec::new(), PeriodKind::Peak));
    SeaDigest {
        hs_m,
        periods_s,
        period,
        spectra: match &sea.set {
            SeaSet::Files(files) => files.iter().map(|f| f.name.clone()).collect(),
            SeaSet::Grid { .. } => Vec::new(),
        },
        rated_power_w: sea.rated_power_w,
        matrices: mine,
        generic,
        annual_energy_ratio_vs_generic: ratio,
        not_converged: done
            .iter()
            .filter(|b| {
                b.optimum.optimiser_status != Status::Converged
                    || b.optimum.drag_status == DragStatus::NotConverged
            })
            .count(),
    }
}

/// One row of the annual-energy ranking.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct RankedDesign {
    /// Variant index.
    pub variant: usize,
    /// Buoy label.
    pub buoy: String,
    /// Swept parameters.
    pub parameters: BTreeMap<String, f64>,
    /// Annual energy, MWh/yr.
    pub annual_energy_mwh: Option<f64>,
    /// Capacity factor.
    pub capacity_factor: Option<f64>,
    /// The generic counterpart's annual energy, MWh/yr.
    pub generic_annual_energy_mwh: Option<f64>,
}

/// The variants best annual energy first (`None` without an occurrence
/// table).
pub(crate) fn ranking(
    sea: &SeaStudy,
    variants: &[VariantSummary<SeaDigest>],
) -> Option<Vec<RankedDesign>> {
    sea.diagram.as_ref()?;
    let mut rows: Vec<RankedDesign> = variants
        .iter()
        .map(|v| RankedDesign {
            variant: v.header.variant,
            buoy: v.header.buoy.clone(),
            parameters: v.header.parameters.clone(),
            annual_energy_mwh: v.digest.matrices.annual.map(|a| a.annual_energy_mwh),
            capacity_factor: v.digest.matrices.annual.and_then(|a| a.capacity_factor),
            generic_annual_energy_mwh: v
                .digest
                .generic
                .as_ref()
                .and_then(|g| g.annual)
                .map(|a| a.annual_energy_mwh),
        })
        .collect();
    let key = |r: &RankedDesign| r.annual_energy_mwh.unwrap_or(f64::NEG_INFINITY);
    rows.sort_by(|a, b| key(b).total_cmp(&key(a)));
    Some(rows)
}

/// The summary.
#[derive(Debug, Serialize)]
pub(crate) struct SeaSummary {
    /// Per variant.
    pub variants: Vec<VariantSummary<SeaDigest>>,
    /// Variants by annual energy, best first (with an occurrence table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ranked_by_annual_energy: Option<Vec<RankedDesign>>,
    /// How the occurrence table was normalised, when its sum is not its
    /// unit's whole (one year, 100 %, 1) within 1 %.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub occurrence_note: Option<String>,
}

/// Summarises sea-state records (shared with the design sweep).
pub(crate) fn sea_summary(sea: &SeaStudy, variants: Vec<VariantSummary<SeaDigest>>) -> SeaSummary {
    let ranked_by_annual_energy = ranking(sea, &variants);
    SeaSummary {
        variants,
        ranked_by_annual_energy,
        occurrence_note: sea.occurrence_note.clone(),
    }
}

/// The terminal table of a sea-state summary (shared with the design
/// sweep's annual-energy objective): one row per design, best annual energy
/// first when the study has an occurrence table.
pub(crate) fn sea_table(title: impl Into<String>, summary: &SeaSummary) -> SummaryTable {
    let mut table = SummaryTable::new(
        title,
        &[
            ("design", None),
            ("annual energy", Some("MWh/yr")),
            ("generic", Some("MWh/yr")),
            ("mean power", Some("kW")),
            ("capacity factor", None),
            ("best cell", Some("kW")),
            ("inadmissible", Some("cells")),
            ("inadmissible probability", None),
        ],
    );
    let order: Vec<usize> = match &summary.ranked_by_annual_energy {
        Some(ranked) => ranked.iter().map(|r| r.variant).collect(),
        None => (0..summary.variants.len()).collect(),
    };
    let mut not_converged = 0;
    for v in order.iter().filter_map(|&i| summary.variants.get(i)) {
        let d = &v.digest;
        not_converged += d.not_converged;
        let m = &d.matrices;
        let best_cell = m
            .power_matrix_w
            .iter()
            .flatten()
            .flatten()
            .copied()
            .fold(None, |a: Option<f64>, p| Some(a.map_or(p, |a| a.max(p))));
        table.push(vec![
            header_label(&v.header),
            Cell::number(m.annual.map(|a| a.annual_energy_mwh)),
            Cell::number(
                d.generic
                    .as_ref()
                    .and_then(|g| g.annual)
                    .map(|a| a.annual_energy_mwh),
            ),
            kw(m.annual.map(|a| a.mean_power_w)),
            Cell::number(m.annual.and_then(|a| a.capacity_factor)),
            kw(best_cell),
            Cell::Count(m.inadmissible_cells),
            Cell::number(m.inadmissible_probability),
        ]);
    }
    table.notes.extend(summary.occurrence_note.iter().cloned());
    if not_converged > 0 {
        table.notes.push(format!(
            "{not_converged} sea-state optima did not converge (optimiser_status in results.jsonl)"
        ));
    }
    table
        .notes
        .push("annual energy counts inadmissible cells as producing nothing".into());
    table.finish()
}
