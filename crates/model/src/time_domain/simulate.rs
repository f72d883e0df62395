//! Fixed-step 3-DOF simulation in a regular wave.
//!
//! Equation of motion (q = (x, z, theta) from rest, see [`super::geometry`]):
//!
//! (M(theta) + A_inf) qdd = F_exc(t) - int_0^t K(t - tau) qd(tau) d tau
//!                          + F_drag + F_net + F_tether + F_rigid,
//!
//! - F_exc = ramp(t) Re{X A_w e^{j omega t}} (surge, heave), the ramp a
//!   half cosine from 0 to 1 over `ramp_periods`;
//! - radiation memory by the trapezoid rule over the step history (see
//!   [`super::kernel`]); at an RK4 stage the last interval uses the stage
//!   velocity, so the convolution is implicit in the newest point;
//! - F_drag = -1/2 rho C_D pi r^2 |v| v per translational DOF, on the body
//!   velocity as the paper's P14 (no current; the paper neglects the wave
//!   particle velocity), or optionally on the velocity relative to the
//!   undisturbed wave particle velocity at the rest centre;
//! - F_net = (0, F_pre, 0): buoyancy minus weight (constant, fully submerged);
//! - F_tether: tension T = F_pre + K_pto dL + B_pto dL_dot along the exact
//!   tether direction at the exact attachment point (P8, P11-P13); a tether
//!   cannot push, so T < 0 is applied as 0 and flagged as slack;
//! - F_rigid: gravity moment m2 g X2(theta) and centripetal terms; M(theta)
//!   uses the rotated offset-mass position (exact rigid-body dynamics, which
//!   reduce to P4 at theta = 0).
//!
//! [`TetherModel::Linear`] replaces the tether, gravity and rigid-body terms
//! by the frequency-domain model's linearisation (-K q - B_pto J^T J qd, the
//! constant P4 mass matrix): with drag off it is the frequency-domain model
//! itself, so it isolates integrator and kernel errors.
//!
//! Integrator: classical RK4 (order 4 for the ODE part; the trapezoid
//! convolution makes the scheme second order in dt overall, with a very small
//! constant because the kernel is smooth and band-limited). Steady state:
//! after the ramp, the period-to-period relative change of mean PTO power and
//! of every half peak-to-peak amplitude falls below `steady_tol`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::geometry::{RigidBody, TetherGeometry};
use super::kernel::RadiationKernel;
use crate::buoy::Buoy;
use crate::error::{positive, ModelError};
use crate::hydro::HydroCoefficients;
use crate::response::{PtoSettings, Response};
use crate::Complex;

/// Which velocity the quadratic drag acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DragVelocity {
    /// No drag.
    Off,
    /// Body velocity (the paper's P14).
    #[default]
    Body,
    /// Body velocity minus the undisturbed wave particle velocity at the rest centre.
    Relative,
}

/// Tether, gravity and rigid-body model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TetherModel {
    /// Exact geometry (P8, P11-P13), rotated offset mass, centripetal terms.
    #[default]
    Exact,
    /// The frequency-domain linearisation (SPEC section 3 stiffness matrix).
    Linear,
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimulationSettings {
    /// Steps per wave period (dt = T / this), default 200.
    pub steps_per_period: usize,
    /// Length of the half-cosine excitation ramp, periods (default 5).
    pub ramp_periods: f64,
    /// Fewest periods simulated (default 10).
    pub min_periods: usize,
    /// Most periods simulated before giving up as not steady (default 150).
    pub max_periods: usize,
    /// Steady when the period-to-period relative change of mean power and
    /// amplitudes is below this (default 1e-6).
    pub steady_tol: f64,
    /// Drag model.
    pub drag: DragVelocity,
    /// Tether model.
    pub tether: TetherModel,
    /// Record every n-th step in the time series (0 = no time series).
    pub record_every: usize,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            steps_per_period: 200,
            ramp_periods: 5.0,
            min_periods: 10,
            max_periods: 150,
            steady_tol: 1e-6,
            drag: DragVelocity::Body,
            tether: TetherModel::Exact,
            record_every: 0,
        }
    }
}

