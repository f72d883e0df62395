//! The augmented Lagrangian of a sea state under statistical limits (SPEC
//! section 10.9): the merit, the multiplier updates and the choice between
//! the designs they pass through.
//!
//! With c_k = s_k / (l_k (1 - 1e-6)) - 1 the relative violation of limit k
//! (limits tightened by a relative margin of 1e-6) the merit is
//!
//!   P - P_free sum_k psi(c_k, lambda_k),
//!   psi = (max(0, lambda + mu c)^2 - lambda^2) / (2 mu),
//!
//! a quadratic penalty while every multiplier is zero. From a start, Newton
//! (K, B, L) refinements alternate with the updates lambda_k <- max(0,
//! lambda_k + mu c_k), mu growing tenfold when the largest violation does
//! not fall fourfold, until no multiplier moves by more than mu x 1e-7
//! (every active limit met to 1e-7, an inactive one with a zero
//! multiplier), or a multiplier passes 1e4 (no design meets the limits: the
//! merit is then all penalty and its optimum the least violating design).
//!
//! Why not the penalised Nelder-Mead of earlier versions: a penalty weight
//! large enough to meet the limits makes a ridge that the simplex crawls
//! along (1,000 to 90,000 merit evaluations per cell on the example site);
//! the multipliers meet the limits at a moderate mu, where the merit is
//! smooth at the constrained optimum and Newton converges in a few
//! iterations of ten evaluations each.

use std::cell::{Cell, RefCell};

use spamd_model::limits::{Admissibility, Limits, SeaStatistic};
use spamd_model::sea::{DiscreteSea, SeaDragSettings, SeaResponse, SeaSolution, SeaSystem};
use spamd_model::{Buoy, DepthFactor, HydroCoefficients, ModelError, PtoSettings};

use super::{finish, refine_from, SeaPower, SeaSearch};
use crate::error::OptimiseError;
use crate::passive::Status;
use crate::search::{Objective, Tracked};

/// Relative tightening of the limits inside the merit.
const MARGIN: f64 = 1e-6;

/// The penalty parameter mu of the global stage (the quadratic penalty
/// 1e2 max(0, c)^2 of earlier versions).
pub(super) const MU_START: f64 = 2e2;

/// Largest penalty parameter: past it the merit is too stiff for the
/// finite differences of the Newton refinement.
const MU_MAX: f64 = 2e8;

/// Converged when no multiplier moves by more than mu times this.
const MULTIPLIER_TOL: f64 = 1e-7;

/// A multiplier past this (per unit relative violation, in units of the
/// unconstrained power) says no design meets the limits.
const LAMBDA_MAX: f64 = 1e4;

/// Two quadratic-penalty optima are the same basin's when their L agree to
/// this fraction of the range, their B to this relative difference and
/// their merits to 1e-6.
const BASIN_TOL: f64 = 1e-3;

/// Most multiplier updates from one start.
const MAX_UPDATES: usize = 40;

/// A design meets the (untightened) limits when every relative violation
/// of the tightened ones is at most this: the 1e-6 margin less round-off.
const FEASIBLE: f64 = 0.9e-6;

/// The relative violations c_k of the tightened limits, in the order of
/// the checks.
fn violations(checks: &Admissibility) -> Vec<f64> {
    checks
        .checks
        .iter()
        .map(|c| c.value / (c.limit * (1.0 - MARGIN)) - 1.0)
        .collect()
}

/// The largest of relative violations `c`, 0 when all are met.
fn largest(c: &[f64]) -> f64 {
    c.iter().fold(0.0f64, |m, &ck| m.max(ck))
}

/// The augmented-Lagrangian term of one limit (module docs).
fn psi(c: f64, lambda: f64, mu: f64) -> f64 {
    if lambda + mu * c > 0.0 {
        lambda * c + 0.5 * mu * c * c
    } else {
        -0.5 * lambda * lambda / mu
    }
}

