//! What a lane is told and tells: its settings, its evaluated designs,
//! and what it does next.

use serde::{Deserialize, Serialize};

use crate::error::invalid;
use crate::OptimiseError;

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
