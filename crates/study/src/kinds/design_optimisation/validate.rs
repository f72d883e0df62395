//! The design optimisation's fields, validated into the kind.

use spamd_optimise::design::LaneSettings;
use spamd_optimise::sea_state::SeaStateSettings;

use super::inner::Site;
use super::search::{DesignOptimisation, Pareto};
use super::variables::{DesignSpace, Parameter, Trial, Variable};
use super::wire::{CostWire, DesignOptimisationWire, MeasureWire};
use crate::error::StudyError;
use crate::kinds::sea_states::sea_study;
use crate::study::{root, Common, Ctx};

/// Most design variables.
pub(crate) const MAX_VARIABLES: usize = 8;
/// Most search lanes (starts or Pareto points).
pub(crate) const MAX_LANES: usize = 64;

/// The sea-state search of the inner problem (docs/SPEC.md 8.7).
fn inner_sea_search() -> SeaStateSettings {
    SeaStateSettings {
        rel_tol: INNER_SEA_REL_TOL,
        max_iterations: INNER_SEA_MAX_ITERATIONS,
        ..SeaStateSettings::default()
    }
}

/// Relative tolerance of the inner sea-state refinements.
const INNER_SEA_REL_TOL: f64 = 1e-7;

/// Iteration cap of one inner Newton refinement.
const INNER_SEA_MAX_ITERATIONS: usize = 300;

/// The kind from its fields and the validated common part.
pub(crate) fn validate(
    cx: &Ctx,
    wire: &DesignOptimisationWire,
    common: &Common,
) -> Result<DesignOptimisation, StudyError> {
    let mark = cx.mark();
    if common.variants.len() != 1 {
        cx.report(cx.err(
            &root().key("buoys"),
            format!("{} buoys", common.variants.len()),
            "a design_optimisation varies one buoy: list exactly one",
        ));
    }
    let base = common.variants[0].clone();
    let variables = variables(cx, wire, common)?;
    let (tether_min_m, tether_max_m) = common.tether_bounds_given_m;
    let space = DesignSpace {
        base,
        variables,
        tether_min_m,
        tether_max_m,
    };
    check_bounds(cx, &space);
    let measure = wire.objective.maximise;
    let site = match (measure, &wire.sea_states) {
        (MeasureWire::AnnualEnergy, Some(s)) => {
            let drag_tol = space.base.wave.drag.rel_tol;
            let mut sea = sea_study(
                cx,
                s,
                true,
                &common.frequencies_rad_s,
                drag_tol,
                common.hydro.range_rad_s(),
            )?;
            sea.search = inner_sea_search();
            Site::Seas(Box::new(sea))
        }
        (MeasureWire::AnnualEnergy, None) => {
            return Err(cx.err(
                &root().key("objective").key("maximise"),
                "\"annual_energy\"",
                "needs a sea_states section with an occurrence table (the site)",
            ))
        }
        (_, Some(_)) => {
            return Err(cx.err(
                &root().key("sea_states"),
                "{...}",
                "is used only by \"maximise\": \"annual_energy\"; band objectives use the study's frequencies",
            ))
        }
        (_, None) => Site::Band,
    };
    let pareto = match &wire.pareto {
        None => None,
        Some(p) => {
            let path = root().key("pareto");
            if wire.objective.per.is_some() {
                cx.report(cx.err(
                    &root().key("objective").key("per"),
                    "given",
                    "a Pareto front trades the measure against a cost: leave \"per\" out",
                ));
            }
            if p.against == CostWire::PtoForceRating {
                cx.report(cx.err(
                    &path.key("against"),
                    "\"pto_force_rating\"",
                    "must be a design descriptor (displaced_volume, structural_mass or surface_area): a lane's cap must be known before its design is scored",
                ));
            }
            if !(2..=MAX_LANES).contains(&p.points) {
                cx.report(cx.err(
                    &path.key("points"),
                    p.points,
                    format!("must be in 2..={MAX_LANES}"),
                ));
            }
            Some(Pareto {
                against: p.against,
                caps: caps(&space, p.against, p.points),
            })
        }
    };
    let n = space.variables.len().max(1);
    let s = &wire.search;
    let spath = root().key("search");
    let samples = s.samples.unwrap_or((3 * n).max(8));
    let lane = LaneSettings {
        samples,
        evaluations: s.evaluations.unwrap_or(samples + 30 * n),
        seed: s.seed.unwrap_or(1),
        rel_tol: s.rel_tol.unwrap_or(1e-6),
        ..LaneSettings::default()
    };
    if let Err(e) = lane.validate() {
        let (field, value) = match &e {
            spamd_optimise::OptimiseError::InvalidInput { field, value, .. } => {
                (*field, value.to_string())
            }
            other => ("search", other.to_string()),
        };
        cx.report(cx.err(&spath.key(field), value, e.to_string()));
    }
    let starts = s.starts.unwrap_or(4);
    if pareto.is_none() && !(1..=MAX_LANES).contains(&starts) {
        cx.report(cx.err(
            &spath.key("starts"),
            starts,
            format!("must be in 1..={MAX_LANES}"),
        ));
    }
    if pareto.is_some() && s.starts.is_some() {
        cx.report(cx.err(
            &spath.key("starts"),
            starts,
            "a Pareto front has one lane per point (pareto.points): leave starts out",
        ));
    }
    cx.since(mark)?;
    Ok(DesignOptimisation {
        space,
        site,
        measure,
        per: wire.objective.per,
        pareto,
        lane,
        starts,
    })
}

