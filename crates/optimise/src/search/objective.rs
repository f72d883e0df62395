//! What the search maximises ([`Objective`]), the record of every
//! evaluation ([`Tracked`]) and the cost a local solver minimises over the
//! transformed variables ([`Local`]).

use std::cell::Cell;

use argmin::core::{CostFunction, Error};
use spamd_model::PtoSettings;

use super::transform::{Layout, BAD_COST};

/// The mean absorbed power of a design: the one thing an optimiser gives
/// the search (argmin style: one method on `&self`; an implementor keeps
/// its warm starts in cells).
pub(crate) trait Objective {
    /// Mean absorbed power of `pto`, W; not finite where the model cannot
    /// solve the design (a singular system).
    fn power_w(&self, pto: &PtoSettings) -> f64;
}

/// The best design an objective has been evaluated at.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Best {
    /// Its mean absorbed power, W (-inf before the first finite one).
    pub power_w: f64,
    /// The design (NaN before the first finite power).
    pub pto: PtoSettings,
}

/// An objective that counts its evaluations and remembers the best finite
/// power (the first of equals).
pub(crate) struct Tracked<O> {
    objective: O,
    evaluations: Cell<usize>,
    best: Cell<Best>,
}

impl<O: Objective> Tracked<O> {
    /// `objective`, nothing evaluated yet.
    pub fn new(objective: O) -> Self {
        Self {
            objective,
            evaluations: Cell::new(0),
            best: Cell::new(Best {
                power_w: f64::NEG_INFINITY,
                pto: PtoSettings {
                    stiffness_n_m: f64::NAN,
                    damping_n_s_m: f64::NAN,
                    tether_length_m: f64::NAN,
                },
            }),
        }
    }

    /// Power of `pto`, W; counted, and recorded if the best so far.
    #[inline]
    pub fn power(&self, pto: PtoSettings) -> f64 {
        let p = self.objective.power_w(&pto);
        self.evaluations.set(self.evaluations.get() + 1);
        if p.is_finite() && p > self.best.get().power_w {
            self.best.set(Best { power_w: p, pto });
        }
        p
    }

    /// The best design evaluated so far.
    pub fn best(&self) -> Best {
        self.best.get()
    }

    /// Evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.get()
    }
}

/// The cost a local solver minimises: -P / P_ref over the transformed
/// variables of `layout` (SPEC 8.2), [`BAD_COST`] where the power is not
/// finite.
pub(crate) struct Local<'t, O> {
    tracked: &'t Tracked<O>,
    layout: Layout,
    p_ref_w: f64,
}

impl<'t, O: Objective> Local<'t, O> {
    /// The cost around a start of power `p_ref_w` (1 W unless finite and
    /// > 0, so the cost is O(-1) near the optimum).
    pub fn new(tracked: &'t Tracked<O>, layout: Layout, p_ref_w: f64) -> Self {
        Self {
            tracked,
            layout,
            p_ref_w: if p_ref_w.is_finite() && p_ref_w > 0.0 {
                p_ref_w
            } else {
                1.0
            },
        }
    }

    /// The search variables.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The reference power P_ref, W.
    pub fn p_ref_w(&self) -> f64 {
        self.p_ref_w
    }

    /// The evaluations behind this cost.
    pub fn tracked(&self) -> &'t Tracked<O> {
        self.tracked
    }

    /// -P / P_ref at the search vector `x` (guarded).
    #[inline]
    pub fn cost_at(&self, x: &[f64]) -> f64 {
        if x.iter().any(|v| !v.is_finite()) {
            return BAD_COST;
        }
        let p = self.tracked.power(self.layout.decode(x));
        if p.is_finite() {
            -p / self.p_ref_w
        } else {
            BAD_COST
        }
    }
}

impl<O: Objective> CostFunction for &Local<'_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(self.cost_at(x))
    }
}
