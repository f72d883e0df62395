//! `tether_sweep`: K and B optimised at each tether length and frequency
//! (paper 5.1, Figs. 8 and 10), each paired with the generic counterpart.

pub(crate) mod figures;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use spamd_optimise::passive::Tether;

use crate::engine::summary::VariantSummary;
use crate::engine::table::{header_label, Cell, SummaryTable};
use crate::engine::{Case, Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::{default_true, ValuesWire};
use crate::kinds::frequency_sweep::{
    generic_memo, optimum_at, trajectory_samples, GenericMemo, OptimumBody,
};
use crate::kinds::{Kind, StudyKind};
use crate::study::{root, values, Common, Ctx, Layout, Variant};

/// The tether sweep's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TetherSweepWire {
    /// Tether lengths, m (> 0).
    #[schemars(transform = crate::file::ranges::positive_values)]
    pub tether_lengths_m: ValuesWire,
    /// Also optimise each buoy's generic counterpart and report
    /// q = RCW / RCW_generic (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Samples of the trajectory per period to record at each case (0 = none).
    #[serde(default)]
    #[schemars(extend("maximum" = crate::kinds::frequency_sweep::MAX_TRAJECTORY_SAMPLES))]
    pub trajectory_samples: usize,
}

/// A validated tether sweep.
pub(crate) struct TetherSweep {
    tether_lengths_m: Vec<f64>,
    trajectory_samples: usize,
}

/// One case: a tether length at a frequency.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TetherItem {
    omega_rad_s: f64,
    tether_length_m: f64,
}

impl TetherItem {
    /// Its frequency, rad/s, and fixed tether.
    fn problem(&self) -> (f64, Tether) {
        (
            self.omega_rad_s,
            Tether::Fixed {
                length_m: self.tether_length_m,
            },
        )
    }
}

/// The best tether length at one frequency.
#[derive(Debug, Serialize)]
pub(crate) struct BestTether {
    /// Frequency, rad/s.
    pub omega_rad_s: f64,
    /// Best RCW over the lengths.
    pub best_rcw: Option<f64>,
    /// Its tether length, m.
    pub best_tether_length_m: Option<f64>,
    /// Its L / r.
    pub best_tether_length_over_radius: Option<f64>,
    /// Its q.
    pub best_q: Option<f64>,
    /// Least generic RCW over the lengths.
    pub generic_rcw_min: Option<f64>,
    /// Largest generic RCW over the lengths.
    pub generic_rcw_max: Option<f64>,
}

/// Per-variant digest.
#[derive(Debug, Serialize)]
pub(crate) struct TetherDigest {
    /// Per frequency, in file order.
    pub per_frequency: Vec<BestTether>,
}

/// The summary: every variant's digest.
pub(crate) type TetherSummary = crate::engine::summary::PerVariant<TetherDigest>;

impl Kind for TetherSweep {
    const KIND: StudyKind = StudyKind::TetherSweep;
    const TITLE: &'static str = "tether sweep";
    type Wire = TetherSweepWire;
    type Item = TetherItem;
    type Body = OptimumBody;
    type Digest = TetherDigest;
    type Summary = TetherSummary;
    type Shared = GenericMemo;

