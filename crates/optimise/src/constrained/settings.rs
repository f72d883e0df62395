//! Numerical settings of the constrained solves and the checks of their
//! inputs.

use serde::{Deserialize, Serialize};
use spamd_model::{Buoy, HydroCoefficients, WaveCase};

use super::error::ConstrainedError;
use super::limits::Limits;

/// Numerical settings of the constrained solves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedSettings {
    /// Number of evenly spaced tether lengths scanned for the reactive bound
    /// when L is free (default 40).
    pub tether_scan_points: usize,
    /// Golden-section iterations refining L around the best scan point
    /// (default 30).
    pub tether_refine_iterations: usize,
    /// A limit is "active" when value / limit >= 1 - active_tol (default 1e-5).
    pub active_tol: f64,
    /// Nelder-Mead iteration cap per penalty stage (default 300).
    pub passive_max_iters: u64,
    /// Penalty weights of the passive stages on the squared relative
    /// violations (default [1e1, 1e3, 1e5, 1e7]).
    pub passive_penalties: Vec<f64>,
    /// The passive penalty acts on the limits tightened by this relative
    /// margin, so its overshoot stays feasible (default 1e-6).
    pub passive_margin: f64,
    /// Number of local maxima over L of the passive scan (the best passive
    /// design at each scanned length) refined by golden section in L and
    /// then over (K, B, L); when no scanned length admits a feasible passive
    /// design, the number of best reactive scan lengths the passive search
    /// starts from instead (default 3).
    pub passive_candidates: usize,
    /// A passive design is feasible when its largest relative violation is
    /// below this (default 1e-3).
    pub feasibility_tol: f64,
    /// Skip the reactive SOCP when the unconstrained optimum
    /// f* = -v0 / (2 Re G) already meets every limit (it is then the exact
    /// constrained optimum, all duals 0). Default true; false forces a
    /// clarabel solve every time.
    pub socp_shortcut: bool,
    /// Accelerate the drag fixed point around the reactive SOCP by
    /// Broyden's method on r(U) = |u(U)| - U, starting from (and falling
    /// back to) the paper's relaxation U <- (U + |u|)/2. Same fixed point,
    /// same tolerance and cap (`WaveCase::drag`). Default true; false is the
    /// plain relaxation of SPEC section 4.
    pub drag_acceleration: bool,
}

impl Default for ConstrainedSettings {
    fn default() -> Self {
        Self {
            tether_scan_points: 40,
            tether_refine_iterations: 30,
            active_tol: 1e-5,
            passive_max_iters: 300,
            passive_penalties: vec![1e1, 1e3, 1e5, 1e7],
            passive_margin: 1e-6,
            passive_candidates: 3,
            feasibility_tol: 1e-3,
            socp_shortcut: true,
            drag_acceleration: true,
        }
    }
}

/// Checks the limits, the wave, the drag settings, the numerical settings
/// and that the coefficients are finite.
pub(crate) fn validate_inputs(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<(), ConstrainedError> {
    limits
        .validate(buoy)
        .map_err(ConstrainedError::from_limit)?;
    let bad = |field, value: f64, rule: &str| ConstrainedError::InvalidSetting {
        field,
        value,
        rule: rule.into(),
    };
    let pos = |x: f64| x.is_finite() && x > 0.0;
    if !pos(hydro.omega_rad_s) {
        return Err(bad(
            "omega_rad_s",
            hydro.omega_rad_s,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.amplitude_m) {
        return Err(bad(
            "wave_amplitude_m",
            wave.amplitude_m,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.drag.rel_tol) {
        return Err(bad(
            "drag.rel_tol",
            wave.drag.rel_tol,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.drag.initial_velocity_m_s) {
        return Err(bad(
            "drag.initial_velocity_m_s",
            wave.drag.initial_velocity_m_s,
            "must be finite and > 0",
        ));
    }
    if !(settings.active_tol.is_finite() && settings.active_tol >= 0.0) {
        return Err(bad(
            "active_tol",
            settings.active_tol,
            "must be finite and >= 0",
        ));
    }
    if !(settings.passive_margin.is_finite() && (0.0..0.5).contains(&settings.passive_margin)) {
        return Err(bad(
            "passive_margin",
            settings.passive_margin,
            "must be finite and in [0, 0.5)",
        ));
    }
    if !(settings.feasibility_tol.is_finite() && settings.feasibility_tol >= 0.0) {
        return Err(bad(
            "feasibility_tol",
            settings.feasibility_tol,
            "must be finite and >= 0",
        ));
    }
    if settings.tether_scan_points < 2 {
        return Err(bad(
            "tether_scan_points",
            settings.tether_scan_points as f64,
            "must be >= 2",
        ));
    }
    if settings.passive_penalties.is_empty() || !settings.passive_penalties.iter().all(|&p| pos(p))
    {
        return Err(bad(
            "passive_penalties",
            settings.passive_penalties.len() as f64,
            "must be a non-empty list of finite values > 0",
        ));
    }
    let values = [
        hydro.added_mass_surge_kg,
        hydro.added_mass_heave_kg,
        hydro.damping_surge_n_s_m,
        hydro.damping_heave_n_s_m,
        hydro.excitation_surge_n_m.re,
        hydro.excitation_surge_n_m.im,
        hydro.excitation_heave_n_m.re,
        hydro.excitation_heave_n_m.im,
        hydro.wavenumber_rad_m,
    ];
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(bad("hydro", *v, "coefficients must be finite"));
    }
    Ok(())
}
