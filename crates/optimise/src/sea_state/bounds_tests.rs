//! Tests of the constrained spectral bounds: one component against the
//! regular-wave bounds, the unconstrained closed form, the limits met at the
//! solution, and passive <= reactive <= any-force in sea states.

use std::f64::consts::{PI, SQRT_2};

use nalgebra::Vector3;

use super::*;
use crate::constrained::reactive::Plant;
use crate::constrained::{any_force_optimum, reactive_optimum, ConstrainedSettings, SolveStatus};
use spamd_model::limits::{LimitName, Limits, SeaStatistic};
use spamd_model::sea::{
    discretise, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind, SeaComponent,
    SeaDragModel, Spectrum, SpectrumShape,
};
use spamd_model::{
    BuoySpec, Complex, DragModel, DragSettings, Environment, HydroSource, HydroTable,
};

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

fn coefficients(sea: &DiscreteSea) -> Vec<HydroCoefficients> {
    let t = HydroTable::paper_panel();
    sea.omegas_rad_s()
        .iter()
        .map(|&w| t.coefficients(w).unwrap())
        .collect()
}

fn sea(shape: SpectrumShape, hs: f64, tp: f64, n: usize) -> (DiscreteSea, Vec<HydroCoefficients>) {
    let s = Spectrum::Parametric(ParametricSpectrum::new(shape, hs, tp, PeriodKind::Peak).unwrap());
    let grid = FrequencyGrid::uniform(0.3, 2.0, n).unwrap();
    let d = discretise(&s, &grid, Normalisation::AsIs).unwrap();
    let h = coefficients(&d);
    (d, h)
}

/// Three components, only the middle one (omega, a) nonzero.
fn single(omega: f64, a: f64) -> (DiscreteSea, Vec<HydroCoefficients>) {
    let comp = |w: f64, amp: f64| SeaComponent {
        omega_rad_s: w,
        width_rad_s: 0.05,
        density_m2_s_rad: amp * amp / (2.0 * 0.05),
        amplitude_m: amp,
    };
    let d = DiscreteSea {
        components: vec![
            comp(omega - 0.05, 0.0),
            comp(omega, a),
            comp(omega + 0.05, 0.0),
        ],
        spectrum_variance_m2: 0.5 * a * a,
        raw_variance_m2: 0.5 * a * a,
        variance_m2: 0.5 * a * a,
        normalisation: Normalisation::AsIs,
    };
    let h = coefficients(&d);
    (d, h)
}

