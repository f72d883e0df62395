//! Global optimality: brute force, method agreement, first-order conditions.

use super::*;

/// Best power on the grid ks x bs x ls: (P, K, B, L).
fn grid_best(model: &PowerModel, ks: &[f64], bs: &[f64], ls: &[f64]) -> (f64, f64, f64, f64) {
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0, 0.0);
    let mut amp = [1.0, 1.0];
    for &l in ls {
        let sys = model.at_length(l);
        for &k in ks {
            for &b in bs {
                let p = model.power(&sys, k, b, &mut amp);
                if p > best.0 {
                    best = (p, k, b, l);
                }
            }
        }
    }
    best
}

/// Dense brute force over K in {0} U [1e3, 1e7], B in [1e3, 1e7] (log) and
/// L in [lmin, lmax] (uniform), then three zooms around the best cell.
fn brute_force(model: &PowerModel, lmin: f64, lmax: f64) -> (f64, f64, f64, f64) {
    let mut ks = vec![0.0];
    ks.extend(logspace(1e3, 1e7, 49));
    let bs = logspace(1e3, 1e7, 49);
    let ls = linspace(lmin, lmax, 121);
    let mut best = grid_best(model, &ks, &bs, &ls);
    let (mut fk, mut fb, mut dl) = (
        10f64.powf(4.0 / 48.0),
        10f64.powf(4.0 / 48.0),
        ls[1] - ls[0],
    );
    for _ in 0..3 {
        let (_, k, b, l) = best;
        let ks = if k > 0.0 {
            logspace(k / fk, k * fk, 15)
        } else {
            linspace(0.0, 1e3, 15)
        };
        let bs = logspace(b / fb, b * fb, 15);
        let ls = linspace((l - dl).max(lmin), (l + dl).min(lmax), 15);
        let zoom = grid_best(model, &ks, &bs, &ls);
        if zoom.0 > best.0 {
            best = zoom;
        }
        fk = fk.powf(2.0 / 14.0);
        fb = fb.powf(2.0 / 14.0);
        dl *= 2.0 / 14.0;
    }
    best
}

#[test]
fn xval_brute_force_grid_never_beats_the_global_optimum() {
    let buoy = spamd();
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    let Tether::Range { min_m, max_m } = problem.tether else {
        unreachable!()
    };
    for w in FREQS {
        let h = hydro(w);
        let opt = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::default()).unwrap();
        let model = PowerModel::new(&buoy, &h, &wave);
        let (p, k, b, l) = brute_force(&model, min_m, max_m);
        let gap = (p - opt.power_w) / opt.power_w;
        println!(
            "omega {w}: optimiser P = {:.9e} W at (K {:.4e}, B {:.4e}, L {:.4}); grid P = {p:.9e} at ({k:.4e}, {b:.4e}, {l:.4}); grid gain {gap:.2e}",
            opt.power_w, opt.pto.stiffness_n_m, opt.pto.damping_n_s_m, opt.pto.tether_length_m
        );
        assert!(
            gap <= 1e-4,
            "omega {w}: grid beats the optimiser by {gap:e}"
        );
        // The grid is dense enough to matter: it gets within 0.1 %.
        assert!(gap > -1e-3, "omega {w}: grid too coarse ({gap:e})");
    }
}

#[test]
fn regress_newton_nelder_mead_and_lbfgs_agree_on_the_optimal_power() {
    let buoy = spamd();
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    for w in FREQS {
        let h = hydro(w);
        let run = |method| {
            optimise_frequency(&buoy, &h, &wave, &problem, &Settings::with_method(method)).unwrap()
        };
        let (nt, nm, lb) = (
            run(Method::Newton),
            run(Method::NelderMead),
            run(Method::Lbfgs),
        );
        println!(
            "omega {w}: Newton {:.12e} W ({} evals), NM {:.12e} W ({} evals), L-BFGS {:.12e} W ({} evals)",
            nt.power_w, nt.evaluations, nm.power_w, nm.evaluations, lb.power_w, lb.evaluations
        );
        for other in [&nm, &lb] {
            let d = rel(nt.power_w, other.power_w);
            assert!(d < 1e-6, "omega {w}: {d:e}");
            assert_eq!(other.status, Status::Converged, "{:?}", other.note);
            assert!(rel(nt.pto.tether_length_m, other.pto.tether_length_m) < 1e-3);
        }
        assert_eq!(nt.status, Status::Converged, "{:?}", nt.note);
    }
}

/// Normalised central-difference derivative x dP/dx / P of the objective.
fn log_slope(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    let h = 1e-4 * x;
    (f(x + h) - f(x - h)) / (2.0 * h) * x / f(x)
}

#[test]
fn analytic_first_order_conditions_hold_in_k_and_b_at_fixed_length() {
    let buoy = spamd();
    let wave = WaveCase::default();
    for (w, l) in [(0.4, 30.0), (0.48, 17.5), (0.6, 10.0), (1.3, 5.0)] {
        let h = hydro(w);
        let problem = Problem::paper(&buoy).with_fixed_tether(l);
        for method in [Method::Newton, Method::NelderMead, Method::Lbfgs] {
            let o = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::with_method(method))
                .unwrap();
            let model = PowerModel::new(&buoy, &h, &wave);
            let sys = model.at_length(l);
            let (k, b) = (o.pto.stiffness_n_m, o.pto.damping_n_s_m);
            let p = |k: f64, b: f64| model.power(&sys, k, b, &mut [1.0, 1.0]);
            let gk = log_slope(|x| p(x, b), k);
            let gb = log_slope(|x| p(k, x), b);
            assert!(k > 0.0 && b > 0.0);
            assert!(
                gk.abs() < 1e-4 && gb.abs() < 1e-4,
                "omega {w} L {l} {method:?}: K dP/dK / P = {gk:e}, B dP/dB / P = {gb:e}"
            );
        }
    }
}

#[test]
fn analytic_first_order_conditions_in_l_interior_or_on_the_lower_bound() {
    let buoy = spamd();
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    for w in FREQS {
        let h = hydro(w);
        let o = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::default()).unwrap();
        let model = PowerModel::new(&buoy, &h, &wave);
        let (k, b, l) = (
            o.pto.stiffness_n_m,
            o.pto.damping_n_s_m,
            o.pto.tether_length_m,
        );
        let p = |l: f64| model.power(&model.at_length(l), k, b, &mut [1.0, 1.0]);
        if o.at_lower_tether_bound {
            // Power must not rise into the box: dP/dL <= 0 at L_min.
            let slope = (p(l + 1e-4) - p(l)) / 1e-4 * l / p(l);
            assert!(slope < 0.0, "omega {w}: L dP/dL / P = {slope:e} at L_min");
            assert!(rel(l, buoy.radius_m()) < 1e-12);
        } else {
            // Converging the power to rel_tol = 1e-9 places L to about
            // sqrt(2 rel_tol / c) with c = L^2 P'' / P (the peak in L is
            // sharp), so the slope can be up to sqrt(2 c rel_tol).
            let slope = log_slope(p, l);
            let hh = 1e-3 * l;
            let c = ((p(l + hh) - 2.0 * p(l) + p(l - hh)) / (hh * hh) * l * l / p(l)).abs();
            let allowed = 3.0 * (2.0 * c * 1e-9).sqrt();
            println!(
                "omega {w}: L dP/dL / P = {slope:.2e} (curvature {c:.1}, allowed {allowed:.1e})"
            );
            assert!(slope.abs() < allowed, "omega {w}: L dP/dL / P = {slope:e}");
        }
    }
}
