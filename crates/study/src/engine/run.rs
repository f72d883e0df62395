//! Executing a study: plan on one thread, run the missing cases of this
//! shard on a rayon pool, append each record as it finishes, and finalise
//! sorted output. Resumable after a crash, kill or interrupt.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Mutex;
use std::time::Duration;

use rayon::prelude::*;

use super::context::RunContext;
use super::finalise::write_final;
use super::lanes;
use super::lock::acquire;
use super::output::*;
use super::plan::{plan, shard_key, Case, InfeasibleCase};
use super::record::{first_null, Header, NotFeasible, Outcome, Record, RECORD_VERSION};
use super::shard::Shard;
use super::stream::scan;
use super::table::SummaryTable;
use crate::error::StudyError;
use crate::hydro::HydroProvider;
use crate::kinds::kind::Kind;
use crate::study::common::Common;

/// Receives progress; the CLI draws it. Calls come from worker threads.
pub trait Progress: Sync {
    /// The run is about to execute `pending` cases of `planned` (the rest
    /// were already on disk).
    fn start(&self, planned: usize, pending: usize);
    /// One more case finished.
    fn advance(&self);
    /// Execution ended (completed or interrupted).
    fn finish(&self);
    /// The best score so far changed (a design optimisation's best
    /// admissible objective), as text. Default: ignored.
    fn best(&self, _text: &str) {}
}

/// A progress sink that shows nothing.
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _: usize, _: usize) {}
    fn advance(&self) {}
    fn finish(&self) {}
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Continue a run in `out_dir` instead of refusing a used folder.
    pub resume: bool,
    /// Start again in a folder that holds a spamd run, deleting what that
    /// run wrote (never a file a run does not write).
    pub force: bool,
    /// Run only this shard.
    pub shard: Option<Shard>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Cases this folder holds when complete.
    pub planned: usize,
    /// Cases found on disk at the start (resume).
    pub reused: usize,
    /// Cases computed by this run.
    pub computed: usize,
    /// Cases whose record carries an `error`.
    pub failed: usize,
    /// True if stopped by the cancel flag before finishing.
    pub interrupted: bool,
    /// The summary as a table, once the folder is complete (`None` for an
    /// interrupted run). A shard's table summarises only its own cases.
    pub table: Option<SummaryTable>,
}

/// One run request: the study text and how to run it.
pub(crate) struct Job<'a> {
    /// The study file's text (copied into the folder, hashed).
    pub text: &'a str,
    /// Options.
    pub options: &'a RunOptions,
    /// Progress sink.
    pub progress: &'a dyn Progress,
    /// Set to stop between cases.
    pub cancel: &'a AtomicBool,
}

