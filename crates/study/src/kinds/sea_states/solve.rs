//! The optimum of one variant (and its generic counterpart) in one sea
//! state of the grid, under the variant's limits, with the spectral
//! integrals converged (or on the study's bins, their error estimated).
//! The generic counterpart's optimum depends on none of what makes designs
//! differ but the generic buoy sees: a run computes it once per distinct
//! input ([`SeaGenericMemo`]) and every case with those inputs shares it.

use spamd_model::sea::{
    converged_sea_response, solve_sea_response, DiscreteSea, SpectralQuadrature, Spectrum,
};
use spamd_model::{Buoy, HydroCoefficients, HydroSource, PtoSettings};
use spamd_optimise::admissible::Headline;
use spamd_optimise::passive::Status;
use spamd_optimise::sea_state::{
    optimise_sea_state_admissible, optimise_sea_state_converged, per_frequency_optimal, sea_checks,
    AdmissibleSeaOptimum, SeaLimits, SeaStateOptimum, SpectralSea,
};

use super::record::{SeaBody, SeaCell, SeaOptimumFields};
use super::section::{SeaQuadrature, SeaStudy};
use crate::engine::{Memo, MemoKey, RunContext};
use crate::study::Variant;

/// Sea state `s` on the study's bins, with `buoy`'s coefficients there.
fn binned(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    buoy: &Buoy,
    s: usize,
) -> Result<(DiscreteSea, Vec<HydroCoefficients>), String> {
    let d = sea
        .binned(s)
        .ok_or("internal: binned quadrature without bins")?
        .map_err(|e| e.to_string())?;
    let hydro = d
        .components
        .iter()
        .map(|c| run.hydro.get(buoy, c.omega_rad_s).map(|e| e.0))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    Ok((d, hydro))
}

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
        &sea.search,
        &limits(v),
    )
    .map_err(|e| e.to_string())
}

/// The variant's limits and the statistic they bound.
fn limits(v: &Variant) -> SeaLimits {
    SeaLimits {
        limits: v.limits,
        statistic: v.statistic,
    }
}

/// An optimum in one sea state, with what it was found on.
struct Found {
    /// The optimum under the limits.
    optimum: AdmissibleSeaOptimum,
    /// The spectral components.
    sea: DiscreteSea,
    /// The coefficients at the components.
    hydro: Vec<HydroCoefficients>,
    /// The quadrature's error estimate on a converged quadrature; `None`
    /// on the bins, whose error only a record needs ([`solve`] estimates
    /// it).
    converged_error_rel: Option<f64>,
}

/// The optimum under the limits of `buoy` in sea state `s` (`spectrum`,
/// with coefficients from `source`) on the study's quadrature.
fn found(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
    spectrum: &Spectrum,
    source: &dyn HydroSource,
) -> Result<Found, String> {
    Ok(match &sea.quadrature {
        SeaQuadrature::Bins(_) => {
            let (d, hydro) = binned(run, sea, buoy, s)?;
            Found {
                optimum: optimise_on(sea, v, buoy, &d, &hydro)?,
                sea: d,
                hydro,
                converged_error_rel: None,
            }
        }
        SeaQuadrature::Converged(q) => {
            let c = optimise_sea_state_converged(
                buoy,
                SpectralSea {
                    spectrum,
                    source,
                    range_rad_s: run.common.hydro.range_rad_s(),
                    quadrature: q,
                },
                &sea.drag,
                v.wave.depth_factor,
                &v.free_problem(),
                &sea.search,
                &limits(v),
            )
            .map_err(|e| e.to_string())?;
            Found {
                optimum: c.optimum,
                sea: c.sea,
                hydro: c.hydro,
                converged_error_rel: Some(c.quadrature_error_rel),
            }
        }
    })
}

