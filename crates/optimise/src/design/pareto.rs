//! The non-dominated subset of evaluated designs.

/// Indices of the points of `points` (value to maximise, cost to
/// minimise) that no other point dominates (at least as good in both and
/// better in one), by increasing cost. Of exact duplicates the first is
/// kept; non-finite points are left out.
pub fn non_dominated(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    // By cost, then by value (best first), then by index.
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.1.total_cmp(&pb.1)
            .then(pb.0.total_cmp(&pa.0))
            .then(a.cmp(&b))
    });
    let mut front = Vec::new();
    let mut best = f64::NEG_INFINITY;
    for i in order {
        // Every earlier point costs no more: this one is on the front only
        // if it is worth strictly more than all of them.
        if points[i].0 > best {
            best = points[i].0;
            front.push(i);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hand-made set: the staircase is the front.
    #[test]
    fn analytic_front_of_a_staircase() {
        let pts = [
            (1.0, 1.0),
            (2.0, 2.0),
            (1.5, 2.5), // dominated by (2, 2)
            (3.0, 3.0),
            (3.0, 3.5), // dominated by (3, 3)
            (0.5, 1.0), // dominated by (1, 1)
            (f64::NAN, 0.0),
        ];
        assert_eq!(non_dominated(&pts), vec![0, 1, 3]);
    }
}