    fn csv_case_columns() -> Vec<&'static str> {
        vec!["omega_rad_s", "tether_length_m"]
    }

    fn csv_rows(
        body: &OptimumBody,
        rows: &mut crate::engine::csv::CsvRows<'_>,
    ) -> Result<(), crate::engine::csv::CsvError> {
        body.csv_rows(rows)
    }

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout::comparing(wire.compare_generic))
    }

    fn validate(cx: &Ctx, wire: &TetherSweepWire, common: &Common) -> Result<Self, StudyError> {
        let path = root().key("tether_lengths_m");
        let samples = cx.ok(trajectory_samples(cx, wire.trajectory_samples));
        let lengths = values(cx, &path, &wire.tether_lengths_m)?;
        let mut errors = Vec::new();
        for (i, &l) in lengths.iter().enumerate() {
            if let Err(e) = cx.positive(&path.index(i), l) {
                errors.push(e);
                continue;
            }
            for var in &common.variants {
                if l > var.buoy.max_tether_length_m() {
                    errors.push(cx.err(
                        &path.index(i),
                        l,
                        format!(
                            "must fit under buoy '{}': <= {:.6} m (h - f - r cos alpha)",
                            var.buoy_name,
                            var.buoy.max_tether_length_m()
                        ),
                    ));
                }
            }
        }
        cx.all(errors)?;
        Ok(Self {
            tether_lengths_m: lengths,
            trajectory_samples: samples.unwrap_or_default(),
        })
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        common
            .frequencies_rad_s
            .len()
            .saturating_mul(self.tether_lengths_m.len())
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<TetherItem> {
        common
            .frequencies_rad_s
            .iter()
            .flat_map(|&omega_rad_s| {
                self.tether_lengths_m
                    .iter()
                    .map(move |&tether_length_m| TetherItem {
                        omega_rad_s,
                        tether_length_m,
                    })
            })
            .collect()
    }

    fn prepare(
        &self,
        run: &RunContext<'_>,
        cases: &[&Case<TetherItem>],
    ) -> Result<GenericMemo, StudyError> {
        let cases: Vec<_> = cases
            .iter()
            .map(|c| {
                let (omega_rad_s, tether) = c.item.problem();
                (&run.common.variants[c.variant], omega_rad_s, Some(tether))
            })
            .collect();
        Ok(generic_memo(run, &cases, self.trajectory_samples))
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        generics: &GenericMemo,
        variant: &Variant,
        item: &TetherItem,
    ) -> Result<OptimumBody, String> {
        let (omega_rad_s, tether) = item.problem();
        optimum_at(
            run,
            generics,
            variant,
            omega_rad_s,
            Some(tether),
            false,
            self.trajectory_samples,
        )
    }

    fn digest(
        &self,
        common: &Common,
        _variant: &Variant,
        records: &[Record<OptimumBody>],
    ) -> TetherDigest {
        let rs: Vec<&Record<OptimumBody>> = records.iter().collect();
        TetherDigest {
            per_frequency: common
                .frequencies_rad_s
                .iter()
                .map(|&w| best_tether(w, &rs))
                .collect(),
        }
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<TetherDigest>>,
    ) -> TetherSummary {
        TetherSummary { variants }
    }

    fn table(&self, _common: &Common, summary: &TetherSummary) -> SummaryTable {
        let mut table = SummaryTable::new(
            format!(
                "best of {} tether lengths per frequency",
                self.tether_lengths_m.len()
            ),
            &[
                ("design", None),
                ("omega", Some("rad/s")),
                ("best RCW", None),
                ("at L", Some("m")),
                ("L/r", None),
                ("q", None),
                ("generic RCW min", None),
                ("generic RCW max", None),
            ],
        );
        for v in &summary.variants {
            for b in &v.digest.per_frequency {
                table.push(vec![
                    header_label(&v.header),
                    Cell::Number(b.omega_rad_s),
                    Cell::number(b.best_rcw),
                    Cell::number(b.best_tether_length_m),
                    Cell::number(b.best_tether_length_over_radius),
                    Cell::number(b.best_q),
                    Cell::number(b.generic_rcw_min),
                    Cell::number(b.generic_rcw_max),
                ]);
            }
        }
        table.finish()
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<OptimumBody>],
        _summary: &TetherSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(common, records, figures)
    }
}

/// The best length at `omega_rad_s` among `records`.
fn best_tether(omega_rad_s: f64, records: &[&Record<OptimumBody>]) -> BestTether {
    let at: Vec<&OptimumBody> = records
        .iter()
        .filter_map(|r| r.body())
        .filter(|b| b.optimum.evaluation.omega_rad_s.to_bits() == omega_rad_s.to_bits())
        .collect();
    let best = at.iter().max_by(|a, b| {
        a.optimum
            .evaluation
            .rcw
            .total_cmp(&b.optimum.evaluation.rcw)
    });
    let g: Vec<f64> = at
        .iter()
        .filter_map(|b| Some(b.generic.as_ref()?.evaluation.rcw))
        .collect();
    BestTether {
        omega_rad_s,
        best_rcw: best.map(|b| b.optimum.evaluation.rcw),
        best_tether_length_m: best.map(|b| b.optimum.tether_length_m),
        best_tether_length_over_radius: best.map(|b| b.optimum.tether_length_over_radius),
        best_q: best.and_then(|b| b.q),
        generic_rcw_min: g.iter().copied().reduce(f64::min),
        generic_rcw_max: g.iter().copied().reduce(f64::max),
    }
}
