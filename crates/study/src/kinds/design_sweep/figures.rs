//! Design sweeps. Objective `rcw`: the per-design summary (band-mean RCW
//! and band-mean q vs the first swept parameter, one line per value of the
//! other parameters and buoy, or their best / median / worst when there
//! are more than a legend can name), maps of band-mean RCW over pairs of
//! swept parameters, RCW vs omega and the frequency-sweep figures
//! (Figs. 12, 16-18 and trajectories) of every design of a small sweep or
//! of the 8 best of a large one. Objective `annual_energy`: the annual energy of every design
//! (ranked, and vs the first swept parameter), maps over pairs of swept
//! parameters and the sea-state power matrix of the best design. Designs
//! with an optimum (or a sea state) that misses a limit are marked with red
//! crosses (maps: a red hatch), from the records the figures have (every
//! design of a small sweep, the best of a large one). A sweep of a
//! `limits.*` parameter also draws the power against the limit
//! (module `limit`).

mod designs;
mod limit;

use designs::{design_label, several_buoys, short, Admissibility, MAX_LEGEND};

use spamd_model::LimitName;

use super::record::{
    frequency_body, sea_body, select, DesignBody, DesignSummary, DesignSweep, Objective,
};
use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{
    heatmap_panel_px, note_px, CellFlags, Figure, Heatmap, MarkerShape, Marks, Panel, Series,
    Stroke, INADMISSIBLE, PALETTE, REFERENCE, SPAMD,
};
use crate::figure::{inadmissible_label, variant_bodies, Figures, UNCONSTRAINED};
use crate::kinds::frequency_sweep::{FrequencyDigest, FrequencySummary, OptimumBody};
use crate::kinds::sea_states::{SeaBody, SeaStudy, SeaSummary};
use crate::study::{Common, Variant};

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
            let bad = Admissibility::of(common, &recs, |b: &OptimumBody| {
                (b.admissible, b.violated.as_slice())
            });
            rcw_figures(common, &recs, variants, &bad, figures)?;
            limit::rcw(common, &recs, variants, &bad, figures)?;
            let summary = FrequencySummary {
                variants: variants.clone(),
            };
            crate::kinds::frequency_sweep::figures::render(common, &recs, &summary, figures)?;
            crate::kinds::frequency_sweep::trajectory::render(common, &recs, figures)
        }
        (Objective::AnnualEnergy(sea), DesignSummary::AnnualEnergy(summary)) => {
            let recs = select(records, sea_body);
            let bad = Admissibility::of(common, &recs, |b: &SeaBody| {
                (b.optimum.admissible, b.optimum.violated.as_slice())
            });
            energy_figures(common, sea, &recs, summary, &bad, figures)?;
            limit::energy(common, sea, &recs, summary, &bad, figures)
        }
        // A summary of the other objective cannot come from this study.
        _ => Ok(()),
    }
}

