//! The inputs `evaluate` and `optimise` share, read from the wrappers'
//! keywords into the library's validated types: the buoy (a preset name or
//! a study's buoy object, checked by the study's rules), the multipole
//! source, the limits, and a regular wave or a sea state. Errors name the
//! Python keyword (the library's field names already carry units, so most
//! are the same word).

use pyo3::prelude::*;
use serde_json::{Map, Value};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::limits::SeaStatistic;
use spamd_model::sea::{FrequencyGrid, SeaDragModel, SpectrumShape};
use spamd_model::{
    Buoy, DepthFactor, DragModel, DragSettings, Environment, Limits, ModelError, WaveCase,
};
use spamd_optimise::passive::{Method, Problem};
use spamd_optimise::Tether;
use spamd_study::single::{
    buoy_label, check_omega, table_spectrum, DensityUnitWire, FrequencyUnitWire, LimitOptions,
    SeaCase,
};

use crate::convert::{from_python, Kwargs};
use crate::error::{model_error, spamd_error, spamd_error_text, study_error};

/// The Python keyword behind a library field.
pub fn rename(field: &str) -> String {
    match field {
        "max_pitch_rad" => "max_pitch_deg",
        "tether" => "tether_length_m",
        f if f.starts_with("tether.") => "tether_range_m",
        "statistic.duration_s" | "duration_s" => "exposure_s",
        "rel_tol" => "hydro_rel_tol",
        f if f.contains("gamma") => "gamma",
        other => other,
    }
    .to_string()
}

/// A regular wave or a sea state.
pub enum SeaOrWave {
    /// A regular wave of frequency `omega_rad_s`.
    Wave {
        /// Frequency, rad/s.
        omega_rad_s: f64,
        /// Amplitude, drag, depth factor.
        wave: WaveCase,
    },
    /// A sea state.
    Sea {
        /// Spectrum, statistic, quadrature, drag.
        sea: SeaCase,
        /// D(kh) of the incident power.
        depth_factor: DepthFactor,
    },
}

/// What `evaluate` and `optimise` share.
pub struct Common {
    /// The validated buoy.
    pub buoy: Buoy,
    /// Its label (the buoy object's `name`, else its preset).
    pub name: String,
    /// The multipole coefficients of its sphere.
    pub source: Multipole,
    /// The limits it is held to.
    pub limits: Limits,
    /// The wave.
    pub wave: SeaOrWave,
}

impl Common {
    /// Reads the buoy, hydro tolerance, limits and wave keywords.
    pub fn read(k: &mut Kwargs<'_>) -> PyResult<Self> {
        let py = k.py();
        let object = match k.any("buoy")? {
            None => Map::from_iter([("preset".to_string(), Value::from("spamd"))]),
            Some(b) => match from_python(&b, "buoy")? {
                Value::String(preset) => Map::from_iter([("preset".to_string(), Value::from(preset))]),
                Value::Object(map) => map,
                other => {
                    return Err(spamd_error_text(
                        py,
                        "buoy",
                        &other.to_string(),
                        "must be a preset name (\"spamd\", \"generic\") or a study's buoy object (dict)",
                    ))
                }
            },
        };
        let text = Value::Object(object.clone()).to_string();
        let buoy = spamd_study::parse_buoy(&text, "buoy", Environment::default())
            .map_err(|e| study_error(py, e, "buoy"))?;
        let name = buoy_label(&object);
        let settings = MultipoleSettings {
            rel_tol: k
                .f64("hydro_rel_tol")?
                .unwrap_or(MultipoleSettings::default().rel_tol),
            ..MultipoleSettings::default()
        };
        let source = Multipole::new(buoy.spec.geometry(), buoy.env, settings)
            .map_err(|e| model_error(py, e, &rename))?;
        let limits = read_limits(k, &buoy)?;
        let wave = read_wave(k)?;
        Ok(Self {
            buoy,
            name,
            source,
            limits,
            wave,
        })
    }
}

