//! Wire types of the `sea_states` section: an (Hs, T) grid of parametric
//! spectra, an optional occurrence table (scatter diagram) and rated power.
//! The spectral integrals are converged by quadrature by default
//! (`quadrature`, docs/SPEC.md section 10.3); with `"quadrature":
//! {"kind": "study_frequencies"}` the components are the study's
//! `frequencies` (bin centres; bin widths from the midpoints between
//! neighbours, see `spamd_model::sea::FrequencyGrid::from_centres`) and the
//! error of that grid is estimated and reported.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::file::ranges::{positive, positive_values};
use crate::file::{default_true, PtoWire, ValuesWire};

/// Largest occurrence entry accepted: far above any unit's real values,
/// low enough that the table's sum stays finite.
pub(crate) const MAX_OCCURRENCE: f64 = 1e12;

/// The sea states of a `sea_states` study (or a site objective): an (Hs,
/// T) grid of a parametric spectrum (`hs_m` and `periods_s`), or spectra
/// read from table files (`spectrum_files`), one sea state each.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(extend("oneOf" = [
    { "required": ["hs_m", "periods_s"], "not": { "required": ["spectrum_files"] } },
    { "required": ["spectrum_files"], "allOf": [
        { "not": { "required": ["hs_m"] } },
        { "not": { "required": ["periods_s"] } },
        { "not": { "required": ["spectrum"] } },
        { "not": { "required": ["gamma"] } },
        { "not": { "required": ["period"] } },
    ] },
]))]
pub struct SeaStatesWire {
    /// Spectrum shape of the grid (default jonswap).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumWire>,
    /// JONSWAP peak enhancement factor gamma, in [1, 1e4] (default 3.3;
    /// ignored for pierson_moskowitz).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("minimum" = 1, "maximum" = 1e4))]
    pub gamma: Option<f64>,
    /// Whether `periods_s` are peak periods Tp (default) or energy periods Te.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<PeriodWire>,
    /// Significant wave heights Hs, m (> 0): the rows of the grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive_values)]
    pub hs_m: Option<ValuesWire>,
    /// Periods (Tp or Te), s (> 0): the columns of the grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = positive_values)]
    pub periods_s: Option<ValuesWire>,
    /// Spectra from table files instead of a grid: one sea state per file,
    /// in this order (at most 10000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("minItems" = 1, "maxItems" = 10000))]
    pub spectrum_files: Option<Vec<SpectrumFileWire>>,
    /// Occurrence of each (Hs, T) cell (with spectrum files: one row, one
    /// column per file); needed for the annual energy.
    #[serde(default)]
    pub occurrence: Option<OccurrenceWire>,
    /// Rated power, W (> 0): each cell's mean power is capped at it for the
    /// annual energy, and the capacity factor is reported.
    #[serde(default)]
    #[schemars(transform = positive)]
    pub rated_power_w: Option<f64>,
    /// Scale the component amplitudes so the discrete variance is exactly
    /// Hs^2 / 16 (default false: as discretised, the ratio is recorded).
    #[serde(default)]
    pub normalise_variance: bool,
    /// Drag linearisation in the sea (default stochastic).
    #[serde(default)]
    pub drag: SeaDragWire,
    /// Also compute the per-frequency-optimal reference power (every
    /// component with its own regular-wave optimum; slow; default false).
    #[serde(default)]
    pub per_frequency_reference: bool,
    /// How the spectral integrals are computed (default converged to a
    /// relative error of 1e-3).
    #[serde(default)]
    pub quadrature: QuadratureWire,
}

/// How the spectral integrals of a sea state are computed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum QuadratureWire {
    /// Gauss-Legendre panels refined until the estimated relative error of
    /// the mean power and of every variance is at most `rel_tol`; the
    /// study's `frequencies` must be left out.
    Converged {
        /// Target relative error, in [1e-6, 0.1] (default 1e-3).
        #[serde(default = "default_rel_tol")]
        #[schemars(extend("minimum" = 1e-6, "maximum" = 0.1))]
        rel_tol: f64,
    },
    /// One component per study frequency (bins between midpoints); the
    /// error of that grid is estimated against a converged quadrature and
    /// reported.
    StudyFrequencies,
}

fn default_rel_tol() -> f64 {
    1e-3
}

impl Default for QuadratureWire {
    fn default() -> Self {
        QuadratureWire::Converged {
            rel_tol: default_rel_tol(),
        }
    }
}

/// JONSWAP's gamma when the file gives none.
pub(crate) const DEFAULT_GAMMA: f64 = 3.3;

/// A spectrum read from a table file: one sea state.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpectrumFileWire {
    /// The table, relative to the study file: text, one (frequency,
    /// density) pair per line separated by a comma, semicolon, tab or
    /// spaces (as pandas, MHKiT and wavespectra write a one-column
    /// spectrum); lines starting with `#` are comments and a first line
    /// that is not two numbers is a header. Frequencies strictly
    /// increasing and >= 0, densities >= 0; S is interpolated linearly and
    /// zero outside the table.
    pub file: String,
    /// Unit of the first column.
    pub frequency_unit: FrequencyUnitWire,
    /// Unit of the second column.
    pub density_unit: DensityUnitWire,
    /// Label of the sea state in records and tables (default: the file
    /// name without its extension); labels must differ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// Unit of a spectrum table's frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyUnitWire {
    /// Hertz (omega = 2 pi f), as MHKiT and wavespectra write.
    Hz,
    /// Radians per second.
    RadS,
}

/// Unit of a spectrum table's densities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DensityUnitWire {
    /// m^2/Hz (S(omega) = S(f) / (2 pi)).
    M2PerHz,
    /// m^2 s/rad, i.e. m^2/(rad/s).
    M2SPerRad,
}

/// Spectrum shapes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumWire {
    /// JONSWAP (sigma 0.07 / 0.09), gamma from `gamma`.
    #[default]
    Jonswap,
    /// Pierson-Moskowitz / Bretschneider.
    PiersonMoskowitz,
}

/// How the periods are given.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PeriodWire {
    /// Peak period Tp.
    #[default]
    Peak,
    /// Energy period Te = 2 pi m_{-1} / m0.
    Energy,
}

/// Drag in a sea state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SeaDragWire {
    /// b = sqrt(8/pi) 1/2 rho C_D S sigma_v, shared by all components.
    #[default]
    Stochastic,
    /// No drag.
    Off,
}

/// An occurrence table: one row per Hs, one column per period.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OccurrenceWire {
    /// Unit of the entries (default probability). Any unit is normalised by
    /// the table's sum.
    #[serde(default)]
    pub unit: OccurrenceUnitWire,
    /// Entries (>= 0, sum > 0), rows = hs_m, columns = periods_s.
    #[schemars(extend("items" = { "type": "array", "items": {
        "type": "number", "minimum": 0, "maximum": MAX_OCCURRENCE,
    } }))]
    pub table: Vec<Vec<f64>>,
}

/// Units of an occurrence table.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OccurrenceUnitWire {
    /// Probabilities (or any relative frequency).
    #[default]
    Probability,
    /// Percent of the time.
    Percent,
    /// Hours per year.
    HoursPerYear,
}

/// The sea-state study's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeaStatesStudyWire {
    /// The (Hs, T) grid, spectrum, site occurrence, rated power and
    /// quadrature.
    pub sea_states: SeaStatesWire,
    /// Also optimise each buoy's generic counterpart (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Evaluate this one design in every sea state instead of optimising
    /// (its power matrix, annual energy and statistics against the limits).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_design: Option<PtoWire>,
}
