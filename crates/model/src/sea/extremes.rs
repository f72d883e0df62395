//! The limits of a design in a sea state: each limited quantity as a
//! Gaussian process summed over the components, and the statistic of it the
//! limit bounds (SPEC section 10.9).

use nalgebra::Vector3;

use super::response::{SeaSolution, SeaSystem};
use crate::buoy::Buoy;
use crate::limits::{Admissibility, LimitValue, Limits, SeaStatistic};
use crate::Complex;

impl SeaSystem {
    /// Every limit of `limits` at `solution`: for each, the component
    /// phasors q_i (the limit's map of X_i = u_i / (j omega_i), relative to
    /// the component's surface elevation a_i where the limit says so, or the
    /// PTO force (B + K / (j omega_i)) dL_dot_i), sigma^2 = sum 1/2 |q_i|^2,
    /// sigma_dot^2 = sum 1/2 omega_i^2 |q_i|^2, and `statistic` of them.
    pub fn limit_checks(
        &self,
        buoy: &Buoy,
        solution: &SeaSolution,
        limits: &Limits,
        statistic: SeaStatistic,
    ) -> Admissibility {
        let entries = limits.entries(buoy);
        let mut m0 = vec![0.0f64; entries.len()];
        let mut m2 = vec![0.0f64; entries.len()];
        let j = Vector3::new(0.0, 1.0, self.lever_m).map(Complex::from);
        let (k, b) = (self.pto.stiffness_n_m, self.pto.damping_n_s_m);
        for ((s, u), &a) in self
            .systems
            .iter()
            .zip(&solution.velocities)
            .zip(&self.amplitudes_m)
        {
            let w = s.omega_rad_s;
            let jw = Complex::new(0.0, w);
            let x = u.map(|v| v / jw);
            let force = Complex::new(b, -k / w) * j.dot(u);
            for (i, &(name, _)) in entries.iter().enumerate() {
                let q = name.map(self.lever_m).phasor(&x, a, force).norm_sqr();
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
}
