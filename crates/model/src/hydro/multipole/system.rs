//! The radiation and diffraction systems of docs/HYDRO.md section 5 for one
//! azimuthal order m (0 = heave, 1 = surge), in lengths scaled by a and with
//! the time factor exp(-i omega t). Both share one matrix: it is LU-factored
//! once and solved for the two right-hand sides together.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::integrals::{Parity, Scaled, WaveIntegrals};

/// Solution of both systems for one m at truncation N.
#[derive(Debug, Clone)]
pub(crate) struct OrderSolution {
    /// Radiation coefficients x_1..x_N (unit velocity amplitude).
    pub x: Vec<Complex64>,
    /// Scattering coefficients ŷ_1..ŷ_N, with y_n = -(i g A_w / (omega a)) ŷ_n.
    pub y: Vec<Complex64>,
    /// Incident-wave coefficients b_s = a^s c_s / (-(i g A_w / omega)),
    /// s = 1..N.
    pub b: Vec<Complex64>,
}

/// ln(n!) for n = 0..=n_max, by summing logarithms (exact to rounding).
pub(crate) fn ln_factorials(n_max: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n_max + 1);
    let mut acc = 0.0f64;
    out.push(0.0);
    for n in 1..=n_max {
        acc += (n as f64).ln();
        out.push(acc);
    }
    out
}

/// Pascal's triangle C(l, k) for l = 0..=l_max, row-major with stride
/// l_max + 1 (exact integers up to 2^53, correctly rounded sums beyond).
fn pascal(l_max: usize) -> Vec<f64> {
    let stride = l_max + 1;
    let mut c = vec![0.0f64; stride * stride];
    for l in 0..=l_max {
        c[l * stride] = 1.0;
        for k in 1..=l {
            c[l * stride + k] = c[(l - 1) * stride + k - 1] + c[(l - 1) * stride + k];
        }
    }
    c
}

/// Incident-wave coefficients b_s, s = 1..N, for order m:
/// b_s = eps_m i^m k0^s e^{-k0 f} (1 + sigma_s q0) / ((1 + E0) (s + m)!).
pub(crate) fn incident(p: &Scaled, m: usize, n_order: usize, ln_fact: &[f64]) -> Vec<Complex64> {
    let (q0, e0) = p.q0_e0();
    let eps = if m == 0 { 1.0 } else { 2.0 };
    let i_m = match m % 4 {
        0 => Complex64::new(1.0, 0.0),
        1 => Complex64::new(0.0, 1.0),
        2 => Complex64::new(-1.0, 0.0),
        _ => Complex64::new(0.0, -1.0),
    };
    let ln_k0 = p.k0.ln();
    (1..=n_order)
        .map(|s| {
            let sigma = if (s + m).is_multiple_of(2) { 1.0 } else { -1.0 };
            let mag = (s as f64 * ln_k0 - p.k0 * p.f - ln_fact[s + m]).exp() * (1.0 + sigma * q0)
                / (1.0 + e0);
            i_m * (eps * mag)
        })
        .collect()
}

/// The N x N matrix -(s+1) delta_{sn} + s Ã_{ns}, Ã_{ns} = C(n+s, n-m) Ĵ_{n+s},
/// of both the radiation and the diffraction systems of order m (and of the
/// zero- and infinite-frequency limits, whose wave integrals come from image
/// sums instead: `limits.rs`).
fn assemble(m: usize, n_order: usize, integrals: &WaveIntegrals) -> DMatrix<Complex64> {
    let stride = 2 * n_order + 1;
    let binomial = pascal(2 * n_order);
    let mut mat = DMatrix::<Complex64>::zeros(n_order, n_order);
    for s in 1..=n_order {
        let s_even = (s + m).is_multiple_of(2);
        for n in 1..=n_order {
            let n_even = (n + m).is_multiple_of(2);
            let l = n + s;
            // C(n+s, n-m) (n+s)! / ((n-m)! (s+m)!) = C(l, n - m); n >= m holds for m <= 1.
            let a_tilde =
                integrals.get(l, Parity::of(n_even, s_even)) * binomial[l * stride + n - m];
            let mut entry = a_tilde * s as f64;
            if n == s {
                entry -= Complex64::new((s + 1) as f64, 0.0);
            }
            mat[(s - 1, n - 1)] = entry;
        }
    }
    mat
}

/// Solves the radiation system alone (right-hand side delta_{s1}) for the
/// coefficients x_1..x_N; `None` if the matrix is singular. Used for the
/// frequency limits, which have no incident wave.
pub(crate) fn solve_radiation(
    m: usize,
    n_order: usize,
    integrals: &WaveIntegrals,
) -> Option<Vec<Complex64>> {
    let mut rhs = DMatrix::<Complex64>::zeros(n_order, 1);
    rhs[(0, 0)] = Complex64::new(1.0, 0.0);
    let sol = assemble(m, n_order, integrals).lu().solve(&rhs)?;
    Some(sol.column(0).iter().copied().collect())
}

/// Assembles the matrix of [`assemble`] and solves for radiation
/// (right-hand side delta_{s1}) and diffraction (right-hand side -s b_s).
/// `None` if the matrix is singular (never seen for a valid geometry).
pub(crate) fn solve_order(
    p: &Scaled,
    m: usize,
    n_order: usize,
    integrals: &WaveIntegrals,
    ln_fact: &[f64],
) -> Option<OrderSolution> {
    let b = incident(p, m, n_order, ln_fact);
    let mat = assemble(m, n_order, integrals);
    let mut rhs = DMatrix::<Complex64>::zeros(n_order, 2);
    rhs[(0, 0)] = Complex64::new(1.0, 0.0);
    for s in 1..=n_order {
        rhs[(s - 1, 1)] = -b[s - 1] * s as f64;
    }
    let sol = mat.lu().solve(&rhs)?;
    let x = sol.column(0).iter().copied().collect();
    let y = sol.column(1).iter().copied().collect();
    Some(OrderSolution { x, y, b })
}
