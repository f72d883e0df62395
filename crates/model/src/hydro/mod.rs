//! Hydrodynamic coefficients of a submerged sphere: the data type, the
//! [`HydroSource`] trait behind which every source sits, and the sources.
//!
//! Conventions: exp(+j omega t) at this public boundary (SPEC section 1);
//! excitation per unit wave amplitude, N/m, for an incident wave whose crest is
//! over the sphere centre at t = 0. For a sphere about its centre the added
//! mass and damping matrices are diag(A11, A33, 0) and diag(B11, B33, 0)
//! exactly, and the pitch excitation is zero, so only surge and heave appear.
//!
//! Sources:
//! - [`multipole`]: Linton's (1991) multipole method (docs/HYDRO.md), the default.
//! - [`table`]: a table interpolated in omega (imported or reference data).

pub mod dataset;
mod froude_krylov;
pub mod multipole;
pub mod table;
pub mod wamit;
mod wavenumber;

pub use froude_krylov::{froude_krylov_n_m, split_excitation, ExcitationSplit};
pub use wavenumber::wavenumber_rad_m;

use serde::{Deserialize, Serialize};

use crate::environment::WaterDepth;
use crate::error::{positive, ModelError};
use crate::Complex;

/// Geometry of a submerged sphere in a water column.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphereGeometry {
    /// Sphere radius a, metres.
    pub radius_m: f64,
    /// Depth of the sphere centre below the free surface f, metres.
    pub centre_depth_m: f64,
    /// Water depth h.
    pub water_depth: WaterDepth,
}

impl SphereGeometry {
    /// Checks every length is finite and positive, the sphere is fully
    /// submerged (a < f) and clear of the bed (f + a < h).
    pub fn validate(&self) -> Result<(), ModelError> {
        let (lo, hi) = crate::error::ranges::RADIUS_M;
        let a = crate::error::within(
            "radius_m",
            self.radius_m,
            lo,
            hi,
            "a sphere of centimetres to a kilometre",
        )?;
        let f = positive("centre_depth_m", self.centre_depth_m)?;
        if f <= a {
            return Err(ModelError::InvalidInput {
                field: "centre_depth_m",
                value: f,
                rule: format!(
                    "must exceed radius_m = {a} (the sphere would pierce the free surface)"
                ),
            });
        }
        if let WaterDepth::Finite(h) = self.water_depth {
            positive("water_depth_m", h)?;
            if f + a >= h {
                return Err(ModelError::InvalidInput {
                    field: "water_depth_m",
                    value: h,
                    rule: format!(
                        "must exceed centre_depth_m + radius_m = {} (the sphere would touch the sea bed)",
                        f + a
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Hydrodynamic coefficients at one wave frequency (exp(+j omega t)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HydroCoefficients {
    /// Wave frequency omega, rad/s.
    pub omega_rad_s: f64,
    /// Wavenumber k solving k tanh(k h) = omega^2 / g, rad/m.
    pub wavenumber_rad_m: f64,
    /// Surge added mass A11, kg.
    pub added_mass_surge_kg: f64,
    /// Heave added mass A33, kg.
    pub added_mass_heave_kg: f64,
    /// Surge radiation damping B11, N s/m.
    pub damping_surge_n_s_m: f64,
    /// Heave radiation damping B33, N s/m.
    pub damping_heave_n_s_m: f64,
    /// Surge excitation force per unit wave amplitude X1, N/m (complex).
    pub excitation_surge_n_m: Complex,
    /// Heave excitation force per unit wave amplitude X3, N/m (complex).
    pub excitation_heave_n_m: Complex,
}

/// Anything that yields hydrodynamic coefficients at a frequency for one
/// fixed geometry and fluid. Implementations must be deterministic.
pub trait HydroSource: Send + Sync {
    /// Coefficients at `omega_rad_s` (rad/s, > 0). Errors for a frequency the
    /// source cannot provide (out of a table's range, omega <= 0).
    fn coefficients(&self, omega_rad_s: f64) -> Result<HydroCoefficients, ModelError>;
}
