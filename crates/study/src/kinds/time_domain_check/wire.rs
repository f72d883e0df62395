//! Wire type of the `time_domain` section of a `time_domain_check` study.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::file::PtoWire;

/// Which velocity the quadratic drag acts on in the time domain.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DragVelocityWire {
    /// Body velocity, as the paper's P14 (default).
    #[default]
    Body,
    /// Body velocity minus the undisturbed wave particle velocity at the centre.
    Relative,
}

/// Tether model of the simulator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TetherModelWire {
    /// Exact geometry (P8, P11-P13), rotated offset mass (default).
    #[default]
    Exact,
    /// The frequency-domain linearisation.
    Linear,
}

/// Time-domain options. Drag follows `wave.drag`: `off` switches it off in
/// both models; otherwise the simulator uses quadratic drag with the buoy's
/// C_D and the frequency-domain reference uses `wave.drag`'s linearisation.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainWire {
    /// Wave amplitudes to simulate, m (one case per amplitude).
    #[schemars(extend("minItems" = 1, "items" = { "type": "number", "exclusiveMinimum": 0 }))]
    pub amplitudes_m: Vec<f64>,
    /// Steps per wave period (default 200).
    #[serde(default = "default_steps")]
    #[schemars(extend("minimum" = 16, "maximum" = 10_000))]
    pub steps_per_period: usize,
    /// Excitation ramp length, periods (default 5).
    #[serde(default = "default_ramp")]
    #[schemars(extend("minimum" = 0, "maximum" = 1000))]
    pub ramp_periods: f64,
    /// Most periods before a case is reported not steady (default 150).
    #[serde(default = "default_max_periods")]
    #[schemars(extend("minimum" = 10, "maximum" = 100_000))]
    pub max_periods: usize,
    /// Steady-state tolerance on the period-to-period relative change of
    /// power and amplitudes (default 1e-6).
    #[serde(default = "default_steady_tol")]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub steady_tol: f64,
    /// Drag velocity (default body).
    #[serde(default)]
    pub drag_velocity: DragVelocityWire,
    /// Tether model (default exact).
    #[serde(default)]
    pub tether: TetherModelWire,
    /// Radiation kernel truncation time, s (default 50).
    #[serde(default = "default_t_max")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 1000))]
    pub kernel_t_max_s: f64,
    /// Record every n-th step of the time series in each record (0 = none, default).
    #[serde(default)]
    pub series_every: usize,
}

fn default_steps() -> usize {
    200
}
fn default_ramp() -> f64 {
    5.0
}
fn default_max_periods() -> usize {
    150
}
fn default_steady_tol() -> f64 {
    1e-6
}
fn default_t_max() -> f64 {
    50.0
}

/// A named design choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DesignChoiceWire {
    /// The frequency-domain optimum (K, B and L) at each frequency.
    Optimum,
}

/// The time-domain check's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainCheckWire {
    /// The designs to simulate at every frequency (or `design`).
    #[serde(default)]
    pub designs: Vec<PtoWire>,
    /// `"optimum"` checks the frequency-domain optimum (K, B, L at each
    /// frequency, at `wave.amplitude_m`) instead of `designs`.
    #[serde(default)]
    pub design: Option<DesignChoiceWire>,
    /// Wave amplitudes and simulator options.
    pub time_domain: TimeDomainWire,
}
