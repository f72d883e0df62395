//! The validated study and what a lane does with one trial design: build
//! it, score it (the inner problem), and read a lane's history back from
//! its records for the search.

use spamd_optimise::design::{self, LaneSettings};

use super::inner::{self, Descriptors, Site};
use super::record::{DesignOptBody, Evaluated, Origin};
use super::variables::{DesignSpace, Trial};
use super::wire::{CostWire, MeasureWire};
use crate::engine::{Record, RunContext};
use crate::study::Variant;

/// A Pareto front's lanes: one cap on the cost per lane.
#[derive(Debug, Clone)]
pub(crate) struct Pareto {
    /// The cost traded against the measure.
    pub against: CostWire,
    /// Lane j keeps the cost <= caps[j], increasing.
    pub caps: Vec<f64>,
}

/// A validated design optimisation.
#[derive(Debug, Clone)]
pub(crate) struct DesignOptimisation {
    /// The variables and the study's buoy.
    pub(super) space: DesignSpace,
    /// Where designs are scored.
    pub(super) site: Site,
    /// The measure maximised.
    pub(super) measure: MeasureWire,
    /// Per unit of this cost, if given.
    pub(super) per: Option<CostWire>,
    /// The Pareto front, if asked for.
    pub(super) pareto: Option<Pareto>,
    /// How each lane runs.
    pub(super) lane: LaneSettings,
    /// Lanes without a front.
    pub(super) starts: usize,
}

impl DesignOptimisation {
    /// Number of search lanes.
    pub(super) fn lanes(&self) -> usize {
        self.pareto.as_ref().map_or(self.starts, |p| p.caps.len())
    }

    /// Lane `lane`'s cap on the Pareto cost, if any.
    pub(super) fn cap(&self, lane: usize) -> Option<(CostWire, f64)> {
        let p = self.pareto.as_ref()?;
        Some((p.against, *p.caps.get(lane)?))
    }

    /// The objective of a scored design: the measure, per unit of cost.
    pub(super) fn objective(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        self.per_unit(scored.measure(self.measure)?, scored, d)
    }

    /// The objective the search scores: for a design that misses its
    /// limits, with every setting counted as operated.
    pub(super) fn search_objective(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        self.per_unit(scored.search_measure(self.measure)?, scored, d)
    }

    /// `m` per unit of the objective's cost, if any.
    pub(super) fn per_unit(&self, m: f64, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        let per = match self.per {
            None => return Some(m),
            Some(c) => scored.cost(c, d)?,
        };
        (per > 0.0).then_some(m / per)
    }

    /// The cost a Pareto front is drawn against, of a scored design.
    pub(super) fn front_cost(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        scored.cost(self.pareto.as_ref()?.against, d)
    }

    /// An evaluation of the design at `values` (`unit` in the cube) with
    /// nothing scored yet.
    pub(super) fn blank(
        &self,
        unit: Vec<f64>,
        values: &[f64],
        origin: Origin,
        cost_cap: Option<f64>,
    ) -> Evaluated {
        Evaluated {
            origin,
            design: self.space.named(values).into_iter().collect(),
            unit,
            cost_cap,
            objective: None,
            cost: None,
            feasible: true,
            infeasible: None,
            error: None,
            descriptors: None,
            scored: None,
        }
    }

    /// Scores the trial design at `unit` of the cube.
    pub(super) fn evaluate(
        &self,
        run: &RunContext<'_>,
        unit: Vec<f64>,
        origin: Origin,
        cost_cap: Option<f64>,
    ) -> Evaluated {
        let values = self.space.values(&unit);
        let mut e = self.blank(unit, &values, origin, cost_cap);
        match self.space.variant(&values) {
            Ok(v) => self.score_variant(run, &v, &mut e),
            Err(trial) => {
                e.feasible = false;
                e.infeasible = Some(match trial {
                    Trial::Rule(rule) => rule,
                    Trial::Input(rule) => crate::study::common::Infeasibility {
                        field: None,
                        value: None,
                        rule,
                    },
                });
            }
        }
        e
    }

    /// Fills `e` with the inner problem of `v`.
    pub(super) fn score_variant(&self, run: &RunContext<'_>, v: &Variant, e: &mut Evaluated) {
        let d = Descriptors::of(&v.buoy);
        e.descriptors = Some(d);
        match inner::score(run, &self.site, v) {
            Ok(s) => {
                e.objective = self.objective(&s, &d);
                e.cost = self.front_cost(&s, &d);
                e.scored = Some(s);
            }
            Err(err) => e.error = Some(err),
        }
    }

    /// The lane's search history from its records.
    pub(super) fn history(
        &self,
        earlier: &[Record<DesignOptBody>],
    ) -> Result<Vec<design::Evaluated>, String> {
        earlier
            .iter()
            .map(|r| {
                let e = r
                    .body()
                    .and_then(|b| b.evaluated.as_deref())
                    .ok_or_else(|| {
                        format!(
                            "case {} of this lane has no evaluated design (it failed): the lane cannot go on",
                            r.header.case
                        )
                    })?;
                let (objective, excess) = match (&e.scored, e.descriptors) {
                    (Some(s), Some(d)) if s.limit_excess > 0.0 => {
                        (self.search_objective(s, &d), s.limit_excess)
                    }
                    _ => (e.objective, 0.0),
                };
                Ok(design::Evaluated {
                    unit: e.unit.clone(),
                    objective,
                    excess,
                })
            })
            .collect()
    }
}