fn off() -> SeaDragSettings {
    SeaDragSettings::with_model(SeaDragModel::Off)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// kappa of one component at omega: sigma_dot / sigma = omega, so
/// Tz = 2 pi / omega and kappa = sqrt(2 ln max(T omega / (2 pi), 2)).
fn single_kappa(statistic: SeaStatistic, omega: f64) -> f64 {
    match statistic {
        SeaStatistic::Significant => 2.0,
        SeaStatistic::MostProbableMaximum { duration_s } => {
            (2.0 * (duration_s * omega / (2.0 * PI)).max(2.0).ln()).sqrt()
        }
    }
}

/// The regular-wave limits equivalent to `sea` limits for one component:
/// sigma = |q| / sqrt 2, so kappa sigma <= L  <=>  |q| <= sqrt(2) L / kappa
/// (Significant, kappa = 2: |q| <= L / sqrt 2; 2 sigma = sqrt(2) |q|). The
/// buoy-fixed bounds (taut, submerged, off-bed) are matched through their
/// margins: bound' = bound sqrt(2) / kappa, margin' = bound - bound'.
fn regular_limits(b: &Buoy, l: &Limits, kappa: f64) -> Limits {
    let f = SQRT_2 / kappa;
    let scale = |v: Option<f64>| v.map(|x| x * f);
    let d = b.spec.submergence_m;
    let margin = |m: Option<f64>, bound: f64| m.map(|m| bound - (bound - m) * f);
    Limits {
        max_stroke_m: scale(l.max_stroke_m),
        max_surge_m: scale(l.max_surge_m),
        max_heave_m: scale(l.max_heave_m),
        max_pitch_rad: scale(l.max_pitch_rad),
        max_pto_force_n: scale(l.max_pto_force_n),
        taut_margin_n: margin(l.taut_margin_n, b.pretension_n),
        surface_margin_m: margin(l.surface_margin_m, d),
        bed_margin_m: l
            .bed_margin_m
            .and_then(|m| spamd_model::limits::bed_gap_m(b).map(|g| margin(Some(m), g).unwrap())),
    }
}

fn regular_wave(a: f64) -> WaveCase {
    WaveCase {
        amplitude_m: a,
        drag: DragSettings::with_model(DragModel::Off),
        ..WaveCase::default()
    }
}

fn exact() -> ConstrainedSettings {
    ConstrainedSettings {
        socp_shortcut: false,
        ..ConstrainedSettings::default()
    }
}

#[test]
fn analytic_one_component_reactive_matches_regular_wave_bound() {
    // One nonzero component (a, omega): the sea-state reactive bound at
    // fixed L is the regular-wave SOCP with each limit L mapped to
    // sqrt(2) L / kappa (Significant: kappa = 2; most probable maximum in
    // T: kappa = sqrt(2 ln(T omega / 2 pi)), Tz = 2 pi / omega exactly),
    // and the sea dual dP/dL is the regular one times sqrt(2) / kappa.
    let b = spamd();
    let cases = [
        (
            0.6,
            1.0,
            SeaStatistic::Significant,
            Limits {
                max_stroke_m: Some(0.6),
                max_pto_force_n: Some(4e5),
                ..Limits::admissible()
            },
        ),
        (
            0.9,
            0.8,
            SeaStatistic::default(),
            Limits {
                max_stroke_m: Some(1.0),
                ..Limits::admissible()
            },
        ),
        (
            0.45,
            1.2,
            SeaStatistic::Significant,
            Limits {
                max_heave_m: Some(0.8),
                max_pitch_rad: Some(0.1),
                ..Limits::none()
            },
        ),
        (
            0.45,
            1.2,
            SeaStatistic::Significant,
            Limits {
                max_heave_m: Some(24.0),
                max_pitch_rad: Some(3.0),
                ..Limits::none()
            },
        ),
    ];
    for (omega, a, statistic, limits) in cases {
        let (d, h) = single(omega, a);
        let kappa = single_kappa(statistic, omega);
        let reg_limits = regular_limits(&b, &limits, kappa);
        let l = 20.0;
        let sl = SeaLimits { limits, statistic };
        let r = sea_reactive_bound(
            &b,
            &h,
            &d,
            &off(),
            Tether::Fixed { length_m: l },
            &sl,
            &exact(),
        )
        .unwrap();
        let g = reactive_optimum(&b, &h[1], &regular_wave(a), l, &reg_limits, &exact()).unwrap();
        eprintln!(
            "omega {omega}: sea {:.6e} W ({:?}, {} rounds), regular {:.6e} W, active {:?}",
            r.power_w, r.status, r.fixed_point.iterations, g.power_w, g.active
        );
        // Both optimal, or both infeasible with the least-violation force.
        assert_eq!(r.status.is_optimal(), g.status.is_optimal());
        assert_eq!(r.status, g.status);
        assert!(
            rel(r.power_w, g.power_w) < 1e-6,
            "{} vs {}",
            r.power_w,
            g.power_w
        );
        let f = r.components[1].force_n;
        // The regular-wave SOCP runs at clarabel's default tolerance (1e-8):
        // at a constrained optimum the power is quadratic in a force error
        // along the cone's boundary, so the forces agree only to about
        // sqrt(1e-8) = 1e-4 while the powers agree to 1e-6.
        assert!(
            (f - g.force_n).norm() < 1e-3 * g.force_n.norm(),
            "force {f} vs {}",
            g.force_n
        );
        assert!(r.components[0].power_w.abs() < 1e-12 && r.components[2].power_w.abs() < 1e-12);
        for (s, k) in r.statistic_factors.iter().zip(std::iter::repeat(kappa)) {
            assert!(rel(*s, k) < 1e-9, "kappa {s} vs {k}");
        }
        for (sv, gv) in r.limits.iter().zip(&g.limits) {
            assert_eq!(sv.name, gv.name);
            // Ratios to the force accuracy of the regular-wave SOCP (above).
            assert!((sv.ratio - gv.ratio).abs() < 1e-3, "{sv:?} {gv:?}");
            let (Some(sd), Some(gd)) = (sv.dual_w_per_unit, gv.dual_w_per_unit) else {
                assert!(!g.status.is_optimal());
                continue;
            };
            let want = gd * SQRT_2 / kappa;
            assert!(
                // Interior-point duals at the regular-wave solver's 1e-8
                // gap: about 3e-4 relative with two active cones (see
                // xval_sea_dual_matches_finite_difference), and inactive
                // ones zero to a few 1e-6 of the scale P / limit.
                (sd - want).abs() <= 1e-3 * want.abs() + 1e-5 * g.power_w / sv.limit,
                "{:?}: dual {sd} vs {want}",
                sv.name
            );
        }
    }
}

#[test]
fn analytic_one_component_any_force_matches_regular_wave_bound() {
    // As above for the 3-DOF actuator (amplitude limits only), drag off.
    let b = spamd();
    let cases = [
        (
            0.6,
            1.0,
            SeaStatistic::Significant,
            Limits {
                max_stroke_m: Some(0.6),
                max_pitch_rad: Some(0.1),
                ..Limits::admissible()
            },
        ),
        (
            0.9,
            0.8,
            SeaStatistic::default(),
            Limits {
                max_stroke_m: Some(1.0),
                ..Limits::admissible()
            },
        ),
        (
            0.45,
            1.2,
            SeaStatistic::Significant,
            Limits {
                max_heave_m: Some(0.8),
                max_surge_m: Some(0.5),
                ..Limits::none()
            },
        ),
    ];
    for (omega, a, statistic, limits) in cases {
        let (d, h) = single(omega, a);
        let kappa = single_kappa(statistic, omega);
        let reg_limits = regular_limits(&b, &limits, kappa);
        let sl = SeaLimits { limits, statistic };
        let r = sea_any_force_bound(&b, &h, &d, &off(), &sl, &exact()).unwrap();
        let g = any_force_optimum(&b, &h[1], &regular_wave(a), &reg_limits, &exact()).unwrap();
        eprintln!(
            "omega {omega}: sea any-force {:.6e} W ({:?}), regular {:.6e} W, active {:?}",
            r.power_w, r.status, g.power_w, g.active
        );
        assert!(r.status.is_optimal() && g.status.is_optimal());
        assert!(
            rel(r.power_w, g.power_w) < 1e-6,
            "{} vs {}",
            r.power_w,
            g.power_w
        );
        for (sv, gv) in r.limits.iter().zip(&g.limits) {
            assert_eq!(sv.name, gv.name);
            // The motion along flat directions of the optimum (the free
            // pitch, inactive limits) to the regular-wave solver's accuracy.
            assert!((sv.ratio - gv.ratio).abs() < 1e-3, "{sv:?} {gv:?}");
            if gv.active {
                assert!(sv.active, "{sv:?} {gv:?}");
            }
        }
    }
}

/// The statistics of the limits `names`, recomputed from component
/// phasors (omega_i, a_i, u_i, f_i): X_i = u_i / (j omega_i), the limit's
/// map (relative to the component's surface elevation where it says so) or
/// the force f_i; sigma^2 = sum 1/2 |q_i|^2, sigma_dot^2 = sum 1/2
/// omega_i^2 |q_i|^2.
fn recomputed(
    b: &Buoy,
    names: &[LimitName],
    statistic: SeaStatistic,
    components: &[(f64, f64, Vector3<Complex>, Complex)],
) -> Vec<f64> {
    let lever = b.pitch_lever_m();
    names
        .iter()
        .map(|&name| {
            let (mut m0, mut m2) = (0.0, 0.0);
            for &(w, a, u, f) in components {
                let x = u.map(|v| v / Complex::new(0.0, w));
                let q = name.map(lever).phasor(&x, a, f);
                m0 += 0.5 * q.norm_sqr();
                m2 += 0.5 * w * w * q.norm_sqr();
            }
            statistic.amplitude(m0.sqrt(), m2.sqrt())
        })
        .collect()
}

#[test]
fn analytic_unconstrained_reactive_is_sum_of_component_optima() {
    // No limits, drag off: each component's force is free, so the bound at
    // L is sum_i |v0_i|^2 / (8 Re G_i) (SPEC 9.1), maximised over L.
    let b = spamd();
    let (d, h) = sea(SpectrumShape::Jonswap { gamma: 3.3 }, 2.0, 10.0, 24);
    let tether = Tether::Range {
        min_m: 5.0,
        max_m: 45.0,
    };
    let s = ConstrainedSettings {
        tether_scan_points: 20,
        tether_refine_iterations: 30,
        ..ConstrainedSettings::default()
    };
    let r = sea_reactive_bound(&b, &h, &d, &off(), tether, &SeaLimits::default(), &s).unwrap();
    let closed = |l: f64| {
        let pto = PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: 0.0,
            tether_length_m: l,
        };
        h.iter()
            .zip(&d.components)
            .map(|(hy, c)| {
                let sys = LinearSystem::new(&b, hy, &pto, c.amplitude_m);
                let p = Plant::new(&sys, c.amplitude_m, 0.0, 0.0).unwrap();
                p.v0.norm_sqr() / (8.0 * p.g.re)
            })
            .sum::<f64>()
    };
    let at = closed(r.tether_length_m);
    eprintln!(
        "unconstrained reactive {:.6e} W at L = {:.4} m (closed form {:.6e} W), {} lengths",
        r.power_w, r.tether_length_m, at, r.length_evaluations
    );
    assert_eq!(r.status, SolveStatus::Solved);
    assert!(rel(r.power_w, at) < 1e-9);
    // The best L: no finer scan of the closed form beats it.
    for k in 0..=200 {
        let l = 5.0 + 40.0 * k as f64 / 200.0;
        assert!(closed(l) <= r.power_w * (1.0 + 1e-9), "L = {l}");
    }
    // Its impedance depends on frequency (one (K, B) cannot realise it).
    let ks: Vec<f64> = r.components.iter().map(|c| c.pto_stiffness_n_m).collect();
    let spread =
        ks.iter().cloned().fold(f64::MIN, f64::max) - ks.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 1e-3 * ks.iter().map(|k| k.abs()).fold(0.0, f64::max));
}

