//! Tests of the passive optimiser. Names say where the expected numbers come
//! from: `analytic_*` (derivations, optimality conditions), `xval_*`
//! (independent computations: brute force, the model's own solver, the
//! paper's published findings), `regress_*` (agreement between methods).

use spamd_model::{
    solve_response, Buoy, BuoySpec, DragModel, DragSettings, Environment, HydroCoefficients,
    HydroSource, HydroTable, PtoSettings, WaveCase,
};

use super::closed_form::TetherImpedance;
use super::objective::PowerModel;
use super::*;

mod closed_form;
mod global;
mod inputs;
mod paper;
mod sweeps;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

fn hydro(omega: f64) -> HydroCoefficients {
    HydroTable::paper_panel().coefficients(omega).unwrap()
}

fn drag_off() -> WaveCase {
    WaveCase {
        drag: DragSettings::with_model(DragModel::Off),
        ..WaveCase::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

const FREQS: [f64; 5] = [0.4, 0.48, 0.6, 0.9, 1.3];

fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}
