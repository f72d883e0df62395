//! Validation of the `sea_states` section.

use spamd_model::sea::ScatterDiagram;
use spamd_model::sea::{
    FrequencyGrid, Normalisation, PeriodKind, QuadratureGrid, SeaDragModel, SeaDragSettings,
    SpectralQuadrature, SpectrumShape,
};

use super::section::{SeaQuadrature, SeaSet, SeaStudy, SpectrumFile};
use super::spectrum_file::read_spectrum;
use super::wire::{
    OccurrenceUnitWire, PeriodWire, QuadratureWire, SeaDragWire, SeaStatesWire, SpectrumWire,
    DEFAULT_GAMMA, MAX_OCCURRENCE,
};
use crate::error::{JsonPath, StudyError};
use crate::file::ValuesWire;
use crate::study::{root, values, Ctx};

/// Least fraction of each sea state's variance the component grid must
/// capture (before any normalisation).
pub(crate) const MIN_VARIANCE_RATIO: f64 = 0.5;

/// The path of element `i` of a list (the range itself for a range).
fn element(path: &JsonPath, v: &ValuesWire, i: usize) -> JsonPath {
    match v {
        ValuesWire::List(_) => path.key("list").index(i),
        ValuesWire::Range(_) => path.key("range"),
    }
}

/// Whether a `sea_states` section uses the study's `frequencies` (`None`)
/// or says why not (for [`crate::study::Layout::without_frequencies`]).
pub(crate) fn frequencies_unused(s: &SeaStatesWire) -> Option<&'static str> {
    match s.quadrature {
        QuadratureWire::Converged { .. } => Some(
            "sea states converge their spectral integrals by quadrature (sea_states.quadrature); \
             for components at the study's frequencies set \"quadrature\": {\"kind\": \"study_frequencies\"}",
        ),
        QuadratureWire::StudyFrequencies => None,
    }
}

/// The schema rule of a kind whose objective may be a site's annual
/// energy: when `site_objective` (a JSON Schema condition) holds, a
/// `sea_states` section with an occurrence table is required (and the
/// frequencies as its quadrature needs them); otherwise frequencies are
/// required and `sea_states` is refused.
pub(crate) fn site_objective_rule(site_objective: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "if": site_objective,
        "then": {
            "required": ["sea_states"],
            "properties": { "sea_states": { "required": ["occurrence"] } },
            "allOf": [frequencies_rule()],
        },
        "else": {
            "required": ["frequencies"],
            "properties": { "sea_states": false },
        },
    })
}

/// The schema's form of [`frequencies_unused`]: a file whose `sea_states`
/// take the study frequencies as components needs `frequencies`, any other
/// must leave them out.
pub(crate) fn frequencies_rule() -> serde_json::Value {
    serde_json::json!({
        "if": {
            "required": ["sea_states"],
            "properties": { "sea_states": {
                "required": ["quadrature"],
                "properties": { "quadrature": {
                    "required": ["kind"],
                    "properties": { "kind": { "const": "study_frequencies" } },
                } },
            } },
        },
        "then": { "required": ["frequencies"] },
        "else": { "properties": { "frequencies": false } },
    })
}

/// How far an occurrence table's sum may be from its unit's whole (one
/// year, 100 %, 1) before a warning.
const OCCURRENCE_SUM_TOL: f64 = 0.01;

/// What the normalisation of an occurrence table did, when its sum is more
/// than 1 % from a whole year (hours), 100 % or 1.
fn occurrence_note(unit: OccurrenceUnitWire, table: &[Vec<f64>]) -> Option<String> {
    let total: f64 = table.iter().flatten().sum();
    let (whole, what) = match unit {
        OccurrenceUnitWire::HoursPerYear => (spamd_model::sea::HOURS_PER_YEAR, "hours per year"),
        OccurrenceUnitWire::Percent => (100.0, "percent"),
        OccurrenceUnitWire::Probability => (1.0, "probability"),
    };
    let off = total / whole - 1.0;
    (off.abs() > OCCURRENCE_SUM_TOL).then(|| {
        format!(
            "sea_states.occurrence: the table ({what}) sums to {total} instead of {whole} \
             ({:+.1} %); it was normalised by its sum, so each cell's probability is its \
             entry / {total} and the annual energy counts a full year",
            100.0 * off
        )
    })
}

