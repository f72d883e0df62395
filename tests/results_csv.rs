//! The layout of `results.csv` (docs/OUTPUTS.md section 1.1): columns in
//! the plan's order, one row for a design and one for its generic
//! counterpart, every cell the value of `results.jsonl`, and the design
//! descriptors in every record.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::support::{run_and_load, write_json};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-it-{}-csv-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

/// A design sweep of 2 x 2 designs (those of r = 3 m infeasible: the
/// offset mass, 4.5 m from the centre, lies outside the hull) at two
/// frequencies, compared with the generic counterparts.
fn frequency_grid() -> Value {
    json!({
        "schema_version": 1, "name": "csv-frequency", "kind": "design_sweep",
        "buoys": [{"preset": "spamd"}],
        "frequencies": {"list": [0.5, 0.8]},
        "parameters": [
            {"name": "buoy.radius_m", "values": {"list": [3.0, 5.0]}},
            {"name": "buoy.offset_angle_deg", "values": {"list": [0.0, 30.0]}}
        ]
    })
}

/// The same designs scored at two sea states.
fn sea_grid() -> Value {
    let mut v = frequency_grid();
    v["name"] = "csv-sea".into();
    v["objective"] = "annual_energy".into();
    v["frequencies"] = json!({"range": {"from": 0.3, "to": 1.5, "count": 8}});
    v["sea_states"] = json!({
        "spectrum": "jonswap", "hs_m": {"list": [2.0]}, "periods_s": {"list": [8.0, 11.0]},
        "occurrence": {"unit": "probability", "table": [[0.5, 0.5]]},
        "quadrature": {"kind": "study_frequencies"}
    });
    v
}

/// Runs `study` and returns its records and the CSV's header and rows.
fn run(name: &str, study: &Value) -> (Vec<Value>, Vec<String>, Vec<Vec<String>>) {
    let dir = tmp(name);
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join("study.json");
    write_json(&path, study);
    let out = dir.join("out");
    let (records, _) = run_and_load(&path, &out);
    let (header, rows) = read_csv(&out.join("results.csv"));
    let _ = fs::remove_dir_all(&dir);
    (records, header, rows)
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    // Not flexible: a row of another length than the header is an error.
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// The CSV cells of a JSON value by the flattening rules of OUTPUTS.md
/// 1.1, with `skip` top-level keys left out.
fn cells(v: &Value, skip: &[&str]) -> BTreeMap<String, String> {
    fn walk(path: &str, v: &Value, out: &mut BTreeMap<String, String>) {
        let name = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match v {
            Value::Object(m) => m.iter().for_each(|(k, x)| walk(&name(k), x, out)),
            Value::Array(a) if a.len() == 2 && a.iter().all(Value::is_number) => {
                walk(&name("re"), &a[0], out);
                walk(&name("im"), &a[1], out);
            }
            Value::Array(a) if a.len() <= 16 => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| walk(&name(&i.to_string()), x, out)),
            Value::Array(_) => {}
            Value::String(s) => {
                out.insert(path.to_string(), s.clone());
            }
            Value::Null => {
                out.insert(path.to_string(), String::new());
            }
            other => {
                out.insert(path.to_string(), other.to_string());
            }
        }
    }
    let mut out = BTreeMap::new();
    if let Value::Object(m) = v {
        for (k, x) in m.iter().filter(|(k, _)| !skip.contains(&k.as_str())) {
            walk(k, x, &mut out);
        }
    }
    out
}

/// The non-empty cells of a CSV row by column.
fn row_cells(header: &[String], row: &[String]) -> BTreeMap<String, String> {
    header
        .iter()
        .zip(row)
        .filter(|(_, c)| !c.is_empty())
        .map(|(h, c)| (h.clone(), c.clone()))
        .collect()
}

/// Which group of the column plan a column is in.
fn group(column: &str, case_columns: &[&str]) -> u8 {
    match column {
        "case" | "role" | "variant" | "buoy" => 0,
        c if c.starts_with("parameters.") || c.starts_with("descriptors.") => 1,
        c if case_columns.contains(&c) => 2,
        "error" | "feasible" => 4,
        c if c.starts_with("infeasible.") => 4,
        _ => 3,
    }
}

