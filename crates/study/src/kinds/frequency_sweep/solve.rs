//! The per-frequency optimum of one variant under its limits, paired with
//! its generic counterpart's. The generic optimum depends on none of what
//! makes designs differ but the generic buoy sees (a design sweep's offset
//! angle and mass ratio, say): a run computes it once per distinct input
//! ([`GenericMemo`]) and every case with those inputs shares it.

use spamd_model::{Buoy, HydroCoefficients};
use spamd_optimise::admissible::{optimise_admissible, AdmissibleOptimum};
use spamd_optimise::constrained::ConstrainedSettings;
use spamd_optimise::passive::{classify_regime, Problem, Tether};

use super::record::{OptimumBody, UnconstrainedFields};
use crate::engine::{Memo, MemoKey, RunContext};
use crate::records::OptimumFields;
use crate::study::Variant;

/// The best design of `buoy` under the variant's limits.
fn headline(
    run: &RunContext<'_>,
    variant: &Variant,
    buoy: &Buoy,
    h: &HydroCoefficients,
    problem: &Problem,
) -> Result<AdmissibleOptimum, String> {
    optimise_admissible(
        buoy,
        h,
        &variant.wave,
        problem,
        &run.common.optimiser,
        &variant.limits,
        &ConstrainedSettings::default(),
        false,
    )
    .map_err(|e| e.to_string())
}

/// The generic counterpart's optimum as a record keeps it.
#[derive(Debug, Clone)]
pub(crate) struct GenericOptimum {
    /// Its record fields.
    fields: OptimumFields,
    /// Its RCW (the denominator of q).
    rcw: f64,
    /// Whether it meets the limits.
    admissible: bool,
}

/// The generic counterparts' optima of a run, shared by the cases with the
/// same inputs (an `Err` is the case's message).
pub(crate) type GenericMemo = Memo<Result<GenericOptimum, String>>;

/// One per-frequency case of a variant: its frequency and the tether (the
/// variant's range when `None`).
pub(crate) type FrequencyCase<'a> = (&'a Variant, f64, Option<Tether>);

/// The problem of `variant` with `tether` (its range when `None`).
fn problem_of(variant: &Variant, tether: Option<Tether>) -> Problem {
    let mut problem = variant.free_problem();
    if let Some(t) = tether {
        problem.tether = t;
    }
    problem
}

/// Every input of the generic optimum of `variant` (its generic buoy `g`,
/// coefficients `h`) with `problem`: what [`headline`] and
/// [`OptimumFields::new`] read.
fn generic_key(
    run: &RunContext<'_>,
    variant: &Variant,
    g: &Buoy,
    h: &HydroCoefficients,
    problem: &Problem,
    trajectory_samples: usize,
) -> MemoKey {
    MemoKey::of((
        g,
        h,
        &variant.wave,
        problem,
        &run.common.optimiser,
        &variant.limits,
        trajectory_samples,
    ))
}

/// The memo of the generic optima that `cases` need, computed in parallel
/// on the current rayon pool. A case whose coefficients fail plans nothing
/// (it fails before it gets there).
pub(crate) fn generic_memo(
    run: &RunContext<'_>,
    cases: &[FrequencyCase<'_>],
    trajectory_samples: usize,
) -> GenericMemo {
    use rayon::prelude::*;
    let keys: Vec<MemoKey> = cases
        .par_iter()
        .filter_map(|(variant, omega_rad_s, tether)| {
            let g = variant.generic.as_ref()?;
            let (h, _) = run.hydro.get(&variant.buoy, *omega_rad_s).ok()?;
            let problem = problem_of(variant, *tether);
            Some(generic_key(
                run,
                variant,
                g,
                &h,
                &problem,
                trajectory_samples,
            ))
        })
        .collect();
    Memo::expecting(keys)
}

/// Optimises `variant` at `omega_rad_s` with K, B free and `tether` (the
/// variant's range when `None`) under its limits, paired with its generic
/// counterpart (from `generics` when another case shares it); classifies
/// the regime when asked.
pub(crate) fn optimum_at(
    run: &RunContext<'_>,
    generics: &GenericMemo,
    variant: &Variant,
    omega_rad_s: f64,
    tether: Option<Tether>,
    classify: bool,
    trajectory_samples: usize,
) -> Result<OptimumBody, String> {
    let (h, _) = run
        .hydro
        .get(&variant.buoy, omega_rad_s)
        .map_err(|e| e.to_string())?;
    let settings = &run.common.optimiser;
    let problem = problem_of(variant, tether);
    let best = headline(run, variant, &variant.buoy, &h, &problem)?;
    let regime = classify.then(|| classify_regime(&best.optimum, omega_rad_s, settings.regime_tol));
    let (q, generic, generic_admissible) = match &variant.generic {
        Some(g) => {
            let key = generic_key(run, variant, g, &h, &problem, trajectory_samples);
            let go = generics.get(key, || {
                let go =
                    headline(run, variant, g, &h, &problem).map_err(|e| format!("generic: {e}"))?;
                Ok(GenericOptimum {
                    fields: OptimumFields::new(&go.optimum, g, trajectory_samples),
                    rcw: go.optimum.rcw,
                    admissible: go.admissibility.admissible,
                })
            })?;
            (
                Some(best.optimum.rcw / go.rcw),
                Some(go.fields),
                Some(go.admissible),
            )
        }
        None => (None, None, None),
    };
    Ok(OptimumBody {
        optimum: OptimumFields::new(&best.optimum, &variant.buoy, trajectory_samples),
        admissible: best.admissibility.admissible,
        violated: best.admissibility.violated.clone(),
        limit_checks: best.admissibility.checks.clone(),
        headline: best.headline,
        unconstrained: best.unconstrained.as_ref().map(|u| UnconstrainedFields {
            power_w: u.0.power_w,
            rcw: u.0.rcw,
            pto_stiffness_n_m: u.0.pto.stiffness_n_m,
            pto_damping_n_s_m: u.0.pto.damping_n_s_m,
            tether_length_m: u.0.pto.tether_length_m,
            violated: u.1.violated.clone(),
        }),
        regime,
        q,
        generic,
        generic_admissible,
    })
}
