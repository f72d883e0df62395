//! The validated `sea_states` section.

use spamd_model::sea::ScatterDiagram;
use spamd_model::sea::{
    discretise, DiscreteSea, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind,
    SeaDragSettings, SpectralQuadrature, Spectrum, SpectrumShape, TableSpectrum,
};
use spamd_model::ModelError;

/// The sea states of a study: an (Hs, T) grid of a parametric shape, or
/// spectra read from table files (one sea state each).
#[derive(Debug, Clone)]
pub(crate) enum SeaSet {
    /// Rows Hs, columns T, row-major (Hs slowest).
    Grid {
        /// Spectrum shape (with gamma).
        shape: SpectrumShape,
        /// Whether `periods_s` are Tp or Te.
        period: PeriodKind,
        /// Rows: significant wave heights, m.
        hs_m: Vec<f64>,
        /// Columns: periods, s.
        periods_s: Vec<f64>,
    },
    /// One row, one column per file, in file order.
    Files(Vec<SpectrumFile>),
}

/// A sea state whose spectrum a table file gives.
#[derive(Debug, Clone)]
pub(crate) struct SpectrumFile {
    /// Its label in records and tables.
    pub name: String,
    /// The table, in rad/s and m^2 s/rad.
    pub spectrum: TableSpectrum,
}

/// What a record says of one sea state.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SeaStateFacts {
    /// Row and column of the state's cell.
    pub cell: (usize, usize),
    /// Significant wave height 4 sqrt(m0), m.
    pub hs_m: f64,
    /// The grid's period (Tp or Te); a file's Tp, s.
    pub period_s: f64,
    /// Peak period, s.
    pub tp_s: f64,
    /// Energy period, s.
    pub te_s: f64,
    /// The spectrum file's label (`None` on a grid).
    pub spectrum: Option<String>,
}

/// The sea states of a study and the site.
#[derive(Debug, Clone)]
pub(crate) struct SeaStudy {
    /// The sea states.
    pub set: SeaSet,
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
        self.rows() * self.columns()
    }

    /// Rows of the matrices over the sea states (Hs values; 1 for files).
    pub fn rows(&self) -> usize {
        match &self.set {
            SeaSet::Grid { hs_m, .. } => hs_m.len(),
            SeaSet::Files(_) => 1,
        }
    }

    /// Columns of the matrices over the sea states (periods; the files).
    pub fn columns(&self) -> usize {
        match &self.set {
            SeaSet::Grid { periods_s, .. } => periods_s.len(),
            SeaSet::Files(files) => files.len(),
        }
    }

    /// (row, column) of sea state `s` (row-major: Hs slowest).
    pub fn cell(&self, s: usize) -> (usize, usize) {
        (s / self.columns(), s % self.columns())
    }

    /// The (Hs, T) axes of a grid, with the period kind (`None` for files,
    /// whose states share no axes).
    pub fn axes(&self) -> Option<(&[f64], &[f64], PeriodKind)> {
        match &self.set {
            SeaSet::Grid {
                hs_m,
                periods_s,
                period,
                ..
            } => Some((hs_m, periods_s, *period)),
            SeaSet::Files(_) => None,
        }
    }

    /// The parametric spectrum of grid cell (i, j) (`None` for files).
    fn parametric(&self, (i, j): (usize, usize)) -> Option<Result<ParametricSpectrum, ModelError>> {
        match &self.set {
            SeaSet::Grid {
                shape,
                period,
                hs_m,
                periods_s,
            } => Some(ParametricSpectrum::new(
                *shape,
                hs_m[i],
                periods_s[j],
                *period,
            )),
            SeaSet::Files(_) => None,
        }
    }

    /// The spectrum file of column `j` (`None` on a grid).
    fn file(&self, j: usize) -> Option<&SpectrumFile> {
        match &self.set {
            SeaSet::Files(files) => files.get(j),
            SeaSet::Grid { .. } => None,
        }
    }

    /// The spectrum of sea state `s`.
    pub fn spectrum(&self, s: usize) -> Result<Spectrum, ModelError> {
        let cell = self.cell(s);
        match (self.parametric(cell), self.file(cell.1)) {
            (Some(p), _) => p.map(Spectrum::Parametric),
            (None, Some(f)) => Ok(Spectrum::Table(f.spectrum.clone())),
            (None, None) => Err(ModelError::InvalidTable(format!("no sea state {s}"))),
        }
    }

    /// What a record says of sea state `s`.
    pub fn facts(&self, s: usize) -> Result<SeaStateFacts, ModelError> {
        let cell = self.cell(s);
        match (self.parametric(cell), self.file(cell.1)) {
            (Some(p), _) => {
                let p = p?;
                Ok(SeaStateFacts {
                    cell,
                    hs_m: p.hs_m,
                    // The grid's own value (Tp or Te as the study gives it).
                    period_s: self
                        .axes()
                        .map_or(p.tp_s, |(_, periods_s, _)| periods_s[cell.1]),
                    tp_s: p.tp_s,
                    te_s: p.tp_s * p.shape.te_over_tp(),
                    spectrum: None,
                })
            }
            (None, Some(f)) => {
                let tp_s = f.spectrum.peak_period_s();
                Ok(SeaStateFacts {
                    cell,
                    hs_m: f.spectrum.hs_m(),
                    period_s: tp_s,
                    tp_s,
                    te_s: f.spectrum.energy_period_s(),
                    spectrum: Some(f.name.clone()),
                })
            }
            (None, None) => Err(ModelError::InvalidTable(format!("no sea state {s}"))),
        }
    }

    /// How sea state `s` is named in messages.
    pub fn describe(&self, s: usize) -> String {
        match (&self.set, self.facts(s)) {
            (SeaSet::Files(_), Ok(f)) => format!(
                "sea state '{}' (Hs = {:.4} m, Tp = {:.4} s)",
                f.spectrum.unwrap_or_default(),
                f.hs_m,
                f.tp_s
            ),
            (_, Ok(f)) => format!("sea state Hs = {} m, T = {} s", f.hs_m, f.period_s),
            (_, Err(e)) => format!("sea state {s} ({e})"),
        }
    }

    /// Sea state `s` discretised on the study's bins (`None` with a
    /// converged quadrature, whose components depend on the design).
    pub fn binned(&self, s: usize) -> Option<Result<DiscreteSea, ModelError>> {
        let SeaQuadrature::Bins(grid) = &self.quadrature else {
            return None;
        };
        Some(
            self.spectrum(s)
                .and_then(|p| discretise(&p, grid, self.normalisation)),
        )
    }
}
