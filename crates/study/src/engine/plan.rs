//! Planning: a study becomes a flat, ordered list of independent cases,
//! variant-major, then the kind's items in its order. The plan is made on
//! one thread and is the same on every machine, so case indices identify
//! work across runs, resumes and shards.

use crate::kinds::Kind;
use crate::study::Common;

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

/// A deterministic 1/N of the cases: shard `k` of `n` (1-based) takes the
/// cases whose index is congruent to k - 1 modulo n, which balances the
/// work of every shard across variants and frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with 1 <= K <= N.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--shard: expected K/N with 1 <= K <= N, got {text:?}");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// True if this shard owns case `index`.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
