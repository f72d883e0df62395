//! Merging complete shard folders of one study into exactly what a single
//! unsharded run writes.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::output::*;
use super::plan::plan;
use super::record::{Record, RECORD_VERSION};
use super::run::{finalise, RunReport};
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
    for d in inputs {
        let m = read_manifest(d)?
            .ok_or_else(|| StudyError::Merge(format!("{}: no {MANIFEST}", d.display())))?;
        m.check_record_version(d)?;
        if m.state != RunState::Complete {
            return Err(StudyError::Merge(format!(
                "{}: run is {}, not complete: resume it first",
                d.display(),
                m.state.name()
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
    Ok(manifests)
}

/// Merges the shards of `job` for `kind`.
pub(crate) fn merge<K: Kind>(
    kind: &K,
    common: &Common,
    job: &MergeJob<'_>,
) -> Result<RunReport, StudyError> {
    let total = plan(kind, common).len();
    let mut all: BTreeMap<usize, Record<K::Body>> = BTreeMap::new();
    for d in job.inputs {
        for r in load_records::<Record<K::Body>>(d)? {
            let idx = r.header.case;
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
    let out = job.out;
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
    let records: Vec<Record<K::Body>> = all.into_values().collect();
    let failed = records.iter().filter(|r| r.failed()).count();
    finalise(out, kind, common, &records, manifest)?;
    Ok(RunReport {
        planned: total,
        reused: total,
        computed: 0,
        failed,
        interrupted: false,
    })
}
