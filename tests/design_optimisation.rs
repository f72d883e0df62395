//! `design_optimisation` studies (issue 19): the search against a dense
//! design sweep of the same objective, the same result on any thread
//! count, sharding and resume, infeasible trial designs as records, and
//! the file's errors.

use std::collections::BTreeMap;
use std::fs;

use serde_json::{json, Value};

use crate::study::{run_ok, tmp};
use crate::support::{assert_input_error, run_and_load, spamd_json, write_json};

/// A band study over the offset angle and the weight-to-buoyancy ratio
/// (the slice), small enough for a test.
fn band_study(evaluations: usize) -> Value {
    json!({
        "schema_version": 1, "name": "dopt-band", "kind": "design_optimisation",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.5, 0.7, 0.9]},
        "variables": [
            {"name": "buoy.offset_angle_deg", "min": 0.0, "max": 90.0},
            {"name": "buoy.weight_to_buoyancy", "min": 0.3, "max": 0.7}
        ],
        "objective": {"maximise": "band_mean_power"},
        "search": {"starts": 2, "samples": 8, "evaluations": evaluations}
    })
}

fn write_study(name: &str, v: &Value) -> std::path::PathBuf {
    let dir = tmp(name);
    fs::create_dir_all(&dir).unwrap();
    let p = dir.join("study.json");
    write_json(&p, v);
    p
}

fn text(p: &std::path::Path) -> String {
    fs::read_to_string(p).unwrap()
}

/// The best point of a 21 x 21 design sweep of the same objective (the
/// band-mean power, inadmissible frequencies counted as zero) is matched
/// by the search to 1e-4 relative (the tolerance) and found
/// within one grid spacing of it.
#[test]
fn xval_design_sweep_band_slice_best_is_matched() {
    let sweep = json!({
        "schema_version": 1, "name": "slice-sweep", "kind": "design_sweep",
        "buoys": [{"preset": "spamd"}], "compare_generic": false,
        "frequencies": {"list": [0.5, 0.7, 0.9]},
        "parameters": [
            {"name": "buoy.offset_angle_deg", "values": {"range": {"from": 0.0, "to": 90.0, "count": 21}}},
            {"name": "buoy.weight_to_buoyancy", "values": {"range": {"from": 0.3, "to": 0.7, "count": 21}}}
        ]
    });
    let sp = write_study("dopt-slice-sweep", &sweep);
    let (records, _) = run_and_load(&sp, &sp.parent().unwrap().join("out"));
    let mut designs: BTreeMap<(u64, u64), Vec<f64>> = BTreeMap::new();
    for r in records
        .iter()
        .filter(|r| r.get("feasible") != Some(&Value::Bool(false)))
    {
        let a = r["parameters"]["buoy.offset_angle_deg"].as_f64().unwrap();
        let d = r["parameters"]["buoy.weight_to_buoyancy"].as_f64().unwrap();
        let p = if r["admissible"].as_bool().unwrap() {
            r["power_w"].as_f64().unwrap()
        } else {
            0.0
        };
        designs
            .entry((a.to_bits(), d.to_bits()))
            .or_default()
            .push(p);
    }
    let ((a, d), grid_best) = designs
        .iter()
        .map(|(k, v)| (*k, v.iter().sum::<f64>() / v.len() as f64))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    let (a, d) = (f64::from_bits(a), f64::from_bits(d));
    let op = write_study("dopt-slice", &band_study(60));
    let (_, summary) = run_and_load(&op, &op.parent().unwrap().join("out"));
    let best = &summary["best"];
    let found = best["objective"].as_f64().unwrap();
    assert!(
        found >= grid_best * (1.0 - 1e-4),
        "search {found} below the grid's best {grid_best}"
    );
    let fa = best["design"]["buoy.offset_angle_deg"].as_f64().unwrap();
    let fd = best["design"]["buoy.weight_to_buoyancy"].as_f64().unwrap();
    assert!(
        (fa - a).abs() <= 4.5 && (fd - d).abs() <= 0.02,
        "({fa}, {fd}) vs grid ({a}, {d})"
    );
    // Every reported design meets its limits at every frequency.
    let scored = &best["scored"];
    assert_eq!(scored["admissible"], Value::Bool(true));
    assert!(scored["settings"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s["admissible"] == Value::Bool(true)));
}