/// Most spectrum files a study may read.
const MAX_SPECTRUM_FILES: usize = 10_000;

/// The sea states of a `sea_states` section: its (Hs, T) grid or its
/// spectrum files (read and checked here), not both.
fn sea_set(cx: &Ctx, s: &SeaStatesWire) -> Result<SeaSet, StudyError> {
    let path = root().key("sea_states");
    let Some(files) = &s.spectrum_files else {
        let shape = match s.spectrum.unwrap_or_default() {
            SpectrumWire::PiersonMoskowitz => SpectrumShape::PiersonMoskowitz,
            SpectrumWire::Jonswap => {
                let g = s.gamma.unwrap_or(DEFAULT_GAMMA);
                if !(g.is_finite() && (1.0..=1e4).contains(&g)) {
                    cx.report(cx.err(&path.key("gamma"), g, "must be finite and in [1, 1e4]"));
                }
                SpectrumShape::Jonswap { gamma: g }
            }
        };
        let positive = |key: &str, v: &Option<ValuesWire>| {
            let at = path.key(key);
            let Some(v) = v else {
                cx.report(cx.err(
                    &path,
                    format!("no {key}"),
                    "sea states are an (Hs, T) grid (hs_m and periods_s) or a list of spectrum_files",
                ));
                return Vec::new();
            };
            let all = cx.ok(values(cx, &at, v)).unwrap_or_default();
            for (i, &x) in all.iter().enumerate() {
                cx.ok(cx.positive(&element(&at, v, i), x));
            }
            all
        };
        let hs_m = positive("hs_m", &s.hs_m);
        let periods_s = positive("periods_s", &s.periods_s);
        if hs_m.len() * periods_s.len() > 100_000 {
            return Err(cx.err(
                &path,
                hs_m.len() * periods_s.len(),
                "the (Hs, T) grid must have <= 100000 sea states",
            ));
        }
        return Ok(SeaSet::Grid {
            shape,
            period: match s.period.unwrap_or_default() {
                PeriodWire::Peak => PeriodKind::Peak,
                PeriodWire::Energy => PeriodKind::Energy,
            },
            hs_m,
            periods_s,
        });
    };
    let at = path.key("spectrum_files");
    for (key, given) in [
        ("hs_m", s.hs_m.is_some()),
        ("periods_s", s.periods_s.is_some()),
        ("spectrum", s.spectrum.is_some()),
        ("gamma", s.gamma.is_some()),
        ("period", s.period.is_some()),
    ] {
        if given {
            cx.report(cx.err(
                &path.key(key),
                key,
                "describes an (Hs, T) grid of parametric spectra: leave it out with spectrum_files, whose tables are the sea states",
            ));
        }
    }
    if files.is_empty() || files.len() > MAX_SPECTRUM_FILES {
        return Err(cx.err(
            &at,
            format!("{} files", files.len()),
            format!("needs 1 to {MAX_SPECTRUM_FILES} spectrum files"),
        ));
    }
    let mut names: std::collections::HashMap<String, usize> = Default::default();
    let read = files.iter().enumerate().map(|(i, f)| {
        let file_at = at.index(i).key("file");
        let name = f.name.clone().unwrap_or_else(|| {
            std::path::Path::new(&f.file)
                .file_stem()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| f.file.clone())
        });
        if name.trim().is_empty() {
            return Err(cx.err(
                &at.index(i).key("name"),
                format!("\"{name}\""),
                "labels the sea state in records and figures: must not be empty",
            ));
        }
        if let Some(first) = names.insert(name.clone(), i) {
            return Err(cx.err(
                &at.index(i),
                format!("\"{name}\""),
                format!("is also the label of spectrum_files[{first}]: each spectrum file needs a name of its own (set \"name\")"),
            ));
        }
        let bytes = cx.read_input(&file_at, &f.file)?;
        let shown = format!("\"{}\"", f.file);
        // Numbers are ASCII: a comment in another encoding does no harm,
        // a NUL byte means a binary (or UTF-16) file.
        if bytes.contains(&0) {
            return Err(cx.err(
                &file_at,
                &shown,
                "is not a text file (it holds NUL bytes: binary, compressed or UTF-16)",
            ));
        }
        let text = String::from_utf8_lossy(&bytes);
        let spectrum = read_spectrum(&text, f.frequency_unit, f.density_unit)
            .map_err(|e| cx.err(&file_at, &shown, e))?;
        Ok(SpectrumFile { name, spectrum })
    });
    // Every file's fault is reported; a set with one is not used.
    let mark = cx.mark();
    let files: Vec<SpectrumFile> = read.filter_map(|r| cx.ok(r)).collect();
    cx.since(mark)?;
    Ok(SeaSet::Files(files))
}

