use approx::assert_relative_eq;
use nalgebra::Matrix3;
use proptest::prelude::*;

use super::*;
use crate::buoy::{BuoySpec, MassDistribution, OffsetPosition};
use crate::drag::DragModel;
use crate::environment::Environment;
use crate::hydro::table::HydroTable;
use crate::hydro::HydroSource;
use crate::modal::ModalAnalysis;

fn hydro(omega: f64) -> HydroCoefficients {
    HydroTable::paper_panel().coefficients(omega).unwrap()
}

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

const PTO: PtoSettings = PtoSettings {
    stiffness_n_m: 3.0e5,
    damping_n_s_m: 1.5e5,
    tether_length_m: 17.0,
};

fn off() -> DragSettings {
    DragSettings::with_model(DragModel::Off)
}

/// The damping matrix the power balance needs: B + B_vis + B_pto J^T J.
fn total_damping(
    buoy: &Buoy,
    h: &HydroCoefficients,
    pto: &PtoSettings,
    r: &Response,
) -> Matrix3<f64> {
    let j = buoy.pto_jacobian();
    let mut d = j.transpose() * j * pto.damping_n_s_m;
    d[(0, 0)] += h.damping_surge_n_s_m + r.drag.damping_surge_n_s_m;
    d[(1, 1)] += h.damping_heave_n_s_m + r.drag.damping_heave_n_s_m;
    d
}

