//! The `limits` section: physical admissibility (on by default) and
//! engineering limits (opt-in), for every kind that reports designs.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::ranges::positive;

/// Limits every reported design is held to (docs/SPEC.md section 9.8).
/// Physical admissibility is on by default: the sphere's top stays under
/// the incident free surface, its bottom above the bed, and the tether
/// taut, each with a margin (default 0). Kinds that optimise search under
/// the limits; the others report each design against them.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitsWire {
    /// Hold designs to physical admissibility (default true); false
    /// reproduces unconstrained linear theory (the margins must then be
    /// left out).
    #[serde(default = "default_true")]
    pub admissibility: bool,
    /// Least clearance between the sphere's top and the incident free
    /// surface, m (default 0; must be < the submergence).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("minimum" = 0))]
    pub surface_margin_m: Option<f64>,
    /// Least clearance between the sphere's bottom and the sea bed, m
    /// (default 0; finite depth only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("minimum" = 0))]
    pub bed_margin_m: Option<f64>,
    /// Least tether tension, N: |f_pto| <= F_pre - margin (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("minimum" = 0))]
    pub taut_margin_n: Option<f64>,
    /// Tether stroke amplitude limit, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive)]
    pub max_stroke_m: Option<f64>,
    /// Surge amplitude limit (watch circle), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive)]
    pub max_surge_m: Option<f64>,
    /// Heave amplitude limit, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive)]
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive)]
    pub max_pitch_deg: Option<f64>,
    /// PTO force amplitude limit, N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive)]
    pub max_pto_force_n: Option<f64>,
    /// In sea states: which statistic of each limited quantity is held to
    /// its limit (default the most probable maximum in 3 hours).
    #[serde(default)]
    pub statistic: StatisticWire,
}

fn default_true() -> bool {
    true
}

impl Default for LimitsWire {
    fn default() -> Self {
        Self {
            admissibility: true,
            surface_margin_m: None,
            bed_margin_m: None,
            taut_margin_n: None,
            max_stroke_m: None,
            max_surge_m: None,
            max_heave_m: None,
            max_pitch_deg: None,
            max_pto_force_n: None,
            statistic: StatisticWire::default(),
        }
    }
}

/// The statistic of a sea-state response a limit bounds.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StatisticWire {
    /// The most probable largest amplitude over `duration_s` (sigma
    /// sqrt(2 ln N), N the zero up-crossings in that time).
    MostProbableMaximum {
        /// Exposure, s (default 10800, 3 hours; >= 60).
        #[serde(default = "default_duration")]
        #[schemars(extend("minimum" = 60))]
        duration_s: f64,
    },
    /// The significant amplitude 2 sigma.
    Significant,
}

fn default_duration() -> f64 {
    10800.0
}

impl Default for StatisticWire {
    fn default() -> Self {
        StatisticWire::MostProbableMaximum {
            duration_s: default_duration(),
        }
    }
}
