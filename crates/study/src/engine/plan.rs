//! Planning: a study becomes a flat, ordered list of independent cases,
//! variant-major, then the kind's items in its order. The plan is made on
//! one thread and is the same on every machine, so case indices identify
//! work across runs, resumes and shards.

use crate::kinds::kind::Kind;
use crate::study::common::Common;

/// One unit of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Case<I> {
    /// Position in the plan: the identity of the case.
    pub index: usize,
    /// Index into [`Common::variants`].
    pub variant: usize,
    /// What to compute.
    pub item: I,
}

/// All cases of `kind` over the variants of `common`.
pub(crate) fn plan<K: Kind>(kind: &K, common: &Common) -> Vec<Case<K::Item>> {
    let mut cases = Vec::new();
    for v in &common.variants {
        for item in kind.items(common, v) {
            cases.push(Case {
                index: cases.len(),
                variant: v.index,
                item,
            });
        }
    }
    cases
}