/// The checks shared by both objectives (the module doc); `generic_skip`
/// names fields of a record's `generic` object its row leaves out.
fn check(
    records: &[Value],
    header: &[String],
    rows: &[Vec<String>],
    case_columns: &[&str],
    generic_skip: &[&str],
) {
    // Columns: identification first, then design, case, results, status.
    assert_eq!(&header[..4], ["case", "role", "variant", "buoy"]);
    let groups: Vec<u8> = header.iter().map(|c| group(c, case_columns)).collect();
    assert!(groups.windows(2).all(|w| w[0] <= w[1]), "{header:?}");
    assert!(header.iter().any(|c| c == "descriptors.mass_kg"));
    assert!(
        !header
            .iter()
            .any(|c| c.starts_with("generic") || c.contains(".generic")),
        "{header:?}"
    );
    assert_eq!(
        header.len(),
        header
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len()
    );
    // Rows: a design row per record, then a generic row if it compares.
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let mut rows = rows.iter().peekable();
    let mut generic_rows = 0;
    for r in records {
        assert!(r["descriptors"]["mass_kg"].as_f64().unwrap() > 0.0, "{r}");
        let design = rows.next().expect("a row per record");
        assert_eq!(design[col("role")], "design");
        assert_eq!(design[col("case")], r["case"].to_string());
        assert_eq!(
            row_cells(header, design),
            cells(r, &["generic", "generic_admissible"])
                .into_iter()
                .chain([("role".to_string(), "design".to_string())])
                .filter(|(_, c)| !c.is_empty())
                .collect::<BTreeMap<_, _>>(),
            "case {}",
            r["case"]
        );
        let Some(g) = r.get("generic") else {
            assert_ne!(
                rows.peek().map(|n| n[col("role")].as_str()),
                Some("generic")
            );
            continue;
        };
        generic_rows += 1;
        let generic = rows.next().expect("a generic row");
        assert_eq!(generic[col("role")], "generic");
        // The case columns agree with the design row's.
        for (i, c) in header.iter().enumerate() {
            if groups[i] <= 2 && c != "role" {
                assert_eq!(generic[i], design[i], "{c} of case {}", r["case"]);
            }
        }
        // The rest is the record's generic counterpart, nothing else.
        let mut expected: BTreeMap<String, String> = cells(r, &[])
            .into_iter()
            .filter(|(c, _)| !c.starts_with("generic.") && c != "generic_admissible")
            .filter(|(c, _)| groups[col(c.as_str())] <= 2)
            .collect();
        expected.insert("role".into(), "generic".into());
        expected.extend(cells(g, generic_skip));
        if let Some(a) = r.get("generic_admissible") {
            expected.insert("admissible".into(), a.to_string());
        }
        expected.retain(|_, c| !c.is_empty());
        assert_eq!(row_cells(header, generic), expected, "case {}", r["case"]);
        for ratio in ["q", "power_ratio_vs_generic"] {
            if let Some(i) = header.iter().position(|c| c == ratio) {
                assert_eq!(generic[i], "", "{ratio} of case {}", r["case"]);
            }
        }
    }
    assert!(rows.next().is_none(), "rows beyond the records");
    assert!(generic_rows > 0);
}

/// A design sweep by RCW: the frequency follows the design, the generic
/// rows are the records' `generic` objects, the infeasible design's rows
/// carry its descriptors and rule.
#[test]
fn prop_results_csv_rows_of_a_frequency_design_sweep_are_the_records() {
    let (records, header, rows) = run("frequency", &frequency_grid());
    check(&records, &header, &rows, &["omega_rad_s"], &[]);
    let after_design = header
        .iter()
        .position(|c| {
            !c.starts_with("parameters.")
                && !c.starts_with("descriptors.")
                && c != "case"
                && c != "role"
                && c != "variant"
                && c != "buoy"
        })
        .unwrap();
    assert_eq!(header[after_design], "omega_rad_s");
    assert_eq!(header.last().map(String::as_str), Some("infeasible.rule"));
}

/// A design sweep by annual energy: the sea state's columns follow the
/// design, in both rows of a case.
#[test]
fn prop_results_csv_rows_of_an_annual_energy_sweep_are_the_records() {
    let (records, header, rows) = run("sea", &sea_grid());
    let case = [
        "sea_state",
        "row",
        "column",
        "hs_m",
        "period_s",
        "tp_s",
        "te_s",
        "peak_omega_rad_s",
        "occurrence_probability",
    ];
    check(&records, &header, &rows, &case, &[]);
    let first = header.iter().position(|c| c == "sea_state").unwrap();
    assert_eq!(&header[first..first + case.len()], case);
}

/// The descriptors of a record are the design's: V = 4/3 pi r^3, m =
/// delta rho V, F_pre = (1 - delta) rho V g, area 4 pi r^2 (delta = 0.5,
/// rho = 1025 kg/m^3, g = 9.81 m/s^2), the infeasible design's as well.
#[test]
fn analytic_record_descriptors_are_the_designs() {
    let (records, _, _) = run("descriptors", &frequency_grid());
    for r in &records {
        let radius = r["parameters"]["buoy.radius_m"].as_f64().unwrap();
        let d = &r["descriptors"];
        let volume = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        let close = |field: &str, expected: f64| {
            let got = d[field].as_f64().unwrap();
            assert!(
                (got - expected).abs() <= 1e-12 * expected.abs(),
                "{field}: {got} vs {expected} in {r}"
            );
        };
        close("radius_m", radius);
        close("displaced_volume_m3", volume);
        close("mass_kg", 0.5 * 1025.0 * volume);
        close("pretension_n", 0.5 * 1025.0 * volume * 9.81);
        close(
            "surface_area_m2",
            4.0 * std::f64::consts::PI * radius * radius,
        );
    }
    assert!(records
        .iter()
        .any(|r| r.get("feasible") == Some(&Value::Bool(false))));
}
