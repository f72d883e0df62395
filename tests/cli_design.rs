//! `spamd evaluate` and `spamd optimise` with any buoy (design flags, a
//! study's buoy object in `--buoy-file`), flags that take negative values
//! to their checks, the unstable-design warning and the JSON field names
//! shared with the study records.

use crate::evaluate::{with, DESIGN};
use crate::support::{assert_input_error, spamd, spamd_json};

/// A buoy object file in the temp folder, unique to `tag`.
fn buoy_file(tag: &str, object: &serde_json::Value) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!(
        "spamd-cli-design-{tag}-{}.json",
        std::process::id()
    ));
    crate::support::write_json(&path, object);
    path
}

#[test]
fn optimise_runs_a_non_preset_buoy_from_flags() {
    let v = spamd_json(&[
        "optimise",
        "--omega",
        "0.48",
        "--radius",
        "6",
        "--submergence",
        "4",
        "--json",
    ]);
    let preset = spamd_json(&["optimise", "--omega", "0.48", "--json"]);
    let power = v["power_w"].as_f64().unwrap();
    assert!(power > 0.0 && power.is_finite());
    assert_ne!(power, preset["power_w"].as_f64().unwrap());
    // 3/k of crest as RCW is 3 / (2 r k): a 6 m sphere has 5/6 of the 5 m one's.
    let ratio =
        v["rcw_limit_total"].as_f64().unwrap() / preset["rcw_limit_total"].as_f64().unwrap();
    assert!((ratio - 5.0 / 6.0).abs() < 1e-12, "{ratio}");
    assert_eq!(v["buoy"], "spamd (modified by flags)");
}

