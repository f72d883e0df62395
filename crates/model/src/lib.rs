#![warn(missing_docs)]
//! # spamd-model
//!
//! Hydrodynamics and frequency-domain dynamics of a single-tether submerged
//! spherical point absorber with asymmetric mass distribution (SPAMD), after
//! Meng et al. (2018).
//!
//! This crate is pure: data in, data out. It does no I/O, prints nothing and
//! spawns no threads; those belong to the study runner and the CLI.
//!
//! ## Conventions (SPEC section 1)
//!
//! - SI units everywhere; angles in radians (a `_deg` suffix marks degrees).
//! - Right-handed axes, z up, free surface at z = 0, sea bed at z = -h; waves
//!   travel toward +x. The body frame origin is the centre of the sphere.
//! - Degrees of freedom, in this order: surge x, heave z, pitch theta (a
//!   right-handed rotation about +y: positive pitch moves the +x side down).
//! - Time factor exp(+j omega t): a phasor `X` means `Re{X e^{j omega t}}`.
//!   The incident wave is `eta = Re{A e^{j(omega t - k x)}}`, its crest over
//!   the sphere centre at t = 0. Excitation is per unit wave amplitude (N/m).

pub mod buoy;
pub mod drag;
pub mod environment;
pub mod error;
pub mod evaluation;
pub mod hydro;
pub mod limits;
pub mod modal;
pub mod power;
pub mod response;
pub mod sea;
pub mod time_domain;

pub use buoy::{Buoy, BuoySpec, MassDistribution, MassProperties, OffsetPosition};
pub use drag::{DragModel, DragOutcome, DragSettings, DragStatus};
pub use environment::{Environment, WaterDepth};
pub use error::ModelError;
pub use evaluation::{evaluate, Evaluation, WaveCase};
pub use hydro::table::HydroTable;
pub use hydro::{HydroCoefficients, HydroSource, SphereGeometry};
pub use limits::{Admissibility, LimitName, LimitValue, Limits, SeaStatistic};
pub use modal::{ModalAnalysis, ModalResponse};
pub use power::{CaptureLimits, DepthFactor, PowerSplit, WaveEnergyFlux};
pub use response::{solve_response, PtoSettings, Response};

/// Complex number used for phasors throughout (exp(+j omega t) convention).
pub type Complex = num_complex::Complex64;
