//! Snapping an optimum onto the bounds that the smooth transforms approach
//! only asymptotically (SPEC 8.4 step 3, 10.6).

use spamd_model::PtoSettings;

use super::objective::Best;
use super::status::Status;

/// Where a search ended: its best design, how its refinement ended, and
/// the evaluations spent.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    /// The best design found.
    pub best: Best,
    /// How the refinement that found it ended.
    pub status: Status,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

/// When L is snapped onto a bound, as fractions of the L range.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LengthSnap {
    /// Within this distance (but not on the bound) L is put on the bound.
    pub put_within: f64,
    /// Within this larger distance the design is re-optimised on the bound;
    /// `None`: never.
    pub reoptimise_within: Option<f64>,
    /// A snap is kept when it keeps at least 1 - `tol` of the power.
    pub tol: f64,
}

/// Moves `outcome` onto L = `min` or `max` (in that order) where `rule`
/// says and the power does not drop by more than its tolerance. `power_at`
/// evaluates a design put on a bound; `reoptimise` refines at a fixed
/// length from the best design (its status and note replace the
/// outcome's when kept; its evaluations are the caller's to count).
pub(crate) fn snap_length(
    outcome: &mut Outcome,
    (min, max): (f64, f64),
    rule: LengthSnap,
    mut power_at: impl FnMut(PtoSettings) -> f64,
    mut reoptimise: impl FnMut(f64, &Best) -> Outcome,
) {
    let range = max - min;
    for bound in [min, max] {
        let best = outcome.best;
        let distance = (best.pto.tether_length_m - bound).abs();
        if distance == 0.0 {
            continue;
        }
        if distance <= rule.put_within * range {
            let pto = PtoSettings {
                tether_length_m: bound,
                ..best.pto
            };
            let p = power_at(pto);
            if p >= best.power_w * (1.0 - rule.tol) {
                outcome.best = Best { power_w: p, pto };
            }
        } else if rule
            .reoptimise_within
            .is_some_and(|within| distance <= within * range)
        {
            let res = reoptimise(bound, &best);
            if res.best.power_w >= best.power_w * (1.0 - rule.tol) {
                outcome.best = res.best;
                outcome.status = res.status;
                outcome.note = res.note;
            }
        }
    }
}

/// Puts K = 0 when it is below `within` of `k_ref_n_m` and the power does
/// not drop by more than `tol`; `power_at` evaluates the design with K = 0.
pub(crate) fn snap_stiffness(
    outcome: &mut Outcome,
    k_ref_n_m: f64,
    within: f64,
    tol: f64,
    power_at: impl FnOnce(PtoSettings) -> f64,
) {
    let best = outcome.best;
    let k = best.pto.stiffness_n_m;
    if k > 0.0 && k < within * k_ref_n_m {
        let pto = PtoSettings {
            stiffness_n_m: 0.0,
            ..best.pto
        };
        let p = power_at(pto);
        if p >= best.power_w * (1.0 - tol) {
            outcome.best = Best { power_w: p, pto };
        }
    }
}
