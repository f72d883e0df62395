//! Design sweeps. Objective `rcw`: the per-design summary (band-mean RCW
//! and band-mean q vs the first swept parameter, one line per value of the
//! other parameters and buoy), RCW vs omega for every design, and the
//! frequency-sweep figures (Figs. 12, 16-18 and trajectories) of each
//! design. Objective `annual_energy`: the annual energy of every design
//! (ranked, and vs the first swept parameter) and the sea-state power
//! matrix of the best design.

use super::record::{frequency_body, select, DesignBody, DesignSummary, DesignSweep, Objective};
use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, MarkerShape, Marks, Panel, Series, PALETTE, SPAMD};
use crate::figure::{variant_bodies, Figures};
use crate::kinds::frequency_sweep::{FrequencyDigest, FrequencySummary, OptimumBody};
use crate::kinds::sea_states::{SeaStudy, SeaSummary};
use crate::study::{Common, Variant};

/// Most lines that get a legend entry.
const MAX_LEGEND: usize = 12;

/// Draws the figures of a design sweep by its objective.
pub(crate) fn render(
    kind: &DesignSweep,
    common: &Common,
    records: &[Record<DesignBody>],
    summary: &DesignSummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    match (&kind.objective, summary) {
        (Objective::Rcw { .. }, DesignSummary::Rcw { variants }) => {
            let recs = select(records, frequency_body);
            rcw_figures(common, &recs, variants, figures)?;
            let summary = FrequencySummary {
                variants: variants.clone(),
            };
            crate::kinds::frequency_sweep::figures::render(common, &recs, &summary, figures)?;
            crate::kinds::frequency_sweep::trajectory::render(common, &recs, figures)
        }
        (Objective::AnnualEnergy(sea), DesignSummary::AnnualEnergy(summary)) => {
            energy_figures(common, sea, summary, figures)
        }
        // A summary of the other objective cannot come from this study.
        _ => Ok(()),
    }
}

/// True if the study's designs use more than one buoy.
fn several_buoys(variants: &[Variant]) -> bool {
    variants
        .iter()
        .any(|v| v.buoy_name != variants[0].buoy_name)
}

/// A design's legend label: its parameters by short name (and its buoy
/// when there are several).
fn design_label(v: &Variant, several_buoys: bool) -> String {
    let label = v
        .parameters
        .iter()
        .map(|(n, x)| format!("{} = {x}", n.rsplit('.').next().unwrap_or(n)))
        .collect::<Vec<_>>()
        .join(", ");
    if several_buoys {
        format!("{}: {label}", v.buoy_name)
    } else {
        label
    }
}

/// Writes `design-summary.svg` (band-mean RCW and q vs the first swept
/// parameter) and `design-rcw.svg` (RCW vs omega per design).
fn rcw_figures(
    common: &Common,
    records: &[Record<OptimumBody>],
    digests: &[VariantSummary<FrequencyDigest>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let variants = &common.variants;
    let Some(first) = variants.first().and_then(|v| v.parameters.first()) else {
        return Ok(());
    };
    let x_name = first.0.clone();
    let several_buoys = several_buoys(variants);
    // Lines keyed by buoy and the other parameters, in first-seen order.
    let mut keys: Vec<String> = Vec::new();
    let mut rcw: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut q: Vec<Vec<(f64, f64)>> = Vec::new();
    for v in variants {
        let x = v.parameters.first().map_or(f64::NAN, |p| p.1);
        let mut key: Vec<String> = Vec::new();
        if several_buoys {
            key.push(v.buoy_name.clone());
        }
        key.extend(
            v.parameters
                .iter()
                .skip(1)
                .map(|(n, x)| format!("{n} = {x}")),
        );
        let key = key.join(", ");
        let i = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
            keys.push(key.clone());
            rcw.push(Vec::new());
            q.push(Vec::new());
            keys.len() - 1
        });
        let d = digests
            .iter()
            .find(|s| s.header.variant == v.index)
            .map(|s| &s.digest);
        let get = |f: fn(&FrequencyDigest) -> Option<f64>| d.and_then(f).unwrap_or(f64::NAN);
        rcw[i].push((x, get(|d| d.band_mean_rcw)));
        q[i].push((x, get(|d| d.band_mean_q)));
    }
    let lines = |data: &[Vec<(f64, f64)>]| -> Vec<Series> {
        data.iter()
            .zip(&keys)
            .enumerate()
            .map(|(i, (pts, k))| {
                let mut pts = pts.clone();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let label = if keys.len() <= MAX_LEGEND {
                    k.clone()
                } else {
                    String::new()
                };
                Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
            })
            .collect()
    };
    let panels = vec![
        Panel {
            title: "(a) Band-mean RCW".into(),
            x_label: x_name.clone(),
            y_label: "band-mean RCW (–)".into(),
            series: lines(&rcw),
            y_from_zero: true,
            ..Panel::default()
        },
        Panel {
            title: "(b) Band-mean q".into(),
            x_label: x_name,
            y_label: "band-mean q = RCW / RCW generic (–)".into(),
            series: lines(&q),
            y_from_zero: true,
            ..Panel::default()
        },
    ];
    let fig = Figure {
        title: format!("Design sweep — per-design summary ({})", common.name),
        panels,
        cols: 2,
        panel_px: (780, 540),
    };
    figures.emit(&fig, "design-summary.svg")?;
    // RCW vs omega, one line per design.
    let series: Vec<Series> = variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let label = if variants.len() > MAX_LEGEND {
                String::new()
            } else {
                design_label(v, several_buoys)
            };
            let mut pts: Vec<(f64, f64)> = variant_bodies(records, v.index)
                .iter()
                .map(|b| (b.optimum.evaluation.omega_rad_s, b.optimum.evaluation.rcw))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
        })
        .collect();
    let fig = Figure {
        title: format!("Design sweep — RCW of each design ({})", common.name),
        panels: vec![Panel {
            title: "RCW vs wave frequency".into(),
            x_label: "wave frequency ω (rad/s)".into(),
            y_label: "RCW (–)".into(),
            series,
            y_from_zero: true,
            ..Panel::default()
        }],
        cols: 1,
        panel_px: (1100, 640),
    };
    figures.emit(&fig, "design-rcw.svg")
}