impl SimulationSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |field: &'static str, value: f64, rule: &str| ModelError::InvalidInput {
            field,
            value,
            rule: rule.into(),
        };
        if self.steps_per_period < 8 {
            return Err(bad(
                "steps_per_period",
                self.steps_per_period as f64,
                "must be >= 8",
            ));
        }
        if !(self.ramp_periods.is_finite() && self.ramp_periods >= 0.0) {
            return Err(bad(
                "ramp_periods",
                self.ramp_periods,
                "must be finite and >= 0",
            ));
        }
        if self.max_periods < self.min_periods.max(2) || self.max_periods > 100_000 {
            return Err(bad(
                "max_periods",
                self.max_periods as f64,
                "must be >= max(min_periods, 2) and <= 100000",
            ));
        }
        positive("steady_tol", self.steady_tol)?;
        Ok(())
    }

    /// The time step for wave frequency `omega_rad_s`, s.
    pub fn step_s(&self, omega_rad_s: f64) -> f64 {
        2.0 * std::f64::consts::PI / omega_rad_s / self.steps_per_period as f64
    }
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SimulationStatus {
    /// Steady state reached, tether taut throughout the final period.
    Steady,
    /// `max_periods` reached before the steady-state test passed.
    NotSteady,
    /// The tether went slack (T <= 0) in the final period.
    Slack,
    /// The state became non-finite or left the water column.
    Diverged,
}

/// Steady-state metrics of one wave period (samples at the step grid).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeriodMetrics {
    /// Mean PTO power, mean of B_pto dL_dot^2, W.
    pub power_w: f64,
    /// Mean power of the excitation force, mean of F_exc . qd, W.
    pub excitation_power_w: f64,
    /// Mean power lost to radiation (memory term . qd), W.
    pub radiation_power_w: f64,
    /// Mean power lost to drag, W.
    pub drag_power_w: f64,
    /// Half peak-to-peak of (surge m, heave m, pitch rad, tether extension m).
    pub amplitudes: [f64; 4],
    /// Mean of (surge m, heave m, pitch rad, tether extension m).
    pub means: [f64; 4],
    /// Smallest tension as computed (before clipping at 0), N.
    pub tension_min_n: f64,
    /// Largest tension, N.
    pub tension_max_n: f64,
    /// Highest heave displacement, m: above the submergence d the sphere
    /// breaks the surface and the linear hydrodynamics no longer hold.
    pub heave_max_m: f64,
}

/// One recorded sample of the time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeSample {
    /// Time, s.
    pub t_s: f64,
    /// Surge, m.
    pub x_m: f64,
    /// Heave, m.
    pub z_m: f64,
    /// Pitch, rad.
    pub theta_rad: f64,
    /// Tether extension, m.
    pub extension_m: f64,
    /// Tension (before clipping), N.
    pub tension_n: f64,
    /// Instantaneous PTO power B_pto dL_dot^2, W.
    pub power_w: f64,
}

/// The result of one simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// How it ended.
    pub status: SimulationStatus,
    /// Steps taken.
    pub steps: usize,
    /// Periods simulated.
    pub periods: usize,
    /// Step, s.
    pub dt_s: f64,
    /// Metrics of the final period.
    pub last: PeriodMetrics,
    /// Largest period-to-period relative change at the end.
    pub steady_change: f64,
    /// First-harmonic displacement phasors over the final period (surge m,
    /// heave m, pitch rad), exp(+j omega t).
    pub displacement: [Complex; 3],
    /// First-harmonic phasor of the tether extension, m.
    pub extension: Complex,
    /// Smallest tension over the whole run after the ramp, N.
    pub tension_min_run_n: f64,
    /// Energy balance residual of the final period:
    /// (P_exc - P_pto - P_rad - P_drag) / P_exc.
    pub energy_residual: f64,
    /// Recorded samples (empty unless `record_every` > 0).
    pub series: Vec<TimeSample>,
}

/// Time- versus frequency-domain comparison of one case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// P_td / P_fd.
    pub power_ratio: f64,
    /// Amplitude ratios td / fd of (surge, heave, pitch, stroke): half
    /// peak-to-peak in the time domain, phasor modulus in the frequency domain.
    pub amplitude_ratios: [f64; 4],
    /// |X_td - X_fd| / |X_fd| for the first-harmonic phasors (surge, heave, pitch).
    pub phasor_rel_errors: [f64; 3],
    /// arg(X_td / X_fd), rad (surge, heave, pitch).
    pub phase_errors_rad: [f64; 3],
}

