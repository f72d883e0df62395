//! PTO settings for an irregular sea state.
//!
//! ## One setting per sea state
//!
//! [`optimise_sea_state`] maximises the mean absorbed power of a design in a
//! discretised sea ([`spamd_model::sea`], stochastic drag, all components
//! sharing one (K, B, L)) over the free variables of a
//! [`passive::Problem`](crate::passive::Problem):
//!
//! - bounds by the same smooth transforms as the passive optimiser:
//!   K = s_K x^2, B = s_B e^y, L = L_min + (L_max - L_min) sin^2 z;
//! - globally over L: a coarse scan of [`SeaStateSettings::tether_scan_points`]
//!   lengths (both bounds included), at each length a Nelder-Mead search over
//!   (K, B) seeded by the closed-form regular-wave match at the component of
//!   largest amplitude; then full (K, B, L) Nelder-Mead refinements (argmin,
//!   restarted with a halved simplex until a restart stops improving) from the
//!   best [`SeaStateSettings::refine_starts`] scan points (local maxima of the
//!   scan first);
//! - inside the search the spectral drag fixed point is warm-started from the
//!   previous evaluation and solved to 1e-12 relative; the reported
//!   [`SeaStateOptimum::response`] is recomputed from scratch with the
//!   caller's drag settings.
//! - Non-convergence is a [`Status`]; `Err` is for invalid input only.
//!
//! ## Per-frequency-optimal reference
//!
//! [`per_frequency_optimal`] gives every component its own regular-wave
//! optimum ([`optimise_frequency`] with amplitude a_i and the regular-wave
//! drag linearisation of that component alone) and sums the powers. Without
//! drag it is an upper bound for any single passive setting in that sea;
//! with drag it is a reference only (each component sees its own, smaller,
//! drag damper).
//!
//! Annual energy and the scatter diagram are post-processing of a power
//! matrix and live with the sea model ([`spamd_model::sea::annual`]).

use std::cell::Cell;

use argmin::core::{CostFunction, Error, Executor, State, TerminationReason, TerminationStatus};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;
use spamd_model::response::LinearSystem;
use spamd_model::sea::{solve_sea_response, DiscreteSea, SeaDragSettings, SeaResponse, SeaSystem};
use spamd_model::{Buoy, DepthFactor, DragStatus, HydroCoefficients, PtoSettings, WaveCase};

use crate::error::OptimiseError;
use crate::passive::closed_form::TetherImpedance;
use crate::passive::{optimise_frequency, Problem, Settings, Status, Variable};
use crate::tether::BOUND_TOL;

/// Cost of a non-finite power.
const BAD_COST: f64 = 1e10;

/// Relative tolerance of the drag fixed point inside the search.
const SEARCH_DRAG_TOL: f64 = 1e-12;

/// Most restarts of a full refinement after its first run.
const MAX_RESTARTS: usize = 4;

/// How to optimise one sea state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SeaStateSettings {
    /// Lengths in the coarse L scan (both bounds included). Default 9.
    pub tether_scan_points: usize,
    /// Scan points refined in (K, B, L). Default 2.
    pub refine_starts: usize,
    /// Relative tolerance on the power of a refinement. Default 1e-9.
    pub rel_tol: f64,
    /// Iteration cap of one Nelder-Mead run. Default 1000.
    pub max_iterations: usize,
}

impl Default for SeaStateSettings {
    fn default() -> Self {
        Self {
            tether_scan_points: 9,
            refine_starts: 2,
            rel_tol: 1e-9,
            max_iterations: 1000,
        }
    }
}

impl SeaStateSettings {
    /// Checks scan >= 2, starts >= 1, iterations >= 1, tolerance in (0, 1).
    pub fn validate(&self) -> Result<(), OptimiseError> {
        let bad = |field: &'static str, value: f64, rule: &str| {
            Err(OptimiseError::InvalidInput {
                field,
                value,
                rule: rule.into(),
            })
        };
        if self.tether_scan_points < 2 {
            return bad(
                "tether_scan_points",
                self.tether_scan_points as f64,
                "must be >= 2",
            );
        }
        if self.refine_starts < 1 {
            return bad("refine_starts", 0.0, "must be >= 1");
        }
        if self.max_iterations < 1 {
            return bad("max_iterations", 0.0, "must be >= 1");
        }
        if !(self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return bad("rel_tol", self.rel_tol, "must be in (0, 1)");
        }
        Ok(())
    }
}

