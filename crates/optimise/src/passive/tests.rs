//! Tests of the passive optimiser. Names say where the expected numbers come
//! from: `analytic_*` (derivations, optimality conditions), `xval_*`
//! (independent computations: brute force, the model's own solver, the
//! paper's published findings), `regress_*` (agreement between methods).

use spamd_model::{
    solve_response, Buoy, BuoySpec, DragModel, DragSettings, Environment, HydroCoefficients,
    HydroSource, HydroTable, PtoSettings, WaveCase,
};

use super::closed_form::TetherImpedance;
use super::objective::PowerModel;
use super::*;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

fn hydro(omega: f64) -> HydroCoefficients {
    HydroTable::paper_panel().coefficients(omega).unwrap()
}

fn drag_off() -> WaveCase {
    WaveCase {
        drag: DragSettings::with_model(DragModel::Off),
        ..WaveCase::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

const FREQS: [f64; 5] = [0.4, 0.48, 0.6, 0.9, 1.3];

fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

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
    let TetherChoice::Range(r) = problem.tether else {
        unreachable!()
    };
    for w in FREQS {
        let h = hydro(w);
        let opt = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::default()).unwrap();
        let model = PowerModel::new(&buoy, &h, &wave);
        let (p, k, b, l) = brute_force(&model, r.min, r.max);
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
fn regress_nelder_mead_and_lbfgs_agree_on_the_optimal_power() {
    let buoy = spamd();
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    for w in FREQS {
        let h = hydro(w);
        let nm = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::default()).unwrap();
        let lb = optimise_frequency(
            &buoy,
            &h,
            &wave,
            &problem,
            &Settings::with_method(Method::Lbfgs),
        )
        .unwrap();
        let d = rel(nm.power_w, lb.power_w);
        println!(
            "omega {w}: NM {:.12e} W ({} evals), L-BFGS {:.12e} W ({} evals), rel {d:.1e}",
            nm.power_w, nm.evaluations, lb.power_w, lb.evaluations
        );
        assert!(d < 1e-6, "omega {w}: {d:e}");
        assert_eq!(nm.status, Status::Converged, "{:?}", nm.note);
        assert_eq!(lb.status, Status::Converged, "{:?}", lb.note);
        assert!(rel(nm.pto.tether_length_m, lb.pto.tether_length_m) < 1e-3);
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
        for method in [Method::NelderMead, Method::Lbfgs] {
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

#[test]
fn analytic_thevenin_power_matches_the_full_linear_solve() {
    let buoy = spamd();
    let wave = drag_off();
    for (w, l, k, b) in [
        (0.48, 17.0, 1.2e5, 5e4),
        (1.1, 8.0, 7e5, 2e5),
        (0.35, 40.0, 0.0, 1e4),
    ] {
        let model = PowerModel::new(&buoy, &hydro(w), &wave);
        let sys = model.at_length(l);
        let t = TetherImpedance::new(&sys.impedance, &sys.force, model.lever_m()).unwrap();
        let direct = model.power(&sys, k, b, &mut [1.0, 1.0]);
        assert!(rel(t.power_w(w, k, b), direct) < 1e-10);
    }
}

#[test]
fn analytic_closed_form_impedance_match_is_the_drag_free_optimum() {
    let wave = drag_off();
    // (buoy, omega, L, expect K on its bound): the last two need K < 0
    // unconstrained (X_t < 0), so the passive optimum is K = 0, B = |Z_t|.
    let cases = [
        (spamd(), 0.48, 17.5, false),
        (spamd(), 0.9, 5.0, false),
        (generic(), 0.6, 10.0, false),
        (spamd(), 1.4, 45.0, true),
        (spamd(), 1.8, 15.0, true),
    ];
    for (buoy, w, l, on_bound) in cases {
        let h = hydro(w);
        let model = PowerModel::new(&buoy, &h, &wave);
        let sys = model.at_length(l);
        let t = TetherImpedance::new(&sys.impedance, &sys.force, model.lever_m()).unwrap();
        let m = t.passive_optimum(w, Variable::Free, Variable::Free);
        assert_eq!(m.stiffness_on_bound, on_bound, "omega {w} L {l}");
        let problem = Problem::paper(&buoy).with_fixed_tether(l);
        for method in [Method::NelderMead, Method::Lbfgs] {
            let o = optimise_frequency(&buoy, &h, &wave, &problem, &Settings::with_method(method))
                .unwrap();
            let k_scale = (buoy.mass_kg + h.added_mass_heave_kg) * w * w;
            if on_bound {
                assert!(
                    o.pto.stiffness_n_m < 1e-6 * k_scale,
                    "{method:?} K {}",
                    o.pto.stiffness_n_m
                );
            } else {
                assert!(rel(o.pto.stiffness_n_m, m.stiffness_n_m) < 1e-4);
            }
            assert!(
                rel(o.pto.damping_n_s_m, m.damping_n_s_m) < 1e-4,
                "omega {w} L {l} {method:?}: B {} vs closed form {}",
                o.pto.damping_n_s_m,
                m.damping_n_s_m
            );
            assert!(rel(o.power_w, m.power_w) < 1e-8);
        }
    }
}

#[test]
fn analytic_closed_form_with_one_variable_fixed() {
    let buoy = spamd();
    let w = 0.6;
    let model = PowerModel::new(&buoy, &hydro(w), &drag_off());
    let sys = model.at_length(12.0);
    let t = TetherImpedance::new(&sys.impedance, &sys.force, model.lever_m()).unwrap();
    let k = 8e4;
    let m = t.passive_optimum(w, Variable::Fixed(k), Variable::Free);
    // B maximises B / ((R + B)^2 + (X - K/w)^2): check its neighbours.
    for f in [0.99, 1.01] {
        assert!(t.power_w(w, k, m.damping_n_s_m * f) < m.power_w);
    }
    let b = 3e4;
    let m = t.passive_optimum(w, Variable::Free, Variable::Fixed(b));
    for f in [0.99, 1.01] {
        assert!(t.power_w(w, m.stiffness_n_m * f, b) < m.power_w);
    }
}

#[test]
fn xval_objective_matches_the_model_solver_with_drag() {
    let buoy = spamd();
    let wave = WaveCase::default();
    for (w, l, k, b) in [
        (0.48, 17.0, 1.2e5, 5e4),
        (1.1, 8.0, 7e5, 2e5),
        (0.35, 40.0, 0.0, 1e4),
    ] {
        let h = hydro(w);
        let model = PowerModel::new(&buoy, &h, &wave);
        let p = model.power(&model.at_length(l), k, b, &mut [1.0, 1.0]);
        let pto = PtoSettings {
            stiffness_n_m: k,
            damping_n_s_m: b,
            tether_length_m: l,
        };
        let r = solve_response(&buoy, &h, &pto, wave.amplitude_m, &wave.drag).unwrap();
        assert!(rel(p, r.power.total_w) < 1e-6, "{p} vs {}", r.power.total_w);
    }
}

#[test]
fn xval_paper_section_5_1_tether_sweep_at_0_48() {
    let h = hydro(0.48);
    let wave = WaveCase::default();
    let ls = linspace(5.0, 45.0, 81);
    let s = tether_sweep(&spamd(), &h, &wave, &ls, &Settings::default()).unwrap();
    let g = tether_sweep(&generic(), &h, &wave, &ls, &Settings::default()).unwrap();
    let (i, best) = s
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.rcw.total_cmp(&b.1.rcw))
        .unwrap();
    let ratio = best.rcw / g[i].rcw;
    println!(
        "omega 0.48: SPAMD best L/r = {:.3}, RCW {:.4}; generic RCW {:.4} (ratio {ratio:.3})",
        ls[i] / 5.0,
        best.rcw,
        g[i].rcw
    );
    // Paper: optimal 3 <= L/r <= 4, SPAMD RCW well above the generic buoy's.
    assert!((3.0..=4.0).contains(&(ls[i] / 5.0)));
    assert!(ratio > 1.5 && ratio < 3.5);
    assert!(s.iter().all(|o| o.status == Status::Converged));
}

#[test]
fn analytic_generic_rcw_is_flat_in_tether_length() {
    // alpha = 0 and no offset mass: heave (the only DOF the tether sees)
    // decouples from surge and pitch, so L cannot change the power.
    let ls = linspace(5.0, 45.0, 9);
    let g = tether_sweep(
        &generic(),
        &hydro(0.48),
        &WaveCase::default(),
        &ls,
        &Settings::default(),
    )
    .unwrap();
    let (lo, hi) = g.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), o| {
        (lo.min(o.rcw), hi.max(o.rcw))
    });
    assert!((hi - lo) / hi < 1e-7, "generic RCW {lo}..{hi}");
}

#[test]
fn xval_paper_section_5_2_paired_frequency_sweep() {
    let buoy = spamd();
    let hydros: Vec<_> = linspace(0.34, 1.4, 30).into_iter().map(hydro).collect();
    let (points, boundaries) = paired_sweep(
        &buoy,
        &hydros,
        &WaveCase::default(),
        &Problem::paper(&buoy),
        &Settings::default(),
    )
    .unwrap();
    assert_eq!(points.len(), 30);
    let first_at_min = points
        .iter()
        .find(|p| p.spamd.optimum.at_lower_tether_bound)
        .unwrap()
        .omega_rad_s;
    println!(
        "q at 0.34 = {:.3}; L reaches L_min at {first_at_min:.4} rad/s; boundaries {boundaries:?}",
        points[0].q
    );
    // Paper: I below ~0.5, II to ~0.74, III above (L at L_min = 5 m).
    assert_eq!(boundaries.len(), 2, "{boundaries:?}");
    assert_eq!(
        (boundaries[0].from, boundaries[0].to),
        (Regime::I, Regime::II)
    );
    assert!((0.45..0.55).contains(&boundaries[0].omega_rad_s));
    assert_eq!(
        (boundaries[1].from, boundaries[1].to),
        (Regime::II, Regime::III)
    );
    assert!((0.68..0.78).contains(&boundaries[1].omega_rad_s));
    assert!((0.68..0.78).contains(&first_at_min));
    // The SPAMD beats the generic buoy everywhere, most at the low end.
    assert!(points.iter().all(|p| p.q > 1.0));
    assert!(points[0].q > 2.0);
    for p in &points {
        assert!(rel(p.q, p.spamd.optimum.rcw / p.generic.rcw) < 1e-12);
        assert!(p.spamd.optimum.status == Status::Converged);
    }
}

#[test]
fn analytic_regime_rules_and_boundaries() {
    let buoy = spamd();
    let h = hydro(0.48);
    let mut o = optimise_frequency(
        &buoy,
        &h,
        &WaveCase::default(),
        &Problem::paper(&buoy),
        &Settings::default(),
    )
    .unwrap();
    o.at_lower_tether_bound = false;
    o.evaluation.modal.natural_frequencies_rad_s = [0.44, 0.52, 3.0];
    assert_eq!(classify_regime(&o, 0.48, 0.1), Regime::I);
    o.evaluation.modal.natural_frequencies_rad_s = [0.40, 0.52, 3.0];
    assert_eq!(classify_regime(&o, 0.48, 0.1), Regime::II);
    o.at_lower_tether_bound = true;
    assert_eq!(classify_regime(&o, 0.48, 0.1), Regime::III);
    let b = regime_boundaries(&[
        (0.4, Regime::I),
        (0.5, Regime::I),
        (0.6, Regime::II),
        (0.8, Regime::III),
    ]);
    assert_eq!(b.len(), 2);
    assert!((b[0].omega_rad_s - 0.55).abs() < 1e-12 && b[0].from == Regime::I);
    assert!((b[1].omega_rad_s - 0.7).abs() < 1e-12 && b[1].to == Regime::III);
}

#[test]
fn fixed_variables_stay_fixed() {
    let buoy = spamd();
    let h = hydro(0.6);
    let problem = Problem {
        stiffness: Variable::Fixed(1.0e5),
        damping: Variable::Free,
        tether: TetherChoice::Range(Bounds {
            min: 8.0,
            max: 20.0,
        }),
    };
    let o = optimise_frequency(
        &buoy,
        &h,
        &WaveCase::default(),
        &problem,
        &Settings::default(),
    )
    .unwrap();
    assert!(rel(o.pto.stiffness_n_m, 1.0e5) < 1e-15);
    assert!((8.0..=20.0).contains(&o.pto.tether_length_m));
    let all_fixed = Problem {
        stiffness: Variable::Fixed(1.0e5),
        damping: Variable::Fixed(4.0e4),
        tether: TetherChoice::Fixed(12.0),
    };
    let o = optimise_frequency(
        &buoy,
        &h,
        &WaveCase::default(),
        &all_fixed,
        &Settings::default(),
    )
    .unwrap();
    assert!(rel(o.pto.damping_n_s_m, 4.0e4) < 1e-15 && rel(o.pto.tether_length_m, 12.0) < 1e-15);
}

#[test]
fn invalid_input_is_an_error_naming_the_field() {
    let buoy = spamd();
    let h = hydro(0.6);
    let wave = WaveCase::default();
    let s = Settings::default();
    let run = |p: Problem| optimise_frequency(&buoy, &h, &wave, &p, &s);
    let field_of = |e: OptimiseError| match e {
        OptimiseError::InvalidInput { field, .. } => field,
        other => panic!("unexpected {other:?}"),
    };
    let mut p = Problem::paper(&buoy);
    p.tether = TetherChoice::Range(Bounds {
        min: 20.0,
        max: 10.0,
    });
    assert_eq!(field_of(run(p).unwrap_err()), "tether.max");
    p.tether = TetherChoice::Range(Bounds { min: 5.0, max: 1e3 });
    assert_eq!(field_of(run(p).unwrap_err()), "tether.max");
    p.tether = TetherChoice::Fixed(-1.0);
    assert_eq!(field_of(run(p).unwrap_err()), "tether");
    let mut p = Problem::paper(&buoy);
    p.damping = Variable::Fixed(f64::NAN);
    assert_eq!(field_of(run(p).unwrap_err()), "damping");
    let bad = Settings {
        tether_scan_points: 1,
        ..s
    };
    let e = optimise_frequency(&buoy, &h, &wave, &Problem::paper(&buoy), &bad).unwrap_err();
    assert_eq!(field_of(e), "tether_scan_points");
    assert!(tether_sweep(&buoy, &h, &wave, &[10.0, 0.0], &s).is_err());
}

#[test]
fn serde_names_follow_the_api() {
    assert_eq!(
        serde_json::to_string(&Method::NelderMead).unwrap(),
        "\"nelder_mead\""
    );
    assert_eq!(serde_json::to_string(&Method::Lbfgs).unwrap(), "\"lbfgs\"");
    assert_eq!(serde_json::to_string(&Regime::III).unwrap(), "\"III\"");
    assert_eq!(
        serde_json::to_string(&Status::MaxIterations).unwrap(),
        "\"max_iterations\""
    );
    let s: Settings = serde_json::from_str(r#"{"method": "lbfgs"}"#).unwrap();
    assert_eq!(s.method, Method::Lbfgs);
    assert_eq!(s.tether_scan_points, Settings::default().tether_scan_points);
}
