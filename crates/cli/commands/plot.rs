//! `spamd plot DIR`: the figures of a finished run as SVG files in
//! `DIR/figures/` (see `spamd_study::render`).

use std::path::{Path, PathBuf};

use super::CliError;

/// Arguments of `spamd plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A complete run folder written by `spamd run` (or `spamd merge`).
    dir: PathBuf,
}

/// Draws the figures of `args.dir` and prints their paths, one per line.
pub fn run(args: &Args) -> Result<(), CliError> {
    render_and_print(&args.dir)
}

/// Renders the figures of the run folder `dir` and prints their paths. A
/// missing, foreign or incomplete folder is an input error (exit code 2).
pub fn render_and_print(dir: &Path) -> Result<(), CliError> {
    let figures = spamd_study::render(dir).map_err(|e| {
        if e.is_input() {
            CliError::Input(e.to_string())
        } else {
            CliError::Failure(e.to_string())
        }
    })?;
    if figures.is_empty() {
        note!("{}: this kind of study has no figures", dir.display());
    }
    for f in &figures {
        say!("{}", f.path.display());
    }
    Ok(())
}
