//! Tests of the multipole solver, named by where the expected numbers come from.

use super::integrals::{QuadratureLayout, Scaled};
use super::system::ln_factorials;
use super::*;
use crate::Complex;

const CHECK_VALUES: &str = include_str!("../../../data/sphere-multipole-check-values.json");
const PANEL: &str = include_str!("../../../data/sphere-paper-geometry-panel.json");

fn sphere(a: f64, f: f64, h: Option<f64>) -> SphereGeometry {
    SphereGeometry {
        radius_m: a,
        centre_depth_m: f,
        water_depth: h.map_or(WaterDepth::Infinite, WaterDepth::Finite),
    }
}

fn phase_deg(z: Complex) -> f64 {
    z.arg().to_degrees()
}

/// Runs one check-value case; returns the largest deviations measured
/// (relative magnitude, phase degrees).
fn check_case(case_index: usize) -> (f64, f64) {
    let doc: serde_json::Value = serde_json::from_str(CHECK_VALUES).unwrap();
    let case = &doc["cases"][case_index];
    let f_a = case["centre_depth_over_radius"].as_f64().unwrap();
    let h_a = case["water_depth_over_radius"].as_f64();
    let a = 1.0;
    let env = Environment::default();
    let mp = Multipole::new(
        sphere(a, f_a * a, h_a.map(|h| h * a)),
        env,
        MultipoleSettings::default(),
    )
    .unwrap();
    let v = 4.0 / 3.0 * std::f64::consts::PI * a.powi(3);
    let (rho, g) = (env.rho_kg_m3, env.g_m_s2);
    let (mut worst_rel, mut worst_phase) = (0.0f64, 0.0f64);
    for row in case["rows"].as_array().unwrap() {
        // k a is given exactly (K a is k a tanh(k h) rounded to 6 digits):
        // derive K from it, and check the rounded K a is consistent.
        let k_a = row["k_a"].as_f64().unwrap();
        let big_k_a = match h_a {
            Some(h) => k_a * (k_a * h).tanh(),
            None => k_a,
        };
        let given_big_k_a = row["K_a"].as_f64().unwrap();
        assert!(
            (big_k_a - given_big_k_a).abs() < 1e-6,
            "K_a {big_k_a} vs {given_big_k_a}"
        );
        let omega = (big_k_a * g / a).sqrt();
        let c = mp.solve(omega).unwrap().coefficients;
        assert!((c.wavenumber_rad_m * a - k_a).abs() < 1e-12 * k_a);
        let got = [
            ("added_mass_heave", c.added_mass_heave_kg / (rho * v)),
            ("damping_heave", c.damping_heave_n_s_m / (rho * v * omega)),
            ("added_mass_surge", c.added_mass_surge_kg / (rho * v)),
            ("damping_surge", c.damping_surge_n_s_m / (rho * v * omega)),
            (
                "excitation_heave_abs",
                c.excitation_heave_n_m.norm() * a / (rho * g * v),
            ),
            (
                "excitation_surge_abs",
                c.excitation_surge_n_m.norm() * a / (rho * g * v),
            ),
        ];
        for (key, value) in got {
            let expected = row[key].as_f64().unwrap();
            // 1e-6 relative, or half a unit of the 7th printed decimal.
            let tol = 1e-6 * expected.abs() + 0.5e-7 * (1.0 + 1e-9);
            assert!(
                (value - expected).abs() <= tol,
                "case {case_index} k_a {k_a} {key}: got {value:.9}, expected {expected}"
            );
            worst_rel = worst_rel.max((value - expected).abs() / expected.abs());
        }
        for (key, z) in [
            ("excitation_heave_phase_deg", c.excitation_heave_n_m),
            ("excitation_surge_phase_deg", c.excitation_surge_n_m),
        ] {
            let expected = row[key].as_f64().unwrap();
            let mut diff = phase_deg(z) - expected;
            diff -= 360.0 * (diff / 360.0).round();
            assert!(
                diff.abs() <= 1e-4,
                "case {case_index} k_a {k_a} {key}: got {}, expected {expected}",
                phase_deg(z)
            );
            worst_phase = worst_phase.max(diff.abs());
        }
    }
    (worst_rel, worst_phase)
}

#[test]
fn xval_multipole_finite_depth_f15_h333() {
    let w = check_case(0);
    eprintln!("case 0 worst {w:?}");
}

#[test]
fn xval_multipole_infinite_depth_f15() {
    let w = check_case(1);
    eprintln!("case 1 worst {w:?}");
}

#[test]
fn xval_multipole_infinite_depth_f20() {
    let w = check_case(2);
    eprintln!("case 2 worst {w:?}");
}

#[test]
fn xval_multipole_finite_depth_f20_h50() {
    let w = check_case(3);
    eprintln!("case 3 worst {w:?}");
}
