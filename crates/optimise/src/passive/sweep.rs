//! Tether sweep (paper section 5.1), frequency sweep (5.2) and the paired
//! SPAMD / generic sweep with the efficiency ratio q (P26).

use serde::Serialize;
use spamd_model::{Buoy, HydroCoefficients, WaveCase};

use super::global::{finish, global_search, refine_from, seed_at, validate_case};
use super::objective::PowerModel;
use super::regime::{classify_regime, regime_boundaries, Regime, RegimeBoundary};
use super::{OptimiseError, Optimum, Problem, Settings, Tether, Variable};
use crate::search::design;

/// K and B optimised at each of `lengths_m` (each a fixed tether length) at
/// the frequency of `hydro`, warm-starting each length from the previous
/// optimum (or the closed-form seed if that is better).
pub fn tether_sweep(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    lengths_m: &[f64],
    settings: &Settings,
) -> Result<Vec<Optimum>, OptimiseError> {
    let free = Problem {
        stiffness: Variable::Free,
        damping: Variable::Free,
        tether: Tether::Fixed { length_m: 1.0 },
    };
    for &l in lengths_m {
        validate_case(buoy, hydro, wave, &free.with_fixed_tether(l), settings)?;
    }
    let model = PowerModel::new(buoy, hydro, wave);
    let mut amp = [1.0, 1.0];
    let mut previous: Option<(f64, f64)> = None;
    let mut out = Vec::with_capacity(lengths_m.len());
    for &l in lengths_m {
        let problem = free.with_fixed_tether(l);
        let mut evaluations = 0;
        let (mut start, mut p_start) = seed_at(&model, &problem, l, &mut amp, &mut evaluations);
        if let Some((k, b)) = previous {
            let p = model.power(&model.at_length(l), k, b, &mut amp);
            evaluations += 1;
            if p.is_finite() && (p_start.is_nan() || p > p_start) {
                (start, p_start) = (design(k, b, l), p);
            }
        }
        let mut found = refine_from(
            &model,
            &problem,
            problem.tether,
            start,
            p_start,
            amp,
            0.0,
            settings,
        );
        evaluations += found.evaluations;
        found.evaluations = evaluations;
        previous = Some((found.best.pto.stiffness_n_m, found.best.pto.damping_n_s_m));
        out.push(finish(buoy, hydro, wave, &problem, found)?);
    }
    Ok(out)
}

/// One optimised frequency of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// The global optimum at this frequency.
    pub optimum: Optimum,
    /// Its operating regime ([`classify_regime`] with [`Settings::regime_tol`]).
    pub regime: Regime,
}

/// A frequency sweep with its regime boundaries.
#[derive(Debug, Clone, Serialize)]
pub struct FrequencySweep {
    /// One point per frequency, in the order of the coefficients given.
    pub points: Vec<SweepPoint>,
    /// Changes of regime between neighbouring points.
    pub boundaries: Vec<RegimeBoundary>,
}

/// Optimises K, B, L at each frequency of `hydros` (give them in ascending
/// omega for meaningful boundaries) and classifies the regimes.
pub fn frequency_sweep(
    buoy: &Buoy,
    hydros: &[HydroCoefficients],
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<FrequencySweep, OptimiseError> {
    let points = hydros
        .iter()
        .map(|h| sweep_point(buoy, h, wave, problem, settings))
        .collect::<Result<Vec<_>, _>>()?;
    let pairs: Vec<(f64, Regime)> = points.iter().map(|p| (p.omega_rad_s, p.regime)).collect();
    Ok(FrequencySweep {
        boundaries: regime_boundaries(&pairs),
        points,
    })
}

fn sweep_point(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<SweepPoint, OptimiseError> {
    validate_case(buoy, hydro, wave, problem, settings)?;
    let model = PowerModel::new(buoy, hydro, wave);
    let optimum = finish(
        buoy,
        hydro,
        wave,
        problem,
        global_search(&model, problem, settings),
    )?;
    let omega = hydro.omega_rad_s;
    Ok(SweepPoint {
        omega_rad_s: omega,
        regime: classify_regime(&optimum, omega, settings.regime_tol),
        optimum,
    })
}

/// One frequency of the paired sweep.
#[derive(Debug, Clone, Serialize)]
pub struct PairedPoint {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// The SPAMD's optimum and regime.
    pub spamd: SweepPoint,
    /// The generic buoy's optimum (same hull, mass spread over the shell).
    pub generic: Optimum,
    /// q = RCW_spamd / RCW_generic (P26), each optimised on its own.
    pub q: f64,
}

/// The paper's comparison (section 5.2): the SPAMD `spamd` and its generic
/// buoy (`spamd.spec.generic()`, same environment) optimised over the same
/// `problem` at each frequency. The generic buoy's tether range is clipped
/// to the room under it if it has less (alpha = 0 there). Returns the points
/// and the SPAMD's regime boundaries.
pub fn paired_sweep(
    spamd: &Buoy,
    hydros: &[HydroCoefficients],
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<(Vec<PairedPoint>, Vec<RegimeBoundary>), OptimiseError> {
    let generic = Buoy::new(spamd.spec.generic(), spamd.env)?;
    let room = generic.max_tether_length_m();
    let generic_problem = Problem {
        tether: match problem.tether {
            Tether::Fixed { length_m } => Tether::Fixed { length_m },
            Tether::Range { min_m, max_m } => Tether::Range {
                min_m: min_m.min(room),
                max_m: max_m.min(room),
            },
        },
        ..*problem
    };
    let mut points = Vec::with_capacity(hydros.len());
    for h in hydros {
        let s = sweep_point(spamd, h, wave, problem, settings)?;
        validate_case(&generic, h, wave, &generic_problem, settings)?;
        let model = PowerModel::new(&generic, h, wave);
        let g = finish(
            &generic,
            h,
            wave,
            &generic_problem,
            global_search(&model, &generic_problem, settings),
        )?;
        points.push(PairedPoint {
            omega_rad_s: h.omega_rad_s,
            q: s.optimum.rcw / g.rcw,
            spamd: s,
            generic: g,
        });
    }
    let pairs: Vec<(f64, Regime)> = points
        .iter()
        .map(|p| (p.omega_rad_s, p.spamd.regime))
        .collect();
    let boundaries = regime_boundaries(&pairs);
    Ok((points, boundaries))
}