/// The best single setting found for one sea state.
#[derive(Debug, Clone, Serialize)]
pub struct SeaStateOptimum {
    /// Optimal K, B and L.
    pub pto: PtoSettings,
    /// The sea-state response at the optimum (mean power, CWR, significant
    /// values, drag dampers), recomputed with the caller's drag settings.
    pub response: SeaResponse,
    /// Spectral evaluations used (each a full drag fixed point).
    pub evaluations: usize,
    /// How the last local refinement ended.
    pub status: Status,
    /// L on its lower bound (within 1e-6 of the range).
    pub at_lower_tether_bound: bool,
    /// L on its upper bound (within 1e-6 of the range).
    pub at_upper_tether_bound: bool,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
}

#[derive(Debug, Clone, Copy)]
struct Best {
    power_w: f64,
    k: f64,
    b: f64,
    l: f64,
}

/// The spectral objective with its warm start and counters.
struct Objective<'a> {
    buoy: &'a Buoy,
    hydro: &'a [HydroCoefficients],
    sea: &'a DiscreteSea,
    drag: SeaDragSettings,
    warm: Cell<Option<[f64; 2]>>,
    evaluations: Cell<usize>,
    best: Cell<Best>,
}

impl Objective<'_> {
    fn power(&self, k: f64, b: f64, l: f64) -> f64 {
        self.evaluations.set(self.evaluations.get() + 1);
        let pto = PtoSettings {
            stiffness_n_m: k,
            damping_n_s_m: b,
            tether_length_m: l,
        };
        let sys = SeaSystem::assemble(self.buoy, self.hydro, self.sea, &pto);
        let Some(sol) = sys.solve(&self.drag, self.warm.get()) else {
            return f64::NAN;
        };
        if sol.drag.status != DragStatus::NotConverged {
            self.warm.set(Some(sol.rms_velocity_m_s));
        }
        let p = sys.mean_power_w(&sol);
        if p.is_finite() && p > self.best.get().power_w {
            self.best.set(Best {
                power_w: p,
                k,
                b,
                l,
            });
        }
        p
    }
}

#[derive(Debug, Clone, Copy)]
enum LengthSlot {
    Fixed(f64),
    Free { min: f64, max: f64 },
}

/// Free variables and their transforms.
#[derive(Debug, Clone, Copy)]
struct Layout {
    k: Option<f64>,
    b: Option<f64>,
    l: LengthSlot,
    k_scale: f64,
    b_scale: f64,
}

impl Layout {
    fn dim(&self) -> usize {
        usize::from(self.k.is_none())
            + usize::from(self.b.is_none())
            + usize::from(matches!(self.l, LengthSlot::Free { .. }))
    }

    fn decode(&self, x: &[f64]) -> (f64, f64, f64) {
        let mut i = 0;
        let mut next = || {
            i += 1;
            x[i - 1]
        };
        let k = self.k.unwrap_or_else(|| {
            let v = next();
            self.k_scale * v * v
        });
        let b = self
            .b
            .unwrap_or_else(|| self.b_scale * next().clamp(-700.0, 700.0).exp());
        let l = match self.l {
            LengthSlot::Fixed(l) => l,
            LengthSlot::Free { min, max } => {
                let s = next().sin();
                (min + (max - min) * s * s).clamp(min, max)
            }
        };
        (k, b, l)
    }

    fn encode(&self, k: f64, b: f64, l: f64) -> Vec<f64> {
        let mut x = Vec::with_capacity(3);
        if self.k.is_none() {
            x.push((k.max(0.0) / self.k_scale).sqrt().max(0.05));
        }
        if self.b.is_none() {
            x.push((b.max(1e-300) / self.b_scale).ln());
        }
        if let LengthSlot::Free { min, max } = self.l {
            let t = ((l - min) / (max - min)).clamp(0.0, 1.0).sqrt().asin();
            x.push(t.clamp(0.02, std::f64::consts::FRAC_PI_2 - 0.02));
        }
        x
    }

    fn steps(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(3);
        if self.k.is_none() {
            s.push(0.3);
        }
        if self.b.is_none() {
            s.push(0.7);
        }
        if matches!(self.l, LengthSlot::Free { .. }) {
            s.push(0.15);
        }
        s
    }
}

