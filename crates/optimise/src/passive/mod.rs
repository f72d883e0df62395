//! Passive PTO optimisation (SPEC section 8): maximise the mean absorbed
//! power over the PTO stiffness K >= 0, damping B >= 0 and the nominal tether
//! length L in [L_min, L_max], per wave frequency and globally over L; tether
//! and frequency sweeps; operating regimes (SPEC section 7).
//!
//! ## Conventions
//!
//! - SI units; names carry them (`_n_m`, `_n_s_m`, `_m`, `_w`, `_rad_s`).
//! - The objective is the mean power P = 1/2 B |dL_dot|^2 of the model crate
//!   with its drag linearisation (the [`WaveCase`] chooses it). Inside the
//!   search the drag fixed point is solved by Newton's method to ~1e-13
//!   relative so the objective is smooth enough for finite differences; the
//!   reported [`Optimum::evaluation`] is recomputed by
//!   [`spamd_model::evaluate`] (the model's own fixed point).
//! - Bounds are handled by smooth transforms that reach them:
//!   K = s_K x^2, B = s_B e^y, L = L_min + (L_max - L_min) sin^2 z.
//!   An optimum on a bound (K = 0, L = L_min) is a stationary point in the
//!   transformed variable; final results within a tiny distance of a bound
//!   are snapped onto it and re-checked.
//! - Global over L: a coarse scan of L (seeded by the closed-form impedance
//!   match at each length, see [`closed_form`]) followed by local refinement
//!   from the scan's local maxima by a damped Newton method (default), or
//!   Nelder-Mead or L-BFGS (argmin).
//! - The transforms, the scan, the refinements with their restarts, the
//!   snapping and the status are the crate's search core, shared with the
//!   sea-state and constrained passive optimisers; this module gives it the
//!   objective ([`objective::PowerModel`]), the seeds and the settings.
//! - Non-convergence is data ([`Status`]); `Err` is for invalid input only.
//! - Pure and single-threaded: callers parallelise over cases.

pub mod closed_form;
mod global;
pub mod objective;
mod problem;
mod regime;
mod sweep;

#[cfg(test)]
mod tests;

pub use crate::error::OptimiseError;
pub use crate::search::Status;
pub use crate::tether::Tether;
pub use global::optimise_frequency;
pub use problem::{Method, Problem, Settings, Variable};
pub use regime::{classify_regime, regime_boundaries, Regime, RegimeBoundary};
pub use sweep::{
    frequency_sweep, paired_sweep, tether_sweep, FrequencySweep, PairedPoint, SweepPoint,
};

use serde::Serialize;
use spamd_model::{Evaluation, PtoSettings};

// Re-exported for the signatures' convenience.
pub use spamd_model::{HydroCoefficients, WaveCase};

/// The best design found at one frequency.
#[derive(Debug, Clone, Serialize)]
pub struct Optimum {
    /// Optimal PTO stiffness, damping and tether length.
    pub pto: PtoSettings,
    /// Mean absorbed power at the optimum, W (from [`Optimum::evaluation`]).
    pub power_w: f64,
    /// Relative capture width at the optimum (from [`Optimum::evaluation`]).
    pub rcw: f64,
    /// Objective evaluations used (each a full drag fixed point).
    pub evaluations: usize,
    /// How the local refinement ended.
    pub status: Status,
    /// Full evaluation at the optimum (power split, velocities, modes, psi,
    /// flux, limits).
    pub evaluation: Evaluation,
    /// True when L sits on its lower bound (within 1e-6 of the range); false
    /// for a fixed tether.
    pub at_lower_tether_bound: bool,
    /// True when L sits on its upper bound (within 1e-6 of the range).
    pub at_upper_tether_bound: bool,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
}
