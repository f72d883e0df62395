//! Annual energy of a power matrix at a site (SPEC section 10.8).
//!
//! A power matrix holds the mean absorbed power of a design in each sea
//! state of an (Hs, T) grid; a [`ScatterDiagram`] holds how often each of
//! those sea states occurs (occurrences normalised to probabilities).
//! [`annual_energy`] weights the first by the second, each cell's power first
//! capped at the rated power if one is given:
//! E = sum_ij p_ij min(P_ij, P_rated) * 8766 h ([`HOURS_PER_YEAR`]).
//! Capping the MEAN power of a sea state is optimistic where the
//! instantaneous power would exceed the rating; it is the usual power-matrix
//! convention. Capacity factor = E / (P_rated * 8766 h).
//!
//! Both are post-processing of the power matrix: how its cells were found
//! (one optimised setting per sea state, or any other rule) does not enter.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// Hours in a (Julian) year, 365.25 * 24.
pub const HOURS_PER_YEAR: f64 = 8766.0;

/// Occurrence of sea states on an (Hs, T) grid, normalised to probabilities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScatterDiagram {
    /// Significant wave heights of the rows, m.
    pub hs_m: Vec<f64>,
    /// Periods of the columns, s.
    pub periods_s: Vec<f64>,
    /// Probability of each cell, rows = Hs, columns = T; sums to 1.
    pub probability: Vec<Vec<f64>>,
}

impl ScatterDiagram {
    /// From occurrences in any unit (probabilities, percent, hours per
    /// year): `weights[i][j]` for `hs_m[i]`, `periods_s[j]`, finite and >= 0
    /// with a positive sum; they are divided by their sum.
    pub fn new(
        hs_m: Vec<f64>,
        periods_s: Vec<f64>,
        weights: &[Vec<f64>],
    ) -> Result<Self, ModelError> {
        let bad = |field: &'static str, value: f64, rule: String| {
            Err(ModelError::InvalidInput { field, value, rule })
        };
        if weights.len() != hs_m.len() {
            return bad(
                "occurrence",
                weights.len() as f64,
                format!("needs one row per Hs ({})", hs_m.len()),
            );
        }
        let mut total = 0.0;
        for row in weights {
            if row.len() != periods_s.len() {
                return bad(
                    "occurrence",
                    row.len() as f64,
                    format!("needs one column per period ({})", periods_s.len()),
                );
            }
            for &w in row {
                if !(w.is_finite() && w >= 0.0) {
                    return bad("occurrence", w, "must be finite and >= 0".into());
                }
                total += w;
            }
        }
        if total <= 0.0 {
            return bad("occurrence", total, "must sum to > 0".into());
        }
        Ok(Self {
            hs_m,
            periods_s,
            probability: weights
                .iter()
                .map(|r| r.iter().map(|w| w / total).collect())
                .collect(),
        })
    }
}

/// Annual energy of a power matrix at a site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnnualEnergy {
    /// sum p_ij min(P_ij, P_rated) * 8766 h, MWh per year.
    pub annual_energy_mwh: f64,
    /// Probability-weighted mean power after capping, W.
    pub mean_power_w: f64,
    /// Probability-weighted mean power before capping, W.
    pub uncapped_mean_power_w: f64,
    /// E / (P_rated * 8766 h), when a rated power is given.
    pub capacity_factor: Option<f64>,
    /// Probability of the cells that had a power (1 if none is missing).
    pub covered_probability: f64,
}

/// Annual energy of `power_matrix_w` (rows Hs, columns T, `None` for a cell
/// without a result, counted as zero power) at the site `diagram`, each
/// cell capped at `rated_power_w` if given (module docs).
pub fn annual_energy(
    power_matrix_w: &[Vec<Option<f64>>],
    diagram: &ScatterDiagram,
    rated_power_w: Option<f64>,
) -> AnnualEnergy {
    let (mut capped, mut uncapped, mut covered) = (0.0, 0.0, 0.0);
    for (row_p, row_w) in diagram.probability.iter().zip(power_matrix_w) {
        for (&p, w) in row_p.iter().zip(row_w) {
            if let Some(w) = w {
                uncapped += p * w;
                capped += p * rated_power_w.map_or(*w, |r| w.min(r));
                covered += p;
            }
        }
    }
    let energy = capped * HOURS_PER_YEAR / 1e6;
    AnnualEnergy {
        annual_energy_mwh: energy,
        mean_power_w: capped,
        uncapped_mean_power_w: uncapped,
        capacity_factor: rated_power_w.map(|r| capped / r),
        covered_probability: covered,
    }
}
