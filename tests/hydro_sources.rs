//! Hydrodynamic sources in studies: coefficients from WAMIT files (as
//! `spamd hydro --wamit` writes them) give the multipole run's optima to
//! the table's interpolation error; the run keeps copies of its inputs, so
//! plot, resume and merge work from the folder alone.

use std::fs;
use std::path::PathBuf;

use crate::support::{assert_input_error, run_and_load, spamd, write_json};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-src-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn study(source: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "schema_version": 1, "name": "wamit", "kind": "frequency_sweep",
        "frequencies": {"list": [0.4, 0.48, 0.6, 0.8, 1.0]},
        "hydro": source
    })
}

/// Writes the paper sphere's coefficients at 0.1-2 rad/s every 0.01 rad/s
/// with `spamd hydro` and `extra` (the file flag and its path).
fn write_paper_sphere(extra: &[&str]) {
    let mut args = vec![
        "hydro",
        "--radius",
        "5",
        "--centre-depth",
        "8",
        "--water-depth",
        "60",
        "--omega-range",
        "0.1:2:191",
    ];
    args.extend_from_slice(extra);
    let out = spamd(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The largest |P_a / P_b - 1| over two runs' records, case by case.
fn worst_power_ratio(a: &[serde_json::Value], b: &[serde_json::Value]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x["power_w"].as_f64().unwrap() / y["power_w"].as_f64().unwrap() - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn xval_multipole_wamit_files_reproduce_the_multipole_optima() {
    let dir = tmp("wamit");
    let prefix = dir.join("data").join("sphere");
    fs::create_dir_all(prefix.parent().unwrap()).unwrap();
    write_paper_sphere(&["--wamit", &prefix.display().to_string()]);
    let wamit = study(serde_json::json!({"source": "wamit",
        "wamit": {"dot1": "data/sphere.1", "dot3": "data/sphere.3"}}));
    let p = dir.join("wamit.json");
    write_json(&p, &wamit);
    let m = dir.join("multipole.json");
    write_json(&m, &study(serde_json::json!({"source": "multipole"})));
    let (w, _) = run_and_load(&p, &dir.join("out-wamit"));
    let (r, _) = run_and_load(&m, &dir.join("out-multipole"));
    // Cubic interpolation over 0.01 rad/s of coefficients written with 7
    // significant digits: the optimal powers agree to about 2e-7 (measured
    // over 30 frequencies in 0.3-1.5 rad/s); 1e-6 leaves room.
    let worst = worst_power_ratio(&w, &r);
    assert!(worst < 1e-6, "worst relative power difference {worst:e}");
    // The folder holds its inputs: plot it after the originals are gone.
    fs::remove_dir_all(dir.join("data")).unwrap();
    let out_w = dir.join("out-wamit");
    assert!(out_w.join("inputs").join("sphere.1").exists());
    let o = spamd(&["plot", &out_w.display().to_string()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn bad_wamit_sources_are_located_input_errors() {
    let dir = tmp("wamit-bad");
    let p = dir.join("s.json");
    write_json(&p, &study(serde_json::json!({"source": "wamit"})));
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro", "needs \"wamit\""],
    );
    write_json(
        &p,
        &study(serde_json::json!({"source": "wamit",
            "wamit": {"dot1": "missing.1", "dot3": "missing.3"}})),
    );
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro.wamit.dot1", "cannot be read"],
    );
    write_json(
        &p,
        &study(serde_json::json!({"source": "multipole",
            "wamit": {"dot1": "a.1", "dot3": "a.3"}})),
    );
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro.wamit", "only the \"wamit\" source"],
    );
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn xval_multipole_netcdf_file_reproduces_the_multipole_optima() {
    let dir = tmp("netcdf");
    let file = dir.join("sphere.nc");
    // In Capytaine's layout, full double precision: only the interpolation
    // differs.
    write_paper_sphere(&["--netcdf", &file.display().to_string()]);
    let p = dir.join("capytaine.json");
    write_json(
        &p,
        &study(serde_json::json!({"source": "capytaine", "capytaine": "sphere.nc"})),
    );
    let m = dir.join("multipole.json");
    write_json(&m, &study(serde_json::json!({"source": "multipole"})));
    let (c, _) = run_and_load(&p, &dir.join("out-capytaine"));
    let (r, _) = run_and_load(&m, &dir.join("out-multipole"));
    // Cubic interpolation over 0.01 rad/s: the WAMIT test above measures
    // about 2e-7 with 10-digit files; full precision cannot do worse.
    let worst = worst_power_ratio(&c, &r);
    assert!(worst < 1e-6, "worst relative power difference {worst:e}");
    assert!(dir
        .join("out-capytaine")
        .join("inputs")
        .join("sphere.nc")
        .exists());
    let _ = fs::remove_dir_all(&dir);
}

/// Bounds of the committed panel file's differences from the multipole
/// solution over 0.34-1.4 rad/s (measured: see docs/HYDRO.md section 11),
/// with a margin of about 1.5x.
const MESH_TOL_ADDED_MASS: f64 = 0.05;
const MESH_TOL_EXCITATION: f64 = 0.015;

/// The committed Capytaine file (NetCDF-4/HDF5 as Capytaine writes it; its
/// panel method at 1,152 panels, studies/examples/capytaine) against the
/// multipole solution of the same sphere: docs/HYDRO.md section 11 states
/// the measured differences, which this bounds.
#[test]
fn xval_capytaine_panel_file_is_within_its_mesh_accuracy_of_the_multipole() {
    let dir = tmp("capytaine-panel");
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/examples/capytaine");
    fs::copy(
        examples.join("paper-sphere.nc"),
        dir.join("paper-sphere.nc"),
    )
    .unwrap();
    let hydro = |source: serde_json::Value| {
        serde_json::json!({
            "schema_version": 1, "name": "h", "kind": "hydro",
            "frequencies": {"range": {"from": 0.34, "to": 1.4, "count": 12}},
            "hydro": source
        })
    };
    let p = dir.join("panel.json");
    write_json(
        &p,
        &hydro(serde_json::json!({"source": "capytaine", "capytaine": "paper-sphere.nc"})),
    );
    let m = dir.join("multipole.json");
    write_json(&m, &hydro(serde_json::json!({"source": "multipole"})));
    let (panel, _) = run_and_load(&p, &dir.join("out-panel"));
    let (multipole, _) = run_and_load(&m, &dir.join("out-multipole"));
    let norm = |v: &serde_json::Value| {
        let (re, im) = (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
        (re * re + im * im).sqrt()
    };
    let mut worst_a = 0.0f64;
    let mut worst_x = 0.0f64;
    for (a, b) in panel.iter().zip(&multipole) {
        for key in ["added_mass_surge_kg", "added_mass_heave_kg"] {
            let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
            worst_a = worst_a.max((x / y - 1.0).abs());
        }
        for key in ["excitation_surge_n_m", "excitation_heave_n_m"] {
            worst_x = worst_x.max((norm(&a[key]) / norm(&b[key]) - 1.0).abs());
        }
    }
    assert!(
        worst_a < MESH_TOL_ADDED_MASS,
        "added mass differs by {worst_a:e}"
    );
    assert!(
        worst_x < MESH_TOL_EXCITATION,
        "excitation differs by {worst_x:e}"
    );
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn bad_capytaine_sources_are_located_input_errors() {
    let dir = tmp("capytaine-bad");
    let p = dir.join("s.json");
    write_json(&p, &study(serde_json::json!({"source": "capytaine"})));
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro", "needs \"capytaine\""],
    );
    write_json(
        &p,
        &study(serde_json::json!({"source": "capytaine", "capytaine": "missing.nc"})),
    );
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro.capytaine", "cannot be read"],
    );
    fs::write(dir.join("text.nc"), "not a NetCDF file").unwrap();
    write_json(
        &p,
        &study(serde_json::json!({"source": "capytaine", "capytaine": "text.nc"})),
    );
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro.capytaine", "cannot be read as NetCDF"],
    );
    // A file of another fluid names the variable and both values.
    let file = dir.join("fresh.nc");
    let out = spamd(&[
        "hydro",
        "--radius",
        "5",
        "--centre-depth",
        "8",
        "--water-depth",
        "60",
        "--omega",
        "0.4,1.0",
        "--rho",
        "1000",
        "--netcdf",
        &file.display().to_string(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    write_json(
        &p,
        &study(serde_json::json!({"source": "capytaine", "capytaine": "fresh.nc"})),
    );
    assert_input_error(
        &["check", &p.display().to_string()],
        &["hydro.capytaine", "`rho` = 1000"],
    );
    let _ = fs::remove_dir_all(&dir);
}
