//! `sea_states` cases: planning (variant x sea state) and one optimised
//! (K, B, L) per sea state, for the buoy and its generic counterpart.

use serde_json::{json, Map, Value};
use spamd_model::{Buoy, HydroCoefficients};
use spamd_optimise::passive::{Bounds, Problem, TetherChoice, Variable};
use spamd_optimise::sea_state::{
    optimise_sea_state, per_frequency_optimal, SeaStateOptimum, SeaStateSettings,
};

use crate::domain::{Study, Variant};
use crate::domain_sea::SeaStudy;
use crate::hydro_bank::HydroBank;
use crate::plan::{Case, Item};

/// Cases of a `sea_states` study: variant-major, then sea state (row-major
/// in (Hs, T)). `omega_index` is 0 and `omega_rad_s` the peak frequency
/// 2 pi / Tp (the components are all of `Study::frequencies_rad_s`).
pub fn plan(study: &Study) -> Vec<Case> {
    let Some(sea) = &study.sea_states else {
        return Vec::new();
    };
    let mut cases = Vec::new();
    for v in 0..study.variants.len() {
        for s in 0..sea.count() {
            let tp = sea.spectrum(s).map_or(f64::NAN, |p| p.tp_s);
            cases.push(Case {
                index: cases.len(),
                variant: v,
                omega_index: 0,
                omega_rad_s: 2.0 * std::f64::consts::PI / tp,
                item: Item::SeaState(s),
            });
        }
    }
    cases
}

/// Record fields of a sea-state optimum.
fn optimum_json(
    o: &SeaStateOptimum,
    buoy: &Buoy,
    rated_power_w: Option<f64>,
) -> Map<String, Value> {
    let r = &o.response;
    let mut m = Map::new();
    let mut put = |k: &str, v: Value| {
        m.insert(k.to_string(), v);
    };
    put("power_w", json!(r.mean_power_w));
    if let Some(rated) = rated_power_w {
        put("capped_power_w", json!(r.mean_power_w.min(rated)));
    }
    put("power_heave_w", json!(r.power.heave_w));
    put("power_pitch_w", json!(r.power.pitch_w));
    put("power_cross_w", json!(r.power.cross_w));
    put("incident_power_w_m", json!(r.incident_power_w_m));
    put("capture_width_ratio", json!(r.capture_width_ratio));
    put("pto_stiffness_n_m", json!(o.pto.stiffness_n_m));
    put("pto_damping_n_s_m", json!(o.pto.damping_n_s_m));
    put("tether_length_m", json!(o.pto.tether_length_m));
    put(
        "tether_length_over_radius",
        json!(o.pto.tether_length_m / buoy.radius_m()),
    );
    put("at_lower_tether_bound", json!(o.at_lower_tether_bound));
    put("at_upper_tether_bound", json!(o.at_upper_tether_bound));
    put("surge_significant_m", json!(r.surge_significant_m));
    put("heave_significant_m", json!(r.heave_significant_m));
    put(
        "pitch_significant_deg",
        json!(r.pitch_significant_rad.to_degrees()),
    );
    put("stroke_significant_m", json!(r.stroke_significant_m));
    put("pto_force_significant_n", json!(r.pto_force_significant_n));
    put("surge_rms_velocity_m_s", json!(r.surge_rms_velocity_m_s));
    put("heave_rms_velocity_m_s", json!(r.heave_rms_velocity_m_s));
    put(
        "drag_damping_surge_n_s_m",
        json!(r.drag.damping_surge_n_s_m),
    );
    put(
        "drag_damping_heave_n_s_m",
        json!(r.drag.damping_heave_n_s_m),
    );
    put("drag_status", json!(r.drag.status));
    put("drag_iterations", json!(r.drag.iterations));
    put("evaluations", json!(o.evaluations));
    put("optimiser_status", json!(o.status));
    if let Some(note) = &o.note {
        put("optimiser_note", json!(note));
    }
    m
}