#[test]
fn prop_buoy_flags_give_the_same_answer_as_the_equivalent_buoy_file() {
    let file = buoy_file(
        "prop",
        &serde_json::json!({
            "preset": "generic",
            "radius_m": 5.5,
            "submergence_m": 3.5,
            "water_depth_m": 70.0,
            "weight_to_buoyancy": 0.55,
            "mass_ratio": 2.0,
            "offset": {"polar": {"radius_m": 3.0, "angle_deg": 20.0}},
            "drag_coefficient": 0.2
        }),
    );
    let flags = [
        "--buoy",
        "generic",
        "--radius",
        "5.5",
        "--submergence",
        "3.5",
        "--water-depth",
        "70",
        "--weight-to-buoyancy",
        "0.55",
        "--mass-ratio",
        "2",
        "--offset-radius",
        "3",
        "--offset-angle-deg",
        "20",
        "--drag-coefficient",
        "0.2",
    ];
    let path = file.display().to_string();
    let design = [
        "evaluate",
        "--omega",
        "0.6",
        "--pto-stiffness",
        "2e5",
        "--pto-damping",
        "1e5",
        "--tether-length",
        "15",
        "--json",
    ];
    let by_flags: Vec<&str> = design.iter().chain(flags.iter()).copied().collect();
    let by_file: Vec<&str> = design
        .iter()
        .copied()
        .chain(["--buoy-file", path.as_str()])
        .collect();
    let a = spamd_json(&by_flags);
    let b = spamd_json(&by_file);
    for key in [
        "power_w",
        "rcw",
        "alpha_deg",
        "pretension_n",
        "rcw_limit_total",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(
        a["natural_frequencies_rad_s"],
        b["natural_frequencies_rad_s"]
    );
    // The same for the optimiser, and neither is the preset.
    let opt = |extra: &[&str]| {
        let mut args = vec!["optimise", "--omega", "0.6", "--json"];
        args.extend_from_slice(extra);
        spamd_json(&args)
    };
    let oa = opt(&flags);
    let ob = opt(&["--buoy-file", path.as_str()]);
    assert_eq!(oa["power_w"], ob["power_w"]);
    assert_eq!(oa["tether_length_m"], ob["tether_length_m"]);
    assert_ne!(oa["power_w"], opt(&["--buoy", "generic"])["power_w"]);
    std::fs::remove_file(file).ok();
}

#[test]
fn buoy_file_errors_are_the_studys_and_flags_override_the_file() {
    let file = buoy_file(
        "errors",
        &serde_json::json!({"preset": "spamd", "radius_m": -6.0}),
    );
    let path = file.display().to_string();
    let base = ["optimise", "--omega", "0.48", "--buoy-file", path.as_str()];
    assert_input_error(&base, &["--buoy-file", "radius_m", "> 0", "-6"]);
    // A flag mends the field the file got wrong.
    let mut fixed = base.to_vec();
    fixed.extend(["--radius", "5", "--json"]);
    let v = spamd_json(&fixed);
    assert!(v["power_w"].as_f64().unwrap() > 0.0);
    crate::support::write_json(
        &file,
        &serde_json::json!({"preset": "spamd", "radius": 6.0}),
    );
    assert_input_error(
        &base,
        &["--buoy-file", "unknown field `radius`", "radius_m"],
    );
    std::fs::remove_file(file).ok();
}

#[test]
fn buoy_flag_errors_name_flag_value_and_rule() {
    let opt = |extra: &[&'static str]| {
        let mut args = vec!["optimise", "--omega", "0.48"];
        args.extend_from_slice(extra);
        args
    };
    assert_input_error(&opt(&["--radius", "-6"]), &["--radius", "> 0", "-6"]);
    assert_input_error(
        &opt(&["--submergence", "-inf"]),
        &["--submergence", "finite", "-inf"],
    );
    assert_input_error(
        &opt(&["--weight-to-buoyancy", "1.5"]),
        &["--weight-to-buoyancy", "1.5"],
    );
    assert_input_error(&opt(&["--water-depth", "deep"]), &["--water-depth", "deep"]);
    // The preset's water depth no longer fits a 40 m sphere.
    assert_input_error(&opt(&["--radius", "40"]), &["--water-depth", "not given"]);
    assert_input_error(
        &opt(&["--buoy", "generic", "--offset-radius", "2"]),
        &["--offset-radius", "--offset-angle-deg"],
    );
    assert_input_error(
        &opt(&["--radius", "6", "--hydro-source", "paper-panel"]),
        &["--hydro-source paper-panel", "paper's sphere"],
    );
}

#[test]
fn negative_and_infinite_values_reach_the_checks_of_every_numeric_flag() {
    let design = DESIGN;
    let set = |flag: &'static str, value: &'static str| {
        let mut args = design.to_vec();
        match args.iter().position(|a| *a == flag) {
            Some(i) => args[i + 1] = value,
            None => args.extend([flag, value]),
        }
        args
    };
    assert_input_error(
        &set("--omega", "-inf"),
        &["--omega", "-inf", "finite and > 0"],
    );
    assert_input_error(&set("--omega", "-0.5"), &["--omega", "-0.5"]);
    assert_input_error(
        &set("--tether-length", "-inf"),
        &["--tether-length", "-inf"],
    );
    assert_input_error(&set("--pto-damping", "-inf"), &["--pto-damping", "-inf"]);
    assert_input_error(&set("--wave-amplitude", "-1"), &["--wave-amplitude", "-1"]);
    assert_input_error(&set("--radius", "-inf"), &["--radius", "-inf"]);
    assert_input_error(&set("--hydro-tol", "-1"), &["--hydro-tol", "-1"]);
    assert_input_error(&set("--max-stroke", "-inf"), &["--max-stroke"]);
    assert_input_error(
        &["optimise", "--omega", "-inf"],
        &["--omega", "-inf", "finite and > 0"],
    );
    assert_input_error(
        &["optimise", "--omega", "0.48", "--tether-length", "-inf"],
        &["--tether-length", "-inf"],
    );
    assert_input_error(
        &[
            "hydro",
            "--radius",
            "5",
            "--submergence",
            "-1",
            "--water-depth",
            "60",
            "--omega",
            "0.5",
        ],
        &["--submergence", "-1"],
    );
    // `run --threads -1` reaches the parser too: no "unexpected argument".
    let out = spamd(&["run", "studies/none.json", "--threads", "-1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--threads") && stderr.contains("-1"),
        "{stderr}"
    );
    assert!(!stderr.contains("unexpected argument"), "{stderr}");
}

#[test]
fn unstable_design_is_warned_in_the_evaluate_table() {
    let out = spamd(&[
        "evaluate",
        "--omega",
        "0.48",
        "--pto-stiffness",
        "-2e5",
        "--pto-damping",
        "1e5",
        "--tether-length",
        "17",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("WARNING: UNSTABLE"), "{text}");
    assert!(text.contains("(negative: unstable mode)"), "{text}");
    // A stable design has no warning, and the phase columns say which phasor.
    let stable = spamd(&DESIGN);
    let text = String::from_utf8(stable.stdout).unwrap();
    assert!(!text.contains("WARNING"), "{text}");
    for needle in [
        "velocity phase (deg)",
        "displacement phase (deg)",
        "m/s",
        "rad/s",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    assert!(!text.contains("phase(deg)"), "{text}");
}

#[test]
fn inadmissible_design_is_warned_and_optimise_table_has_motions() {
    let out = spamd(&["optimise", "--omega", "0.48", "--max-stroke", "0.01"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in ["amplitudes", "surge", "heave", "pitch", "tether stroke"] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let violated = spamd(&with(&["--max-stroke", "0.001"]));
    let verdict = String::from_utf8(violated.stdout).unwrap();
    assert!(
        verdict.contains("WARNING: NOT ADMISSIBLE: violates stroke"),
        "{verdict}"
    );
    // No Rust debug names anywhere in the text.
    for debug in ["NelderMead", "Amplitude", "Some(", "Converged"] {
        assert!(!text.contains(debug), "{debug}: {text}");
    }
}

#[test]
fn cli_json_uses_the_records_names_for_the_rcw_limits() {
    let v = spamd_json(&["optimise", "--omega", "0.48", "--json"]);
    assert!(v.get("capture_limits_rcw").is_none());
    let e = spamd_json(&with(&["--json"]));
    for key in ["rcw_limit_heave", "rcw_limit_total", "rcw", "unstable"] {
        assert!(v.get(key).is_some(), "optimise lacks {key}");
        assert!(e.get(key).is_some(), "evaluate lacks {key}");
    }
    assert_eq!(v["rcw_limit_total"], e["rcw_limit_total"]);
}

#[test]
fn hydro_submergence_is_the_top_of_the_sphere() {
    let run = |depth: &[&'static str], json: bool| {
        let mut args = vec!["hydro", "--radius", "5", "--water-depth", "60"];
        args.extend_from_slice(depth);
        args.extend(["--omega", "0.5"]);
        if json {
            args.push("--json");
        }
        args
    };
    let top = ["--submergence", "3"];
    let centre = ["--centre-depth", "8"];
    assert_eq!(
        spamd_json(&run(&top, true)),
        spamd_json(&run(&centre, true))
    );
    let both = [top, centre].concat();
    assert_input_error(&run(&both, false), &["--submergence", "--centre-depth"]);
}
