//! The generic engine: planning, parallel execution, the output folder,
//! resume, shards and merge, and `summary.json`'s shared header. It is
//! generic over [`crate::kinds::Kind`] and names no kind.

mod merge;
pub(crate) mod output;
mod plan;
mod record;
mod run;
pub(crate) mod summary;

pub(crate) use merge::{merge, shard_manifests, MergeJob};
pub(crate) use plan::plan;
pub use plan::Shard;
pub use record::RECORD_VERSION;
pub(crate) use record::{Outcome, Record};
pub(crate) use run::{run, Job, RunContext};
pub use run::{NoProgress, Progress, RunOptions, RunReport, MAX_THREADS};
