//! The power against a swept limit (`design-power-vs-<limit>.svg`), for a
//! design sweep whose parameters include a `limits.*` name: x the limit's
//! value, y the sweep's objective (band-mean power, or annual energy), one
//! line per buoy and values of the other parameters, the unconstrained
//! optimum's value as a dashed horizontal line of the same colour, red
//! crosses on inadmissible designs. An RCW sweep of one parameter at a few
//! frequencies adds a panel with the power at each frequency.

use super::designs::{design_label, several_buoys, Admissibility, MAX_LEGEND};
use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, PALETTE};
use crate::figure::{slug, variant_bodies, Figures};
use crate::kinds::frequency_sweep::{FrequencyDigest, OptimumBody};
use crate::kinds::sea_states::{SeaBody, SeaStudy, SeaSummary};
use crate::study::Common;

/// Most frequencies drawn one line each.
const MAX_FREQUENCIES: usize = 8;

/// Legend text of the unconstrained reference lines.
const NO_LIMITS: &str = "unconstrained optimum (dashed)";

/// The limit parameters swept: their index among a variant's parameters
/// and name.
fn swept_limits(common: &Common) -> Vec<(usize, String)> {
    let Some(first) = common.variants.first() else {
        return Vec::new();
    };
    first
        .parameters
        .iter()
        .enumerate()
        // Validation admits only the sweepable `limits.*` names.
        .filter(|(_, (n, _))| n.starts_with("limits."))
        .map(|(k, (n, _))| (k, n.clone()))
        .collect()
}

/// The x-axis description of a limit parameter: what it bounds, its name
/// and unit, e.g. "heave amplitude limit, limits.max_heave_m (m)".
pub(super) fn axis_label(name: &str) -> String {
    let field = name.strip_prefix("limits.").unwrap_or(name);
    let what = match field {
        "surface_margin_m" => "free-surface margin",
        "bed_margin_m" => "sea-bed margin",
        "taut_margin_n" => "tether tension margin",
        "max_stroke_m" => "stroke amplitude limit",
        "max_surge_m" => "surge amplitude limit",
        "max_heave_m" => "heave amplitude limit",
        "max_pitch_deg" => "pitch amplitude limit",
        "max_pto_force_n" => "PTO force amplitude limit",
        _ => "limit",
    };
    let unit = if field.ends_with("_deg") {
        "deg"
    } else if field.ends_with("_n") {
        "N"
    } else {
        "m"
    };
    format!("{what}, {name} ({unit})")
}

/// The designs grouped by buoy and the parameters other than `k`, in
/// first-seen order: the group's label and its variants.
fn groups(common: &Common, k: usize) -> Vec<(String, Vec<usize>)> {
    let several = several_buoys(&common.variants);
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for v in &common.variants {
        let mut other = v.clone();
        other
            .parameters
            .remove(k.min(other.parameters.len().saturating_sub(1)));
        let label = design_label(&other, several);
        match out.iter_mut().find(|(l, _)| *l == label) {
            Some((_, vs)) => vs.push(v.index),
            None => out.push((label, vec![v.index])),
        }
    }
    out
}

/// What one figure draws, per design: x (the limit), y (the objective),
/// and the unconstrained reference of its group.
struct Lines<'a> {
    /// The y-axis description.
    y_label: &'a str,
    /// The objective of variant `v`.
    y: &'a dyn Fn(usize) -> Option<f64>,
    /// The unconstrained optimum's objective for variant `v` (from its
    /// records), if known.
    reference: &'a dyn Fn(usize) -> Option<f64>,
}

