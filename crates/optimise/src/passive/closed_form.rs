//! Closed-form passive optimum at a fixed tether length for a linear system
//! (drag off, or drag dampers frozen).
//!
//! Derivation. With Z the 3x3 impedance without the PTO and f the PTO force
//! along the tether (on the buoy, through J^T), u = Z^-1 (F + J^T f), so the
//! tether velocity is v_L = J u = v0 + G f with the free tether velocity
//! v0 = J Z^-1 F and the scalar compliance G = J Z^-1 J^T. A passive PTO
//! gives f = -Z_p v_L with Z_p = B + K/(j omega) = B - j K/omega. With the
//! tether impedance Z_t = 1/G = R_t + j X_t, v_L = v0 Z_t / (Z_t + Z_p): a
//! Thevenin source of force v0 Z_t and internal impedance Z_t. The power
//! P = 1/2 B |v_L|^2 = 1/2 B |v0 Z_t|^2 / ((R_t + B)^2 + (X_t - K/omega)^2).
//!
//! - For any B, the best K >= 0 is K = omega X_t if X_t >= 0, else K = 0
//!   (the denominator's second term is then minimised on the bound).
//! - For fixed K, the best B is |Z_t - j K/omega| = sqrt(R_t^2 + (X_t - K/omega)^2).
//! - Both free: X_t >= 0 gives the conjugate match K = omega X_t, B = R_t and
//!   P = |v0 Z_t|^2 / (8 R_t); X_t < 0 gives K = 0, B = |Z_t|.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use spamd_model::Complex;

use super::objective::{LengthSystem, PowerModel};
use super::Variable;

/// The system seen from the tether.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TetherImpedance {
    /// Z_t = 1 / (J Z^-1 J^T), N s/m.
    pub impedance_n_s_m: Complex,
    /// Free tether velocity v0 = J Z^-1 F (PTO absent), m/s.
    pub free_velocity_m_s: Complex,
}

impl TetherImpedance {
    /// From the impedance `z` without PTO (any frozen drag included), the
    /// force `force` and the pitch lever r sin(alpha). `None` if singular.
    pub fn new(z: &Matrix3<Complex>, force: &Vector3<Complex>, lever_m: f64) -> Option<Self> {
        thevenin(z, force, lever_m).map(|(t, _, _)| t)
    }

    /// Mean power of a passive PTO (K, B) on this source, W.
    pub fn power_w(&self, omega_rad_s: f64, k_n_m: f64, b_n_s_m: f64) -> f64 {
        let zt = self.impedance_n_s_m;
        let zp = Complex::new(b_n_s_m, -k_n_m / omega_rad_s);
        let vl = self.free_velocity_m_s * zt / (zt + zp);
        0.5 * b_n_s_m * vl.norm_sqr()
    }

    /// The best passive (K >= 0, B >= 0), either possibly fixed.
    pub fn passive_optimum(
        &self,
        omega_rad_s: f64,
        stiffness: Variable,
        damping: Variable,
    ) -> PassiveMatch {
        let zt = self.impedance_n_s_m;
        let (rt, xt) = (zt.re, zt.im);
        let (k, b) = match (stiffness, damping) {
            (Variable::Fixed(k), Variable::Fixed(b)) => (k, b),
            (Variable::Free, Variable::Fixed(b)) => ((omega_rad_s * xt).max(0.0), b),
            (Variable::Fixed(k), Variable::Free) => {
                let x = xt - k / omega_rad_s;
                (k, (rt * rt + x * x).sqrt())
            }
            (Variable::Free, Variable::Free) => {
                if xt >= 0.0 {
                    (omega_rad_s * xt, rt)
                } else {
                    (0.0, zt.norm_sqr().sqrt())
                }
            }
        };
        PassiveMatch {
            stiffness_n_m: k,
            damping_n_s_m: b,
            power_w: self.power_w(omega_rad_s, k, b),
            stiffness_on_bound: matches!(stiffness, Variable::Free) && xt < 0.0,
        }
    }
}

/// A closed-form passive optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PassiveMatch {
    /// Optimal K_pto, N/m.
    pub stiffness_n_m: f64,
    /// Optimal B_pto, N s/m.
    pub damping_n_s_m: f64,
    /// Power at (K, B), W.
    pub power_w: f64,
    /// True if the unconstrained optimum would need K < 0, so K = 0.
    pub stiffness_on_bound: bool,
}

