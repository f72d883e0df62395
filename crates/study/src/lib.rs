#![warn(missing_docs)]
//! # spamd-study
//!
//! Declarative JSON studies for spamd. A study file is parsed with unknown
//! fields rejected and validated into a [`Study`] ([`parse_study`]): the
//! common part every kind shares and the typed section of its kind. The
//! generic engine plans independent cases on one thread, executes them on a
//! rayon pool into an output folder that survives crashes and interrupts
//! (resume) and can be split across machines (shards) and merged; each kind
//! (one folder under `kinds/`) computes its cases, summarises its records
//! and draws its figures.
//!
//! Conventions (docs/SPEC.md section 1): units in field names, angles in
//! files in degrees, complex numbers as `[re, im]` with time factor
//! exp(+j omega t). Output content is sorted by case index and never
//! depends on thread count or scheduling.

mod engine;
mod error;
mod figure;
mod file;
mod hydro;
mod kinds;
mod records;
pub mod single;
mod study;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use engine::output::{read_manifest, RunState, STUDY_COPY};

pub use engine::{
    Cell, Column, NoProgress, Progress, RunOptions, RunReport, Shard, SummaryTable, MAX_THREADS,
    RECORD_VERSION,
};
pub use error::{StudyError, MAX_SHOWN_ERRORS};
pub use figure::{FigureFormat, Rendered};
pub use file::{MAX_OMEGA_RAD_S, MAX_STUDY_BYTES, SCHEMA_VERSION};
pub use hydro::write_netcdf;
pub use kinds::StudyKind;
pub use records::{ConstrainedFields, EvaluationFields, HydroFields, OptimumFields};
pub use study::{parse_buoy, parse_study, Study};

/// Validates `text` (named `file` in errors) and runs it into
/// `options.out_dir`. Stops between cases once `cancel` is set; finished
/// cases stay on disk.
pub fn run_study(
    text: &str,
    file: &str,
    options: &RunOptions,
    progress: &dyn Progress,
    cancel: &AtomicBool,
) -> Result<RunReport, StudyError> {
    parse_study(text, file)?.run(options, progress, cancel)
}

impl Study {
    /// Runs this study into `options.out_dir` (as [`run_study`] does with
    /// its text, without validating it again: a caller that validated the
    /// file first, to show its warnings, need not read its inputs twice).
    pub fn run(
        &self,
        options: &RunOptions,
        progress: &dyn Progress,
        cancel: &AtomicBool,
    ) -> Result<RunReport, StudyError> {
        let job = engine::Job {
            text: &self.text,
            options,
            progress,
            cancel,
        };
        self.section.run(&self.common, &job)
    }
}

/// Merges complete shard folders of one study into `out`, writing exactly
/// what a single unsharded run writes.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<RunReport, StudyError> {
    let manifests = engine::shard_manifests(inputs)?;
    let text_path = inputs[0].join(engine::output::STUDY_COPY);
    let text = std::fs::read_to_string(&text_path).map_err(|e| StudyError::io(&text_path, e))?;
    let study = study::parse_in_run_folder(&text, &text_path.display().to_string(), &inputs[0])?;
    let job = engine::MergeJob {
        inputs,
        manifests: &manifests,
        text: &text,
        out,
    };
    study.section.merge(&study.common, &job)
}

/// Renders the figures of the complete run in `dir` into `dir/figures/`,
/// as SVG and, if `format` says so, also as PNG beside each SVG.
/// A missing, foreign or incomplete folder is a [`StudyError::Output`]; a
/// figure that cannot be drawn is a [`StudyError::Plot`].
pub fn render(dir: &Path, format: FigureFormat) -> Result<Vec<Rendered>, StudyError> {
    let study = load_study(dir)?;
    study.section.render(&study.common, dir, format)
}

/// The JSON Schema of study files, as pretty JSON text with a trailing
/// newline (committed as `studies/study.schema.json`).
pub fn study_schema_json() -> String {
    file::schema::study_schema_json()
}

/// The study of the complete run in `dir`.
fn load_study(dir: &Path) -> Result<Study, StudyError> {
    if !dir.is_dir() {
        return Err(output_error(dir, "no such run folder"));
    }
    let manifest = read_manifest(dir)?.ok_or_else(|| {
        output_error(
            dir,
            "not a spamd run folder (no manifest.json); run a study with `spamd run` first",
        )
    })?;
    manifest.check_record_version(dir)?;
    if let Some(shard) = manifest.shard {
        return Err(output_error(
            dir,
            format!(
                "holds shard {shard} only, part of the study: merge the shards (spamd merge SHARD_DIRS --out DIR) and draw the merged folder"
            ),
        ));
    }
    if manifest.state != RunState::Complete {
        return Err(output_error(
            dir,
            format!(
                "the run is {}, not complete: finish it with `spamd run STUDY --out {} --resume` (or merge its shards) before plotting",
                manifest.state.name(),
                dir.display()
            ),
        ));
    }
    let study_path = dir.join(STUDY_COPY);
    let text = std::fs::read_to_string(&study_path).map_err(|e| StudyError::io(&study_path, e))?;
    study::parse_in_run_folder(&text, &study_path.display().to_string(), dir)
}

fn output_error(dir: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Output {
        dir: dir.to_path_buf(),
        message: message.into(),
    }
}
