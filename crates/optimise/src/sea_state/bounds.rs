//! Constrained spectral bounds (SPEC section 10.10): the reactive and
//! any-force bounds of SPEC section 9 in a sea state, under the statistical
//! limits of [`SeaLimits`], as cone programs solved by clarabel.
//!
//! ## Reactive bound in a sea state
//!
//! At a fixed tether length L and fixed shared drag dampers (b_x, b_z) every
//! component i is the linear plant of SPEC 9.1 at its own frequency:
//! u_i = u0_i + w_i f_i, dL_dot_i = v0_i + G_i f_i. Each component gets its
//! own complex tether force f_i (an ideal, non-causal controller: a
//! frequency-dependent PTO impedance Z_i = -f_i / dL_dot_i), and the mean
//! power sum_i P_i(f_i), each P_i the concave quadratic of SPEC 9.1, is
//! maximised. Every limited quantity is a Gaussian process with component
//! phasors q_i = (alpha_i f_i + beta_i) / d_i (the limit's affine map of
//! 9.1, including the incident-surface offset of `submerged`), so
//! sigma_q = ||((1/sqrt 2) q_i)_i||: a statistic kappa sigma_q <= limit is
//! ONE second-order cone over the stacked real vector of all components.
//!
//! - `Significant`: kappa = 2 exactly, one cone program per damper pair.
//! - `MostProbableMaximum { T }`: kappa = sqrt(2 ln max(T / Tz, 2)) with
//!   Tz = 2 pi sigma_q / sigma_q_dot of the quantity at the solution. kappa
//!   is iterated to a fixed point: solve with the current kappa of each
//!   limit, recompute each Tz at the solution, update kappa (plain
//!   substitution, started from the Tz of the incident elevation; kappa
//!   depends on the solution only through ln Tz, so it settles in a few
//!   rounds). At the fixed point each limit's statistic, evaluated at the
//!   solution, is exactly kappa sigma_q, so the solution meets the limits
//!   and is the best force for the limits with kappa frozen at the fixed
//!   point; it is not a proof of optimality over the (non-convex) set of
//!   forces whose most probable maximum meets the limit. The duals are then
//!   the shadow prices with kappa frozen.
//! - Stochastic drag: the dampers b_k = sqrt(8/pi) 1/2 rho C_D S sigma_k
//!   are shared by all components and iterated to a fixed point around the
//!   cone program, as SPEC 9.4 does for one wave (per-DOF secant steps
//!   after one relaxed step, falling back to U <- (U + sigma)/2; the kappa
//!   update rides in the same loop). As in 9.6, with drag the fixed point
//!   prices drag at the linearised damper, so it is the best
//!   frequency-dependent controller at its own dampers, not a proof.
//! - Accuracy: the cone program is solved to a 1e-10 gap and then polished
//!   by Newton's method on its KKT system with the binding cones as
//!   equalities (see `cone::ConeProgram::polish`): an interior point fixes
//!   the forces along weakly curved directions of the optimum only to about
//!   the square root of its tolerance, enough to keep the damper fixed point
//!   from converging (sigma_z wandered by 6e-5 before the polish).
//! - Shortcut: when the unconstrained per-component optimum
//!   f_i* = -v0_i / (2 Re G_i) meets every limit, no cone program is solved
//!   (duals 0).
//! - Infeasible limits: status `Infeasible`, and the forces are those
//!   minimising the largest kappa sigma_q / limit.
//! - L: scanned on `ConstrainedSettings::tether_scan_points` lengths, then
//!   golden section (`tether_refine_iterations`) around the best, as the
//!   regular-wave reactive bound (SPEC 9.3).
//!
//! No single (K, B) realises the optimum: B_i and K_i are reported per
//! component.
//!
//! ## Any-force bound in a sea state
//!
//! Every component's 3-DOF velocity u_i is free (an ideal actuator in all
//! DOF); the actuator absorbs sum_i [1/2 Re(F_i^H u_i) - 1/2 u_i^H B_i u_i]
//! minus the drag loss, under the motion limits only (force limits do not
//! apply). With stochastic drag the exact mean dissipation of a Gaussian
//! velocity through the quadratic law c |v| v (c = 1/2 rho C_D S) is
//! E[c |v|^3] = c sqrt(8/pi) sigma_v^3 per DOF, with
//! sigma_v = ||((1/sqrt 2) u_{k,i})_i|| a second-order cone over the
//! components and sigma_v^3 a power cone. A stochastically linearised design
//! at its own fixed point dissipates b sigma_v^2 = c sqrt(8/pi) sigma_v^3,
//! exactly this loss, so every such design is a feasible point of this
//! program with the same power: the bound is rigorous (given the limits'
//! kappa; with `MostProbableMaximum` kappa is iterated to its fixed point as
//! above). It does not depend on L. Pitch has no excitation and no damping;
//! without a pitch limit a stroke limit is met through pitch (the smallest
//! common pitch fraction that brings the stroke statistic to its limit) and
//! never binds.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use nalgebra::Vector3;
use serde::Serialize;
use spamd_model::limits::{LimitMap, LimitName, LimitValue, SeaStatistic};
use spamd_model::response::LinearSystem;
use spamd_model::sea::{
    DiscreteSea, SeaDragModel, SeaDragSettings, SeaSystem, STOCHASTIC_DRAG_FACTOR,
};
use spamd_model::{Buoy, Complex, DragStatus, HydroCoefficients, PtoSettings};

