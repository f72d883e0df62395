//! The global per-frequency optimum: coarse scan over L with the closed-form
//! (frozen-drag) (K, B) at each length, local refinement of the best few scan
//! points in (K, B, L), snapping onto bounds, and the final evaluation.

use spamd_model::modal::surge_pendulum_rad_s;
use spamd_model::{evaluate, Buoy, HydroCoefficients, PtoSettings, WaveCase};

use super::closed_form::frozen_drag_seed;
use super::objective::PowerModel;
use super::transform::{Best, Layout, LocalProblem, LocalResult};
use super::{lbfgs, nelder_mead, Method, Optimum, Problem, Settings, Status, Variable};
use crate::error::{invalid, OptimiseError};
use crate::tether::BOUND_TOL;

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

/// The outcome of a search before the final evaluation.
#[derive(Debug, Clone)]
pub(crate) struct Found {
    pub best: Best,
    pub status: Status,
    pub note: Option<String>,
    pub evaluations: usize,
}

fn fixed(v: Variable) -> Option<f64> {
    match v {
        Variable::Fixed(x) => Some(x),
        Variable::Free => None,
    }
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

/// Uniform scan of [min, max] with `n` points plus the P16 seed.
fn scan_lengths(model: &PowerModel, min: f64, max: f64, n: usize) -> Vec<f64> {
    let mut ls: Vec<f64> = (0..n)
        .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
        .collect();
    ls[n - 1] = max;
    let seed = pendulum_length_m(model);
    if seed.is_finite() {
        ls.push(seed.clamp(min, max));
    }
    ls.sort_by(f64::total_cmp);
    ls.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (max - min));
    ls
}

/// Refines (K, B[, L]) from a start with the chosen method.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_from(
    model: &PowerModel,
    problem: &Problem,
    length: Result<(f64, f64), f64>,
    start: (f64, f64, f64),
    p_ref_w: f64,
    amp: [f64; 2],
    l_step_m: f64,
    settings: &Settings,
) -> LocalResult {
    let k_ref = stiffness_reference_n_m(model);
    let k_scale = if start.0 > 1e-2 * k_ref {
        start.0
    } else {
        k_ref
    };
    let b_scale = if start.1 > 0.0 && start.1.is_finite() {
        start.1
    } else {
        model.hydro().damping_heave_n_s_m.max(1.0)
    };
    let layout = Layout::new(
        fixed(problem.stiffness),
        k_scale,
        fixed(problem.damping),
        b_scale,
        length,
    );
    let local = LocalProblem::new(model, layout, p_ref_w, amp);
    // The start itself is a candidate (also when nothing is free).
    local.power_kbl(start.0, start.1, start.2);
    if layout.dim == 0 {
        return LocalResult {
            best: local.best.get(),
            status: Status::Converged,
            note: None,
            evaluations: local.evaluations.get(),
        };
    }
    let x0 = layout.encode_start(start.0, start.1, start.2);
    match settings.method {
        Method::NelderMead => {
            let steps = layout.steps(&x0, l_step_m);
            nelder_mead::refine(
                &local,
                x0,
                &steps,
                settings.rel_tol,
                settings.max_iterations,
            )
        }
        Method::Lbfgs => lbfgs::refine(&local, x0, settings.rel_tol, settings.max_iterations),
    }
}

/// The closed-form seed at one length, falling back to the P15 stiffness
/// and the heave radiation damping if the system is singular.
pub(crate) fn seed_at(
    model: &PowerModel,
    problem: &Problem,
    l: f64,
    amp: &mut [f64; 2],
    evaluations: &mut usize,
) -> (f64, f64, f64) {
    let sys = model.at_length(l);
    match frozen_drag_seed(
        model,
        &sys,
        problem.stiffness,
        problem.damping,
        amp,
        evaluations,
    ) {
        Some(s) => s,
        None => {
            let k = fixed(problem.stiffness).unwrap_or_else(|| stiffness_reference_n_m(model));
            let b = fixed(problem.damping)
                .unwrap_or_else(|| model.hydro().damping_heave_n_s_m.max(1.0));
            *evaluations += 1;
            (k, b, model.power(&sys, k, b, amp))
        }
    }
}

