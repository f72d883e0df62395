//! `design_optimisation`: the best design over continuous variables (hull
//! radius, submergence, mass distribution, ...) for a frequency band or a
//! site, under the study's limits; or the Pareto front of the objective
//! against a cost proxy (docs/SPEC.md section 8.7).
//!
//! Every outer evaluation is a case: lanes of the search
//! ([`spamd_optimise::design`]) are the engine's lanes, so a lane's next
//! design is planned from its records on disk, and `--resume`, `--shard`
//! (whole lanes) and `merge` work as for any study. At each trial design
//! the inner problem is the optimal (K, B, L) per frequency or sea state
//! under the limits ([`inner`]). The study's buoy as written is scored
//! the same way, as the reference the summary compares the optimum with.

mod figures;
mod inner;
mod record;
mod summary;
mod validate;
mod variables;
mod wire;

use spamd_optimise::design::{self, LaneSettings, Next};

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::kinds::sea_states::{frequencies_unused, site_objective_rule};
use crate::kinds::{Kind, StudyKind};
use crate::study::{Common, Ctx, Layout, Variant};

use inner::{Descriptors, Site};
use record::{DesignOptBody, Evaluated, Origin, Slot};
use summary::DesignOptSummary;
use variables::{DesignSpace, Trial};
use wire::{CostWire, DesignOptimisationWire, MeasureWire};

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
    space: DesignSpace,
    /// Where designs are scored.
    site: Site,
    /// The measure maximised.
    measure: MeasureWire,
    /// Per unit of this cost, if given.
    per: Option<CostWire>,
    /// The Pareto front, if asked for.
    pareto: Option<Pareto>,
    /// How each lane runs.
    lane: LaneSettings,
    /// Lanes without a front.
    starts: usize,
}

impl DesignOptimisation {
    /// Number of search lanes.
    fn lanes(&self) -> usize {
        self.pareto.as_ref().map_or(self.starts, |p| p.caps.len())
    }

    /// Lane `lane`'s cap on the Pareto cost, if any.
    fn cap(&self, lane: usize) -> Option<(CostWire, f64)> {
        let p = self.pareto.as_ref()?;
        Some((p.against, *p.caps.get(lane)?))
    }

    /// The objective of a scored design: the measure, per unit of cost.
    fn objective(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        self.per_unit(scored.measure(self.measure)?, scored, d)
    }

    /// The objective the search scores: for a design that misses its
    /// limits, with every setting counted as operated.
    fn search_objective(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        self.per_unit(scored.search_measure(self.measure)?, scored, d)
    }

    /// `m` per unit of the objective's cost, if any.
    fn per_unit(&self, m: f64, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        let per = match self.per {
            None => return Some(m),
            Some(CostWire::PtoForceRating) => scored.pto_force_rating_n,
            Some(c) => d.cost(c)?,
        };
        (per > 0.0).then_some(m / per)
    }

    /// The cost a Pareto front is drawn against, of a scored design.
    fn front_cost(&self, scored: &inner::Scored, d: &Descriptors) -> Option<f64> {
        match self.pareto.as_ref()?.against {
            CostWire::PtoForceRating => Some(scored.pto_force_rating_n),
            c => d.cost(c),
        }
    }