/// Sea-state power minus the augmented-Lagrangian terms of the limits.
pub(super) struct Merit<'a> {
    power: SeaPower<'a>,
    limits: &'a Limits,
    statistic: SeaStatistic,
    scale_w: f64,
    mu: f64,
    /// The multipliers, in the order of the checks (zero past the end).
    lambda: Vec<f64>,
}

impl Objective for Merit<'_> {
    fn power_w(&self, pto: &PtoSettings) -> f64 {
        // One fixed point for the power and the checks, by the fast
        // objective where it can (the model's solve otherwise).
        let Some((power_w, checks)) = self
            .power
            .power_and_checks(pto, self.limits, self.statistic)
        else {
            return f64::NAN;
        };
        let penalty: f64 = violations(&checks)
            .iter()
            .enumerate()
            .map(|(k, &c)| psi(c, self.lambda.get(k).copied().unwrap_or(0.0), self.mu))
            .sum();
        power_w - self.scale_w * penalty
    }
}

/// A design with its response and checks from one drag fixed point solved
/// from scratch.
pub(super) struct Judged {
    /// The design.
    pub pto: PtoSettings,
    /// Its response, with the caller's drag settings.
    pub response: SeaResponse,
    /// Its checks.
    pub checks: Admissibility,
    /// The relative violations of the tightened limits.
    violations: Vec<f64>,
}

impl Judged {
    /// The largest relative violation of the tightened limits (<= 0 when
    /// all are met).
    fn violation(&self) -> f64 {
        largest(&self.violations)
    }

    /// Whether the design meets the untightened limits.
    pub fn feasible(&self) -> bool {
        self.violation() <= FEASIBLE
    }
}

/// The design one start of the augmented Lagrangian ends on.
pub(super) struct Found {
    /// The design, judged.
    pub judged: Judged,
    /// How its last refinement ended.
    pub status: Status,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
}

impl Found {
    /// A design meeting the limits beats one that does not; of two that
    /// do, the more powerful; of two that do not, the less violating.
    pub fn better_than(&self, other: &Found) -> bool {
        match (self.judged.feasible(), other.judged.feasible()) {
            (true, false) => true,
            (true, true) => self.judged.response.mean_power_w > other.judged.response.mean_power_w,
            (false, false) => self.judged.violation() < other.judged.violation(),
            (false, true) => false,
        }
    }
}

/// One constrained sea-state problem: what the merits and the refinements
/// need, and the evaluations spent so far.
pub(super) struct Augmented<'a> {
    /// The design, its sea and the search's variables and settings.
    pub search: SeaSearch<'a>,
    /// The caller's drag settings.
    pub drag: &'a SeaDragSettings,
    /// The depth factor of the reported response.
    pub depth_factor: DepthFactor,
    /// The limits.
    pub limits: &'a Limits,
    /// The statistic the limits bound.
    pub statistic: SeaStatistic,
    /// P_free, W: the scale of the penalty terms.
    pub scale_w: f64,
    /// Merit evaluations so far.
    pub evaluations: Cell<usize>,
    /// The quadratic penalty's optima (and merits) of the starts followed.
    pub basins: RefCell<Vec<(PtoSettings, f64)>>,
}