/// The variables: known names, each once, finite bounds min < max, the
/// offset radius in one form, a source that can follow a changing sphere.
fn variables(
    cx: &Ctx,
    wire: &DesignOptimisationWire,
    common: &Common,
) -> Result<Vec<Variable>, StudyError> {
    let path = root().key("variables");
    if wire.variables.is_empty() {
        return Err(cx.err(&path, "[]", "must list at least one design variable"));
    }
    if wire.variables.len() > MAX_VARIABLES {
        return Err(cx.err(
            &path,
            format!("{} variables", wire.variables.len()),
            format!("a design optimisation takes <= {MAX_VARIABLES} variables"),
        ));
    }
    let polar = matches!(
        common.variants[0].buoy.spec.mass,
        spamd_model::MassDistribution::Offset {
            position: spamd_model::OffsetPosition::Polar { .. },
            ..
        }
    );
    let mut out: Vec<Variable> = Vec::new();
    for (i, v) in wire.variables.iter().enumerate() {
        let at = path.index(i);
        let Some(parameter) = Parameter::of(&v.name) else {
            let names: Vec<&str> = super::variables::NAMES.iter().map(|(n, _)| *n).collect();
            cx.report(cx.err(
                &at.key("name"),
                format!("\"{}\"", v.name),
                format!("must be one of {}", names.join(", ")),
            ));
            continue;
        };
        if out.iter().any(|o| o.parameter == parameter) {
            cx.report(cx.err(
                &at.key("name"),
                format!("\"{}\"", v.name),
                "is listed twice",
            ));
            continue;
        }
        if parameter.is_offset() && !polar {
            cx.report(cx.err(
                &at.key("name"),
                format!("\"{}\"", v.name),
                "needs a buoy with an offset mass in polar form (the spamd preset, or \"offset\": {\"radius_m\", \"angle_deg\"})",
            ));
            continue;
        }
        if parameter.is_geometry() && common.hydro.name() != "multipole" {
            cx.report(cx.err(
                &at.key("name"),
                format!("\"{}\"", v.name),
                format!(
                    "changes the sphere, whose coefficients only the multipole source computes (hydro.source is {})",
                    common.hydro.name()
                ),
            ));
            continue;
        }
        if !v.min.is_finite() {
            cx.report(cx.err(&at.key("min"), v.min, "must be finite"));
            continue;
        }
        if !(v.max.is_finite() && v.max > v.min) {
            cx.report(cx.err(
                &at.key("max"),
                v.max,
                format!("must be finite and > min = {}", v.min),
            ));
            continue;
        }
        out.push(Variable {
            parameter,
            min: v.min,
            max: v.max,
        });
    }
    let both = [Parameter::OffsetRadiusM, Parameter::OffsetRadiusFraction]
        .iter()
        .all(|p| out.iter().any(|v| v.parameter == *p));
    if both {
        cx.report(cx.err(
            &path,
            "buoy.offset_radius_m and buoy.offset_radius_fraction",
            "give the offset radius in one form only",
        ));
    }
    Ok(out)
}

/// Refuses bounds outside a parameter's own range (a weight-to-buoyancy
/// ratio >= 1, a negative radius): with the other variables mid-range,
/// each bound alone must give a buoy the model accepts or one that breaks
/// only a rule relating several values (an infeasible design, allowed).
fn check_bounds(cx: &Ctx, space: &DesignSpace) {
    let mid: Vec<f64> = space.values(&vec![0.5; space.variables.len()]);
    for (i, v) in space.variables.iter().enumerate() {
        for (field, bound) in [("min", v.min), ("max", v.max)] {
            let mut values = mid.clone();
            values[i] = bound;
            if let Err(Trial::Input(rule)) = space.variant(&values) {
                cx.report(cx.err(&root().key("variables").index(i).key(field), bound, rule));
            }
        }
    }
}

/// `points` caps on the descriptor `cost`, evenly spaced from above its
/// smallest value over the bounds to its largest (the descriptors grow
/// with the radius and the mass, so the box's corners bound them).
fn caps(space: &DesignSpace, cost: CostWire, points: usize) -> Vec<f64> {
    let n = space.variables.len();
    let corners = 1usize << n;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in 0..corners {
        let unit: Vec<f64> = (0..n).map(|d| ((c >> d) & 1) as f64).collect();
        if let Some(x) = space.descriptor(&space.values(&unit), cost) {
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    (1..=points)
        .map(|j| lo + (hi - lo) * j as f64 / points as f64)
        .collect()
}
