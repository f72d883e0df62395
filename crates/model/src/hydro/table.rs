//! A coefficient table interpolated in omega: for imported data (panel codes,
//! WAMIT files) and as bundled reference data.
//!
//! Interpolation: piecewise cubic Lagrange through the four nearest nodes
//! (two on each side of the interval; the end intervals use the first or last
//! four). Every coefficient (and the real and imaginary parts of the
//! excitation) is interpolated independently; the wavenumber is recomputed
//! exactly from the dispersion relation. Error bound on an interval of width
//! h with nodes spaced h: |f - p| <= (3/128) h^4 max|f''''| in the interior,
//! <= (1/24) h^4 max|f''''| on the two end intervals. Frequencies outside
//! [omega_min, omega_max] are an error, never an extrapolation.

use serde::Deserialize;

use crate::environment::WaterDepth;
use crate::error::ModelError;
use crate::hydro::{wavenumber_rad_m, HydroCoefficients, HydroSource};
use crate::Complex;

/// The bundled panel-method table for the paper's sphere (r = 5 m, centre
/// 8 m deep, h = 60 m, rho = 1025, g = 9.81), 0.2-2.0 rad/s.
pub const PAPER_PANEL_JSON: &str = include_str!("../../data/sphere-paper-geometry-panel.json");

/// Coefficients tabulated at increasing frequencies, interpolated in omega.
#[derive(Debug, Clone, PartialEq)]
pub struct HydroTable {
    rows: Vec<HydroCoefficients>,
    g_m_s2: f64,
    depth: WaterDepth,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonTable {
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    #[serde(default)]
    #[allow(dead_code)]
    convention: Option<String>,
    #[serde(default)]
    #[allow(dead_code)]
    source: Option<String>,
    rows: Vec<JsonRow>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonRow {
    omega: f64,
    added_mass_surge: f64,
    added_mass_heave: f64,
    damping_surge: f64,
    damping_heave: f64,
    excitation_surge: [f64; 2],
    excitation_heave: [f64; 2],
}

impl HydroTable {
    /// Builds a table from rows at strictly increasing, positive frequencies
    /// (at least 4). The rows' wavenumbers are ignored and recomputed for
    /// gravity `g_m_s2` and depth `depth`.
    pub fn new(
        mut rows: Vec<HydroCoefficients>,
        g_m_s2: f64,
        depth: WaterDepth,
    ) -> Result<Self, ModelError> {
        if rows.len() < 4 {
            return Err(ModelError::InvalidTable(format!(
                "needs at least 4 frequencies for cubic interpolation, got {}",
                rows.len()
            )));
        }
        for (i, row) in rows.iter().enumerate() {
            let values = [
                row.omega_rad_s,
                row.added_mass_surge_kg,
                row.added_mass_heave_kg,
                row.damping_surge_n_s_m,
                row.damping_heave_n_s_m,
                row.excitation_surge_n_m.re,
                row.excitation_surge_n_m.im,
                row.excitation_heave_n_m.re,
                row.excitation_heave_n_m.im,
            ];
            if values.iter().any(|v| !v.is_finite()) {
                return Err(ModelError::InvalidTable(format!(
                    "rows[{i}]: non-finite value"
                )));
            }
            if row.omega_rad_s <= 0.0 {
                return Err(ModelError::InvalidTable(format!(
                    "rows[{i}].omega: must be > 0, got {}",
                    row.omega_rad_s
                )));
            }
            if i > 0 && row.omega_rad_s <= rows[i - 1].omega_rad_s {
                return Err(ModelError::InvalidTable(format!(
                    "rows[{i}].omega: frequencies must increase strictly, got {} after {}",
                    row.omega_rad_s,
                    rows[i - 1].omega_rad_s
                )));
            }
        }
        for row in &mut rows {
            row.wavenumber_rad_m = wavenumber_rad_m(row.omega_rad_s, g_m_s2, depth)?;
        }
        Ok(Self {
            rows,
            g_m_s2,
            depth,
        })
    }

    /// Parses the JSON table format of the bundled panel data: `{"rows":
    /// [{"omega", "added_mass_surge", "added_mass_heave", "damping_surge",
    /// "damping_heave", "excitation_surge": [re, im], "excitation_heave":
    /// [re, im]}]}` in SI units, exp(+j omega t).
    pub fn from_json(text: &str, g_m_s2: f64, depth: WaterDepth) -> Result<Self, ModelError> {
        let table: JsonTable = serde_json::from_str(text)
            .map_err(|e| ModelError::InvalidTable(format!("bad JSON: {e}")))?;
        let rows = table
            .rows
            .into_iter()
            .map(|r| HydroCoefficients {
                omega_rad_s: r.omega,
                wavenumber_rad_m: 0.0,
                added_mass_surge_kg: r.added_mass_surge,
                added_mass_heave_kg: r.added_mass_heave,
                damping_surge_n_s_m: r.damping_surge,
                damping_heave_n_s_m: r.damping_heave,
                excitation_surge_n_m: Complex::new(r.excitation_surge[0], r.excitation_surge[1]),
                excitation_heave_n_m: Complex::new(r.excitation_heave[0], r.excitation_heave[1]),
            })
            .collect();
        Self::new(rows, g_m_s2, depth)
    }

    /// The bundled panel table of the paper's geometry (g = 9.81, h = 60 m),
    /// parsed once per process.
    pub fn paper_panel() -> &'static Self {
        static TABLE: std::sync::OnceLock<HydroTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            Self::from_json(PAPER_PANEL_JSON, 9.81, WaterDepth::Finite(60.0))
                .expect("bundled panel table is valid")
        })
    }

    /// The tabulated rows.
    pub fn rows(&self) -> &[HydroCoefficients] {
        &self.rows
    }

    /// Lowest and highest tabulated frequency, rad/s.
    pub fn range_rad_s(&self) -> (f64, f64) {
        (
            self.rows[0].omega_rad_s,
            self.rows[self.rows.len() - 1].omega_rad_s,
        )
    }
}

