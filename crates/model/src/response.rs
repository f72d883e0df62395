//! Forced response at one frequency (SPEC section 3) with the drag fixed
//! point (section 4) and the absorbed power (section 5).
//!
//! Equation of motion for the velocity phasor u = (u_x, u_z, u_theta):
//! [ j omega (M + A) + B + B_vis + B_pto J^T J + K / (j omega) ] u = F_exc A_w,
//! exp(+j omega t). Displacements are x = u / (j omega).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::buoy::Buoy;
use crate::drag::{DragOutcome, DragSettings, DragStatus};
use crate::error::{non_negative, positive, within, ModelError};
use crate::hydro::HydroCoefficients;
use crate::power::PowerSplit;
use crate::Complex;

/// PTO and mooring settings: the design variables of the optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PtoSettings {
    /// PTO spring stiffness K_pto, N/m (negative only for reactive control).
    pub stiffness_n_m: f64,
    /// PTO damping B_pto, N s/m (>= 0).
    pub damping_n_s_m: f64,
    /// Nominal tether length L (attachment point to anchor or riser top), m.
    pub tether_length_m: f64,
}

impl PtoSettings {
    /// Checks the settings are finite, B_pto >= 0, and 0 < L <= the room under
    /// the buoy ([`Buoy::max_tether_length_m`]).
    pub fn validate(&self, buoy: &Buoy) -> Result<(), ModelError> {
        use crate::error::ranges::*;
        let k = MAX_PTO_STIFFNESS_N_M;
        within(
            "pto_stiffness_n_m",
            self.stiffness_n_m,
            -k,
            k,
            "a physical PTO spring",
        )?;
        non_negative("pto_damping_n_s_m", self.damping_n_s_m)?;
        within(
            "pto_damping_n_s_m",
            self.damping_n_s_m,
            0.0,
            MAX_PTO_DAMPING_N_S_M,
            "a physical PTO damper",
        )?;
        let l = positive("tether_length_m", self.tether_length_m)?;
        within(
            "tether_length_m",
            l,
            MIN_TETHER_LENGTH_M,
            f64::MAX,
            "a tether of at least a millimetre",
        )?;
        let room = buoy.max_tether_length_m();
        if l > room {
            return Err(ModelError::InvalidInput {
                field: "tether_length_m",
                value: l,
                rule: format!(
                    "must be <= {room:.6} m, the room under the buoy (h - f - r cos alpha)"
                ),
            });
        }
        Ok(())
    }
}

/// The response of one design to one regular wave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Incident wave amplitude A_w, m.
    pub wave_amplitude_m: f64,
    /// Velocity phasors (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
    /// Displacement phasors x = u / (j omega) (surge m, heave m, pitch rad).
    pub displacement: Vector3<Complex>,
    /// Excitation force phasors F_exc A_w (surge N, heave N, pitch N m).
    pub excitation: Vector3<Complex>,
    /// Tether extension dL = J x, m.
    pub tether_extension_m: Complex,
    /// Tether extension velocity dL_dot = J u, m/s.
    pub tether_velocity_m_s: Complex,
    /// Mean absorbed power and its split.
    pub power: PowerSplit,
    /// The drag linearisation used.
    pub drag: DragOutcome,
}

/// The linear system of one design at one frequency, everything but the
/// drag dampers assembled once so the drag fixed point only adds a diagonal.
#[derive(Debug, Clone, Copy)]
pub struct LinearSystem {
    /// Frequency, rad/s.
    pub omega_rad_s: f64,
    /// Impedance without drag, N s/m (complex).
    pub impedance: Matrix3<Complex>,
    /// Excitation force vector F_exc A_w, N.
    pub force: Vector3<Complex>,
    /// PTO Jacobian (0, 1, r sin alpha).
    pub jacobian: Vector3<f64>,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// 1/2 rho C_D S, kg/m: drag damper per unit velocity amplitude before c_lin.
    pub drag_scale_kg_m: f64,
}

