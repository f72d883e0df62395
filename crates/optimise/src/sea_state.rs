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
//!   lengths (both bounds included) and their midpoints, at each length one
//!   Newton step over
//!   (K, B) from the better of the closed-form regular-wave match at the
//!   component of largest amplitude and the previous length's (K, B), and
//!   again from the top of each other mode of a multimodal spectrum
//!   (`modes.rs`); then
//!   full (K, B, L) Newton refinements (the search core's damped Newton) from the
//!   best [`SeaStateSettings::refine_starts`] scan points (local maxima of
//!   the scan first);
//! - inside the search the spectral drag fixed point is warm-started from the
//!   previous evaluation and solved to 1e-12 relative by the fast objective
//!   of `fast.rs` (components assembled once per length, pitch eliminated,
//!   Newton on the fixed point); the reported
//!   [`SeaStateOptimum::response`] is recomputed from scratch with the
//!   caller's drag settings.
//! - Non-convergence is a [`Status`]; `Err` is for invalid input only.
//!
//! The transforms, the scan, the Newton refinements, the snapping and the
//! status are the crate's search core, shared with the passive optimiser;
//! this module gives it the spectral objective, the seed and the settings.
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

use std::cell::{Cell, RefCell};

use serde::Serialize;
use spamd_model::limits::{Admissibility, Limits, SeaStatistic};
use spamd_model::response::LinearSystem;
use spamd_model::sea::{
    solve_sea_response, DiscreteSea, SeaDragSettings, SeaResponse, SeaSolution, SeaSystem,
};
use spamd_model::{Buoy, DepthFactor, DragStatus, HydroCoefficients, PtoSettings, WaveCase};

use crate::error::OptimiseError;
use crate::passive::closed_form::TetherImpedance;
use crate::passive::{optimise_frequency, Problem, Settings, Status};
use crate::search::scan::{best_refinement, candidates, scan_lengths};
use crate::search::snap::{snap_length, LengthSnap};
use crate::search::{design, newton, Local, Objective, Outcome, Tracked};
use crate::tether::{Tether, BOUND_TOL};
use fast::{FastPoint, SeaLength, SeaModel, Work};

/// Relative tolerance of the drag fixed point inside the search.
pub(crate) const SEARCH_DRAG_TOL: f64 = 1e-12;

/// Newton iterations at each scanned length.
const SCAN_NEWTON_ITERATIONS: usize = 1;

/// Newton iterations at each scanned length of a penalised merit.
const PENALISED_SCAN_ITERATIONS: usize = 3;

/// How to optimise one sea state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SeaStateSettings {
    /// Lengths in the coarse L scan (both bounds included; the Newton
    /// search adds the midpoints, each scanned with one Newton step).
    /// Default 9.
    pub tether_scan_points: usize,
    /// Scan points refined in (K, B, L). Default 2.
    pub refine_starts: usize,
    /// Relative tolerance on the power of a refinement. Default 1e-9.
    pub rel_tol: f64,
    /// Iteration cap of one Newton refinement. Default 1000.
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

/// The spectral objective: the sea-state mean power, the drag fixed point
/// warm-started from the last evaluation whose fixed point converged.
pub(crate) struct SeaPower<'a> {
    buoy: &'a Buoy,
    hydro: &'a [HydroCoefficients],
    sea: &'a DiscreteSea,
    drag: SeaDragSettings,
    warm: Cell<Option<[f64; 2]>>,
    fast: SeaModel<'a>,
    /// The last few lengths' assembled components (finite differences in
    /// L alternate between neighbouring lengths).
    lengths: RefCell<Vec<SeaLength>>,
    work: RefCell<Work>,
}

/// Lengths whose components [`SeaPower`] keeps assembled.
const LENGTH_CACHE: usize = 4;

