//! Sub-problem 2: the bound for ANY force in all three DOF (an ideal 3-DOF
//! actuator), i.e. the best velocity vector u under the amplitude limits.
//!
//! An actuator force F_a with Z u = F + F_a absorbs
//! P = -1/2 Re{F_a^H u} = 1/2 Re{F^H u} - 1/2 u^H B_rad u - drag loss,
//! because M, A and K are symmetric and real, so only the damping survives
//! in Re{u^H Z u}. The bound is over u directly, so it does not depend on L.
//!
//! Drag is taken exactly rather than by a fixed point: the linearised damper
//! b_i = c_lin 1/2 rho C_D S |u_i| dissipates 1/2 b_i |u_i|^2
//! = 1/2 c_lin (1/2 rho C_D S) |u_i|^3 at a self-consistent point, which is
//! convex in u (a power cone t >= r^3 on r >= |u_i|). So every drag fixed
//! point of any design is a feasible point of this program with the same
//! power, and its optimum is a true upper bound on every one of them.
//!
//! Pitch carries no excitation and no damping, so P does not depend on
//! u_theta: the actuator may move pitch freely within the pitch limit.
//! Without a pitch limit a stroke limit can always be met through pitch
//! (dL_dot = u_z + r sin(alpha) u_theta) and does not bind; with
//! r sin(alpha) = 0 the stroke limit is a heave-velocity limit. Force limits
//! (PTO force, taut tether) concern the tether and do not apply here.

use nalgebra::Vector3;
use serde::Serialize;
use spamd_model::response::LinearSystem;
use spamd_model::{Buoy, Complex, HydroCoefficients, PtoSettings, WaveCase};

use super::error::ConstrainedError;
use super::limits::{active_names, limit_value, LimitMap, LimitName, LimitValue, Limits};
use super::settings::{validate_inputs, ConstrainedSettings};
use super::socp::{Bound, ComplexCone, CubeCone, Socp, SolveStatus};

/// The any-force (3-DOF actuator) bound at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnyForceOptimum {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Solver status; when not optimal the numbers are zero.
    pub status: SolveStatus,
    /// Mean absorbed power of the optimal motion, W.
    pub power_w: f64,
    /// Optimal velocity phasors (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
    /// Equivalent linear drag dampers c_lin 1/2 rho C_D S |u_i| at the
    /// optimum (surge, heave), N s/m.
    pub drag_damping_n_s_m: [f64; 2],
    /// The amplitude limits at the optimum (force limits do not apply).
    pub limits: Vec<LimitValue>,
    /// Names of the binding limits.
    pub active: Vec<LimitName>,
    /// Interior-point iterations.
    pub socp_iterations: u32,
}

