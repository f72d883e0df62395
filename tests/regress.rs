//! Regression: every shipped study, run with the current binary, gives the
//! numbers a previous version gave. The golden files in
//! `tests/data/regress/<paper|examples>-<name>.json` were written by
//! `tests/data/regress/extract.py` from a baseline run (the commit is each
//! file's `baseline_commit`): per case (keyed by `case`) the powers, RCW, q,
//! regime, hydro coefficients, natural frequencies, capture-width and power
//! ratios (nested `generic` fields as `generic.<field>`), and per summary
//! variant (keyed by `variant`) the annual energies and band means.

use std::collections::BTreeMap;
use std::fs;
use std::path::PathBuf;

use serde_json::{Map, Value};

use crate::support::{repo, run_and_load};

/// Shipped studies without a golden file, and why.
const NOT_COVERED: &[(&str, &str)] = &[
    (
        "studies/examples/design-sweep-1000.json",
        "too slow for CI (18 s)",
    ),
    (
        "studies/examples/site-annual-energy-limits.json",
        "engineering limits are new (no previous version to compare with); \
         tests/seas.rs checks every design meets them",
    ),
    (
        "studies/examples/power-vs-heave-limit.json",
        "limits are new (no previous version to compare with)",
    ),
    (
        "studies/examples/design-optimisation-site.json",
        "design optimisation is new, and too slow for CI (about a minute); \
         tests/design_optimisation.rs checks the search on smaller studies",
    ),
    (
        "studies/examples/design-optimisation-pareto.json",
        "design optimisation is new, and too slow for CI (minutes); \
         tests/design_optimisation.rs checks a front on a smaller study",
    ),
];

/// The golden files hold the previous version's physics: unconstrained
/// linear theory (no limits) and sea states on bins at the study's
/// frequencies. Each study is run with those settings: `limits.admissibility`
/// false, and for studies with a `sea_states` section the `study_frequencies`
/// quadrature with the frequencies (and occurrence table) the shipped file
/// had when the golden file was written, where it has changed since.
fn previous_settings(study: &str, mut v: Value) -> Value {
    v["limits"] = serde_json::json!({"admissibility": false});
    if v.get("sea_states").is_some() {
        v["sea_states"]["quadrature"] = serde_json::json!({"kind": "study_frequencies"});
        match study {
            "studies/examples/site-annual-energy.json" => {
                v["frequencies"] = serde_json::json!(
                    {"range": {"from": 0.25, "to": 2.0, "count": 36, "spacing": "geometric"}}
                );
                v["sea_states"]["occurrence"]["table"] = serde_json::json!([
                    [60, 120, 150, 100, 40, 10],
                    [150, 500, 800, 600, 250, 60],
                    [80, 450, 1100, 1000, 500, 120],
                    [10, 150, 600, 800, 500, 150],
                    [0, 20, 150, 350, 300, 110]
                ]);
            }
            "studies/examples/design-annual-energy.json" => {
                v["frequencies"] = serde_json::json!(
                    {"range": {"from": 0.3, "to": 2.0, "count": 24, "spacing": "geometric"}}
                );
            }
            _ => {}
        }
    }
    v
}

/// Tolerance rule: numbers `old` (golden) and `new` agree when
///     |old - new| <= max(1e-9 * max(|old|, |new|), 1e-12 * scale),
/// i.e. to 1e-9 relative, with an absolute floor of 1e-12 times the field's
/// scale for values that are ~0 (imaginary parts near zero, zero cross
/// powers). A field's scale is the largest |golden value| of that field
/// (over all its cases and components, e.g. both parts of an excitation)
/// in that study. Strings (`regime`) and nulls must match exactly, arrays
/// element by element with the same length.
const REL_TOL: f64 = 1e-9;
const ABS_FLOOR: f64 = 1e-12;

