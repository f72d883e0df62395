//! The digest of one variant's frequency sweep: band means, peaks, where L
//! reaches its lower bound, and the regime boundaries (docs/SPEC.md
//! section 7).

use serde::Serialize;
use spamd_optimise::passive::{regime_boundaries, Regime, RegimeBoundary, Status};

use super::record::OptimumBody;
use crate::engine::summary::{mean, peak, Peak, VariantSummary};
use crate::engine::table::{header_label, kw, peak_cells, Cell, SummaryTable};
use crate::engine::Record;

/// Per-variant digest of optimum records over frequency.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct FrequencyDigest {
    /// Mean RCW over the band.
    pub band_mean_rcw: Option<f64>,
    /// Largest RCW and its frequency.
    pub peak_rcw: Option<Peak>,
    /// Mean power over the band, W.
    pub band_mean_power_w: Option<f64>,
    /// Mean q over the band.
    pub band_mean_q: Option<f64>,
    /// Largest q and its frequency.
    pub peak_q: Option<Peak>,
    /// Mean RCW of the generic counterpart.
    pub generic_band_mean_rcw: Option<f64>,
    /// The lowest frequency from which L stays on its lower bound, rad/s.
    pub tether_at_lower_bound_from_rad_s: Option<f64>,
    /// Frequencies where the regime changes.
    pub regime_boundaries: Vec<RegimeBoundary>,
    /// Optima whose local refinement did not converge.
    pub not_converged: usize,
    /// Frequencies where no design found meets the limits (the headline is
    /// then the least-violating design).
    pub inadmissible: usize,
    /// Frequencies where the limits bind (a constrained headline).
    pub constrained: usize,
    /// Failed cases.
    pub errors: usize,
}

/// Digests the records of one variant (any order).
pub(crate) fn frequency_digest(records: &[&Record<OptimumBody>]) -> FrequencyDigest {
    let mut done: Vec<&OptimumBody> = records.iter().filter_map(|r| r.body()).collect();
    done.sort_by(|a, b| {
        a.optimum
            .evaluation
            .omega_rad_s
            .total_cmp(&b.optimum.evaluation.omega_rad_s)
    });
    let w = |b: &OptimumBody| b.optimum.evaluation.omega_rad_s;
    let rcw = |b: &OptimumBody| b.optimum.evaluation.rcw;
    let regimes: Vec<(f64, Regime)> = done
        .iter()
        .filter_map(|b| Some((w(b), b.regime?)))
        .collect();
    let from = done
        .iter()
        .rposition(|b| !b.optimum.at_lower_tether_bound)
        .map_or(0, |i| i + 1);
    FrequencyDigest {
        band_mean_rcw: mean(done.iter().map(|b| rcw(b))),
        peak_rcw: peak(done.iter().map(|b| (w(b), rcw(b)))),
        band_mean_power_w: mean(done.iter().map(|b| b.optimum.evaluation.power_w)),
        band_mean_q: mean(done.iter().filter_map(|b| b.q)),
        peak_q: peak(done.iter().filter_map(|b| Some((w(b), b.q?)))),
        generic_band_mean_rcw: mean(
            done.iter()
                .filter_map(|b| Some(b.generic.as_ref()?.evaluation.rcw)),
        ),
        tether_at_lower_bound_from_rad_s: done.get(from).map(|b| w(b)),
        regime_boundaries: regime_boundaries(&regimes),
        inadmissible: done.iter().filter(|b| !b.admissible).count(),
        constrained: done
            .iter()
            .filter(|b| b.headline == spamd_optimise::admissible::Headline::Constrained)
            .count(),
        not_converged: done
            .iter()
            .filter(|b| b.optimum.optimiser_status != Status::Converged)
            .count(),
        errors: records.iter().filter(|r| r.failed()).count(),
    }
}

/// The summary: every variant's digest.
pub(crate) type FrequencySummary = crate::engine::summary::PerVariant<FrequencyDigest>;

/// The terminal table of frequency-sweep digests: one row per variant in
/// the order given (the best first for a ranked design sweep).
pub(crate) fn frequency_table<'a>(
    title: impl Into<String>,
    variants: impl IntoIterator<Item = &'a VariantSummary<FrequencyDigest>>,
) -> SummaryTable {
    let mut table = SummaryTable::new(
        title,
        &[
            ("design", None),
            ("RCW mean", None),
            ("generic RCW mean", None),
            ("RCW peak", None),
            ("RCW peak at", Some("rad/s")),
            ("q mean", None),
            ("q peak", None),
            ("q peak at", Some("rad/s")),
            ("mean power", Some("kW")),
            ("regime changes", Some("rad/s")),
            ("L on lower bound from", Some("rad/s")),
            ("constrained", Some("freqs")),
            ("inadmissible", Some("freqs")),
        ],
    );
    let mut not_converged = 0;
    for v in variants {
        let d = &v.digest;
        not_converged += d.not_converged;
        let [rcw_peak, rcw_at] = peak_cells(d.peak_rcw);
        let [q_peak, q_at] = peak_cells(d.peak_q);
        table.push(vec![
            header_label(&v.header),
            Cell::number(d.band_mean_rcw),
            Cell::number(d.generic_band_mean_rcw),
            rcw_peak,
            rcw_at,
            Cell::number(d.band_mean_q),
            q_peak,
            q_at,
            kw(d.band_mean_power_w),
            regime_text(&d.regime_boundaries),
            Cell::number(d.tether_at_lower_bound_from_rad_s),
            Cell::Count(d.constrained),
            Cell::Count(d.inadmissible),
        ]);
    }
    if not_converged > 0 {
        table.notes.push(format!(
            "{not_converged} optima did not converge (optimiser_status in results.jsonl)"
        ));
    }
    table.notes.push(
        "constrained: frequencies where the limits bind (the headline is the constrained optimum); \
         regime changes at the midpoint of the two sampled frequencies ± half their spacing"
            .into(),
    );
    table.finish()
}

/// Regime changes as "0.50±0.01 I→II, ...", or `Missing` when the regime
/// never changes.
fn regime_text(boundaries: &[RegimeBoundary]) -> Cell {
    if boundaries.is_empty() {
        return Cell::Missing;
    }
    Cell::Text(
        boundaries
            .iter()
            .map(|b| {
                format!(
                    "{:.3}±{:.3} {}→{}",
                    b.omega_rad_s,
                    b.half_spacing_rad_s,
                    b.from.numeral(),
                    b.to.numeral()
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
    )
}