/// Whether a design is within the model's ranges (|K|, B <= 1e10): the
/// searches' transforms are unbounded above, and a design the model would
/// refuse must not become an optimum.
pub(crate) fn in_range(pto: &PtoSettings) -> bool {
    use spamd_model::error::ranges::{MAX_PTO_DAMPING_N_S_M, MAX_PTO_STIFFNESS_N_M};
    pto.stiffness_n_m.abs() <= MAX_PTO_STIFFNESS_N_M && pto.damping_n_s_m <= MAX_PTO_DAMPING_N_S_M
}

impl<'a> SeaPower<'a> {
    /// The spectral objective of `buoy` in `sea` (`hydro` at its
    /// components), the drag fixed point solved to the search's tolerance.
    pub(crate) fn new(
        buoy: &'a Buoy,
        hydro: &'a [HydroCoefficients],
        sea: &'a DiscreteSea,
        drag: &SeaDragSettings,
    ) -> Self {
        let drag = SeaDragSettings {
            rel_tol: SEARCH_DRAG_TOL.min(drag.rel_tol),
            max_iterations: drag.max_iterations.max(200),
            ..*drag
        };
        Self {
            buoy,
            hydro,
            sea,
            drag,
            warm: Cell::new(None),
            fast: SeaModel::new(buoy, hydro, sea, &drag),
            lengths: RefCell::new(Vec::with_capacity(LENGTH_CACHE)),
            work: RefCell::new(Vec::with_capacity(hydro.len())),
        }
    }

    /// The power by the fast objective ([`fast`]); `None` where it defers
    /// to the model's solve (a singular system).
    fn fast_power(&self, pto: &PtoSettings) -> Option<f64> {
        self.at_fast_point(pto, |_, _, point| point.power_w)
            .filter(|p| p.is_finite())
    }

    /// The mean power, W, and the checks of `limits` at `pto`, both from
    /// one drag fixed point: the fast objective's where it converges to a
    /// finite power, else the model's solve (as [`SeaPower::solved`]).
    /// `None` out of the model's ranges or for a singular system.
    pub(crate) fn power_and_checks(
        &self,
        pto: &PtoSettings,
        limits: &Limits,
        statistic: SeaStatistic,
    ) -> Option<(f64, Admissibility)> {
        if !in_range(pto) {
            return None;
        }
        let fast = self.at_fast_point(pto, |sys, work, point| {
            (point.converged && point.power_w.is_finite()).then(|| {
                let checks = self
                    .fast
                    .limit_checks(sys, work, point, pto, limits, statistic);
                (point.power_w, checks)
            })
        });
        fast.flatten().or_else(|| {
            let (sys, sol) = self.solved(pto)?;
            let checks = sys.limit_checks(self.buoy, &sol, limits, statistic);
            Some((sys.mean_power_w(&sol), checks))
        })
    }

    /// `then` of the fast objective's drag fixed point at `pto`, given the
    /// components at its length and the reduced systems it left in the
    /// scratch space; the warm start moves to the point where it converged.
    /// `None` where the fast objective defers to the model's solve.
    fn at_fast_point<R>(
        &self,
        pto: &PtoSettings,
        then: impl FnOnce(&SeaLength, &Work, &FastPoint) -> R,
    ) -> Option<R> {
        let l = pto.tether_length_m;
        let mut lengths = self.lengths.borrow_mut();
        let at = match lengths
            .iter()
            .position(|s| s.tether_length_m.to_bits() == l.to_bits())
        {
            Some(i) => i,
            None => {
                if lengths.len() == LENGTH_CACHE {
                    lengths.remove(0);
                }
                lengths.push(self.fast.at_length(l));
                lengths.len() - 1
            }
        };
        let mut warm = self
            .warm
            .get()
            .unwrap_or([self.drag.initial_velocity_m_s; 2]);
        let mut work = self.work.borrow_mut();
        let point = self.fast.power(
            &lengths[at],
            pto.stiffness_n_m,
            pto.damping_n_s_m,
            &mut warm,
            &mut work,
        )?;
        if point.converged {
            self.warm.set(Some(warm));
        }
        Some(then(&lengths[at], &work, &point))
    }

