//! `design_sweep`: a parameter grid of designs, each scored by a frequency
//! sweep (RCW and q per frequency; the default objective) or by its site's
//! sea states (`"objective": "annual_energy"`: one optimised setting per
//! sea state, the annual energy at the occurrence table, designs ranked).

mod figures;
mod record;
#[cfg(test)]
mod tests;
mod wire;

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Case, Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::kinds::frequency_sweep::{
    frequency_digest, frequency_table, generic_memo, optimum_at, trajectory_samples,
    FrequencyDigest,
};
use crate::kinds::sea_states::{
    frequencies_unused, sea_digest, sea_generic_memo, sea_state_case, sea_study, sea_summary,
    sea_table, site_objective_rule, SEA_CASE_COLUMNS,
};
use crate::kinds::{Kind, StudyKind};
use crate::study::{parameter_grid, root, Common, Ctx, Layout, Variant};

pub(crate) use record::DesignSweep;
use record::{
    frequency_body, rank_by_rcw, sea_body, select, DesignBody, DesignDigest, DesignItem,
    DesignShared, DesignSummary, Objective,
};
use wire::{DesignSweepWire, ObjectiveWire};

impl Kind for DesignSweep {
    const KIND: StudyKind = StudyKind::DesignSweep;
    const TITLE: &'static str = "design sweep";
    type Wire = DesignSweepWire;
    type Item = DesignItem;
    type Body = DesignBody;
    type Digest = DesignDigest;
    type Summary = DesignSummary;
    type Shared = DesignShared;

