//! The per-frequency optimum of one variant, paired with its generic
//! counterpart's.

use spamd_optimise::passive::{classify_regime, optimise_frequency, Tether};

use super::record::OptimumBody;
use crate::engine::RunContext;
use crate::records::OptimumFields;
use crate::study::Variant;

/// Optimises `variant` at `omega_rad_s` with K, B free and `tether` (the
/// variant's range when `None`), paired with its generic counterpart;
/// classifies the regime when asked.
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
