//! Infeasible designs in design sweeps (issue 19, item 1): a grid point
//! whose design breaks a rule relating its values is recorded as an
//! infeasible case with its rule, the rest of the grid runs; values out of
//! their own range and invalid fixed buoys stay errors of the file.

use std::fs;
use std::path::Path;

use serde_json::{json, Value};

use crate::study::{run_ok, snapshot, tmp};
use crate::support::{assert_input_error, run_and_load, spamd, write_json};

/// The issue's grid: weight-to-buoyancy 0.3-0.7 by offset angle 0-90 deg,
/// 41 x 41, at two frequencies.
fn issue_grid() -> Value {
    json!({
        "schema_version": 1, "name": "issue-19-grid", "kind": "design_sweep",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.5, 0.8]},
        "parameters": [
            {"name": "buoy.weight_to_buoyancy",
             "values": {"range": {"from": 0.3, "to": 0.7, "count": 41}}},
            {"name": "buoy.offset_angle_deg",
             "values": {"range": {"from": 0.0, "to": 90.0, "count": 41}}}
        ]
    })
}

/// A small sweep with infeasible points of two rules: the offset mass
/// outside a 3 m hull (4.5 m offset radius), and no static moment balance
/// at delta 0.7 and 0 deg.
fn small_grid() -> Value {
    json!({
        "schema_version": 1, "name": "infeasible-small", "kind": "design_sweep",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.5, 0.8]},
        "parameters": [
            {"name": "buoy.radius_m", "values": {"list": [3.0, 5.0]}},
            {"name": "buoy.weight_to_buoyancy", "values": {"list": [0.5, 0.7]}},
            {"name": "buoy.offset_angle_deg", "values": {"list": [0.0, 30.0]}}
        ]
    })
}

fn write_study(name: &str, v: &Value) -> std::path::PathBuf {
    let dir = tmp(name);
    fs::create_dir_all(&dir).unwrap();
    let p = dir.join("study.json");
    write_json(&p, v);
    p
}

fn is_infeasible(r: &Value) -> bool {
    r.get("feasible") == Some(&Value::Bool(false))
}

fn param(r: &Value, name: &str) -> f64 {
    r["parameters"][name].as_f64().unwrap()
}

