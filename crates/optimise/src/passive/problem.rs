//! What to optimise ([`Problem`]) and how ([`Settings`]), with validation.

use serde::{Deserialize, Serialize};
use spamd_model::Buoy;

use crate::error::{invalid, OptimiseError};
use crate::search::Layout;
use crate::tether::Tether;

/// The local refinement method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Damped Newton on central and second finite differences of the
    /// transformed variables (quadratic convergence from the closed-form
    /// seed; tens of evaluations).
    #[default]
    Newton,
    /// argmin Nelder-Mead (derivative free), restarted until it stops improving.
    NelderMead,
    /// argmin L-BFGS with the More-Thuente line search and central finite
    /// differences on the transformed variables.
    Lbfgs,
}

/// A design variable that is searched or held fixed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Searched over [0, inf).
    #[default]
    Free,
    /// Held at this value (>= 0).
    Fixed(f64),
}

impl Variable {
    /// The value it is held at, `None` when searched.
    pub fn fixed(self) -> Option<f64> {
        match self {
            Variable::Fixed(x) => Some(x),
            Variable::Free => None,
        }
    }
}

/// What to optimise at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// PTO stiffness K_pto >= 0, N/m.
    pub stiffness: Variable,
    /// PTO damping B_pto >= 0, N s/m.
    pub damping: Variable,
    /// Nominal tether length L, metres.
    pub tether: Tether,
}

impl Problem {
    /// The paper's problem: K and B free, L in [r, 9 r], the upper bound
    /// clipped to the room under the buoy ([`Buoy::max_tether_length_m`]).
    pub fn paper(buoy: &Buoy) -> Problem {
        let r = buoy.radius_m();
        Problem {
            stiffness: Variable::Free,
            damping: Variable::Free,
            tether: Tether::Range {
                min_m: r,
                max_m: (9.0 * r).min(buoy.max_tether_length_m()),
            },
        }
    }

    /// The same problem with the tether length held at `tether_length_m`.
    pub fn with_fixed_tether(&self, tether_length_m: f64) -> Problem {
        Problem {
            tether: Tether::Fixed {
                length_m: tether_length_m,
            },
            ..*self
        }
    }

    /// The search variables of this problem (the smooth transforms) with
    /// the scales `k_scale`, `b_scale`, L free over `tether`.
    pub(crate) fn layout(&self, k_scale: f64, b_scale: f64, tether: Tether) -> Layout {
        Layout::smooth(
            self.stiffness.fixed(),
            k_scale,
            self.damping.fixed(),
            b_scale,
            tether,
        )
    }

    /// Checks the problem against `buoy`: fixed values finite and >= 0 (the
    /// tether > 0), bounds ordered, 0 < L_min and L_max within the room under
    /// the buoy.
    pub fn validate(&self, buoy: &Buoy) -> Result<(), OptimiseError> {
        for (field, var) in [("stiffness", self.stiffness), ("damping", self.damping)] {
            if let Variable::Fixed(v) = var {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(invalid(field, v, "a fixed value must be finite and >= 0"));
                }
            }
        }
        self.tether.validate(buoy)
    }
}

/// How to optimise. See the field docs for the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Local refinement method. Default Newton.
    pub method: Method,
    /// Number of uniformly spaced lengths in the coarse L scan (both bounds
    /// included; the P16 seed is added). Default 32.
    pub tether_scan_points: usize,
    /// How many of the best scan points (local maxima of the scan first)
    /// are refined locally. Default 3.
    pub refine_starts: usize,
    /// Relative tolerance on the power of a local refinement. Default 1e-9.
    pub rel_tol: f64,
    /// Iteration cap of one local refinement. Default 2000.
    pub max_iterations: usize,
    /// Tolerance of the Regime I test |omega_n / omega - 1| <= tol used by
    /// the sweeps. Default 0.1 (SPEC section 7).
    pub regime_tol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            method: Method::Newton,
            tether_scan_points: 32,
            refine_starts: 3,
            rel_tol: 1e-9,
            max_iterations: 2000,
            regime_tol: 0.1,
        }
    }
}

impl Settings {
    /// Default settings with the given method.
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// Checks the counts are >= 1 (scan >= 2) and the tolerance in (0, 1).
    pub fn validate(&self) -> Result<(), OptimiseError> {
        if self.tether_scan_points < 2 {
            return Err(invalid(
                "tether_scan_points",
                self.tether_scan_points as f64,
                "must be >= 2 (both bounds are scanned)",
            ));
        }
        if self.refine_starts < 1 {
            return Err(invalid("refine_starts", 0.0, "must be >= 1"));
        }
        if self.max_iterations < 1 {
            return Err(invalid("max_iterations", 0.0, "must be >= 1"));
        }
        if !(self.regime_tol.is_finite() && self.regime_tol >= 0.0) {
            return Err(invalid(
                "regime_tol",
                self.regime_tol,
                "must be finite and >= 0",
            ));
        }
        if !(self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(invalid("rel_tol", self.rel_tol, "must be in (0, 1)"));
        }
        Ok(())
    }
}
