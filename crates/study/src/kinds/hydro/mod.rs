//! `hydro`: the hydrodynamic coefficients of each buoy's sphere at each
//! frequency, from the study's source (Fig. 3).

mod figures;
mod record;

use crate::engine::summary::VariantSummary;
use crate::engine::table::{header_label, Cell, SummaryTable};
use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::NoFields;
use crate::kinds::{Kind, StudyKind};
use crate::records::HydroFields;

use crate::study::{Common, Ctx, Variant};
use record::{HydroBody, HydroSummary};

/// A validated hydro study (no fields of its own).
pub(crate) struct Hydro;

impl Kind for Hydro {
    const KIND: StudyKind = StudyKind::Hydro;
    const TITLE: &'static str = "hydrodynamic coefficients";
    type Wire = NoFields;
    type Item = f64;
    type Body = HydroBody;
    type Digest = NoFields;
    type Summary = HydroSummary;
    type Shared = ();

    fn validate(_cx: &Ctx, _wire: &NoFields, _common: &Common) -> Result<Self, StudyError> {
        Ok(Self)
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        common.frequencies_rad_s.len()
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<f64> {
        common.frequencies_rad_s.clone()
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        omega_rad_s: &f64,
    ) -> Result<HydroBody, String> {
        let (h, truncation_order) = run
            .hydro
            .get(&variant.buoy, *omega_rad_s)
            .map_err(|e| e.to_string())?;
        Ok(HydroBody {
            coefficients: HydroFields::from(&h),
            truncation_order,
        })
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        _records: &[Record<HydroBody>],
    ) -> NoFields {
        NoFields {}
    }

    fn summary(&self, _common: &Common, variants: Vec<VariantSummary<NoFields>>) -> HydroSummary {
        HydroSummary { variants }
    }

    fn table(&self, common: &Common, summary: &HydroSummary) -> SummaryTable {
        let mut table = SummaryTable::new(
            "hydrodynamic coefficients per buoy",
            &[("buoy", None), ("frequencies", None)],
        );
        for v in &summary.variants {
            table.push(vec![header_label(&v.header), Cell::Count(v.header.cases)]);
        }
        table.notes.push(format!(
            "added mass, radiation damping and excitation at {} frequencies in results.csv",
            common.frequencies_rad_s.len()
        ));
        table.finish()
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<HydroBody>],
        _summary: &HydroSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(common, records, figures)
    }
}
