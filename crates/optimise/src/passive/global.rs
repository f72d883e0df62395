//! The global per-frequency optimum: coarse scan over L with the closed-form
//! (frozen-drag) (K, B) at each length, local refinement from the scan's
//! local maxima in (K, B, L), snapping onto bounds, and the final evaluation.

use std::cell::Cell;

use spamd_model::modal::surge_pendulum_rad_s;
use spamd_model::{evaluate, Buoy, HydroCoefficients, PtoSettings, WaveCase};

use super::closed_form::frozen_drag_seed;
use super::objective::{PowerModel, WarmPower};
use super::{Method, Optimum, Problem, Settings, Status, Tether, Variable};
use crate::error::{invalid, OptimiseError};
use crate::search::nelder_mead::Plan;
use crate::search::scan::{best_refinement, candidates, newton_starts, scan_lengths};
use crate::search::snap::{snap_length, snap_stiffness, LengthSnap};
use crate::search::{
    design, lbfgs, nelder_mead, newton, Local, Objective, Outcome, Steps, Tracked,
};
use crate::tether::BOUND_TOL;

/// Most Nelder-Mead restarts after the first run.
const MAX_RESTARTS: usize = 6;

/// Maximises the mean absorbed power of `buoy` at the frequency of `hydro`
/// over the free variables of `problem`, globally over the tether range.
///
/// Errors only for invalid input (problem, settings, wave, hydro); a local
/// refinement that does not converge is reported in [`Optimum::status`].
pub fn optimise_frequency(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<Optimum, OptimiseError> {
    validate_case(buoy, hydro, wave, problem, settings)?;
    let model = PowerModel::new(buoy, hydro, wave);
    let best = global_search(&model, problem, settings);
    finish(buoy, hydro, wave, problem, best)
}

/// Checks everything `optimise_frequency` takes.
pub(crate) fn validate_case(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<(), OptimiseError> {
    settings.validate()?;
    problem.validate(buoy)?;
    let w = hydro.omega_rad_s;
    if !(w.is_finite() && w > 0.0) {
        return Err(invalid("omega_rad_s", w, "must be finite and > 0"));
    }
    let a = wave.amplitude_m;
    if !(a.is_finite() && a > 0.0) {
        return Err(invalid("wave_amplitude_m", a, "must be finite and > 0"));
    }
    Ok(())
}

/// Scale of K: the heave-resonance stiffness (m + A33) omega^2 (P15).
fn stiffness_reference_n_m(model: &PowerModel) -> f64 {
    let h = model.hydro();
    (model.buoy().mass_kg + h.added_mass_heave_kg) * h.omega_rad_s * h.omega_rad_s
}

/// The tether length whose P16 pendulum frequency is omega, unclipped, m.
pub(crate) fn pendulum_length_m(model: &PowerModel) -> f64 {
    let b = model.buoy();
    let h = model.hydro();
    let w = h.omega_rad_s;
    // omega_x(L)^2 (L + r) is independent of L.
    let c = surge_pendulum_rad_s(b, h, 1.0).powi(2) * (1.0 + b.radius_m());
    c / (w * w) - b.radius_m()
}

/// Refines (K, B[, L]) from `start` with the chosen method, L free over
/// `tether` (held when it is fixed); `amp` is the warm start of the drag
/// amplitudes and `l_step_m` the initial Nelder-Mead step in L.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_from(
    model: &PowerModel,
    problem: &Problem,
    tether: Tether,
    start: PtoSettings,
    p_ref_w: f64,
    amp: [f64; 2],
    l_step_m: f64,
    settings: &Settings,
) -> Outcome {
    let k_ref = stiffness_reference_n_m(model);
    let k_scale = if start.stiffness_n_m > 1e-2 * k_ref {
        start.stiffness_n_m
    } else {
        k_ref
    };
    let b_scale = if start.damping_n_s_m > 0.0 && start.damping_n_s_m.is_finite() {
        start.damping_n_s_m
    } else {
        model.hydro().damping_heave_n_s_m.max(1.0)
    };
    let layout = problem.layout(k_scale, b_scale, tether);
    let tracked = Tracked::new(WarmPower::new(model, layout.fixed_length(), amp));
    let local = Local::new(&tracked, layout, p_ref_w);
    // The start itself is a candidate (also when nothing is free).
    tracked.power(start);
    let (status, note) = if layout.dim == 0 {
        (Status::Converged, None)
    } else {
        let x0 = layout.encode(&start);
        let res = match settings.method {
            Method::NelderMead => {
                let plan = Plan {
                    steps: layout.steps(
                        &x0,
                        Steps {
                            k: 0.1,
                            b: 0.1,
                            l_m: l_step_m,
                        },
                    ),
                    rel_tol: settings.rel_tol,
                    max_iterations: settings.max_iterations,
                    restarts: MAX_RESTARTS,
                };
                nelder_mead::refine(&local, x0, &plan)
            }
            Method::Lbfgs => lbfgs::refine(&local, x0, settings.rel_tol, settings.max_iterations),
            Method::Newton => newton::refine(&local, x0, settings.rel_tol, settings.max_iterations),
        };
        (res.status, res.note)
    };
    Outcome {
        best: tracked.best(),
        status,
        note,
        evaluations: tracked.evaluations(),
    }
}

/// The closed-form seed at one length, falling back to the P15 stiffness
/// and the heave radiation damping if the system is singular: (K, B, L) and
/// its power.
pub(crate) fn seed_at(
    model: &PowerModel,
    problem: &Problem,
    l: f64,
    amp: &mut [f64; 2],
    evaluations: &mut usize,
) -> (PtoSettings, f64) {
    let sys = model.at_length(l);
    match frozen_drag_seed(
        model,
        &sys,
        problem.stiffness,
        problem.damping,
        amp,
        evaluations,
    ) {
        Some((k, b, p)) => (design(k, b, l), p),
        None => {
            let k = problem
                .stiffness
                .fixed()
                .unwrap_or_else(|| stiffness_reference_n_m(model));
            let b = problem
                .damping
                .fixed()
                .unwrap_or_else(|| model.hydro().damping_heave_n_s_m.max(1.0));
            *evaluations += 1;
            (design(k, b, l), model.power(&sys, k, b, amp))
        }
    }
}

/// Coarse scan plus local refinement plus snapping (SPEC 8.4 steps 1-3).
pub(crate) fn global_search(model: &PowerModel, problem: &Problem, settings: &Settings) -> Outcome {
    let evaluations = Cell::new(0);
    let tether = problem.tether;
    let (min, max) = tether.range_m();
    let lengths = if tether.is_free() {
        scan_lengths(
            min,
            max,
            settings.tether_scan_points,
            Some(pendulum_length_m(model)),
        )
    } else {
        vec![min]
    };
    // Scan, warm-starting the drag amplitudes along L.
    let mut amp = [1.0, 1.0];
    let mut n = 0;
    let scan: Vec<(PtoSettings, f64, [f64; 2])> = lengths
        .iter()
        .map(|&l| {
            let (seed, p) = seed_at(model, problem, l, &mut amp, &mut n);
            (seed, p, amp)
        })
        .collect();
    evaluations.set(n);
    let powers: Vec<f64> = scan.iter().map(|s| s.1).collect();
    // A Newton refinement climbs the basin it starts in: the scan's peaks,
    // and points where the seed changes branch (K = 0 or not), need one.
    let branch: Vec<bool> = scan.iter().map(|s| s.0.stiffness_n_m == 0.0).collect();
    let starts = match settings.method {
        Method::Newton => newton_starts(&powers, &branch),
        Method::NelderMead | Method::Lbfgs => candidates(&powers),
    };
    let l_step_m = if tether.is_free() {
        0.5 * (max - min) / (settings.tether_scan_points - 1) as f64
    } else {
        0.0
    };
    let refine = |i: usize| {
        let (seed, p, a) = scan[i];
        let res = refine_from(model, problem, tether, seed, p, a, l_step_m, settings);
        evaluations.set(evaluations.get() + res.evaluations);
        res
    };
    let mut found = best_refinement(&starts, settings.refine_starts, refine, |r| r.best.power_w)
        .expect("at least one refinement start");
    // Snap onto bounds that the transforms approach only asymptotically;
    // a design put on a bound is evaluated from a cold drag start.
    let fresh = |pto: PtoSettings| {
        evaluations.set(evaluations.get() + 1);
        WarmPower::new(model, Some(pto.tether_length_m), [1.0, 1.0]).power_w(&pto)
    };
    snap_length(
        &mut found,
        (min, max),
        LengthSnap {
            put_within: BOUND_TOL,
            reoptimise_within: tether.is_free().then_some(1e-3),
            tol: settings.rel_tol,
        },
        fresh,
        |bound, best| {
            let res = refine_from(
                model,
                problem,
                Tether::Fixed { length_m: bound },
                PtoSettings {
                    tether_length_m: bound,
                    ..best.pto
                },
                best.power_w,
                [1.0, 1.0],
                0.0,
                settings,
            );
            evaluations.set(evaluations.get() + res.evaluations);
            res
        },
    );
    if matches!(problem.stiffness, Variable::Free) {
        let k_ref = stiffness_reference_n_m(model);
        snap_stiffness(&mut found, k_ref, 1e-8, settings.rel_tol, fresh);
    }
    found.evaluations = evaluations.get();
    found
}

/// Builds the [`Optimum`] with the model's full evaluation.
pub(crate) fn finish(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    found: Outcome,
) -> Result<Optimum, OptimiseError> {
    let best = found.best;
    if !best.power_w.is_finite() {
        return Err(OptimiseError::Model(
            spamd_model::ModelError::InvalidDesign(
                "no design with a finite power was found (singular system everywhere)".into(),
            ),
        ));
    }
    let pto = best.pto;
    let evaluation = evaluate(buoy, hydro, &pto, wave)?;
    let (lower, upper) = problem.tether.at_bounds(pto.tether_length_m);
    Ok(Optimum {
        pto,
        power_w: evaluation.response.power.total_w,
        rcw: evaluation.rcw,
        evaluations: found.evaluations,
        status: found.status,
        evaluation,
        at_lower_tether_bound: lower,
        at_upper_tether_bound: upper,
        note: found.note,
    })
}
