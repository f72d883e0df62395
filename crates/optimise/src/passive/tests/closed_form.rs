//! The objective and the closed-form impedance match.

use super::*;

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
        for method in [Method::Newton, Method::NelderMead, Method::Lbfgs] {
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
