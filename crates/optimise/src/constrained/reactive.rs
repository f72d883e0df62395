//! Sub-problem 1: the best PTO force f through the tether (reactive
//! control allowed) under the limits, as an SOCP in (Re f, Im f).
//!
//! At fixed L and fixed drag dampers the buoy is linear in f:
//! u = Z^{-1}(F_exc A_w + J^T f) = u0 + w f, dL_dot = J u = v0 + G f with
//! G = J Z^{-1} J^T, where Z is the impedance of SPEC section 3 WITHOUT the
//! PTO terms. The absorbed power P(f) = -1/2 Re{f conj(dL_dot)}
//! = -1/2 Re{f conj(v0)} - 1/2 Re(G) |f|^2 is concave (Re G >= 0 since the
//! Hermitian part of Z is the damping). Unconstrained its maximum is at
//! f* = -v0 / (2 Re G) with P* = |v0|^2 / (8 Re G).

use nalgebra::Vector3;
use serde::Serialize;
use spamd_model::response::LinearSystem;
use spamd_model::{
    Buoy, Complex, DragOutcome, DragStatus, HydroCoefficients, PtoSettings, WaveCase,
};

use super::error::ConstrainedError;
use super::limits::{active_names, limit_value, LimitMap, LimitName, LimitValue, Limits};
use super::settings::{validate_inputs, ConstrainedSettings};
use super::socp::{Bound, ComplexCone, Socp, SolveStatus};

/// The optimal tether force of sub-problem 1 at one frequency and one L.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReactiveOptimum {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Nominal tether length L, m.
    pub tether_length_m: f64,
    /// Solver status (the last SOCP's, or the drag fixed point's failure).
    /// When `Infeasible`, the force and motion are those of the
    /// least-violation force (the smallest largest value / limit) at the
    /// drag fixed point of that motion, and `limits` shows by how much each
    /// limit is exceeded; when `Failed`, the numbers are zero; when
    /// `DragNotConverged`, they are the last iterate.
    pub status: SolveStatus,
    /// PTO force phasor on the buoy along the tether, N.
    pub force_n: Complex,
    /// Mean absorbed power -1/2 Re{f conj(dL_dot)}, W.
    pub power_w: f64,
    /// Velocity phasors at the optimum (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
    /// Tether extension velocity dL_dot, m/s.
    pub tether_velocity_m_s: Complex,
    /// B_pto = Re{Z_pto} with Z_pto = -f / dL_dot, N s/m.
    pub pto_damping_n_s_m: f64,
    /// K_pto = -omega Im{Z_pto}, N/m (negative: reactive control).
    pub pto_stiffness_n_m: f64,
    /// True when the optimum needs K_pto < 0 or B_pto < 0 (not realisable
    /// by a passive spring-damper).
    pub reactive: bool,
    /// Every set limit at the optimum, with its shadow price.
    pub limits: Vec<LimitValue>,
    /// Names of the binding limits.
    pub active: Vec<LimitName>,
    /// The drag linearisation at the returned point.
    pub drag: DragOutcome,
    /// Interior-point iterations of the last SOCP (0 when the unconstrained
    /// optimum already met every limit and no SOCP was needed).
    pub socp_iterations: u32,
}

/// The linear plant at fixed L and drag dampers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plant {
    pub omega: f64,
    pub lever_m: f64,
    pub wave_amplitude_m: f64,
    pub u0: Vector3<Complex>,
    pub w: Vector3<Complex>,
    pub v0: Complex,
    pub g: Complex,
}

impl Plant {
    /// `None` if the impedance is singular.
    pub fn new(
        system: &LinearSystem,
        wave_amplitude_m: f64,
        b_surge: f64,
        b_heave: f64,
    ) -> Option<Self> {
        let mut z = system.impedance;
        z[(0, 0)] += b_surge;
        z[(1, 1)] += b_heave;
        let lu = z.lu();
        let jac = system.jacobian.map(Complex::from);
        let u0 = lu.solve(&system.force)?;
        let w = lu.solve(&jac)?;
        Some(Self {
            omega: system.omega_rad_s,
            lever_m: system.jacobian[2],
            wave_amplitude_m,
            u0,
            w,
            v0: jac.dot(&u0),
            g: jac.dot(&w),
        })
    }

