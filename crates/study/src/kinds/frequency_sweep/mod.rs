//! Optimisation cases: `tether_sweep` (K, B at a fixed L) and
//! `frequency_sweep` / `design_sweep` (K, B and L), each optionally paired
//! with the generic counterpart for q = RCW / RCW_generic (P26).

use serde_json::{json, Map, Value};
use spamd_model::HydroCoefficients;
use spamd_optimise::passive::{
    classify_regime, optimise_frequency, Bounds, Method, Optimum, Problem, Settings, TetherChoice,
    Variable,
};

use crate::domain::{Study, Variant};
use crate::plan::{Case, Item};
use crate::record::evaluation_json;
use crate::wire::MethodWire;

/// The optimiser settings a study asks for.
pub fn settings(study: &Study) -> Settings {
    Settings {
        method: match study.method {
            MethodWire::NelderMead => Method::NelderMead,
            MethodWire::Lbfgs => Method::Lbfgs,
        },
        regime_tol: study.regime_tol,
        ..Settings::default()
    }
}

/// The problem of one case: K and B free; L fixed (tether sweep) or in the
/// variant's bounds.
fn problem(case: &Case, v: &Variant) -> Problem {
    let tether = match case.item {
        Item::Tether(l) => TetherChoice::Fixed(l),
        _ => TetherChoice::Range(Bounds {
            min: v.tether_min_m,
            max: v.tether_max_m,
        }),
    };
    Problem {
        stiffness: Variable::Free,
        damping: Variable::Free,
        tether,
    }
}

/// Record fields of an optimum.
pub fn optimum_json(
    o: &Optimum,
    buoy: &spamd_model::Buoy,
    trajectory_samples: usize,
) -> Map<String, Value> {
    let mut m = evaluation_json(&o.evaluation, buoy, trajectory_samples);
    m.insert("pto_stiffness_n_m".into(), json!(o.pto.stiffness_n_m));
    m.insert("pto_damping_n_s_m".into(), json!(o.pto.damping_n_s_m));
    m.insert("tether_length_m".into(), json!(o.pto.tether_length_m));
    m.insert(
        "tether_length_over_radius".into(),
        json!(o.pto.tether_length_m / buoy.radius_m()),
    );
    m.insert("evaluations".into(), json!(o.evaluations));
    m.insert("optimiser_status".into(), json!(o.status));
    m.insert(
        "at_lower_tether_bound".into(),
        json!(o.at_lower_tether_bound),
    );
    m.insert(
        "at_upper_tether_bound".into(),
        json!(o.at_upper_tether_bound),
    );
    if let Some(note) = &o.note {
        m.insert("optimiser_note".into(), json!(note));
    }
    m
}

/// Runs one optimisation case.
pub fn run(
    study: &Study,
    case: &Case,
    v: &Variant,
    h: &HydroCoefficients,
) -> Result<Map<String, Value>, String> {
    let settings = settings(study);
    let problem = problem(case, v);
    let best =
        optimise_frequency(&v.buoy, h, &v.wave, &problem, &settings).map_err(|e| e.to_string())?;
    let mut m = optimum_json(&best, &v.buoy, study.trajectory_samples);
    if case.item == Item::Optimum {
        let regime = classify_regime(&best, case.omega_rad_s, study.regime_tol);
        m.insert("regime".into(), json!(regime));
    }
    if let Some(generic) = &v.generic {
        let g = optimise_frequency(generic, h, &v.wave, &problem, &settings)
            .map_err(|e| format!("generic: {e}"))?;
        m.insert("q".into(), json!(best.rcw / g.rcw));
        m.insert(
            "generic".into(),
            Value::Object(optimum_json(&g, generic, study.trajectory_samples)),
        );
    }
    Ok(m)
}
