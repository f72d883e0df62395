//! `spamd hydro` (in progress).

/// Arguments of `spamd hydro`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `spamd hydro`.
pub fn run(_args: &Args) -> Result<(), super::CliError> {
    Err(super::CliError::Input(
        "spamd hydro is not available yet".into(),
    ))
}
