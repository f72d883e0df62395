use super::reactive::Plant;
use super::*;
use spamd_model::response::LinearSystem;
use spamd_model::{BuoySpec, DragModel, DragSettings, Environment, HydroTable};

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn hydro(omega: f64) -> HydroCoefficients {
    HydroTable::paper_panel().coefficients(omega).unwrap()
}

fn wave(model: DragModel) -> WaveCase {
    WaveCase {
        drag: DragSettings::with_model(model),
        ..WaveCase::default()
    }
}

#[test]
fn explore() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    for &w in &[0.34, 0.5, 0.7, 0.9, 1.1, 1.4] {
        let h = hydro(w);
        for model in [DragModel::Off, DragModel::Amplitude] {
            let t0 = std::time::Instant::now();
            let r = constrained_frequency(
                &b,
                &h,
                &wave(model),
                Tether::Range {
                    min_m: 5.0,
                    max_m: 45.0,
                },
                &Limits::paper().with_taut_margin(0.0),
                &s,
            )
            .unwrap();
            println!("w={w} {model:?} P={:.4e} R={:.4e} A={:.4e} L={:.2} K={:.3e} B={:.3e} act={:?} viol={:.2e} drag_it={} t={:?} lim={:?}",
              r.passive.power_w, r.reactive_bound_w, r.any_force_bound_w, r.reactive.tether_length_m, r.reactive.pto_stiffness_n_m, r.reactive.pto_damping_n_s_m, r.active_constraints, r.passive.violation, r.reactive.drag.iterations, t0.elapsed(), r.limit_values.iter().map(|v| v.ratio).collect::<Vec<_>>());
            let fl = &r.flux;
            let _ = fl;
            println!(
                "   rcw {:?} 3/k {:.4}",
                r.ladder().rcw,
                r.capture_limits.total_rcw
            );
        }
    }
}
