//! Where a kind's figures go: the figures folder and what was written.

use std::path::PathBuf;

use super::axes;
use crate::error::StudyError;

/// One written figure and the number of data series drawn on it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendered {
    /// The SVG file.
    pub path: PathBuf,
    /// Data series drawn (lines, marker sets), over all panels.
    pub series: usize,
}

/// The figures of one run being drawn: the output folder and what was
/// written.
pub(crate) struct Figures {
    out: PathBuf,
    rendered: Vec<Rendered>,
}

impl Figures {
    /// An empty set of figures for the folder `out`.
    pub fn new(out: PathBuf) -> Self {
        Self {
            out,
            rendered: Vec::new(),
        }
    }

    /// The figures written, in order.
    pub fn into_rendered(self) -> Vec<Rendered> {
        self.rendered
    }

    /// Saves `fig` as `name` in the figures folder and records it.
    pub fn emit(&mut self, fig: &axes::Figure, name: &str) -> Result<(), StudyError> {
        let path = self.out.join(name);
        let series = axes::save(fig, &path)?;
        self.rendered.push(Rendered { path, series });
        Ok(())
    }
}