impl Simulation {
    /// Compares with the frequency-domain `response` of the same design and wave.
    pub fn compare(&self, response: &Response) -> Comparison {
        let fd = [
            response.displacement[0],
            response.displacement[1],
            response.displacement[2],
            response.tether_extension_m,
        ];
        let mut amplitude_ratios = [0.0; 4];
        for i in 0..4 {
            amplitude_ratios[i] = self.last.amplitudes[i] / fd[i].norm();
        }
        let mut phasor_rel_errors = [0.0; 3];
        let mut phase_errors_rad = [0.0; 3];
        for i in 0..3 {
            phasor_rel_errors[i] = (self.displacement[i] - fd[i]).norm() / fd[i].norm();
            phase_errors_rad[i] = (self.displacement[i] / fd[i]).arg();
        }
        Comparison {
            power_ratio: self.last.power_w / response.power.total_w,
            amplitude_ratios,
            phasor_rel_errors,
            phase_errors_rad,
        }
    }
}

/// Forces that do not depend on the memory term, and diagnostics.
struct Eval {
    accel: Vector3<f64>,
    tension_n: f64,
    extension_m: f64,
    extension_rate_m_s: f64,
    exc: [f64; 2],
    drag: [f64; 2],
}

struct Model<'a> {
    buoy: &'a Buoy,
    pto: PtoSettings,
    rigid: RigidBody,
    tether: TetherGeometry,
    settings: SimulationSettings,
    a_inf: [f64; 2],
    excitation: [Complex; 2],
    omega: f64,
    ramp_s: f64,
    drag_scale: f64,
    particle: [f64; 2],
    k_lin: Matrix3<f64>,
    jac: Vector3<f64>,
    mass_const_inv: Matrix3<f64>,
}

impl Model<'_> {
    fn ramp(&self, t: f64) -> f64 {
        if t >= self.ramp_s {
            1.0
        } else {
            0.5 * (1.0 - (std::f64::consts::PI * t / self.ramp_s).cos())
        }
    }

    fn eval(&self, t: f64, q: &Vector3<f64>, v: &Vector3<f64>, memory: [f64; 2]) -> Eval {
        let ramp = self.ramp(t);
        let phase = Complex::from_polar(1.0, self.omega * t);
        let exc = [
            ramp * (self.excitation[0] * phase).re,
            ramp * (self.excitation[1] * phase).re,
        ];
        let rel = match self.settings.drag {
            DragVelocity::Off => [0.0, 0.0],
            DragVelocity::Body => [v[0], v[1]],
            DragVelocity::Relative => {
                let (s, c) = (self.omega * t).sin_cos();
                [
                    v[0] - ramp * self.particle[0] * c,
                    v[1] + ramp * self.particle[1] * s,
                ]
            }
        };
        let drag = [
            -self.drag_scale * rel[0].abs() * rel[0],
            -self.drag_scale * rel[1].abs() * rel[1],
        ];
        let mut force = Vector3::new(
            exc[0] + drag[0] - memory[0],
            exc[1] + drag[1] - memory[1],
            0.0,
        );
        let f_pre = self.buoy.pretension_n;
        let (tension, ext, rate, accel);
        match self.settings.tether {
            TetherModel::Exact => {
                let st = self.tether.state(q, v);
                ext = st.extension_m;
                rate = st.extension_rate_m_s;
                tension = f_pre + self.pto.stiffness_n_m * ext + self.pto.damping_n_s_m * rate;
                force += self.tether.generalised_force(&st, tension.max(0.0));
                force[1] += f_pre;
                force += self.rigid.inertial_and_gravity_force(q[2], v[2]);
                let mut m = self.rigid.mass_matrix(q[2]);
                m[(0, 0)] += self.a_inf[0];
                m[(1, 1)] += self.a_inf[1];
                accel = m
                    .lu()
                    .solve(&force)
                    .unwrap_or(Vector3::from_element(f64::NAN));
            }
            TetherModel::Linear => {
                ext = self.jac.dot(q);
                rate = self.jac.dot(v);
                tension = f_pre + self.pto.stiffness_n_m * ext + self.pto.damping_n_s_m * rate;
                force -= self.k_lin * q + self.jac * (self.pto.damping_n_s_m * rate);
                accel = self.mass_const_inv * force;
            }
        }
        Eval {
            accel,
            tension_n: tension,
            extension_m: ext,
            extension_rate_m_s: rate,
            exc,
            drag,
        }
    }
}

