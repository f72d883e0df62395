//! How a search ended, and the one mapping from argmin's termination to it.

use argmin::core::{TerminationReason, TerminationStatus};
use serde::{Deserialize, Serialize};

/// How a local or global optimisation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The local refinement met its tolerance.
    Converged,
    /// The local refinement stopped at its iteration cap; the result is the
    /// best point found.
    MaxIterations,
    /// The local solver failed (a note says why); the result is the best
    /// point found before the failure (at worst the seed).
    Failed,
}

/// Maps an argmin termination to a [`Status`] and, for a failure, a note.
pub(crate) fn status_of(status: &TerminationStatus) -> (Status, Option<String>) {
    match status {
        TerminationStatus::Terminated(TerminationReason::SolverConverged)
        | TerminationStatus::Terminated(TerminationReason::TargetCostReached) => {
            (Status::Converged, None)
        }
        TerminationStatus::Terminated(TerminationReason::MaxItersReached) => {
            (Status::MaxIterations, None)
        }
        other => (Status::Failed, Some(other.to_string())),
    }
}