/// The system of `pto` in `sea` and its drag fixed point from scratch (as
/// [`spamd_model::sea::solve_sea_response`] solves it).
pub(super) fn solved(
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

impl<'a> Augmented<'a> {
    /// The merit with penalty parameter `mu` and multipliers `lambda`.
    pub fn merit(&self, mu: f64, lambda: Vec<f64>) -> Merit<'a> {
        Merit {
            power: SeaPower::new(
                self.search.buoy,
                self.search.hydro,
                self.search.sea,
                self.drag,
            ),
            limits: self.limits,
            statistic: self.statistic,
            scale_w: self.scale_w,
            mu,
            lambda,
        }
    }

    /// Adds `n` to the evaluations spent.
    pub fn count(&self, n: usize) {
        self.evaluations.set(self.evaluations.get() + n);
    }

    fn judge(&self, pto: &PtoSettings) -> Result<Judged, OptimiseError> {
        let cx = &self.search;
        let (system, solution) = solved(cx.buoy, cx.hydro, cx.sea, pto, self.drag)?;
        let checks = system.limit_checks(cx.buoy, &solution, self.limits, self.statistic);
        Ok(Judged {
            pto: *pto,
            response: system.statistics(cx.buoy, &solution, self.depth_factor),
            violations: violations(&checks),
            checks,
        })
    }

    /// A Newton refinement of `merit` from `start`: the design it ends on,
    /// its merit and how it ended.
    fn refine(
        &self,
        merit: Merit<'a>,
        start: PtoSettings,
    ) -> Result<(PtoSettings, f64, Status, Option<String>), OptimiseError> {
        let tracked = Tracked::new(merit);
        let p0 = tracked.power(start);
        let (_, status, note) = refine_from(&tracked, &self.search, (start, p0), 1e3);
        self.count(tracked.evaluations());
        let best = finish(&tracked, self.search.problem, status, note.as_ref())?;
        Ok((best, tracked.power(best), status, note))
    }

    /// The augmented Lagrangian from `start` (module docs): the best of the
    /// designs it passes through; `None` when the quadratic penalty's
    /// optimum from `start` shows this start cannot do better than an
    /// earlier one: it is an earlier start's (the same basin, whose
    /// multipliers have been followed), or its merit is at most `beat`, the
    /// power of a design meeting the limits found from another start (that
    /// optimum bounds the power of every design of its basin meeting the
    /// limits, which cost no penalty).
    pub fn from(
        &self,
        start: PtoSettings,
        beat: Option<f64>,
    ) -> Result<Option<Found>, OptimiseError> {
        let mut mu = MU_START;
        let mut lambda: Vec<f64> = Vec::new();
        let (mut best, merit, status, note) = self.refine(self.merit(mu, Vec::new()), start)?;
        let (lmin, lmax) = self.search.problem.tether.range_m();
        let same = |(p, m): &(PtoSettings, f64)| {
            (p.tether_length_m - best.tether_length_m).abs() <= BASIN_TOL * (lmax - lmin).max(1.0)
                && (p.damping_n_s_m - best.damping_n_s_m).abs()
                    <= BASIN_TOL * p.damping_n_s_m.abs().max(best.damping_n_s_m.abs())
                && (m - merit).abs() <= 1e-6 * m.abs().max(merit.abs())
        };
        if beat.is_some_and(|p| merit <= p) || self.basins.borrow().iter().any(same) {
            return Ok(None);
        }
        self.basins.borrow_mut().push((best, merit));
        let mut chosen = Found {
            judged: self.judge(&best)?,
            status,
            note,
        };
        let mut c = chosen.judged.violations.clone();
        let mut violation = f64::INFINITY;
        for _ in 0..MAX_UPDATES {
            lambda.resize(c.len(), 0.0);
            let mut moved = 0.0f64;
            for (l, &ck) in lambda.iter_mut().zip(&c) {
                let updated = (*l + mu * ck).max(0.0);
                moved = moved.max((updated - *l).abs());
                *l = updated;
            }
            if moved <= mu * MULTIPLIER_TOL || lambda.iter().any(|&l| l > LAMBDA_MAX) {
                break;
            }
            let now = largest(&c);
            if now > 0.25 * violation && mu < MU_MAX {
                mu *= 10.0;
            }
            violation = now;
            let (next, _, status, note) = self.refine(self.merit(mu, lambda.clone()), best)?;
            best = next;
            let found = Found {
                judged: self.judge(&best)?,
                status,
                note,
            };
            c.clone_from(&found.judged.violations);
            if found.better_than(&chosen) {
                chosen = found;
            }
        }
        Ok(Some(chosen))
    }
}
