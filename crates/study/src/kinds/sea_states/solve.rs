//! The optimum of one variant (and its generic counterpart) in one sea
//! state of the grid.

use spamd_model::{Buoy, HydroCoefficients};
use spamd_optimise::sea_state::{
    optimise_sea_state_admissible, per_frequency_optimal, SeaLimits, SeaStateSettings,
};

use super::record::{SeaBody, SeaOptimumFields};
use super::section::SeaStudy;
use crate::engine::RunContext;
use crate::study::Variant;

/// One buoy in sea state `s`: the optimum and, if asked, the reference.
fn solve(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
    hydro: &[HydroCoefficients],
) -> Result<SeaOptimumFields, String> {
    let (_, d) = sea.sea(s).map_err(|e| e.to_string())?;
    let problem = v.free_problem();
    let o = optimise_sea_state_admissible(
        buoy,
        hydro,
        &d,
        &sea.drag,
        v.wave.depth_factor,
        &problem,
        &SeaStateSettings::default(),
        &SeaLimits {
            limits: v.limits,
            statistic: v.statistic,
        },
    )
    .map_err(|e| e.to_string())?;
    let mut m = SeaOptimumFields::new(&o, buoy, sea.rated_power_w);
    if sea.per_frequency_reference {
        let r = per_frequency_optimal(buoy, hydro, &d, &v.wave, &problem, &run.common.optimiser)
            .map_err(|e| e.to_string())?;
        m.per_frequency_power_w = Some(r.mean_power_w);
        m.power_over_per_frequency = Some(o.optimum.response.mean_power_w / r.mean_power_w);
        m.per_frequency_not_converged = Some(r.not_converged);
    }
    Ok(m)
}

/// The optimum of `v` (and its generic counterpart) in sea state `s`.
pub(crate) fn sea_state_case(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    s: usize,
) -> Result<SeaBody, String> {
    let (i, j) = sea.cell(s);
    let (p, d) = sea.sea(s).map_err(|e| e.to_string())?;
    let hydro: Vec<HydroCoefficients> = d
        .components
        .iter()
        .map(|c| run.hydro.get(&v.buoy, c.omega_rad_s).map(|e| e.0))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mine = solve(run, sea, v, &v.buoy, s, &hydro)?;
    let generic = match &v.generic {
        Some(g) => Some(solve(run, sea, v, g, s, &hydro).map_err(|e| format!("generic: {e}"))?),
        None => None,
    };
    Ok(SeaBody {
        sea_state: s,
        row: i,
        column: j,
        hs_m: sea.hs_m[i],
        period_s: sea.periods_s[j],
        peak_omega_rad_s: 2.0 * std::f64::consts::PI / p.tp_s,
        occurrence_probability: sea.diagram.as_ref().map(|d| d.probability[i][j]),
        tp_s: p.tp_s,
        te_s: p.tp_s * p.shape.te_over_tp(),
        components: d.components.len(),
        variance_ratio: d.variance_ratio(),
        power_ratio_vs_generic: generic.as_ref().map(|g| mine.power_w / g.power_w),
        q: generic
            .as_ref()
            .map(|g| mine.capture_width_ratio / g.capture_width_ratio),
        optimum: mine,
        generic,
    })
}