struct Local<'o, 'a> {
    objective: &'o Objective<'a>,
    layout: Layout,
    p_ref_w: f64,
}

impl CostFunction for Local<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        let (k, b, l) = self.layout.decode(x);
        let p = self.objective.power(k, b, l);
        Ok(if p.is_finite() {
            -p / self.p_ref_w
        } else {
            BAD_COST
        })
    }
}

fn status_of(status: &TerminationStatus) -> (Status, Option<String>) {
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

/// Nelder-Mead from `x0`, restarted (halved simplex) up to `restarts` times
/// while a restart improves the best power by more than `rel_tol`. Returns
/// the best point of this refinement, its status and note.
fn refine(
    local: &Local<'_, '_>,
    x0: Vec<f64>,
    rel_tol: f64,
    max_iterations: usize,
    restarts: usize,
) -> (Vec<f64>, f64, Status, Option<String>) {
    let steps = local.layout.steps();
    let mut x = x0;
    let mut best_cost = local.cost(&x).unwrap_or(BAD_COST);
    let mut status = Status::Converged;
    let mut note = None;
    let mut scale = 1.0;
    for _ in 0..=restarts {
        let solver = match NelderMead::new(crate::search::nelder_mead::initial_simplex(
            &x, &steps, scale,
        ))
        .with_sd_tolerance(0.1 * rel_tol)
        {
            Ok(s) => s,
            Err(e) => return (x, best_cost, Status::Failed, Some(e.to_string())),
        };
        let run = Executor::new(
            Local {
                objective: local.objective,
                layout: local.layout,
                p_ref_w: local.p_ref_w,
            },
            solver,
        )
        .configure(|s| s.max_iters(max_iterations as u64))
        .run();
        let previous = best_cost;
        match run {
            Ok(res) => {
                (status, note) = status_of(res.state().get_termination_status());
                if res.state().get_best_cost() < best_cost {
                    if let Some(p) = res.state().get_best_param() {
                        x.clone_from(p);
                        best_cost = res.state().get_best_cost();
                    }
                }
            }
            Err(e) => return (x, best_cost, Status::Failed, Some(e.to_string())),
        }
        if previous - best_cost <= rel_tol * best_cost.abs() && status == Status::Converged {
            break;
        }
        scale *= 0.5;
    }
    (x, best_cost, status, note)
}

fn fixed(v: Variable) -> Option<f64> {
    match v {
        Variable::Fixed(x) => Some(x),
        Variable::Free => None,
    }
}

/// Checks the sea, the coefficients and the problem.
fn validate_sea(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    problem: &Problem,
) -> Result<(), OptimiseError> {
    problem.validate(buoy)?;
    drag.validate()?;
    // Assembling with a valid PTO checks the coefficients against the sea.
    let l = problem.tether.range_m().0;
    let probe = PtoSettings {
        stiffness_n_m: fixed(problem.stiffness).unwrap_or(0.0),
        damping_n_s_m: fixed(problem.damping).unwrap_or(0.0),
        tether_length_m: l,
    };
    SeaSystem::new(buoy, hydro, sea, &probe)?;
    if !sea.components.iter().any(|c| c.amplitude_m > 0.0) {
        return Err(OptimiseError::InvalidInput {
            field: "sea",
            value: 0.0,
            rule: "has no component with a positive amplitude".into(),
        });
    }
    Ok(())
}

/// Closed-form (K, B) seed at length `l` from the largest component with
/// drag off, and the stiffness scale (m + A33) omega^2 there.
fn seed(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    problem: &Problem,
    l: f64,
) -> (f64, f64, f64) {
    let i = (0..sea.components.len())
        .max_by(|&a, &b| {
            sea.components[a]
                .amplitude_m
                .total_cmp(&sea.components[b].amplitude_m)
        })
        .unwrap_or(0);
    let h = &hydro[i];
    let w = h.omega_rad_s;
    let k_scale = (buoy.mass_kg + h.added_mass_heave_kg) * w * w;
    let zero = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m: l,
    };
    let sys = LinearSystem::new(buoy, h, &zero, sea.components[i].amplitude_m);
    let (k, b) = TetherImpedance::new(&sys.impedance, &sys.force, buoy.pitch_lever_m())
        .map(|t| {
            let m = t.passive_optimum(w, problem.stiffness, problem.damping);
            (m.stiffness_n_m, m.damping_n_s_m)
        })
        .unwrap_or((k_scale, 1e5));
    let k = if k.is_finite() { k } else { k_scale };
    let b = if b.is_finite() && b > 0.0 { b } else { 1e5 };
    (k, b, k_scale)
}

