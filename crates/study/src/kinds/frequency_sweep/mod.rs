//! `frequency_sweep`: K, B and L optimised at each frequency (paper 5.2),
//! each optimum paired with the generic counterpart's for
//! q = RCW / RCW_generic (P26), the operating regime classified
//! (docs/SPEC.md section 7). The per-frequency optimum of one variant is
//! also what `tether_sweep` (L fixed) and `design_sweep` run.

pub(crate) mod figures;
pub(crate) mod marks;
mod record;
mod solve;
mod summary;
pub(crate) mod trajectory;
mod wire;

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Case, Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::kinds::{Kind, StudyKind};
use crate::study::{Common, Ctx, Layout, Variant};

pub(crate) use record::OptimumBody;
pub(crate) use solve::{generic_memo, optimum_at, GenericMemo};
pub(crate) use summary::{frequency_digest, frequency_table, FrequencyDigest, FrequencySummary};
pub(crate) use wire::{trajectory_samples, FrequencySweepWire, MAX_TRAJECTORY_SAMPLES};

/// A validated frequency sweep.
pub(crate) struct FrequencySweep {
    /// Trajectory samples per period (0: none).
    pub trajectory_samples: usize,
}

impl Kind for FrequencySweep {
    const KIND: StudyKind = StudyKind::FrequencySweep;
    const TITLE: &'static str = "frequency sweep";
    type Wire = FrequencySweepWire;
    type Item = f64;
    type Body = OptimumBody;
    type Digest = FrequencyDigest;
    type Summary = FrequencySummary;
    type Shared = GenericMemo;

    fn csv_rows(
        body: &OptimumBody,
        rows: &mut crate::engine::csv::CsvRows<'_>,
    ) -> Result<(), crate::engine::csv::CsvError> {
        body.csv_rows(rows)
    }

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout::comparing(wire.compare_generic))
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, _common: &Common) -> Result<Self, StudyError> {
        Ok(Self {
            trajectory_samples: trajectory_samples(cx, wire.trajectory_samples)?,
        })
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        common.frequencies_rad_s.len()
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<f64> {
        common.frequencies_rad_s.clone()
    }

    fn prepare(
        &self,
        run: &RunContext<'_>,
        cases: &[&Case<f64>],
    ) -> Result<GenericMemo, StudyError> {
        let cases: Vec<_> = cases
            .iter()
            .map(|c| (&run.common.variants[c.variant], c.item, None))
            .collect();
        Ok(generic_memo(run, &cases, self.trajectory_samples))
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        generics: &GenericMemo,
        variant: &Variant,
        omega_rad_s: &f64,
    ) -> Result<OptimumBody, String> {
        optimum_at(
            run,
            generics,
            variant,
            *omega_rad_s,
            None,
            true,
            self.trajectory_samples,
        )
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<OptimumBody>],
    ) -> FrequencyDigest {
        frequency_digest(&records.iter().collect::<Vec<_>>())
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<FrequencyDigest>>,
    ) -> FrequencySummary {
        FrequencySummary { variants }
    }

    fn table(&self, common: &Common, summary: &FrequencySummary) -> SummaryTable {
        frequency_table(
            format!(
                "optimum (K, B, L) over {} frequencies",
                common.frequencies_rad_s.len()
            ),
            &summary.variants,
        )
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<OptimumBody>],
        summary: &FrequencySummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(common, records, summary, figures)?;
        trajectory::render(common, records, figures)
    }
}
