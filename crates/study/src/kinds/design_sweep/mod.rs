//! `design_sweep`: a parameter grid of designs, each scored by a frequency
//! sweep (RCW and q per frequency; the default objective) or by its site's
//! sea states (`"objective": "annual_energy"`: one optimised setting per
//! sea state, the annual energy at the occurrence table, designs ranked).

mod figures;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::engine::summary::{per_variant, VariantSummary};
use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::{default_true, ParameterWire};
use crate::kinds::frequency_sweep::{
    frequency_digest, optimum_at, trajectory_samples, FrequencyDigest, OptimumBody,
};
use crate::kinds::sea_states::wire::SeaStatesWire;
use crate::kinds::sea_states::{
    sea_state_case, sea_study, sea_summary, SeaBody, SeaStudy, SeaSummary,
};
use crate::kinds::{Kind, StudyKind};
use crate::study::{parameter_grid, root, Common, Ctx, Layout, Variant};

/// What a design sweep scores each grid point by.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveWire {
    /// A frequency sweep per grid point, K, B and L optimised per
    /// frequency; RCW and q reported (default).
    #[default]
    Rcw,
    /// One (K, B, L) optimised per sea state of `sea_states` for every grid
    /// point; the annual energy at its occurrence table is reported and the
    /// grid points ranked by it.
    AnnualEnergy,
}

/// The design sweep's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignSweepWire {
    /// Parameters to vary (at least one); their Cartesian product is swept.
    pub parameters: Vec<ParameterWire>,
    /// Also optimise each design's generic counterpart (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Samples of the trajectory per period to record (objective rcw; 0 = none).
    #[serde(default)]
    pub trajectory_samples: usize,
    /// Score grid points by `rcw` (default) or `annual_energy` (needs
    /// `sea_states` with an occurrence table).
    #[serde(default)]
    pub objective: ObjectiveWire,
    /// The site (objective annual_energy only); `frequencies` are then the
    /// spectral components.
    #[serde(default)]
    pub sea_states: Option<SeaStatesWire>,
}

/// How a validated design sweep scores its designs.
pub(crate) enum Objective {
    /// A frequency sweep per design.
    Rcw {
        /// Trajectory samples per period.
        trajectory_samples: usize,
    },
    /// Annual energy at a site.
    AnnualEnergy(Box<SeaStudy>),
}

/// A validated design sweep.
pub(crate) struct DesignSweep {
    /// The objective.
    pub objective: Objective,
}

/// One case: a frequency or a sea state of a design.
#[derive(Debug, Clone, Copy)]
pub(crate) enum DesignItem {
    /// A regular wave, rad/s.
    Frequency(f64),
    /// A sea state of the site.
    SeaState(usize),
}

/// One case's body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub(crate) enum DesignBody {
    /// A sea state (annual-energy objective).
    Sea(Box<SeaBody>),
    /// A frequency (RCW objective).
    Frequency(Box<OptimumBody>),
}

/// The summary, by objective.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub(crate) enum DesignSummary {
    /// Frequency-sweep digests per design.
    Rcw {
        /// Per design.
        variants: Vec<VariantSummary<FrequencyDigest>>,
    },
    /// Site digests per design and the energy ranking.
    AnnualEnergy(SeaSummary),
}

impl Kind for DesignSweep {
    const KIND: StudyKind = StudyKind::DesignSweep;
    const TITLE: &'static str = "design sweep";
    type Wire = DesignSweepWire;
    type Item = DesignItem;
    type Body = DesignBody;
    type Summary = DesignSummary;
    type Shared = ();