/// The panel of the objective against limit `k`: one line per group, the
/// unconstrained references dashed, inadmissible designs crossed.
fn objective_panel(
    common: &Common,
    (k, name): (usize, &str),
    lines: &Lines<'_>,
    bad: &Admissibility,
    title: &str,
) -> Panel {
    let groups = groups(common, k);
    let named = groups.len() <= MAX_LEGEND / 2;
    let mut series = Vec::new();
    let mut refs = Vec::new();
    let mut crosses = Vec::new();
    for (i, (label, vs)) in groups.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let mut pts: Vec<(f64, f64)> = vs
            .iter()
            .map(|&v| {
                let x = common
                    .variant(v)
                    .and_then(|var| var.parameters.get(k))
                    .map_or(f64::NAN, |p| p.1);
                let y = (lines.y)(v).unwrap_or(f64::NAN);
                crosses.push((x, y, v));
                (x, y)
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let line_label = if groups.len() == 1 || !named {
            String::new()
        } else {
            label.clone()
        };
        let line_label = if groups.len() == 1 {
            "constrained optimum".to_string()
        } else {
            line_label
        };
        let (lo, hi) = pts
            .iter()
            .map(|p| p.0)
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            });
        series.push(Series::line(line_label, pts, color).with_markers());
        // The unconstrained optimum does not depend on the limit: any
        // design of the group with records gives it.
        if let Some(r) = vs.iter().find_map(|&v| (lines.reference)(v)) {
            if lo <= hi {
                let label = if refs.is_empty() { NO_LIMITS } else { "" };
                refs.push(
                    Series::line(label, vec![(lo, r), (hi, r)], color)
                        .stroked(Stroke::Dashed)
                        .widened(1),
                );
            }
        }
    }
    series.extend(refs);
    Panel {
        title: title.into(),
        x_label: axis_label(name),
        y_label: lines.y_label.into(),
        series,
        marks: bad.marks(crosses),
        y_from_zero: true,
        ..Panel::default()
    }
}

/// The mean of finite values, if any.
fn mean(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = xs
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// The unconstrained optimum's power of a body, W: its own where the
/// limits bind, the headline's where the headline is unconstrained.
fn unconstrained_w(b: &OptimumBody) -> f64 {
    b.unconstrained
        .as_ref()
        .map_or(b.optimum.evaluation.power_w, |u| u.power_w)
}

/// `design-power-vs-<limit>.svg` of an RCW design sweep: band-mean power
/// against each swept limit; with one swept parameter and a few
/// frequencies, the power at each frequency beside it.
pub(super) fn rcw(
    common: &Common,
    records: &[Record<OptimumBody>],
    digests: &[VariantSummary<FrequencyDigest>],
    bad: &Admissibility,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let freqs = &common.frequencies_rad_s;
    let y = |v: usize| {
        digests
            .iter()
            .find(|s| s.header.variant == v)
            .and_then(|s| s.digest.band_mean_power_w)
            .map(|w| w / 1e3)
    };
    // The band mean of the unconstrained power, from a design with a
    // record at every frequency.
    let reference = |v: usize| {
        let bodies = variant_bodies(records, v);
        (bodies.len() == freqs.len())
            .then(|| mean(bodies.iter().map(|b| unconstrained_w(b) / 1e3)))
            .flatten()
    };
    for (k, name) in swept_limits(common) {
        let lines = Lines {
            y_label: "band-mean power (kW)",
            y: &y,
            reference: &reference,
        };
        let mut panels = vec![objective_panel(
            common,
            (k, &name),
            &lines,
            bad,
            "(a) Band-mean power",
        )];
        let one_parameter = common.variants.iter().all(|v| v.parameters.len() == 1);
        if one_parameter && (2..=MAX_FREQUENCIES).contains(&freqs.len()) {
            panels.push(per_frequency(common, records, k, &name, bad));
        }
        let field = name.strip_prefix("limits.").unwrap_or(&name);
        let fig = Figure {
            note: String::new(),
            title: format!(
                "Design sweep — power against the {} ({})",
                axis_label(&name).split(',').next().unwrap_or("limit"),
                common.name
            ),
            cols: panels.len(),
            panels,
            panel_px: (780, 560),
        };
        figures.emit(&fig, &format!("design-power-vs-{}.svg", slug(field)))?;
    }
    Ok(())
}

/// The power at each frequency against limit `k` (one swept parameter),
/// with each frequency's unconstrained power dashed in its colour.
fn per_frequency(
    common: &Common,
    records: &[Record<OptimumBody>],
    k: usize,
    name: &str,
    bad: &Admissibility,
) -> Panel {
    let mut series = Vec::new();
    let mut refs = Vec::new();
    let mut crosses = Vec::new();
    let xs: Vec<f64> = common
        .variants
        .iter()
        .filter_map(|v| v.parameters.get(k).map(|p| p.1))
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let mut names = Vec::new();
    for (i, &w) in common.frequencies_rad_s.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let mut pts = Vec::new();
        let mut reference = None;
        for v in &common.variants {
            let x = v.parameters.get(k).map_or(f64::NAN, |p| p.1);
            let Some(b) = variant_bodies(records, v.index)
                .into_iter()
                .find(|b| b.optimum.evaluation.omega_rad_s == w)
            else {
                continue;
            };
            let p = b.optimum.evaluation.power_w / 1e3;
            pts.push((x, p));
            if !b.admissible {
                crosses.push((x, p));
                names.extend(b.violated.iter().copied());
            }
            reference.get_or_insert(unconstrained_w(b) / 1e3);
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series::line(format!("ω = {w} rad/s"), pts, color).with_markers());
        if let (Some(r), true) = (reference, lo <= hi) {
            refs.push(
                Series::line("", vec![(lo, r), (hi, r)], color)
                    .stroked(Stroke::Dashed)
                    .widened(1),
            );
        }
    }
    series.extend(refs);
    let marks = if crosses.is_empty() {
        Vec::new()
    } else {
        let _ = bad;
        vec![crate::figure::axes::Marks::new(
            crate::figure::inadmissible_label(&names),
            crosses,
            crate::figure::axes::MarkerShape::Cross,
            crate::figure::axes::INADMISSIBLE,
        )
        .sized(7)]
    };
    Panel {
        title: "(b) Power at each frequency (dashed: unconstrained)".into(),
        x_label: axis_label(name),
        y_label: "mean power (kW)".into(),
        series,
        marks,
        y_from_zero: true,
        ..Panel::default()
    }
}