/// Relative tolerance of the seed's drag amplitudes: (K, B) follow them
/// to about this, so the seed's power is right to its square, enough to
/// rank the lengths of the scan.
const SEED_DRAG_TOL: f64 = 1e-4;

/// Seed (K, B) at a fixed length: the closed form with the drag dampers
/// frozen, iterated with the drag fixed point (at most 12 rounds, to
/// [`SEED_DRAG_TOL`] relative in the drag amplitudes: a seed, not an
/// optimum). Each round is
/// one 3x3 inverse: the velocities at the matched PTO follow from the
/// Thevenin source without a drag solve; only the final (K, B) is evaluated
/// (one full drag fixed point). Returns (K, B, power in W); `amp` carries
/// the drag amplitudes.
pub(crate) fn frozen_drag_seed(
    model: &PowerModel,
    sys: &LengthSystem,
    stiffness: Variable,
    damping: Variable,
    amp: &mut [f64; 2],
    evaluations: &mut usize,
) -> Option<(f64, f64, f64)> {
    let s = model.drag_scale_kg_m();
    let omega = model.omega_rad_s();
    let rounds = if model.drag_on() { 12 } else { 1 };
    let mut kb = None;
    // (amplitudes, residuals |u| - amp) of the previous round.
    let mut previous: Option<([f64; 2], [f64; 2])> = None;
    for _ in 0..rounds {
        let mut z = sys.impedance;
        if model.drag_on() {
            z[(0, 0)] += s * amp[0];
            z[(1, 1)] += s * amp[1];
        }
        let (t, u0, wj) = thevenin(&z, &sys.force, model.lever_m())?;
        let m = t.passive_optimum(omega, stiffness, damping);
        let (k, b) = (m.stiffness_n_m, m.damping_n_s_m);
        kb = Some((k, b));
        if !model.drag_on() {
            break;
        }
        // u = u0 + W J^T f with the PTO force f = -Z_p v_L.
        let zp = Complex::new(b, -k / omega);
        let zt = t.impedance_n_s_m;
        let f = -zp * t.free_velocity_m_s * zt / (zt + zp);
        // sqrt(|.|^2): cheaper than hypot, no overflow at these magnitudes.
        let next = [
            (u0[0] + wj[0] * f).norm_sqr().sqrt(),
            (u0[1] + wj[1] * f).norm_sqr().sqrt(),
        ];
        if !(next[0].is_finite() && next[1].is_finite() && next[0] > 0.0 && next[1] > 0.0) {
            break;
        }
        let close = (0..2).all(|i| (next[i] - amp[i]).abs() <= SEED_DRAG_TOL * next[i]);
        // The plain iteration amp <- |u| oscillates (slope near -1 at
        // resonance): a secant step per amplitude on r = |u| - amp, from
        // the previous round, else the paper's half step.
        let before = *amp;
        let r = [next[0] - amp[0], next[1] - amp[1]];
        for i in 0..2 {
            let step = match previous {
                Some((pa, pr)) if (amp[i] - pa[i]) != 0.0 => {
                    let slope = (r[i] - pr[i]) / (amp[i] - pa[i]);
                    if slope < -0.2 {
                        -r[i] / slope
                    } else {
                        0.5 * r[i]
                    }
                }
                _ => 0.5 * r[i],
            };
            let candidate = amp[i] + step;
            amp[i] = if candidate > 0.0 {
                candidate
            } else {
                0.5 * amp[i]
            };
        }
        previous = Some((before, r));
        if close {
            break;
        }
    }
    let (k, b) = kb?;
    *evaluations += 1;
    let p = model.power(sys, k, b, amp);
    p.is_finite().then_some((k, b, p))
}

/// The Thevenin source of `z` (frozen drag included) seen from the tether,
/// with the free velocities u0 = W F and the tether column W J^T.
fn thevenin(
    z: &Matrix3<Complex>,
    force: &Vector3<Complex>,
    lever_m: f64,
) -> Option<(TetherImpedance, Vector3<Complex>, Vector3<Complex>)> {
    let w = z.try_inverse()?;
    let j = Vector3::new(0.0, 1.0, lever_m).map(Complex::from);
    let wj = w * j;
    let u0 = w * force;
    let g = j.dot(&wj);
    if g.norm_sqr() == 0.0 || !g.is_finite() {
        return None;
    }
    let t = TetherImpedance {
        impedance_n_s_m: g.inv(),
        free_velocity_m_s: j.dot(&u0),
    };
    Some((t, u0, wj))
}
