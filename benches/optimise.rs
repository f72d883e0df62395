//! Benchmarks of the passive optimiser (table hydro precomputed outside the
//! timed loop): one global per-frequency optimisation of the SPAMD at
//! 0.48 rad/s, and the paper's 30-frequency paired sweep (SPAMD + generic).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use spamd_model::{Buoy, BuoySpec, Environment, HydroSource, HydroTable, WaveCase};
use spamd_optimise::passive::{optimise_frequency, paired_sweep, Method, Problem, Settings};

fn bench(c: &mut Criterion) {
    let table = HydroTable::paper_panel();
    let buoy = Buoy::new(BuoySpec::paper_spamd(), Environment::default()).expect("paper buoy");
    let wave = WaveCase::default();
    let problem = Problem::paper(&buoy);
    let h = table.coefficients(0.48).expect("in range");
    for method in [Method::Newton, Method::NelderMead, Method::Lbfgs] {
        let settings = Settings::with_method(method);
        c.bench_function(&format!("optimise_frequency_0.48_{method:?}"), |b| {
            b.iter(|| {
                optimise_frequency(&buoy, black_box(&h), &wave, &problem, &settings)
                    .expect("valid input")
            })
        });
    }
    let hydros: Vec<_> = (0..30)
        .map(|i| {
            table
                .coefficients(0.34 + (1.4 - 0.34) * i as f64 / 29.0)
                .expect("in range")
        })
        .collect();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(20);
    group.bench_function("paired_sweep_30_frequencies", |b| {
        b.iter(|| {
            paired_sweep(
                &buoy,
                black_box(&hydros),
                &wave,
                &problem,
                &Settings::default(),
            )
            .expect("valid input")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
