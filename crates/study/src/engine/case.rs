//! One unit of work of a plan, on its own so that the kinds can name it
//! without depending on the planner (which depends on the kinds).

/// One unit of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Case<I> {
    /// Position in the plan: the identity of the case.
    pub index: usize,
    /// Index into [`crate::study::common::Common::variants`].
    pub variant: usize,
    /// What to compute.
    pub item: I,
}
