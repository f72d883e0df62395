//! Errors of the study runner. Bad study files and unusable output folders
//! are input errors ([`StudyError::is_input`]); I/O failures are not.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong planning, running or merging a study.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The file is not valid JSON, or does not match the wire type.
    #[error("{file}:{line}:{column}: {path}: {message}")]
    Parse {
        /// The study file.
        file: String,
        /// JSON path of the offending element (`$` for the root).
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde said.
        message: String,
    },
    /// A value breaks a rule of the domain.
    #[error("{file}:{line}:{column}: {path}: {rule}, got {value}")]
    Invalid {
        /// The study file.
        file: String,
        /// JSON path of the offending value.
        path: String,
        /// 1-based line (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
        /// The value as written.
        value: String,
        /// The rule it broke.
        rule: String,
    },
    /// Several errors in one study file, in the order of the file, shown
    /// one a line (the first [`MAX_SHOWN_ERRORS`], then how many more).
    /// Validation lists every semantic error it finds; an error of JSON
    /// syntax or of the file's shape (unknown field, wrong type) stops it,
    /// so such an error is the last one listed.
    #[error("{}", shown(.0))]
    Many(Vec<StudyError>),
    /// The output folder cannot be used as asked (foreign, changed study, corrupt).
    #[error("{dir}: {message}")]
    Output {
        /// The output folder.
        dir: PathBuf,
        /// What is wrong and what to do.
        message: String,
    },
    /// Shards that do not merge into one study.
    #[error("merge: {0}")]
    Merge(String),
    /// A bad command-line request to the runner (shard spec, thread count).
    #[error("{0}")]
    Request(String),
    /// A run folder cannot be plotted (missing, incomplete, unreadable records) or a figure failed to draw.
    #[error("plot: {0}")]
    Plot(String),
    /// The work could not be done although the input was valid: a
    /// computation that failed for the whole run (hydrodynamics, the
    /// radiation kernel) or an internal inconsistency (exit code 1).
    #[error("{0}")]
    Failure(String),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Most errors of one file [`StudyError::Many`] shows.
pub const MAX_SHOWN_ERRORS: usize = 50;

/// One error a line, the first [`MAX_SHOWN_ERRORS`] of them.
fn shown(errors: &[StudyError]) -> String {
    let mut lines: Vec<String> = errors
        .iter()
        .take(MAX_SHOWN_ERRORS)
        .map(ToString::to_string)
        .collect();
    if errors.len() > MAX_SHOWN_ERRORS {
        lines.push(format!("... and {} more", errors.len() - MAX_SHOWN_ERRORS));
    }
    lines.join("\n")
}

impl StudyError {
    /// True for errors caused by the user's input (exit code 2 in the CLI).
    pub fn is_input(&self) -> bool {
        match self {
            StudyError::Many(errors) => errors.iter().all(StudyError::is_input),
            StudyError::Io { .. } | StudyError::Failure(_) => false,
            _ => true,
        }
    }

    /// The single errors this one is made of: those of a
    /// [`StudyError::Many`], else itself.
    pub fn errors(&self) -> &[StudyError] {
        match self {
            StudyError::Many(errors) => errors,
            one => std::slice::from_ref(one),
        }
    }

    /// Wraps an I/O error with its path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io {
            path: path.into(),
            source,
        }
    }
}

/// One step of a JSON path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathStep {
    /// An object key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// A JSON path such as `buoys[1].mass_ratio`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct JsonPath(pub Vec<PathStep>);

impl JsonPath {
    /// This path extended by a key.
    pub fn key(&self, k: &str) -> Self {
        let mut p = self.clone();
        p.0.push(PathStep::Key(k.to_string()));
        p
    }

    /// This path extended by an index.
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(PathStep::Index(i));
        p
    }
}

impl std::fmt::Display for JsonPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0.is_empty() {
            return f.write_str("$");
        }
        for (i, step) in self.0.iter().enumerate() {
            match step {
                PathStep::Key(k) if i == 0 => write!(f, "{k}")?,
                PathStep::Key(k) => write!(f, ".{k}")?,
                PathStep::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}
