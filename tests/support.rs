//! Helpers to run the `spamd` binary.

use std::process::{Command, Output};

/// The repository root (where `studies/` lives).
pub fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `spamd` with `args`, returning its output.
pub fn spamd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spamd"))
        .args(args)
        .output()
        .expect("spawn spamd")
}

/// Runs `spamd`, asserts success and parses stdout as JSON.
pub fn spamd_json(args: &[&str]) -> serde_json::Value {
    let out = spamd(args);
    assert!(
        out.status.success(),
        "spamd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Asserts `spamd args` fails with exit code 2, a stderr mentioning every
/// needle, and no panic.
pub fn assert_input_error(args: &[&str], needles: &[&str]) {
    let out = spamd(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "spamd {args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(
            stderr.contains(n),
            "stderr of {args:?} lacks {n:?}: {stderr}"
        );
    }
}

/// Runs `spamd run STUDY --out OUT --quiet`, asserts success, and returns
/// the sorted records of `results.jsonl` and `summary.json`.
pub fn run_and_load(
    study: &std::path::Path,
    out: &std::path::Path,
) -> (Vec<serde_json::Value>, serde_json::Value) {
    let o = spamd(&[
        "run",
        &study.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let records = std::fs::read_to_string(out.join("results.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (records, summary)
}

/// Writes `value` as pretty JSON to `path` (a study file for a test).
pub fn write_json(path: &std::path::Path, value: &serde_json::Value) {
    std::fs::write(path, serde_json::to_string_pretty(value).unwrap()).unwrap();
}

/// Every example study under `studies/`, recursively.
pub fn example_studies() -> Vec<std::path::PathBuf> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "json")
                && !p.ends_with("study.schema.json")
            {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&repo().join("studies"), &mut v);
    v.sort();
    v
}
