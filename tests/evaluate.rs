//! `spamd evaluate`.

use crate::support::{assert_input_error, spamd, spamd_json};

/// The paper design of the evaluate tests (SPAMD, 0.48 rad/s).
pub(crate) const DESIGN: [&str; 9] = [
    "evaluate",
    "--omega",
    "0.48",
    "--pto-stiffness",
    "3e5",
    "--pto-damping",
    "1.5e5",
    "--tether-length",
    "17",
];

/// [`DESIGN`] with `extra` flags after it.
pub(crate) fn with(extra: &[&'static str]) -> Vec<&'static str> {
    DESIGN
        .iter()
        .copied()
        .chain(extra.iter().copied())
        .collect()
}

#[test]
fn analytic_evaluate_json_is_self_consistent() {
    let v = spamd_json(&with(&["--json"]));
    let p = v["power_w"].as_f64().unwrap();
    let split = ["power_heave_w", "power_pitch_w", "power_cross_w"]
        .iter()
        .map(|k| v[k].as_f64().unwrap())
        .sum::<f64>();
    assert!((split - p).abs() < 1e-9 * p);
    let f: Vec<f64> = v["natural_frequencies_rad_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(f.len() == 3 && f[0] <= f[1] && f[1] <= f[2]);
    assert_eq!(v["mode_shapes"].as_array().unwrap().len(), 3);
    assert_eq!(v["drag_status"], "converged");
    assert!(v["drag_iterations"].as_u64().unwrap() > 1);
    for dof in ["surge", "heave", "pitch"] {
        assert_eq!(v["velocity"][dof].as_array().unwrap().len(), 2);
    }
    // Table 1 alone fixes alpha and the pretension.
    assert!((v["alpha_deg"].as_f64().unwrap() - 22.94).abs() < 0.005);
    assert!((v["pretension_n"].as_f64().unwrap() / 2.632e6 - 1.0).abs() < 5e-4);
}

#[test]
fn analytic_generic_buoy_drag_off_has_no_pitch_power() {
    let v = spamd_json(&with(&["--buoy", "generic", "--drag", "off", "--json"]));
    assert!(v["power_pitch_w"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["power_cross_w"].as_f64().unwrap().abs() < 1e-9);
    assert_eq!(v["drag_status"], "off");
}

#[test]
fn evaluate_table_output_is_readable() {
    let out = spamd(&DESIGN);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "power total",
        "RCW",
        "natural frequencies",
        "surge",
        "heave",
        "pitch",
    ] {
        assert!(text.contains(needle), "{text}");
    }
}

#[test]
fn evaluate_rejects_bad_input_with_exit_code_2() {
    let bad = |flag: &'static str, value: &'static str| {
        let mut args = DESIGN.to_vec();
        let i = args.iter().position(|a| *a == flag).unwrap();
        args[i + 1] = value;
        args
    };
    assert_input_error(&bad("--pto-damping", "-1"), &["--pto-damping", "-1"]);
    assert_input_error(&bad("--tether-length", "80"), &["--tether-length", "80"]);
    assert_input_error(&bad("--omega", "0"), &["--omega"]);
    assert_input_error(&bad("--omega", "nan"), &["--omega"]);
    assert_input_error(&bad("--omega", "inf"), &["--omega"]);
    assert_input_error(&bad("--omega", "-0.5"), &["--omega"]);
    assert_input_error(&bad("--pto-stiffness", "abc"), &["--pto-stiffness"]);
    assert_input_error(&with(&["--drag", "quadratic"]), &["--drag"]);
    assert_input_error(&with(&["--buoy", "cube"]), &["--buoy"]);
}