use super::cone::{ConeProgram, Expr};
use super::SeaLimits;
use crate::constrained::limits::limit_value;
use crate::constrained::reactive::Plant;
use crate::constrained::{ConstrainedSettings, SolveStatus};
use crate::error::{invalid, OptimiseError};
use crate::search::scan::{golden_max, scan_lengths};
use crate::tether::Tether;

/// Relative tolerance of the statistic-factor (kappa) fixed point. The
/// interior-point solution fixes the motion along the flat directions of
/// the optimum only to about the square root of the solver's tolerance, so
/// kappa settles to a noise of 1e-8 to 2e-7 (measured with the power cones
/// of stochastic drag), not to machine precision. At convergence each
/// limit's statistic exceeds its bound by at most this much relative.
pub const KAPPA_TOL: f64 = 1e-6;

/// Rounds of the kappa fixed point of the any-force bound (no drag loop).
const KAPPA_MAX_ITERATIONS: usize = 100;

/// Both spectral bounds of one sea state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeaBounds {
    /// The statistic the limits bound.
    pub statistic: SeaStatistic,
    /// The best per-component tether force (frequency-dependent impedance).
    pub reactive: SeaReactiveBound,
    /// The best per-component 3-DOF motion (ideal actuator).
    pub any_force: SeaAnyForceBound,
}

/// How the fixed points around the cone programs ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeaFixedPoint {
    /// Cone programs (or shortcut solutions) in the loop.
    pub iterations: usize,
    /// The drag damper fixed point (`Off` without drag; the any-force bound
    /// has none, drag being exact there).
    pub drag: DragStatus,
    /// Largest relative change of sigma_x, sigma_z in the last round.
    pub drag_residual: f64,
    /// Whether every limit's kappa reached its fixed point (always true
    /// for `Significant`).
    pub statistic_converged: bool,
    /// Largest relative change of a kappa in the last round.
    pub statistic_residual: f64,
}

/// One component of the reactive bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeaForceComponent {
    /// Component frequency, rad/s.
    pub omega_rad_s: f64,
    /// Component amplitude a_i, m.
    pub amplitude_m: f64,
    /// Tether force phasor f_i on the buoy, N (0 for a zero amplitude).
    pub force_n: Complex,
    /// Velocity phasors (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
    /// Tether extension velocity dL_dot_i, m/s.
    pub tether_velocity_m_s: Complex,
    /// Mean power of the component -1/2 Re{f_i conj(dL_dot_i)}, W.
    pub power_w: f64,
    /// B_i = Re Z_i, Z_i = -f_i / dL_dot_i, N s/m.
    pub pto_damping_n_s_m: f64,
    /// K_i = -omega_i Im Z_i, N/m (negative: reactive).
    pub pto_stiffness_n_m: f64,
}

impl SeaForceComponent {
    /// A component with no force and no motion.
    fn idle(c: &spamd_model::sea::SeaComponent) -> Self {
        let zero = Complex::new(0.0, 0.0);
        Self {
            omega_rad_s: c.omega_rad_s,
            amplitude_m: c.amplitude_m,
            force_n: zero,
            velocity: Vector3::from_element(zero),
            tether_velocity_m_s: zero,
            power_w: 0.0,
            pto_damping_n_s_m: 0.0,
            pto_stiffness_n_m: 0.0,
        }
    }
}

/// The reactive bound in a sea state (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeaReactiveBound {
    /// Mean absorbed power sum_i P_i(f_i), W (0 when `Failed`).
    pub power_w: f64,
    /// The last cone program's status; `DragNotConverged` when the damper
    /// fixed point hit its cap; `Failed` (with the reason) when the kappa
    /// fixed point hit its cap (the numbers are then the last iterate) or
    /// the solver failed (numbers zero). When `Infeasible`, the forces are
    /// the least-violation forces.
    pub status: SolveStatus,
    /// The tether length, m.
    pub tether_length_m: f64,
    /// Per component: force, motion, power and the impedance (B_i, K_i).
    /// The impedance depends on frequency: no single (K, B) realises it.
    pub components: Vec<SeaForceComponent>,
    /// Each limit's statistic at the solution (value, limit, ratio) and its
    /// shadow price dP/d(limit) (W per unit): for `Significant`, and for
    /// `MostProbableMaximum` when kappa converged (kappa then frozen);
    /// `None` otherwise.
    pub limits: Vec<LimitValue>,
    /// The statistic factor kappa of each limit (statistic / sigma) used in
    /// the last cone program, in the order of `limits`.
    pub statistic_factors: Vec<f64>,
    /// The shared drag dampers (b_x, b_z) of the last round, N s/m.
    pub drag_damping_n_s_m: [f64; 2],
    /// (sigma_x, sigma_z) at the solution, m/s.
    pub rms_velocity_m_s: [f64; 2],
    /// The fixed points at the reported length.
    pub fixed_point: SeaFixedPoint,
    /// Tether lengths solved (scan + golden section).
    pub length_evaluations: usize,
    /// Cone programs solved over all lengths (shortcuts not counted).
    pub cone_solves: usize,
}

/// One component of the any-force bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeaMotionComponent {
    /// Component frequency, rad/s.
    pub omega_rad_s: f64,
    /// Component amplitude a_i, m.
    pub amplitude_m: f64,
    /// Optimal velocity phasors (surge m/s, heave m/s, pitch rad/s).
    pub velocity: Vector3<Complex>,
    /// Mean power 1/2 Re(F^H u) - 1/2 u^H B u of the component before drag, W.
    pub power_before_drag_w: f64,
}