/// Looks up a key of the new run's output (a record, the summary, or one of
/// its variants); `a.b` steps into the nested object `a`. Every key is read
/// through this function so that a documented rename is mapped here, in one
/// place: add `(old, new)` to `RENAMED` and a key missing under its old name
/// is looked up under its new one. Renames planned: `status` ->
/// `drag_status` (evaluation/optimum records) and `status` ->
/// `simulation_status` (time-domain records); `status` is not a golden
/// field, so no mapping is needed for it. Record layout 3 calls the
/// sea-state RCW `rcw`, as every other record does (it was
/// `capture_width_ratio`, and its matrix `capture_width_ratio_matrix`).
fn lookup<'a>(record: &'a Value, key: &str) -> Option<&'a Value> {
    const RENAMED: &[(&str, &str)] = &[
        ("capture_width_ratio", "rcw"),
        ("capture_width_ratio_matrix", "rcw_matrix"),
    ];
    key.split('.').try_fold(record, |obj, seg| {
        obj.get(seg).or_else(|| {
            RENAMED
                .iter()
                .filter(|(old, _)| *old == seg)
                .find_map(|(_, new)| obj.get(*new))
        })
    })
}

/// Every `*.json` study under `studies/paper` and `studies/examples`, as a
/// repository-relative path.
fn shipped_studies() -> Vec<String> {
    let mut v = Vec::new();
    for group in ["paper", "examples"] {
        for entry in fs::read_dir(repo().join("studies").join(group)).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "json") {
                let file = p.file_name().unwrap().to_string_lossy().into_owned();
                v.push(format!("studies/{group}/{file}"));
            }
        }
    }
    v.sort();
    v
}

/// `studies/paper/x.json` -> `paper-x`, the golden file's stem.
fn golden_name(study: &str) -> String {
    let rel = study.strip_prefix("studies/").unwrap();
    rel.strip_suffix(".json").unwrap().replace('/', "-")
}

/// Removes the run folder when dropped, also when the test panics.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// The golden entries of `section` (`cases` or `summary`), by index.
fn golden_section<'a>(golden: &'a Value, section: &str) -> BTreeMap<u64, &'a Map<String, Value>> {
    golden[section]
        .as_object()
        .unwrap_or_else(|| panic!("golden file lacks {section:?}"))
        .iter()
        .map(|(k, v)| (k.parse().unwrap(), v.as_object().unwrap()))
        .collect()
}

/// Every number of `v` (itself, or the elements of an array).
fn numbers(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.push(n.as_f64().unwrap()),
        Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// The scale of each field: its largest |golden value| over the entries.
fn scales(entries: &BTreeMap<u64, &Map<String, Value>>) -> BTreeMap<String, f64> {
    let mut s = BTreeMap::new();
    for fields in entries.values() {
        for (key, v) in fields.iter() {
            let mut xs = Vec::new();
            numbers(v, &mut xs);
            let m = s.entry(key.clone()).or_insert(0.0_f64);
            *m = xs.iter().fold(*m, |a, x| a.max(x.abs()));
        }
    }
    s
}

fn close(field: &str, old: f64, new: f64, scale: f64) -> bool {
    old == new
        || (old - new).abs() <= (REL_TOL * old.abs().max(new.abs())).max(floor(field) * scale)
}

/// The absolute floor of a field, relative to its scale. A natural
/// frequency is the square root of an eigenvalue: a zero eigenvalue (a DOF
/// without a spring, K = 0) comes out as +-eps x scale^2 from rounding, so
/// its root is noise of order sqrt(eps) x scale = 1e-7 x scale; the current
/// version reports such a root as exactly 0 where the previous one printed
/// the noise (about -3e-8 rad/s) and flagged the design unstable.
fn floor(field: &str) -> f64 {
    if field.contains("natural_frequencies_rad_s") {
        1e-7
    } else {
        ABS_FLOOR
    }
}

/// Compares one golden value with the new one, pushing `(field, old, new)`
/// for each disagreement; returns how many numbers/strings were compared.
fn compare(
    field: &str,
    old: &Value,
    new: Option<&Value>,
    scale: f64,
    out: &mut Vec<(String, String, String)>,
) -> usize {
    let Some(new) = new else {
        out.push((field.into(), old.to_string(), "<missing>".into()));
        return 1;
    };
    match (old, new) {
        (Value::Number(a), Value::Number(b)) => {
            if !close(field, a.as_f64().unwrap(), b.as_f64().unwrap(), scale) {
                out.push((field.into(), a.to_string(), b.to_string()));
            }
            1
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => a
            .iter()
            .zip(b)
            .enumerate()
            .map(|(i, (x, y))| compare(&format!("{field}[{i}]"), x, Some(y), scale, out))
            .sum(),
        _ => {
            if old != new {
                out.push((field.into(), old.to_string(), new.to_string()));
            }
            1
        }
    }
}

/// One disagreement: where (`case 3`), field, golden value, new value.
type Diff = (String, String, String, String);

fn diff(at: &str, field: &str, old: &str, new: &str) -> Diff {
    (at.into(), field.into(), old.into(), new.into())
}

/// Compares the golden entries of one section with the new run's, keyed by
/// index. Returns the values compared.
fn compare_section(
    what: &str,
    golden: &BTreeMap<u64, &Map<String, Value>>,
    new: &BTreeMap<u64, &Value>,
    out: &mut Vec<Diff>,
) -> usize {
    let scale = scales(golden);
    let mut compared = 0;
    for (i, fields) in golden {
        let at = format!("{what} {i}");
        let Some(record) = new.get(i) else {
            out.push(diff(&at, "-", "present", "<missing from the new run>"));
            continue;
        };
        let mut diffs = Vec::new();
        for (key, old) in fields.iter() {
            compared += compare(key, old, lookup(record, key), scale[key], &mut diffs);
        }
        out.extend(diffs.into_iter().map(|(f, o, n)| (at.clone(), f, o, n)));
    }
    for i in new.keys().filter(|i| !golden.contains_key(i)) {
        out.push(diff(
            &format!("{what} {i}"),
            "-",
            "<absent>",
            "present (extra)",
        ));
    }
    compared
}

/// Indexes `items` by their `key` field (through `lookup`); a duplicate or
/// missing index is reported.
fn by_index<'a>(
    items: impl Iterator<Item = &'a Value>,
    key: &str,
    out: &mut Vec<Diff>,
) -> BTreeMap<u64, &'a Value> {
    let mut m = BTreeMap::new();
    for (pos, item) in items.enumerate() {
        match lookup(item, key).and_then(Value::as_u64) {
            Some(i) if m.insert(i, item).is_some() => {
                out.push(diff(&format!("{key} {i}"), key, "unique", "duplicated"));
            }
            Some(_) => {}
            None => out.push(diff(&format!("entry #{pos}"), key, "an index", "<missing>")),
        }
    }
    m
}

