//! Mean absorbed power and motion statistics of one design in a discretised
//! sea, with the viscous drag linearised stochastically.
//!
//! Linear superposition: component i is a regular wave of amplitude a_i at
//! omega_i, solved with the regular-wave impedance of SPEC section 3
//! (exp(+j omega t)); the mean absorbed power is the sum of the component
//! powers 1/2 B |dL_dot_i|^2 and every variance is sum_i 1/2 |X_i|^2.
//!
//! Stochastic drag linearisation (Borgman): for a Gaussian velocity of
//! standard deviation sigma_v, E[F v] is matched by b = sqrt(8/pi) * 1/2 rho
//! C_D S sigma_v, per translational DOF (surge, heave; none in pitch), with
//! sigma_v^2 = sum_i 1/2 |u_i|^2. All components share the same (b_x, b_z),
//! found by a fixed point on (sigma_x, sigma_z) over the whole spectrum:
//! starting from [`SeaDragSettings::initial_velocity_m_s`], one under-relaxed
//! step sigma <- (sigma + sigma'(sigma)) / 2, then per-DOF secant steps on
//! sigma'(sigma) - sigma = 0 (falling back to the under-relaxed step when a
//! secant step is not finite or leaves [sigma / 10, 10 sigma]). It stops when
//! |sigma' - sigma| <= rel_tol * max(sigma, sigma') for both DOF; at the
//! iteration cap the status is [`DragStatus::NotConverged`], never an error.
//!
//! For a single component the stochastic damper is sqrt(8/pi) / sqrt(2) =
//! 2/sqrt(pi) = 1.128 times the regular-wave "amplitude" damper of the same
//! velocity amplitude (and 1.329 times the Lorentz one, 8/(3 pi)): a Gaussian
//! narrow-band velocity has Rayleigh-distributed amplitudes, whose large
//! cycles dissipate more than a sinusoid of the same variance.
//!
//! Significant values are 4 sigma (the significant height convention,
//! Hs = 4 sqrt(m0): a crest-to-trough measure).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::spectrum::DiscreteSea;
use crate::buoy::Buoy;
use crate::drag::{DragOutcome, DragStatus};
use crate::error::{positive, ModelError};
use crate::hydro::HydroCoefficients;
use crate::power::{DepthFactor, PowerSplit, WaveEnergyFlux};
use crate::response::{LinearSystem, PtoSettings};
use crate::Complex;

/// The stochastic linearisation factor sqrt(8 / pi).
pub const STOCHASTIC_DRAG_FACTOR: f64 = 1.595_769_121_605_730_7;

/// How drag is linearised in a sea state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeaDragModel {
    /// b = sqrt(8/pi) 1/2 rho C_D S sigma_v (default).
    #[default]
    Stochastic,
    /// No viscous drag.
    Off,
}

/// Settings of the spectral drag fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeaDragSettings {
    /// Linearisation. Default stochastic.
    pub model: SeaDragModel,
    /// Relative tolerance on sigma_v (surge and heave). Default 1e-8.
    pub rel_tol: f64,
    /// Iteration cap (spectrum solves). Default 200.
    pub max_iterations: usize,
    /// Starting RMS velocity for both DOF, m/s. Default 0.5.
    pub initial_velocity_m_s: f64,
}

impl Default for SeaDragSettings {
    fn default() -> Self {
        Self {
            model: SeaDragModel::Stochastic,
            rel_tol: 1e-8,
            max_iterations: 200,
            initial_velocity_m_s: 0.5,
        }
    }
}

impl SeaDragSettings {
    /// Default settings with the given model.
    pub fn with_model(model: SeaDragModel) -> Self {
        Self {
            model,
            ..Self::default()
        }
    }

