//! The run's summary as a short table for the terminal: every kind says
//! which few numbers of its `summary.json` a reader wants first
//! ([`crate::kinds::Kind::table`]); the CLI lays the table out. Cells stay
//! typed (numbers are numbers) so that the layout, not the kind, decides how
//! many digits a terminal shows.

use crate::engine::summary::{Peak, VariantHeader};

/// Most rows a table shows (the best first where the kind ranks them);
/// `summary.json` holds them all.
pub(crate) const MAX_TABLE_ROWS: usize = 12;

/// One column: its heading and unit (`None` for a ratio or a count).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Heading, e.g. "band-mean RCW".
    pub heading: String,
    /// Unit, e.g. "kW" or "rad/s".
    pub unit: Option<String>,
}

/// One cell of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text: a buoy's label, a list of regime boundaries.
    Text(String),
    /// A number (shown with a few significant digits).
    Number(f64),
    /// A count.
    Count(usize),
    /// Nothing to show (no such value for this row).
    Missing,
}

impl Cell {
    /// A number, or [`Cell::Missing`] for `None`.
    pub fn number(x: Option<f64>) -> Self {
        x.map_or(Cell::Missing, Cell::Number)
    }
}

/// A compact table of a complete run's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryTable {
    /// What the rows are, e.g. "optimum per buoy over 30 frequencies".
    pub title: String,
    /// Columns, left to right.
    pub columns: Vec<Column>,
    /// Rows of cells, one per column.
    pub rows: Vec<Vec<Cell>>,
    /// Lines under the table (rows left out, what a figure shows, caveats).
    pub notes: Vec<String>,
}

impl SummaryTable {
    /// An empty table titled `title` with the `columns` given as
    /// `(heading, unit)` pairs.
    pub(crate) fn new(title: impl Into<String>, columns: &[(&str, Option<&str>)]) -> Self {
        Self {
            title: title.into(),
            columns: columns
                .iter()
                .map(|(h, u)| Column {
                    heading: (*h).to_string(),
                    unit: u.map(str::to_string),
                })
                .collect(),
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Adds a row (one cell per column); [`SummaryTable::finish`] cuts the
    /// table to [`MAX_TABLE_ROWS`] once every row is pushed.
    pub(crate) fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len(), "one cell per column");
        self.rows.push(row);
    }

    /// Cuts the table to [`MAX_TABLE_ROWS`] rows, saying how many were left
    /// out and where they are.
    pub(crate) fn finish(mut self) -> Self {
        if self.rows.len() > MAX_TABLE_ROWS {
            let left = self.rows.len() - MAX_TABLE_ROWS;
            self.rows.truncate(MAX_TABLE_ROWS);
            self.notes
                .push(format!("... and {left} more rows in summary.json"));
        }
        self
    }
}

/// The label of a summary's variant in a table: its buoy, then its swept
/// parameters (`spamd radius_m=5`), so that the rows of a design sweep say
/// which design they are.
pub(crate) fn header_label(header: &VariantHeader) -> Cell {
    let mut label = header.buoy.clone();
    for (name, value) in &header.parameters {
        // "buoy." is every design parameter's prefix: it says nothing here.
        let name = name.strip_prefix("buoy.").unwrap_or(name);
        label.push_str(&format!(" {name}={value}"));
    }
    Cell::Text(label)
}

/// A peak as "value at omega rad/s" in two cells (value, frequency).
pub(crate) fn peak_cells(peak: Option<Peak>) -> [Cell; 2] {
    match peak {
        Some(p) => [Cell::Number(p.value), Cell::Number(p.omega_rad_s)],
        None => [Cell::Missing, Cell::Missing],
    }
}

/// A value in W as kW (tables read in kW: the powers are 1e3-1e5 W).
pub(crate) fn kw(power_w: Option<f64>) -> Cell {
    Cell::number(power_w.map(|p| p / 1e3))
}