/// `design-power-vs-<limit>.svg` of an annual-energy design sweep: the
/// annual energy against each swept limit, the unconstrained optimum's
/// annual energy (from the records' unconstrained power per sea state)
/// dashed.
pub(super) fn energy(
    common: &Common,
    sea: &SeaStudy,
    records: &[Record<SeaBody>],
    summary: &SeaSummary,
    bad: &Admissibility,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let y = |v: usize| {
        summary
            .variants
            .iter()
            .find(|s| s.header.variant == v)
            .and_then(|s| s.digest.matrices.annual.map(|a| a.annual_energy_mwh))
    };
    let cells = sea.count();
    let reference = |v: usize| {
        let diagram = sea.diagram.as_ref()?;
        let bodies: Vec<&SeaBody> = variant_bodies(records, v);
        if bodies.len() != cells {
            return None;
        }
        let mut m: Vec<Vec<Option<f64>>> = vec![vec![None; sea.columns()]; sea.rows()];
        for b in &bodies {
            if let Some(c) = m
                .get_mut(b.cell.row)
                .and_then(|row| row.get_mut(b.cell.column))
            {
                *c = Some(b.optimum.unconstrained_power_w.unwrap_or(b.optimum.power_w));
            }
        }
        Some(spamd_model::sea::annual_energy(&m, diagram, sea.rated_power_w).annual_energy_mwh)
    };
    for (k, name) in swept_limits(common) {
        let lines = Lines {
            y_label: "annual energy (MWh/yr)",
            y: &y,
            reference: &reference,
        };
        let panel = objective_panel(common, (k, &name), &lines, bad, "Annual energy");
        let field = name.strip_prefix("limits.").unwrap_or(&name);
        let fig = Figure {
            note: String::new(),
            title: format!(
                "Design sweep — annual energy against the {} ({})",
                axis_label(&name).split(',').next().unwrap_or("limit"),
                common.name
            ),
            cols: 1,
            panels: vec![panel],
            panel_px: (900, 560),
        };
        figures.emit(&fig, &format!("design-power-vs-{}.svg", slug(field)))?;
    }
    Ok(())
}
