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
