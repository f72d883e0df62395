//! The design sweep's fields of the study file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::file::{default_true, ParameterWire};
use crate::kinds::sea_states::wire::SeaStatesWire;

/// What a design sweep scores each grid point by.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveWire {
    /// A frequency sweep per grid point, K, B and L optimised per
    /// frequency; RCW and q reported (default).
    #[default]
    Rcw,
    /// One (K, B, L) optimised per sea state of `sea_states` for every grid
    /// point; the annual energy at its occurrence table is reported and the
    /// grid points ranked by it.
    AnnualEnergy,
}

/// The design sweep's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignSweepWire {
    /// Parameters to vary (at least one); their Cartesian product is swept.
    pub parameters: Vec<ParameterWire>,
    /// Also optimise each design's generic counterpart (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Samples of the trajectory per period to record (objective rcw; 0 = none).
    #[serde(default)]
    #[schemars(extend("maximum" = crate::kinds::frequency_sweep::MAX_TRAJECTORY_SAMPLES))]
    pub trajectory_samples: usize,
    /// Score grid points by `rcw` (default) or `annual_energy` (needs
    /// `sea_states` with an occurrence table).
    #[serde(default)]
    pub objective: ObjectiveWire,
    /// The site (objective annual_energy only); `frequencies` are then the
    /// spectral components.
    #[serde(default)]
    pub sea_states: Option<SeaStatesWire>,
}
