//! Lanes: cases whose items depend on the results of earlier cases (the
//! evaluations of a design optimisation's search, [`Kind::lane`]). A
//! lane's cases run one after another in plan order, each given the
//! records of the lane's earlier cases as `results.jsonl` holds them;
//! lanes run in parallel. A case computed now is parsed back from its
//! line before the next case of its lane sees it, so a fresh run and a
//! resumed one hand a lane the same numbers and follow the same path.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use rayon::prelude::*;

use super::plan::Case;
use super::read::{bad_record, read_record};
use super::record::Record;
use super::stream::{Entry, Lines};
use crate::error::StudyError;
use crate::kinds::kind::Kind;

/// The records on disk of a run's cases, by case index.
pub(super) type OnDisk<B> = HashMap<usize, Record<B>>;

/// The parsed records `on_disk` of `results` when the run's cases `mine`
/// have lanes; `None` for a kind without lanes (its cases need no
/// earlier record).
pub(super) fn records_on_disk<K: Kind>(
    kind: &K,
    results: &Path,
    on_disk: &[Entry],
    mine: &[&Case<K::Item>],
) -> Result<Option<OnDisk<K::Body>>, StudyError> {
    if !mine.iter().any(|c| kind.lane(&c.item).is_some()) {
        return Ok(None);
    }
    let mut out = HashMap::new();
    if on_disk.is_empty() {
        return Ok(Some(out));
    }
    let mut lines = Lines::open(&[results.to_path_buf()])?;
    for e in on_disk {
        let record = read_record(kind, lines.get(e)?).map_err(bad_record(results, e.case))?;
        out.insert(e.case, record);
    }
    Ok(Some(out))
}

/// The record of a line this run wrote.
pub(super) fn parse_line<K: Kind>(kind: &K, line: &str) -> Result<Record<K::Body>, StudyError> {
    read_record(kind, line.as_bytes()).map_err(|e| {
        StudyError::Failure(format!(
            "internal: a record this run wrote does not parse back: {e}"
        ))
    })
}

/// Runs the lanes of `mine` in parallel, each case in plan order given its
/// lane's earlier records (from `on_disk`, else computed now by `execute`,
/// which returns the record as written or `None` once the run stops). A
/// case without a lane is a lane of its own. Errors when a lane's records
/// on disk are not its first cases (a lane runs in order, so only a
/// tampered folder has a gap).
pub(super) fn run_lanes<K, F>(
    kind: &K,
    mine: &[&Case<K::Item>],
    mut on_disk: OnDisk<K::Body>,
    execute: &F,
) -> Result<(), StudyError>
where
    K: Kind,
    F: Fn(&Case<K::Item>, &[Record<K::Body>]) -> Option<Record<K::Body>> + Sync,
{
    type Lane<'c, I, B> = Vec<(&'c Case<I>, Option<Record<B>>)>;
    let mut lanes: BTreeMap<(bool, usize), Lane<'_, K::Item, K::Body>> = BTreeMap::new();
    for c in mine {
        let key = kind.lane(&c.item).map_or((true, c.index), |l| (false, l));
        lanes
            .entry(key)
            .or_default()
            .push((c, on_disk.remove(&c.index)));
    }
    for lane in lanes.values() {
        if let Some(w) = lane
            .windows(2)
            .find(|w| w[0].1.is_none() && w[1].1.is_some())
        {
            return Err(StudyError::Failure(format!(
                "case {} of a search lane is on disk but the earlier case {} is not: the folder was edited; start again with --force",
                w[1].0.index, w[0].0.index
            )));
        }
    }
    let lanes: Vec<Lane<'_, K::Item, K::Body>> = lanes.into_values().collect();
    lanes.into_par_iter().for_each(|lane| {
        let mut history: Vec<Record<K::Body>> = Vec::with_capacity(lane.len());
        for (case, done) in lane {
            let record = match done {
                Some(r) => r,
                None => match execute(case, &history) {
                    Some(r) => r,
                    None => return,
                },
            };
            history.push(record);
        }
    });
    Ok(())
}
