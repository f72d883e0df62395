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

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use spamd_model::response::LinearSystem;
use spamd_model::{Buoy, Complex, HydroCoefficients, PtoSettings, WaveCase};

/// Relative tolerance of the Newton drag fixed point.
const DRAG_TOL: f64 = 1e-14;
/// Newton iteration cap of the drag fixed point.
const DRAG_MAX_ITER: usize = 60;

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
        let zp = Complex::new(b_n_s_m, -k_n_m / self.hydro.omega_rad_s);
        let l = self.lever_m;
        let mut z = sys.impedance;
        z[(1, 1)] += zp;
        z[(1, 2)] += zp * l;
        z[(2, 1)] += zp * l;
        z[(2, 2)] += zp * (l * l);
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
                let ok = done;
                let dampers = [s * amp[0], s * amp[1]];
                return Some((u, dampers, ok));
            }
            let mut jac = Matrix2::zeros();
            for i in 0..2 {
                if g[i] > 0.0 {
                    for k in 0..2 {
                        jac[(i, k)] = -s * (u[i].conj() * w[(i, k)] * u[k]).re / g[i];
                    }
                }
            }
            let a = Matrix2::identity() - jac;
            let next = a.try_inverse().map(|ai| ai * r);
            let mut stepped = false;
            if let Some(d) = next {
                let cand = [amp[0] + d[0], amp[1] + d[1]];
                if cand.iter().all(|c| c.is_finite() && *c > 0.0) {
                    *amp = cand;
                    stepped = true;
                }
            }
            if !stepped {
                for i in 0..2 {
                    amp[i] = (0.5 * (amp[i] + g[i])).max(1e-300);
                }
            }
        }
        // Cap reached: the velocity at the last amplitudes.
        let mut zd = *z;
        zd[(0, 0)] += s * amp[0];
        zd[(1, 1)] += s * amp[1];
        let u = zd.try_inverse()? * force;
        Some((u, [s * amp[0], s * amp[1]], false))
    }
}
