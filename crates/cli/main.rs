//! `spamd`: the command-line interface. It only parses arguments, calls the
//! library crates and prints; the work happens in `spamd-model`,
//! `spamd-optimise` and `spamd-study`.

mod commands;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Design-optimisation engine for single-tether submerged spherical point
/// absorbers (Meng et al. 2018, SPAMD).
#[derive(Debug, Parser)]
#[command(name = "spamd", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Response, power and modes of one design at one wave frequency.
    Evaluate(commands::evaluate::Args),
    /// Hydrodynamic coefficients of a submerged sphere (multipole method).
    Hydro(commands::hydro::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Evaluate(args) => commands::evaluate::run(args),
        Command::Hydro(args) => commands::hydro::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}
