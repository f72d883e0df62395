//! `spamd evaluate` (in progress).

/// Arguments of `spamd evaluate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `spamd evaluate`.
pub fn run(_args: &Args) -> Result<(), super::CliError> {
    Err(super::CliError::Input("spamd evaluate is not available yet".into()))
}