    fn layout(cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        if wire.parameters.is_empty() {
            return Err(cx.err(
                &root().key("parameters"),
                "[]",
                "a design_sweep needs at least one entry in parameters",
            ));
        }
        Ok(Layout {
            grid: parameter_grid(cx, &wire.parameters)?,
            compare_generic: wire.compare_generic,
        })
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        let objective =
            match (wire.objective, &wire.sea_states) {
                (ObjectiveWire::Rcw, None) => Objective::Rcw {
                    trajectory_samples: trajectory_samples(cx, wire.trajectory_samples)?,
                },
                (ObjectiveWire::Rcw, Some(_)) => return Err(cx.err(
                    &root().key("sea_states"),
                    "{...}",
                    "a design_sweep takes sea_states only with \"objective\": \"annual_energy\"",
                )),
                (ObjectiveWire::AnnualEnergy, None) => {
                    return Err(cx.err(
                        &root(),
                        "no sea_states",
                        "an annual_energy objective needs a sea_states section",
                    ))
                }
                (ObjectiveWire::AnnualEnergy, Some(s)) => {
                    let drag_tol = common.variants[0].wave.drag.rel_tol;
                    Objective::AnnualEnergy(Box::new(sea_study(
                        cx,
                        s,
                        true,
                        &common.frequencies_rad_s,
                        drag_tol,
                    )?))
                }
            };
        Ok(Self { objective })
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<DesignItem> {
        match &self.objective {
            Objective::Rcw { .. } => common
                .frequencies_rad_s
                .iter()
                .map(|&w| DesignItem::Frequency(w))
                .collect(),
            Objective::AnnualEnergy(sea) => (0..sea.count()).map(DesignItem::SeaState).collect(),
        }
    }

    fn prepare(&self, _run: &RunContext<'_>) -> Result<(), StudyError> {
        Ok(())
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        item: &DesignItem,
    ) -> Result<DesignBody, String> {
        match (&self.objective, item) {
            (Objective::Rcw { trajectory_samples }, DesignItem::Frequency(w)) => {
                optimum_at(run, variant, *w, None, true, *trajectory_samples)
                    .map(|b| DesignBody::Frequency(Box::new(b)))
            }
            (Objective::AnnualEnergy(sea), DesignItem::SeaState(s)) => {
                sea_state_case(run, sea, variant, *s).map(|b| DesignBody::Sea(Box::new(b)))
            }
            _ => Err("internal: an item of the other objective".into()),
        }
    }

    fn summarise(&self, common: &Common, records: &[Record<DesignBody>]) -> DesignSummary {
        match &self.objective {
            Objective::Rcw { .. } => {
                let recs = select(records, frequency_body);
                DesignSummary::Rcw {
                    variants: per_variant(common, &recs, |_, rs| frequency_digest(rs)),
                }
            }
            Objective::AnnualEnergy(sea) => {
                DesignSummary::AnnualEnergy(sea_summary(sea, common, &select(records, sea_body)))
            }
        }
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<DesignBody>],
        summary: &DesignSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(self, common, records, summary, figures)
    }
}

/// The records whose body `pick` selects, with that body (failed records
/// kept): an RCW sweep's frequency records or an annual-energy sweep's
/// sea-state records, for the digests and figures they share with
/// `frequency_sweep` and `sea_states`.
pub(crate) fn select<T: Clone>(
    records: &[Record<DesignBody>],
    pick: impl Fn(&DesignBody) -> Option<&T>,
) -> Vec<Record<T>> {
    use crate::engine::Outcome;
    records
        .iter()
        .filter_map(|r| {
            let outcome = match &r.outcome {
                Outcome::Failed { error } => Outcome::Failed {
                    error: error.clone(),
                },
                Outcome::Done(b) => Outcome::Done(pick(b)?.clone()),
            };
            Some(Record {
                header: r.header.clone(),
                outcome,
            })
        })
        .collect()
}

/// The frequency body of a design-sweep body.
pub(crate) fn frequency_body(b: &DesignBody) -> Option<&OptimumBody> {
    match b {
        DesignBody::Frequency(f) => Some(f),
        DesignBody::Sea(_) => None,
    }
}

/// The sea-state body of a design-sweep body.
pub(crate) fn sea_body(b: &DesignBody) -> Option<&SeaBody> {
    match b {
        DesignBody::Sea(s) => Some(s),
        DesignBody::Frequency(_) => None,
    }
}
