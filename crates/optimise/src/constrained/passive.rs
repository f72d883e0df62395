//! The constrained passive design: K_pto >= 0, B_pto >= 0 and L in a box
//! maximising the absorbed power under the limits, by Nelder-Mead (argmin)
//! on a quadratic penalty of the relative violations, from SOCP-derived
//! starts. Each evaluation is the full model response (drag fixed point of
//! SPEC section 4). The bounds are kept by the search core's folded maps
//! (|K|, |B|, L reflected into its box), so every evaluated design is
//! admissible; the Nelder-Mead runs and their status are the core's too.

use std::cell::Cell;

use argmin::core::CostFunction;
use serde::Serialize;
use spamd_model::{
    solve_response, Buoy, Complex, DragOutcome, HydroCoefficients, PtoSettings, WaveCase,
};

use super::limits::{active_names, limit_value, LimitName, LimitValue, Limits};
use super::settings::ConstrainedSettings;
use crate::search::nelder_mead::{self, initial_simplex};
use crate::search::{Layout, Status};
use crate::tether::Tether;

/// The best spring-damper design found under the limits: passive
/// (K_pto >= 0) for [`super::ConstrainedReport::passive`], K_pto of either
/// sign for [`super::ConstrainedReport::reactive_refined`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassiveOptimum {
    /// The design (B_pto >= 0, L in its range; K_pto >= 0 when passive).
    pub pto: PtoSettings,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Largest relative violation max(0, value / limit - 1) over the limits.
    pub violation: f64,
    /// `violation <= settings.feasibility_tol`.
    pub feasible: bool,
    /// Every set limit at the design (no duals).
    pub limits: Vec<LimitValue>,
    /// Names of the binding limits.
    pub active: Vec<LimitName>,
    /// The drag linearisation of the design's response.
    pub drag: DragOutcome,
    /// Model evaluations spent.
    pub evaluations: usize,
    /// How the last penalty stage of the search that found the design
    /// ended (`Failed` with a note when no start gave a solvable design).
    pub status: Status,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
}

/// A design evaluated: power and each limited quantity.
struct Eval {
    power_w: f64,
    values: Vec<f64>,
    drag: DragOutcome,
}

fn evaluate(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    pto: &PtoSettings,
    entries: &[(LimitName, f64)],
) -> Option<Eval> {
    let r = solve_response(buoy, hydro, pto, wave.amplitude_m, &wave.drag).ok()?;
    let w = hydro.omega_rad_s;
    let z_pto = Complex::new(pto.damping_n_s_m, -pto.stiffness_n_m / w);
    let force = z_pto * r.tether_velocity_m_s;
    let lever = buoy.pitch_lever_m();
    let values = entries
        .iter()
        .map(|&(name, _)| {
            name.map(lever)
                .phasor(&r.displacement, wave.amplitude_m, force)
                .norm()
        })
        .collect::<Vec<_>>();
    if !r.power.total_w.is_finite() || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(Eval {
        power_w: r.power.total_w,
        values,
        drag: r.drag,
    })
}

/// The cost of one penalty stage: -P / P_scale plus `penalty` times the
/// squared relative violations of the limits tightened by `margin` (so the
/// quadratic penalty's small overshoot stays inside the limit); 1e12 where
/// the model cannot solve the design.
struct Penalised<'a> {
    buoy: &'a Buoy,
    hydro: &'a HydroCoefficients,
    wave: &'a WaveCase,
    entries: &'a [(LimitName, f64)],
    layout: Layout,
    power_scale: f64,
    penalty: f64,
    margin: f64,
    evaluations: Cell<usize>,
}

impl Penalised<'_> {
    /// Sum of the squared relative violations of the tightened limits.
    fn violation_sq(&self, values: &[f64]) -> f64 {
        self.entries
            .iter()
            .zip(values)
            .map(|(&(_, limit), &v)| (v / (limit * (1.0 - self.margin)) - 1.0).max(0.0).powi(2))
            .sum()
    }
}

impl CostFunction for &Penalised<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        self.evaluations.set(self.evaluations.get() + 1);
        let pto = self.layout.decode(x);
        Ok(
            match evaluate(self.buoy, self.hydro, self.wave, &pto, self.entries) {
                Some(e) => {
                    -e.power_w / self.power_scale + self.penalty * self.violation_sq(&e.values)
                }
                None => 1e12,
            },
        )
    }
}

