//! The best single setting for a sea state under statistical limits (SPEC
//! section 10.9).
//!
//! The unconstrained optimum is found first; when every limit's statistic
//! ([`SeaStatistic`]) meets its bound it is the answer. Otherwise the
//! limits are constraints of the search, not a filter: the sea-state power
//! minus a quadratic penalty of the relative violations (limits tightened
//! by a relative margin of 1e-6), maximised with the same scan over L and
//! (K, B, L) refinements as the unconstrained search at the first penalty
//! weight, then refined from the best design at each larger weight.

use serde::Serialize;
use spamd_model::limits::{Admissibility, Limits, SeaStatistic};
use spamd_model::sea::{DiscreteSea, SeaDragSettings, SeaResponse, SeaSolution, SeaSystem};
use spamd_model::{Buoy, DepthFactor, HydroCoefficients, ModelError, PtoSettings};

use super::{
    finish, optimise_sea_state_from, search, Refiner, SeaPower, SeaStateOptimum, SeaStateSettings,
};
use crate::admissible::Headline;
use crate::error::OptimiseError;
use crate::passive::Problem;
use crate::search::{Objective, Tracked};

/// The penalty weights, smallest first.
const PENALTIES: [f64; 4] = [1e2, 1e4, 1e6, 1e8];

/// Relative tightening of the limits inside the penalty.
const MARGIN: f64 = 1e-6;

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

/// The system of `pto` in `sea` and its drag fixed point from scratch (as
/// [`spamd_model::sea::solve_sea_response`] solves it).
fn solved(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
) -> Result<(SeaSystem, SeaSolution), ModelError> {
    drag.validate()?;
    let system = SeaSystem::new(buoy, hydro, sea, pto)?;
    let solution = system
        .solve(drag, None)
        .ok_or_else(|| ModelError::InvalidDesign("singular impedance matrix".into()))?;
    Ok((system, solution))
}

/// Sea-state power minus the penalty of the limits' violations.
struct Merit<'a> {
    power: SeaPower<'a>,
    limits: &'a SeaLimits,
    scale_w: f64,
    penalty: f64,
}

impl Objective for Merit<'_> {
    fn power_w(&self, pto: &PtoSettings) -> f64 {
        // One fixed point for the power and the checks, by the fast
        // objective where it can (the model's solve otherwise).
        let Some((power_w, checks)) =
            self.power
                .power_and_checks(pto, &self.limits.limits, self.limits.statistic)
        else {
            return f64::NAN;
        };
        let excess: f64 = checks
            .checks
            .iter()
            .map(|c| {
                (c.value / (c.limit * (1.0 - MARGIN)) - 1.0)
                    .max(0.0)
                    .powi(2)
            })
            .sum();
        power_w - self.scale_w * self.penalty * excess
    }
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
    let merit = |penalty: f64| Merit {
        power: SeaPower::new(buoy, hydro, sea, drag),
        limits,
        scale_w: free.response.mean_power_w.abs().max(1.0),
        penalty,
    };
    let tracked = Tracked::new(merit(PENALTIES[0]));
    let start = from.map(|f| (f.optimum.pto, tracked.power(f.optimum.pto)));
    let (mut status, mut note) = search(
        &tracked,
        buoy,
        hydro,
        sea,
        problem,
        settings,
        start,
        Refiner::NelderMead,
    );
    let mut evaluations = tracked.evaluations();
    let mut best = finish(&tracked, problem, status, note.as_ref())?;
    // Every stage's design competes (a later stage can leave a feasible
    // basin the earlier one found): the best feasible one, else the least
    // violating.
    // The response and the checks from one fixed point.
    let judge = |pto: &PtoSettings| -> Result<(SeaResponse, Admissibility), OptimiseError> {
        let (system, solution) = solved(buoy, hydro, sea, pto, drag)?;
        Ok((
            system.statistics(buoy, &solution, depth_factor),
            system.limit_checks(buoy, &solution, &limits.limits, limits.statistic),
        ))
    };
    let better = |a: &(SeaResponse, Admissibility), b: &(SeaResponse, Admissibility)| match (
        a.1.admissible,
        b.1.admissible,
    ) {
        (true, false) => true,
        (true, true) => a.0.mean_power_w > b.0.mean_power_w,
        (false, false) => a.1.violation() < b.1.violation(),
        (false, true) => false,
    };
    let mut chosen = (best, judge(&best)?, status, note.clone());
    for &penalty in &PENALTIES[1..] {
        // A fresh record per weight: merits of different weights differ.
        let stage = Tracked::new(merit(penalty));
        let p0 = stage.power(best);
        (status, note) = search(
            &stage,
            buoy,
            hydro,
            sea,
            problem,
            settings,
            Some((best, p0)),
            Refiner::NelderMead,
        );
        evaluations += stage.evaluations();
        best = finish(&stage, problem, status, note.as_ref())?;
        let verdict = judge(&best)?;
        if !better(&chosen.1, &verdict) {
            chosen = (best, verdict, status, note.clone());
        }
    }
    let (best, (response, admissibility), status, mut note) = chosen;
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
