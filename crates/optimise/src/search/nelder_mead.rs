//! Local refinement by argmin's Nelder-Mead: one run ([`run`]), and runs
//! restarted from the best vertex with a halved simplex until a restart no
//! longer improves by more than the relative tolerance ([`refine`]).

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;

use super::objective::{Local, Objective};
use super::status::{status_of, Status};

/// What one Nelder-Mead run found.
#[derive(Debug, Clone)]
pub(crate) struct Run {
    /// The best vertex, if the solver reports one.
    pub param: Option<Vec<f64>>,
    /// Its cost.
    pub cost: f64,
    /// How the run ended.
    pub status: Status,
    /// Why, when it failed.
    pub note: Option<String>,
}

/// One argmin Nelder-Mead run on `cost` from `simplex`, stopping at a
/// standard deviation of the vertex costs of `sd_tolerance` or after
/// `max_iterations`. `Err` (the reason) when the solver could not be set up
/// or failed: the caller keeps its best point and reports
/// [`Status::Failed`].
pub(crate) fn run<C>(
    cost: C,
    simplex: Vec<Vec<f64>>,
    sd_tolerance: f64,
    max_iterations: u64,
) -> Result<Run, String>
where
    C: CostFunction<Param = Vec<f64>, Output = f64>,
{
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(sd_tolerance)
        .map_err(|e| e.to_string())?;
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(max_iterations))
        .run()
        .map_err(|e| e.to_string())?;
    let state = res.state();
    let (status, note) = status_of(state.get_termination_status());
    Ok(Run {
        param: state.get_best_param().cloned(),
        cost: state.get_best_cost(),
        status,
        note,
    })
}

/// The starting simplex: `x` and one vertex per coordinate, displaced by
/// `steps[i] * scale` (steps are in the search variables).
pub(crate) fn initial_simplex(x: &[f64], steps: &[f64], scale: f64) -> Vec<Vec<f64>> {
    let mut simplex = vec![x.to_vec()];
    for (i, s) in steps.iter().enumerate() {
        let mut v = x.to_vec();
        v[i] += s * scale;
        simplex.push(v);
    }
    simplex
}

/// How [`refine`] runs.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    /// Initial simplex steps per search variable (halved at each restart).
    pub steps: Vec<f64>,
    /// Relative tolerance: on the improvement between runs, and (times
    /// 0.1) on the spread of the vertex costs within a run.
    pub rel_tol: f64,
    /// Iteration cap of each run.
    pub max_iterations: usize,
    /// Most restarts after the first run. A restart is earned by an
    /// improvement of the best power the objective has seen, whichever
    /// evaluation found it (the first run always earns one); each run
    /// restarts from the previous run's best vertex (SPEC 8.4).
    pub restarts: usize,
}

/// What a restarted refinement returns.
#[derive(Debug, Clone)]
pub(crate) struct Refined {
    /// The restart point after the last run.
    pub x: Vec<f64>,
    /// The lowest cost of the runs.
    pub cost: f64,
    /// How the last run ended ([`Status::Failed`] stops the restarts).
    pub status: Status,
    /// Why, when it failed.
    pub note: Option<String>,
}

/// Nelder-Mead from `x0`, restarted with a halved simplex up to
/// `plan.restarts` times while a restart improves by more than
/// `plan.rel_tol` (relative) or the last run did not converge.
pub(crate) fn refine<O: Objective>(local: &Local<'_, O>, x0: Vec<f64>, plan: &Plan) -> Refined {
    let mut x = x0;
    let mut cost = f64::INFINITY;
    let mut status = Status::Converged;
    let mut note = None;
    let mut previous_power = f64::NEG_INFINITY;
    let mut scale = 1.0;
    for _ in 0..=plan.restarts {
        let simplex = initial_simplex(&x, &plan.steps, scale);
        let res = match run(
            local,
            simplex,
            0.1 * plan.rel_tol,
            plan.max_iterations as u64,
        ) {
            Ok(r) => r,
            Err(e) => {
                status = Status::Failed;
                note = Some(e);
                break;
            }
        };
        (status, note) = (res.status, res.note);
        if let Some(p) = res.param {
            x = p;
        }
        cost = cost.min(res.cost);
        let p = local.tracked().best().power_w;
        let stalled = p - previous_power <= plan.rel_tol * p.abs();
        previous_power = p;
        if stalled && status == Status::Converged {
            break;
        }
        scale *= 0.5;
    }
    Refined {
        x,
        cost,
        status,
        note,
    }
}
