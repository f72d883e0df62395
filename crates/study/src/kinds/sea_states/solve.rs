//! The optimum of one variant (and its generic counterpart) in one sea
//! state of the grid, under the variant's limits, with the spectral
//! integrals converged (or on the study's bins, their error estimated).

use spamd_model::sea::{
    converged_sea_response, grid_error, grid_for, DiscreteSea, QuadratureGrid, Spectrum,
};
use spamd_model::{Buoy, HydroCoefficients, HydroSource};
use spamd_optimise::sea_state::{
    optimise_sea_state_admissible, per_frequency_optimal, AdmissibleSeaOptimum, SeaLimits,
    SeaStateSettings,
};

use super::record::{SeaBody, SeaOptimumFields};
use super::section::{SeaQuadrature, SeaStudy};
use crate::engine::RunContext;
use crate::study::Variant;

/// Most re-optimisations on a finer grid when the optimum's quadrature
/// error exceeds the target.
const MAX_REGRIDS: usize = 3;

/// The optimum of `buoy` in `sea` (with `hydro` at its components).
fn optimise_on(
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    d: &DiscreteSea,
    hydro: &[HydroCoefficients],
) -> Result<AdmissibleSeaOptimum, String> {
    optimise_sea_state_admissible(
        buoy,
        hydro,
        d,
        &sea.drag,
        v.wave.depth_factor,
        &v.free_problem(),
        &SeaStateSettings::default(),
        &SeaLimits {
            limits: v.limits,
            statistic: v.statistic,
        },
    )
    .map_err(|e| e.to_string())
}

/// One buoy in sea state `s`: the optimum, the components it was found on
/// and the estimated quadrature error there.
fn solve(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
) -> Result<SeaOptimumFields, String> {
    let spectrum = Spectrum::Parametric(sea.spectrum(s).map_err(|e| e.to_string())?);
    let source: std::sync::Arc<dyn HydroSource> =
        run.hydro.source(buoy).map_err(|e| e.to_string())?;
    let range = run.common.hydro.range_rad_s();
    let drag = &sea.drag;
    let depth = v.wave.depth_factor;
    let (o, d, hydro, error) = match &sea.quadrature {
        SeaQuadrature::Bins(_) => {
            let d = sea
                .binned(s)
                .ok_or("internal: binned quadrature without bins")?
                .map_err(|e| e.to_string())?;
            let hydro: Vec<HydroCoefficients> = d
                .components
                .iter()
                .map(|c| run.hydro.get(buoy, c.omega_rad_s).map(|e| e.0))
                .collect::<Result<_, _>>()
                .map_err(|e| e.to_string())?;
            let o = optimise_on(sea, v, buoy, &d, &hydro)?;
            // The bins' error: their mean power against the converged one.
            let c = converged_sea_response(
                buoy,
                source.as_ref(),
                &spectrum,
                &o.optimum.pto,
                drag,
                depth,
                &Default::default(),
                range,
            )
            .map_err(|e| e.to_string())?;
            let p = c.response.mean_power_w;
            let error = ((o.optimum.response.mean_power_w - p) / p).abs();
            (o, d, hydro, error)
        }
        SeaQuadrature::Converged(q) => {
            // Optimise on the design-independent starting grid; while the
            // optimum's estimated error is above the target, re-grid for
            // that design and optimise again.
            let mut grid =
                QuadratureGrid::initial(&spectrum, q, range).map_err(|e| e.to_string())?;
            let mut regrids = 0;
            loop {
                let d = grid.sea(&spectrum).map_err(|e| e.to_string())?;
                let hydro = grid.hydro(source.as_ref()).map_err(|e| e.to_string())?;
                let o = optimise_on(sea, v, buoy, &d, &hydro)?;
                let pto = o.optimum.pto;
                let check = grid_error(&grid, buoy, source.as_ref(), &spectrum, &pto, drag, depth)
                    .map_err(|e| e.to_string())?;
                if check.error_rel <= q.rel_tol || regrids == MAX_REGRIDS {
                    break (o, d, hydro, check.error_rel);
                }
                regrids += 1;
                let finer = grid_for(
                    buoy,
                    source.as_ref(),
                    &spectrum,
                    &pto,
                    drag,
                    depth,
                    q,
                    range,
                )
                .map_err(|e| e.to_string())?;
                grid = if finer.len() > grid.len() {
                    finer
                } else {
                    grid.refined()
                };
            }
        }
    };
    let mut m = SeaOptimumFields::new(&o, buoy, sea.rated_power_w, &d, error);
    if sea.per_frequency_reference {
        let r = per_frequency_optimal(
            buoy,
            &hydro,
            &d,
            &v.wave,
            &v.free_problem(),
            &run.common.optimiser,
        )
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
    let p = sea.spectrum(s).map_err(|e| e.to_string())?;
    let mine = solve(run, sea, v, &v.buoy, s)?;
    let generic = match &v.generic {
        Some(g) => Some(solve(run, sea, v, g, s).map_err(|e| format!("generic: {e}"))?),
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
        power_ratio_vs_generic: generic.as_ref().map(|g| mine.power_w / g.power_w),
        q: generic
            .as_ref()
            .map(|g| mine.capture_width_ratio / g.capture_width_ratio),
        optimum: mine,
        generic,
    })
}
