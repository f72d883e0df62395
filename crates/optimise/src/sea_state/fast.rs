//! The fast sea-state objective: the mean absorbed power of one (K, B, L)
//! in a discretised sea with the stochastic drag, as
//! [`spamd_model::sea::SeaSystem::solve`] computes it, at a fraction of the
//! cost:
//!
//! - the impedances without PTO, Z0_i(L), are assembled once per tether
//!   length ([`SeaModel::at_length`]); a design adds
//!   (B - j K / omega_i) J^T J to each;
//! - the shared drag dampers act on surge and heave only, so pitch is
//!   eliminated once per component and design (a Schur complement on the
//!   pitch pivot) and each drag iteration solves 2x2 systems; where the
//!   pitch pivot is too small for that, the component keeps pitch: its
//!   no-drag inverse Y = Z^-1 (LU, pivoted) gives the same 2x2 systems,
//!   (I + Y_aa D) u_a = (Y F)_a ([`PitchKept`]);
//! - the fixed point sigma = sigma(u(c sigma)) (SPEC 10.3) is solved by
//!   Newton's method with the analytic Jacobian
//!   d sigma_i / d sigma_k = -c sum_n Re{conj(u_in) W_n,ik u_kn} / (2 sigma_i),
//!   W_n the reduced inverse of component n, warm-started from the last
//!   evaluation; a step that would leave sigma > 0 falls back to the
//!   half step.
//!
//! At the fixed point the component velocities (surge and heave from the
//! 2x2 systems, pitch recovered from the eliminated row) give the limit
//! checks by the model's own formula ([`SeaModel::limit_checks`]).
//!
//! `None` only for a singular system: the caller then uses the model's own
//! solve. The power allocates nothing after the first evaluation.

use nalgebra::{Matrix2, Matrix3, Vector2};

use crate::passive::objective::{add_pto, newton_or_relax, PitchEliminated};
use nalgebra::Vector3;
use spamd_model::limits::{Admissibility, Limits, SeaStatistic};
use spamd_model::response::LinearSystem;
use spamd_model::sea::{
    sea_limit_checks, ComponentVelocity, DiscreteSea, SeaDragModel, SeaDragSettings,
    STOCHASTIC_DRAG_FACTOR,
};
use spamd_model::{Buoy, Complex, HydroCoefficients, PtoSettings};

/// Everything about a buoy in a sea that does not depend on the design.
pub(crate) struct SeaModel<'a> {
    buoy: &'a Buoy,
    hydro: &'a [HydroCoefficients],
    amplitudes_m: Vec<f64>,
    /// Shared drag damper per unit RMS velocity, kg/m (0: drag off).
    drag_scale_kg_m: f64,
    lever_m: f64,
    rel_tol: f64,
    max_iterations: usize,
}

/// The drag fixed point of one design by [`SeaModel::power`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct FastPoint {
    /// Mean absorbed power at `dampers_n_s_m`, W.
    pub power_w: f64,
    /// Whether the fixed point converged (else the last iterate's dampers).
    pub converged: bool,
    /// The shared drag dampers (surge, heave) the power is evaluated at,
    /// N s/m: the velocities of [`SeaModel::limit_checks`] are there too.
    pub dampers_n_s_m: [f64; 2],
}

/// The components at one tether length, no PTO, no drag.
pub(crate) struct SeaLength {
    /// Nominal tether length, m.
    pub tether_length_m: f64,
    systems: Vec<LinearSystem>,
}

impl<'a> SeaModel<'a> {
    /// The objective of `buoy` in `sea` (`hydro[i]` at component i), the
    /// drag fixed point solved to `drag.rel_tol` (capped at
    /// `drag.max_iterations` Newton steps). Inputs are assumed validated.
    pub fn new(
        buoy: &'a Buoy,
        hydro: &'a [HydroCoefficients],
        sea: &DiscreteSea,
        drag: &SeaDragSettings,
    ) -> Self {
        let r = buoy.radius_m();
        let scale = match drag.model {
            SeaDragModel::Stochastic => {
                STOCHASTIC_DRAG_FACTOR
                    * 0.5
                    * buoy.env.rho_kg_m3
                    * buoy.spec.drag_coefficient
                    * std::f64::consts::PI
                    * r
                    * r
            }
            SeaDragModel::Off => 0.0,
        };
        Self {
            buoy,
            hydro,
            amplitudes_m: sea.components.iter().map(|c| c.amplitude_m).collect(),
            drag_scale_kg_m: scale,
            lever_m: buoy.pitch_lever_m(),
            rel_tol: drag.rel_tol,
            max_iterations: drag.max_iterations,
        }
    }