/// Runs `kind` of `common` into `job.options.out_dir`.
pub(crate) fn run<K: Kind>(
    kind: &K,
    common: &Common,
    job: &Job<'_>,
) -> Result<RunReport, StudyError> {
    let options = job.options;
    let all = plan(kind, common);
    let owns = |index: usize| options.shard.is_none_or(|s| s.owns(index));
    let mine: Vec<&Case<K::Item>> = all
        .cases
        .iter()
        .filter(|c| owns(shard_key(kind, c)))
        .collect();
    let mine_infeasible: Vec<&InfeasibleCase> =
        all.infeasible.iter().filter(|c| owns(c.index)).collect();
    let mine_count = mine.len() + mine_infeasible.len();
    let pool = thread_pool(options.threads)?;
    let dir = &options.out_dir;
    refuse_foreign(dir)?;
    let _lock = acquire(dir)?;
    let manifest = prepare_dir(dir, job.text, common, all.len(), mine_count, options)?;
    let results = dir.join(RESULTS_JSONL);
    let owned: std::collections::HashSet<usize> = mine
        .iter()
        .map(|c| c.index)
        .chain(mine_infeasible.iter().map(|c| c.index))
        .collect();
    let mut done: std::collections::HashSet<usize> = std::collections::HashSet::new();
    let on_disk = scan(&results, 0, true)?;
    for e in &on_disk {
        if !owned.contains(&e.case) || !done.insert(e.case) {
            return Err(StudyError::Output {
                dir: dir.clone(),
                message: format!(
                    "{RESULTS_JSONL} holds case {}, which this run does not own or holds twice",
                    e.case
                ),
            });
        }
    }
    let reused = done.len();
    // The lanes' records on disk: their later cases are computed from them.
    let earlier = lanes::records_on_disk(kind, &results, &on_disk, &mine)?;
    let pending: Vec<&Case<K::Item>> = mine
        .iter()
        .copied()
        .filter(|c| !done.contains(&c.index))
        .collect();

    let pending_infeasible: Vec<&InfeasibleCase> = mine_infeasible
        .iter()
        .copied()
        .filter(|c| !done.contains(&c.index))
        .collect();

    job.progress
        .start(mine_count, pending.len() + pending_infeasible.len());
    let writer = Mutex::new(RecordWriter::open(dir)?);
    let write_error: Mutex<Option<StudyError>> = Mutex::new(None);
    let computed = AtomicUsize::new(0);
    let failed_now = AtomicUsize::new(0);
    let cancel = job.cancel;
    // The cases of infeasible designs: their records say why, at once.
    for case in &pending_infeasible {
        if cancel.load(Ordering::SeqCst) {
            break;
        }
        let line = infeasible_line(common, case, K::HEADER_DESCRIPTORS)?;
        writer
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .append(&line)?;
        computed.fetch_add(1, Ordering::SeqCst);
        job.progress.advance();
    }
    // Records reach the system within FLUSH_INTERVAL of their case: a
    // helper thread flushes the writer's buffer (a system call per record
    // was a tenth of a fast sweep's run; a kill loses at most that much,
    // which a resumed run computes again).
    let (stop_flushing, ticks) = mpsc::channel::<()>();
    let (writer_ref, error_ref) = (&writer, &write_error);
    let built = std::thread::scope(|scope| {
        scope.spawn(move || {
            while let Err(RecvTimeoutError::Timeout) = ticks.recv_timeout(FLUSH_INTERVAL) {
                let flushed = writer_ref.lock().unwrap_or_else(|e| e.into_inner()).flush();
                if let Err(e) = flushed {
                    *error_ref.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                    cancel.store(true, Ordering::SeqCst);
                    break;
                }
            }
        });
        let built = pool.install(|| -> Result<(), StudyError> {
            if pending.is_empty() {
                return Ok(());
            }
            let hydro = HydroProvider::build(
                common.hydro.clone(),
                common.variants.iter().map(|v| &v.buoy),
                &common.frequencies_rad_s,
            )?;
            let context = RunContext {
                common,
                hydro: &hydro,
            };
            let shared = kind.prepare(&context, &pending)?;
            let best = Mutex::new(f64::NEG_INFINITY);
            // Computes a case, appends its line and returns its record as
            // parsed back (what a resumed run would read); `None` once stopped.
            let in_lanes = earlier.is_some();
            let execute = |case: &Case<K::Item>, history: &[Record<K::Body>]| {
                if cancel.load(Ordering::SeqCst) {
                    return None;
                }
                let outcome = run_case(kind, &context, &shared, case, history);
                let mut w = writer.lock().unwrap_or_else(|e| e.into_inner());
                let written = outcome.and_then(|(line, record)| {
                    w.append(&line)?;
                    // A lane goes on from its records as a resumed run reads
                    // them: the line parsed back, not the numbers in memory.
                    let record = match in_lanes {
                        true => lanes::parse_line(kind, &line)?,
                        false => record,
                    };
                    Ok((record.failed(), record))
                });
                drop(w);
                match written {
                    Ok((failed, record)) => {
                        computed.fetch_add(1, Ordering::SeqCst);
                        failed_now.fetch_add(usize::from(failed), Ordering::SeqCst);
                        if let Some((score, text)) = record.body().and_then(|b| kind.score(b)) {
                            let mut b = best.lock().unwrap_or_else(|e| e.into_inner());
                            if score > *b {
                                *b = score;
                                job.progress.best(&text);
                            }
                        }
                        job.progress.advance();
                        Some(record)
                    }
                    Err(e) => {
                        *write_error.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                        cancel.store(true, Ordering::SeqCst);
                        None
                    }
                }
            };
            match earlier {
                None => pending.par_iter().for_each(|case| {
                    execute(case, &[]);
                }),
                Some(earlier) => lanes::run_lanes(kind, &mine, earlier, &execute)?,
            }
            Ok(())
        });
        drop(stop_flushing);
        built
    });
    job.progress.finish();
    let flushed = writer
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .flush();
    built?;
    if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    flushed?;
    let computed = computed.into_inner();
    let interrupted = reused + computed < mine_count;
    let (failed, table) = if interrupted {
        write_manifest(
            dir,
            &Manifest {
                state: RunState::Interrupted,
                ..manifest
            },
        )?;
        (failed_now.into_inner(), None)
    } else {
        let finalised = pool.install(|| write_final(kind, common, &[results], dir))?;
        complete(dir, manifest)?;
        (finalised.failed, Some(finalised.table))
    };
    Ok(RunReport {
        planned: mine_count,
        reused,
        computed,
        failed,
        interrupted,
        table,
    })
}

