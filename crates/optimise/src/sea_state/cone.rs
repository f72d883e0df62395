//! A small cone program over clarabel for the spectral bounds: second-order
//! cones of any dimension (one cone holds the stacked components of every
//! frequency), power cones t >= r^3, and a diagonal quadratic objective.
//!
//! The constrained module's `Socp` builder (3-row complex cones) is private
//! to `constrained`; this one adds the multi-row cone the sea-state limits
//! need (sigma_q = ||(1/sqrt 2) q_i||_i is one cone over all components).
//!
//! clarabel solves: minimise 1/2 z'Pz + q'z subject to Az + s = b, s in a
//! product of cones. Each cone row here is an affine expression e(z) =
//! a.z + a0 that must equal the slack s, i.e. A = -a, b = a0.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use nalgebra::{DMatrix, DVector};

use crate::constrained::SolveStatus;

/// Interior-point tolerances: tighter than clarabel's 1e-8 defaults, so that
/// the fixed points iterated around the cone programs (drag dampers,
/// statistic factors) are not limited by the solver's accuracy.
const TOL: f64 = 1e-10;

/// The reduced tolerances behind `AlmostSolved`: clarabel's full defaults
/// (its own reduced ones are 5e-5 / 1e-4), so an almost-solved program is
/// still solved to the accuracy of a default clarabel solve.
const REDUCED_TOL: f64 = 1e-8;

/// An affine expression a.z + a0 over the real variables z.
#[derive(Debug, Clone, Default)]
pub(crate) struct Expr {
    /// (variable index, coefficient) pairs.
    pub terms: Vec<(usize, f64)>,
    /// The constant a0.
    pub constant: f64,
}

impl Expr {
    /// The constant c.
    pub fn constant(c: f64) -> Self {
        Self {
            terms: Vec::new(),
            constant: c,
        }
    }

    /// The variable z\[i\].
    pub fn var(i: usize) -> Self {
        Self {
            terms: vec![(i, 1.0)],
            constant: 0.0,
        }
    }
}

/// The program: n real variables, diagonal P.
#[derive(Debug, Clone)]
pub(crate) struct ConeProgram {
    pub n: usize,
    /// Diagonal of P.
    pub p_diag: Vec<f64>,
    pub q: Vec<f64>,
    rows: Vec<Expr>,
    cones: Vec<SupportedConeT<f64>>,
    /// (row index of the first row (the bound), dimension) of each
    /// second-order cone.
    soc_heads: Vec<(usize, usize)>,
}

/// The solver's answer.
#[derive(Debug, Clone)]
pub(crate) struct ConeSolution {
    pub status: SolveStatus,
    /// The variables (zeros when not optimal).
    pub z: Vec<f64>,
    /// Per second-order cone (in the order added): the dual of its bound
    /// row, i.e. d(objective*)/d(bound constant) = -dual; reported as the
    /// non-negative dual y_0 (for a constant bound c scaled to 1, the
    /// sensitivity of the minimum to c is -y_0 / c).
    pub head_dual: Vec<f64>,
}

