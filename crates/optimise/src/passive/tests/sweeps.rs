//! Sweeps agree with independent per-point optimisations.

use super::*;

#[test]
fn regress_warm_started_tether_sweep_matches_independent_optima() {
    let buoy = spamd();
    let h = hydro(0.48);
    let wave = WaveCase::default();
    let ls = [6.0, 12.0, 16.5, 17.5, 18.5, 30.0];
    let sweep = tether_sweep(&buoy, &h, &wave, &ls, &Settings::default()).unwrap();
    for (o, &l) in sweep.iter().zip(&ls) {
        let single = optimise_frequency(
            &buoy,
            &h,
            &wave,
            &Problem::paper(&buoy).with_fixed_tether(l),
            &Settings::with_method(Method::Lbfgs),
        )
        .unwrap();
        assert!(rel(o.pto.tether_length_m, l) < 1e-15);
        assert!(
            rel(o.power_w, single.power_w) < 1e-7,
            "L {l}: {} vs {}",
            o.power_w,
            single.power_w
        );
        assert!(!o.at_lower_tether_bound);
    }
}

#[test]
fn regress_frequency_sweep_points_are_the_per_frequency_optima() {
    let buoy = spamd();
    let hydros: Vec<_> = [0.45, 0.6, 0.85].into_iter().map(hydro).collect();
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    let sweep = frequency_sweep(&buoy, &hydros, &wave, &problem, &Settings::default()).unwrap();
    assert_eq!(sweep.points.len(), 3);
    for (p, h) in sweep.points.iter().zip(&hydros) {
        let o = optimise_frequency(&buoy, h, &wave, &problem, &Settings::default()).unwrap();
        assert!(rel(p.optimum.power_w, o.power_w) < 1e-12);
        assert_eq!(p.regime, classify_regime(&o, h.omega_rad_s, 0.1));
    }
    let regimes: Vec<_> = sweep.points.iter().map(|p| p.regime).collect();
    assert_eq!(regimes, [Regime::I, Regime::II, Regime::III]);
    assert_eq!(sweep.boundaries.len(), 2);
    assert!(rel(sweep.boundaries[0].omega_rad_s, 0.525) < 1e-12);
}

#[test]
fn lorentz_drag_absorbs_more_than_the_paper_linearisation() {
    // c_lin = 8/(3 pi) < 1 weakens the drag dampers, so the optimum power rises.
    let buoy = spamd();
    let h = hydro(0.6);
    let problem = Problem::paper(&buoy);
    let amp = optimise_frequency(
        &buoy,
        &h,
        &WaveCase::default(),
        &problem,
        &Settings::default(),
    )
    .unwrap();
    let lorentz = WaveCase {
        drag: DragSettings::with_model(DragModel::Lorentz),
        ..WaveCase::default()
    };
    let lor = optimise_frequency(&buoy, &h, &lorentz, &problem, &Settings::default()).unwrap();
    let off = optimise_frequency(&buoy, &h, &drag_off(), &problem, &Settings::default()).unwrap();
    assert!(amp.power_w < lor.power_w && lor.power_w < off.power_w);
}
