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
pub(crate) mod continuity;
pub(crate) mod sink;

#[cfg(test)]
mod tests;

use std::path::Path;

use crate::engine::output::RESULTS_JSONL;
use crate::engine::Record;
use crate::error::StudyError;
use crate::kinds::kind::Kind;
use crate::study::common::Common;

pub use axes::FigureFormat;
pub(crate) use sink::Figures;
pub use sink::Rendered;

/// Sub-folder of a run folder that receives the figures.
pub const FIGURES_DIR: &str = "figures";

fn plot_input(dir: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Output {
        dir: dir.to_path_buf(),
        message: message.into(),
    }
}

/// Draws the figures of `kind` from the records of the complete run in
/// `dir` into `dir/figures/`, in `format`.
pub(crate) fn render<K: Kind>(
    kind: &K,
    common: &Common,
    dir: &Path,
    format: FigureFormat,
) -> Result<Vec<Rendered>, StudyError> {
    if !dir.join(RESULTS_JSONL).exists() {
        return Err(plot_input(dir, format!("{RESULTS_JSONL} is missing")));
    }
    let input = crate::engine::for_figures(kind, common, dir)?;
    let out = dir.join(FIGURES_DIR);
    std::fs::create_dir_all(&out).map_err(|e| StudyError::io(&out, e))?;
    let mut figures = Figures::new(out);
    kind.figures(common, &input.records, &input.summary, &mut figures)?;
    figures.finish(format)
}

/// A file-name suffix and a title note for variant `v` when a study has
/// several (buoys or design points); empty for a single variant.
pub(crate) fn variant_tag(common: &Common, v: usize) -> (String, String) {
    let Some(var) = common.variant(v).filter(|_| common.variant_count() > 1) else {
        return (String::new(), String::new());
    };
    let mut note = var.buoy_name.clone();
    for (n, x) in &var.parameters {
        note.push_str(&format!(", {n} = {x}"));
    }
    (
        format!("-v{v}-{}", slug(&var.buoy_name)),
        format!(" [{note}]"),
    )
}

/// The records of each variant, in plan order (every variant listed, also
/// those without records).
pub(crate) fn by_variant<'r, B>(
    common: &'r Common,
    records: &'r [Record<B>],
) -> Vec<(&'r crate::study::common::Variant, Vec<&'r Record<B>>)> {
    let mut groups: Vec<Vec<&Record<B>>> = vec![Vec::new(); common.variants.len()];
    for r in records {
        let at = common
            .variants
            .binary_search_by_key(&r.header.variant, |v| v.index);
        if let Some(g) = at.ok().and_then(|i| groups.get_mut(i)) {
            g.push(r);
        }
    }
    common.variants.iter().zip(groups).collect()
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

/// A file-name-safe rendering of a label, at most 48 characters (file
/// systems allow 255 bytes a name; the figure's prefix and suffix need room).
pub(crate) fn slug(s: &str) -> String {
    s.chars()
        .take(48)
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect()
}

/// The legend text of inadmissible designs, naming the limits they miss
/// in first-seen order: "inadmissible (violates heave, submerged)", or
/// "inadmissible (violates limits)" when none is named.
pub(crate) fn inadmissible_label<'a>(
    violated: impl IntoIterator<Item = &'a spamd_model::LimitName>,
) -> String {
    let mut names: Vec<&str> = Vec::new();
    for n in violated {
        if !names.contains(&n.as_str()) {
            names.push(n.as_str());
        }
    }
    if names.is_empty() {
        "inadmissible (violates limits)".into()
    } else {
        format!("inadmissible (violates {})", names.join(", "))
    }
}

/// True if the power of `buoy` cannot depend on its tether length
/// ([`spamd_model::Buoy::power_independent_of_tether`]): its optimal L is
/// then wherever the optimiser stopped, and every curve that depends on
/// that L (L itself, surge, pitch) is noise; figures leave those curves out.
pub(crate) fn power_independent_of_tether(buoy: &spamd_model::Buoy) -> bool {
    buoy.power_independent_of_tether()
}

/// The figure note of a generic buoy whose power does not depend on L.
pub(crate) const GENERIC_L_FREE: &str =
    "generic buoy: power independent of L (heave decoupled), so its L, surge and pitch are arbitrary and not drawn";

/// The legend text of the unconstrained comparison lines.
pub(crate) const UNCONSTRAINED: &str = "unconstrained (violates limits)";
