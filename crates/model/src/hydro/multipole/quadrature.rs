//! Gauss-Legendre rules (Newton on the Legendre recurrence, computed once and
//! cached) and the composite panel layout used for the wave integrals.

use std::sync::OnceLock;

/// Points per Gauss-Legendre panel. Even, so no node sits at a panel centre.
pub(crate) const POINTS_PER_PANEL: usize = 16;

/// Legendre polynomial P_n(x) and its derivative by the three-term recurrence.
pub(crate) fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    if n == 0 {
        return (1.0, 0.0);
    }
    let (mut p_prev, mut p) = (1.0, x);
    for k in 2..=n {
        let kf = k as f64;
        let p_next = ((2.0 * kf - 1.0) * x * p - (kf - 1.0) * p_prev) / kf;
        p_prev = p;
        p = p_next;
    }
    // P_n'(x) = n (x P_n - P_{n-1}) / (x^2 - 1); nodes are interior, |x| < 1.
    let dp = n as f64 * (x * p - p_prev) / (x * x - 1.0);
    (p, dp)
}

/// Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1], nodes in
/// increasing order. Newton from Chebyshev-like starting values.
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        // i-th root from the top, then mirrored into increasing order below.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre_and_derivative(n, x);
            let step = p / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre_and_derivative(n, x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule.push((x, w));
    }
    rule.reverse();
    rule
}

/// The cached [`POINTS_PER_PANEL`]-point rule.
pub(crate) fn panel_rule() -> &'static [(f64, f64); POINTS_PER_PANEL] {
    static RULE: OnceLock<[(f64, f64); POINTS_PER_PANEL]> = OnceLock::new();
    RULE.get_or_init(|| {
        let v = gauss_legendre(POINTS_PER_PANEL);
        let mut out = [(0.0, 0.0); POINTS_PER_PANEL];
        out.copy_from_slice(&v);
        out
    })
}

/// Calls `visit(x, w)` for every node of a composite rule on `[lo, hi]`
/// (`lo >= 0`) whose panels are graded geometrically toward a pole at `pole`
/// (outside the interval: a panel is never longer than its distance to the
/// pole), toward k = 0 on the scale `ell0` (the bed terms e^{-2 k h} vary on
/// that scale near k = 0; pass `f64::INFINITY` for none) and never longer
/// than `max_len`.
pub(crate) fn graded_panels(
    lo: f64,
    hi: f64,
    pole: f64,
    max_len: f64,
    ell0: f64,
    mut visit: impl FnMut(f64, f64),
) {
    if hi <= lo {
        return;
    }
    let rule = panel_rule();
    let mut emit = |a: f64, b: f64| {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        for &(x, w) in rule.iter() {
            visit(mid + half * x, half * w);
        }
    };
    let floor = 1e-12 * (hi - lo);
    if pole <= lo {
        // March upward from lo, away from the pole.
        let mut a = lo;
        while a < hi {
            let len = (a - pole).min(max_len).min(a + ell0).max(floor);
            let b = if a + len >= hi - floor { hi } else { a + len };
            emit(a, b);
            a = b;
        }
    } else {
        // Pole at or above hi: march downward from hi, away from the pole
        // and toward k = 0 (halving, so the panel's lower end stays at least
        // its length away from -ell0).
        let mut b = hi;
        while b > lo {
            let len = (pole - b).min(max_len).min(0.5 * (b + ell0)).max(floor);
            let a = if b - len <= lo + floor { lo } else { b - len };
            emit(a, b);
            b = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_gauss_legendre_integrates_polynomials_exactly() {
        for n in [2usize, 5, 16, 32] {
            let rule = gauss_legendre(n);
            let wsum: f64 = rule.iter().map(|r| r.1).sum();
            assert!((wsum - 2.0).abs() < 1e-14, "n={n}");
            // int_{-1}^{1} x^p dx = 2/(p+1) for even p, 0 for odd p; exact for p <= 2n - 1.
            for p in 0..(2 * n) {
                let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(p as i32)).sum();
                let exact = if p % 2 == 0 {
                    2.0 / (p as f64 + 1.0)
                } else {
                    0.0
                };
                assert!((q - exact).abs() < 1e-14, "n={n} p={p} q={q}");
            }
            // Nodes strictly increasing and interior.
            for pair in rule.windows(2) {
                assert!(pair[0].0 < pair[1].0);
            }
            assert!(rule[0].0 > -1.0 && rule[n - 1].0 < 1.0);
        }
    }

    #[test]
    fn analytic_graded_panels_integrate_exponential() {
        // int_1^9 e^{-x} dx, pole at 0.5 below and at 9.5 above.
        let exact = (-1.0f64).exp() - (-9.0f64).exp();
        for pole in [0.5, 9.5] {
            let mut s = 0.0;
            graded_panels(1.0, 9.0, pole, 2.0, f64::INFINITY, |x, w| {
                s += w * (-x).exp()
            });
            assert!((s - exact).abs() < 1e-14 * exact, "pole={pole} s={s}");
        }
        // A boundary layer at 0: int_0^3 e^{-500 x} dx = (1 - e^{-1500}) / 500.
        for pole in [-1.0, 4.0] {
            let mut s = 0.0;
            graded_panels(0.0, 3.0, pole, 1.0, 1.0 / 250.0, |x, w| {
                s += w * (-500.0 * x).exp()
            });
            assert!((s * 500.0 - 1.0).abs() < 1e-13, "pole={pole} s={s}");
        }
    }
}
