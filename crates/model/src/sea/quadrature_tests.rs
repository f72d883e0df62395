use std::sync::OnceLock;

use super::quadrature::MAX_POINTS_PER_PANEL;
use super::*;
use crate::buoy::{Buoy, BuoySpec};
use crate::environment::Environment;
use crate::hydro::multipole::{Multipole, MultipoleSettings};
use crate::hydro::{HydroCoefficients, HydroSource};
use crate::power::DepthFactor;
use crate::response::PtoSettings;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

fn multipole() -> &'static Multipole {
    static M: OnceLock<Multipole> = OnceLock::new();
    M.get_or_init(|| {
        let b = spamd();
        Multipole::new(b.spec.geometry(), b.env, MultipoleSettings::default()).unwrap()
    })
}

/// The design of the brief: the SPAMD regular-wave optimum at 0.48 rad/s.
const DESIGN: PtoSettings = PtoSettings {
    stiffness_n_m: 127_197.364_515_144_4,
    damping_n_s_m: 75_413.646_919_142_1,
    tether_length_m: 17.593_533_773_671_51,
};

fn jonswap(hs: f64, tp: f64, gamma: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::Jonswap { gamma }, hs, tp, PeriodKind::Peak)
            .unwrap(),
    )
}

fn pm(hs: f64, tp: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::PiersonMoskowitz, hs, tp, PeriodKind::Peak).unwrap(),
    )
}

fn off() -> SeaDragSettings {
    SeaDragSettings::with_model(SeaDragModel::Off)
}

/// Brute-force grid: 200 000 midpoint bins on [0.05, 6] rad/s (h = 3e-5
/// rad/s, midpoint error ~ (h / peak width)^2 / 24 < 1e-6 for the peaks here;
/// beyond 6 rad/s the excitation of a sphere 8 m down is below 1e-4 of its
/// peak).
const BRUTE: (f64, f64, usize) = (0.05, 6.0, 200_000);

fn brute_grid() -> &'static (FrequencyGrid, Vec<HydroCoefficients>) {
    static G: OnceLock<(FrequencyGrid, Vec<HydroCoefficients>)> = OnceLock::new();
    G.get_or_init(|| {
        let g = FrequencyGrid::uniform(BRUTE.0, BRUTE.1, BRUTE.2).unwrap();
        let mp = multipole();
        let h = g
            .centres_rad_s()
            .iter()
            .map(|&w| mp.coefficients(w).unwrap())
            .collect();
        (g, h)
    })
}

fn brute_force(
    buoy: &Buoy,
    spectrum: &Spectrum,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
) -> SeaResponse {
    let (g, h) = brute_grid();
    let sea = discretise(spectrum, g, Normalisation::AsIs).unwrap();
    solve_sea_response(buoy, h, &sea, pto, drag, DepthFactor::GroupVelocity).unwrap()
}

fn converged(
    buoy: &Buoy,
    spectrum: &Spectrum,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    settings: &SpectralQuadrature,
) -> ConvergedSea {
    converged_sea_response(
        buoy,
        multipole(),
        spectrum,
        pto,
        drag,
        DepthFactor::GroupVelocity,
        settings,
        None,
    )
    .unwrap()
}

/// Relative differences of the checked quantities that a [`SeaResponse`]
/// reports: power, and variances (4 sigma squared) of surge, heave, pitch,
/// stroke and PTO force.
fn rel_diffs(a: &SeaResponse, b: &SeaResponse) -> [f64; 6] {
    let r = |x: f64, y: f64| (x / y - 1.0).abs();
    let v = |x: f64, y: f64| ((x / y) * (x / y) - 1.0).abs();
    [
        r(a.mean_power_w, b.mean_power_w),
        v(a.surge_significant_m, b.surge_significant_m),
        v(a.heave_significant_m, b.heave_significant_m),
        v(a.pitch_significant_rad, b.pitch_significant_rad),
        v(a.stroke_significant_m, b.stroke_significant_m),
        v(a.pto_force_significant_n, b.pto_force_significant_n),
    ]
}

fn estimates(e: &QuantityErrors) -> [f64; 6] {
    [
        e.mean_power_rel,
        e.surge_variance_rel,
        e.heave_variance_rel,
        e.pitch_variance_rel,
        e.stroke_variance_rel,
        e.pto_force_variance_rel,
    ]
}

