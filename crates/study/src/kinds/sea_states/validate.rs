//! Validation of the `sea_states` section.

use spamd_model::sea::ScatterDiagram;
use spamd_model::sea::{
    FrequencyGrid, Normalisation, PeriodKind, QuadratureGrid, SeaDragModel, SeaDragSettings,
    SpectralQuadrature, Spectrum, SpectrumShape,
};

use super::section::{SeaQuadrature, SeaStudy};
use super::wire::{
    OccurrenceUnitWire, PeriodWire, QuadratureWire, SeaDragWire, SeaStatesWire, SpectrumWire,
    MAX_OCCURRENCE,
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
    let shape = match s.spectrum {
        SpectrumWire::PiersonMoskowitz => SpectrumShape::PiersonMoskowitz,
        SpectrumWire::Jonswap => {
            let g = s.gamma;
            if !(g.is_finite() && (1.0..=1e4).contains(&g)) {
                cx.report(cx.err(&path.key("gamma"), g, "must be finite and in [1, 1e4]"));
            }
            SpectrumShape::Jonswap { gamma: g }
        }
    };
    let positive = |key: &str, v: &ValuesWire| {
        let at = path.key(key);
        let all = cx.ok(values(cx, &at, v)).unwrap_or_default();
        for (i, &x) in all.iter().enumerate() {
            cx.ok(cx.positive(&element(&at, v, i), x));
        }
        all
    };
    let grid_mark = cx.mark();
    let hs_m = positive("hs_m", &s.hs_m);
    let periods_s = positive("periods_s", &s.periods_s);
    // The occurrence table is checked against a valid grid only.
    let grid_ok = cx.mark() == grid_mark;
    if hs_m.len() * periods_s.len() > 100_000 {
        return Err(cx.err(
            &path,
            hs_m.len() * periods_s.len(),
            "the (Hs, T) grid must have <= 100000 sea states",
        ));
    }
    let diagram = match &s.occurrence {
        None => None,
        Some(_) if !grid_ok => None,
        Some(o) => {
            let opath = path.key("occurrence").key("table");
            if o.table.len() != hs_m.len() {
                return Err(cx.err(
                    &opath,
                    format!("{} rows", o.table.len()),
                    format!("needs one row per Hs ({} rows)", hs_m.len()),
                ));
            }
            for (i, row) in o.table.iter().enumerate() {
                if row.len() != periods_s.len() {
                    return Err(cx.err(
                        &opath.index(i),
                        format!("{} columns", row.len()),
                        format!("needs one column per period ({})", periods_s.len()),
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
            Some(
                ScatterDiagram::new(hs_m.clone(), periods_s.clone(), &o.table)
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
        shape,
        period: match s.period {
            PeriodWire::Peak => PeriodKind::Peak,
            PeriodWire::Energy => PeriodKind::Energy,
        },
        hs_m,
        periods_s,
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
        let (i, j) = study.cell(k);
        let at = element(&path.key("periods_s"), &s.periods_s, j);
        let checked = match &study.quadrature {
            SeaQuadrature::Bins(_) => study.binned(k).map(|r| r.map(Some)),
            SeaQuadrature::Converged(q) => Some(study.spectrum(k).and_then(|p| {
                QuadratureGrid::initial(&Spectrum::Parametric(p), q, hydro_range_rad_s)
                    .map(|_| None)
            })),
        };
        match checked.unwrap_or(Ok(None)) {
            Err(e) => {
                return Err(cx.err(
                    &at,
                    study.periods_s[j],
                    format!(
                        "sea state Hs = {} m, T = {} s cannot be discretised: {e}",
                        study.hs_m[i], study.periods_s[j]
                    ),
                ))
            }
            Ok(None) => {}
            Ok(Some(d)) => {
                let ratio = d.raw_variance_m2 / d.spectrum_variance_m2;
                if ratio < MIN_VARIANCE_RATIO {
                    return Err(cx.err(
                        &at,
                        study.periods_s[j],
                        format!(
                            "the component frequencies capture {ratio:.3} of the variance of sea state Hs = {} m, T = {} s; it must capture >= {MIN_VARIANCE_RATIO}: widen frequencies",
                            study.hs_m[i], study.periods_s[j]
                        ),
                    ));
                }
            }
        }
    }
    Ok(study)
}
