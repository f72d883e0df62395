//! Fig. 3: hydrodynamic coefficients vs wave frequency, surge and heave:
//! (a) added mass, (b) radiation damping, (c) excitation force magnitude;
//! the buoys (depths) of a study overlaid, one line style each.

use super::record::HydroBody;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, GENERIC, SPAMD};
use crate::figure::{variant_bodies, xy, Figures};
use crate::records::HydroFields;
use crate::study::Common;
use spamd_model::WaterDepth;

/// The x-axis label of every panel.
const OMEGA: &str = "wave frequency ω (rad/s)";

/// |z| of an `[re, im]` pair.
fn magnitude(z: [f64; 2]) -> f64 {
    z[0].hypot(z[1])
}

/// The line style of variant `k` when several are overlaid: solid,
/// dashed, dotted, then solid again.
const VARIANT_STROKES: [Stroke; 3] = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted];

/// One variant's coefficients sorted by frequency, with its legend name
/// (empty for a single variant).
struct Curves<'a> {
    /// Legend suffix, e.g. ", deep (h = ∞)".
    name: String,
    /// The coefficients, by increasing frequency.
    recs: Vec<&'a HydroFields>,
    /// The line style.
    stroke: Stroke,
}

/// The surge and heave lines of one panel for every variant: `surge(c)`
/// and `heave(c)` of each record's coefficients `c` vs omega, times
/// `scale`; surge blue, heave vermilion, one stroke a variant.
fn pair(
    curves: &[Curves<'_>],
    surge: impl Fn(&HydroFields) -> f64,
    heave: impl Fn(&HydroFields) -> f64,
    scale: f64,
) -> Vec<Series> {
    let w = |c: &HydroFields| c.omega_rad_s;
    let mut out = Vec::new();
    for c in curves {
        out.push(
            Series::line(
                format!("surge{}", c.name),
                xy(&c.recs, w, |h| surge(h) * scale),
                SPAMD,
            )
            .stroked(c.stroke)
            .widened(3),
        );
        out.push(
            Series::line(
                format!("heave{}", c.name),
                xy(&c.recs, w, |h| heave(h) * scale),
                GENERIC,
            )
            .stroked(if curves.len() == 1 {
                Stroke::Dashed
            } else {
                c.stroke
            })
            .widened(3),
        );
    }
    out
}

/// The legend name of a variant among several: its buoy name and depth.
fn variant_name(common: &Common, v: usize) -> String {
    if common.variants.len() <= 1 {
        return String::new();
    }
    let var = &common.variants[v];
    let depth = match var.buoy.spec.water_depth {
        WaterDepth::Finite(h) => format!("h = {h} m"),
        WaterDepth::Infinite => "deep water".into(),
    };
    format!(", {} ({depth})", var.buoy_name)
}

/// Writes `fig03-hydro.svg`: every variant overlaid in one figure (the
/// point of several buoys or depths in a hydro study is to compare them).
pub(crate) fn render(
    common: &Common,
    records: &[Record<HydroBody>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let mut curves = Vec::new();
    for v in 0..common.variants.len() {
        let mut recs: Vec<&HydroFields> = variant_bodies(records, v)
            .into_iter()
            .map(|b| &b.coefficients)
            .collect();
        if recs.is_empty() {
            continue;
        }
        recs.sort_by(|a, b| a.omega_rad_s.total_cmp(&b.omega_rad_s));
        let stroke = VARIANT_STROKES[curves.len() % VARIANT_STROKES.len()];
        curves.push(Curves {
            name: variant_name(common, v),
            recs,
            stroke,
        });
    }
    if curves.is_empty() {
        return Ok(());
    }
    let panels = vec![
        Panel {
            title: "(a) Added mass".into(),
            x_label: OMEGA.into(),
            y_label: "added mass (t)".into(),
            series: pair(
                &curves,
                |c| c.added_mass_surge_kg,
                |c| c.added_mass_heave_kg,
                1e-3,
            ),
            ..Panel::default()
        },
        Panel {
            title: "(b) Radiation damping".into(),
            x_label: OMEGA.into(),
            y_label: "damping (kN s/m)".into(),
            series: pair(
                &curves,
                |c| c.damping_surge_n_s_m,
                |c| c.damping_heave_n_s_m,
                1e-3,
            ),
            y_from_zero: true,
            ..Panel::default()
        },
        Panel {
            title: "(c) Excitation force".into(),
            x_label: OMEGA.into(),
            y_label: "|excitation| per wave amplitude (kN/m)".into(),
            series: pair(
                &curves,
                |c| magnitude(c.excitation_surge_n_m),
                |c| magnitude(c.excitation_heave_n_m),
                1e-3,
            ),
            y_from_zero: true,
            ..Panel::default()
        },
    ];
    let fig = Figure {
        title: format!(
            "Fig. 3 — hydrodynamic coefficients of the sphere ({})",
            common.name
        ),
        panels,
        cols: 3,
        panel_px: (620, 480),
        ..Figure::default()
    };
    figures.emit(&fig, "fig03-hydro.svg")
}