/// The any-force bound in a sea state (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeaAnyForceBound {
    /// Mean absorbed power, drag loss included, W (0 when not optimal).
    pub power_w: f64,
    /// The last cone program's status (`Failed` when the kappa fixed point
    /// hit its cap; numbers are then the last iterate).
    pub status: SolveStatus,
    /// The optimal motion per component.
    pub components: Vec<SeaMotionComponent>,
    /// Mean drag dissipation sum_k c sqrt(8/pi) sigma_k^3, W.
    pub drag_loss_w: f64,
    /// (sigma_x, sigma_z), m/s.
    pub rms_velocity_m_s: [f64; 2],
    /// The amplitude limits' statistics and shadow prices (as for the
    /// reactive bound; force limits do not apply).
    pub limits: Vec<LimitValue>,
    /// The statistic factor kappa of each limit, in the order of `limits`.
    pub statistic_factors: Vec<f64>,
    /// The kappa fixed point (drag `Off`: drag is exact here).
    pub fixed_point: SeaFixedPoint,
    /// Cone programs solved.
    pub cone_solves: usize,
}

/// Checks the inputs of the spectral bounds.
fn validate(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    tether: Tether,
    limits: &SeaLimits,
    settings: &ConstrainedSettings,
) -> Result<(), OptimiseError> {
    limits.limits.validate(buoy)?;
    limits.statistic.validate()?;
    drag.validate()?;
    tether.validate(buoy)?;
    let probe = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m: tether.range_m().0,
    };
    SeaSystem::new(buoy, hydro, sea, &probe)?;
    if !sea.components.iter().any(|c| c.amplitude_m > 0.0) {
        return Err(invalid(
            "sea",
            0.0,
            "has no component with a positive amplitude",
        ));
    }
    if settings.tether_scan_points < 2 {
        return Err(invalid(
            "tether_scan_points",
            settings.tether_scan_points as f64,
            "must be >= 2",
        ));
    }
    if !(settings.active_tol.is_finite() && settings.active_tol >= 0.0) {
        return Err(invalid(
            "active_tol",
            settings.active_tol,
            "must be finite and >= 0",
        ));
    }
    let finite = hydro.iter().all(|h| {
        [
            h.added_mass_surge_kg,
            h.added_mass_heave_kg,
            h.damping_surge_n_s_m,
            h.damping_heave_n_s_m,
            h.excitation_surge_n_m.re,
            h.excitation_surge_n_m.im,
            h.excitation_heave_n_m.re,
            h.excitation_heave_n_m.im,
        ]
        .iter()
        .all(|v| v.is_finite())
    });
    if !finite {
        return Err(invalid("hydro", f64::NAN, "coefficients must be finite"));
    }
    Ok(())
}

/// The constrained spectral bounds of `buoy` in `sea` (`hydro[i]` at the
/// frequency of component i): the reactive bound over `tether` and the
/// any-force bound, under `limits` (module docs). Errors only for invalid
/// input; infeasibility and non-convergence are statuses.
pub fn sea_bounds(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    tether: Tether,
    limits: &SeaLimits,
    settings: &ConstrainedSettings,
) -> Result<SeaBounds, OptimiseError> {
    Ok(SeaBounds {
        statistic: limits.statistic,
        reactive: sea_reactive_bound(buoy, hydro, sea, drag, tether, limits, settings)?,
        any_force: sea_any_force_bound(buoy, hydro, sea, drag, limits, settings)?,
    })
}

/// The reactive bound alone (see [`sea_bounds`]).
pub fn sea_reactive_bound(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    tether: Tether,
    limits: &SeaLimits,
    settings: &ConstrainedSettings,
) -> Result<SeaReactiveBound, OptimiseError> {
    validate(buoy, hydro, sea, drag, tether, limits, settings)?;
    let ctx = Ctx::new(buoy, hydro, sea, drag, limits, settings);
    let score = |r: &SeaReactiveBound| {
        if r.status.is_optimal() || r.status == SolveStatus::DragNotConverged {
            r.power_w
        } else {
            f64::NEG_INFINITY
        }
    };
    let mut evaluations = 0;
    let mut solves = 0;
    let mut solve = |l: f64| {
        let r = ctx.reactive_at(l);
        evaluations += 1;
        solves += r.cone_solves;
        r
    };
    let (lo, hi) = tether.range_m();
    let lengths = if tether.is_free() {
        scan_lengths(lo, hi, settings.tether_scan_points, None)
    } else {
        vec![lo]
    };
    // The first length, then each better one (a scan has >= 1 length).
    let mut best = solve(lengths[0]);
    for &l in &lengths[1..] {
        let r = solve(l);
        if score(&r) > score(&best) {
            best = r;
        }
    }
    if hi > lo && score(&best).is_finite() {
        let step = (hi - lo) / (lengths.len() - 1) as f64;
        let (a, b) = (
            (best.tether_length_m - step).max(lo),
            (best.tether_length_m + step).min(hi),
        );
        let r = golden_max((a, b), settings.tether_refine_iterations, &mut solve, score);
        if score(&r) > score(&best) {
            best = r;
        }
    }
    best.length_evaluations = evaluations;
    best.cone_solves = solves;
    Ok(best)
}