#[test]
fn xval_brute_force_jonswap_fixed_design() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let q = converged(&b, &s, &DESIGN, &off(), &SpectralQuadrature::default());
    let brute = brute_force(&b, &s, &DESIGN, &off());
    // The 36 geometric bins of studies/examples/site-annual-energy.json.
    let centres: Vec<f64> = (0..36)
        .map(|i| 0.25 * (2.0f64 / 0.25).powf(i as f64 / 35.0))
        .collect();
    let sea36 = discretise(
        &s,
        &FrequencyGrid::from_centres(&centres).unwrap(),
        Normalisation::AsIs,
    )
    .unwrap();
    let h36: Vec<HydroCoefficients> = centres
        .iter()
        .map(|&w| multipole().coefficients(w).unwrap())
        .collect();
    let p36 = solve_sea_response(
        &b,
        &h36,
        &sea36,
        &DESIGN,
        &off(),
        DepthFactor::GroupVelocity,
    )
    .unwrap()
    .mean_power_w;
    let p = q.response.mean_power_w;
    let rel = (p / brute.mean_power_w - 1.0).abs();
    eprintln!(
        "JONSWAP Hs 2 m Tp 10 s gamma 3.3, SPAMD K B L of the 0.48 rad/s optimum, drag off: \
         converged P = {p:.2} W with {} components ({} passes, estimated error {:.2e}); \
         brute force {:.2} W (rel diff {rel:.2e}); 36 geometric bins {p36:.2} W ({:+.2} %)",
        q.components,
        q.iterations,
        q.quadrature_error_rel,
        brute.mean_power_w,
        100.0 * (p36 / p - 1.0)
    );
    assert!(q.converged, "{:?}", q.status);
    assert!(q.quadrature_error_rel <= 1e-3);
    assert!(rel < 2e-3, "{rel}");
    assert!(
        rel <= q.quadrature_error_rel,
        "{rel} > {}",
        q.quadrature_error_rel
    );
    // The value of the brief (about 35 380 W) and the 36-bin overestimate.
    assert!((p / 35_380.0 - 1.0).abs() < 1e-3, "{p}");
    assert!(p36 / p - 1.0 > 0.04, "{p36}");
}

#[test]
fn prop_independent_of_start_grid() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let stochastic = SeaDragSettings::default();
    let variants = [
        SpectralQuadrature::default(),
        SpectralQuadrature {
            initial_panels: 2,
            ..SpectralQuadrature::default()
        },
        SpectralQuadrature {
            initial_panels: 24,
            points_per_panel: 3,
            ..SpectralQuadrature::default()
        },
        SpectralQuadrature {
            initial_panels: 5,
            points_per_panel: 6,
            max_panel_ratio: 3.0,
            ..SpectralQuadrature::default()
        },
        SpectralQuadrature {
            tail_fraction: 1e-5,
            max_panel_ratio: 1.2,
            ..SpectralQuadrature::default()
        },
    ];
    for drag in [off(), stochastic] {
        let runs: Vec<ConvergedSea> = variants
            .iter()
            .map(|v| converged(&b, &s, &DESIGN, &drag, v))
            .collect();
        for (v, r) in variants.iter().zip(&runs) {
            eprintln!(
                "{:?} drag: panels {} x {} ratio {} tail {:e}: P = {:.3} W, {} components, err {:.2e}",
                drag.model,
                v.initial_panels,
                v.points_per_panel,
                v.max_panel_ratio,
                v.tail_fraction,
                r.response.mean_power_w,
                r.components,
                r.quadrature_error_rel
            );
            assert!(r.converged);
        }
        for a in &runs {
            for c in &runs {
                let d = rel_diffs(&a.response, &c.response);
                let (ea, ec) = (estimates(&a.errors), estimates(&c.errors));
                for q in 0..6 {
                    assert!(d[q] < 2e-3, "quantity {q}: {}", d[q]);
                    assert!(
                        d[q] <= ea[q] + ec[q] + 1e-9,
                        "quantity {q}: {} vs {} + {}",
                        d[q],
                        ea[q],
                        ec[q]
                    );
                }
            }
        }
    }
}

