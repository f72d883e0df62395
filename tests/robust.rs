//! Overnight-run robustness through the real binary, one test per defect
//! class: the folder lock, death in the first milliseconds and a lost
//! manifest, caps checked before allocation, output that cannot be
//! written, non-finite input, merge verification, CSV neutralisation.

use std::fs;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{assert_input_error, repo, spamd, write_json};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-robust-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn s(p: &std::path::Path) -> String {
    p.display().to_string()
}

/// A frequency sweep of `n` frequencies (about 1 ms a case on this
/// machine class), written to `dir/study.json`.
fn sweep(dir: &std::path::Path, n: usize) -> PathBuf {
    fs::create_dir_all(dir).unwrap();
    let p = dir.join("study.json");
    write_json(
        &p,
        &serde_json::json!({
            "schema_version": 1, "name": "robust", "kind": "frequency_sweep",
            "frequencies": {"range": {"from": 0.3, "to": 1.5, "count": n}}
        }),
    );
    p
}

fn run_ok(args: &[&str]) {
    let out = spamd(args);
    assert!(
        out.status.success(),
        "spamd {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_busy_folder_is_refused_at_once_and_a_dead_holder_never_blocks() {
    let dir = tmp("lock");
    let study = sweep(&dir, 4000);
    let out = dir.join("out");
    let mut first = Command::new(env!("CARGO_BIN_EXE_spamd"))
        .args(["run", &s(&study), "--out", &s(&out), "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !out.join("manifest.json").exists() && t0.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    // A second writer, plain or resuming, is refused at once, naming the holder.
    let t1 = Instant::now();
    let pid = first.id().to_string();
    assert_input_error(
        &["run", &s(&study), "--out", &s(&out), "--resume"],
        &["in use by another spamd process", &pid],
    );
    assert!(t1.elapsed() < Duration::from_secs(5));
    // The holder dies without releasing anything: its lock goes with it.
    first.kill().unwrap();
    first.wait().unwrap();
    run_ok(&["run", &s(&study), "--out", &s(&out), "--resume", "--quiet"]);
    let m: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["state"], "complete");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_is_resumable_from_its_first_byte_and_without_its_manifest() {
    let dir = tmp("early");
    let study = sweep(&dir, 6);
    let reference = dir.join("reference");
    run_ok(&["run", &s(&study), "--out", &s(&reference), "--quiet"]);
    let expected = fs::read(reference.join("results.jsonl")).unwrap();
    // Death during set-up: only temporary files, or a study copy, are left.
    for (name, files) in [
        ("tmp-only", vec!["study.tmp", "manifest.tmp", ".lock"]),
        ("study-only", vec!["study.json"]),
    ] {
        let out = dir.join(name);
        fs::create_dir_all(&out).unwrap();
        for f in files {
            fs::write(out.join(f), "").unwrap();
        }
        run_ok(&["run", &s(&study), "--out", &s(&out), "--resume", "--quiet"]);
        assert_eq!(
            fs::read(out.join("results.jsonl")).unwrap(),
            expected,
            "{name}"
        );
    }
    // A lost manifest: refused without --resume (with the hint), rebuilt with it.
    let out = dir.join("no-manifest");
    run_ok(&["run", &s(&study), "--out", &s(&out), "--quiet"]);
    fs::remove_file(out.join("manifest.json")).unwrap();
    assert_input_error(
        &["run", &s(&study), "--out", &s(&out)],
        &["no manifest.json", "--resume"],
    );
    run_ok(&["run", &s(&study), "--out", &s(&out), "--resume", "--quiet"]);
    assert_eq!(fs::read(out.join("results.jsonl")).unwrap(), expected);
    // The study is compared by content: reindented and reordered is the same study.
    let text = fs::read_to_string(&study).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    fs::write(
        &study,
        format!("\n\n{}\n", serde_json::to_string(&v).unwrap()),
    )
    .unwrap();
    run_ok(&["run", &s(&study), "--out", &s(&out), "--resume", "--quiet"]);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn work_is_capped_before_anything_is_built() {
    let dir = tmp("caps");
    fs::create_dir_all(&dir).unwrap();
    let base = serde_json::json!({
        "schema_version": 1, "name": "caps", "kind": "design_sweep",
        "frequencies": {"list": [0.5]},
        "parameters": [
            {"name": "buoy.radius_m", "values": {"range": {"from": 4, "to": 6, "count": 10000}}},
            {"name": "buoy.submergence_m", "values": {"range": {"from": 2, "to": 4, "count": 10000}}},
            {"name": "buoy.mass_ratio", "values": {"range": {"from": 1, "to": 4, "count": 10000}}}
        ]
    });
    let cases = [
        ("grid", base.clone(), vec!["parameters", "<= 100000 points"]),
        (
            "frequencies",
            serde_json::json!({"schema_version": 1, "name": "f", "kind": "frequency_sweep",
                "frequencies": {"range": {"from": 0.1, "to": 2, "count": 20000000}}}),
            vec!["frequencies.range.count", "<= 1000000"],
        ),
        (
            "product",
            serde_json::json!({"schema_version": 1, "name": "p", "kind": "design_sweep",
                "frequencies": {"range": {"from": 0.1, "to": 2, "count": 1000000}},
                "parameters": [{"name": "buoy.mass_ratio",
                    "values": {"range": {"from": 1, "to": 4, "count": 1000}}}]}),
            vec!["cases per variant", "<= 100000"],
        ),
        (
            "cases",
            serde_json::json!({"schema_version": 1, "name": "c", "kind": "design_sweep",
            "frequencies": {"range": {"from": 0.1, "to": 2, "count": 200}},
            "parameters": [
                {"name": "buoy.mass_ratio", "values": {"range": {"from": 1, "to": 4, "count": 100}}},
                {"name": "buoy.drag_coefficient", "values": {"range": {"from": 0.5, "to": 1.5, "count": 1000}}}
            ]}),
            vec!["cases", "<= 10000000"],
        ),
    ];
    for (name, study, needles) in cases {
        let p = dir.join(format!("{name}.json"));
        write_json(&p, &study);
        let t0 = Instant::now();
        assert_input_error(&["check", &s(&p)], &needles);
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "{name}: {:?}",
            t0.elapsed()
        );
    }
    assert_input_error(
        &[
            "hydro",
            "--radius",
            "5",
            "--centre-depth",
            "8",
            "--water-depth",
            "60",
            "--omega-range",
            "0.1:2:1000000000",
        ],
        &["--omega-range", "<= 100000"],
    );
    assert_input_error(&["check", "/dev/zero"], &["/dev/zero", "larger than"]);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn output_that_cannot_be_written_fails_cleanly_and_never_stops_a_run() {
    let full = fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        return; // no /dev/full on this system
    };
    for args in [
        vec!["optimise", "--omega", "0.48", "--json"],
        vec![
            "evaluate",
            "--omega",
            "0.48",
            "--pto-stiffness",
            "3e5",
            "--pto-damping",
            "1.5e5",
            "--tether-length",
            "17",
        ],
        vec!["schema"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_spamd"))
            .args(&args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("writing to stdout") && !stderr.contains("panicked"),
            "{stderr}"
        );
    }
    // Progress output going nowhere (a closed pipe) does not stop a run.
    let dir = tmp("pipe");
    let study = sweep(&dir, 40);
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_spamd"))
        .args(["run", &s(&study), "--out", &s(&out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let m: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["state"], "complete");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn non_finite_inputs_are_refused_naming_the_field() {
    // The base design with one flag's value replaced.
    let eval = |extra: &[&str]| {
        let mut a = vec![
            "evaluate",
            "--omega",
            "0.48",
            "--pto-stiffness",
            "3e5",
            "--pto-damping",
            "1.5e5",
            "--tether-length",
            "17",
            "--json",
        ];
        match a.iter().position(|x| *x == extra[0]) {
            Some(i) => a[i + 1] = extra[1],
            None => a.extend_from_slice(extra),
        }
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    for (args, needle) in [
        (eval(&["--pto-stiffness", "1e308"]), "--pto-stiffness"),
        (eval(&["--pto-damping", "1e308"]), "--pto-damping"),
        (eval(&["--tether-length", "1e-308"]), "--tether-length"),
        (eval(&["--wave-amplitude", "1e308"]), "--wave-amplitude"),
    ] {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_input_error(&a, &[needle]);
    }
    let hydro = [
        "hydro",
        "--radius",
        "5",
        "--centre-depth",
        "8",
        "--water-depth",
        "60",
        "--omega",
        "0.5",
    ];
    for (flag, value, needle) in [
        ("--radius", "1e-308", "--radius"),
        ("--rho", "1e308", "--rho"),
        ("--g", "1e-308", "--g"),
        ("--omega", "1e308", "--omega"),
    ] {
        let mut a: Vec<&str> = hydro.to_vec();
        if let Some(i) = a.iter().position(|x| *x == flag) {
            a[i + 1] = value;
        } else {
            a.extend([flag, value]);
        }
        assert_input_error(&a, &[needle]);
    }
    // The same values in a study are caught by `check`, with their place.
    let dir = tmp("nonfinite");
    fs::create_dir_all(&dir).unwrap();
    let p = dir.join("study.json");
    write_json(
        &p,
        &serde_json::json!({"schema_version": 1, "name": "n", "kind": "evaluate",
            "frequencies": {"list": [0.48]},
            "designs": [{"pto_stiffness_n_m": 1e308, "pto_damping_n_s_m": 1.5e5, "tether_length_m": 17}]}),
    );
    assert_input_error(&["check", &s(&p)], &["designs[0].pto_stiffness_n_m"]);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn merge_verifies_every_shard() {
    let dir = tmp("merge");
    let study = sweep(&dir, 6);
    let shard = |k: usize| {
        let out = dir.join(format!("shard{k}"));
        let _ = fs::remove_dir_all(&out);
        run_ok(&[
            "run",
            &s(&study),
            "--out",
            &s(&out),
            "--shard",
            &format!("{k}/2"),
            "--quiet",
        ]);
        out
    };
    let (a, b) = (shard(1), shard(2));
    // An extra record.
    let jsonl = a.join("results.jsonl");
    let mut text = fs::read_to_string(&jsonl).unwrap();
    let first = text.lines().next().unwrap().to_string();
    let extra = first.replacen("\"case\":0", "\"case\":999999", 1);
    text.push_str(&extra);
    text.push('\n');
    fs::write(&jsonl, &text).unwrap();
    assert_input_error(
        &["merge", &s(&a), &s(&b), "--out", &s(&dir.join("m1"))],
        &["case 999999"],
    );
    // A study edited after its run.
    let a = shard(1);
    let copy = a.join("study.json");
    let edited = fs::read_to_string(&copy)
        .unwrap()
        .replace("\"robust\"", "\"edited\"");
    fs::write(&copy, edited).unwrap();
    assert_input_error(
        &["merge", &s(&a), &s(&b), "--out", &s(&dir.join("m2"))],
        &["changed after the run"],
    );
    // A missing shard.
    assert_input_error(
        &["merge", &s(&b), "--out", &s(&dir.join("m3"))],
        &["in none of the inputs"],
    );
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn csv_cells_are_neutralised() {
    let dir = tmp("csv");
    fs::create_dir_all(&dir).unwrap();
    let p = dir.join("study.json");
    write_json(
        &p,
        &serde_json::json!({"schema_version": 1, "name": "csv", "kind": "hydro",
            "buoys": [{"name": "=HYPERLINK(\"x\")"}], "frequencies": {"list": [0.5]}}),
    );
    let out = dir.join("out");
    run_ok(&["run", &s(&p), "--out", &s(&out), "--quiet"]);
    let csv = fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(csv.contains("'=HYPERLINK"), "{csv}");
    assert!(!csv.contains(",=HYPERLINK"), "{csv}");
    let _ = fs::remove_dir_all(&dir);
    let _ = repo();
}

#[test]
fn smaller_defects_bom_huge_occurrence_long_names() {
    let dir = tmp("small");
    fs::create_dir_all(&dir).unwrap();
    // A UTF-8 byte-order mark is not an error.
    let study = fs::read_to_string(repo().join("studies/paper/hydro-coefficients.json")).unwrap();
    let bom = dir.join("bom.json");
    fs::write(&bom, format!("\u{feff}{study}")).unwrap();
    run_ok(&["check", &s(&bom)]);
    // An occurrence table with 1e308 entries is refused, not 0 MWh.
    let mut site: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(repo().join("studies/examples/site-annual-energy.json")).unwrap(),
    )
    .unwrap();
    site["sea_states"]["occurrence"]["table"][0][0] = serde_json::json!(1e308);
    let p = dir.join("site.json");
    write_json(&p, &site);
    assert_input_error(&["check", &s(&p)], &["occurrence.table[0][0]", "<= 1e12"]);
    // A 300-character buoy name still gives figures.
    let long = dir.join("long.json");
    write_json(
        &long,
        &serde_json::json!({"schema_version": 1, "name": "long", "kind": "hydro",
            "buoys": [{"name": "b".repeat(300)}, {"name": "c".repeat(300)}],
            "frequencies": {"list": [0.4, 0.5, 0.6, 0.7]}}),
    );
    run_ok(&[
        "run",
        &s(&long),
        "--out",
        &s(&dir.join("out")),
        "--plots",
        "--quiet",
    ]);
    let _ = fs::remove_dir_all(&dir);
}
