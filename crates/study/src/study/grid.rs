//! The design grid: the Cartesian product of swept design parameters.

use super::common::GridPoint;
use super::validate::{root, values, Ctx};
use crate::error::StudyError;
use crate::file::parameters::sweepable;
use crate::file::ParameterWire;

/// Most points a design grid may have.
pub(crate) const MAX_GRID_POINTS: usize = 100_000;

/// The Cartesian product of the swept parameters, first parameter slowest.
pub(crate) fn parameter_grid(
    cx: &Ctx,
    parameters: &[ParameterWire],
) -> Result<Vec<GridPoint>, StudyError> {
    // The size of the grid, counted before it is built.
    let size = parameters.iter().fold(1usize, |n, p| {
        n.saturating_mul(match &p.values {
            crate::file::ValuesWire::List(l) => l.len(),
            crate::file::ValuesWire::Range(r) => r.count,
        })
    });
    if size > MAX_GRID_POINTS {
        return Err(cx.err(
            &root().key("parameters"),
            format!("{size} points"),
            format!("the grid must have <= {MAX_GRID_POINTS} points"),
        ));
    }
    // A parameter with a bad name or bad values is left out of the grid
    // (its error recorded), so the others are still checked.
    let mut grid: Vec<GridPoint> = vec![Vec::new()];
    for (i, p) in parameters.iter().enumerate() {
        let path = root().key("parameters").index(i);
        if !sweepable().any(|s| s == p.name) {
            let names: Vec<&str> = sweepable().collect();
            cx.report(cx.err(
                &path.key("name"),
                format!("\"{}\"", p.name),
                format!("must be one of {}", names.join(", ")),
            ));
            continue;
        }
        if parameters[..i].iter().any(|q| q.name == p.name) {
            cx.report(cx.err(
                &path.key("name"),
                format!("\"{}\"", p.name),
                "is swept twice",
            ));
            continue;
        }
        let Some(vals) = cx.ok(values(cx, &path.key("values"), &p.values)) else {
            continue;
        };
        grid = grid
            .into_iter()
            .flat_map(|point| {
                vals.iter().map(move |&v| {
                    let mut next = point.clone();
                    next.push((i, p.name.clone(), v));
                    next
                })
            })
            .collect();
    }
    Ok(grid)
}