/// The limit keywords (SPEC 9): admissibility on unless
/// `admissibility=False`, engineering limits opt-in.
fn read_limits(k: &mut Kwargs<'_>, buoy: &Buoy) -> PyResult<Limits> {
    let py = k.py();
    let admissibility = k.bool("admissibility", true)?;
    let margins = [
        ("taut_margin_n", k.f64("taut_margin_n")?),
        ("surface_margin_m", k.f64("surface_margin_m")?),
        ("bed_margin_m", k.f64("bed_margin_m")?),
    ];
    if !admissibility {
        if let Some((key, Some(v))) = margins.iter().find(|(_, v)| v.is_some()) {
            return Err(spamd_error(
                py,
                key,
                *v,
                "is a margin of physical admissibility, which admissibility=False drops",
            ));
        }
    }
    let options = LimitOptions {
        admissibility,
        max_stroke_m: k.f64("max_stroke_m")?,
        max_surge_m: k.f64("max_surge_m")?,
        max_heave_m: k.f64("max_heave_m")?,
        max_pitch_rad: k.f64("max_pitch_deg")?.map(f64::to_radians),
        max_pto_force_n: k.f64("max_pto_force_n")?,
        taut_margin_n: margins[0].1,
        surface_margin_m: margins[1].1,
        bed_margin_m: margins[2].1,
    };
    options.limits(buoy).map_err(|e| match e {
        ModelError::InvalidInput {
            field: "max_pitch_rad",
            value,
            rule,
        } => spamd_error(py, "max_pitch_deg", value.to_degrees(), &rule),
        other => model_error(py, other, &rename),
    })
}

/// A choice among `names` (the wire names), or an error listing them.
fn choice(py: Python<'_>, key: &str, given: &str, names: &[(&str, usize)]) -> PyResult<usize> {
    let wanted = given.replace('-', "_").to_ascii_lowercase();
    names
        .iter()
        .find(|(n, _)| *n == wanted)
        .map(|(_, i)| *i)
        .ok_or_else(|| {
            let list: Vec<String> = names.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            spamd_error_text(
                py,
                key,
                given,
                &format!("must be one of {}", list.join(", ")),
            )
        })
}

