//! Local refinement by a damped Newton method on the transformed variables
//! (at most three: K, B, L), for smooth objectives.
//!
//! Why by hand: the cost is smooth (the drag fixed point is solved to
//! ~1e-14), so Newton's method converges quadratically from the seeds the
//! optimisers give (the closed-form match), in a handful of iterations of
//! ten evaluations each, where Nelder-Mead needs hundreds of evaluations.
//! argmin's Newton solver has no globalisation and its trust-region
//! sub-problem solvers need a positive-definite Hessian, which the cost does
//! not have away from a maximum; the modified step on a 3x3 eigen-
//! decomposition is a few lines on nalgebra.
//!
//! Each iteration: the gradient by central differences and the Hessian by
//! second differences (2n + n(n-1)/2 evaluations), the
//! modified Newton step (negative curvatures taken by their magnitude, see
//! [`newton_step`]), then step halving (at most
//! [`MAX_HALVINGS`] times) until the cost decreases. Converged when the
//! predicted and the achieved decrease are both below the relative
//! tolerance. The transforms make the bounds (K = 0, L on a bound)
//! stationary points of the transformed cost, so an optimum on a bound is
//! found like an interior one.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::nelder_mead::Refined;
use super::objective::{Local, Objective};
use super::status::Status;

/// Finite-difference step in the transformed variables (their scale is 1:
/// x = sqrt(K / s_K), y = ln(B / s_B), z the length angle).
const FD_STEP: f64 = 1e-4;
/// Most step halvings in one iteration before the refinement stops.
const MAX_HALVINGS: usize = 30;
/// Smallest curvature used, relative to the largest: the cost is stiff in
/// K near a resonance (curvatures 1e4 apart are usual), so only a floor far
/// below that keeps the soft directions at full Newton speed.
const CURVATURE_FLOOR: f64 = 1e-10;
/// Longest step in the transformed variables.
const MAX_STEP: f64 = 1.0;

/// Newton's method from `x0` on `local`, at most `max_iterations`
/// iterations, converged at a relative decrease of the cost below `rel_tol`.
pub(crate) fn refine<O: Objective>(
    local: &Local<'_, O>,
    x0: Vec<f64>,
    rel_tol: f64,
    max_iterations: usize,
) -> Refined {
    let n = x0.len();
    let mut x = DVector::from_vec(x0);
    let mut f = local.cost_at(x.as_slice());
    if n == 0 {
        return done(x, f, Status::Converged, None);
    }
    for _ in 0..max_iterations {
        let (g, h) = derivatives(local, &x, f);
        let Some(d) = newton_step(&g, &h) else {
            return done(
                x,
                f,
                Status::Failed,
                Some("non-finite derivatives in the Newton refinement".into()),
            );
        };
        let predicted = -(g.dot(&d) + 0.5 * d.dot(&(&h * &d)));
        let mut step = d;
        let mut accepted = None;
        for _ in 0..=MAX_HALVINGS {
            let trial = &x + &step;
            let ft = local.cost_at(trial.as_slice());
            if ft < f {
                accepted = Some((trial, ft));
                break;
            }
            step *= 0.5;
        }
        let tol = rel_tol * f.abs().max(1e-300);
        match accepted {
            Some((xt, ft)) => {
                let achieved = f - ft;
                x = xt;
                f = ft;
                if achieved <= tol && predicted <= tol {
                    return done(x, f, Status::Converged, None);
                }
            }
            // No decrease along the Newton direction: x is stationary to
            // the resolution of the cost.
            None => {
                let status = if predicted <= 1e3 * tol {
                    Status::Converged
                } else {
                    Status::Failed
                };
                let note = (status == Status::Failed)
                    .then(|| "no decrease along the Newton direction".to_string());
                return done(x, f, status, note);
            }
        }
    }
    done(x, f, Status::MaxIterations, None)
}

fn done(x: DVector<f64>, cost: f64, status: Status, note: Option<String>) -> Refined {
    Refined {
        x: x.as_slice().to_vec(),
        cost,
        status,
        note,
    }
}

/// Central-difference gradient and second-difference Hessian at `x`, whose
/// cost is `f`.
fn derivatives<O: Objective>(
    local: &Local<'_, O>,
    x: &DVector<f64>,
    f: f64,
) -> (DVector<f64>, DMatrix<f64>) {
    let n = x.len();
    let h = FD_STEP;
    let mut g = DVector::zeros(n);
    let mut hess = DMatrix::zeros(n, n);
    let mut plus = vec![0.0; n];
    let mut y = x.clone();
    for i in 0..n {
        y[i] = x[i] + h;
        let fp = local.cost_at(y.as_slice());
        y[i] = x[i] - h;
        let fm = local.cost_at(y.as_slice());
        y[i] = x[i];
        g[i] = (fp - fm) / (2.0 * h);
        hess[(i, i)] = (fp - 2.0 * f + fm) / (h * h);
        plus[i] = fp;
    }
    for i in 0..n {
        for j in (i + 1)..n {
            y[i] = x[i] + h;
            y[j] = x[j] + h;
            let fij = local.cost_at(y.as_slice());
            y[i] = x[i];
            y[j] = x[j];
            let v = (fij - plus[i] - plus[j] + f) / (h * h);
            hess[(i, j)] = v;
            hess[(j, i)] = v;
        }
    }
    (g, hess)
}

