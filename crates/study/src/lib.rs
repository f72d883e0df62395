//! # spamd-study
//!
//! Declarative JSON studies for spamd. A study file ([`wire::StudyFile`]) is
//! parsed with unknown fields rejected, validated into a [`Study`]
//! ([`validate`]), planned into independent [`plan::Case`]s on one thread,
//! and executed on a rayon pool ([`runner`]) into an output folder
//! ([`output`]) that survives crashes and interrupts (resume) and can be split
//! across machines (shards) and merged.
//!
//! Conventions: units in field names, angles in files in degrees, complex
//! numbers as `[re, im]` with time factor exp(+j omega t). Output content
//! is sorted by case index and never depends on thread count or scheduling.

pub mod domain;
pub mod domain_sea;
pub mod error;
mod execute;
mod execute_optimise;
mod execute_sea;
mod execute_time_domain;
pub mod hydro_bank;
mod locate;
pub mod output;
pub mod plan;
pub mod plot;
pub mod record;
pub mod runner;
pub mod schema;
mod summary;
mod summary_optimise;
mod summary_sea;
mod summary_time_domain;
pub mod time_domain_plot;
pub mod validate;
pub mod wire;
pub mod wire_sea;
pub mod wire_time_domain;

pub use domain::Study;
pub use error::StudyError;
pub use runner::{merge, run_study, NoProgress, Progress, RunOptions, RunReport};
pub use validate::parse_study;
