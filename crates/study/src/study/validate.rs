//! The common sections of a study file into [`Common`]: every rule
//! checked, every error naming the JSON path, its line and column, the
//! value and the rule.

use spamd_model::{
    Buoy, BuoySpec, DepthFactor, DragModel, DragSettings, Environment, MassDistribution,
    ModelError, OffsetPosition, PtoSettings, WaterDepth, WaveCase,
};
use spamd_optimise::passive::{Method, Settings};

use std::path::Path;

use spamd_model::hydro::dataset::coefficients_from_capytaine;
use spamd_model::hydro::wamit::read_wamit;
use spamd_model::HydroTable;

use super::common::{
    point_text, Common, GridPoint, Infeasibility, InfeasibleVariant, Layout, Variant,
};
pub(crate) use super::ctx::{root, Ctx};
use super::design_rules::{buoy_rule, Built};
use super::limits::variant_limits;
use crate::error::{JsonPath, StudyError};
use crate::file::*;
use crate::hydro::geometry_key;
use crate::hydro::{HydroChoice, Source};

/// Most values a list or range may hold (frequencies, tether lengths, a
/// swept parameter).
pub const MAX_VALUES: usize = 1_000_000;

/// Most variants (buoys times design-grid points) a study may have.
pub const MAX_VARIANTS: usize = 100_000;

/// Most cases a study may plan (its records are indexed at 32 bytes each).
pub const MAX_CASES: usize = 10_000_000;

/// Most cases one variant may have: a variant's records are digested
/// together, so this bounds the memory of a summary.
pub const MAX_CASES_PER_VARIANT: usize = 100_000;

/// Validates the common sections of `w`, with the variants `layout` asks for.
pub(crate) fn common(cx: &Ctx, w: &CommonFile, layout: &Layout) -> Result<Common, StudyError> {
    if w.schema_version != SCHEMA_VERSION {
        cx.report(cx.err(
            &root().key("schema_version"),
            w.schema_version,
            format!("must be {SCHEMA_VERSION} (the version this spamd reads)"),
        ));
    }
    if w.name.trim().is_empty() {
        cx.report(cx.err(&root().key("name"), "\"\"", "must not be empty"));
    }
    let env = environment(cx, &w.environment);
    let listed = match (&w.frequencies, layout.frequencies_unused) {
        (None, None) => {
            cx.report(cx.err(
                &root().key("frequencies"),
                "missing",
                format!("is required by a {} study", w.kind),
            ));
            None
        }
        (Some(_), Some(why)) => {
            cx.report(cx.err(
                &root().key("frequencies"),
                "given",
                format!("is not used here ({why}): leave it out"),
            ));
            None
        }
        (Some(f), None) => Some(f),
        (None, Some(_)) => None,
    };
    let frequencies_rad_s = match listed {
        Some(f) => frequencies(cx, f)?,
        None => Vec::new(),
    };
    if w.buoys.is_empty() {
        return Err(cx.err(&root().key("buoys"), "[]", "must list at least one buoy"));
    }
    let regime_tol = w.optimiser.regime_tol.unwrap_or(0.1);
    let regime_tol = cx
        .ok(cx.positive(&root().key("optimiser").key("regime_tol"), regime_tol))
        .unwrap_or(0.1);

    let count = w.buoys.len().saturating_mul(layout.grid.len());
    if count > MAX_VARIANTS {
        return Err(cx.err(
            &root().key("buoys"),
            format!(
                "{} buoys x {} grid points",
                w.buoys.len(),
                layout.grid.len()
            ),
            format!("a study may have <= {MAX_VARIANTS} variants"),
        ));
    }
    // A variant that cannot be built is left out (its error recorded): the
    // others are still checked, and so is the rest of the file (indices are
    // those of a study without errors, the only one that runs).
    let mut built = Vec::new();
    for (b, buoy_wire) in w.buoys.iter().enumerate() {
        let first = built.len();
        for point in &layout.grid {
            built.push(variant(
                cx,
                w,
                layout,
                env,
                b,
                buoy_wire,
                point,
                built.len(),
            ));
        }
        // A buoy none of whose grid points is a feasible design is an error
        // of the file (nothing of it could run), named by its first rule.
        let all_infeasible = built[first..]
            .iter()
            .all(|r| matches!(r, Ok(Built::Infeasible(_))));
        if let Some(Ok(Built::Infeasible(v))) = built.get(first).filter(|_| all_infeasible) {
            let e = cx.err(
                &root().key("parameters"),
                format!("buoys[{b}]"),
                format!(
                    "{} (at {}): no point of the grid is a feasible design",
                    v.reason,
                    point_text(&v.parameters)
                ),
            );
            built[first] = Err(e);
        }
    }
    let (mut variants, mut infeasible) = (Vec::new(), Vec::new());
    for b in cx.each(built)? {
        match b {
            Built::Feasible(v) => variants.push(*v),
            Built::Infeasible(v) => infeasible.push(v),
        }
    }
    if variants.is_empty() {
        // Every buoy's points are infeasible: its error is recorded.
        cx.since(0)?;
        return Err(cx.err(
            &root().key("parameters"),
            "[...]",
            "no point of the grid is a feasible design",
        ));
    }
    let hydro = hydro_choice(cx, &w.hydro, &variants)?;
    cx.ok(check_covers(&hydro, cx, &variants, &frequencies_rad_s));
    Ok(Common {
        name: w.name.clone(),
        inputs: cx.inputs_read(),
        variants,
        infeasible,
        frequencies_rad_s,
        hydro,
        optimiser: Settings {
            method: match w.optimiser.method {
                MethodWire::Newton => Method::Newton,
                MethodWire::NelderMead => Method::NelderMead,
                MethodWire::Lbfgs => Method::Lbfgs,
            },
            regime_tol,
            ..Settings::default()
        },
        tether_bounds_given_m: (w.optimiser.tether_min_m, w.optimiser.tether_max_m),
    })
}

