//! Tests of the constrained sub-problems: analytic optima, limit equality
//! and duals, bound ordering, infeasibility and the paper's worked example.

use super::reactive::Plant;
use super::*;
use spamd_model::power::DepthFactor;
use spamd_model::response::LinearSystem;
use spamd_model::{
    solve_response, Buoy, BuoySpec, Complex, DragModel, DragSettings, Environment,
    HydroCoefficients, HydroSource, HydroTable, PtoSettings, WaveCase,
};

const FREQS: [f64; 6] = [0.34, 0.5, 0.7, 0.9, 1.1, 1.4];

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

fn plant(b: &Buoy, h: &HydroCoefficients, l: f64) -> Plant {
    let pto = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m: l,
    };
    Plant::new(&LinearSystem::new(b, h, &pto, 0.1), 0.1, 0.0, 0.0).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn paper_range() -> Tether {
    Tether::Range {
        min_m: 5.0,
        max_m: 45.0,
    }
}

/// Coefficients with the damping replaced by its Haskind value for the
/// excitation, so the 1/k (heave) and 2/k (surge) limits hold exactly.
fn haskind(b: &Buoy, h: &HydroCoefficients) -> HydroCoefficients {
    let env = b.env;
    let d = DepthFactor::GroupVelocity.value(h.wavenumber_rad_m, b.spec.water_depth.metres());
    let c = h.omega_rad_s * h.wavenumber_rad_m / (env.rho_kg_m3 * env.g_m_s2 * env.g_m_s2 * d);
    HydroCoefficients {
        damping_surge_n_s_m: h.excitation_surge_n_m.norm_sqr() * c / 4.0,
        damping_heave_n_s_m: h.excitation_heave_n_m.norm_sqr() * c / 2.0,
        ..*h
    }
}

#[test]
fn analytic_reactive_unconstrained_is_complex_conjugate_optimum() {
    // dL_dot = v0 + G f, P = -1/2 Re{f conj(v0)} - 1/2 Re(G)|f|^2:
    // f* = -v0 / (2 Re G), P* = |v0|^2 / (8 Re G), Z_pto = conj(1/G).
    // Solved by clarabel (shortcut off), with and without limits that do
    // not bind.
    let b = spamd();
    let s = ConstrainedSettings {
        socp_shortcut: false,
        ..ConstrainedSettings::default()
    };
    let loose = Limits {
        max_stroke_m: Some(1e3),
        max_heave_m: Some(1e3),
        max_pto_force_n: Some(1e9),
        ..Limits::none()
    };
    let mut worst = [0.0f64; 4];
    for &w in &FREQS {
        let h = hydro(w);
        for l in [5.0, 17.0, 45.0] {
            let p = plant(&b, &h, l);
            assert!(p.g.re > 0.0);
            let p_star = p.v0.norm_sqr() / (8.0 * p.g.re);
            let f_star = -p.v0 / (2.0 * p.g.re);
            let z_star = (Complex::new(1.0, 0.0) / p.g).conj();
            for lim in [Limits::none(), loose] {
                let r = reactive_optimum(&b, &h, &wave(DragModel::Off), l, &lim, &s).unwrap();
                assert_eq!(r.status, SolveStatus::Solved);
                assert!(r.socp_iterations > 0 || lim.is_empty());
                let errs = [
                    rel(r.power_w, p_star),
                    (r.force_n - f_star).norm() / f_star.norm(),
                    rel(r.pto_damping_n_s_m, z_star.re),
                    rel(r.pto_stiffness_n_m, -w * z_star.im),
                ];
                for (k, e) in errs.iter().enumerate() {
                    worst[k] = worst[k].max(*e);
                }
                // Cross-check on the model: that impedance absorbs P*.
                let pto = PtoSettings {
                    stiffness_n_m: r.pto_stiffness_n_m,
                    damping_n_s_m: r.pto_damping_n_s_m.max(0.0),
                    tether_length_m: l,
                };
                let resp =
                    solve_response(&b, &h, &pto, 0.1, &DragSettings::with_model(DragModel::Off))
                        .unwrap();
                assert!(rel(resp.power.total_w, p_star) < 1e-6);
            }
        }
    }
    println!("reactive vs analytic, worst relative errors [P, f, B, K]: {worst:?}");
    assert!(worst.iter().all(|&e| e < 1e-6), "{worst:?}");
}

#[test]
fn analytic_any_force_unconstrained_is_three_over_k() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let mut worst_sum = 0.0f64;
    let mut worst_3k = 0.0f64;
    let mut table_3k = 0.0f64;
    for &w in &FREQS {
        let h = hydro(w);
        let f = [h.excitation_surge_n_m * 0.1, h.excitation_heave_n_m * 0.1];
        let expect = f[0].norm_sqr() / (8.0 * h.damping_surge_n_s_m)
            + f[1].norm_sqr() / (8.0 * h.damping_heave_n_s_m);
        let a = any_force_optimum(&b, &h, &wave(DragModel::Off), &Limits::none(), &s).unwrap();
        assert_eq!(a.status, SolveStatus::Solved);
        worst_sum = worst_sum.max(rel(a.power_w, expect));
        let r = constrained_frequency(
            &b,
            &h,
            &wave(DragModel::Off),
            Tether::Fixed { length_m: 17.0 },
            &Limits::none(),
            &s,
        )
        .unwrap();
        table_3k = table_3k.max(rel(r.any_force_rcw, r.capture_limits.total_rcw));
        // Haskind-consistent coefficients: exactly 3/k.
        let hk = haskind(&b, &h);
        let r = constrained_frequency(
            &b,
            &hk,
            &wave(DragModel::Off),
            Tether::Fixed { length_m: 17.0 },
            &Limits::none(),
            &s,
        )
        .unwrap();
        worst_3k = worst_3k.max(rel(r.any_force_rcw, r.capture_limits.total_rcw));
    }
    println!(
        "any-force: vs sum |F|^2/8B {worst_sum:.3e}; vs 3/k (Haskind) {worst_3k:.3e}; panel table vs 3/k {table_3k:.3e}"
    );
    assert!(worst_sum < 1e-6);
    assert!(worst_3k < 1e-6);
    // The panel table satisfies Haskind only to its own accuracy.
    assert!(table_3k < 1e-2);
}

