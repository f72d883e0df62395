//! The Froude-Krylov part of a sphere's wave excitation, and so the split of
//! the excitation into Froude-Krylov and diffraction forces that panel codes
//! report (Capytaine's `Froude_Krylov_force` and `diffraction_force`).
//!
//! The Froude-Krylov force is the undisturbed incident pressure integrated
//! over the hull. For a sphere it is exact in closed form (docs/HYDRO.md
//! section 11): the incident pressure p is harmonic inside the sphere, so by
//! the divergence theorem and the mean-value property of harmonic functions
//! F = -(surface integral of p n) = -(volume integral of grad p)
//! = -V grad p(centre). The moment about the centre vanishes (every normal
//! passes through it). The diffraction force is the total excitation minus
//! this part.
//!
//! Conventions as [`HydroCoefficients`]: exp(+j omega t), per unit wave
//! amplitude, wave toward +x with its crest over the sphere centre at t = 0.

use super::{wavenumber_rad_m, HydroCoefficients, SphereGeometry};
use crate::environment::{Environment, WaterDepth};
use crate::error::ModelError;
use crate::Complex;

/// The excitation of one frequency split into its two parts; each pair sums
/// to the total excitation it was split from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcitationSplit {
    /// Surge Froude-Krylov force per unit wave amplitude, N/m.
    pub froude_krylov_surge_n_m: Complex,
    /// Heave Froude-Krylov force per unit wave amplitude, N/m.
    pub froude_krylov_heave_n_m: Complex,
    /// Surge diffraction force per unit wave amplitude, N/m.
    pub diffraction_surge_n_m: Complex,
    /// Heave diffraction force per unit wave amplitude, N/m.
    pub diffraction_heave_n_m: Complex,
}

/// The Froude-Krylov force (surge, heave) per unit wave amplitude on a
/// sphere of `geometry` in `env` at `omega_rad_s`, N/m.
///
/// With p = rho g Z(z) e^{-j k x} the incident dynamic pressure per unit
/// amplitude (Z = cosh k(z + h) / cosh k h, or e^{k z} in deep water),
/// F = -V grad p at the centre (x = 0, z = -f):
/// F_x = -V dp/dx = j k rho g V Z(-f) and
/// F_z = -V dp/dz = -k rho g V sinh k(h - f) / cosh k h (deep: -k rho g V e^{-k f}).
pub fn froude_krylov_n_m(
    geometry: &SphereGeometry,
    env: &Environment,
    omega_rad_s: f64,
) -> Result<(Complex, Complex), ModelError> {
    geometry.validate()?;
    env.validate()?;
    let k = wavenumber_rad_m(omega_rad_s, env.g_m_s2, geometry.water_depth)?;
    let a = geometry.radius_m;
    let f = geometry.centre_depth_m;
    let volume_m3 = 4.0 / 3.0 * std::f64::consts::PI * a * a * a;
    // cosh k(h - f) / cosh k h and sinh k(h - f) / cosh k h written with
    // decaying exponentials only, so nothing overflows for k h >> 1.
    let decay = (-k * f).exp();
    let (level, slope) = match geometry.water_depth {
        WaterDepth::Infinite => (decay, decay),
        WaterDepth::Finite(h) => {
            let bed = (-2.0 * k * (h - f)).exp();
            let norm = 1.0 + (-2.0 * k * h).exp();
            (decay * (1.0 + bed) / norm, decay * (1.0 - bed) / norm)
        }
    };
    let rho_g_v = env.rho_kg_m3 * env.g_m_s2 * volume_m3;
    let surge = Complex::new(0.0, k * rho_g_v * level);
    let heave = Complex::new(-k * rho_g_v * slope, 0.0);
    Ok((surge, heave))
}