/// The wave keywords: `omega_rad_s` (a regular wave) or `spectrum` with
/// `hs_m` and `tp_s` (a sea state), never both.
fn read_wave(k: &mut Kwargs<'_>) -> PyResult<SeaOrWave> {
    let py = k.py();
    let depth_factor = match k.str("depth_factor")? {
        None => DepthFactor::GroupVelocity,
        Some(d) => match choice(
            py,
            "depth_factor",
            &d,
            &[("group_velocity", 0), ("paper", 1)],
        )? {
            0 => DepthFactor::GroupVelocity,
            _ => DepthFactor::Paper,
        },
    };
    let drag = k.str("drag")?;
    let omega = k.f64("omega_rad_s")?;
    let amplitude = k.f64("wave_amplitude_m")?;
    let spectrum = k.str("spectrum")?;
    let hs = k.f64("hs_m")?;
    let tp = k.f64("tp_s")?;
    let gamma = k.f64("gamma")?;
    let exposure = k.f64("exposure_s")?;
    let significant = k.bool("significant", false)?;
    let quadrature = k.f64("quadrature_rel_tol")?;
    let Some(spectrum) = spectrum else {
        for (key, given) in [
            ("hs_m", hs),
            ("tp_s", tp),
            ("gamma", gamma),
            ("exposure_s", exposure),
            ("quadrature_rel_tol", quadrature),
        ] {
            if let Some(v) = given {
                return Err(spamd_error(
                    py,
                    key,
                    v,
                    "applies to a sea state only (give spectrum=...)",
                ));
            }
        }
        let omega_rad_s = check_omega(omega.unwrap_or(f64::NAN)).map_err(|e| {
            if omega.is_none() {
                spamd_error_text(py, "omega_rad_s", "None", "is required for a regular wave (or give spectrum=..., hs_m=..., tp_s=... for a sea state)")
            } else {
                model_error(py, e, &rename)
            }
        })?;
        let model = match drag.as_deref() {
            None => DragModel::Amplitude,
            Some(d) => match choice(
                py,
                "drag",
                d,
                &[("amplitude", 0), ("lorentz", 1), ("off", 2)],
            )? {
                0 => DragModel::Amplitude,
                1 => DragModel::Lorentz,
                _ => DragModel::Off,
            },
        };
        return Ok(SeaOrWave::Wave {
            omega_rad_s,
            wave: WaveCase {
                amplitude_m: amplitude.unwrap_or(0.1),
                drag: DragSettings::with_model(model),
                depth_factor,
            },
        });
    };
    if let Some(w) = omega {
        return Err(spamd_error(
            py,
            "omega_rad_s",
            w,
            "a regular wave's frequency: give either omega_rad_s or spectrum, not both",
        ));
    }
    if let Some(a) = amplitude {
        return Err(spamd_error(
            py,
            "wave_amplitude_m",
            a,
            "a regular wave's amplitude: a sea state has hs_m",
        ));
    }
    let table_frequency = k.f64s("spectrum_frequency")?;
    let table_density = k.f64s("spectrum_density")?;
    let frequency_unit = k.str("frequency_unit")?;
    let density_unit = k.str("density_unit")?;
    let kind = choice(
        py,
        "spectrum",
        &spectrum,
        &[("jonswap", 0), ("pierson_moskowitz", 1), ("table", 2)],
    )?;
    if kind != 2 {
        for (key, given) in [
            ("spectrum_frequency", table_frequency.is_some()),
            ("spectrum_density", table_density.is_some()),
            ("frequency_unit", frequency_unit.is_some()),
            ("density_unit", density_unit.is_some()),
        ] {
            if given {
                return Err(spamd_error_text(
                    py,
                    key,
                    "...",
                    "applies to a tabulated spectrum only (spectrum=a pandas Series or (frequency, density))",
                ));
            }
        }
    }
    let shape = match kind {
        0 => Some(SpectrumShape::Jonswap {
            gamma: gamma.unwrap_or(3.3),
        }),
        1 => {
            if let Some(g) = gamma {
                return Err(spamd_error(
                    py,
                    "gamma",
                    g,
                    "applies to spectrum=\"jonswap\" only",
                ));
            }
            Some(SpectrumShape::PiersonMoskowitz)
        }
        _ => {
            for (key, given) in [("hs_m", hs), ("tp_s", tp), ("gamma", gamma)] {
                if let Some(v) = given {
                    return Err(spamd_error(
                        py,
                        key,
                        v,
                        "describes a parametric spectrum: a table gives its own Hs and Tp",
                    ));
                }
            }
            None
        }
    };
    let statistic = match (significant, exposure) {
        (true, Some(e)) => {
            return Err(spamd_error(py, "exposure_s", e, "the most probable maximum's exposure: significant=True holds limits to 2 sigma instead"))
        }
        (true, None) => SeaStatistic::Significant,
        (false, e) => SeaStatistic::MostProbableMaximum {
            duration_s: e.unwrap_or(10800.0),
        },
    };
    let model = match drag.as_deref() {
        None => SeaDragModel::Stochastic,
        Some(d) => match choice(py, "drag", d, &[("stochastic", 0), ("off", 1)])? {
            0 => SeaDragModel::Stochastic,
            _ => SeaDragModel::Off,
        },
    };
    let quadrature = quadrature.unwrap_or(1e-3);
    let sea = match shape {
        Some(shape) => {
            let hs = hs.ok_or_else(|| {
                spamd_error_text(py, "hs_m", "None", "is required for a sea state")
            })?;
            let tp = tp.ok_or_else(|| {
                spamd_error_text(py, "tp_s", "None", "is required for a sea state")
            })?;
            SeaCase::parametric(shape, hs, tp, statistic, quadrature, model)
        }
        None => {
            let units = |key: &str, given: Option<String>, names: &[(&str, usize)]| {
                let given = given.ok_or_else(|| {
                    spamd_error_text(
                        py,
                        key,
                        "None",
                        "is required for a tabulated spectrum (units are stated, never guessed)",
                    )
                })?;
                choice(py, key, &given, names)
            };
            let f_unit = match units("frequency_unit", frequency_unit, &[("hz", 0), ("rad_s", 1)])?
            {
                0 => FrequencyUnitWire::Hz,
                _ => FrequencyUnitWire::RadS,
            };
            let d_unit = match units(
                "density_unit",
                density_unit,
                &[("m2_per_hz", 0), ("m2_s_per_rad", 1)],
            )? {
                0 => DensityUnitWire::M2PerHz,
                _ => DensityUnitWire::M2SPerRad,
            };
            let (Some(f), Some(d)) = (table_frequency, table_density) else {
                return Err(spamd_error_text(
                    py,
                    "spectrum",
                    "table",
                    "needs spectrum_frequency and spectrum_density",
                ));
            };
            let table = table_spectrum(&f, &d, f_unit, d_unit)
                .map_err(|rule| spamd_error_text(py, "spectrum", "table", &rule))?;
            SeaCase::table(table, statistic, quadrature, model)
        }
    }
    .map_err(|e| model_error(py, e, &rename))?;
    Ok(SeaOrWave::Sea { sea, depth_factor })
}

