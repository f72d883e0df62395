//! Local refinement by argmin's L-BFGS with the More-Thuente line search,
//! gradients by central finite differences on the (smooth) transformed
//! variables. A non-finite gradient component is set to zero; further runs
//! from the result (fresh curvature memory) polish it while they improve
//! the best power by more than the tolerance.

use argmin::core::{CostFunction, Error, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use super::nelder_mead::Refined;
use super::objective::{Local, Objective};
use super::status::{status_of, Status};

/// Central-difference step in the transformed variables.
const FD_STEP: f64 = 1e-6;
/// L-BFGS memory.
const MEMORY: usize = 7;
/// Most runs.
const RUNS: usize = 3;

/// The cost with its finite-difference gradient.
struct Smooth<'l, 't, O>(&'l Local<'t, O>);

impl<O: Objective> CostFunction for Smooth<'_, '_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(self.0.cost_at(x))
    }
}

impl<O: Objective> Gradient for Smooth<'_, '_, O> {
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

/// L-BFGS from `x0`, each run capped at `max_iterations`.
pub(crate) fn refine<O: Objective>(
    local: &Local<'_, O>,
    x0: Vec<f64>,
    rel_tol: f64,
    max_iterations: usize,
) -> Refined {
    let mut x = x0;
    let mut cost = f64::INFINITY;
    let mut status = Status::Converged;
    let mut note = None;
    let mut previous = f64::NEG_INFINITY;
    for _ in 0..RUNS {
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
        let run = Executor::new(Smooth(local), solver)
            .configure(|s| s.param(x.clone()).max_iters(max_iterations as u64))
            .run();
        match run {
            Ok(res) => {
                (status, note) = status_of(res.state().get_termination_status());
                cost = cost.min(res.state().get_best_cost());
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
        let p = local.tracked().best().power_w;
        if p - previous <= rel_tol * p.abs() {
            break;
        }
        previous = p;
    }
    Refined {
        x,
        cost,
        status,
        note,
    }
}
