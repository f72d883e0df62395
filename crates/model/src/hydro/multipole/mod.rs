//! Linton's (1991) multipole method for a submerged sphere (docs/HYDRO.md).
//!
//! # Conventions
//!
//! - Public results ([`HydroCoefficients`]) use the time factor
//!   exp(+j omega t) of SPEC section 1; the derivation and the internal
//!   solution use exp(-i omega t), in which HYDRO.md was checked. Added mass
//!   and damping are the same in both; the excitation is conjugated at the
//!   boundary.
//! - Excitation is per unit incident wave amplitude, for a wave travelling
//!   toward +x with its crest over the sphere centre at t = 0.
//! - Internally every length is scaled by the radius a (K a, k0 a, f / a,
//!   h / a); the non-dimensional results are A / (rho V), B / (rho V omega)
//!   and X a / (rho g V) with V = 4 pi a^3 / 3, as in the check values.
//!
//! # Method
//!
//! The potential of each mode (heave: azimuthal order m = 0, surge: m = 1)
//! is a sum of N finite-depth (or deep-water) multipoles. The image part of
//! each multipole is expanded about the sphere centre with coefficients
//! given by wave integrals J (principal value plus i pi times the residue at
//! k0). Each distinct integral (depending on n + s and two parities only) is
//! computed once per frequency in a single pass over a shared set of
//! composite Gauss-Legendre nodes. The N x N matrix is shared by the
//! radiation and diffraction problems of the same m and is factored once.
//! N is chosen from the geometry: the error falls by about rho_c^2 per order,
//! rho_c = a / (d + sqrt(d^2 - a^2)), d = min(f, h - f).
//!
//! # Example
//!
//! ```
//! use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
//! use spamd_model::{Environment, HydroSource, SphereGeometry, WaterDepth};
//!
//! let sphere = SphereGeometry {
//!     radius_m: 5.0,
//!     centre_depth_m: 8.0,
//!     water_depth: WaterDepth::Finite(60.0),
//! };
//! let solver = Multipole::new(sphere, Environment::default(), MultipoleSettings::default())?;
//! let c = solver.coefficients(0.8)?;
//! let rho_v = 1025.0 * 4.0 / 3.0 * std::f64::consts::PI * 125.0;
//! assert!((c.added_mass_heave_kg / rho_v - 0.6).abs() < 0.1);
//! // Richer: the truncation order and the identity residuals.
//! let r = solver.solve(0.8)?;
//! assert!(r.truncation_order >= 10 && r.energy_residual < 1e-9);
//! # Ok::<(), spamd_model::ModelError>(())
//! ```

mod integrals;
mod limits;
mod quadrature;
mod system;
#[cfg(test)]
mod tests;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::{wavenumber_rad_m, HydroCoefficients, HydroSource, SphereGeometry};
use crate::environment::{Environment, WaterDepth};
use crate::error::ModelError;
use integrals::{QuadratureLayout, Scaled, WaveIntegrals};
use system::{ln_factorials, solve_order, OrderSolution};

pub use limits::{AddedMassLimit, AddedMassLimits};

/// Largest truncation order accepted in [`MultipoleSettings::max_order`].
pub const MAX_ORDER_LIMIT: usize = 200;

/// Accuracy settings of the multipole solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MultipoleSettings {
    /// Target relative truncation error of the coefficients, in (0, 1).
    /// Default 1e-8.
    pub rel_tol: f64,
    /// Cap on the truncation order N, 1..=[`MAX_ORDER_LIMIT`]. Default 60
    /// (1e-8 needs N = 13 at the paper's geometry and N = 25 for a top gap
    /// of 0.1 a; the cap only binds for a sphere almost touching a boundary).
    pub max_order: usize,
}

impl Default for MultipoleSettings {
    fn default() -> Self {
        Self {
            rel_tol: 1e-8,
            max_order: 60,
        }
    }
}

impl MultipoleSettings {
    /// Checks `rel_tol` is finite in (0, 1) and `max_order` in 1..=200.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(ModelError::InvalidInput {
                field: "rel_tol",
                value: self.rel_tol,
                rule: "must be finite and in (0, 1)".into(),
            });
        }
        if self.max_order == 0 || self.max_order > MAX_ORDER_LIMIT {
            return Err(ModelError::InvalidInput {
                field: "max_order",
                value: self.max_order as f64,
                rule: format!("must be in 1..={MAX_ORDER_LIMIT}"),
            });
        }
        Ok(())
    }
}