impl HydroSource for HydroTable {
    fn coefficients(&self, omega_rad_s: f64) -> Result<HydroCoefficients, ModelError> {
        let (lo, hi) = self.range_rad_s();
        if !omega_rad_s.is_finite() || omega_rad_s < lo || omega_rad_s > hi {
            return Err(ModelError::OutOfRange {
                omega_rad_s,
                min_rad_s: lo,
                max_rad_s: hi,
            });
        }
        let n = self.rows.len();
        // Interval [i, i+1] containing omega; stencil of four nodes around it.
        let i = self
            .rows
            .partition_point(|r| r.omega_rad_s <= omega_rad_s)
            .clamp(1, n - 1)
            - 1;
        let start = i.saturating_sub(1).min(n - 4);
        let nodes = &self.rows[start..start + 4];
        let weights = lagrange_weights(omega_rad_s, [0, 1, 2, 3].map(|j| nodes[j].omega_rad_s));
        let mix = |get: &dyn Fn(&HydroCoefficients) -> f64| -> f64 {
            (0..4).map(|j| weights[j] * get(&nodes[j])).sum()
        };
        Ok(HydroCoefficients {
            omega_rad_s,
            wavenumber_rad_m: wavenumber_rad_m(omega_rad_s, self.g_m_s2, self.depth)?,
            added_mass_surge_kg: mix(&|r| r.added_mass_surge_kg),
            added_mass_heave_kg: mix(&|r| r.added_mass_heave_kg),
            damping_surge_n_s_m: mix(&|r| r.damping_surge_n_s_m),
            damping_heave_n_s_m: mix(&|r| r.damping_heave_n_s_m),
            excitation_surge_n_m: Complex::new(
                mix(&|r| r.excitation_surge_n_m.re),
                mix(&|r| r.excitation_surge_n_m.im),
            ),
            excitation_heave_n_m: Complex::new(
                mix(&|r| r.excitation_heave_n_m.re),
                mix(&|r| r.excitation_heave_n_m.im),
            ),
        })
    }
}

