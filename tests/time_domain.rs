//! `spamd run` / `check` on `time_domain_check` studies, and the plot
//! renderer on their output.

use std::fs;
use std::path::{Path, PathBuf};

use crate::support::{assert_input_error, run_and_load, write_json};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-it-td-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `study` into a fresh folder; returns (study path, output path).
fn write_study(name: &str, study: &serde_json::Value) -> (PathBuf, PathBuf) {
    let dir = tmp(name);
    let path = dir.join("study.json");
    write_json(&path, study);
    (path, dir.join("out"))
}

fn run(study: &Path, out: &Path) -> (Vec<serde_json::Value>, serde_json::Value) {
    run_and_load(study, out)
}

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

#[test]
fn xval_optimum_at_the_paper_operating_point() {
    let study = serde_json::json!({
        "schema_version": 1,
        "name": "td-optimum",
        "kind": "time_domain_check",
        "frequencies": {"list": [0.48]},
        "design": "optimum",
        "time_domain": {"amplitudes_m": [0.1, 1.0]}
    });
    let (path, out) = write_study("optimum", &study);
    let (records, summary) = run(&path, &out);
    assert_eq!(records.len(), 2);
    let r = &records[0];
    assert_eq!(r["design"], "optimum");
    assert_eq!(r["simulation_status"], "steady");
    assert_eq!(r["slack"], false);
    // Measured 1.0516 (vs the paper's amplitude linearisation) and 0.9983
    // (vs the Lorentz linearisation) at 0.1 m.
    assert!((f(r, "power_ratio") - 1.0516).abs() < 3e-3, "{r}");
    assert!(
        (f(r, "power_ratio_vs_lorentz") - 0.9983).abs() < 3e-3,
        "{r}"
    );
    assert!(f(r, "energy_residual").abs() < 1e-3);
    for k in ["surge_ratio", "heave_ratio", "pitch_ratio", "stroke_ratio"] {
        assert!((f(r, k) - 1.0).abs() < 0.05, "{k}: {r}");
    }
    // The deviation grows with amplitude (1.12 at 1 m).
    assert!(f(&records[1], "power_ratio") > f(r, "power_ratio"));
    let digest = &summary["variants"][0]["time_domain"][0];
    assert_eq!(digest["by_amplitude"].as_array().unwrap().len(), 2);
    assert!(digest["slack_onset_amplitude_m"].is_null());
    assert_eq!(summary["variants"][0]["steady"], 2);

    let svgs: Vec<_> = spamd_study::render(&out, spamd_study::FigureFormat::Svg)
        .unwrap()
        .into_iter()
        .filter(|f| f.path.to_string_lossy().contains("time-domain-check"))
        .collect();
    assert_eq!(svgs.len(), 1);
    let svg = fs::read_to_string(&svgs[0].path).unwrap();
    assert!(svg.contains("<svg") && svg.contains("<polyline"), "{svg}");
    let _ = fs::remove_dir_all(out.parent().unwrap());
}

#[test]
fn xval_small_amplitude_design_without_drag_matches() {
    let study = serde_json::json!({
        "schema_version": 1,
        "name": "td-linear",
        "kind": "time_domain_check",
        "frequencies": {"list": [0.48]},
        "wave": {"drag": "off"},
        // The optimum at 0.48 rad/s with drag: well damped, steady in ~80
        // periods without drag (a lightly damped surge mode of other designs
        // can ring for longer than max_periods).
        "designs": [{"pto_stiffness_n_m": 127197.36, "pto_damping_n_s_m": 75413.65, "tether_length_m": 17.5935}],
        "time_domain": {"amplitudes_m": [0.001], "series_every": 50}
    });
    let (path, out) = write_study("linear", &study);
    let (records, _) = run(&path, &out);
    let r = &records[0];
    assert_eq!(r["design"], 0);
    assert_eq!(r["td_drag"], "off");
    assert_eq!(r["simulation_status"], "steady", "{}", r["steady_change"]);
    assert!(
        (f(r, "power_ratio") - 1.0).abs() < 1e-3,
        "{}",
        r["power_ratio"]
    );
    for dof in ["surge", "heave", "pitch"] {
        let e = r["phasor_rel_error"][dof].as_f64().unwrap();
        assert!(e < 1e-3, "{dof}: {e}");
    }
    let series = r["series_t_x_z_theta_ext_tension_power"]
        .as_array()
        .unwrap();
    assert_eq!(series.len(), r["steps"].as_u64().unwrap() as usize / 50);
    let _ = fs::remove_dir_all(out.parent().unwrap());
}

#[test]
fn analytic_bad_time_domain_studies_are_located_input_errors() {
    let base = serde_json::json!({
        "schema_version": 1,
        "name": "td-bad",
        "kind": "time_domain_check",
        "frequencies": {"list": [0.48]},
        "design": "optimum",
        "time_domain": {"amplitudes_m": [0.1]}
    });
    let cases: Vec<(&str, serde_json::Value, Vec<&str>)> = vec![
        (
            "both",
            {
                let mut s = base.clone();
                s["designs"] = serde_json::json!([{"pto_stiffness_n_m": 1e5, "pto_damping_n_s_m": 1e5, "tether_length_m": 17.0}]);
                s
            },
            vec!["designs: give either", "not both"],
        ),
        (
            "neither",
            {
                let mut s = base.clone();
                s.as_object_mut().unwrap().remove("design");
                s
            },
            vec!["needs designs"],
        ),
        (
            "panel",
            {
                let mut s = base.clone();
                s["hydro"] = serde_json::json!({"source": "paper_panel"});
                s
            },
            vec!["hydro.source", "multipole"],
        ),
        (
            "amplitude",
            {
                let mut s = base.clone();
                s["time_domain"]["amplitudes_m"] = serde_json::json!([0.1, -1.0]);
                s
            },
            vec!["time_domain.amplitudes_m[1]", "> 0"],
        ),
        (
            "steps",
            {
                let mut s = base.clone();
                s["time_domain"]["steps_per_period"] = serde_json::json!(4);
                s
            },
            vec!["time_domain.steps_per_period"],
        ),
        (
            "missing",
            {
                let mut s = base.clone();
                s.as_object_mut().unwrap().remove("time_domain");
                s
            },
            vec!["needs a time_domain section"],
        ),
        (
            "other-kind",
            {
                let mut s = base.clone();
                s["kind"] = "frequency_sweep".into();
                s
            },
            vec!["time_domain", "only a time_domain_check"],
        ),
        (
            "unknown",
            {
                let mut s = base.clone();
                s["time_domain"]["dt"] = serde_json::json!(0.1);
                s
            },
            vec!["time_domain", "dt"],
        ),
    ];
    for (name, study, needles) in cases {
        let (path, _) = write_study(&format!("bad-{name}"), &study);
        assert_input_error(&["check", &path.display().to_string()], &needles);
        let _ = fs::remove_dir_all(path.parent().unwrap());
    }
}
