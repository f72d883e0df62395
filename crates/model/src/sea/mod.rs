//! Irregular seas: one-sided wave spectra, their discretisation into
//! regular-wave components, and the mean absorbed power and motion
//! statistics of a design in a sea state with stochastically linearised drag.
//!
//! ## Conventions
//!
//! - Spectra are one-sided in angular frequency: S(omega) in m^2 s/rad with
//!   m0 = int_0^inf S d omega = Hs^2 / 16 (Hs = 4 sqrt(m0)).
//! - Component i of a discretised sea is the regular wave
//!   eta_i = Re{a_i e^{j(omega_i t - k_i x)}} with a_i = sqrt(2 S(omega_i) d omega_i)
//!   (random phases do not enter mean values), time factor exp(+j omega t) as
//!   in the rest of the crate.
//! - Statistics are means over the stationary sea: variances
//!   sigma^2 = sum_i 1/2 |X_i|^2; "significant" values are 4 sigma.
//! - Drag: one equivalent damper per translational DOF for the whole
//!   spectrum, b = sqrt(8/pi) 1/2 rho C_D S sigma_v ([`response`]).
//!
//! See [`spectrum`] for the spectral formulas, the Te/Tp ratios and the
//! discretisation rules, [`quadrature`] for converged spectral integrals
//! with an error estimate (independent of a user's frequency list), and
//! [`annual`] for the annual energy of a power matrix at a site (scatter
//! diagram, rated power, capacity factor).

pub mod annual;
mod extremes;
pub mod quadrature;
pub mod response;
pub mod spectrum;

pub use annual::{annual_energy, AnnualEnergy, ScatterDiagram, HOURS_PER_YEAR};
pub use extremes::{sea_limit_checks, ComponentVelocity};
pub use quadrature::{
    converged_sea_response, gauss_legendre, grid_error, grid_for, resonances_rad_s, ConvergedSea,
    GridCheck, QuadratureGrid, QuadratureStatus, QuantityErrors, SpectralQuadrature,
};
pub use response::{
    solve_sea_response, SeaDragModel, SeaDragSettings, SeaResponse, SeaSolution, SeaSystem,
    STOCHASTIC_DRAG_FACTOR,
};
pub use spectrum::{
    discretise, DiscreteSea, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind,
    SeaComponent, Spectrum, SpectrumShape, TableSpectrum, PM_TE_OVER_TP,
};

#[cfg(test)]
mod quadrature_tests;
#[cfg(test)]
mod tests;
