//! The fast objective: mean absorbed power of one design at one frequency.
//!
//! The impedance without PTO and drag, Z0(L), is assembled once per tether
//! length ([`PowerModel::at_length`]); a design (K, B) then only adds
//! (B + K/(j omega)) J^T J and the drag dampers. The drag fixed point
//! U = |u(b(U))| (SPEC section 4) is solved by Newton's method with the
//! analytic Jacobian d|u_i|/dU_k = -c Re{conj(u_i) W_ik u_k} / |u_i|, W = Z^-1,
//! c = c_lin 1/2 rho C_D S, to ~1e-14 relative, warm-started from the
//! previous amplitudes; a Newton step that would leave U > 0 falls back to
//! the paper's under-relaxed step. Nothing here allocates.

use std::cell::Cell;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use spamd_model::response::LinearSystem;
use spamd_model::{Buoy, Complex, HydroCoefficients, PtoSettings, WaveCase};

use crate::search::Objective;

/// Relative tolerance of the Newton drag fixed point.
const DRAG_TOL: f64 = 1e-14;
/// Newton iteration cap of the drag fixed point.
const DRAG_MAX_ITER: usize = 60;
/// Threshold pivoting for eliminating pitch first: the pitch pivot |Z_pp|
/// must be at least this fraction of the largest coupling |Z_ap| it
/// eliminates (element growth <= 1 + 1/ratio), else the 3x3 path is used.
const PITCH_PIVOT_RATIO: f64 = 0.1;

/// Everything about one buoy, frequency and wave that does not depend on
/// the design.
#[derive(Debug, Clone, Copy)]
pub struct PowerModel {
    buoy: Buoy,
    hydro: HydroCoefficients,
    amplitude_m: f64,
    /// Drag damper per unit velocity amplitude, c_lin 1/2 rho C_D S, kg/m.
    drag_scale_kg_m: f64,
    /// Pitch lever of the tether r sin(alpha), m.
    lever_m: f64,
}

/// The impedance of one tether length without PTO and drag.
#[derive(Debug, Clone, Copy)]
pub struct LengthSystem {
    /// Nominal tether length, m.
    pub tether_length_m: f64,
    /// Impedance without PTO and drag, N s/m.
    pub impedance: Matrix3<Complex>,
    /// Excitation force F_exc A_w, N.
    pub force: Vector3<Complex>,
}

/// A solved design.
#[derive(Debug, Clone, Copy)]
pub struct Solved {
    /// Velocity phasors (surge, heave, pitch).
    pub velocity: Vector3<Complex>,
    /// Tether extension velocity J u, m/s.
    pub tether_velocity_m_s: Complex,
    /// Mean absorbed power, W (NaN if the system was singular).
    pub power_w: f64,
    /// Drag dampers used (surge, heave), N s/m.
    pub drag_damping_n_s_m: [f64; 2],
    /// Whether the drag fixed point met its tolerance.
    pub converged: bool,
}

impl PowerModel {
    /// The objective for `buoy` at the frequency of `hydro` in `wave`
    /// (amplitude and drag model). Inputs are assumed validated.
    pub fn new(buoy: &Buoy, hydro: &HydroCoefficients, wave: &WaveCase) -> Self {
        let r = buoy.radius_m();
        let drag_scale_kg_m = wave.drag.model.factor()
            * 0.5
            * buoy.env.rho_kg_m3
            * buoy.spec.drag_coefficient
            * std::f64::consts::PI
            * r
            * r;
        Self {
            buoy: *buoy,
            hydro: *hydro,
            amplitude_m: wave.amplitude_m,
            drag_scale_kg_m,
            lever_m: buoy.pitch_lever_m(),
        }
    }

    /// Frequency, rad/s.
    pub fn omega_rad_s(&self) -> f64 {
        self.hydro.omega_rad_s
    }

    /// The buoy.
    pub fn buoy(&self) -> &Buoy {
        &self.buoy
    }

    /// The hydrodynamic coefficients.
    pub fn hydro(&self) -> &HydroCoefficients {
        &self.hydro
    }

    /// Whether drag is on (a non-zero drag damper scale).
    pub fn drag_on(&self) -> bool {
        self.drag_scale_kg_m > 0.0
    }

    /// Drag damper per unit velocity amplitude c_lin 1/2 rho C_D S, kg/m.
    pub fn drag_scale_kg_m(&self) -> f64 {
        self.drag_scale_kg_m
    }

    /// Pitch lever r sin(alpha), m.
    pub fn lever_m(&self) -> f64 {
        self.lever_m
    }

