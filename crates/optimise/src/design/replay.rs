//! The lane's Nelder-Mead refinement, replayed from its history: argmin
//! runs the search with a cost function that answers from the history and
//! stops the run at the first design the history does not hold.

use std::cell::{Cell, RefCell};
use std::f64::consts::{FRAC_PI_2, PI};

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;

use super::lane::{Evaluated, LaneSettings, Next, Phase};
use crate::error::invalid;
use crate::OptimiseError;

/// Coordinates closer than this are the same design (a record's numbers
/// pass through JSON text).
const SAME_TOL: f64 = 1e-12;

/// Whether two designs are the same to [`SAME_TOL`].
pub(super) fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= SAME_TOL)
}

/// t = sin^2 u, in [0, 1] for every u.
fn to_unit(u: &[f64]) -> Vec<f64> {
    u.iter().map(|v| v.sin().powi(2)).collect()
}

/// The u in [0, pi/2] of t.
fn from_unit(t: &[f64]) -> Vec<f64> {
    t.iter().map(|v| v.clamp(0.0, 1.0).sqrt().asin()).collect()
}

/// Why the replayed run stopped early.
enum Stop {
    /// It needs this design, which the history does not hold.
    Needs(Vec<f64>),
    /// The history's design at this refinement evaluation is another one.
    Diverged(usize),
    /// Its best has not improved by the tolerance for [`STALL_PER_VERTEX`]
    /// evaluations per simplex vertex.
    Stalled,
    /// Its best has brought a coordinate that may stop it to within
    /// [`FREEZE_TOL`] of a bound.
    NearBound,
}

/// The coordinates a run moves, the others held at `base` (u values).
struct Subspace {
    base: Vec<f64>,
    free: Vec<usize>,
}

impl Subspace {
    /// The full u of the run's coordinates `v`.
    fn embed(&self, v: &[f64]) -> Vec<f64> {
        let mut u = self.base.clone();
        for (&i, &x) in self.free.iter().zip(v) {
            u[i] = x;
        }
        u
    }

    /// The run's coordinates of a full u.
    fn project(&self, u: &[f64]) -> Vec<f64> {
        self.free.iter().map(|&i| u[i]).collect()
    }
}

/// The cost function of the replay.
struct Replay<'a> {
    known: &'a [Evaluated],
    scale: f64,
    violation: &'a dyn Fn(&[f64]) -> f64,
    space: &'a Subspace,
    /// The run's start (t) and its cost, known without an evaluation.
    start: (&'a [f64], f64),
    /// The coordinates whose approach to a bound ends the run.
    stops_near: &'a [bool],
    /// Calls of the executor's initialisation (one per vertex), and calls
    /// so far.
    init_calls: usize,
    calls: Cell<usize>,
    rel_tol: f64,
    cursor: &'a Cell<usize>,
    stop: &'a RefCell<Option<Stop>>,
    /// The run's best evaluated design (full u), its cost, and the
    /// evaluation after which it last improved by more than the tolerance.
    best: &'a RefCell<(Vec<f64>, f64, usize)>,
}

