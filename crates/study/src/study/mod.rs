//! The validated study: everything checked, presets resolved, ranges
//! expanded, parameter grids multiplied out into variants.

use spamd_model::{Buoy, PtoSettings, WaveCase};

use crate::wire::{HydroSourceWire, MethodWire, StudyKind};

/// A validated study, ready to plan.
#[derive(Debug, Clone)]
pub struct Study {
    /// Study name.
    pub name: String,
    /// What each case computes.
    pub kind: StudyKind,
    /// Buoy / wave / bound combinations, in file order (design sweeps: buoy
    /// major, then the parameter grid in row-major order).
    pub variants: Vec<Variant>,
    /// Wave frequencies, rad/s, in file order.
    pub frequencies_rad_s: Vec<f64>,
    /// Coefficient source.
    pub hydro: HydroChoice,
    /// Local optimisation method.
    pub method: MethodWire,
    /// Regime tolerance on |omega_n / omega - 1|.
    pub regime_tol: f64,
    /// `evaluate`: designs.
    pub designs: Vec<PtoSettings>,
    /// `tether_sweep`: tether lengths, m.
    pub tether_lengths_m: Vec<f64>,
    /// Also optimise the generic counterpart and report q.
    pub compare_generic: bool,
    /// Trajectory samples per period to record (0 = none).
    pub trajectory_samples: usize,
    /// `sea_states`: the sea-state grid and site.
    pub sea_states: Option<crate::domain_sea::SeaStudy>,
    /// `time_domain_check`: amplitudes and simulator settings.
    pub time_domain: Option<TimeDomainStudy>,
}

/// The validated `time_domain` section of a `time_domain_check` study.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDomainStudy {
    /// Wave amplitudes, m, in file order.
    pub amplitudes_m: Vec<f64>,
    /// Check the frequency-domain optimum at each frequency (instead of `Study::designs`).
    pub optimum: bool,
    /// Simulator settings (drag is switched off per variant when its
    /// `wave.drag` is off).
    pub settings: spamd_model::time_domain::SimulationSettings,
    /// Radiation kernel settings.
    pub kernel: spamd_model::time_domain::KernelSettings,
}

/// The hydrodynamic coefficient source and its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydroChoice {
    /// Which source.
    pub source: HydroSourceWire,
    /// Relative tolerance of the multipole solver.
    pub rel_tol: f64,
}

/// One buoy with its wave and tether bounds (one grid point of a design sweep).
#[derive(Debug, Clone)]
pub struct Variant {
    /// Position in [`Study::variants`].
    pub index: usize,
    /// Label of the buoy in outputs.
    pub buoy_name: String,
    /// The validated buoy.
    pub buoy: Buoy,
    /// Its generic counterpart, when the study compares.
    pub generic: Option<Buoy>,
    /// Wave amplitude, drag and D(kh).
    pub wave: WaveCase,
    /// Lower tether bound, m.
    pub tether_min_m: f64,
    /// Upper tether bound, m.
    pub tether_max_m: f64,
    /// Swept parameter values of this grid point (name, value).
    pub parameters: Vec<(String, f64)>,
}