#[test]
fn xval_error_estimate_bounds_the_brute_force_error() {
    let designs = [
        DESIGN,
        PtoSettings {
            stiffness_n_m: 3.0e5,
            damping_n_s_m: 2.0e5,
            tether_length_m: 17.0,
        },
        // Lightly damped: a sharp response peak near the heave resonance.
        PtoSettings {
            stiffness_n_m: 127_197.364_515_144_4,
            damping_n_s_m: 8.0e3,
            tether_length_m: 17.593_533_773_671_51,
        },
    ];
    let seas = [
        ("JONSWAP 2 m 10 s", jonswap(2.0, 10.0, 3.3)),
        ("PM 1.5 m 7 s", pm(1.5, 7.0)),
    ];
    let mut worst_ratio: f64 = 0.0;
    for (bname, b) in [("spamd", spamd()), ("generic", generic())] {
        for (sname, s) in &seas {
            for pto in &designs {
                for drag in [off(), SeaDragSettings::default()] {
                    let q = converged(&b, s, pto, &drag, &SpectralQuadrature::default());
                    let brute = brute_force(&b, s, pto, &drag);
                    let actual = rel_diffs(&q.response, &brute);
                    let est = estimates(&q.errors);
                    let a_max = actual.iter().copied().fold(0.0, f64::max);
                    eprintln!(
                        "{bname} {sname} K {:.0} B {:.0} {:?}: P {:.1} W, {} components, \
                         estimated {:.2e}, actual max {:.2e} (power {:.2e} est {:.2e})",
                        pto.stiffness_n_m,
                        pto.damping_n_s_m,
                        drag.model,
                        q.response.mean_power_w,
                        q.components,
                        q.quadrature_error_rel,
                        a_max,
                        actual[0],
                        est[0]
                    );
                    assert!(q.converged, "{:?}", q.status);
                    for k in 0..6 {
                        // 1e-6: the brute force's own midpoint error.
                        assert!(
                            actual[k] <= est[k] + 1e-6,
                            "{bname} {sname} quantity {k}: actual {} > estimated {}",
                            actual[k],
                            est[k]
                        );
                        if actual[k] / est[k] > worst_ratio {
                            worst_ratio = actual[k] / est[k];
                            eprintln!(
                                "  new worst actual / estimated: quantity {k}, {worst_ratio:.3}"
                            );
                        }
                    }
                    assert!(a_max <= q.quadrature_error_rel + 1e-6);
                }
            }
        }
    }
    eprintln!("largest actual / estimated error: {worst_ratio:.3}");
}

#[test]
fn xval_table_spectrum_brute_force() {
    // A JONSWAP sampled at 30 frequencies: S piecewise linear with kinks at
    // the knots, which become panel edges.
    let j = jonswap(2.0, 10.0, 3.3);
    let w: Vec<f64> = (0..30).map(|i| 0.3 + 0.05 * i as f64).collect();
    let sv: Vec<f64> = w.iter().map(|&x| j.density_m2_s_rad(x)).collect();
    let s = Spectrum::Table(TableSpectrum::new(w, sv).unwrap());
    let b = spamd();
    for drag in [off(), SeaDragSettings::default()] {
        let q = converged(&b, &s, &DESIGN, &drag, &SpectralQuadrature::default());
        let brute = brute_force(&b, &s, &DESIGN, &drag);
        let actual = rel_diffs(&q.response, &brute);
        let est = estimates(&q.errors);
        eprintln!(
            "table spectrum, {:?} drag: P {:.2} W, {} components, estimated {:.2e}, actual {:?}",
            drag.model, q.response.mean_power_w, q.components, q.quadrature_error_rel, actual
        );
        assert!(q.converged);
        for k in 0..6 {
            assert!(
                actual[k] <= est[k] + 1e-6,
                "{k}: {} > {}",
                actual[k],
                est[k]
            );
        }
    }
}

#[test]
fn analytic_quadrature_reproduces_m0() {
    let b = spamd();
    for s in [
        jonswap(2.0, 10.0, 3.3),
        pm(1.5, 7.0),
        jonswap(3.0, 12.0, 7.0),
    ] {
        let m0 = s.variance_m2();
        let hs = s.hs_m();
        assert!((m0 - hs * hs / 16.0).abs() < 1e-15);
        let settings = SpectralQuadrature::default();
        // The starting grid alone (no response involved): S times a flat
        // transfer function integrates to m0 minus the tails left out.
        let g = QuadratureGrid::initial(&s, &settings, None).unwrap();
        let (lo, hi) = g.span_rad_s();
        let inside = s.cumulative_fraction(hi) - s.cumulative_fraction(lo);
        assert!(
            (inside - (1.0 - settings.tail_fraction)).abs() < 1e-9,
            "{inside}"
        );
        let rel = |grid: &QuadratureGrid| {
            (grid.sea(&s).unwrap().raw_variance_m2 / (m0 * inside) - 1.0).abs()
        };
        eprintln!(
            "starting grid: {} components, m0 rel error {:.2e}; bisected {:.2e}",
            g.len(),
            rel(&g),
            rel(&g.refined())
        );
        assert!(rel(&g.refined()) < 1e-6);
        // The converged grid, refined for a response, keeps it.
        let q = converged(&b, &s, &DESIGN, &off(), &settings);
        let total = q.sea.raw_variance_m2 / m0 + q.tail_variance_fraction;
        assert!((total - 1.0).abs() < 1e-6, "{total}");
        // The span only grows (to cover resonances), so less is left out.
        assert!(q.tail_variance_fraction <= settings.tail_fraction * (1.0 + 1e-9));
    }
}

