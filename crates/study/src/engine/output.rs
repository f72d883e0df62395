//! The output folder: `study.json` (the study file as run), `manifest.json`,
//! `results.jsonl` (one record per finished case, appended as cases finish
//! and handed to the system within 0.1 s), and at the end `results.csv`
//! and `summary.json`.
//! Final files are sorted by case index, so their content does not depend on
//! thread count, scheduling, interruptions or sharding.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};

use super::record::RECORD_VERSION;
use super::shard::Shard;
use crate::error::StudyError;

/// File names inside an output folder.
pub const MANIFEST: &str = "manifest.json";
/// The study file as run.
pub const STUDY_COPY: &str = "study.json";
/// One JSON record per line.
pub const RESULTS_JSONL: &str = "results.jsonl";
/// The records as rows of scalar columns (`engine::csv`).
pub const RESULTS_CSV: &str = "results.csv";
/// Copies of the input files a study reads (WAMIT files).
pub const INPUTS_DIR: &str = "inputs";
/// Per-study summary.
pub const SUMMARY: &str = "summary.json";

/// State of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Started, not finished (or killed).
    Running,
    /// Stopped on request; resumable.
    Interrupted,
    /// Every planned case is in the results.
    Complete,
}

impl RunState {
    /// The name as written in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            RunState::Running => "running",
            RunState::Interrupted => "interrupted",
            RunState::Complete => "complete",
        }
    }
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Version of spamd that wrote the folder.
    pub spamd_version: String,
    /// Study name.
    pub study_name: String,
    /// SHA-256 of the study's parsed content ([`study_hash`]).
    pub study_sha256: String,
    /// Cases in the whole study.
    pub case_count: usize,
    /// The shard this folder holds, if any.
    pub shard: Option<Shard>,
    /// Cases this folder is to hold.
    pub planned_cases: usize,
    /// Start of the first run, RFC 3339 UTC.
    pub started_at: String,
    /// End of the run that completed it, RFC 3339 UTC.
    pub finished_at: Option<String>,
    /// Run state.
    pub state: RunState,
    /// Record layout version of `results.jsonl` (absent before version 2).
    #[serde(default = "first_record_version")]
    pub record_version: u32,
}

fn first_record_version() -> u32 {
    1
}

impl Manifest {
    /// An error unless the folder's records have this build's layout.
    pub fn check_record_version(&self, dir: &Path) -> Result<(), StudyError> {
        if self.record_version == RECORD_VERSION {
            return Ok(());
        }
        Err(StudyError::Output {
            dir: dir.to_path_buf(),
            message: format!(
                "holds records of layout version {} (spamd {}); this spamd {} reads and writes version {RECORD_VERSION}: run the study again into a new --out",
                self.record_version,
                self.spamd_version,
                env!("CARGO_PKG_VERSION")
            ),
        })
    }
}

/// The hash a study is compared by: SHA-256 of its parsed content
/// (keys sorted, no whitespace), so reindenting or reordering keys is the
/// same study; text that does not parse is hashed as bytes.
pub(crate) fn study_hash(text: &str) -> String {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match serde_json::from_str::<Value>(text) {
        Ok(v) => sha256_hex(numbers_as_f64(v).to_string().as_bytes()),
        Err(_) => sha256_hex(text.as_bytes()),
    }
}

/// The hash a run is compared by: the study's [`study_hash`], and with
/// input files (a `wamit` source's) their SHA-256 too, so a changed input
/// file is a changed study.
pub(crate) fn content_hash(text: &str, input_sha256: &[String]) -> String {
    let study = study_hash(text);
    if input_sha256.is_empty() {
        return study;
    }
    sha256_hex(format!("{study} {}", input_sha256.join(" ")).as_bytes())
}

/// `v` with every number as an f64, so that `17` and `17.0` are the same
/// study.
fn numbers_as_f64(v: Value) -> Value {
    match v {
        Value::Number(n) => n
            .as_f64()
            .and_then(serde_json::Number::from_f64)
            .map_or(Value::Number(n), Value::Number),
        Value::Array(a) => Value::Array(a.into_iter().map(numbers_as_f64).collect()),
        Value::Object(m) => {
            Value::Object(m.into_iter().map(|(k, x)| (k, numbers_as_f64(x))).collect())
        }
        other => other,
    }
}

/// True for the names a run writes into its folder (finished or not).
pub(crate) fn is_run_file(name: &str) -> bool {
    [
        MANIFEST,
        STUDY_COPY,
        RESULTS_JSONL,
        RESULTS_CSV,
        SUMMARY,
        super::lock::LOCK,
        "figures",
        INPUTS_DIR,
    ]
    .contains(&name)
        || ["study.tmp", "manifest.tmp"].contains(&name)
        || [".sorting", ".writing"].iter().any(|s| name.ends_with(s))
}