/// Limits with the one bound `value` on `name` (margins set so that the
/// bound is `value`).
fn one_limit(name: LimitName, value: f64, b: &Buoy) -> Limits {
    let pretension = b.pretension_n;
    let mut l = Limits::none();
    match name {
        LimitName::Stroke => l.max_stroke_m = Some(value),
        LimitName::Surge => l.max_surge_m = Some(value),
        LimitName::Heave => l.max_heave_m = Some(value),
        LimitName::Pitch => l.max_pitch_rad = Some(value),
        LimitName::PtoForce => l.max_pto_force_n = Some(value),
        LimitName::Taut => l.taut_margin_n = Some(pretension - value),
        LimitName::Submerged => l.surface_margin_m = Some(b.spec.submergence_m - value),
        LimitName::OffBed => {
            l.bed_margin_m = Some(spamd_model::limits::bed_gap_m(b).unwrap() - value)
        }
    }
    l
}

#[test]
fn analytic_active_limit_met_with_equality_and_dual_is_sensitivity() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let names = [
        LimitName::Stroke,
        LimitName::Surge,
        LimitName::Heave,
        LimitName::Pitch,
        LimitName::PtoForce,
        LimitName::Taut,
        LimitName::Submerged,
        LimitName::OffBed,
    ];
    let mut worst_eq = 0.0f64;
    let mut worst_fd = 0.0f64;
    for &w in &[0.5, 0.9] {
        let h = hydro(w);
        let l = 17.0;
        let wv = wave(DragModel::Off);
        let free = reactive_optimum(&b, &h, &wv, l, &Limits::none(), &s).unwrap();
        let p = plant(&b, &h, l);
        for name in names {
            let f = free.force_n;
            let v = match name {
                LimitName::Stroke => (p.v0 + p.g * f).norm() / w,
                LimitName::Surge => (p.u0[0] + p.w[0] * f).norm() / w,
                LimitName::Heave | LimitName::OffBed => (p.u0[1] + p.w[1] * f).norm() / w,
                // Relative to the incident surface: |X_z - A_w|.
                LimitName::Submerged => {
                    ((p.u0[1] + p.w[1] * f) / Complex::new(0.0, w) - wv.amplitude_m).norm()
                }
                LimitName::Pitch => (p.u0[2] + p.w[2] * f).norm() / w,
                LimitName::PtoForce | LimitName::Taut => f.norm(),
            };
            // Half the free value (a surface bound within the room d).
            let c = match name {
                LimitName::Submerged => (0.5 * v).min(0.5 * b.spec.submergence_m),
                _ => 0.5 * v,
            };
            let solve =
                |c: f64| reactive_optimum(&b, &h, &wv, l, &one_limit(name, c, &b), &s).unwrap();
            let r = solve(c);
            assert!(r.status.is_optimal(), "{name}: {:?}", r.status);
            let lv = r.limits[0];
            assert_eq!(lv.name, name);
            assert!(r.active.contains(&name), "{name} not active");
            worst_eq = worst_eq.max((lv.ratio - 1.0).abs());
            let dual = lv.dual_w_per_unit.unwrap();
            assert!(dual > 0.0, "{name}: dual {dual}");
            let hstep = 1e-4;
            let fd = (solve(c * (1.0 + hstep)).power_w - solve(c * (1.0 - hstep)).power_w)
                / (2.0 * c * hstep);
            worst_fd = worst_fd.max(rel(dual, fd));
            assert!(r.power_w < free.power_w);
        }
        // Any-force: heave, surge and surface-clearance limits bind with a
        // positive dual.
        let af = any_force_optimum(&b, &h, &wv, &Limits::none(), &s).unwrap();
        for name in [LimitName::Surge, LimitName::Heave, LimitName::Submerged] {
            let k = if name == LimitName::Surge { 0 } else { 1 };
            let x = af.velocity[k] / Complex::new(0.0, w);
            let c = if name == LimitName::Submerged {
                (0.5 * (x - wv.amplitude_m).norm()).min(0.5 * b.spec.submergence_m)
            } else {
                0.5 * x.norm()
            };
            let solve =
                |c: f64| any_force_optimum(&b, &h, &wv, &one_limit(name, c, &b), &s).unwrap();
            let r = solve(c);
            let lv = r.limits[0];
            worst_eq = worst_eq.max((lv.ratio - 1.0).abs());
            let dual = lv.dual_w_per_unit.unwrap();
            assert!(dual > 0.0 && lv.active);
            let hstep = 1e-4;
            let fd = (solve(c * (1.0 + hstep)).power_w - solve(c * (1.0 - hstep)).power_w)
                / (2.0 * c * hstep);
            worst_fd = worst_fd.max(rel(dual, fd));
        }
    }
    println!("active limits: worst |value/limit - 1| {worst_eq:.3e}, dual vs finite difference {worst_fd:.3e}");
    assert!(worst_eq < 1e-6);
    assert!(worst_fd < 1e-3);
}

fn tight() -> Limits {
    Limits {
        max_stroke_m: Some(0.05),
        max_surge_m: Some(0.08),
        max_pto_force_n: Some(2.0e4),
        ..Limits::none()
    }
}

