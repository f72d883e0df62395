//! Summaries of `sea_states` studies: the power and capture-width matrices
//! over (Hs, T), the annual energy at the site (MWh/yr) with each cell's
//! mean power capped at the rated power, and the capacity factor, for the
//! buoy and its generic counterpart.

use serde_json::{json, Value};
use spamd_optimise::sea_state::{annual_energy, AnnualEnergy};

use crate::domain::Study;
use crate::domain_sea::SeaStudy;

type Matrix = Vec<Vec<Option<f64>>>;

/// Rows Hs x columns T of `get(record)`.
fn matrix(sea: &SeaStudy, records: &[&Value], get: impl Fn(&Value) -> Option<f64>) -> Matrix {
    let mut m = vec![vec![None; sea.periods_s.len()]; sea.hs_m.len()];
    for r in records {
        let (Some(i), Some(j)) = (r["row"].as_u64(), r["column"].as_u64()) else {
            continue;
        };
        if let Some(cell) = m
            .get_mut(i as usize)
            .and_then(|row| row.get_mut(j as usize))
        {
            *cell = get(r);
        }
    }
    m
}

fn energy_json(e: &AnnualEnergy) -> Value {
    json!({
        "annual_energy_mwh": e.annual_energy_mwh,
        "mean_power_w": e.mean_power_w,
        "uncapped_mean_power_w": e.uncapped_mean_power_w,
        "capacity_factor": e.capacity_factor,
        "covered_probability": e.covered_probability,
    })
}

/// Power matrix, CWR matrix and annual energy of one buoy's records.
fn digest(sea: &SeaStudy, records: &[&Value]) -> (Value, Option<AnnualEnergy>) {
    let num = |key: &'static str| move |r: &Value| r.get(key).and_then(Value::as_f64);
    let power = matrix(sea, records, num("power_w"));
    let energy = sea
        .diagram
        .as_ref()
        .map(|d| annual_energy(&power, d, sea.rated_power_w));
    let v = json!({
        "power_matrix_w": power,
        "capture_width_ratio_matrix": matrix(sea, records, num("capture_width_ratio")),
        "tether_length_matrix_m": matrix(sea, records, num("tether_length_m")),
        "annual": energy.as_ref().map(energy_json),
    });
    (v, energy)
}

/// Adds the sea-state digests to a variant summary `s`.
pub fn extend(study: &Study, records: &[&Value], s: &mut Value) {
    let Some(sea) = &study.sea_states else {
        return;
    };
    s["hs_m"] = json!(sea.hs_m);
    s["periods_s"] = json!(sea.periods_s);
    s["period"] = json!(sea.period);
    s["rated_power_w"] = json!(sea.rated_power_w);
    let (mine, e) = digest(sea, records);
    if let Value::Object(m) = mine {
        for (k, v) in m {
            s[k.as_str()] = v;
        }
    }
    let generic: Vec<&Value> = records.iter().filter_map(|r| r.get("generic")).collect();
    if !generic.is_empty() {
        // Generic records carry no row/column: pair them with their case.
        let paired: Vec<Value> = records
            .iter()
            .filter_map(|r| {
                let mut g = r.get("generic")?.clone();
                g["row"] = r["row"].clone();
                g["column"] = r["column"].clone();
                Some(g)
            })
            .collect();
        let refs: Vec<&Value> = paired.iter().collect();
        let (g, ge) = digest(sea, &refs);
        s["generic"] = g;
        s["annual_energy_ratio_vs_generic"] = json!(e
            .zip(ge)
            .map(|(a, b)| a.annual_energy_mwh / b.annual_energy_mwh));
    }
    s["not_converged"] = json!(records
        .iter()
        .filter(|r| r["optimiser_status"] != "converged" || r["drag_status"] == "not_converged")
        .count());
}

/// The variants of a study with a scatter diagram, best annual energy first
/// (`None` without `sea_states` or occurrence table).
pub fn ranking(study: &Study, variants: &[Value]) -> Option<Value> {
    study.sea_states.as_ref()?.diagram.as_ref()?;
    let mut rows: Vec<Value> = variants
        .iter()
        .map(|v| {
            json!({
                "variant": v["variant"],
                "buoy": v["buoy"],
                "parameters": v["parameters"],
                "annual_energy_mwh": v["annual"]["annual_energy_mwh"],
                "capacity_factor": v["annual"]["capacity_factor"],
                "generic_annual_energy_mwh": v["generic"]["annual"]["annual_energy_mwh"],
            })
        })
        .collect();
    let key = |v: &Value| v["annual_energy_mwh"].as_f64().unwrap_or(f64::NEG_INFINITY);
    rows.sort_by(|a, b| key(b).total_cmp(&key(a)));
    Some(json!(rows))
}
