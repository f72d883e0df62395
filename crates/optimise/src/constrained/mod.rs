//! Constrained sub-problems (SPEC section 9): amplitude-, stroke- and
//! force-limited power absorption as second-order cone programs (clarabel).
//!
//! Per frequency three numbers bracket what the limits allow:
//!
//! 1. [`passive`]: the best passive spring-damper (K_pto >= 0, B_pto >= 0,
//!    L in a box) that meets the limits (argmin Nelder-Mead with a penalty,
//!    started from the SOCP point);
//! 2. [`reactive`]: the best tether force f, reactive control allowed (an
//!    SOCP in Re f, Im f at fixed L, drag dampers iterated to a fixed point
//!    around it, L scanned and refined when free);
//! 3. [`any_force`]: the best motion for an ideal actuator in all three DOF
//!    under the amplitude limits (an SOCP in the velocity vector, drag exact).
//!
//! passive <= reactive <= any-force, checked in the tests. Drag off, the
//! reactive SOCP is the exact optimum at each L and the any-force SOCP the
//! exact bound. Drag on, the any-force bound stays rigorous (drag enters as
//! the convex loss 1/2 c_lin (1/2 rho C_D S) |u_i|^3 that every drag fixed
//! point realises), but the reactive SOCP at its own drag fixed point prices
//! drag at the linearised damper rather than its marginal cost and can fall
//! below the passive optimum; the reported reactive value is then the best of
//! it and a Nelder-Mead refinement over signed K_pto (see
//! [`ConstrainedReport::reactive_refined`]). Non-convergence and
//! infeasibility are statuses ([`SolveStatus`]); `Err` is for invalid input.

pub mod any_force;
pub mod limits;
pub mod passive;
pub mod reactive;
mod socp;

#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};
use spamd_model::{
    Buoy, CaptureLimits, HydroCoefficients, HydroSource, ModelError, PtoSettings, WaveCase,
    WaveEnergyFlux,
};
use thiserror::Error;

use crate::error::OptimiseError;

pub use any_force::{any_force_optimum, AnyForceOptimum};
pub use limits::{LimitName, LimitValue, Limits};
pub use passive::PassiveOptimum;
pub use reactive::{reactive_optimum, ReactiveOptimum};
pub use socp::SolveStatus;

pub use crate::tether::Tether;

/// Invalid input to a constrained solve.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConstrainedError {
    /// A limit outside its allowed range.
    #[error("{field}: {rule}, got {value}")]
    InvalidLimit {
        /// The limit's field name, e.g. `max_stroke_m`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule it broke.
        rule: String,
    },
    /// A setting or tether range outside its allowed range.
    #[error("{field}: {rule}, got {value}")]
    InvalidSetting {
        /// The field name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule it broke.
        rule: String,
    },
    /// The model rejected an input (wave, tether length, coefficients).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Numerical settings of the constrained solves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedSettings {
    /// Number of evenly spaced tether lengths scanned for the reactive bound
    /// when L is free (default 40).
    pub tether_scan_points: usize,
    /// Golden-section iterations refining L around the best scan point
    /// (default 30).
    pub tether_refine_iterations: usize,
    /// A limit is "active" when value / limit >= 1 - active_tol (default 1e-5).
    pub active_tol: f64,
    /// Nelder-Mead iteration cap per penalty stage (default 300).
    pub passive_max_iters: u64,
    /// Penalty weights of the passive stages on the squared relative
    /// violations (default [1e1, 1e3, 1e5, 1e7]).
    pub passive_penalties: Vec<f64>,
    /// The passive penalty acts on the limits tightened by this relative
    /// margin, so its overshoot stays feasible (default 1e-6).
    pub passive_margin: f64,
    /// Number of best scan lengths the passive search starts from (default 3).
    pub passive_candidates: usize,
    /// A passive design is feasible when its largest relative violation is
    /// below this (default 1e-3).
    pub feasibility_tol: f64,
    /// Skip the reactive SOCP when the unconstrained optimum
    /// f* = -v0 / (2 Re G) already meets every limit (it is then the exact
    /// constrained optimum, all duals 0). Default true; false forces a
    /// clarabel solve every time.
    pub socp_shortcut: bool,
    /// Accelerate the drag fixed point around the reactive SOCP by
    /// Broyden's method on r(U) = |u(U)| - U, starting from (and falling
    /// back to) the paper's relaxation U <- (U + |u|)/2. Same fixed point,
    /// same tolerance and cap (`WaveCase::drag`). Default true; false is the
    /// plain relaxation of SPEC section 4.
    pub drag_acceleration: bool,
}

