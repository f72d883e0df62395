//! The design variables as the local solvers see them: each of K, B and L
//! held fixed or mapped from one search variable, in one place.
//!
//! Smooth transforms that reach the bounds (SPEC 8.2), for the passive and
//! sea-state searches:
//! K = s_K x^2 (K >= 0, K = 0 is the stationary point x = 0),
//! B = s_B e^y (B > 0; B = 0 absorbs nothing, so it is never optimal),
//! L = L_min + (L_max - L_min) sin^2 z (both bounds are stationary points).
//! The scales s_K, s_B are the start's values, so the variables are O(1).
//!
//! Folded maps (SPEC 9.5), for the constrained passive design, whose
//! every evaluated design must be admissible: K = s_K |x| (or s_K x when K
//! may take either sign, SPEC 9.6), B = s_B |y|, and
//! L = L_min + (L_max - L_min) z reflected into [L_min, L_max].

use spamd_model::PtoSettings;

use crate::tether::Tether;

/// Cost returned for a non-finite power (singular system or overflow).
pub(crate) const BAD_COST: f64 = 1e10;

/// How K or B is found from the search vector.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Slot {
    /// Held at this value.
    Fixed(f64),
    /// scale x^2 with x = x\[index\].
    Square { index: usize, scale: f64 },
    /// scale e^x (x clamped to +-700).
    Exp { index: usize, scale: f64 },
    /// scale |x|.
    Folded { index: usize, scale: f64 },
    /// scale x (either sign).
    Linear { index: usize, scale: f64 },
}

/// How L is found from the search vector.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LengthSlot {
    /// Held at this length, m.
    Fixed(f64),
    /// min + (max - min) sin^2 z.
    Sine { index: usize, min: f64, max: f64 },
    /// min + (max - min) z, reflected into [min, max].
    Reflected { index: usize, min: f64, max: f64 },
}

/// The steps of an initial Nelder-Mead simplex, per design variable.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Steps {
    /// Step in the stiffness variable.
    pub k: f64,
    /// Step in the damping variable.
    pub b: f64,
    /// Step in the length variable: a step in z that moves L by about
    /// this many metres toward the interior (clamped to [1e-3, 0.2] rad).
    pub l_m: f64,
}

/// Which variables are searched and how they map to (K, B, L).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// The stiffness K.
    pub k: Slot,
    /// The damping B.
    pub b: Slot,
    /// The tether length L.
    pub l: LengthSlot,
    /// Number of search variables.
    pub dim: usize,
}

impl Layout {
    /// The smooth transforms: `k`, `b` `None` for free (with the given
    /// scale), `Some(v)` fixed; L free over a tether range wider than zero.
    pub fn smooth(
        k: Option<f64>,
        k_scale: f64,
        b: Option<f64>,
        b_scale: f64,
        tether: Tether,
    ) -> Self {
        let mut dim = 0;
        let mut next = || {
            dim += 1;
            dim - 1
        };
        let k = match k {
            Some(v) => Slot::Fixed(v),
            None => Slot::Square {
                index: next(),
                scale: k_scale,
            },
        };
        let b = match b {
            Some(v) => Slot::Fixed(v),
            None => Slot::Exp {
                index: next(),
                scale: b_scale,
            },
        };
        let (min, max) = tether.range_m();
        let l = if tether.is_free() {
            LengthSlot::Sine {
                index: next(),
                min,
                max,
            }
        } else {
            LengthSlot::Fixed(min)
        };
        Self { k, b, l, dim }
    }

    /// The folded maps, K and B free: K of either sign when
    /// `signed_stiffness`; L free over a tether range wider than zero.
    pub fn folded(k_scale: f64, signed_stiffness: bool, b_scale: f64, tether: Tether) -> Self {
        let k = if signed_stiffness {
            Slot::Linear {
                index: 0,
                scale: k_scale,
            }
        } else {
            Slot::Folded {
                index: 0,
                scale: k_scale,
            }
        };
        let b = Slot::Folded {
            index: 1,
            scale: b_scale,
        };
        let (min, max) = tether.range_m();
        let (l, dim) = if tether.is_free() {
            (LengthSlot::Reflected { index: 2, min, max }, 3)
        } else {
            (LengthSlot::Fixed(min), 2)
        };
        Self { k, b, l, dim }
    }

    /// The length when it is held fixed.
    pub fn fixed_length(&self) -> Option<f64> {
        match self.l {
            LengthSlot::Fixed(l) => Some(l),
            _ => None,
        }
    }

