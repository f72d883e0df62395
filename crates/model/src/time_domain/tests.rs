use std::sync::OnceLock;

use nalgebra::Vector3;

use super::*;
use crate::buoy::BuoySpec;
use crate::drag::{DragModel, DragSettings};
use crate::environment::Environment;
use crate::hydro::multipole::{Multipole, MultipoleSettings};
use crate::response::solve_response;

/// The SPAMD optimum at 0.48 rad/s, 0.1 m, amplitude drag (spamd optimise).
const OPTIMUM: PtoSettings = PtoSettings {
    stiffness_n_m: 127_197.364_515_144_4,
    damping_n_s_m: 75_413.646_919_142_1,
    tether_length_m: 17.593_533_773_671_51,
};
const OMEGA: f64 = 0.48;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn multipole() -> Multipole {
    let b = spamd();
    Multipole::new(b.spec.geometry(), b.env, MultipoleSettings::default()).unwrap()
}

fn model() -> &'static TimeDomainModel {
    static M: OnceLock<TimeDomainModel> = OnceLock::new();
    M.get_or_init(|| TimeDomainModel::new(&multipole(), KernelSettings::default()).unwrap())
}

fn hydro(omega: f64) -> HydroCoefficients {
    multipole().coefficients(omega).unwrap()
}

fn settings(drag: DragVelocity, tether: TetherModel) -> SimulationSettings {
    SimulationSettings {
        drag,
        tether,
        ..SimulationSettings::default()
    }
}

/// A run and its frequency-domain counterpart.
fn run(
    amp: f64,
    drag: DragVelocity,
    tether: TetherModel,
    fd_drag: DragModel,
) -> (Simulation, Comparison) {
    let buoy = spamd();
    let h = hydro(OMEGA);
    let sim = model()
        .simulate(&buoy, &OPTIMUM, &h, amp, &settings(drag, tether))
        .unwrap();
    let fd = solve_response(&buoy, &h, &OPTIMUM, amp, &DragSettings::with_model(fd_drag)).unwrap();
    let c = sim.compare(&fd);
    (sim, c)
}

#[test]
fn analytic_kernel_reproduces_added_mass_and_damping() {
    let m = model();
    assert!(m.spectrum.tail_rel < 1e-9, "B tail {}", m.spectrum.tail_rel);
    let k = m.kernel(OMEGA, &SimulationSettings::default()).unwrap();
    assert!(k.truncation_rel < 1e-6, "kernel tail {}", k.truncation_rel);
    for w in [0.2, 0.3, 0.48, 0.8, 1.2, 2.0] {
        let h = hydro(w);
        let (a, b) = k.frequency_response(w);
        let b_scale = h.damping_surge_n_s_m.max(h.damping_heave_n_s_m);
        let errs = [
            (a[0] - h.added_mass_surge_kg).abs() / h.added_mass_surge_kg,
            (a[1] - h.added_mass_heave_kg).abs() / h.added_mass_heave_kg,
            (b[0] - h.damping_surge_n_s_m).abs() / b_scale,
            (b[1] - h.damping_heave_n_s_m).abs() / b_scale,
        ];
        // Measured (t_max = 50 s): A to 1.2e-7; B to 7e-5 of max(B11, B33)
        // at 0.2 rad/s and 3.4e-5 at 0.3 rad/s (B is small there and the
        // truncation bites), 3e-7 at 0.48 rad/s and better above.
        assert!(errs[0] < 1e-6 && errs[1] < 1e-6, "A at {w}: {errs:?}");
        let tol = if w < 0.35 { 1e-4 } else { 1e-5 };
        assert!(errs[2] < tol && errs[3] < tol, "B at {w}: {errs:?}");
    }
}

#[test]
fn xval_small_amplitude_matches_frequency_domain_phasors() {
    // Drag off, 1 mm: the linear model is the frequency-domain model itself
    // (integrator + kernel), the exact geometry differs by O(amplitude / L).
    for tether in [TetherModel::Linear, TetherModel::Exact] {
        let (sim, c) = run(1e-3, DragVelocity::Off, tether, DragModel::Off);
        assert_eq!(sim.status, SimulationStatus::Steady);
        assert!((c.power_ratio - 1.0).abs() < 1e-3, "{tether:?} {c:?}");
        for i in 0..3 {
            // Measured: 4e-5 (amplitude and phase together).
            assert!(c.phasor_rel_errors[i] < 1e-3, "{tether:?} {c:?}");
            assert!(c.phase_errors_rad[i].abs() < 1e-3, "{tether:?} {c:?}");
        }
        for r in c.amplitude_ratios {
            assert!((r - 1.0).abs() < 1e-3, "{tether:?} {c:?}");
        }
    }
}

