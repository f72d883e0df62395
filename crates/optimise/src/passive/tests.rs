//! Tests of the passive optimiser.

use spamd_model::{
    Buoy, BuoySpec, Environment, HydroCoefficients, HydroSource, HydroTable, WaveCase,
};

use super::*;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn hydro(omega: f64) -> HydroCoefficients {
    HydroTable::paper_panel().coefficients(omega).unwrap()
}

#[test]
fn explore() {
    let b = spamd();
    let wave = WaveCase::default();
    for m in [Method::NelderMead, Method::Lbfgs] {
        for w in [0.4, 0.48, 0.6, 0.9, 1.3] {
            let t = std::time::Instant::now();
            let o = optimise_frequency(
                &b,
                &hydro(w),
                &wave,
                &Problem::paper(&b),
                &Settings::with_method(m),
            )
            .unwrap();
            println!("{m:?} w={w} K={:.6e} B={:.6e} L={:.6} P={:.10e} rcw={:.5} ev={} st={:?} lower={} t={:?} {:?}",
                o.pto.stiffness_n_m, o.pto.damping_n_s_m, o.pto.tether_length_m, o.power_w, o.rcw, o.evaluations, o.status, o.at_lower_tether_bound, t.elapsed(), o.note);
        }
    }
}
