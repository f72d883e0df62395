//! Which broken rules make a design-grid point an infeasible design rather
//! than an error of the study file (docs/SPEC.md section 12.4).
//!
//! A value outside its own range (non-finite, <= 0, a weight-to-buoyancy
//! ratio >= 1, ...) is wrong whatever the other values are: an input error.
//! A rule that relates several values, which a grid may break at some of
//! its points only, makes that point an infeasible design:
//!
//! | rule | field |
//! | --- | --- |
//! | the sphere fits in the water column (h > d + 2r) | `buoy.water_depth_m` |
//! | the offset mass sits inside the hull (r_gy <= r) | `buoy.offset_radius_m` |
//! | static moment balance (m2 g abs(x2) <= F_pre r) | - |
//! | static pitch stability (F_pre r cos alpha > m2 g z2) | - |
//! | the tether range fits under the buoy and is not empty | `optimiser.tether_max_m`, `optimiser.tether_min_m` |
//! | an admissibility margin below the buoy's room (surface, bed, tension) | `limits.*_margin_*` |

use spamd_model::ModelError;

use super::common::{Infeasibility, InfeasibleVariant, Variant};

/// What one variant of the layout is.
pub(crate) enum Built {
    /// A design that can be run.
    Feasible(Box<Variant>),
    /// A grid point whose design breaks a rule of the model.
    Infeasible(InfeasibleVariant),
}

/// The design rule `e` (an error of `Buoy::new`) states, or `None` when it
/// is an input error (a value outside its own range).
pub(crate) fn buoy_rule(e: &ModelError) -> Option<Infeasibility> {
    match e {
        ModelError::InvalidDesign(rule) => Some(Infeasibility {
            field: None,
            value: None,
            rule: rule.clone(),
        }),
        // Both fields' own ranges are checked first with values <= 0 (or
        // non-finite) refused: a positive value broke the rule relating it
        // to the other values.
        ModelError::InvalidInput { field, value, rule }
            if matches!(*field, "water_depth_m" | "offset_radius_m")
                && value.is_finite()
                && *value > 0.0 =>
        {
            Some(Infeasibility {
                field: Some(format!("buoy.{field}")),
                value: Some(*value),
                rule: rule.clone(),
            })
        }
        _ => None,
    }
}

/// The design rule `e` (an error of `Limits::validate`) states, or `None`
/// for an input error: a margin that is finite and >= 0 but not below the
/// buoy's room breaks a rule relating it to the design.
pub(crate) fn limits_rule(e: &ModelError) -> Option<Infeasibility> {
    match e {
        ModelError::InvalidInput { field, value, rule }
            if matches!(
                *field,
                "surface_margin_m" | "bed_margin_m" | "taut_margin_n"
            ) && value.is_finite()
                && *value >= 0.0 =>
        {
            Some(Infeasibility {
                field: Some(format!("limits.{field}")),
                value: Some(*value),
                rule: rule.clone(),
            })
        }
        _ => None,
    }
}