/// Coarse scan plus local refinement plus snapping.
pub(crate) fn global_search(model: &PowerModel, problem: &Problem, settings: &Settings) -> Found {
    let mut evaluations = 0;
    let (min, max) = problem.tether.range_m();
    let range = max - min;
    let length = if range > 0.0 {
        Ok((min, max))
    } else {
        Err(min)
    };
    let lengths = if range > 0.0 {
        scan_lengths(model, min, max, settings.tether_scan_points)
    } else {
        vec![min]
    };
    // Scan, warm-starting the drag amplitudes along L.
    let mut amp = [1.0, 1.0];
    let scan: Vec<(f64, f64, f64, f64, [f64; 2])> = lengths
        .iter()
        .map(|&l| {
            let (k, b, p) = seed_at(model, problem, l, &mut amp, &mut evaluations);
            (l, k, b, p, amp)
        })
        .collect();
    // Candidates: local maxima of the scan by power, then the rest.
    let n = scan.len();
    let power = |i: usize| {
        if scan[i].3.is_finite() {
            scan[i].3
        } else {
            f64::NEG_INFINITY
        }
    };
    let mut order: Vec<usize> = (0..n).collect();
    let is_peak =
        |i: usize| (i == 0 || power(i) >= power(i - 1)) && (i + 1 == n || power(i) >= power(i + 1));
    order.sort_by(|&a, &b| {
        is_peak(b)
            .cmp(&is_peak(a))
            .then(power(b).total_cmp(&power(a)))
    });
    let l_step_m = if range > 0.0 {
        0.5 * range / (settings.tether_scan_points - 1) as f64
    } else {
        0.0
    };
    let mut found: Option<Found> = None;
    for &i in order.iter().take(settings.refine_starts.min(n)) {
        let (l, k, b, p, a) = scan[i];
        let res = refine_from(model, problem, length, (k, b, l), p, a, l_step_m, settings);
        evaluations += res.evaluations;
        if found
            .as_ref()
            .is_none_or(|f| res.best.power_w > f.best.power_w)
        {
            found = Some(Found {
                best: res.best,
                status: res.status,
                note: res.note,
                evaluations: 0,
            });
        }
    }
    let mut found = found.expect("at least one refinement start");
    // Snap onto bounds that the transforms approach only asymptotically.
    snap(
        model,
        problem,
        length,
        settings,
        &mut found,
        &mut evaluations,
    );
    found.evaluations = evaluations;
    found
}

/// Puts K = 0 and L = L_min / L_max exactly when the optimum is next to
/// them and the bound is at least as good (within the tolerance).
fn snap(
    model: &PowerModel,
    problem: &Problem,
    length: Result<(f64, f64), f64>,
    settings: &Settings,
    found: &mut Found,
    evaluations: &mut usize,
) {
    let tol = settings.rel_tol;
    if let Ok((min, max)) = length {
        let range = max - min;
        for bound in [min, max] {
            let best = found.best;
            let distance = (best.l - bound).abs();
            if distance > 1e-3 * range || distance == 0.0 {
                continue;
            }
            if distance <= BOUND_TOL * range {
                // Too close for a re-optimisation to matter: put it there.
                let mut amp = [1.0, 1.0];
                let p = model.power(&model.at_length(bound), best.k, best.b, &mut amp);
                *evaluations += 1;
                if p >= best.power_w * (1.0 - tol) {
                    found.best = Best {
                        power_w: p,
                        l: bound,
                        ..best
                    };
                }
                continue;
            }
            let res = refine_from(
                model,
                problem,
                Err(bound),
                (best.k, best.b, bound),
                best.power_w,
                [1.0, 1.0],
                0.0,
                settings,
            );
            *evaluations += res.evaluations;
            if res.best.power_w >= best.power_w * (1.0 - tol) {
                found.best = res.best;
                found.status = res.status;
                found.note = res.note;
            }
        }
    }
    if matches!(problem.stiffness, Variable::Free) {
        let best = found.best;
        let k_ref = stiffness_reference_n_m(model);
        if best.k > 0.0 && best.k < 1e-8 * k_ref {
            let mut amp = [1.0, 1.0];
            let p = model.power(&model.at_length(best.l), 0.0, best.b, &mut amp);
            *evaluations += 1;
            if p >= best.power_w * (1.0 - tol) {
                found.best = Best {
                    power_w: p,
                    k: 0.0,
                    ..best
                };
            }
        }
    }
}

/// Builds the [`Optimum`] with the model's full evaluation.
pub(crate) fn finish(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    found: Found,
) -> Result<Optimum, OptimiseError> {
    let b = found.best;
    if !b.power_w.is_finite() {
        return Err(OptimiseError::Model(
            spamd_model::ModelError::InvalidDesign(
                "no design with a finite power was found (singular system everywhere)".into(),
            ),
        ));
    }
    let pto = PtoSettings {
        stiffness_n_m: b.k,
        damping_n_s_m: b.b,
        tether_length_m: b.l,
    };
    let evaluation = evaluate(buoy, hydro, &pto, wave)?;
    let (lower, upper) = problem.tether.at_bounds(b.l);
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