#[test]
fn prop_passive_below_reactive_below_any_force_in_sea_states() {
    // Several sea states, both buoys, drag off and stochastic, physical
    // admissibility plus a stroke limit (most probable maximum in 3 h):
    // the passive optimum under the limits (one (K, B, L)) <= the reactive
    // bound (a force per component) <= the any-force bound; the bounds'
    // statistics, recomputed from their component phasors, meet the limits;
    // with stochastic drag the reactive dampers are the solution's own.
    let cases = [
        (SpectrumShape::Jonswap { gamma: 3.3 }, 2.0, 10.0),
        (SpectrumShape::PiersonMoskowitz, 1.0, 6.0),
        (SpectrumShape::Jonswap { gamma: 3.3 }, 4.0, 14.0),
        (SpectrumShape::PiersonMoskowitz, 3.0, 8.0),
    ];
    // The bound must be global in L to bound the passive optimum: the
    // SPAMD's reactive bound in the Hs 2 m, Tp 10 s sea under the surface
    // clearance alone has a peak about 2 m wide at L = 10 m (2.49e5 W,
    // against 1.04e5 W at 8 m and 0.89e5 W at 12 m) that 12 scan points
    // over 5-45 m miss and the constrained sea-state search finds
    // (2.37e5 W at L = 9.97 m).
    let s = ConstrainedSettings {
        tether_scan_points: 41,
        tether_refine_iterations: 20,
        ..ConstrainedSettings::default()
    };
    let t0 = std::time::Instant::now();
    for (bi, b) in [spamd(), generic()].iter().enumerate() {
        let problem = crate::passive::Problem::paper(b);
        for &(shape, hs, tp) in &cases {
            // The stroke limit on every case; physical admissibility alone
            // on the milder seas (where no limit need bind).
            let strokes = [Some(0.25 * hs + 0.5), None];
            let runs = if hs <= 2.0 {
                &strokes[..]
            } else {
                &strokes[..1]
            };
            for (model, &stroke) in [SeaDragModel::Off, SeaDragModel::Stochastic]
                .into_iter()
                .flat_map(|m| runs.iter().map(move |s| (m, s)))
            {
                let (d, h) = sea(shape, hs, tp, 14);
                let drag = SeaDragSettings::with_model(model);
                let sl = SeaLimits {
                    limits: Limits {
                        max_stroke_m: stroke,
                        ..Limits::admissible()
                    },
                    statistic: SeaStatistic::default(),
                };
                let bounds = sea_bounds(b, &h, &d, &drag, problem.tether, &sl, &s).unwrap();
                let passive = optimise_sea_state_admissible(
                    b,
                    &h,
                    &d,
                    &drag,
                    DepthFactor::GroupVelocity,
                    &problem,
                    &SeaStateSettings::default(),
                    &sl,
                )
                .unwrap();
                let (r, a) = (&bounds.reactive, &bounds.any_force);
                let pp = passive.optimum.response.mean_power_w;
                let viol = passive.admissibility.violation();
                eprintln!(
                    "buoy {bi} {shape:?} Hs {hs} Tp {tp} {model:?} stroke {stroke:?}: passive {pp:.4e} W \
                     (admissible {}, violation {viol:.1e}), reactive {:.4e} W ({:?}, L {:.2}, \
                     {} rounds), any-force {:.4e} W ({:?}), active {:?}",
                    passive.admissibility.admissible,
                    r.power_w,
                    r.status,
                    r.tether_length_m,
                    r.fixed_point.iterations,
                    a.power_w,
                    a.status,
                    r.limits
                        .iter()
                        .filter(|l| l.active)
                        .map(|l| l.name)
                        .collect::<Vec<_>>()
                );
                assert!(r.status.is_optimal(), "{:?}", r.status);
                assert!(a.status.is_optimal(), "{:?}", a.status);
                if passive.admissibility.admissible {
                    // A passive design meets its limits within its own
                    // violation; its power can exceed the bound by about
                    // twice that (power ~ amplitude^2).
                    assert!(
                        pp <= r.power_w * (1.0 + 2.0 * viol + 1e-6),
                        "{pp} > {}",
                        r.power_w
                    );
                }
                assert!(
                    r.power_w <= a.power_w * (1.0 + 1e-6),
                    "{} > {}",
                    r.power_w,
                    a.power_w
                );
                // No limit binds: the reactive bound is at least the
                // unconstrained passive optimum (one (K, B, L) is one
                // choice of the per-component forces).
                if r.limits.iter().all(|l| !l.active) {
                    let free = passive
                        .unconstrained
                        .as_ref()
                        .map_or(pp, |u| u.0.response.mean_power_w);
                    assert!(r.power_w >= free * (1.0 - 1e-6), "{} < {free}", r.power_w);
                }
                // The limits, recomputed from the phasors.
                let names: Vec<LimitName> = r.limits.iter().map(|l| l.name).collect();
                let phasors: Vec<_> = r
                    .components
                    .iter()
                    .map(|c| (c.omega_rad_s, c.amplitude_m, c.velocity, c.force_n))
                    .collect();
                for (lv, v) in r
                    .limits
                    .iter()
                    .zip(recomputed(b, &names, sl.statistic, &phasors))
                {
                    assert!(rel(lv.value, v) < 1e-9, "{lv:?} vs {v}");
                    assert!(v / lv.limit <= 1.0 + 1e-6, "{lv:?}");
                }
                let names: Vec<LimitName> = a.limits.iter().map(|l| l.name).collect();
                assert!(names.iter().all(|n| n.is_amplitude()));
                let zero = Complex::new(0.0, 0.0);
                let phasors: Vec<_> = a
                    .components
                    .iter()
                    .map(|c| (c.omega_rad_s, c.amplitude_m, c.velocity, zero))
                    .collect();
                for (lv, v) in a
                    .limits
                    .iter()
                    .zip(recomputed(b, &names, sl.statistic, &phasors))
                {
                    assert!(rel(lv.value, v) < 1e-9, "any-force {lv:?} vs {v}");
                    assert!(v / lv.limit <= 1.0 + 1e-6, "any-force {lv:?}");
                }
                if model == SeaDragModel::Stochastic {
                    let c = spamd_model::sea::STOCHASTIC_DRAG_FACTOR
                        * 0.5
                        * b.env.rho_kg_m3
                        * b.spec.drag_coefficient
                        * PI
                        * b.radius_m().powi(2);
                    for k in 0..2 {
                        let got = c * r.rms_velocity_m_s[k];
                        assert!(rel(r.drag_damping_n_s_m[k], got) < 1e-6);
                    }
                }
            }
        }
    }
    eprintln!("prop cases: {:.2} s", t0.elapsed().as_secs_f64());
}

