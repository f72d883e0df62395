//! Fig. 3: hydrodynamic coefficients vs wave frequency, surge and heave:
//! (a) added mass, (b) radiation damping, (c) excitation force magnitude.

use std::path::Path;

use super::axes::{Figure, Panel, Series, Stroke, GENERIC, SPAMD};
use super::data::{abs_pair, num, xy, Run};
use super::{emit, variant_tag, Rendered};
use crate::error::StudyError;

const OMEGA: &str = "wave frequency ω (rad/s)";

/// Writes `fig03-hydro*.svg`, one per variant.
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    for v in 0..run.study.variants.len() {
        let recs = run.variant_records(v);
        if recs.is_empty() {
            continue;
        }
        let w = |r: &serde_json::Value| num(r, "omega_rad_s");
        let pair = |surge: &str, heave: &str, scale: f64, abs: bool| {
            let f = move |r: &serde_json::Value, k: &str| {
                if abs {
                    abs_pair(r.get(k)) * scale
                } else {
                    num(r, k) * scale
                }
            };
            vec![
                Series::line("surge", xy(&recs, w, |r| f(r, surge)), SPAMD).widened(3),
                Series::line("heave", xy(&recs, w, |r| f(r, heave)), GENERIC)
                    .stroked(Stroke::Dashed)
                    .widened(3),
            ]
        };
        let panels = vec![
            Panel {
                title: "(a) Added mass".into(),
                x_label: OMEGA.into(),
                y_label: "added mass (t)".into(),
                series: pair("added_mass_surge_kg", "added_mass_heave_kg", 1e-3, false),
                ..Panel::default()
            },
            Panel {
                title: "(b) Radiation damping".into(),
                x_label: OMEGA.into(),
                y_label: "damping (kN s/m)".into(),
                series: pair("damping_surge_n_s_m", "damping_heave_n_s_m", 1e-3, false),
                y_from_zero: true,
                ..Panel::default()
            },
            Panel {
                title: "(c) Excitation force".into(),
                x_label: OMEGA.into(),
                y_label: "|excitation| per wave amplitude (kN/m)".into(),
                series: pair("excitation_surge_n_m", "excitation_heave_n_m", 1e-3, true),
                y_from_zero: true,
                ..Panel::default()
            },
        ];
        let (suffix, note) = variant_tag(run, v);
        let fig = Figure {
            title: format!(
                "Fig. 3 — hydrodynamic coefficients of the sphere ({}){note}",
                run.study.name
            ),
            panels,
            cols: 3,
            panel_px: (620, 480),
        };
        emit(&fig, out, &format!("fig03-hydro{suffix}.svg"), figures)?;
    }
    Ok(())
}