/// The same records on 1 and 2 threads, and from two shards merged.
#[test]
fn regress_design_optimisation_is_independent_of_threads_and_shards() {
    let p = write_study("dopt-threads", &band_study(24));
    let dir = p.parent().unwrap();
    let study = p.display().to_string();
    let out = |n: &str| dir.join(n).display().to_string();
    run_ok(&[
        "run",
        &study,
        "--out",
        &out("t1"),
        "--threads",
        "1",
        "--quiet",
    ]);
    run_ok(&[
        "run",
        &study,
        "--out",
        &out("t2"),
        "--threads",
        "2",
        "--quiet",
    ]);
    run_ok(&[
        "run",
        &study,
        "--out",
        &out("s1"),
        "--shard",
        "1/2",
        "--quiet",
    ]);
    run_ok(&[
        "run",
        &study,
        "--out",
        &out("s2"),
        "--shard",
        "2/2",
        "--quiet",
    ]);
    run_ok(&["merge", &out("s1"), &out("s2"), "--out", &out("m")]);
    let reference = text(&dir.join("t1/results.jsonl"));
    assert_eq!(reference.lines().count(), 2 * 24 + 1);
    for other in ["t2", "m"] {
        assert_eq!(
            text(&dir.join(other).join("results.jsonl")),
            reference,
            "{other}"
        );
        assert_eq!(
            text(&dir.join(other).join("summary.json")),
            text(&dir.join("t1/summary.json")),
            "{other}"
        );
    }
    // A shard owns whole lanes: lane 0 is shard 1's, the reference (the
    // last case) shard 2's... by its index.
    let s1 = text(&dir.join("s1/results.jsonl"));
    assert!(s1.lines().all(|l| {
        let r: Value = serde_json::from_str(l).unwrap();
        r["lane"].as_u64().is_none_or(|lane| lane == 0)
    }));
}

/// A run stopped part-way through its lanes resumes on the same path:
/// the records it computes are those of the uninterrupted run.
#[test]
fn regress_design_optimisation_resumes_on_the_same_path() {
    let p = write_study("dopt-resume", &band_study(24));
    let dir = p.parent().unwrap();
    let study = p.display().to_string();
    let full = dir.join("full");
    run_ok(&[
        "run",
        &study,
        "--out",
        &full.display().to_string(),
        "--quiet",
    ]);
    let part = dir.join("part");
    fs::create_dir_all(&part).unwrap();
    for f in ["study.json", "manifest.json"] {
        fs::copy(full.join(f), part.join(f)).unwrap();
    }
    // Lane 0's first 10 evaluations and lane 1's first 5 survive.
    let all = text(&full.join("results.jsonl"));
    let lines: Vec<&str> = all.lines().collect();
    let kept: Vec<&str> = lines[..10].iter().chain(&lines[24..29]).copied().collect();
    fs::write(part.join("results.jsonl"), kept.join("\n") + "\n").unwrap();
    let m = text(&part.join("manifest.json")).replace("\"complete\"", "\"interrupted\"");
    fs::write(part.join("manifest.json"), m).unwrap();
    run_ok(&[
        "run",
        &study,
        "--out",
        &part.display().to_string(),
        "--resume",
        "--quiet",
    ]);
    assert_eq!(
        text(&part.join("results.jsonl")),
        text(&full.join("results.jsonl"))
    );
}

/// Trial designs that break a rule are infeasible records with the rule,
/// and the search goes on: a fixed 4.5 m offset radius with hulls from
/// 3 m puts the offset mass outside the smaller hulls.
#[test]
fn regress_infeasible_trial_designs_are_records() {
    let v = json!({
        "schema_version": 1, "name": "dopt-infeasible", "kind": "design_optimisation",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.6]},
        "variables": [
            {"name": "buoy.radius_m", "min": 3.0, "max": 6.0},
            {"name": "buoy.offset_radius_m", "min": 4.4, "max": 4.6}
        ],
        "objective": {"maximise": "band_mean_rcw"},
        "search": {"starts": 1, "samples": 8, "evaluations": 16}
    });
    let p = write_study("dopt-infeasible", &v);
    let (records, summary) = run_and_load(&p, &p.parent().unwrap().join("out"));
    let infeasible: Vec<&Value> = records
        .iter()
        .filter(|r| r["evaluated"]["feasible"] == Value::Bool(false))
        .collect();
    assert!(!infeasible.is_empty());
    for r in &infeasible {
        let rule = &r["evaluated"]["infeasible"];
        assert_eq!(rule["field"], "buoy.offset_radius_m", "{r}");
        assert!(r["evaluated"]["design"]["buoy.radius_m"].as_f64().unwrap() < 4.6);
    }
    assert_eq!(
        summary["infeasible_designs"].as_u64().unwrap() as usize,
        infeasible.len()
    );
    assert!(summary["best"]["design"]["buoy.radius_m"].as_f64().unwrap() >= 4.4);
}