#[test]
fn regress_rejects_invalid_input() {
    let b = spamd();
    let (d, h) = sea(SpectrumShape::PiersonMoskowitz, 1.0, 8.0, 8);
    let tether = Tether::Fixed { length_m: 20.0 };
    let s = ConstrainedSettings::default();
    let sl = SeaLimits::default();
    assert!(sea_bounds(&b, &h[1..], &d, &off(), tether, &sl, &s).is_err());
    let bad = SeaLimits {
        limits: Limits {
            max_stroke_m: Some(-1.0),
            ..Limits::none()
        },
        ..sl
    };
    assert!(sea_bounds(&b, &h, &d, &off(), tether, &bad, &s).is_err());
    let zero = d.scaled(0.0);
    assert!(sea_bounds(&b, &h, &zero, &off(), tether, &sl, &s).is_err());
}

#[test]
fn xval_sea_dual_matches_finite_difference() {
    // Two active limits (heave, pitch) on one component: the shadow price
    // of the heave statistic against a central difference of the bound
    // (step 1e-4 of the limit; the polished powers are exact to about
    // 1e-12 relative and the difference's truncation error is O(1e-8), so
    // the difference is good to about 1e-6 relative).
    let b = spamd();
    let (d, h) = single(0.45, 1.2);
    let solve = |heave: f64| {
        let sl = SeaLimits {
            limits: Limits {
                max_heave_m: Some(heave),
                max_pitch_rad: Some(3.0),
                ..Limits::none()
            },
            statistic: SeaStatistic::Significant,
        };
        sea_reactive_bound(
            &b,
            &h,
            &d,
            &off(),
            Tether::Fixed { length_m: 20.0 },
            &sl,
            &exact(),
        )
        .unwrap()
    };
    let (l, e) = (24.0, 24.0e-4);
    let r = solve(l);
    assert!(r.limits.iter().all(|v| v.active));
    let fd = (solve(l + e).power_w - solve(l - e).power_w) / (2.0 * e);
    let dual = r.limits[0].dual_w_per_unit.unwrap();
    eprintln!("heave dual {dual:.6e} W/m, central difference {fd:.6e} W/m");
    assert!(rel(dual, fd) < 1e-5, "{dual} vs {fd}");
}