/// Convolution history: velocities (surge, heave) at the accepted steps.
struct History<'a> {
    kernel: &'a RadiationKernel,
    vel: Vec<[f64; 2]>,
}

impl History<'_> {
    /// int_0^{t_n + off dt/2} K(t - tau) v(tau) d tau with every point but the
    /// newest from the history; the newest (the stage velocity `v_s` at the
    /// stage time) enters with weight (h/2) K(0), h = off dt / 2.
    fn memory(&self, n: usize, off: usize, v_s: [f64; 2]) -> [f64; 2] {
        let k = &self.kernel.half_step_samples;
        let dt = self.kernel.dt_s;
        let mut sum = [0.0; 2];
        if n > 0 {
            let reach = (k.len() - 1 - off) / 2; // largest n - j with a kernel sample
            let j_min = n.saturating_sub(reach);
            // Full weights over j_min..=n, newest first (kernel lag 0, 1, ... steps).
            for (kk, vj) in k[off..]
                .iter()
                .step_by(2)
                .zip(self.vel[j_min..=n].iter().rev())
            {
                sum[0] += kk[0] * vj[0];
                sum[1] += kk[1] * vj[1];
            }
            // Trapezoid end corrections: half weight at j = n and at j = 0.
            let kn = k[off];
            let vn = self.vel[n];
            sum[0] -= 0.5 * kn[0] * vn[0];
            sum[1] -= 0.5 * kn[1] * vn[1];
            if j_min == 0 {
                let k0 = k[2 * n + off];
                let v0 = self.vel[0];
                sum[0] -= 0.5 * k0[0] * v0[0];
                sum[1] -= 0.5 * k0[1] * v0[1];
            }
            sum[0] *= dt;
            sum[1] *= dt;
        }
        if off > 0 {
            let h = 0.5 * off as f64 * dt;
            let vn = self.vel[n];
            let kh = k.get(off).copied().unwrap_or([0.0; 2]);
            for i in 0..2 {
                sum[i] += 0.5 * h * (kh[i] * vn[i] + k[0][i] * v_s[i]);
            }
        }
        sum
    }
}

/// Wave particle velocity amplitudes (horizontal, vertical) per unit wave
/// amplitude at depth f below the surface: u = omega A G_c cos(omega t),
/// w = -omega A G_s sin(omega t).
fn particle_amplitudes(omega: f64, k: f64, f: f64, h: f64) -> [f64; 2] {
    if h.is_finite() {
        let e = (-2.0 * k * h).exp();
        let a = (-k * f).exp();
        let b = (-k * (2.0 * h - f)).exp();
        [omega * (a + b) / (1.0 - e), omega * (a - b) / (1.0 - e)]
    } else {
        let a = (-k * f).exp();
        [omega * a, omega * a]
    }
}

