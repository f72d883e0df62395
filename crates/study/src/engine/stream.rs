//! Records on disk, streamed: the case indices of a results file (with a
//! torn last line repaired), and every record of one or more results files
//! in case order through an index of byte offsets. Memory grows with the
//! number of cases only by the index (32 bytes a case), never by the
//! records themselves.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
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

/// The entries of `path` in file order. A torn last line (no newline, from
/// a kill mid-write) is cut off the file when `repair`, else an error; a
/// bad line elsewhere is corruption.
pub(crate) fn scan(path: &Path, file: usize, repair: bool) -> Result<Vec<Entry>, StudyError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let f = File::open(path).map_err(|e| StudyError::io(path, e))?;
    let mut reader = BufReader::new(f);
    let mut entries = Vec::new();
    let mut offset = 0u64;
    let mut buf = Vec::new();
    let mut line_no = 0;
    loop {
        buf.clear();
        let n = reader
            .read_until(b'\n', &mut buf)
            .map_err(|e| StudyError::io(path, e))?;
        if n == 0 {
            break;
        }
        line_no += 1;
        let complete = buf.last() == Some(&b'\n');
        let body = if complete { &buf[..n - 1] } else { &buf[..] };
        match serde_json::from_slice::<CaseOnly>(body) {
            Ok(c) if complete => entries.push(Entry {
                case: c.case,
                file,
                offset,
                len: body.len(),
            }),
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
    }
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

    /// The line of `e`, without its newline.
    pub fn get(&mut self, e: &Entry) -> Result<&[u8], StudyError> {
        let path = &self.paths[e.file];
        let f = &mut self.files[e.file];
        f.seek(SeekFrom::Start(e.offset))
            .map_err(|err| StudyError::io(path, err))?;
        self.buf.resize(e.len, 0);
        f.read_exact(&mut self.buf)
            .map_err(|err| StudyError::io(path, err))?;
        Ok(&self.buf)
    }
}

/// The entries of the results files `paths` sorted by case; a case found
/// twice is an error naming it.
pub(crate) fn sorted_entries(paths: &[PathBuf]) -> Result<Vec<Entry>, StudyError> {
    let mut entries = Vec::new();
    for (i, p) in paths.iter().enumerate() {
        entries.extend(scan(p, i, false)?);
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