/// Lagrange basis weights of the cubic through `nodes`, evaluated at `x`.
fn lagrange_weights(x: f64, nodes: [f64; 4]) -> [f64; 4] {
    let mut w = [1.0; 4];
    for (j, wj) in w.iter_mut().enumerate() {
        for (m, &xm) in nodes.iter().enumerate() {
            if m != j {
                *wj *= (x - xm) / (nodes[j] - xm);
            }
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    fn synthetic(f: impl Fn(f64) -> f64, omegas: &[f64]) -> HydroTable {
        let rows = omegas
            .iter()
            .map(|&w| HydroCoefficients {
                omega_rad_s: w,
                wavenumber_rad_m: 0.0,
                added_mass_surge_kg: f(w),
                added_mass_heave_kg: f(w),
                damping_surge_n_s_m: f(w),
                damping_heave_n_s_m: f(w),
                excitation_surge_n_m: Complex::new(f(w), -f(w)),
                excitation_heave_n_m: Complex::new(f(w), 0.0),
            })
            .collect();
        HydroTable::new(rows, 9.81, WaterDepth::Finite(60.0)).unwrap()
    }

    #[test]
    fn analytic_cubic_reproduced_exactly_and_nodes_hit() {
        let omegas: Vec<f64> = (0..10)
            .map(|i| 0.2 + 0.1 * i as f64 + 0.01 * (i * i) as f64)
            .collect();
        let cubic = |w: f64| 3.0 - 2.0 * w + 0.5 * w * w - 0.7 * w * w * w;
        let t = synthetic(cubic, &omegas);
        for k in 0..200 {
            let w = omegas[0] + (omegas[9] - omegas[0]) * k as f64 / 199.0;
            let c = t.coefficients(w).unwrap();
            assert!((c.added_mass_surge_kg - cubic(w)).abs() < 1e-12, "w={w}");
            assert!((c.excitation_surge_n_m.im + cubic(w)).abs() < 1e-12);
        }
    }

    #[test]
    fn analytic_error_within_documented_bound_for_sine() {
        // f = sin(3 w): max |f''''| = 81. Uniform spacing h = 0.05.
        let h = 0.05;
        let omegas: Vec<f64> = (0..30).map(|i| 0.3 + h * i as f64).collect();
        let t = synthetic(|w| (3.0 * w).sin(), &omegas);
        let end_bound = h.powi(4) * 81.0 / 24.0;
        for k in 0..1000 {
            let w = omegas[0] + (omegas[29] - omegas[0]) * k as f64 / 999.0;
            let err = (t.coefficients(w).unwrap().damping_heave_n_s_m - (3.0 * w).sin()).abs();
            assert!(err <= end_bound, "w={w} err={err}");
        }
    }

    #[test]
    fn out_of_range_is_an_error() {
        let t = HydroTable::paper_panel();
        assert!(matches!(
            t.coefficients(0.1),
            Err(ModelError::OutOfRange { .. })
        ));
        assert!(matches!(
            t.coefficients(2.5),
            Err(ModelError::OutOfRange { .. })
        ));
        assert!(t.coefficients(f64::NAN).is_err());
        assert!(t.coefficients(0.2).is_ok() && t.coefficients(2.0).is_ok());
    }

    #[test]
    fn xval_panel_table_interpolates_its_own_nodes() {
        let t = HydroTable::paper_panel();
        assert_eq!(t.rows().len(), 73);
        for row in t.rows() {
            let c = t.coefficients(row.omega_rad_s).unwrap();
            assert!((c.added_mass_heave_kg / row.added_mass_heave_kg - 1.0).abs() < 1e-12);
            assert!(
                (c.excitation_surge_n_m - row.excitation_surge_n_m).norm()
                    < 1e-9 * row.excitation_surge_n_m.norm()
            );
        }
    }

    #[test]
    fn rejects_bad_tables() {
        let mut rows = HydroTable::paper_panel().rows().to_vec();
        rows.swap(3, 4);
        assert!(HydroTable::new(rows, 9.81, WaterDepth::Finite(60.0)).is_err());
        let rows = HydroTable::paper_panel().rows()[..3].to_vec();
        assert!(HydroTable::new(rows, 9.81, WaterDepth::Finite(60.0)).is_err());
        assert!(HydroTable::from_json("{\"rows\": 3}", 9.81, WaterDepth::Infinite).is_err());
    }
}
