//! Sea states from spectrum table files through the real binary: a table
//! of the Pierson-Moskowitz spectrum written here from its closed form
//! reproduces the parametric sea state (analytic_*), the example of
//! measured-style spectra runs and keeps its tables, and bad tables are
//! located input errors.

use std::fs;
use std::path::{Path, PathBuf};

use crate::support::{assert_input_error, repo, run_and_load, spamd, write_json};

const EXAMPLE: &str = "studies/examples/measured-spectra/measured-spectra.json";

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-spectra-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Pierson-Moskowitz (Bretschneider) in Hz and m^2/Hz from its closed form:
/// S(f) = 5/16 Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4).
fn pm_m2_hz(f_hz: f64, hs_m: f64, tp_s: f64) -> f64 {
    let fp = 1.0 / tp_s;
    5.0 / 16.0 * hs_m * hs_m * fp.powi(4) * f_hz.powi(-5) * (-1.25 * (fp / f_hz).powi(4)).exp()
}

/// A PM table every `step_hz` from 0.02 Hz to 1 Hz, written to `dir`.
fn write_pm_table(dir: &Path, hs_m: f64, tp_s: f64, step_hz: f64) -> PathBuf {
    let mut text = String::from("# Pierson-Moskowitz from its closed form\nf_hz,S_m2_hz\n");
    let n = ((1.0 - 0.02) / step_hz).round() as usize;
    for i in 0..=n {
        let f = 0.02 + step_hz * i as f64;
        text.push_str(&format!("{f:.6},{:.12e}\n", pm_m2_hz(f, hs_m, tp_s)));
    }
    let p = dir.join("pm.csv");
    fs::write(&p, text).unwrap();
    p
}

fn study(sea_states: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "schema_version": 1,
        "name": "spectrum-files-test",
        "kind": "sea_states",
        "buoys": [{"preset": "spamd"}],
        "compare_generic": false,
        "sea_states": sea_states,
    })
}