#[test]
fn analytic_gauss_legendre_rules_are_exact_to_degree_2n_minus_1() {
    for n in 1..=MAX_POINTS_PER_PANEL {
        let (x, w) = gauss_legendre(n);
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-13);
        assert!(x.windows(2).all(|p| p[1] > p[0]) && w.iter().all(|&v| v > 0.0));
        for d in 0..2 * n {
            let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d as i32)).sum();
            let exact = if d % 2 == 1 {
                0.0
            } else {
                2.0 / (d as f64 + 1.0)
            };
            assert!(
                (got - exact).abs() < 1e-13,
                "n={n} degree {d}: {got} vs {exact}"
            );
        }
    }
}

#[test]
fn prop_fixed_grid_for_an_optimiser() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let settings = SpectralQuadrature::default();
    let drag = SeaDragSettings::default();
    let grid = grid_for(
        &b,
        multipole(),
        &s,
        &DESIGN,
        &drag,
        DepthFactor::GroupVelocity,
        &settings,
        None,
    )
    .unwrap();
    assert_eq!(grid.refined().len(), 2 * grid.len());
    // The grid reproduces the converged value at the seed design exactly.
    let q = converged(&b, &s, &DESIGN, &drag, &settings);
    assert_eq!(q.grid, grid);
    assert_eq!(q.sea.omegas_rad_s(), grid.omegas_rad_s());
    let seed = grid_error(
        &grid,
        &b,
        multipole(),
        &s,
        &DESIGN,
        &drag,
        DepthFactor::GroupVelocity,
    )
    .unwrap();
    assert!((seed.response.mean_power_w / q.response.mean_power_w - 1.0).abs() < 1e-9);
    assert!(seed.error_rel <= settings.rel_tol, "{}", seed.error_rel);
    // At another design the fixed grid's error is estimated honestly.
    for pto in [
        PtoSettings {
            stiffness_n_m: 3.0e5,
            damping_n_s_m: 2.0e5,
            tether_length_m: 17.0,
        },
        PtoSettings {
            damping_n_s_m: 8.0e3,
            ..DESIGN
        },
    ] {
        let check = grid_error(
            &grid,
            &b,
            multipole(),
            &s,
            &pto,
            &drag,
            DepthFactor::GroupVelocity,
        )
        .unwrap();
        let brute = brute_force(&b, &s, &pto, &drag);
        let actual = rel_diffs(&check.response, &brute);
        let est = estimates(&check.errors);
        eprintln!(
            "fixed grid of {} components at K {:.0} B {:.0}: estimated {:.2e}, actual {:?}",
            check.components, pto.stiffness_n_m, pto.damping_n_s_m, check.error_rel, actual
        );
        for k in 0..6 {
            assert!(
                actual[k] <= est[k] + 1e-6,
                "quantity {k}: {} > {}",
                actual[k],
                est[k]
            );
        }
    }
}

