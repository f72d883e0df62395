//! Summary of a `time_domain_check`: per (frequency, design) the ratios of
//! time- to frequency-domain power and amplitudes against wave amplitude,
//! the slack onset and the status counts.

use serde_json::{json, Value};

use crate::domain::{Study, Variant};
use crate::wire::StudyKind;

fn num(r: &Value, key: &str) -> f64 {
    r.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// Adds the time-domain digest to a variant summary `s`.
pub fn extend(study: &Study, _v: &Variant, records: &[&Value], s: &mut Value) {
    if study.kind != StudyKind::TimeDomainCheck {
        return;
    }
    // Groups in record (plan) order: frequency, then design.
    let mut groups: Vec<(f64, Value, Vec<&Value>)> = Vec::new();
    for r in records {
        let w = num(r, "omega_rad_s");
        let d = r.get("design").cloned().unwrap_or(Value::Null);
        match groups
            .iter_mut()
            .find(|(gw, gd, _)| gw.to_bits() == w.to_bits() && *gd == d)
        {
            Some(g) => g.2.push(r),
            None => groups.push((w, d, vec![r])),
        }
    }
    let digest: Vec<Value> = groups
        .into_iter()
        .map(|(w, d, mut rs)| {
            rs.sort_by(|a, b| num(a, "wave_amplitude_m").total_cmp(&num(b, "wave_amplitude_m")));
            let rows: Vec<Value> = rs
                .iter()
                .map(|r| {
                    json!({
                        "wave_amplitude_m": r.get("wave_amplitude_m"),
                        "status": r.get("status"),
                        "power_ratio": r.get("power_ratio"),
                        "power_ratio_vs_lorentz": r.get("power_ratio_vs_lorentz"),
                        "surge_ratio": r.get("surge_ratio"),
                        "heave_ratio": r.get("heave_ratio"),
                        "pitch_ratio": r.get("pitch_ratio"),
                        "stroke_ratio": r.get("stroke_ratio"),
                        "td_power_w": r.get("td_power_w"),
                        "fd_power_w": r.get("fd_power_w"),
                        "tension_min_n": r.get("tension_min_n"),
                        "slack": r.get("slack"),
                        "emerged": r.get("emerged"),
                        "energy_residual": r.get("energy_residual"),
                    })
                })
                .collect();
            let onset = |key: &str| {
                rs.iter()
                    .find(|r| r.get(key) == Some(&Value::Bool(true)))
                    .map(|r| num(r, "wave_amplitude_m"))
            };
            let max_dev = rs
                .iter()
                .map(|r| (num(r, "power_ratio") - 1.0).abs())
                .filter(|x| x.is_finite())
                .fold(None, |acc: Option<f64>, x| {
                    Some(acc.map_or(x, |a| a.max(x)))
                });
            json!({
                "omega_rad_s": w,
                "design": d,
                "pto_stiffness_n_m": rs.first().map(|r| num(r, "pto_stiffness_n_m")),
                "pto_damping_n_s_m": rs.first().map(|r| num(r, "pto_damping_n_s_m")),
                "tether_length_m": rs.first().map(|r| num(r, "tether_length_m")),
                "by_amplitude": rows,
                "slack_onset_amplitude_m": onset("slack"),
                "emergence_onset_amplitude_m": onset("emerged"),
                "max_abs_power_deviation": max_dev,
            })
        })
        .collect();
    let count = |status: &str| records.iter().filter(|r| r["status"] == status).count();
    s["time_domain"] = json!(digest);
    s["steady"] = json!(count("steady"));
    s["not_steady"] = json!(count("not_steady"));
    s["slack"] = json!(count("slack"));
    s["diverged"] = json!(count("diverged"));
}
