//! The search core shared by the passive ([`crate::passive`]), sea-state
//! ([`crate::sea_state`]) and constrained passive
//! ([`crate::constrained::passive`]) optimisers, written once and generic
//! over a one-method [`Objective`] (the mean absorbed power of a design):
//!
//! - [`transform`]: the design variables as the solvers see them, the
//!   smooth transforms K = s_K x^2, B = s_B e^y,
//!   L = L_min + (L_max - L_min) sin^2 z (SPEC 8.2) and the folded maps of
//!   the constrained design (SPEC 9.5);
//! - [`objective`]: every evaluation counted and the best one kept
//!   ([`Tracked`]); the cost -P / P_ref a local solver minimises
//!   ([`Local`]);
//! - [`scan`]: the coarse scan over L and the scan points refinements start
//!   from (local maxima first);
//! - [`newton`]: local refinement of smooth objectives by a damped Newton
//!   method on finite differences (the default);
//! - [`nelder_mead`], [`lbfgs`]: local refinement with argmin, restarts;
//! - [`snap`]: optimum snapped onto the bounds the transforms only approach;
//! - [`status`]: argmin's termination as a [`Status`] (non-convergence is
//!   data, never an error).
//!
//! Each optimiser keeps only what is its own: its objective, its seeds, its
//! settings and its final evaluation.

pub(crate) mod lbfgs;
pub(crate) mod nelder_mead;
pub(crate) mod newton;
pub(crate) mod objective;
pub(crate) mod scan;
pub(crate) mod snap;
pub(crate) mod status;
pub(crate) mod transform;

pub(crate) use objective::{Local, Objective, Tracked};
pub(crate) use snap::Outcome;
pub use status::Status;
pub(crate) use transform::{Layout, Steps};

use spamd_model::PtoSettings;

/// The design (K, B, L).
pub(crate) fn design(k_n_m: f64, b_n_s_m: f64, l_m: f64) -> PtoSettings {
    PtoSettings {
        stiffness_n_m: k_n_m,
        damping_n_s_m: b_n_s_m,
        tether_length_m: l_m,
    }
}
