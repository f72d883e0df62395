//! The constrained passive design: K_pto >= 0, B_pto >= 0 and L in a box
//! maximising the absorbed power under the limits, by Nelder-Mead (argmin)
//! on a quadratic penalty of the relative violations, from SOCP-derived
//! starts. Each evaluation is the full model response (drag fixed point of
//! SPEC section 4). The bounds are kept by reflection (|K|, |B|, L folded
//! into its box), so every evaluated design is admissible.

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;
use spamd_model::{
    solve_response, Buoy, Complex, DragOutcome, HydroCoefficients, PtoSettings, WaveCase,
};

use super::limits::{active_names, limit_value, LimitName, LimitValue, Limits};
use super::{ConstrainedSettings, Tether};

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
        .map(|&(name, _)| name.map(lever).value(&r.displacement, 1.0, force))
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

struct Problem<'a> {
    buoy: &'a Buoy,
    hydro: &'a HydroCoefficients,
    wave: &'a WaveCase,
    entries: &'a [(LimitName, f64)],
    k_scale: f64,
    b_scale: f64,
    tether: (f64, f64),
    power_scale: f64,
    penalty: f64,
    signed_stiffness: bool,
    margin: f64,
    evaluations: std::cell::Cell<usize>,
}

impl Problem<'_> {
    fn design(&self, x: &[f64]) -> PtoSettings {
        let (lo, hi) = self.tether;
        let l = if hi > lo {
            reflect(lo + x[2] * (hi - lo), lo, hi)
        } else {
            lo
        };
        PtoSettings {
            stiffness_n_m: if self.signed_stiffness {
                x[0] * self.k_scale
            } else {
                x[0].abs() * self.k_scale
            },
            damping_n_s_m: x[1].abs() * self.b_scale,
            tether_length_m: l,
        }
    }

    /// Squared relative violations of the limits tightened by `margin`
    /// (so the quadratic penalty's small overshoot stays inside the limit).
    fn violation_sq(&self, values: &[f64]) -> f64 {
        self.entries
            .iter()
            .zip(values)
            .map(|(&(_, limit), &v)| (v / (limit * (1.0 - self.margin)) - 1.0).max(0.0).powi(2))
            .sum()
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        self.evaluations.set(self.evaluations.get() + 1);
        let pto = self.design(x);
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
    let entries = limits.entries(buoy.pretension_n);
    let range = tether.range_m();
    let free_l = range.1 > range.0;
    let mut best: Option<(PtoSettings, Eval, f64)> = None;
    let mut evaluations = 0;
    for start in starts {
        let k_scale = start.stiffness_n_m.abs().max(1e4);
        let b_scale = start.damping_n_s_m.abs().max(1e4);
        let l_frac = if free_l {
            (start.tether_length_m.clamp(range.0, range.1) - range.0) / (range.1 - range.0)
        } else {
            0.0
        };
        let k0 = if signed_stiffness {
            start.stiffness_n_m
        } else {
            start.stiffness_n_m.max(0.0)
        };
        let mut x = vec![k0 / k_scale, start.damping_n_s_m.max(0.0) / b_scale];
        if free_l {
            x.push(l_frac);
        }
        let mut step = 0.2;
        for &penalty in &settings.passive_penalties {
            let problem = Problem {
                buoy,
                hydro,
                wave,
                entries: &entries,
                k_scale,
                b_scale,
                tether: range,
                power_scale: power_scale_w.max(f64::MIN_POSITIVE),
                penalty,
                signed_stiffness,
                margin: settings.passive_margin,
                evaluations: std::cell::Cell::new(0),
            };
            let mut simplex = vec![x.clone()];
            for i in 0..x.len() {
                let mut p = x.clone();
                let s = if i == 2 {
                    0.25 * step
                } else {
                    step * x[i].abs().max(0.05)
                };
                p[i] += s;
                simplex.push(p);
            }
            let solver = match NelderMead::new(simplex).with_sd_tolerance(1e-12) {
                Ok(s) => s,
                Err(_) => break,
            };
            let run = Executor::new(problem, solver)
                .configure(|s| s.max_iters(settings.passive_max_iters))
                .run();
            match run {
                Ok(res) => {
                    evaluations += res
                        .problem
                        .problem
                        .as_ref()
                        .map_or(0, |p| p.evaluations.get());
                    if let Some(p) = res.state().get_best_param() {
                        x = p.clone();
                    }
                }
                Err(_) => break,
            }
            step *= 0.3;
        }
        let probe = Problem {
            buoy,
            hydro,
            wave,
            entries: &entries,
            k_scale,
            b_scale,
            tether: range,
            power_scale: 1.0,
            penalty: 0.0,
            signed_stiffness,
            margin: 0.0,
            evaluations: std::cell::Cell::new(0),
        };
        let pto = probe.design(&x);
        if let Some(e) = evaluate(buoy, hydro, wave, &pto, &entries) {
            let viol = max_violation(&entries, &e.values);
            let better = match &best {
                None => true,
                Some((_, b, bv)) => {
                    let feas = viol <= settings.feasibility_tol;
                    let bfeas = *bv <= settings.feasibility_tol;
                    (feas && !bfeas) || (feas == bfeas && e.power_w > b.power_w)
                }
            };
            if better {
                best = Some((pto, e, viol));
            }
        }
    }
    let tol = settings.active_tol;
    match best {
        Some((pto, e, viol)) => {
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
