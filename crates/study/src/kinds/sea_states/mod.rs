//! `sea_states`: K, B and L optimised per irregular sea state of an
//! (Hs, T) grid of parametric spectra or of spectra read from table files
//! (docs/SPEC.md section 10), for each
//! buoy and its generic counterpart; power matrix, annual energy at the
//! site's occurrence table and capacity factor. The same per-sea-state
//! optimum serves `design_sweep` with the annual-energy objective.

pub(crate) mod figures;
mod record;
mod section;
mod solve;
mod spectrum_file;
mod summary;
mod validate;
pub(crate) mod wire;

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Case, Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::kinds::{Kind, StudyKind};
use crate::study::{root, Common, Ctx, Layout, Variant};

pub(crate) use record::{SeaBody, SEA_CASE_COLUMNS};
pub(crate) use section::SeaStudy;
pub(crate) use solve::{sea_generic_memo, sea_state_case, sea_state_optimum, SeaGenericMemo};
pub use spectrum_file::table_spectrum;
pub(crate) use summary::{sea_digest, sea_summary, sea_table, SeaDigest, SeaSummary};
pub(crate) use validate::{frequencies_rule, frequencies_unused, sea_study, site_objective_rule};
use wire::SeaStatesStudyWire;

/// A validated sea-state study.
/// The `fixed_design` of a sea-state study, validated for every variant's buoy
/// and generic counterpart.
fn design(
    cx: &Ctx,
    d: &crate::file::PtoWire,
    variants: &[Variant],
) -> Result<spamd_model::PtoSettings, StudyError> {
    let pto = spamd_model::PtoSettings {
        stiffness_n_m: d.pto_stiffness_n_m,
        damping_n_s_m: d.pto_damping_n_s_m,
        tether_length_m: d.tether_length_m,
    };
    for v in variants {
        for (buoy, what) in
            std::iter::once((&v.buoy, "")).chain(v.generic.iter().map(|g| (g, " (generic)")))
        {
            pto.validate(buoy).map_err(|e| match e {
                spamd_model::ModelError::InvalidInput { field, value, rule } => cx.err(
                    &root().key("fixed_design").key(field),
                    value,
                    format!("{rule} (buoy '{}'{what})", v.buoy_name),
                ),
                other => cx.err(
                    &root().key("fixed_design"),
                    "fixed_design",
                    other.to_string(),
                ),
            })?;
        }
    }
    Ok(pto)
}

pub(crate) struct SeaStates {
    /// The grid and site.
    pub sea: SeaStudy,
}

impl Kind for SeaStates {
    const KIND: StudyKind = StudyKind::SeaStates;
    const TITLE: &'static str = "sea states";
    type Wire = SeaStatesStudyWire;
    type Item = usize;
    type Body = SeaBody;
    type Digest = SeaDigest;
    type Summary = SeaSummary;
    type Shared = SeaGenericMemo;

    fn csv_case_columns() -> Vec<&'static str> {
        SEA_CASE_COLUMNS.to_vec()
    }

    fn csv_rows(
        body: &SeaBody,
        rows: &mut crate::engine::csv::CsvRows<'_>,
    ) -> Result<(), crate::engine::csv::CsvError> {
        body.csv_rows(rows)
    }

    fn schema_rules() -> serde_json::Value {
        serde_json::json!([frequencies_rule()])
    }

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        let layout = Layout::comparing(wire.compare_generic);
        Ok(match frequencies_unused(&wire.sea_states) {
            Some(why) => layout.without_frequencies(why),
            None => layout,
        })
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        let drag_tol = common.variants[0].wave.drag.rel_tol;
        let mut sea = sea_study(
            cx,
            &wire.sea_states,
            false,
            &common.frequencies_rad_s,
            drag_tol,
            common.hydro.range_rad_s(),
        )?;
        if let Some(d) = &wire.fixed_design {
            sea.design = Some(design(cx, d, &common.variants)?);
        }
        Ok(Self { sea })
    }

    fn warnings(&self) -> Vec<String> {
        self.sea.occurrence_note.iter().cloned().collect()
    }

    fn items_per_variant(&self, _common: &Common) -> usize {
        self.sea.count()
    }

    fn items(&self, _common: &Common, _variant: &Variant) -> Vec<usize> {
        (0..self.sea.count()).collect()
    }

    fn prepare(
        &self,
        run: &RunContext<'_>,
        cases: &[&Case<usize>],
    ) -> Result<SeaGenericMemo, StudyError> {
        let cases: Vec<_> = cases
            .iter()
            .map(|c| (&run.common.variants[c.variant], c.item))
            .collect();
        Ok(sea_generic_memo(run, &cases))
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        generics: &SeaGenericMemo,
        variant: &Variant,
        s: &usize,
    ) -> Result<SeaBody, String> {
        sea_state_case(run, generics, &self.sea, variant, *s)
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<SeaBody>],
    ) -> SeaDigest {
        sea_digest(&self.sea, &records.iter().collect::<Vec<_>>())
    }

    fn summary(&self, _common: &Common, variants: Vec<VariantSummary<SeaDigest>>) -> SeaSummary {
        sea_summary(&self.sea, variants)
    }

    fn table(&self, _common: &Common, summary: &SeaSummary) -> SummaryTable {
        sea_table(
            format!(
                "optimum (K, B, L) in each of {} sea states",
                self.sea.count()
            ),
            summary,
        )
    }

    fn figures(
        &self,
        _common: &Common,
        records: &[Record<SeaBody>],
        summary: &SeaSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(&self.sea, records, summary, figures)
    }
}
