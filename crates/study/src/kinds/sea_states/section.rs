//! The validated `sea_states` section.

use spamd_model::sea::ScatterDiagram;
use spamd_model::sea::{
    discretise, DiscreteSea, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind,
    SeaDragSettings, Spectrum, SpectrumShape,
};
use spamd_model::ModelError;

/// An (Hs, T) grid of parametric sea states and the site.
#[derive(Debug, Clone)]
pub(crate) struct SeaStudy {
    /// Spectrum shape (with gamma).
    pub shape: SpectrumShape,
    /// Whether `periods_s` are Tp or Te.
    pub period: PeriodKind,
    /// Rows: significant wave heights, m.
    pub hs_m: Vec<f64>,
    /// Columns: periods, s.
    pub periods_s: Vec<f64>,
    /// Site occurrence, normalised, if given.
    pub diagram: Option<ScatterDiagram>,
    /// Rated power, W, if given.
    pub rated_power_w: Option<f64>,
    /// Discretisation normalisation.
    pub normalisation: Normalisation,
    /// Spectral drag settings.
    pub drag: SeaDragSettings,
    /// Also compute the per-frequency-optimal reference.
    pub per_frequency_reference: bool,
    /// Component bins (the study's frequencies as centres).
    pub grid: FrequencyGrid,
}

impl SeaStudy {
    /// Number of sea states (rows x columns).
    pub fn count(&self) -> usize {
        self.hs_m.len() * self.periods_s.len()
    }

    /// (row, column) of sea state `s` (row-major: Hs slowest).
    pub fn cell(&self, s: usize) -> (usize, usize) {
        (s / self.periods_s.len(), s % self.periods_s.len())
    }

    /// The spectrum of sea state `s`.
    pub fn spectrum(&self, s: usize) -> Result<ParametricSpectrum, ModelError> {
        let (i, j) = self.cell(s);
        ParametricSpectrum::new(self.shape, self.hs_m[i], self.periods_s[j], self.period)
    }

    /// Sea state `s` discretised on the grid.
    pub fn sea(&self, s: usize) -> Result<(ParametricSpectrum, DiscreteSea), ModelError> {
        let p = self.spectrum(s)?;
        let d = discretise(&Spectrum::Parametric(p), &self.grid, self.normalisation)?;
        Ok((p, d))
    }
}
