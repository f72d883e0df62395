//! Everything about one design at one frequency: the forced response, the
//! power and capture width, and the modal analysis (SPEC sections 3-6).

use serde::{Deserialize, Serialize};

use crate::buoy::Buoy;
use crate::drag::DragSettings;
use crate::error::{positive, ModelError};
use crate::hydro::HydroCoefficients;
use crate::modal::{ModalAnalysis, ModalResponse};
use crate::power::{CaptureLimits, DepthFactor, WaveEnergyFlux};
use crate::response::{solve_response, PtoSettings, Response};

/// The regular wave and the options of an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveCase {
    /// Incident wave amplitude A_w, m (paper: 0.1).
    pub amplitude_m: f64,
    /// Depth factor D(kh) in the wave power (default group velocity).
    pub depth_factor: DepthFactor,
    /// Drag linearisation settings.
    pub drag: DragSettings,
}

impl Default for WaveCase {
    fn default() -> Self {
        Self {
            amplitude_m: 0.1,
            depth_factor: DepthFactor::default(),
            drag: DragSettings::default(),
        }
    }
}

impl WaveCase {
    /// The incident energy flux of this wave at the frequency of `hydro`,
    /// in the water of `buoy`.
    pub fn flux(&self, buoy: &Buoy, hydro: &HydroCoefficients) -> WaveEnergyFlux {
        WaveEnergyFlux::new(
            buoy.env.rho_kg_m3,
            buoy.env.g_m_s2,
            hydro.omega_rad_s,
            hydro.wavenumber_rad_m,
            buoy.spec.water_depth.metres(),
            self.amplitude_m,
            self.depth_factor,
        )
    }
}

/// A full evaluation of one design at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The forced response (velocities, power, drag).
    pub response: Response,
    /// Incident wave energy flux.
    pub flux: WaveEnergyFlux,
    /// Relative capture width P / (2 r J).
    pub rcw: f64,
    /// Theoretical capture-width limits as RCW.
    pub limits: CaptureLimits,
    /// Natural frequencies and mode shapes.
    pub modal: ModalAnalysis,
    /// The response in modal coordinates.
    pub modal_response: ModalResponse,
}

/// Evaluates `pto` on `buoy` at the frequency of `hydro`.
pub fn evaluate(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    pto: &PtoSettings,
    wave: &WaveCase,
) -> Result<Evaluation, ModelError> {
    positive("wave_amplitude_m", wave.amplitude_m)?;
    crate::error::within(
        "wave_amplitude_m",
        wave.amplitude_m,
        0.0,
        crate::error::ranges::MAX_WAVE_AMPLITUDE_M,
        "an ocean wave",
    )?;
    let response = solve_response(buoy, hydro, pto, wave.amplitude_m, &wave.drag)?;
    let flux = wave.flux(buoy, hydro);
    let singular = || ModelError::InvalidDesign("singular mass or mode-shape matrix".into());
    let modal = ModalAnalysis::new(buoy, hydro, pto).ok_or_else(singular)?;
    let modal_response = modal.modal_response(buoy, &response).ok_or_else(singular)?;
    Ok(Evaluation {
        rcw: flux.rcw(response.power.total_w, buoy.radius_m()),
        limits: CaptureLimits::new(buoy.radius_m(), hydro.wavenumber_rad_m),
        response,
        flux,
        modal,
        modal_response,
    })
}
