//! Executing a study: plan on one thread, run the missing cases of this
//! shard on a rayon pool, append each record as it finishes, and finalise
//! sorted output. Resumable after a crash, kill or interrupt; shards merge
//! into exactly what a single run writes.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;
use serde_json::Value;

use crate::domain::Study;
use crate::error::StudyError;
use crate::execute::run_case;
use crate::hydro_bank::HydroBank;
use crate::output::*;
use crate::plan::{plan, Case, Shard};
use crate::summary::summarise;
use crate::validate::parse_study;

/// Receives progress; the CLI draws it. Calls come from worker threads.
pub trait Progress: Sync {
    /// The run is about to execute `pending` cases of `planned` (the rest
    /// were already on disk).
    fn start(&self, planned: usize, pending: usize);
    /// One more case finished.
    fn advance(&self);
    /// Execution ended (completed or interrupted).
    fn finish(&self);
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
    /// Run only this shard.
    pub shard: Option<Shard>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunReport {
    /// Cases this folder holds when complete.
    pub planned: usize,
    /// Cases found on disk at the start (resume).
    pub reused: usize,
    /// Cases computed by this run.
    pub computed: usize,
    /// Cases whose record has `"status": "error"`.
    pub failed: usize,
    /// True if stopped by the cancel flag before finishing.
    pub interrupted: bool,
}

/// Validates `text` (named `file` in errors) and runs it into `options.out_dir`.
/// Stops between cases once `cancel` is set; finished cases stay on disk.
pub fn run_study(
    text: &str,
    file: &str,
    options: &RunOptions,
    progress: &dyn Progress,
    cancel: &AtomicBool,
) -> Result<RunReport, StudyError> {
    let study = parse_study(text, file)?;
    let all = plan(&study);
    let mine: Vec<Case> = all
        .iter()
        .copied()
        .filter(|c| options.shard.is_none_or(|s| s.owns(c.index)))
        .collect();
    let pool = thread_pool(options.threads)?;
    let dir = &options.out_dir;
    let manifest = prepare_dir(dir, text, &study, all.len(), mine.len(), options)?;
    let existing = load_records(dir)?;
    let mut done: BTreeMap<usize, Value> = BTreeMap::new();
    let owned: std::collections::HashSet<usize> = mine.iter().map(|c| c.index).collect();
    for r in existing {
        let idx = r["case"].as_u64().unwrap_or(u64::MAX) as usize;
        if !owned.contains(&idx) || done.insert(idx, r).is_some() {
            return Err(StudyError::Output {
                dir: dir.clone(),
                message: format!(
                    "{RESULTS_JSONL} holds case {idx}, which this run does not own or holds twice"
                ),
            });
        }
    }
    let reused = done.len();
    let pending: Vec<Case> = mine
        .iter()
        .copied()
        .filter(|c| !done.contains_key(&c.index))
        .collect();

    progress.start(mine.len(), pending.len());
    let writer = Mutex::new(RecordWriter::open(dir)?);
    let write_error: Mutex<Option<StudyError>> = Mutex::new(None);
    let fresh: Mutex<Vec<Value>> = Mutex::new(Vec::with_capacity(pending.len()));
    let built = pool.install(|| -> Result<(), StudyError> {
        let bank = HydroBank::build(&study)
            .map_err(|e| StudyError::Request(format!("hydrodynamics: {e}")))?;
        pending.par_iter().for_each(|case| {
            if cancel.load(Ordering::SeqCst) {
                return;
            }
            let record = run_case(&study, case, &bank);
            let mut w = writer.lock().expect("writer lock");
            match w.append(&record) {
                Ok(()) => {
                    fresh.lock().expect("records lock").push(record);
                    progress.advance();
                }
                Err(e) => {
                    *write_error.lock().expect("error lock") = Some(e);
                    cancel.store(true, Ordering::SeqCst);
                }
            }
        });
        Ok(())
    });
    progress.finish();
    built?;
    if let Some(e) = write_error.into_inner().expect("error lock") {
        return Err(e);
    }
    let fresh = fresh.into_inner().expect("records lock");
    let computed = fresh.len();
    for r in fresh {
        done.insert(r["case"].as_u64().expect("case index") as usize, r);
    }
    let interrupted = done.len() < mine.len();
    let records: Vec<Value> = done.into_values().collect();
    let failed = records.iter().filter(|r| r["status"] == "error").count();
    if interrupted {
        write_manifest(
            dir,
            &Manifest {
                state: RunState::Interrupted,
                ..manifest
            },
        )?;
    } else {
        finalise(dir, &study, &records, manifest)?;
    }
    Ok(RunReport {
        planned: mine.len(),
        reused,
        computed,
        failed,
        interrupted,
    })
}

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

/// Checks the folder can take this run and writes the starting manifest.
fn prepare_dir(
    dir: &Path,
    text: &str,
    study: &Study,
    case_count: usize,
    planned: usize,
    options: &RunOptions,
) -> Result<Manifest, StudyError> {
    let hash = sha256_hex(text.as_bytes());
    let out_err = |message: String| StudyError::Output {
        dir: dir.to_path_buf(),
        message,
    };
    let previous = if dir.exists() {
        let prev = read_manifest(dir)?;
        let non_empty = fs::read_dir(dir)
            .map_err(|e| StudyError::io(dir, e))?
            .next()
            .is_some();
        match (&prev, non_empty) {
            (None, true) => {
                return Err(out_err(format!(
                    "is not empty and has no {MANIFEST}: not a spamd output folder, refusing to write into it"
                )))
            }
            (Some(_), _) if !options.resume => {
                return Err(out_err("already holds a spamd run: pass --resume to continue it, or choose another --out".into()))
            }
            (Some(m), _) if m.study_sha256 != hash => {
                return Err(out_err(format!(
                    "was started from a different study file (sha256 {} there, {} now): refusing to mix results; use a new --out",
                    m.study_sha256, hash
                )))
            }
            (Some(m), _) if m.shard != options.shard => {
                return Err(out_err(format!("holds shard {:?}, this run asks for {:?}", m.shard, options.shard)))
            }
            _ => prev,
        }
    } else {
        fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
        None
    };
    write_atomic(&dir.join(STUDY_COPY), text.as_bytes())?;
    let manifest = Manifest {
        spamd_version: env!("CARGO_PKG_VERSION").into(),
        study_name: study.name.clone(),
        study_sha256: hash,
        case_count,
        shard: options.shard,
        planned_cases: planned,
        started_at: previous.map_or_else(now_rfc3339, |m| m.started_at),
        finished_at: None,
        state: RunState::Running,
    };
    write_manifest(dir, &manifest)?;
    Ok(manifest)
}

/// Writes the sorted final files and the completed manifest.
fn finalise(
    dir: &Path,
    study: &Study,
    records: &[Value],
    manifest: Manifest,
) -> Result<(), StudyError> {
    write_atomic(&dir.join(RESULTS_JSONL), jsonl(records).as_bytes())?;
    write_atomic(&dir.join(RESULTS_CSV), csv(records)?.as_bytes())?;
    let summary = serde_json::to_string_pretty(&summarise(study, records))
        .expect("summary serialises")
        + "\n";
    write_atomic(&dir.join(SUMMARY), summary.as_bytes())?;
    write_manifest(
        dir,
        &Manifest {
            state: RunState::Complete,
            finished_at: Some(now_rfc3339()),
            ..manifest
        },
    )
}

/// Merges complete shard folders of one study into `out`, writing exactly
/// what a single unsharded run writes.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<RunReport, StudyError> {
    if inputs.is_empty() {
        return Err(StudyError::Merge("name at least one shard folder".into()));
    }
    let mut manifests = Vec::new();
    for d in inputs {
        let m = read_manifest(d)?
            .ok_or_else(|| StudyError::Merge(format!("{}: no {MANIFEST}", d.display())))?;
        if m.state != RunState::Complete {
            return Err(StudyError::Merge(format!(
                "{}: run is {:?}, not complete: resume it first",
                d.display(),
                m.state
            )));
        }
        manifests.push(m);
    }
    let first = &manifests[0];
    for (d, m) in inputs.iter().zip(&manifests) {
        if m.study_sha256 != first.study_sha256 {
            return Err(StudyError::Merge(format!(
                "{}: a different study (sha256 {})",
                d.display(),
                m.study_sha256
            )));
        }
    }
    let text_path = inputs[0].join(STUDY_COPY);
    let text = fs::read_to_string(&text_path).map_err(|e| StudyError::io(&text_path, e))?;
    let study = parse_study(&text, &text_path.display().to_string())?;
    let total = plan(&study).len();
    let mut all: BTreeMap<usize, Value> = BTreeMap::new();
    for d in inputs {
        for r in load_records(d)? {
            let idx = r["case"].as_u64().expect("loaded records have a case") as usize;
            if all.insert(idx, r).is_some() {
                return Err(StudyError::Merge(format!(
                    "case {idx} appears in more than one input"
                )));
            }
        }
    }
    if let Some(missing) = (0..total).find(|i| !all.contains_key(i)) {
        return Err(StudyError::Merge(format!(
            "case {missing} of {total} is in none of the inputs: a shard is missing"
        )));
    }
    if out.exists()
        && fs::read_dir(out)
            .map_err(|e| StudyError::io(out, e))?
            .next()
            .is_some()
    {
        return Err(StudyError::Output {
            dir: out.to_path_buf(),
            message: "must be empty or not exist".into(),
        });
    }
    fs::create_dir_all(out).map_err(|e| StudyError::io(out, e))?;
    write_atomic(&out.join(STUDY_COPY), text.as_bytes())?;
    let started = manifests
        .iter()
        .map(|m| m.started_at.clone())
        .min()
        .expect("non-empty");
    let manifest = Manifest {
        spamd_version: env!("CARGO_PKG_VERSION").into(),
        study_name: study.name.clone(),
        study_sha256: first.study_sha256.clone(),
        case_count: total,
        shard: None,
        planned_cases: total,
        started_at: started,
        finished_at: None,
        state: RunState::Running,
    };
    let records: Vec<Value> = all.into_values().collect();
    let failed = records.iter().filter(|r| r["status"] == "error").count();
    finalise(out, &study, &records, manifest)?;
    Ok(RunReport {
        planned: total,
        reused: total,
        computed: 0,
        failed,
        interrupted: false,
    })
}