#[test]
fn xval_bound_ordering_passive_reactive_any_force() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let cases = [
        Limits::none(),
        Limits::paper().with_taut_margin(0.0),
        Limits {
            max_surge_m: None,
            ..tight()
        },
        // Infeasible at 0.5-0.9 rad/s (surge cannot be held to 8 cm).
        tight(),
    ];
    let mut infeasible = 0;
    let mut passive_infeasible = 0;
    let mut margin = f64::INFINITY;
    for &w in &FREQS {
        let h = hydro(w);
        for model in [DragModel::Off, DragModel::Amplitude] {
            for lim in &cases {
                let r =
                    constrained_frequency(&b, &h, &wave(model), paper_range(), lim, &s).unwrap();
                let (p, re, a) = (r.passive.power_w, r.reactive_bound_w, r.any_force_bound_w);
                assert!(p.is_finite() && re.is_finite() && a.is_finite());
                if r.reactive.status == SolveStatus::Infeasible {
                    // No tether force meets the limits, so no passive one does.
                    assert!(!r.passive.feasible, "w={w} {model:?} {lim:?}");
                    infeasible += 1;
                    continue;
                }
                assert!(r.reactive.status.is_optimal(), "{:?}", r.reactive.status);
                assert!(r.any_force.status.is_optimal());
                assert!(
                    re <= a * (1.0 + 1e-7),
                    "w={w} {model:?} {lim:?}: reactive {re} > any {a}"
                );
                if !r.passive.feasible {
                    // Possible: a passive force has a phase constraint
                    // (K, B >= 0); see xval_passive_infeasibility_is_real.
                    assert!(lim.max_pto_force_n.is_some(), "w={w} {model:?} {lim:?}");
                    passive_infeasible += 1;
                    continue;
                }
                assert!(p > 0.0);
                assert!(
                    p <= re * (1.0 + 1e-7),
                    "w={w} {model:?} {lim:?}: passive {p} > reactive {re}"
                );
                margin = margin.min((a - p) / a);
            }
        }
    }
    println!(
        "smallest (any - passive) / any: {margin:.3e}; infeasible {infeasible}, passive-only infeasible {passive_infeasible}"
    );
    assert!(infeasible >= 3);
}

#[test]
fn xval_passive_reaches_reactive_when_spring_is_positive() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let mut checked = 0;
    for &w in &FREQS {
        let h = hydro(w);
        for lim in [Limits::none(), tight()] {
            let r = constrained_frequency(
                &b,
                &h,
                &wave(DragModel::Off),
                Tether::Fixed { length_m: 17.0 },
                &lim,
                &s,
            )
            .unwrap();
            if r.reactive.status.is_optimal() && !r.reactive.reactive {
                checked += 1;
                assert!(
                    rel(r.passive.power_w, r.reactive_bound_w) < 1e-5,
                    "w={w}: {} vs {}",
                    r.passive.power_w,
                    r.reactive_bound_w
                );
            }
        }
    }
    assert!(checked >= 3, "only {checked} realisable cases");
}

#[test]
fn analytic_infeasible_limits_give_infeasible_status() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let h = hydro(0.5);
    // Heave must stay below 0.1 mm with at most 1 N of tether force: the
    // excitation alone moves the buoy far more.
    let lim = Limits {
        max_heave_m: Some(1e-4),
        max_pto_force_n: Some(1.0),
        ..Limits::none()
    };
    for model in [DragModel::Off, DragModel::Amplitude] {
        let r = reactive_optimum(&b, &h, &wave(model), 17.0, &lim, &s).unwrap();
        assert_eq!(r.status, SolveStatus::Infeasible);
        assert!(r.power_w.is_finite() && r.pto_damping_n_s_m.is_finite());
        // The least-violation force is reported: both limits exceeded.
        let worst = r.limits.iter().map(|v| v.ratio).fold(0.0, f64::max);
        assert!(worst.is_finite() && worst > 1.0);
        assert!(r.limits.iter().all(|v| v.dual_w_per_unit.is_none()));
        let rep = constrained_frequency(&b, &h, &wave(model), paper_range(), &lim, &s).unwrap();
        assert_eq!(rep.reactive.status, SolveStatus::Infeasible);
        assert!(rep.reactive_bound_w.is_finite() && rep.reactive_bound_w.abs() < 1e-300);
        assert!(!rep.passive.feasible);
        assert!(rep.passive.power_w.is_finite() && rep.passive.violation.is_finite());
        assert!(rep.any_force.status.is_optimal());
        assert!(rep.any_force_bound_w.is_finite());
        let json = serde_json::to_string(&rep.reactive).unwrap();
        assert!(!json.contains("NaN"));
    }
}

#[test]
fn analytic_invalid_limits_are_errors() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let h = hydro(0.5);
    let wv = wave(DragModel::Off);
    let bad = [
        Limits {
            max_stroke_m: Some(0.0),
            ..Limits::none()
        },
        Limits {
            max_heave_m: Some(f64::NAN),
            ..Limits::none()
        },
        Limits {
            max_pitch_rad: Some(-1.0),
            ..Limits::none()
        },
        Limits::none().with_taut_margin(b.pretension_n),
        Limits::none().with_taut_margin(-1.0),
    ];
    for lim in bad {
        let e = reactive_optimum(&b, &h, &wv, 17.0, &lim, &s).unwrap_err();
        assert!(matches!(e, ConstrainedError::InvalidLimit { .. }), "{e}");
        assert!(constrained_frequency(&b, &h, &wv, paper_range(), &lim, &s).is_err());
    }
    assert!(matches!(
        constrained_frequency(
            &b,
            &h,
            &wv,
            Tether::Range {
                min_m: 30.0,
                max_m: 10.0
            },
            &Limits::none(),
            &s
        ),
        Err(ConstrainedError::InvalidSetting { .. })
    ));
    let p = Limits::paper();
    assert!(rel(p.max_heave_m.unwrap(), 3.0) < 1e-15);
    assert!(rel(p.max_pitch_rad.unwrap(), 10f64.to_radians()) < 1e-15);
}

