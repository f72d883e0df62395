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

#[test]
fn xval_multipole_wamit_files_reproduce_the_multipole_optima() {
    let dir = tmp("wamit");
    let prefix = dir.join("data").join("sphere");
    fs::create_dir_all(prefix.parent().unwrap()).unwrap();
    // The paper's sphere, 0.1-2 rad/s every 0.01 rad/s.
    let out = spamd(&[
        "hydro",
        "--radius",
        "5",
        "--centre-depth",
        "8",
        "--water-depth",
        "60",
        "--omega-range",
        "0.1:2:191",
        "--wamit",
        &prefix.display().to_string(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
    let mut worst = 0.0f64;
    for (a, b) in w.iter().zip(&r) {
        let (pa, pb) = (
            a["power_w"].as_f64().unwrap(),
            b["power_w"].as_f64().unwrap(),
        );
        worst = worst.max((pa / pb - 1.0).abs());
    }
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
