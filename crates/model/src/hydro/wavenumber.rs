//! Linear dispersion relation k tanh(k h) = omega^2 / g.

use crate::environment::WaterDepth;
use crate::error::{positive, ModelError};

/// Solves the dispersion relation k tanh(k h) = K with K = omega^2 / g for the
/// real positive wavenumber k (rad/m). Robust from kh << 1 to kh >> 1: Newton
/// on f(k) = k tanh(kh) - K from a start that bounds the root from above
/// (the iteration is then monotone), to machine precision.
pub fn wavenumber_rad_m(omega_rad_s: f64, g_m_s2: f64, depth: WaterDepth) -> Result<f64, ModelError> {
    positive("omega_rad_s", omega_rad_s)?;
    positive("g_m_s2", g_m_s2)?;
    let k_deep = omega_rad_s * omega_rad_s / g_m_s2;
    let h = match depth {
        WaterDepth::Infinite => return Ok(k_deep),
        WaterDepth::Finite(h) => positive("water_depth_m", h)?,
    };
    // In x = k h: x tanh x = y with y = K h. f is convex and increasing for
    // x > 0, so Newton from any start above the root decreases monotonically.
    // Both y and sqrt(y) bound the root from above in their regimes.
    let y = k_deep * h;
    if y > 20.0 {
        // tanh(x) = 1 to double precision once x > 19; deep-water root.
        return Ok(k_deep);
    }
    let mut x = y.max(y.sqrt()).max(1e-300);
    for _ in 0..100 {
        let t = x.tanh();
        let f = x * t - y;
        let df = t + x * (1.0 - t * t);
        let step = f / df;
        x -= step;
        if step.abs() <= 4.0 * f64::EPSILON * x {
            break;
        }
    }
    Ok(x / h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_dispersion_residual_small_over_all_regimes() {
        for &h in &[0.01, 1.0, 10.0, 60.0, 1000.0] {
            for &w in &[1e-4, 0.01, 0.1, 0.5, 1.0, 2.0, 10.0] {
                let k = wavenumber_rad_m(w, 9.81, WaterDepth::Finite(h)).unwrap();
                let lhs = k * (k * h).tanh();
                let rhs = w * w / 9.81;
                assert!(((lhs - rhs) / rhs).abs() < 1e-13, "h={h} w={w} k={k}");
            }
        }
    }

    #[test]
    fn analytic_shallow_and_deep_limits() {
        let k = wavenumber_rad_m(1e-3, 9.81, WaterDepth::Finite(10.0)).unwrap();
        assert!((k - 1e-3 / (9.81f64 * 10.0).sqrt()).abs() / k < 1e-6);
        let k = wavenumber_rad_m(2.0, 9.81, WaterDepth::Finite(1000.0)).unwrap();
        assert!((k - 4.0 / 9.81).abs() / k < 1e-14);
    }

    #[test]
    fn rejects_non_positive_omega() {
        assert!(wavenumber_rad_m(0.0, 9.81, WaterDepth::Infinite).is_err());
        assert!(wavenumber_rad_m(f64::NAN, 9.81, WaterDepth::Finite(5.0)).is_err());
    }
}