    /// (alpha, beta, divisor) of the complex affine map f -> alpha f + beta
    /// whose modulus, divided by `divisor`, is the limited quantity: the
    /// limit's map of u = u0 + w f, or f itself.
    pub(crate) fn affine(&self, name: LimitName) -> (Complex, Complex, f64) {
        let map = name.map(self.lever_m);
        match map {
            LimitMap::Motion { row, .. } => (
                LimitMap::combine(&row, &self.w),
                LimitMap::combine(&row, &self.u0)
                    - map.velocity_offset(self.omega, self.wave_amplitude_m),
                self.omega,
            ),
            LimitMap::Force => (Complex::new(1.0, 0.0), Complex::new(0.0, 0.0), 1.0),
        }
    }
}

/// One SOCP at fixed dampers.
pub(crate) struct Inner {
    pub status: SolveStatus,
    pub force: Complex,
    pub velocity: Vector3<Complex>,
    pub dl_dot: Complex,
    pub power_w: f64,
    pub limits: Vec<LimitValue>,
    pub iterations: u32,
}

/// The limited quantity for `name` at force `f`.
pub(crate) fn quantity(plant: &Plant, name: LimitName, f: Complex) -> f64 {
    let (a, b, d) = plant.affine(name);
    (a * f + b).norm() / d
}

pub(crate) fn solve_plant(
    plant: &Plant,
    entries: &[(LimitName, f64)],
    pretension_n: f64,
    active_tol: f64,
    shortcut: bool,
) -> Inner {
    let gr = plant.g.re;
    let v0n = plant.v0.norm();
    // The concave problem's unconstrained maximiser f* = -v0 / (2 Re G): if
    // it meets every limit it is the constrained optimum too (all duals 0)
    // and the SOCP is not needed.
    if shortcut && gr > 0.0 {
        let f = -plant.v0 / (2.0 * gr);
        if f.re.is_finite()
            && f.im.is_finite()
            && entries
                .iter()
                .all(|&(name, limit)| quantity(plant, name, f) < limit)
        {
            let dl_dot = plant.v0 + plant.g * f;
            return Inner {
                status: SolveStatus::Solved,
                force: f,
                velocity: plant.u0 + plant.w * f,
                dl_dot,
                power_w: -0.5 * (f * dl_dot.conj()).re,
                limits: entries
                    .iter()
                    .map(|&(name, limit)| {
                        limit_value(name, limit, quantity(plant, name, f), Some(0.0), active_tol)
                    })
                    .collect(),
                iterations: 0,
            };
        }
    }
    // Variable scale: the unconstrained optimum's magnitude.
    let mut fs = if gr > 0.0 { v0n / (2.0 * gr) } else { 0.0 };
    if !(fs.is_finite() && fs > 0.0) {
        fs = pretension_n;
    }
    let ps = (gr * fs * fs).max(v0n * fs).max(f64::MIN_POSITIVE);
    let mut socp = Socp::new(2);
    // -P = 1/2 Re(G) fs^2 |z|^2 + 1/2 fs (Re v0 x + Im v0 y), over ps.
    socp.p[0][0] = gr.max(0.0) * fs * fs / ps;
    socp.p[1][1] = socp.p[0][0];
    socp.q = vec![0.5 * fs * plant.v0.re / ps, 0.5 * fs * plant.v0.im / ps];
    for &(name, limit) in entries {
        let (a, b, d) = plant.affine(name);
        let a = a * fs;
        socp.cones.push(ComplexCone {
            re: vec![a.re, -a.im],
            re0: b.re,
            im: vec![a.im, a.re],
            im0: b.im,
            bound: Bound::Const(limit * d),
        });
    }
    let sol = socp.solve();
    let zero = Complex::new(0.0, 0.0);
    let optimal = sol.status.is_optimal();
    let force = if optimal {
        Complex::new(sol.z[0], sol.z[1]) * fs
    } else if sol.status == SolveStatus::Infeasible {
        least_violation(plant, entries, fs).unwrap_or(zero)
    } else {
        zero
    };
    let known = optimal || sol.status == SolveStatus::Infeasible;
    let velocity = plant.u0 + plant.w * force;
    let dl_dot = plant.v0 + plant.g * force;
    let power_w = if known {
        -0.5 * (force * dl_dot.conj()).re
    } else {
        0.0
    };
    let limits = entries
        .iter()
        .enumerate()
        .map(|(k, &(name, limit))| {
            let value = if known {
                quantity(plant, name, force)
            } else {
                0.0
            };
            // Cone k bounds |.| <= limit * d; d(limit*d)/d(limit) = d.
            let d = plant.affine(name).2;
            let dual = optimal.then(|| ps * sol.sensitivity[k] * d);
            limit_value(name, limit, value, dual, active_tol)
        })
        .collect();
    Inner {
        status: sol.status,
        force,
        velocity,
        dl_dot,
        power_w,
        limits,
        iterations: sol.iterations,
    }
}

