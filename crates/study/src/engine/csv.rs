//! `results.csv`: every record as one or more rows of scalar cells, the
//! cells flattened from the typed record (not from its JSON) so that the
//! columns follow the record types' field order. A row is a record's
//! header, its `role` (`design`, or `generic` for the generic counterpart a
//! kind compares with) and the body fields the kind gives it
//! ([`crate::kinds::Kind::csv_rows`]); the columns are ordered by
//! [`ColumnPlan`]: identification, the design, the case of the variant
//! (the kind's [`crate::kinds::Kind::csv_case_columns`]), the results in
//! field order, then the status of a failed or infeasible case.
//!
//! Flattening: a nested field is a dotted column (`velocity.heave.re`); a
//! two-number array is a phasor (`.re`, `.im`); other arrays of up to
//! [`MAX_INDEXED`] entries are indexed (`mode_shapes.1.2`); longer ones
//! (trajectories, time series) are left out; `null` is an empty cell.

use std::collections::{HashMap, HashSet};
use std::fmt::{self, Write as _};

use serde::ser::{self, Impossible, Serialize};

use super::record::Header;

/// Longest array whose entries get columns of their own.
pub(crate) const MAX_INDEXED: usize = 16;

/// Which buoy a row is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// The case's own design (the variant's buoy).
    Design,
    /// The generic counterpart the case compares the design with.
    Generic,
}

impl Role {
    /// The `role` cell.
    pub fn name(self) -> &'static str {
        match self {
            Role::Design => "design",
            Role::Generic => "generic",
        }
    }
}

/// One scalar of a row, before it is a cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Leaf<'a> {
    /// A string or an enumerated value.
    Str(&'a str),
    /// A floating-point number.
    F64(f64),
    /// An unsigned integer.
    U64(u64),
    /// A signed integer.
    I64(i64),
    /// A boolean.
    Bool(bool),
    /// `null` or a unit.
    Null,
}

impl Leaf<'_> {
    /// The cell text: numbers as serde_json writes them in `results.jsonl`
    /// (shortest round-trip form), a non-finite number and `null` empty,
    /// strings neutralised ([`neutralise`]).
    #[cfg(test)]
    pub fn cell(self) -> String {
        let mut out = Vec::new();
        self.write_cell(&mut out);
        // Only UTF-8 is written: str cells and serde_json's number text.
        String::from_utf8(out).unwrap_or_default()
    }

    /// Appends the cell text ([`Leaf::cell`]) to `out`, without allocating
    /// a string per cell (a sweep's final CSV has millions of cells).
    pub fn write_cell(self, out: &mut Vec<u8>) {
        match self {
            Leaf::Str(s) => neutralise(s, out),
            Leaf::F64(x) if x.is_finite() => json(x, out),
            Leaf::F64(_) | Leaf::Null => {}
            Leaf::U64(x) => json(x, out),
            Leaf::I64(x) => json(x, out),
            Leaf::Bool(b) => out.extend_from_slice(if b { b"true" } else { b"false" }),
        }
    }
}

/// Appends `x` as serde_json writes it (into a `Vec` it cannot fail; a
/// number it could not write would leave the cell empty, never wrong).
fn json<T: Serialize>(x: T, out: &mut Vec<u8>) {
    let _ = serde_json::to_writer(out, &x);
}

/// The CSV cell of a string, appended to `out`: cells a spreadsheet would
/// run as a formula (starting with `=`, `+`, `-`, `@`, tab or carriage
/// return) get a leading apostrophe. Numbers are not strings here and keep
/// their sign.
fn neutralise(s: &str, out: &mut Vec<u8>) {
    if let Some('=' | '+' | '-' | '@' | '\t' | '\r') = s.chars().next() {
        out.push(b'\'');
    }
    out.extend_from_slice(s.as_bytes());
}