impl LinearSystem {
    /// Assembles the system. Inputs are assumed validated.
    pub fn new(
        buoy: &Buoy,
        hydro: &HydroCoefficients,
        pto: &PtoSettings,
        wave_amplitude_m: f64,
    ) -> Self {
        let w = hydro.omega_rad_s;
        let jw = Complex::new(0.0, w);
        let mut mass = buoy.mass_matrix();
        mass[(0, 0)] += hydro.added_mass_surge_kg;
        mass[(1, 1)] += hydro.added_mass_heave_kg;
        let j = buoy.pto_jacobian().transpose();
        let mut damping = j * j.transpose() * pto.damping_n_s_m;
        damping[(0, 0)] += hydro.damping_surge_n_s_m;
        damping[(1, 1)] += hydro.damping_heave_n_s_m;
        let stiffness = buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m);
        let impedance =
            mass.map(|v| jw * v) + damping.map(Complex::from) + stiffness.map(|v| v / jw);
        let force = Vector3::new(
            hydro.excitation_surge_n_m * wave_amplitude_m,
            hydro.excitation_heave_n_m * wave_amplitude_m,
            Complex::new(0.0, 0.0),
        );
        let r = buoy.radius_m();
        let drag_scale_kg_m =
            0.5 * buoy.env.rho_kg_m3 * buoy.spec.drag_coefficient * std::f64::consts::PI * r * r;
        Self {
            omega_rad_s: w,
            impedance,
            force,
            jacobian: j,
            pto_damping_n_s_m: pto.damping_n_s_m,
            drag_scale_kg_m,
        }
    }

    /// Velocity for given linear drag dampers (surge, heave), N s/m. `None`
    /// if the impedance is singular.
    pub fn velocity(&self, b_surge: f64, b_heave: f64) -> Option<Vector3<Complex>> {
        let mut z = self.impedance;
        z[(0, 0)] += b_surge;
        z[(1, 1)] += b_heave;
        z.lu().solve(&self.force)
    }
}

/// Solves the forced response of `buoy` with `pto` in a regular wave of
/// amplitude `wave_amplitude_m` at the frequency of `hydro`, linearising drag
/// by the fixed point of SPEC section 4. Errors only for invalid input; a
/// fixed point that does not converge is reported in `drag.status`.
pub fn solve_response(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    pto: &PtoSettings,
    wave_amplitude_m: f64,
    drag: &DragSettings,
) -> Result<Response, ModelError> {
    positive("omega_rad_s", hydro.omega_rad_s)?;
    non_negative("wave_amplitude_m", wave_amplitude_m)?;
    positive("drag.rel_tol", drag.rel_tol)?;
    positive("drag.initial_velocity_m_s", drag.initial_velocity_m_s)?;
    pto.validate(buoy)?;
    let system = LinearSystem::new(buoy, hydro, pto, wave_amplitude_m);
    let (velocity, outcome) = drag_fixed_point(&system, drag.model.factor(), drag)
        .ok_or_else(|| ModelError::InvalidDesign("singular impedance matrix".into()))?;
    Ok(assemble(buoy, &system, velocity, outcome, wave_amplitude_m))
}

/// Runs the drag fixed point on an assembled system with linearisation
/// factor `c_lin`. Returns the velocity at the final dampers and the outcome;
/// `None` if the impedance is singular.
///
/// The fixed point is the paper's, U = |u(b(U))| for surge and heave with
/// b_i = c_lin 1/2 rho C_D S U_i, and so is the stopping test (relative
/// residual <= `settings.rel_tol` at the returned point). Only the way to it
/// differs: the paper's under-relaxed step U <- (U + |u|) / 2 needs ~30
/// linear solves to 1e-8 because it converges linearly; a Newton step on
/// F(U) = |u(b(U))| - U with the analytic Jacobian
/// d|u_i|/dU_k = -c Re{conj(u_i) W_ik u_k} / |u_i| (W = Z^-1, c = c_lin
/// 1/2 rho C_D S) converges quadratically, in ~5 solves from 1 m/s. The
/// under-relaxed step stays as the fallback whenever Newton misbehaves: a
/// candidate that is not finite and positive, or a Newton step that did not
/// decrease the residual.
pub fn drag_fixed_point(
    system: &LinearSystem,
    c_lin: f64,
    settings: &DragSettings,
) -> Option<(Vector3<Complex>, DragOutcome)> {
    let scale = c_lin * system.drag_scale_kg_m;
    if scale <= 0.0 {
        let u = system.velocity(0.0, 0.0)?;
        return Some((
            u,
            DragOutcome {
                status: DragStatus::Off,
                iterations: 1,
                residual: 0.0,
                damping_surge_n_s_m: 0.0,
                damping_heave_n_s_m: 0.0,
            },
        ));
    }
    let mut amp = [settings.initial_velocity_m_s; 2];
    let mut iterations = 0;
    // Residual before the last step, and whether that step was Newton's.
    let mut previous = f64::INFINITY;
    let mut last_was_newton = false;
    loop {
        let (bx, bz) = (scale * amp[0], scale * amp[1]);
        let mut z = system.impedance;
        z[(0, 0)] += bx;
        z[(1, 1)] += bz;
        // The inverse (closed form for 3x3) gives both u and the Jacobian.
        let w = z.try_inverse()?;
        let u = w * system.force;
        iterations += 1;
        let got = [u[0].norm(), u[1].norm()];
        let residual = (0..2)
            .map(|i| (got[i] - amp[i]).abs() / amp[i].max(got[i]).max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max);
        let done = residual <= settings.rel_tol;
        if done || iterations >= settings.max_iterations {
            let status = if done {
                DragStatus::Converged
            } else {
                DragStatus::NotConverged
            };
            return Some((
                u,
                DragOutcome {
                    status,
                    iterations,
                    residual,
                    damping_surge_n_s_m: bx,
                    damping_heave_n_s_m: bz,
                },
            ));
        }
        // A Newton step that failed to reduce the residual (or a NaN one)
        // hands this step to the paper's under-relaxation.
        let newton_ok = residual.is_finite() && !(last_was_newton && residual >= previous);
        previous = residual;
        last_was_newton = false;
        if newton_ok {
            if let Some(next) = newton_step(scale, &amp, &got, &u, &w) {
                amp = next;
                last_was_newton = true;
                continue;
            }
        }
        for i in 0..2 {
            // A zero amplitude would zero its damper; keep it tiny but positive.
            amp[i] = (0.5 * (amp[i] + got[i])).max(1e-300);
        }
    }
}

