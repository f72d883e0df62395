//! The per-frequency optimum of one variant under its limits, paired with
//! its generic counterpart's.

use spamd_model::{Buoy, HydroCoefficients};
use spamd_optimise::admissible::{optimise_admissible, AdmissibleOptimum};
use spamd_optimise::constrained::ConstrainedSettings;
use spamd_optimise::passive::{classify_regime, Problem, Tether};

use super::record::{OptimumBody, UnconstrainedFields};
use crate::engine::RunContext;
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

/// Optimises `variant` at `omega_rad_s` with K, B free and `tether` (the
/// variant's range when `None`) under its limits, paired with its generic
/// counterpart; classifies the regime when asked.
pub(crate) fn optimum_at(
    run: &RunContext<'_>,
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
    let mut problem = variant.free_problem();
    if let Some(t) = tether {
        problem.tether = t;
    }
    let best = headline(run, variant, &variant.buoy, &h, &problem)?;
    let regime = classify.then(|| classify_regime(&best.optimum, omega_rad_s, settings.regime_tol));
    let (q, generic, generic_admissible) = match &variant.generic {
        Some(g) => {
            let go =
                headline(run, variant, g, &h, &problem).map_err(|e| format!("generic: {e}"))?;
            (
                Some(best.optimum.rcw / go.optimum.rcw),
                Some(OptimumFields::new(&go.optimum, g, trajectory_samples)),
                Some(go.admissibility.admissible),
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
