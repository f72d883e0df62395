//! The study file as written on disk: a serde wire type. Unknown fields are
//! rejected; every section but `kind`, `name` and `frequencies` has defaults.
//! [`crate::validate`] turns it into the domain type [`crate::Study`].
//!
//! Units are in the field names; angles in files are degrees (`_deg`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The schema version this build reads.
pub const SCHEMA_VERSION: u32 = 1;

/// A study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Must equal the version this build reads (1).
    pub schema_version: u32,
    /// Short name, used in output files.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// What to compute for each case.
    pub kind: StudyKind,
    /// Fluid constants (default rho = 1025 kg/m^3, g = 9.81 m/s^2).
    #[serde(default)]
    pub environment: EnvironmentWire,
    /// Buoys, each a preset with optional overrides (default: the paper's SPAMD).
    #[serde(default = "default_buoys")]
    pub buoys: Vec<BuoyWire>,
    /// Wave frequencies, rad/s.
    pub frequencies: ValuesWire,
    /// Wave amplitude, drag and depth-factor options.
    #[serde(default)]
    pub wave: WaveWire,
    /// Hydrodynamic coefficient source.
    #[serde(default)]
    pub hydro: HydroWire,
    /// Optimiser options (sweep kinds).
    #[serde(default)]
    pub optimiser: OptimiserWire,
    /// `evaluate`: the designs to evaluate at every frequency.
    #[serde(default)]
    pub designs: Vec<PtoWire>,
    /// `tether_sweep`: tether lengths, m.
    #[serde(default)]
    pub tether_lengths_m: Option<ValuesWire>,
    /// `frequency_sweep`, `design_sweep`: also optimise each buoy's generic
    /// counterpart and report q = RCW / RCW_generic (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// `design_sweep`: parameters to vary; their Cartesian product is swept.
    #[serde(default)]
    pub parameters: Vec<ParameterWire>,
    /// Samples of the trajectory per period to record at each case (0 = none).
    #[serde(default)]
    pub trajectory_samples: usize,
    /// `sea_states`: the (Hs, T) grid, spectrum, site occurrence and rated
    /// power; `frequencies` are then the spectral components.
    #[serde(default)]
    pub sea_states: Option<crate::wire_sea::SeaStatesWire>,
    /// `design_sweep`: score grid points by `rcw` (default) or
    /// `annual_energy` (needs `sea_states` with an occurrence table).
    #[serde(default)]
    pub objective: crate::wire_sea::ObjectiveWire,
    /// `time_domain_check`: `"optimum"` checks the frequency-domain optimum
    /// (K, B, L at each frequency, at `wave.amplitude_m`) instead of `designs`.
    #[serde(default)]
    pub design: Option<DesignChoiceWire>,
    /// `time_domain_check`: wave amplitudes and simulator options.
    #[serde(default)]
    pub time_domain: Option<crate::wire_time_domain::TimeDomainWire>,
}

/// A named design choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DesignChoiceWire {
    /// The frequency-domain optimum (K, B and L) at each frequency.
    Optimum,
}

fn default_buoys() -> Vec<BuoyWire> {
    vec![BuoyWire::default()]
}

fn default_true() -> bool {
    true
}

/// The kinds of study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// Hydrodynamic coefficients of each buoy's sphere at each frequency.
    Hydro,
    /// Given designs evaluated at each frequency, for each buoy.
    Evaluate,
    /// K and B optimised at each tether length and frequency (paper 5.1).
    TetherSweep,
    /// K, B and L optimised at each frequency (paper 5.2).
    FrequencySweep,
    /// A frequency sweep for every point of a parameter grid.
    DesignSweep,
    /// K, B and L optimised per irregular sea state of an (Hs, T) grid;
    /// power matrix and annual energy (see `sea_states`).
    SeaStates,
    /// Time-domain simulation (exact tether, quadratic drag) of designs at
    /// several wave amplitudes, compared with the frequency-domain model.
    TimeDomainCheck,
}

/// A list of values, or a range.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ValuesWire {
    /// Explicit values.
    List(Vec<f64>),
    /// `count` values from `from` to `to` inclusive.
    Range(RangeWire),
}

/// An inclusive range of `count` values.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RangeWire {
    /// First value.
    pub from: f64,
    /// Last value (inclusive).
    pub to: f64,
    /// Number of values (>= 1; 1 gives `from`).
    pub count: usize,
    /// Linear (default) or geometric spacing.
    #[serde(default)]
    pub spacing: Spacing,
}

/// Spacing of a range.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal steps.
    #[default]
    Linear,
    /// Equal ratios (both ends > 0).
    Geometric,
}

/// Fluid constants.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentWire {
    /// Water density, kg/m^3.
    #[serde(default = "default_rho")]
    pub rho_kg_m3: f64,
    /// Gravity, m/s^2.
    #[serde(default = "default_g")]
    pub g_m_s2: f64,
}

fn default_rho() -> f64 {
    spamd_model::environment::DEFAULT_RHO_KG_M3
}

fn default_g() -> f64 {
    spamd_model::environment::DEFAULT_G_M_S2
}

impl Default for EnvironmentWire {
    fn default() -> Self {
        Self {
            rho_kg_m3: default_rho(),
            g_m_s2: default_g(),
        }
    }
}