/// One Newton step on F(U) = |u(b(U))| - U from `amp` (see
/// [`drag_fixed_point`]); `None` unless the new amplitudes are finite and
/// positive.
fn newton_step(
    scale: f64,
    amp: &[f64; 2],
    got: &[f64; 2],
    u: &Vector3<Complex>,
    w: &Matrix3<Complex>,
) -> Option<[f64; 2]> {
    // A = I - dg/dU, with dg_i/dU_k = -c Re{conj(u_i) W_ik u_k} / |u_i|
    // (a zero amplitude has no derivative: its row stays the identity's).
    let mut a = [[1.0, 0.0], [0.0, 1.0]];
    for (i, row) in a.iter_mut().enumerate() {
        if got[i] > 0.0 {
            for (k, entry) in row.iter_mut().enumerate() {
                *entry += scale * (u[i].conj() * w[(i, k)] * u[k]).re / got[i];
            }
        }
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let r = [got[0] - amp[0], got[1] - amp[1]];
    let next = [
        amp[0] + (a[1][1] * r[0] - a[0][1] * r[1]) / det,
        amp[1] + (a[0][0] * r[1] - a[1][0] * r[0]) / det,
    ];
    next.iter()
        .all(|x| x.is_finite() && *x > 0.0)
        .then_some(next)
}

/// Builds the [`Response`] from a solved velocity.
pub fn assemble(
    buoy: &Buoy,
    system: &LinearSystem,
    velocity: Vector3<Complex>,
    drag: DragOutcome,
    wave_amplitude_m: f64,
) -> Response {
    let jw = Complex::new(0.0, system.omega_rad_s);
    let displacement = velocity.map(|v| v / jw);
    let j = system.jacobian.map(Complex::from);
    let tether_velocity_m_s = j.dot(&velocity);
    let tether_extension_m = j.dot(&displacement);
    let b = system.pto_damping_n_s_m;
    let lever = buoy.pitch_lever_m();
    let (uz, ut) = (velocity[1], velocity[2]);
    let power = PowerSplit {
        total_w: 0.5 * b * tether_velocity_m_s.norm_sqr(),
        heave_w: 0.5 * b * uz.norm_sqr(),
        pitch_w: 0.5 * b * lever * lever * ut.norm_sqr(),
        cross_w: b * lever * (uz * ut.conj()).re,
    };
    Response {
        omega_rad_s: system.omega_rad_s,
        wave_amplitude_m,
        velocity,
        displacement,
        excitation: system.force,
        tether_extension_m,
        tether_velocity_m_s,
        power,
        drag,
    }
}

/// One sample of the motion in the x-z plane (P21).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySample {
    /// Time within the period, s.
    pub t_s: f64,
    /// Surge displacement of the centre, m.
    pub x_m: f64,
    /// Heave displacement of the centre, m.
    pub z_m: f64,
    /// Pitch angle, rad.
    pub theta_rad: f64,
}

impl Response {
    /// `count` samples of x(t) = Re{x e^{j omega t}} (and z, theta) evenly
    /// over one period, starting at t = 0.
    pub fn trajectory(&self, count: usize) -> Vec<TrajectorySample> {
        let period = 2.0 * std::f64::consts::PI / self.omega_rad_s;
        (0..count)
            .map(|i| {
                let t = period * i as f64 / count as f64;
                let e = Complex::from_polar(1.0, self.omega_rad_s * t);
                TrajectorySample {
                    t_s: t,
                    x_m: (self.displacement[0] * e).re,
                    z_m: (self.displacement[1] * e).re,
                    theta_rad: (self.displacement[2] * e).re,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
