//! Merging complete shard folders of one study into exactly what a single
//! unsharded run writes.

use std::fs;
use std::path::{Path, PathBuf};

use super::finalise::write_final;
use super::output::*;
use super::plan::{plan, shard_key};
use super::record::RECORD_VERSION;
use super::run::{complete, RunReport};
use super::stream::{scan, sorted_entries};
use crate::error::StudyError;
use crate::kinds::kind::Kind;
use crate::study::common::Common;

/// A merge request: the shard folders, their manifests (checked complete
/// and of one study), the study text of the first and the output folder.
pub(crate) struct MergeJob<'a> {
    /// Shard folders.
    pub inputs: &'a [PathBuf],
    /// Their manifests, in the same order.
    pub manifests: &'a [Manifest],
    /// The study file's text.
    pub text: &'a str,
    /// Output folder (empty or absent).
    pub out: &'a Path,
}

/// Reads and checks the manifests of `inputs`: present, complete, one
/// study, this build's record layout.
pub(crate) fn shard_manifests(inputs: &[PathBuf]) -> Result<Vec<Manifest>, StudyError> {
    if inputs.is_empty() {
        return Err(StudyError::Merge("name at least one shard folder".into()));
    }
    let mut manifests = Vec::new();
    let mut incomplete = Vec::new();
    for d in inputs {
        let m = read_manifest(d)?
            .ok_or_else(|| StudyError::Merge(format!("{}: no {MANIFEST}", d.display())))?;
        m.check_record_version(d)?;
        if m.state != RunState::Complete {
            incomplete.push(format!(
                "{} ({}{})",
                d.display(),
                m.state.name(),
                if m.state == RunState::Running {
                    ": still running, or its process died"
                } else {
                    ""
                }
            ));
        }
        manifests.push(m);
    }
    if !incomplete.is_empty() {
        return Err(StudyError::Merge(format!(
            "not complete: {}; resume each with `spamd run STUDY --out DIR --shard K/N --resume`",
            incomplete.join(", ")
        )));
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
    Ok(manifests)
}

/// Merges the shards of `job` for `kind`: every shard's study matches its
/// manifest's hash, every record belongs to its shard and to the plan, and
/// together they hold every case exactly once.
pub(crate) fn merge<K: Kind>(
    kind: &K,
    common: &Common,
    job: &MergeJob<'_>,
) -> Result<RunReport, StudyError> {
    let planned = plan(kind, common);
    let total = planned.len();
    // What a shard owns of each case (a lane's cases go together).
    let mut keys: Vec<usize> = (0..total).collect();
    for c in &planned.cases {
        keys[c.index] = shard_key(kind, c);
    }
    drop(planned);
    let mut inputs = Vec::new();
    for (d, m) in job.inputs.iter().zip(job.manifests) {
        let copy = d.join(STUDY_COPY);
        let text = fs::read_to_string(&copy).map_err(|e| StudyError::io(&copy, e))?;
        let mut input_hashes = Vec::new();
        for input in &common.inputs {
            let p = d.join(INPUTS_DIR).join(&input.name);
            let bytes = fs::read(&p).map_err(|e| StudyError::io(&p, e))?;
            input_hashes.push(sha256_hex(&bytes));
        }
        let hash = content_hash(&text, &input_hashes);
        if hash != m.study_sha256 {
            return Err(StudyError::Merge(format!(
                "{}: its {STUDY_COPY} or inputs were changed after the run (sha256 {hash} there, {} in its {MANIFEST})",
                d.display(),
                m.study_sha256
            )));
        }
        if m.case_count != total {
            return Err(StudyError::Merge(format!(
                "{}: its manifest plans {} cases, the study {total}",
                d.display(),
                m.case_count
            )));
        }
        let results = d.join(RESULTS_JSONL);
        for e in scan(&results, 0, false)? {
            let owned = m
                .shard
                .is_none_or(|s| keys.get(e.case).is_some_and(|&k| s.owns(k)));
            if e.case >= total || !owned {
                return Err(StudyError::Merge(format!(
                    "{}: holds case {}, which is not {} of this {total}-case study",
                    d.display(),
                    e.case,
                    m.shard
                        .map_or("a case".to_string(), |s| format!("a case of shard {s}"))
                )));
            }
        }
        inputs.push(results);
    }
    let entries = sorted_entries(&inputs).map_err(|e| match e {
        StudyError::Output { message, .. } => {
            StudyError::Merge(format!("{message} across the inputs"))
        }
        other => other,
    })?;
    if let Some(missing) = (0..total).find(|&i| entries.get(i).is_none_or(|e| e.case != i)) {
        return Err(StudyError::Merge(format!(
            "case {missing} of {total} is in none of the inputs: a shard is missing"
        )));
    }
    drop(entries);
    let out = job.out;
    let _lock = super::lock::acquire(out)?;
    if fs::read_dir(out)
        .map_err(|e| StudyError::io(out, e))?
        .filter_map(Result::ok)
        .any(|e| e.file_name() != super::lock::LOCK)
    {
        return Err(StudyError::Output {
            dir: out.to_path_buf(),
            message: "(--out) must be empty or not exist".into(),
        });
    }
    write_inputs(out, &common.inputs)?;
    write_atomic(&out.join(STUDY_COPY), job.text.as_bytes())?;
    let started = job
        .manifests
        .iter()
        .map(|m| m.started_at.clone())
        .min()
        .unwrap_or_else(now_rfc3339);
    let manifest = Manifest {
        spamd_version: env!("CARGO_PKG_VERSION").into(),
        study_name: common.name.clone(),
        study_sha256: job.manifests[0].study_sha256.clone(),
        case_count: total,
        shard: None,
        planned_cases: total,
        started_at: started,
        finished_at: None,
        state: RunState::Running,
        record_version: RECORD_VERSION,
    };
    write_manifest(out, &manifest)?;
    // A record damaged after its case index is found only here: the folder,
    // empty before, is emptied again so that the merge can be retried (its
    // error, not the clean-up's, is the one to report).
    let finalised = write_final(kind, common, &inputs, out).inspect_err(|_| {
        let _ = clear_run(out);
    })?;
    complete(out, manifest)?;
    Ok(RunReport {
        planned: total,
        reused: total,
        computed: 0,
        failed: finalised.failed,
        interrupted: false,
        table: Some(finalised.table),
    })
}