impl Default for ConstrainedSettings {
    fn default() -> Self {
        Self {
            tether_scan_points: 40,
            tether_refine_iterations: 30,
            active_tol: 1e-5,
            passive_max_iters: 300,
            passive_penalties: vec![1e1, 1e3, 1e5, 1e7],
            passive_margin: 1e-6,
            passive_candidates: 3,
            feasibility_tol: 1e-3,
            socp_shortcut: true,
            drag_acceleration: true,
        }
    }
}

pub(crate) fn validate_inputs(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<(), ConstrainedError> {
    limits.validate(buoy.pretension_n)?;
    let bad = |field, value: f64, rule: &str| ConstrainedError::InvalidSetting {
        field,
        value,
        rule: rule.into(),
    };
    let pos = |x: f64| x.is_finite() && x > 0.0;
    if !pos(hydro.omega_rad_s) {
        return Err(bad(
            "omega_rad_s",
            hydro.omega_rad_s,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.amplitude_m) {
        return Err(bad(
            "wave_amplitude_m",
            wave.amplitude_m,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.drag.rel_tol) {
        return Err(bad(
            "drag.rel_tol",
            wave.drag.rel_tol,
            "must be finite and > 0",
        ));
    }
    if !pos(wave.drag.initial_velocity_m_s) {
        return Err(bad(
            "drag.initial_velocity_m_s",
            wave.drag.initial_velocity_m_s,
            "must be finite and > 0",
        ));
    }
    if !(settings.active_tol.is_finite() && settings.active_tol >= 0.0) {
        return Err(bad(
            "active_tol",
            settings.active_tol,
            "must be finite and >= 0",
        ));
    }
    if !(settings.passive_margin.is_finite() && (0.0..0.5).contains(&settings.passive_margin)) {
        return Err(bad(
            "passive_margin",
            settings.passive_margin,
            "must be finite and in [0, 0.5)",
        ));
    }
    if !(settings.feasibility_tol.is_finite() && settings.feasibility_tol >= 0.0) {
        return Err(bad(
            "feasibility_tol",
            settings.feasibility_tol,
            "must be finite and >= 0",
        ));
    }
    if settings.tether_scan_points < 2 {
        return Err(bad(
            "tether_scan_points",
            settings.tether_scan_points as f64,
            "must be >= 2",
        ));
    }
    if settings.passive_penalties.is_empty() || !settings.passive_penalties.iter().all(|&p| pos(p))
    {
        return Err(bad(
            "passive_penalties",
            settings.passive_penalties.len() as f64,
            "must be a non-empty list of finite values > 0",
        ));
    }
    let values = [
        hydro.added_mass_surge_kg,
        hydro.added_mass_heave_kg,
        hydro.damping_surge_n_s_m,
        hydro.damping_heave_n_s_m,
        hydro.excitation_surge_n_m.re,
        hydro.excitation_surge_n_m.im,
        hydro.excitation_heave_n_m.re,
        hydro.excitation_heave_n_m.im,
        hydro.wavenumber_rad_m,
    ];
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(bad("hydro", *v, "coefficients must be finite"));
    }
    Ok(())
}

/// Everything the constrained sub-problems give at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstrainedReport {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// The limits applied.
    pub limits: Limits,
    /// Best passive design under the limits.
    pub passive: PassiveOptimum,
    /// Best tether force under the limits by the SOCP (at the best L when L
    /// is free; drag dampers at the fixed point around the SOCP).
    pub reactive: ReactiveOptimum,
    /// With drag on: the best design with K_pto of either sign found on the
    /// full (self-consistent drag) model, started from the SOCP point and the
    /// passive optimum. `None` with drag off, where the SOCP is exact.
    pub reactive_refined: Option<PassiveOptimum>,
    /// Best 3-DOF motion under the amplitude limits.
    pub any_force: AnyForceOptimum,
    /// The reactive value, W: `reactive.power_w` (drag off: the exact
    /// optimum at the best L), or with drag the larger of it and the feasible
    /// `reactive_refined` (then the best reactive design found, not a proof).
    pub reactive_bound_w: f64,
    /// `any_force.power_w`, W.
    pub any_force_bound_w: f64,
    /// Names of the limits binding at the reactive optimum.
    pub active_constraints: Vec<LimitName>,
    /// Each limit at the reactive optimum (value, ratio, shadow price).
    pub limit_values: Vec<LimitValue>,
    /// Incident wave energy flux.
    pub flux: WaveEnergyFlux,
    /// RCW of the passive optimum.
    pub passive_rcw: f64,
    /// RCW of the reactive bound.
    pub reactive_rcw: f64,
    /// RCW of the any-force bound.
    pub any_force_rcw: f64,
    /// Theoretical capture-width limits (1/k, 2/k, 3/k as RCW).
    pub capture_limits: CaptureLimits,
}

/// The three powers side by side at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundLadder {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Constrained passive optimum, W.
    pub passive_w: f64,
    /// Constrained reactive (SOCP) bound, W.
    pub reactive_w: f64,
    /// Constrained any-force bound, W.
    pub any_force_w: f64,
    /// The three as RCW: passive, reactive, any-force.
    pub rcw: [f64; 3],
}

impl ConstrainedReport {
    /// passive <= reactive <= any-force, side by side.
    pub fn ladder(&self) -> BoundLadder {
        BoundLadder {
            omega_rad_s: self.omega_rad_s,
            passive_w: self.passive.power_w,
            reactive_w: self.reactive_bound_w,
            any_force_w: self.any_force_bound_w,
            rcw: [self.passive_rcw, self.reactive_rcw, self.any_force_rcw],
        }
    }
}

/// The three constrained sub-problems at the frequency of `hydro`: reactive
/// bound (L scanned over `tether` then refined by golden section when free),
/// any-force bound, and the passive optimum started from the best scan
/// points. Errors only for invalid input.
pub fn constrained_frequency(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<ConstrainedReport, ConstrainedError> {
    validate_inputs(buoy, hydro, wave, limits, settings)?;
    tether.validate(buoy).map_err(|e| match e {
        OptimiseError::InvalidInput { field, value, rule } => {
            ConstrainedError::InvalidSetting { field, value, rule }
        }
        OptimiseError::Model(m) => ConstrainedError::Model(m),
    })?;
    let solve = |l: f64| reactive::reactive_unchecked(buoy, hydro, wave, l, limits, settings);
    let score = |r: &ReactiveOptimum| {
        if r.status.is_optimal() || r.status == SolveStatus::DragNotConverged {
            r.power_w
        } else {
            f64::NEG_INFINITY
        }
    };
    let (lo, hi) = tether.range_m();
    let mut scan: Vec<ReactiveOptimum> = Vec::new();
    if hi > lo {
        let n = settings.tether_scan_points;
        for i in 0..n {
            scan.push(solve(lo + (hi - lo) * i as f64 / (n - 1) as f64));
        }
    } else {
        scan.push(solve(lo));
    }
    let mut order: Vec<usize> = (0..scan.len()).collect();
    order.sort_by(|&a, &b| score(&scan[b]).total_cmp(&score(&scan[a])));
    let mut best = scan[order[0]].clone();
    if hi > lo && score(&best).is_finite() {
        let step = (hi - lo) / (scan.len() - 1) as f64;
        let (mut a, mut b) = (
            (best.tether_length_m - step).max(lo),
            (best.tether_length_m + step).min(hi),
        );
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let mut c = b - phi * (b - a);
        let mut d = a + phi * (b - a);
        let (mut rc, mut rd) = (solve(c), solve(d));
        for _ in 0..settings.tether_refine_iterations {
            if score(&rc) >= score(&rd) {
                b = d;
                d = c;
                rd = rc;
                c = b - phi * (b - a);
                rc = solve(c);
            } else {
                a = c;
                c = d;
                rc = rd;
                d = a + phi * (b - a);
                rd = solve(d);
            }
        }
        for r in [rc, rd] {
            if score(&r) > score(&best) {
                best = r;
            }
        }
    }
    let any = any_force::any_force_unchecked(buoy, hydro, wave, limits, settings);

    // Passive starts: the SOCP impedance clamped to K, B >= 0, and a pure
    // damper of the SOCP's |Z_pto|, at the best reactive lengths.
    let mut starts = Vec::new();
    let mut push_starts = |r: &ReactiveOptimum| {
        let z = r
            .pto_damping_n_s_m
            .hypot(r.pto_stiffness_n_m / hydro.omega_rad_s);
        starts.push(PtoSettings {
            stiffness_n_m: r.pto_stiffness_n_m.max(0.0),
            damping_n_s_m: r.pto_damping_n_s_m.max(1e3),
            tether_length_m: r.tether_length_m,
        });
        starts.push(PtoSettings {
            stiffness_n_m: 0.0,
            damping_n_s_m: z.max(1e3),
            tether_length_m: r.tether_length_m,
        });
    };
    push_starts(&best);
    for &i in order
        .iter()
        .skip(1)
        .take(settings.passive_candidates.saturating_sub(1))
    {
        push_starts(&scan[i]);
    }
    let scale_w = best.power_w.abs().max(any.power_w.abs()).max(1.0);
    let passive = passive::passive_unchecked(
        buoy, hydro, wave, tether, limits, &starts, scale_w, false, settings,
    );
    // The scan may miss a narrow peak the passive search found: solve the
    // SOCP at the passive L too.
    if hi > lo {
        let r = solve(passive.pto.tether_length_m);
        if score(&r) > score(&best) {
            best = r;
        }
    }
    // With drag the SOCP fixed point prices drag at the linearised damper,
    // not at its marginal cost, so it is not the best tether force: refine
    // over (K_pto of either sign, B_pto, L) on the full model, from the SOCP
    // point and the passive optimum (a reactive design space contains the
    // passive one).
    let drag_on = wave.drag.model.factor() * buoy.spec.drag_coefficient > 0.0;
    let reactive_refined = drag_on.then(|| {
        let starts = [
            PtoSettings {
                stiffness_n_m: best.pto_stiffness_n_m,
                damping_n_s_m: best.pto_damping_n_s_m.max(1e3),
                tether_length_m: best.tether_length_m,
            },
            passive.pto,
        ];
        passive::passive_unchecked(
            buoy, hydro, wave, tether, limits, &starts, scale_w, true, settings,
        )
    });
    let socp_power = if score(&best).is_finite() {
        best.power_w
    } else {
        0.0
    };
    let reactive_bound_w = match &reactive_refined {
        Some(r) if r.feasible => socp_power.max(r.power_w),
        _ => socp_power,
    };

    let flux = wave.flux(buoy, hydro);
    let r = buoy.radius_m();
    Ok(ConstrainedReport {
        omega_rad_s: hydro.omega_rad_s,
        limits: *limits,
        passive_rcw: flux.rcw(passive.power_w, r),
        reactive_rcw: flux.rcw(reactive_bound_w, r),
        any_force_rcw: flux.rcw(any.power_w, r),
        capture_limits: CaptureLimits::new(r, hydro.wavenumber_rad_m),
        reactive_bound_w,
        reactive_refined,
        any_force_bound_w: any.power_w,
        active_constraints: best.active.clone(),
        limit_values: best.limits.clone(),
        flux,
        passive,
        reactive: best,
        any_force: any,
    })
}

/// The three powers side by side for each report (passive <= reactive <=
/// any-force).
pub fn bound_ladder(reports: &[ConstrainedReport]) -> Vec<BoundLadder> {
    reports.iter().map(ConstrainedReport::ladder).collect()
}

/// [`constrained_frequency`] at each of `omegas_rad_s`, coefficients from
/// `source`.
pub fn constrained_sweep(
    buoy: &Buoy,
    source: &dyn HydroSource,
    omegas_rad_s: &[f64],
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<Vec<ConstrainedReport>, ConstrainedError> {
    omegas_rad_s
        .iter()
        .map(|&w| {
            let hydro = source.coefficients(w)?;
            constrained_frequency(buoy, &hydro, wave, tether, limits, settings)
        })
        .collect()
}
