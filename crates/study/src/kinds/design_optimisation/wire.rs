//! The design optimisation's fields of the study file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::kinds::sea_states::wire::SeaStatesWire;

/// A design variable and its bounds.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VariableWire {
    /// Which design parameter, e.g. `buoy.radius_m`;
    /// `buoy.offset_radius_fraction` is the offset mass radius over the
    /// hull radius.
    #[schemars(schema_with = "super::variables::name_schema")]
    pub name: String,
    /// Lower bound, in the parameter's unit.
    pub min: f64,
    /// Upper bound, in the parameter's unit.
    pub max: f64,
}

/// What a design is scored by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MeasureWire {
    /// Annual energy at the site of `sea_states` (its occurrence table),
    /// MWh/yr.
    AnnualEnergy,
    /// Mean absorbed power over the study's frequencies, W.
    BandMeanPower,
    /// Mean RCW over the study's frequencies.
    BandMeanRcw,
}

/// A cost proxy of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CostWire {
    /// Displaced volume 4/3 pi r^3, m^3.
    DisplacedVolume,
    /// Structural (buoy) mass, hull and offset mass, kg.
    StructuralMass,
    /// Hull surface area 4 pi r^2, m^2.
    SurfaceArea,
    /// The largest PTO force the design needs over its frequencies or
    /// sea states, N.
    PtoForceRating,
}

/// The objective: a measure, maximised, optionally per unit of a cost.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignObjectiveWire {
    /// The measure to maximise.
    pub maximise: MeasureWire,
    /// Divide it by this cost proxy (energy per m^3, say).
    #[serde(default)]
    pub per: Option<CostWire>,
}

/// A Pareto front of the objective against a cost proxy.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParetoWire {
    /// The cost to minimise (a design descriptor: displaced_volume,
    /// structural_mass or surface_area).
    pub against: CostWire,
    /// Points of the front: one search lane per cap on the cost, the caps
    /// evenly spaced over its range in the bounds (default 6).
    #[serde(default = "default_points")]
    pub points: usize,
}

fn default_points() -> usize {
    6
}

/// How the outer search runs.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SearchWire {
    /// Seed of the Latin-hypercube samples (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Independent search lanes without a Pareto front (default 4).
    #[serde(default)]
    pub starts: Option<usize>,
    /// Latin-hypercube samples per lane (default 3 per variable, at least
    /// 8).
    #[serde(default)]
    pub samples: Option<usize>,
    /// Evaluations per lane, samples included (default samples + 30 per
    /// variable).
    #[serde(default)]
    pub evaluations: Option<usize>,
    /// Nelder-Mead stops at this spread of its simplex's objective,
    /// relative (default 1e-6).
    #[serde(default)]
    pub rel_tol: Option<f64>,
}

/// The design optimisation's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignOptimisationWire {
    /// The design variables (at least one), each with bounds.
    pub variables: Vec<VariableWire>,
    /// What to maximise.
    pub objective: DesignObjectiveWire,
    /// The Pareto front of the objective against a cost, instead of one
    /// optimum.
    #[serde(default)]
    pub pareto: Option<ParetoWire>,
    /// The outer search.
    #[serde(default)]
    pub search: SearchWire,
    /// The site (objective annual_energy): its sea states and occurrence.
    #[serde(default)]
    pub sea_states: Option<SeaStatesWire>,
}