    /// The system and its drag fixed point at `pto`, warm-started; `None`
    /// out of the model's ranges or for a singular system.
    pub(crate) fn solved(&self, pto: &PtoSettings) -> Option<(SeaSystem, SeaSolution)> {
        if !in_range(pto) {
            return None;
        }
        let sys = SeaSystem::assemble(self.buoy, self.hydro, self.sea, pto);
        let sol = sys.solve(&self.drag, self.warm.get())?;
        if sol.drag.status != DragStatus::NotConverged {
            self.warm.set(Some(sol.rms_velocity_m_s));
        }
        Some((sys, sol))
    }
}

impl Objective for SeaPower<'_> {
    fn power_w(&self, pto: &PtoSettings) -> f64 {
        if !in_range(pto) {
            return f64::NAN;
        }
        self.fast_power(pto).unwrap_or_else(|| {
            self.solved(pto)
                .map_or(f64::NAN, |(sys, sol)| sys.mean_power_w(&sol))
        })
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
        stiffness_n_m: problem.stiffness.fixed().unwrap_or(0.0),
        damping_n_s_m: problem.damping.fixed().unwrap_or(0.0),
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
    seed_at(buoy, hydro, sea, problem, l, primary_component(sea))
}

/// The component of largest amplitude, where the scan's first seed matches.
fn primary_component(sea: &DiscreteSea) -> usize {
    (0..sea.components.len())
        .max_by(|&a, &b| {
            sea.components[a]
                .amplitude_m
                .total_cmp(&sea.components[b].amplitude_m)
        })
        .unwrap_or(0)
}

/// The closed-form regular-wave match at component `i` and length `l`:
/// (K, B, the stiffness scale (m + A33) omega^2).
fn seed_at(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    problem: &Problem,
    l: f64,
    i: usize,
) -> (f64, f64, f64) {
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
    optimise_sea_state_from(
        buoy,
        hydro,
        sea,
        drag,
        depth_factor,
        problem,
        settings,
        None,
    )
}

/// [`optimise_sea_state`], or with `from` only the full (K, B, L)
/// refinement from that design (a polish on a finer quadrature of a
/// coarse-grid optimum).
#[allow(clippy::too_many_arguments)]
pub(crate) fn optimise_sea_state_from(
    buoy: &Buoy,
    hydro: &[HydroCoefficients],
    sea: &DiscreteSea,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    problem: &Problem,
    settings: &SeaStateSettings,
    from: Option<PtoSettings>,
) -> Result<SeaStateOptimum, OptimiseError> {
    settings.validate()?;
    validate_sea(buoy, hydro, sea, drag, problem)?;
    let tracked = Tracked::new(SeaPower::new(buoy, hydro, sea, drag));
    let from = from.map(|p| (p, tracked.power(p)));
    let cx = SeaSearch {
        buoy,
        hydro,
        sea,
        problem,
        settings,
    };
    let (status, note) = search(&tracked, &cx, from, Refiner::Newton);
    let pto = finish(&tracked, problem, status, note.as_ref())?;
    let response = solve_sea_response(buoy, hydro, sea, &pto, drag, depth_factor)?;
    let (lower, upper) = problem.tether.at_bounds(pto.tether_length_m);
    Ok(SeaStateOptimum {
        pto,
        response,
        evaluations: tracked.evaluations(),
        status,
        at_lower_tether_bound: lower,
        at_upper_tether_bound: upper,
        note,
    })
}