#[test]
fn analytic_pm_table_reproduces_the_parametric_sea_state() {
    let dir = tmp("pm");
    let (hs, tp) = (2.0, 10.0);
    // 0.001 Hz steps: linear interpolation's error of S is h^2 S'' / 8,
    // about 1e-4 of the variance near the peak; the tails outside
    // [0.02, 1] Hz hold 1.2e-4 of it (exp(-5/4 (fp / 1 Hz)^4) above).
    write_pm_table(&dir, hs, tp, 0.001);
    let quadrature = serde_json::json!({"kind": "converged", "rel_tol": 1e-5});
    let table = study(serde_json::json!({
        "spectrum_files": [{"file": "pm.csv", "frequency_unit": "hz", "density_unit": "m2_per_hz"}],
        "quadrature": quadrature,
    }));
    let parametric = study(serde_json::json!({
        "spectrum": "pierson_moskowitz",
        "hs_m": {"list": [hs]},
        "periods_s": {"list": [tp]},
        "quadrature": quadrature,
    }));
    let (a, b) = (dir.join("table.json"), dir.join("parametric.json"));
    write_json(&a, &table);
    write_json(&b, &parametric);
    let (ra, _) = run_and_load(&a, &dir.join("table-out"));
    let (rb, _) = run_and_load(&b, &dir.join("parametric-out"));
    let (t, p) = (&ra[0], &rb[0]);
    assert_eq!(t["spectrum"], "pm");
    let rel = |k: &str| (t[k].as_f64().unwrap() / p[k].as_f64().unwrap() - 1.0).abs();
    eprintln!(
        "PM table vs parametric: power {:.2e}, hs {:.2e}, te {:.2e}, tp {:.2e}, heave {:.2e}",
        rel("power_w"),
        rel("hs_m"),
        rel("te_s"),
        rel("tp_s"),
        rel("heave_significant_m")
    );
    // Hs from the table's variance: the tails' 1.2e-4 of m0 is 6e-5 of Hs.
    assert!(rel("hs_m") < 2e-4, "{}", rel("hs_m"));
    // The peak is the largest tabulated density: 0.1 Hz is a node.
    assert!(rel("tp_s") < 1e-9, "{}", rel("tp_s"));
    assert!(rel("te_s") < 5e-4, "{}", rel("te_s"));
    // Power scales with the variance near the device's band: the
    // tabulation's 2e-4 plus both quadratures' 1e-5 and the optimum's
    // flatness.
    assert!(rel("power_w") < 5e-4, "{}", rel("power_w"));
    assert!(rel("heave_significant_m") < 5e-4);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn example_measured_spectra_run_and_keep_their_tables() {
    let dir = tmp("example");
    let out = dir.join("out");
    let (records, summary) = run_and_load(&repo().join(EXAMPLE), &out);
    let names: Vec<&str> = records
        .iter()
        .map(|r| r["spectrum"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["swell", "wind-sea", "bimodal"]);
    // Hs = 4 sqrt(m0): 1.5 m per part, sqrt(2) x 1.5 m for both together.
    let hs: Vec<f64> = records
        .iter()
        .map(|r| r["hs_m"].as_f64().unwrap())
        .collect();
    assert!(
        (hs[0] - 1.5).abs() < 0.01 && (hs[1] - 1.5).abs() < 0.01,
        "{hs:?}"
    );
    assert!((hs[2] / (1.5 * 2f64.sqrt()) - 1.0).abs() < 0.01, "{hs:?}");
    // The bimodal sea's Tp is its swell's, its Te between the two parts'.
    let te: Vec<f64> = records
        .iter()
        .map(|r| r["te_s"].as_f64().unwrap())
        .collect();
    assert!(te[1] < te[2] && te[2] < te[0], "{te:?}");
    for r in &records {
        assert!(r["power_w"].as_f64().unwrap() > 0.0);
        assert!(r["generic"]["power_w"].as_f64().unwrap() > 0.0);
    }
    let v = &summary["variants"][0];
    assert_eq!(
        v["spectra"],
        serde_json::json!(["swell", "wind-sea", "bimodal"])
    );
    // The annual energy is the occurrence-weighted mean power.
    let weights = [3000.0, 2500.0, 3266.0];
    let mean_w: f64 = records
        .iter()
        .zip(weights)
        .map(|(r, w)| w * r["power_w"].as_f64().unwrap())
        .sum::<f64>()
        / weights.iter().sum::<f64>();
    let e = v["annual"]["annual_energy_mwh"].as_f64().unwrap();
    assert!(
        (e / (mean_w * 8766.0 / 1e6) - 1.0).abs() < 1e-9,
        "{e} vs {mean_w}"
    );
    for f in ["swell.csv", "wind-sea.csv", "swell-and-wind-sea.csv"] {
        assert!(out.join("inputs").join(f).is_file(), "{f}");
    }
    // The power matrix is one row of the files, labelled by them.
    let o = spamd(&["plot", &out.display().to_string()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = fs::read_to_string(out.join("figures").join("power-matrix-v0-spamd.svg")).unwrap();
    for label in ["swell", "wind-sea", "bimodal", "sea state (spectrum file)"] {
        assert!(svg.contains(label), "{label}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn bad_spectrum_files_are_located_input_errors() {
    let dir = tmp("bad");
    write_pm_table(&dir, 2.0, 10.0, 0.01);
    fs::write(dir.join("broken.csv"), "f,S\n0.05,0\n0.10,1.0\n0.08,2\n").unwrap();
    fs::write(dir.join("binary.csv"), [0x1f, 0x8b, 0x08, 0x00, 0x00]).unwrap();
    let file = |f: &str| serde_json::json!({"file": f, "frequency_unit": "hz", "density_unit": "m2_per_hz"});
    let cases: Vec<(&str, serde_json::Value, Vec<&str>)> = vec![
        (
            "missing",
            serde_json::json!({"spectrum_files": [file("nowhere.csv")]}),
            vec![
                "sea_states.spectrum_files[0].file",
                "nowhere.csv",
                "cannot be read",
            ],
        ),
        (
            "decreasing",
            serde_json::json!({"spectrum_files": [file("pm.csv"), file("broken.csv")]}),
            vec![
                "sea_states.spectrum_files[1].file",
                "broken.csv",
                "line 4: frequency 0.08 hz must be above the previous row's 0.1",
            ],
        ),
        (
            "binary",
            serde_json::json!({"spectrum_files": [file("binary.csv")]}),
            vec!["sea_states.spectrum_files[0].file", "not a text file"],
        ),
        (
            "empty-name",
            serde_json::json!({"spectrum_files": [{"file": "pm.csv", "frequency_unit": "hz", "density_unit": "m2_per_hz", "name": ""}]}),
            vec!["sea_states.spectrum_files[0].name", "must not be empty"],
        ),
        (
            "both",
            serde_json::json!({"spectrum_files": [file("pm.csv")], "hs_m": {"list": [1.0]}}),
            vec!["sea_states.hs_m", "leave it out with spectrum_files"],
        ),
        (
            "neither",
            serde_json::json!({"drag": "off"}),
            vec!["sea_states", "no hs_m", "spectrum_files"],
        ),
        (
            "occurrence-shape",
            serde_json::json!({"spectrum_files": [file("pm.csv")], "occurrence": {"table": [[1.0], [2.0]]}}),
            vec!["sea_states.occurrence.table", "one-row table"],
        ),
        (
            "same-name",
            serde_json::json!({"spectrum_files": [file("pm.csv"), file("pm.csv")]}),
            vec!["sea_states.spectrum_files[1]", "name of its own"],
        ),
        (
            "unit",
            serde_json::json!({"spectrum_files": [{"file": "pm.csv", "frequency_unit": "mhz", "density_unit": "m2_per_hz"}]}),
            vec!["frequency_unit", "mhz"],
        ),
    ];
    for (name, sea, needles) in cases {
        let p = dir.join(format!("{name}.json"));
        write_json(&p, &study(sea));
        assert_input_error(&["check", &p.display().to_string()], &needles);
    }
    let _ = fs::remove_dir_all(&dir);
}