    /// Assembles Z0_i(L) and F_i for every component.
    pub fn at_length(&self, tether_length_m: f64) -> SeaLength {
        let pto = PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: 0.0,
            tether_length_m,
        };
        SeaLength {
            tether_length_m,
            systems: self
                .hydro
                .iter()
                .zip(&self.amplitudes_m)
                .map(|(h, &a)| LinearSystem::new(self.buoy, h, &pto, a))
                .collect(),
        }
    }

    /// The drag fixed point of (K, B) at the length of `sys`: its mean
    /// power, whether it converged and its dampers; `warm` holds
    /// (sigma_x, sigma_z), m/s, the warm start, updated. `work` is scratch
    /// space, left holding the reduced systems of (K, B) for
    /// [`SeaModel::limit_checks`]. `None` where a system is singular (use
    /// the model's solve).
    pub fn power(
        &self,
        sys: &SeaLength,
        k_n_m: f64,
        b_n_s_m: f64,
        warm: &mut [f64; 2],
        work: &mut Work,
    ) -> Option<FastPoint> {
        self.reduce(sys, k_n_m, b_n_s_m, work)?;
        let s = self.drag_scale_kg_m;
        let mut x = if warm.iter().all(|v| v.is_finite() && *v > 0.0) {
            *warm
        } else {
            [0.5, 0.5]
        };
        let point = |power_w, converged, d| FastPoint {
            power_w,
            converged,
            dampers_n_s_m: d,
        };
        if s <= 0.0 {
            let (p, _, _) = self.sweep(work, [0.0, 0.0], b_n_s_m)?;
            return Some(point(p, true, [0.0, 0.0]));
        }
        for _ in 0..self.max_iterations.max(1) {
            let d = [s * x[0], s * x[1]];
            let (p, sigma, jac) = self.sweep(work, d, b_n_s_m)?;
            let r = Vector2::new(sigma[0] - x[0], sigma[1] - x[1]);
            let done = (0..2).all(|i| r[i].abs() <= self.rel_tol * sigma[i].max(x[i]));
            if done || sigma.iter().all(|&v| v == 0.0) {
                *warm = sigma;
                return Some(point(p, true, d));
            }
            if !(sigma[0].is_finite() && sigma[1].is_finite()) {
                return None;
            }
            // Newton on F(x) = sigma(x) - x, d sigma / dx = s d sigma / dd.
            newton_or_relax(jac * s, r, sigma, &mut x);
        }
        let d = [s * x[0], s * x[1]];
        let (p, sigma, _) = self.sweep(work, d, b_n_s_m)?;
        *warm = sigma;
        Some(point(p, false, d))
    }

    /// The checks of `limits` at `point`, the fixed point [`SeaModel::power`]
    /// just found for `pto` at the length of `sys` (`work` as it left it):
    /// every component's velocity at the point's dampers, by the model's
    /// formula ([`sea_limit_checks`]).
    pub fn limit_checks(
        &self,
        sys: &SeaLength,
        work: &[Component],
        point: &FastPoint,
        pto: &PtoSettings,
        limits: &Limits,
        statistic: SeaStatistic,
    ) -> Admissibility {
        let components =
            sys.systems
                .iter()
                .zip(work)
                .zip(&self.amplitudes_m)
                .map(|((s, c), &a)| {
                    // The sweep at these dampers was not singular; a NaN
                    // velocity would only make every check NaN, never pass.
                    let velocity = match c.solve(point.dampers_n_s_m) {
                        Some((_, [u0, u1], up)) => Vector3::new(u0, u1, up),
                        None => Vector3::repeat(Complex::new(f64::NAN, f64::NAN)),
                    };
                    ComponentVelocity {
                        omega_rad_s: s.omega_rad_s,
                        amplitude_m: a,
                        velocity,
                    }
                });
        sea_limit_checks(self.buoy, pto, components, limits, statistic)
    }

    /// Adds the PTO to every component and eliminates pitch into `work`.
    fn reduce(&self, sys: &SeaLength, k: f64, b: f64, work: &mut Work) -> Option<()> {
        work.clear();
        for s in &sys.systems {
            let mut z = s.impedance;
            add_pto(&mut z, Complex::new(b, -k / s.omega_rad_s), self.lever_m);
            // Eliminating pitch is cheaper per sweep; keeping it is the
            // stable choice where its pivot is small.
            work.push(match PitchEliminated::new(&z, &s.force) {
                Some(e) => Component::Eliminated(e),
                None => Component::Kept(PitchKept::new(&z, &s.force)?),
            });
        }
        Some(())
    }

    /// One pass over the components at the dampers `d` (surge, heave):
    /// the mean power, (sigma_x, sigma_z) and d sigma_i / d d_k.
    fn sweep(
        &self,
        work: &[Component],
        d: [f64; 2],
        b: f64,
    ) -> Option<(f64, [f64; 2], Matrix2<f64>)> {
        let (mut p, mut v) = (0.0, [0.0f64; 2]);
        let mut dv = Matrix2::zeros();
        for c in work {
            let (w, u, up) = c.solve(d)?;
            p += 0.5 * b * (u[1] + up * self.lever_m).norm_sqr();
            for i in 0..2 {
                v[i] += 0.5 * u[i].norm_sqr();
                // d(|u_i|^2 / 2) / d d_k = Re{conj(u_i) du_i/dd_k},
                // du/dd_k = -W[:, k] u_k.
                for k in 0..2 {
                    dv[(i, k)] -= (u[i].conj() * w[i][k] * u[k]).re;
                }
            }
        }
        let sigma = [v[0].sqrt(), v[1].sqrt()];
        for i in 0..2 {
            let inv = if sigma[i] > 0.0 { 0.5 / sigma[i] } else { 0.0 };
            for k in 0..2 {
                dv[(i, k)] *= inv;
            }
        }
        Some((p, sigma, dv))
    }
}

