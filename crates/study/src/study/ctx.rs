//! The validation context: the raw file (for locating errors), its name,
//! where the input files it names are read from, and the errors found so
//! far. A check whose value others do not need records its error
//! ([`Ctx::report`]) and validation goes on without that value; a check
//! that later checks cannot do without returns its error, which ends
//! validation there. [`Ctx::finish`] lists them all.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use super::common::InputFile;
use crate::engine::output::INPUTS_DIR;
use crate::error::{JsonPath, StudyError};
use crate::file::locate;

/// Largest input file (WAMIT, NetCDF, spectrum table) a study may read,
/// bytes.
pub const MAX_INPUT_BYTES: u64 = 64 * 1024 * 1024;

/// The raw file, for locating errors.
pub(crate) struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
    pub(super) inputs: InputBase,
    /// Errors recorded so far, in the order found.
    errors: RefCell<Vec<StudyError>>,
    /// The input files read so far, in the order read (a run keeps a copy).
    read: RefCell<Vec<InputFile>>,
}

/// Where the input files a study names (WAMIT files) are read from.
#[derive(Debug, Clone)]
pub(crate) enum InputBase {
    /// Paths relative to the study file's folder.
    StudyFolder(PathBuf),
    /// A run folder's copies: `inputs/<file name>` of the folder.
    RunFolder(PathBuf),
}

impl InputBase {
    /// The file a study names as `written`.
    pub fn resolve(&self, written: &str) -> PathBuf {
        match self {
            InputBase::StudyFolder(dir) => dir.join(written),
            InputBase::RunFolder(dir) => dir
                .join(INPUTS_DIR)
                .join(Path::new(written).file_name().unwrap_or_default()),
        }
    }
}

impl<'a> Ctx<'a> {
    /// A context for `text`, named `file` in errors, its inputs relative to
    /// the file's folder.
    pub fn new(text: &'a str, file: &'a str) -> Self {
        let folder = Path::new(file)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        Self {
            text,
            file,
            inputs: InputBase::StudyFolder(folder),
            errors: RefCell::default(),
            read: RefCell::default(),
        }
    }

    /// A context for the study copy of the run folder `dir`: its inputs are
    /// the folder's copies.
    pub fn in_run_folder(text: &'a str, file: &'a str, dir: &Path) -> Self {
        Self {
            text,
            file,
            inputs: InputBase::RunFolder(dir.to_path_buf()),
            errors: RefCell::default(),
            read: RefCell::default(),
        }
    }