/// Validates a `sea_states` section; `require_occurrence` for objectives
/// that need the annual energy. `frequencies_rad_s` are the component
/// centres (study_frequencies quadrature only), `drag_tol` the drag
/// fixed-point tolerance and `hydro_range_rad_s` the coefficient source's
/// range.
pub(crate) fn sea_study(
    cx: &Ctx,
    s: &SeaStatesWire,
    require_occurrence: bool,
    frequencies_rad_s: &[f64],
    drag_tol: f64,
    hydro_range_rad_s: Option<(f64, f64)>,
) -> Result<SeaStudy, StudyError> {
    let path = root().key("sea_states");
    let mark = cx.mark();
    if require_occurrence && s.occurrence.is_none() {
        cx.report(cx.err(
            &path,
            "no occurrence",
            "an annual_energy objective needs sea_states.occurrence",
        ));
    }
    let grid_mark = cx.mark();
    let set = sea_set(cx, s)?;
    // The occurrence table is checked against a valid set only.
    let set_ok = cx.mark() == grid_mark;
    let (rows, columns, what) = match &set {
        SeaSet::Grid {
            hs_m, periods_s, ..
        } => (hs_m.len(), periods_s.len(), ("Hs", "period")),
        SeaSet::Files(files) => (
            1,
            files.len(),
            ("table (spectrum files are one row)", "spectrum file"),
        ),
    };
    let diagram = match &s.occurrence {
        None => None,
        Some(_) if !set_ok => None,
        Some(o) => {
            let opath = path.key("occurrence").key("table");
            if o.table.len() != rows {
                return Err(cx.err(
                    &opath,
                    format!("{} rows", o.table.len()),
                    match &set {
                        SeaSet::Grid { .. } => {
                            format!("needs one row per {} ({rows} rows)", what.0)
                        }
                        SeaSet::Files(_) => {
                            "spectrum files take a one-row table [[p_1, ..., p_n]]".into()
                        }
                    },
                ));
            }
            for (i, row) in o.table.iter().enumerate() {
                if row.len() != columns {
                    return Err(cx.err(
                        &opath.index(i),
                        format!("{} columns", row.len()),
                        format!("needs one column per {} ({columns})", what.1),
                    ));
                }
                for (j, &v) in row.iter().enumerate() {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(cx.err(&opath.index(i).index(j), v, "must be finite and >= 0"));
                    }
                    if v > MAX_OCCURRENCE {
                        return Err(cx.err(
                            &opath.index(i).index(j),
                            v,
                            format!("must be <= {MAX_OCCURRENCE:e} (hours in a year are 8766; probabilities and percents are smaller)"),
                        ));
                    }
                }
            }
            // The diagram's axes label its cells; a list of files has one
            // row, labelled by the files' largest Hs (records carry each
            // state's own).
            let (hs_m, periods_s) = match &set {
                SeaSet::Grid {
                    hs_m, periods_s, ..
                } => (hs_m.clone(), periods_s.clone()),
                SeaSet::Files(files) => (
                    vec![files.iter().map(|f| f.spectrum.hs_m()).fold(0.0, f64::max)],
                    files.iter().map(|f| f.spectrum.peak_period_s()).collect(),
                ),
            };
            Some(
                ScatterDiagram::new(hs_m, periods_s, &o.table)
                    .map_err(|e| cx.err(&opath, "table", format!("{e} (all entries are 0)")))?,
            )
        }
    };
    if let Some(r) = s.rated_power_w {
        cx.ok(cx.positive(&path.key("rated_power_w"), r));
    }
    let quadrature = match s.quadrature {
        QuadratureWire::Converged { rel_tol } => {
            let qpath = path.key("quadrature").key("rel_tol");
            if !(rel_tol.is_finite() && (1e-6..=0.1).contains(&rel_tol)) {
                cx.report(cx.err(&qpath, rel_tol, "must be in [1e-6, 0.1]"));
            }
            if s.normalise_variance {
                cx.report(cx.err(
                    &path.key("normalise_variance"),
                    true,
                    "has no effect with a converged quadrature (its variance is converged): leave it out",
                ));
            }
            SeaQuadrature::Converged(SpectralQuadrature {
                rel_tol,
                ..SpectralQuadrature::default()
            })
        }
        QuadratureWire::StudyFrequencies => SeaQuadrature::Bins(
            FrequencyGrid::from_centres(frequencies_rad_s).map_err(|e| {
                cx.err(
                    &root().key("frequencies"),
                    format!("{} values", frequencies_rad_s.len()),
                    format!(
                        "a study_frequencies quadrature takes its spectral components from frequencies: >= 2 strictly increasing values ({e})"
                    ),
                )
            })?,
        ),
    };
    cx.since(mark)?;
    let occurrence_note = s
        .occurrence
        .as_ref()
        .and_then(|o| occurrence_note(o.unit, &o.table));
    let study = SeaStudy {
        search: spamd_optimise::sea_state::SeaStateSettings::default(),
        set,
        diagram,
        rated_power_w: s.rated_power_w,
        normalisation: if s.normalise_variance {
            Normalisation::Variance
        } else {
            Normalisation::AsIs
        },
        drag: SeaDragSettings {
            model: match s.drag {
                SeaDragWire::Stochastic => SeaDragModel::Stochastic,
                SeaDragWire::Off => SeaDragModel::Off,
            },
            rel_tol: drag_tol,
            ..SeaDragSettings::default()
        },
        per_frequency_reference: s.per_frequency_reference,
        quadrature,
        occurrence_note,
        design: None,
    };
    for k in 0..study.count() {
        let (_, j) = study.cell(k);
        let at = match (&study.set, &s.periods_s) {
            (SeaSet::Grid { .. }, Some(p)) => element(&path.key("periods_s"), p, j),
            _ => path.key("spectrum_files").index(j).key("file"),
        };
        let value = match &study.set {
            SeaSet::Grid { periods_s, .. } => periods_s[j].to_string(),
            SeaSet::Files(files) => format!("\"{}\"", files[j].name),
        };
        let checked = match &study.quadrature {
            SeaQuadrature::Bins(_) => study.binned(k).map(|r| r.map(Some)),
            SeaQuadrature::Converged(q) => Some(
                study
                    .spectrum(k)
                    .and_then(|p| QuadratureGrid::initial(&p, q, hydro_range_rad_s).map(|_| None)),
            ),
        };
        match checked.unwrap_or(Ok(None)) {
            Err(e) => {
                return Err(cx.err(
                    &at,
                    value,
                    format!("{} cannot be discretised: {e}", study.describe(k)),
                ))
            }
            Ok(None) => {}
            Ok(Some(d)) => {
                let ratio = d.raw_variance_m2 / d.spectrum_variance_m2;
                if ratio < MIN_VARIANCE_RATIO {
                    return Err(cx.err(
                        &at,
                        value,
                        format!(
                            "the component frequencies capture {ratio:.3} of the variance of {}; it must capture >= {MIN_VARIANCE_RATIO}: widen frequencies",
                            study.describe(k)
                        ),
                    ));
                }
            }
        }
    }
    Ok(study)
}