/// A component with pitch kept: its no-drag inverse Y = Z^-1 with the PTO,
/// in the pieces the drag dampers D = diag(d_x, d_z, 0) need.
pub(crate) struct PitchKept {
    /// Y_aa, the (surge, heave) block of Y, row-major (00, 01, 10, 11).
    y_aa: [Complex; 4],
    /// Y_pa, the pitch row of Y in the (surge, heave) columns.
    y_pa: [Complex; 2],
    /// Y F, the no-drag velocity (surge, heave, pitch).
    yf: [Complex; 3],
}

impl PitchKept {
    /// `None` where `z` is singular.
    fn new(z: &Matrix3<Complex>, force: &Vector3<Complex>) -> Option<Self> {
        let y = z.lu().try_inverse()?;
        let yf = y * force;
        Some(Self {
            y_aa: [y[(0, 0)], y[(0, 1)], y[(1, 0)], y[(1, 1)]],
            y_pa: [y[(2, 0)], y[(2, 1)]],
            yf: [yf[0], yf[1], yf[2]],
        })
    }
}

/// One component of a design, reduced to its (surge, heave) systems.
pub(crate) enum Component {
    /// Pitch eliminated by the Schur complement on its pivot.
    Eliminated(PitchEliminated),
    /// Pitch kept (its pivot too small to eliminate).
    Kept(PitchKept),
}