    fn csv_case_columns() -> Vec<&'static str> {
        // One objective's records are in a run: either set of columns.
        std::iter::once("omega_rad_s")
            .chain(SEA_CASE_COLUMNS)
            .collect()
    }

    fn csv_rows(
        body: &DesignBody,
        rows: &mut crate::engine::csv::CsvRows<'_>,
    ) -> Result<(), crate::engine::csv::CsvError> {
        match body {
            DesignBody::Frequency(f) => f.csv_rows(rows),
            DesignBody::Sea(s) => s.csv_rows(rows),
        }
    }

    fn read_body<'de, D: serde::Deserializer<'de>>(&self, line: D) -> Result<DesignBody, D::Error> {
        use serde::Deserialize;
        // A run's records are all of its objective's body.
        Ok(match self.objective {
            Objective::Rcw { .. } => DesignBody::Frequency(Deserialize::deserialize(line)?),
            Objective::AnnualEnergy(_) => DesignBody::Sea(Deserialize::deserialize(line)?),
        })
    }

    fn schema_rules() -> serde_json::Value {
        serde_json::json!([
            { "properties": { "parameters": { "minItems": 1 } } },
            site_objective_rule(serde_json::json!({
                "required": ["objective"],
                "properties": { "objective": { "const": "annual_energy" } },
            })),
        ])
    }

    fn layout(cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        if wire.parameters.is_empty() {
            cx.report(cx.err(
                &root().key("parameters"),
                "[]",
                "a design_sweep needs at least one entry in parameters",
            ));
        }
        if wire.objective == ObjectiveWire::Rcw && wire.sea_states.is_some() {
            cx.report(cx.err(
                &root().key("sea_states"),
                "{...}",
                "a design_sweep takes sea_states only with \"objective\": \"annual_energy\"",
            ));
        }
        let unused = match (wire.objective, &wire.sea_states) {
            (ObjectiveWire::AnnualEnergy, Some(s)) => frequencies_unused(s),
            _ => None,
        };
        Ok(Layout {
            grid: parameter_grid(cx, &wire.parameters)?,
            compare_generic: wire.compare_generic,
            frequencies_unused: unused,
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
                        common.hydro.range_rad_s(),
                    )?))
                }
            };
        Ok(Self { objective })
    }

    fn warnings(&self) -> Vec<String> {
        match &self.objective {
            Objective::AnnualEnergy(sea) => sea.occurrence_note.iter().cloned().collect(),
            Objective::Rcw { .. } => Vec::new(),
        }
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        match &self.objective {
            Objective::Rcw { .. } => common.frequencies_rad_s.len(),
            Objective::AnnualEnergy(sea) => sea.count(),
        }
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

    fn infeasible_cases(&self, common: &Common) -> Vec<serde_json::Map<String, serde_json::Value>> {
        let one = |fields: Vec<(&str, serde_json::Value)>| {
            fields
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect::<serde_json::Map<_, _>>()
        };
        match &self.objective {
            Objective::Rcw { .. } => common
                .frequencies_rad_s
                .iter()
                .map(|&w| one(vec![("omega_rad_s", w.into())]))
                .collect(),
            Objective::AnnualEnergy(sea) => (0..sea.count())
                .map(|s| {
                    let (i, j) = sea.cell(s);
                    let mut columns = vec![
                        ("sea_state", s.into()),
                        ("row", i.into()),
                        ("column", j.into()),
                    ];
                    if let Ok(f) = sea.facts(s) {
                        columns.extend(f.spectrum.map(|n| ("spectrum", n.into())));
                        columns.push(("hs_m", f.hs_m.into()));
                        columns.push(("period_s", f.period_s.into()));
                    }
                    one(columns)
                })
                .collect(),
        }
    }

    fn prepare(
        &self,
        run: &RunContext<'_>,
        cases: &[&Case<DesignItem>],
    ) -> Result<DesignShared, StudyError> {
        // Only feasible variants' cases are run.
        let variant = |c: &Case<DesignItem>| run.common.variant(c.variant);
        Ok(match &self.objective {
            Objective::Rcw { trajectory_samples } => {
                let cases: Vec<_> = cases
                    .iter()
                    .filter_map(|c| match c.item {
                        DesignItem::Frequency(w) => Some((variant(c)?, w, None)),
                        DesignItem::SeaState(_) => None,
                    })
                    .collect();
                DesignShared {
                    frequency: generic_memo(run, &cases, *trajectory_samples),
                    ..DesignShared::default()
                }
            }
            Objective::AnnualEnergy(_) => {
                let cases: Vec<_> = cases
                    .iter()
                    .filter_map(|c| match c.item {
                        DesignItem::SeaState(s) => Some((variant(c)?, s)),
                        DesignItem::Frequency(_) => None,
                    })
                    .collect();
                DesignShared {
                    sea: sea_generic_memo(run, &cases),
                    ..DesignShared::default()
                }
            }
        })
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        shared: &DesignShared,
        variant: &Variant,
        item: &DesignItem,
    ) -> Result<DesignBody, String> {
        match (&self.objective, item) {
            (Objective::Rcw { trajectory_samples }, DesignItem::Frequency(w)) => optimum_at(
                run,
                &shared.frequency,
                variant,
                *w,
                None,
                true,
                *trajectory_samples,
            )
            .map(|b| DesignBody::Frequency(Box::new(b))),
            (Objective::AnnualEnergy(sea), DesignItem::SeaState(s)) => {
                sea_state_case(run, &shared.sea, sea, variant, *s)
                    .map(|b| DesignBody::Sea(Box::new(b)))
            }
            _ => Err("internal: an item of the other objective".into()),
        }
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<DesignBody>],
    ) -> DesignDigest {
        match &self.objective {
            Objective::Rcw { .. } => {
                let recs = select(records, frequency_body);
                DesignDigest::Rcw(frequency_digest(&recs.iter().collect::<Vec<_>>()))
            }
            Objective::AnnualEnergy(sea) => {
                let recs = select(records, sea_body);
                DesignDigest::Sea(Box::new(sea_digest(sea, &recs.iter().collect::<Vec<_>>())))
            }
        }
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<DesignDigest>>,
    ) -> DesignSummary {
        match &self.objective {
            Objective::Rcw { .. } => {
                let variants: Vec<VariantSummary<FrequencyDigest>> = variants
                    .into_iter()
                    .filter_map(|v| match v.digest {
                        DesignDigest::Rcw(d) => Some(VariantSummary {
                            header: v.header,
                            digest: d,
                        }),
                        DesignDigest::Sea(_) => None,
                    })
                    .collect();
                DesignSummary::Rcw {
                    ranked_by_band_mean_rcw: rank_by_rcw(&variants),
                    variants,
                }
            }
            Objective::AnnualEnergy(sea) => DesignSummary::AnnualEnergy(sea_summary(
                sea,
                variants
                    .into_iter()
                    .filter_map(|v| match v.digest {
                        DesignDigest::Sea(d) => Some(VariantSummary {
                            header: v.header,
                            digest: *d,
                        }),
                        DesignDigest::Rcw(_) => None,
                    })
                    .collect(),
            )),
        }
    }

    fn table(&self, common: &Common, summary: &DesignSummary) -> SummaryTable {
        let designs = match common.infeasible.len() {
            0 => format!("{} designs", common.variant_count()),
            n => format!(
                "{} designs ({n} infeasible, not ranked)",
                common.variant_count()
            ),
        };
        match summary {
            DesignSummary::Rcw {
                variants,
                ranked_by_band_mean_rcw,
            } => frequency_table(
                format!("{designs}, best band-mean RCW first"),
                ranked_by_band_mean_rcw
                    .iter()
                    .filter_map(|r| variants.iter().find(|v| v.header.variant == r.variant)),
            ),
            DesignSummary::AnnualEnergy(sea) => {
                sea_table(format!("{designs}, best annual energy first"), sea)
            }
        }
    }

    fn figure_variants(&self, _common: &Common, summary: &DesignSummary) -> Vec<usize> {
        // The best designs by the objective: band-mean RCW, or annual energy.
        let mut scored: Vec<(usize, f64)> = match summary {
            DesignSummary::Rcw { variants, .. } => variants
                .iter()
                .map(|v| {
                    (
                        v.header.variant,
                        v.digest.band_mean_rcw.unwrap_or(f64::NEG_INFINITY),
                    )
                })
                .collect(),
            DesignSummary::AnnualEnergy(s) => s
                .variants
                .iter()
                .map(|v| {
                    let e = v.digest.matrices.annual.map(|a| a.annual_energy_mwh);
                    (v.header.variant, e.unwrap_or(f64::NEG_INFINITY))
                })
                .collect(),
        };
        scored.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let mut best: Vec<usize> = scored
            .into_iter()
            .take(crate::kinds::kind::MAX_FIGURE_VARIANTS)
            .map(|(v, _)| v)
            .collect();
        best.sort_unstable();
        best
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
