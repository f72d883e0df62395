//! The final files of a complete run (or of merged shards), written by
//! streaming the records in case order: sorted `results.jsonl`,
//! `results.csv` (rows laid out by `engine::csv`) and `summary.json`. The
//! lines are read and laid out a chunk at a time in parallel (the run's
//! pool), then written and digested in case order while the next chunk is
//! laid out; only two chunks and one variant's records are held at a time,
//! so memory does not grow with the number of cases beyond the index of
//! byte offsets.

use std::collections::{BTreeSet, HashMap};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::csv::{column_index, ColumnPlan, Columns, CsvRows, RowCells, RowColumns, RowSink};
use super::output::{shape_key, write_atomic, RESULTS_CSV, RESULTS_JSONL, SUMMARY};
use super::read::{bad_record, read_record};
use super::record::{Outcome, Record};
use super::stream::{sorted_entries_with, Entry, Lines};
use super::summary::{
    summary_text, InfeasibleDesign, InfeasibleDesigns, VariantHeader, VariantSummary,
};
use super::table::SummaryTable;
use crate::error::StudyError;
use crate::kinds::kind::Kind;
use crate::study::common::Common;

/// Feeds sorted records one variant at a time to the kind's digest; returns
/// every feasible variant's summary (variants without records included)
/// and the infeasible designs.
pub(crate) struct Digester<'a, K: Kind> {
    kind: &'a K,
    common: &'a Common,
    next_variant: usize,
    group: Vec<Record<K::Body>>,
    done: Vec<VariantSummary<K::Digest>>,
    infeasible: Vec<InfeasibleDesign>,
}

impl<'a, K: Kind> Digester<'a, K> {
    /// An empty digester.
    pub fn new(kind: &'a K, common: &'a Common) -> Self {
        Self {
            kind,
            common,
            next_variant: 0,
            group: Vec::new(),
            done: Vec::new(),
            infeasible: Vec::new(),
        }
    }

    fn flush_through(&mut self, variant: usize) {
        while self.next_variant <= variant && self.next_variant < self.common.variant_count() {
            let index = self.next_variant;
            let records = std::mem::take(&mut self.group);
            if let Some(v) = self.common.variant(index) {
                self.done.push(VariantSummary {
                    header: VariantHeader::of(v, records.len()),
                    digest: self.kind.digest(self.common, v, &records),
                });
            } else if let Some(v) = self.common.infeasible_variant(index) {
                self.infeasible.push(InfeasibleDesign::of(v, records.len()));
            }
            self.next_variant += 1;
        }
    }

    /// Adds the next record (records come in case order, so variants in
    /// order).
    pub fn push(&mut self, record: Record<K::Body>) {
        let v = record.header.variant;
        if v > self.next_variant {
            self.flush_through(v - 1);
        }
        self.group.push(record);
    }

    /// Every feasible variant's summary, and the infeasible designs.
    pub fn finish(mut self) -> (Vec<VariantSummary<K::Digest>>, Vec<InfeasibleDesign>) {
        self.flush_through(self.common.variant_count());
        (self.done, self.infeasible)
    }
}

/// What finalising a folder found: the failed cases and the summary's
/// terminal table.
pub(crate) struct Finalised {
    /// Records that carry an `error`.
    pub failed: usize,
    /// The summary as a table.
    pub table: SummaryTable,
}

/// Lines laid out in parallel at a time by [`write_final`] (one chunk is
/// written while the next is laid out).
const FINAL_CHUNK: usize = 1024;

/// Lines laid out into CSV text by one task of [`write_final`]: enough to
/// amortise the task, few enough to share a chunk among the threads.
const CSV_BATCH: usize = 64;

/// The CSV text `write` writes (rows without a header), with the one
/// writer configuration every part of `results.csv` uses.
fn csv_text(
    write: impl FnOnce(&mut ::csv::Writer<Vec<u8>>) -> Result<(), StudyError>,
) -> Result<Vec<u8>, StudyError> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    write(&mut w)?;
    w.into_inner().map_err(|e| csv_err(e.into_error().into()))
}

fn csv_err(e: ::csv::Error) -> StudyError {
    StudyError::Request(format!("csv: {e}"))
}

/// Write buffer of each final file.
const WRITE_BUFFER_BYTES: usize = 1 << 20;

/// A batch of records laid out for the final files: their lines, their
/// CSV rows and the records, in case order.
struct Laid<B> {
    jsonl: Vec<u8>,
    csv: Vec<u8>,
    records: Vec<Record<B>>,
}

