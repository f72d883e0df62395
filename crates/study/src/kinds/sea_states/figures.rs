//! Power matrices of a `sea_states` study: mean absorbed power (kW) over
//! the (Hs, T) grid as a heatmap with each cell's value written in it, the
//! annual energy in the panel title, the buoy beside its generic
//! counterpart on one colour scale. Drawn through [`crate::figure::axes`]
//! like every other figure.

use spamd_model::sea::PeriodKind;

use super::section::SeaStudy;
use super::summary::SeaSummary;
use super::summary::{Matrices, Matrix, SeaDigest};
use crate::engine::summary::VariantSummary;
use crate::error::StudyError;
use crate::figure::axes::{heatmap_panel_px, Figure, Heatmap, Panel};
use crate::figure::{slug, Figures};

/// Smallest heatmap cell, px (room for a four-digit value).
const CELL_PX: (u32, u32) = (66, 50);
/// Smallest panel, px.
const MIN_PANEL_PX: (u32, u32) = (600, 480);

/// The matrix in kW.
fn kilowatts(m: &Matrix) -> Matrix {
    m.iter()
        .map(|row| row.iter().map(|c| c.map(|w| w / 1e3)).collect())
        .collect()
}

/// The largest finite cell of the matrices.
fn largest<'a>(ms: impl Iterator<Item = &'a Matrix>) -> Option<f64> {
    ms.flat_map(|m| m.iter().flatten().flatten().copied())
        .filter(|v| v.is_finite())
        .reduce(f64::max)
}

/// Decimals that show about three significant digits of the largest cell.
fn cell_decimals(top: f64) -> usize {
    if top >= 10.0 {
        0
    } else if top >= 1.0 {
        1
    } else {
        2
    }
}

/// A number without trailing zeros, for the axis labels ("0.5", "12").
fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The panel title: who, then the annual energy and capacity factor.
fn panel_title(letter: char, who: &str, m: &Matrices) -> String {
    match m.annual {
        Some(a) => {
            let mut t = format!("({letter}) {who}: {:.0} MWh/yr", a.annual_energy_mwh);
            if let Some(cf) = a.capacity_factor {
                t.push_str(&format!(", capacity factor {cf:.2}"));
            }
            t
        }
        None => format!("({letter}) {who}"),
    }
}

/// The figure of one variant: its power matrix and the generic one.
fn figure(v: &VariantSummary<SeaDigest>) -> Figure {
    let d = &v.digest;
    let buoy = &v.header.buoy;
    let mut matrices = vec![(buoy.as_str(), &d.matrices)];
    if let Some(g) = &d.generic {
        matrices.push(("generic", g));
    }
    let top = largest(matrices.iter().map(|(_, m)| &m.power_matrix_w))
        .map(|w| w / 1e3)
        .filter(|kw| *kw > 0.0)
        .unwrap_or(1.0);
    let x_label = match d.period {
        PeriodKind::Peak => "peak period Tp (s)",
        PeriodKind::Energy => "energy period Te (s)",
    };
    let panels = matrices
        .iter()
        .zip('a'..)
        .map(|((who, m), letter)| Panel {
            title: panel_title(letter, who, m),
            x_label: x_label.into(),
            y_label: "significant wave height Hs (m)".into(),
            heatmap: Some(Heatmap {
                x_ticks: d.periods_s.iter().map(|&t| short(t)).collect(),
                y_ticks: d.hs_m.iter().map(|&h| short(h)).collect(),
                values: kilowatts(&m.power_matrix_w),
                range: Some((0.0, top)),
                decimals: cell_decimals(top),
                bar_label: "mean power (kW)".into(),
            }),
            ..Panel::default()
        })
        .collect::<Vec<_>>();
    let (w, h) = heatmap_panel_px(d.periods_s.len(), d.hs_m.len(), CELL_PX);
    let mut title = format!("Power matrix — mean absorbed power per sea state (kW), {buoy}");
    for (name, x) in &v.header.parameters {
        title.push_str(&format!(", {name} = {x}"));
    }
    if let Some(r) = d.annual_energy_ratio_vs_generic {
        title.push_str(&format!("; annual energy {r:.2} × generic"));
    }
    Figure {
        title,
        cols: panels.len(),
        panels,
        panel_px: (w.max(MIN_PANEL_PX.0), h.max(MIN_PANEL_PX.1)),
    }
}

/// Renders `power-matrix-v{v}-{buoy}.svg` for every variant of `summary`
/// with a non-empty (Hs, T) grid.
pub(crate) fn render(
    _sea: &SeaStudy,
    summary: &SeaSummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for v in &summary.variants {
        if v.digest.hs_m.is_empty() || v.digest.periods_s.is_empty() {
            continue;
        }
        let name = format!(
            "power-matrix-v{}-{}.svg",
            v.header.variant,
            slug(&v.header.buoy)
        );
        figures.emit(&figure(v), &name)?;
    }
    Ok(())
}