/// Splits the excitation of `coefficients` (of the sphere `geometry` in
/// `env`, at their own frequency) into Froude-Krylov and diffraction parts.
pub fn split_excitation(
    geometry: &SphereGeometry,
    env: &Environment,
    coefficients: &HydroCoefficients,
) -> Result<ExcitationSplit, ModelError> {
    let (fk_surge, fk_heave) = froude_krylov_n_m(geometry, env, coefficients.omega_rad_s)?;
    Ok(ExcitationSplit {
        froude_krylov_surge_n_m: fk_surge,
        froude_krylov_heave_n_m: fk_heave,
        diffraction_surge_n_m: coefficients.excitation_surge_n_m - fk_surge,
        diffraction_heave_n_m: coefficients.excitation_heave_n_m - fk_heave,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::multipole::{Multipole, MultipoleSettings};
    use crate::HydroSource;

    fn paper_sphere() -> SphereGeometry {
        SphereGeometry {
            radius_m: 5.0,
            centre_depth_m: 8.0,
            water_depth: WaterDepth::Finite(60.0),
        }
    }

    /// G. I. Taylor's long-wave limit: a small body in a slowly varying flow
    /// feels (rho V + A) times the undisturbed fluid acceleration, of which
    /// rho V is the Froude-Krylov part, so X / F_FK -> 1 + A / (rho V) as
    /// k a -> 0 (the correction is O((k a)^2) relative, here 1e-4).
    #[test]
    fn analytic_taylor_long_wave_excitation_is_froude_krylov_times_one_plus_added_mass() {
        let env = Environment::default();
        for depth in [WaterDepth::Finite(60.0), WaterDepth::Infinite] {
            let sphere = SphereGeometry {
                water_depth: depth,
                ..paper_sphere()
            };
            let solver = Multipole::new(sphere, env, MultipoleSettings::default()).unwrap();
            let rho_v = env.rho_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * 125.0;
            for omega in [0.05, 0.1] {
                let c = solver.coefficients(omega).unwrap();
                let (fk_surge, fk_heave) = froude_krylov_n_m(&sphere, &env, omega).unwrap();
                let ka = c.wavenumber_rad_m * 5.0;
                let tol = 10.0 * ka * ka;
                let surge = c.excitation_surge_n_m / fk_surge;
                let heave = c.excitation_heave_n_m / fk_heave;
                let expect_surge = 1.0 + c.added_mass_surge_kg / rho_v;
                let expect_heave = 1.0 + c.added_mass_heave_kg / rho_v;
                assert!(
                    (surge - expect_surge).norm() < tol * expect_surge,
                    "{depth:?} {omega}: {surge} vs {expect_surge}"
                );
                assert!(
                    (heave - expect_heave).norm() < tol * expect_heave,
                    "{depth:?} {omega}: {heave} vs {expect_heave}"
                );
            }
        }
    }

    /// The two parts add up to the total, and the Froude-Krylov force of a
    /// deep-water sphere is the closed form rho g V k e^{-k f} (x j in surge).
    #[test]
    fn analytic_split_sums_to_the_total_and_deep_water_matches_the_closed_form() {
        let env = Environment::default();
        let sphere = SphereGeometry {
            water_depth: WaterDepth::Infinite,
            ..paper_sphere()
        };
        let solver = Multipole::new(sphere, env, MultipoleSettings::default()).unwrap();
        for omega in [0.3, 0.8, 2.0, 6.0] {
            let c = solver.coefficients(omega).unwrap();
            let s = split_excitation(&sphere, &env, &c).unwrap();
            let sum = s.froude_krylov_heave_n_m + s.diffraction_heave_n_m;
            assert!((sum - c.excitation_heave_n_m).norm() <= 1e-12 * c.excitation_heave_n_m.norm());
            let k = omega * omega / env.g_m_s2;
            let v = 4.0 / 3.0 * std::f64::consts::PI * 125.0;
            let closed = env.rho_kg_m3 * env.g_m_s2 * v * k * (-k * 8.0).exp();
            assert!((s.froude_krylov_heave_n_m + closed).norm() <= 1e-12 * closed);
            assert!(
                (s.froude_krylov_surge_n_m - Complex::new(0.0, closed)).norm() <= 1e-12 * closed
            );
        }
    }

    /// A bed 200 radii down gives the deep-water force (the bed terms are
    /// e^{-2 k (h - f)}, negligible once k h >> 1).
    #[test]
    fn prop_far_bed_froude_krylov_is_deep_water() {
        let env = Environment::default();
        let deep = SphereGeometry {
            water_depth: WaterDepth::Infinite,
            ..paper_sphere()
        };
        let far = SphereGeometry {
            water_depth: WaterDepth::Finite(1000.0),
            ..paper_sphere()
        };
        for omega in [0.4, 1.0, 3.0] {
            let (a1, a3) = froude_krylov_n_m(&deep, &env, omega).unwrap();
            let (b1, b3) = froude_krylov_n_m(&far, &env, omega).unwrap();
            assert!((a1 - b1).norm() <= 1e-9 * a1.norm() && (a3 - b3).norm() <= 1e-9 * a3.norm());
        }
    }
}