    /// Assembles Z0(L) (no PTO, no drag) with the model's [`LinearSystem`].
    pub fn at_length(&self, tether_length_m: f64) -> LengthSystem {
        let pto = PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: 0.0,
            tether_length_m,
        };
        let sys = LinearSystem::new(&self.buoy, &self.hydro, &pto, self.amplitude_m);
        LengthSystem {
            tether_length_m,
            impedance: sys.impedance,
            force: sys.force,
        }
    }

    /// The impedance with PTO (K, B) added, drag excluded.
    pub fn with_pto(&self, sys: &LengthSystem, k_n_m: f64, b_n_s_m: f64) -> Matrix3<Complex> {
        let mut z = sys.impedance;
        add_pto(
            &mut z,
            Complex::new(b_n_s_m, -k_n_m / self.hydro.omega_rad_s),
            self.lever_m,
        );
        z
    }

    /// Mean power of (K, B) at the length of `sys`; `amp` holds the drag
    /// amplitudes (surge, heave) used as the warm start and is updated.
    pub fn power(&self, sys: &LengthSystem, k_n_m: f64, b_n_s_m: f64, amp: &mut [f64; 2]) -> f64 {
        self.solve(sys, k_n_m, b_n_s_m, amp).power_w
    }

    /// Full solve of (K, B) at the length of `sys` (see [`PowerModel::power`]).
    pub fn solve(
        &self,
        sys: &LengthSystem,
        k_n_m: f64,
        b_n_s_m: f64,
        amp: &mut [f64; 2],
    ) -> Solved {
        let z = self.with_pto(sys, k_n_m, b_n_s_m);
        let (velocity, dampers, converged) = match self.drag_solve(&z, &sys.force, amp) {
            Some(v) => v,
            None => {
                return Solved {
                    velocity: Vector3::zeros(),
                    tether_velocity_m_s: Complex::new(f64::NAN, f64::NAN),
                    power_w: f64::NAN,
                    drag_damping_n_s_m: [f64::NAN; 2],
                    converged: false,
                }
            }
        };
        let vl = velocity[1] + velocity[2] * self.lever_m;
        Solved {
            velocity,
            tether_velocity_m_s: vl,
            power_w: 0.5 * b_n_s_m * vl.norm_sqr(),
            drag_damping_n_s_m: dampers,
            converged,
        }
    }

    /// Newton drag fixed point on the impedance `z` (PTO included).
    /// Returns the velocity, the dampers and convergence; `None` if singular.
    ///
    /// Drag acts on surge and heave only, so pitch is eliminated once (a
    /// Schur complement on the pitch pivot) and each Newton iteration solves
    /// a 2x2 system instead of inverting a 3x3 one; the inverse of the
    /// reduced matrix is exactly the (surge, heave) block of Z^-1 the
    /// Jacobian needs. A pitch pivot too small for stable elimination
    /// (threshold pivoting: |Z_pp| < 0.1 max |Z_ap|) takes the full 3x3
    /// path instead.
    pub fn drag_solve(
        &self,
        z: &Matrix3<Complex>,
        force: &Vector3<Complex>,
        amp: &mut [f64; 2],
    ) -> Option<(Vector3<Complex>, [f64; 2], bool)> {
        let s = self.drag_scale_kg_m;
        if s <= 0.0 {
            let w = z.try_inverse()?;
            return Some((w * force, [0.0, 0.0], true));
        }
        if !(amp[0] > 0.0 && amp[0].is_finite() && amp[1] > 0.0 && amp[1].is_finite()) {
            *amp = [1.0, 1.0];
        }
        let Some(red) = PitchEliminated::new(z, force) else {
            return self.drag_solve_full(z, force, amp);
        };
        let ([r00, r01, r10, r11], [f0, f1]) = (red.r, red.f);
        // Velocity of the full system from the reduced (surge, heave) one.
        let full = |u0: Complex, u1: Complex| Vector3::new(u0, u1, red.pitch(u0, u1));
        for _ in 0..DRAG_MAX_ITER {
            let a = r00 + s * amp[0];
            let d = r11 + s * amp[1];
            let det = a * d - r01 * r10;
            if det.norm_sqr() == 0.0 {
                return None;
            }
            let inv_det = det.inv();
            let w = [[d * inv_det, -r01 * inv_det], [-r10 * inv_det, a * inv_det]];
            let u = [w[0][0] * f0 + w[0][1] * f1, w[1][0] * f0 + w[1][1] * f1];
            // sqrt(|.|^2): no overflow risk at velocities, cheaper than hypot.
            let g = [u[0].norm_sqr().sqrt(), u[1].norm_sqr().sqrt()];
            let r = Vector2::new(g[0] - amp[0], g[1] - amp[1]);
            let done = (0..2).all(|i| r[i].abs() <= DRAG_TOL * g[i].max(amp[i]));
            if done || !(g[0].is_finite() && g[1].is_finite()) {
                let dampers = [s * amp[0], s * amp[1]];
                return Some((full(u[0], u[1]), dampers, done));
            }
            let mut jac = Matrix2::zeros();
            for i in 0..2 {
                if g[i] > 0.0 {
                    for k in 0..2 {
                        jac[(i, k)] = -s * (u[i].conj() * w[i][k] * u[k]).re / g[i];
                    }
                }
            }
            newton_or_relax(jac, r, g, amp);
        }
        // Cap reached: the velocity at the last amplitudes.
        let a = r00 + s * amp[0];
        let d = r11 + s * amp[1];
        let det = a * d - r01 * r10;
        if det.norm_sqr() == 0.0 {
            return None;
        }
        let inv_det = det.inv();
        let u0 = (d * f0 - r01 * f1) * inv_det;
        let u1 = (a * f1 - r10 * f0) * inv_det;
        Some((full(u0, u1), [s * amp[0], s * amp[1]], false))
    }

    /// [`PowerModel::drag_solve`] with a full 3x3 inverse per iteration, for
    /// systems whose pitch pivot is too small to eliminate first.
    fn drag_solve_full(
        &self,
        z: &Matrix3<Complex>,
        force: &Vector3<Complex>,
        amp: &mut [f64; 2],
    ) -> Option<(Vector3<Complex>, [f64; 2], bool)> {
        let s = self.drag_scale_kg_m;
        for _ in 0..DRAG_MAX_ITER {
            let mut zd = *z;
            zd[(0, 0)] += s * amp[0];
            zd[(1, 1)] += s * amp[1];
            let w = zd.try_inverse()?;
            let u = w * force;
            let g = [u[0].norm(), u[1].norm()];
            let r = Vector2::new(g[0] - amp[0], g[1] - amp[1]);
            let done = (0..2).all(|i| r[i].abs() <= DRAG_TOL * g[i].max(amp[i]));
            if done || !(g[0].is_finite() && g[1].is_finite()) {
                let dampers = [s * amp[0], s * amp[1]];
                return Some((u, dampers, done));
            }
            let mut jac = Matrix2::zeros();
            for i in 0..2 {
                if g[i] > 0.0 {
                    for k in 0..2 {
                        jac[(i, k)] = -s * (u[i].conj() * w[(i, k)] * u[k]).re / g[i];
                    }
                }
            }
            newton_or_relax(jac, r, g, amp);
        }
        // Cap reached: the velocity at the last amplitudes.
        let mut zd = *z;
        zd[(0, 0)] += s * amp[0];
        zd[(1, 1)] += s * amp[1];
        let u = zd.try_inverse()? * force;
        Some((u, [s * amp[0], s * amp[1]], false))
    }
}

