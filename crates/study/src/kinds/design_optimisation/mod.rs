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
mod search;
mod summary;
mod validate;
mod variables;
mod wire;

use spamd_optimise::design::{self, Next};

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::kinds::sea_states::{frequencies_unused, site_objective_rule};
use crate::kinds::{Kind, StudyKind};
use crate::study::{Common, Ctx, Layout, Variant};

use inner::Site;
use record::{DesignOptBody, Origin, Slot};
pub(crate) use search::DesignOptimisation;
use summary::DesignOptSummary;
use wire::{DesignOptimisationWire, MeasureWire};

impl Kind for DesignOptimisation {
    const KIND: StudyKind = StudyKind::DesignOptimisation;
    const TITLE: &'static str = "design optimisation";
    type Wire = DesignOptimisationWire;
    type Item = Slot;
    type Body = DesignOptBody;
    type Digest = DesignOptSummary;
    type Summary = DesignOptSummary;
    type Shared = ();
    // A case's design is the trial in its body (`evaluated.descriptors`),
    // not the variant's (the study's buoy as written).
    const HEADER_DESCRIPTORS: bool = false;

    fn csv_case_columns() -> Vec<&'static str> {
        vec!["lane", "step"]
    }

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
