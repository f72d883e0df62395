//! The nominal tether length of every optimiser: held fixed, or searched in
//! a range (SPEC sections 8.1 and 9.3), lengths in metres.

use serde::{Deserialize, Serialize};
use spamd_model::Buoy;

use crate::error::{invalid, OptimiseError};

/// Relative distance (of the L range) under which L counts as on a bound.
pub(crate) const BOUND_TOL: f64 = 1e-6;

/// The nominal tether length L: fixed, or free in a range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tether {
    /// A fixed nominal length L, m.
    Fixed {
        /// L, m.
        length_m: f64,
    },
    /// L free in the inclusive range [min_m, max_m].
    Range {
        /// L_min, m.
        min_m: f64,
        /// L_max (>= L_min), m.
        max_m: f64,
    },
}

impl Tether {
    /// The paper's range r <= L <= 9 r (not clipped to the room under a
    /// buoy; [`crate::passive::Problem::paper`] clips it).
    pub fn paper(radius_m: f64) -> Self {
        Tether::Range {
            min_m: radius_m,
            max_m: 9.0 * radius_m,
        }
    }

    /// (L_min, L_max), equal for a fixed length.
    pub fn range_m(&self) -> (f64, f64) {
        match *self {
            Tether::Fixed { length_m } => (length_m, length_m),
            Tether::Range { min_m, max_m } => (min_m, max_m),
        }
    }

    /// Whether L is searched: a range wider than zero.
    pub fn is_free(&self) -> bool {
        let (min, max) = self.range_m();
        max > min
    }

    /// Whether `length_m` sits on the lower and on the upper bound (within
    /// 1e-6 of the range); both false when L is not free.
    pub fn at_bounds(&self, length_m: f64) -> (bool, bool) {
        let (min, max) = self.range_m();
        let tol = BOUND_TOL * (max - min);
        let free = self.is_free();
        (free && length_m - min <= tol, free && max - length_m <= tol)
    }

    /// Checks the lengths are finite and > 0 and fit the room under `buoy`
    /// (h - f - r cos alpha), and a range is ordered. The error names the
    /// field: `tether` (fixed), `tether.min` or `tether.max`.
    pub fn validate(&self, buoy: &Buoy) -> Result<(), OptimiseError> {
        let room = buoy.max_tether_length_m();
        let check_len = |field: &'static str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                Err(invalid(field, v, "must be finite and > 0"))
            } else if v > room {
                Err(invalid(
                    field,
                    v,
                    &format!(
                        "must be <= {room:.6} m, the room under the buoy (h - f - r cos alpha)"
                    ),
                ))
            } else {
                Ok(())
            }
        };
        match *self {
            Tether::Fixed { length_m } => check_len("tether", length_m),
            Tether::Range { min_m, max_m } => {
                check_len("tether.min", min_m)?;
                check_len("tether.max", max_m)?;
                if max_m < min_m {
                    return Err(invalid(
                        "tether.max",
                        max_m,
                        &format!("must be >= tether.min = {min_m}"),
                    ));
                }
                Ok(())
            }
        }
    }
}
