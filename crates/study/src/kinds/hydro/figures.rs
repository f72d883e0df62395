//! Fig. 3: hydrodynamic coefficients vs wave frequency, surge and heave:
//! (a) added mass, (b) radiation damping, (c) excitation force magnitude.

use super::record::HydroBody;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, GENERIC, SPAMD};
use crate::figure::{variant_bodies, variant_tag, xy, Figures};
use crate::records::HydroFields;
use crate::study::Common;

/// The x-axis label of every panel.
const OMEGA: &str = "wave frequency ω (rad/s)";

/// |z| of an `[re, im]` pair.
fn magnitude(z: [f64; 2]) -> f64 {
    z[0].hypot(z[1])
}

/// The surge and heave lines of one panel: `surge(c)` and `heave(c)` of
/// each record's coefficients `c` vs omega, times `scale`.
fn pair(
    recs: &[&HydroFields],
    surge: impl Fn(&HydroFields) -> f64,
    heave: impl Fn(&HydroFields) -> f64,
    scale: f64,
) -> Vec<Series> {
    let w = |c: &HydroFields| c.omega_rad_s;
    vec![
        Series::line("surge", xy(recs, w, |c| surge(c) * scale), SPAMD).widened(3),
        Series::line("heave", xy(recs, w, |c| heave(c) * scale), GENERIC)
            .stroked(Stroke::Dashed)
            .widened(3),
    ]
}

/// Writes `fig03-hydro*.svg`, one per variant.
pub(crate) fn render(
    common: &Common,
    records: &[Record<HydroBody>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for v in 0..common.variants.len() {
        let mut recs: Vec<&HydroFields> = variant_bodies(records, v)
            .into_iter()
            .map(|b| &b.coefficients)
            .collect();
        if recs.is_empty() {
            continue;
        }
        recs.sort_by(|a, b| a.omega_rad_s.total_cmp(&b.omega_rad_s));
        let panels = vec![
            Panel {
                title: "(a) Added mass".into(),
                x_label: OMEGA.into(),
                y_label: "added mass (t)".into(),
                series: pair(
                    &recs,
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
                    &recs,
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
                    &recs,
                    |c| magnitude(c.excitation_surge_n_m),
                    |c| magnitude(c.excitation_heave_n_m),
                    1e-3,
                ),
                y_from_zero: true,
                ..Panel::default()
            },
        ];
        let (suffix, note) = variant_tag(common, v);
        let fig = Figure {
            title: format!(
                "Fig. 3 — hydrodynamic coefficients of the sphere ({}){note}",
                common.name
            ),
            panels,
            cols: 3,
            panel_px: (620, 480),
        };
        figures.emit(&fig, &format!("fig03-hydro{suffix}.svg"))?;
    }
    Ok(())
}
