//! A small second-order cone program assembled for clarabel.
//!
//! clarabel solves: minimise 1/2 z'Pz + q'z subject to Az + s = b, s in a
//! product of cones, with P given as its UPPER triangle. Every amplitude
//! limit here is a complex bound |a.z + a0| <= c on a complex affine
//! function of the real variables z: one `SecondOrderConeT(3)` block with
//! slack (c, Re, Im). A bound by a constant is scaled by 1/c (so every block
//! is O(1)); the sensitivity of the optimum to c is then z_0 / c in the
//! caller's objective units (clarabel's dual of b is -z).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::{Deserialize, Serialize};

/// How a conic solve ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// Solved to full accuracy.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// The limits cannot all be met: no feasible force or motion.
    Infeasible,
    /// The objective is unbounded (a DOF with excitation but no damping
    /// and no limit).
    Unbounded,
    /// The drag fixed point around the SOCP did not converge; the result is
    /// the last iterate.
    DragNotConverged,
    /// The solver stopped for another reason (iteration cap, numerical
    /// trouble); the clarabel status is given.
    Failed(String),
}

impl SolveStatus {
    /// Solved or almost solved: the numbers are an optimum.
    pub fn is_optimal(&self) -> bool {
        matches!(self, SolveStatus::Solved | SolveStatus::AlmostSolved)
    }

    pub(crate) fn from_clarabel(status: SolverStatus) -> Self {
        match status {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                SolveStatus::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                SolveStatus::Unbounded
            }
            other => SolveStatus::Failed(format!("{other:?}")),
        }
    }
}

/// The right-hand side of a cone bound.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Bound {
    /// A constant c > 0.
    Const(f64),
    /// A variable z\[i\] (epigraph).
    Var(usize),
}

/// |(re.z + re0) + j (im.z + im0)| <= bound.
#[derive(Debug, Clone)]
pub(crate) struct ComplexCone {
    pub re: Vec<f64>,
    pub re0: f64,
    pub im: Vec<f64>,
    pub im0: f64,
    pub bound: Bound,
}

/// z\[t\] >= z\[r\]^3 with z\[r\] >= 0 (power cone (t, 1, r), alpha = 1/3).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CubeCone {
    pub t: usize,
    pub r: usize,
}

/// The program. Variables are real; P is dense (small problems).
#[derive(Debug, Clone)]
pub(crate) struct Socp {
    pub n: usize,
    /// Full symmetric P (only its upper triangle is passed on).
    pub p: Vec<Vec<f64>>,
    pub q: Vec<f64>,
    pub cones: Vec<ComplexCone>,
    pub cubes: Vec<CubeCone>,
}

/// The solver's answer.
#[derive(Debug, Clone)]
pub(crate) struct SocpSolution {
    pub status: SolveStatus,
    pub z: Vec<f64>,
    /// Per complex cone with a constant bound c: d(objective*)/dc = -z_0/c
    /// (>= 0 dual z_0, so tightening a bound raises the minimum).
    /// Reported as the positive sensitivity z_0 / c.
    pub sensitivity: Vec<f64>,
    pub iterations: u32,
}

impl Socp {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            p: vec![vec![0.0; n]; n],
            q: vec![0.0; n],
            cones: Vec::new(),
            cubes: Vec::new(),
        }
    }

    /// Solves with clarabel (quiet, default tolerances 1e-8).
    pub fn solve(&self) -> SocpSolution {
        let n = self.n;
        let mut upper = vec![vec![0.0; n]; n];
        for (i, row) in upper.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate().skip(i) {
                *v = self.p[i][j];
            }
        }
        let p = CscMatrix::from(&upper);
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut b = Vec::new();
        let mut cones = Vec::new();
        let mut scales = Vec::new();
        for c in &self.cones {
            let (r0, s, b0) = match c.bound {
                Bound::Const(v) => (vec![0.0; n], 1.0 / v, 1.0),
                Bound::Var(i) => {
                    let mut r = vec![0.0; n];
                    r[i] = -1.0;
                    (r, 1.0, 0.0)
                }
            };
            rows.push(r0);
            b.push(b0);
            rows.push(c.re.iter().map(|x| -x * s).collect());
            b.push(c.re0 * s);
            rows.push(c.im.iter().map(|x| -x * s).collect());
            b.push(c.im0 * s);
            cones.push(SupportedConeT::SecondOrderConeT(3));
            scales.push(s);
        }
        for c in &self.cubes {
            let mut rt = vec![0.0; n];
            rt[c.t] = -1.0;
            let mut rr = vec![0.0; n];
            rr[c.r] = -1.0;
            rows.push(rt);
            b.push(0.0);
            rows.push(vec![0.0; n]);
            b.push(1.0);
            rows.push(rr);
            b.push(0.0);
            cones.push(SupportedConeT::PowerConeT(1.0 / 3.0));
        }
        let a = if rows.is_empty() {
            CscMatrix::zeros((0, n))
        } else {
            CscMatrix::from(&rows)
        };
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let failed = |why: String| SocpSolution {
            status: SolveStatus::Failed(why),
            z: vec![0.0; n],
            sensitivity: vec![0.0; self.cones.len()],
            iterations: 0,
        };
        let mut solver = match DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return failed(format!("setup: {e}")),
        };
        solver.solve();
        let sol = &solver.solution;
        let status = SolveStatus::from_clarabel(sol.status);
        let z: Vec<f64> = sol.x.clone();
        if !status.is_optimal() || z.iter().any(|v| !v.is_finite()) {
            let mut out = failed(String::new());
            out.status = if status.is_optimal() {
                SolveStatus::Failed("non-finite solution".into())
            } else {
                status
            };
            out.iterations = sol.iterations;
            return out;
        }
        let sensitivity = self
            .cones
            .iter()
            .enumerate()
            .map(|(k, c)| match c.bound {
                Bound::Const(_) => sol.z[3 * k] * scales[k],
                Bound::Var(_) => 0.0,
            })
            .collect();
        SocpSolution {
            status,
            z,
            sensitivity,
            iterations: sol.iterations,
        }
    }
}
