//! Bound-reaching smooth transforms of the design variables and the local
//! problem that both argmin solvers minimise.
//!
//! K = s_K x^2 (K >= 0, K = 0 is the stationary point x = 0),
//! B = s_B e^y (B > 0; B = 0 absorbs nothing, so it is never optimal),
//! L = L_min + (L_max - L_min) sin^2 z (both bounds are stationary points).
//! The scales s_K, s_B are the seed's values, so the variables are O(1).
//! The cost is -P / P_ref with P_ref the seed power (O(-1) near the optimum);
//! a non-finite power costs [`BAD_COST`].

use std::cell::Cell;

use super::objective::{LengthSystem, PowerModel};
use super::Status;

/// Cost returned for a non-finite power (singular system or overflow).
pub(crate) const BAD_COST: f64 = 1e10;

/// One design variable in the search vector, or held fixed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Slot {
    /// Held at this value.
    Fixed(f64),
    /// Searched; `scale` is s_K or s_B (or unused for L), `index` its position.
    Free { index: usize, scale: f64 },
}

/// The tether slot: fixed, or searched between `min` and `max`.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LengthSlot {
    Fixed(f64),
    Free { index: usize, min: f64, max: f64 },
}

/// Which variables are searched and how they map to (K, B, L).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    pub k: Slot,
    pub b: Slot,
    pub l: LengthSlot,
    pub dim: usize,
}

impl Layout {
    /// `k`, `b`: `None` for free (with the given scale), `Some(v)` fixed;
    /// `l`: `Err(v)` fixed, `Ok((min, max))` a range (a zero range is fixed).
    pub fn new(
        k: Option<f64>,
        k_scale: f64,
        b: Option<f64>,
        b_scale: f64,
        l: Result<(f64, f64), f64>,
    ) -> Self {
        let mut dim = 0;
        let mut slot = |fixed: Option<f64>, scale: f64| match fixed {
            Some(v) => Slot::Fixed(v),
            None => {
                dim += 1;
                Slot::Free {
                    index: dim - 1,
                    scale,
                }
            }
        };
        let k = slot(k, k_scale);
        let b = slot(b, b_scale);
        let l = match l {
            Err(v) => LengthSlot::Fixed(v),
            Ok((min, max)) if max <= min => LengthSlot::Fixed(min),
            Ok((min, max)) => {
                dim += 1;
                LengthSlot::Free {
                    index: dim - 1,
                    min,
                    max,
                }
            }
        };
        Self { k, b, l, dim }
    }

    /// (K, B, L) for the search vector `x`.
    pub fn decode(&self, x: &[f64]) -> (f64, f64, f64) {
        let k = match self.k {
            Slot::Fixed(v) => v,
            Slot::Free { index, scale } => scale * x[index] * x[index],
        };
        let b = match self.b {
            Slot::Fixed(v) => v,
            Slot::Free { index, scale } => scale * x[index].clamp(-700.0, 700.0).exp(),
        };
        let l = match self.l {
            LengthSlot::Fixed(v) => v,
            LengthSlot::Free { index, min, max } => {
                let s = x[index].sin();
                (min + (max - min) * s * s).clamp(min, max)
            }
        };
        (k, b, l)
    }

    /// A search vector for (K, B, L), nudged off the stationary bound points
    /// (x >= 0.05, z at least 0.02 rad inside) so a gradient method can move.
    pub fn encode_start(&self, k: f64, b: f64, l: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.dim];
        if let Slot::Free { index, scale } = self.k {
            x[index] = (k.max(0.0) / scale).sqrt().max(0.05);
        }
        if let Slot::Free { index, scale } = self.b {
            x[index] = (b.max(scale * 1e-12) / scale).ln();
        }
        if let LengthSlot::Free { index, min, max } = self.l {
            let t = ((l - min) / (max - min)).clamp(0.0, 1.0);
            x[index] = t
                .sqrt()
                .asin()
                .clamp(0.02, std::f64::consts::FRAC_PI_2 - 0.02);
        }
        x
    }

    /// Initial simplex steps per search variable: 0.1 in x and y, and a z
    /// step moving L by about `l_step_m` toward the interior.
    pub fn steps(&self, x0: &[f64], l_step_m: f64) -> Vec<f64> {
        let mut s = vec![0.1; self.dim];
        if let LengthSlot::Free { index, min, max } = self.l {
            let z = x0[index];
            let slope = (max - min) * (2.0 * z).sin().abs().max(0.05);
            let dz = (l_step_m / slope).clamp(1e-3, 0.2);
            s[index] = if z > std::f64::consts::FRAC_PI_4 {
                -dz
            } else {
                dz
            };
        }
        s
    }
}

