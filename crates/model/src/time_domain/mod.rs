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