#[test]
fn prop_table_source_is_restricted_to_its_range() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let table = crate::hydro::table::HydroTable::paper_panel();
    let range = table.range_rad_s();
    let settings = SpectralQuadrature::default();
    let run = |r| {
        converged_sea_response(
            &b,
            table,
            &s,
            &DESIGN,
            &off(),
            DepthFactor::GroupVelocity,
            &settings,
            r,
        )
    };
    // Without the range the tail nodes fall outside the table.
    assert!(matches!(
        run(None),
        Err(crate::ModelError::OutOfRange { .. })
    ));
    let q = run(Some(range)).unwrap();
    let (lo, hi) = q.grid.span_rad_s();
    assert!(lo >= range.0 && (hi - range.1).abs() < 1e-12);
    let outside = s.cumulative_fraction(lo) + 1.0 - s.cumulative_fraction(range.1);
    assert!((q.tail_variance_fraction - outside).abs() < 1e-9);
    assert!(q.truncation_error_rel > 0.0);
    let mp = converged(&b, &s, &DESIGN, &off(), &settings);
    let rel = (q.response.mean_power_w / mp.response.mean_power_w - 1.0).abs();
    eprintln!(
        "panel table on [{}, {}] rad/s: P = {:.1} W ({:?}, truncation {:.2e}, total {:.2e}, \
         {:.2e} of the variance outside); multipole {:.1} W, rel diff {rel:.2e}",
        range.0,
        range.1,
        q.response.mean_power_w,
        q.status,
        q.truncation_error_rel,
        q.quadrature_error_rel,
        q.tail_variance_fraction,
        mp.response.mean_power_w
    );
    // The panel table agrees with the multipole to its stated accuracy
    // (0.3 % on excitation, 0.5 % on damping) plus the truncation.
    assert!(rel < 1e-2 + q.truncation_error_rel, "{rel}");
    // A range that misses the spectrum is refused.
    assert!(run(Some((20.0, 30.0))).is_err());
}

#[test]
fn prop_component_cap_is_a_status() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let settings = SpectralQuadrature {
        rel_tol: 1e-9,
        max_components: 200,
        ..SpectralQuadrature::default()
    };
    let q = converged(&b, &s, &DESIGN, &off(), &settings);
    assert_eq!(q.status, QuadratureStatus::ComponentCap);
    assert!(!q.converged);
    assert!(q.components <= 200);
    assert!(q.quadrature_error_rel > 1e-9 && q.quadrature_error_rel < 1e-2);
}

#[test]
fn rejects_bad_quadrature_settings() {
    let d = SpectralQuadrature::default();
    assert!(d.validate().is_ok());
    let bad = [
        SpectralQuadrature { rel_tol: 0.0, ..d },
        SpectralQuadrature {
            rel_tol: f64::NAN,
            ..d
        },
        SpectralQuadrature { rel_tol: 0.9, ..d },
        SpectralQuadrature {
            tail_fraction: 0.0,
            ..d
        },
        SpectralQuadrature {
            tail_fraction: 0.5,
            ..d
        },
        SpectralQuadrature {
            initial_panels: 0,
            ..d
        },
        SpectralQuadrature {
            points_per_panel: 0,
            ..d
        },
        SpectralQuadrature {
            points_per_panel: 17,
            ..d
        },
        SpectralQuadrature {
            max_panel_ratio: 1.0,
            ..d
        },
        SpectralQuadrature {
            max_components: 63,
            ..d
        },
    ];
    for s in bad {
        match s.validate() {
            Err(crate::ModelError::InvalidInput { field, .. }) => {
                assert!(field.starts_with("quadrature."), "{field}")
            }
            other => panic!("{s:?}: {other:?}"),
        }
    }
    assert!(QuadratureGrid::new(vec![1.0], 4).is_err());
    assert!(QuadratureGrid::new(vec![1.0, 0.5], 4).is_err());
    assert!(QuadratureGrid::new(vec![0.5, 1.0], 0).is_err());
    // A grid is validated when deserialised.
    let g = QuadratureGrid::new(vec![0.5, 1.0, 2.0], 4).unwrap();
    let text = serde_json::to_string(&g).unwrap();
    assert_eq!(serde_json::from_str::<QuadratureGrid>(&text).unwrap(), g);
    assert!(serde_json::from_str::<QuadratureGrid>(
        r#"{"edges_rad_s": [1.0, 0.5], "points_per_panel": 4}"#
    )
    .is_err());
    // Serde: missing fields take the documented defaults.
    let s: SpectralQuadrature = serde_json::from_str(r#"{"rel_tol": 1e-4}"#).unwrap();
    assert_eq!(s, SpectralQuadrature { rel_tol: 1e-4, ..d });
}

/// Components and time per converged evaluation (cargo test --release -p
/// spamd-model timing_converged -- --ignored --nocapture).
#[test]
#[ignore]
fn timing_converged_evaluation() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    for drag in [off(), SeaDragSettings::default()] {
        for tol in [1e-2, 1e-3, 1e-4, 1e-5] {
            let settings = SpectralQuadrature {
                rel_tol: tol,
                max_components: 8192,
                ..SpectralQuadrature::default()
            };
            let q = converged(&b, &s, &DESIGN, &drag, &settings);
            let reps = 20;
            let t = std::time::Instant::now();
            for _ in 0..reps {
                std::hint::black_box(converged(&b, &s, &DESIGN, &drag, &settings));
            }
            let per = t.elapsed() / reps;
            // What an optimiser pays per objective on the fixed grid.
            let sea = q.grid.sea(&s).unwrap();
            let t = std::time::Instant::now();
            for _ in 0..reps {
                std::hint::black_box(
                    solve_sea_response(
                        &b,
                        &q.hydro,
                        &sea,
                        &DESIGN,
                        &drag,
                        DepthFactor::GroupVelocity,
                    )
                    .unwrap(),
                );
            }
            let fixed = t.elapsed() / reps;
            eprintln!(
                "{:?} drag, rel_tol {tol:e}: {} components, {} passes, estimated {:.2e}, P {:.3} W; \
                 {per:?} per converged evaluation, {fixed:?} per evaluation on the fixed grid",
                drag.model, q.components, q.iterations, q.quadrature_error_rel, q.response.mean_power_w
            );
        }
    }
}

