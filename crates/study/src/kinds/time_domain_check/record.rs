//! The validated `time_domain` section and the record body of one
//! simulation against the frequency-domain model.

use serde::{Deserialize, Serialize};
use spamd_model::time_domain::{
    DragVelocity, KernelSettings, SimulationSettings, SimulationStatus, TetherModel,
};
use spamd_model::{DragModel, DragStatus};
use spamd_optimise::passive::Status;

use super::wire::DesignChoiceWire;

/// The validated `time_domain` section.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TimeDomainStudy {
    /// Wave amplitudes, m, in file order.
    pub amplitudes_m: Vec<f64>,
    /// Check the frequency-domain optimum at each frequency (instead of designs).
    pub optimum: bool,
    /// Simulator settings (drag is switched off per variant when its
    /// `wave.drag` is off).
    pub settings: SimulationSettings,
    /// Radiation kernel settings.
    pub kernel: KernelSettings,
}

/// Which design a record checks: an index into `designs` or `"optimum"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub(crate) enum DesignRef {
    /// Index into `designs`.
    Index(usize),
    /// The frequency-domain optimum.
    Named(DesignChoiceWire),
}

/// Per-DOF values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Dof {
    /// Surge.
    pub surge: f64,
    /// Heave.
    pub heave: f64,
    /// Pitch.
    pub pitch: f64,
}

/// Mean offsets of the steady time-domain motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct TdMean {
    /// Mean surge, m.
    pub surge_m: f64,
    /// Mean heave, m.
    pub heave_m: f64,
    /// Mean pitch, degrees.
    pub pitch_deg: f64,
    /// Mean tether extension, m.
    pub extension_m: f64,
}

/// The radiation kernel used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct KernelFields {
    /// Truncation time, s.
    pub t_max_s: f64,
    /// Frequency cut-off of the damping integral, rad/s.
    pub cutoff_rad_s: f64,
    /// Relative size of the kernel at its truncation.
    pub truncation_rel: f64,
    /// Infinite-frequency surge added mass, kg.
    pub added_mass_inf_surge_kg: f64,
    /// Infinite-frequency heave added mass, kg.
    pub added_mass_inf_heave_kg: f64,
}

/// One simulation against the frequency-domain model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct TimeDomainBody {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// The design checked.
    pub design: DesignRef,
    /// The amplitude the optimum was found at, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum_at_amplitude_m: Option<f64>,
    /// How that optimisation ended.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimiser_status: Option<Status>,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Wave amplitude simulated, m.
    pub wave_amplitude_m: f64,
    /// How the simulation ended (record version 1: `status`).
    pub simulation_status: SimulationStatus,
    /// Drag of the simulator.
    pub td_drag: DragVelocity,
    /// Tether model of the simulator.
    pub td_tether: TetherModel,
    /// Drag linearisation of the frequency-domain reference.
    pub fd_drag: DragModel,
    /// Its fixed-point status.
    pub fd_drag_status: DragStatus,
    /// Time-domain mean power, W.
    pub td_power_w: f64,
    /// Frequency-domain power, W.
    pub fd_power_w: f64,
    /// td / fd power.
    pub power_ratio: f64,
    /// Time-domain surge amplitude, m.
    pub td_surge_amplitude_m: f64,
    /// Frequency-domain surge amplitude, m.
    pub fd_surge_amplitude_m: f64,
    /// td / fd surge amplitude.
    pub surge_ratio: f64,
    /// Time-domain heave amplitude, m.
    pub td_heave_amplitude_m: f64,
    /// Frequency-domain heave amplitude, m.
    pub fd_heave_amplitude_m: f64,
    /// td / fd heave amplitude.
    pub heave_ratio: f64,
    /// Time-domain pitch amplitude, degrees.
    pub td_pitch_amplitude_deg: f64,
    /// Frequency-domain pitch amplitude, degrees.
    pub fd_pitch_amplitude_deg: f64,
    /// td / fd pitch amplitude.
    pub pitch_ratio: f64,
    /// Time-domain stroke amplitude, m.
    pub td_stroke_amplitude_m: f64,
    /// Frequency-domain stroke amplitude, m.
    pub fd_stroke_amplitude_m: f64,
    /// td / fd stroke amplitude.
    pub stroke_ratio: f64,
    /// Relative error of the first-harmonic phasors.
    pub phasor_rel_error: Dof,
    /// Phase error of the first harmonic, degrees.
    pub phase_error_deg: Dof,
    /// Mean offsets.
    pub td_mean: TdMean,
    /// Time-domain power over the Lorentz-linearised power (drag on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_ratio_vs_lorentz: Option<f64>,
    /// The frequency-domain response meets the study's limits (SPEC 9.8);
    /// `slack` and `emerged` are the time domain's own verdicts.
    pub fd_admissible: bool,
    /// The limits the frequency-domain response misses.
    pub fd_violated: Vec<spamd_model::LimitName>,
    /// Every limit at the frequency-domain response (SI units).
    pub fd_limit_checks: Vec<spamd_model::LimitValue>,
    /// Pretension, N.
    pub pretension_n: f64,
    /// Least tension of the last period, N.
    pub tension_min_n: f64,
    /// Largest tension of the last period, N.
    pub tension_max_n: f64,
    /// Least tension of the whole run, N.
    pub tension_min_run_n: f64,
    /// The tether went slack in the last period.
    pub slack: bool,
    /// Largest heave of the last period, m.
    pub heave_max_m: f64,
    /// The sphere's top rose above the surface.
    pub emerged: bool,
    /// Excitation power, W.
    pub excitation_power_w: f64,
    /// Radiated power, W.
    pub radiation_power_w: f64,
    /// Drag power, W.
    pub drag_power_w: f64,
    /// Energy balance residual (relative).
    pub energy_residual: f64,
    /// Time steps.
    pub steps: usize,
    /// Periods simulated.
    pub periods: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Last period-to-period relative change.
    pub steady_change: f64,
    /// The radiation kernel.
    pub kernel: KernelFields,
    /// Every n-th step `[t, x, z, theta, extension, tension, power]`, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series_t_x_z_theta_ext_tension_power: Option<Vec<[f64; 7]>>,
}
