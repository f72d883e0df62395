//! Amplitude and force limit flags shared by `spamd optimise` (SPEC
//! section 9). Flatten [`LimitArgs`] into a command's `Args`, turn it into
//! [`Limits`] with [`LimitArgs::limits`], and add [`limit_fields`] to each
//! frequency's JSON object.

use serde_json::{json, Map, Value};
use spamd_optimise::constrained::{ConstrainedError, ConstrainedReport, Limits};

use super::CliError;

/// Motion and force limits; any set flag switches on the constrained
/// sub-problems (SOCP bounds and the constrained passive design).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LimitArgs {
    /// Tether stroke amplitude limit |dL|, m.
    #[arg(long = "max-stroke", value_name = "S", allow_hyphen_values = true)]
    pub max_stroke_m: Option<f64>,
    /// Heave amplitude limit, m (paper: 3, so the buoy stays submerged).
    #[arg(long = "max-heave", value_name = "Z", allow_hyphen_values = true)]
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, degrees (paper: 10).
    #[arg(long = "max-pitch-deg", value_name = "T", allow_hyphen_values = true)]
    pub max_pitch_deg: Option<f64>,
    /// Surge amplitude limit (watch circle), m.
    #[arg(long = "max-surge", value_name = "X", allow_hyphen_values = true)]
    pub max_surge_m: Option<f64>,
    /// PTO force amplitude limit, N.
    #[arg(long = "max-pto-force", value_name = "F", allow_hyphen_values = true)]
    pub max_pto_force_n: Option<f64>,
    /// Keep the tether taut: |f| <= F_pre - M, N (0 allowed).
    #[arg(long = "taut-margin", value_name = "M", allow_hyphen_values = true)]
    pub taut_margin_n: Option<f64>,
}

impl LimitArgs {
    /// True when no limit flag is given.
    pub fn is_empty(&self) -> bool {
        self.max_stroke_m.is_none()
            && self.max_heave_m.is_none()
            && self.max_pitch_deg.is_none()
            && self.max_surge_m.is_none()
            && self.max_pto_force_n.is_none()
            && self.taut_margin_n.is_none()
    }

    /// The limits, validated for a buoy with pretension `pretension_n`
    /// (N); `None` when no flag is set. Errors name the flag, the value and
    /// the rule (exit code 2).
    pub fn limits(&self, pretension_n: f64) -> Result<Option<Limits>, CliError> {
        if self.is_empty() {
            return Ok(None);
        }
        let limits = Limits {
            max_stroke_m: self.max_stroke_m,
            max_surge_m: self.max_surge_m,
            max_heave_m: self.max_heave_m,
            max_pitch_rad: self.max_pitch_deg.map(f64::to_radians),
            max_pto_force_n: self.max_pto_force_n,
            taut_margin_n: self.taut_margin_n,
        };
        limits.validate(pretension_n).map_err(|e| match e {
            ConstrainedError::InvalidLimit { field, value, rule } => {
                let (flag, value) = match field {
                    "max_stroke_m" => ("--max-stroke", value),
                    "max_surge_m" => ("--max-surge", value),
                    "max_heave_m" => ("--max-heave", value),
                    "max_pitch_rad" => ("--max-pitch-deg", value.to_degrees()),
                    "max_pto_force_n" => ("--max-pto-force", value),
                    "taut_margin_n" => ("--taut-margin", value),
                    other => (other, value),
                };
                CliError::Input(format!("{flag}: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })?;
        Ok(Some(limits))
    }
}

/// The extra JSON fields of one frequency's constrained result:
/// `limits` (the bounds, pitch in degrees), `passive_constrained` (design,
/// power, RCW, violation, binding limits), `reactive_bound_w`/`_rcw`,
/// `any_force_bound_w`/`_rcw`, `reactive` (status, force [re, im], B, K,
/// reactive flag, L, drag iterations), `reactive_refined` (with drag: the
/// best signed-K design on the full model, or null), `any_force_status`,
/// `active_constraints`, and
/// `limit_values` (name, limit, value, ratio, dual W per unit, active).
pub fn limit_fields(report: &ConstrainedReport) -> Map<String, Value> {
    let l = &report.limits;
    let r = &report.reactive;
    let p = &report.passive;
    let values: Vec<Value> = report
        .limit_values
        .iter()
        .map(|v| {
            json!({
                "name": v.name.as_str(),
                "limit": v.limit,
                "value": v.value,
                "ratio": v.ratio,
                "dual_w_per_unit": v.dual_w_per_unit,
                "active": v.active,
            })
        })
        .collect();
    let names = |v: &[spamd_optimise::constrained::LimitName]| -> Vec<&'static str> {
        v.iter().map(|n| n.as_str()).collect()
    };
    let mut m = Map::new();
    m.insert(
        "limits".into(),
        json!({
            "max_stroke_m": l.max_stroke_m,
            "max_surge_m": l.max_surge_m,
            "max_heave_m": l.max_heave_m,
            "max_pitch_deg": l.max_pitch_rad.map(f64::to_degrees),
            "max_pto_force_n": l.max_pto_force_n,
            "taut_margin_n": l.taut_margin_n,
        }),
    );
    m.insert(
        "passive_constrained".into(),
        json!({
            "pto_stiffness_n_m": p.pto.stiffness_n_m,
            "pto_damping_n_s_m": p.pto.damping_n_s_m,
            "tether_length_m": p.pto.tether_length_m,
            "power_w": p.power_w,
            "rcw": report.passive_rcw,
            "violation": p.violation,
            "feasible": p.feasible,
            "active": names(&p.active),
        }),
    );
    m.insert("reactive_bound_w".into(), json!(report.reactive_bound_w));
    m.insert("reactive_bound_rcw".into(), json!(report.reactive_rcw));
    m.insert("any_force_bound_w".into(), json!(report.any_force_bound_w));
    m.insert("any_force_bound_rcw".into(), json!(report.any_force_rcw));
    m.insert(
        "reactive".into(),
        json!({
            "status": serde_json::to_value(&r.status).unwrap_or(Value::Null),
            "force_n": super::complex_pair(r.force_n),
            "pto_damping_n_s_m": r.pto_damping_n_s_m,
            "pto_stiffness_n_m": r.pto_stiffness_n_m,
            "reactive_control": r.reactive,
            "tether_length_m": r.tether_length_m,
            "drag_iterations": r.drag.iterations,
        }),
    );
    m.insert(
        "reactive_refined".into(),
        report.reactive_refined.as_ref().map_or(Value::Null, |d| {
            json!({
                "pto_stiffness_n_m": d.pto.stiffness_n_m,
                "pto_damping_n_s_m": d.pto.damping_n_s_m,
                "tether_length_m": d.pto.tether_length_m,
                "power_w": d.power_w,
                "feasible": d.feasible,
            })
        }),
    );
    m.insert(
        "any_force_status".into(),
        serde_json::to_value(&report.any_force.status).unwrap_or(Value::Null),
    );
    m.insert(
        "active_constraints".into(),
        json!(names(&report.active_constraints)),
    );
    m.insert("limit_values".into(), Value::Array(values));
    m
}
