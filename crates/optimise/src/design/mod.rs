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
//!    objective), until the vertex costs' standard deviation is below
//!    [`LaneSettings::rel_tol`] or the budget is spent.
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

mod lhs;
mod pareto;
mod replay;

use serde::{Deserialize, Serialize};

use crate::error::invalid;
use crate::OptimiseError;

pub use pareto::non_dominated;

/// How each lane of a design search runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LaneSettings {
    /// Latin-hypercube samples of a lane, before its local refinement.
    pub samples: usize,
    /// Evaluations of a lane, its samples included (the refinement stops
    /// there if it has not converged).
    pub evaluations: usize,
    /// Seed of the samples.
    pub seed: u64,
    /// The refinement stops when the standard deviation of its simplex's
    /// costs (objective over the best sample's) is below this.
    pub rel_tol: f64,
    /// Initial simplex step in the transformed variables u (t = sin^2 u),
    /// radians: 0.15 moves a mid-range variable by about 15 % of its range.
    pub initial_step_rad: f64,
}

impl Default for LaneSettings {
    /// 12 samples, 80 evaluations, seed 1, tolerance 1e-6, step 0.15 rad.
    fn default() -> Self {
        Self {
            samples: 12,
            evaluations: 80,
            seed: 1,
            rel_tol: 1e-6,
            initial_step_rad: 0.15,
        }
    }
}

impl LaneSettings {
    /// Checks samples >= 1, evaluations > samples, tolerance in (0, 1)
    /// and a step in (0, pi/2].
    pub fn validate(&self) -> Result<(), OptimiseError> {
        if self.samples < 1 {
            return Err(invalid("samples", 0.0, "must be >= 1"));
        }
        if self.evaluations <= self.samples {
            return Err(invalid(
                "evaluations",
                self.evaluations as f64,
                &format!(
                    "must be > samples = {} (the refinement needs evaluations)",
                    self.samples
                ),
            ));
        }
        if !(self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(invalid("rel_tol", self.rel_tol, "must be in (0, 1)"));
        }
        if !(self.initial_step_rad > 0.0 && self.initial_step_rad <= std::f64::consts::FRAC_PI_2) {
            return Err(invalid(
                "initial_step_rad",
                self.initial_step_rad,
                "must be in (0, pi/2]",
            ));
        }
        Ok(())
    }
}

/// One earlier evaluation of a lane.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// The design, in the unit cube.
    pub unit: Vec<f64>,
    /// Its objective (to maximise); `None` for a design that is infeasible
    /// or whose evaluation failed, scored as 0 (objectives are >= 0).
    pub objective: Option<f64>,
    /// How far the evaluated design misses its constraints (0 where it
    /// meets them, e.g. the relative excess of its worst limit), scored as
    /// an exact penalty: -objective / scale + 10 excess (its objective
    /// then is what it would give were its constraints ignored).
    pub excess: f64,
}

/// Which part of a lane a design comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The Latin-hypercube samples.
    Sample,
    /// The Nelder-Mead refinement.
    Refine,
}

/// What a lane does next.
#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// Evaluate this design (unit cube).
    Evaluate {
        /// The design.
        unit: Vec<f64>,
        /// Where it comes from.
        phase: Phase,
    },
    /// The refinement has converged (or stopped): the lane needs no more
    /// evaluations.
    Done {
        /// How it ended, for the record.
        note: String,
    },
}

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