#[test]
fn regress_shipped_studies_match_previous_version() {
    let data = repo().join("tests/data/regress");
    let mut mismatches: Vec<String> = Vec::new();
    let (mut studies, mut cases, mut values) = (0, 0, 0);

    let shipped = shipped_studies();
    let covered: Vec<&String> = shipped
        .iter()
        .filter(|s| !NOT_COVERED.iter().any(|(n, _)| n == s))
        .collect();
    // A golden file whose study is no longer shipped (renamed, removed).
    for entry in fs::read_dir(&data).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "json") {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            if !covered.iter().any(|s| golden_name(s) == stem) {
                mismatches.push(format!(
                    "{}: no shipped study for this golden file",
                    p.display()
                ));
            }
        }
    }

    for study in covered {
        let name = golden_name(study);
        let golden_path = data.join(format!("{name}.json"));
        let Ok(text) = fs::read_to_string(&golden_path) else {
            mismatches.push(format!(
                "{study}: no golden file {} (write one with tests/data/regress/extract.py, \
                 or list the study in NOT_COVERED)",
                golden_path.display()
            ));
            continue;
        };
        let golden: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(golden["study"], study.as_str(), "{}", golden_path.display());

        let out = TempDir(
            std::env::temp_dir().join(format!("spamd-regress-{}-{name}", std::process::id())),
        );
        let _ = fs::remove_dir_all(&out.0);
        let shipped: Value =
            serde_json::from_str(&fs::read_to_string(repo().join(study)).unwrap()).unwrap();
        let study_path =
            std::env::temp_dir().join(format!("spamd-regress-{}-{name}.json", std::process::id()));
        fs::write(&study_path, previous_settings(study, shipped).to_string()).unwrap();
        let run = std::panic::catch_unwind(|| run_and_load(&study_path, &out.0));
        let _ = fs::remove_file(&study_path);
        drop(out);
        let (records, summary) = match run {
            Ok(r) => r,
            Err(e) => {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                mismatches.push(format!("{study}: spamd run failed: {msg}"));
                continue;
            }
        };

        let mut diffs = Vec::new();
        let new_cases = by_index(records.iter(), "case", &mut diffs);
        let golden_cases = golden_section(&golden, "cases");
        values += compare_section("case", &golden_cases, &new_cases, &mut diffs);
        let new_variants = by_index(
            lookup(&summary, "variants")
                .and_then(Value::as_array)
                .into_iter()
                .flatten(),
            "variant",
            &mut diffs,
        );
        let golden_variants = golden_section(&golden, "summary");
        // Summary variants with no golden field (e.g. hydro) are not compared;
        // an extra variant shows up as extra cases.
        let new_variants = new_variants
            .into_iter()
            .filter(|(i, _)| golden_variants.contains_key(i))
            .collect();
        values += compare_section(
            "summary variant",
            &golden_variants,
            &new_variants,
            &mut diffs,
        );

        studies += 1;
        cases += golden_cases.len();
        mismatches.extend(
            diffs.into_iter().map(|(at, field, old, new)| {
                format!("{study}  {at}  {field}: old {old}, new {new}")
            }),
        );
    }

    println!("regress: {studies} studies, {cases} cases, {values} values compared");
    assert!(
        mismatches.is_empty(),
        "{} mismatch(es) with the previous version's output \
         ({studies} studies, {cases} cases, {values} values compared):\n{}",
        mismatches.len(),
        mismatches.join("\n")
    );
}

