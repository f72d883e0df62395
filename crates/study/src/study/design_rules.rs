//! Which broken rules make a design-grid point an infeasible design rather
//! than an error of the study file (docs/SPEC.md section 8.6).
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

#[cfg(test)]
mod tests {
    //! Which rules make a grid point infeasible, through the validation of
    //! whole study files.

    use crate::study::parse_study;

    /// A design sweep of the SPAMD over `parameters`, with `extra` fields.
    fn sweep(parameters: &str, extra: &str) -> String {
        format!(
            r#"{{"schema_version": 1, "name": "t", "kind": "design_sweep",
                "buoys": [{{"preset": "spamd"}}], "frequencies": {{"list": [0.5]}},
                "parameters": [{parameters}] {extra}}}"#
        )
    }

    /// The (field, value, rule start) of every infeasible point of `text`.
    fn infeasible(text: &str) -> Vec<(Option<String>, Option<f64>, String)> {
        let study = parse_study(text, "t.json").unwrap_or_else(|e| panic!("{e}"));
        study
            .common
            .infeasible
            .iter()
            .map(|v| {
                let r = &v.reason;
                (r.field.clone(), r.value, r.rule.clone())
            })
            .collect()
    }

    #[test]
    fn regress_sphere_not_fitting_the_water_column_is_infeasible() {
        let text = sweep(
            r#"{"name": "buoy.water_depth_m", "values": {"list": [12.0, 60.0]}}"#,
            "",
        );
        let got = infeasible(&text);
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0.as_deref(), Some("buoy.water_depth_m"));
        assert_eq!(got[0].1, Some(12.0));
        assert!(got[0].2.contains("fit in the water column"), "{got:?}");
    }

    #[test]
    fn regress_tether_range_beyond_the_room_or_empty_is_infeasible() {
        // A 40 m tether fits under the buoy in 60 m of water, not in 45 m.
        let text = sweep(
            r#"{"name": "buoy.water_depth_m", "values": {"list": [45.0, 60.0]}}"#,
            r#", "optimiser": {"tether_max_m": 40.0}"#,
        );
        let got = infeasible(&text);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].0.as_deref(), Some("optimiser.tether_max_m"));
        assert!(got[0].2.contains("the room under buoys[0]"));
        // A minimum at or above the maximum: the range is empty.
        let text = sweep(
            r#"{"name": "optimiser.tether_min_m", "values": {"list": [10.0, 30.0]}}"#,
            r#", "optimiser": {"tether_max_m": 20.0}"#,
        );
        let got = infeasible(&text);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].0.as_deref(), Some("optimiser.tether_min_m"));
        assert_eq!(got[0].1, Some(30.0));
        assert!(got[0].2.contains("the tether range is empty"));
    }

    #[test]
    fn regress_margin_without_room_is_infeasible_a_negative_one_an_error() {
        // The top of the sphere is 3 m under the surface.
        let text = sweep(
            r#"{"name": "limits.surface_margin_m", "values": {"list": [1.0, 4.0]}}"#,
            "",
        );
        let got = infeasible(&text);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].0.as_deref(), Some("limits.surface_margin_m"));
        assert_eq!(got[0].1, Some(4.0));
        let text = sweep(
            r#"{"name": "limits.surface_margin_m", "values": {"list": [1.0, -1.0]}}"#,
            "",
        );
        let e = parse_study(&text, "t.json").unwrap_err().to_string();
        assert!(e.contains("parameters: must be finite and in [0"), "{e}");
    }

    #[test]
    fn regress_statically_unstable_point_is_infeasible() {
        // delta 0.8, m1/m2 = 0.25, the offset mass 4.5 m above the centre:
        // unstable in pitch (the integration tests' bad fixed buoy).
        let text = sweep(
            r#"{"name": "buoy.offset_angle_deg", "values": {"list": [-90.0, 90.0]}}"#,
            "",
        )
        .replace(
            r#"{"preset": "spamd"}"#,
            r#"{"preset": "spamd", "weight_to_buoyancy": 0.8, "mass_ratio": 0.25}"#,
        );
        let got = infeasible(&text);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].0, None);
        assert!(got[0].2.starts_with("statically unstable in pitch"));
    }

    #[test]
    fn regress_feasible_grid_has_no_infeasible_point() {
        let text = sweep(
            r#"{"name": "buoy.offset_angle_deg", "values": {"list": [10.0, 30.0]}}"#,
            "",
        );
        assert!(infeasible(&text).is_empty());
    }
}
