//! The sea: water density, gravity and water depth.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// Default sea-water density, kg/m^3 (SPEC section 1).
pub const DEFAULT_RHO_KG_M3: f64 = 1025.0;
/// Default gravitational acceleration, m/s^2 (SPEC section 1).
pub const DEFAULT_G_M_S2: f64 = 9.81;

/// Water depth: a finite depth in metres, or deep water.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WaterDepth {
    /// Finite depth h, metres (sea bed at z = -h).
    Finite(f64),
    /// Infinitely deep water.
    Infinite,
}

impl WaterDepth {
    /// The depth in metres, `f64::INFINITY` for deep water.
    pub fn metres(self) -> f64 {
        match self {
            WaterDepth::Finite(h) => h,
            WaterDepth::Infinite => f64::INFINITY,
        }
    }
}

/// Fluid constants shared by every computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Water density, kg/m^3. Default 1025.
    pub rho_kg_m3: f64,
    /// Gravitational acceleration, m/s^2. Default 9.81.
    pub g_m_s2: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            rho_kg_m3: DEFAULT_RHO_KG_M3,
            g_m_s2: DEFAULT_G_M_S2,
        }
    }
}

impl Environment {
    /// Checks that both constants are finite and positive.
    pub fn validate(&self) -> Result<(), ModelError> {
        use crate::error::{ranges, within};
        let (lo, hi) = ranges::RHO_KG_M3;
        within("rho_kg_m3", self.rho_kg_m3, lo, hi, "a physical fluid")?;
        let (lo, hi) = ranges::G_M_S2;
        within("g_m_s2", self.g_m_s2, lo, hi, "a physical gravity")?;
        Ok(())
    }
}
