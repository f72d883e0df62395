//! `frequency_sweep`: K, B and L optimised at each frequency (paper 5.2),
//! each optimum paired with the generic counterpart's for
//! q = RCW / RCW_generic (P26), the operating regime classified
//! (docs/SPEC.md section 7). The per-frequency optimum of one variant is
//! also what `tether_sweep` (L fixed) and `design_sweep` run.

pub(crate) mod figures;
mod summary;
pub(crate) mod trajectory;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use spamd_optimise::passive::{classify_regime, optimise_frequency, Regime, TetherChoice};

use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::default_true;
use crate::kinds::Kind;
use crate::records::OptimumFields;
use crate::study::{root, Common, Ctx, Layout, Variant};

pub(crate) use summary::{frequency_digest, FrequencyDigest};

/// Most trajectory samples per period a study may record.
pub(crate) const MAX_TRAJECTORY_SAMPLES: usize = 10_000;

/// The frequency sweep's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FrequencySweepWire {
    /// Also optimise each buoy's generic counterpart and report
    /// q = RCW / RCW_generic (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Samples of the trajectory per period to record at each case (0 = none).
    #[serde(default)]
    pub trajectory_samples: usize,
}

/// A validated frequency sweep.
pub(crate) struct FrequencySweep {
    /// Trajectory samples per period (0: none).
    pub trajectory_samples: usize,
}

/// Validates a `trajectory_samples` field.
pub(crate) fn trajectory_samples(cx: &Ctx, n: usize) -> Result<usize, StudyError> {
    if n > MAX_TRAJECTORY_SAMPLES {
        return Err(cx.err(
            &root().key("trajectory_samples"),
            n,
            format!("must be <= {MAX_TRAJECTORY_SAMPLES}"),
        ));
    }
    Ok(n)
}

/// One optimum of a variant at one frequency, with its generic pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct OptimumBody {
    /// The buoy's optimum.
    #[serde(flatten)]
    pub optimum: OptimumFields,
    /// Operating regime (L free only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regime: Option<Regime>,
    /// RCW / RCW of the generic counterpart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// The generic counterpart's optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic: Option<OptimumFields>,
}

/// Optimises `variant` at `omega_rad_s` with K, B free and `tether` (the
/// variant's range when `None`), paired with its generic counterpart;
/// classifies the regime when asked.
pub(crate) fn optimum_at(
    run: &RunContext<'_>,
    variant: &Variant,
    omega_rad_s: f64,
    tether: Option<TetherChoice>,
    classify: bool,
    trajectory_samples: usize,
) -> Result<OptimumBody, String> {
    let (h, _) = run
        .hydro
        .get(&variant.buoy, omega_rad_s)
        .map_err(|e| e.to_string())?;
    let settings = &run.common.optimiser;
    let mut problem = variant.free_problem();
    if let Some(t) = tether {
        problem.tether = t;
    }
    let best = optimise_frequency(&variant.buoy, &h, &variant.wave, &problem, settings)
        .map_err(|e| e.to_string())?;
    let regime = classify.then(|| classify_regime(&best, omega_rad_s, settings.regime_tol));
    let (q, generic) = match &variant.generic {
        Some(g) => {
            let go = optimise_frequency(g, &h, &variant.wave, &problem, settings)
                .map_err(|e| format!("generic: {e}"))?;
            (
                Some(best.rcw / go.rcw),
                Some(OptimumFields::new(&go, g, trajectory_samples)),
            )
        }
        None => (None, None),
    };
    Ok(OptimumBody {
        optimum: OptimumFields::new(&best, &variant.buoy, trajectory_samples),
        regime,
        q,
        generic,
    })
}

/// The summary of a frequency sweep.
#[derive(Debug, Serialize)]
pub(crate) struct FrequencySummary {
    /// Per variant.
    pub variants: Vec<crate::engine::summary::VariantSummary<FrequencyDigest>>,
}

impl Kind for FrequencySweep {
    const KIND: crate::kinds::StudyKind = crate::kinds::StudyKind::FrequencySweep;
    const TITLE: &'static str = "frequency sweep";
    type Wire = FrequencySweepWire;
    type Item = f64;
    type Body = OptimumBody;
    type Summary = FrequencySummary;
    type Shared = ();

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout {
            compare_generic: wire.compare_generic,
            ..Layout::single()
        })
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, _common: &Common) -> Result<Self, StudyError> {
        Ok(Self {
            trajectory_samples: trajectory_samples(cx, wire.trajectory_samples)?,
        })
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<f64> {
        common.frequencies_rad_s.clone()
    }

    fn prepare(&self, _run: &RunContext<'_>) -> Result<(), StudyError> {
        Ok(())
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        omega_rad_s: &f64,
    ) -> Result<OptimumBody, String> {
        optimum_at(
            run,
            variant,
            *omega_rad_s,
            None,
            true,
            self.trajectory_samples,
        )
    }

    fn summarise(&self, common: &Common, records: &[Record<OptimumBody>]) -> FrequencySummary {
        FrequencySummary {
            variants: crate::engine::summary::per_variant(common, records, |_, rs| {
                frequency_digest(rs)
            }),
        }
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