/// The any-force bound alone (see [`sea_bounds`]).
pub fn sea_any_force_bound(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    limits: &SeaLimits,
    settings: &ConstrainedSettings,
) -> Result<SeaAnyForceBound, OptimiseError> {
    let tether = Tether::Fixed {
        length_m: buoy.radius_m(),
    };
    validate(buoy, hydro, sea, drag, tether, limits, settings)?;
    let ctx = Ctx::new(buoy, hydro, sea, drag, limits, settings);
    Ok(ctx.any_force())
}

/// kappa = statistic / sigma of a Gaussian process with standard deviation
/// `sigma` and derivative standard deviation `sigma_dot`; `None` when the
/// process vanishes (kappa then undefined).
fn kappa_of(statistic: SeaStatistic, sigma: f64, sigma_dot: f64) -> Option<f64> {
    match statistic {
        SeaStatistic::Significant => Some(2.0),
        SeaStatistic::MostProbableMaximum { duration_s } => {
            (sigma > 0.0 && sigma_dot > 0.0 && sigma.is_finite() && sigma_dot.is_finite()).then(
                || {
                    let tz = 2.0 * PI * sigma / sigma_dot;
                    (2.0 * (duration_s / tz).max(2.0).ln()).sqrt()
                },
            )
        }
    }
}

/// (sigma, sigma_dot) of the process with component phasors `q` at `omegas`.
fn moments(q: impl Iterator<Item = (f64, Complex)>) -> (f64, f64) {
    let (mut m0, mut m2) = (0.0, 0.0);
    for (w, q) in q {
        m0 += 0.5 * q.norm_sqr();
        m2 += 0.5 * w * w * q.norm_sqr();
    }
    (m0.sqrt(), m2.sqrt())
}

/// Shared data of one sea state.
struct Ctx<'a> {
    buoy: &'a Buoy,
    hydro: &'a [HydroCoefficients],
    sea: &'a DiscreteSea,
    drag: &'a SeaDragSettings,
    statistic: SeaStatistic,
    settings: &'a ConstrainedSettings,
    entries: Vec<(LimitName, f64)>,
    /// Components with a positive amplitude.
    active: Vec<usize>,
    /// kappa from the incident elevation (the starting guess).
    kappa0: f64,
}

/// One cone program (or shortcut) of the reactive bound at fixed dampers
/// and kappas.
struct ForceSolve {
    status: SolveStatus,
    /// Per active component.
    forces: Vec<Complex>,
    /// Per limit: dP/d(limit), W per unit.
    duals: Vec<Option<f64>>,
    cone: bool,
}

impl<'a> Ctx<'a> {
    fn new(
        buoy: &'a Buoy,
        hydro: &'a [HydroCoefficients],
        sea: &'a DiscreteSea,
        drag: &'a SeaDragSettings,
        limits: &'a SeaLimits,
        settings: &'a ConstrainedSettings,
    ) -> Self {
        let active: Vec<usize> = (0..sea.components.len())
            .filter(|&i| sea.components[i].amplitude_m > 0.0)
            .collect();
        let (s, sd) = moments(active.iter().map(|&i| {
            let c = &sea.components[i];
            (c.omega_rad_s, Complex::new(c.amplitude_m, 0.0))
        }));
        Self {
            buoy,
            hydro,
            sea,
            drag,
            statistic: limits.statistic,
            settings,
            entries: limits.limits.entries(buoy),
            kappa0: kappa_of(limits.statistic, s, sd).unwrap_or(2.0),
            active,
        }
    }

    fn omega(&self, i: usize) -> f64 {
        self.sea.components[i].omega_rad_s
    }

    fn amplitude(&self, i: usize) -> f64 {
        self.sea.components[i].amplitude_m
    }