/// Maximises the mean absorbed power of `buoy` in the discretised sea `sea`
/// (`hydro[i]` at the frequency of component i) over the free variables of
/// `problem`, one (K, B, L) for the whole sea state (module docs).
///
/// Errors only for invalid input; non-convergence is in
/// [`SeaStateOptimum::status`] and the response's drag status.
pub fn optimise_sea_state(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    problem: &Problem,
    settings: &SeaStateSettings,
) -> Result<SeaStateOptimum, OptimiseError> {
    settings.validate()?;
    validate_sea(buoy, hydro, sea, drag, problem)?;
    let objective = Objective {
        buoy,
        hydro,
        sea,
        drag: SeaDragSettings {
            rel_tol: SEARCH_DRAG_TOL.min(drag.rel_tol),
            max_iterations: drag.max_iterations.max(200),
            ..*drag
        },
        warm: Cell::new(None),
        evaluations: Cell::new(0),
        best: Cell::new(Best {
            power_w: f64::NEG_INFINITY,
            k: 0.0,
            b: 0.0,
            l: 0.0,
        }),
    };
    let (lmin, lmax) = problem.tether.range_m();
    let length_free = lmax > lmin;
    let kb = |k_scale: f64, b_scale: f64, l: LengthSlot| Layout {
        k: fixed(problem.stiffness),
        b: fixed(problem.damping),
        l,
        k_scale,
        b_scale,
    };
    // Coarse scan of L, (K, B) searched at each length.
    let n = if length_free {
        settings.tether_scan_points
    } else {
        1
    };
    let mut scan: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(n); // (L, K, B, P)
    let mut status = Status::Converged;
    let mut note = None;
    for i in 0..n {
        let l = if n == 1 {
            lmin
        } else {
            lmin + (lmax - lmin) * i as f64 / (n - 1) as f64
        };
        let (k0, b0, k_scale) = seed(buoy, hydro, sea, problem, l);
        let layout = kb(k_scale, b0, LengthSlot::Fixed(l));
        let p0 = objective.power(k0, b0, l);
        let p_ref = if p0.is_finite() && p0 > 0.0 { p0 } else { 1.0 };
        if layout.dim() == 0 {
            scan.push((l, k0, b0, p0));
            continue;
        }
        let local = Local {
            objective: &objective,
            layout,
            p_ref_w: p_ref,
        };
        let x0 = layout.encode(k0, b0, l);
        let (tol, iters, restarts) = if length_free {
            (1e-6, 300, 0)
        } else {
            (settings.rel_tol, settings.max_iterations, MAX_RESTARTS)
        };
        let (x, cost, st, nt) = refine(&local, x0, tol, iters, restarts);
        if !length_free {
            status = st;
            note = nt;
        }
        let (k, b, _) = layout.decode(&x);
        scan.push((l, k, b, -cost * p_ref));
    }
    if length_free {
        // Local maxima of the scan first, then the rest, by power.
        let p = |i: usize| scan[i].3;
        let mut order: Vec<usize> = (0..scan.len()).collect();
        let is_peak =
            |i: usize| (i == 0 || p(i) >= p(i - 1)) && (i + 1 == scan.len() || p(i) >= p(i + 1));
        order.sort_by(|&a, &b| is_peak(b).cmp(&is_peak(a)).then(p(b).total_cmp(&p(a))));
        let mut best_run: Option<(f64, Status, Option<String>)> = None;
        for &i in order.iter().take(settings.refine_starts) {
            let (l, k, b, p_scan) = scan[i];
            let k_scale = seed(buoy, hydro, sea, problem, l).2;
            let layout = kb(
                k_scale,
                b,
                LengthSlot::Free {
                    min: lmin,
                    max: lmax,
                },
            );
            let p_ref = if p_scan.is_finite() && p_scan > 0.0 {
                p_scan
            } else {
                1.0
            };
            let local = Local {
                objective: &objective,
                layout,
                p_ref_w: p_ref,
            };
            let (_, cost, st, nt) = refine(
                &local,
                layout.encode(k, b, l),
                settings.rel_tol,
                settings.max_iterations,
                MAX_RESTARTS,
            );
            let p_run = -cost * p_ref;
            if best_run.as_ref().is_none_or(|(bp, _, _)| p_run > *bp) {
                best_run = Some((p_run, st, nt));
            }
        }
        if let Some((_, st, nt)) = best_run {
            status = st;
            note = nt;
        }
    }
    let mut best = objective.best.get();
    if !best.power_w.is_finite() {
        return Err(OptimiseError::InvalidInput {
            field: "sea",
            value: f64::NAN,
            rule: "no finite power anywhere in the search (singular systems)".into(),
        });
    }
    // Snap L onto a bound it practically sits on, if that is no worse.
    if length_free {
        let range = lmax - lmin;
        for bound in [lmin, lmax] {
            if (best.l - bound).abs() <= BOUND_TOL * range && best.l != bound {
                let p = objective.power(best.k, best.b, bound);
                if p >= best.power_w * (1.0 - 1e-12) {
                    best = Best {
                        power_w: p,
                        l: bound,
                        ..best
                    };
                }
            }
        }
    }
    let pto = PtoSettings {
        stiffness_n_m: best.k,
        damping_n_s_m: best.b,
        tether_length_m: best.l,
    };
    let response = solve_sea_response(buoy, hydro, sea, &pto, drag, depth_factor)?;
    let range = (lmax - lmin).max(f64::MIN_POSITIVE);
    Ok(SeaStateOptimum {
        pto,
        response,
        evaluations: objective.evaluations.get(),
        status,
        at_lower_tether_bound: length_free && (best.l - lmin) <= BOUND_TOL * range,
        at_upper_tether_bound: length_free && (lmax - best.l) <= BOUND_TOL * range,
        note,
    })
}