    /// Checks the tolerance in (0, 0.1), the cap >= 1 and the start > 0.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.rel_tol > 0.0 && self.rel_tol < 0.1) {
            return Err(ModelError::InvalidInput {
                field: "drag.rel_tol",
                value: self.rel_tol,
                rule: "must be in (0, 0.1)".into(),
            });
        }
        if self.max_iterations == 0 {
            return Err(ModelError::InvalidInput {
                field: "drag.max_iterations",
                value: 0.0,
                rule: "must be >= 1".into(),
            });
        }
        positive("drag.initial_velocity_m_s", self.initial_velocity_m_s)?;
        Ok(())
    }
}

/// The response statistics of one design in one sea.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeaResponse {
    /// Mean absorbed power sum_i 1/2 B |dL_dot_i|^2, W.
    pub mean_power_w: f64,
    /// Its heave / pitch / cross split (each summed over components), W.
    pub power: PowerSplit,
    /// Incident power per metre of crest J = sum_i rho g c_g,i a_i^2 / 2, W/m.
    pub incident_power_w_m: f64,
    /// Capture width ratio P / (J 2 r).
    pub rcw: f64,
    /// 4 sigma of the surge displacement, m.
    pub surge_significant_m: f64,
    /// 4 sigma of the heave displacement, m.
    pub heave_significant_m: f64,
    /// 4 sigma of the pitch angle, rad.
    pub pitch_significant_rad: f64,
    /// 4 sigma of the tether extension dL (stroke), m.
    pub stroke_significant_m: f64,
    /// 4 sigma of the PTO force K dL + B dL_dot, N.
    pub pto_force_significant_n: f64,
    /// RMS surge velocity sigma_x, m/s.
    pub surge_rms_velocity_m_s: f64,
    /// RMS heave velocity sigma_z, m/s.
    pub heave_rms_velocity_m_s: f64,
    /// The drag fixed point: status, iterations, residual and the shared
    /// dampers b_x, b_z (N s/m).
    pub drag: DragOutcome,
    /// Mean power of each component, W (grid order).
    pub component_power_w: Vec<f64>,
}

/// One design in one sea: the per-component linear systems, assembled once.
#[derive(Debug, Clone)]
pub struct SeaSystem {
    pub(super) systems: Vec<LinearSystem>,
    pub(super) amplitudes_m: Vec<f64>,
    wavenumbers_rad_m: Vec<f64>,
    pub(super) pto: PtoSettings,
    pub(super) lever_m: f64,
    radius_m: f64,
}

/// The velocities at the converged shared dampers.
#[derive(Debug, Clone)]
pub struct SeaSolution {
    /// Velocity phasor of each component (surge, heave, pitch).
    pub velocities: Vec<Vector3<Complex>>,
    /// The drag fixed point outcome.
    pub drag: DragOutcome,
    /// (sigma_x, sigma_z) at the returned velocities, m/s.
    pub rms_velocity_m_s: [f64; 2],
}

impl SeaSystem {
    /// Assembles the systems of `buoy` with `pto` for the components of
    /// `sea`; `hydro[i]` must be at the frequency of component i (to 1e-12
    /// relative).
    pub fn new(
        buoy: &Buoy,
        hydro: &[HydroCoefficients],
        sea: &DiscreteSea,
        pto: &PtoSettings,
    ) -> Result<Self, ModelError> {
        pto.validate(buoy)?;
        sea.check_hydro(hydro)?;
        Ok(Self::assemble(buoy, hydro, sea, pto))
    }

    /// [`SeaSystem::new`] without the checks (inputs known valid).
    pub fn assemble(
        buoy: &Buoy,
        hydro: &[HydroCoefficients],
        sea: &DiscreteSea,
        pto: &PtoSettings,
    ) -> Self {
        Self {
            systems: hydro
                .iter()
                .zip(&sea.components)
                .map(|(h, c)| LinearSystem::new(buoy, h, pto, c.amplitude_m))
                .collect(),
            amplitudes_m: sea.components.iter().map(|c| c.amplitude_m).collect(),
            wavenumbers_rad_m: hydro.iter().map(|h| h.wavenumber_rad_m).collect(),
            pto: *pto,
            lever_m: buoy.pitch_lever_m(),
            radius_m: buoy.radius_m(),
        }
    }

