//! What `spamd run` tells a user on the terminal (the summary table, the
//! files and figures) and `--force` over a finished folder.

use std::fs;
use std::path::PathBuf;

use crate::support::{assert_input_error, repo, spamd};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-it-{}-out-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn run(study: &str, out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let study = repo().join(study).display().to_string();
    let out = out.display().to_string();
    let mut args = vec!["run", study.as_str(), "--out", out.as_str(), "--quiet"];
    args.extend_from_slice(extra);
    spamd(&args)
}

/// The printed band-mean RCW is summary.json's, to the four digits shown.
#[test]
fn regress_run_prints_the_summary_of_summary_json() {
    let out = tmp("table");
    let o = run("studies/paper/frequency-sweep.json", &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rcw = summary["variants"][0]["band_mean_rcw"].as_f64().unwrap();
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("RCW mean"))
        .unwrap_or_else(|| panic!("no RCW mean line in:\n{stdout}"));
    let shown: f64 = line.split_whitespace().last().unwrap().parse().unwrap();
    assert!(
        (shown - rcw).abs() <= 5e-4 * rcw.abs(),
        "shown {shown}, summary {rcw}"
    );
    for needle in ["regime changes", "I→II", "summary.json", "results.csv"] {
        assert!(
            stdout.contains(needle),
            "stdout lacks {needle:?}:\n{stdout}"
        );
    }
}

/// `--plots` lists the figures it drew, and every one of them exists.
#[test]
fn prop_run_with_plots_lists_figures_that_exist() {
    let out = tmp("plots");
    let o = run("studies/examples/frequency-sweep.json", &out, &["--plots"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let figures: Vec<&str> = stdout
        .lines()
        .filter(|l| l.ends_with(".svg") || l.ends_with(".png"))
        .collect();
    assert!(!figures.is_empty(), "no figure listed:\n{stdout}");
    for f in figures {
        assert!(std::path::Path::new(f.trim()).is_file(), "{f} missing");
    }
}

/// `--force` starts a finished run again from nothing; it never touches a
/// folder that is not a spamd run, and does not combine with `--resume`.
#[test]
fn prop_force_overwrites_a_finished_run_only() {
    let study = "studies/examples/evaluate-grid.json";
    let out = tmp("force");
    assert!(run(study, &out, &[]).status.success());
    let first = fs::read_to_string(out.join("results.jsonl")).unwrap();
    fs::write(out.join("results.jsonl"), "").unwrap();
    let again = run(study, &out, &["--force"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(
        fs::read_to_string(out.join("results.jsonl")).unwrap(),
        first,
        "a forced run writes the records again"
    );
    let foreign = tmp("force-foreign");
    fs::create_dir_all(&foreign).unwrap();
    fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let study_path = repo().join(study).display().to_string();
    let foreign_path = foreign.display().to_string();
    assert_input_error(
        &["run", &study_path, "--out", &foreign_path, "--force"],
        &["not a spamd output folder"],
    );
    assert_eq!(
        fs::read_dir(&foreign).unwrap().count(),
        1,
        "nothing written"
    );
    let out_path = out.display().to_string();
    assert_input_error(
        &[
            "run",
            &study_path,
            "--out",
            &out_path,
            "--force",
            "--resume",
        ],
        &["--force", "--resume"],
    );
}

/// A shard holds part of a study: its figures would draw part of the band
/// as if it were all of it, so `spamd plot` refuses it and names merge.
#[test]
fn prop_plot_refuses_a_shard_folder() {
    let out = tmp("plot-shard");
    let o = run(
        "studies/paper/frequency-sweep.json",
        &out,
        &["--shard", "1/2"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_input_error(
        &["plot", &out.display().to_string()],
        &["shard 1/2", "merge"],
    );
    assert!(!out.join("figures").exists(), "no figure drawn");
}

/// `--png` asks for figures: it draws them (SVG and PNG) without `--plots`.
#[test]
fn prop_png_implies_plots() {
    let out = tmp("png");
    let o = run(
        "studies/examples/hydro-deep-vs-finite.json",
        &out,
        &["--png"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pngs: Vec<_> = fs::read_dir(out.join("figures"))
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
        .collect();
    assert!(!pngs.is_empty(), "no PNG drawn");
    for p in pngs {
        assert!(
            p.path().with_extension("svg").is_file(),
            "PNG without its SVG"
        );
    }
}

/// Meeting the limits does not make an unstable design usable: the verdict
/// says both, in regular waves and in a sea state.
#[test]
fn prop_unstable_design_is_never_just_admissible() {
    let design = [
        "--pto-stiffness",
        "-3e5",
        "--pto-damping",
        "1.5e5",
        "--tether-length",
        "17",
    ];
    for sea in [
        &["--omega", "0.48"][..],
        &["--spectrum", "jonswap", "--hs", "2", "--tp", "10"],
    ] {
        let mut args = vec!["evaluate"];
        args.extend_from_slice(sea);
        args.extend_from_slice(&design);
        let o = spamd(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains("limits met, but the design is UNSTABLE"),
            "{args:?}:\n{stdout}"
        );
        assert!(
            !stdout.lines().any(|l| l.trim() == "admissible"),
            "{args:?} says plain admissible:\n{stdout}"
        );
    }
}

/// The README's heave-limited example swings its tether ~32 deg: the text
/// says the small-angle model is stretched; a design of the paper's order
/// (a few degrees) gets no such warning.
#[test]
fn analytic_large_motions_are_warned_small_ones_not() {
    let o = spamd(&[
        "optimise",
        "--omega",
        "0.45",
        "--drag",
        "off",
        "--max-heave",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("motions beyond small angles"), "{stdout}");
    let o = spamd(&crate::evaluate::DESIGN);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(!stdout.contains("small angles"), "{stdout}");
}