/// Constrained passive optimum from `starts` (clamped into the bounds);
/// `power_scale_w` normalises the objective (e.g. the reactive bound).
/// With `signed_stiffness` K_pto may be negative (a reactive design).
/// Inputs are assumed validated; `starts` must not be empty.
#[allow(clippy::too_many_arguments)]
pub(crate) fn passive_unchecked(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    starts: &[PtoSettings],
    power_scale_w: f64,
    signed_stiffness: bool,
    settings: &ConstrainedSettings,
) -> PassiveOptimum {
    let entries = limits.entries(buoy);
    let mut best: Option<(PtoSettings, Eval, f64, Status, Option<String>)> = None;
    let mut evaluations = 0;
    for start in starts {
        let layout = Layout::folded(
            start.stiffness_n_m.abs().max(1e4),
            signed_stiffness,
            start.damping_n_s_m.abs().max(1e4),
            tether,
        );
        let mut x = layout.encode(start);
        let (mut status, mut note) = (Status::Converged, None);
        // Penalty stages, each a Nelder-Mead run from the last one's best
        // vertex with a simplex 0.3 times as large (K and B relative to
        // their values, L 0.25 of the step in its range).
        let mut step = 0.2;
        for &penalty in &settings.passive_penalties {
            let cost = Penalised {
                buoy,
                hydro,
                wave,
                entries: &entries,
                layout,
                power_scale: power_scale_w.max(f64::MIN_POSITIVE),
                penalty,
                margin: settings.passive_margin,
                evaluations: Cell::new(0),
            };
            let steps: Vec<f64> = (0..x.len())
                .map(|i| {
                    if Some(i) == layout.length_index() {
                        0.25
                    } else {
                        x[i].abs().max(0.05)
                    }
                })
                .collect();
            let simplex = initial_simplex(&x, &steps, step);
            match nelder_mead::run(&cost, simplex, 1e-12, settings.passive_max_iters) {
                Ok(run) => {
                    evaluations += cost.evaluations.get();
                    if let Some(p) = run.param {
                        x = p;
                    }
                    (status, note) = (run.status, run.note);
                }
                Err(e) => {
                    (status, note) = (Status::Failed, Some(e));
                    break;
                }
            }
            step *= 0.3;
        }
        let pto = layout.decode(&x);
        if let Some(e) = evaluate(buoy, hydro, wave, &pto, &entries) {
            let viol = max_violation(&entries, &e.values);
            let better = match &best {
                None => true,
                Some((_, b, bv, _, _)) => {
                    let feas = viol <= settings.feasibility_tol;
                    let bfeas = *bv <= settings.feasibility_tol;
                    (feas && !bfeas) || (feas == bfeas && e.power_w > b.power_w)
                }
            };
            if better {
                best = Some((pto, e, viol, status, note));
            }
        }
    }
    let tol = settings.active_tol;
    match best {
        Some((pto, e, viol, status, note)) => {
            let values: Vec<LimitValue> = entries
                .iter()
                .zip(&e.values)
                .map(|(&(n, l), &v)| limit_value(n, l, v, None, tol))
                .collect();
            PassiveOptimum {
                pto,
                power_w: e.power_w,
                violation: viol,
                feasible: viol <= settings.feasibility_tol,
                active: active_names(&values),
                limits: values,
                drag: e.drag,
                evaluations,
                status,
                note,
            }
        }
        None => PassiveOptimum {
            pto: starts[0],
            power_w: 0.0,
            violation: f64::INFINITY,
            feasible: false,
            limits: Vec::new(),
            active: Vec::new(),
            drag: DragOutcome {
                status: spamd_model::DragStatus::NotConverged,
                iterations: 0,
                residual: f64::INFINITY,
                damping_surge_n_s_m: 0.0,
                damping_heave_n_s_m: 0.0,
            },
            evaluations,
            status: Status::Failed,
            note: Some("no start gave a design the model could solve".into()),
        },
    }
}

fn max_violation(entries: &[(LimitName, f64)], values: &[f64]) -> f64 {
    entries
        .iter()
        .zip(values)
        .map(|(&(_, l), &v)| (v / l - 1.0).max(0.0))
        .fold(0.0, f64::max)
}
