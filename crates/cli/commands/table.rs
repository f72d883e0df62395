//! Lays out a run's [`SummaryTable`] for the terminal: numbers right-aligned
//! with four significant digits, text left-aligned, the units on a second
//! header line, and a dash where a row has no value.

use spamd_study::{Cell, SummaryTable};

/// Four significant digits: fixed-point between 1e-3 and 1e5, scientific
/// outside, so that a column of powers or ratios reads at a glance.
pub fn significant(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs();
    if magnitude != 0.0 && !(1e-3..1e5).contains(&magnitude) {
        return format!("{x:.3e}");
    }
    let digits = if magnitude == 0.0 {
        0
    } else {
        (3 - magnitude.log10().floor() as i32).clamp(0, 6) as usize
    };
    format!("{x:.digits$}")
}

fn cell_text(cell: &Cell) -> String {
    match cell {
        Cell::Text(s) => s.clone(),
        Cell::Number(x) => significant(*x),
        Cell::Count(n) => n.to_string(),
        Cell::Missing => "-".into(),
    }
}

/// Rows up to which a wide table is shown transposed (one line per column),
/// which reads better than one very long line.
const TRANSPOSE_ROWS: usize = 3;

/// The table as lines of text: the title, then either two header lines and
/// a line per row, or, for a few rows of many columns, a line per column;
/// then the notes.
pub fn render(table: &SummaryTable) -> Vec<String> {
    let mut out = vec![table.title.clone()];
    if table.rows.len() <= TRANSPOSE_ROWS && table.columns.len() > 4 {
        out.extend(transposed(table));
    } else {
        out.extend(by_rows(table));
    }
    out.extend(table.notes.iter().map(|n| format!("note: {n}")));
    out
}

/// A line per column: "heading [unit]  value  value", left-aligned (a row
/// of text, such as the regime changes, would push right-aligned numbers
/// far from their headings).
fn transposed(table: &SummaryTable) -> Vec<String> {
    let names: Vec<String> = table
        .columns
        .iter()
        .map(|c| match &c.unit {
            Some(u) => format!("{} [{u}]", c.heading),
            None => c.heading.clone(),
        })
        .collect();
    let name_width = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    let cells: Vec<Vec<String>> = table
        .rows
        .iter()
        .map(|r| r.iter().map(cell_text).collect())
        .collect();
    let widths: Vec<usize> = cells
        .iter()
        .map(|r| r.iter().map(|s| s.chars().count()).max().unwrap_or(0))
        .collect();
    names
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let values: Vec<String> = cells
                .iter()
                .zip(&widths)
                .map(|(r, &w)| format!("{:<w$}", r[j]))
                .collect();
            format!("  {name:<name_width$}  {}", values.join("  "))
                .trim_end()
                .to_string()
        })
        .collect()
}

/// Two header lines (headings, units) and a line per row.
fn by_rows(table: &SummaryTable) -> Vec<String> {
    let headings: Vec<String> = table.columns.iter().map(|c| c.heading.clone()).collect();
    let units: Vec<String> = table
        .columns
        .iter()
        .map(|c| c.unit.as_ref().map_or(String::new(), |u| format!("[{u}]")))
        .collect();
    let cells: Vec<Vec<String>> = table
        .rows
        .iter()
        .map(|r| r.iter().map(cell_text).collect())
        .collect();
    let widths: Vec<usize> = (0..table.columns.len())
        .map(|j| {
            std::iter::once(&headings[j])
                .chain(std::iter::once(&units[j]))
                .chain(cells.iter().map(|r| &r[j]))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    // A column is text (left-aligned) if any of its cells is text.
    let left: Vec<bool> = (0..table.columns.len())
        .map(|j| {
            table
                .rows
                .iter()
                .any(|r| matches!(r.get(j), Some(Cell::Text(_))))
        })
        .collect();
    let line = |row: &[String]| -> String {
        row.iter()
            .enumerate()
            .map(|(j, s)| {
                let w = widths[j];
                if left[j] {
                    format!("{s:<w$}")
                } else {
                    format!("{s:>w$}")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = vec![line(&headings)];
    if units.iter().any(|u| !u.is_empty()) {
        out.push(line(&units));
    }
    out.extend(cells.iter().map(|r| line(r)));
    out
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn analytic_significant_keeps_four_digits() {
        assert_eq!(significant(0.931_24), "0.9312");
        assert_eq!(significant(17.759_35), "17.76");
        assert_eq!(significant(748.1), "748.1");
        assert_eq!(significant(17_759.35), "17759");
        assert_eq!(significant(1.481_18e5), "1.481e5");
        assert_eq!(significant(2.1e-4), "2.100e-4");
        assert_eq!(significant(0.0), "0");
    }
}
