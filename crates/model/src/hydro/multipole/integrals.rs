//! The wave integrals J^m_{ns} of docs/HYDRO.md section 4, in lengths scaled by the
//! radius a (so K, k0 below are K a, k0 a and f, h are f / a, h / a), divided
//! by (n + s)! so that nothing overflows:
//!
//!   Ĵ_L = J_L / L! = PV int_0^inf k^L / L! G(k) dk + i pi Res_L / L!,  L = n + s.
//!
//! G depends on n and s only through the parities sigma_n, sigma_s; there are
//! three kernels, indexed by [`Parity`]. The time factor is exp(-i omega t)
//! (radiation condition: contour below the pole k0).

use num_complex::Complex64;

use super::quadrature::graded_panels;

/// The pair (sigma_n, sigma_s) a kernel depends on (symmetric in n, s).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Parity {
    /// sigma_n = sigma_s = +1.
    BothEven = 0,
    /// sigma_n = sigma_s = -1.
    BothOdd = 1,
    /// sigma_n = -sigma_s.
    Mixed = 2,
}

impl Parity {
    /// The class of (sigma_n, sigma_s) given as booleans "sigma = +1".
    pub(crate) fn of(n_even: bool, s_even: bool) -> Parity {
        match (n_even, s_even) {
            (true, true) => Parity::BothEven,
            (false, false) => Parity::BothOdd,
            _ => Parity::Mixed,
        }
    }
}

/// A scaled frequency/geometry point: every length divided by the radius.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scaled {
    /// K a = omega^2 a / g.
    pub big_k: f64,
    /// k0 a, the real root of k tanh(k h) = K (equal to K a in deep water).
    pub k0: f64,
    /// f / a, centre depth over radius (> 1).
    pub f: f64,
    /// h / a, water depth over radius; `None` for deep water.
    pub h: Option<f64>,
}

impl Scaled {
    /// d / a with d = min(f, h - f): the distance to the nearest image plane.
    pub(crate) fn nearest_plane(&self) -> f64 {
        match self.h {
            Some(h) => self.f.min(h - self.f),
            None => self.f,
        }
    }

    /// (q0, E0) = (e^{-2 k0 (h - f)}, e^{-2 k0 h}); zero in deep water.
    pub(crate) fn q0_e0(&self) -> (f64, f64) {
        match self.h {
            Some(h) => (
                (-2.0 * self.k0 * (h - self.f)).exp(),
                (-2.0 * self.k0 * h).exp(),
            ),
            None => (0.0, 0.0),
        }
    }

    /// The three kernels G(k) at real k (overflow-free: only decaying
    /// exponentials are formed), ordered as [`Parity`].
    #[inline]
    fn kernels(&self, k: f64) -> [f64; 3] {
        let kk = self.big_k;
        let ef = (-2.0 * k * self.f).exp();
        match self.h {
            None => {
                let t = (k + kk) * ef / (k - kk);
                [t, t, t]
            }
            Some(h) => {
                let q = (-2.0 * k * (h - self.f)).exp();
                let e = ef * q;
                let t = (k + kk) * ef / ((k - kk) - (k + kk) * e);
                let (p, m) = (1.0 + q, 1.0 - q);
                [t * p * p + q, t * m * m + q, t * p * m - q]
            }
        }
    }
}

/// Quadrature resolution (scaled units). The defaults were checked against a
/// six-times finer layout with a doubled tail (test
/// `analytic_quadrature_layout_converged`: 1e-12 agreement).
#[derive(Debug, Clone, Copy)]
pub(crate) struct QuadratureLayout {
    /// Longest panel, in units of 1 / d (d = nearest image plane distance).
    pub max_panel_times_d: f64,
    /// Panels on each half of the principal-value window.
    pub window_panels: usize,
    /// Tail margin: k_max = 1.5 max(k0 + delta, (L + margin) / (2 d)) + margin / (2 d)
    /// (docs/HYDRO.md section 7); when the pole lies beyond
    /// k_decay = 1.5 (L + margin) / (2 d) + margin / (2 d) the integral stops at k_decay.
    pub tail_margin: f64,
}

impl Default for QuadratureLayout {
    fn default() -> Self {
        Self {
            max_panel_times_d: 4.0,
            window_panels: 2,
            tail_margin: 20.0,
        }
    }
}

/// Ĵ_L for L = 0..=l_max and the three parity classes.
#[derive(Debug, Clone)]
pub(crate) struct WaveIntegrals {
    values: Vec<[Complex64; 3]>,
}

impl WaveIntegrals {
    /// Wraps values computed elsewhere (the image sums of the frequency
    /// limits, `limits.rs`): `values[L]` holds Ĵ_L for the three classes in
    /// [`Parity`] order.
    pub(crate) fn from_values(values: Vec<[Complex64; 3]>) -> WaveIntegrals {
        WaveIntegrals { values }
    }

    /// Ĵ_L for the parity class.
    #[inline]
    pub(crate) fn get(&self, l: usize, parity: Parity) -> Complex64 {
        self.values[l][parity as usize]
    }