/// The fluid constants; on an error (recorded), the defaults, so the
/// buoys are still checked.
fn environment(cx: &Ctx, w: &EnvironmentWire) -> Environment {
    let path = root().key("environment");
    let rho = cx.ok(cx.positive(&path.key("rho_kg_m3"), w.rho_kg_m3));
    let g = cx.ok(cx.positive(&path.key("g_m_s2"), w.g_m_s2));
    let (Some(rho_kg_m3), Some(g_m_s2)) = (rho, g) else {
        return Environment::default();
    };
    let env = Environment { rho_kg_m3, g_m_s2 };
    let checked = env.validate().map_err(|e| match e {
        ModelError::InvalidInput { field, value, rule } => cx.err(&path.key(field), value, rule),
        other => cx.err(&path, "{...}", other.to_string()),
    });
    cx.ok(checked).map_or_else(Environment::default, |()| env)
}

/// The study's frequencies, each checked; the bad ones are left out (their
/// errors recorded); `Err` when none is good.
fn frequencies(cx: &Ctx, listed: &ValuesWire) -> Result<Vec<f64>, StudyError> {
    let all = values(cx, &root().key("frequencies"), listed)?;
    let checks = all.iter().enumerate().map(|(i, &f)| {
        let path = match listed {
            ValuesWire::Range(_) => root().key("frequencies").key("range"),
            ValuesWire::List(_) => root().key("frequencies").key("list").index(i),
        };
        cx.positive(&path, f)?;
        let min = spamd_model::error::ranges::MIN_OMEGA_RAD_S;
        if f < min {
            return Err(cx.err(
                &path,
                spamd_model::error::Shown(f),
                format!("must be >= {min} rad/s (periods of hours are not waves)"),
            ));
        }
        if f > MAX_OMEGA_RAD_S {
            return Err(cx.err(
                &path,
                f,
                format!("must be <= {MAX_OMEGA_RAD_S} rad/s (far beyond ocean waves)"),
            ));
        }
        Ok(f)
    });
    let checks: Vec<_> = checks.collect();
    cx.each(checks)
}

