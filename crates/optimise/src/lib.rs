//! # spamd-optimise
//!
//! Optimal PTO settings for the SPAMD (SPEC sections 7-9):
//! - [`passive`]: maximise absorbed power over PTO stiffness K >= 0, damping
//!   B >= 0 and tether length L in a box, per frequency (argmin: Nelder-Mead
//!   and L-BFGS), globally over L; tether and frequency sweeps; regimes.
//! - [`constrained`]: amplitude- and stroke-limited sub-problems as
//!   second-order cone programs (clarabel).
//!
//! Non-convergence is a status in the result, never an `Err`; `Err` is for
//! invalid input.

pub mod constrained;
mod error;
pub mod passive;
pub mod sea_state;
mod search;
mod tether;

pub use error::OptimiseError;
pub use tether::Tether;
