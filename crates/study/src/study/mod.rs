//! The validated study: the common part every kind shares ([`Common`]:
//! buoys resolved into [`Variant`]s, frequencies, hydrodynamic source,
//! optimiser settings) and the validated section of its kind, behind the
//! kind-erased [`crate::kinds::Erased`]. Domain types hold no wire types.

mod buoy;
pub(crate) mod common;
mod ctx;
pub(crate) mod design_rules;
mod grid;
mod limits;
pub(crate) mod validate;

#[cfg(test)]
mod tests;

use crate::error::StudyError;
use crate::kinds::{Erased, StudyKind};

pub use buoy::parse_buoy;
use common::point_text;
pub(crate) use common::{Common, Layout, Variant};
pub(crate) use grid::parameter_grid;
pub(crate) use validate::{common, designs, root, values, Ctx};

/// A validated study, ready to plan and run.
pub struct Study {
    /// The file's text as validated (a run copies and hashes it).
    pub(crate) text: String,
    pub(crate) kind: StudyKind,
    pub(crate) common: Common,
    pub(crate) section: Box<dyn Erased>,
}

impl std::fmt::Debug for Study {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Study")
            .field("name", &self.common.name)
            .field("kind", &self.kind)
            .field("variants", &self.common.variants.len())
            .finish()
    }
}

impl Study {
    /// The study's name.
    pub fn name(&self) -> &str {
        &self.common.name
    }

    /// Its kind.
    pub fn kind(&self) -> StudyKind {
        self.kind
    }

    /// Number of variants (buoys times design-grid points), infeasible
    /// designs included.
    pub fn variant_count(&self) -> usize {
        self.common.variant_count()
    }

    /// Number of variants whose design is infeasible (design-grid points
    /// that break a rule of the model: their cases are recorded, not run).
    pub fn infeasible_count(&self) -> usize {
        self.common.infeasible.len()
    }

    /// Number of cases the study plans.
    pub fn case_count(&self) -> usize {
        self.section.case_count(&self.common)
    }

    /// What a user should know about how the file was read (e.g. an
    /// occurrence table normalised from a sum that is not a whole year).
    pub fn warnings(&self) -> Vec<String> {
        let mut out = self.section.warnings();
        if let Some(first) = self.common.infeasible.first() {
            out.push(format!(
                "{} of {} design-grid points are infeasible designs (their cases are recorded with the rule, not run); the first, {} at {}: {}",
                self.common.infeasible.len(),
                self.common.variant_count(),
                first.buoy_name,
                point_text(&first.parameters),
                first.reason
            ));
        }
        out
    }
}

/// Parses and validates a study file; `file` names it in errors, and the
/// input files it names (WAMIT files) are read relative to its folder.
/// Every semantic error found is returned (a [`StudyError::Many`] when
/// there are several); an error of JSON syntax or of the file's shape
/// (unknown field, wrong type, missing section) stops validation, so it is
/// the only one, or the last.
pub fn parse_study(text: &str, file: &str) -> Result<Study, StudyError> {
    parse_with(Ctx::new(text, file))
}

/// Parses the study copy `file` of the run folder `dir`, its inputs read
/// from the folder's copies.
pub(crate) fn parse_in_run_folder(
    text: &str,
    file: &str,
    dir: &std::path::Path,
) -> Result<Study, StudyError> {
    parse_with(Ctx::in_run_folder(text, file, dir))
}

/// Every error of the file, or the study: a serde error (syntax, unknown
/// field, wrong type) stops there; semantic errors are all listed.
fn parse_with(cx: Ctx<'_>) -> Result<Study, StudyError> {
    let (text, file) = (cx.text(), cx.file());
    let split = crate::file::parse_common(text, file)?;
    let kind = split.common.kind;
    let section = kind.dispatch(crate::kinds::Validate {
        cx: &cx,
        split: &split,
    });
    let (common, section) = cx.finish(section)?;
    Ok(Study {
        text: text.to_string(),
        kind,
        common,
        section,
    })
}