/// Expands a list or range.
pub(crate) fn values(cx: &Ctx, path: &JsonPath, v: &ValuesWire) -> Result<Vec<f64>, StudyError> {
    match v {
        ValuesWire::List(list) => {
            if list.is_empty() {
                return Err(cx.err(&path.key("list"), "[]", "must not be empty"));
            }
            if list.len() > MAX_VALUES {
                return Err(cx.err(
                    &path.key("list"),
                    format!("{} values", list.len()),
                    format!("must have <= {MAX_VALUES} values"),
                ));
            }
            Ok(list.clone())
        }
        ValuesWire::Range(r) => {
            let p = path.key("range");
            let mut errors = Vec::new();
            if r.count == 0 {
                errors.push(cx.err(&p.key("count"), 0, "must be >= 1 (an empty range)"));
            }
            if r.count > MAX_VALUES {
                errors.push(cx.err(&p.key("count"), r.count, format!("must be <= {MAX_VALUES}")));
            }
            if !r.from.is_finite() {
                errors.push(cx.err(&p.key("from"), r.from, "must be finite"));
            } else if r.spacing == Spacing::Geometric && r.from <= 0.0 {
                errors.push(cx.err(&p.key("from"), r.from, "must be > 0 for geometric spacing"));
            }
            if !r.to.is_finite() || r.to < r.from {
                errors.push(cx.err(
                    &p.key("to"),
                    r.to,
                    format!("must be finite and >= from = {}", r.from),
                ));
            }
            cx.all(errors)?;
            let n = r.count;
            Ok((0..n)
                .map(|i| {
                    let t = if n == 1 {
                        0.0
                    } else {
                        i as f64 / (n - 1) as f64
                    };
                    match r.spacing {
                        Spacing::Linear => r.from + (r.to - r.from) * t,
                        Spacing::Geometric => r.from * (r.to / r.from).powf(t),
                    }
                })
                .collect())
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn variant(
    cx: &Ctx,
    w: &CommonFile,
    layout: &Layout,
    env: Environment,
    b: usize,
    bw: &BuoyWire,
    point: &GridPoint,
    index: usize,
) -> Result<Built, StudyError> {
    let bpath = root().key("buoys").index(b);
    let mut bw = bw.clone();
    let mut amplitude = w.wave.amplitude_m;
    let mut tmin = w.optimiser.tether_min_m;
    let mut tmax = w.optimiser.tether_max_m;
    for (i, name, v) in point {
        let ppath = root().key("parameters").index(*i).key("values");
        match name.as_str() {
            "buoy.radius_m" => bw.radius_m = Some(*v),
            "buoy.submergence_m" => bw.submergence_m = Some(*v),
            "buoy.water_depth_m" => bw.water_depth_m = Some(DepthWire::Metres(*v)),
            "buoy.weight_to_buoyancy" => bw.weight_to_buoyancy = Some(*v),
            "buoy.mass_ratio" => bw.mass_ratio = Some(*v),
            "buoy.drag_coefficient" => bw.drag_coefficient = Some(*v),
            "buoy.offset_radius_m" | "buoy.offset_angle_deg" => {
                let base = match bw.offset.clone() {
                    Some(o) => o,
                    None => preset_offset(bw.preset),
                };
                let OffsetWire::Polar {
                    radius_m,
                    angle_deg,
                } = base
                else {
                    return Err(cx.err(
                        &ppath,
                        v,
                        format!("{name} needs buoys[{b}] with a polar offset"),
                    ));
                };
                bw.offset = Some(if name == "buoy.offset_radius_m" {
                    OffsetWire::Polar {
                        radius_m: *v,
                        angle_deg,
                    }
                } else {
                    OffsetWire::Polar {
                        radius_m,
                        angle_deg: *v,
                    }
                });
            }
            "wave.amplitude_m" => amplitude = *v,
            "optimiser.tether_min_m" => tmin = Some(*v),
            "optimiser.tether_max_m" => tmax = Some(*v),
            limit if limit.starts_with("limits.") => {}
            other => {
                return Err(cx.err(
                    &ppath,
                    v,
                    format!(
                        "{other} is not a design parameter (internal: checked against SWEEPABLE)"
                    ),
                ))
            }
        }
    }
    let where_ = |path: &JsonPath| -> JsonPath {
        if point.is_empty() {
            path.clone()
        } else {
            root().key("parameters")
        }
    };
    let parameters: Vec<(String, f64)> = point.iter().map(|(_, n, v)| (n.clone(), *v)).collect();
    let buoy_name = bw.name.clone().unwrap_or_else(|| match bw.preset {
        BuoyPresetWire::Spamd => "spamd".into(),
        BuoyPresetWire::Generic => "generic".into(),
    });
    // A grid point that breaks a rule relating its values is an infeasible
    // design (module `design_rules`); without a grid, the buoy is in error.
    let spec = buoy_spec(cx, &bpath, &bw)?;
    let infeasible = |reason: Infeasibility| {
        Built::Infeasible(InfeasibleVariant {
            index,
            buoy_name: buoy_name.clone(),
            parameters: parameters.clone(),
            descriptors: crate::records::Descriptors::of_spec(&spec, &env),
            reason,
        })
    };
    let buoy = match Buoy::new(spec, env) {
        Ok(buoy) => buoy,
        Err(e) => match buoy_rule(&e).filter(|_| !point.is_empty()) {
            Some(reason) => return Ok(infeasible(reason)),
            None => return Err(buoy_error(cx, &bpath, b, point, e)),
        },
    };
    let mut broken: Option<Infeasibility> = None;
    let generic =
        if layout.compare_generic && matches!(buoy.spec.mass, MassDistribution::Offset { .. }) {
            Some(
                Buoy::new(buoy.spec.generic(), env)
                    .map_err(|e| cx.err(&bpath, "generic", e.to_string()))?,
            )
        } else {
            None
        };
    let wpath = root().key("wave");
    let at = where_(&wpath.key("amplitude_m"));
    if cx.ok(cx.positive(&at, amplitude)).is_some() {
        let max_amplitude = spamd_model::error::ranges::MAX_WAVE_AMPLITUDE_M;
        if amplitude > max_amplitude {
            cx.report(cx.err(
                &at,
                amplitude,
                format!("must be <= {max_amplitude} m (an ocean wave)"),
            ));
        }
    }
    let drag_tol = w.wave.drag_tol;
    if !(drag_tol.is_finite() && drag_tol > 0.0 && drag_tol < 0.1) {
        cx.report(cx.err(&wpath.key("drag_tol"), drag_tol, "must be in (0, 0.1)"));
    }
    let wave = WaveCase {
        amplitude_m: amplitude,
        depth_factor: match w.wave.depth_factor {
            DepthFactorWire::GroupVelocity => DepthFactor::GroupVelocity,
            DepthFactorWire::Paper => DepthFactor::Paper,
        },
        drag: DragSettings {
            model: match w.wave.drag {
                DragWire::Amplitude => DragModel::Amplitude,
                DragWire::Lorentz => DragModel::Lorentz,
                DragWire::Off => DragModel::Off,
            },
            rel_tol: drag_tol,
            ..DragSettings::default()
        },
    };
    let opath = root().key("optimiser");
    let r = buoy.radius_m();
    // The generic counterpart (alpha = 0) has less room under it than the
    // SPAMD: the shared tether range must fit both.
    let room = generic.as_ref().map_or(buoy.max_tether_length_m(), |g| {
        buoy.max_tether_length_m().min(g.max_tether_length_m())
    });
    let default_hi = (9.0 * r).min(room);
    let lo = tmin.map_or(Some(r), |v| {
        cx.ok(cx.positive(&where_(&opath.key("tether_min_m")), v))
    });
    let hi = tmax.map_or(Some(default_hi), |v| {
        let at = where_(&opath.key("tether_max_m"));
        let v = cx.ok(cx.positive(&at, v))?;
        if v > room {
            let rule =
                format!("must be <= {room:.6} m, the room under buoys[{b}] (h - f - r cos alpha)");
            if point.is_empty() {
                cx.report(cx.err(&at, v, rule));
            } else {
                broken.get_or_insert(Infeasibility {
                    field: Some("optimiser.tether_max_m".into()),
                    value: Some(v),
                    rule,
                });
            }
            return None;
        }
        Some(v)
    });
    if let (Some(lo), Some(hi)) = (lo, hi) {
        if lo >= hi {
            let rule = format!("must be < tether_max_m = {hi}");
            if point.is_empty() {
                cx.report(cx.err(&where_(&opath.key("tether_min_m")), lo, rule));
            } else {
                broken.get_or_insert(Infeasibility {
                    field: Some("optimiser.tether_min_m".into()),
                    value: Some(lo),
                    rule: format!("{rule} (the tether range is empty)"),
                });
            }
        }
    }
    let (lo, hi) = (lo.unwrap_or(r), hi.unwrap_or(default_hi));
    let (limits, statistic) = variant_limits(cx, &w.limits, point, &buoy, &buoy_name, &mut broken)?;
    if let Some(g) = &generic {
        let label = format!("{buoy_name} (generic)");
        variant_limits(cx, &w.limits, point, g, &label, &mut broken)?;
    }
    if let Some(reason) = broken {
        return Ok(infeasible(reason));
    }
    Ok(Built::Feasible(Box::new(Variant {
        index,
        buoy_name,
        buoy,
        generic,
        wave,
        tether_min_m: lo,
        tether_max_m: hi,
        parameters,
        limits,
        statistic,
    })))
}

/// The error of a buoy the model refuses: at its field without a grid, at
/// `parameters` (naming the grid point) with one.
fn buoy_error(
    cx: &Ctx,
    bpath: &JsonPath,
    b: usize,
    point: &GridPoint,
    e: ModelError,
) -> StudyError {
    let (field, value, rule) = match e {
        ModelError::InvalidInput { field, value, rule } => (Some(field), value.to_string(), rule),
        other => (None, format!("buoys[{b}]"), other.to_string()),
    };
    if point.is_empty() {
        let at = field.map_or(bpath.clone(), |f| bpath.key(wire_field(f)));
        cx.err(&at, value, rule)
    } else {
        let parameters: Vec<(String, f64)> =
            point.iter().map(|(_, n, v)| (n.clone(), *v)).collect();
        let rule = format!(
            "{}{rule} (at {})",
            field.map_or(String::new(), |f| format!("{f}: ")),
            point_text(&parameters)
        );
        cx.err(&root().key("parameters"), format!("buoys[{b}]"), rule)
    }
}

/// The wire field a model field came from.
pub(crate) fn wire_field(model_field: &str) -> &str {
    match model_field {
        "offset_radius_m" | "offset_angle_rad" | "offset_x_m" | "offset_z_m" => "offset",
        other => other,
    }
}

fn preset_offset(p: BuoyPresetWire) -> OffsetWire {
    match p {
        BuoyPresetWire::Spamd => OffsetWire::Polar {
            radius_m: 4.5,
            angle_deg: 30.0,
        },
        BuoyPresetWire::Generic => OffsetWire::Uniform,
    }
}

pub(crate) fn buoy_spec(cx: &Ctx, path: &JsonPath, bw: &BuoyWire) -> Result<BuoySpec, StudyError> {
    let base = match bw.preset {
        BuoyPresetWire::Spamd => BuoySpec::paper_spamd(),
        BuoyPresetWire::Generic => BuoySpec::paper_spamd().generic(),
    };
    let water_depth = match &bw.water_depth_m {
        None => base.water_depth,
        Some(DepthWire::Metres(h)) => WaterDepth::Finite(*h),
        Some(DepthWire::Infinite(s)) if s == "inf" => WaterDepth::Infinite,
        Some(DepthWire::Infinite(s)) => {
            return Err(cx.err(
                &path.key("water_depth_m"),
                format!("\"{s}\""),
                "must be a number of metres or \"inf\"",
            ))
        }
    };
    if let Some(r) = bw.mass_ratio {
        // Checked even where a uniform buoy would ignore it: a typo is not silent.
        cx.positive(&path.key("mass_ratio"), r)?;
    }
    let ratio = bw.mass_ratio.unwrap_or(match base.mass {
        MassDistribution::Offset { mass_ratio, .. } => mass_ratio,
        MassDistribution::Uniform => 1.0,
    });
    let offset = bw.offset.clone().unwrap_or(preset_offset(bw.preset));
    let mass = match offset {
        OffsetWire::Uniform => MassDistribution::Uniform,
        OffsetWire::Polar {
            radius_m,
            angle_deg,
        } => MassDistribution::Offset {
            mass_ratio: ratio,
            position: OffsetPosition::Polar {
                radius_m,
                angle_rad: angle_deg.to_radians(),
            },
        },
        OffsetWire::Body { x_m, z_m } => MassDistribution::Offset {
            mass_ratio: ratio,
            position: OffsetPosition::Body { x_m, z_m },
        },
    };
    Ok(BuoySpec {
        radius_m: bw.radius_m.unwrap_or(base.radius_m),
        submergence_m: bw.submergence_m.unwrap_or(base.submergence_m),
        water_depth,
        weight_to_buoyancy: bw.weight_to_buoyancy.unwrap_or(base.weight_to_buoyancy),
        mass,
        drag_coefficient: bw.drag_coefficient.unwrap_or(base.drag_coefficient),
    })
}

/// Validates the `designs` list of a kind that takes designs (at least one)
/// against every variant.
pub(crate) fn designs(
    cx: &Ctx,
    list: &[PtoWire],
    variants: &[Variant],
) -> Result<Vec<PtoSettings>, StudyError> {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    for (i, d) in list.iter().enumerate() {
        let pto = PtoSettings {
            stiffness_n_m: d.pto_stiffness_n_m,
            damping_n_s_m: d.pto_damping_n_s_m,
            tether_length_m: d.tether_length_m,
        };
        for v in variants {
            let checked = pto.validate(&v.buoy).map_err(|e| match e {
                // The model names the same fields as the wire type.
                ModelError::InvalidInput { field, value, rule } => cx.err(
                    &root().key("designs").index(i).key(field),
                    value,
                    format!("{rule} (buoy '{}')", v.buoy_name),
                ),
                other => cx.err(&root().key("designs").index(i), "design", other.to_string()),
            });
            errors.extend(checked.err());
        }
        out.push(pto);
    }
    cx.all(errors)?;
    Ok(out)
}

/// Validates the `hydro` section (reading the files of a `wamit` or
/// `capytaine` source, which must describe the one sphere every variant
/// has; the context lists the files read).
fn hydro_choice(cx: &Ctx, w: &HydroWire, variants: &[Variant]) -> Result<HydroChoice, StudyError> {
    let tol = w.rel_tol;
    if !(tol.is_finite() && tol > 0.0 && tol < 1e-2) {
        return Err(cx.err(
            &root().key("hydro").key("rel_tol"),
            tol,
            "must be in (0, 1e-2)",
        ));
    }
    let path = root().key("hydro");
    if w.wamit.is_some() && w.source != HydroSourceWire::Wamit {
        return Err(cx.err(
            &path.key("wamit"),
            "{...}",
            "only the \"wamit\" source takes wamit files",
        ));
    }
    if w.capytaine.is_some() && w.source != HydroSourceWire::Capytaine {
        return Err(cx.err(
            &path.key("capytaine"),
            "\"...\"",
            "only the \"capytaine\" source takes a capytaine file",
        ));
    }
    let source = match w.source {
        HydroSourceWire::Multipole => Source::Multipole { rel_tol: tol },
        HydroSourceWire::PaperPanel => Source::PaperPanel,
        HydroSourceWire::Wamit => {
            let Some(files) = &w.wamit else {
                return Err(cx.err(
                    &path,
                    "no wamit",
                    "the \"wamit\" source needs \"wamit\": {\"dot1\": ..., \"dot3\": ...}",
                ));
            };
            let first = one_sphere(cx, &path, "wamit", variants)?;
            if Path::new(&files.dot1).file_name() == Path::new(&files.dot3).file_name() {
                return Err(cx.err(
                    &path.key("wamit").key("dot3"),
                    format!("\"{}\"", files.dot3),
                    "must have a file name of its own (the run keeps both in its inputs/ folder)",
                ));
            }
            let text = |key: &str, written: &str| {
                let at = path.key("wamit").key(key);
                let bytes = cx.read_input(&at, written)?;
                String::from_utf8(bytes).map_err(|e| {
                    cx.err(
                        &at,
                        format!("\"{written}\""),
                        format!("is not a text file ({e})"),
                    )
                })
            };
            let dot1 = text("dot1", &files.dot1)?;
            let dot3 = text("dot3", &files.dot3)?;
            let depth = first.spec.water_depth;
            let table = read_wamit(&dot1, &dot3, &first.env, depth)
                .and_then(|rows| HydroTable::new(rows, first.env.g_m_s2, depth))
                .map_err(|e| cx.err(&path.key("wamit"), "{...}", e.to_string()))?;
            check_same_sphere(cx, &path.key("wamit"), &table, first)?;
            Source::Table {
                table: std::sync::Arc::new(table),
                from: "wamit",
            }
        }
        HydroSourceWire::Capytaine => {
            let Some(written) = &w.capytaine else {
                return Err(cx.err(
                    &path,
                    "no capytaine",
                    "the \"capytaine\" source needs \"capytaine\": \"FILE.nc\"",
                ));
            };
            let first = one_sphere(cx, &path, "capytaine", variants)?;
            let at = path.key("capytaine");
            let bytes = cx.read_input(&at, written)?;
            let shown = format!("\"{written}\"");
            let dataset = crate::hydro::read_netcdf(&bytes, Path::new(written))
                .map_err(|e| cx.err(&at, &shown, format!("cannot be read as NetCDF ({e})")))?;
            let depth = first.spec.water_depth;
            let table = coefficients_from_capytaine(&dataset, &first.env, depth)
                .and_then(|rows| HydroTable::new(rows, first.env.g_m_s2, depth))
                .map_err(|e| cx.err(&at, &shown, e.to_string()))?;
            check_same_sphere(cx, &at, &table, first)?;
            Source::Table {
                table: std::sync::Arc::new(table),
                from: "capytaine",
            }
        }
    };
    Ok(HydroChoice { source })
}

/// The one buoy of a study whose coefficients come from files: files
/// describe one sphere in one fluid, so every variant must share it.
fn one_sphere<'v>(
    cx: &Ctx,
    path: &JsonPath,
    source: &str,
    variants: &'v [Variant],
) -> Result<&'v Buoy, StudyError> {
    let first = &variants[0].buoy;
    if let Some(v) = variants
        .iter()
        .find(|v| geometry_key(&v.buoy) != geometry_key(first))
    {
        return Err(cx.err(
            &path.key("source"),
            format!("\"{source}\""),
            format!(
                "{source} files describe one sphere in one fluid: buoy '{}' differs from '{}' in radius, submergence, water depth or fluid",
                v.buoy_name, variants[0].buoy_name
            ),
        ));
    }
    Ok(first)
}

/// Refuses files (at `path`) of another sphere than the buoys': their heave added
/// mass and damping at mid-range must be within 10 % of the multipole
/// solution of the buoy's sphere (panel codes agree with it to about 1 %).
fn check_same_sphere(
    cx: &Ctx,
    path: &JsonPath,
    table: &HydroTable,
    buoy: &Buoy,
) -> Result<(), StudyError> {
    use spamd_model::HydroSource as _;
    let (lo, hi) = table.range_rad_s();
    let w = 0.5 * (lo + hi);
    let theirs = table
        .coefficients(w)
        .map_err(|e| cx.err(path, "{...}", e.to_string()))?;
    let ours = HydroChoice {
        source: Source::Multipole { rel_tol: 1e-6 },
    }
    .coefficients(buoy, w)
    .map_err(|e| cx.err(path, "{...}", e.to_string()))?
    .0;
    let off = |a: f64, b: f64| (a - b).abs() > 0.1 * b.abs().max(1e-9);
    if off(theirs.added_mass_heave_kg, ours.added_mass_heave_kg)
        || off(theirs.added_mass_surge_kg, ours.added_mass_surge_kg)
    {
        return Err(cx.err(
            path,
            format!(
                "added mass {:.4e} kg (heave) at {w:.3} rad/s",
                theirs.added_mass_heave_kg
            ),
            format!(
                "must describe the buoys' sphere (r = {} m, centre {} m deep): its multipole solution gives {:.4e} kg; this file is of another body",
                buoy.radius_m(),
                buoy.spec.geometry().centre_depth_m,
                ours.added_mass_heave_kg
            ),
        ));
    }
    Ok(())
}

/// Checks the source covers every variant's sphere and every frequency.
fn check_covers(
    choice: &HydroChoice,
    cx: &Ctx,
    variants: &[Variant],
    frequencies_rad_s: &[f64],
) -> Result<(), StudyError> {
    if let Source::Table { table, from } = &choice.source {
        let (lo, hi) = table.range_rad_s();
        for (i, &f) in frequencies_rad_s.iter().enumerate() {
            if !(lo..=hi).contains(&f) {
                return Err(cx.err(
                    &root().key("frequencies").index(i),
                    f,
                    format!("must be in [{lo}, {hi}] rad/s, the range of the {from} coefficients"),
                ));
            }
        }
        return Ok(());
    }
    if choice.source != Source::PaperPanel {
        return Ok(());
    }
    let paper = BuoySpec::paper_spamd().geometry();
    for v in variants {
        let g = v.buoy.spec.geometry();
        let same = (g.radius_m - paper.radius_m).abs() < 1e-9
            && (g.centre_depth_m - paper.centre_depth_m).abs() < 1e-9
            && g.water_depth == paper.water_depth
            && (v.buoy.env.g_m_s2 - 9.81).abs() < 1e-12
            && (v.buoy.env.rho_kg_m3 - 1025.0).abs() < 1e-9;
        if !same {
            return Err(cx.err(
                    &root().key("hydro").key("source"),
                    "\"paper_panel\"",
                    format!(
                        "the panel table only covers the paper's sphere (r = 5 m, centre 8 m, h = 60 m, rho 1025, g 9.81); buoy '{}' differs: use \"multipole\"",
                        v.buoy_name
                    ),
                ));
        }
    }
    let (lo, hi) = choice.range_rad_s().unwrap_or((0.0, f64::INFINITY));
    for (i, &f) in frequencies_rad_s.iter().enumerate() {
        if !(lo..=hi).contains(&f) {
            return Err(cx.err(
                &root().key("frequencies").index(i),
                f,
                format!("must be in [{lo}, {hi}] rad/s for the paper_panel source"),
            ));
        }
    }
    Ok(())
}