#[test]
fn regress_tolerance_rule() {
    // 1e-9 relative ...
    assert!(close("power_w", 1000.0, 1000.0 * (1.0 + 0.9e-9), 1000.0));
    assert!(!close("power_w", 1000.0, 1000.0 * (1.0 + 2e-9), 1000.0));
    // ... with an absolute floor of 1e-12 x the field's scale near zero.
    assert!(close("power_w", 0.0, 0.5e-9, 1000.0));
    assert!(!close("power_w", 0.0, 2e-9, 1000.0));
    assert!(close("power_w", -0.0, 0.0, 0.0));
    // A natural frequency within sqrt(eps) of zero is rounding of a zero
    // eigenvalue; anything larger is not.
    assert!(close("natural_frequencies_rad_s", -3e-8, 0.0, 2.0));
    assert!(!close("natural_frequencies_rad_s", -3e-6, 0.0, 2.0));
    // A golden field absent from the new record is a mismatch, not skipped.
    let mut out = Vec::new();
    let rec = serde_json::json!({"generic": {"power_w": 1.0}});
    assert_eq!(
        compare(
            "generic.rcw",
            &1.0.into(),
            lookup(&rec, "generic.rcw"),
            1.0,
            &mut out
        ),
        1
    );
    assert_eq!(out.len(), 1);
    assert_eq!(lookup(&rec, "generic.power_w"), Some(&Value::from(1.0)));
}

/// The paper's studies run with the shipped files, physical admissibility
/// on by default: every optimum the paper reports is admissible (the hull
/// stays under the surface and off the bed, the tether taut at 0.1 m
/// waves), so the headline of every record is the unconstrained optimum
/// and the regression above (run without limits) covers the paper's
/// numbers as shipped.
#[test]
fn regress_paper_optima_admissible_under_default_limits() {
    let mut checked = 0;
    for study in shipped_studies()
        .iter()
        .filter(|s| s.starts_with("studies/paper/"))
    {
        let name = golden_name(study);
        let out = TempDir(
            std::env::temp_dir().join(format!("spamd-admissible-{}-{name}", std::process::id())),
        );
        let (records, _) = run_and_load(&repo().join(study), &out.0);
        for r in &records {
            // Hydro records hold no design.
            let Some(admissible) = r.get("admissible") else {
                continue;
            };
            assert_eq!(admissible, &Value::Bool(true), "{study}: {r}");
            if let Some(h) = r.get("headline") {
                assert_eq!(h, "unconstrained", "{study}: {r}");
            }
            if let Some(g) = r.get("generic_admissible") {
                assert_eq!(g, &Value::Bool(true), "{study} generic: {r}");
            }
            checked += 1;
        }
    }
    println!("paper: {checked} optima admissible under the default limits");
    assert!(checked > 500, "{checked}");
}
