//! The design grid: the Cartesian product of swept design parameters.

use super::common::GridPoint;
use super::limits::SWEEPABLE_LIMITS;
use super::validate::{root, values, Ctx};
use crate::error::StudyError;
use crate::file::ParameterWire;

/// Parameters a design grid may vary.
pub(crate) const SWEEPABLE: &[&str] = &[
    "buoy.radius_m",
    "buoy.submergence_m",
    "buoy.water_depth_m",
    "buoy.weight_to_buoyancy",
    "buoy.mass_ratio",
    "buoy.offset_radius_m",
    "buoy.offset_angle_deg",
    "buoy.drag_coefficient",
    "wave.amplitude_m",
    "optimiser.tether_min_m",
    "optimiser.tether_max_m",
];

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
    let mut grid: Vec<GridPoint> = vec![Vec::new()];
    for (i, p) in parameters.iter().enumerate() {
        let path = root().key("parameters").index(i);
        if !SWEEPABLE.contains(&p.name.as_str()) && !SWEEPABLE_LIMITS.contains(&p.name.as_str()) {
            return Err(cx.err(
                &path.key("name"),
                format!("\"{}\"", p.name),
                format!(
                    "must be one of {}, {}",
                    SWEEPABLE.join(", "),
                    SWEEPABLE_LIMITS.join(", ")
                ),
            ));
        }
        if parameters[..i].iter().any(|q| q.name == p.name) {
            return Err(cx.err(
                &path.key("name"),
                format!("\"{}\"", p.name),
                "is swept twice",
            ));
        }
        let vals = values(cx, &path.key("values"), &p.values)?;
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
