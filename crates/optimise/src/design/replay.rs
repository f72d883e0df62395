//! The lane's Nelder-Mead refinement, replayed from its history: argmin
//! runs the search with a cost function that answers from the history and
//! stops the run at the first design the history does not hold.

use std::cell::{Cell, RefCell};

use argmin::core::{CostFunction, Error, Executor, State};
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
}

/// The cost function of the replay.
struct Replay<'a> {
    known: &'a [Evaluated],
    scale: f64,
    violation: &'a dyn Fn(&[f64]) -> f64,
    cursor: &'a Cell<usize>,
    stop: &'a RefCell<Option<Stop>>,
}

impl CostFunction for Replay<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, Error> {
        let t = to_unit(u);
        let v = (self.violation)(&t);
        if v > 0.0 {
            // Worse than any evaluated design that meets its limits (those
            // cost <= 0), and graded so the simplex walks back.
            return Ok(1.0 + v);
        }
        let i = self.cursor.get();
        self.cursor.set(i + 1);
        match self.known.get(i) {
            Some(e) if same(&e.unit, &t) => Ok(cost_of(e, self.scale)),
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
const MAX_RUNS: usize = 5;

/// The lane's refinement after its `samples` samples (module docs of
/// [`super`]): Nelder-Mead runs, each restarted from the best vertex of
/// the last with half its step, until a run improves the cost by no more
/// than the tolerance.
pub(super) fn refine(
    settings: &LaneSettings,
    history: &[Evaluated],
    samples: usize,
    violation: &dyn Fn(&[f64]) -> f64,
) -> Result<Next, OptimiseError> {
    let (start, scale) = start_of(&history[..samples], violation);
    let mut u = from_unit(&history[start].unit);
    let mut cost = cost_of(&history[start], scale);
    let mut step = settings.initial_step_rad;
    let mut offset = samples;
    for run in 0..MAX_RUNS {
        let simplex = simplex_around(&u, step);
        match one_run(
            settings,
            &history[offset..],
            offset,
            scale,
            violation,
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
            } => {
                offset += used;
                let improved = cost - best_cost > settings.rel_tol;
                if best_cost < cost {
                    (u, cost) = (best_u, best_cost);
                }
                if !improved || run + 1 == MAX_RUNS {
                    break;
                }
                step *= 0.5;
            }
        }
    }
    Ok(Next::Done {
        note: format!("refinement converged after {} evaluations", history.len()),
    })
}

/// The simplex of `u` and a vertex per coordinate `step` towards the
/// middle of the range (sin^2 is flat at its ends).
fn simplex_around(u: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut simplex = vec![u.to_vec()];
    for i in 0..u.len() {
        let mut v = u.to_vec();
        v[i] += if u[i].rem_euclid(std::f64::consts::PI) < std::f64::consts::FRAC_PI_2 {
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

/// One Nelder-Mead run from `simplex`, answered from `known` (whose first
/// entry is the lane's evaluation `offset`).
fn one_run(
    settings: &LaneSettings,
    known: &[Evaluated],
    offset: usize,
    scale: f64,
    violation: &dyn Fn(&[f64]) -> f64,
    simplex: Vec<Vec<f64>>,
) -> Result<RunEnd, OptimiseError> {
    // argmin's initialisation unwraps the vertices' costs: they are asked
    // for here, in the order it evaluates them, before it runs.
    let mut needed = 0;
    for v in &simplex {
        let t = to_unit(v);
        if violation(&t) > 0.0 {
            continue;
        }
        match known.get(needed) {
            None => return Ok(RunEnd::Needs(t)),
            Some(e) if !same(&e.unit, &t) => return Err(diverged(offset + needed)),
            Some(_) => needed += 1,
        }
    }
    let (cursor, stop) = (Cell::new(0), RefCell::new(None));
    let replay = Replay {
        known,
        scale,
        violation,
        cursor: &cursor,
        stop: &stop,
    };
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(settings.rel_tol)
        .map_err(|e| invalid("rel_tol", settings.rel_tol, &e.to_string()))?;
    // Cheap (constraint-violating) designs cost no evaluation: cap the
    // iterations too.
    let max_iterations = 20 * settings.evaluations as u64;
    let result = Executor::new(replay, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run();
    // The result holds the cost function, which borrows `stop`.
    let best = result.ok().and_then(|r| {
        let state = r.state();
        Some((state.get_best_param()?.clone(), state.get_best_cost()))
    });
    match (stop.take(), best) {
        (Some(Stop::Needs(unit)), _) => Ok(RunEnd::Needs(unit)),
        (Some(Stop::Diverged(i)), _) => Err(diverged(offset + i)),
        (None, Some((best_u, best_cost))) => Ok(RunEnd::Done {
            used: cursor.get(),
            best_u,
            best_cost,
        }),
        (None, None) => Ok(RunEnd::Done {
            used: cursor.get(),
            best_u: Vec::new(),
            best_cost: f64::INFINITY,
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
