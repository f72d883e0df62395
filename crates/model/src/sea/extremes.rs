//! The limits of a design in a sea state: each limited quantity as a
//! Gaussian process summed over the components, and the statistic of it the
//! limit bounds (SPEC section 10.9).

use nalgebra::Vector3;

use super::response::{SeaSolution, SeaSystem};
use crate::buoy::Buoy;
use crate::limits::{Admissibility, LimitValue, Limits, SeaStatistic};
use crate::response::PtoSettings;
use crate::Complex;

/// One component's motion as the limits see it.
#[derive(Debug, Clone, Copy)]
pub struct ComponentVelocity {
    /// Component frequency omega_i, rad/s.
    pub omega_rad_s: f64,
    /// Component surface-elevation amplitude a_i, m.
    pub amplitude_m: f64,
    /// Velocity phasor u_i (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
}

/// Every limit of `limits` for `buoy` with `pto` moving with the component
/// velocities `components`: for each limit, the component phasors q_i (the
/// limit's map of X_i = u_i / (j omega_i), relative to the component's
/// surface elevation a_i where the limit says so, or the PTO force
/// (B + K / (j omega_i)) dL_dot_i), sigma^2 = sum 1/2 |q_i|^2,
/// sigma_dot^2 = sum 1/2 omega_i^2 |q_i|^2, and `statistic` of them.
///
/// The one formula of the sea-state limit checks: [`SeaSystem::limit_checks`]
/// calls it with its solved velocities, and a faster solver of the same
/// fixed point can call it with its own.
pub fn sea_limit_checks(
    buoy: &Buoy,
    pto: &PtoSettings,
    components: impl IntoIterator<Item = ComponentVelocity>,
    limits: &Limits,
    statistic: SeaStatistic,
) -> Admissibility {
    let lever_m = buoy.pitch_lever_m();
    let entries = limits.entries(buoy);
    let mut m0 = vec![0.0f64; entries.len()];
    let mut m2 = vec![0.0f64; entries.len()];
    let j = Vector3::new(0.0, 1.0, lever_m).map(Complex::from);
    let (k, b) = (pto.stiffness_n_m, pto.damping_n_s_m);
    for c in components {
        let (w, u, a) = (c.omega_rad_s, &c.velocity, c.amplitude_m);
        let jw = Complex::new(0.0, w);
        let x = u.map(|v| v / jw);
        let force = Complex::new(b, -k / w) * j.dot(u);
        for (i, &(name, _)) in entries.iter().enumerate() {
            let q = name.map(lever_m).phasor(&x, a, force).norm_sqr();
            m0[i] += 0.5 * q;
            m2[i] += 0.5 * w * w * q;
        }
    }
    Admissibility::of(
        entries
            .iter()
            .enumerate()
            .map(|(i, &(name, limit))| {
                let v = statistic.amplitude(m0[i].sqrt(), m2[i].sqrt());
                LimitValue::new(name, limit, v)
            })
            .collect(),
    )
}

impl SeaSystem {
    /// Every limit of `limits` at `solution` ([`sea_limit_checks`] of its
    /// velocities).
    pub fn limit_checks(
        &self,
        buoy: &Buoy,
        solution: &SeaSolution,
        limits: &Limits,
        statistic: SeaStatistic,
    ) -> Admissibility {
        let components = self
            .systems
            .iter()
            .zip(&solution.velocities)
            .zip(&self.amplitudes_m)
            .map(|((s, u), &a)| ComponentVelocity {
                omega_rad_s: s.omega_rad_s,
                amplitude_m: a,
                velocity: *u,
            });
        sea_limit_checks(buoy, &self.pto, components, limits, statistic)
    }
}