/// Where the rows of records go: each row starts with [`RowSink::start`],
/// then every leaf with its column name.
pub(crate) trait RowSink {
    /// A new row.
    fn start(&mut self);
    /// A cell of the current row.
    fn leaf(&mut self, column: &str, leaf: Leaf<'_>);
}

/// Why a record does not flatten (a type the CSV has no cell for).
#[derive(Debug)]
pub(crate) struct CsvError(String);

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CsvError {}

impl ser::Error for CsvError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CsvError(msg.to_string())
    }
}

/// The rows of one record, handed to the kind's
/// [`crate::kinds::Kind::csv_rows`]: every row starts with the record's
/// header and its role.
pub(crate) struct CsvRows<'a> {
    header: &'a Header,
    sink: &'a mut dyn RowSink,
}

impl<'a> CsvRows<'a> {
    /// The rows of the record of `header`, into `sink`.
    pub fn new(header: &'a Header, sink: &'a mut dyn RowSink) -> Self {
        Self { header, sink }
    }

    /// The design's row: the fields of `body` but its top-level fields
    /// named in `leave_out` (the generic counterpart's, which get their own
    /// row).
    pub fn design<T: Serialize + ?Sized>(
        &mut self,
        body: &T,
        leave_out: &'static [&'static str],
    ) -> Result<(), CsvError> {
        self.begin(Role::Design)?;
        flatten(body, leave_out, self.sink)
    }

    /// The generic counterpart's row: the fields of `case` (which case of
    /// the variant it is, when the counterpart's own fields do not say)
    /// then those of `fields`.
    pub fn generic<A: Serialize + ?Sized, B: Serialize + ?Sized>(
        &mut self,
        case: &A,
        fields: &B,
    ) -> Result<(), CsvError> {
        self.begin(Role::Generic)?;
        flatten(case, &[], self.sink)?;
        flatten(fields, &[], self.sink)
    }

    fn begin(&mut self, role: Role) -> Result<(), CsvError> {
        self.sink.start();
        flatten(self.header, &[], self.sink)?;
        self.sink.leaf(ROLE, Leaf::Str(role.name()));
        Ok(())
    }
}

/// The column of a row's role.
const ROLE: &str = "role";

/// Leaves of `value` into `sink`, its top-level fields named in `skip`
/// left out.
fn flatten<T: Serialize + ?Sized>(
    value: &T,
    skip: &'static [&'static str],
    sink: &mut dyn RowSink,
) -> Result<(), CsvError> {
    let mut path = String::new();
    value.serialize(Flat {
        path: &mut path,
        sink,
        skip,
    })
}

/// The order of a kind's columns: groups in a fixed order, and within the
/// design and result groups the order in which the record types serialise
/// their fields ([`Columns`]).
pub(crate) struct ColumnPlan {
    case_columns: Vec<&'static str>,
}

/// Identification columns, in this order.
const IDENTIFICATION: [&str; 4] = ["case", ROLE, "variant", "buoy"];

/// Columns of a failed or infeasible case, after the results.
const STATUS: [&str; 2] = ["error", "feasible"];

impl ColumnPlan {
    /// The plan of a kind whose case columns are `case_columns`.
    pub fn new(case_columns: Vec<&'static str>) -> Self {
        Self { case_columns }
    }

    /// The sort key of a column: its group, and its place in a group
    /// whose order is fixed (0 where field order decides).
    fn key(&self, column: &str) -> (u8, usize) {
        if let Some(i) = IDENTIFICATION.iter().position(|c| *c == column) {
            return (0, i);
        }
        if column.starts_with("parameters.") {
            return (1, 0);
        }
        if column.starts_with("descriptors.") {
            return (1, 1);
        }
        if let Some(i) = self.case_columns.iter().position(|c| *c == column) {
            return (2, i);
        }
        if let Some(i) = STATUS.iter().position(|c| *c == column) {
            return (4, i);
        }
        if column.starts_with("infeasible.") {
            return (4, STATUS.len());
        }
        (3, 0)
    }