/// Best point seen by a local problem.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Best {
    pub power_w: f64,
    pub k: f64,
    pub b: f64,
    pub l: f64,
}

/// The problem both local solvers minimise.
pub(crate) struct LocalProblem<'a> {
    pub model: &'a PowerModel,
    pub layout: Layout,
    pub p_ref_w: f64,
    fixed_system: Option<LengthSystem>,
    amp: Cell<[f64; 2]>,
    pub evaluations: Cell<usize>,
    pub best: Cell<Best>,
}

impl<'a> LocalProblem<'a> {
    /// A local problem around a seed of power `p_ref_w` (> 0); `amp` is the
    /// warm start of the drag amplitudes.
    pub fn new(model: &'a PowerModel, layout: Layout, p_ref_w: f64, amp: [f64; 2]) -> Self {
        let fixed_system = match layout.l {
            LengthSlot::Fixed(l) => Some(model.at_length(l)),
            LengthSlot::Free { .. } => None,
        };
        Self {
            model,
            layout,
            p_ref_w: if p_ref_w.is_finite() && p_ref_w > 0.0 {
                p_ref_w
            } else {
                1.0
            },
            fixed_system,
            amp: Cell::new(amp),
            evaluations: Cell::new(0),
            best: Cell::new(Best {
                power_w: f64::NEG_INFINITY,
                k: f64::NAN,
                b: f64::NAN,
                l: f64::NAN,
            }),
        }
    }

    /// Power at the search vector `x`, W; records the best point.
    pub fn power_at(&self, x: &[f64]) -> f64 {
        let (k, b, l) = self.layout.decode(x);
        self.power_kbl(k, b, l)
    }

    /// Power at (K, B, L), W; records the best point.
    pub fn power_kbl(&self, k: f64, b: f64, l: f64) -> f64 {
        let mut amp = self.amp.get();
        let p = match &self.fixed_system {
            Some(sys) => self.model.power(sys, k, b, &mut amp),
            None => self.model.power(&self.model.at_length(l), k, b, &mut amp),
        };
        self.evaluations.set(self.evaluations.get() + 1);
        if p.is_finite() {
            self.amp.set(amp);
            if p > self.best.get().power_w {
                self.best.set(Best {
                    power_w: p,
                    k,
                    b,
                    l,
                });
            }
        }
        p
    }

    /// The cost -P / P_ref (guarded).
    pub fn cost_at(&self, x: &[f64]) -> f64 {
        if x.iter().any(|v| !v.is_finite()) {
            return BAD_COST;
        }
        let p = self.power_at(x);
        if p.is_finite() {
            -p / self.p_ref_w
        } else {
            BAD_COST
        }
    }
}

/// What a local refinement returns.
#[derive(Debug, Clone)]
pub(crate) struct LocalResult {
    pub best: Best,
    pub status: Status,
    pub note: Option<String>,
    pub evaluations: usize,
}

/// Maps an argmin termination to a [`Status`].
pub(crate) fn status_of(status: &argmin::core::TerminationStatus) -> (Status, Option<String>) {
    use argmin::core::{TerminationReason, TerminationStatus};
    match status {
        TerminationStatus::Terminated(TerminationReason::SolverConverged)
        | TerminationStatus::Terminated(TerminationReason::TargetCostReached) => {
            (Status::Converged, None)
        }
        TerminationStatus::Terminated(TerminationReason::MaxItersReached) => {
            (Status::MaxIterations, None)
        }
        other => (Status::Failed, Some(other.to_string())),
    }
}