#[test]
fn regress_issue_19_grid_runs_with_its_infeasible_corner_recorded() {
    let study = write_study("issue-grid", &issue_grid());
    let s = study.display().to_string();
    // `check` accepts it with a warning counting the infeasible points.
    let out = spamd(&["check", &s]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: 10 of 1681 design-grid points are infeasible designs"),
        "{stderr}"
    );
    assert!(stderr.contains("buoy.weight_to_buoyancy = 0.69, buoy.offset_angle_deg = 0"));
    assert!(stderr.contains("no static moment balance"), "{stderr}");

    let out_dir = tmp("issue-grid-out");
    let (records, summary) = run_and_load(&study, &out_dir);
    assert_eq!(records.len(), 1681 * 2);
    let (bad, good): (Vec<&Value>, Vec<&Value>) = records.iter().partition(|r| is_infeasible(r));
    // 10 designs (2 at delta 0.69, 8 at 0.7, all at the smallest angles),
    // each at both frequencies, each with its rule.
    assert_eq!(bad.len(), 20);
    for r in &bad {
        let delta = param(r, "buoy.weight_to_buoyancy");
        let angle = param(r, "buoy.offset_angle_deg");
        assert!(delta > 0.685 && angle < 16.0, "{r}");
        let rule = r["infeasible"]["rule"].as_str().unwrap();
        assert!(rule.starts_with("no static moment balance"), "{rule}");
        assert!(r.get("error").is_none());
    }
    // Every other point is optimised.
    for r in &good {
        assert!(
            r.get("feasible").is_none() && r.get("error").is_none(),
            "{r}"
        );
        assert!(r["rcw"].as_f64().unwrap() > 0.0, "{r}");
    }
    let inf = &summary["infeasible_designs"];
    assert_eq!(inf["count"], 10);
    assert_eq!(inf["of"], 1681);
    assert_eq!(inf["designs"].as_array().unwrap().len(), 10);
    assert_eq!(inf["designs"][0]["cases"], 2);
    assert_eq!(summary["errors"], 0);
    assert_eq!(summary["case_count"], 3362);
    // Only feasible designs are digested and ranked.
    assert_eq!(summary["variants"].as_array().unwrap().len(), 1671);
    let infeasible: Vec<u64> = inf["designs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["variant"].as_u64().unwrap())
        .collect();
    for r in summary["ranked_by_band_mean_rcw"].as_array().unwrap() {
        assert!(!infeasible.contains(&r["variant"].as_u64().unwrap()));
        assert!(r["band_mean_rcw"].as_f64().unwrap() > 0.0);
    }
    // The figures draw without the infeasible points.
    let plot = spamd(&["plot", &out_dir.display().to_string()]);
    assert!(
        plot.status.success(),
        "{}",
        String::from_utf8_lossy(&plot.stderr)
    );
    let _ = fs::remove_dir_all(&out_dir);
    let _ = fs::remove_dir_all(study.parent().unwrap());
}

#[test]
fn regress_infeasible_records_carry_the_rule_and_no_numbers() {
    let study = write_study("no-numbers", &small_grid());
    let out_dir = tmp("no-numbers-out");
    let out = spamd(&[
        "run",
        &study.display().to_string(),
        "--out",
        &out_dir.display().to_string(),
        "--quiet",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        String::from_utf8_lossy(&out.stdout)
            .contains("infeasible designs: 5 of 8 (recorded with their rule"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let records: Vec<Value> = fs::read_to_string(out_dir.join("results.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let bad: Vec<&Value> = records.iter().filter(|r| is_infeasible(r)).collect();
    // r = 3: all four designs (offset mass outside the hull); r = 5: delta
    // 0.7 at 0 deg (no moment balance).
    assert_eq!(bad.len(), 5 * 2);
    for r in &bad {
        let mut keys: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "buoy",
                "case",
                "descriptors",
                "feasible",
                "infeasible",
                "omega_rad_s",
                "parameters",
                "variant"
            ],
            "{r}"
        );
        let why = &r["infeasible"];
        if param(r, "buoy.radius_m") == 3.0 {
            assert_eq!(why["field"], "buoy.offset_radius_m");
            assert_eq!(why["value"], 4.5);
            assert!(why["rule"]
                .as_str()
                .unwrap()
                .contains("the offset mass sits inside the hull"));
        } else {
            assert!(why.get("field").is_none() && why.get("value").is_none());
            assert!(why["rule"]
                .as_str()
                .unwrap()
                .starts_with("no static moment balance"));
        }
    }
    // In the CSV the infeasible rows leave every result column empty.
    let csv = fs::read_to_string(out_dir.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rcw = header.iter().position(|h| *h == "rcw").unwrap();
    let feasible = header.iter().position(|h| *h == "feasible").unwrap();
    let mut infeasible_rows = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.get(feasible) == Some(&"false") {
            infeasible_rows += 1;
            assert_eq!(cells[rcw], "", "{line}");
        }
    }
    assert_eq!(infeasible_rows, 10);
    let _ = fs::remove_dir_all(&out_dir);
    let _ = fs::remove_dir_all(study.parent().unwrap());
}

#[test]
fn regress_infeasible_designs_in_an_annual_energy_sweep_are_not_ranked() {
    let mut v = small_grid();
    v["name"] = "infeasible-sea".into();
    v["objective"] = "annual_energy".into();
    v["frequencies"] = json!({"range": {"from": 0.3, "to": 1.5, "count": 8}});
    v["sea_states"] = json!({
        "spectrum": "jonswap", "hs_m": {"list": [2.0]}, "periods_s": {"list": [8.0, 11.0]},
        "occurrence": {"unit": "probability", "table": [[0.5, 0.5]]},
        "quadrature": {"kind": "study_frequencies"}
    });
    let study = write_study("sea", &v);
    let (records, summary) = run_and_load(&study, &tmp("sea-out"));
    let bad: Vec<&Value> = records.iter().filter(|r| is_infeasible(r)).collect();
    assert_eq!(bad.len(), 10);
    for r in &bad {
        assert!(r.get("power_w").is_none(), "{r}");
        assert!(r["sea_state"].as_u64().unwrap() < 2);
        assert_eq!(r["hs_m"], 2.0);
    }
    let ranked = summary["ranked_by_annual_energy"].as_array().unwrap();
    assert_eq!(ranked.len(), 3);
    assert_eq!(summary["infeasible_designs"]["count"], 5);
    let _ = fs::remove_dir_all(tmp("sea-out"));
    let _ = fs::remove_dir_all(study.parent().unwrap());
}

#[test]
fn regress_shards_merge_and_resume_reproduce_a_run_with_infeasible_cases() {
    let study = write_study("shards", &small_grid());
    let s = study.display().to_string();
    let single = tmp("inf-single");
    run_ok(&["run", &s, "--out", &single.display().to_string(), "--quiet"]);
    let shards: Vec<_> = (1..=3).map(|k| tmp(&format!("inf-shard{k}"))).collect();
    for (k, dir) in shards.iter().enumerate() {
        let spec = format!("{}/3", k + 1);
        let d = dir.display().to_string();
        run_ok(&["run", &s, "--out", &d, "--shard", &spec, "--quiet"]);
    }
    let merged = tmp("inf-merged");
    let mut args = vec!["merge".to_string()];
    args.extend(shards.iter().map(|d| d.display().to_string()));
    args.extend(["--out".to_string(), merged.display().to_string()]);
    run_ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(snapshot(&single), snapshot(&merged));
    // A run stopped after a few cases (feasible and infeasible) resumes
    // into the same folder as the uninterrupted run.
    let crashed = tmp("inf-crashed");
    fs::create_dir_all(&crashed).unwrap();
    let jsonl = fs::read_to_string(single.join("results.jsonl")).unwrap();
    let lines: Vec<&str> = jsonl.lines().collect();
    assert!(lines[0].contains("\"feasible\":false"));
    assert!(!lines[9].contains("\"feasible\":false"));
    let partial: String = [lines[9], lines[0]]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect();
    fs::write(crashed.join("results.jsonl"), partial).unwrap();
    fs::copy(single.join("study.json"), crashed.join("study.json")).unwrap();
    let mut m: Value =
        serde_json::from_str(&fs::read_to_string(single.join("manifest.json")).unwrap()).unwrap();
    m["state"] = "running".into();
    m["finished_at"] = Value::Null;
    fs::write(crashed.join("manifest.json"), m.to_string()).unwrap();
    let c = crashed.display().to_string();
    let out = spamd(&["run", &s, "--out", &c, "--resume"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("2 reused"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(snapshot(&single), snapshot(&crashed));
    for d in shards.iter().chain([&single, &merged, &crashed]) {
        let _ = fs::remove_dir_all(d);
    }
    let _ = fs::remove_dir_all(study.parent().unwrap());
}

/// Writes `v` as a study and asserts `check` and `run` refuse it with
/// every needle.
fn refused(name: &str, v: &Value, needles: &[&str]) {
    let study = write_study(name, v);
    let s = study.display().to_string();
    assert_input_error(&["check", &s], needles);
    let out = tmp(&format!("{name}-never"));
    assert_input_error(&["run", &s, "--out", &out.display().to_string()], needles);
    assert!(!Path::new(&out).exists());
    let _ = fs::remove_dir_all(study.parent().unwrap());
}

#[test]
fn regress_values_out_of_their_own_range_and_invalid_fixed_buoys_stay_errors() {
    // A swept value outside its own range, at one point only.
    let mut v = small_grid();
    v["parameters"][1]["values"] = json!({"list": [0.5, 1.2]});
    refused(
        "own-range",
        &v,
        &["parameters", "weight_to_buoyancy", "must be < 1"],
    );
    let mut v = small_grid();
    v["parameters"][0]["values"] = json!({"list": [-1.0, 5.0]});
    refused("negative-radius", &v, &["radius_m", "> 0"]);
    // Every point of the grid infeasible: nothing could run.
    let mut v = small_grid();
    v["parameters"][0]["values"] = json!({"list": [3.0, 4.0]});
    refused(
        "all-infeasible",
        &v,
        &[
            "buoys[0]",
            "offset mass sits inside the hull",
            "no point of the grid is a feasible design",
        ],
    );
    // Without a grid a broken design rule is the buoy's error, as before.
    refused(
        "fixed-buoy",
        &json!({
            "schema_version": 1, "name": "fixed", "kind": "frequency_sweep",
            "buoys": [{"preset": "spamd", "radius_m": 3.0}],
            "frequencies": {"list": [0.5]}
        }),
        &["buoys[0].offset", "offset mass sits inside the hull"],
    );
}