/// The search's objective: [`PowerModel::power`] warm-started from the drag
/// amplitudes of the last finite evaluation, with Z0(L) assembled once when
/// the length is held fixed.
pub(crate) struct WarmPower<'m> {
    model: &'m PowerModel,
    fixed: Option<LengthSystem>,
    amp: Cell<[f64; 2]>,
}

impl<'m> WarmPower<'m> {
    /// `model` at `fixed_length_m` (`None`: any length), drag amplitudes
    /// starting at `amp`.
    pub fn new(model: &'m PowerModel, fixed_length_m: Option<f64>, amp: [f64; 2]) -> Self {
        Self {
            model,
            fixed: fixed_length_m.map(|l| model.at_length(l)),
            amp: Cell::new(amp),
        }
    }
}

impl Objective for WarmPower<'_> {
    #[inline]
    fn power_w(&self, pto: &PtoSettings) -> f64 {
        let (k, b) = (pto.stiffness_n_m, pto.damping_n_s_m);
        let mut amp = self.amp.get();
        let p = match &self.fixed {
            Some(sys) => self.model.power(sys, k, b, &mut amp),
            None => self
                .model
                .power(&self.model.at_length(pto.tether_length_m), k, b, &mut amp),
        };
        if p.is_finite() {
            self.amp.set(amp);
        }
        p
    }
}

/// Adds a PTO of impedance `zp` = B - j K / omega on the tether
/// coordinate (Jacobian (0, 1, `lever_m`)) to the impedance `z`.
#[inline]
pub(crate) fn add_pto(z: &mut Matrix3<Complex>, zp: Complex, lever_m: f64) {
    let l = lever_m;
    z[(1, 1)] += zp;
    z[(1, 2)] += zp * l;
    z[(2, 1)] += zp * l;
    z[(2, 2)] += zp * (l * l);
}