/// Computes one case into its JSON line and its record. A body with a
/// non-finite number becomes a failed case naming the field.
fn run_case<K: Kind>(
    kind: &K,
    context: &RunContext<'_>,
    shared: &K::Shared,
    case: &Case<K::Item>,
    history: &[Record<K::Body>],
) -> Result<(String, Record<K::Body>), StudyError> {
    let variant = context.common.variant(case.variant).ok_or_else(|| {
        StudyError::Failure(format!(
            "internal: case {} has no feasible variant {}",
            case.index, case.variant
        ))
    })?;
    let header = Header::new(case.index, variant, K::HEADER_DESCRIPTORS);
    let outcome = match kind.run_in_lane(context, shared, variant, &case.item, history) {
        Err(error) => Outcome::Failed { error },
        Ok(body) => Outcome::Done(body),
    };
    let record = Record { header, outcome };
    let line = to_line(&record)?;
    // serde_json writes a non-finite number as null, and bodies hold no
    // other null: the text is the cheap test, a walk over the body's value
    // names the field (a string holding "null" passes it).
    if let (true, Outcome::Done(body)) = (line.contains("null"), &record.outcome) {
        let value = serde_json::to_value(body).map_err(|e| {
            StudyError::Failure(format!("internal: a record does not serialise: {e}"))
        })?;
        if let Some(field) = first_null(&value, "") {
            let failed = Record::<K::Body> {
                header: record.header,
                outcome: Outcome::Failed {
                    error: format!("the result is not finite: {field} (NaN or infinite)"),
                },
            };
            return Ok((to_line(&failed)?, failed));
        }
    }
    Ok((line, record))
}

/// The JSON line of an infeasible design's case: the header (with the
/// design's descriptors if `describe`), `feasible` false, the rule, and
/// which case it is.
fn infeasible_line(
    common: &Common,
    case: &InfeasibleCase,
    describe: bool,
) -> Result<String, StudyError> {
    let variant = common.infeasible_variant(case.variant).ok_or_else(|| {
        StudyError::Failure(format!(
            "internal: case {} has no infeasible variant {}",
            case.index, case.variant
        ))
    })?;
    let record: Record<()> = Record {
        header: Header::infeasible(case.index, variant, describe),
        outcome: Outcome::Infeasible {
            feasible: NotFeasible,
            infeasible: variant.reason.clone(),
            at: case.at.clone(),
        },
    };
    to_line(&record)
}

/// Longest a finished record waits in the writer's buffer before it is
/// handed to the system.
const FLUSH_INTERVAL: Duration = Duration::from_millis(100);

/// Most worker threads a run may ask for: far above any machine's cores,
/// low enough that a typo cannot exhaust the process table.
pub const MAX_THREADS: usize = 1024;

fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, StudyError> {
    if let Some(n) = threads {
        if n == 0 || n > MAX_THREADS {
            return Err(StudyError::Request(format!(
                "--threads: must be in 1..={MAX_THREADS}, got {n}"
            )));
        }
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| StudyError::Request(format!("thread pool: {e}")))
}

/// Refuses, before anything is written into it, a folder that holds a file
/// no run writes (checked again under the lock by [`prepare_dir`]).
fn refuse_foreign(dir: &Path) -> Result<(), StudyError> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !is_run_file(&name) && read_manifest(dir)?.is_none() {
            return Err(StudyError::Output {
                dir: dir.to_path_buf(),
                message: format!(
                    "is not empty and has no {MANIFEST}: not a spamd output folder ({name} is not a spamd file), refusing to write into it"
                ),
            });
        }
    }
    Ok(())
}