/// Simulates `buoy` with `pto` in a regular wave of amplitude
/// `wave_amplitude_m` at the frequency of `hydro` (whose excitation is used),
/// with the radiation `kernel` (built for this frequency's step,
/// [`SimulationSettings::step_s`]).
pub fn simulate(
    buoy: &Buoy,
    pto: &PtoSettings,
    hydro: &HydroCoefficients,
    kernel: &RadiationKernel,
    wave_amplitude_m: f64,
    settings: &SimulationSettings,
) -> Result<Simulation, ModelError> {
    settings.validate()?;
    pto.validate(buoy)?;
    positive("wave_amplitude_m", wave_amplitude_m)?;
    let omega = positive("omega_rad_s", hydro.omega_rad_s)?;
    let dt = settings.step_s(omega);
    if ((kernel.dt_s - dt) / dt).abs() > 1e-9 {
        return Err(ModelError::InvalidInput {
            field: "kernel_dt_s",
            value: kernel.dt_s,
            rule: format!("must equal the simulation step {dt} s (T / steps_per_period)"),
        });
    }
    let r = buoy.radius_m();
    let drag_scale = match settings.drag {
        DragVelocity::Off => 0.0,
        _ => 0.5 * buoy.env.rho_kg_m3 * buoy.spec.drag_coefficient * std::f64::consts::PI * r * r,
    };
    let mut mass_const = buoy.mass_matrix();
    mass_const[(0, 0)] += kernel.added_mass_inf_kg[0];
    mass_const[(1, 1)] += kernel.added_mass_inf_kg[1];
    let mass_const_inv = mass_const
        .try_inverse()
        .ok_or_else(|| ModelError::InvalidDesign("singular mass matrix".into()))?;
    let f_centre = buoy.spec.centre_depth_m();
    let model = Model {
        buoy,
        pto: *pto,
        rigid: RigidBody::new(buoy),
        tether: TetherGeometry::new(buoy, pto.tether_length_m),
        settings: *settings,
        a_inf: kernel.added_mass_inf_kg,
        excitation: [
            hydro.excitation_surge_n_m * wave_amplitude_m,
            hydro.excitation_heave_n_m * wave_amplitude_m,
        ],
        omega,
        ramp_s: settings.ramp_periods * 2.0 * std::f64::consts::PI / omega,
        drag_scale,
        particle: {
            let p = particle_amplitudes(
                omega,
                hydro.wavenumber_rad_m,
                f_centre,
                buoy.spec.water_depth.metres(),
            );
            [p[0] * wave_amplitude_m, p[1] * wave_amplitude_m]
        },
        k_lin: buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m),
        jac: buoy.pto_jacobian().transpose(),
        mass_const_inv,
    };
    let n_per = settings.steps_per_period;
    let ramp_periods = settings.ramp_periods.ceil() as usize;
    let mut hist = History {
        kernel,
        vel: Vec::with_capacity(n_per * 32),
    };
    hist.vel.push([0.0, 0.0]);
    let mut q = Vector3::zeros();
    let mut v = Vector3::zeros();
    // Per-period buffers of the samples at t_{k}, k in the period.
    let mut buf: Vec<[f64; 10]> = Vec::with_capacity(n_per);
    let mut prev: Option<PeriodMetrics> = None;
    let mut last: Option<PeriodMetrics> = None;
    let mut last_buf: Vec<[f64; 10]> = Vec::new();
    let mut steady_change = f64::INFINITY;
    let mut tension_min_run = f64::INFINITY;
    let mut series = Vec::new();
    let mut status = SimulationStatus::NotSteady;
    let mut steps = 0usize;
    let mut periods = 0usize;
    'run: for n in 0..settings.max_periods * n_per {
        let t = n as f64 * dt;
        let y0 = v;
        let v0 = [v[0], v[1]];
        let m1 = hist.memory(n, 0, v0);
        let k1 = model.eval(t, &q, &v, m1);
        let (q2, v2) = (q + y0 * (0.5 * dt), v + k1.accel * (0.5 * dt));
        let k2 = model.eval(t + 0.5 * dt, &q2, &v2, hist.memory(n, 1, [v2[0], v2[1]]));
        let (q3, v3) = (q + v2 * (0.5 * dt), v + k2.accel * (0.5 * dt));
        let k3 = model.eval(t + 0.5 * dt, &q3, &v3, hist.memory(n, 1, [v3[0], v3[1]]));
        let (q4, v4) = (q + v3 * dt, v + k3.accel * dt);
        let k4 = model.eval(t + dt, &q4, &v4, hist.memory(n, 2, [v4[0], v4[1]]));
        q += (y0 + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
        v += (k1.accel + k2.accel * 2.0 + k3.accel * 2.0 + k4.accel) * (dt / 6.0);
        steps += 1;
        hist.vel.push([v[0], v[1]]);
        let t1 = t + dt;
        if !(q.iter().chain(v.iter()).all(|x| x.is_finite()))
            || q[0].abs().max(q[1].abs()) > 1e3
            || q[2].abs() > 1e2
        {
            status = SimulationStatus::Diverged;
            break 'run;
        }
        // Diagnostics at the new grid point with its own velocity.
        let mem = hist.memory(n + 1, 0, [v[0], v[1]]);
        let e = model.eval(t1, &q, &v, mem);
        let p_pto = pto.damping_n_s_m * e.extension_rate_m_s * e.extension_rate_m_s;
        let p_exc = e.exc[0] * v[0] + e.exc[1] * v[1];
        let p_rad = mem[0] * v[0] + mem[1] * v[1];
        let p_drag = -(e.drag[0] * v[0] + e.drag[1] * v[1]);
        buf.push([
            q[0],
            q[1],
            q[2],
            e.extension_m,
            e.tension_n,
            p_pto,
            p_exc,
            p_rad,
            p_drag,
            t1,
        ]);
        if settings.record_every > 0 && (n + 1) % settings.record_every == 0 {
            series.push(TimeSample {
                t_s: t1,
                x_m: q[0],
                z_m: q[1],
                theta_rad: q[2],
                extension_m: e.extension_m,
                tension_n: e.tension_n,
                power_w: p_pto,
            });
        }
        if (n + 1) % n_per == 0 {
            periods += 1;
            let m = metrics(&buf);
            if periods > ramp_periods {
                tension_min_run = tension_min_run.min(m.tension_min_n);
            }
            if let Some(p) = prev {
                steady_change = change(&p, &m);
            }
            prev = Some(m);
            last = Some(m);
            last_buf = std::mem::take(&mut buf);
            buf.reserve(n_per);
            if periods > ramp_periods + 1
                && periods >= settings.min_periods
                && steady_change < settings.steady_tol
            {
                status = SimulationStatus::Steady;
                break 'run;
            }
        }
    }
    let last = match last {
        Some(m) => m,
        None => metrics(&buf),
    };
    if last_buf.is_empty() {
        last_buf = buf;
    }
    if status != SimulationStatus::Diverged && last.tension_min_n <= 0.0 {
        status = SimulationStatus::Slack;
    }
    let mut displacement = [Complex::new(0.0, 0.0); 3];
    let mut extension = Complex::new(0.0, 0.0);
    let nb = last_buf.len().max(1) as f64;
    for s in &last_buf {
        let e = Complex::from_polar(2.0 / nb, -omega * s[9]);
        for i in 0..3 {
            displacement[i] += e * s[i];
        }
        extension += e * s[3];
    }
    let energy_residual =
        (last.excitation_power_w - last.power_w - last.radiation_power_w - last.drag_power_w)
            / last.excitation_power_w;
    Ok(Simulation {
        status,
        steps,
        periods,
        dt_s: dt,
        last,
        steady_change,
        displacement,
        extension,
        tension_min_run_n: tension_min_run.min(last.tension_min_n),
        energy_residual,
        series,
    })
}