    /// The systems of the active components without a PTO at tether length
    /// `l`, and the stochastic drag scale sqrt(8/pi) 1/2 rho C_D S (0 with
    /// drag off).
    fn systems(&self, l: f64) -> (Vec<LinearSystem>, f64) {
        let pto = PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: 0.0,
            tether_length_m: l,
        };
        let systems: Vec<LinearSystem> = self
            .active
            .iter()
            .map(|&i| LinearSystem::new(self.buoy, &self.hydro[i], &pto, self.amplitude(i)))
            .collect();
        let scale = match (self.drag.model, systems.first()) {
            (SeaDragModel::Stochastic, Some(s)) => STOCHASTIC_DRAG_FACTOR * s.drag_scale_kg_m,
            _ => 0.0,
        };
        (systems, scale)
    }

    /// The reactive bound at one tether length: the drag and kappa fixed
    /// points around the cone program in the forces.
    fn reactive_at(&self, l: f64) -> SeaReactiveBound {
        let (systems, scale) = self.systems(l);
        let omegas: Vec<f64> = self.active.iter().map(|&i| self.omega(i)).collect();
        let mut kappa = vec![self.kappa0; self.entries.len()];
        let init = self.drag.initial_velocity_m_s;
        let mut x = [init, init];
        let mut prev: Option<([f64; 2], [f64; 2])> = None;
        let mut iterations = 0;
        let mut cone_solves = 0;
        let cap = self.drag.max_iterations.max(KAPPA_MAX_ITERATIONS);
        loop {
            let (bx, bz) = (scale * x[0], scale * x[1]);
            let plants: Option<Vec<Plant>> = systems
                .iter()
                .zip(&self.active)
                .map(|(s, &i)| Plant::new(s, self.amplitude(i), bx, bz))
                .collect();
            let Some(plants) = plants else {
                return self.reactive_failed(l, "singular impedance", iterations, cone_solves);
            };
            let solved = self.solve_forces(&plants, &omegas, &kappa);
            iterations += 1;
            cone_solves += usize::from(solved.cone);
            let usable = solved.status.is_optimal() || solved.status == SolveStatus::Infeasible;
            if !usable {
                let why = format!("{:?}", solved.status);
                let mut r = self.reactive_failed(l, &why, iterations, cone_solves);
                r.status = solved.status;
                return r;
            }
            let velocities: Vec<Vector3<Complex>> = plants
                .iter()
                .zip(&solved.forces)
                .map(|(p, &f)| p.u0 + p.w * f)
                .collect();
            let rms = [0, 1].map(|k| {
                velocities
                    .iter()
                    .map(|u| 0.5 * u[k].norm_sqr())
                    .sum::<f64>()
                    .sqrt()
            });
            let (values, next_kappa, _) =
                self.force_statistics(&plants, &omegas, &solved.forces, &kappa);
            let g = [rms[0] - x[0], rms[1] - x[1]];
            let drag_residual = if scale > 0.0 {
                (0..2)
                    .map(|k| g[k].abs() / x[k].max(rms[k]).max(f64::MIN_POSITIVE))
                    .fold(0.0, f64::max)
            } else {
                0.0
            };
            let kappa_residual = kappa
                .iter()
                .zip(&next_kappa)
                .map(|(a, b)| (b - a).abs() / a)
                .fold(0.0, f64::max);
            let drag_done = drag_residual <= self.drag.rel_tol || rms.iter().all(|&v| v == 0.0);
            let kappa_done = kappa_residual <= KAPPA_TOL;
            if (drag_done && kappa_done) || iterations >= cap {
                let drag_status = if scale <= 0.0 {
                    DragStatus::Off
                } else if drag_done {
                    DragStatus::Converged
                } else {
                    DragStatus::NotConverged
                };
                let mut status = solved.status.clone();
                if status.is_optimal() && !kappa_done {
                    status = SolveStatus::Failed(format!(
                        "statistic fixed point not converged after {iterations} rounds"
                    ));
                } else if status.is_optimal() && drag_status == DragStatus::NotConverged {
                    status = SolveStatus::DragNotConverged;
                }
                let dual_ok = kappa_done || self.statistic == SeaStatistic::Significant;
                let tol = self.settings.active_tol;
                let limits = self
                    .entries
                    .iter()
                    .zip(&values)
                    .zip(&solved.duals)
                    .map(|((&(name, limit), &v), &dual)| {
                        limit_value(name, limit, v, dual.filter(|_| dual_ok), tol)
                    })
                    .collect();
                let components = self.force_components(&plants, &solved.forces, &velocities);
                return SeaReactiveBound {
                    power_w: components.iter().map(|c| c.power_w).sum(),
                    status,
                    tether_length_m: l,
                    components,
                    limits,
                    statistic_factors: kappa,
                    drag_damping_n_s_m: [bx, bz],
                    rms_velocity_m_s: rms,
                    fixed_point: SeaFixedPoint {
                        iterations,
                        drag: drag_status,
                        drag_residual,
                        statistic_converged: kappa_done,
                        statistic_residual: kappa_residual,
                    },
                    length_evaluations: 1,
                    cone_solves,
                };
            }
            kappa = next_kappa;
            if scale > 0.0 {
                let mut next = [0.0; 2];
                for k in 0..2 {
                    let relaxed = 0.5 * (x[k] + rms[k]);
                    let secant = prev.and_then(|(px, pg): ([f64; 2], [f64; 2])| {
                        let (dg, dx) = (g[k] - pg[k], x[k] - px[k]);
                        if dg == 0.0 || dx == 0.0 {
                            return None;
                        }
                        let v = x[k] - g[k] * dx / dg;
                        (v.is_finite() && v > 0.1 * x[k] && v < 10.0 * x[k]).then_some(v)
                    });
                    next[k] = secant.unwrap_or(relaxed).max(1e-300);
                }
                prev = Some((x, g));
                x = next;
            }
        }
    }

    /// A failed length: zero forces.
    fn reactive_failed(
        &self,
        l: f64,
        why: &str,
        iterations: usize,
        cone_solves: usize,
    ) -> SeaReactiveBound {
        SeaReactiveBound {
            power_w: 0.0,
            status: SolveStatus::Failed(why.into()),
            tether_length_m: l,
            components: self
                .sea
                .components
                .iter()
                .map(SeaForceComponent::idle)
                .collect(),
            limits: self
                .entries
                .iter()
                .map(|&(n, lim)| limit_value(n, lim, 0.0, None, self.settings.active_tol))
                .collect(),
            statistic_factors: vec![self.kappa0; self.entries.len()],
            drag_damping_n_s_m: [0.0; 2],
            rms_velocity_m_s: [0.0; 2],
            fixed_point: SeaFixedPoint {
                iterations,
                drag: DragStatus::NotConverged,
                drag_residual: f64::NAN,
                statistic_converged: false,
                statistic_residual: f64::NAN,
            },
            length_evaluations: 1,
            cone_solves,
        }
    }

    /// Each limit's statistic at `forces`, the kappa each implies (the old
    /// one where the quantity vanishes) and its sigma.
    fn force_statistics(
        &self,
        plants: &[Plant],
        omegas: &[f64],
        forces: &[Complex],
        kappa: &[f64],
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut values = Vec::with_capacity(self.entries.len());
        let mut next = Vec::with_capacity(self.entries.len());
        let mut sigmas = Vec::with_capacity(self.entries.len());
        for (&(name, _), &k_old) in self.entries.iter().zip(kappa) {
            let (s, sd) = moments(plants.iter().zip(omegas).zip(forces).map(|((p, &w), &f)| {
                let (a, b, d) = p.affine(name);
                (w, (a * f + b) / d)
            }));
            values.push(self.statistic.amplitude(s, sd));
            next.push(kappa_of(self.statistic, s, sd).unwrap_or(k_old));
            sigmas.push(s);
        }
        (values, next, sigmas)
    }

    /// The per-component records (zero for zero-amplitude components).
    fn force_components(
        &self,
        plants: &[Plant],
        forces: &[Complex],
        velocities: &[Vector3<Complex>],
    ) -> Vec<SeaForceComponent> {
        let mut out: Vec<SeaForceComponent> = self
            .sea
            .components
            .iter()
            .map(SeaForceComponent::idle)
            .collect();
        for (((&i, p), &f), u) in self.active.iter().zip(plants).zip(forces).zip(velocities) {
            let dl_dot = p.v0 + p.g * f;
            let (b, k) = if dl_dot.norm() > 0.0 {
                let z = -f / dl_dot;
                (z.re, -p.omega * z.im)
            } else {
                (0.0, 0.0)
            };
            out[i] = SeaForceComponent {
                force_n: f,
                velocity: *u,
                tether_velocity_m_s: dl_dot,
                power_w: -0.5 * (f * dl_dot.conj()).re,
                pto_damping_n_s_m: b,
                pto_stiffness_n_m: k,
                ..out[i]
            };
        }
        out
    }

    /// The cone program in the stacked forces at fixed plants and kappas.
    fn solve_forces(&self, plants: &[Plant], omegas: &[f64], kappa: &[f64]) -> ForceSolve {
        let nc = plants.len();
        let f_pre = self.buoy.pretension_n;
        // Shortcut: the unconstrained optimum of every component.
        if self.settings.socp_shortcut && plants.iter().all(|p| p.g.re > 0.0) {
            let forces: Vec<Complex> = plants.iter().map(|p| -p.v0 / (2.0 * p.g.re)).collect();
            let finite = forces.iter().all(|f| f.re.is_finite() && f.im.is_finite());
            if finite {
                let (_, _, sigmas) = self.force_statistics(plants, omegas, &forces, kappa);
                let meets = self
                    .entries
                    .iter()
                    .zip(&sigmas)
                    .zip(kappa)
                    .all(|((&(_, limit), &s), &k)| k * s < limit);
                if meets {
                    return ForceSolve {
                        status: SolveStatus::Solved,
                        forces,
                        duals: vec![Some(0.0); self.entries.len()],
                        cone: false,
                    };
                }
            }
        }
        // Scales: each component's unconstrained optimum; objective by the
        // sum of their powers.
        let fs: Vec<f64> = plants
            .iter()
            .map(|p| {
                let s = if p.g.re > 0.0 {
                    p.v0.norm() / (2.0 * p.g.re)
                } else {
                    0.0
                };
                if s.is_finite() && s > 0.0 {
                    s
                } else {
                    f_pre
                }
            })
            .collect();
        let ps = plants
            .iter()
            .zip(&fs)
            .map(|(p, &s)| (p.g.re * s * s).max(p.v0.norm() * s))
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let mut prog = ConeProgram::new(2 * nc);
        for (i, (p, &s)) in plants.iter().zip(&fs).enumerate() {
            // -P_i = 1/2 Re(G) s^2 |z|^2 + 1/2 s (Re v0 x + Im v0 y).
            prog.p_diag[2 * i] = p.g.re.max(0.0) * s * s / ps;
            prog.p_diag[2 * i + 1] = prog.p_diag[2 * i];
            prog.q[2 * i] = 0.5 * s * p.v0.re / ps;
            prog.q[2 * i + 1] = 0.5 * s * p.v0.im / ps;
        }
        let rows = |name: LimitName, c: f64| -> Vec<Expr> {
            let mut out = Vec::with_capacity(2 * nc);
            for (i, (p, &s)) in plants.iter().zip(&fs).enumerate() {
                let (a, b, d) = p.affine(name);
                let k = FRAC_1_SQRT_2 / (d * c);
                let a = a * s * k;
                let b = b * k;
                out.push(Expr {
                    terms: vec![(2 * i, a.re), (2 * i + 1, -a.im)],
                    constant: b.re,
                });
                out.push(Expr {
                    terms: vec![(2 * i, a.im), (2 * i + 1, a.re)],
                    constant: b.im,
                });
            }
            out
        };
        for (&(name, limit), &k) in self.entries.iter().zip(kappa) {
            let mut exprs = vec![Expr::constant(1.0)];
            exprs.extend(rows(name, limit / k));
            prog.soc(exprs);
        }
        let sol = prog.solve();
        let sol = prog.polish(&sol).unwrap_or(sol);
        let optimal = sol.status.is_optimal();
        let zero = Complex::new(0.0, 0.0);
        let forces: Vec<Complex> = if optimal {
            (0..nc)
                .map(|i| Complex::new(sol.z[2 * i], sol.z[2 * i + 1]) * fs[i])
                .collect()
        } else if sol.status == SolveStatus::Infeasible {
            // Least violation: minimise t with kappa sigma_q / limit <= t.
            let mut lv = ConeProgram::new(2 * nc + 1);
            lv.q[2 * nc] = 1.0;
            for (&(name, limit), &k) in self.entries.iter().zip(kappa) {
                let mut exprs = vec![Expr::var(2 * nc)];
                exprs.extend(rows(name, limit / k));
                lv.soc(exprs);
            }
            let s = lv.solve();
            if s.status.is_optimal() {
                (0..nc)
                    .map(|i| Complex::new(s.z[2 * i], s.z[2 * i + 1]) * fs[i])
                    .collect()
            } else {
                vec![zero; nc]
            }
        } else {
            vec![zero; nc]
        };
        let duals = self
            .entries
            .iter()
            .zip(&sol.head_dual)
            .map(|(&(_, limit), &y)| optimal.then_some(ps * y / limit))
            .collect();
        ForceSolve {
            status: sol.status,
            forces,
            duals,
            cone: true,
        }
    }

    /// The any-force bound: the kappa fixed point around the cone program in
    /// the stacked 3-DOF velocities (drag exact, no damper loop).
    fn any_force(&self) -> SeaAnyForceBound {
        let lever = self.buoy.pitch_lever_m();
        // L does not enter the motion's power or limits; any valid L.
        // c sqrt(8/pi): the mean drag loss is drag_c sigma_v^3 per DOF.
        let (systems, drag_c) = self.systems(self.buoy.radius_m());
        let damping: Vec<[f64; 2]> = self
            .active
            .iter()
            .map(|&i| {
                let h = &self.hydro[i];
                [h.damping_surge_n_s_m, h.damping_heave_n_s_m]
            })
            .collect();
        let omegas: Vec<f64> = self.active.iter().map(|&i| self.omega(i)).collect();
        let entries: Vec<(LimitName, f64)> = self
            .entries
            .iter()
            .copied()
            .filter(|(n, _)| n.is_amplitude())
            .collect();
        let has = |name| entries.iter().any(|&(n, _)| n == name);
        let pitch_vars = has(LimitName::Pitch);
        let stroke_free = has(LimitName::Stroke) && !pitch_vars && lever != 0.0;
        let nd = if pitch_vars { 3 } else { 2 };
        let nc = systems.len();
        let nu = 2 * nd * nc;
        let n = if drag_c > 0.0 { nu + 4 } else { nu };
        // Scales: each component's drag-free unconstrained optimum F / (2 B).
        let us: Vec<f64> = systems
            .iter()
            .zip(&damping)
            .map(|(s, d)| {
                let v = (0..2)
                    .filter(|&k| d[k] > 0.0)
                    .map(|k| s.force[k].norm() / (2.0 * d[k]))
                    .fold(0.0, f64::max);
                if v.is_finite() && v > 0.0 {
                    v
                } else {
                    1.0
                }
            })
            .collect();
        let ps = systems
            .iter()
            .zip(&damping)
            .zip(&us)
            .map(|((s, d), &u)| {
                ((d[0] + d[1]) * u * u).max((s.force[0].norm() + s.force[1].norm()) * u)
            })
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let zero = Complex::new(0.0, 0.0);
        let mut kappa = vec![self.kappa0; entries.len()];
        let mut iterations = 0;
        loop {
            let mut prog = ConeProgram::new(n);
            for (i, ((s, d), &u)) in systems.iter().zip(&damping).zip(&us).enumerate() {
                let base = 2 * nd * i;
                for (k, &dk) in d.iter().enumerate() {
                    let f = s.force[k];
                    prog.p_diag[base + 2 * k] = dk.max(0.0) * u * u / ps;
                    prog.p_diag[base + 2 * k + 1] = prog.p_diag[base + 2 * k];
                    prog.q[base + 2 * k] = -0.5 * u * f.re / ps;
                    prog.q[base + 2 * k + 1] = -0.5 * u * f.im / ps;
                }
            }
            // Cone index per entry (None: met through pitch).
            let mut cone_of = Vec::with_capacity(entries.len());
            for (&(name, limit), &kp) in entries.iter().zip(&kappa) {
                if name == LimitName::Stroke && stroke_free {
                    cone_of.push(None);
                    continue;
                }
                let map = name.map(lever);
                let LimitMap::Motion { row, .. } = map else {
                    cone_of.push(None);
                    continue;
                };
                let c = limit / kp;
                let mut exprs = vec![Expr::constant(1.0)];
                for i in 0..nc {
                    let (w, base) = (omegas[i], 2 * nd * i);
                    let k = FRAC_1_SQRT_2 / (w * c);
                    let offset = map.velocity_offset(w, self.amplitude(self.active[i]));
                    let (mut re, mut im) = (Vec::new(), Vec::new());
                    for (dof, &cf) in row.iter().enumerate() {
                        if cf != 0.0 && dof < nd {
                            re.push((base + 2 * dof, cf * us[i] * k));
                            im.push((base + 2 * dof + 1, cf * us[i] * k));
                        }
                    }
                    exprs.push(Expr {
                        terms: re,
                        constant: -offset.re * k,
                    });
                    exprs.push(Expr {
                        terms: im,
                        constant: -offset.im * k,
                    });
                }
                cone_of.push(Some(prog.soc(exprs)));
            }
            if drag_c > 0.0 {
                for k in 0..2 {
                    let (r, t) = (nu + 2 * k, nu + 2 * k + 1);
                    let mut exprs = vec![Expr::var(r)];
                    for (i, &u) in us.iter().enumerate() {
                        let base = 2 * nd * i;
                        for part in 0..2 {
                            exprs.push(Expr {
                                terms: vec![(base + 2 * k + part, FRAC_1_SQRT_2 * u)],
                                constant: 0.0,
                            });
                        }
                    }
                    prog.soc(exprs);
                    prog.cube(t, r);
                    prog.q[t] = drag_c / ps;
                }
            }
            let sol = prog.solve();
            iterations += 1;
            let optimal = sol.status.is_optimal();
            let mut velocities = vec![Vector3::from_element(zero); nc];
            if optimal {
                for (i, v) in velocities.iter_mut().enumerate() {
                    let base = 2 * nd * i;
                    for dof in 0..nd {
                        v[dof] =
                            Complex::new(sol.z[base + 2 * dof], sol.z[base + 2 * dof + 1]) * us[i];
                    }
                }
            }
            // The limited phasors of entry `name` at the velocities.
            let stats =
                |name: LimitName, velocities: &[Vector3<Complex>]| {
                    let map = name.map(lever);
                    moments(velocities.iter().zip(&omegas).zip(&self.active).map(
                        |((u, &w), &i)| {
                            let x = u.map(|v| v / Complex::new(0.0, w));
                            (w, map.phasor(&x, self.amplitude(i), zero))
                        },
                    ))
                };
            if optimal && stroke_free {
                // The smallest common pitch fraction s (u_theta = -s u_z /
                // lever) that brings the stroke statistic (1 - s) times the
                // heave statistic to its limit.
                let limit = entries
                    .iter()
                    .find(|(n, _)| *n == LimitName::Stroke)
                    .map_or(f64::INFINITY, |&(_, l)| l);
                let (sh, shd) = stats(LimitName::Heave, &velocities);
                let heave = self.statistic.amplitude(sh, shd);
                if heave > limit {
                    let s = 1.0 - limit / heave;
                    for v in velocities.iter_mut() {
                        v[2] = -v[1] * s / lever;
                    }
                }
            }
            let mut values = Vec::with_capacity(entries.len());
            let mut next = Vec::with_capacity(entries.len());
            for (&(name, _), &k_old) in entries.iter().zip(&kappa) {
                let (s, sd) = stats(name, &velocities);
                values.push(self.statistic.amplitude(s, sd));
                next.push(kappa_of(self.statistic, s, sd).unwrap_or(k_old));
            }
            let kappa_residual = kappa
                .iter()
                .zip(&next)
                .map(|(a, b)| (b - a).abs() / a)
                .fold(0.0, f64::max);
            let done = kappa_residual <= KAPPA_TOL;
            if !optimal || done || iterations >= KAPPA_MAX_ITERATIONS {
                let rms = [0, 1].map(|k| {
                    velocities
                        .iter()
                        .map(|u| 0.5 * u[k].norm_sqr())
                        .sum::<f64>()
                        .sqrt()
                });
                let drag_loss_w = drag_c * (rms[0].powi(3) + rms[1].powi(3));
                let mut components: Vec<SeaMotionComponent> = self
                    .sea
                    .components
                    .iter()
                    .map(|c| SeaMotionComponent {
                        omega_rad_s: c.omega_rad_s,
                        amplitude_m: c.amplitude_m,
                        velocity: Vector3::from_element(zero),
                        power_before_drag_w: 0.0,
                    })
                    .collect();
                for (j, &i) in self.active.iter().enumerate() {
                    let u = velocities[j];
                    let f = systems[j].force;
                    let p = (0..2)
                        .map(|k| {
                            0.5 * (f[k].conj() * u[k]).re - 0.5 * damping[j][k] * u[k].norm_sqr()
                        })
                        .sum::<f64>();
                    components[i].velocity = u;
                    components[i].power_before_drag_w = p;
                }
                let power_w = if optimal {
                    components
                        .iter()
                        .map(|c| c.power_before_drag_w)
                        .sum::<f64>()
                        - drag_loss_w
                } else {
                    0.0
                };
                let dual_ok = done || self.statistic == SeaStatistic::Significant;
                let tol = self.settings.active_tol;
                let limits = entries
                    .iter()
                    .zip(&values)
                    .zip(&cone_of)
                    .map(|((&(name, limit), &v), cone)| {
                        let dual = (optimal && dual_ok)
                            .then(|| cone.map_or(0.0, |c| ps * sol.head_dual[c] / limit));
                        let mut lv = limit_value(name, limit, v, dual, tol);
                        if cone.is_none() {
                            // Met through the free pitch DOF: never binding.
                            lv.active = false;
                        }
                        lv
                    })
                    .collect();
                let status = if optimal && !done {
                    SolveStatus::Failed(format!(
                        "statistic fixed point not converged after {iterations} rounds"
                    ))
                } else {
                    sol.status
                };
                return SeaAnyForceBound {
                    power_w,
                    status,
                    components,
                    drag_loss_w,
                    rms_velocity_m_s: rms,
                    limits,
                    statistic_factors: kappa,
                    fixed_point: SeaFixedPoint {
                        iterations,
                        drag: DragStatus::Off,
                        drag_residual: 0.0,
                        statistic_converged: done,
                        statistic_residual: kappa_residual,
                    },
                    cone_solves: iterations,
                };
            }
            kappa = next;
        }
    }
}
