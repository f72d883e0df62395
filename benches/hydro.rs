//! Multipole hydrodynamics cost at the paper's sphere (a = 5 m, f = 8 m,
//! h = 60 m, rel_tol 1e-8): one frequency, and a 30-frequency sweep. The
//! solver is built once, outside the timed loop.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{Environment, SphereGeometry, WaterDepth};

fn paper_sphere() -> Multipole {
    let geometry = SphereGeometry {
        radius_m: 5.0,
        centre_depth_m: 8.0,
        water_depth: WaterDepth::Finite(60.0),
    };
    let settings = MultipoleSettings {
        rel_tol: 1e-8,
        ..MultipoleSettings::default()
    };
    Multipole::new(geometry, Environment::default(), settings).expect("valid paper geometry")
}

fn bench_hydro(c: &mut Criterion) {
    let solver = paper_sphere();
    c.bench_function("multipole_paper_sphere_one_frequency_0.8", |b| {
        b.iter(|| solver.solve(black_box(0.8)).expect("solve"))
    });
    let omegas: Vec<f64> = (0..30).map(|i| 0.2 + 1.8 * i as f64 / 29.0).collect();
    c.bench_function("multipole_paper_sphere_sweep_30_frequencies", |b| {
        b.iter(|| {
            omegas
                .iter()
                .map(|&w| {
                    solver
                        .solve(black_box(w))
                        .expect("solve")
                        .coefficients
                        .added_mass_heave_kg
                })
                .sum::<f64>()
        })
    });
}

criterion_group!(benches, bench_hydro);
criterion_main!(benches);