#[test]
fn xval_passive_infeasibility_is_real() {
    // At 0.7 rad/s, stroke <= 5 cm with |f| <= 20 kN: the SOCP finds a
    // tether force, the passive search none. A grid over (K, B, L) agrees.
    let b = spamd();
    let (w, h) = (0.7, hydro(0.7));
    let lim = Limits {
        max_stroke_m: Some(0.05),
        max_pto_force_n: Some(2e4),
        ..Limits::none()
    };
    let s = ConstrainedSettings::default();
    let r = constrained_frequency(&b, &h, &wave(DragModel::Off), paper_range(), &lim, &s).unwrap();
    assert!(r.reactive.status.is_optimal());
    assert!(r.reactive.reactive);
    assert!(!r.passive.feasible);
    let mut best = f64::INFINITY;
    for il in 0..30 {
        let l = 5.0 + 40.0 * il as f64 / 29.0;
        for ik in 0..50 {
            let k = if ik == 0 {
                0.0
            } else {
                10f64.powf(3.0 + 4.0 * ik as f64 / 49.0)
            };
            for ib in 0..50 {
                let bb = 10f64.powf(3.0 + 4.0 * ib as f64 / 49.0);
                let pto = PtoSettings {
                    stiffness_n_m: k,
                    damping_n_s_m: bb,
                    tether_length_m: l,
                };
                let resp =
                    solve_response(&b, &h, &pto, 0.1, &DragSettings::with_model(DragModel::Off))
                        .unwrap();
                let f = (Complex::new(bb, -k / w) * resp.tether_velocity_m_s).norm();
                best = best.min((resp.tether_extension_m.norm() / 0.05).max(f / 2e4));
            }
        }
    }
    let found = 1.0 + r.passive.violation;
    println!("passive min of max(value/limit): grid {best:.5}, Nelder-Mead {found:.5}");
    assert!(best > 1.1);
    // Nelder-Mead maximises penalised power, not feasibility: when no
    // design is feasible it stops near, not at, the least violation.
    assert!(found <= best * (1.0 + 1e-2));
}

/// The paper's sweep with its limits plus a taut tether: each frequency
/// unconstrained and constrained.
fn worked_example(
    model: DragModel,
    amplitude_m: f64,
) -> Vec<(ConstrainedReport, ConstrainedReport)> {
    let b = spamd();
    let table = HydroTable::paper_panel();
    let s = ConstrainedSettings::default();
    let wv = WaveCase {
        amplitude_m,
        ..wave(model)
    };
    let omegas: Vec<f64> = (0..30)
        .map(|i| 0.34 + (1.4 - 0.34) * i as f64 / 29.0)
        .collect();
    let lim = Limits::paper().with_taut_margin(0.0);
    let con = constrained_sweep(&b, table, &omegas, &wv, paper_range(), &lim, &s).unwrap();
    let free =
        constrained_sweep(&b, table, &omegas, &wv, paper_range(), &Limits::none(), &s).unwrap();
    free.into_iter().zip(con).collect()
}

fn names(v: &[LimitName]) -> String {
    if v.is_empty() {
        "-".into()
    } else {
        v.iter().map(|n| n.as_str()).collect::<Vec<_>>().join("+")
    }
}

/// Prints the table and checks the orderings; returns the constrained
/// reactive RCW per frequency.
fn print_and_check(title: &str, rows: &[(ConstrainedReport, ConstrainedReport)]) -> Vec<f64> {
    println!("{title}");
    println!("omega | RCW free: pas rea any | RCW lim: pas rea any | kept: pas rea any | binds: pas / rea / any | at rea: heave m, pitch deg, |f|/F_pre");
    let mut out = Vec::new();
    for (f, c) in rows {
        let frac = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
        let v = |n: LimitName| {
            c.limit_values
                .iter()
                .find(|x| x.name == n)
                .map_or(0.0, |x| x.ratio)
        };
        println!(
            "{:.3} | {:.3} {:.3} {:.3} | {:.3} {:.3} {:.3} | {:.3} {:.3} {:.3} | {} / {} / {} | {:.2} {:.2} {:.3}",
            c.omega_rad_s,
            f.passive_rcw,
            f.reactive_rcw,
            f.any_force_rcw,
            c.passive_rcw,
            c.reactive_rcw,
            c.any_force_rcw,
            frac(c.passive_rcw, f.passive_rcw),
            frac(c.reactive_rcw, f.reactive_rcw),
            frac(c.any_force_rcw, f.any_force_rcw),
            names(&c.passive.active),
            names(&c.active_constraints),
            names(&c.any_force.active),
            v(LimitName::Heave) * 3.0,
            v(LimitName::Pitch) * 10.0,
            v(LimitName::Taut),
        );
        for r in [f, c] {
            assert!(r.passive.feasible);
            assert!(r.passive.power_w <= r.reactive_bound_w * (1.0 + 1e-7));
            assert!(r.reactive_bound_w <= r.any_force_bound_w * (1.0 + 1e-7));
        }
        assert!(c.passive.power_w <= f.passive.power_w * (1.0 + 1e-6));
        assert!(c.reactive_bound_w <= f.reactive_bound_w * (1.0 + 1e-6));
        assert!(c.any_force_bound_w <= f.any_force_bound_w * (1.0 + 1e-7));
        out.push(c.reactive_rcw);
    }
    let ladder = bound_ladder(&rows.iter().map(|(_, c)| c.clone()).collect::<Vec<_>>());
    assert!(ladder
        .iter()
        .all(|l| l.passive_w <= l.reactive_w * (1.0 + 1e-7)
            && l.reactive_w <= l.any_force_w * (1.0 + 1e-7)));
    out
}

