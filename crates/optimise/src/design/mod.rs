//! The outer search of a design optimisation: which design to evaluate
//! next, given the designs a search lane has evaluated so far.
//!
//! A design is a point of the unit cube [0, 1]^n (the caller maps it onto
//! its variables' bounds). A search is split into independent *lanes*.
//! Each lane spends a fixed budget of evaluations:
//!
//! 1. a Latin hypercube of [`LaneSettings::samples`] points, drawn from a
//!    ChaCha8 stream keyed by the seed and the lane (the same designs on
//!    every machine);
//! 2. argmin's Nelder-Mead from the lane's best sample, in the variables
//!    u with t = sin^2 u (the bounds hold by construction, as the PTO
//!    searches hold theirs), minimising -objective / (best sample's
//!    objective), restarted until a run gains no more than
//!    [`LaneSettings::rel_tol`] or the budget is spent; variables that
//!    reach a bound are held on it when that is no worse, and the later
//!    runs search the others (docs/SPEC.md section 8, outer search).
//!
//! [`next`] is a pure function of the lane's history: it replays the
//! search, answering every evaluation the history holds from it, and
//! returns the first design the history does not hold. A run that stops
//! and resumes, or computes lanes on other machines, follows the same
//! path; a history that does not match the replay is an error (records
//! edited or from another version).
//!
//! A lane may carry a cheap constraint (a Pareto lane's cap on a design
//! descriptor): a design that violates it is scored 1 + violation without
//! being evaluated, so it costs no evaluation. A constraint known only
//! after the evaluation (the design's limits) is its
//! [`Evaluated::excess`], an exact penalty on its cost.

mod lane;
mod lhs;
mod pareto;
mod replay;

use crate::error::invalid;
use crate::OptimiseError;

pub use lane::{Evaluated, LaneSettings, Next, Phase};
pub use pareto::non_dominated;

/// The next design of lane `lane` of a search in `dims` variables, given
/// the lane's `history` in evaluation order, under the cheap constraint
/// `violation` (0 where met). Errors for invalid settings and for a
/// history the replay does not reproduce.
pub fn next(
    lane: usize,
    dims: usize,
    settings: &LaneSettings,
    history: &[Evaluated],
    violation: &dyn Fn(&[f64]) -> f64,
) -> Result<Next, OptimiseError> {
    settings.validate()?;
    if dims == 0 {
        return Err(invalid("variables", 0.0, "must list at least one"));
    }
    let samples = lhs::latin_hypercube(settings.seed, lane, settings.samples, dims);
    for (i, (h, s)) in history.iter().zip(&samples).enumerate() {
        if !replay::same(&h.unit, s) {
            return Err(invalid(
                "history",
                i as f64,
                "is not the lane's sample there (records of another study or version)",
            ));
        }
    }
    if history.len() < samples.len() {
        return Ok(Next::Evaluate {
            unit: samples[history.len()].clone(),
            phase: Phase::Sample,
        });
    }
    if history.len() >= settings.evaluations {
        return Ok(Next::Done {
            note: format!(
                "stopped at its budget of {} evaluations",
                settings.evaluations
            ),
        });
    }
    replay::refine(settings, history, samples.len(), violation)
}

#[cfg(test)]
mod tests;
