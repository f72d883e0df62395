//! Time-domain verification of the frequency-domain model: Cummins'
//! equation with the exact tether geometry and quadratic drag, in regular
//! waves.
//!
//! Conventions as the crate (SPEC section 1): SI units, z up, pitch positive
//! about +y (the +x side moves down), exp(+j omega t) phasors, the incident
//! crest over the sphere centre at t = 0. The time series starts from rest at
//! t = 0 with the excitation ramped in.
//!
//! - [`kernel`]: radiation impulse-response kernel K(t) and A_inf from the
//!   multipole B(omega), A(omega), with the check that they give A, B back.
//! - [`geometry`]: exact tether geometry (P8, P11-P13) and rigid-body terms.
//! - [`mod@simulate`]: the RK4 simulator, steady-state detection, outputs and
//!   the comparison with the frequency-domain response.
//!
//! Use [`TimeDomainModel`] to sample the radiation spectrum of one sphere once
//! and simulate many designs and amplitudes with it.
//!
//! ## Measured accuracy (paper's SPAMD, its optimum at 0.48 rad/s; tests)
//!
//! - Kernel (d omega = 0.004 rad/s, cutoff 4.4 rad/s where B < 1e-10 max B,
//!   t_max = 50 s): A(omega) back to 1.2e-7 relative, B(omega) to 3e-7 of
//!   max(B11, B33) at 0.48 rad/s (7e-5 at 0.2 rad/s, where B is small).
//! - Drag off, 1 mm wave, 200 steps per period: first-harmonic phasors of
//!   surge, heave and pitch within 4.4e-5 of the frequency-domain ones,
//!   mean power within 9e-5; 3.2e-4 at 100 steps, 1.1e-5 at 400 (about
//!   second order, the trapezoid convolution).
//! - Energy balance over the final period (P_exc - P_pto - P_rad - P_drag)
//!   / P_exc: 4.4e-5 at 200 steps per period (3.3e-4 at 100, 7e-6 at 400).
//! - Drag on, 0.1 m: time-domain power 1.052 times the frequency-domain
//!   model's with the paper's amplitude linearisation (c = 1), 0.998 times
//!   the Lorentz (c = 8 / (3 pi)) one.

pub mod geometry;
pub mod kernel;
pub mod simulate;

#[cfg(test)]
mod tests;

pub use geometry::{RigidBody, TetherGeometry, TetherState};
pub use kernel::{KernelSettings, RadiationKernel, RadiationSpectrum};
pub use simulate::{
    simulate, Comparison, DragVelocity, PeriodMetrics, Simulation, SimulationSettings,
    SimulationStatus, TetherModel, TimeSample,
};

use crate::buoy::Buoy;
use crate::error::ModelError;
use crate::hydro::{HydroCoefficients, HydroSource};
use crate::response::PtoSettings;

/// The radiation spectrum of one sphere with the kernel settings: build once
/// (about N_omega multipole solves, N_omega = cutoff / d_omega), simulate many
/// cases.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDomainModel {
    /// Sampled B(omega), A(omega).
    pub spectrum: RadiationSpectrum,
    /// The settings it was built with.
    pub kernel_settings: KernelSettings,
}

impl TimeDomainModel {
    /// Samples `source` (the multipole solver of the buoy's sphere).
    pub fn new(
        source: &dyn HydroSource,
        kernel_settings: KernelSettings,
    ) -> Result<Self, ModelError> {
        Ok(Self {
            spectrum: RadiationSpectrum::sample(source, &kernel_settings)?,
            kernel_settings,
        })
    }

    /// The kernel for frequency `omega_rad_s` and `settings` (its step).
    pub fn kernel(
        &self,
        omega_rad_s: f64,
        settings: &SimulationSettings,
    ) -> Result<RadiationKernel, ModelError> {
        RadiationKernel::new(
            &self.spectrum,
            settings.step_s(omega_rad_s),
            self.kernel_settings.t_max_s,
        )
    }

    /// Builds the kernel and simulates one case (see [`simulate()`]).
    pub fn simulate(
        &self,
        buoy: &Buoy,
        pto: &PtoSettings,
        hydro: &HydroCoefficients,
        wave_amplitude_m: f64,
        settings: &SimulationSettings,
    ) -> Result<Simulation, ModelError> {
        let kernel = self.kernel(hydro.omega_rad_s, settings)?;
        simulate(buoy, pto, hydro, &kernel, wave_amplitude_m, settings)
    }
}