    /// Velocities for fixed shared dampers; returns (sigma_x, sigma_z).
    /// `None` if a system is singular.
    fn velocities(&self, bx: f64, bz: f64, out: &mut Vec<Vector3<Complex>>) -> Option<[f64; 2]> {
        out.clear();
        let (mut vx, mut vz) = (0.0, 0.0);
        for s in &self.systems {
            let u = s.velocity(bx, bz)?;
            vx += 0.5 * u[0].norm_sqr();
            vz += 0.5 * u[1].norm_sqr();
            out.push(u);
        }
        Some([vx.sqrt(), vz.sqrt()])
    }

    /// Velocity phasors of every component (surge, heave, pitch) with the
    /// shared drag dampers held at `damping_n_s_m` = (b_x, b_z), N s/m,
    /// instead of solved for (no fixed point). `None` if a system is singular.
    /// Used to compare two quadratures of one spectrum at the same dampers.
    pub fn velocities_with_dampers(
        &self,
        damping_n_s_m: [f64; 2],
    ) -> Option<Vec<Vector3<Complex>>> {
        let mut out = Vec::with_capacity(self.systems.len());
        self.velocities(damping_n_s_m[0], damping_n_s_m[1], &mut out)?;
        Some(out)
    }

    /// Component frequencies omega_i, rad/s.
    pub fn omegas_rad_s(&self) -> Vec<f64> {
        self.systems.iter().map(|s| s.omega_rad_s).collect()
    }

    /// Solves the drag fixed point (module docs), starting from `start`
    /// (sigma_x, sigma_z) in m/s if given. `None` if a system is singular.
    pub fn solve(&self, drag: &SeaDragSettings, start: Option<[f64; 2]>) -> Option<SeaSolution> {
        let scale = match drag.model {
            SeaDragModel::Stochastic => {
                STOCHASTIC_DRAG_FACTOR * self.systems.first().map_or(0.0, |s| s.drag_scale_kg_m)
            }
            SeaDragModel::Off => 0.0,
        };
        let mut velocities = Vec::with_capacity(self.systems.len());
        if scale <= 0.0 {
            let rms = self.velocities(0.0, 0.0, &mut velocities)?;
            return Some(SeaSolution {
                velocities,
                drag: DragOutcome {
                    status: DragStatus::Off,
                    iterations: 1,
                    residual: 0.0,
                    damping_surge_n_s_m: 0.0,
                    damping_heave_n_s_m: 0.0,
                },
                rms_velocity_m_s: rms,
            });
        }
        let tiny = 1e-300;
        let init = drag.initial_velocity_m_s;
        let mut x = start
            .filter(|s| s.iter().all(|v| v.is_finite() && *v > 0.0))
            .unwrap_or([init, init]);
        let mut prev: Option<([f64; 2], [f64; 2])> = None; // (x, g = F(x) - x)
        let mut iterations = 0;
        loop {
            let got = self.velocities(scale * x[0], scale * x[1], &mut velocities)?;
            iterations += 1;
            let g = [got[0] - x[0], got[1] - x[1]];
            let residual = (0..2)
                .map(|i| g[i].abs() / x[i].max(got[i]).max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max);
            let done = residual <= drag.rel_tol || got.iter().all(|&v| v == 0.0);
            if done || iterations >= drag.max_iterations {
                return Some(SeaSolution {
                    velocities,
                    drag: DragOutcome {
                        status: if done {
                            DragStatus::Converged
                        } else {
                            DragStatus::NotConverged
                        },
                        iterations,
                        residual,
                        damping_surge_n_s_m: scale * x[0],
                        damping_heave_n_s_m: scale * x[1],
                    },
                    rms_velocity_m_s: got,
                });
            }
            let mut next = [0.0; 2];
            for i in 0..2 {
                let relaxed = 0.5 * (x[i] + got[i]);
                let secant = prev.and_then(|(px, pg)| {
                    let dg = g[i] - pg[i];
                    let dx = x[i] - px[i];
                    if dg == 0.0 || dx == 0.0 {
                        return None;
                    }
                    let v = x[i] - g[i] * dx / dg;
                    (v.is_finite() && v > 0.1 * x[i] && v < 10.0 * x[i]).then_some(v)
                });
                next[i] = secant.unwrap_or(relaxed).max(tiny);
            }
            prev = Some((x, g));
            x = next;
        }
    }