/// The best design of a search, with L snapped onto a bound it practically
/// sits on when that is no worse. Errors when no evaluation was finite.
pub(crate) fn finish<O: Objective>(
    tracked: &Tracked<O>,
    problem: &Problem,
    status: Status,
    note: Option<&String>,
) -> Result<PtoSettings, OptimiseError> {
    let mut found = Outcome {
        best: tracked.best(),
        status,
        note: note.cloned(),
        evaluations: 0,
    };
    if !found.best.power_w.is_finite() {
        return Err(OptimiseError::InvalidInput {
            field: "sea",
            value: f64::NAN,
            rule: "no finite power anywhere in the search (singular systems)".into(),
        });
    }
    snap_length(
        &mut found,
        problem.tether.range_m(),
        LengthSnap {
            put_within: BOUND_TOL,
            reoptimise_within: None,
            tol: 1e-12,
        },
        |pto| tracked.power(pto),
        |_, _| unreachable!("no re-optimisation on a bound"),
    );
    Ok(found.best.pto)
}

/// How a sea-state search scans L (its refinements are damped Newton,
/// [`newton`], either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refiner {
    /// For the smooth mean power: one Newton step at each scanned length
    /// and its midpoints.
    Newton,
    /// For penalised merits, whose penalised (K, B) optimum at a length is
    /// far from the unconstrained seed: several Newton steps at each
    /// scanned length, then a backward continuation pass.
    PenalisedNewton,
}

/// What a sea-state search needs besides its objective.
#[derive(Clone, Copy)]
pub(crate) struct SeaSearch<'a> {
    /// The design.
    pub buoy: &'a Buoy,
    /// Its coefficients at the components' frequencies.
    pub hydro: &'a [HydroCoefficients],
    /// The discretised sea.
    pub sea: &'a DiscreteSea,
    /// The free variables and their bounds.
    pub problem: &'a Problem,
    /// The search settings.
    pub settings: &'a SeaStateSettings,
}

impl SeaSearch<'_> {
    /// The closed-form seed at length `l` ([`seed`]).
    fn seed(&self, l: f64) -> (f64, f64, f64) {
        seed(self.buoy, self.hydro, self.sea, self.problem, l)
    }
}

/// The scan over L and the (K, B, L) refinements of the module docs on any
/// objective (the sea-state power, or a penalised merit under limits); with
/// `from` only a full refinement from that design. Returns how the last
/// refinement ended; the best design is in `tracked`.
pub(crate) fn search<O: Objective>(
    tracked: &Tracked<O>,
    cx: &SeaSearch<'_>,
    from: Option<(PtoSettings, f64)>,
    refiner: Refiner,
) -> (Status, Option<String>) {
    if let Some(start) = from {
        let (_, status, note) = refine_from(tracked, cx, start, 1e3);
        return (status, note);
    }
    let (points, seeds) = match scan(tracked, cx, refiner) {
        Scanned::Lengths { points, seeds } => (points, seeds),
        Scanned::Fixed(status, note) => return (status, note),
    };
    // Full (K, B, L) refinements from the best scan points of each seed.
    let from_scan = |i: usize| refine_from(tracked, cx, points[i], 0.0);
    let order: Vec<usize> = (0..points.len()).collect();
    let starts = cx.settings.refine_starts * seeds;
    match best_refinement(&order, starts, from_scan, |r| r.0) {
        Some((_, status, note)) => (status, note),
        None => (Status::Converged, None),
    }
}

/// What the scan over L gives.
pub(crate) enum Scanned {
    /// L is free: the scanned designs and their objectives, in the order
    /// their refinements should be tried (local maxima of the scan first,
    /// each seed's in turn), and how many seeds were scanned (each earns
    /// [`SeaStateSettings::refine_starts`] refinements).
    Lengths {
        /// The candidates.
        points: Vec<(PtoSettings, f64)>,
        /// Seeds scanned (1 for a unimodal spectrum).
        seeds: usize,
    },
    /// L is fixed: the one length's design is refined (in `tracked`), with
    /// how the refinement ended.
    Fixed(Status, Option<String>),
}