#[test]
fn regress_paper_worked_example() {
    let drag = print_and_check(
        "paper limits + taut tether, drag amplitude, A_w = 0.1 m",
        &worked_example(DragModel::Amplitude, 0.1),
    );
    let linear = print_and_check(
        "paper limits + taut tether, drag off, A_w = 0.1 m",
        &worked_example(DragModel::Off, 0.1),
    );
    // Constrained reactive RCW at 0.34, 0.742 and 1.4 rad/s (this code,
    // first run; nothing binds with drag at A_w = 0.1 m).
    let got = [
        drag[0], drag[11], drag[29], linear[0], linear[11], linear[29],
    ];
    let pinned = [
        0.510_379_863_056,
        2.678_822_170_203,
        0.595_864_662_948,
        2.454_519_818_837,
        4.009_412_339_003,
        0.599_733_852_171,
    ];
    for (g, p) in got.iter().zip(pinned) {
        assert!(rel(*g, p) < 1e-6, "{g} vs {p}");
    }
}

#[test]
#[ignore = "slow; run for the report: A_w = 1 m"]
fn regress_paper_worked_example_one_metre_wave() {
    print_and_check(
        "paper limits + taut tether, drag amplitude, A_w = 1 m",
        &worked_example(DragModel::Amplitude, 1.0),
    );
}

#[test]
fn xval_drag_acceleration_reaches_the_same_fixed_point() {
    let b = spamd();
    let fast = ConstrainedSettings::default();
    let plain = ConstrainedSettings {
        drag_acceleration: false,
        ..ConstrainedSettings::default()
    };
    let lim = Limits {
        max_stroke_m: Some(0.1),
        ..Limits::paper()
    };
    let (mut it_fast, mut it_plain, mut worst) = (0, 0, 0.0f64);
    for &w in &FREQS {
        let h = hydro(w);
        for l in [5.0, 17.0, 40.0] {
            let wv = wave(DragModel::Amplitude);
            let a = reactive_optimum(&b, &h, &wv, l, &lim, &fast).unwrap();
            let p = reactive_optimum(&b, &h, &wv, l, &lim, &plain).unwrap();
            assert!(a.status.is_optimal() && p.status.is_optimal());
            assert_eq!(a.drag.status, spamd_model::DragStatus::Converged);
            worst = worst.max(rel(a.power_w, p.power_w));
            it_fast += a.drag.iterations;
            it_plain += p.drag.iterations;
        }
    }
    println!("drag fixed point: iterations {it_fast} (Broyden) vs {it_plain} (relaxation), power rel diff {worst:.2e}");
    assert!(worst < 1e-6);
    assert!(it_fast < it_plain);
}

#[test]
fn analytic_any_force_stroke_is_met_through_free_pitch() {
    let s = ConstrainedSettings::default();
    let wv = wave(DragModel::Off);
    let stroke = Limits {
        max_stroke_m: Some(0.05),
        ..Limits::none()
    };
    let h = hydro(0.6);
    // SPAMD (r sin alpha > 0): pitch is free, so the stroke limit costs
    // nothing and is met exactly through u_theta.
    let b = spamd();
    assert!(b.pitch_lever_m() > 0.0);
    let free = any_force_optimum(&b, &h, &wv, &Limits::none(), &s).unwrap();
    let lim = any_force_optimum(&b, &h, &wv, &stroke, &s).unwrap();
    assert!(rel(lim.power_w, free.power_w) < 1e-9);
    assert!(lim.limits[0].ratio <= 1.0 + 1e-9 && !lim.limits[0].active);
    // With a pitch limit too, pitch can no longer absorb the stroke.
    let both = Limits {
        max_pitch_rad: Some(1e-3),
        ..stroke
    };
    let r = any_force_optimum(&b, &h, &wv, &both, &s).unwrap();
    assert!(r.power_w < free.power_w * (1.0 - 1e-3));
    assert!(r.active.contains(&LimitName::Stroke));
    // Generic buoy (tether through the centre): stroke = heave velocity / omega.
    let g = Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap();
    let heave = Limits {
        max_heave_m: Some(0.05),
        ..Limits::none()
    };
    let a = any_force_optimum(&g, &h, &wv, &stroke, &s).unwrap();
    let c = any_force_optimum(&g, &h, &wv, &heave, &s).unwrap();
    assert!(rel(a.power_w, c.power_w) < 1e-7);
    assert!(a.active.contains(&LimitName::Stroke));
}

/// The CLI's coefficients (multipole, default settings) and tether range.
fn cli_case(buoy: &Buoy, omega: f64) -> (HydroCoefficients, Tether) {
    use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
    let h = Multipole::new(buoy.spec.geometry(), buoy.env, MultipoleSettings::default())
        .unwrap()
        .coefficients(omega)
        .unwrap();
    (h, crate::passive::Problem::paper(buoy).tether)
}