/// A 3x3 impedance with pitch eliminated (a Schur complement on the pitch
/// pivot): drag acts on surge and heave only, so the drag fixed points
/// solve 2x2 systems.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PitchEliminated {
    /// Z_r = Z_aa - Z_ap Z_pp^-1 Z_pa, row-major (00, 01, 10, 11).
    pub r: [Complex; 4],
    /// F_r = F_a - Z_ap Z_pp^-1 F_p.
    pub f: [Complex; 2],
    inv_pp: Complex,
    z_p: [Complex; 2],
    f_p: Complex,
}

impl PitchEliminated {
    /// `None` when the pitch pivot is too small for stable elimination
    /// (threshold pivoting: |Z_pp| < 0.1 max |Z_ap|, or Z_pp = 0).
    #[inline]
    pub fn new(z: &Matrix3<Complex>, force: &Vector3<Complex>) -> Option<Self> {
        let zpp = z[(2, 2)];
        let coupling = z[(0, 2)].norm_sqr().max(z[(1, 2)].norm_sqr());
        let pivot = zpp.norm_sqr();
        if !(pivot >= PITCH_PIVOT_RATIO * PITCH_PIVOT_RATIO * coupling && pivot > 0.0) {
            return None;
        }
        let inv_pp = zpp.inv();
        let (c0, c1) = (z[(0, 2)] * inv_pp, z[(1, 2)] * inv_pp);
        Some(Self {
            r: [
                z[(0, 0)] - c0 * z[(2, 0)],
                z[(0, 1)] - c0 * z[(2, 1)],
                z[(1, 0)] - c1 * z[(2, 0)],
                z[(1, 1)] - c1 * z[(2, 1)],
            ],
            f: [force[0] - c0 * force[2], force[1] - c1 * force[2]],
            inv_pp,
            z_p: [z[(2, 0)], z[(2, 1)]],
            f_p: force[2],
        })
    }

    /// The pitch velocity of the surge and heave velocities `u0`, `u1`:
    /// (F_p - Z_p0 u0 - Z_p1 u1) / Z_pp.
    #[inline]
    pub fn pitch(&self, u0: Complex, u1: Complex) -> Complex {
        (self.f_p - self.z_p[0] * u0 - self.z_p[1] * u1) * self.inv_pp
    }
}

/// The Newton step U += (I - J)^-1 r on F(U) = |u(b(U))| - U, or the
/// paper's under-relaxed step if it would leave U > 0 (or is singular).
#[inline]
pub(crate) fn newton_or_relax(jac: Matrix2<f64>, r: Vector2<f64>, g: [f64; 2], amp: &mut [f64; 2]) {
    let a = Matrix2::identity() - jac;
    if let Some(d) = a.try_inverse().map(|ai| ai * r) {
        let cand = [amp[0] + d[0], amp[1] + d[1]];
        if cand.iter().all(|c| c.is_finite() && *c > 0.0) {
            *amp = cand;
            return;
        }
    }
    for i in 0..2 {
        amp[i] = (0.5 * (amp[i] + g[i])).max(1e-300);
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use spamd_model::{Buoy, BuoySpec, Environment, HydroSource, HydroTable, WaveCase};

    use super::PowerModel;

    fn buoy(generic: bool) -> Buoy {
        let spec = BuoySpec::paper_spamd();
        let spec = if generic { spec.generic() } else { spec };
        Buoy::new(spec, Environment::default()).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Eliminating pitch first (2x2 Newton) reaches the same drag fixed
        /// point as the full 3x3 Newton, velocity and dampers alike.
        #[test]
        fn regress_pitch_elimination_matches_full_3x3(generic in any::<bool>(), omega in 0.3f64..1.9,
                                                      k in 0.0f64..2e6, b in 1.0f64..2e6, l in 5.0f64..45.0) {
            let buoy = buoy(generic);
            let h = HydroTable::paper_panel().coefficients(omega).unwrap();
            let model = PowerModel::new(&buoy, &h, &WaveCase::default());
            let sys = model.at_length(l.min(buoy.max_tether_length_m()));
            let z = model.with_pto(&sys, k, b);
            let (mut a1, mut a2) = ([1.0, 1.0], [1.0, 1.0]);
            let (u1, d1, ok1) = model.drag_solve(&z, &sys.force, &mut a1).unwrap();
            let (u2, d2, ok2) = model.drag_solve_full(&z, &sys.force, &mut a2).unwrap();
            prop_assert!(ok1 && ok2);
            prop_assert!((u1 - u2).norm() <= 1e-12 * u2.norm());
            for i in 0..2 {
                prop_assert!((d1[i] - d2[i]).abs() <= 1e-12 * d2[i]);
            }
        }
    }
}