/// Newton's method from `start` on `local` with (tolerance, iteration
/// cap): the design found, its objective and the run.
fn run_refiner<O: Objective>(
    local: &Local<'_, O>,
    start: &PtoSettings,
    (rel_tol, max_iterations): (f64, usize),
) -> (PtoSettings, f64, crate::search::nelder_mead::Refined) {
    let x0 = local.layout().encode(start);
    let res = newton::refine(local, x0, rel_tol, max_iterations);
    (
        local.layout().decode(&res.x),
        -res.cost * local.p_ref_w(),
        res,
    )
}

/// A full (K, B, L) refinement from `start` (a design and its objective),
/// the damping scale of its transform at least `min_damping_scale`: the
/// objective of the design it ends on and how it ended. The best design is
/// in `tracked`.
pub(crate) fn refine_from<O: Objective>(
    tracked: &Tracked<O>,
    cx: &SeaSearch<'_>,
    (start, p_start): (PtoSettings, f64),
    min_damping_scale: f64,
) -> (f64, Status, Option<String>) {
    let full = (cx.settings.rel_tol, cx.settings.max_iterations);
    let k_scale = cx.seed(start.tether_length_m).2;
    let b_scale = start.damping_n_s_m.max(min_damping_scale);
    let layout = cx.problem.layout(k_scale, b_scale, cx.problem.tether);
    let local = Local::new(tracked, layout, p_start);
    let (_, p, res) = run_refiner(&local, &start, full);
    (p, res.status, res.note)
}

/// The scan over L (module docs), seeded at the largest component and at
/// each other mode of the spectrum ([`modes::secondary_modes`]): the
/// candidates of every seed's scan, interleaved (each seed's best first),
/// and how many seeds there were; with L fixed, the one length refined
/// from every seed.
pub(crate) fn scan<O: Objective>(
    tracked: &Tracked<O>,
    cx: &SeaSearch<'_>,
    refiner: Refiner,
) -> Scanned {
    let (problem, settings) = (cx.problem, cx.settings);
    let tether = problem.tether;
    let (lmin, lmax) = tether.range_m();
    let length_free = tether.is_free();
    let lengths = if length_free {
        // Newton's one-step scan points are cheap: it also scans the
        // midpoints, where a second maximum can hide.
        let n = match refiner {
            Refiner::Newton => 2 * settings.tether_scan_points - 1,
            Refiner::PenalisedNewton => settings.tether_scan_points,
        };
        scan_lengths(lmin, lmax, n, None)
    } else {
        vec![lmin]
    };
    let primary = primary_component(cx.sea);
    let seeds: Vec<usize> = std::iter::once(primary)
        .chain(modes::secondary_modes(cx.sea, primary))
        .collect();
    let passes: Vec<Pass> = seeds
        .iter()
        .map(|&c| scan_pass(tracked, cx, refiner, &lengths, c))
        .collect();
    if !length_free {
        // The status of the seed whose refinement ended best.
        let best = passes
            .iter()
            .filter(|p| p.scan[0].1.is_finite())
            .max_by(|a, b| a.scan[0].1.total_cmp(&b.scan[0].1))
            .map(|p| (p.status, p.note.clone()))
            .unwrap_or((Status::Converged, None));
        return Scanned::Fixed(best.0, best.1);
    }
    // The scan is coarse (a few lengths): two maxima of the power can
    // share one scan peak, so the next best scan points are refined too,
    // whatever the refiner.
    let lists: Vec<Vec<(PtoSettings, f64)>> = passes
        .iter()
        .map(|p| {
            let powers: Vec<f64> = p.scan.iter().map(|s| s.1).collect();
            candidates(&powers).into_iter().map(|i| p.scan[i]).collect()
        })
        .collect();
    let longest = lists.iter().map(Vec::len).max().unwrap_or(0);
    let points = (0..longest)
        .flat_map(|r| lists.iter().filter_map(move |l| l.get(r).copied()))
        .collect();
    Scanned::Lengths {
        points,
        seeds: seeds.len(),
    }
}

