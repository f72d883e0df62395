//! `spamd run / check / schema / merge` through the real binary.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{assert_input_error, example_studies, repo, spamd, write_json};

pub(crate) fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-it-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

pub(crate) fn run_ok(args: &[&str]) {
    let out = spamd(args);
    assert!(
        out.status.success(),
        "spamd {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The files a run leaves, with manifest timestamps blanked.
pub(crate) fn snapshot(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        // The lock file holds the PID of the last writer: not output.
        .filter(|p| p.is_file() && !p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let mut text = fs::read_to_string(&p).unwrap();
            if name == "manifest.json" {
                let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
                m["started_at"] = "".into();
                m["finished_at"] = "".into();
                text = m.to_string();
            }
            (name, text)
        })
        .collect();
    files.sort();
    files
}

const EVALUATE: &str = "studies/examples/evaluate-grid.json";

fn study_path(rel: &str) -> String {
    repo().join(rel).display().to_string()
}

#[test]
fn every_example_study_checks() {
    let studies = example_studies();
    assert!(studies.len() >= 2, "{studies:?}");
    for s in &studies {
        run_ok(&["check", &s.display().to_string()]);
    }
}

#[test]
fn every_example_study_runs_and_writes_all_files() {
    for s in example_studies() {
        // The paper set is run by its own tests; examples must each take seconds.
        if s.components().any(|c| c.as_os_str() == "paper") {
            continue;
        }
        let out = tmp(&format!(
            "example-{}",
            s.file_stem().unwrap().to_string_lossy()
        ));
        run_ok(&[
            "run",
            &s.display().to_string(),
            "--out",
            &out.display().to_string(),
            "--quiet",
        ]);
        for f in [
            "manifest.json",
            "study.json",
            "results.jsonl",
            "results.csv",
            "summary.json",
        ] {
            assert!(out.join(f).is_file(), "{} lacks {f}", out.display());
        }
        let manifest: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
        assert_eq!(manifest["state"], "complete");
        let lines = fs::read_to_string(out.join("results.jsonl"))
            .unwrap()
            .lines()
            .count();
        assert_eq!(lines as u64, manifest["case_count"].as_u64().unwrap());
    }
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let (a, b) = (tmp("threads1"), tmp("threads2"));
    let s = study_path(EVALUATE);
    run_ok(&[
        "run",
        &s,
        "--out",
        &a.display().to_string(),
        "--threads",
        "1",
        "--quiet",
    ]);
    run_ok(&[
        "run",
        &s,
        "--out",
        &b.display().to_string(),
        "--threads",
        "2",
        "--quiet",
    ]);
    assert_eq!(snapshot(&a), snapshot(&b));
}

#[test]
fn shards_merge_into_the_single_run() {
    let s = study_path(EVALUATE);
    let single = tmp("single");
    run_ok(&["run", &s, "--out", &single.display().to_string(), "--quiet"]);
    let shards: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("shard{k}"))).collect();
    for (k, dir) in shards.iter().enumerate() {
        let spec = format!("{}/3", k + 1);
        run_ok(&[
            "run",
            &s,
            "--out",
            &dir.display().to_string(),
            "--shard",
            &spec,
            "--quiet",
        ]);
    }
    let merged = tmp("merged");
    let mut args = vec!["merge".to_string()];
    args.extend(shards.iter().map(|d| d.display().to_string()));
    args.extend(["--out".to_string(), merged.display().to_string()]);
    run_ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(snapshot(&single), snapshot(&merged));
    // An incomplete set of shards is refused.
    let partial = tmp("partial");
    let out = spamd(&[
        "merge",
        &shards[0].display().to_string(),
        "--out",
        &partial.display().to_string(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("shard is missing"));
}

/// Makes `dir` the folder of a run of `full`'s study that died with the
/// records `jsonl` on disk (its manifest still says running).
fn as_if_crashed(full: &Path, dir: &Path, jsonl: &str) {
    fs::write(dir.join("results.jsonl"), jsonl).unwrap();
    fs::copy(full.join("study.json"), dir.join("study.json")).unwrap();
    let mut m: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(full.join("manifest.json")).unwrap()).unwrap();
    m["state"] = "running".into();
    m["finished_at"] = serde_json::Value::Null;
    fs::write(dir.join("manifest.json"), m.to_string()).unwrap();
}