/// The measured case of SPEC 10.10 (run with `--ignored --nocapture`): the
/// paper SPAMD in JONSWAP Hs 2 m, Tp 10 s, gamma 3.3 on the 36 geometric
/// bins 0.25-2 rad/s of studies/examples/site-annual-energy.json, physical
/// admissibility (most probable maximum in 3 h), stochastic drag, default
/// settings (40 lengths + 30 golden-section steps).
#[test]
#[ignore]
fn regress_measure_jonswap_hs2_tp10_spamd() {
    let b = spamd();
    let centres: Vec<f64> = (0..36).map(|i| 0.25 * 8f64.powf(i as f64 / 35.0)).collect();
    let grid = FrequencyGrid::from_centres(&centres).unwrap();
    let s = Spectrum::Parametric(
        ParametricSpectrum::new(
            SpectrumShape::Jonswap { gamma: 3.3 },
            2.0,
            10.0,
            PeriodKind::Peak,
        )
        .unwrap(),
    );
    let d = discretise(&s, &grid, Normalisation::AsIs).unwrap();
    let h = coefficients(&d);
    let drag = SeaDragSettings::default();
    let sl = SeaLimits {
        limits: Limits::admissible(),
        statistic: SeaStatistic::default(),
    };
    let problem = crate::passive::Problem::paper(&b);
    let settings = ConstrainedSettings::default();
    let t = std::time::Instant::now();
    let r = sea_reactive_bound(&b, &h, &d, &drag, problem.tether, &sl, &settings).unwrap();
    let tr = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let a = sea_any_force_bound(&b, &h, &d, &drag, &sl, &settings).unwrap();
    let ta = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let p = optimise_sea_state_admissible(
        &b,
        &h,
        &d,
        &drag,
        DepthFactor::GroupVelocity,
        &problem,
        &SeaStateSettings::default(),
        &sl,
    )
    .unwrap();
    let tp = t.elapsed().as_secs_f64();
    eprintln!(
        "passive {:.1} W ({:?}, admissible {}, {:?}) in {tp:.2} s",
        p.optimum.response.mean_power_w, p.optimum.pto, p.admissibility.admissible, p.headline
    );
    eprintln!("passive checks {:?}", p.admissibility.checks);
    eprintln!(
        "reactive {:.1} W ({:?}, L {:.3} m, {} lengths, {} cone solves, fixed point {:?}, dampers {:?}) in {tr:.2} s",
        r.power_w, r.status, r.tether_length_m, r.length_evaluations, r.cone_solves, r.fixed_point, r.drag_damping_n_s_m
    );
    eprintln!(
        "reactive limits {:?} kappa {:?}",
        r.limits, r.statistic_factors
    );
    for c in &r.components {
        eprintln!(
            "  omega {:.3} a {:.4} P {:.1} B {:.4e} K {:.4e}",
            c.omega_rad_s, c.amplitude_m, c.power_w, c.pto_damping_n_s_m, c.pto_stiffness_n_m
        );
    }
    eprintln!(
        "any-force {:.1} W ({:?}, drag loss {:.1} W, rms {:?}, {} cone solves, fixed point {:?}) in {ta:.2} s",
        a.power_w, a.status, a.drag_loss_w, a.rms_velocity_m_s, a.cone_solves, a.fixed_point
    );
    eprintln!(
        "any-force limits {:?} kappa {:?}",
        a.limits, a.statistic_factors
    );
    assert!(p.optimum.response.mean_power_w <= r.power_w * (1.0 + 1e-6));
    assert!(r.power_w <= a.power_w * (1.0 + 1e-6));
}
