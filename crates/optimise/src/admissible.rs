//! The answer to the question a designer asks at one frequency: the best
//! passive design that meets the limits (SPEC section 9.8).
//!
//! The unconstrained global optimum ([`optimise_frequency`]) is computed
//! first. When it meets every limit it is also the constrained optimum (the
//! constrained problem's feasible set contains it and its power bounds every
//! feasible design's), so no constrained search is needed. Otherwise the
//! constrained passive search of [`constrained_frequency`] gives the
//! headline, and the unconstrained optimum and the bounds sit beside it.

use serde::Serialize;
use spamd_model::limits::{regular_checks, Admissibility, Limits};
use spamd_model::{evaluate, Buoy, HydroCoefficients, WaveCase};

use crate::constrained::ConstrainedSettings;
use crate::constrained::{constrained_frequency, ConstrainedError, ConstrainedReport};
use crate::passive::{optimise_frequency, Optimum, Problem, Settings};

/// Where the headline design came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Headline {
    /// The unconstrained optimum, which meets every limit (or no limit is
    /// set).
    Unconstrained,
    /// The constrained passive search (the unconstrained optimum violates a
    /// limit).
    Constrained,
    /// A given design, evaluated and checked, not optimised.
    Given,
}

/// The best passive design under the limits at one frequency.
#[derive(Debug, Clone, Serialize)]
pub struct AdmissibleOptimum {
    /// The headline design: the best design found that meets the limits
    /// (the least-violating one when none does; see `admissibility`).
    pub optimum: Optimum,
    /// The headline design against every limit.
    pub admissibility: Admissibility,
    /// Where the headline came from.
    pub headline: Headline,
    /// The unconstrained optimum when it is not the headline (it violates a
    /// limit), with its own checks.
    pub unconstrained: Option<Box<(Optimum, Admissibility)>>,
    /// The constrained report (bounds, duals) when the constrained search
    /// ran or `always_report` asked for it.
    pub report: Option<Box<ConstrainedReport>>,
}

/// The best passive design of `problem` (K and B free) under `limits` at
/// the frequency of `hydro`. With `always_report` the constrained report
/// (reactive and any-force bounds) is computed even when the unconstrained
/// optimum meets the limits. Errors only for invalid input.
#[allow(clippy::too_many_arguments)]
pub fn optimise_admissible(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
    limits: &Limits,
    constrained: &ConstrainedSettings,
    always_report: bool,
) -> Result<AdmissibleOptimum, ConstrainedError> {
    limits
        .validate(buoy)
        .map_err(ConstrainedError::from_limit)?;
    let free = optimise_frequency(buoy, hydro, wave, problem, settings)?;
    let checks = regular_checks(buoy, limits, &free.evaluation.response, &free.pto);
    let fixed = problem.stiffness.fixed().is_some() || problem.damping.fixed().is_some();
    if fixed {
        // K or B held: the design is checked, not searched under the limits.
        return Ok(AdmissibleOptimum {
            optimum: free,
            admissibility: checks,
            headline: Headline::Given,
            unconstrained: None,
            report: None,
        });
    }
    if limits.is_empty() || (checks.admissible && !always_report) {
        return Ok(AdmissibleOptimum {
            optimum: free,
            admissibility: checks,
            headline: Headline::Unconstrained,
            unconstrained: None,
            report: None,
        });
    }
    let report = constrained_frequency(buoy, hydro, wave, problem.tether, limits, constrained)?;
    if checks.admissible {
        return Ok(AdmissibleOptimum {
            optimum: free,
            admissibility: checks,
            headline: Headline::Unconstrained,
            unconstrained: None,
            report: Some(Box::new(report)),
        });
    }
    let p = &report.passive;
    let evaluation = evaluate(buoy, hydro, &p.pto, wave)?;
    let (lower, upper) = problem.tether.at_bounds(p.pto.tether_length_m);
    let optimum = Optimum {
        pto: p.pto,
        power_w: evaluation.response.power.total_w,
        rcw: evaluation.rcw,
        evaluations: free.evaluations + p.evaluations,
        status: p.status,
        evaluation,
        at_lower_tether_bound: lower,
        at_upper_tether_bound: upper,
        note: p.note.clone(),
    };
    let admissibility = regular_checks(buoy, limits, &optimum.evaluation.response, &optimum.pto);
    let mut optimum = optimum;
    if !admissibility.admissible {
        optimum.note = Some(infeasible_note(&admissibility));
    }
    Ok(AdmissibleOptimum {
        optimum,
        admissibility,
        headline: Headline::Constrained,
        unconstrained: Some(Box::new((free, checks))),
        report: Some(Box::new(report)),
    })
}

/// Why an optimum is not admissible: no design found meets the limits.
pub(crate) fn infeasible_note(a: &Admissibility) -> String {
    let names: Vec<&str> = a.violated.iter().map(|n| n.as_str()).collect();
    format!(
        "no design found meets the limits ({} missed; largest excess {:.3e} of the bound): the least-violating design found",
        names.join(", "),
        a.violation()
    )
}