/// One buoy in sea state `s`: the optimum and, if asked, the reference.
fn solve(
    study: &Study,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
    hydro: &[HydroCoefficients],
) -> Result<Map<String, Value>, String> {
    let (_, d) = sea.sea(s).map_err(|e| e.to_string())?;
    let problem = Problem {
        stiffness: Variable::Free,
        damping: Variable::Free,
        tether: TetherChoice::Range(Bounds {
            min: v.tether_min_m,
            max: v.tether_max_m,
        }),
    };
    let o = optimise_sea_state(
        buoy,
        hydro,
        &d,
        &sea.drag,
        v.wave.depth_factor,
        &problem,
        &SeaStateSettings::default(),
    )
    .map_err(|e| e.to_string())?;
    let mut m = optimum_json(&o, buoy, sea.rated_power_w);
    if sea.per_frequency_reference {
        let settings = crate::execute_optimise::settings(study);
        let r = per_frequency_optimal(buoy, hydro, &d, &v.wave, &problem, &settings)
            .map_err(|e| e.to_string())?;
        m.insert("per_frequency_power_w".into(), json!(r.mean_power_w));
        m.insert(
            "power_over_per_frequency".into(),
            json!(o.response.mean_power_w / r.mean_power_w),
        );
        m.insert("per_frequency_not_converged".into(), json!(r.not_converged));
    }
    Ok(m)
}

/// Computes sea-state case `case` (sea state `s`) of `study`.
pub fn run_case(study: &Study, case: &Case, s: usize, bank: &HydroBank) -> Value {
    let v = &study.variants[case.variant];
    let mut record = Map::new();
    record.insert("case".into(), json!(case.index));
    record.insert("variant".into(), json!(case.variant));
    record.insert("buoy".into(), json!(v.buoy_name));
    let params: Map<String, Value> = v
        .parameters
        .iter()
        .map(|(n, x)| (n.clone(), json!(x)))
        .collect();
    record.insert("parameters".into(), Value::Object(params));
    let Some(sea) = &study.sea_states else {
        record.insert("status".into(), json!("error"));
        record.insert("error".into(), json!("internal: no sea_states section"));
        return Value::Object(record);
    };
    let (i, j) = sea.cell(s);
    record.insert("sea_state".into(), json!(s));
    record.insert("row".into(), json!(i));
    record.insert("column".into(), json!(j));
    record.insert("hs_m".into(), json!(sea.hs_m[i]));
    record.insert("period_s".into(), json!(sea.periods_s[j]));
    record.insert("peak_omega_rad_s".into(), json!(case.omega_rad_s));
    if let Some(d) = &sea.diagram {
        record.insert("occurrence_probability".into(), json!(d.probability[i][j]));
    }
    let result = (|| -> Result<Map<String, Value>, String> {
        let (p, d) = sea.sea(s).map_err(|e| e.to_string())?;
        let mut m = Map::new();
        m.insert("tp_s".into(), json!(p.tp_s));
        m.insert("te_s".into(), json!(p.tp_s * p.shape.te_over_tp()));
        m.insert("components".into(), json!(d.components.len()));
        m.insert("variance_ratio".into(), json!(d.variance_ratio()));
        let hydro: Vec<HydroCoefficients> = d
            .components
            .iter()
            .map(|c| *bank.get(&v.buoy, c.omega_rad_s).0)
            .collect();
        let mine = solve(study, sea, v, &v.buoy, s, &hydro)?;
        let power = mine.get("power_w").and_then(Value::as_f64);
        let cwr = mine.get("capture_width_ratio").and_then(Value::as_f64);
        m.extend(mine);
        if let Some(generic) = &v.generic {
            let g =
                solve(study, sea, v, generic, s, &hydro).map_err(|e| format!("generic: {e}"))?;
            let ratio = |key: &str, mine: Option<f64>| {
                json!(mine
                    .zip(g.get(key).and_then(Value::as_f64))
                    .map(|(a, b)| a / b))
            };
            m.insert("power_ratio_vs_generic".into(), ratio("power_w", power));
            m.insert("q".into(), ratio("capture_width_ratio", cwr));
            m.insert("generic".into(), Value::Object(g));
        }
        Ok(m)
    })();
    match result {
        Ok(fields) => {
            for (k, x) in fields {
                record.entry(k).or_insert(x);
            }
        }
        Err(message) => {
            record.insert("status".into(), json!("error"));
            record.insert("error".into(), json!(message));
        }
    }
    Value::Object(record)
}
