//! `studies/study.schema.json` fed to a standard JSON Schema validator
//! (the `jsonschema` crate): every shipped study meets it, and files with
//! the mistakes `spamd check` catches where a schema can are refused.
//! Also `spamd check` listing every error of a file and checking every file.

use std::fs;
use std::path::PathBuf;

use serde_json::{json, Value};

use crate::support::{example_studies, repo, spamd, write_json};

fn validator() -> jsonschema::Validator {
    let text = fs::read_to_string(repo().join("studies/study.schema.json")).unwrap();
    let schema: Value = serde_json::from_str(&text).unwrap();
    jsonschema::validator_for(&schema).expect("the schema is a valid JSON Schema")
}

fn shipped(rel: &str) -> Value {
    serde_json::from_str(&fs::read_to_string(repo().join(rel)).unwrap()).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("spamd-schema-{}-{name}", std::process::id()))
}

#[test]
fn prop_every_shipped_study_meets_the_schema() {
    let v = validator();
    let studies = example_studies();
    assert!(studies.len() > 10, "{studies:?}");
    for path in studies {
        let study: Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
        let errors: Vec<String> = v.iter_errors(&study).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", path.display());
    }
}

const EVALUATE: &str = "studies/examples/evaluate-grid.json";
const DESIGN_SWEEP: &str = "studies/examples/design-sweep.json";
const SEA_STATES: &str = "studies/examples/site-annual-energy.json";
const TIME_DOMAIN: &str = "studies/examples/time-domain-check.json";

/// A shipped study with one mistake.
fn with(rel: &str, edit: impl Fn(&mut Value)) -> Value {
    let mut v = shipped(rel);
    edit(&mut v);
    v
}

#[test]
fn regress_schema_refuses_what_check_refuses() {
    let v = validator();
    for base in [EVALUATE, DESIGN_SWEEP, SEA_STATES, TIME_DOMAIN] {
        assert!(v.is_valid(&shipped(base)), "{base} should be valid");
    }
    let obj = |v: &mut Value| v.as_object_mut().unwrap().clone();
    let cases: Vec<(&str, Value)> = vec![
        (
            "misspelt parameter name",
            with(DESIGN_SWEEP, |v| {
                v["parameters"][0]["name"] = "buoy.weight_to_buoyance".into()
            }),
        ),
        (
            "sea_states study without its section",
            with(SEA_STATES, |v| {
                v.as_object_mut().unwrap().remove("sea_states");
            }),
        ),
        (
            "range count 0",
            with(DESIGN_SWEEP, |v| {
                v["frequencies"]["range"]["count"] = 0.into()
            }),
        ),
        (
            "negative radius",
            with(EVALUATE, |v| v["buoys"][0]["radius_m"] = (-5.0).into()),
        ),
        (
            "\"infinite\" water depth",
            with(EVALUATE, |v| {
                v["buoys"][0]["water_depth_m"] = "infinite".into()
            }),
        ),
        (
            "a section the kind does not take",
            with(EVALUATE, |v| {
                v["tether_lengths_m"] = json!({"list": [10.0, 20.0]})
            }),
        ),
        (
            "unknown top-level field",
            with(EVALUATE, |v| v["colour"] = "red".into()),
        ),
        (
            "negative frequency",
            with(EVALUATE, |v| v["frequencies"]["list"][1] = (-0.5).into()),
        ),
        (
            "zero wave amplitude",
            with(EVALUATE, |v| v["wave"] = json!({"amplitude_m": 0.0})),
        ),
        (
            "negative limit",
            with(EVALUATE, |v| v["limits"] = json!({"max_stroke_m": -1.0})),
        ),
        (
            "other schema version",
            with(EVALUATE, |v| v["schema_version"] = 2.into()),
        ),
        (
            "evaluate without designs",
            with(EVALUATE, |v| {
                v.as_object_mut().unwrap().remove("designs");
            }),
        ),
        (
            "frequencies missing where the kind needs them",
            with(EVALUATE, |v| {
                v.as_object_mut().unwrap().remove("frequencies");
            }),
        ),
        (
            "frequencies given to a converged sea-state quadrature",
            with(SEA_STATES, |v| {
                v["frequencies"] = json!({"list": [0.5, 1.0]})
            }),
        ),
        (
            "time_domain_check with both design and designs",
            with(TIME_DOMAIN, |v| {
                let mut o = obj(v);
                o.insert("design".into(), "optimum".into());
                o.insert(
                    "designs".into(),
                    json!([{"pto_stiffness_n_m": 1e5, "pto_damping_n_s_m": 1e5, "tether_length_m": 17.0}]),
                );
                *v = Value::Object(o);
            }),
        ),
        (
            "design_sweep annual_energy without sea_states",
            with(DESIGN_SWEEP, |v| v["objective"] = "annual_energy".into()),
        ),
        (
            "negative occurrence",
            with(SEA_STATES, |v| {
                v["sea_states"]["occurrence"]["table"][0][0] = (-1.0).into()
            }),
        ),
        ("no buoys", with(EVALUATE, |v| v["buoys"] = json!([]))),
        (
            "negative PTO damping",
            with(EVALUATE, |v| {
                v["designs"][0]["pto_damping_n_s_m"] = (-1.0).into()
            }),
        ),
    ];
    for (what, study) in cases {
        assert!(
            !v.is_valid(&study),
            "the schema accepts a study with {what}"
        );
    }
}