#[test]
fn analytic_energy_balance() {
    // Mean PTO power = excitation work - radiation - drag over the last period.
    for drag in [DragVelocity::Off, DragVelocity::Body] {
        let (sim, _) = run(0.1, drag, TetherModel::Exact, DragModel::Amplitude);
        assert!(
            sim.energy_residual.abs() < 1e-3,
            "{drag:?}: {}",
            sim.energy_residual
        );
        assert!(sim.last.power_w > 0.0);
        if drag == DragVelocity::Body {
            assert!(sim.last.drag_power_w > 0.0);
        }
    }
}

#[test]
fn regress_drag_on_operating_point() {
    // The paper's operating point: 0.1 m, drag on the body velocity. The
    // amplitude linearisation (c = 1, the paper's) over-damps: the time
    // domain absorbs about 5 % more; the Lorentz (equal-energy) one agrees to
    // about 0.2 %. Measured: 1.0516 and 0.9983.
    let (sim, amp) = run(
        0.1,
        DragVelocity::Body,
        TetherModel::Exact,
        DragModel::Amplitude,
    );
    assert_eq!(sim.status, SimulationStatus::Steady);
    assert!((amp.power_ratio - 1.0516).abs() < 2e-3, "{amp:?}");
    let buoy = spamd();
    let fd = solve_response(
        &buoy,
        &hydro(OMEGA),
        &OPTIMUM,
        0.1,
        &DragSettings::with_model(DragModel::Lorentz),
    )
    .unwrap();
    let lorentz = sim.compare(&fd);
    assert!((lorentz.power_ratio - 0.9983).abs() < 2e-3, "{lorentz:?}");
    assert!(sim.last.tension_min_n > 0.0);
}

#[test]
fn regress_relative_velocity_drag_and_time_series() {
    let buoy = spamd();
    let h = hydro(OMEGA);
    let st = SimulationSettings {
        record_every: 10,
        ..settings(DragVelocity::Relative, TetherModel::Exact)
    };
    let sim = model().simulate(&buoy, &OPTIMUM, &h, 0.1, &st).unwrap();
    assert_eq!(sim.status, SimulationStatus::Steady);
    assert_eq!(sim.series.len(), sim.steps / 10);
    let fd = solve_response(&buoy, &h, &OPTIMUM, 0.1, &DragSettings::default()).unwrap();
    // Measured 1.0512: the particle velocity at 8 m depth changes little.
    assert!((sim.compare(&fd).power_ratio - 1.0512).abs() < 2e-3);
}

#[test]
fn analytic_slack_and_not_steady_are_statuses() {
    let buoy = spamd();
    let h = hydro(OMEGA);
    // A light tether: the generic buoy at delta = 0.9 (F_pre = 0.1 m_w g)
    // with the SPAMD's PTO in a 2 m wave goes slack.
    let light = Buoy::new(
        BuoySpec {
            weight_to_buoyancy: 0.9,
            ..BuoySpec::paper_spamd().generic()
        },
        Environment::default(),
    )
    .unwrap();
    let sim = model()
        .simulate(
            &light,
            &OPTIMUM,
            &h,
            2.0,
            &settings(DragVelocity::Body, TetherModel::Exact),
        )
        .unwrap();
    assert!(sim.last.tension_min_n <= 0.0, "{:?}", sim.last);
    assert_eq!(sim.status, SimulationStatus::Slack);
    assert!(sim.tension_min_run_n <= sim.last.tension_min_n);
    // Too few periods to settle.
    let st = SimulationSettings {
        min_periods: 2,
        max_periods: 3,
        steady_tol: 1e-12,
        ..settings(DragVelocity::Off, TetherModel::Linear)
    };
    let sim = model().simulate(&buoy, &OPTIMUM, &h, 0.1, &st).unwrap();
    assert_eq!(sim.status, SimulationStatus::NotSteady);
    assert_eq!(sim.periods, 3);
}

#[test]
fn analytic_kernel_step_mismatch_is_an_error() {
    let buoy = spamd();
    let h = hydro(OMEGA);
    let st = SimulationSettings::default();
    let k = model().kernel(0.5, &st).unwrap();
    assert!(simulate(&buoy, &OPTIMUM, &h, &k, 0.1, &st).is_err());
    assert!(model().simulate(&buoy, &OPTIMUM, &h, -1.0, &st).is_err());
}