/// Sub-problem 2: the any-force bound under the amplitude limits of
/// `limits`, drag included exactly (see the module notes).
pub fn any_force_optimum(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<AnyForceOptimum, ConstrainedError> {
    validate_inputs(buoy, hydro, wave, limits, settings)?;
    Ok(any_force_unchecked(buoy, hydro, wave, limits, settings))
}

pub(crate) fn any_force_unchecked(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> AnyForceOptimum {
    // L does not enter the power or the limits; any valid L builds F.
    let pto = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m: buoy.radius_m(),
    };
    let system = LinearSystem::new(buoy, hydro, &pto, wave.amplitude_m);
    let w = hydro.omega_rad_s;
    let force = system.force;
    let damping = [hydro.damping_surge_n_s_m, hydro.damping_heave_n_s_m];
    let lever = buoy.pitch_lever_m();
    let drag_c = wave.drag.model.factor() * system.drag_scale_kg_m;
    let entries: Vec<(LimitName, f64)> = limits
        .entries(buoy)
        .into_iter()
        .filter(|(n, _)| n.is_amplitude())
        .collect();
    let has = |name| entries.iter().any(|&(n, _)| n == name);
    let pitch_vars = has(LimitName::Pitch);
    let stroke_free = has(LimitName::Stroke) && !pitch_vars && lever != 0.0;

    // Scales: the drag-free unconstrained optimum u_k = F_k / (2 B_k).
    let mut us: f64 = (0..2)
        .filter(|&k| damping[k] > 0.0)
        .map(|k| force[k].norm() / (2.0 * damping[k]))
        .fold(0.0, f64::max);
    if !(us.is_finite() && us > 0.0) {
        us = 1.0;
    }
    let ps = ((damping[0] + damping[1]) * us * us)
        .max((force[0].norm() + force[1].norm()) * us)
        .max(f64::MIN_POSITIVE);

    let nu = if pitch_vars { 6 } else { 4 };
    let n = if drag_c > 0.0 { nu + 4 } else { nu };
    let mut socp = Socp::new(n);
    for k in 0..2 {
        socp.p[2 * k][2 * k] = damping[k].max(0.0) * us * us / ps;
        socp.p[2 * k + 1][2 * k + 1] = socp.p[2 * k][2 * k];
        socp.q[2 * k] = -0.5 * us * force[k].re / ps;
        socp.q[2 * k + 1] = -0.5 * us * force[k].im / ps;
    }
    let zero = Complex::new(0.0, 0.0);
    // |coeff . u - offset| for a real combination of the DOF velocities.
    let cone = |coeff: [f64; 3], offset: Complex, bound: Bound| {
        let mut re = vec![0.0; n];
        let mut im = vec![0.0; n];
        for (dof, &c) in coeff.iter().enumerate() {
            if c != 0.0 && 2 * dof < nu {
                re[2 * dof] = c * us;
                im[2 * dof + 1] = c * us;
            }
        }
        ComplexCone {
            re,
            re0: -offset.re,
            im,
            im0: -offset.im,
            bound,
        }
    };
    // Cone index per entry (None: not a cone).
    let mut cone_of = Vec::new();
    for &(name, limit) in &entries {
        let map = name.map(lever);
        let coeff = match map {
            _ if name == LimitName::Stroke && stroke_free => None,
            LimitMap::Motion { row, .. } => Some(row),
            LimitMap::Force => None,
        };
        let offset = map.velocity_offset(w, wave.amplitude_m);
        cone_of.push(coeff.map(|c| {
            socp.cones.push(cone(c, offset, Bound::Const(limit * w)));
            socp.cones.len() - 1
        }));
    }
    if drag_c > 0.0 {
        for k in 0..2 {
            let (r, t) = (nu + 2 * k, nu + 2 * k + 1);
            let mut c = [0.0; 3];
            c[k] = 1.0;
            socp.cones.push(cone(c, zero, Bound::Var(r)));
            socp.cubes.push(CubeCone { t, r });
            // r bounds |u_k| in m/s (the cone carries the scale us).
            socp.q[t] = 0.5 * drag_c / ps;
        }
    }
    let sol = socp.solve();
    let optimal = sol.status.is_optimal();
    let mut velocity = Vector3::from_element(zero);
    if optimal {
        for dof in 0..nu / 2 {
            velocity[dof] = Complex::new(sol.z[2 * dof], sol.z[2 * dof + 1]) * us;
        }
    }
    if optimal && stroke_free {
        // Meet the stroke limit through pitch with the smallest |u_theta|.
        let limit = entries
            .iter()
            .find(|(n, _)| *n == LimitName::Stroke)
            .map(|&(_, l)| l * w)
            .unwrap_or(f64::INFINITY);
        let uz = velocity[1];
        if uz.norm() > limit {
            velocity[2] = -uz * (1.0 - limit / uz.norm()) / lever;
        }
    }
    let power_w = if optimal {
        let input = 0.5
            * (0..2)
                .map(|k| (force[k].conj() * velocity[k]).re)
                .sum::<f64>();
        let loss = 0.5
            * (0..2)
                .map(|k| (damping[k] + drag_c * velocity[k].norm()) * velocity[k].norm_sqr())
                .sum::<f64>();
        input - loss
    } else {
        0.0
    };
    let tol = settings.active_tol;
    let values: Vec<LimitValue> = entries
        .iter()
        .zip(&cone_of)
        .map(|(&(name, limit), cone)| {
            // Force limits do not apply (entries holds amplitudes only).
            let x = velocity.map(|v| v / Complex::new(0.0, w));
            let value = name.map(lever).phasor(&x, wave.amplitude_m, zero).norm();
            let dual = optimal.then(|| cone.map_or(0.0, |k| ps * sol.sensitivity[k] * w));
            let mut v = limit_value(name, limit, if optimal { value } else { 0.0 }, dual, tol);
            if cone.is_none() {
                // Met through the free pitch DOF: never binding.
                v.active = false;
            }
            v
        })
        .collect();
    AnyForceOptimum {
        omega_rad_s: w,
        status: sol.status,
        power_w,
        velocity,
        drag_damping_n_s_m: [drag_c * velocity[0].norm(), drag_c * velocity[1].norm()],
        active: active_names(&values),
        limits: values,
        socp_iterations: sol.iterations,
    }
}