/// Buoy presets.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BuoyPresetWire {
    /// The paper's Table 1 SPAMD.
    #[default]
    Spamd,
    /// The paper's generic buoy (uniform mass).
    Generic,
}

/// A buoy: a preset, with any field overridden.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BuoyWire {
    /// Label in outputs (default: the preset's name).
    #[serde(default)]
    pub name: Option<String>,
    /// Base preset (default spamd).
    #[serde(default)]
    pub preset: BuoyPresetWire,
    /// Sphere radius, m.
    #[serde(default)]
    pub radius_m: Option<f64>,
    /// Top of sphere to free surface, m.
    #[serde(default)]
    pub submergence_m: Option<f64>,
    /// Water depth, m; a number or the string "inf".
    #[serde(default)]
    pub water_depth_m: Option<DepthWire>,
    /// Weight-to-buoyancy ratio, in (0, 1).
    #[serde(default)]
    pub weight_to_buoyancy: Option<f64>,
    /// m1 / m2 (> 0); ignored for a uniform buoy.
    #[serde(default)]
    pub mass_ratio: Option<f64>,
    /// Offset-mass position.
    #[serde(default)]
    pub offset: Option<OffsetWire>,
    /// Morison drag coefficient (>= 0).
    #[serde(default)]
    pub drag_coefficient: Option<f64>,
}

/// A water depth: metres, or `"inf"` for deep water.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum DepthWire {
    /// Finite depth, m.
    Metres(f64),
    /// The string "inf".
    Infinite(String),
}

/// Offset-mass position: uniform (no offset mass), polar (radius + angle,
/// positive below the centre) or body coordinates (z up).
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum OffsetWire {
    /// Mass spread uniformly over the shell (the generic buoy).
    Uniform,
    /// Offset radius and angle (degrees, positive below the centre).
    Polar {
        /// Offset radius r_gy, m.
        radius_m: f64,
        /// Offset angle phi, degrees from +x, positive below the centre.
        angle_deg: f64,
    },
    /// Body coordinates of the offset mass, m (z up).
    Body {
        /// x2, m.
        x_m: f64,
        /// z2, m.
        z_m: f64,
    },
}

/// Drag linearisations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DragWire {
    /// The paper's (c = 1).
    #[default]
    Amplitude,
    /// Equal energy per cycle (c = 8 / (3 pi)).
    Lorentz,
    /// No drag.
    Off,
}

/// D(kh) options.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DepthFactorWire {
    /// tanh(kh)(1 + 2kh / sinh 2kh).
    #[default]
    GroupVelocity,
    /// The paper's 1 - e^{-2kh}.
    Paper,
}

/// The wave and its options.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaveWire {
    /// Wave amplitude, m (default 0.1).
    #[serde(default = "default_amplitude")]
    pub amplitude_m: f64,
    /// Drag linearisation (default amplitude).
    #[serde(default)]
    pub drag: DragWire,
    /// Drag fixed-point relative tolerance (default 1e-8).
    #[serde(default = "default_drag_tol")]
    pub drag_tol: f64,
    /// D(kh) option (default group_velocity).
    #[serde(default)]
    pub depth_factor: DepthFactorWire,
}

fn default_amplitude() -> f64 {
    0.1
}

fn default_drag_tol() -> f64 {
    1e-8
}

impl Default for WaveWire {
    fn default() -> Self {
        Self {
            amplitude_m: default_amplitude(),
            drag: DragWire::default(),
            drag_tol: default_drag_tol(),
            depth_factor: DepthFactorWire::default(),
        }
    }
}

/// Hydrodynamic coefficient sources.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum HydroSourceWire {
    /// Multipole method (default).
    #[default]
    Multipole,
    /// The bundled panel table of the paper's geometry (0.2-2 rad/s only).
    PaperPanel,
}

/// Hydrodynamics options.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HydroWire {
    /// Source (default multipole).
    #[serde(default)]
    pub source: HydroSourceWire,
    /// Multipole relative tolerance (default 1e-8).
    #[serde(default = "default_hydro_tol")]
    pub rel_tol: f64,
}

fn default_hydro_tol() -> f64 {
    1e-8
}

impl Default for HydroWire {
    fn default() -> Self {
        Self {
            source: HydroSourceWire::default(),
            rel_tol: default_hydro_tol(),
        }
    }
}

/// Optimisation methods.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MethodWire {
    /// Nelder-Mead (default).
    #[default]
    NelderMead,
    /// L-BFGS.
    Lbfgs,
}

/// Optimiser options.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OptimiserWire {
    /// Local method.
    #[serde(default)]
    pub method: MethodWire,
    /// Lower tether bound, m (default: the buoy radius).
    #[serde(default)]
    pub tether_min_m: Option<f64>,
    /// Upper tether bound, m (default: 9 radii, capped by the room under the buoy).
    #[serde(default)]
    pub tether_max_m: Option<f64>,
    /// Regime tolerance on |omega_n / omega - 1| (default 0.1).
    #[serde(default)]
    pub regime_tol: Option<f64>,
}

/// One design for `evaluate`.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PtoWire {
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
}

/// One swept parameter of a design sweep.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParameterWire {
    /// Which parameter: one of [`crate::validate::SWEEPABLE`].
    pub name: String,
    /// Its values.
    pub values: ValuesWire,
}
