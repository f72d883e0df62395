//! Power matrices of a `sea_states` study: mean absorbed power (kW) over
//! the (Hs, T) grid (or the row of spectrum files) as a heatmap with each
//! cell's value written in it, the
//! annual energy in the panel title, the buoy beside its generic
//! counterpart on one colour scale. Cells whose design misses a limit are
//! hatched red, cells capped at the rated power outlined orange, with a
//! note under the matrix (and the unconstrained optimum's annual energy
//! where limits bind). Drawn through [`crate::figure::axes`] like every
//! other figure.

use spamd_model::sea::PeriodKind;

use super::record::{SeaBody, SeaOptimumFields};
use super::section::SeaStudy;
use super::summary::SeaSummary;
use super::summary::{Matrices, Matrix, SeaDigest};
use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{heatmap_panel_px, note_px, CellFlags, Figure, Heatmap, Panel};
use crate::figure::{inadmissible_label, slug, variant_bodies, Figures};

/// Most spectrum files drawn as one row of the power matrix (more would
/// be a strip too long to read; results.csv has them all).
const MAX_FILE_COLUMNS: usize = 60;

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

/// The cells of one buoy (the variant's own or its generic counterpart)
/// by (row, column).
type Cells<'a> = Vec<(usize, usize, &'a SeaOptimumFields)>;

/// The flags of a matrix: capped where the mean power reaches `rated`,
/// inadmissible where the cell's setting misses a limit.
fn flags(d: &SeaDigest, m: &Matrix, cells: &Cells<'_>) -> Vec<Vec<CellFlags>> {
    let mut out: Vec<Vec<CellFlags>> = m
        .iter()
        .map(|row| {
            row.iter()
                .map(|c| CellFlags {
                    capped: matches!((c, d.rated_power_w), (Some(p), Some(r)) if *p >= r),
                    inadmissible: false,
                })
                .collect()
        })
        .collect();
    for &(i, j, o) in cells {
        if let Some(f) = out.get_mut(i).and_then(|row| row.get_mut(j)) {
            f.inadmissible = !o.admissible;
        }
    }
    out
}

/// The note under a matrix: what its hatched and outlined cells mean, and
/// how many cells the limits bind with the unconstrained optimum's annual
/// energy (the unconstrained power in those cells).
fn note(sea: &SeaStudy, d: &SeaDigest, flags: &[Vec<CellFlags>], cells: &Cells<'_>) -> String {
    let mut lines = Vec::new();
    let bad: Vec<_> = cells
        .iter()
        .filter(|c| !c.2.admissible)
        .flat_map(|c| c.2.violated.iter())
        .collect();
    if cells.iter().any(|c| !c.2.admissible) {
        lines.push(format!("red hatch: {}", inadmissible_label(bad)));
    }
    if flags.iter().flatten().any(|f| f.capped) {
        let rated = d.rated_power_w.unwrap_or(f64::NAN) / 1e3;
        lines.push(format!(
            "orange outline: capped at the rated power ({rated:.0} kW)"
        ));
    }
    let bound: Vec<_> = cells
        .iter()
        .filter(|c| c.2.unconstrained_power_w.is_some())
        .collect();
    if !bound.is_empty() {
        let mut line = format!(
            "{} of {} sea states held to the limits",
            bound.len(),
            cells.len()
        );
        if let Some(diagram) = &sea.diagram {
            let mut m: Matrix = vec![vec![None; sea.columns()]; sea.rows()];
            for &(i, j, o) in cells {
                if let Some(c) = m.get_mut(i).and_then(|row| row.get_mut(j)) {
                    *c = Some(o.unconstrained_power_w.unwrap_or(o.power_w));
                }
            }
            let e = spamd_model::sea::annual_energy(&m, diagram, sea.rated_power_w);
            line.push_str(&format!(
                " (unconstrained optimum: {:.0} MWh/yr)",
                e.annual_energy_mwh
            ));
        }
        lines.push(line);
    }
    lines.join("\n")
}