    /// Mean absorbed power of a solution, W.
    pub fn mean_power_w(&self, solution: &SeaSolution) -> f64 {
        let j = Vector3::new(0.0, 1.0, self.lever_m).map(Complex::from);
        let b = self.pto.damping_n_s_m;
        solution
            .velocities
            .iter()
            .map(|u| 0.5 * b * j.dot(u).norm_sqr())
            .sum()
    }

    /// The full statistics of a solution.
    pub fn statistics(
        &self,
        buoy: &Buoy,
        solution: &SeaSolution,
        depth_factor: DepthFactor,
    ) -> SeaResponse {
        let j = Vector3::new(0.0, 1.0, self.lever_m).map(Complex::from);
        let (k, b, lever) = (self.pto.stiffness_n_m, self.pto.damping_n_s_m, self.lever_m);
        let mut power = PowerSplit::default();
        let mut var = [0.0f64; 5]; // surge, heave, pitch, stroke, force
        let mut component_power_w = Vec::with_capacity(self.systems.len());
        let mut incident = 0.0;
        let env = &buoy.env;
        let h = buoy.spec.water_depth.metres();
        for (i, (s, u)) in self.systems.iter().zip(&solution.velocities).enumerate() {
            let jw = Complex::new(0.0, s.omega_rad_s);
            let x = u.map(|v| v / jw);
            let dl = j.dot(&x);
            let dl_dot = j.dot(u);
            let p = 0.5 * b * dl_dot.norm_sqr();
            component_power_w.push(p);
            power.total_w += p;
            power.heave_w += 0.5 * b * u[1].norm_sqr();
            power.pitch_w += 0.5 * b * lever * lever * u[2].norm_sqr();
            power.cross_w += b * lever * (u[1] * u[2].conj()).re;
            let f = dl * k + dl_dot * b;
            for (v, z) in var.iter_mut().zip([x[0], x[1], x[2], dl, f]) {
                *v += 0.5 * z.norm_sqr();
            }
            if self.amplitudes_m[i] > 0.0 {
                incident += WaveEnergyFlux::new(
                    env.rho_kg_m3,
                    env.g_m_s2,
                    s.omega_rad_s,
                    self.wavenumbers_rad_m[i],
                    h,
                    self.amplitudes_m[i],
                    depth_factor,
                )
                .power_per_metre_w_m;
            }
        }
        let sig = |v: f64| 4.0 * v.sqrt();
        SeaResponse {
            mean_power_w: power.total_w,
            power,
            incident_power_w_m: incident,
            rcw: power.total_w / (incident * 2.0 * self.radius_m),
            surge_significant_m: sig(var[0]),
            heave_significant_m: sig(var[1]),
            pitch_significant_rad: sig(var[2]),
            stroke_significant_m: sig(var[3]),
            pto_force_significant_n: sig(var[4]),
            surge_rms_velocity_m_s: solution.rms_velocity_m_s[0],
            heave_rms_velocity_m_s: solution.rms_velocity_m_s[1],
            drag: solution.drag,
            component_power_w,
        }
    }
}

/// Solves `buoy` with `pto` in the discretised sea `sea` (`hydro[i]` at the
/// frequency of component i). Errors only for invalid input; a drag fixed
/// point that does not converge is reported in [`SeaResponse::drag`].
pub fn solve_sea_response(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
) -> Result<SeaResponse, ModelError> {
    drag.validate()?;
    let system = SeaSystem::new(buoy, hydro, sea, pto)?;
    let solution = system
        .solve(drag, None)
        .ok_or_else(|| ModelError::InvalidDesign("singular impedance matrix".into()))?;
    Ok(system.statistics(buoy, &solution, depth_factor))
}