#[test]
#[ignore = "timing; run for the report"]
fn timing_constrained_frequency_cli_cases() {
    let b = spamd();
    let s = ConstrainedSettings::default();
    let cases = [
        (
            "0.45 drag off heave 0.5",
            0.45,
            DragModel::Off,
            Limits {
                max_heave_m: Some(0.5),
                ..Limits::none()
            },
        ),
        (
            "0.48 drag amplitude heave 3 pitch 10",
            0.48,
            DragModel::Amplitude,
            Limits {
                max_heave_m: Some(3.0),
                max_pitch_rad: Some(10f64.to_radians()),
                ..Limits::none()
            },
        ),
    ];
    for (name, w, model, lim) in cases {
        let (h, tether) = cli_case(&b, w);
        let wv = wave(model);
        let reps = 20;
        let t = std::time::Instant::now();
        let mut r = None;
        for _ in 0..reps {
            r = Some(constrained_frequency(&b, &h, &wv, tether, &lim, &s).unwrap());
        }
        let dt = t.elapsed().as_secs_f64() / reps as f64;
        let r = r.unwrap();
        println!(
            "{name}: {:.3} ms per frequency; passive P = {:.3} W, K = {:.4e}, B = {:.4e}, L = {:.4}, evaluations {} + {} fixed-length solves (refined {:?}), feasible {}",
            dt * 1e3,
            r.passive.power_w,
            r.passive.pto.stiffness_n_m,
            r.passive.pto.damping_n_s_m,
            r.passive.pto.tether_length_m,
            r.passive.evaluations,
            r.passive.length_solves,
            r.reactive_refined.as_ref().map(|x| x.evaluations),
            r.passive.feasible
        );
    }
}

#[test]
fn regress_constrained_passive_global_heave_limited_045() {
    // spamd optimise --omega 0.45 --drag off --max-heave 0.5: no passive
    // design meets the limit for L in about 20.17-20.6 m, where the best
    // reactive scan lengths lie; seeded there, the search found 10,675 W at
    // L = 20.62 m before it was global over L. The reference is the design
    // K = 0, L = 20.112 m with B on the heave limit (bisection on the
    // model; heave grows with B here): 17,759 W. (The rounded
    // B = 1.481e5 N s/m gives heave 0.5005 m, just over the limit, and
    // 17,790 W.)
    let b = spamd();
    let (h, tether) = cli_case(&b, 0.45);
    let wv = wave(DragModel::Off);
    let lim = Limits {
        max_heave_m: Some(0.5),
        ..Limits::none()
    };
    let at = |bb: f64| {
        let design = PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: bb,
            tether_length_m: 20.112,
        };
        solve_response(&b, &h, &design, 0.1, &wv.drag).unwrap()
    };
    let (mut lo, mut hi) = (1.3e5, 1.481e5);
    assert!(at(lo).displacement[1].norm() < 0.5 && at(hi).displacement[1].norm() > 0.5);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if at(mid).displacement[1].norm() > 0.5 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let resp = at(lo);
    let p_ref = resp.power.total_w;
    assert!(resp.displacement[1].norm() <= 0.5);
    assert!(
        rel(lo, 1.481e5) < 1e-2 && rel(p_ref, 17_759.0) < 1e-4,
        "{lo} {p_ref}"
    );
    let r =
        constrained_frequency(&b, &h, &wv, tether, &lim, &ConstrainedSettings::default()).unwrap();
    let p = &r.passive;
    println!(
        "passive {:.4} W (reference {p_ref:.4} W), K = {:.4e}, B = {:.5e}, L = {:.5} m, violation {:.2e}",
        p.power_w, p.pto.stiffness_n_m, p.pto.damping_n_s_m, p.pto.tether_length_m, p.violation
    );
    assert!(p.feasible);
    assert!(p.power_w >= p_ref * (1.0 - 1e-5));
    let again = solve_response(&b, &h, &p.pto, 0.1, &wv.drag).unwrap();
    assert!(again.displacement[1].norm() <= 0.5 * (1.0 + 1e-6));
    assert!(rel(again.power.total_w, p.power_w) < 1e-12);
}

/// A deterministic generator for the property tests (splitmix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Each limited quantity of `pto`, recomputed from the model response
/// (displacements, tether extension, |Z_pto dL_dot|), over its limit: the
/// largest ratio, and the power.
fn ratio_and_power(
    b: &Buoy,
    h: &HydroCoefficients,
    wv: &WaveCase,
    pto: &PtoSettings,
    lim: &Limits,
) -> Option<(f64, f64)> {
    let r = solve_response(b, h, pto, wv.amplitude_m, &wv.drag).ok()?;
    let w = h.omega_rad_s;
    let force =
        (Complex::new(pto.damping_n_s_m, -pto.stiffness_n_m / w) * r.tether_velocity_m_s).norm();
    let q = [
        (lim.max_stroke_m, r.tether_extension_m.norm()),
        (lim.max_surge_m, r.displacement[0].norm()),
        (lim.max_heave_m, r.displacement[1].norm()),
        (lim.max_pitch_rad, r.displacement[2].norm()),
        (lim.max_pto_force_n, force),
    ];
    let ratio = q
        .iter()
        .filter_map(|&(l, v)| l.map(|l| v / l))
        .fold(0.0, f64::max);
    Some((ratio, r.power.total_w))
}