impl ConeProgram {
    /// n variables, zero objective, no cones.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            p_diag: vec![0.0; n],
            q: vec![0.0; n],
            rows: Vec::new(),
            cones: Vec::new(),
            soc_heads: Vec::new(),
        }
    }

    /// ||(e_1, .., e_m)|| <= e_0 for `exprs` = (e_0, e_1, .., e_m); returns
    /// the cone's index among the second-order cones.
    pub fn soc(&mut self, exprs: Vec<Expr>) -> usize {
        self.soc_heads.push((self.rows.len(), exprs.len()));
        self.cones
            .push(SupportedConeT::SecondOrderConeT(exprs.len()));
        self.rows.extend(exprs);
        self.soc_heads.len() - 1
    }

    /// z\[t\] >= z\[r\]^3 with z\[r\] >= 0 (power cone (t, 1, r), alpha 1/3).
    pub fn cube(&mut self, t: usize, r: usize) {
        self.rows.push(Expr::var(t));
        self.rows.push(Expr::constant(1.0));
        self.rows.push(Expr::var(r));
        self.cones.push(SupportedConeT::PowerConeT(1.0 / 3.0));
    }

    /// Solves with clarabel (quiet, tolerances [`TOL`]).
    pub fn solve(&self) -> ConeSolution {
        let n = self.n;
        let pi: Vec<usize> = (0..n).filter(|&i| self.p_diag[i] != 0.0).collect();
        let p = CscMatrix::new_from_triplets(
            n,
            n,
            pi.clone(),
            pi.clone(),
            pi.iter().map(|&i| self.p_diag[i]).collect(),
        );
        let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::with_capacity(self.rows.len());
        for (r, e) in self.rows.iter().enumerate() {
            for &(j, v) in &e.terms {
                if v != 0.0 {
                    ai.push(r);
                    aj.push(j);
                    av.push(-v);
                }
            }
            b.push(e.constant);
        }
        let a = CscMatrix::new_from_triplets(self.rows.len(), n, ai, aj, av);
        let tight = DefaultSettings {
            verbose: false,
            tol_gap_abs: TOL,
            tol_gap_rel: TOL,
            tol_feas: TOL,
            tol_ktratio: 1e-8,
            reduced_tol_gap_abs: REDUCED_TOL,
            reduced_tol_gap_rel: REDUCED_TOL,
            reduced_tol_feas: REDUCED_TOL,
            ..DefaultSettings::default()
        };
        let failed = |status: SolveStatus| ConeSolution {
            status,
            z: vec![0.0; n],
            head_dual: vec![0.0; self.soc_heads.len()],
        };
        let run = |settings: DefaultSettings<f64>| {
            let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &self.cones, settings)
                .map_err(|e| format!("setup: {e}"))?;
            solver.solve();
            Ok::<_, String>(solver.solution)
        };
        let sol = match run(tight) {
            Ok(s) => s,
            Err(e) => return failed(SolveStatus::Failed(e)),
        };
        // A program the tight tolerances cannot finish (stalled progress,
        // iteration cap) is solved again at clarabel's defaults.
        let sol = match SolveStatus::from_clarabel(sol.status) {
            SolveStatus::Failed(_) => {
                let quiet = DefaultSettings {
                    verbose: false,
                    ..DefaultSettings::default()
                };
                match run(quiet) {
                    Ok(s) => s,
                    Err(e) => return failed(SolveStatus::Failed(e)),
                }
            }
            _ => sol,
        };
        let status = SolveStatus::from_clarabel(sol.status);
        if !status.is_optimal() {
            return failed(status);
        }
        if sol.x.iter().any(|v| !v.is_finite()) {
            return failed(SolveStatus::Failed("non-finite solution".into()));
        }
        ConeSolution {
            status,
            z: sol.x.clone(),
            head_dual: self.soc_heads.iter().map(|&(r, _)| sol.z[r]).collect(),
        }
    }

    /// Newton polish of an optimal `sol` for a program of second-order
    /// cones with constant bounds only (no power cones): the cones that bind
    /// (||r|| >= (1 - 1e-4) c and a positive dual) are held as equalities
    /// 1/2 (||r||^2 - c^2) = 0 and the KKT system is solved by Newton from
    /// the interior-point point, to machine precision. The interior point
    /// fixes the solution along the weakly curved directions of the optimum
    /// only to about the square root of its tolerance (1e-5 here), which is
    /// too coarse for the fixed points iterated around the program. Returns
    /// `None` (keep `sol`) when the program has other cones, Newton does not
    /// converge, a multiplier turns negative, a cone is violated or the
    /// objective moves by more than 1e-7 (relative).
    pub fn polish(&self, sol: &ConeSolution) -> Option<ConeSolution> {
        if !sol.status.is_optimal() {
            return None;
        }
        let n = self.n;
        // Each cone: its bound c and its rows (dense coefficients, constant).
        if self.cones.len() != self.soc_heads.len() {
            return None;
        }
        let mut cones = Vec::with_capacity(self.soc_heads.len());
        for &(h, dim) in &self.soc_heads {
            let head = &self.rows[h];
            if !head.terms.is_empty() || head.constant <= 0.0 {
                return None;
            }
            let rows: Vec<(DVector<f64>, f64)> = self.rows[h + 1..h + dim]
                .iter()
                .map(|e| {
                    let mut a = DVector::zeros(n);
                    for &(j, v) in &e.terms {
                        a[j] += v;
                    }
                    (a, e.constant)
                })
                .collect();
            cones.push((head.constant, rows));
        }
        let residual = |z: &DVector<f64>, rows: &[(DVector<f64>, f64)]| -> DVector<f64> {
            DVector::from_iterator(rows.len(), rows.iter().map(|(a, b)| a.dot(z) + b))
        };
        let jac = |rows: &[(DVector<f64>, f64)]| -> DMatrix<f64> {
            DMatrix::from_fn(rows.len(), n, |i, j| rows[i].0[j])
        };
        let z0 = DVector::from_column_slice(&sol.z);
        let ymax = sol
            .head_dual
            .iter()
            .cloned()
            .fold(0.0, f64::max)
            .max(1e-300);
        let active: Vec<usize> = (0..cones.len())
            .filter(|&k| {
                let (c, rows) = &cones[k];
                residual(&z0, rows).norm() >= (1.0 - 1e-4) * c && sol.head_dual[k] > 1e-9 * ymax
            })
            .collect();
        let jacs: Vec<DMatrix<f64>> = active.iter().map(|&k| jac(&cones[k].1)).collect();
        let p = DMatrix::from_diagonal(&DVector::from_column_slice(&self.p_diag));
        let q = DVector::from_column_slice(&self.q);
        let m = active.len();
        let mut z = z0.clone();
        let mut mu: Vec<f64> = active
            .iter()
            .map(|&k| sol.head_dual[k] / cones[k].0)
            .collect();
        let mut converged = false;
        for _ in 0..30 {
            let mut h = p.clone();
            let mut g = &p * &z + &q;
            let mut kkt = DMatrix::zeros(n + m, n + m);
            let mut rhs = DVector::zeros(n + m);
            for (a, (&k, jm)) in active.iter().zip(&jacs).enumerate() {
                let (c, rows) = &cones[k];
                let r = residual(&z, rows);
                let grad = jm.transpose() * &r;
                h += jm.transpose() * jm * mu[a];
                g += &grad * mu[a];
                for j in 0..n {
                    kkt[(n + a, j)] = grad[j];
                    kkt[(j, n + a)] = grad[j];
                }
                rhs[n + a] = -0.5 * (r.norm_squared() - c * c);
            }
            kkt.view_mut((0, 0), (n, n)).copy_from(&h);
            rhs.rows_mut(0, n).copy_from(&(-&g));
            let step = kkt.lu().solve(&rhs)?;
            let dz = step.rows(0, n).into_owned();
            z += &dz;
            for (a, v) in mu.iter_mut().enumerate() {
                *v += step[n + a];
            }
            if dz.norm() <= 1e-13 * (1.0 + z.norm()) {
                converged = true;
                break;
            }
        }
        if !converged || z.iter().any(|v| !v.is_finite()) || mu.iter().any(|&v| v < 0.0) {
            return None;
        }
        let feasible = cones
            .iter()
            .all(|(c, rows)| residual(&z, rows).norm() <= c * (1.0 + 1e-12));
        let objective = |z: &DVector<f64>| 0.5 * z.dot(&(&p * z)) + q.dot(z);
        let (f0, f1) = (objective(&z0), objective(&z));
        if !feasible || (f1 - f0).abs() > 1e-7 * f0.abs().max(1.0) {
            return None;
        }
        let mut head_dual = vec![0.0; cones.len()];
        for (a, &k) in active.iter().enumerate() {
            head_dual[k] = mu[a] * cones[k].0;
        }
        Some(ConeSolution {
            status: sol.status.clone(),
            z: z.iter().copied().collect(),
            head_dual,
        })
    }
}
