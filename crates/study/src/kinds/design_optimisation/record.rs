//! The record of one outer evaluation: which lane and step, the design,
//! whether it is feasible, its cost proxies and its inner problem.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spamd_optimise::design::Phase;

use super::inner::{Descriptors, Scored};
use crate::study::common::Infeasibility;

/// What a case of the search is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Slot {
    /// Evaluation `step` of search lane `lane`.
    Search {
        /// The lane.
        lane: usize,
        /// Its evaluation, from 0.
        step: usize,
    },
    /// The study's buoy as written, scored the same way.
    Reference,
}

/// Where a design of a record comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Origin {
    /// A Latin-hypercube sample of its lane.
    Sample,
    /// The lane's Nelder-Mead refinement.
    Refine,
    /// The study's buoy as written.
    Reference,
}

impl From<Phase> for Origin {
    fn from(p: Phase) -> Self {
        match p {
            Phase::Sample => Origin::Sample,
            Phase::Refine => Origin::Refine,
        }
    }
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Evaluated {
    /// Where it comes from.
    pub origin: Origin,
    /// The variables, by name, in their units.
    pub design: BTreeMap<String, f64>,
    /// The design as a point of the unit cube of the bounds, in variable
    /// order (the search's own coordinates).
    pub unit: Vec<f64>,
    /// The cap on the Pareto cost its lane holds it to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_cap: Option<f64>,
    /// The objective (the maximised measure, per unit of cost if asked);
    /// absent for an infeasible design or a failed inner problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<f64>,
    /// The Pareto cost of the design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// The design builds (static and geometry rules).
    pub feasible: bool,
    /// The rule it breaks, when it does not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub infeasible: Option<Infeasibility>,
    /// Why its inner problem failed, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Cost proxies (feasible designs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub descriptors: Option<Descriptors>,
    /// The inner problem (feasible designs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scored: Option<Scored>,
}

/// One case's record body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct DesignOptBody {
    /// The search lane (absent for the reference).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lane: Option<usize>,
    /// The evaluation of the lane, from 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<usize>,
    /// The design evaluated; absent when the lane had converged before
    /// this step (nothing was computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evaluated: Option<Box<Evaluated>>,
    /// How the lane ended, on the steps after it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lane_done: Option<String>,
}

impl DesignOptBody {
    /// The design, when it is feasible, admissible and scored: what the
    /// search may report.
    pub fn admissible(&self) -> Option<&Evaluated> {
        self.evaluated
            .as_deref()
            .filter(|e| e.objective.is_some() && e.scored.as_ref().is_some_and(|s| s.admissible))
    }
}
