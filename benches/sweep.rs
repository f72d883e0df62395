//! End-to-end sweep costs, hydrodynamics included:
//!
//! - `paper_sweep/single_thread`: the paper's 30-frequency sweep
//!   (0.34..1.4 rad/s) for the SPAMD and its generic buoy on one thread:
//!   multipole coefficients (rel_tol 1e-8) at the 30 frequencies, then
//!   [`spamd_optimise::passive::paired_sweep`].
//! - `paper_sweep/run_study_2_threads`: the same study through the study
//!   runner (`studies/paper/frequency-sweep.json`, 2 threads, output files
//!   written to a fresh temporary folder): the wall time a user sees.
//! - `design_sweep/run_study_1000x30_2_threads`:
//!   `studies/examples/design-sweep-1000.json` (1,000 designs x 30
//!   frequencies, each paired with its generic buoy) on 2 threads. One run
//!   takes tens of seconds, so by default it is run and timed once and that
//!   time is reported for every criterion sample; set
//!   `SPAMD_BENCH_REPEAT=1` to run it for every sample (about 11 runs).
//! - `design_optimisation/site_example_2_threads`:
//!   `studies/examples/design-optimisation-site.json` (the best SPAMD for
//!   the example site, 4 design variables) on 2 threads, timed the same
//!   way.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{Buoy, BuoySpec, Environment, WaveCase};
use spamd_optimise::passive::{paired_sweep, Problem, Settings};
use spamd_study::{run_study, NoProgress, RunOptions};

const PAPER_STUDY: &str = include_str!("../studies/paper/frequency-sweep.json");
const DESIGN_STUDY: &str = include_str!("../studies/examples/design-sweep-1000.json");
const SITE_OPTIMISATION_STUDY: &str =
    include_str!("../studies/examples/design-optimisation-site.json");

/// A fresh, not yet existing output folder for one run (the runner refuses
/// a used folder without `--resume`).
fn fresh_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spamd-bench-{tag}-{}", std::process::id()));
    remove(&dir);
    dir
}

fn remove(dir: &Path) {
    if dir.exists() {
        std::fs::remove_dir_all(dir).expect("remove bench output folder");
    }
}

/// Runs `text` into a fresh folder on `threads` threads; returns the wall
/// time of `run_study` alone (folder clean-up excluded).
fn timed_run(text: &str, tag: &str, threads: usize) -> Duration {
    let out_dir = fresh_dir(tag);
    let options = RunOptions {
        out_dir: out_dir.clone(),
        resume: false,
        force: false,
        shard: None,
        threads: Some(threads),
    };
    let cancel = AtomicBool::new(false);
    let start = Instant::now();
    let report = run_study(text, tag, &options, &NoProgress, &cancel).expect("study runs");
    let elapsed = start.elapsed();
    assert_eq!(report.failed, 0, "no case may fail");
    assert!(!report.interrupted);
    remove(&out_dir);
    elapsed
}

fn bench_paper_sweep(c: &mut Criterion) {
    let spec = BuoySpec::paper_spamd();
    let env = Environment::default();
    let buoy = Buoy::new(spec, env).expect("paper buoy");
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    let settings = Settings::default();
    let hydro_settings = MultipoleSettings {
        rel_tol: 1e-8,
        ..MultipoleSettings::default()
    };
    let omegas: Vec<f64> = (0..30)
        .map(|i| 0.34 + (1.4 - 0.34) * i as f64 / 29.0)
        .collect();
    let mut group = c.benchmark_group("paper_sweep");
    group.sample_size(20);
    group.bench_function("single_thread", |b| {
        b.iter(|| {
            // Both buoys share the hull, so one coefficient set per frequency.
            let solver =
                Multipole::new(spec.geometry(), env, hydro_settings).expect("paper geometry");
            let hydros: Vec<_> = omegas
                .iter()
                .map(|&w| solver.solve(black_box(w)).expect("solve").coefficients)
                .collect();
            paired_sweep(&buoy, &hydros, &wave, &problem, &settings).expect("valid input")
        })
    });
    group.bench_function("run_study_2_threads", |b| {
        b.iter_custom(|iters| (0..iters).map(|_| timed_run(PAPER_STUDY, "paper", 2)).sum())
    });
    group.finish();
}

/// A study that takes tens of seconds, as one criterion benchmark: by
/// default run and timed once and that time reported for every sample;
/// with `SPAMD_BENCH_REPEAT=1` run for every sample (about 11 runs).
/// `describe` prints what the time means.
fn bench_long_study(
    c: &mut Criterion,
    group: &str,
    name: &str,
    text: &str,
    describe: &dyn Fn(Duration) -> String,
) {
    let repeat = std::env::var_os("SPAMD_BENCH_REPEAT").is_some_and(|v| v == "1");
    let mut once: Option<Duration> = None;
    let mut g = c.benchmark_group(group);
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1));
    g.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let t = match once {
                    Some(t) if !repeat => t,
                    _ => {
                        let t = timed_run(text, group, 2);
                        eprintln!("{}", describe(t));
                        once = Some(t);
                        t
                    }
                };
                total += t;
            }
            total
        })
    });
    g.finish();
}

fn bench_design_sweep(c: &mut Criterion) {
    let cases = 1000.0 * 30.0;
    bench_long_study(
        c,
        "design_sweep",
        "run_study_1000x30_2_threads",
        DESIGN_STUDY,
        &|t| {
            format!(
                "design sweep 1000 x 30 on 2 threads: {:.2} s, {:.0} design-frequencies/s",
                t.as_secs_f64(),
                cases / t.as_secs_f64()
            )
        },
    );
}

fn bench_design_optimisation(c: &mut Criterion) {
    bench_long_study(
        c,
        "design_optimisation",
        "site_example_2_threads",
        SITE_OPTIMISATION_STUDY,
        &|t| {
            format!(
                "design optimisation, example site, 4 variables, on 2 threads: {:.1} s",
                t.as_secs_f64()
            )
        },
    );
}

criterion_group!(
    benches,
    bench_paper_sweep,
    bench_design_sweep,
    bench_design_optimisation
);
criterion_main!(benches);