/// Writes `design-annual-energy.svg` (annual energy of the designs ranked,
/// and vs the first swept parameter) and the power matrix of the best
/// design (drawn by the sea-state figures).
fn energy_figures(
    common: &Common,
    sea: &SeaStudy,
    summary: &SeaSummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    // Designs best first, those without an annual energy left out.
    let ranked: Vec<_> = summary
        .ranked_by_annual_energy
        .iter()
        .flatten()
        .filter_map(|r| Some((r, r.annual_energy_mwh.filter(|e| e.is_finite())?)))
        .collect();
    let Some(&(best, _)) = ranked.first() else {
        return Ok(());
    };
    let variants = &common.variants;
    let several_buoys = several_buoys(variants);
    let best_label = variants
        .get(best.variant)
        .map_or_else(|| best.buoy.clone(), |v| design_label(v, several_buoys));
    let by_rank: Vec<(f64, f64)> = ranked
        .iter()
        .enumerate()
        .map(|(i, &(_, e))| ((i + 1) as f64, e))
        .collect();
    // The y axes follow the data (not from zero): designs often differ by
    // a few per cent, which a zero baseline would flatten.
    let mut panels = vec![Panel {
        title: "(a) Designs ranked by annual energy".into(),
        x_label: "design rank (1 = best)".into(),
        y_label: "annual energy (MWh/yr)".into(),
        series: vec![Series::line("annual energy (MWh/yr)", by_rank, SPAMD).with_markers()],
        // One rank of margin each side: whole-number ticks, no marker on
        // the frame.
        x_range: Some((0.0, ranked.len() as f64 + 1.0)),
        ..Panel::default()
    }];
    if let Some(first) = variants.first().and_then(|v| v.parameters.first()) {
        // Markers only: designs sharing a first-parameter value differ in
        // the other parameters, so a line through them would zigzag.
        let by_x: Vec<(f64, f64)> = ranked
            .iter()
            .map(|&(r, e)| {
                let x = variants
                    .get(r.variant)
                    .and_then(|v| v.parameters.first())
                    .map_or(f64::NAN, |p| p.1);
                (x, e)
            })
            .collect();
        let (lo, hi) = by_x
            .iter()
            .map(|p| p.0)
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            });
        let margin = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
        panels.push(Panel {
            title: format!("(b) Annual energy vs {}", first.0),
            x_label: first.0.clone(),
            y_label: "annual energy (MWh/yr)".into(),
            marks: vec![Marks::new(
                "annual energy (MWh/yr)",
                by_x,
                MarkerShape::Circle,
                SPAMD,
            )],
            x_range: (lo <= hi).then_some((lo - margin, hi + margin)),
            ..Panel::default()
        });
    }
    let fig = Figure {
        title: format!(
            "Design sweep — annual energy of each design ({}); best: {best_label}",
            common.name
        ),
        cols: panels.len(),
        panels,
        panel_px: (780, 540),
    };
    figures.emit(&fig, "design-annual-energy.svg")?;
    // The best design's power matrix.
    let best_summary = SeaSummary {
        variants: summary
            .variants
            .iter()
            .filter(|v| v.header.variant == best.variant)
            .cloned()
            .collect(),
        ranked_by_annual_energy: Some(vec![best.clone()]),
    };
    crate::kinds::sea_states::figures::render(sea, &best_summary, figures)
}
