//! `spamd run`, `spamd check`, `spamd schema`, `spamd merge`: the study runner.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use spamd_study::{merge, parse_study, Progress, RunOptions, Shard, StudyError};

use super::CliError;

fn study_error(e: StudyError) -> CliError {
    if e.is_input() {
        CliError::Input(e.to_string())
    } else {
        CliError::Failure(e.to_string())
    }
}

/// Reads a study file: a missing file or one over
/// [`spamd_study::MAX_STUDY_BYTES`] is bad input (exit 2); any other read
/// failure (permissions, a folder, I/O) is a failure (exit 1).
fn read_study(path: &PathBuf) -> Result<String, CliError> {
    use std::io::Read as _;
    let shown = path.display();
    let fail = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound | std::io::ErrorKind::InvalidData => {
            CliError::Input(format!("{shown}: {e}"))
        }
        _ => CliError::Failure(format!("{shown}: {e}")),
    };
    let file = std::fs::File::open(path).map_err(fail)?;
    let limit = spamd_study::MAX_STUDY_BYTES;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(fail)?;
    if bytes.len() as u64 > limit {
        return Err(CliError::Input(format!(
            "{shown}: larger than {limit} bytes, the most a study file may be (is it a study file?)"
        )));
    }
    String::from_utf8(bytes).map_err(|e| CliError::Input(format!("{shown}: not UTF-8 text ({e})")))
}

/// Arguments of `spamd check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Study files to validate (each is checked, whatever the others give).
    #[arg(required = true)]
    studies: Vec<PathBuf>,
}

/// Validates study files without running them: every file given, and of
/// each every semantic error (the first [`spamd_study::MAX_SHOWN_ERRORS`]
/// shown, one a line, on stderr); an "ok" line on stdout for each good
/// file. Fails (exit code 2, or 1 if a file could not be read for another
/// reason than bad input) if any file has errors.
pub fn check(args: &CheckArgs) -> Result<(), CliError> {
    let mut bad: Vec<CliError> = Vec::new();
    for path in &args.studies {
        let checked = read_study(path)
            .and_then(|text| parse_study(&text, &path.display().to_string()).map_err(study_error));
        let study = match checked {
            Ok(study) => study,
            Err(e) => {
                note!("{e}");
                bad.push(e);
                continue;
            }
        };
        let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
        say!(
            "{}: ok ({}, {}, {})",
            path.display(),
            study.kind().title(),
            plural(study.variant_count(), "variant"),
            plural(study.case_count(), "case")
        );
        for w in study.warnings() {
            note!("warning: {w}");
        }
    }
    if bad.is_empty() {
        return Ok(());
    }
    let message = format!(
        "{} of {} study files failed the check",
        bad.len(),
        args.studies.len()
    );
    Err(match bad.iter().any(|e| matches!(e, CliError::Input(_))) {
        true => CliError::Input(message),
        false => CliError::Failure(message),
    })
}

/// Arguments of `spamd schema`.
#[derive(Debug, clap::Args)]
pub struct SchemaArgs {}

/// Prints the JSON Schema of study files.
pub fn schema(_: &SchemaArgs) -> Result<(), CliError> {
    say!("{}", spamd_study::study_schema_json().trim_end());
    Ok(())
}

/// Arguments of `spamd run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The study file.
    study: PathBuf,
    /// Output folder (default: `out/<study file stem>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_threads)]
    threads: Option<usize>,
    /// Continue an interrupted run in --out with only the missing cases.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Overwrite the spamd run already in --out (its records, summary and
    /// figures are deleted first). A folder that is not a spamd run is
    /// still refused.
    #[arg(long)]
    force: bool,
    /// Run shard K of N (1-based), e.g. 2/8.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// After a complete run, draw its figures into OUT/figures/ (as `spamd plot`).
    #[arg(long)]
    plots: bool,
    /// The files each figure is written as (--png implies --plots).
    #[command(flatten)]
    figure_format: super::plot::FigureFormatArgs,
}

/// `--threads` as a count, with the rule in the message (clap's own says
/// only "invalid digit"); its range, 1..=MAX_THREADS, is the engine's one
/// check, which names the flag too.
fn parse_threads(text: &str) -> Result<usize, String> {
    text.parse::<usize>().map_err(|_| {
        format!(
            "must be a whole number of threads in 1..={}, got {text}",
            spamd_study::MAX_THREADS
        )
    })
}