/// The optimum under the limits of `v`'s buoy in sea state `s`, alone:
/// no generic counterpart, no error estimate of the bins, no
/// per-frequency reference (a design optimisation's inner problem, which
/// records none of them); a given design of the study is not used.
pub(crate) fn sea_state_optimum(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    s: usize,
) -> Result<AdmissibleSeaOptimum, String> {
    let spectrum = sea.spectrum(s).map_err(|e| e.to_string())?;
    let source = run.hydro.source(&v.buoy).map_err(|e| e.to_string())?;
    found(run, sea, v, &v.buoy, s, &spectrum, source.as_ref()).map(|f| f.optimum)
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
    let spectrum = sea.spectrum(s).map_err(|e| e.to_string())?;
    let source: std::sync::Arc<dyn HydroSource> =
        run.hydro.source(buoy).map_err(|e| e.to_string())?;
    let range = run.common.hydro.range_rad_s();
    let drag = &sea.drag;
    let depth = v.wave.depth_factor;
    if let Some(pto) = &sea.design {
        return given(run, sea, v, buoy, s, pto, &spectrum, source.as_ref());
    }
    let Found {
        optimum: o,
        sea: d,
        hydro,
        converged_error_rel,
    } = found(run, sea, v, buoy, s, &spectrum, source.as_ref())?;
    let error = match converged_error_rel {
        Some(e) => e,
        None => {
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
            ((o.optimum.response.mean_power_w - p) / p).abs()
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

/// A given design in sea state `s`: its response and checks on the study's
/// quadrature (converged, or the bins with their error estimated).
#[allow(clippy::too_many_arguments)]
fn given(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
    pto: &PtoSettings,
    spectrum: &Spectrum,
    source: &dyn HydroSource,
) -> Result<SeaOptimumFields, String> {
    let range = run.common.hydro.range_rad_s();
    let (drag, depth) = (&sea.drag, v.wave.depth_factor);
    let converged = |q: &SpectralQuadrature| {
        converged_sea_response(buoy, source, spectrum, pto, drag, depth, q, range)
            .map_err(|e| e.to_string())
    };
    let (d, hydro, response, error) = match &sea.quadrature {
        SeaQuadrature::Converged(q) => {
            let c = converged(q)?;
            (c.sea, c.hydro, c.response, c.quadrature_error_rel)
        }
        SeaQuadrature::Bins(_) => {
            let (d, hydro) = binned(run, sea, buoy, s)?;
            let r = solve_sea_response(buoy, &hydro, &d, pto, drag, depth)
                .map_err(|e| e.to_string())?;
            let p = converged(&SpectralQuadrature::default())?
                .response
                .mean_power_w;
            let error = ((r.mean_power_w - p) / p).abs();
            (d, hydro, r, error)
        }
    };
    let admissibility =
        sea_checks(buoy, &hydro, &d, pto, drag, &limits(v)).map_err(|e| e.to_string())?;
    let o = AdmissibleSeaOptimum {
        optimum: SeaStateOptimum {
            pto: *pto,
            response,
            evaluations: 1,
            status: Status::Converged,
            at_lower_tether_bound: false,
            at_upper_tether_bound: false,
            note: None,
        },
        admissibility,
        headline: Headline::Given,
        unconstrained: None,
    };
    Ok(SeaOptimumFields::new(
        &o,
        buoy,
        sea.rated_power_w,
        &d,
        error,
    ))
}

/// The generic counterparts' optima of a run, shared by the cases with the
/// same inputs (an `Err` is the case's message).
pub(crate) type SeaGenericMemo = Memo<Result<SeaOptimumFields, String>>;

/// Every input of [`solve`] for the generic buoy `g` of `v` in sea state
/// `s` but the run's own (the sea-state study, the hydrodynamics choice):
/// what it reads of the variant.
fn generic_key(run: &RunContext<'_>, v: &Variant, g: &Buoy, s: usize) -> MemoKey {
    MemoKey::of((
        g,
        s,
        &v.wave,
        v.free_problem(),
        &v.limits,
        &v.statistic,
        &run.common.optimiser,
    ))
}

/// The memo of the generic optima that `cases` (variant, sea state) need.
pub(crate) fn sea_generic_memo(
    run: &RunContext<'_>,
    cases: &[(&Variant, usize)],
) -> SeaGenericMemo {
    Memo::expecting(
        cases
            .iter()
            .filter_map(|(v, s)| Some(generic_key(run, v, v.generic.as_ref()?, *s))),
    )
}

/// The optimum of `v` (and its generic counterpart, from `generics` when
/// another case shares it) in sea state `s`.
pub(crate) fn sea_state_case(
    run: &RunContext<'_>,
    generics: &SeaGenericMemo,
    sea: &SeaStudy,
    v: &Variant,
    s: usize,
) -> Result<SeaBody, String> {
    // A failed case's record has no body: its message says which sea
    // state it was (a list of spectrum files has no axes to read it from).
    let at = |e: String| format!("{}: {e}", sea.describe(s));
    let f = sea.facts(s).map_err(|e| at(e.to_string()))?;
    let (i, j) = f.cell;
    let mine = solve(run, sea, v, &v.buoy, s).map_err(at)?;
    let generic = match &v.generic {
        Some(g) => Some(
            generics
                .get(generic_key(run, v, g, s), || {
                    solve(run, sea, v, g, s).map_err(|e| format!("generic: {e}"))
                })
                .map_err(at)?,
        ),
        None => None,
    };
    Ok(SeaBody {
        cell: SeaCell {
            sea_state: s,
            row: i,
            column: j,
            spectrum: f.spectrum,
            hs_m: f.hs_m,
            period_s: f.period_s,
            peak_omega_rad_s: 2.0 * std::f64::consts::PI / f.tp_s,
            occurrence_probability: sea.diagram.as_ref().map(|d| d.probability[i][j]),
            tp_s: f.tp_s,
            te_s: f.te_s,
        },
        power_ratio_vs_generic: generic.as_ref().map(|g| mine.power_w / g.power_w),
        q: generic.as_ref().map(|g| mine.rcw / g.rcw),
        optimum: mine,
        generic,
    })
}