fn metrics(buf: &[[f64; 10]]) -> PeriodMetrics {
    let n = buf.len().max(1) as f64;
    let mean = |i: usize| buf.iter().map(|s| s[i]).sum::<f64>() / n;
    let half_range = |i: usize| {
        let (lo, hi) = buf
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
                (l.min(s[i]), h.max(s[i]))
            });
        0.5 * (hi - lo)
    };
    PeriodMetrics {
        power_w: mean(5),
        excitation_power_w: mean(6),
        radiation_power_w: mean(7),
        drag_power_w: mean(8),
        amplitudes: [half_range(0), half_range(1), half_range(2), half_range(3)],
        means: [mean(0), mean(1), mean(2), mean(3)],
        tension_min_n: buf.iter().map(|s| s[4]).fold(f64::INFINITY, f64::min),
        tension_max_n: buf.iter().map(|s| s[4]).fold(f64::NEG_INFINITY, f64::max),
        heave_max_m: buf.iter().map(|s| s[1]).fold(f64::NEG_INFINITY, f64::max),
    }
}

fn change(a: &PeriodMetrics, b: &PeriodMetrics) -> f64 {
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(x.abs()).max(f64::MIN_POSITIVE);
    let mut c = rel(a.power_w, b.power_w);
    for i in 0..4 {
        c = c.max(rel(a.amplitudes[i], b.amplitudes[i]));
    }
    c
}