/// `bins_at_rad_s`: a sea state binned at these frequencies instead of a
/// converged quadrature.
pub fn bins(k: &mut Kwargs<'_>) -> PyResult<Option<FrequencyGrid>> {
    let py = k.py();
    match k.f64s("bins_at_rad_s")? {
        None => Ok(None),
        Some(w) => FrequencyGrid::from_centres(&w)
            .map(Some)
            .map_err(|e| match e {
                ModelError::InvalidInput { value, rule, .. } => {
                    spamd_error(py, "bins_at_rad_s", value, &rule)
                }
                other => model_error(py, other, &rename),
            }),
    }
}

/// The tether of `optimise`: `tether_length_m` fixed, or
/// `tether_range_m=(min, max)` searched, else the paper's default range.
pub fn problem(k: &mut Kwargs<'_>, buoy: &Buoy) -> PyResult<Problem> {
    let py = k.py();
    let mut problem = Problem::paper(buoy);
    let fixed = k.f64("tether_length_m")?;
    let range = k.f64s("tether_range_m")?;
    match (fixed, range) {
        (Some(l), Some(_)) => {
            return Err(spamd_error(
                py,
                "tether_length_m",
                l,
                "give tether_length_m or tether_range_m, not both",
            ))
        }
        (Some(l), None) => problem.tether = Tether::Fixed { length_m: l },
        (None, Some(r)) => {
            let [min_m, max_m] = <[f64; 2]>::try_from(r.as_slice()).map_err(|_| {
                spamd_error_text(
                    py,
                    "tether_range_m",
                    &format!("{r:?}"),
                    "must be (min, max) in metres",
                )
            })?;
            problem.tether = Tether::Range { min_m, max_m };
        }
        (None, None) => {}
    }
    Ok(problem)
}

/// The refinement `method` ("newton", the default, "nelder_mead", "lbfgs").
pub fn method(k: &mut Kwargs<'_>) -> PyResult<Method> {
    let py = k.py();
    Ok(match k.str("method")? {
        None => Method::Newton,
        Some(m) => match choice(
            py,
            "method",
            &m,
            &[("newton", 0), ("nelder_mead", 1), ("lbfgs", 2)],
        )? {
            0 => Method::Newton,
            1 => Method::NelderMead,
            _ => Method::Lbfgs,
        },
    })
}