/// Deletes what a run wrote into `dir` (for `--force`), leaving the lock
/// (held by the caller) and any file a run does not write.
pub(crate) fn clear_run(dir: &Path) -> Result<(), StudyError> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries {
        let entry = entry.map_err(|e| StudyError::io(dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !is_run_file(&name) || name == super::lock::LOCK {
            continue;
        }
        let path = entry.path();
        remove_entry(&path).map_err(|e| StudyError::io(&path, e))?;
    }
    Ok(())
}

/// SHA-256 of `bytes` as hex.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Now as RFC 3339 UTC, seconds precision.
pub(crate) fn now_rfc3339() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()
}

fn io<T>(path: &Path, r: std::io::Result<T>) -> Result<T, StudyError> {
    r.map_err(|e| StudyError::io(path, e))
}

/// Reads `manifest.json` of `dir`, if present.
pub(crate) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, StudyError> {
    let path = dir.join(MANIFEST);
    if !path.exists() {
        return Ok(None);
    }
    let text = io(&path, fs::read_to_string(&path))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| StudyError::Output {
            dir: dir.to_path_buf(),
            message: format!("{MANIFEST} is not a spamd manifest ({e})"),
        })
}

/// Writes a file atomically (temporary file, then rename).
pub(crate) fn write_atomic(path: &Path, content: &[u8]) -> Result<(), StudyError> {
    let tmp = path.with_extension("tmp");
    {
        let mut f = io(&tmp, File::create(&tmp))?;
        io(&tmp, f.write_all(content))?;
        io(&tmp, f.sync_all())?;
    }
    io(path, fs::rename(&tmp, path))
}

/// Writes the copies of a study's input files into `dir/inputs/`: the
/// bytes validation read and hashed, so the copy is what the run used.
pub(crate) fn write_inputs(
    dir: &Path,
    inputs: &[crate::study::common::InputFile],
) -> Result<(), StudyError> {
    if inputs.is_empty() {
        return Ok(());
    }
    let folder = dir.join(INPUTS_DIR);
    io(&folder, fs::create_dir_all(&folder))?;
    for input in inputs {
        write_atomic(&folder.join(&input.name), &input.bytes)?;
    }
    Ok(())
}

/// Removes the file or folder `path`.
fn remove_entry(path: &Path) -> std::io::Result<()> {
    if path.is_dir() {
        fs::remove_dir_all(path)
    } else {
        fs::remove_file(path)
    }
}

/// Writes `manifest.json`.
pub(crate) fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), StudyError> {
    let text = serde_json::to_string_pretty(m).expect("manifest serialises") + "\n";
    write_atomic(&dir.join(MANIFEST), text.as_bytes())
}

/// Appends records to `results.jsonl`, one line each, through a buffer
/// that [`RecordWriter::flush`] hands to the system.
pub(crate) struct RecordWriter {
    path: PathBuf,
    out: BufWriter<File>,
    line: Vec<u8>,
    /// A write failed: the buffer may hold part of a line, so nothing more
    /// is written (a later line would join it into one torn line).
    failed: bool,
}

/// Bytes of records a [`RecordWriter`] holds before it writes them.
const RECORD_BUFFER_BYTES: usize = 256 << 10;

impl RecordWriter {
    /// Opens `results.jsonl` of `dir` for appending.
    pub fn open(dir: &Path) -> Result<Self, StudyError> {
        let path = dir.join(RESULTS_JSONL);
        let file = io(
            &path,
            OpenOptions::new().create(true).append(true).open(&path),
        )?;
        Ok(Self {
            path,
            out: BufWriter::with_capacity(RECORD_BUFFER_BYTES, file),
            line: Vec::new(),
            failed: false,
        })
    }

    /// Appends one record line (without its newline). It reaches the
    /// system at the next [`RecordWriter::flush`] or when the buffer fills
    /// (a system call per record was a tenth of a fast sweep's run).
    pub fn append(&mut self, line: &str) -> Result<(), StudyError> {
        self.line.clear();
        self.line.extend_from_slice(line.as_bytes());
        self.line.push(b'\n');
        self.guarded(|out, line| out.write_all(line))
    }

    /// Hands the records appended so far to the system, where a killed
    /// process no longer loses them.
    pub fn flush(&mut self) -> Result<(), StudyError> {
        self.guarded(|out, _| out.flush())
    }

    /// Runs `op` on the buffer (with the line being appended), unless an
    /// earlier write failed; a failure stops every later write.
    fn guarded(
        &mut self,
        op: impl FnOnce(&mut BufWriter<File>, &[u8]) -> std::io::Result<()>,
    ) -> Result<(), StudyError> {
        if self.failed {
            return Err(StudyError::Output {
                dir: self.path.parent().unwrap_or(&self.path).to_path_buf(),
                message: format!(
                    "{RESULTS_JSONL}: an earlier write failed; nothing more is written"
                ),
            });
        }
        let result = op(&mut self.out, &self.line);
        self.failed = result.is_err();
        io(&self.path, result)
    }
}