/// The modified Newton step d = -V diag(1 / |mu_i|) V^T g on the
/// eigen-decomposition H = V diag(mu) V^T: directions of negative curvature
/// are followed downhill (|mu| instead of mu), near-zero curvatures are
/// floored at [`CURVATURE_FLOOR`] times the largest |mu|, and the step is
/// clipped to [`MAX_STEP`]. `None` if the derivatives are not finite.
fn newton_step(g: &DVector<f64>, h: &DMatrix<f64>) -> Option<DVector<f64>> {
    if g.iter().chain(h.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let eig = SymmetricEigen::new(h.clone());
    let floor = CURVATURE_FLOOR * eig.eigenvalues.amax().max(1e-300);
    let vt_g = eig.eigenvectors.transpose() * g;
    let scaled = DVector::from_iterator(
        vt_g.len(),
        vt_g.iter()
            .zip(eig.eigenvalues.iter())
            .map(|(c, mu)| -c / mu.abs().max(floor)),
    );
    let mut d = &eig.eigenvectors * scaled;
    let norm = d.norm();
    if norm > MAX_STEP {
        d *= MAX_STEP / norm;
    }
    Some(d)
}

#[cfg(test)]
mod tests {
    use spamd_model::PtoSettings;

    use super::*;
    use crate::search::{Layout, Objective, Tracked};
    use crate::tether::Tether;

    /// A smooth concave power with its maximum at K = 2e5, B = 3e5, L = 20.
    struct Bowl;

    impl Objective for Bowl {
        fn power_w(&self, p: &PtoSettings) -> f64 {
            let k = p.stiffness_n_m / 2e5 - 1.0;
            let b = (p.damping_n_s_m / 3e5).ln();
            let l = (p.tether_length_m - 20.0) / 10.0;
            1e4 * (1.0 - k * k - 2.0 * b * b - 0.5 * l * l - 0.3 * k * l)
        }
    }

    #[test]
    fn analytic_newton_finds_the_maximum_of_a_smooth_bowl() {
        let tracked = Tracked::new(Bowl);
        let tether = Tether::Range {
            min_m: 5.0,
            max_m: 40.0,
        };
        let layout = Layout::smooth(None, 1e5, None, 1e5, tether);
        let local = Local::new(&tracked, layout, 1e4);
        let start = PtoSettings {
            stiffness_n_m: 1e5,
            damping_n_s_m: 1e5,
            tether_length_m: 30.0,
        };
        let r = refine(&local, layout.encode(&start), 1e-12, 100);
        assert_eq!(r.status, Status::Converged);
        let best = layout.decode(&r.x);
        assert!((best.stiffness_n_m / 2e5 - 1.0).abs() < 1e-5, "{best:?}");
        assert!((best.damping_n_s_m / 3e5 - 1.0).abs() < 1e-5, "{best:?}");
        assert!((best.tether_length_m - 20.0).abs() < 1e-4, "{best:?}");
        assert!(tracked.evaluations() < 200, "{}", tracked.evaluations());
    }

    /// A power that rises toward K < 0: the optimum is K = 0 (x = 0 in the
    /// square transform), reached from K > 0.
    struct Edge;

    impl Objective for Edge {
        fn power_w(&self, p: &PtoSettings) -> f64 {
            let b = (p.damping_n_s_m / 3e5).ln();
            1e4 * (1.0 - p.stiffness_n_m / 1e6 - b * b)
        }
    }

    #[test]
    fn analytic_newton_reaches_a_bound_of_the_square_transform() {
        let tracked = Tracked::new(Edge);
        let tether = Tether::Fixed { length_m: 10.0 };
        let layout = Layout::smooth(None, 1e5, None, 1e5, tether);
        let local = Local::new(&tracked, layout, 1e4);
        let start = PtoSettings {
            stiffness_n_m: 3e5,
            damping_n_s_m: 1e5,
            tether_length_m: 10.0,
        };
        let r = refine(&local, layout.encode(&start), 1e-12, 100);
        let best = layout.decode(&r.x);
        assert!(best.stiffness_n_m < 1e-3, "{best:?}");
        assert!((best.damping_n_s_m / 3e5 - 1.0).abs() < 1e-5, "{best:?}");
    }
}