#[test]
fn prop_constrained_passive_global_beats_brute_force_grid() {
    // Random frequency (0.3-1.2 rad/s), amplitude (0.5-2 m), buoy (SPAMD or
    // generic), drag (off, amplitude, Lorentz) and 1-3 of the heave, stroke,
    // pitch and PTO-force limits at 0.05-0.9 (log-uniform) of their values
    // at the unconstrained passive optimum (so they bind). Brute force: every
    // (K, B, L) of a grid (K = 0 and 19 log-spaced in 1e3..3e7 N/m, B 28
    // log-spaced in 1e3..3e7 N s/m, L 36 evenly spaced over the range) that
    // meets every limit strictly, then zoomed (finer grids around the best
    // 3 points, below). Grid points are admissible designs, so the
    // optimiser should reach the best of them; the allowance is the final
    // grid's resolution at its best point (the largest power change to a
    // feasible neighbour one final step away in K, B or L) plus 1e-5
    // relative (the penalty acts on limits tightened by 1e-6, which costs
    // up to the power's elasticity to the limits, < 10, times that).
    let s = ConstrainedSettings::default();
    let buoys = [
        spamd(),
        Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap(),
    ];
    let mut rng = Rng(0x5eed_2018);
    let ks: Vec<f64> = std::iter::once(0.0)
        .chain((0..19).map(|i| 1e3 * (3e4f64).powf(i as f64 / 18.0)))
        .collect();
    let bs: Vec<f64> = (0..28)
        .map(|i| 1e3 * (3e4f64).powf(i as f64 / 27.0))
        .collect();
    let t0 = std::time::Instant::now();
    let (mut cases, mut worst, mut beat) = (0, f64::INFINITY, 0);
    while cases < 100 {
        let w = rng.range(0.3, 1.2);
        let amp = rng.range(0.5, 2.0);
        let which = (rng.next() * 2.0) as usize % 2;
        let model = [DragModel::Off, DragModel::Amplitude, DragModel::Lorentz]
            [(rng.next() * 3.0) as usize % 3];
        let b = &buoys[which];
        let (h, tether) = cli_case(b, w);
        let wv = WaveCase {
            amplitude_m: amp,
            ..wave(model)
        };
        let free = constrained_frequency(b, &h, &wv, tether, &Limits::none(), &s).unwrap();
        let fp = free.passive.pto;
        let resp = solve_response(b, &h, &fp, amp, &wv.drag).unwrap();
        let force = (Complex::new(fp.damping_n_s_m, -fp.stiffness_n_m / w)
            * resp.tether_velocity_m_s)
            .norm();
        let mut lim = Limits::none();
        let mut set = 0;
        while set == 0 {
            for k in 0..4 {
                if rng.next() < 0.4 {
                    let f = 0.9 * (0.05f64 / 0.9).powf(rng.next());
                    set += 1;
                    match k {
                        0 => lim.max_heave_m = Some(f * resp.displacement[1].norm()),
                        1 => lim.max_stroke_m = Some(f * resp.tether_extension_m.norm()),
                        2 => lim.max_pitch_rad = Some(f * resp.displacement[2].norm().max(1e-4)),
                        _ => lim.max_pto_force_n = Some(f * force),
                    }
                }
            }
        }
        let (lo, hi) = tether.range_m();
        let ls: Vec<f64> = (0..36).map(|i| lo + (hi - lo) * i as f64 / 35.0).collect();
        let mut grid = vec![f64::NEG_INFINITY; ls.len() * ks.len() * bs.len()];
        let idx = |il: usize, ik: usize, ib: usize| (il * ks.len() + ik) * bs.len() + ib;
        for (il, &l) in ls.iter().enumerate() {
            for (ik, &k) in ks.iter().enumerate() {
                for (ib, &bb) in bs.iter().enumerate() {
                    let pto = PtoSettings {
                        stiffness_n_m: k,
                        damping_n_s_m: bb,
                        tether_length_m: l,
                    };
                    if let Some((ratio, p)) = ratio_and_power(b, &h, &wv, &pto, &lim) {
                        if ratio <= 1.0 {
                            grid[idx(il, ik, ib)] = p;
                        }
                    }
                }
            }
        }
        let (mut best, mut at) = (f64::NEG_INFINITY, (0, 0, 0));
        for il in 0..ls.len() {
            for ik in 0..ks.len() {
                for ib in 0..bs.len() {
                    if grid[idx(il, ik, ib)] > best {
                        best = grid[idx(il, ik, ib)];
                        at = (il, ik, ib);
                    }
                }
            }
        }
        if !best.is_finite() {
            continue; // no grid design meets the limits: draw again
        }
        // Zoom: from the best grid points (up to 3, pairwise not adjacent),
        // 7 x 7 x 7 sub-grids spanning one coarse step each way, the span
        // divided by 3 at each of 6 levels, around the best point so far.
        let mut order: Vec<usize> = (0..grid.len()).filter(|&i| grid[i].is_finite()).collect();
        order.sort_by(|&a, &b| grid[b].total_cmp(&grid[a]));
        let split = |i: usize| {
            (
                i / (ks.len() * bs.len()),
                (i / bs.len()) % ks.len(),
                i % bs.len(),
            )
        };
        let mut tops: Vec<(usize, usize, usize)> = Vec::new();
        for &i in &order {
            let c = split(i);
            let near = |t: &(usize, usize, usize)| {
                t.0.abs_diff(c.0) <= 1 && t.1.abs_diff(c.1) <= 1 && t.2.abs_diff(c.2) <= 1
            };
            if !tops.iter().any(near) {
                tops.push(c);
            }
            if tops.len() == 3 {
                break;
            }
        }
        let gap = |v: &[f64], i: usize| {
            let lo = if i > 0 { v[i] - v[i - 1] } else { 0.0 };
            let hi = if i + 1 < v.len() {
                v[i + 1] - v[i]
            } else {
                0.0
            };
            lo.max(hi)
        };
        let mut cell = 0.0f64;
        let mut best_at = (ls[at.0], ks[at.1], bs[at.2]);
        let _ = &at;
        for &(il, ik, ib) in &tops {
            let mut x = [ls[il], ks[ik], bs[ib]];
            let mut px = grid[idx(il, ik, ib)];
            let mut span = [gap(&ls, il), gap(&ks, ik), gap(&bs, ib)];
            let bounds = [(lo, hi), (0.0, f64::INFINITY), (1.0, f64::INFINITY)];
            let mut last_cell = 0.0f64;
            for _level in 0..6 {
                let axis = |d: usize| -> Vec<f64> {
                    (0..7)
                        .map(|i| {
                            (x[d] + span[d] * (i as f64 / 3.0 - 1.0))
                                .clamp(bounds[d].0, bounds[d].1)
                        })
                        .collect()
                };
                let (al, ak, ab) = (axis(0), axis(1), axis(2));
                let mut sub = [[[f64::NEG_INFINITY; 7]; 7]; 7];
                let mut arg = (3, 3, 3);
                for (a, &l) in al.iter().enumerate() {
                    for (c, &k) in ak.iter().enumerate() {
                        for (e, &bb) in ab.iter().enumerate() {
                            let pto = PtoSettings {
                                stiffness_n_m: k,
                                damping_n_s_m: bb,
                                tether_length_m: l,
                            };
                            if let Some((ratio, p)) = ratio_and_power(b, &h, &wv, &pto, &lim) {
                                if ratio <= 1.0 {
                                    sub[a][c][e] = p;
                                    if p > px {
                                        px = p;
                                        arg = (a, c, e);
                                    }
                                }
                            }
                        }
                    }
                }
                let (a, c, e) = arg;
                last_cell = 0.0;
                for (da, dc, de) in [(1i64, 0i64, 0i64), (0, 1, 0), (0, 0, 1)] {
                    for sg in [-1i64, 1] {
                        let n = (a as i64 + sg * da, c as i64 + sg * dc, e as i64 + sg * de);
                        if [n.0, n.1, n.2].iter().all(|&v| (0..7).contains(&v)) {
                            let p = sub[n.0 as usize][n.1 as usize][n.2 as usize];
                            if p.is_finite() && sub[a][c][e].is_finite() {
                                last_cell = last_cell.max((sub[a][c][e] - p).abs());
                            }
                        }
                    }
                }
                x = [al[a], ak[c], ab[e]];
                span = span.map(|v| v / 3.0);
            }
            if px > best {
                best = px;
                best_at = (x[0], x[1], x[2]);
                cell = last_cell;
            }
        }
        let tol = cell + 1e-5 * best;
        let r = constrained_frequency(b, &h, &wv, tether, &lim, &s).unwrap();
        let o = &r.passive;
        let (ratio, p) = ratio_and_power(b, &h, &wv, &o.pto, &lim).unwrap();
        let ctx = format!(
            "case {cases}: w={w:.4} A={amp:.3} buoy {which} {model:?} {lim:?}: optimiser {} W (K {:.4e} B {:.4e} L {:.3}) vs grid {best} W at {:?}, tol {tol:.3e}",
            o.power_w, o.pto.stiffness_n_m, o.pto.damping_n_s_m, o.pto.tether_length_m,
            best_at
        );
        assert!(o.feasible, "{ctx}");
        assert!(ratio <= 1.0 + s.feasibility_tol, "{ctx}: ratio {ratio}");
        assert!(rel(p, o.power_w) < 1e-9, "{ctx}");
        assert!(o.power_w >= best - tol, "{ctx}");
        worst = worst.min((o.power_w - best) / best);
        if o.power_w > best {
            beat += 1;
        }
        cases += 1;
    }
    println!(
        "{cases} cases in {:.2} s: optimiser >= grid best in {beat}; worst (optimiser - grid) / grid {worst:.3e}",
        t0.elapsed().as_secs_f64()
    );
}