/// One record as one line of JSON.
pub(crate) fn to_line<T: Serialize>(record: &T) -> Result<String, StudyError> {
    serde_json::to_string(record)
        .map_err(|e| StudyError::Failure(format!("internal: a record does not serialise: {e}")))
}

/// A 128-bit hash of the shape of a JSON line as serde_json writes it
/// (compact): its keys and structure with every string value, number and
/// literal replaced by its kind. Two lines of one shape give the same CSV
/// columns (`engine::csv`). Strings are told from keys by the `:` after
/// them; escapes inside strings are skipped.
pub(crate) fn shape_key(line: &[u8]) -> u128 {
    use std::hash::BuildHasher;
    // The shape as bytes, hashed once by two independently seeded 64-bit
    // hashes: a collision of both between two of a study's shapes is not a
    // practical concern (and no shape comes from an adversary).
    let mut shape = Vec::with_capacity(line.len() / 2);
    let mut i = 0;
    while i < line.len() {
        match line[i] {
            b'"' => {
                let start = i;
                i += 1;
                while i < line.len() && line[i] != b'"' {
                    i += if line[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
                if line.get(i) == Some(&b':') {
                    shape.extend_from_slice(&line[start..i]);
                } else {
                    shape.push(b's');
                }
            }
            b'-' | b'0'..=b'9' => {
                while i < line.len() && !matches!(line[i], b',' | b']' | b'}') {
                    i += 1;
                }
                shape.push(b'n');
            }
            b't' | b'f' => {
                while i < line.len() && line[i].is_ascii_alphabetic() {
                    i += 1;
                }
                shape.push(b'b');
            }
            b'n' => {
                i += 4;
                shape.push(b'z');
            }
            c => {
                shape.push(c);
                i += 1;
            }
        }
    }
    let hash = |seed: u64| foldhash::quality::FixedState::with_seed(seed).hash_one(&shape[..]);
    (u128::from(hash(0x5350_414d_4431)) << 64) | u128::from(hash(0x7368_6170_6532))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dotted key paths of a line, array entries by index: what its
    /// shape decides.
    fn columns(line: &str) -> std::collections::BTreeSet<String> {
        fn walk(path: String, v: &Value, out: &mut std::collections::BTreeSet<String>) {
            match v {
                Value::Object(m) => m
                    .iter()
                    .for_each(|(k, x)| walk(format!("{path}.{k}"), x, out)),
                Value::Array(a) => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, x)| walk(format!("{path}.{i}"), x, out)),
                leaf => {
                    out.insert(format!("{path}:{}", leaf.is_number()));
                }
            }
        }
        let mut out = std::collections::BTreeSet::new();
        walk(
            String::new(),
            &serde_json::from_str(line).unwrap(),
            &mut out,
        );
        out
    }

    /// Lines of one shape have one key and the same columns; a renamed
    /// key, another array length or a null in a phasor is another shape
    /// (and other columns); a string value holding quotes, colons and
    /// braces is just a string.
    #[test]
    fn prop_lines_of_one_shape_flatten_to_the_same_columns() {
        let base =
            r#"{"case":1,"power_w":2.5,"velocity":[1.0,-2e-3],"note":"a","ok":true,"l":[1,2,3]}"#;
        let same = [
            r#"{"case":7,"power_w":-1e300,"velocity":[0.0,3.0],"note":"x\":{,}]","ok":false,"l":[4,5,6]}"#,
        ];
        let other = [
            r#"{"case":1,"power_W":2.5,"velocity":[1.0,-2e-3],"note":"a","ok":true,"l":[1,2,3]}"#,
            r#"{"case":1,"power_w":2.5,"velocity":[1.0,-2e-3,4.0],"note":"a","ok":true,"l":[1,2,3]}"#,
            r#"{"case":1,"power_w":2.5,"velocity":[null,-2e-3],"note":"a","ok":true,"l":[1,2,3]}"#,
            r#"{"case":1,"power_w":2.5,"velocity":[1.0,-2e-3],"note":"a","ok":true,"l":[1,2]}"#,
        ];
        let key = |l: &str| shape_key(l.as_bytes());
        for l in same {
            assert_eq!(key(l), key(base), "{l}");
            assert_eq!(columns(l), columns(base), "{l}");
        }
        for l in other {
            assert_ne!(key(l), key(base), "{l}");
            assert_ne!(columns(l), columns(base), "{l}");
        }
    }
}