/// Checks the folder can take this run and writes the starting manifest.
/// The caller holds the folder's lock. A folder that holds only what a run
/// writes (a study copy, records, temporary files) but no manifest, as a
/// death in the first milliseconds or a deleted manifest leaves it, is
/// taken up again with `--resume` when its study is the same.
fn prepare_dir(
    dir: &Path,
    text: &str,
    common: &Common,
    case_count: usize,
    planned: usize,
    options: &RunOptions,
) -> Result<Manifest, StudyError> {
    let input_hashes: Vec<String> = common.inputs.iter().map(|i| i.sha256.clone()).collect();
    let hash = content_hash(text, &input_hashes);
    let out_err = |message: String| StudyError::Output {
        dir: dir.to_path_buf(),
        message,
    };
    if options.force {
        clear_run(dir)?;
    }
    let previous = match read_manifest(dir)? {
        None => {
            let mut records = false;
            for entry in fs::read_dir(dir).map_err(|e| StudyError::io(dir, e))? {
                let name = entry
                    .map_err(|e| StudyError::io(dir, e))?
                    .file_name()
                    .to_string_lossy()
                    .into_owned();
                if !is_run_file(&name) {
                    return Err(out_err(format!(
                        "is not empty and has no {MANIFEST}: not a spamd output folder ({name} is not a spamd file), refusing to write into it"
                    )));
                }
                if name == RESULTS_JSONL {
                    records = fs::metadata(dir.join(&name)).is_ok_and(|m| m.len() > 0);
                }
            }
            if records {
                if !options.resume {
                    return Err(out_err(format!(
                        "holds records but no {MANIFEST} (a run died or the manifest was deleted): pass --resume to rebuild it and continue"
                    )));
                }
                let copy = dir.join(STUDY_COPY);
                let theirs = fs::read_to_string(&copy).map(|t| content_hash(&t, &input_hashes));
                if theirs.as_ref().is_ok_and(|h| *h != hash) || theirs.is_err() {
                    return Err(out_err(format!(
                        "holds records but no {MANIFEST}, and its {STUDY_COPY} is missing or of another study: refusing to mix results; use a new --out"
                    )));
                }
            }
            None
        }
        Some(_) if !options.resume => {
            return Err(out_err(
                "already holds a spamd run: pass --resume to continue it, --force to delete it and start again, or choose another --out"
                    .into(),
            ))
        }
        Some(m) => {
            m.check_record_version(dir)?;
            if m.study_sha256 != hash {
                return Err(out_err(format!(
                    "was started from a different study (sha256 {} there, {} now, of the study's content, not layout, and of every input file it reads: a changed WAMIT, NetCDF or spectrum file counts): refusing to mix results; use a new --out",
                    m.study_sha256, hash
                )));
            }
            if m.shard != options.shard {
                let show =
                    |s: Option<Shard>| s.map_or("no shard".to_string(), |s| format!("shard {s}"));
                return Err(out_err(format!(
                    "holds {}, this run asks for {}",
                    show(m.shard),
                    show(options.shard)
                )));
            }
            Some(m)
        }
    };
    write_inputs(dir, &common.inputs)?;
    write_atomic(&dir.join(STUDY_COPY), text.as_bytes())?;
    let manifest = Manifest {
        spamd_version: env!("CARGO_PKG_VERSION").into(),
        study_name: common.name.clone(),
        study_sha256: hash,
        case_count,
        shard: options.shard,
        planned_cases: planned,
        started_at: previous.map_or_else(now_rfc3339, |m| m.started_at),
        finished_at: None,
        state: RunState::Running,
        record_version: RECORD_VERSION,
    };
    write_manifest(dir, &manifest)?;
    Ok(manifest)
}

/// Marks the folder complete.
pub(crate) fn complete(dir: &Path, manifest: Manifest) -> Result<(), StudyError> {
    write_manifest(
        dir,
        &Manifest {
            state: RunState::Complete,
            finished_at: Some(now_rfc3339()),
            ..manifest
        },
    )
}