/// Errors of the file name the field, the value and the rule.
#[test]
fn regress_design_optimisation_file_errors_are_located() {
    let cases = [
        (
            json!([{"name": "buoy.radus_m", "min": 3.0, "max": 6.0}]),
            None,
            vec!["variables[0].name", "buoy.radus_m", "must be one of"],
        ),
        (
            json!([{"name": "buoy.radius_m", "min": 6.0, "max": 3.0}]),
            None,
            vec!["variables[0].max", "must be finite and > min = 6"],
        ),
        (
            json!([{"name": "buoy.weight_to_buoyancy", "min": 0.3, "max": 1.2}]),
            None,
            vec!["variables[0].max", "1.2"],
        ),
        (
            json!([{"name": "buoy.radius_m", "min": 4.0, "max": 6.0}]),
            Some(json!({"source": "paper_panel"})),
            vec!["variables[0].name", "multipole"],
        ),
    ];
    for (i, (variables, hydro, needles)) in cases.into_iter().enumerate() {
        let mut v = band_study(20);
        v["variables"] = variables;
        if let Some(h) = hydro {
            v["hydro"] = h;
        }
        let p = write_study(&format!("dopt-err-{i}"), &v);
        assert_input_error(&["check", &p.display().to_string()], &needles);
    }
    let mut v = band_study(20);
    v["objective"] = json!({"maximise": "annual_energy"});
    let p = write_study("dopt-err-site", &v);
    assert_input_error(&["check", &p.display().to_string()], &["sea_states"]);
    let mut v = band_study(20);
    v["objective"]["per"] = json!("displaced_volume");
    v["pareto"] = json!({"against": "displaced_volume"});
    let p = write_study("dopt-err-pareto", &v);
    assert_input_error(
        &["check", &p.display().to_string()],
        &["objective.per", "leave \"per\" out"],
    );
}

/// A Pareto front: every point admissible, none dominated by another
/// evaluated design, costs increasing and measures increasing along it.
#[test]
fn prop_pareto_front_is_non_dominated_and_admissible() {
    let v = json!({
        "schema_version": 1, "name": "dopt-pareto", "kind": "design_optimisation",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.5, 0.8]},
        "variables": [
            {"name": "buoy.radius_m", "min": 3.5, "max": 7.0},
            {"name": "buoy.offset_angle_deg", "min": 0.0, "max": 90.0}
        ],
        "objective": {"maximise": "band_mean_power"},
        "pareto": {"against": "displaced_volume", "points": 3},
        "search": {"samples": 6, "evaluations": 20}
    });
    let p = write_study("dopt-pareto", &v);
    let (records, summary) = run_and_load(&p, &p.parent().unwrap().join("out"));
    let front = summary["pareto_front"].as_array().unwrap();
    assert!(front.len() >= 2, "{front:?}");
    let point = |r: &Value| {
        (
            r["cost"].as_f64().unwrap(),
            r["scored"]["mean_power_w"].as_f64().unwrap(),
        )
    };
    for w in front.windows(2) {
        let (a, b) = (point(&w[0]), point(&w[1]));
        assert!(b.0 > a.0 && b.1 > a.1, "{a:?} then {b:?}");
    }
    for f in front {
        assert_eq!(f["scored"]["admissible"], Value::Bool(true));
        let (c, m) = point(f);
        for r in &records {
            let e = &r["evaluated"];
            if e["scored"]["admissible"] != Value::Bool(true) || e["origin"] == "reference" {
                continue;
            }
            let (rc, rm) = (
                e["cost"].as_f64().unwrap(),
                e["scored"]["mean_power_w"].as_f64().unwrap(),
            );
            assert!(
                !(rc <= c && rm >= m && (rc < c || rm > m)),
                "({rc}, {rm}) dominates ({c}, {m})"
            );
        }
    }
}

