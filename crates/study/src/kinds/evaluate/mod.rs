//! `evaluate`: given designs (K, B, L) evaluated at each frequency, for
//! each buoy: response, power, RCW, modes.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use spamd_model::limits::regular_checks;
use spamd_model::{evaluate, LimitName, LimitValue, PtoSettings};

use crate::engine::summary::{peak, Peak, VariantSummary};
use crate::engine::table::{header_label, kw, peak_cells, SummaryTable};
use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::PtoWire;
use crate::kinds::frequency_sweep::trajectory_samples;
use crate::kinds::{Kind, StudyKind};
use crate::records::EvaluationFields;
use crate::study::{designs, root, Common, Ctx, Variant};

/// The evaluate study's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EvaluateWire {
    /// The designs to evaluate at every frequency (at least one).
    #[serde(default)]
    pub designs: Vec<PtoWire>,
    /// Samples of the trajectory per period to record at each case (0 = none).
    #[serde(default)]
    #[schemars(extend("maximum" = crate::kinds::frequency_sweep::MAX_TRAJECTORY_SAMPLES))]
    pub trajectory_samples: usize,
}

/// A validated evaluate study.
pub(crate) struct Evaluate {
    designs: Vec<PtoSettings>,
    trajectory_samples: usize,
}

/// One case: a design at a frequency.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EvaluateItem {
    omega_rad_s: f64,
    design: usize,
}

/// The evaluation of one design at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct EvaluateBody {
    /// The evaluation.
    #[serde(flatten)]
    pub evaluation: EvaluationFields,
    /// Index of the design in `designs`.
    pub design: usize,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// The design meets every limit of the study.
    pub admissible: bool,
    /// The limits it misses (empty when admissible).
    pub violated: Vec<LimitName>,
    /// Every limit at the design (value, bound, ratio; SI units: m, rad, N).
    pub limit_checks: Vec<LimitValue>,
}

/// Per-variant digest.
#[derive(Debug, Serialize)]
pub(crate) struct EvaluateDigest {
    /// The largest power and its frequency.
    pub peak_power_w: Option<Peak>,
}

/// The summary: every variant's digest.
pub(crate) type EvaluateSummary = crate::engine::summary::PerVariant<EvaluateDigest>;

impl Kind for Evaluate {
    const KIND: StudyKind = StudyKind::Evaluate;
    const TITLE: &'static str = "evaluation of given designs";
    type Wire = EvaluateWire;
    type Item = EvaluateItem;
    type Body = EvaluateBody;
    type Digest = EvaluateDigest;
    type Summary = EvaluateSummary;
    type Shared = ();

    fn csv_case_columns() -> Vec<&'static str> {
        vec!["omega_rad_s", "design"]
    }

    fn schema_rules() -> serde_json::Value {
        serde_json::json!([{
            "required": ["frequencies", "designs"],
            "properties": { "designs": { "minItems": 1 } },
        }])
    }

    fn validate(cx: &Ctx, wire: &EvaluateWire, common: &Common) -> Result<Self, StudyError> {
        if wire.designs.is_empty() {
            return Err(cx.err(
                &root(),
                "no designs",
                "an evaluate study needs at least one entry in designs",
            ));
        }
        let samples = cx.ok(trajectory_samples(cx, wire.trajectory_samples));
        Ok(Self {
            designs: designs(cx, &wire.designs, &common.variants)?,
            trajectory_samples: samples.unwrap_or_default(),
        })
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        common
            .frequencies_rad_s
            .len()
            .saturating_mul(self.designs.len())
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<EvaluateItem> {
        common
            .frequencies_rad_s
            .iter()
            .flat_map(|&omega_rad_s| {
                (0..self.designs.len()).map(move |design| EvaluateItem {
                    omega_rad_s,
                    design,
                })
            })
            .collect()
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        item: &EvaluateItem,
    ) -> Result<EvaluateBody, String> {
        let (h, _) = run
            .hydro
            .get(&variant.buoy, item.omega_rad_s)
            .map_err(|e| e.to_string())?;
        let pto = &self.designs[item.design];
        let e = evaluate(&variant.buoy, &h, pto, &variant.wave).map_err(|e| e.to_string())?;
        let checks = regular_checks(&variant.buoy, &variant.limits, &e.response, pto);
        Ok(EvaluateBody {
            admissible: checks.admissible,
            violated: checks.violated,
            limit_checks: checks.checks,
            evaluation: EvaluationFields::new(&e, &variant.buoy, self.trajectory_samples),
            design: item.design,
            pto_stiffness_n_m: pto.stiffness_n_m,
            pto_damping_n_s_m: pto.damping_n_s_m,
            tether_length_m: pto.tether_length_m,
        })
    }

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<EvaluateBody>],
    ) -> EvaluateDigest {
        EvaluateDigest {
            peak_power_w: peak(records.iter().filter_map(|r| {
                let e = &r.body()?.evaluation;
                Some((e.omega_rad_s, e.power_w))
            })),
        }
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<EvaluateDigest>>,
    ) -> EvaluateSummary {
        EvaluateSummary { variants }
    }

    fn table(&self, common: &Common, summary: &EvaluateSummary) -> SummaryTable {
        let mut table = SummaryTable::new(
            format!(
                "peak power of {} PTO designs over {} frequencies, per buoy",
                self.designs.len(),
                common.frequencies_rad_s.len()
            ),
            &[
                ("buoy", None),
                ("peak power", Some("kW")),
                ("peak power at", Some("rad/s")),
            ],
        );
        for v in &summary.variants {
            let [_, at] = peak_cells(v.digest.peak_power_w);
            table.push(vec![
                header_label(&v.header),
                kw(v.digest.peak_power_w.map(|p| p.value)),
                at,
            ]);
        }
        table.finish()
    }

    fn figures(
        &self,
        _common: &Common,
        _records: &[Record<EvaluateBody>],
        _summary: &EvaluateSummary,
        _figures: &mut Figures,
    ) -> Result<(), StudyError> {
        // Given designs at given frequencies have no paper figure; the
        // records and summary are the output.
        Ok(())
    }
}
