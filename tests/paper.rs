//! Regression tests pinning spamd's reproduction of Meng et al. (2018).
//! The pinned numbers are spamd's own (multipole hydrodynamics at 1e-8,
//! amplitude drag at 1e-8, global optimiser at 1e-9); the paper's value for
//! each claim is in the comment and in studies/paper/README.md. A change that
//! moves them beyond the stated tolerance must be explained there.

use std::fs;

use serde_json::Value;

use crate::support::run_and_load;

fn run_paper(name: &str) -> (Vec<Value>, Value) {
    let study = crate::support::repo().join(format!("studies/paper/{name}.json"));
    let out = std::env::temp_dir().join(format!("spamd-paper-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&out);
    run_and_load(&study, &out)
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got}, pinned {want} (rel tol {rel})"
    );
}

#[test]
fn regress_paper_frequency_sweep() {
    let (r, summary) = run_paper("frequency-sweep");
    assert_eq!(r.len(), 30);
    let s = &summary["variants"][0];
    // Paper: "up to 3 times" in Regime I; spamd: 2.67 at the lowest frequency.
    close(f(&r[0], "q"), 2.6725, 1e-3, "q at 0.34 rad/s");
    close(f(&s["peak_q"], "value"), 2.6725, 1e-3, "peak q");
    // Paper: about 1.8 in Regime II; spamd 1.68-1.80.
    let q_ii: Vec<f64> = r
        .iter()
        .filter(|x| x["regime"] == "II")
        .map(|x| f(x, "q"))
        .collect();
    assert_eq!(q_ii.len(), 6);
    assert!(q_ii.iter().all(|q| (1.6..1.85).contains(q)), "{q_ii:?}");
    // Paper: Regime I below ~0.5, II to ~0.74, III above (L at L_min = 5 m).
    let b = s["regime_boundaries"].as_array().unwrap();
    assert_eq!(b.len(), 2);
    assert_eq!(
        (b[0]["from"].as_str(), b[0]["to"].as_str()),
        (Some("I"), Some("II"))
    );
    close(f(&b[0], "omega_rad_s"), 0.504483, 1e-5, "I/II boundary");
    close(f(&b[1], "omega_rad_s"), 0.723793, 1e-5, "II/III boundary");
    close(
        f(s, "tether_at_lower_bound_from_rad_s"),
        0.742069,
        1e-5,
        "L reaches L_min",
    );
    // Paper: psi about -105 deg at low frequency.
    for x in r.iter().filter(|x| x["regime"] == "I") {
        assert!(
            (-110.0..-95.0).contains(&f(x, "psi_deg")),
            "psi {}",
            f(x, "psi_deg")
        );
    }
    // Paper (Appendix B): heave under 3 m, pitch under 10 deg.
    let max = |k: &str| r.iter().map(|x| f(x, k)).fold(0.0, f64::max);
    close(
        max("heave_amplitude_m"),
        2.0203,
        1e-3,
        "max heave amplitude",
    );
    close(
        max("pitch_amplitude_deg"),
        5.40,
        1e-2,
        "max pitch amplitude",
    );
    // Pinned powers and settings at three frequencies (one per regime).
    for (i, p, k, b, l) in [
        (4, 7782.0, 1.288e5, 7.775e4, 17.1),
        (8, 9327.0, 1.489e5, 1.260e5, 8.75),
        (20, 2400.0, 7.251e5, 1.323e5, 5.0),
    ] {
        close(f(&r[i], "power_w"), p, 2e-4, "power");
        close(f(&r[i], "pto_stiffness_n_m"), k, 2e-3, "K");
        close(f(&r[i], "pto_damping_n_s_m"), b, 2e-3, "B");
        close(f(&r[i], "tether_length_m"), l, 1e-2, "L");
    }
    close(f(s, "band_mean_rcw"), 1.37929, 1e-4, "band-mean RCW");
    close(
        f(s, "generic_band_mean_rcw"),
        0.88484,
        1e-4,
        "generic band-mean RCW",
    );
}

#[test]
fn regress_paper_tether_sweep_at_0_48() {
    let (r, summary) = run_paper("tether-sweep");
    assert_eq!(r.len(), 500);
    let best = &summary["variants"][0]["per_frequency"][0];
    // Paper: optimal 3 <= L/r <= 4 (shaded range of Fig. 10).
    close(
        f(best, "best_tether_length_over_radius"),
        3.52,
        1e-2,
        "optimal L/r",
    );
    close(f(best, "best_rcw"), 1.27733, 1e-4, "best RCW");
    // Paper: the generic RCW is constant over L (Fig. 8d).
    let (gmin, gmax) = (f(best, "generic_rcw_min"), f(best, "generic_rcw_max"));
    assert!(
        (gmax - gmin) / gmax < 1e-6,
        "generic RCW varies: {gmin}..{gmax}"
    );
    close(gmax, 0.653234, 1e-4, "generic RCW");
    // Paper: under the optimal conditions the PTO velocity is minimised
    // despite maximal RCW. spamd: the slowest tether sits inside the paper's
    // optimal range 3 <= L/r <= 4, just below the RCW optimum, and the
    // optimum's tether is much slower than at long tethers.
    let speed = |x: &Value| {
        let v = x["tether_velocity_m_s"].as_array().unwrap();
        v[0].as_f64().unwrap().hypot(v[1].as_f64().unwrap())
    };
    let at_best = r
        .iter()
        .max_by(|a, b| f(a, "rcw").total_cmp(&f(b, "rcw")))
        .unwrap();
    let slowest = r
        .iter()
        .min_by(|a, b| speed(a).total_cmp(&speed(b)))
        .unwrap();
    let l_slowest = f(slowest, "tether_length_over_radius");
    assert!(
        (3.0..=4.0).contains(&l_slowest),
        "slowest tether at L/r = {l_slowest}"
    );
    assert!(
        speed(at_best) < 0.65 * speed(&r[499]),
        "|dL| {} vs {} at 9r",
        speed(at_best),
        speed(&r[499])
    );
}

#[test]
fn regress_paper_mass_reading_prose_matches_paper_equations_do_not() {
    // SPEC 2: the prose reading (mass below) is the default. The equation
    // reading puts L at L_min from 0.63 rad/s and reorders the regimes.
    let (r, summary) = run_paper("frequency-sweep-equation-reading");
    let s = &summary["variants"][0];
    let boundaries = s["regime_boundaries"].as_array().unwrap();
    assert_eq!(boundaries.len(), 3, "{boundaries:?}");
    close(
        f(&boundaries[0], "omega_rad_s"),
        0.358276,
        1e-5,
        "I/II boundary (equation reading)",
    );
    assert!(r
        .iter()
        .any(|x| f(x, "omega_rad_s") < 0.65 && x["at_lower_tether_bound"] == true));
}
