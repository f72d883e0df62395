//! The paper's findings (sections 5.1, 5.2) and the regime rules.

use super::*;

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