#[test]
fn resume_repairs_a_torn_last_line_and_matches_an_uninterrupted_run() {
    let s = study_path(EVALUATE);
    let full = tmp("full");
    run_ok(&["run", &s, "--out", &full.display().to_string(), "--quiet"]);
    // Simulate a crash: a few records, then half a line, manifest still running.
    let crashed = tmp("crashed");
    fs::create_dir_all(&crashed).unwrap();
    let jsonl = fs::read_to_string(full.join("results.jsonl")).unwrap();
    let lines: Vec<&str> = jsonl.lines().collect();
    let mut partial: String = [lines[5], lines[2], lines[7]]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect();
    partial.push_str(&lines[9][..lines[9].len() / 2]);
    as_if_crashed(&full, &crashed, &partial);
    let out = spamd(&[
        "run",
        &s,
        "--out",
        &crashed.display().to_string(),
        "--resume",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("3 reused"));
    assert_eq!(snapshot(&full), snapshot(&crashed));
}

/// A record damaged after its case index (not by a kill, which can only
/// tear the last line) is found when the final files are written: the
/// resumed run fails naming the file and the case, and keeps its records;
/// a merge of the damaged folder fails the same way and leaves its output
/// folder empty, so that it can be retried.
#[test]
fn regress_resume_names_a_damaged_record_and_keeps_the_folder() {
    let s = study_path(EVALUATE);
    let full = tmp("damaged-full");
    run_ok(&["run", &s, "--out", &full.display().to_string(), "--quiet"]);
    let damaged = tmp("damaged");
    fs::create_dir_all(&damaged).unwrap();
    let jsonl = fs::read_to_string(full.join("results.jsonl")).unwrap();
    let mut lines: Vec<String> = jsonl.lines().map(str::to_string).collect();
    let at = lines[4].find("\"buoy\"").unwrap();
    lines[4].replace_range(at..at + 7, "\"bu\u{0}y\"");
    let text: String = lines[..6].iter().map(|l| format!("{l}\n")).collect();
    as_if_crashed(&full, &damaged, &text);
    let out = spamd(&[
        "run",
        &s,
        "--out",
        &damaged.display().to_string(),
        "--resume",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains("results.jsonl: the record of case 4 does not parse"),
        "{stderr}"
    );
    let kept = fs::read_to_string(damaged.join("results.jsonl")).unwrap();
    assert!(kept.starts_with(&text), "the records on disk are kept");
    let shard = tmp("damaged-shard");
    run_ok(&[
        "run",
        &s,
        "--out",
        &shard.display().to_string(),
        "--shard",
        "1/1",
        "--quiet",
    ]);
    let sorted = fs::read_to_string(shard.join("results.jsonl")).unwrap();
    let broken: String = sorted
        .lines()
        .enumerate()
        .map(|(i, l)| match i {
            2 => format!("{}\n", l.replacen("\"buoy\"", "\"bu\u{0}y\"", 1)),
            _ => format!("{l}\n"),
        })
        .collect();
    fs::write(shard.join("results.jsonl"), broken).unwrap();
    let merged = tmp("damaged-merged");
    let out = spamd(&[
        "merge",
        "--out",
        &merged.display().to_string(),
        &shard.display().to_string(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(
        stderr.contains("the record of case 2 does not parse"),
        "{stderr}"
    );
    let left: Vec<_> = fs::read_dir(&merged)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != ".lock")
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn kill_9_mid_run_then_resume_equals_uninterrupted_run() {
    // 500 cases of about a millisecond each on one thread: killed early.
    let s = study_path("studies/paper/tether-sweep.json");
    let full = tmp("kill-full");
    run_ok(&["run", &s, "--out", &full.display().to_string(), "--quiet"]);
    let killed = tmp("kill-killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_spamd"))
        .args([
            "run",
            &s,
            "--out",
            &killed.display().to_string(),
            "--quiet",
            "--threads",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let results = killed.join("results.jsonl");
    while start.elapsed() < Duration::from_secs(30) {
        let n = fs::read_to_string(&results)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 3 {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let at_kill = fs::read_to_string(&results)
        .unwrap_or_default()
        .lines()
        .count();
    assert!(
        (3..500).contains(&at_kill),
        "killed after {at_kill} of 500 cases"
    );
    let out = spamd(&[
        "run",
        &s,
        "--out",
        &killed.display().to_string(),
        "--resume",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(snapshot(&full), snapshot(&killed));
}

#[test]
fn used_foreign_and_changed_folders_are_refused() {
    let s = study_path(EVALUATE);
    let dir = tmp("used");
    run_ok(&["run", &s, "--out", &dir.display().to_string(), "--quiet"]);
    assert_input_error(
        &["run", &s, "--out", &dir.display().to_string()],
        &["--resume"],
    );
    // Changed study file: resume refuses to mix.
    let changed = tmp("changed.json");
    fs::write(
        &changed,
        fs::read_to_string(repo().join(EVALUATE))
            .unwrap()
            .replace("0.48", "0.5"),
    )
    .unwrap();
    assert_input_error(
        &[
            "run",
            &changed.display().to_string(),
            "--out",
            &dir.display().to_string(),
            "--resume",
        ],
        &["different study"],
    );
    // A folder that is not ours.
    let foreign = tmp("foreign");
    fs::create_dir_all(&foreign).unwrap();
    fs::write(foreign.join("notes.txt"), "mine").unwrap();
    assert_input_error(
        &["run", &s, "--out", &foreign.display().to_string()],
        &["not a spamd output folder"],
    );
    assert_eq!(
        fs::read_dir(&foreign).unwrap().count(),
        1,
        "nothing written"
    );
}

fn bad_study(name: &str, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let mut v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(repo().join(EVALUATE)).unwrap()).unwrap();
    edit(&mut v);
    let p = tmp(&format!("{name}.json"));
    write_json(&p, &v);
    p
}

#[test]
fn bad_studies_give_documented_errors_and_write_nothing() {
    let cases: Vec<(PathBuf, Vec<&str>)> = vec![
        (
            bad_study("unknown", |v| v["colour"] = "red".into()),
            vec!["unknown field `colour`", ":"],
        ),
        (
            bad_study("type", |v| v["frequencies"] = "fast".into()),
            vec!["frequencies"],
        ),
        (
            bad_study("range", |v| v["buoys"][1]["mass_ratio"] = (-1.0).into()),
            vec!["buoys[1].mass_ratio", "> 0", "-1"],
        ),
        (
            bad_study("unstable", |v| {
                v["buoys"][0]["weight_to_buoyancy"] = 0.8.into();
                v["buoys"][0]["mass_ratio"] = 0.25.into();
                v["buoys"][0]["offset"] = serde_json::json!({"body": {"x_m": 0.0, "z_m": 4.5}});
            }),
            vec!["buoys[0]", "statically unstable"],
        ),
        (
            bad_study("empty", |v| {
                v["frequencies"] =
                    serde_json::json!({"range": {"from": 0.4, "to": 0.6, "count": 0}})
            }),
            vec!["frequencies.range.count", ">= 1"],
        ),
        (
            bad_study("version", |v| v["schema_version"] = 7.into()),
            vec!["schema_version", "7"],
        ),
    ];
    for (path, needles) in cases {
        let p = path.display().to_string();
        assert_input_error(&["check", &p], &needles);
        let out = tmp("never");
        assert_input_error(&["run", &p, "--out", &out.display().to_string()], &needles);
        assert!(!out.exists(), "a bad study wrote {}", out.display());
    }
    assert_input_error(
        &["run", &study_path(EVALUATE), "--shard", "4/3"],
        &["--shard"],
    );
    assert_input_error(
        &["check", "/nonexistent/study.json"],
        &["/nonexistent/study.json"],
    );
}

#[test]
fn committed_schema_is_current() {
    let out = spamd(&["schema"]);
    assert!(out.status.success());
    let committed = fs::read_to_string(repo().join("studies/study.schema.json")).unwrap();
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        committed,
        "studies/study.schema.json is stale: regenerate with `spamd schema > studies/study.schema.json`"
    );
}

#[test]
fn default_tether_range_fits_the_generic_counterpart_too() {
    // A larger SPAMD has more room under it (alpha > 0) than its generic
    // counterpart: the default 9r bound must fit both, not fail at run time.
    let study = tmp("r6.json");
    fs::write(
        &study,
        r#"{"schema_version": 1, "name": "r6", "kind": "frequency_sweep",
            "buoys": [{"preset": "spamd", "radius_m": 6}], "frequencies": {"list": [0.48]}}"#,
    )
    .unwrap();
    let out = tmp("r6");
    run_ok(&[
        "run",
        &study.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--quiet",
    ]);
    let record: serde_json::Value = serde_json::from_str(
        fs::read_to_string(out.join("results.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    assert!(record.get("error").is_none(), "{record}");
    assert!(record["q"].as_f64().unwrap() > 1.0);
}

/// The record layout this build writes (docs/OUTPUTS.md section 2).
fn spamd_study_record_version() -> u64 {
    5
}

#[test]
fn folders_of_record_version_1_are_refused_by_resume_merge_and_plot() {
    // A complete run, then its manifest made to look like one written
    // before the record layout version 2 (no record_version field).
    let dir = tmp("record-v1");
    let study = study_path("studies/paper/frequency-sweep.json");
    let d = dir.display().to_string();
    run_ok(&["run", &study, "--out", &d, "--quiet"]);
    let manifest = dir.join("manifest.json");
    let mut m: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&manifest).unwrap()).unwrap();
    assert_eq!(m["record_version"], spamd_study_record_version());
    m.as_object_mut().unwrap().remove("record_version");
    fs::write(&manifest, m.to_string()).unwrap();
    let current = format!("version {}", spamd_study_record_version());
    let needles = ["layout version 1", current.as_str()];
    assert_input_error(&["run", &study, "--out", &d, "--resume"], &needles);
    let merged = tmp("record-v1-merged").display().to_string();
    assert_input_error(&["merge", &d, "--out", &merged], &needles);
    assert_input_error(&["plot", &d], &needles);
    // Version 4 (no descriptors, the CSV's generic.* columns): resuming
    // it would mix two layouts in one results file.
    m["record_version"] = 4.into();
    fs::write(&manifest, m.to_string()).unwrap();
    let needles = ["layout version 4", current.as_str()];
    assert_input_error(&["run", &study, "--out", &d, "--resume"], &needles);
    assert_input_error(&["merge", &d, "--out", &merged], &needles);
    let _ = fs::remove_dir_all(&dir);
}