/// A design sweep with five independent semantic errors.
fn five_errors() -> Value {
    json!({
        "schema_version": 1,
        "name": "five-errors",
        "kind": "design_sweep",
        "buoys": [{"preset": "spamd"}, {"preset": "spamd", "name": "small", "radius_m": -5.0}],
        "frequencies": {"list": [0.4, -0.5, 0.6]},
        "limits": {"max_stroke_m": -1.0},
        "parameters": [
            {"name": "buoy.radus_m", "values": {"list": [4.0, 5.0]}},
            {"name": "buoy.weight_to_buoyancy",
             "values": {"range": {"from": 0.4, "to": 0.6, "count": 0}}}
        ]
    })
}

#[test]
fn regress_check_lists_every_semantic_error_of_a_file() {
    let path = tmp("five.json");
    write_json(&path, &five_errors());
    let shown = path.display().to_string();
    let out = spamd(&["check", &shown]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with(&format!("{shown}:")))
        .collect();
    assert_eq!(lines.len(), 5, "{stderr}");
    // In the order of the file, each with line:column, field, rule and value.
    let expected = [
        ("buoys[1].radius_m", "-5"),
        ("frequencies.list[1]", "-0.5"),
        ("limits.max_stroke_m", "-1"),
        ("parameters[0].name", "\"buoy.radus_m\""),
        ("parameters[1].values.range.count", "0"),
    ];
    for (line, (field, value)) in lines.iter().zip(expected) {
        let rest = line.strip_prefix(&format!("{shown}:")).unwrap();
        let mut parts = rest.splitn(3, ':');
        let l: usize = parts.next().unwrap().parse().unwrap();
        let c: usize = parts.next().unwrap().parse().unwrap();
        assert!(l > 0 && c > 0, "{line}");
        let rest = parts.next().unwrap();
        assert!(rest.starts_with(&format!(" {field}: ")), "{line}");
        assert!(rest.contains("must"), "{line}");
        assert!(rest.contains(&format!("got {value}")), "{line}");
    }
    assert!(stderr.contains("1 of 1 study files failed"), "{stderr}");
}

#[test]
fn regress_check_checks_every_file_given() {
    let bad = tmp("bad.json");
    write_json(
        &bad,
        &with(EVALUATE, |v| v["buoys"][0]["radius_m"] = (-5.0).into()),
    );
    let good = repo().join(EVALUATE).display().to_string();
    let bad = bad.display().to_string();
    let out = spamd(&["check", &bad, &good, &good]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stdout.matches(": ok (").count(), 2, "{stdout}");
    assert!(stderr.contains(&format!("{bad}:")), "{stderr}");
    assert!(stderr.contains("buoys[0].radius_m"), "{stderr}");
    assert!(stderr.contains("1 of 3 study files failed"), "{stderr}");
}
