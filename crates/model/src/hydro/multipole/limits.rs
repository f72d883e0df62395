//! The zero- and infinite-frequency limits of the added mass
//! (docs/HYDRO.md section 8.1), solved as potential problems of their own
//! with the multipole system of section 5, not by evaluating the
//! finite-frequency solver at a tiny or huge omega.
//!
//! - omega -> 0: the free-surface condition phi_z = K phi becomes
//!   phi_z = 0, a rigid wall; the wave kernel of section 4 becomes
//!   G0 = e^{-2kf} (1 + sigma_n q)(1 + sigma_s q) / (1 - E) + sigma_n sigma_s q.
//! - omega -> inf: it becomes phi = 0;
//!   Ginf = -e^{-2kf} (1 + sigma_n q)(1 + sigma_s q) / (1 + E) + sigma_n sigma_s q.
//!
//! Neither has a pole, so there is no damping and no radiated wave. Expanding
//! 1 / (1 -+ E) as a geometric series turns each wave integral into a sum
//! over the infinite row of images of the sphere in the surface and the bed,
//! each image at distance D contributing (2 D)^{-(L+1)} to Ĵ_L = J_L / L!
//! (int_0^inf k^L e^{-2 k D} dk / L! = (2 D)^{-(L+1)}). The rows are summed
//! directly up to an index past which the Euler-Maclaurin tail with eight
//! Bernoulli terms is exact to rounding. In deep water only the surface image
//! is left: Ĵ_L = +-(2 f)^{-(L+1)}.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::integrals::WaveIntegrals;
use super::system::solve_radiation;
use super::Multipole;
use crate::environment::WaterDepth;
use crate::error::ModelError;

/// Which end of the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Limit {
    /// omega -> 0 (infinite period): the free surface is a rigid wall.
    Zero,
    /// omega -> inf (zero period): the free surface is phi = 0.
    Infinite,
}

/// The surge and heave added mass of the sphere at one frequency limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AddedMassLimit {
    /// Surge added mass A11, kg (about the centre; sway is the same).
    pub added_mass_surge_kg: f64,
    /// Heave added mass A33, kg.
    pub added_mass_heave_kg: f64,
}

/// The added mass at both ends of the spectrum, where damping and (for
/// omega -> inf) excitation vanish.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AddedMassLimits {
    /// omega -> 0 (WAMIT's infinite period, PER = -1 rows).
    pub zero_frequency: AddedMassLimit,
    /// omega -> inf (WAMIT's zero period, PER = 0 rows).
    pub infinite_frequency: AddedMassLimit,
}

/// Bernoulli numbers B_2, B_4, ..., B_16 for the Euler-Maclaurin tail.
const BERNOULLI: [f64; 8] = [
    1.0 / 6.0,
    -1.0 / 30.0,
    1.0 / 42.0,
    -1.0 / 30.0,
    5.0 / 66.0,
    -691.0 / 2730.0,
    7.0 / 6.0,
    -3617.0 / 510.0,
];

/// sum_{j >= 0} (2 (c + j step))^{-p} for c > 0, step > 0, p >= 2: a row of
/// images at distances c, c + step, ... (scaled units, every base > 2 so
/// nothing overflows; far terms may underflow, which is harmless beside the
/// first). Direct terms up to j = M = p + 20, then the Euler-Maclaurin tail
/// int_M^inf g + g(M) / 2 + sum_k B_2k / (2k)! (p)_{2k-1} (2 step)^{2k-1}
/// X^{-p-2k+1}, X = 2 (c + M step); with M > p the k-th correction is
/// smaller than the (k-1)-th by about ((p + 2k) / (2 pi (p + 20)))^2 < 0.03,
/// so eight terms leave a relative error below 1e-20 of the tail.
pub(crate) fn image_row(c: f64, step: f64, p: u32) -> f64 {
    let pf = p as f64;
    let m = p as usize + 20;
    let mut direct = 0.0;
    for j in 0..m {
        direct += (2.0 * (c + j as f64 * step)).powf(-pf);
    }
    let x = 2.0 * (c + m as f64 * step);
    let two_step = 2.0 * step;
    let g_m = x.powf(-pf);
    let mut tail = x * g_m / (two_step * (pf - 1.0)) + 0.5 * g_m;
    // (p)_{2k-1} (2 step)^{2k-1} X^{-p-2k+1} / (2k)!, built up in k.
    let mut factor = g_m * pf * two_step / x; // k = 1: p (2 step) X^{-p-1}
    let mut fact = 2.0; // (2k)!
    for (k, b) in BERNOULLI.iter().enumerate() {
        let k = k + 1;
        if k > 1 {
            let r = (2 * k - 3) as f64; // (p)_{2k-1} = (p)_{2k-3} (p + 2k - 3) (p + 2k - 2)
            factor *= (pf + r) * (pf + r + 1.0) * two_step * two_step / (x * x);
            fact *= ((2 * k - 1) * (2 * k)) as f64;
        }
        tail += b * factor / fact;
    }
    direct + tail
}