    /// `columns` (in field order) in the plan's order.
    pub fn order(&self, columns: Columns) -> Vec<String> {
        let mut names = columns.names;
        // A stable sort: field order stays within a group.
        names.sort_by_key(|c| self.key(c));
        names
    }
}

/// The union of the columns of rows, in field order: a column not seen
/// before goes right after the column that precedes it in its row, so a
/// field some rows lack sits where its type puts it whichever row comes
/// first.
#[derive(Debug, Default)]
pub(crate) struct Columns {
    names: Vec<String>,
    known: HashSet<String>,
}

impl Columns {
    /// Adds the columns of one row, in its order.
    pub fn add_row(&mut self, row: &[String]) {
        let mut at = 0;
        for column in row {
            if self.known.contains(column) {
                at = self
                    .names
                    .iter()
                    .position(|c| c == column)
                    .map_or(at, |i| i + 1);
            } else {
                self.names.insert(at, column.clone());
                self.known.insert(column.clone());
                at += 1;
            }
        }
    }
}

/// A [`RowSink`] that keeps the column names of each row (the first pass
/// of the final files).
#[derive(Debug, Default)]
pub(crate) struct RowColumns {
    /// Per row, its columns in field order.
    pub rows: Vec<Vec<String>>,
}

impl RowSink for RowColumns {
    fn start(&mut self) {
        self.rows.push(Vec::new());
    }

    fn leaf(&mut self, column: &str, _leaf: Leaf<'_>) {
        if let Some(row) = self.rows.last_mut() {
            row.push(column.to_string());
        }
    }
}

/// The position of each final column by name.
pub(crate) type ColumnIndex = HashMap<String, usize, foldhash::fast::FixedState>;

/// The index of the final `columns`.
pub(crate) fn column_index(columns: &[String]) -> ColumnIndex {
    columns
        .iter()
        .enumerate()
        .map(|(i, c)| (c.clone(), i))
        .collect()
}

/// A [`RowSink`] that lays the cells out in the final columns, as text
/// kept in one buffer per row (reused from record to record).
pub(crate) struct RowCells<'a> {
    index: &'a ColumnIndex,
    rows: Vec<CellRow>,
    used: usize,
}

/// One row's cells: their text, and each column's span of it (empty for a
/// column the row has no leaf of).
#[derive(Default)]
struct CellRow {
    text: Vec<u8>,
    spans: Vec<(usize, usize)>,
}

impl<'a> RowCells<'a> {
    /// Rows of the columns `index` (name to position).
    pub fn new(index: &'a ColumnIndex) -> Self {
        Self {
            index,
            rows: Vec::new(),
            used: 0,
        }
    }

    /// Forgets the rows (keeping their buffers) for the next record.
    pub fn clear(&mut self) {
        self.used = 0;
    }

    /// Writes the rows since [`RowCells::clear`] to `csv`, one record each.
    pub fn write<W: std::io::Write>(&self, csv: &mut ::csv::Writer<W>) -> ::csv::Result<()> {
        for row in &self.rows[..self.used] {
            csv.write_record(row.spans.iter().map(|&(a, b)| &row.text[a..b]))?;
        }
        Ok(())
    }
}

impl RowSink for RowCells<'_> {
    fn start(&mut self) {
        if self.used == self.rows.len() {
            self.rows.push(CellRow::default());
        }
        let row = &mut self.rows[self.used];
        row.text.clear();
        row.spans.clear();
        row.spans.resize(self.index.len(), (0, 0));
        self.used += 1;
    }

    fn leaf(&mut self, column: &str, leaf: Leaf<'_>) {
        let Some(row) = self.used.checked_sub(1).and_then(|r| self.rows.get_mut(r)) else {
            return;
        };
        if let Some(&i) = self.index.get(column) {
            let start = row.text.len();
            leaf.write_cell(&mut row.text);
            row.spans[i] = (start, row.text.len());
        }
    }
}

