//! The parser never panics: arbitrary bytes, arbitrary JSON, and valid
//! studies with random leaves replaced all give `Ok` or a located `Err`.

use proptest::prelude::*;
use serde_json::{json, Value};

use super::parse_study;
use crate::error::StudyError;

const VALID: &str = r#"{
  "schema_version": 1,
  "name": "t",
  "kind": "evaluate",
  "buoys": [{"preset": "spamd"}, {"preset": "generic", "radius_m": 5.0}],
  "frequencies": {"range": {"from": 0.4, "to": 0.6, "count": 3}},
  "wave": {"amplitude_m": 0.1, "drag": "lorentz"},
  "hydro": {"source": "paper_panel"},
  "optimiser": {"tether_min_m": 5.0},
  "designs": [{"pto_stiffness_n_m": 3e5, "pto_damping_n_s_m": 1e5, "tether_length_m": 17.0}]
}"#;

fn arb_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<f64>()
            .prop_map(|f| serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number)),
        any::<i64>().prop_map(Value::from),
        "[a-z_]{0,12}".prop_map(Value::from),
        prop_oneof![
            Just("spamd"),
            Just("evaluate"),
            Just("inf"),
            Just("multipole"),
            Just("range")
        ]
        .prop_map(Value::from),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..5).prop_map(Value::Array),
            prop::collection::btree_map(
                prop_oneof![
                    "[a-z_]{1,10}".boxed(),
                    prop::sample::select(vec![
                        "schema_version",
                        "name",
                        "kind",
                        "buoys",
                        "frequencies",
                        "list",
                        "range",
                        "from",
                        "to",
                        "count",
                        "designs",
                        "radius_m",
                        "offset",
                        "polar",
                        "body",
                        "wave",
                        "parameters",
                        "values",
                    ])
                    .prop_map(String::from)
                    .boxed(),
                ],
                inner,
                0..6
            )
            .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

/// Replaces the leaf at a pseudo-random position of `v` with `leaf`.
fn replace_leaf(v: &mut Value, mut pick: usize, leaf: &Value) {
    match v {
        Value::Object(m) if !m.is_empty() => {
            let n = m.len();
            let key = m.keys().nth(pick % n).unwrap().clone();
            pick /= n;
            if pick.is_multiple_of(3) {
                m[&key] = leaf.clone();
            } else {
                replace_leaf(&mut m[&key], pick, leaf);
            }
        }
        Value::Array(a) if !a.is_empty() => {
            let n = a.len();
            let i = pick % n;
            replace_leaf(&mut a[i], pick / n, leaf);
        }
        other => *other = leaf.clone(),
    }
}

fn check(text: &str) {
    match parse_study(text, "t.json") {
        Ok(study) => {
            assert!(
                !study.common.variants.is_empty() && !study.common.frequencies_rad_s.is_empty()
            );
        }
        Err(e) => {
            for one in e.errors() {
                assert!(
                    matches!(one, StudyError::Parse { .. } | StudyError::Invalid { .. }),
                    "unexpected error kind: {one}"
                );
            }
            assert!(!e.errors().is_empty());
        }
    }
}

#[test]
fn the_valid_fixture_parses() {
    let s = parse_study(VALID, "t.json").unwrap();
    assert_eq!(s.common.variants.len(), 2);
    assert_eq!(s.common.frequencies_rad_s.len(), 3);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn prop_arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn prop_arbitrary_json_never_panics(v in arb_json()) {
        check(&v.to_string());
    }

    #[test]
    fn prop_mutated_valid_study_never_panics(pick in any::<usize>(), leaf in arb_json()) {
        let mut v: Value = serde_json::from_str(VALID).unwrap();
        replace_leaf(&mut v, pick, &leaf);
        check(&serde_json::to_string_pretty(&v).unwrap());
    }
}

#[test]
fn extreme_numbers_are_rejected_not_panicking() {
    for (path, value) in [
        ("/frequencies/range/count", json!(u64::MAX)),
        ("/frequencies/range/to", json!(1e308)),
        ("/buoys/1/radius_m", json!(1e-320)),
        ("/designs/0/tether_length_m", json!(-0.0)),
    ] {
        let mut v: Value = serde_json::from_str(VALID).unwrap();
        *v.pointer_mut(path).unwrap() = value;
        check(&v.to_string());
    }
}

#[test]
fn common_keys_match_the_common_file() {
    // The keys the parser treats as common are exactly the fields of
    // `CommonFile` (from its schema), so a kind can never shadow one.
    let schema = serde_json::to_value(schemars::schema_for!(crate::file::CommonFile)).unwrap();
    let mut fields: Vec<String> = schema["properties"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    let mut keys: Vec<String> = crate::file::COMMON_KEYS
        .iter()
        .map(|k| k.to_string())
        .collect();
    fields.sort();
    keys.sort();
    assert_eq!(fields, keys);
}

#[test]
fn every_kind_is_listed_and_named() {
    // Eight kinds, design optimisation the latest; each named once.
    let all = crate::kinds::StudyKind::all();
    assert_eq!(all.len(), 8);
    let mut names: Vec<String> = all.iter().map(|k| k.wire_name()).collect();
    for k in &all {
        assert!(!k.wire_name().is_empty() && !k.title().is_empty());
    }
    names.sort();
    names.dedup();
    assert_eq!(names.len(), all.len(), "{names:?}");
}

#[test]
fn text_after_the_study_is_refused() {
    let text = format!("{VALID} xyz");
    match parse_study(&text, "t.json") {
        Err(StudyError::Parse { message, .. }) => {
            assert!(message.contains("trailing"), "{message}")
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn an_unknown_field_of_a_kind_is_located_and_named() {
    let text = VALID.replace("\"designs\"", "\"design_list\"");
    match parse_study(&text, "t.json") {
        Err(StudyError::Parse { message, line, .. }) => {
            assert!(
                message.contains("design_list") && message.contains("evaluate"),
                "{message}"
            );
            assert!(line > 1, "line {line}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}