/// One seed's scan: the designs at each length and how a fixed length's
/// refinement ended.
struct Pass {
    scan: Vec<(PtoSettings, f64)>,
    status: Status,
    note: Option<String>,
}

/// The scan over `lengths` seeded at component `component` (module docs).
fn scan_pass<O: Objective>(
    tracked: &Tracked<O>,
    cx: &SeaSearch<'_>,
    refiner: Refiner,
    lengths: &[f64],
    component: usize,
) -> Pass {
    let (problem, settings) = (cx.problem, cx.settings);
    let length_free = problem.tether.is_free();
    let full = (settings.rel_tol, settings.max_iterations);
    let mut scan: Vec<(PtoSettings, f64)> = Vec::with_capacity(lengths.len());
    let mut status = Status::Converged;
    let mut note = None;
    for &l in lengths {
        let (k0, b0, k_scale) = seed_at(cx.buoy, cx.hydro, cx.sea, problem, l, component);
        let mut start = design(k0, b0, l);
        let mut p0 = tracked.power(start);
        // Newton continues from the previous length's (K, B) when that
        // is better: the optimum moves smoothly with L.
        if let Some(&(prev, _)) = scan.last() {
            let cont = design(prev.stiffness_n_m, prev.damping_n_s_m, l);
            let pc = tracked.power(cont);
            if pc > p0 {
                (start, p0) = (cont, pc);
            }
        }
        let layout = problem.layout(k_scale, start.damping_n_s_m, Tether::Fixed { length_m: l });
        if layout.dim == 0 {
            scan.push((start, p0));
            continue;
        }
        let local = Local::new(tracked, layout, p0);
        // The scan only ranks lengths: a few Newton steps rank them as well
        // as a converged search, which the full refinement then gives.
        let scan_runs = match refiner {
            Refiner::Newton => (1e-6, SCAN_NEWTON_ITERATIONS),
            Refiner::PenalisedNewton => (1e-6, PENALISED_SCAN_ITERATIONS),
        };
        let runs = if length_free { scan_runs } else { full };
        let (found, p, res) = run_refiner(&local, &start, runs);
        if !length_free {
            status = res.status;
            note = res.note;
        }
        scan.push((found, p));
    }
    if length_free && refiner == Refiner::PenalisedNewton {
        // A penalised (K, B) optimum can be out of Newton's reach from the
        // unconstrained seed (a resonant seed violating a motion limit many
        // times over): continue backwards from each longer length's design
        // where that is better.
        for i in (0..scan.len().saturating_sub(1)).rev() {
            let (next, _) = scan[i + 1];
            let l = scan[i].0.tether_length_m;
            let cont = design(next.stiffness_n_m, next.damping_n_s_m, l);
            let pc = tracked.power(cont);
            if pc > scan[i].1 {
                let k_scale = cx.seed(l).2;
                let layout =
                    problem.layout(k_scale, cont.damping_n_s_m, Tether::Fixed { length_m: l });
                let local = Local::new(tracked, layout, pc);
                let runs = (1e-6, PENALISED_SCAN_ITERATIONS);
                let (found, p, _) = run_refiner(&local, &cont, runs);
                scan[i] = (found, p);
            }
        }
    }
    Pass { scan, status, note }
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

mod admissible;
#[cfg(test)]
mod admissible_tests;
mod augmented;
pub mod bounds;
#[cfg(test)]
mod bounds_tests;
mod cone;
mod converged;
mod fast;
mod modes;
#[cfg(test)]
mod tests;

pub use admissible::{optimise_sea_state_admissible, sea_checks, AdmissibleSeaOptimum, SeaLimits};
pub use bounds::{
    sea_any_force_bound, sea_bounds, sea_reactive_bound, SeaAnyForceBound, SeaBounds,
    SeaFixedPoint, SeaForceComponent, SeaMotionComponent, SeaReactiveBound,
};
pub use converged::{optimise_sea_state_converged, ConvergedSeaOptimum, SpectralSea};
