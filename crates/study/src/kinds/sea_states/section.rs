//! The validated `sea_states` section.

use spamd_model::sea::ScatterDiagram;
use spamd_model::sea::{
    discretise, DiscreteSea, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind,
    SeaDragSettings, SpectralQuadrature, Spectrum, SpectrumShape,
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
    /// How the spectral integrals are computed.
    pub quadrature: SeaQuadrature,
    /// What normalising the occurrence table did, when its sum is off its
    /// unit's whole by more than 1 %.
    pub occurrence_note: Option<String>,
    /// A given design to evaluate in every sea state instead of optimising.
    pub design: Option<spamd_model::PtoSettings>,
    /// How each sea state is optimised (the optimiser's defaults, except
    /// for a design optimisation's inner problem: docs/SPEC.md 8.7).
    pub search: spamd_optimise::sea_state::SeaStateSettings,
}

/// How the spectral integrals of a sea state are computed.
#[derive(Debug, Clone)]
pub(crate) enum SeaQuadrature {
    /// Converged Gauss-Legendre panels (docs/SPEC.md section 10.3).
    Converged(SpectralQuadrature),
    /// One bin per study frequency; the error is estimated and reported.
    Bins(FrequencyGrid),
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

    /// Sea state `s` discretised on the study's bins (`None` with a
    /// converged quadrature, whose components depend on the design).
    pub fn binned(&self, s: usize) -> Option<Result<DiscreteSea, ModelError>> {
        let SeaQuadrature::Bins(grid) = &self.quadrature else {
            return None;
        };
        Some(
            self.spectrum(s)
                .and_then(|p| discretise(&Spectrum::Parametric(p), grid, self.normalisation)),
        )
    }
}