/// Runs a study.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let text = read_study(&args.study)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .study
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into());
        PathBuf::from("out").join(stem)
    });
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    // A second Ctrl-C is not caught: it ends the process; the folder stays resumable.
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        note!("\ninterrupt: finishing cases in flight; finished cases are kept (resume with --resume)");
    });
    let options = RunOptions {
        out_dir: out.clone(),
        resume: args.resume,
        force: args.force,
        shard: args.shard,
        threads: args.threads,
    };
    // Validated once: its warnings are shown before the run.
    let study = parse_study(&text, &args.study.display().to_string()).map_err(study_error)?;
    for w in study.warnings() {
        note!("warning: {w}");
    }
    let progress = TerminalProgress::new(args.quiet);
    let report = study
        .run(&options, &progress, &cancel)
        .map_err(study_error)?;
    // Always, also with --quiet: the one line a batch job log needs.
    {
        note!(
            "{}: {} of {} cases done ({} computed now, {} reused{})",
            out.display(),
            report.reused + report.computed,
            report.planned,
            report.computed,
            report.reused,
            if report.failed > 0 {
                format!(", {} failed", report.failed)
            } else {
                String::new()
            }
        );
    }
    if report.interrupted {
        return Err(CliError::Failure(format!(
            "interrupted after {} of {} cases; continue with: spamd run {} --out {} --resume",
            report.reused + report.computed,
            report.planned,
            args.study.display(),
            out.display()
        )));
    }
    if report.failed > 0 {
        return Err(CliError::Failure(format!(
            "{} cases failed; see \"error\" in results.jsonl",
            report.failed
        )));
    }
    if let Some(shard) = args.shard {
        note!(
            "shard {shard} holds part of the study: merge the shards (spamd merge) for its summary{}",
            if args.plots { " and figures (then spamd plot)" } else { "" }
        );
        return Ok(());
    }
    print_summary(&report, &out);
    // --png asks for figures: it implies --plots rather than doing nothing.
    if args.plots || args.figure_format.png() {
        say!("figures:");
        super::plot::render_and_print(&out, args.figure_format.format())?;
    } else if !args.quiet {
        note!("figures: add --plots, or run spamd plot {}", out.display());
    }
    Ok(())
}

/// Prints a complete folder's summary table and the paths of its files.
/// Best effort: a closed stdout (a batch job's log gone, `| head`) must not
/// turn a finished run into a failure, and everything printed here is in
/// `summary.json` too.
fn print_summary(report: &spamd_study::RunReport, out: &std::path::Path) {
    use std::io::Write as _;
    let mut lines = Vec::new();
    if let Some(table) = &report.table {
        lines.push(String::new());
        lines.extend(super::table::render(table));
        lines.push(String::new());
    }
    lines.push(format!(
        "files: {}, {}, {}",
        out.join("summary.json").display(),
        out.join("results.csv").display(),
        out.join("results.jsonl").display()
    ));
    let mut stdout = std::io::stdout().lock();
    for line in lines {
        if writeln!(stdout, "{line}").is_err() {
            return;
        }
    }
}

/// Arguments of `spamd merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard output folders of one study.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Output folder (must be empty or absent).
    #[arg(long)]
    out: PathBuf,
}

/// Merges shard folders.
pub fn merge_shards(args: &MergeArgs) -> Result<(), CliError> {
    let report = merge(&args.inputs, &args.out).map_err(study_error)?;
    note!(
        "{}: merged {} cases from {} shard folders",
        args.out.display(),
        report.planned,
        args.inputs.len()
    );
    print_summary(&report, &args.out);
    Ok(())
}

/// An indicatif bar on a terminal; a plain line every few seconds otherwise.
struct TerminalProgress {
    bar: Option<ProgressBar>,
    quiet: bool,
    done: AtomicUsize,
    total: AtomicUsize,
    started: Instant,
    last_line: Mutex<Instant>,
    /// The best score so far, for the plain lines.
    best: Mutex<String>,
}

impl TerminalProgress {
    fn new(quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} cases  {per_sec}  eta {eta}  {msg}",
                )
                .expect("valid template"),
            );
            bar
        });
        Self {
            bar,
            quiet,
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(0),
            started: Instant::now(),
            last_line: Mutex::new(Instant::now()),
            best: Mutex::new(String::new()),
        }
    }
}

impl Progress for TerminalProgress {
    fn start(&self, planned: usize, pending: usize) {
        self.total.store(pending, Ordering::SeqCst);
        if self.quiet {
            return;
        }
        note!("running {pending} of {planned} cases");
        if let Some(bar) = &self.bar {
            bar.set_length(pending as u64);
        }
    }

    fn advance(&self) {
        let done = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if self.quiet {
            return;
        }
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        let mut last = self.last_line.lock().expect("progress lock");
        let total = self.total.load(Ordering::SeqCst);
        if last.elapsed() >= Duration::from_secs(5) || done == total {
            *last = Instant::now();
            let secs = self.started.elapsed().as_secs_f64();
            let rate = done as f64 / secs.max(1e-9);
            let eta = (total - done) as f64 / rate.max(1e-9);
            let best = self.best.lock().expect("progress lock");
            let best = if best.is_empty() {
                String::new()
            } else {
                format!(", {best}")
            };
            note!("{done}/{total} cases, {rate:.1} cases/s, eta {eta:.0} s{best}");
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }

    fn best(&self, text: &str) {
        if self.quiet {
            return;
        }
        match &self.bar {
            Some(bar) => bar.set_message(text.to_string()),
            None => *self.best.lock().expect("progress lock") = text.to_string(),
        }
    }
}