/// One component of the per-frequency-optimal reference.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ReferenceComponent {
    /// Component frequency, rad/s.
    pub omega_rad_s: f64,
    /// Component amplitude a_i, m.
    pub amplitude_m: f64,
    /// Its own regular-wave optimum (zero PTO for a zero amplitude).
    pub pto: PtoSettings,
    /// Its optimal regular-wave power, W.
    pub power_w: f64,
    /// How its optimisation ended.
    pub status: Status,
}

/// The power when every component gets its own regular-wave optimum.
#[derive(Debug, Clone, Serialize)]
pub struct PerFrequencyReference {
    /// Sum of the component optima, W.
    pub mean_power_w: f64,
    /// The components.
    pub components: Vec<ReferenceComponent>,
    /// Components whose optimisation did not converge.
    pub not_converged: usize,
}

/// Every component of `sea` optimised on its own as a regular wave of
/// amplitude a_i with `wave`'s drag linearisation and depth factor (its
/// amplitude is replaced); see the module docs for what the sum means.
pub fn per_frequency_optimal(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    wave: &WaveCase,
    problem: &Problem,
    settings: &Settings,
) -> Result<PerFrequencyReference, OptimiseError> {
    sea.check_hydro(hydro)?;
    let mut components = Vec::with_capacity(hydro.len());
    let mut not_converged = 0;
    for (h, c) in hydro.iter().zip(&sea.components) {
        if c.amplitude_m <= 0.0 {
            components.push(ReferenceComponent {
                omega_rad_s: c.omega_rad_s,
                amplitude_m: 0.0,
                pto: PtoSettings {
                    stiffness_n_m: 0.0,
                    damping_n_s_m: 0.0,
                    tether_length_m: 0.0,
                },
                power_w: 0.0,
                status: Status::Converged,
            });
            continue;
        }
        let case = WaveCase {
            amplitude_m: c.amplitude_m,
            ..*wave
        };
        let o = optimise_frequency(buoy, h, &case, problem, settings)?;
        if o.status != Status::Converged {
            not_converged += 1;
        }
        components.push(ReferenceComponent {
            omega_rad_s: c.omega_rad_s,
            amplitude_m: c.amplitude_m,
            pto: o.pto,
            power_w: o.power_w,
            status: o.status,
        });
    }
    Ok(PerFrequencyReference {
        mean_power_w: components.iter().map(|c| c.power_w).sum(),
        components,
        not_converged,
    })
}

#[cfg(test)]
mod tests;
