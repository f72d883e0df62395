//! The `limits` section validated for one variant: the wire values, the
//! overrides of a design-sweep grid point, and the checks of the model
//! (margins against the buoy's room).

use spamd_model::limits::{Limits, SeaStatistic};
use spamd_model::{Buoy, ModelError};

use super::common::{GridPoint, Infeasibility};
use super::ctx::{root, Ctx};
use super::design_rules::limits_rule;
use crate::error::{JsonPath, StudyError};
use crate::file::parameters::SWEEPABLE_LIMITS;
use crate::file::{LimitsWire, StatisticWire};

/// The limits of one variant and the sea-state statistic they bound. At a
/// design-grid point, a margin the buoy has no room for makes the design
/// infeasible: its rule goes into `broken` (if none is there yet), not into
/// the errors, and the limits returned are not to be used.
pub(crate) fn variant_limits(
    cx: &Ctx,
    w: &LimitsWire,
    point: &GridPoint,
    buoy: &Buoy,
    buoy_label: &str,
    broken: &mut Option<Infeasibility>,
) -> Result<(Limits, SeaStatistic), StudyError> {
    let path = root().key("limits");
    let mut w = w.clone();
    let mut swept: Vec<&'static str> = Vec::new();
    for (_, name, v) in point {
        let Some(field) = name.strip_prefix("limits.") else {
            continue;
        };
        let slot = match field {
            "surface_margin_m" => &mut w.surface_margin_m,
            "bed_margin_m" => &mut w.bed_margin_m,
            "taut_margin_n" => &mut w.taut_margin_n,
            "max_stroke_m" => &mut w.max_stroke_m,
            "max_surge_m" => &mut w.max_surge_m,
            "max_heave_m" => &mut w.max_heave_m,
            "max_pitch_deg" => &mut w.max_pitch_deg,
            "max_pto_force_n" => &mut w.max_pto_force_n,
            _ => continue,
        };
        *slot = Some(*v);
        if let Some(s) = SWEEPABLE_LIMITS.iter().find(|s| s.ends_with(field)) {
            swept.push(s);
        }
    }
    let at = |field: &str| -> JsonPath {
        if swept.iter().any(|s| s.ends_with(field)) {
            root().key("parameters")
        } else {
            path.key(field)
        }
    };
    let mut errors = Vec::new();
    if !w.admissibility {
        for (field, v) in [
            ("surface_margin_m", w.surface_margin_m),
            ("bed_margin_m", w.bed_margin_m),
            ("taut_margin_n", w.taut_margin_n),
        ] {
            if let Some(v) = v {
                errors.push(cx.err(
                    &at(field),
                    v,
                    "has no effect with \"admissibility\": false (leave it out, or set admissibility true)",
                ));
            }
        }
    }
    let margin = |v: Option<f64>| {
        if w.admissibility {
            Some(v.unwrap_or(0.0))
        } else {
            None
        }
    };
    let limits = Limits {
        max_stroke_m: w.max_stroke_m,
        max_surge_m: w.max_surge_m,
        max_heave_m: w.max_heave_m,
        max_pitch_rad: w.max_pitch_deg.map(f64::to_radians),
        max_pto_force_n: w.max_pto_force_n,
        taut_margin_n: margin(w.taut_margin_n),
        surface_margin_m: margin(w.surface_margin_m),
        bed_margin_m: margin(w.bed_margin_m),
    };
    let checked = match limits.validate(buoy) {
        Err(e) if !point.is_empty() => match limits_rule(&e) {
            Some(reason) => {
                broken.get_or_insert(reason);
                Ok(())
            }
            None => Err(e),
        },
        other => other,
    };
    let checked = checked.map_err(|e| match e {
        ModelError::InvalidInput { field, value, rule } => {
            let (field, value) = match field {
                "max_pitch_rad" => ("max_pitch_deg", value.to_degrees()),
                f => (f, value),
            };
            cx.err(&at(field), value, format!("{rule} (buoy '{buoy_label}')"))
        }
        other => cx.err(&path, "{...}", other.to_string()),
    });
    errors.extend(checked.err());
    let statistic = match w.statistic {
        StatisticWire::Significant => SeaStatistic::Significant,
        StatisticWire::MostProbableMaximum { duration_s } => {
            SeaStatistic::MostProbableMaximum { duration_s }
        }
    };
    let checked = statistic.validate().map_err(|e| match e {
        ModelError::InvalidInput { value, rule, .. } => {
            cx.err(&path.key("statistic").key("duration_s"), value, rule)
        }
        other => cx.err(&path.key("statistic"), "{...}", other.to_string()),
    });
    errors.extend(checked.err());
    cx.all(errors)?;
    Ok((limits, statistic))
}
