//! `sea_states` studies through the real binary: the example site runs and
//! reports annual energy for the SPAMD and its generic buoy; bad sea-state
//! input is a located error with exit code 2.

use std::fs;
use std::path::PathBuf;
use std::time::Instant;

use crate::support::{assert_input_error, repo, run_and_load, spamd, write_json};

const EXAMPLE: &str = "studies/examples/site-annual-energy.json";

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-seas-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn example() -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(repo().join(EXAMPLE)).unwrap()).unwrap()
}

#[test]
fn example_site_checks_and_runs_with_annual_energy() {
    let path = repo().join(EXAMPLE).display().to_string();
    let out = spamd(&["check", &path]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("sea states") && stdout.contains("30 cases"),
        "{stdout}"
    );

    let dir = tmp("example");
    let t0 = Instant::now();
    let out = spamd(&["run", &path, "--out", &dir.display().to_string(), "--quiet"]);
    let elapsed = t0.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("site-annual-energy run: {elapsed:.2} s");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["errors"], 0);
    assert_eq!(summary["case_count"], 30);
    let v = &summary["variants"][0];
    assert_eq!(v["not_converged"], 0);
    let e = v["annual"]["annual_energy_mwh"].as_f64().unwrap();
    let g = v["generic"]["annual"]["annual_energy_mwh"]
        .as_f64()
        .unwrap();
    let cf = v["annual"]["capacity_factor"].as_f64().unwrap();
    eprintln!(
        "annual energy: SPAMD {e:.1} MWh/yr (CF {cf:.3}), generic {g:.1} MWh/yr (CF {:.3})",
        v["generic"]["annual"]["capacity_factor"].as_f64().unwrap()
    );
    assert!(e > g && g > 0.0, "{e} vs {g}");
    assert!(cf > 0.0 && cf <= 1.0);
    // Capped power never exceeds the rating, and the power matrix is 5 x 6.
    let m = v["power_matrix_w"].as_array().unwrap();
    assert_eq!(m.len(), 5);
    assert!(m.iter().all(|r| r.as_array().unwrap().len() == 6));
    for line in fs::read_to_string(dir.join("results.jsonl"))
        .unwrap()
        .lines()
    {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(r["capped_power_w"].as_f64().unwrap() <= 400_000.0);
        assert!(r["power_w"].as_f64().unwrap() > 0.0);
        assert!(r["generic"]["power_w"].as_f64().unwrap() > 0.0);
        assert_eq!(r["drag_status"], "converged");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn small_sea_state_study_without_drag_scales_with_hs_squared() {
    let mut v = example();
    v["name"] = "seas-scaling".into();
    // Linear theory: without limits and drag every statistic scales with Hs^2.
    v["limits"] = serde_json::json!({"admissibility": false});
    v["compare_generic"] = false.into();
    let s = &mut v["sea_states"];
    s["hs_m"] = serde_json::json!({"list": [1.0, 3.0]});
    s["periods_s"] = serde_json::json!({"list": [9.0]});
    s["drag"] = "off".into();
    s["occurrence"] = serde_json::json!({"unit": "percent", "table": [[40.0], [60.0]]});
    let p = tmp("scaling.json");
    write_json(&p, &v);
    let dir = tmp("scaling-out");
    assert!(spamd(&["check", &p.display().to_string()]).status.success());
    let out = spamd(&[
        "run",
        &p.display().to_string(),
        "--out",
        &dir.display().to_string(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = fs::read_to_string(dir.join("results.jsonl")).unwrap();
    let recs: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let p1 = recs[0]["power_w"].as_f64().unwrap();
    let p3 = recs[1]["power_w"].as_f64().unwrap();
    let rel = (p3 / (9.0 * p1) - 1.0).abs();
    eprintln!("study power matrix Hs^2 scaling residual {rel:.2e}");
    assert!(rel < 1e-9, "{rel}");
    let _ = fs::remove_dir_all(&dir);
    let _ = fs::remove_file(&p);
}

fn bad(name: &str, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let mut v = example();
    edit(&mut v);
    let p = tmp(&format!("{name}.json"));
    write_json(&p, &v);
    p
}

#[test]
fn bad_sea_state_studies_are_located_input_errors() {
    let cases: Vec<(PathBuf, Vec<&str>)> = vec![
        (
            bad("hs-zero", |v| {
                v["sea_states"]["hs_m"]["list"][1] = 0.0.into()
            }),
            vec!["sea_states.hs_m.list[1]", "> 0", "got 0"],
        ),
        (
            bad("tp-negative", |v| {
                v["sea_states"]["periods_s"]["list"][0] = (-6.0).into()
            }),
            vec!["sea_states.periods_s.list[0]", "> 0"],
        ),
        (
            bad("occurrence-zero", |v| {
                let rows = v["sea_states"]["occurrence"]["table"]
                    .as_array_mut()
                    .unwrap();
                for r in rows {
                    for x in r.as_array_mut().unwrap() {
                        *x = 0.0.into();
                    }
                }
            }),
            vec!["sea_states.occurrence.table", "sum to > 0"],
        ),
        (
            bad("occurrence-negative", |v| {
                v["sea_states"]["occurrence"]["table"][2][3] = (-5.0).into()
            }),
            vec!["sea_states.occurrence.table[2][3]", ">= 0"],
        ),
        (
            bad("occurrence-shape", |v| {
                v["sea_states"]["occurrence"]["table"][4] = serde_json::json!([1.0, 2.0]);
            }),
            vec!["sea_states.occurrence.table[4]", "one column per period"],
        ),
        (
            bad("gamma", |v| v["sea_states"]["gamma"] = 0.5.into()),
            vec!["sea_states.gamma", "[1, 1e4]"],
        ),
        (
            bad("rated", |v| {
                v["sea_states"]["rated_power_w"] = (-1.0).into()
            }),
            vec!["sea_states.rated_power_w", "> 0"],
        ),
        (
            bad("missing", |v| {
                v.as_object_mut().unwrap().remove("sea_states");
            }),
            vec!["needs a sea_states section"],
        ),
        (
            bad("wrong-kind", |v| v["kind"] = "frequency_sweep".into()),
            vec![
                "sea_states",
                "only a design_sweep, sea_states or design_optimisation study takes it",
            ],
        ),
        (
            bad("one-frequency", |v| {
                v["frequencies"] = serde_json::json!({"list": [0.6]});
                v["sea_states"]["quadrature"] = serde_json::json!({"kind": "study_frequencies"});
            }),
            vec!["frequencies", ">= 2 strictly increasing"],
        ),
        (
            bad("no-variance", |v| {
                v["frequencies"] = serde_json::json!({"list": [5.0, 6.0]});
                v["sea_states"]["quadrature"] = serde_json::json!({"kind": "study_frequencies"});
            }),
            vec!["sea_states.periods_s", "of the variance of sea state"],
        ),
        (
            bad("underflow", |v| {
                v["frequencies"] = serde_json::json!({"list": [0.01, 0.02]});
                v["sea_states"]["quadrature"] = serde_json::json!({"kind": "study_frequencies"});
            }),
            vec!["sea_states.periods_s", "cannot be discretised"],
        ),
        (
            // A converged quadrature picks its own components: a frequency
            // list would be silently ignored.
            bad("unused-frequencies", |v| {
                v["frequencies"] = serde_json::json!({"list": [0.5, 0.6]})
            }),
            vec!["frequencies", "is not used here", "study_frequencies"],
        ),
        (
            bad("quadrature-tol", |v| {
                v["sea_states"]["quadrature"] =
                    serde_json::json!({"kind": "converged", "rel_tol": 0.5})
            }),
            vec!["sea_states.quadrature.rel_tol", "[1e-6, 0.1]"],
        ),
        (
            bad("normalise-converged", |v| {
                v["sea_states"]["normalise_variance"] = true.into()
            }),
            vec!["sea_states.normalise_variance", "converged quadrature"],
        ),
        (
            bad(
                "margin-without-admissibility",
                |v| {
                    v["limits"] =
                        serde_json::json!({"admissibility": false, "surface_margin_m": 0.5})
                },
            ),
            vec!["limits.surface_margin_m", "admissibility"],
        ),
        (
            bad("margin-too-large", |v| {
                v["limits"] = serde_json::json!({"surface_margin_m": 3.0})
            }),
            vec!["limits.surface_margin_m", "[0, the submergence d"],
        ),
    ];
    for (path, needles) in cases {
        let p = path.display().to_string();
        assert_input_error(&["check", &p], &needles);
        let out = tmp("never");
        assert_input_error(&["run", &p, "--out", &out.display().to_string()], &needles);
        assert!(!out.exists(), "a bad study wrote {}", out.display());
        let stderr = String::from_utf8_lossy(&spamd(&["check", &p]).stderr).into_owned();
        assert!(!stderr.contains(":0:0:"), "not located: {stderr}");
        let _ = fs::remove_file(&path);
    }
}

#[test]
fn occurrence_table_off_a_year_is_reported() {
    // 9230 hours in a table of hours per year: normalised, with a warning.
    let p = bad("occurrence-off-year", |v| {
        let t = &mut v["sea_states"]["occurrence"]["table"];
        t[2][2] = (1045.0 + 464.0).into();
    });
    let out = spamd(&["check", &p.display().to_string()]);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: sea_states.occurrence")
            && stderr.contains("sums to 9230")
            && stderr.contains("normalised by its sum"),
        "{stderr}"
    );
    // The shipped site sums to a year: no warning.
    let path = repo().join(EXAMPLE).display().to_string();
    let out = spamd(&["check", &path]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    let _ = fs::remove_file(&p);
}

#[test]
fn design_sweep_ranked_by_annual_energy() {
    let path = repo()
        .join("studies/examples/design-annual-energy.json")
        .display()
        .to_string();
    let dir = tmp("design");
    let out = spamd(&["run", &path, "--out", &dir.display().to_string(), "--quiet"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["errors"], 0);
    assert_eq!(summary["case_count"], 3 * 6);
    let ranked = summary["ranked_by_annual_energy"].as_array().unwrap();
    assert_eq!(ranked.len(), 3);
    let e: Vec<f64> = ranked
        .iter()
        .map(|r| r["annual_energy_mwh"].as_f64().unwrap())
        .collect();
    assert!(e[0] >= e[1] && e[1] >= e[2] && e[2] > 0.0, "{e:?}");
    eprintln!(
        "annual energy by offset angle: {:?}",
        ranked
            .iter()
            .map(|r| (
                r["parameters"]["buoy.offset_angle_deg"].clone(),
                r["annual_energy_mwh"].clone()
            ))
            .collect::<Vec<_>>()
    );
    let _ = fs::remove_dir_all(&dir);
    // The objective belongs to design sweeps, and needs a scatter diagram.
    let p = bad("objective-kind", |v| {
        v["objective"] = "annual_energy".into()
    });
    assert_input_error(
        &["check", &p.display().to_string()],
        &["objective", "only a design_sweep"],
    );
    let p = tmp("objective-occurrence.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    v["sea_states"]
        .as_object_mut()
        .unwrap()
        .remove("occurrence");
    fs::write(&p, v.to_string()).unwrap();
    assert_input_error(
        &["check", &p.display().to_string()],
        &["sea_states", "needs sea_states.occurrence"],
    );
    v["objective"] = "rcw".into();
    fs::write(&p, v.to_string()).unwrap();
    assert_input_error(
        &["check", &p.display().to_string()],
        &["sea_states", "objective"],
    );
}

#[test]
fn xval_evaluate_spectrum_fixed_design_in_a_sea_state_study() {
    // The example site with one given design: every cell's mean power is
    // the converged integral `spamd evaluate --spectrum` gives for it.
    let mut v = example();
    v["name"] = "seas-given-design".into();
    v["compare_generic"] = false.into();
    v["sea_states"]["hs_m"] = serde_json::json!({"list": [2.0]});
    v["sea_states"]["periods_s"] = serde_json::json!({"list": [10.0]});
    v["sea_states"]["occurrence"] = serde_json::json!({"table": [[1.0]]});
    v["sea_states"]["drag"] = "off".into();
    v["fixed_design"] = serde_json::json!(
        {"pto_stiffness_n_m": 127197.0, "pto_damping_n_s_m": 75414.0, "tether_length_m": 17.594}
    );
    let p = tmp("given.json");
    write_json(&p, &v);
    let dir = tmp("given-out");
    let (records, _) = run_and_load(&p, &dir);
    let r = &records[0];
    assert_eq!(r["headline"], "given");
    let out = spamd(&[
        "evaluate",
        "--spectrum",
        "jonswap",
        "--hs",
        "2",
        "--tp",
        "10",
        "--gamma",
        "3.3",
        "--pto-stiffness",
        "127197",
        "--pto-damping",
        "75414",
        "--tether-length",
        "17.594",
        "--drag",
        "off",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let e: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (ps, pe) = (
        r["power_w"].as_f64().unwrap(),
        e["power_w"].as_f64().unwrap(),
    );
    assert!((ps / pe - 1.0).abs() < 1e-12, "{ps} {pe}");
    assert_eq!(r["admissible"], e["admissible"]);
    // The converged integral of this design: 35,380 W (a 200,000-point
    // midpoint sum, docs/SPEC.md 10.3), to the quadrature's 1e-3 target and
    // within 0.2 % whatever frequency list a study gives.
    assert!((pe / 35_380.2 - 1.0).abs() < 2e-3, "{pe}");
    assert!(e["quadrature_error_rel"].as_f64().unwrap() < 1e-3);
    let _ = fs::remove_dir_all(&dir);
    let _ = fs::remove_file(&p);
}
