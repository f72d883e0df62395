//! The three constrained sub-problems side by side at one frequency
//! (passive <= reactive <= any-force) and over a set of frequencies.

use serde::Serialize;
use spamd_model::{
    Buoy, CaptureLimits, HydroCoefficients, HydroSource, PtoSettings, WaveCase, WaveEnergyFlux,
};

use super::any_force::{any_force_unchecked, AnyForceOptimum};
use super::error::ConstrainedError;
use super::limits::{LimitName, LimitValue, Limits};
use super::passive::{passive_global, passive_unchecked, PassiveOptimum};
use super::reactive::{reactive_unchecked, ReactiveOptimum};
use super::settings::{validate_inputs, ConstrainedSettings};
use super::socp::SolveStatus;
use crate::search::scan::{golden_max, scan_lengths};
use crate::tether::Tether;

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
    /// The reactive value, W: the largest of `reactive.power_w` (drag off:
    /// the exact optimum at the best L, to the SOCP solver's accuracy), the
    /// feasible `reactive_refined` and the feasible `passive` (each a
    /// tether force meeting the limits; with drag this is the best reactive
    /// design found, not a proof). 0 when none of them is available (the
    /// SOCP infeasible or failed and no feasible design found).
    pub reactive_bound_w: f64,
    /// The design that realises `reactive_bound_w`: evaluating it with
    /// `spamd_model::solve_response` in the same wave gives that power. It
    /// is the SOCP's own (K_pto, B_pto, L) of `reactive` when the SOCP value
    /// is the bound (with drag at the SOCP's converged drag fixed point,
    /// which is the design's own; a `drag_not_converged` SOCP's last
    /// iterate need not reproduce it), else the `reactive_refined` or
    /// `passive` design that exceeds it. `None` only when no design
    /// realises the value (`reactive_bound_w` is then 0). The any-force
    /// bound has no such design: no tether PTO need realise it (SPEC 9.7).
    pub reactive_bound_design: Option<PtoSettings>,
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
/// any-force bound, and the passive optimum, global over L (SPEC 9.5: the
/// exact best passive design of the linear plant at each scan length, the
/// best local maxima refined). Errors only for invalid input.
pub fn constrained_frequency(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    settings: &ConstrainedSettings,
) -> Result<ConstrainedReport, ConstrainedError> {
    validate_inputs(buoy, hydro, wave, limits, settings)?;
    tether.validate(buoy)?;
    let solve = |l: f64| reactive_unchecked(buoy, hydro, wave, l, limits, settings);
    let score = |r: &ReactiveOptimum| {
        if r.status.is_optimal() || r.status == SolveStatus::DragNotConverged {
            r.power_w
        } else {
            f64::NEG_INFINITY
        }
    };
    let (lo, hi) = tether.range_m();
    let lengths = if tether.is_free() {
        scan_lengths(lo, hi, settings.tether_scan_points, None)
    } else {
        vec![lo]
    };
    let scan: Vec<ReactiveOptimum> = lengths.iter().map(|&l| solve(l)).collect();
    let mut order: Vec<usize> = (0..scan.len()).collect();
    order.sort_by(|&a, &b| score(&scan[b]).total_cmp(&score(&scan[a])));
    let mut best = scan[order[0]].clone();
    if hi > lo && score(&best).is_finite() {
        let step = (hi - lo) / (scan.len() - 1) as f64;
        let (a, b) = (
            (best.tether_length_m - step).max(lo),
            (best.tether_length_m + step).min(hi),
        );
        let r = golden_max((a, b), settings.tether_refine_iterations, solve, score);
        if score(&r) > score(&best) {
            best = r;
        }
    }
    let any = any_force_unchecked(buoy, hydro, wave, limits, settings);

    // Passive: global over L (the feasible set may be disconnected in L).
    // Fallback starts when no scanned length admits a feasible passive
    // design: the SOCP impedance clamped to K, B >= 0, and a pure damper of
    // the SOCP's |Z_pto|, at the best reactive lengths.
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
    let mut passive = passive_global(
        buoy, hydro, wave, tether, limits, &starts, scale_w, settings,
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
        passive_unchecked(
            buoy, hydro, wave, tether, limits, &starts, scale_w, true, settings,
        )
    });
    // A feasible refined design with K >= 0 is a passive design: when it
    // absorbs more, it is the passive optimum.
    if let Some(r) = &reactive_refined {
        if r.feasible && r.pto.stiffness_n_m >= 0.0 && r.power_w > passive.power_w {
            let evaluations = passive.evaluations + r.evaluations;
            passive = PassiveOptimum {
                evaluations,
                ..r.clone()
            };
        }
    }
    // The reactive value and the design that realises it: the SOCP's own
    // (K, B, L), or a feasible design of the full model that beats it (the
    // drag refinement; or the passive optimum, a feasible tether force too:
    // with drag off it can exceed the SOCP only by the interior-point
    // solver's accuracy).
    let mut bound: Option<(f64, PtoSettings)> = score(&best).is_finite().then_some((
        best.power_w,
        PtoSettings {
            stiffness_n_m: best.pto_stiffness_n_m,
            damping_n_s_m: best.pto_damping_n_s_m,
            tether_length_m: best.tether_length_m,
        },
    ));
    for r in reactive_refined.iter().chain([&passive]) {
        if r.feasible && bound.is_none_or(|(p, _)| r.power_w > p) {
            bound = Some((r.power_w, r.pto));
        }
    }
    let reactive_bound_w = bound.map_or(0.0, |b| b.0);
    let reactive_bound_design = bound.map(|b| b.1);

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
        reactive_bound_design,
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