impl CostFunction for Replay<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, v: &Vec<f64>) -> Result<f64, Error> {
        // argmin's initialisation unwraps its costs: a run ends only
        // after it.
        let call = self.calls.get();
        self.calls.set(call + 1);
        let initialised = call >= self.init_calls;
        if initialised && self.stop.borrow().is_some() {
            return Err(Error::msg("the run has ended"));
        }
        let u = self.space.embed(v);
        let t = to_unit(&u);
        if same(&t, self.start.0) {
            return Ok(self.start.1);
        }
        let violation = (self.violation)(&t);
        if violation > 0.0 {
            // Worse than any evaluated design that meets its limits (those
            // cost <= 0), and graded so the simplex walks back.
            return Ok(1.0 + violation);
        }
        let i = self.cursor.get();
        // A simplex that has collapsed against a cliff of the objective
        // (a sea state whose admissible basin vanishes) can wander for
        // many evaluations without gain: restart it instead.
        let stall = STALL_PER_VERTEX * (self.space.free.len() + 1);
        if initialised && i >= self.best.borrow().2 + stall {
            *self.stop.borrow_mut() = Some(Stop::Stalled);
            return Err(Error::msg("the run has stalled"));
        }
        self.cursor.set(i + 1);
        match self.known.get(i) {
            Some(e) if same(&e.unit, &t) => {
                let c = cost_of(e, self.scale);
                let mut best = self.best.borrow_mut();
                if c < best.1 {
                    if c < best.1 - self.rel_tol {
                        best.2 = i + 1;
                    }
                    let near = self
                        .space
                        .free
                        .iter()
                        .any(|&k| self.stops_near[k] && near_bound(t[k]));
                    if near {
                        // Ends the run at its next call: this one's cost
                        // is the executor's.
                        *self.stop.borrow_mut() = Some(Stop::NearBound);
                    }
                    (best.0, best.1) = (u, c);
                }
                Ok(c)
            }
            Some(_) => {
                *self.stop.borrow_mut() = Some(Stop::Diverged(i));
                Err(Error::msg("the history diverges from the replay"))
            }
            None => {
                *self.stop.borrow_mut() = Some(Stop::Needs(t));
                Err(Error::msg("the replay needs an evaluation"))
            }
        }
    }
}

/// Most Nelder-Mead runs of a lane's refinement (the first and its
/// restarts).
const MAX_RUNS: usize = 8;

/// A run ends when its best has not improved by the tolerance for this
/// many evaluations per vertex of its simplex.
const STALL_PER_VERTEX: usize = 6;

/// A coordinate within this of a bound (in t) after a run is tried on the
/// bound, and held there by the later runs if that is no worse.
const FREEZE_TOL: f64 = 1e-2;

/// The restarts halve the initial step at most this many times.
const MAX_HALVINGS: i32 = 3;

/// The lane's refinement after its `samples` samples (module docs of
/// [`super`]): Nelder-Mead runs, each restarted from the best vertex of
/// the last with half its step (down to an eighth), until a run improves
/// the cost by no more than the tolerance. A run also ends when it
/// stalls. Between runs, the coordinates the best design has brought to
/// within [`FREEZE_TOL`] of a bound are tried on the bound (one
/// evaluation) and, when that is no worse, held there: the later runs
/// search the others only.
pub(super) fn refine(
    settings: &LaneSettings,
    history: &[Evaluated],
    samples: usize,
    violation: &dyn Fn(&[f64]) -> f64,
) -> Result<Next, OptimiseError> {
    let (start, scale) = start_of(&history[..samples], violation);
    let mut u = from_unit(&history[start].unit);
    let mut cost = cost_of(&history[start], scale);
    let mut frozen = vec![false; u.len()];
    // Coordinates tried on their bound and found worse there: they no
    // longer end a run on approaching it.
    let mut tried = vec![false; u.len()];
    let mut offset = samples;
    for run in 0..MAX_RUNS {
        let free: Vec<usize> = (0..u.len()).filter(|&i| !frozen[i]).collect();
        if free.is_empty() {
            break;
        }
        let space = Subspace {
            base: u.clone(),
            free,
        };
        let step = settings.initial_step_rad * 0.5f64.powi((run as i32).min(MAX_HALVINGS));
        let simplex = simplex_around(&space.project(&u), step);
        let stops_near: Vec<bool> = (0..u.len()).map(|i| !frozen[i] && !tried[i]).collect();
        let run_start = (to_unit(&u), cost);
        let (used, best_u, best_cost) = match one_run(
            Run {
                settings,
                known: &history[offset..],
                offset,
                scale,
                violation,
                space: &space,
                start: (&run_start.0, run_start.1),
                stops_near: &stops_near,
            },
            simplex,
        )? {
            RunEnd::Needs(unit) => {
                return Ok(Next::Evaluate {
                    unit,
                    phase: Phase::Refine,
                })
            }
            RunEnd::Done {
                used,
                best_u,
                best_cost,
            } => (used, best_u, best_cost),
        };
        offset += used;
        let mut improved = cost - best_cost > settings.rel_tol;
        if best_cost < cost {
            (u, cost) = (best_u, best_cost);
        }
        match freeze(&u, &frozen, violation, &history[offset..], offset)? {
            Freeze::Nothing => {}
            Freeze::Needs(unit) => {
                return Ok(Next::Evaluate {
                    unit,
                    phase: Phase::Refine,
                })
            }
            Freeze::Tried { snapped, which, e } => {
                offset += usize::from(e.is_some());
                let c = e.map_or(cost, |e| cost_of(e, scale));
                if c <= cost {
                    improved |= cost - c > settings.rel_tol;
                    (u, cost) = (snapped, c);
                    for i in which {
                        frozen[i] = true;
                    }
                } else {
                    // Not better on the bound: the search goes on in these
                    // coordinates too.
                    improved = true;
                    for i in which {
                        tried[i] = true;
                    }
                }
            }
        }
        if !improved {
            break;
        }
    }
    Ok(Next::Done {
        note: format!("refinement converged after {} evaluations", history.len()),
    })
}

