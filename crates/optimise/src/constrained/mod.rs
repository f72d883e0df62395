//! Constrained sub-problems (SPEC section 9): amplitude-, stroke- and
//! force-limited power absorption as second-order cone programs (clarabel).
//!
//! Per frequency three numbers bracket what the limits allow:
//!
//! 1. [`passive`]: the best passive spring-damper (K_pto >= 0, B_pto >= 0,
//!    L in a box) that meets the limits (global over L: the exact best
//!    passive design of the linear plant at each scanned length, then argmin
//!    Nelder-Mead with a penalty from the best local maxima over L);
//! 2. [`reactive`]: the best tether force f, reactive control allowed (an
//!    SOCP in Re f, Im f at fixed L, drag dampers iterated to a fixed point
//!    around it, L scanned and refined when free);
//! 3. [`any_force`]: the best motion for an ideal actuator in all three DOF
//!    under the amplitude limits (an SOCP in the velocity vector, drag exact).
//!
//! passive <= reactive <= any-force, checked in the tests. Drag off, the
//! reactive SOCP is the exact optimum at each L and the any-force SOCP the
//! exact bound. Drag on, the any-force bound stays rigorous (drag enters as
//! the convex loss 1/2 c_lin (1/2 rho C_D S) |u_i|^3 that every drag fixed
//! point realises), but the reactive SOCP at its own drag fixed point prices
//! drag at the linearised damper rather than its marginal cost and can fall
//! below the passive optimum; the reported reactive value is then the best of
//! it and a Nelder-Mead refinement over signed K_pto (see
//! [`ConstrainedReport::reactive_refined`]). Non-convergence and
//! infeasibility are statuses ([`SolveStatus`]); `Err` is for invalid input.

pub mod any_force;
mod error;
pub mod limits;
pub mod passive;
pub mod reactive;
mod report;
mod settings;
mod socp;

#[cfg(test)]
mod tests;

pub use any_force::{any_force_optimum, AnyForceOptimum};
pub use error::ConstrainedError;
pub use limits::{LimitName, LimitValue, Limits};
pub use passive::PassiveOptimum;
pub use reactive::{reactive_optimum, ReactiveOptimum};
pub use report::{
    bound_ladder, constrained_frequency, constrained_sweep, BoundLadder, ConstrainedReport,
};
pub use settings::ConstrainedSettings;
pub use socp::SolveStatus;

pub use crate::tether::Tether;