/// Relative mismatch of 1/2 Re(F^H u) against 1/2 u^H D u.
fn power_balance_residual(
    buoy: &Buoy,
    h: &HydroCoefficients,
    pto: &PtoSettings,
    r: &Response,
) -> f64 {
    let input = 0.5 * r.excitation.dotc(&r.velocity).re;
    let d = total_damping(buoy, h, pto, r).map(Complex::from);
    let dissipated = 0.5 * r.velocity.dotc(&(d * r.velocity)).re;
    (input - dissipated).abs() / dissipated.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn analytic_generic_heave_decouples_to_single_dof() {
    let b = generic();
    for omega in [0.35, 0.48, 0.9, 1.4] {
        let h = hydro(omega);
        let r = solve_response(&b, &h, &PTO, 0.1, &off()).unwrap();
        let jw = Complex::new(0.0, omega);
        let z = jw * (b.mass_kg + h.added_mass_heave_kg)
            + h.damping_heave_n_s_m
            + PTO.damping_n_s_m
            + PTO.stiffness_n_m / jw;
        let expected = h.excitation_heave_n_m * 0.1 / z;
        assert!(
            (r.velocity[1] - expected).norm() < 1e-12 * expected.norm(),
            "omega={omega}"
        );
        // With the tether straight below, surge and pitch do not reach the PTO.
        assert!((r.tether_velocity_m_s - r.velocity[1]).norm() < 1e-15);
        let p = 0.5 * PTO.damping_n_s_m * expected.norm_sqr();
        assert_relative_eq!(r.power.total_w, p, max_relative = 1e-12);
    }
}

#[test]
fn analytic_power_balance_and_split_at_paper_buoy() {
    let b = spamd();
    for model in [DragModel::Off, DragModel::Amplitude, DragModel::Lorentz] {
        for omega in [0.35, 0.48, 0.74, 1.2] {
            let h = hydro(omega);
            let r = solve_response(&b, &h, &PTO, 0.1, &DragSettings::with_model(model)).unwrap();
            assert!(power_balance_residual(&b, &h, &PTO, &r) < 1e-10);
            let s = r.power;
            assert!((s.heave_w + s.pitch_w + s.cross_w - s.total_w).abs() <= 1e-12 * s.total_w);
        }
    }
}

#[test]
fn analytic_drag_fixed_point_satisfies_its_own_equation() {
    let b = spamd();
    let h = hydro(0.48);
    for model in [DragModel::Amplitude, DragModel::Lorentz] {
        let settings = DragSettings::with_model(model);
        let r = solve_response(&b, &h, &PTO, 0.1, &settings).unwrap();
        assert_eq!(r.drag.status, DragStatus::Converged);
        let scale = model.factor() * 0.5 * 1025.0 * 0.18 * std::f64::consts::PI * 25.0;
        let amp_x = r.drag.damping_surge_n_s_m / scale;
        let amp_z = r.drag.damping_heave_n_s_m / scale;
        assert!((r.velocity[0].norm() - amp_x).abs() <= settings.rel_tol * amp_x);
        assert!((r.velocity[1].norm() - amp_z).abs() <= settings.rel_tol * amp_z);
        assert!(r.drag.iterations > 1);
    }
}

#[test]
fn drag_iteration_cap_reports_not_converged() {
    let settings = DragSettings {
        max_iterations: 2,
        ..DragSettings::default()
    };
    let r = solve_response(&spamd(), &hydro(0.48), &PTO, 0.1, &settings).unwrap();
    assert_eq!(r.drag.status, DragStatus::NotConverged);
    assert_eq!(r.drag.iterations, 2);
    assert!(r.drag.residual > settings.rel_tol);
}

#[test]
fn analytic_lorentz_damps_less_than_amplitude() {
    // c_lin = 8/(3 pi) < 1: weaker dampers, larger motion, less loss.
    let (b, h) = (spamd(), hydro(0.48));
    let amp = solve_response(&b, &h, &PTO, 0.1, &DragSettings::default()).unwrap();
    let lor = solve_response(
        &b,
        &h,
        &PTO,
        0.1,
        &DragSettings::with_model(DragModel::Lorentz),
    )
    .unwrap();
    let none = solve_response(&b, &h, &PTO, 0.1, &off()).unwrap();
    assert!(lor.velocity[0].norm() > amp.velocity[0].norm());
    assert!(none.velocity[0].norm() > lor.velocity[0].norm());
}

#[test]
fn rejects_invalid_pto_settings() {
    let b = spamd();
    let h = hydro(0.48);
    let bad = [
        PtoSettings {
            damping_n_s_m: -1.0,
            ..PTO
        },
        PtoSettings {
            stiffness_n_m: f64::NAN,
            ..PTO
        },
        PtoSettings {
            tether_length_m: 0.0,
            ..PTO
        },
        PtoSettings {
            tether_length_m: 50.0,
            ..PTO
        },
    ];
    for pto in bad {
        assert!(
            solve_response(&b, &h, &pto, 0.1, &off()).is_err(),
            "{pto:?}"
        );
    }
    assert!(solve_response(&b, &h, &PTO, -0.1, &off()).is_err());
}

#[test]
fn analytic_trajectory_reproduces_phasor() {
    let r = solve_response(&spamd(), &hydro(0.6), &PTO, 0.1, &DragSettings::default()).unwrap();
    let samples = r.trajectory(64);
    assert!((samples[0].x_m - r.displacement[0].re).abs() < 1e-15);
    let max_z = samples.iter().map(|s| s.z_m.abs()).fold(0.0, f64::max);
    assert!(max_z <= r.displacement[1].norm() * (1.0 + 1e-12));
    assert!(max_z >= r.displacement[1].norm() * (1.0 - 0.005));
}

fn random_buoy() -> impl Strategy<Value = Buoy> {
    (0.2f64..0.9, 0.2f64..5.0, 0.0f64..4.9, -80f64..80.0).prop_filter_map(
        "balanced and stable",
        |(delta, ratio, r_gy, phi_deg)| {
            let spec = BuoySpec {
                weight_to_buoyancy: delta,
                mass: MassDistribution::Offset {
                    mass_ratio: ratio,
                    position: OffsetPosition::Polar {
                        radius_m: r_gy,
                        angle_rad: phi_deg.to_radians(),
                    },
                },
                ..BuoySpec::paper_spamd()
            };
            Buoy::new(spec, Environment::default()).ok()
        },
    )
}

fn random_pto() -> impl Strategy<Value = PtoSettings> {
    (0.0f64..2e6, 0.0f64..2e6, 5.0f64..45.0).prop_map(|(k, b, l)| PtoSettings {
        stiffness_n_m: k,
        damping_n_s_m: b,
        tether_length_m: l,
    })
}

fn random_drag() -> impl Strategy<Value = DragModel> {
    prop_oneof![
        Just(DragModel::Off),
        Just(DragModel::Amplitude),
        Just(DragModel::Lorentz)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn prop_power_balance_split_and_modes(buoy in random_buoy(), pto in random_pto(),
                                          omega in 0.3f64..1.9, model in random_drag()) {
        prop_assume!(pto.tether_length_m <= buoy.max_tether_length_m());
        let h = hydro(omega);
        let r = solve_response(&buoy, &h, &pto, 0.1, &DragSettings::with_model(model)).unwrap();
        prop_assert!(r.drag.status != DragStatus::NotConverged);
        prop_assert!(power_balance_residual(&buoy, &h, &pto, &r) < 1e-9);
        let s = r.power;
        prop_assert!((s.heave_w + s.pitch_w + s.cross_w - s.total_w).abs() <= 1e-10 * s.total_w.max(1e-300) + 1e-300);
        let modal = ModalAnalysis::new(&buoy, &h, &pto).unwrap();
        let sum: Complex = modal.modal_response(&buoy, &r).unwrap().pto_velocities_m_s.iter().sum();
        prop_assert!((sum - r.tether_velocity_m_s).norm() <= 1e-9 * r.velocity.norm());
        crate::modal::tests::assert_generalised_eigen(&buoy, &h, &pto, &modal);
    }
}

/// The paper's plain under-relaxed iteration U <- (U + |u(b(U))|) / 2, run to
/// `rel_tol`: the reference the accelerated fixed point must reproduce.
fn paper_relaxation(system: &LinearSystem, c_lin: f64, rel_tol: f64) -> (Vector3<Complex>, usize) {
    let scale = c_lin * system.drag_scale_kg_m;
    let mut amp = [1.0f64; 2];
    for n in 1..=100_000 {
        let u = system.velocity(scale * amp[0], scale * amp[1]).unwrap();
        let got = [u[0].norm(), u[1].norm()];
        let converged = (0..2).all(|i| (got[i] - amp[i]).abs() <= rel_tol * amp[i].max(got[i]));
        if converged {
            return (u, n);
        }
        amp = [0.5 * (amp[0] + got[0]), 0.5 * (amp[1] + got[1])];
    }
    panic!("paper relaxation did not converge");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Same fixed point as the paper's scheme (to its tolerance), in fewer
    /// linear solves, with the residual reported at the returned point.
    #[test]
    fn prop_accelerated_drag_matches_paper_relaxation(buoy in random_buoy(), pto in random_pto(),
                                                      omega in 0.3f64..1.9, lorentz in any::<bool>(),
                                                      start in 1e-3f64..1e2) {
        prop_assume!(pto.tether_length_m <= buoy.max_tether_length_m());
        let model = if lorentz { DragModel::Lorentz } else { DragModel::Amplitude };
        let settings = DragSettings { initial_velocity_m_s: start, ..DragSettings::with_model(model) };
        let system = LinearSystem::new(&buoy, &hydro(omega), &pto, 0.1);
        let (u, outcome) = drag_fixed_point(&system, model.factor(), &settings).unwrap();
        prop_assert_eq!(outcome.status, DragStatus::Converged);
        prop_assert!(outcome.residual <= settings.rel_tol);
        let scale = model.factor() * system.drag_scale_kg_m;
        let amps = [outcome.damping_surge_n_s_m / scale, outcome.damping_heave_n_s_m / scale];
        for i in 0..2 {
            let r = (u[i].norm() - amps[i]).abs() / amps[i].max(u[i].norm());
            // Dampers / scale round the amplitudes by ~1e-16.
            prop_assert!(r <= outcome.residual + 1e-14);
        }
        // The paper's iteration converged 100x tighter: both sit within
        // ~1e-8 of the true fixed point, far inside 1e-6.
        let (reference, paper_solves) = paper_relaxation(&system, model.factor(), 1e-10);
        prop_assert!((u - reference).norm() <= 1e-6 * reference.norm());
        prop_assert!(outcome.iterations <= paper_solves);
    }
}
