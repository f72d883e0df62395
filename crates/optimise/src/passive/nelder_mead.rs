//! Local refinement by argmin's Nelder-Mead on the transformed variables,
//! restarted from the best vertex until a restart no longer improves the
//! power by more than the relative tolerance.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;

use super::transform::{status_of, LocalProblem, LocalResult};
use super::Status;

/// Most restarts after the first run.
const MAX_RESTARTS: usize = 6;

struct Cost<'p, 'a>(&'p LocalProblem<'a>);

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(self.0.cost_at(x))
    }
}

/// Refines from `x0` with initial simplex steps `steps`.
pub(crate) fn refine(
    problem: &LocalProblem<'_>,
    x0: Vec<f64>,
    steps: &[f64],
    rel_tol: f64,
    max_iterations: usize,
) -> LocalResult {
    let mut x = x0;
    let mut status = Status::Converged;
    let mut note = None;
    let mut previous = f64::NEG_INFINITY;
    let mut scale = 1.0;
    for _ in 0..=MAX_RESTARTS {
        let solver = match NelderMead::new(initial_simplex(&x, steps, scale))
            .with_sd_tolerance(0.1 * rel_tol)
        {
            Ok(s) => s,
            Err(e) => {
                status = Status::Failed;
                note = Some(e.to_string());
                break;
            }
        };
        let run = Executor::new(Cost(problem), solver)
            .configure(|s| s.max_iters(max_iterations as u64))
            .run();
        match run {
            Ok(res) => {
                let (st, n) = status_of(res.state().get_termination_status());
                status = st;
                note = n;
                if let Some(p) = res.state().get_best_param() {
                    x.clone_from(p);
                }
            }
            Err(e) => {
                status = Status::Failed;
                note = Some(e.to_string());
                break;
            }
        }
        let p = problem.best.get().power_w;
        if p - previous <= rel_tol * p.abs() && status == Status::Converged {
            break;
        }
        previous = p;
        scale *= 0.5;
    }
    LocalResult {
        best: problem.best.get(),
        status,
        note,
        evaluations: problem.evaluations.get(),
    }
}

/// The starting simplex: `x` and one vertex per coordinate, displaced by
/// `steps[i] * scale` (steps are in the transformed variables).
pub(crate) fn initial_simplex(x: &[f64], steps: &[f64], scale: f64) -> Vec<Vec<f64>> {
    let mut simplex = vec![x.to_vec()];
    for (i, s) in steps.iter().enumerate() {
        let mut v = x.to_vec();
        v[i] += s * scale;
        simplex.push(v);
    }
    simplex
}
