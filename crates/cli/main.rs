//! `spamd`: the command-line interface. It only parses arguments, calls the
//! library crates and prints; the work happens in `spamd-model`,
//! `spamd-optimise` and `spamd-study`.

#[macro_use]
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
    /// Optimal PTO stiffness, damping and tether length at one frequency.
    Optimise(commands::optimise::Args),
    /// Run a study file (parallel, resumable, shardable).
    Run(commands::study::RunArgs),
    /// Validate study files without running them.
    Check(commands::study::CheckArgs),
    /// Print the JSON Schema of study files.
    Schema(commands::study::SchemaArgs),
    /// Merge shard output folders into one.
    Merge(commands::study::MergeArgs),
    /// Draw the figures of a finished run folder as SVG (DIR/figures/).
    Plot(commands::plot::Args),
}

fn main() -> ExitCode {
    // SIGPIPE stays ignored (Rust's default): a closed pipe is a write error
    // that each command reports, and a run whose progress output is gone
    // keeps computing and writing its files.
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Evaluate(args) => commands::evaluate::run(args),
        Command::Hydro(args) => commands::hydro::run(args),
        Command::Optimise(args) => commands::optimise::run(args),
        Command::Run(args) => commands::study::run(args),
        Command::Check(args) => commands::study::check(args),
        Command::Schema(args) => commands::study::schema(args),
        Command::Merge(args) => commands::study::merge_shards(args),
        Command::Plot(args) => commands::plot::run(args),
    };
    let flushed = std::io::Write::flush(&mut std::io::stdout())
        .map_err(|e| commands::CliError::Failure(format!("writing to stdout: {e}")));
    match result.and(flushed) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            let _ =
                std::io::Write::write_fmt(&mut std::io::stderr(), format_args!("error: {err}\n"));
            ExitCode::from(err.exit_code())
        }
    }
}
