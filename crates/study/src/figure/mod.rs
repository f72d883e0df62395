//! The figure code every kind draws with: panels, series, bands and the
//! one style of every figure ([`axes`]), the font, and the output folder.
//! Each kind's figures live in its folder (`kinds/<kind>/figures.rs`) and
//! draw typed records through this module; [`render`] loads a complete
//! run folder and hands its records to the kind.
//!
//! Text is laid out with DejaVu Sans, embedded in the binary from the
//! `dejavu` crate (Bitstream Vera licence), so rendering needs no system
//! fonts; the SVG names the generic family `sans-serif`, which any viewer
//! has.

pub(crate) mod axes;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::engine::output::{load_records, read_manifest, RunState, RESULTS_JSONL, STUDY_COPY};
use crate::engine::Record;
use crate::error::StudyError;
use crate::kinds::Kind;
use crate::study::{parse_study, Common, Study};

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

/// The figures of one run being drawn: the output folder and what was
/// written.
pub(crate) struct Figures {
    out: PathBuf,
    rendered: Vec<Rendered>,
}

impl Figures {
    /// Saves `fig` as `name` in the figures folder and records it.
    pub fn emit(&mut self, fig: &axes::Figure, name: &str) -> Result<(), StudyError> {
        let path = self.out.join(name);
        let series = axes::save(fig, &path)?;
        self.rendered.push(Rendered { path, series });
        Ok(())
    }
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

fn plot_input(dir: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Output {
        dir: dir.to_path_buf(),
        message: message.into(),
    }
}

/// The study of the complete run in `dir`.
pub(crate) fn load_study(dir: &Path) -> Result<Study, StudyError> {
    if !dir.is_dir() {
        return Err(plot_input(dir, "no such run folder"));
    }
    let manifest = read_manifest(dir)?.ok_or_else(|| {
        plot_input(
            dir,
            "not a spamd run folder (no manifest.json); run a study with `spamd run` first",
        )
    })?;
    manifest.check_record_version(dir)?;
    if manifest.state != RunState::Complete {
        return Err(plot_input(
            dir,
            format!(
                "the run is {}, not complete: finish it with `spamd run STUDY --out {} --resume` (or merge its shards) before plotting",
                manifest.state.name(),
                dir.display()
            ),
        ));
    }
    let study_path = dir.join(STUDY_COPY);
    let text = std::fs::read_to_string(&study_path).map_err(|e| StudyError::io(&study_path, e))?;
    parse_study(&text, &study_path.display().to_string())
}

/// Draws the figures of `kind` from the records of the complete run in
/// `dir` into `dir/figures/`.
pub(crate) fn render<K: Kind>(
    kind: &K,
    common: &Common,
    dir: &Path,
) -> Result<Vec<Rendered>, StudyError> {
    if !dir.join(RESULTS_JSONL).exists() {
        return Err(plot_input(dir, format!("{RESULTS_JSONL} is missing")));
    }
    let records: Vec<Record<K::Body>> = load_records(dir)?;
    let summary = kind.summarise(common, &records);
    let out = dir.join(FIGURES_DIR);
    std::fs::create_dir_all(&out).map_err(|e| StudyError::io(&out, e))?;
    let mut figures = Figures {
        out,
        rendered: Vec::new(),
    };
    kind.figures(common, &records, &summary, &mut figures)?;
    Ok(figures.rendered)
}

/// A file-name suffix and a title note for variant `v` when a study has
/// several (buoys or design points); empty for a single variant.
pub(crate) fn variant_tag(common: &Common, v: usize) -> (String, String) {
    if common.variants.len() <= 1 {
        return (String::new(), String::new());
    }
    let var = &common.variants[v];
    let mut note = var.buoy_name.clone();
    for (n, x) in &var.parameters {
        note.push_str(&format!(", {n} = {x}"));
    }
    (
        format!("-v{v}-{}", slug(&var.buoy_name)),
        format!(" [{note}]"),
    )
}

/// The successful bodies of variant `v`'s records, in record order.
pub(crate) fn variant_bodies<B>(records: &[Record<B>], v: usize) -> Vec<&B> {
    records
        .iter()
        .filter(|r| r.header.variant == v)
        .filter_map(|r| r.body())
        .collect()
}

/// `(x(item), y(item))` for each item.
pub(crate) fn xy<T>(items: &[&T], x: impl Fn(&T) -> f64, y: impl Fn(&T) -> f64) -> Vec<(f64, f64)> {
    items.iter().map(|r| (x(r), y(r))).collect()
}

/// True if any point is finite.
pub(crate) fn has_data(points: &[(f64, f64)]) -> bool {
    points.iter().any(|p| p.0.is_finite() && p.1.is_finite())
}

/// A file-name-safe rendering of a number, e.g. 0.48 -> "0.48".
pub(crate) fn tag(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "m")
}

/// A file-name-safe rendering of a label.
pub(crate) fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect()
}