/// Ĵ_L = J_L / L!, L = 0..=l_max, of one limit kernel for the scaled sphere
/// (f = f / a, h = h / a), in [`super::integrals::Parity`] order. L = 0 is
/// never used (n, s >= 1) and its row sums diverge: it is set to 0.
pub(crate) fn limit_integrals(f: f64, h: Option<f64>, l_max: usize, limit: Limit) -> WaveIntegrals {
    let values = (0..=l_max)
        .map(|l| {
            if l == 0 {
                return [Complex64::new(0.0, 0.0); 3];
            }
            let p = l as u32 + 1;
            let z = |v: f64| Complex64::new(v, 0.0);
            match h {
                None => {
                    // The one image at 2f: same sign for the wall, opposite for phi = 0.
                    let v = (2.0 * f).powf(-(p as f64));
                    let v = if limit == Limit::Zero { v } else { -v };
                    [z(v), z(v), z(v)]
                }
                Some(h) => {
                    // e^{-2kf}(1 + sigma_n q)(1 + sigma_s q) expands into three
                    // exponentials, at f, h (weight sigma_n + sigma_s) and
                    // 2h - f (weight sigma_n sigma_s); 1 / (1 -+ E) repeats each
                    // every h (alternating in sign for phi = 0).
                    let row = |c: f64| match limit {
                        Limit::Zero => image_row(c, h, p),
                        Limit::Infinite => {
                            -(image_row(c, 2.0 * h, p) - image_row(c + h, 2.0 * h, p))
                        }
                    };
                    let (at_f, at_h, at_2h_f) = (row(f), row(h), row(2.0 * h - f));
                    // The bed image of the sphere itself, sigma_n sigma_s q.
                    let bed = (2.0 * (h - f)).powf(-(p as f64));
                    [
                        z(at_f + 2.0 * at_h + at_2h_f + bed),
                        z(at_f - 2.0 * at_h + at_2h_f + bed),
                        z(at_f - at_2h_f - bed),
                    ]
                }
            }
        })
        .collect();
    WaveIntegrals::from_values(values)
}

/// A / (rho V) for heave (index 0) and surge (1) at one limit and truncation
/// order N: A / (rho V) = -(1 + 3 x_1) (docs/HYDRO.md section 5), x real.
/// `None` if a system is singular (never seen for a valid geometry).
pub(crate) fn scaled_limit(f: f64, h: Option<f64>, order: usize, limit: Limit) -> Option<[f64; 2]> {
    let integrals = limit_integrals(f, h, 2 * order, limit);
    let mut out = [0.0; 2];
    for (m, slot) in out.iter_mut().enumerate() {
        let x = solve_radiation(m, order, &integrals)?;
        *slot = -(1.0 + 3.0 * x[0].re);
    }
    Some(out)
}