#[test]
fn prop_fast_tail_frequencies_match_the_bisection() {
    for s in [
        jonswap(2.0, 10.0, 3.3),
        jonswap(3.0, 12.0, 7.0),
        jonswap(1.0, 6.0, 20.0),
        pm(1.5, 7.0),
    ] {
        for tail in [1e-6, 1e-4, 1e-2, 0.1, 0.5] {
            let t = std::time::Instant::now();
            let fast = super::quadrature::tail_frequencies_rad_s(&s, tail).unwrap();
            let dt = t.elapsed();
            let slow = s.tail_frequencies_rad_s(tail).unwrap();
            eprintln!("tail {tail:e}: {fast:?} vs {slow:?} in {dt:?}");
            // 1e-8: the upper tail of a 1e-6 fraction is flat to rounding
            // (1 - F ~ 5e-7 known to 2e-10 relative); edges need ~1e-6.
            assert!((fast.0 / slow.0 - 1.0).abs() < 1e-8 && (fast.1 / slow.1 - 1.0).abs() < 1e-8);
        }
    }
}

/// The sweep behind the defaults' claim in the module docs (64 cases; about
/// a minute): cargo test --release -p spamd-model xval_error_estimate_sweep
/// -- --ignored --nocapture.
#[test]
#[ignore]
fn xval_error_estimate_sweep() {
    let designs = [
        DESIGN,
        PtoSettings {
            stiffness_n_m: 3.0e5,
            damping_n_s_m: 2.0e5,
            tether_length_m: 17.0,
        },
        PtoSettings {
            damping_n_s_m: 8.0e3,
            ..DESIGN
        },
        PtoSettings {
            stiffness_n_m: 5.0e4,
            damping_n_s_m: 3.0e4,
            tether_length_m: 12.0,
        },
    ];
    let seas = [
        jonswap(2.0, 10.0, 3.3),
        pm(1.5, 7.0),
        jonswap(4.0, 14.0, 3.3),
        jonswap(0.5, 6.0, 3.3),
    ];
    let settings = SpectralQuadrature::default();
    let (mut worst_ratio, mut worst_actual): (f64, f64) = (0.0, 0.0);
    let mut components = Vec::new();
    for b in [spamd(), generic()] {
        for s in &seas {
            for pto in &designs {
                for drag in [off(), SeaDragSettings::default()] {
                    let q = converged(&b, s, pto, &drag, &settings);
                    let actual = rel_diffs(&q.response, &brute_force(&b, s, pto, &drag));
                    let est = estimates(&q.errors);
                    assert!(q.converged, "{:?}", q.status);
                    for k in 0..6 {
                        assert!(
                            actual[k] <= est[k] + 1e-6,
                            "{k}: {} > {}",
                            actual[k],
                            est[k]
                        );
                        worst_ratio = worst_ratio.max(actual[k] / est[k]);
                        worst_actual = worst_actual.max(actual[k]);
                    }
                    components.push(q.components);
                }
            }
        }
    }
    components.sort_unstable();
    eprintln!(
        "{} cases: actual / estimated at most {worst_ratio:.3}, actual at most {worst_actual:.2e}, \
         components median {} max {}",
        components.len(),
        components[components.len() / 2],
        components[components.len() - 1]
    );
}
