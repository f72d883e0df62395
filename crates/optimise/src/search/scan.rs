//! The coarse scan over the tether length and the choice of the scan
//! points that local refinements start from (SPEC 8.4, 9.3, 10.6).

/// `n` (>= 2) evenly spaced lengths over [min, max], both bounds exact,
/// plus `extra` clamped into the range when it is finite; sorted, without
/// lengths closer than 1e-9 of the range to another.
pub(crate) fn scan_lengths(min: f64, max: f64, n: usize, extra: Option<f64>) -> Vec<f64> {
    let mut ls: Vec<f64> = (0..n)
        .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
        .collect();
    ls[n - 1] = max;
    if let Some(l) = extra.filter(|l| l.is_finite()) {
        ls.push(l.clamp(min, max));
    }
    ls.sort_by(f64::total_cmp);
    ls.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (max - min));
    ls
}

/// Indices of scan points by `powers` (W, in scan order; a non-finite power
/// ranks last): the local maxima of the scan first, then the rest, each by
/// descending power.
pub(crate) fn candidates(powers: &[f64]) -> Vec<usize> {
    let n = powers.len();
    let power = |i: usize| {
        if powers[i].is_finite() {
            powers[i]
        } else {
            f64::NEG_INFINITY
        }
    };
    let is_peak =
        |i: usize| (i == 0 || power(i) >= power(i - 1)) && (i + 1 == n || power(i) >= power(i + 1));
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        is_peak(b)
            .cmp(&is_peak(a))
            .then(power(b).total_cmp(&power(a)))
    });
    order
}

/// Refines from the first `starts` of `order` and keeps the refinement of
/// the highest `power` (the first of equals); `None` when nothing was
/// refined.
pub(crate) fn best_refinement<R>(
    order: &[usize],
    starts: usize,
    mut refine: impl FnMut(usize) -> R,
    power: impl Fn(&R) -> f64,
) -> Option<R> {
    let mut best: Option<R> = None;
    for &i in order.iter().take(starts) {
        let r = refine(i);
        if best.as_ref().is_none_or(|b| power(&r) > power(b)) {
            best = Some(r);
        }
    }
    best
}