/// Writes the final files of `kind` into `out` from the records of the
/// results files `inputs` (one for a run, one per shard for a merge).
pub(crate) fn write_final<K: Kind>(
    kind: &K,
    common: &Common,
    inputs: &[PathBuf],
    out: &Path,
) -> Result<Finalised, StudyError> {
    // The union of the CSV's columns. The columns of a line's rows follow
    // from its shape alone (keys, nesting, array lengths, which leaves are
    // numbers), so only the first line (by case) of each shape is parsed: a
    // sweep's records share a few shapes. The shapes are hashed as the
    // index of the lines is read; memory stays bounded by a block of lines
    // and 48 bytes a shape.
    let mut shapes: HashMap<u128, Entry> = HashMap::new();
    let entries = sorted_entries_with(inputs, &mut |block| {
        let keys: Vec<u128> = block.par_iter().map(|(_, line)| shape_key(line)).collect();
        for (&(e, _), key) in block.iter().zip(keys) {
            let first = shapes.entry(key).or_insert(e);
            if e.case < first.case {
                *first = e;
            }
        }
    })?;
    let mut lines = Lines::open(inputs)?;
    let mut firsts: Vec<Entry> = shapes.into_values().collect();
    firsts.sort_unstable();
    let mut columns = Columns::default();
    for e in &firsts {
        let record =
            read_record(kind, lines.get(e)?).map_err(bad_record(&inputs[e.file], e.case))?;
        let mut names = RowColumns::default();
        record_rows::<K>(&record, &mut names)?;
        for row in &names.rows {
            columns.add_row(row);
        }
    }
    let columns = ColumnPlan::new(K::csv_case_columns()).order(columns);
    let index = column_index(&columns);
    // Pass 2: sorted lines, CSV rows and the digests.
    let jsonl_tmp = out.join(format!("{RESULTS_JSONL}.sorting"));
    let csv_tmp = out.join(format!("{RESULTS_CSV}.writing"));
    let io = |p: &Path, e: std::io::Error| StudyError::io(p, e);
    // Large buffers: the final files are rewritten whole (150 MB for a
    // 1,000-design sweep), and 8 KB writes cost a system call each.
    let create = |p: &Path| -> Result<BufWriter<File>, StudyError> {
        let f = File::create(p).map_err(|e| io(p, e))?;
        Ok(BufWriter::with_capacity(WRITE_BUFFER_BYTES, f))
    };
    let mut jsonl = create(&jsonl_tmp)?;
    let mut csv = create(&csv_tmp)?;
    let header = csv_text(|w| w.write_record(&columns).map_err(csv_err))?;
    csv.write_all(&header).map_err(|err| io(&csv_tmp, err))?;
    let mut digester = Digester::new(kind, common);
    let mut failed = 0;
    // Handles of the files for the helper thread that syncs them (below).
    let flushing = [
        jsonl.get_ref().try_clone().map_err(|e| io(&jsonl_tmp, e))?,
        csv.get_ref().try_clone().map_err(|e| io(&csv_tmp, e))?,
    ];
    // Read, parse and lay out a chunk into text in parallel batches...
    let lay_out = |chunk: &[Entry]| -> Result<Vec<Laid<K::Body>>, StudyError> {
        chunk
            .par_chunks(CSV_BATCH)
            .map(|batch| {
                let mut cells = RowCells::new(&index);
                let mut line = Vec::new();
                let mut jsonl = Vec::new();
                let mut records = Vec::with_capacity(batch.len());
                let csv = csv_text(|w| {
                    for e in batch {
                        lines.read_into(e, &mut line)?;
                        let record = read_record(kind, &line)
                            .map_err(bad_record(&inputs[e.file], e.case))?;
                        cells.clear();
                        record_rows::<K>(&record, &mut cells)?;
                        cells.write(w).map_err(csv_err)?;
                        jsonl.extend_from_slice(&line);
                        jsonl.push(b'\n');
                        records.push(record);
                    }
                    Ok(())
                })?;
                Ok(Laid {
                    jsonl,
                    csv,
                    records,
                })
            })
            .collect()
    };
    // ... and write and digest it in case order while the next chunk is
    // laid out.
    let mut write_out = |laid: Vec<Laid<K::Body>>| -> Result<(), StudyError> {
        for batch in laid {
            jsonl
                .write_all(&batch.jsonl)
                .map_err(|err| io(&jsonl_tmp, err))?;
            csv.write_all(&batch.csv).map_err(|err| io(&csv_tmp, err))?;
            for record in batch.records {
                failed += usize::from(record.failed());
                digester.push(record);
            }
        }
        Ok(())
    };
    // The disk takes the files while the records are still being laid
    // out: a helper thread syncs what has been written so far (at most one
    // sync at a time, a request skipped while one runs), so the final sync
    // finds little left. Its first error is reported (the system reports a
    // write-back error once, to whichever sync comes first).
    let (flush, flush_requests) = std::sync::mpsc::sync_channel::<()>(0);
    let tmps = [&jsonl_tmp, &csv_tmp];
    std::thread::scope(|scope| -> Result<(), StudyError> {
        let syncer = scope.spawn(move || -> Result<(), StudyError> {
            while flush_requests.recv().is_ok() {
                for (f, p) in flushing.iter().zip(tmps) {
                    f.sync_data().map_err(|e| io(p, e))?;
                }
            }
            Ok(())
        });
        let mut laid_out: Option<Vec<Laid<K::Body>>> = None;
        for chunk in entries.chunks(FINAL_CHUNK) {
            let previous = laid_out.take();
            let (written, laid) = rayon::join(
                || previous.map_or(Ok(()), &mut write_out),
                || lay_out(chunk),
            );
            written?;
            let _ = flush.try_send(());
            laid_out = Some(laid?);
        }
        drop(flush);
        if let Some(laid) = laid_out {
            write_out(laid)?;
        }
        syncer.join().unwrap_or_else(|_| {
            Err(StudyError::Failure(
                "internal: the file sync thread panicked".into(),
            ))
        })
    })?;
    finish_file(jsonl, &jsonl_tmp)?;
    finish_file(csv, &csv_tmp)?;
    let (variants, infeasible) = digester.finish();
    let summary = kind.summary(common, variants);
    let infeasible = InfeasibleDesigns::of(common, infeasible);
    write_atomic(
        &out.join(SUMMARY),
        summary_text(
            K::KIND,
            common,
            entries.len(),
            failed,
            &infeasible,
            &summary,
        )?
        .as_bytes(),
    )?;
    rename(&jsonl_tmp, &out.join(RESULTS_JSONL))?;
    rename(&csv_tmp, &out.join(RESULTS_CSV))?;
    let mut table = kind.table(common, &summary);
    table.notes.extend(infeasible.and_then(|i| i.note()));
    Ok(Finalised { failed, table })
}

