//! Modal analysis (SPEC section 6): natural frequencies and mode shapes of
//! K v = lambda (M + A(omega)) v, decoupled estimates (P15, P16), the modal
//! response X = v^{-1} u, modal PTO velocities (P22, P23) and the phase
//! difference psi between Modes 1 and 2.
//!
//! Conventions: A is evaluated at the excitation frequency (the paper's
//! choice). Modes are ordered by natural frequency ascending; each mode shape
//! has unit Euclidean norm over (surge m, heave m, pitch rad) with its
//! largest-magnitude component positive.

use nalgebra::{Matrix3, SymmetricEigen, Vector3, U3};
use serde::{Deserialize, Serialize};

use crate::buoy::Buoy;
use crate::hydro::HydroCoefficients;
use crate::response::{PtoSettings, Response};
use crate::Complex;

/// Decoupled natural-frequency estimates used as optimiser seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DecoupledEstimates {
    /// Heave: omega_z = sqrt(K_pto / (m + A33)) (P15), rad/s.
    pub heave_rad_s: f64,
    /// Surge (inverted pendulum): omega_x = sqrt(g (rho V - m) / ((L + r)(m + A11))) (P16), rad/s.
    pub surge_rad_s: f64,
}

impl DecoupledEstimates {
    /// Estimates for `buoy` with `pto` and the added masses of `hydro`.
    pub fn new(buoy: &Buoy, hydro: &HydroCoefficients, pto: &PtoSettings) -> Self {
        let m = buoy.mass_kg;
        Self {
            heave_rad_s: (pto.stiffness_n_m.max(0.0) / (m + hydro.added_mass_heave_kg)).sqrt(),
            surge_rad_s: surge_pendulum_rad_s(buoy, hydro, pto.tether_length_m),
        }
    }
}

/// P16 alone: the surge natural frequency of the inverted pendulum of tether
/// length `tether_length_m`, rad/s.
pub fn surge_pendulum_rad_s(buoy: &Buoy, hydro: &HydroCoefficients, tether_length_m: f64) -> f64 {
    let m = buoy.mass_kg;
    (buoy.env.g_m_s2 * (buoy.displaced_mass_kg - m)
        / ((tether_length_m + buoy.radius_m()) * (m + hydro.added_mass_surge_kg)))
        .sqrt()
}

/// Natural frequencies and mode shapes of one design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModalAnalysis {
    /// Eigenvalues lambda = omega_n^2, ascending, rad^2/s^2.
    pub eigenvalues_rad2_s2: [f64; 3],
    /// Natural frequencies sqrt(lambda), ascending, rad/s. An unstable mode
    /// (lambda < 0) is reported as -sqrt(-lambda) and sets `unstable`.
    pub natural_frequencies_rad_s: [f64; 3],
    /// Mode shapes as columns (Mode 1, 2, 3), normalised as the module says.
    pub mode_shapes: Matrix3<f64>,
    /// True if any eigenvalue is negative.
    pub unstable: bool,
    /// Decoupled estimates (P15, P16).
    pub decoupled: DecoupledEstimates,
}

impl ModalAnalysis {
    /// Solves K v = lambda (M + A) v as a symmetric-definite problem: with
    /// M + A = L L^T, the symmetric eigenproblem of L^-1 K L^-T, v = L^-T w.
    /// Returns `None` only if M + A is not positive definite (cannot happen
    /// for a validated buoy with non-negative added mass).
    pub fn new(buoy: &Buoy, hydro: &HydroCoefficients, pto: &PtoSettings) -> Option<Self> {
        let mut mass = buoy.mass_matrix();
        mass[(0, 0)] += hydro.added_mass_surge_kg;
        mass[(1, 1)] += hydro.added_mass_heave_kg;
        let stiffness = buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m);
        let chol = mass.cholesky()?;
        let l = chol.l();
        let l_inv = l.try_inverse()?;
        let c = l_inv * stiffness * l_inv.transpose();
        let c = (c + c.transpose()) * 0.5;
        let eig: SymmetricEigen<f64, U3> = c.symmetric_eigen();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let back = l_inv.transpose();
        let mut eigenvalues = [0.0; 3];
        let mut freqs = [0.0; 3];
        let mut shapes = Matrix3::zeros();
        // An eigenvalue within rounding of zero (a DOF without a spring,
        // K = 0) is neutral, not unstable: rounding must not flip its sign.
        let scale = eig.eigenvalues.iter().fold(0.0f64, |m, l| m.max(l.abs()));
        for (col, &idx) in order.iter().enumerate() {
            let raw = eig.eigenvalues[idx];
            let lambda = if raw.abs() <= 1e-12 * scale { 0.0 } else { raw };
            eigenvalues[col] = lambda;
            freqs[col] = lambda.signum() * lambda.abs().sqrt();
            let v: Vector3<f64> = back * eig.eigenvectors.column(idx);
            shapes.set_column(col, &normalise(v));
        }
        Some(Self {
            eigenvalues_rad2_s2: eigenvalues,
            natural_frequencies_rad_s: freqs,
            mode_shapes: shapes,
            unstable: eigenvalues.iter().any(|&l| l < 0.0),
            decoupled: DecoupledEstimates::new(buoy, hydro, pto),
        })
    }

    /// Modal decomposition of a forced response (P20-P23).
    pub fn modal_response(&self, buoy: &Buoy, response: &Response) -> Option<ModalResponse> {
        let v = self.mode_shapes.map(Complex::from);
        let amplitudes = v.lu().solve(&response.velocity)?;
        let j = buoy.pto_jacobian();
        let pto_velocities_m_s = [0, 1, 2].map(|i| {
            let jm = (j * self.mode_shapes.column(i))[(0, 0)];
            amplitudes[i] * jm
        });
        let psi_deg = (amplitudes[1] / amplitudes[0]).arg().to_degrees();
        Some(ModalResponse {
            amplitudes,
            pto_velocities_m_s,
            psi_deg,
        })
    }
}