/// Whether a coordinate (t) is within [`FREEZE_TOL`] of a bound.
fn near_bound(t: f64) -> bool {
    t <= FREEZE_TOL || t >= 1.0 - FREEZE_TOL
}

/// What the bound check between two runs found.
enum Freeze<'a> {
    /// No free coordinate is near a bound.
    Nothing,
    /// The design on the bounds is not in the history yet.
    Needs(Vec<f64>),
    /// The design with coordinates `which` on their bounds (u values) and
    /// its evaluation (`None` when it is the best design itself).
    Tried {
        snapped: Vec<f64>,
        which: Vec<usize>,
        e: Option<&'a Evaluated>,
    },
}

/// The bound check of [`refine`] at the best design `u`, answered from
/// `known` (whose first entry is the lane's evaluation `offset`).
fn freeze<'a>(
    u: &[f64],
    frozen: &[bool],
    violation: &dyn Fn(&[f64]) -> f64,
    known: &'a [Evaluated],
    offset: usize,
) -> Result<Freeze<'a>, OptimiseError> {
    let t = to_unit(u);
    let which: Vec<usize> = (0..u.len())
        .filter(|&i| !frozen[i] && near_bound(t[i]))
        .collect();
    if which.is_empty() {
        return Ok(Freeze::Nothing);
    }
    let mut snapped = u.to_vec();
    for &i in &which {
        snapped[i] = if t[i] < 0.5 { 0.0 } else { FRAC_PI_2 };
    }
    let ts = to_unit(&snapped);
    if same(&ts, &t) {
        return Ok(Freeze::Tried {
            snapped,
            which,
            e: None,
        });
    }
    if violation(&ts) > 0.0 {
        return Ok(Freeze::Nothing);
    }
    match known.first() {
        None => Ok(Freeze::Needs(ts)),
        Some(e) if !same(&e.unit, &ts) => Err(diverged(offset)),
        Some(e) => Ok(Freeze::Tried {
            snapped,
            which,
            e: Some(e),
        }),
    }
}

/// The simplex of `u` and a vertex per coordinate `step` towards the
/// middle of the range (sin^2 is flat at its ends).
fn simplex_around(u: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut simplex = vec![u.to_vec()];
    for i in 0..u.len() {
        let mut v = u.to_vec();
        v[i] += if u[i].rem_euclid(PI) < FRAC_PI_2 {
            step
        } else {
            -step
        };
        simplex.push(v);
    }
    simplex
}

/// How one replayed run ended.
enum RunEnd {
    /// It needs this design.
    Needs(Vec<f64>),
    /// It ended, having used `used` evaluations of the history.
    Done {
        used: usize,
        best_u: Vec<f64>,
        best_cost: f64,
    },
}

/// What one Nelder-Mead run is answered from.
struct Run<'a> {
    settings: &'a LaneSettings,
    /// The lane's history from the run's first evaluation on.
    known: &'a [Evaluated],
    /// The lane's index of `known[0]`.
    offset: usize,
    scale: f64,
    violation: &'a dyn Fn(&[f64]) -> f64,
    space: &'a Subspace,
    /// The run's start (t) and its cost.
    start: (&'a [f64], f64),
    /// The coordinates whose approach to a bound ends the run.
    stops_near: &'a [bool],
}