    /// An evaluation of the design at `values` (`unit` in the cube) with
    /// nothing scored yet.
    fn blank(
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
    fn evaluate(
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
    fn score_variant(&self, run: &RunContext<'_>, v: &Variant, e: &mut Evaluated) {
        let d = Descriptors::of(v);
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
    fn history(&self, earlier: &[Record<DesignOptBody>]) -> Result<Vec<design::Evaluated>, String> {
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

impl Kind for DesignOptimisation {
    const KIND: StudyKind = StudyKind::DesignOptimisation;
    const TITLE: &'static str = "design optimisation";
    type Wire = DesignOptimisationWire;
    type Item = Slot;
    type Body = DesignOptBody;
    type Digest = DesignOptSummary;
    type Summary = DesignOptSummary;
    type Shared = ();

    fn schema_rules() -> serde_json::Value {
        serde_json::json!([
            { "properties": { "variables": { "minItems": 1 } } },
            site_objective_rule(serde_json::json!({
                "properties": { "objective": { "properties": { "maximise": { "const": "annual_energy" } } } },
            })),
        ])
    }

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        let layout = Layout::single();
        Ok(match (&wire.sea_states, wire.objective.maximise) {
            (Some(s), MeasureWire::AnnualEnergy) => match frequencies_unused(s) {
                Some(why) => layout.without_frequencies(why),
                None => layout,
            },
            _ => layout,
        })
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        validate::validate(cx, wire, common)
    }

    fn warnings(&self) -> Vec<String> {
        match &self.site {
            Site::Seas(sea) => sea.occurrence_note.iter().cloned().collect(),
            Site::Band => Vec::new(),
        }
    }

    fn items_per_variant(&self, _common: &Common) -> usize {
        self.lanes() * self.lane.evaluations + 1
    }

    fn items(&self, _common: &Common, _variant: &Variant) -> Vec<Slot> {
        let mut out: Vec<Slot> = (0..self.lanes())
            .flat_map(|lane| {
                (0..self.lane.evaluations).map(move |step| Slot::Search { lane, step })
            })
            .collect();
        out.push(Slot::Reference);
        out
    }

    fn lane(&self, item: &Slot) -> Option<usize> {
        match item {
            Slot::Search { lane, .. } => Some(*lane),
            Slot::Reference => None,
        }
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        shared: &(),
        variant: &Variant,
        item: &Slot,
    ) -> Result<DesignOptBody, String> {
        self.run_in_lane(run, shared, variant, item, &[])
    }

    fn run_in_lane(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        item: &Slot,
        earlier: &[Record<DesignOptBody>],
    ) -> Result<DesignOptBody, String> {
        let (lane, step) = match *item {
            Slot::Reference => {
                // The study's buoy itself (its own tether range and
                // limits), not rebuilt from the variables.
                let values = self.space.reference_values();
                let unit = self.space.unit_of(&values);
                let mut e = self.blank(unit, &values, Origin::Reference, None);
                self.score_variant(run, variant, &mut e);
                return Ok(DesignOptBody {
                    lane: None,
                    step: None,
                    evaluated: Some(Box::new(e)),
                    lane_done: None,
                });
            }
            Slot::Search { lane, step } => (lane, step),
        };
        let done = |note: String| DesignOptBody {
            lane: Some(lane),
            step: Some(step),
            evaluated: None,
            lane_done: Some(note),
        };
        if let Some(note) = earlier
            .iter()
            .find_map(|r| r.body().and_then(|b| b.lane_done.clone()))
        {
            return Ok(done(note));
        }
        let history = self.history(earlier)?;
        let cap = self.cap(lane);
        let violation = |unit: &[f64]| match cap {
            Some((cost, c)) => self
                .space
                .descriptor(&self.space.values(unit), cost)
                .map_or(0.0, |x| (x / c - 1.0).max(0.0)),
            None => 0.0,
        };
        let dims = self.space.variables.len();
        match design::next(lane, dims, &self.lane, &history, &violation)
            .map_err(|e| e.to_string())?
        {
            Next::Done { note } => Ok(done(note)),
            Next::Evaluate { unit, phase } => {
                let e = self.evaluate(run, unit, phase.into(), cap.map(|c| c.1));
                Ok(DesignOptBody {
                    lane: Some(lane),
                    step: Some(step),
                    evaluated: Some(Box::new(e)),
                    lane_done: None,
                })
            }
        }
    }

    fn score(&self, body: &DesignOptBody) -> Option<(f64, String)> {
        let e = body.admissible()?;
        if e.origin == Origin::Reference {
            return None;
        }
        let x = e.objective?;
        Some((x, format!("best {}", summary::objective_text(self, x))))
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<DesignOptBody>],
    ) -> DesignOptSummary {
        summary::summarise(self, records)
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<DesignOptSummary>>,
    ) -> DesignOptSummary {
        variants
            .into_iter()
            .next()
            .map(|v| v.digest)
            .unwrap_or_else(|| summary::summarise(self, &[]))
    }

    fn table(&self, _common: &Common, summary: &DesignOptSummary) -> SummaryTable {
        summary::table(self, summary)
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<DesignOptBody>],
        summary: &DesignOptSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(self, common, records, summary, figures)
    }
}