/// Unit Euclidean norm, largest-magnitude component positive.
fn normalise(v: Vector3<f64>) -> Vector3<f64> {
    let n = v.norm();
    let big = v
        .iter()
        .copied()
        .fold(0.0f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
    v * (big.signum() / n)
}

/// The forced response seen through the modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModalResponse {
    /// Modal velocity amplitudes X = v^{-1} u (P20).
    pub amplitudes: Vector3<Complex>,
    /// PTO extension velocity from each mode, (J v)_i X_i (P22, P23), m/s.
    /// They sum to the total tether velocity.
    pub pto_velocities_m_s: [Complex; 3],
    /// Phase difference psi = arg(X_2 / X_1), degrees in (-180, 180].
    pub psi_deg: f64,
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::buoy::BuoySpec;
    use crate::environment::Environment;
    use crate::hydro::table::HydroTable;
    use crate::hydro::HydroSource;

    /// K V = (M + A) V Lambda, V^T (M + A) V diagonal, shapes normalised.
    pub(crate) fn assert_generalised_eigen(
        buoy: &Buoy,
        hydro: &HydroCoefficients,
        pto: &PtoSettings,
        modal: &ModalAnalysis,
    ) {
        let mut mass = buoy.mass_matrix();
        mass[(0, 0)] += hydro.added_mass_surge_kg;
        mass[(1, 1)] += hydro.added_mass_heave_kg;
        let k = buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m);
        let v = modal.mode_shapes;
        let lambda = Matrix3::from_diagonal(&Vector3::from(modal.eigenvalues_rad2_s2));
        let residual =
            (k * v - mass * v * lambda).norm() / ((k * v).norm() + (mass * v * lambda).norm());
        assert!(residual < 1e-12, "eigen residual {residual}");
        let g = v.transpose() * mass * v;
        for i in 0..3 {
            assert!((v.column(i).norm() - 1.0).abs() < 1e-14);
            let big =
                v.column(i)
                    .iter()
                    .copied()
                    .fold(0.0f64, |a, x| if x.abs() > a.abs() { x } else { a });
            assert!(big > 0.0);
            for j in 0..3 {
                if i != j {
                    let rel = g[(i, j)].abs() / (g[(i, i)] * g[(j, j)]).sqrt();
                    assert!(rel < 1e-12, "(M+A)-orthogonality {i},{j}: {rel}");
                }
            }
        }
        let f = modal.natural_frequencies_rad_s;
        assert!(f[0] <= f[1] && f[1] <= f[2]);
    }

    fn setup(spec: BuoySpec, omega: f64) -> (Buoy, HydroCoefficients) {
        (
            Buoy::new(spec, Environment::default()).unwrap(),
            HydroTable::paper_panel().coefficients(omega).unwrap(),
        )
    }

    #[test]
    fn analytic_modes_of_paper_buoy_are_m_orthogonal() {
        let (b, h) = setup(BuoySpec::paper_spamd(), 0.48);
        let pto = PtoSettings {
            stiffness_n_m: 1.2e5,
            damping_n_s_m: 1e5,
            tether_length_m: 17.0,
        };
        let modal = ModalAnalysis::new(&b, &h, &pto).unwrap();
        assert_generalised_eigen(&b, &h, &pto, &modal);
        assert!(!modal.unstable);
    }

    #[test]
    fn analytic_generic_heave_mode_is_p15_exactly() {
        let (b, h) = setup(BuoySpec::paper_spamd().generic(), 0.48);
        let pto = PtoSettings {
            stiffness_n_m: 1.2e5,
            damping_n_s_m: 1e5,
            tether_length_m: 17.0,
        };
        let modal = ModalAnalysis::new(&b, &h, &pto).unwrap();
        let heave_mode = (0..3)
            .find(|&i| modal.mode_shapes[(1, i)].abs() > 0.999)
            .expect("a pure heave mode");
        let f = modal.natural_frequencies_rad_s[heave_mode];
        assert!((f - modal.decoupled.heave_rad_s).abs() < 1e-12 * f);
    }

    #[test]
    fn negative_pto_stiffness_is_reported_unstable() {
        let (b, h) = setup(BuoySpec::paper_spamd(), 0.48);
        let pto = PtoSettings {
            stiffness_n_m: -5e6,
            damping_n_s_m: 1e5,
            tether_length_m: 17.0,
        };
        let modal = ModalAnalysis::new(&b, &h, &pto).unwrap();
        assert!(modal.unstable && modal.natural_frequencies_rad_s[0] < 0.0);
    }
}
