//! `spamd optimise`, with and without limits.

use crate::support::{assert_input_error, spamd_json};

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing: {v}"))
}

#[test]
fn optimise_json_has_the_documented_fields() {
    let v = spamd_json(&["optimise", "--omega", "0.48", "--json"]);
    for key in [
        "tether_length_m",
        "pto_stiffness_n_m",
        "pto_damping_n_s_m",
        "power_w",
        "rcw",
        "evaluations",
    ] {
        assert!(f(&v, key) > 0.0, "{key}");
    }
    assert_eq!(v["optimiser_status"], "converged");
    assert_eq!(v["regime"], "I");
    assert_eq!(v["drag_status"], "converged");
    // Paper: optimal 3 <= L/r <= 4 at 0.48 rad/s.
    assert!((15.0..=20.0).contains(&f(&v, "tether_length_m")));
}

#[test]
fn analytic_fixed_tether_and_methods_agree() {
    let nm = spamd_json(&[
        "optimise",
        "--omega",
        "0.7",
        "--tether-length",
        "12",
        "--json",
    ]);
    let lb = spamd_json(&[
        "optimise",
        "--omega",
        "0.7",
        "--tether-length",
        "12",
        "--method",
        "lbfgs",
        "--json",
    ]);
    assert!((f(&nm, "tether_length_m") - 12.0).abs() < 1e-12);
    assert!((f(&nm, "power_w") - f(&lb, "power_w")).abs() < 1e-6 * f(&nm, "power_w"));
}

#[test]
fn limits_bind_with_equality_and_order_the_bounds() {
    let v = spamd_json(&[
        "optimise",
        "--omega",
        "0.48",
        "--max-heave",
        "0.5",
        "--max-pitch-deg",
        "2",
        "--taut-margin",
        "0",
        "--json",
    ]);
    let passive = f(&v["passive_constrained"], "power_w");
    let reactive = f(&v, "reactive_bound_w");
    let any = f(&v, "any_force_bound_w");
    assert!(
        passive <= reactive * (1.0 + 1e-6) && reactive <= any * (1.0 + 1e-6),
        "{passive} {reactive} {any}"
    );
    assert!(
        passive < f(&v["unconstrained"], "power_w"),
        "the limits must cost power"
    );
    // The headline is the constrained passive design, not the unconstrained one.
    assert_eq!(v["headline"], "constrained");
    assert!((f(&v, "power_w") / passive - 1.0).abs() < 1e-9);
    assert_eq!(v["admissible"], true);
    let active: Vec<&str> = v["active_constraints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert!(active.contains(&"heave"), "{active:?}");
    for lv in v["limit_values"].as_array().unwrap() {
        if lv["active"] == true {
            assert!((f(lv, "ratio") - 1.0).abs() < 1e-4, "{lv}");
            assert!(f(lv, "dual_w_per_unit") > 0.0, "{lv}");
        }
    }
}

#[test]
fn optimise_rejects_bad_input() {
    assert_input_error(&["optimise", "--omega", "-1"], &["--omega"]);
    assert_input_error(
        &["optimise", "--omega", "0.5", "--tether-range", "9:5"],
        &["--tether-range"],
    );
    assert_input_error(
        &["optimise", "--omega", "0.5", "--tether-range", "5:80"],
        &["80"],
    );
    assert_input_error(
        &["optimise", "--omega", "0.5", "--max-stroke", "0"],
        &["--max-stroke", "> 0"],
    );
    assert_input_error(
        &["optimise", "--omega", "0.5", "--max-pitch-deg", "-5"],
        &["--max-pitch-deg"],
    );
    assert_input_error(
        &["optimise", "--omega", "0.5", "--taut-margin", "1e9"],
        &["--taut-margin"],
    );
}
