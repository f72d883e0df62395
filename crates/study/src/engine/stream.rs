//! Records on disk, streamed: the case indices of a results file (with a
//! torn last line repaired), and every record of one or more results files
//! in case order through an index of byte offsets. Memory grows with the
//! number of cases only by the index (32 bytes a case), never by the
//! records themselves.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::output::RESULTS_JSONL;
use crate::error::StudyError;

/// Just the case index of a record line.
#[derive(Deserialize)]
struct CaseOnly {
    case: usize,
}

fn corrupt(path: &Path, line: usize) -> StudyError {
    StudyError::Output {
        dir: path.parent().unwrap_or(path).to_path_buf(),
        message: format!(
            "{RESULTS_JSONL} line {line} is not a result record: the folder is corrupt"
        ),
    }
}

/// The case index of a record line as spamd writes it (`{"case":N,` first
/// and `}` last) without parsing the rest, which the final files parse in
/// full; `None` for any other line (read by serde_json instead).
fn case_of(line: &[u8]) -> Option<usize> {
    let rest = line.strip_prefix(b"{\"case\":")?;
    let digits = rest.iter().take_while(|b| b.is_ascii_digit()).count();
    if digits == 0 || rest.get(digits) != Some(&b',') || line.last() != Some(&b'}') {
        return None;
    }
    std::str::from_utf8(&rest[..digits]).ok()?.parse().ok()
}

/// Where one record sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Entry {
    /// Its case index.
    pub case: usize,
    /// Which of the files.
    pub file: usize,
    /// Byte offset of its line.
    pub offset: u64,
    /// Length of its line without the newline.
    pub len: usize,
}

/// What a scan hands a block of lines to: each with its entry.
pub(crate) type LineVisitor<'a> = dyn FnMut(&[(Entry, &[u8])]) + 'a;

/// A scan hands its lines to its visitor about this many bytes at a time.
const SCAN_BLOCK_BYTES: usize = 4 << 20;

/// The entries of `path` in file order. A torn last line (no newline, from
/// a kill mid-write) is cut off the file when `repair`, else an error; a
/// line elsewhere without a case index is corruption (a damaged record
/// with one is found when the final files parse it).
pub(crate) fn scan(path: &Path, file: usize, repair: bool) -> Result<Vec<Entry>, StudyError> {
    scan_with(path, file, repair, &mut |_| {})
}

/// As [`scan`], also handing every complete line (with its entry) to
/// `visit`, a block of lines at a time in file order, so that one read of
/// the file serves both.
pub(crate) fn scan_with(
    path: &Path,
    file: usize,
    repair: bool,
    visit: &mut LineVisitor<'_>,
) -> Result<Vec<Entry>, StudyError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let f = File::open(path).map_err(|e| StudyError::io(path, e))?;
    let mut reader = BufReader::new(f);
    let mut entries = Vec::new();
    let mut offset = 0u64;
    // The block's lines: their entries and where each starts in `block`.
    let mut block = Vec::new();
    let mut held: Vec<(Entry, usize)> = Vec::new();
    let mut line_no = 0;
    let flush = |block: &[u8], held: &[(Entry, usize)], visit: &mut LineVisitor<'_>| {
        let lines: Vec<(Entry, &[u8])> = held
            .iter()
            .map(|&(e, start)| (e, &block[start..start + e.len]))
            .collect();
        if !lines.is_empty() {
            visit(&lines);
        }
    };
    loop {
        let start = block.len();
        let n = reader
            .read_until(b'\n', &mut block)
            .map_err(|e| StudyError::io(path, e))?;
        if n == 0 {
            break;
        }
        line_no += 1;
        let complete = block.last() == Some(&b'\n');
        let body = &block[start..start + n - usize::from(complete)];
        let case = case_of(body).map_or_else(
            || serde_json::from_slice::<CaseOnly>(body).map(|c| c.case),
            Ok,
        );
        match case {
            Ok(case) if complete => {
                let e = Entry {
                    case,
                    file,
                    offset,
                    len: body.len(),
                };
                entries.push(e);
                held.push((e, start));
            }
            _ => {
                // Only the last line may be torn.
                let mut rest = Vec::new();
                reader
                    .read_to_end(&mut rest)
                    .map_err(|e| StudyError::io(path, e))?;
                if !rest.is_empty() || !repair {
                    return Err(corrupt(path, line_no));
                }
                let f = OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(|e| StudyError::io(path, e))?;
                f.set_len(offset).map_err(|e| StudyError::io(path, e))?;
                break;
            }
        }
        offset += n as u64;
        if block.len() >= SCAN_BLOCK_BYTES {
            flush(&block, &held, visit);
            block.clear();
            held.clear();
        }
    }
    flush(&block, &held, visit);
    Ok(entries)
}

/// Random access to the lines of some results files.
pub(crate) struct Lines {
    paths: Vec<PathBuf>,
    files: Vec<File>,
    buf: Vec<u8>,
}

