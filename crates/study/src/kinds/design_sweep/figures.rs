//! Design sweeps. Objective `rcw`: the per-design summary (band-mean RCW
//! and band-mean q vs the first swept parameter, one line per value of the
//! other parameters and buoy, or their best / median / worst when there
//! are more than a legend can name), maps of band-mean RCW over pairs of
//! swept parameters, RCW vs omega and the frequency-sweep figures
//! (Figs. 12, 16-18 and trajectories) of every design of a small sweep or
//! of the 8 best of a large one. Objective `annual_energy`: the annual energy of every design
//! (ranked, and vs the first swept parameter), maps over pairs of swept
//! parameters and the sea-state power matrix of the best design.

use super::record::{frequency_body, select, DesignBody, DesignSummary, DesignSweep, Objective};
use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{
    heatmap_panel_px, Figure, Heatmap, MarkerShape, Marks, Panel, Series, PALETTE, SPAMD,
};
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
        (Objective::Rcw { .. }, DesignSummary::Rcw { variants, .. }) => {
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

/// A parameter value as a label shows it: four decimals at most, trailing
/// zeros dropped (33.333333333333336 -> 33.3333).
fn short(x: f64) -> String {
    let t = format!("{x:.4}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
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
        .map(|(n, x)| format!("{} = {}", n.rsplit('.').next().unwrap_or(n), short(*x)))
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
        if data.len() > MAX_LEGEND {
            return envelope(data);
        }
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
    let score = |v: usize| {
        digests
            .iter()
            .find(|s| s.header.variant == v)
            .and_then(|s| s.digest.band_mean_rcw)
    };
    pair_maps(common, &score, "band-mean RCW", figures)?;
    // RCW vs omega, one line per design.
    // The designs whose records the figures have: all of a small sweep,
    // the best by band-mean RCW of a large one.
    let drawn: Vec<&Variant> = variants
        .iter()
        .filter(|v| !variant_bodies(records, v.index).is_empty())
        .collect();
    let series: Vec<Series> = drawn
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let label = design_label(v, several_buoys);
            let mut pts: Vec<(f64, f64)> = variant_bodies(records, v.index)
                .iter()
                .map(|b| (b.optimum.evaluation.omega_rad_s, b.optimum.evaluation.rcw))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
        })
        .collect();
    let fig = Figure {
        title: if drawn.len() < variants.len() {
            format!(
                "Design sweep — RCW of the {} best of {} designs by band-mean RCW ({})",
                drawn.len(),
                variants.len(),
                common.name
            )
        } else {
            format!("Design sweep — RCW of each design ({})", common.name)
        },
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

/// For more lines than a legend can name: per value of the first swept
/// parameter, the best, the median and the worst over the other parameters.
fn envelope(data: &[Vec<(f64, f64)>]) -> Vec<Series> {
    let mut by_x: Vec<(f64, Vec<f64>)> = Vec::new();
    for &(x, y) in data.iter().flatten() {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        match by_x.iter_mut().find(|(bx, _)| bx.to_bits() == x.to_bits()) {
            Some((_, ys)) => ys.push(y),
            None => by_x.push((x, vec![y])),
        }
    }
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, ys) in &mut by_x {
        ys.sort_by(f64::total_cmp);
    }
    let pick = |f: fn(&[f64]) -> f64| -> Vec<(f64, f64)> {
        by_x.iter().map(|(x, ys)| (*x, f(ys))).collect()
    };
    vec![
        Series::line(
            "best over the other parameters",
            pick(|ys| ys[ys.len() - 1]),
            PALETTE[0],
        )
        .with_markers(),
        Series::line("median", pick(|ys| ys[ys.len() / 2]), PALETTE[1]).with_markers(),
        Series::line("worst", pick(|ys| ys[0]), PALETTE[2]).with_markers(),
    ]
}

/// Most parameter-pair maps drawn (pairs of the first swept parameters).
const MAX_MAPS: usize = 6;

/// Writes `design-map-<i>-<j>.svg` for pairs of swept parameters: the
/// objective of `score` on the grid of parameters i and j, each cell the
/// best over the other parameters (and buoys).
fn pair_maps(
    common: &Common,
    score: &dyn Fn(usize) -> Option<f64>,
    what: &str,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let variants = &common.variants;
    let Some(first) = variants.first() else {
        return Ok(());
    };
    let names: Vec<String> = first.parameters.iter().map(|(n, _)| n.clone()).collect();
    let pairs: Vec<(usize, usize)> = (0..names.len())
        .flat_map(|i| (i + 1..names.len()).map(move |j| (i, j)))
        .take(MAX_MAPS)
        .collect();
    for (i, j) in pairs {
        let axis = |k: usize| -> Vec<f64> {
            let mut vals: Vec<f64> = variants.iter().map(|v| v.parameters[k].1).collect();
            vals.sort_by(f64::total_cmp);
            vals.dedup_by(|a, b| a.to_bits() == b.to_bits());
            vals
        };
        let (xs, ys) = (axis(i), axis(j));
        if xs.len() > 60 || ys.len() > 60 {
            continue; // too fine a grid to read as cells
        }
        let mut cells: Vec<Vec<Option<f64>>> = vec![vec![None; xs.len()]; ys.len()];
        for v in variants {
            let (Some(c), Some(r)) = (
                xs.iter()
                    .position(|x| x.to_bits() == v.parameters[i].1.to_bits()),
                ys.iter()
                    .position(|y| y.to_bits() == v.parameters[j].1.to_bits()),
            ) else {
                continue;
            };
            if let Some(val) = score(v.index).filter(|x| x.is_finite()) {
                let cell = &mut cells[r][c];
                *cell = Some(cell.map_or(val, |o: f64| o.max(val)));
            }
        }
        let top = cells
            .iter()
            .flatten()
            .flatten()
            .fold(0.0f64, |m, &x| m.max(x.abs()));
        // The colours span the values (designs often differ by per cents).
        let (lo, hi) = cells
            .iter()
            .flatten()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        let decimals = if top >= 100.0 {
            0
        } else if top >= 10.0 {
            1
        } else {
            2
        };
        let panel = Panel {
            title: format!(
                "best over the other parameters, by {} and {}",
                names[i].rsplit('.').next().unwrap_or(&names[i]),
                names[j].rsplit('.').next().unwrap_or(&names[j])
            ),
            x_label: names[i].clone(),
            y_label: names[j].clone(),
            heatmap: Some(Heatmap {
                x_ticks: xs.iter().map(|&x| short(x)).collect(),
                y_ticks: ys.iter().map(|&y| short(y)).collect(),
                values: cells,
                range: (lo < hi).then_some((lo, hi)),
                decimals,
                bar_label: what.to_string(),
            }),
            ..Panel::default()
        };
        let (w, h) = heatmap_panel_px(xs.len(), ys.len(), (70, 40));
        let fig = Figure {
            title: format!("Design sweep {} — {what}", common.name),
            panels: vec![panel],
            cols: 1,
            panel_px: (w.max(900), h.max(420)),
        };
        figures.emit(&fig, &format!("design-map-{i}-{j}.svg"))?;
    }
    Ok(())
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
    let score = |v: usize| {
        summary
            .variants
            .iter()
            .find(|s| s.header.variant == v)
            .and_then(|s| s.digest.matrices.annual.map(|a| a.annual_energy_mwh))
    };
    pair_maps(common, &score, "annual energy (MWh/yr)", figures)?;
    // The best design's power matrix.
    let best_summary = SeaSummary {
        variants: summary
            .variants
            .iter()
            .filter(|v| v.header.variant == best.variant)
            .cloned()
            .collect(),
        ranked_by_annual_energy: Some(vec![best.clone()]),
        occurrence_note: None,
    };
    crate::kinds::sea_states::figures::render(sea, &best_summary, figures)
}