impl Component {
    /// At the dampers `d` (surge, heave), N s/m: the reduced inverse W
    /// (du_a / dd_k = -W[:, k] u_k), the surge and heave velocities u_a and
    /// the pitch velocity; `None` where singular. One function for the
    /// sweep and the limit checks, so the checks' velocities are the
    /// power's to the last bit.
    #[inline]
    fn solve(&self, d: [f64; 2]) -> Option<([[Complex; 2]; 2], [Complex; 2], Complex)> {
        match self {
            Component::Eliminated(c) => {
                // W = (Z_r + D)^-1, u_a = W F_r.
                let a = c.r[0] + d[0];
                let e = c.r[3] + d[1];
                let det = a * e - c.r[1] * c.r[2];
                if det.norm_sqr() == 0.0 {
                    return None;
                }
                let inv_det = det.inv();
                let w = [
                    [e * inv_det, -c.r[1] * inv_det],
                    [-c.r[2] * inv_det, a * inv_det],
                ];
                let u = [
                    w[0][0] * c.f[0] + w[0][1] * c.f[1],
                    w[1][0] * c.f[0] + w[1][1] * c.f[1],
                ];
                Some((w, u, c.pitch(u[0], u[1])))
            }
            Component::Kept(c) => {
                // (Z + P D P^T) u = F with u = Y (F - P D u_a):
                // (I + Y_aa D) u_a = (Y F)_a, W = (I + Y_aa D)^-1 Y_aa
                // (the inverse of the Schur complement plus D, where that
                // exists), u_p = (Y F)_p - Y_pa D u_a.
                let y = c.y_aa;
                let m = [
                    Complex::from(1.0) + y[0] * d[0],
                    y[1] * d[1],
                    y[2] * d[0],
                    Complex::from(1.0) + y[3] * d[1],
                ];
                let det = m[0] * m[3] - m[1] * m[2];
                if det.norm_sqr() == 0.0 {
                    return None;
                }
                let inv_det = det.inv();
                let mi = [
                    m[3] * inv_det,
                    -m[1] * inv_det,
                    -m[2] * inv_det,
                    m[0] * inv_det,
                ];
                let w = [
                    [mi[0] * y[0] + mi[1] * y[2], mi[0] * y[1] + mi[1] * y[3]],
                    [mi[2] * y[0] + mi[3] * y[2], mi[2] * y[1] + mi[3] * y[3]],
                ];
                let u = [
                    mi[0] * c.yf[0] + mi[1] * c.yf[1],
                    mi[2] * c.yf[0] + mi[3] * c.yf[1],
                ];
                let up = c.yf[2] - c.y_pa[0] * d[0] * u[0] - c.y_pa[1] * d[1] * u[1];
                Some((w, u, up))
            }
        }
    }
}

