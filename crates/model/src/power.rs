//! Absorbed power and its split, incident wave power and capture width
//! (SPEC section 5).

use serde::{Deserialize, Serialize};

/// Mean absorbed power and its heave / pitch / cross split (P27), watts.
/// The three parts sum to the total.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PowerSplit {
    /// Total mean power 1/2 B_pto |dL_dot|^2, W.
    pub total_w: f64,
    /// 1/2 B_pto |u_z|^2, W.
    pub heave_w: f64,
    /// 1/2 B_pto (r sin alpha)^2 |u_theta|^2, W.
    pub pitch_w: f64,
    /// B_pto r sin(alpha) Re{u_z conj(u_theta)}, W (may be negative).
    pub cross_w: f64,
}

/// The depth factor D(kh) in the wave power per metre of crest (P25).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DepthFactor {
    /// tanh(kh) (1 + 2kh / sinh 2kh): the finite-depth group-velocity form
    /// (Falnes 2002). Default.
    #[default]
    GroupVelocity,
    /// The paper's printed 2k int_{-h}^0 e^{2kz} dz = 1 - e^{-2kh}.
    Paper,
}

impl DepthFactor {
    /// D(kh) for wavenumber `k_rad_m` and depth `h_m` (infinite allowed: 1).
    pub fn value(self, k_rad_m: f64, h_m: f64) -> f64 {
        if !h_m.is_finite() {
            return 1.0;
        }
        let kh = k_rad_m * h_m;
        match self {
            DepthFactor::GroupVelocity => {
                // 2kh / sinh(2kh) = 4kh e^{-2kh} / (1 - e^{-4kh}): no overflow.
                let e = (-2.0 * kh).exp();
                let ratio = if kh < 1e-6 {
                    1.0
                } else {
                    4.0 * kh * e / (1.0 - e * e)
                };
                kh.tanh() * (1.0 + ratio)
            }
            DepthFactor::Paper => -(-2.0 * kh).exp_m1(),
        }
    }
}

/// Incident regular-wave energy flux.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveEnergyFlux {
    /// Power per metre of crest J = rho g^2 D(kh) A^2 / (4 omega), W/m.
    pub power_per_metre_w_m: f64,
    /// The depth factor value used.
    pub depth_factor: f64,
}

impl WaveEnergyFlux {
    /// J for density `rho_kg_m3`, gravity `g_m_s2`, frequency `omega_rad_s`,
    /// wavenumber `k_rad_m`, depth `h_m` and wave amplitude `amplitude_m`.
    pub fn new(
        rho_kg_m3: f64,
        g_m_s2: f64,
        omega_rad_s: f64,
        k_rad_m: f64,
        h_m: f64,
        amplitude_m: f64,
        factor: DepthFactor,
    ) -> Self {
        let d = factor.value(k_rad_m, h_m);
        Self {
            power_per_metre_w_m: rho_kg_m3 * g_m_s2 * g_m_s2 * d * amplitude_m * amplitude_m
                / (4.0 * omega_rad_s),
            depth_factor: d,
        }
    }

    /// Relative capture width RCW = P / (2 r J) (P24).
    pub fn rcw(&self, power_w: f64, radius_m: f64) -> f64 {
        power_w / (2.0 * radius_m * self.power_per_metre_w_m)
    }
}

/// Theoretical capture-width limits, expressed as RCW for a sphere of
/// radius `radius_m` at wavenumber `k_rad_m`: heave alone 1/k of crest,
/// surge 2/k more, all together 3/k.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CaptureLimits {
    /// Heave-only limit 1/(2 r k).
    pub heave_rcw: f64,
    /// Surge-only limit 2/(2 r k).
    pub surge_rcw: f64,
    /// Surge + heave limit 3/(2 r k).
    pub total_rcw: f64,
}

impl CaptureLimits {
    /// Limits for radius `radius_m` and wavenumber `k_rad_m`.
    pub fn new(radius_m: f64, k_rad_m: f64) -> Self {
        let unit = 1.0 / (2.0 * radius_m * k_rad_m);
        Self {
            heave_rcw: unit,
            surge_rcw: 2.0 * unit,
            total_rcw: 3.0 * unit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_depth_factor_limits() {
        // Deep water: both factors tend to 1.
        for f in [DepthFactor::GroupVelocity, DepthFactor::Paper] {
            assert!((f.value(1.0, 100.0) - 1.0).abs() < 1e-12);
            assert!((f.value(1.0, f64::INFINITY) - 1.0).abs() < 1e-15);
        }
        // Shallow water: group velocity factor -> 2 kh, paper's -> 2 kh.
        let kh = 1e-4;
        assert!((DepthFactor::GroupVelocity.value(kh, 1.0) / (2.0 * kh) - 1.0).abs() < 1e-6);
        assert!((DepthFactor::Paper.value(kh, 1.0) / (2.0 * kh) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn analytic_group_velocity_factor_matches_direct_formula() {
        for kh in [0.05f64, 0.3, 1.0, 3.0, 10.0] {
            let direct = kh.tanh() * (1.0 + 2.0 * kh / (2.0 * kh).sinh());
            assert!((DepthFactor::GroupVelocity.value(kh, 1.0) - direct).abs() < 1e-13);
        }
    }
}
