//! Local refinement by argmin's L-BFGS with the More-Thuente line search,
//! gradients by central finite differences on the (smooth) transformed
//! variables. A non-finite gradient component is set to zero; a second run
//! from the result (fresh curvature memory) polishes it.

use argmin::core::{CostFunction, Error, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use super::transform::{status_of, LocalProblem, LocalResult};
use super::Status;

/// Central-difference step in the transformed variables.
const FD_STEP: f64 = 1e-6;
/// L-BFGS memory.
const MEMORY: usize = 7;

struct Smooth<'p, 'a>(&'p LocalProblem<'a>);

impl CostFunction for Smooth<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(self.0.cost_at(x))
    }
}

impl Gradient for Smooth<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, x: &Self::Param) -> Result<Vec<f64>, Error> {
        let mut g = vec![0.0; x.len()];
        let mut y = x.clone();
        for i in 0..x.len() {
            let h = FD_STEP * (1.0 + x[i].abs());
            y[i] = x[i] + h;
            let fp = self.0.cost_at(&y);
            y[i] = x[i] - h;
            let fm = self.0.cost_at(&y);
            y[i] = x[i];
            let d = (fp - fm) / (2.0 * h);
            g[i] = if d.is_finite() { d } else { 0.0 };
        }
        Ok(g)
    }
}

/// Refines from `x0`.
pub(crate) fn refine(
    problem: &LocalProblem<'_>,
    x0: Vec<f64>,
    rel_tol: f64,
    max_iterations: usize,
) -> LocalResult {
    let mut x = x0;
    let mut status = Status::Converged;
    let mut note = None;
    let mut previous = f64::NEG_INFINITY;
    for _ in 0..3 {
        let solver = LBFGS::new(MoreThuenteLineSearch::new(), MEMORY)
            .with_tolerance_grad(1e-7)
            .and_then(|s| s.with_tolerance_cost(1e-3 * rel_tol));
        let solver = match solver {
            Ok(s) => s,
            Err(e) => {
                status = Status::Failed;
                note = Some(e.to_string());
                break;
            }
        };
        let run = Executor::new(Smooth(problem), solver)
            .configure(|s| s.param(x.clone()).max_iters(max_iterations as u64))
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
                // Keep the best point seen; report the failure.
                status = Status::Failed;
                note = Some(e.to_string());
                break;
            }
        }
        let p = problem.best.get().power_w;
        if p - previous <= rel_tol * p.abs() {
            break;
        }
        previous = p;
    }
    LocalResult {
        best: problem.best.get(),
        status,
        note,
        evaluations: problem.evaluations.get(),
    }
}
