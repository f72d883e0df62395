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

/// The local maxima of the scan (`powers` in scan order, W), by
/// descending power; a plateau counts once (its first point). Empty only
/// when no power is finite.
pub(crate) fn peaks(powers: &[f64]) -> Vec<usize> {
    let n = powers.len();
    let mut order: Vec<usize> = (0..n)
        .filter(|&i| {
            powers[i].is_finite()
                && (i == 0 || powers[i - 1] < powers[i] || powers[i - 1].is_nan())
                && (i + 1 == n || powers[i] >= powers[i + 1] || !powers[i + 1].is_finite())
        })
        .collect();
    order.sort_by(|&a, &b| powers[b].total_cmp(&powers[a]));
    order
}

/// Where Newton refinements start: the scan's [`peaks`], then the points
/// on the slope of a peak of another branch (`branch[i]` labels the seed's
/// closed-form branch, e.g. K on its bound or not: a slope point whose
/// uphill neighbour is of another branch can belong to a basin whose top
/// lies between two scan points), each group by descending power.
pub(crate) fn newton_starts(powers: &[f64], branch: &[bool]) -> Vec<usize> {
    let n = powers.len();
    let mut order = peaks(powers);
    let mut edges: Vec<usize> = (0..n)
        .filter(|i| !order.contains(i) && powers[*i].is_finite())
        .filter(|&i| {
            let up = [i.checked_sub(1), (i + 1 < n).then_some(i + 1)]
                .into_iter()
                .flatten()
                .filter(|&j| powers[j] > powers[i])
                .max_by(|&a, &b| powers[a].total_cmp(&powers[b]));
            up.is_some_and(|j| branch[j] != branch[i])
        })
        .collect();
    edges.sort_by(|&a, &b| powers[b].total_cmp(&powers[a]));
    order.extend(edges);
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

/// Golden-section search for the largest `score(solve(l))` over [a, b] in
/// `iterations` steps (the bracket shrinks by 0.618 each). Returns the best
/// result evaluated anywhere in the search, not only in the final bracket:
/// where the score drops off a cliff (where limits stop being met, say) the
/// best point can be an early one.
pub(crate) fn golden_max<R>(
    (mut a, mut b): (f64, f64),
    iterations: usize,
    mut solve: impl FnMut(f64) -> R,
    score: impl Fn(&R) -> f64,
) -> R {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - phi * (b - a);
    let mut d = a + phi * (b - a);
    let (mut rc, mut rd) = (solve(c), solve(d));
    let mut best: Option<R> = None;
    for _ in 0..iterations {
        let dropped = if score(&rc) >= score(&rd) {
            b = d;
            d = c;
            c = b - phi * (b - a);
            let fresh = solve(c);
            std::mem::replace(&mut rd, std::mem::replace(&mut rc, fresh))
        } else {
            a = c;
            c = d;
            d = a + phi * (b - a);
            let fresh = solve(d);
            std::mem::replace(&mut rc, std::mem::replace(&mut rd, fresh))
        };
        offer(&mut best, dropped, &score);
    }
    offer(&mut best, rd, &score);
    match best {
        Some(b) if score(&b) > score(&rc) => b,
        _ => rc,
    }
}

/// Keeps `r` in `best` if it scores higher (the first of equals).
fn offer<R>(best: &mut Option<R>, r: R, score: &impl Fn(&R) -> f64) {
    if best.as_ref().is_none_or(|b| score(&r) > score(b)) {
        *best = Some(r);
    }
}