impl Multipole {
    /// The zero- and infinite-frequency added mass of the sphere
    /// (docs/HYDRO.md section 8.1), at the solver's truncation order (its
    /// tolerance): the rigid-wall and phi = 0 problems, with the bed's
    /// infinite row of images in finite depth. Errors only for a singular
    /// system, never seen for a valid geometry.
    pub fn added_mass_limits(&self) -> Result<AddedMassLimits, ModelError> {
        let g = &self.geometry;
        let a = g.radius_m;
        let f = g.centre_depth_m / a;
        let h = match g.water_depth {
            WaterDepth::Finite(h) => Some(h / a),
            WaterDepth::Infinite => None,
        };
        let mass = self.env.rho_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3);
        let one = |limit: Limit| {
            scaled_limit(f, h, self.order, limit)
                .map(|[heave, surge]| AddedMassLimit {
                    added_mass_surge_kg: mass * surge,
                    added_mass_heave_kg: mass * heave,
                })
                .ok_or_else(|| ModelError::InvalidInput {
                    field: "centre_depth_m",
                    value: g.centre_depth_m,
                    rule: "gives a singular multipole system for the frequency limits".into(),
                })
        };
        Ok(AddedMassLimits {
            zero_frequency: one(Limit::Zero)?,
            infinite_frequency: one(Limit::Infinite)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::integrals::Parity;
    use super::super::quadrature::gauss_legendre;
    use super::*;
    use crate::environment::Environment;
    use crate::hydro::multipole::MultipoleSettings;
    use crate::hydro::{HydroSource, SphereGeometry};

    fn solver(f: f64, h: Option<f64>) -> Multipole {
        Multipole::new(
            SphereGeometry {
                radius_m: 1.0,
                centre_depth_m: f,
                water_depth: h.map_or(WaterDepth::Infinite, WaterDepth::Finite),
            },
            Environment::default(),
            MultipoleSettings::default(),
        )
        .unwrap()
    }

    fn rho_v() -> f64 {
        Environment::default().rho_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI
    }

    /// The image row against brute summation of a row that converges fast
    /// enough to sum directly (p = 40) and against the Riemann zeta value
    /// zeta(3) = 1.2020569031595942 (c = step = 1/2: sum (1 + j)^{-3}).
    #[test]
    fn analytic_image_row_sums() {
        let z3 = 1.202_056_903_159_594_2;
        assert!((image_row(0.5, 0.5, 3) / z3 - 1.0).abs() < 1e-15);
        // zeta(2) = pi^2 / 6.
        let z2 = std::f64::consts::PI.powi(2) / 6.0;
        assert!((image_row(0.5, 0.5, 2) / z2 - 1.0).abs() < 1e-15);
        let brute: f64 = (0..2000)
            .map(|j| (2.0 * (1.3 + j as f64 * 0.7)).powi(-40))
            .sum();
        assert!((image_row(1.3, 0.7, 40) / brute - 1.0).abs() < 1e-14);
    }

    /// Docs/HYDRO.md section 8.1: a dipole and its image give
    /// A / (rho V) = -1 + (3/2) / (1 -+ (c/3) (a/f)^3), c = 3/8 (heave), 3/16
    /// (surge), + for the wall (omega -> 0), - for phi = 0 (omega -> inf);
    /// that is 1/2 (1 +- c (a/f)^3) + (c^2 / 6) (a/f)^6 + O((a/f)^8), the next
    /// order coming from the quadrupole the image's field gradient induces.
    /// So the residual of the (a/f)^3 expansion, divided by (a/f)^6, must tend
    /// to c^2 / 6 with an error O((a/f)^2).
    #[test]
    fn analytic_deep_water_limits_match_image_expansion() {
        for f in [3.0, 5.0, 10.0, 20.0] {
            let lim = solver(f, None).added_mass_limits().unwrap();
            let e3 = f64::powi(1.0 / f, 3);
            let e2 = f64::powi(1.0 / f, 2);
            for (c, zero, inf) in [
                (
                    3.0 / 8.0,
                    lim.zero_frequency.added_mass_heave_kg,
                    lim.infinite_frequency.added_mass_heave_kg,
                ),
                (
                    3.0 / 16.0,
                    lim.zero_frequency.added_mass_surge_kg,
                    lim.infinite_frequency.added_mass_surge_kg,
                ),
            ] {
                for (sign, a) in [(1.0, zero), (-1.0, inf)] {
                    let a = a / rho_v();
                    let expansion = 0.5 * (1.0 + sign * c * e3);
                    let ratio = (a - expansion) / (e3 * e3);
                    let expected = c * c / 6.0;
                    eprintln!(
                        "f/a {f} c {c} sign {sign}: A/rhoV {a:.12} residual/(a/f)^6 {ratio:.6} (c^2/6 = {expected:.6})"
                    );
                    assert!(
                        (ratio / expected - 1.0).abs() < 8.0 * e2,
                        "f/a {f} c {c} sign {sign}: {ratio} vs {expected}"
                    );
                }
            }
        }
    }

    /// The image sums against a direct Gauss-Legendre quadrature of the limit
    /// kernels G0 and Ginf (module docs), in finite depth with a near bed,
    /// to 1e-11 relative: two independent evaluations of the same integrals.
    #[test]
    fn xval_quadrature_image_sums_match_limit_kernels() {
        let rule = gauss_legendre(16);
        for (f, h) in [(1.6, 12.0), (1.2, 2.6), (3.0, 40.0)] {
            let d = f64::min(f, h - f);
            for limit in [Limit::Zero, Limit::Infinite] {
                let sums = limit_integrals(f, Some(h), 30, limit);
                for l in 2..=30usize {
                    // Panels of 1/(40 h) near 0 (e^{-2kh} varies there), then
                    // 1/(20 d), to where k^L e^{-2dk} has decayed by e^-60.
                    let k_max = (l as f64 + 60.0) / (2.0 * d) * 1.5;
                    let mut q = [0.0f64; 3];
                    let mut lo = 0.0;
                    while lo < k_max {
                        let len = if lo < 1.0 / h {
                            1.0 / (40.0 * h)
                        } else {
                            1.0 / (20.0 * d)
                        };
                        let hi = lo + len;
                        for &(x, w) in &rule {
                            let k = 0.5 * (lo + hi) + 0.5 * len * x;
                            let w = 0.5 * len * w;
                            let ef = (-2.0 * k * f).exp();
                            let qq = (-2.0 * k * (h - f)).exp();
                            let e = (-2.0 * k * h).exp();
                            let den = if limit == Limit::Zero {
                                1.0 - e
                            } else {
                                -(1.0 + e)
                            };
                            // k^L / L! by logs (L <= 30 is small).
                            let kl = (l as f64 * k.ln()
                                - (1..=l).map(|i| (i as f64).ln()).sum::<f64>())
                            .exp();
                            let t = ef / den;
                            let (p, m) = (1.0 + qq, 1.0 - qq);
                            q[0] += w * kl * (t * p * p + qq);
                            q[1] += w * kl * (t * m * m + qq);
                            q[2] += w * kl * (t * p * m - qq);
                        }
                        lo = hi;
                    }
                    for (c, parity) in [Parity::BothEven, Parity::BothOdd, Parity::Mixed]
                        .into_iter()
                        .enumerate()
                    {
                        let s = sums.get(l, parity).re;
                        assert!(
                            (s - q[c]).abs() <= 1e-11 * s.abs().max(q[c].abs()),
                            "f {f} h {h} {limit:?} L {l} class {c}: sums {s:e} quadrature {:e}",
                            q[c]
                        );
                    }
                }
            }
        }
    }

    /// The limits are converged in the truncation order: N and N + 6 agree
    /// to the solver's tolerance (1e-8), near the surface and near the bed.
    #[test]
    fn analytic_limits_truncation_converged() {
        for (f, h) in [
            (1.6, Some(12.0)),
            (1.1, None),
            (1.6, Some(2.8)),
            (8.0, Some(60.0)),
        ] {
            let mp = solver(f, h);
            let n = mp.truncation_order();
            for limit in [Limit::Zero, Limit::Infinite] {
                let a = scaled_limit(f, h, n, limit).unwrap();
                let b = scaled_limit(f, h, n + 6, limit).unwrap();
                for i in 0..2 {
                    assert!(
                        (a[i] - b[i]).abs() < 1e-8 * b[i].abs(),
                        "f {f} h {h:?} {limit:?} mode {i}: N {n} {} vs {}",
                        a[i],
                        b[i]
                    );
                }
            }
        }
    }

    /// Docs/HYDRO.md section 8.1: a bed 200 radii below the centre changes
    /// the limits by its images only, each of size about
    /// (c / 2) (a / (h - f))^3 <= (3/16) (1/200)^3 = 2.3e-8 of rho V; the row
    /// of them (alternating, or decaying like distance^-3) stays below four
    /// times that. A near bed changes them visibly (more than 1e-3).
    #[test]
    fn analytic_far_bed_tends_to_deep_water_limits() {
        let f = 1.6;
        let deep = solver(f, None).added_mass_limits().unwrap();
        let far = solver(f, Some(f + 200.0)).added_mass_limits().unwrap();
        let near = solver(f, Some(f + 1.5)).added_mass_limits().unwrap();
        let tol = 4.0 * 3.0 / 16.0 * f64::powi(1.0 / 200.0, 3);
        let pairs = |l: &AddedMassLimits| {
            [
                l.zero_frequency.added_mass_surge_kg,
                l.zero_frequency.added_mass_heave_kg,
                l.infinite_frequency.added_mass_surge_kg,
                l.infinite_frequency.added_mass_heave_kg,
            ]
        };
        for ((d, fa), n) in pairs(&deep).iter().zip(pairs(&far)).zip(pairs(&near)) {
            assert!((fa - d).abs() / rho_v() < tol, "far bed {fa} vs deep {d}");
            assert!((n - d).abs() / rho_v() > 1e-3, "near bed {n} vs deep {d}");
        }
    }

    /// The finite-frequency solver approaches the limits (docs/HYDRO.md
    /// section 8.1). At low frequency the wall kernel is corrected by
    /// 2K / (k - K) e^{-2kf} (deep water; in finite depth by terms of the
    /// same order where k >> k0), and the integrands k^L, L >= 2, weigh the
    /// neighbourhood of the pole k0 only at O(k0^3): the added mass moves off
    /// its limit linearly in K = omega^2 / g, in deep and finite depth alike,
    /// so halving omega must quarter the gap. Surge in finite depth is the
    /// exception: its lowest integral (L = 2, even parities) has the wall
    /// kernel's 2 / (k h) behaviour at k -> 0, which meets the pole at
    /// k0 ~ sqrt(K / h) and adds a K ln(1/K) term (the horizontal dipole's
    /// coupling to long waves), so its ratio lies between 4 ln(K1 a) /
    /// ln(K2 a) (pure K ln K) and 4 (pure K). At high frequency the
    /// correction is -2k / K e^{-2kf} (the residue being O(e^{-2Kf})), so
    /// doubling omega quarters the gap too. The omegas (K a = 1e-4 and 4e-4,
    /// 80 and 320) stay where the finite-frequency quadrature is accurate (it
    /// is checked from K a = 1e-8 to 1e5); the gap ratios must be 4 within
    /// 10 % (the next terms are O(K f) and O(1 / (K f)) relative), and the
    /// smallest gaps below 1e-3 of rho V.
    #[test]
    fn prop_finite_frequency_approaches_both_limits() {
        let g = Environment::default().g_m_s2;
        for (f, h) in [
            (1.6, None),
            (3.0, None),
            (1.6, Some(12.0)),
            (1.2, Some(2.6)),
        ] {
            let mp = solver(f, h);
            let lim = mp.added_mass_limits().unwrap();
            let gap = |omega: f64, l: &AddedMassLimit| {
                let c = mp.coefficients(omega).unwrap();
                [
                    (c.added_mass_heave_kg - l.added_mass_heave_kg) / rho_v(),
                    (c.added_mass_surge_kg - l.added_mass_surge_kg) / rho_v(),
                ]
            };
            // Low end: K a = 4e-4, 1e-4 (omega halves).
            let w_low = (4e-4 * g).sqrt();
            let (g1, g2) = (
                gap(w_low, &lim.zero_frequency),
                gap(0.5 * w_low, &lim.zero_frequency),
            );
            // High end: K a = 80, 320 (omega doubles).
            let w_high = (80.0 * g).sqrt();
            let (h1, h2) = (
                gap(w_high, &lim.infinite_frequency),
                gap(2.0 * w_high, &lim.infinite_frequency),
            );
            for i in 0..2 {
                eprintln!(
                    "f {f} h {h:?} mode {i}: low gaps {:.3e} {:.3e} (ratio {:.3}), high gaps {:.3e} {:.3e} (ratio {:.3})",
                    g1[i], g2[i], g1[i] / g2[i], h1[i], h2[i], h1[i] / h2[i]
                );
                let ratio = g1[i] / g2[i];
                if i == 1 && h.is_some() {
                    let k_ln_k = 4.0 * (4e-4f64).ln() / (1e-4f64).ln();
                    assert!(
                        ratio > 0.9 * k_ln_k && ratio < 1.1 * 4.0,
                        "low f {f} surge {ratio}"
                    );
                } else {
                    assert!(
                        (ratio / 4.0 - 1.0).abs() < 0.1,
                        "low f {f} mode {i} {ratio}"
                    );
                }
                assert!(
                    (h1[i] / h2[i] / 4.0 - 1.0).abs() < 0.1,
                    "high f {f} mode {i}"
                );
                assert!(g2[i].abs() < 1e-3 && h2[i].abs() < 1e-3);
            }
        }
    }
}