    /// Computes every distinct integral up to `l_max` in one pass over one
    /// shared set of quadrature nodes (the powers k^L / L! come from a
    /// recurrence, the kernels are evaluated once per node).
    pub(crate) fn compute(p: &Scaled, l_max: usize, layout: &QuadratureLayout) -> WaveIntegrals {
        let k0 = p.k0;
        // Window half-width: HYDRO.md's min(k0, 1/f), but at most k0 / 2 so
        // that the window stays clear of the bed terms' layer at k = 0.
        let delta = (0.5 * k0).min(1.0 / p.f);
        let ell0 = p.h.map_or(f64::INFINITY, |h| 1.0 / h);
        let d = p.nearest_plane();
        let margin = layout.tail_margin;
        // Beyond k_decay every integrand k^L e^{-2 d k} is negligible.
        let k_decay = 1.5 * (l_max as f64 + margin) / (2.0 * d) + margin / (2.0 * d);
        let k_max =
            1.5 * (k0 + delta).max((l_max as f64 + margin) / (2.0 * d)) + margin / (2.0 * d);
        let max_len = layout.max_panel_times_d / d;
        let deep = p.h.is_none();

        // Shared nodes: the kernels are evaluated once per node, then each
        // L is a pass over the node arrays (k^L / L! by recurrence across L;
        // independent across nodes, so the passes vectorise).
        let mut nodes: Vec<(f64, f64)> = Vec::with_capacity(1024);
        // Nodes from tail_start on are in increasing k: each L stops at its
        // own k_max (docs/HYDRO.md section 7), the largest L at the shared one.
        let mut tail_start = 0;
        let shortcut = k_decay < k0 - delta;
        if shortcut {
            // High frequency: the pole lies where the integrands have
            // decayed; the principal value is the plain integral up to
            // k_decay (the residue term is added below as always).
            graded_panels(0.0, k_decay, k0, max_len, ell0, |k, w| nodes.push((k, w)));
            // Generated from the top down: reverse into increasing k.
            nodes.reverse();
        } else {
            // [0, k0 - delta], graded toward the pole.
            graded_panels(0.0, k0 - delta, k0, max_len, ell0, |k, w| {
                nodes.push((k, w))
            });
            // Window folded onto [0, delta]: F(k0 + t) + F(k0 - t) (the odd
            // singular part Res / (k - k0) cancels exactly in the sum).
            let win = delta / layout.window_panels as f64;
            graded_panels(0.0, delta, -win, win, f64::INFINITY, |t, w| {
                nodes.push((k0 + t, w));
                nodes.push((k0 - t, w));
            });
            // [k0 + delta, k_max], graded away from the pole.
            tail_start = nodes.len();
            graded_panels(k0 + delta, k_max, k0, max_len, ell0, |k, w| {
                nodes.push((k, w))
            });
        }

        let n_nodes = nodes.len();
        let classes = if deep { 1 } else { 3 };
        let ks: Vec<f64> = nodes.iter().map(|n| n.0).collect();
        let mut wg = vec![0.0f64; classes * n_nodes];
        for (i, &(k, w)) in nodes.iter().enumerate() {
            let g = p.kernels(k);
            for c in 0..classes {
                wg[c * n_nodes + i] = w * g[c];
            }
        }
        let mut pow = vec![1.0f64; n_nodes];
        let mut pv = vec![[0.0f64; 3]; l_max + 1];
        for (l, acc) in pv.iter_mut().enumerate() {
            if l > 0 {
                let inv = 1.0 / l as f64;
                for (pw, &k) in pow.iter_mut().zip(&ks) {
                    *pw *= k * inv;
                }
            }
            let tail_l = (l as f64 + margin) / (2.0 * d);
            let cut = if shortcut {
                1.5 * tail_l + margin / (2.0 * d)
            } else {
                1.5 * (k0 + delta).max(tail_l) + margin / (2.0 * d)
            };
            let used = tail_start + ks[tail_start..].partition_point(|&k| k <= cut);
            let pw = &pow[..used];
            if deep {
                acc[0] = dot(pw, &wg[..used]);
            } else if l % 2 == 0 {
                acc[0] = dot(pw, &wg[..used]);
                acc[1] = dot(pw, &wg[n_nodes..n_nodes + used]);
            } else {
                acc[2] = dot(pw, &wg[2 * n_nodes..2 * n_nodes + used]);
            }
        }

        // Residues Res_L / L! = 2 k0^{L+1} / L! e^{-2 k0 f} P / D.
        let (q0, e0) = p.q0_e0();
        let base = match p.h {
            Some(h) => 2.0 * (-2.0 * k0 * p.f).exp() / (1.0 - e0 * e0 + 4.0 * k0 * h * e0),
            None => 2.0 * (-2.0 * k0 * p.f).exp(),
        };
        let factors = [
            (1.0 + q0) * (1.0 + q0),
            (1.0 - q0) * (1.0 - q0),
            (1.0 + q0) * (1.0 - q0),
        ];
        let mut pow = k0; // k0^{L+1} / L!
        let values = pv
            .iter()
            .enumerate()
            .map(|(l, acc)| {
                if l > 0 {
                    pow *= k0 / l as f64;
                }
                let r = std::f64::consts::PI * base * pow;
                if deep {
                    let z = Complex64::new(acc[0], r);
                    [z, z, z]
                } else {
                    [
                        Complex64::new(acc[0], r * factors[0]),
                        Complex64::new(acc[1], r * factors[1]),
                        Complex64::new(acc[2], r * factors[2]),
                    ]
                }
            })
            .collect();
        WaveIntegrals { values }
    }
}

/// Dot product with four partial sums (lets the compiler use SIMD).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for j in 0..4 {
            acc[j] += x[j] * y[j];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}
