//! `spamd plot DIR`: the figures of a finished run as SVG files (and, with
//! `--png`, PNG files beside them) in `DIR/figures/` (see
//! `spamd_study::render`).

use std::path::{Path, PathBuf};

use spamd_study::FigureFormat;

use super::CliError;

/// The figure-format flags, shared by every command that draws figures.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct FigureFormatArgs {
    /// Also write each figure as PNG beside its SVG.
    #[arg(long)]
    png: bool,
}

impl FigureFormatArgs {
    /// Whether `--png` was given (it asks for figures by itself).
    pub fn png(self) -> bool {
        self.png
    }

    /// The format these flags ask for.
    pub fn format(self) -> FigureFormat {
        if self.png {
            FigureFormat::SvgAndPng
        } else {
            FigureFormat::Svg
        }
    }
}

/// Arguments of `spamd plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A complete run folder written by `spamd run` (or `spamd merge`).
    dir: PathBuf,
    /// The files each figure is written as.
    #[command(flatten)]
    format: FigureFormatArgs,
}

/// Draws the figures of `args.dir` and prints their paths, one per line.
pub fn run(args: &Args) -> Result<(), CliError> {
    render_and_print(&args.dir, args.format.format())
}

/// Renders the figures of the run folder `dir` in `format` and prints their
/// paths (the PNG after its SVG). A missing, foreign or incomplete folder
/// is an input error (exit code 2).
pub fn render_and_print(dir: &Path, format: FigureFormat) -> Result<(), CliError> {
    let figures = spamd_study::render(dir, format).map_err(|e| {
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
        if let Some(png) = &f.png_path {
            say!("{}", png.display());
        }
    }
    Ok(())
}
