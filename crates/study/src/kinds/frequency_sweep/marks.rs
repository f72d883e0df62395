//! Marks over the per-frequency optima that miss a limit, shared by the
//! figures of frequency and tether sweeps.

use super::record::OptimumBody;
use crate::figure::axes::{MarkerShape, Marks, INADMISSIBLE};
use crate::figure::inadmissible_label;
use crate::records::OptimumFields;

/// Red crosses at (`x`, `f` of the optimum) over the records whose optimum
/// misses a limit, the SPAMD's and (if `with_generic`: its curve is drawn)
/// the generic buoy's, the legend naming the limits missed; none when
/// every optimum is admissible.
pub(crate) fn inadmissible_marks(
    recs: &[&OptimumBody],
    x: impl Fn(&OptimumBody) -> f64,
    f: impl Fn(&OptimumFields) -> f64,
    with_generic: bool,
) -> Vec<Marks> {
    let mut points = Vec::new();
    let mut names = Vec::new();
    for r in recs {
        if !r.admissible {
            points.push((x(r), f(&r.optimum)));
            names.extend(r.violated.iter());
        }
        if let (true, Some(g), Some(false)) = (with_generic, &r.generic, r.generic_admissible) {
            points.push((x(r), f(g)));
        }
    }
    if points.is_empty() {
        return Vec::new();
    }
    vec![Marks::new(
        inadmissible_label(names),
        points,
        MarkerShape::Cross,
        INADMISSIBLE,
    )
    .sized(7)]
}
