//! Linearised viscous drag (SPEC section 4).
//!
//! Morison drag per translational DOF, F = -1/2 rho C_D S |v| v with
//! S = pi r^2 and none in pitch, is replaced by a linear damper
//! b_i = c_lin * 1/2 rho C_D S U_i, where U_i is the velocity amplitude of that
//! DOF. U is found by fixed-point iteration on U = |u(b(U))| for surge and
//! heave together (see [`crate::response`]).

use serde::{Deserialize, Serialize};

/// Which linearisation of the quadratic drag to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum DragModel {
    /// The paper's: b = 1/2 rho C_D S |U| (c_lin = 1).
    #[default]
    Amplitude,
    /// Equal energy dissipated per cycle: c_lin = 8 / (3 pi).
    Lorentz,
    /// No viscous drag (C_D treated as 0).
    Off,
}

impl DragModel {
    /// The linearisation factor c_lin (0 for [`DragModel::Off`]).
    pub fn factor(self) -> f64 {
        match self {
            DragModel::Amplitude => 1.0,
            DragModel::Lorentz => 8.0 / (3.0 * std::f64::consts::PI),
            DragModel::Off => 0.0,
        }
    }

    /// Parses `amplitude`, `lorentz` or `off`.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "amplitude" => Some(DragModel::Amplitude),
            "lorentz" => Some(DragModel::Lorentz),
            "off" => Some(DragModel::Off),
            _ => None,
        }
    }
}

/// Settings of the drag fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DragSettings {
    /// Linearisation. Default [`DragModel::Amplitude`] (the paper's).
    pub model: DragModel,
    /// Relative tolerance on | |u_i| - U_i | / U_i for surge and heave.
    /// Default 1e-8 (the paper used 1 %).
    pub rel_tol: f64,
    /// Iteration cap; past it the status is [`DragStatus::NotConverged`]. Default 500.
    pub max_iterations: usize,
    /// Starting velocity amplitude for both DOF, m/s. Default 1 (the paper's).
    pub initial_velocity_m_s: f64,
}

impl Default for DragSettings {
    fn default() -> Self {
        Self {
            model: DragModel::Amplitude,
            rel_tol: 1e-8,
            max_iterations: 500,
            initial_velocity_m_s: 1.0,
        }
    }
}

impl DragSettings {
    /// Default settings with the given model.
    pub fn with_model(model: DragModel) -> Self {
        Self {
            model,
            ..Self::default()
        }
    }
}

/// How the drag fixed point ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DragStatus {
    /// Converged to the requested tolerance.
    Converged,
    /// Stopped at the iteration cap; the result is the last iterate.
    NotConverged,
    /// Drag switched off (model off or C_D = 0): one linear solve.
    Off,
}

/// Result of the drag linearisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DragOutcome {
    /// Final status.
    pub status: DragStatus,
    /// Number of linear solves performed.
    pub iterations: usize,
    /// Largest relative residual | |u_i| - U_i | / U_i at the returned point.
    pub residual: f64,
    /// Equivalent linear surge damper b_x, N s/m.
    pub damping_surge_n_s_m: f64,
    /// Equivalent linear heave damper b_z, N s/m.
    pub damping_heave_n_s_m: f64,
}