/// The serializer that flattens: the current column name is `path`.
struct Flat<'a> {
    path: &'a mut String,
    sink: &'a mut dyn RowSink,
    skip: &'static [&'static str],
}

impl<'a> Flat<'a> {
    fn leaf(self, leaf: Leaf<'_>) -> Result<(), CsvError> {
        self.sink.leaf(self.path, leaf);
        Ok(())
    }

    fn compound(self, mode: Mode) -> Compound<'a> {
        let at = self.path.len();
        Compound {
            path: self.path,
            sink: self.sink,
            skip: self.skip,
            at,
            base: at,
            index: 0,
            mode,
            skipping: false,
        }
    }

    /// A compound for an array of `len` entries.
    fn array(self, len: Option<usize>) -> Compound<'a> {
        let mode = match len {
            Some(2) => Mode::Pair(None),
            Some(n) if n > MAX_INDEXED => Mode::Skip,
            _ => Mode::Indexed,
        };
        self.compound(mode)
    }

    /// A compound under the tag `variant` (an externally tagged enum).
    fn tagged(self, variant: &'static str, mode: Mode) -> Compound<'a> {
        let base = self.path.len();
        push_name(self.path, variant);
        let mut c = self.compound(mode);
        c.base = base;
        c
    }
}

/// Appends `.name` to `path` (no dot at the root).
fn push_name(path: &mut String, name: &str) {
    if !path.is_empty() {
        path.push('.');
    }
    path.push_str(name);
}

/// What the entries of a compound are.
enum Mode {
    /// Named fields or map entries.
    Fields,
    /// Array entries named by index.
    Indexed,
    /// A two-entry array: a phasor if both are numbers; holds the first
    /// entry's number until the second says.
    Pair(Option<Leaf<'static>>),
    /// An array too long for columns.
    Skip,
}

/// A struct, map or array being flattened.
struct Compound<'a> {
    path: &'a mut String,
    sink: &'a mut dyn RowSink,
    skip: &'static [&'static str],
    /// Length of the compound's own column name (children append to it).
    at: usize,
    /// Length to restore at the end (before a variant tag).
    base: usize,
    index: usize,
    mode: Mode,
    /// The map value to come belongs to a left-out key.
    skipping: bool,
}

impl Compound<'_> {
    /// The child `name` with value `value`.
    fn child<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> Result<(), CsvError> {
        push_name(self.path, name);
        let r = value.serialize(Flat {
            path: self.path,
            sink: self.sink,
            skip: &[],
        });
        self.path.truncate(self.at);
        r
    }

    /// The leaf child `name`.
    fn leaf_child(&mut self, name: &str, leaf: Leaf<'_>) {
        push_name(self.path, name);
        self.sink.leaf(self.path, leaf);
        self.path.truncate(self.at);
    }

    /// True for a top-level field the row leaves out.
    fn skipped(&self, key: &str) -> bool {
        self.at == 0 && self.skip.contains(&key)
    }

    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        let i = self.index;
        self.index += 1;
        let held = match &mut self.mode {
            Mode::Skip => return Ok(()),
            Mode::Fields | Mode::Indexed => return self.child(&i.to_string(), value),
            Mode::Pair(held) => held.take(),
        };
        match (i, held, value.serialize(NumberProbe)) {
            // The first entry of a pair: a number waits for the second to
            // know whether the pair is a phasor.
            (0, _, Ok(n)) => {
                self.mode = Mode::Pair(Some(n));
                Ok(())
            }
            (1, Some(n), Ok(m)) => {
                self.leaf_child("re", n);
                self.leaf_child("im", m);
                Ok(())
            }
            (1, Some(n), Err(_)) => {
                self.leaf_child("0", n);
                self.child("1", value)
            }
            _ => self.child(&i.to_string(), value),
        }
    }

    fn finish(self) -> Result<(), CsvError> {
        // A one-entry "pair" cannot happen (its length was 2), but a
        // number held back must not be lost.
        if let Mode::Pair(Some(n)) = self.mode {
            push_name(self.path, "0");
            self.sink.leaf(self.path, n);
        }
        self.path.truncate(self.base);
        Ok(())
    }
}