/// One Nelder-Mead run of `run` from `simplex` (in its space's
/// coordinates).
fn one_run(run: Run<'_>, simplex: Vec<Vec<f64>>) -> Result<RunEnd, OptimiseError> {
    let Run {
        settings,
        known,
        offset,
        scale,
        violation,
        space,
        start,
        stops_near,
    } = run;
    // argmin's initialisation unwraps the vertices' costs: they are asked
    // for here, in the order it evaluates them, before it runs.
    let mut needed = 0;
    for v in &simplex {
        let t = to_unit(&space.embed(v));
        if violation(&t) > 0.0 || same(&t, start.0) {
            continue;
        }
        match known.get(needed) {
            None => return Ok(RunEnd::Needs(t)),
            Some(e) if !same(&e.unit, &t) => return Err(diverged(offset + needed)),
            Some(_) => needed += 1,
        }
    }
    let (cursor, stop) = (Cell::new(0), RefCell::new(None));
    let best = RefCell::new((Vec::new(), f64::INFINITY, 0));
    let replay = Replay {
        known,
        scale,
        violation,
        space,
        start,
        stops_near,
        init_calls: simplex.len(),
        calls: Cell::new(0),
        rel_tol: settings.rel_tol,
        cursor: &cursor,
        stop: &stop,
        best: &best,
    };
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(settings.rel_tol)
        .map_err(|e| invalid("rel_tol", settings.rel_tol, &e.to_string()))?;
    // Cheap (constraint-violating) designs cost no evaluation: cap the
    // iterations too.
    let max_iterations = 20 * settings.evaluations as u64;
    // The outcome is read from `stop` and `best`: an early stop is an
    // error of the executor.
    let _ = Executor::new(replay, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run();
    let (best_u, best_cost, _) = best.into_inner();
    match stop.take() {
        Some(Stop::Needs(unit)) => Ok(RunEnd::Needs(unit)),
        Some(Stop::Diverged(i)) => Err(diverged(offset + i)),
        None | Some(Stop::Stalled | Stop::NearBound) => Ok(RunEnd::Done {
            used: cursor.get(),
            best_u,
            best_cost,
        }),
    }
}

/// The error of a history whose evaluation `i` is not the replay's.
fn diverged(i: usize) -> OptimiseError {
    invalid(
        "history",
        i as f64,
        "is not the design the refinement asks for there (records of another study or version)",
    )
}

/// Weight of a design's constraint excess in its cost: an exact penalty
/// (the optimum of the penalised cost is the constrained one) wherever
/// the objective gains less than 10 % of the start's per unit of relative
/// excess.
const EXCESS_WEIGHT: f64 = 10.0;

/// The refinement's cost of an evaluated design: -objective / scale, plus
/// [`EXCESS_WEIGHT`] x excess for one that misses its constraints
/// (continuous across the constraint's boundary, so the simplex is not
/// thrown back by a cliff there).
fn cost_of(e: &Evaluated, scale: f64) -> f64 {
    -e.objective.unwrap_or(0.0) / scale + EXCESS_WEIGHT * e.excess
}

/// The sample the refinement starts from (the best that meets both
/// constraints; else the least violating) and the objective scale (its
/// objective, or 1 when it has none).
fn start_of(samples: &[Evaluated], violation: &dyn Fn(&[f64]) -> f64) -> (usize, f64) {
    let key = |e: &Evaluated| {
        let v = violation(&e.unit) + e.excess;
        (v > 0.0, v, -e.objective.unwrap_or(0.0))
    };
    let best = (0..samples.len())
        .min_by(|&a, &b| {
            let (ka, kb) = (key(&samples[a]), key(&samples[b]));
            ka.0.cmp(&kb.0)
                .then(ka.1.total_cmp(&kb.1))
                .then(ka.2.total_cmp(&kb.2))
                .then(a.cmp(&b))
        })
        .unwrap_or(0);
    let scale = samples[best]
        .objective
        .filter(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(1.0);
    (best, scale)
}