/// The multipole solution at one frequency with its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MultipoleResult {
    /// The coefficients (exp(+j omega t)).
    pub coefficients: HydroCoefficients,
    /// Truncation order N used (multipoles per mode).
    pub truncation_order: usize,
    /// True if N was limited by `max_order` below the order `rel_tol` asks for.
    pub order_capped: bool,
    /// Largest relative mismatch |X_direct - X_Haskind| / |X_direct| over
    /// surge and heave (an exact identity at every N: rounding level).
    pub haskind_residual: f64,
    /// Largest relative mismatch between B and k0 |X|^2 / (c rho g C_g),
    /// c = 4 for heave and 8 for surge, over both modes (energy identity,
    /// exact at every N: rounding level).
    pub energy_residual: f64,
}

/// Multipole hydrodynamic source for one sphere in one sea.
#[derive(Debug, Clone)]
pub struct Multipole {
    geometry: SphereGeometry,
    env: Environment,
    settings: MultipoleSettings,
    order: usize,
    order_capped: bool,
    ln_fact: Vec<f64>,
}

/// Truncation order from docs/HYDRO.md section 7: N ~ ln(tol) / (2 ln rho_c) + 4.
fn order_for(d_over_a: f64, rel_tol: f64) -> usize {
    let rho_c = 1.0 / (d_over_a + (d_over_a * d_over_a - 1.0).sqrt());
    let n = (rel_tol.ln() / (2.0 * rho_c.ln())).ceil() + 4.0;
    if n.is_finite() && n > 0.0 {
        n.min(1e6) as usize
    } else {
        usize::MAX
    }
}

impl Multipole {
    /// Validates the inputs and fixes the truncation order.
    ///
    /// Errors: non-finite or non-positive lengths or constants, a sphere that
    /// pierces the free surface (`centre_depth_m` <= `radius_m`) or touches
    /// the bed (`water_depth_m` <= f + a), settings out of range.
    pub fn new(
        geometry: SphereGeometry,
        env: Environment,
        settings: MultipoleSettings,
    ) -> Result<Multipole, ModelError> {
        geometry.validate()?;
        env.validate()?;
        settings.validate()?;
        let p = Self::scaled_geometry(&geometry);
        let wanted = order_for(p.nearest_plane(), settings.rel_tol).max(2);
        let order = wanted.min(settings.max_order);
        Ok(Multipole {
            geometry,
            env,
            settings,
            order,
            order_capped: wanted > settings.max_order,
            ln_fact: ln_factorials(2 * MAX_ORDER_LIMIT + 2),
        })
    }

    /// The sphere.
    pub fn geometry(&self) -> &SphereGeometry {
        &self.geometry
    }

    /// The fluid constants.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// The accuracy settings.
    pub fn settings(&self) -> &MultipoleSettings {
        &self.settings
    }

    /// Truncation order N used at every frequency (it depends on the geometry
    /// and `rel_tol` only).
    pub fn truncation_order(&self) -> usize {
        self.order
    }

    fn scaled_geometry(g: &SphereGeometry) -> Scaled {
        let a = g.radius_m;
        Scaled {
            big_k: 0.0,
            k0: 0.0,
            f: g.centre_depth_m / a,
            h: match g.water_depth {
                WaterDepth::Finite(h) => Some(h / a),
                WaterDepth::Infinite => None,
            },
        }
    }

    /// Coefficients and diagnostics at `omega_rad_s` (finite, > 0) with the
    /// automatic truncation order.
    pub fn solve(&self, omega_rad_s: f64) -> Result<MultipoleResult, ModelError> {
        self.solve_with_order(omega_rad_s, self.order)
    }

    /// As [`Multipole::solve`] at a forced truncation order (tests: the
    /// identities hold at every N).
    pub(crate) fn solve_with_order(
        &self,
        omega_rad_s: f64,
        order: usize,
    ) -> Result<MultipoleResult, ModelError> {
        let (p, sol) = self.solve_scaled(omega_rad_s, order)?;
        let a = self.geometry.radius_m;
        let rho = self.env.rho_kg_m3;
        let g = self.env.g_m_s2;
        let volume = 4.0 / 3.0 * std::f64::consts::PI * a.powi(3);
        let mass = rho * volume;
        let force = rho * g * volume / a;
        let coefficients = HydroCoefficients {
            omega_rad_s,
            wavenumber_rad_m: p.k0 / a,
            added_mass_surge_kg: mass * sol.added_mass(1),
            added_mass_heave_kg: mass * sol.added_mass(0),
            damping_surge_n_s_m: mass * omega_rad_s * sol.damping(1),
            damping_heave_n_s_m: mass * omega_rad_s * sol.damping(0),
            // exp(-i omega t) -> exp(+j omega t): conjugate.
            excitation_surge_n_m: (sol.excitation(1) * force).conj(),
            excitation_heave_n_m: (sol.excitation(0) * force).conj(),
        };
        let mut haskind_residual = 0.0f64;
        let mut energy_residual = 0.0f64;
        for m in 0..2 {
            let x = sol.excitation(m);
            haskind_residual =
                haskind_residual.max((x - sol.haskind_excitation(m)).norm() / x.norm());
            let b = sol.damping(m);
            energy_residual = energy_residual.max((b - sol.energy_damping(m)).abs() / b.abs());
        }
        Ok(MultipoleResult {
            coefficients,
            truncation_order: order,
            order_capped: order == self.order && self.order_capped,
            haskind_residual,
            energy_residual,
        })
    }

