//! Integration tests through the real `spamd` binary (one test binary, as
//! ripgrep does). Each module drives one subcommand or one study kind.

mod support;

mod cli_design;
mod design_optimisation;
mod evaluate;
mod hydro_sources;
mod infeasible;
mod optimise;
mod paper;
mod regress;
mod regress_optimum;
mod results_csv;
mod robust;
mod run_output;
mod schema;
mod seas;
mod spectrum_files;
mod study;
mod time_domain;
