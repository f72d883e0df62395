//! Benchmark of one sea-state optimisation: the paper's SPAMD in a JONSWAP
//! sea (Hs 2 m, Tp 10 s, gamma 3.3) discretised into the 36 components of
//! the original site example (geometric bin centres 0.25-2.0 rad/s),
//! stochastic drag, (K, B, L) free over the paper's tether range. The
//! multipole coefficients at the 36 frequencies are computed outside the
//! timed loop. The same sea under the default physical admissibility plus
//! a 2 m tether stroke limit (most probable maximum in 3 h), which binds:
//! the augmented Lagrangian of SPEC 10.9.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::limits::{Limits, SeaStatistic};
use spamd_model::sea::{
    discretise, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind, SeaDragSettings,
    Spectrum, SpectrumShape,
};
use spamd_model::{Buoy, BuoySpec, DepthFactor, Environment};
use spamd_optimise::passive::Problem;
use spamd_optimise::sea_state::{
    optimise_sea_state, optimise_sea_state_admissible, SeaLimits, SeaStateSettings,
};

fn bench(c: &mut Criterion) {
    let spec = BuoySpec::paper_spamd();
    let env = Environment::default();
    let buoy = Buoy::new(spec, env).expect("paper buoy");
    let spectrum = Spectrum::Parametric(
        ParametricSpectrum::new(
            SpectrumShape::Jonswap { gamma: 3.3 },
            2.0,
            10.0,
            PeriodKind::Peak,
        )
        .expect("valid spectrum"),
    );
    let ratio = (2.0f64 / 0.25).powf(1.0 / 35.0);
    let centres: Vec<f64> = (0..36).map(|i| 0.25 * ratio.powi(i)).collect();
    let grid = FrequencyGrid::from_centres(&centres).expect("valid grid");
    let sea = discretise(&spectrum, &grid, Normalisation::AsIs).expect("discretised");
    let solver =
        Multipole::new(spec.geometry(), env, MultipoleSettings::default()).expect("paper geometry");
    let hydro: Vec<_> = sea
        .omegas_rad_s()
        .iter()
        .map(|&w| solver.solve(w).expect("solve").coefficients)
        .collect();
    let problem = Problem::paper(&buoy);
    let drag = SeaDragSettings::default();
    let settings = SeaStateSettings::default();
    let mut group = c.benchmark_group("sea_state");
    group.sample_size(20);
    group.bench_function("optimise_jonswap_hs2_tp10_36_components", |b| {
        b.iter(|| {
            optimise_sea_state(
                &buoy,
                black_box(&hydro),
                &sea,
                &drag,
                DepthFactor::GroupVelocity,
                &problem,
                &settings,
            )
            .expect("valid input")
        })
    });
    let limits = SeaLimits {
        limits: Limits {
            max_stroke_m: Some(2.0),
            ..Limits::admissible()
        },
        statistic: SeaStatistic::default(),
    };
    group.bench_function("optimise_admissible_jonswap_hs2_tp10_stroke_2m", |b| {
        b.iter(|| {
            optimise_sea_state_admissible(
                &buoy,
                black_box(&hydro),
                &sea,
                &drag,
                DepthFactor::GroupVelocity,
                &problem,
                &settings,
                &limits,
            )
            .expect("valid input")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