/// The figure of one variant: its power matrix and the generic one, with
/// the cells of `bodies` (the variant's records) flagged.
fn figure(sea: &SeaStudy, v: &VariantSummary<SeaDigest>, bodies: &[&SeaBody]) -> Figure {
    let d = &v.digest;
    let buoy = &v.header.buoy;
    let own: Cells<'_> = bodies
        .iter()
        .map(|b| (b.cell.row, b.cell.column, &b.optimum))
        .collect();
    let mut matrices = vec![(buoy.as_str(), &d.matrices, own)];
    if let Some(g) = &d.generic {
        let cells: Cells<'_> = bodies
            .iter()
            .filter_map(|b| Some((b.cell.row, b.cell.column, b.generic.as_ref()?)))
            .collect();
        matrices.push(("generic", g, cells));
    }
    let top = largest(matrices.iter().map(|(_, m, _)| &m.power_matrix_w))
        .map(|w| w / 1e3)
        .filter(|kw| *kw > 0.0)
        .unwrap_or(1.0);
    // A grid's axes are Tp (or Te) and Hs; spectrum files are one row of
    // sea states, each column labelled by its file.
    let (x_label, y_label, x_ticks, y_ticks) = if d.spectra.is_empty() {
        (
            match d.period {
                PeriodKind::Peak => "peak period Tp (s)",
                PeriodKind::Energy => "energy period Te (s)",
            },
            "significant wave height Hs (m)",
            d.periods_s.iter().map(|&t| short(t)).collect::<Vec<_>>(),
            d.hs_m.iter().map(|&h| short(h)).collect::<Vec<_>>(),
        )
    } else {
        (
            "sea state (spectrum file)",
            "",
            d.spectra.clone(),
            vec![String::new()],
        )
    };
    let notes: Vec<(Vec<Vec<CellFlags>>, String)> = matrices
        .iter()
        .map(|(_, m, cells)| {
            let flags = flags(d, &m.power_matrix_w, cells);
            let note = note(sea, d, &flags, cells);
            (flags, note)
        })
        .collect();
    // Notes of as many lines side by side, so that the matrices align.
    let lines = notes.iter().map(|n| n.1.lines().count()).max().unwrap_or(0);
    let panels = matrices
        .iter()
        .zip(notes)
        .zip('a'..)
        .map(|(((who, m, _), (flags, mut note)), letter)| {
            let mut have = note.lines().count();
            while have < lines {
                note.push_str(if note.is_empty() { " " } else { "\n " });
                have += 1;
            }
            Panel {
                title: panel_title(letter, who, m),
                x_label: x_label.into(),
                y_label: y_label.into(),
                heatmap: Some(Heatmap {
                    x_ticks: x_ticks.clone(),
                    y_ticks: y_ticks.clone(),
                    values: kilowatts(&m.power_matrix_w),
                    range: Some((0.0, top)),
                    decimals: cell_decimals(top),
                    bar_label: "mean power (kW)".into(),
                    flags,
                    note,
                }),
                ..Panel::default()
            }
        })
        .collect::<Vec<_>>();
    let notes = panels
        .iter()
        .filter_map(|p| p.heatmap.as_ref())
        .map(|h| note_px(&h.note))
        .max()
        .unwrap_or(0);
    // Room for the longest note line (about 8.2 px a character).
    let note_w = panels
        .iter()
        .filter_map(|p| p.heatmap.as_ref())
        .flat_map(|h| h.note.lines())
        .map(|l| (l.chars().count() as f64 * 8.2) as u32 + 40)
        .max()
        .unwrap_or(0);
    let (w, h) = heatmap_panel_px(x_ticks.len(), y_ticks.len(), CELL_PX);
    let mut title = format!("Power matrix — mean absorbed power per sea state (kW), {buoy}");
    for (name, x) in &v.header.parameters {
        title.push_str(&format!(", {name} = {x}"));
    }
    if let Some(r) = d.annual_energy_ratio_vs_generic {
        title.push_str(&format!("; annual energy {r:.2} × generic"));
    }
    // Room for the figure title (about 11.6 px a character), which names
    // the design's parameters and was cut off on narrow matrices.
    let cols = panels.len().max(1) as u32;
    let title_w = ((title.chars().count() as f64 * 11.6) as u32 + 40).div_ceil(cols);
    Figure {
        note: String::new(),
        title,
        cols: panels.len(),
        panels,
        panel_px: (
            w.max(MIN_PANEL_PX.0).max(note_w).max(title_w),
            h.max(MIN_PANEL_PX.1) + notes,
        ),
    }
}

/// Renders `power-matrix-v{v}-{buoy}.svg` for every variant of `summary`
/// with a non-empty (Hs, T) grid or spectrum files, its cells flagged from
/// `records`.
pub(crate) fn render(
    sea: &SeaStudy,
    records: &[Record<SeaBody>],
    summary: &SeaSummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for v in &summary.variants {
        let grid = !v.digest.hs_m.is_empty() && !v.digest.periods_s.is_empty();
        let files = !v.digest.spectra.is_empty() && v.digest.spectra.len() <= MAX_FILE_COLUMNS;
        if !grid && !files {
            continue;
        }
        let name = format!(
            "power-matrix-v{}-{}.svg",
            v.header.variant,
            slug(&v.header.buoy)
        );
        let bodies = variant_bodies(records, v.header.variant);
        figures.emit(&figure(sea, v, &bodies), &name)?;
    }
    Ok(())
}