/// Writes `design-summary.svg` (band-mean RCW and q vs the first swept
/// parameter) and `design-rcw.svg` (RCW vs omega per design).
fn rcw_figures(
    common: &Common,
    records: &[Record<OptimumBody>],
    digests: &[VariantSummary<FrequencyDigest>],
    bad: &Admissibility,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let variants = &common.variants;
    let Some(first) = variants.first().and_then(|v| v.parameters.first()) else {
        return Ok(());
    };
    let x_name = first.0.clone();
    let several_buoys = several_buoys(variants);
    // Lines keyed by buoy and the other parameters, in first-seen order;
    // points (x, y, variant).
    let mut keys: Vec<String> = Vec::new();
    let mut rcw: Vec<Vec<(f64, f64, usize)>> = Vec::new();
    let mut q: Vec<Vec<(f64, f64, usize)>> = Vec::new();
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
        rcw[i].push((x, get(|d| d.band_mean_rcw), v.index));
        q[i].push((x, get(|d| d.band_mean_q), v.index));
    }
    let lines = |data: &[Vec<(f64, f64, usize)>]| -> (Vec<Series>, Vec<Marks>) {
        if data.len() > MAX_LEGEND {
            return envelope(data, bad);
        }
        let series = data
            .iter()
            .zip(&keys)
            .enumerate()
            .map(|(i, (pts, k))| {
                let mut pts: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let label = if keys.len() <= MAX_LEGEND {
                    k.clone()
                } else {
                    String::new()
                };
                Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
            })
            .collect();
        (series, bad.marks(data.iter().flatten().copied()))
    };
    let ((rcw_lines, rcw_marks), (q_lines, q_marks)) = (lines(&rcw), lines(&q));
    let panels = vec![
        Panel {
            title: "(a) Band-mean RCW".into(),
            x_label: x_name.clone(),
            y_label: "band-mean RCW (–)".into(),
            series: rcw_lines,
            marks: rcw_marks,
            y_from_zero: true,
            ..Panel::default()
        },
        Panel {
            title: "(b) Band-mean q".into(),
            x_label: x_name,
            y_label: "band-mean q = RCW / RCW generic (–)".into(),
            series: q_lines,
            marks: q_marks,
            y_from_zero: true,
            ..Panel::default()
        },
    ];
    let fig = Figure {
        note: String::new(),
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
    pair_maps(common, &score, bad, "band-mean RCW", figures)?;
    // RCW vs omega, one line per design.
    // The designs whose records the figures have: all of a small sweep,
    // the best by band-mean RCW of a large one.
    let drawn: Vec<&Variant> = variants
        .iter()
        .filter(|v| !variant_bodies(records, v.index).is_empty())
        .collect();
    let mut series: Vec<Series> = Vec::new();
    let mut unconstrained: Vec<Series> = Vec::new();
    let mut crosses: Vec<(f64, f64)> = Vec::new();
    let mut names: Vec<LimitName> = Vec::new();
    for (i, v) in drawn.iter().enumerate() {
        let label = design_label(v, several_buoys);
        let mut bodies = variant_bodies(records, v.index);
        bodies.sort_by(|a, b| {
            a.optimum
                .evaluation
                .omega_rad_s
                .total_cmp(&b.optimum.evaluation.omega_rad_s)
        });
        let w = |b: &OptimumBody| b.optimum.evaluation.omega_rad_s;
        let pts: Vec<(f64, f64)> = bodies
            .iter()
            .map(|b| (w(b), b.optimum.evaluation.rcw))
            .collect();
        series.push(Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers());
        for b in bodies.iter().filter(|b| !b.admissible) {
            crosses.push((w(b), b.optimum.evaluation.rcw));
            names.extend(b.violated.iter().copied());
        }
        if bodies.iter().any(|b| b.unconstrained.is_some()) {
            // Thin grey dashes: the unconstrained optimum where the limits
            // bind, the headline elsewhere.
            let pts: Vec<(f64, f64)> = bodies
                .iter()
                .map(|b| {
                    let u = b.unconstrained.as_ref();
                    (w(b), u.map_or(b.optimum.evaluation.rcw, |u| u.rcw))
                })
                .collect();
            let label = if unconstrained.is_empty() {
                UNCONSTRAINED
            } else {
                ""
            };
            unconstrained.push(
                Series::line(label, pts, REFERENCE)
                    .stroked(Stroke::Dashed)
                    .widened(1),
            );
        }
    }
    series.extend(unconstrained);
    let marks = if crosses.is_empty() {
        Vec::new()
    } else {
        vec![Marks::new(
            inadmissible_label(&names),
            crosses,
            MarkerShape::Cross,
            INADMISSIBLE,
        )
        .sized(7)]
    };
    let fig = Figure {
        note: String::new(),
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
            marks,
            y_from_zero: true,
            ..Panel::default()
        }],
        cols: 1,
        panel_px: (1100, 640),
    };
    figures.emit(&fig, "design-rcw.svg")
}

/// A value and the design it comes from.
type Tagged = (f64, usize);

/// For more lines than a legend can name: per value of the first swept
/// parameter, the best, the median and the worst over the other parameters
/// (points `(x, y, variant)`), with red crosses where the design picked is
/// inadmissible.
fn envelope(data: &[Vec<(f64, f64, usize)>], bad: &Admissibility) -> (Vec<Series>, Vec<Marks>) {
    let mut by_x: Vec<(f64, Vec<Tagged>)> = Vec::new();
    for &(x, y, v) in data.iter().flatten() {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        match by_x.iter_mut().find(|(bx, _)| bx.to_bits() == x.to_bits()) {
            Some((_, ys)) => ys.push((y, v)),
            None => by_x.push((x, vec![(y, v)])),
        }
    }
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, ys) in &mut by_x {
        ys.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let pick = |f: fn(&[Tagged]) -> Tagged| -> Vec<(f64, f64, usize)> {
        by_x.iter()
            .map(|(x, ys)| {
                let (y, v) = f(ys);
                (*x, y, v)
            })
            .collect()
    };
    let best = pick(|ys| ys[ys.len() - 1]);
    let median = pick(|ys| ys[ys.len() / 2]);
    let worst = pick(|ys| ys[0]);
    let xy = |p: &[(f64, f64, usize)]| p.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>();
    let series = vec![
        Series::line("best over the other parameters", xy(&best), PALETTE[0]).with_markers(),
        Series::line("median", xy(&median), PALETTE[1]).with_markers(),
        Series::line("worst", xy(&worst), PALETTE[2]).with_markers(),
    ];
    let marks = bad.marks(best.into_iter().chain(median).chain(worst));
    (series, marks)
}

