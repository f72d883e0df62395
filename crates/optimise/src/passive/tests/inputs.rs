//! Fixed variables, invalid input, serde names.

use super::*;

#[test]
fn fixed_variables_stay_fixed() {
    let buoy = spamd();
    let h = hydro(0.6);
    let problem = Problem {
        stiffness: Variable::Fixed(1.0e5),
        damping: Variable::Free,
        tether: Tether::Range {
            min_m: 8.0,
            max_m: 20.0,
        },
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
        tether: Tether::Fixed { length_m: 12.0 },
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
    p.tether = Tether::Range {
        min_m: 20.0,
        max_m: 10.0,
    };
    assert_eq!(field_of(run(p).unwrap_err()), "tether.max");
    p.tether = Tether::Range {
        min_m: 5.0,
        max_m: 1e3,
    };
    assert_eq!(field_of(run(p).unwrap_err()), "tether.max");
    p.tether = Tether::Fixed { length_m: -1.0 };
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

#[test]
fn zero_fixed_damping_absorbs_nothing_without_failing() {
    let buoy = spamd();
    let problem = Problem {
        damping: Variable::Fixed(0.0),
        ..Problem::paper(&buoy)
    };
    let o = optimise_frequency(
        &buoy,
        &hydro(0.6),
        &WaveCase::default(),
        &problem,
        &Settings::default(),
    )
    .unwrap();
    assert!(o.power_w.abs() < 1e-300 && o.pto.damping_n_s_m.abs() < 1e-300);
    assert!(o.power_w.is_finite() && o.rcw.is_finite());
}