#[test]
fn analytic_tether_angle_and_lever_arm_small_motion() {
    // P12, P13: sin beta ~ (x - r cos(alpha) theta) / L,
    // r_dis ~ r (sin alpha + cos alpha theta - cos alpha sin beta); P8/P9: dL ~ z + r sin(alpha) theta.
    let buoy = spamd();
    let geo = TetherGeometry::new(&buoy, OPTIMUM.tether_length_m);
    let (r, a, l) = (buoy.radius_m(), buoy.alpha_rad, OPTIMUM.tether_length_m);
    let q = Vector3::new(1e-4, -2e-4, 3e-5);
    let st = geo.state(&q, &Vector3::zeros());
    let sin_beta = (q[0] - r * a.cos() * q[2]) / l;
    assert!((st.angle_rad.sin() - sin_beta).abs() < 1e-7 * sin_beta.abs().max(1e-4) * 1e3);
    let r_dis = r * (a.sin() + a.cos() * q[2] - a.cos() * sin_beta);
    assert!((st.lever_arm_m - r_dis).abs() < 1e-7);
    assert!((st.extension_m - (q[1] + r * a.sin() * q[2])).abs() < 1e-7);
    // Generalised force = T (-sin beta, -cos beta, -r_dis) (P11).
    let t = 1e6;
    let f = geo.generalised_force(&st, t);
    assert!((f[0] + t * st.angle_rad.sin()).abs() < 1e-6);
    assert!((f[1] + t * st.angle_rad.cos()).abs() < 1e-6);
    assert!((f[2] + t * st.lever_arm_m).abs() < 1e-6);
    // Exact large-angle case: the moment is still -T r_dis.
    let q = Vector3::new(0.7, -0.4, 0.3);
    let st = geo.state(&q, &Vector3::zeros());
    let f = geo.generalised_force(&st, t);
    assert!((f[2] + t * st.lever_arm_m).abs() < 1e-6 * t);
}

#[test]
fn analytic_rigid_body_reduces_to_p4() {
    let buoy = spamd();
    let rigid = RigidBody::new(&buoy);
    let m0 = rigid.mass_matrix(0.0);
    assert!((m0 - buoy.mass_matrix()).abs().max() < 1e-9 * buoy.mass_kg);
    let g = rigid.inertial_and_gravity_force(0.0, 0.0);
    assert!((g[2] - buoy.offset_mass_kg * buoy.env.g_m_s2 * buoy.offset_x_m).abs() < 1e-6);
}

#[test]
fn analytic_static_equilibrium_and_linearisation() {
    let buoy = spamd();
    let pto = OPTIMUM;
    let geo = TetherGeometry::new(&buoy, pto.tether_length_m);
    let rigid = RigidBody::new(&buoy);
    let force = |q: &Vector3<f64>| {
        let st = geo.state(q, &Vector3::zeros());
        let t = buoy.pretension_n + pto.stiffness_n_m * st.extension_m;
        let mut f = geo.generalised_force(&st, t) + rigid.inertial_and_gravity_force(q[2], 0.0);
        f[1] += buoy.pretension_n;
        f
    };
    let f0 = force(&Vector3::zeros());
    assert!(f0.norm() < 1e-9 * buoy.pretension_n, "{f0}");
    let k = buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m);
    let scale = k.abs().max();
    for j in 0..3 {
        let h = 1e-5;
        let mut qp = Vector3::zeros();
        qp[j] = h;
        let col = (force(&qp) - force(&-qp)) / (2.0 * h);
        for i in 0..3 {
            assert!(
                (col[i] + k[(i, j)]).abs() < 1e-6 * scale,
                "K[{i}{j}]: fd {} spec {}",
                -col[i],
                k[(i, j)]
            );
        }
    }
}

/// Cost and step convergence (run with --ignored --nocapture; prints only).
#[test]
#[ignore]
fn explore_cost_and_step_convergence() {
    let t0 = std::time::Instant::now();
    let m = TimeDomainModel::new(&multipole(), KernelSettings::default()).unwrap();
    let t_spec = t0.elapsed();
    let buoy = spamd();
    let h = hydro(OMEGA);
    for spp in [100, 200, 400] {
        let st = SimulationSettings {
            steps_per_period: spp,
            ..settings(DragVelocity::Off, TetherModel::Exact)
        };
        let t1 = std::time::Instant::now();
        let k = m.kernel(OMEGA, &st).unwrap();
        let t_kernel = t1.elapsed();
        let t2 = std::time::Instant::now();
        let sim = simulate(&buoy, &OPTIMUM, &h, &k, 1e-3, &st).unwrap();
        let t_sim = t2.elapsed();
        let fd = solve_response(
            &buoy,
            &h,
            &OPTIMUM,
            1e-3,
            &DragSettings::with_model(DragModel::Off),
        )
        .unwrap();
        let c = sim.compare(&fd);
        eprintln!(
            "spp {spp}: spectrum {t_spec:?} kernel {t_kernel:?} sim {t_sim:?} steps {} ({:.0} steps/s) power-1 {:.2e} phasor {:?} energy {:.2e}",
            sim.steps,
            sim.steps as f64 / t_sim.as_secs_f64(),
            c.power_ratio - 1.0,
            c.phasor_rel_errors,
            sim.energy_residual
        );
    }
    for amp in [0.1, 2.0] {
        let st = settings(DragVelocity::Body, TetherModel::Exact);
        let t2 = std::time::Instant::now();
        let sim = m.simulate(&buoy, &OPTIMUM, &h, amp, &st).unwrap();
        let t_sim = t2.elapsed();
        eprintln!(
            "drag {amp} m: {t_sim:?} steps {} ({:.0} steps/s) {:?}",
            sim.steps,
            sim.steps as f64 / t_sim.as_secs_f64(),
            sim.status
        );
    }
}