    /// The scaled (non-dimensional, exp(-i omega t)) solution at order N.
    pub(crate) fn solve_scaled(
        &self,
        omega_rad_s: f64,
        order: usize,
    ) -> Result<(Scaled, ScaledSolution), ModelError> {
        if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
            return Err(ModelError::InvalidInput {
                field: "omega_rad_s",
                value: omega_rad_s,
                rule: "must be finite and > 0".into(),
            });
        }
        let order = order.clamp(1, MAX_ORDER_LIMIT);
        let a = self.geometry.radius_m;
        let g = self.env.g_m_s2;
        let k0 = wavenumber_rad_m(omega_rad_s, g, self.geometry.water_depth)?;
        let mut p = Self::scaled_geometry(&self.geometry);
        p.big_k = omega_rad_s * omega_rad_s / g * a;
        p.k0 = k0 * a;
        let sol = solve_scaled_problem(&p, order, &self.ln_fact, &QuadratureLayout::default())
            .ok_or_else(|| ModelError::InvalidInput {
                field: "omega_rad_s",
                value: omega_rad_s,
                rule: "gives a singular multipole system (irregular frequency)".into(),
            })?;
        Ok((p, sol))
    }
}

impl HydroSource for Multipole {
    fn coefficients(&self, omega_rad_s: f64) -> Result<HydroCoefficients, ModelError> {
        Ok(self.solve(omega_rad_s)?.coefficients)
    }
}

/// Non-dimensional solution (exp(-i omega t)) for heave (m = 0) and surge
/// (m = 1).
#[derive(Debug, Clone)]
pub(crate) struct ScaledSolution {
    p: Scaled,
    orders: [OrderSolution; 2],
    ln_fact_small: Vec<f64>,
}

/// Solves both modes of a scaled problem at truncation N.
pub(crate) fn solve_scaled_problem(
    p: &Scaled,
    order: usize,
    ln_fact: &[f64],
    layout: &QuadratureLayout,
) -> Option<ScaledSolution> {
    let integrals = WaveIntegrals::compute(p, 2 * order, layout);
    let heave = solve_order(p, 0, order, &integrals, ln_fact)?;
    let surge = solve_order(p, 1, order, &integrals, ln_fact)?;
    Some(ScaledSolution {
        p: *p,
        orders: [heave, surge],
        ln_fact_small: ln_fact[..=order + 1].to_vec(),
    })
}

impl ScaledSolution {
    /// A / (rho V) for order m (0 heave, 1 surge).
    pub(crate) fn added_mass(&self, m: usize) -> f64 {
        -(1.0 + 3.0 * self.orders[m].x[0].re)
    }

    /// B / (rho V omega).
    pub(crate) fn damping(&self, m: usize) -> f64 {
        -3.0 * self.orders[m].x[0].im
    }

    /// X a / (rho g V) per unit wave amplitude, exp(-i omega t).
    pub(crate) fn excitation(&self, m: usize) -> Complex64 {
        self.orders[m].y[0] * -3.0
    }

    /// The excitation from the radiation potential (Haskind relation,
    /// docs/HYDRO.md section 6), normalised as [`ScaledSolution::excitation`]:
    /// (3/2) (1 + delta_{m0}) sum_n (n+m)!/(n-m)! b_n x_n.
    pub(crate) fn haskind_excitation(&self, m: usize) -> Complex64 {
        let o = &self.orders[m];
        let lf = &self.ln_fact_small;
        let sum: Complex64 = (1..=o.x.len())
            .map(|n| o.b[n - 1] * o.x[n - 1] * (lf[n + m] - lf[n - m]).exp())
            .sum();
        let factor = if m == 0 { 3.0 } else { 1.5 };
        sum * factor
    }

    /// The damping from the excitation (energy identity, docs/HYDRO.md section 6),
    /// normalised as [`ScaledSolution::damping`]:
    /// (2 pi / 3 or pi / 3) (k0 a)^2 |X|^2 / (K a (1 + 2 k0 h / sinh 2 k0 h)).
    pub(crate) fn energy_damping(&self, m: usize) -> f64 {
        let p = &self.p;
        let group = match p.h {
            Some(h) => {
                let e0 = (-2.0 * p.k0 * h).exp();
                1.0 + 4.0 * p.k0 * h * e0 / (1.0 - e0 * e0)
            }
            None => 1.0,
        };
        let c = if m == 0 { 2.0 } else { 1.0 } * std::f64::consts::PI / 3.0;
        c * p.k0 * p.k0 * self.excitation(m).norm_sqr() / (p.big_k * group)
    }
}