/// The `results.csv` rows of `record` into `sink`: the kind's rows of a
/// body, one design row of a failed or infeasible case.
fn record_rows<K: Kind>(
    record: &Record<K::Body>,
    sink: &mut dyn RowSink,
) -> Result<(), StudyError> {
    let mut rows = CsvRows::new(&record.header, sink);
    match &record.outcome {
        Outcome::Done(body) => K::csv_rows(body, &mut rows),
        other => rows.design(other, &[]),
    }
    .map_err(|e| StudyError::Failure(format!("internal: a record has no CSV rows: {e}")))
}

fn finish_file(w: BufWriter<File>, path: &Path) -> Result<(), StudyError> {
    let f = w
        .into_inner()
        .map_err(|e| StudyError::io(path, e.into_error()))?;
    f.sync_all().map_err(|e| StudyError::io(path, e))
}

fn rename(from: &Path, to: &Path) -> Result<(), StudyError> {
    std::fs::rename(from, to).map_err(|e| StudyError::io(to, e))
}

/// What a kind's figures draw from: the summary and the records of the
/// variants drawn one by one.
pub(crate) struct FigureInput<K: Kind> {
    /// The run's summary.
    pub summary: K::Summary,
    /// Records of [`Kind::figure_variants`], in case order.
    pub records: Vec<Record<K::Body>>,
}

/// The figure input of the complete, sorted run in `dir`.
pub(crate) fn for_figures<K: Kind>(
    kind: &K,
    common: &Common,
    dir: &Path,
) -> Result<FigureInput<K>, StudyError> {
    let path = dir.join(RESULTS_JSONL);
    let entries: Vec<Entry> = super::stream::scan(&path, 0, false)?;
    let mut lines = Lines::open(std::slice::from_ref(&path))?;
    let mut digester = Digester::new(kind, common);
    for e in &entries {
        digester.push(read_record(kind, lines.get(e)?).map_err(bad_record(&path, e.case))?);
    }
    let summary = kind.summary(common, digester.finish().0);
    let chosen: BTreeSet<usize> = kind.figure_variants(common, &summary).into_iter().collect();
    // Only the chosen variants' records are parsed in full.
    #[derive(serde::Deserialize)]
    struct VariantOnly {
        variant: usize,
    }
    let mut records = Vec::new();
    for e in &entries {
        let line = lines.get(e)?;
        let v: VariantOnly = serde_json::from_slice(line).map_err(bad_record(&path, e.case))?;
        if !chosen.contains(&v.variant) {
            continue;
        }
        let r = read_record(kind, line).map_err(bad_record(&path, e.case))?;
        // Failed cases and infeasible designs have nothing to draw.
        if r.body().is_some() {
            records.push(r);
        }
    }
    Ok(FigureInput { summary, records })
}
