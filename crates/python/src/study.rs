//! `run_study`: a study run by the study crate's engine, with a progress
//! line on stderr and Ctrl-C stopping it cleanly. The run goes on a worker
//! thread with the GIL released; the calling thread wakes every 100 ms to
//! let Python see a pending signal (`check_signals`): on Ctrl-C it sets the
//! engine's cancel flag, waits for the cases in flight to finish (the
//! folder stays resumable, as after Ctrl-C in `spamd run`) and raises the
//! `KeyboardInterrupt`.

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use spamd_study::{parse_study, Progress, RunOptions, RunReport, StudyError};

use crate::error::{spamd_failure, study_error};

/// A tqdm-like progress line on stderr: cases done of pending, rate and
/// time left, redrawn at most ten times a second.
struct StderrProgress {
    quiet: bool,
    pending: AtomicUsize,
    done: AtomicUsize,
    state: Mutex<(Instant, Instant, String)>,
}

impl StderrProgress {
    fn new(quiet: bool) -> Self {
        let now = Instant::now();
        Self {
            quiet,
            pending: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            state: Mutex::new((now, now, String::new())),
        }
    }

    fn draw(&self, force: bool) {
        if self.quiet {
            return;
        }
        let Ok(mut state) = self.state.lock() else {
            return;
        };
        let now = Instant::now();
        if !force && now.duration_since(state.1) < Duration::from_millis(100) {
            return;
        }
        state.1 = now;
        let done = self.done.load(Ordering::Relaxed);
        let total = self.pending.load(Ordering::Relaxed).max(1);
        let elapsed = now.duration_since(state.0).as_secs_f64();
        let rate = done as f64 / elapsed.max(1e-9);
        let left = if done > 0 {
            format!("{:.0} s left", (total.saturating_sub(done)) as f64 / rate)
        } else {
            "?".into()
        };
        let width = 30;
        let filled = (width * done / total).min(width);
        let bar: String = "#".repeat(filled) + &"-".repeat(width - filled);
        let best = if state.2.is_empty() {
            String::new()
        } else {
            format!(" best {}", state.2)
        };
        // Writes to stderr never stop a run (a closed pipe included).
        let _ = write!(
            std::io::stderr(),
            "\r{:3.0}% |{bar}| {done}/{total} cases [{elapsed:.1} s, {rate:.1} cases/s, {left}]{best}",
            100.0 * done as f64 / total as f64
        );
    }
}

impl Progress for StderrProgress {
    fn start(&self, planned: usize, pending: usize) {
        self.pending.store(pending, Ordering::Relaxed);
        if !self.quiet {
            let _ = writeln!(
                std::io::stderr(),
                "spamd: {pending} of {planned} cases to run ({} on disk)",
                planned - pending
            );
        }
        if let Ok(mut state) = self.state.lock() {
            state.0 = Instant::now();
        }
        self.draw(true);
    }

    fn advance(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        self.draw(false);
    }

    fn finish(&self) {
        self.draw(true);
        if !self.quiet {
            let _ = writeln!(std::io::stderr());
        }
    }

    fn best(&self, text: &str) {
        if let Ok(mut state) = self.state.lock() {
            state.2 = text.to_string();
        }
    }
}

/// Runs the study `text` (named `file` in errors) into `out`; returns the
/// run's report as a dict (`planned`, `reused`, `computed`, `failed`,
/// `interrupted`, `out`, `warnings`).
#[pyfunction]
#[pyo3(signature = (text, file, out, threads=None, force=false, resume=false, quiet=false))]
#[allow(clippy::too_many_arguments)] // the keywords of the Python function, one each
pub fn run_study<'py>(
    py: Python<'py>,
    text: String,
    file: String,
    out: PathBuf,
    threads: Option<usize>,
    force: bool,
    resume: bool,
    quiet: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let study = parse_study(&text, &file).map_err(|e| study_error(py, e, ""))?;
    let warnings: Vec<String> = study.warnings().iter().map(ToString::to_string).collect();
    if !quiet {
        for w in &warnings {
            let _ = writeln!(std::io::stderr(), "warning: {w}");
        }
    }
    let options = RunOptions {
        out_dir: out.clone(),
        resume,
        force,
        shard: None,
        threads,
    };
    let cancel = AtomicBool::new(false);
    let progress = StderrProgress::new(quiet);
    let mut interrupt: Option<PyErr> = None;
    let outcome: Option<std::thread::Result<Result<RunReport, StudyError>>> = std::thread::scope(
        |scope| {
            let worker = py.detach(|| {
                scope.spawn(|| {
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        study.run(&options, &progress, &cancel)
                    }))
                })
            });
            loop {
                let finished = py.detach(|| {
                    let deadline = Instant::now() + Duration::from_millis(100);
                    while Instant::now() < deadline && !worker.is_finished() {
                        std::thread::sleep(Duration::from_millis(5));
                    }
                    worker.is_finished()
                });
                if finished {
                    break;
                }
                if interrupt.is_none() {
                    if let Err(e) = py.check_signals() {
                        cancel.store(true, Ordering::SeqCst);
                        if !quiet {
                            let _ = writeln!(
                                std::io::stderr(),
                                "\ninterrupt: finishing cases in flight; finished cases are kept (run again with resume=True)"
                            );
                        }
                        interrupt = Some(e);
                    }
                }
            }
            py.detach(|| worker.join().ok())
        },
    );
    let report = match outcome {
        None | Some(Err(_)) => {
            return Err(spamd_failure(
                py,
                "spamd: internal error in the study run (a bug; please report it)".into(),
            ))
        }
        Some(Ok(result)) => result.map_err(|e| study_error(py, e, ""))?,
    };
    if let Some(e) = interrupt {
        return Err(e);
    }
    let dict = PyDict::new(py);
    dict.set_item("planned", report.planned)?;
    dict.set_item("reused", report.reused)?;
    dict.set_item("computed", report.computed)?;
    dict.set_item("failed", report.failed)?;
    dict.set_item("interrupted", report.interrupted)?;
    dict.set_item("out", out)?;
    dict.set_item("warnings", warnings)?;
    Ok(dict)
}