/// Scratch space of [`SeaModel::power`].
pub(crate) type Work = Vec<Component>;

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use spamd_model::limits::LIMIT_TOL;
    use spamd_model::sea::{SeaDragSettings, SeaSystem};
    use spamd_model::{BuoySpec, Environment};

    use super::*;

    /// Stochastic drag (or none) converged far below the tests' tolerances.
    fn tight_drag(drag_on: bool) -> SeaDragSettings {
        SeaDragSettings {
            model: if drag_on {
                SeaDragModel::Stochastic
            } else {
                SeaDragModel::Off
            },
            rel_tol: 1e-13,
            ..SeaDragSettings::default()
        }
    }

    fn setup(generic: bool) -> (Buoy, DiscreteSea, Vec<HydroCoefficients>) {
        let spec = BuoySpec::paper_spamd();
        let spec = if generic { spec.generic() } else { spec };
        let buoy = Buoy::new(spec, Environment::default()).unwrap();
        let (sea, h) = crate::sea_state::tests::sea(2.0, 10.0, 24);
        (buoy, sea, h)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// The fast objective reaches the model's own sea-state fixed point:
        /// the same mean power to 1e-9 relative, drag on or off.
        #[test]
        fn prop_fast_sea_power_matches_the_model_solve(generic in any::<bool>(), drag_on in any::<bool>(),
                                                       k in 0.0f64..2e6, b in 1e3f64..2e6, l in 5.0f64..45.0) {
            let (buoy, sea, h) = setup(generic);
            let drag = tight_drag(drag_on);
            let l = l.min(buoy.max_tether_length_m());
            let model = SeaModel::new(&buoy, &h, &sea, &drag);
            let sys = model.at_length(l);
            let mut work = Vec::new();
            let got = model.power(&sys, k, b, &mut [0.5, 0.5], &mut work);
            let pto = PtoSettings { stiffness_n_m: k, damping_n_s_m: b, tether_length_m: l };
            let reference = SeaSystem::new(&buoy, &h, &sea, &pto).unwrap();
            let sol = reference.solve(&drag, None).unwrap();
            let want = reference.mean_power_w(&sol);
            if let Some(FastPoint { power_w: p, converged, .. }) = got {
                prop_assert!(converged);
                prop_assert!((p - want).abs() <= 1e-9 * want.abs().max(1e-300), "{p} vs {want}");
            }
        }

        /// Keeping pitch (the small-pivot path) gives the eliminated path's
        /// reduced inverse and velocities to 1e-9 relative wherever both
        /// apply, so the fallback is the same objective.
        #[test]
        fn prop_kept_pitch_matches_eliminated_pitch(generic in any::<bool>(), k in 0.0f64..2e6, b in 1e3f64..2e6,
                                                    l in 5.0f64..45.0, dx in 0.0f64..1e5, dz in 0.0f64..1e5) {
            let (buoy, sea, h) = setup(generic);
            let model = SeaModel::new(&buoy, &h, &sea, &SeaDragSettings::default());
            let sys = model.at_length(l.min(buoy.max_tether_length_m()));
            for s in &sys.systems {
                let mut z = s.impedance;
                add_pto(&mut z, Complex::new(b, -k / s.omega_rad_s), model.lever_m);
                let Some(e) = PitchEliminated::new(&z, &s.force) else { continue };
                let (we, ue, pe) = Component::Eliminated(e).solve([dx, dz]).unwrap();
                let (wk, uk, pk) = Component::Kept(PitchKept::new(&z, &s.force).unwrap()).solve([dx, dz]).unwrap();
                let close = |a: Complex, b: Complex, scale: f64| (a - b).norm() <= 1e-9 * scale.max(1e-300);
                let w_scale = we.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
                let u_scale = ue[0].norm().max(ue[1].norm());
                for i in 0..2 {
                    prop_assert!(close(ue[i], uk[i], u_scale), "u{i}: {} vs {}", ue[i], uk[i]);
                    for j in 0..2 {
                        prop_assert!(close(we[i][j], wk[i][j], w_scale), "W{i}{j}: {} vs {}", we[i][j], wk[i][j]);
                    }
                }
                prop_assert!(close(pe, pk, pe.norm()), "pitch: {pe} vs {pk}");
            }
        }

        /// The limit checks at the fast fixed point are the model's after
        /// its own solve: every value to 1e-8 relative, drag on or off, and
        /// the same verdict except for a ratio within 1e-8 of the
        /// admissibility threshold (where rounding may decide either way).
        #[test]
        fn prop_fast_limit_checks_match_the_model_solve(generic in any::<bool>(), drag_on in any::<bool>(),
                                                        mpm in any::<bool>(), scale in 0.05f64..5.0,
                                                        k in 0.0f64..2e6, b in 1e3f64..2e6, l in 5.0f64..45.0) {
            let (buoy, sea, h) = setup(generic);
            let drag = tight_drag(drag_on);
            // Every limit, scaled so that some designs meet them and some not.
            let limits = Limits {
                max_stroke_m: Some(scale * 2.0),
                max_surge_m: Some(scale * 2.0),
                max_heave_m: Some(scale * 1.5),
                max_pitch_rad: Some(scale * 0.2),
                max_pto_force_n: Some(scale * 5e5),
                taut_margin_n: Some(0.0),
                surface_margin_m: Some(0.0),
                bed_margin_m: Some(0.0),
            };
            let statistic = if mpm {
                SeaStatistic::MostProbableMaximum { duration_s: 10800.0 }
            } else {
                SeaStatistic::Significant
            };
            let l = l.min(buoy.max_tether_length_m());
            let model = SeaModel::new(&buoy, &h, &sea, &drag);
            let sys = model.at_length(l);
            let mut work = Vec::new();
            let pto = PtoSettings { stiffness_n_m: k, damping_n_s_m: b, tether_length_m: l };
            let reference = SeaSystem::new(&buoy, &h, &sea, &pto).unwrap();
            let sol = reference.solve(&drag, None).unwrap();
            let want = reference.limit_checks(&buoy, &sol, &limits, statistic);
            if let Some(point) = model.power(&sys, k, b, &mut [0.5, 0.5], &mut work) {
                prop_assert!(point.converged);
                let got = model.limit_checks(&sys, &work, &point, &pto, &limits, statistic);
                prop_assert_eq!(got.checks.len(), want.checks.len());
                for (g, w) in got.checks.iter().zip(&want.checks) {
                    prop_assert_eq!(g.name, w.name);
                    prop_assert!((g.value - w.value).abs() <= 1e-8 * w.value.abs().max(1e-300),
                                 "{:?}: {} vs {}", g.name, g.value, w.value);
                }
                let near_threshold = want
                    .checks
                    .iter()
                    .any(|c| (c.ratio - (1.0 + LIMIT_TOL)).abs() <= 1e-8);
                prop_assert!(got.admissible == want.admissible || near_threshold);
            }
        }
    }
}
