//! Summaries of optimisation studies: band means, peaks, where L reaches its
//! lower bound, and the regime boundaries (SPEC section 7).

use serde_json::{json, Value};
use spamd_optimise::passive::{regime_boundaries, Regime};

use crate::domain::{Study, Variant};
use crate::wire::StudyKind;

fn num(r: &Value, key: &str) -> Option<f64> {
    r.get(key).and_then(Value::as_f64)
}

/// (omega, value) of the largest `key`.
fn peak(records: &[&Value], key: &str) -> Value {
    records
        .iter()
        .filter_map(|r| Some((num(r, "omega_rad_s")?, num(r, key)?)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(
            Value::Null,
            |(w, v)| json!({ "omega_rad_s": w, "value": v }),
        )
}

fn mean(records: &[&Value], key: &str) -> Value {
    let vals: Vec<f64> = records.iter().filter_map(|r| num(r, key)).collect();
    if vals.is_empty() {
        Value::Null
    } else {
        json!(vals.iter().sum::<f64>() / vals.len() as f64)
    }
}

/// Adds optimisation digests to a variant summary `s`.
pub fn extend(study: &Study, _v: &Variant, records: &[&Value], s: &mut Value) {
    let generic: Vec<&Value> = records.iter().filter_map(|r| r.get("generic")).collect();
    match study.kind {
        StudyKind::DesignSweep if study.sea_states.is_some() => {
            crate::summary_sea::extend(study, records, s)
        }
        StudyKind::FrequencySweep | StudyKind::DesignSweep => {
            let mut sorted: Vec<&Value> = records.to_vec();
            sorted.sort_by(|a, b| {
                num(a, "omega_rad_s")
                    .unwrap_or(0.0)
                    .total_cmp(&num(b, "omega_rad_s").unwrap_or(0.0))
            });
            let regimes: Vec<(f64, Regime)> = sorted
                .iter()
                .filter_map(|r| {
                    Some((
                        num(r, "omega_rad_s")?,
                        serde_json::from_value(r.get("regime")?.clone()).ok()?,
                    ))
                })
                .collect();
            // The lowest frequency from which L stays on its lower bound.
            let at_min: Vec<bool> = sorted
                .iter()
                .map(|r| r["at_lower_tether_bound"] == true)
                .collect();
            let from = at_min.iter().rposition(|&b| !b).map_or(0, |i| i + 1);
            let l_min_from = sorted.get(from).and_then(|r| num(r, "omega_rad_s"));
            s["band_mean_rcw"] = mean(records, "rcw");
            s["peak_rcw"] = peak(records, "rcw");
            s["band_mean_power_w"] = mean(records, "power_w");
            s["band_mean_q"] = mean(records, "q");
            s["peak_q"] = peak(records, "q");
            s["generic_band_mean_rcw"] = mean(&generic, "rcw");
            s["tether_at_lower_bound_from_rad_s"] = json!(l_min_from);
            s["regime_boundaries"] = json!(regime_boundaries(&regimes));
            s["not_converged"] = json!(records
                .iter()
                .filter(|r| r
                    .get("optimiser_status")
                    .is_some_and(|st| st != "converged"))
                .count());
            s["errors"] = json!(records.iter().filter(|r| r["status"] == "error").count());
        }
        StudyKind::TetherSweep => {
            let mut per_omega = Vec::new();
            for &w in &study.frequencies_rad_s {
                let at: Vec<&Value> = records
                    .iter()
                    .copied()
                    .filter(|r| num(r, "omega_rad_s") == Some(w))
                    .collect();
                let best = at.iter().max_by(|a, b| {
                    num(a, "rcw")
                        .unwrap_or(0.0)
                        .total_cmp(&num(b, "rcw").unwrap_or(0.0))
                });
                let g: Vec<f64> = at
                    .iter()
                    .filter_map(|r| num(r.get("generic")?, "rcw"))
                    .collect();
                per_omega.push(json!({
                    "omega_rad_s": w,
                    "best_rcw": best.and_then(|r| num(r, "rcw")),
                    "best_tether_length_m": best.and_then(|r| num(r, "tether_length_m")),
                    "best_tether_length_over_radius": best.and_then(|r| num(r, "tether_length_over_radius")),
                    "best_q": best.and_then(|r| num(r, "q")),
                    "generic_rcw_min": g.iter().copied().reduce(f64::min),
                    "generic_rcw_max": g.iter().copied().reduce(f64::max),
                }));
            }
            s["per_frequency"] = json!(per_omega);
        }
        StudyKind::SeaStates => crate::summary_sea::extend(study, records, s),
        StudyKind::TimeDomainCheck => {}
        StudyKind::Hydro | StudyKind::Evaluate => {
            s["peak_power_w"] = peak(records, "power_w");
        }
    }
}
