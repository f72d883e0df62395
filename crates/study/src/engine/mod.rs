//! The generic engine: planning, parallel execution, the output folder,
//! resume, shards and merge, and `summary.json`'s shared header. It is
//! generic over [`crate::kinds::Kind`] and names no kind.

mod case;
pub(crate) mod context;
pub(crate) mod csv;
mod finalise;
mod lanes;
mod lock;
pub(crate) mod memo;
mod merge;
pub(crate) mod output;
mod plan;
mod read;
pub(crate) mod record;
mod run;
mod shard;
mod stream;
pub(crate) mod summary;
pub(crate) mod table;
mod tap;

pub(crate) use case::Case;
pub(crate) use context::RunContext;
pub(crate) use finalise::for_figures;
pub(crate) use memo::{Memo, MemoKey};
pub(crate) use merge::{merge, shard_manifests, MergeJob};
pub(crate) use plan::plan;
pub use record::RECORD_VERSION;
pub(crate) use record::{Outcome, Record};
pub(crate) use run::{run, Job};
pub use run::{NoProgress, Progress, RunOptions, RunReport, MAX_THREADS};
pub use shard::Shard;
pub use table::{Cell, Column, SummaryTable};
