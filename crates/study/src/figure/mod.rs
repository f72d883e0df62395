//! Figures of a finished run, as SVG files in `DIR/figures/`, after the
//! figures of Meng et al. (2018):
//!
//! | study kind | figures |
//! | --- | --- |
//! | `hydro` | Fig. 3: added mass, radiation damping, excitation vs omega |
//! | `tether_sweep` | Figs. 10 (SPAMD) and 8 (generic): modes, mode shapes, modal PTO velocities, RCW vs L/r |
//! | `frequency_sweep` | Figs. 12 (modal analysis), 16 (power split, velocities), 17 (optimal K, B), 18 (motion amplitudes), with the operating regimes shaded; trajectories (Figs. 9, 11, 13-15) when the records hold them |
//! | `design_sweep` | the per-design summary (band-mean RCW and q vs the first parameter), RCW vs omega per design, and the frequency-sweep figures of each design |
//! | `evaluate` | none |
//!
//! Text is laid out with DejaVu Sans, embedded in the binary from the
//! `dejavu` crate (Bitstream Vera licence), so rendering needs no system
//! fonts; the SVG names the generic family `sans-serif`, which any viewer
//! has.

mod axes;
mod data;
mod design;
mod frequency;
mod hydro;
mod sea;
mod tether;
mod trajectory;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::error::StudyError;
use crate::wire::StudyKind;

/// Sub-folder of a run folder that receives the figures.
pub const FIGURES_DIR: &str = "figures";

/// One written figure and the number of data series drawn on it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendered {
    /// The SVG file.
    pub path: PathBuf,
    /// Data series drawn (lines, marker sets), over all panels.
    pub series: usize,
}

/// Registers the embedded font with plotters once.
pub(crate) fn ensure_font() -> Result<(), StudyError> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        plotters::style::register_font(
            axes::FONT,
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        )
        .map_err(|_| "the embedded DejaVu Sans font did not load".to_string())
    })
    .clone()
    .map_err(StudyError::Plot)
}

/// Renders the figures of the complete run in `dir` into `dir/figures/`
/// and returns their paths. A missing, foreign or incomplete folder is a
/// [`StudyError::Output`]; a figure that cannot be drawn is a
/// [`StudyError::Plot`].
pub fn render(dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    Ok(render_detailed(dir)?.into_iter().map(|r| r.path).collect())
}

/// As [`render`], with the number of series drawn on each figure.
pub fn render_detailed(dir: &Path) -> Result<Vec<Rendered>, StudyError> {
    let run = data::Run::load(dir)?;
    let out = dir.join(FIGURES_DIR);
    std::fs::create_dir_all(&out).map_err(|e| StudyError::io(&out, e))?;
    let mut figures = Vec::new();
    match run.kind() {
        StudyKind::Hydro => hydro::render(&run, &out, &mut figures)?,
        StudyKind::TetherSweep => tether::render(&run, &out, &mut figures)?,
        StudyKind::FrequencySweep => {
            frequency::render(&run, &out, &mut figures)?;
            trajectory::render(&run, &out, &mut figures)?;
        }
        StudyKind::DesignSweep => {
            design::render(&run, &out, &mut figures)?;
            frequency::render(&run, &out, &mut figures)?;
            trajectory::render(&run, &out, &mut figures)?;
        }
        StudyKind::TimeDomainCheck => {
            for path in crate::time_domain_plot::render_time_domain_check(dir)? {
                // One figure per (variant, frequency, design): ratios of
                // power and of four amplitudes.
                figures.push(Rendered { path, series: 5 });
            }
        }
        StudyKind::SeaStates => sea::render(&run, &out, &mut figures)?,
        StudyKind::Evaluate => {}
    }
    Ok(figures)
}

/// Saves `fig` as `out/name` and records it.
fn emit(
    fig: &axes::Figure,
    out: &Path,
    name: &str,
    figures: &mut Vec<Rendered>,
) -> Result<(), StudyError> {
    let path = out.join(name);
    let series = axes::save(fig, &path)?;
    figures.push(Rendered { path, series });
    Ok(())
}

/// A file-name suffix and a title note for variant `v` when a study has
/// several (buoys or design points); empty for a single variant.
fn variant_tag(run: &data::Run, v: usize) -> (String, String) {
    if run.study.variants.len() <= 1 {
        return (String::new(), String::new());
    }
    let var = &run.study.variants[v];
    let mut note = var.buoy_name.clone();
    for (n, x) in &var.parameters {
        note.push_str(&format!(", {n} = {x}"));
    }
    (
        format!("-v{v}-{}", data::slug(&var.buoy_name)),
        format!(" [{note}]"),
    )
}