#[test]
fn prop_reactive_bound_realised_by_its_design() {
    // Evaluating the report's realising design on the model (the same wave)
    // reproduces reactive_bound_w, and the SOCP block's own (K, B, L)
    // reproduces its power: drag off and each drag model, both buoys,
    // several frequencies, paper limits plus a stroke limit.
    let s = ConstrainedSettings::default();
    let buoys = [
        spamd(),
        Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap(),
    ];
    let lims = [
        Limits::paper().with_taut_margin(0.0),
        Limits {
            max_stroke_m: Some(0.3),
            ..Limits::paper()
        },
        Limits {
            max_heave_m: Some(1000.0),
            ..Limits::none()
        },
    ];
    let (mut worst_bound, mut worst_socp, mut n) = (0.0f64, 0.0f64, 0);
    for (ib, b) in buoys.iter().enumerate() {
        for w in [0.4, 0.48, 0.7, 1.0] {
            let (h, tether) = cli_case(b, w);
            for model in [DragModel::Off, DragModel::Amplitude, DragModel::Lorentz] {
                for amp in [0.1, 1.0] {
                    let wv = WaveCase {
                        amplitude_m: amp,
                        ..wave(model)
                    };
                    for lim in &lims {
                        let r = constrained_frequency(b, &h, &wv, tether, lim, &s).unwrap();
                        let ctx = format!("buoy {ib} w={w} {model:?} A={amp} {lim:?}");
                        let d = r.reactive_bound_design.unwrap_or_else(|| panic!("{ctx}"));
                        let p = solve_response(b, &h, &d, amp, &wv.drag).unwrap();
                        let e = rel(p.power.total_w, r.reactive_bound_w);
                        assert!(
                            e < 1e-6,
                            "{ctx}: {} vs {}",
                            p.power.total_w,
                            r.reactive_bound_w
                        );
                        worst_bound = worst_bound.max(e);
                        let q = &r.reactive;
                        assert!(q.status.is_optimal(), "{ctx}: {:?}", q.status);
                        let own = PtoSettings {
                            stiffness_n_m: q.pto_stiffness_n_m,
                            damping_n_s_m: q.pto_damping_n_s_m,
                            tether_length_m: q.tether_length_m,
                        };
                        let p = solve_response(b, &h, &own, amp, &wv.drag).unwrap();
                        let e = rel(p.power.total_w, q.power_w);
                        assert!(
                            e < 1e-6,
                            "{ctx}: SOCP {} vs its design {}",
                            q.power_w,
                            p.power.total_w
                        );
                        worst_socp = worst_socp.max(e);
                        n += 1;
                    }
                }
            }
        }
    }
    println!(
        "{n} cases: worst relative error, bound {worst_bound:.2e}, SOCP block {worst_socp:.2e}"
    );
}
