//! Where a kind's figures go: the figures folder and what was written.

use std::path::PathBuf;

use super::axes::{self, FigureFormat};
use crate::error::StudyError;

/// One written figure and the number of data series drawn on it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendered {
    /// The SVG file.
    pub path: PathBuf,
    /// The PNG beside it, when one was asked for.
    pub png_path: Option<PathBuf>,
    /// Data series drawn (lines, marker sets), over all panels.
    pub series: usize,
}

/// The figures of one run being drawn: the output folder and the figures
/// laid out so far, drawn to SVG together at the end.
pub(crate) struct Figures {
    out: PathBuf,
    pending: Vec<(axes::Figure, PathBuf)>,
}

impl Figures {
    /// An empty set of figures for the folder `out`.
    pub fn new(out: PathBuf) -> Self {
        Self {
            out,
            pending: Vec::new(),
        }
    }

    /// Draws every figure laid out in `format`, in parallel on the current
    /// rayon pool (each is its own file), and returns them in the order
    /// they were laid out.
    pub fn finish(self, format: FigureFormat) -> Result<Vec<Rendered>, StudyError> {
        use rayon::prelude::*;
        self.pending
            .into_par_iter()
            .map(|(fig, path)| {
                let series = axes::save(&fig, &path, format)?;
                let png_path = format.png().then(|| path.with_extension("png"));
                Ok(Rendered {
                    path,
                    series,
                    png_path,
                })
            })
            .collect()
    }

    /// Lays out `fig` to be saved as `name` in the figures folder.
    pub fn emit(&mut self, fig: &axes::Figure, name: &str) -> Result<(), StudyError> {
        self.pending.push((fig.clone(), self.out.join(name)));
        Ok(())
    }
}