/// The component frequencies of the small site below (rad/s).
const SITE_FREQUENCIES: [f64; 12] = [
    0.3, 0.38, 0.46, 0.54, 0.62, 0.7, 0.8, 0.92, 1.05, 1.25, 1.5, 2.0,
];

/// Every reported design of a site optimisation (the best and each point
/// of its front) is admissible when checked independently: `spamd
/// evaluate` at each sea state's own setting, on the same bins
/// (`--bins-at`), finds every limit met and reproduces the record's power
/// and worst limit ratio (1e-9 relative: the same arithmetic from the
/// same inputs, through JSON text).
#[test]
fn xval_evaluate_confirms_reported_site_designs_are_admissible() {
    let (hs, tp) = ([1.0, 2.5], [7.0, 10.0, 13.0]);
    let v = json!({
        "schema_version": 1, "name": "dopt-site-check", "kind": "design_optimisation",
        "buoys": [{"preset": "spamd"}],
        "limits": {"max_stroke_m": 2.0},
        "frequencies": {"list": SITE_FREQUENCIES},
        "variables": [
            {"name": "buoy.radius_m", "min": 3.5, "max": 7.0},
            {"name": "buoy.submergence_m", "min": 2.0, "max": 8.0}
        ],
        "objective": {"maximise": "annual_energy"},
        "pareto": {"against": "displaced_volume", "points": 3},
        "search": {"samples": 5, "evaluations": 12},
        "sea_states": {
            "spectrum": "jonswap", "gamma": 3.3, "period": "peak",
            "hs_m": {"list": hs}, "periods_s": {"list": tp},
            "occurrence": {"unit": "hours_per_year", "table": [[1200, 2200, 1000], [900, 2100, 1366]]},
            "rated_power_w": 400000,
            "quadrature": {"kind": "study_frequencies"}
        }
    });
    let p = write_study("dopt-site-check", &v);
    let dir = p.parent().unwrap().to_path_buf();
    let (_, summary) = run_and_load(&p, &dir.join("out"));
    let bins = SITE_FREQUENCIES.map(|w| w.to_string()).join(",");
    let mut reported = vec![summary["best"].clone()];
    reported.extend(summary["pareto_front"].as_array().unwrap().iter().cloned());
    assert!(reported.len() >= 3, "{reported:?}");
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    for (k, design) in reported.iter().enumerate() {
        let r = design["design"]["buoy.radius_m"].as_f64().unwrap();
        let buoy = json!({
            "preset": "spamd", "radius_m": r,
            "submergence_m": design["design"]["buoy.submergence_m"],
            // The offset radius follows the hull at Table 1's fraction.
            "offset": {"polar": {"radius_m": 4.5 / 5.0 * r, "angle_deg": 30.0}}
        });
        let buoy_file = dir.join(format!("buoy-{k}.json"));
        write_json(&buoy_file, &buoy);
        let settings = design["scored"]["settings"].as_array().unwrap();
        assert_eq!(settings.len(), 6);
        for s in settings {
            let cell = s["sea_state"].as_u64().unwrap() as usize;
            let num = |f: &str| s[f].as_f64().unwrap().to_string();
            let o = spamd_json(&[
                "evaluate",
                "--buoy-file",
                &buoy_file.display().to_string(),
                "--spectrum",
                "jonswap",
                "--hs",
                &hs[cell / 3].to_string(),
                "--tp",
                &tp[cell % 3].to_string(),
                "--pto-stiffness",
                &num("pto_stiffness_n_m"),
                "--pto-damping",
                &num("pto_damping_n_s_m"),
                "--tether-length",
                &num("tether_length_m"),
                "--max-stroke",
                "2",
                "--bins-at",
                &bins,
                "--json",
            ]);
            assert_eq!(
                o["admissible"],
                Value::Bool(true),
                "design {k}, cell {cell}: {o}"
            );
            let worst = o["limit_checks"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c["ratio"].as_f64().unwrap())
                .fold(0.0, f64::max);
            assert!(
                close(
                    o["power_w"].as_f64().unwrap(),
                    s["power_w"].as_f64().unwrap()
                ),
                "design {k}, cell {cell}: {} vs {}",
                o["power_w"],
                s["power_w"]
            );
            assert!(
                close(worst, s["worst_limit_ratio"].as_f64().unwrap()),
                "design {k}, cell {cell}: {worst} vs {}",
                s["worst_limit_ratio"]
            );
        }
    }
}