impl Lines {
    /// Opens `paths`.
    pub fn open(paths: &[PathBuf]) -> Result<Self, StudyError> {
        let files = paths
            .iter()
            .map(|p| File::open(p).map_err(|e| StudyError::io(p, e)))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            paths: paths.to_vec(),
            files,
            buf: Vec::new(),
        })
    }

    /// The line of `e`, without its newline, into `buf`: a positional read
    /// that threads may make at once.
    pub fn read_into(&self, e: &Entry, buf: &mut Vec<u8>) -> Result<(), StudyError> {
        let path = &self.paths[e.file];
        buf.resize(e.len, 0);
        read_exact_at(&self.files[e.file], buf, e.offset).map_err(|err| StudyError::io(path, err))
    }

    /// The line of `e`, without its newline.
    pub fn get(&mut self, e: &Entry) -> Result<&[u8], StudyError> {
        let mut buf = std::mem::take(&mut self.buf);
        let read = self.read_into(e, &mut buf);
        self.buf = buf;
        read.map(|()| &self.buf[..])
    }
}

/// Fills `buf` from `file` at `offset`, without moving a shared cursor.
#[cfg(unix)]
fn read_exact_at(file: &File, buf: &mut [u8], offset: u64) -> std::io::Result<()> {
    std::os::unix::fs::FileExt::read_exact_at(file, buf, offset)
}

/// Fills `buf` from `file` at `offset` (Windows moves the cursor, which
/// no other read relies on).
#[cfg(windows)]
fn read_exact_at(file: &File, mut buf: &mut [u8], mut offset: u64) -> std::io::Result<()> {
    while !buf.is_empty() {
        match std::os::windows::fs::FileExt::seek_read(file, buf, offset)? {
            0 => return Err(std::io::ErrorKind::UnexpectedEof.into()),
            n => {
                buf = &mut buf[n..];
                offset += n as u64;
            }
        }
    }
    Ok(())
}

/// The entries of the results files `paths` sorted by case; a case found
/// twice is an error naming it.
pub(crate) fn sorted_entries(paths: &[PathBuf]) -> Result<Vec<Entry>, StudyError> {
    sorted_entries_with(paths, &mut |_| {})
}

/// As [`sorted_entries`], also handing every line to `visit` as it is read
/// ([`scan_with`]).
pub(crate) fn sorted_entries_with(
    paths: &[PathBuf],
    visit: &mut LineVisitor<'_>,
) -> Result<Vec<Entry>, StudyError> {
    let mut entries = Vec::new();
    for (i, p) in paths.iter().enumerate() {
        entries.extend(scan_with(p, i, false, visit)?);
    }
    entries.sort_unstable();
    if let Some(w) = entries.windows(2).find(|w| w[0].case == w[1].case) {
        return Err(StudyError::Output {
            dir: paths[w[1].file]
                .parent()
                .unwrap_or(Path::new("."))
                .to_path_buf(),
            message: format!("case {} is recorded twice", w[1].case),
        });
    }
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The index of a line as spamd writes it is read from its first
    /// field; a line laid out otherwise (spaces, another field first) is
    /// left to serde_json, which reads the same index; a line with no
    /// index is no entry.
    #[test]
    fn prop_case_index_fast_path_matches_serde_json() {
        let written = br#"{"case":42,"variant":1,"buoy":"spamd","parameters":{},"power_w":1.5}"#;
        assert_eq!(case_of(written), Some(42));
        let other: [&[u8]; 4] = [
            br#"{ "case": 42, "variant": 1 }"#,
            br#"{"variant":1,"case":42}"#,
            br#"{"case":42}"#,
            br#"{"case":42,"power_w":1.5"#,
        ];
        for line in other {
            assert_eq!(case_of(line), None, "{}", String::from_utf8_lossy(line));
        }
        for line in [&written[..], other[0], other[1], other[2]] {
            let c: CaseOnly = serde_json::from_slice(line).unwrap();
            assert_eq!(c.case, 42);
        }
        assert_eq!(case_of(br#"{"case":,"x":1}"#), None);
        assert_eq!(case_of(br#"{"case":-1,"x":1}"#), None);
    }

    /// A scan hands every complete line to its visitor once, in file order
    /// and across blocks, and leaves out a torn last line it repairs.
    #[test]
    fn regress_scan_visits_each_complete_line_once() {
        let dir = std::env::temp_dir().join(format!("spamd-scan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.jsonl");
        let pad = "x".repeat(SCAN_BLOCK_BYTES / 3);
        let mut text = String::new();
        for case in [3, 0, 2, 1] {
            text.push_str(&format!("{{\"case\":{case},\"pad\":\"{pad}\"}}\n"));
        }
        text.push_str("{\"case\":4,\"pad\":\"tor");
        std::fs::write(&path, &text).unwrap();
        let mut seen = Vec::new();
        let entries = scan_with(&path, 0, true, &mut |block| {
            for (e, line) in block {
                let c: CaseOnly = serde_json::from_slice(line).unwrap();
                assert_eq!(c.case, e.case);
                seen.push(e.case);
            }
        })
        .unwrap();
        assert_eq!(seen, vec![3, 0, 2, 1]);
        assert_eq!(entries.iter().map(|e| e.case).collect::<Vec<_>>(), seen);
        let kept = std::fs::read_to_string(&path).unwrap();
        assert_eq!(kept.lines().count(), 4);
        assert!(kept.ends_with("}\n"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