/// The force minimising the largest value / limit (phase 1: minimise t
/// subject to |alpha f + beta| / (limit d) <= t), for an infeasible set.
fn least_violation(plant: &Plant, entries: &[(LimitName, f64)], fs: f64) -> Option<Complex> {
    let mut socp = Socp::new(3);
    socp.q[2] = 1.0;
    for &(name, limit) in entries {
        let (a, b, d) = plant.affine(name);
        let c = 1.0 / (limit * d);
        let a = a * fs * c;
        let b = b * c;
        socp.cones.push(ComplexCone {
            re: vec![a.re, -a.im, 0.0],
            re0: b.re,
            im: vec![a.im, a.re, 0.0],
            im0: b.im,
            bound: Bound::Var(2),
        });
    }
    let sol = socp.solve();
    sol.status
        .is_optimal()
        .then(|| Complex::new(sol.z[0], sol.z[1]) * fs)
}

/// Sub-problem 1 at fixed tether length: the best tether force under
/// `limits`, with drag dampers iterated to a fixed point around the SOCP
/// (SPEC sections 4 and 9) when `wave.drag` has drag on.
pub fn reactive_optimum(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether_length_m: f64,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<ReactiveOptimum, ConstrainedError> {
    validate_inputs(buoy, hydro, wave, limits, settings)?;
    let pto = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m,
    };
    pto.validate(buoy)?;
    Ok(reactive_unchecked(
        buoy,
        hydro,
        wave,
        tether_length_m,
        limits,
        settings,
    ))
}

