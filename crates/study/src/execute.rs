//! Running one case: pure computation from the study, the case and the
//! shared coefficients to one JSON record. A case that fails at run time
//! (which validation should make impossible) yields a record with
//! `"status": "error"` instead of being lost.

use serde_json::{json, Map, Value};
use spamd_model::evaluate;

use crate::domain::Study;
use crate::hydro_bank::HydroBank;
use crate::plan::{Case, Item};
use crate::record::{evaluation_json, hydro_json};

/// Computes case `case` of `study`. The record always carries `case`,
/// `variant`, `buoy`, `omega_rad_s` and the swept `parameters`.
pub fn run_case(study: &Study, case: &Case, bank: &HydroBank) -> Value {
    if let Item::SeaState(s) = case.item {
        return crate::execute_sea::run_case(study, case, s, bank);
    }
    let variant = &study.variants[case.variant];
    let (hydro, truncation_order) = bank.get(&variant.buoy, case.omega_rad_s);
    let mut record = Map::new();
    record.insert("case".into(), json!(case.index));
    record.insert("variant".into(), json!(case.variant));
    record.insert("buoy".into(), json!(variant.buoy_name));
    record.insert("omega_rad_s".into(), json!(case.omega_rad_s));
    let params: Map<String, Value> = variant
        .parameters
        .iter()
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    record.insert("parameters".into(), Value::Object(params));
    let result: Result<Map<String, Value>, String> = match case.item {
        Item::Hydro => {
            let mut m = hydro_json(hydro);
            m.insert("truncation_order".into(), json!(truncation_order));
            Ok(m)
        }
        Item::Design(d) => {
            let pto = &study.designs[d];
            evaluate(&variant.buoy, hydro, pto, &variant.wave)
                .map(|e| {
                    let mut m = evaluation_json(&e, &variant.buoy, study.trajectory_samples);
                    m.insert("design".into(), json!(d));
                    m.insert("pto_stiffness_n_m".into(), json!(pto.stiffness_n_m));
                    m.insert("pto_damping_n_s_m".into(), json!(pto.damping_n_s_m));
                    m.insert("tether_length_m".into(), json!(pto.tether_length_m));
                    m
                })
                .map_err(|e| e.to_string())
        }
        Item::Tether(_) | Item::Optimum => {
            crate::execute_optimise::run(study, case, variant, hydro)
        }
        Item::SeaState(_) => {
            Err("internal: a sea-state case reached the regular-wave runner".into())
        }
        Item::TimeDomain { design, amplitude } => {
            crate::execute_time_domain::run(study, variant, hydro, design, amplitude)
        }
    };
    match result {
        Ok(fields) => {
            for (k, v) in fields {
                record.entry(k).or_insert(v);
            }
        }
        Err(message) => {
            record.insert("status".into(), json!("error"));
            record.insert("error".into(), json!(message));
        }
    }
    Value::Object(record)
}