    /// The raw text.
    pub fn text(&self) -> &'a str {
        self.text
    }

    /// The file name used in errors.
    pub fn file(&self) -> &'a str {
        self.file
    }

    /// Reads the input file `written` (relative to the study's folder, or
    /// the run folder's copy) named at `at`, up to [`MAX_INPUT_BYTES`], and
    /// lists it among the files read (a run keeps a copy under its file
    /// name, so two different files may not share one).
    pub fn read_input(&self, at: &JsonPath, written: &str) -> Result<Vec<u8>, StudyError> {
        use std::io::Read as _;
        let file = self.inputs.resolve(written);
        let shown = format!("\"{written}\"");
        let unreadable = |e: String| {
            self.err(
                at,
                &shown,
                format!("cannot be read as {} ({e})", file.display()),
            )
        };
        let mut bytes = Vec::new();
        std::fs::File::open(&file)
            .and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
            .map_err(|e| unreadable(e.to_string()))?;
        if bytes.len() as u64 > MAX_INPUT_BYTES {
            return Err(unreadable(format!("larger than {MAX_INPUT_BYTES} bytes")));
        }
        let name = Path::new(written)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let sha256 = crate::engine::output::sha256_hex(&bytes);
        let mut read = self.read.borrow_mut();
        match read.iter().find(|i| i.name == name) {
            Some(same) if same.sha256 == sha256 => {}
            Some(_) => {
                return Err(self.err(
                    at,
                    &shown,
                    format!(
                        "another input file of the study is also named '{name}' with other content: each input needs a file name of its own (a run keeps them all in its inputs/ folder)"
                    ),
                ))
            }
            None => read.push(InputFile {
                name,
                sha256,
                bytes: bytes.as_slice().into(),
            }),
        }
        Ok(bytes)
    }

    /// The input files read so far, in the order read.
    pub fn inputs_read(&self) -> Vec<InputFile> {
        self.read.borrow().clone()
    }

    /// The error for `value` at `path` breaking `rule`.
    pub fn err(
        &self,
        path: &JsonPath,
        value: impl std::fmt::Display,
        rule: impl Into<String>,
    ) -> StudyError {
        let (line, column) = locate(self.text, path).unwrap_or((0, 0));
        StudyError::Invalid {
            file: self.file.to_string(),
            path: path.to_string(),
            line,
            column,
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// Records `e`; validation goes on without the value it is about.
    pub fn report(&self, e: StudyError) {
        self.errors.borrow_mut().push(e);
    }

    /// The value of `r`, or `None` with its error recorded.
    pub fn ok<T>(&self, r: Result<T, StudyError>) -> Option<T> {
        r.map_err(|e| self.report(e)).ok()
    }

    /// The valid values of `results`, every error recorded; `Err` (the last
    /// error) when there were some and none is valid: nothing to go on with.
    pub fn each<T>(
        &self,
        results: impl IntoIterator<Item = Result<T, StudyError>>,
    ) -> Result<Vec<T>, StudyError> {
        let mut last = None;
        let mut out = Vec::new();
        for r in results {
            match r {
                Ok(v) => out.push(v),
                Err(e) => {
                    if let Some(previous) = last.replace(e) {
                        self.report(previous);
                    }
                }
            }
        }
        match last {
            Some(e) if out.is_empty() => Err(e),
            Some(e) => {
                self.report(e);
                Ok(out)
            }
            None => Ok(out),
        }
    }

    /// `Err` (the last of `errors`, the others recorded) if there are any:
    /// for checks that look at every part of a value before giving up on it.
    pub fn all(&self, mut errors: Vec<StudyError>) -> Result<(), StudyError> {
        match errors.pop() {
            None => Ok(()),
            Some(last) => {
                errors.into_iter().for_each(|e| self.report(e));
                Err(last)
            }
        }
    }

    /// How many errors are recorded: a mark for [`Ctx::since`].
    pub fn mark(&self) -> usize {
        self.errors.borrow().len()
    }

    /// `Err` if errors were recorded since `mark` (the last of them, taken
    /// back: [`Ctx::finish`] lists it with the others): for a value whose
    /// checks go on past their errors but which cannot be used after one.
    pub fn since(&self, mark: usize) -> Result<(), StudyError> {
        let mut errors = self.errors.borrow_mut();
        match errors.len() > mark {
            true => errors.pop().map_or(Ok(()), Err),
            false => Ok(()),
        }
    }

    /// The outcome of validating with this context: `r` if no error was
    /// found, else every error (recorded ones and `r`'s), each once, in the
    /// order of the file.
    pub fn finish<T>(self, r: Result<T, StudyError>) -> Result<T, StudyError> {
        let mut errors = self.errors.into_inner();
        let value = match r {
            Ok(v) => Some(v),
            Err(e) => {
                errors.push(e);
                None
            }
        };
        let mut seen = std::collections::HashSet::new();
        errors.retain(|e| seen.insert(e.to_string()));
        // Errors without a position (line 0) go last, in the order found.
        errors.sort_by_key(|e| match e {
            StudyError::Invalid { line, column, .. } | StudyError::Parse { line, column, .. }
                if *line > 0 =>
            {
                (*line, *column)
            }
            _ => (usize::MAX, 0),
        });
        match (value, errors.len()) {
            (Some(v), 0) => Ok(v),
            (_, 1) => Err(errors.remove(0)),
            _ => Err(StudyError::Many(errors)),
        }
    }

    /// `v` if finite and > 0, else the error at `path`.
    pub fn positive(&self, path: &JsonPath, v: f64) -> Result<f64, StudyError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(path, v, "must be finite and > 0"))
        }
    }
}

/// The path of the file's root object.
pub(crate) fn root() -> JsonPath {
    JsonPath::default()
}
