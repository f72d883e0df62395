#![warn(missing_docs)]
//! # spamd-optimise
//!
//! Optimal PTO settings for the SPAMD (SPEC sections 7-10):
//! - [`passive`]: maximise absorbed power over PTO stiffness K >= 0, damping
//!   B >= 0 and tether length L in a box, per frequency (argmin: Nelder-Mead
//!   and L-BFGS), globally over L; tether and frequency sweeps; regimes.
//! - [`sea_state`]: one (K, B, L) for an irregular sea state; the
//!   per-frequency-optimal reference.
//! - [`constrained`]: amplitude- and stroke-limited sub-problems as
//!   second-order cone programs (clarabel), and the best passive design
//!   under the limits.
//! - [`admissible`]: the headline answer at one frequency, the best passive
//!   design that meets the limits (the unconstrained optimum when it does).
//!
//! Every optimiser takes its tether length as a [`Tether`] (fixed, or a
//! range in metres). The passive, sea-state and constrained passive
//! searches share one search core (a private module): the bound
//! transforms, the scan over L, local refinement with restarts (argmin),
//! snapping onto bounds and the status mapping, each optimiser supplying
//! only its objective, seeds and settings.
//!
//! Non-convergence is a status in the result, never an `Err`; `Err` is for
//! invalid input.

pub mod admissible;
pub mod constrained;
pub mod design;
mod error;
pub mod passive;
pub mod sea_state;
mod search;
mod tether;

pub use error::OptimiseError;
pub use tether::Tether;
