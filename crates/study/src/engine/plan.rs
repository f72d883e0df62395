//! Planning: a study becomes a flat, ordered list of independent cases,
//! variant-major, then the kind's items in its order. The plan is made on
//! one thread and is the same on every machine, so case indices identify
//! work across runs, resumes and shards.

pub(crate) use super::case::Case;
use crate::kinds::kind::Kind;
use crate::study::common::Common;

/// A case of an infeasible design: recorded, not computed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InfeasibleCase {
    /// Position in the plan.
    pub index: usize,
    /// Index of the infeasible variant.
    pub variant: usize,
    /// What its record says of which case it is ([`Kind::infeasible_cases`]).
    pub at: serde_json::Map<String, serde_json::Value>,
}

/// Every case of a study: those to compute and those of infeasible
/// designs, their indices together 0, 1, ... in plan order.
#[derive(Debug, Clone)]
pub(crate) struct Plan<I> {
    /// The cases of feasible variants, in plan order.
    pub cases: Vec<Case<I>>,
    /// The cases of infeasible variants, in plan order.
    pub infeasible: Vec<InfeasibleCase>,
}

impl<I> Plan<I> {
    /// Number of cases.
    pub fn len(&self) -> usize {
        self.cases.len() + self.infeasible.len()
    }
}

/// All cases of `kind` over the variants of `common` (feasible or not), in
/// variant order.
pub(crate) fn plan<K: Kind>(kind: &K, common: &Common) -> Plan<K::Item> {
    let mut out = Plan {
        cases: Vec::new(),
        infeasible: Vec::new(),
    };
    let mut next = 0;
    for index in 0..common.variant_count() {
        if let Some(v) = common.variant(index) {
            for item in kind.items(common, v) {
                out.cases.push(Case {
                    index: next,
                    variant: index,
                    item,
                });
                next += 1;
            }
        } else {
            for at in kind.infeasible_cases(common) {
                out.infeasible.push(InfeasibleCase {
                    index: next,
                    variant: index,
                    at,
                });
                next += 1;
            }
        }
    }
    out
}

/// What a shard owns of case `case`: its lane when it has one (a shard
/// owns whole lanes), else the case itself.
pub(crate) fn shard_key<K: Kind>(kind: &K, case: &Case<K::Item>) -> usize {
    kind.lane(&case.item).unwrap_or(case.index)
}
