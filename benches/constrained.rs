//! One constrained per-frequency reactive solve at fixed L (SOCP in the
//! tether force, drag fixed point around it), drag off and on, with the
//! paper's limits (not binding at 0.5 rad/s, A_w = 0.1 m: the unconstrained
//! optimum is checked and no SOCP is needed) and with a binding stroke limit
//! (a clarabel solve per drag iteration).

use criterion::{criterion_group, criterion_main, Criterion};
use spamd_model::{
    Buoy, BuoySpec, DragModel, DragSettings, Environment, HydroSource, HydroTable, WaveCase,
};
use spamd_optimise::constrained::{reactive_optimum, ConstrainedSettings, Limits};

fn bench(c: &mut Criterion) {
    let buoy = Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap();
    let hydro = HydroTable::paper_panel().coefficients(0.5).unwrap();
    let paper = Limits::paper().with_taut_margin(0.0);
    // A stroke limit that binds at 0.5 rad/s (unconstrained |dL| ~ 0.27 m).
    let binding = Limits {
        max_stroke_m: Some(0.1),
        ..paper
    };
    let settings = ConstrainedSettings::default();
    for (name, model, limits) in [
        (
            "reactive_fixed_l_paper_limits_drag_off",
            DragModel::Off,
            paper,
        ),
        (
            "reactive_fixed_l_paper_limits_drag_amplitude",
            DragModel::Amplitude,
            paper,
        ),
        (
            "reactive_fixed_l_stroke_binding_drag_off",
            DragModel::Off,
            binding,
        ),
        (
            "reactive_fixed_l_stroke_binding_drag_amplitude",
            DragModel::Amplitude,
            binding,
        ),
    ] {
        let wave = WaveCase {
            drag: DragSettings::with_model(model),
            ..WaveCase::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| {
                reactive_optimum(
                    &buoy,
                    std::hint::black_box(&hydro),
                    &wave,
                    17.0,
                    &limits,
                    &settings,
                )
                .unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
