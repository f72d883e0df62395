//! Operating regimes (SPEC section 7) and the boundaries between them.

use serde::{Deserialize, Serialize};

use super::Optimum;

/// The paper's operating regimes of an optimised design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Regime {
    /// Modes 1 and 2 both resonate: |omega_n / omega - 1| <= tol for both.
    I,
    /// Neither III nor I.
    II,
    /// The optimal tether length sits on its lower bound.
    III,
}

impl Regime {
    /// The paper's numeral: "I", "II" or "III".
    pub fn numeral(self) -> &'static str {
        match self {
            Regime::I => "I",
            Regime::II => "II",
            Regime::III => "III",
        }
    }
}

/// Classifies `optimum` at wave frequency `omega_rad_s`: III when
/// [`Optimum::at_lower_tether_bound`]; otherwise I when both Mode 1 and
/// Mode 2 have |omega_n / omega - 1| <= `tol` (paper: 0.1); otherwise II.
pub fn classify_regime(optimum: &Optimum, omega_rad_s: f64, tol: f64) -> Regime {
    if optimum.at_lower_tether_bound {
        return Regime::III;
    }
    let f = optimum.evaluation.modal.natural_frequencies_rad_s;
    let near = |wn: f64| (wn / omega_rad_s - 1.0).abs() <= tol;
    if near(f[0]) && near(f[1]) {
        Regime::I
    } else {
        Regime::II
    }
}

/// A change of regime between two neighbouring frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegimeBoundary {
    /// Midpoint between the two frequencies, rad/s.
    pub omega_rad_s: f64,
    /// Half the spacing of the two frequencies, rad/s: the boundary lies
    /// somewhere in `omega_rad_s` +- this (the sampling resolves no better).
    pub half_spacing_rad_s: f64,
    /// Regime at the lower frequency.
    pub from: Regime,
    /// Regime at the higher frequency.
    pub to: Regime,
}

/// Boundaries between runs of equal regime in `(omega, regime)` pairs
/// (in the order given; sort by omega first for a sweep).
pub fn regime_boundaries(points: &[(f64, Regime)]) -> Vec<RegimeBoundary> {
    points
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| RegimeBoundary {
            omega_rad_s: 0.5 * (w[0].0 + w[1].0),
            half_spacing_rad_s: 0.5 * (w[1].0 - w[0].0).abs(),
            from: w[0].1,
            to: w[1].1,
        })
        .collect()
}
