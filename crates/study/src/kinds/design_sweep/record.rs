//! The validated design sweep, its items, record bodies and summary.

use serde::{Deserialize, Serialize};

use crate::engine::summary::VariantSummary;
use crate::engine::Record;
use crate::kinds::frequency_sweep::{FrequencyDigest, GenericMemo, OptimumBody};
use crate::kinds::sea_states::{SeaBody, SeaDigest, SeaGenericMemo, SeaStudy, SeaSummary};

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

/// What the designs of a run share: the generic counterparts' optima of the
/// objective's cases (the other memo stays empty).
#[derive(Default)]
pub(crate) struct DesignShared {
    /// Per frequency (RCW objective).
    pub frequency: GenericMemo,
    /// Per sea state (annual-energy objective).
    pub sea: SeaGenericMemo,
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

/// One design's digest, by objective.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub(crate) enum DesignDigest {
    /// A frequency sweep's digest.
    Rcw(FrequencyDigest),
    /// A site's digest.
    Sea(Box<SeaDigest>),
}

/// The summary, by objective.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub(crate) enum DesignSummary {
    /// Frequency-sweep digests per design.
    Rcw {
        /// Per design.
        variants: Vec<VariantSummary<FrequencyDigest>>,
        /// The best designs by band-mean RCW, best first (at most
        /// [`MAX_RANKED`]).
        ranked_by_band_mean_rcw: Vec<RankedByRcw>,
    },
    /// Site digests per design and the energy ranking.
    AnnualEnergy(SeaSummary),
}

/// Most designs listed in a ranking of `summary.json`.
pub(crate) const MAX_RANKED: usize = 1000;

/// One row of the band-mean RCW ranking.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct RankedByRcw {
    /// Variant index.
    pub variant: usize,
    /// Buoy label.
    pub buoy: String,
    /// Swept parameters.
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// Band-mean RCW.
    pub band_mean_rcw: Option<f64>,
    /// Band-mean q.
    pub band_mean_q: Option<f64>,
    /// Band-mean power, W.
    pub band_mean_power_w: Option<f64>,
}

/// The designs of `variants` best band-mean RCW first, at most [`MAX_RANKED`].
pub(crate) fn rank_by_rcw(variants: &[VariantSummary<FrequencyDigest>]) -> Vec<RankedByRcw> {
    let mut rows: Vec<RankedByRcw> = variants
        .iter()
        .map(|v| RankedByRcw {
            variant: v.header.variant,
            buoy: v.header.buoy.clone(),
            parameters: v.header.parameters.clone(),
            band_mean_rcw: v.digest.band_mean_rcw,
            band_mean_q: v.digest.band_mean_q,
            band_mean_power_w: v.digest.band_mean_power_w,
        })
        .collect();
    let key = |r: &RankedByRcw| r.band_mean_rcw.unwrap_or(f64::NEG_INFINITY);
    rows.sort_by(|a, b| key(b).total_cmp(&key(a)).then(a.variant.cmp(&b.variant)));
    rows.truncate(MAX_RANKED);
    rows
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
                Outcome::Infeasible {
                    feasible,
                    infeasible,
                    at,
                } => Outcome::Infeasible {
                    feasible: *feasible,
                    infeasible: infeasible.clone(),
                    at: at.clone(),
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