    /// The index of L in the search vector when it is searched.
    pub fn length_index(&self) -> Option<usize> {
        match self.l {
            LengthSlot::Fixed(_) => None,
            LengthSlot::Sine { index, .. } | LengthSlot::Reflected { index, .. } => Some(index),
        }
    }

    /// The design at the search vector `x`.
    #[inline]
    pub fn decode(&self, x: &[f64]) -> PtoSettings {
        let value = |slot: Slot| match slot {
            Slot::Fixed(v) => v,
            Slot::Square { index, scale } => scale * x[index] * x[index],
            Slot::Exp { index, scale } => scale * x[index].clamp(-700.0, 700.0).exp(),
            Slot::Folded { index, scale } => x[index].abs() * scale,
            Slot::Linear { index, scale } => x[index] * scale,
        };
        let l = match self.l {
            LengthSlot::Fixed(v) => v,
            LengthSlot::Sine { index, min, max } => {
                let s = x[index].sin();
                (min + (max - min) * s * s).clamp(min, max)
            }
            LengthSlot::Reflected { index, min, max } => {
                reflect(min + x[index] * (max - min), min, max)
            }
        };
        PtoSettings {
            stiffness_n_m: value(self.k),
            damping_n_s_m: value(self.b),
            tether_length_m: l,
        }
    }

    /// A search vector for the start `pto`. The smooth transforms are
    /// nudged off their stationary bound points (x >= 0.05, z at least
    /// 0.02 rad inside) so a gradient method can move; a folded K or B
    /// starts at its value clamped to >= 0, L clamped into its range.
    pub fn encode(&self, pto: &PtoSettings) -> Vec<f64> {
        let mut x = vec![0.0; self.dim];
        for (slot, v) in [(self.k, pto.stiffness_n_m), (self.b, pto.damping_n_s_m)] {
            match slot {
                Slot::Fixed(_) => {}
                Slot::Square { index, scale } => x[index] = (v.max(0.0) / scale).sqrt().max(0.05),
                Slot::Exp { index, scale } => x[index] = (v.max(scale * 1e-12) / scale).ln(),
                Slot::Folded { index, scale } => x[index] = v.max(0.0) / scale,
                Slot::Linear { index, scale } => x[index] = v / scale,
            }
        }
        let l = pto.tether_length_m;
        match self.l {
            LengthSlot::Fixed(_) => {}
            LengthSlot::Sine { index, min, max } => {
                let t = ((l - min) / (max - min)).clamp(0.0, 1.0);
                x[index] = t
                    .sqrt()
                    .asin()
                    .clamp(0.02, std::f64::consts::FRAC_PI_2 - 0.02);
            }
            LengthSlot::Reflected { index, min, max } => {
                x[index] = (l.clamp(min, max) - min) / (max - min);
            }
        }
        x
    }

    /// Initial simplex steps per search variable around `x0` (a length step
    /// in metres turns toward the interior of a sine-mapped L).
    pub fn steps(&self, x0: &[f64], steps: Steps) -> Vec<f64> {
        let mut s = vec![0.0; self.dim];
        for (slot, step) in [(self.k, steps.k), (self.b, steps.b)] {
            match slot {
                Slot::Fixed(_) => {}
                Slot::Square { index, .. }
                | Slot::Exp { index, .. }
                | Slot::Folded { index, .. }
                | Slot::Linear { index, .. } => s[index] = step,
            }
        }
        if let Some(index) = self.length_index() {
            let l_step_m = steps.l_m;
            s[index] = match self.l {
                LengthSlot::Sine { min, max, .. } => {
                    let z = x0[index];
                    let slope = (max - min) * (2.0 * z).sin().abs().max(0.05);
                    let dz = (l_step_m / slope).clamp(1e-3, 0.2);
                    if z > std::f64::consts::FRAC_PI_4 {
                        -dz
                    } else {
                        dz
                    }
                }
                LengthSlot::Reflected { min, max, .. } => l_step_m / (max - min),
                LengthSlot::Fixed(_) => unreachable!("L is searched"),
            };
        }
        s
    }
}

/// `x` folded into [lo, hi] by reflection at both ends (lo if hi <= lo).
fn reflect(x: f64, lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return lo;
    }
    let w = hi - lo;
    let mut t = (x - lo).rem_euclid(2.0 * w);
    if t > w {
        t = 2.0 * w - t;
    }
    lo + t
}