/// [`reactive_optimum`] without input validation.
pub(crate) fn reactive_unchecked(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether_length_m: f64,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> ReactiveOptimum {
    let pto = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m,
    };
    let system = LinearSystem::new(buoy, hydro, &pto, wave.amplitude_m);
    let entries = limits.entries(buoy);
    let scale = wave.drag.model.factor() * system.drag_scale_kg_m;
    let tol = settings.active_tol;
    let f_pre = buoy.pretension_n;
    let solve = |bx: f64, bz: f64| -> Inner {
        match Plant::new(&system, wave.amplitude_m, bx, bz) {
            Some(plant) => solve_plant(&plant, &entries, f_pre, tol, settings.socp_shortcut),
            None => Inner {
                status: SolveStatus::Failed("singular impedance".into()),
                force: Complex::new(0.0, 0.0),
                velocity: Vector3::from_element(Complex::new(0.0, 0.0)),
                dl_dot: Complex::new(0.0, 0.0),
                power_w: 0.0,
                limits: entries
                    .iter()
                    .map(|&(n, l)| limit_value(n, l, 0.0, None, tol))
                    .collect(),
                iterations: 0,
            },
        }
    };
    let (inner, drag) = if scale <= 0.0 {
        let inner = solve(0.0, 0.0);
        let drag = DragOutcome {
            status: DragStatus::Off,
            iterations: 1,
            residual: 0.0,
            damping_surge_n_s_m: 0.0,
            damping_heave_n_s_m: 0.0,
        };
        (inner, drag)
    } else {
        let ds = &wave.drag;
        let mut amp = [ds.initial_velocity_m_s; 2];
        let mut iterations = 0;
        // Broyden state: inverse-Jacobian estimate of r(U) = |u(U)| - U,
        // starting at -1/2 I (the paper's relaxation U <- (U + |u|)/2).
        let relaxed = [[-0.5, 0.0], [0.0, -0.5]];
        let mut h = relaxed;
        let mut last: Option<([f64; 2], [f64; 2], f64)> = None;
        loop {
            let (bx, bz) = (scale * amp[0], scale * amp[1]);
            let inner = solve(bx, bz);
            iterations += 1;
            let got = [inner.velocity[0].norm(), inner.velocity[1].norm()];
            let residual = (0..2)
                .map(|i| (got[i] - amp[i]).abs() / amp[i].max(got[i]).max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max);
            let done = residual <= ds.rel_tol;
            // An infeasible iterate carries the least-violation motion, so
            // the dampers can still be updated: the set may be feasible at
            // the fixed point. Other failures stop the iteration.
            let usable = inner.status.is_optimal() || inner.status == SolveStatus::Infeasible;
            if !usable || done || iterations >= ds.max_iterations {
                let status = if done {
                    DragStatus::Converged
                } else {
                    DragStatus::NotConverged
                };
                let drag = DragOutcome {
                    status,
                    iterations,
                    residual,
                    damping_surge_n_s_m: bx,
                    damping_heave_n_s_m: bz,
                };
                break (inner, drag);
            }
            let r = [got[0] - amp[0], got[1] - amp[1]];
            if settings.drag_acceleration {
                match last {
                    Some((x0, r0, res0)) if residual < res0 => {
                        let sv = [amp[0] - x0[0], amp[1] - x0[1]];
                        let y = [r[0] - r0[0], r[1] - r0[1]];
                        let hy = [
                            h[0][0] * y[0] + h[0][1] * y[1],
                            h[1][0] * y[0] + h[1][1] * y[1],
                        ];
                        let sh = [
                            sv[0] * h[0][0] + sv[1] * h[1][0],
                            sv[0] * h[0][1] + sv[1] * h[1][1],
                        ];
                        let den = sh[0] * y[0] + sh[1] * y[1];
                        if den.abs() > 1e-300 && den.is_finite() {
                            for i in 0..2 {
                                for j in 0..2 {
                                    h[i][j] += (sv[i] - hy[i]) * sh[j] / den;
                                }
                            }
                        } else {
                            h = relaxed;
                        }
                    }
                    Some(_) => h = relaxed,
                    None => {}
                }
            }
            last = Some((amp, r, residual));
            let step = [
                -(h[0][0] * r[0] + h[0][1] * r[1]),
                -(h[1][0] * r[0] + h[1][1] * r[1]),
            ];
            let next = [amp[0] + step[0], amp[1] + step[1]];
            if next.iter().all(|v| v.is_finite() && *v > 0.0) {
                amp = next;
            } else {
                // Safeguard: the paper's relaxed step (always positive).
                h = relaxed;
                for i in 0..2 {
                    amp[i] = (0.5 * (amp[i] + got[i])).max(1e-300);
                }
            }
        }
    };
    let mut status = inner.status.clone();
    if status.is_optimal() && drag.status == DragStatus::NotConverged {
        status = SolveStatus::DragNotConverged;
    }
    let (b_pto, k_pto) = if inner.dl_dot.norm() > 0.0 {
        let z_pto = -inner.force / inner.dl_dot;
        (z_pto.re, -hydro.omega_rad_s * z_pto.im)
    } else {
        (0.0, 0.0)
    };
    let scale_b = 1e-9 * (b_pto.abs() + k_pto.abs() / hydro.omega_rad_s);
    ReactiveOptimum {
        omega_rad_s: hydro.omega_rad_s,
        tether_length_m,
        status,
        force_n: inner.force,
        power_w: inner.power_w,
        velocity: inner.velocity,
        tether_velocity_m_s: inner.dl_dot,
        pto_damping_n_s_m: b_pto,
        pto_stiffness_n_m: k_pto,
        reactive: k_pto < -scale_b * hydro.omega_rad_s || b_pto < -scale_b,
        active: active_names(&inner.limits),
        limits: inner.limits,
        drag,
        socp_iterations: inner.iterations,
    }
}
