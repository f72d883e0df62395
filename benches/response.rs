//! One converged forced response with the drag fixed point: the paper's
//! SPAMD (Table 1) at 0.48 rad/s, A = 0.1 m, amplitude drag linearisation
//! (tolerance 1e-8), K = 1.27e5 N/m, B = 7.5e4 N s/m, L = 17.6 m. The
//! hydrodynamic coefficients are computed once, outside the timed loop, so
//! this times assembly plus the fixed point (the `iterations` linear solves).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{solve_response, Buoy, BuoySpec, DragSettings, Environment, PtoSettings};

fn bench_response(c: &mut Criterion) {
    let spec = BuoySpec::paper_spamd();
    let env = Environment::default();
    let buoy = Buoy::new(spec, env).expect("paper buoy");
    let settings = MultipoleSettings {
        rel_tol: 1e-8,
        ..MultipoleSettings::default()
    };
    let hydro = Multipole::new(spec.geometry(), env, settings)
        .expect("paper geometry")
        .solve(0.48)
        .expect("multipole solve")
        .coefficients;
    let pto = PtoSettings {
        stiffness_n_m: 1.27e5,
        damping_n_s_m: 7.5e4,
        tether_length_m: 17.6,
    };
    let drag = DragSettings::default();
    // Print the work done once, so the timing can be read per linear solve.
    let r = solve_response(&buoy, &hydro, &pto, 0.1, &drag).expect("valid input");
    eprintln!(
        "solve_response: status {:?}, {} linear solves, residual {:.2e}",
        r.drag.status, r.drag.iterations, r.drag.residual
    );
    c.bench_function("solve_response_paper_spamd_0.48_amplitude_drag", |b| {
        b.iter(|| {
            solve_response(
                &buoy,
                black_box(&hydro),
                black_box(&pto),
                black_box(0.1),
                &drag,
            )
            .expect("valid input")
        })
    });
}

criterion_group!(benches, bench_response);
criterion_main!(benches);
