//! The best single setting for a sea state under statistical limits (SPEC
//! section 10.9).
//!
//! The unconstrained optimum is found first; when every limit's statistic
//! ([`SeaStatistic`]) meets its bound it is the answer. Otherwise the
//! limits are constraints of the search, not a filter: the scan over L of
//! the unconstrained search on a quadratic penalty of the violations, then
//! the augmented Lagrangian of `augmented.rs` from each of the best scan
//! points, the best design meeting the limits being the answer (the least
//! violating one when none does).

use std::cell::{Cell, RefCell};

use serde::Serialize;
use spamd_model::limits::{Admissibility, Limits, SeaStatistic};
use spamd_model::sea::{DiscreteSea, SeaDragSettings};
use spamd_model::{Buoy, DepthFactor, HydroCoefficients, ModelError, PtoSettings};

use super::augmented::{solved, Augmented, Found, MU_START};
use super::{
    finish, optimise_sea_state_from, scan, Refiner, Scanned, SeaSearch, SeaStateOptimum,
    SeaStateSettings,
};
use crate::admissible::Headline;
use crate::error::OptimiseError;
use crate::passive::Problem;
use crate::search::Tracked;

/// The limits a sea-state design is held to and the statistic they bound.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct SeaLimits {
    /// The limits (amplitudes of regular waves become statistics here).
    pub limits: Limits,
    /// Which statistic of each limited quantity is held to its bound.
    pub statistic: SeaStatistic,
}

/// The best setting found for one sea state under its limits.
#[derive(Debug, Clone, Serialize)]
pub struct AdmissibleSeaOptimum {
    /// The headline: the best setting found that meets the limits (the
    /// least-violating one when none does; see `admissibility`).
    pub optimum: SeaStateOptimum,
    /// The headline against every limit.
    pub admissibility: Admissibility,
    /// Whether the headline is the unconstrained optimum.
    pub headline: Headline,
    /// The unconstrained optimum when it violates a limit, with its checks.
    pub unconstrained: Option<Box<(SeaStateOptimum, Admissibility)>>,
}

/// The checks of `limits` for `pto` in `sea` (the design's own drag fixed
/// point with `drag`).
pub fn sea_checks(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    limits: &SeaLimits,
) -> Result<Admissibility, ModelError> {
    let (system, solution) = solved(buoy, hydro, sea, pto, drag)?;
    Ok(system.limit_checks(buoy, &solution, &limits.limits, limits.statistic))
}

/// [`optimise_sea_state`](super::optimise_sea_state) under `limits` (module docs). Errors only for
/// invalid input, including limits that do not fit the buoy.
#[allow(clippy::too_many_arguments)]
pub fn optimise_sea_state_admissible(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    problem: &Problem,
    settings: &SeaStateSettings,
    limits: &SeaLimits,
) -> Result<AdmissibleSeaOptimum, OptimiseError> {
    optimise_admissible_from(
        buoy,
        hydro,
        sea,
        drag,
        depth_factor,
        problem,
        settings,
        limits,
        None,
    )
}

/// [`optimise_sea_state_admissible`], or with `from` (an optimum of the same
/// sea on another quadrature) only local refinements from its designs.
#[allow(clippy::too_many_arguments)]
pub(crate) fn optimise_admissible_from(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    problem: &Problem,
    settings: &SeaStateSettings,
    limits: &SeaLimits,
    from: Option<&AdmissibleSeaOptimum>,
) -> Result<AdmissibleSeaOptimum, OptimiseError> {
    limits.limits.validate(buoy)?;
    limits.statistic.validate()?;
    let free_start = from.map(|f| match &f.unconstrained {
        Some(u) => u.0.pto,
        None => f.optimum.pto,
    });
    let free = optimise_sea_state_from(
        buoy,
        hydro,
        sea,
        drag,
        depth_factor,
        problem,
        settings,
        free_start,
    )?;
    let free_checks = sea_checks(buoy, hydro, sea, &free.pto, drag, limits)?;
    if limits.limits.is_empty() || free_checks.admissible {
        return Ok(AdmissibleSeaOptimum {
            optimum: free,
            admissibility: free_checks,
            headline: Headline::Unconstrained,
            unconstrained: None,
        });
    }
    let run = Augmented {
        search: SeaSearch {
            buoy,
            hydro,
            sea,
            problem,
            settings,
        },
        drag,
        depth_factor,
        limits: &limits.limits,
        statistic: limits.statistic,
        scale_w: free.response.mean_power_w.abs().max(1.0),
        evaluations: Cell::new(0),
        basins: RefCell::new(Vec::new()),
    };
    // The global stage: the scan over L on the quadratic penalty, then the
    // multipliers from each of the best scan points (or from `from`'s
    // design on a finer quadrature).
    let starts: Vec<PtoSettings> = match from {
        Some(f) => vec![f.optimum.pto],
        None => {
            let tracked = Tracked::new(run.merit(MU_START, Vec::new()));
            let scanned = scan(&tracked, &run.search, Refiner::PenalisedNewton);
            run.count(tracked.evaluations());
            match scanned {
                Scanned::Lengths { points, seeds } => points
                    .into_iter()
                    .take(settings.refine_starts * seeds)
                    .map(|p| p.0)
                    .collect(),
                Scanned::Fixed(status, note) => {
                    vec![finish(&tracked, problem, status, note.as_ref())?]
                }
            }
        }
    };
    let mut chosen: Option<Found> = None;
    for start in starts {
        let beat = chosen
            .as_ref()
            .filter(|c| c.judged.feasible())
            .map(|c| c.judged.response.mean_power_w);
        let Some(found) = run.from(start, beat)? else {
            continue;
        };
        if chosen.as_ref().is_none_or(|c| found.better_than(c)) {
            chosen = Some(found);
        }
    }
    let Some(Found {
        judged,
        status,
        mut note,
    }) = chosen
    else {
        unreachable!("a scan gives at least one start")
    };
    let evaluations = run.evaluations.get();
    let (best, response, admissibility) = (judged.pto, judged.response, judged.checks);
    if !admissibility.admissible {
        note = Some(crate::admissible::infeasible_note(&admissibility));
    }
    let (lower, upper) = problem.tether.at_bounds(best.tether_length_m);
    let optimum = SeaStateOptimum {
        pto: best,
        response,
        evaluations: free.evaluations + evaluations,
        status,
        at_lower_tether_bound: lower,
        at_upper_tether_bound: upper,
        note,
    };
    Ok(AdmissibleSeaOptimum {
        optimum,
        admissibility,
        headline: Headline::Constrained,
        unconstrained: Some(Box::new((free, free_checks))),
    })
}