impl<'a> ser::Serializer for Flat<'a> {
    type Ok = ();
    type Error = CsvError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_bool(self, v: bool) -> Result<(), CsvError> {
        self.leaf(Leaf::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<(), CsvError> {
        self.leaf(Leaf::I64(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<(), CsvError> {
        self.leaf(Leaf::I64(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<(), CsvError> {
        self.leaf(Leaf::I64(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<(), CsvError> {
        self.leaf(Leaf::I64(v))
    }
    fn serialize_u8(self, v: u8) -> Result<(), CsvError> {
        self.leaf(Leaf::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<(), CsvError> {
        self.leaf(Leaf::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<(), CsvError> {
        self.leaf(Leaf::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<(), CsvError> {
        self.leaf(Leaf::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<(), CsvError> {
        self.leaf(Leaf::F64(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<(), CsvError> {
        self.leaf(Leaf::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<(), CsvError> {
        let mut buf = [0u8; 4];
        let s: &str = v.encode_utf8(&mut buf);
        self.sink.leaf(self.path, Leaf::Str(s));
        Ok(())
    }
    fn serialize_str(self, v: &str) -> Result<(), CsvError> {
        self.leaf(Leaf::Str(v))
    }
    fn serialize_bytes(self, _v: &[u8]) -> Result<(), CsvError> {
        Err(CsvError(format!("{}: bytes have no CSV cell", self.path)))
    }
    fn serialize_none(self) -> Result<(), CsvError> {
        self.leaf(Leaf::Null)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), CsvError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CsvError> {
        // A unit body (nothing) has no column; a unit field is null.
        if self.path.is_empty() {
            return Ok(());
        }
        self.leaf(Leaf::Null)
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), CsvError> {
        self.serialize_unit()
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
    ) -> Result<(), CsvError> {
        self.leaf(Leaf::Str(variant))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        let mut c = self.compound(Mode::Fields);
        c.child(variant, value)?;
        c.finish()
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Compound<'a>, CsvError> {
        Ok(self.array(len))
    }
    fn serialize_tuple(self, len: usize) -> Result<Compound<'a>, CsvError> {
        Ok(self.array(Some(len)))
    }
    fn serialize_tuple_struct(
        self,
        _name: &'static str,
        len: usize,
    ) -> Result<Compound<'a>, CsvError> {
        Ok(self.array(Some(len)))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Compound<'a>, CsvError> {
        let mode = match len {
            2 => Mode::Pair(None),
            n if n > MAX_INDEXED => Mode::Skip,
            _ => Mode::Indexed,
        };
        Ok(self.tagged(variant, mode))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Compound<'a>, CsvError> {
        Ok(self.compound(Mode::Fields))
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Compound<'a>, CsvError> {
        Ok(self.compound(Mode::Fields))
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'a>, CsvError> {
        Ok(self.tagged(variant, Mode::Fields))
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        self.element(value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        if self.skipped(key) {
            return Ok(());
        }
        self.child(key, value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        self.child(key, value)
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = CsvError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), CsvError> {
        // The key goes straight into the column name; the value follows.
        if !self.path.is_empty() {
            self.path.push('.');
        }
        let start = self.path.len();
        key.serialize(KeyWriter(self.path))?;
        self.skipping = self.at == 0 && self.skip.contains(&&self.path[start..]);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        let r = if std::mem::take(&mut self.skipping) {
            Ok(())
        } else {
            value.serialize(Flat {
                path: self.path,
                sink: self.sink,
                skip: &[],
            })
        };
        self.path.truncate(self.at);
        r
    }
    fn end(self) -> Result<(), CsvError> {
        self.finish()
    }
}

/// Writes a map key into a column name.
struct KeyWriter<'a>(&'a mut String);

impl ser::Serializer for KeyWriter<'_> {
    type Ok = ();
    type Error = CsvError;
    type SerializeSeq = Impossible<(), CsvError>;
    type SerializeTuple = Impossible<(), CsvError>;
    type SerializeTupleStruct = Impossible<(), CsvError>;
    type SerializeTupleVariant = Impossible<(), CsvError>;
    type SerializeMap = Impossible<(), CsvError>;
    type SerializeStruct = Impossible<(), CsvError>;
    type SerializeStructVariant = Impossible<(), CsvError>;

    fn serialize_str(self, v: &str) -> Result<(), CsvError> {
        self.0.push_str(v);
        Ok(())
    }
    fn serialize_char(self, v: char) -> Result<(), CsvError> {
        self.0.push(v);
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
    ) -> Result<(), CsvError> {
        self.serialize_str(variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        value.serialize(self)
    }
    fn serialize_bool(self, v: bool) -> Result<(), CsvError> {
        write!(self.0, "{v}").map_err(ser::Error::custom)
    }
    fn serialize_i8(self, v: i8) -> Result<(), CsvError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i16(self, v: i16) -> Result<(), CsvError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i32(self, v: i32) -> Result<(), CsvError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i64(self, v: i64) -> Result<(), CsvError> {
        write!(self.0, "{v}").map_err(ser::Error::custom)
    }
    fn serialize_u8(self, v: u8) -> Result<(), CsvError> {
        self.serialize_u64(v.into())
    }
    fn serialize_u16(self, v: u16) -> Result<(), CsvError> {
        self.serialize_u64(v.into())
    }
    fn serialize_u32(self, v: u32) -> Result<(), CsvError> {
        self.serialize_u64(v.into())
    }
    fn serialize_u64(self, v: u64) -> Result<(), CsvError> {
        write!(self.0, "{v}").map_err(ser::Error::custom)
    }
    fn serialize_f32(self, _v: f32) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_f64(self, _v: f64) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_bytes(self, _v: &[u8]) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_none(self) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _value: &T) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_unit(self) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _value: &T,
    ) -> Result<(), CsvError> {
        Err(not_a_key())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Self::SerializeSeq, CsvError> {
        Err(not_a_key())
    }
    fn serialize_tuple(self, _len: usize) -> Result<Self::SerializeTuple, CsvError> {
        Err(not_a_key())
    }
    fn serialize_tuple_struct(
        self,
        _name: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleStruct, CsvError> {
        Err(not_a_key())
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, CsvError> {
        Err(not_a_key())
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, CsvError> {
        Err(not_a_key())
    }
    fn serialize_struct(
        self,
        _name: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStruct, CsvError> {
        Err(not_a_key())
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, CsvError> {
        Err(not_a_key())
    }
}

fn not_a_key() -> CsvError {
    CsvError("a map key that is not a string or an integer".into())
}

/// Says whether a value is a number (the entries of a phasor): `Ok` with
/// the number, `Err` for anything else.
struct NumberProbe;

impl ser::Serializer for NumberProbe {
    type Ok = Leaf<'static>;
    type Error = CsvError;
    type SerializeSeq = Impossible<Leaf<'static>, CsvError>;
    type SerializeTuple = Impossible<Leaf<'static>, CsvError>;
    type SerializeTupleStruct = Impossible<Leaf<'static>, CsvError>;
    type SerializeTupleVariant = Impossible<Leaf<'static>, CsvError>;
    type SerializeMap = Impossible<Leaf<'static>, CsvError>;
    type SerializeStruct = Impossible<Leaf<'static>, CsvError>;
    type SerializeStructVariant = Impossible<Leaf<'static>, CsvError>;

    fn serialize_i8(self, v: i8) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::I64(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::I64(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::I64(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::I64(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::F64(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Leaf<'static>, CsvError> {
        Ok(Leaf::F64(v))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Leaf<'static>, CsvError> {
        value.serialize(self)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<Leaf<'static>, CsvError> {
        value.serialize(self)
    }
    fn serialize_bool(self, _v: bool) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_char(self, _v: char) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_str(self, _v: &str) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_bytes(self, _v: &[u8]) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_none(self) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_unit(self) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
    ) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _value: &T,
    ) -> Result<Leaf<'static>, CsvError> {
        Err(not_a_number())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Self::SerializeSeq, CsvError> {
        Err(not_a_number())
    }
    fn serialize_tuple(self, _len: usize) -> Result<Self::SerializeTuple, CsvError> {
        Err(not_a_number())
    }
    fn serialize_tuple_struct(
        self,
        _name: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleStruct, CsvError> {
        Err(not_a_number())
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, CsvError> {
        Err(not_a_number())
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, CsvError> {
        Err(not_a_number())
    }
    fn serialize_struct(
        self,
        _name: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStruct, CsvError> {
        Err(not_a_number())
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, CsvError> {
        Err(not_a_number())
    }
}

fn not_a_number() -> CsvError {
    CsvError("not a number".into())
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Serialize;
    use serde_json::Value;

    use super::*;

    /// The cells of `value` flattened from its JSON, in the rules of the
    /// module doc: the reference the typed flattening must agree with.
    fn json_cells(path: &str, v: &Value, out: &mut Vec<(String, String)>) {
        let name = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match v {
            Value::Object(m) => m.iter().for_each(|(k, x)| json_cells(&name(k), x, out)),
            Value::Array(a) if a.len() == 2 && a.iter().all(Value::is_number) => {
                json_cells(&name("re"), &a[0], out);
                json_cells(&name("im"), &a[1], out);
            }
            Value::Array(a) if a.len() <= MAX_INDEXED => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| json_cells(&name(&i.to_string()), x, out)),
            Value::Array(_) => {}
            Value::String(s) => out.push((path.to_string(), Leaf::Str(s).cell())),
            Value::Null => out.push((path.to_string(), String::new())),
            other => out.push((path.to_string(), other.to_string())),
        }
    }

    #[derive(Serialize)]
    #[serde(rename_all = "snake_case")]
    enum Kind {
        Converged,
        Tagged(f64),
        Shaped { side_m: f64 },
    }

    #[derive(Serialize)]
    struct Inner {
        phasor: [f64; 2],
        not_phasor: [bool; 2],
        mixed: (f64, String),
        modes: [[f64; 3]; 3],
        long: Vec<f64>,
        status: Kind,
        note: Option<String>,
    }

    #[derive(Serialize)]
    struct Body {
        omega_rad_s: f64,
        #[serde(flatten)]
        inner: Inner,
        count: usize,
        by_name: BTreeMap<String, f64>,
        tagged: Kind,
        shaped: Kind,
        pairs: Vec<[f64; 2]>,
        generic: Option<f64>,
    }

    fn body() -> Body {
        Body {
            omega_rad_s: 0.1,
            inner: Inner {
                phasor: [1.0, -2e-3],
                not_phasor: [true, false],
                mixed: (3.5, "=SUM(A1)".into()),
                modes: [[1.0, 0.0, 0.5], [0.0, 1.0, 0.0], [1e300, -0.0, 7.0]],
                long: (0..17).map(f64::from).collect(),
                status: Kind::Converged,
                note: None,
            },
            count: 7,
            by_name: [("buoy.radius_m".to_string(), 5.0)].into_iter().collect(),
            tagged: Kind::Tagged(2.5),
            shaped: Kind::Shaped { side_m: 1.25 },
            pairs: vec![[1.0, 2.0], [3.0, 4.0]],
            generic: Some(1.0),
        }
    }

    /// Collects the leaves of one value as (column, cell).
    #[derive(Default)]
    struct Cells(Vec<(String, String)>);

    impl RowSink for Cells {
        fn start(&mut self) {}
        fn leaf(&mut self, column: &str, leaf: Leaf<'_>) {
            self.0.push((column.to_string(), leaf.cell()));
        }
    }

    /// Cell texts: numbers exactly as `results.jsonl` writes them, a
    /// non-finite number and null empty, booleans as words, and a string a
    /// spreadsheet would run as a formula behind an apostrophe.
    #[test]
    fn analytic_cell_texts() {
        for x in [0.1, -0.0, 1e-7, 45.0, 1.0 / 3.0, f64::MAX, 5e-324] {
            assert_eq!(Leaf::F64(x).cell(), serde_json::to_string(&x).unwrap());
        }
        assert_eq!(Leaf::F64(f64::NAN).cell(), "");
        assert_eq!(Leaf::F64(f64::NEG_INFINITY).cell(), "");
        assert_eq!(Leaf::Null.cell(), "");
        assert_eq!(Leaf::U64(u64::MAX).cell(), u64::MAX.to_string());
        assert_eq!(Leaf::I64(-7).cell(), "-7");
        assert_eq!(Leaf::Bool(false).cell(), "false");
        assert_eq!(Leaf::Str("=1+1").cell(), "'=1+1");
        assert_eq!(Leaf::Str("-3").cell(), "'-3");
        assert_eq!(Leaf::Str("\tx").cell(), "'\tx");
        assert_eq!(Leaf::Str("spamd, generic").cell(), "spamd, generic");
    }

    /// The typed flattening gives the cells the JSON of the same value
    /// flattens to (phasors, indexed and long arrays, maps, enums, nulls,
    /// neutralised strings), in field order where the JSON's map is
    /// sorted by name, and a top-level field left out is left out.
    #[test]
    fn prop_typed_flattening_matches_the_json_rules() {
        let b = body();
        let mut typed = Cells::default();
        flatten(&b, &[], &mut typed).unwrap();
        let mut json = Vec::new();
        json_cells("", &serde_json::to_value(&b).unwrap(), &mut json);
        let mut sorted = typed.0.clone();
        sorted.sort();
        json.sort();
        assert_eq!(sorted, json);
        let names: Vec<&str> = typed.0.iter().map(|(c, _)| c.as_str()).collect();
        assert_eq!(names[0], "omega_rad_s");
        assert_eq!(&names[1..3], ["phasor.re", "phasor.im"]);
        assert_eq!(names.last(), Some(&"generic"));
        let mut without = Cells::default();
        flatten(&b, &["generic", "phasor"], &mut without).unwrap();
        assert_eq!(without.0.len() + 3, typed.0.len());
        assert!(without
            .0
            .iter()
            .all(|(c, _)| c != "generic" && !c.starts_with("phasor")));
    }

    /// Rows with optional fields merge into one order whichever comes
    /// first, and the plan puts identification, design, case, results and
    /// status in that order.
    #[test]
    fn prop_columns_merge_in_field_order_and_plan_groups() {
        let row = |names: &[&str]| names.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
        let full = row(&[
            "case",
            "buoy",
            "parameters.b",
            "omega_rad_s",
            "power_w",
            "note",
            "rcw",
        ]);
        let short = row(&[
            "case",
            "buoy",
            "parameters.b",
            "omega_rad_s",
            "power_w",
            "rcw",
        ]);
        let failed = row(&["case", "buoy", "parameters.b", "error"]);
        let mut orders = Vec::new();
        for rows in [
            vec![&full, &short, &failed],
            vec![&short, &failed, &full],
            vec![&failed, &short, &full],
        ] {
            let mut c = Columns::default();
            for r in rows {
                c.add_row(r);
            }
            c.add_row(&row(&["case", "role"]));
            orders.push(ColumnPlan::new(vec!["omega_rad_s"]).order(c));
        }
        let expected = row(&[
            "case",
            "role",
            "buoy",
            "parameters.b",
            "omega_rad_s",
            "power_w",
            "note",
            "rcw",
            "error",
        ]);
        for o in orders {
            assert_eq!(o, expected);
        }
    }
}
