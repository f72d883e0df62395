//! The validation context: the raw file (for locating errors), its name,
//! and where the input files it names are read from.

use std::path::{Path, PathBuf};

use crate::engine::output::INPUTS_DIR;
use crate::error::{JsonPath, StudyError};
use crate::file::locate;

/// The raw file, for locating errors.
pub(crate) struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
    pub(super) inputs: InputBase,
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
        }
    }

    /// A context for the study copy of the run folder `dir`: its inputs are
    /// the folder's copies.
    pub fn in_run_folder(text: &'a str, file: &'a str, dir: &Path) -> Self {
        Self {
            text,
            file,
            inputs: InputBase::RunFolder(dir.to_path_buf()),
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