/// Most parameter-pair maps drawn (pairs of the first swept parameters).
const MAX_MAPS: usize = 6;

/// Writes `design-map-<i>-<j>.svg` for pairs of swept parameters: the
/// objective of `score` on the grid of parameters i and j, each cell the
/// best over the other parameters (and buoys).
fn pair_maps(
    common: &Common,
    score: &dyn Fn(usize) -> Option<f64>,
    bad: &Admissibility,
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
        // The design of each cell's best value.
        let mut best: Vec<Vec<Option<usize>>> = vec![vec![None; xs.len()]; ys.len()];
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
                if cell.is_none_or(|o| val > o) {
                    *cell = Some(val);
                    best[r][c] = Some(v.index);
                }
            }
        }
        let flags: Vec<Vec<CellFlags>> = best
            .iter()
            .map(|row| {
                row.iter()
                    .map(|b| CellFlags {
                        capped: false,
                        inadmissible: b.is_some_and(|v| bad.is_bad(v)),
                    })
                    .collect()
            })
            .collect();
        let mut notes = Vec::new();
        if flags.iter().flatten().any(|f| f.inadmissible) {
            notes.push(format!("red hatch: the best design is {}", bad.label()));
        }
        if cells.iter().flatten().any(Option::is_none) && !common.infeasible.is_empty() {
            // Infeasible designs have no value: their cells stay blank.
            notes.push(format!(
                "blank: no feasible design ({} of {} designs are infeasible)",
                common.infeasible.len(),
                common.variant_count()
            ));
        }
        let note = notes.join("; ");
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
                flags,
                note: note.clone(),
            }),
            ..Panel::default()
        };
        let (w, h) = heatmap_panel_px(xs.len(), ys.len(), (70, 40));
        let fig = Figure {
            note: String::new(),
            title: format!("Design sweep {} — {what}", common.name),
            panels: vec![panel],
            cols: 1,
            panel_px: (w.max(900), h.max(420) + note_px(&note)),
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
    records: &[Record<SeaBody>],
    summary: &SeaSummary,
    bad: &Admissibility,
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
    let best_label = common
        .variant(best.variant)
        .map_or_else(|| best.buoy.clone(), |v| design_label(v, several_buoys));
    let by_rank: Vec<(f64, f64)> = ranked
        .iter()
        .enumerate()
        .map(|(i, &(_, e))| ((i + 1) as f64, e))
        .collect();
    let rank_marks = bad.marks(
        ranked
            .iter()
            .enumerate()
            .map(|(i, &(r, e))| ((i + 1) as f64, e, r.variant)),
    );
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
        marks: rank_marks,
        ..Panel::default()
    }];
    if let Some(first) = variants.first().and_then(|v| v.parameters.first()) {
        // Markers only: designs sharing a first-parameter value differ in
        // the other parameters, so a line through them would zigzag.
        let by_x: Vec<(f64, f64, usize)> = ranked
            .iter()
            .map(|&(r, e)| {
                let x = common
                    .variant(r.variant)
                    .and_then(|v| v.parameters.first())
                    .map_or(f64::NAN, |p| p.1);
                (x, e, r.variant)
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
            marks: std::iter::once(Marks::new(
                "annual energy (MWh/yr)",
                by_x.iter().map(|p| (p.0, p.1)).collect(),
                MarkerShape::Circle,
                SPAMD,
            ))
            .chain(bad.marks(by_x.iter().copied()))
            .collect(),
            x_range: (lo <= hi).then_some((lo - margin, hi + margin)),
            ..Panel::default()
        });
    }
    let fig = Figure {
        note: String::new(),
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
    pair_maps(common, &score, bad, "annual energy (MWh/yr)", figures)?;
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
    crate::kinds::sea_states::figures::render(sea, records, &best_summary, figures)
}
