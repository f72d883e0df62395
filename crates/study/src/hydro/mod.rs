//! Hydrodynamic coefficients for every kind: the source a study chooses
//! ([`HydroChoice`], validated from the wire type) and the provider built
//! once per run ([`HydroProvider`]): a source per distinct sphere geometry
//! and fluid, and the coefficients of every (geometry, fluid, frequency)
//! the study's variants need, computed once in parallel and shared by every
//! case. A new source is one variant of [`Source`] and one arm in
//! [`HydroChoice::source_for`] (plus its wire name and coverage).

mod netcdf;

pub(crate) use netcdf::read_netcdf;
pub use netcdf::write_netcdf;

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use rayon::prelude::*;
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{Buoy, HydroCoefficients, HydroSource, HydroTable, ModelError};

use crate::error::StudyError;

/// Where coefficients come from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Source {
    /// The multipole solver of any sphere, to a relative tolerance.
    Multipole {
        /// Relative tolerance of the solver.
        rel_tol: f64,
    },
    /// The bundled panel table of the paper's sphere (0.2-2 rad/s).
    PaperPanel,
    /// A table read from files, for one sphere.
    Table {
        /// The coefficients.
        table: Arc<HydroTable>,
        /// The wire name of the source that read them (`wamit`, `capytaine`).
        from: &'static str,
    },
}

/// The validated hydrodynamics choice of a study.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HydroChoice {
    /// The source.
    pub source: Source,
}

impl HydroChoice {
    /// The frequency range the source covers, rad/s (`None`: any).
    pub fn range_rad_s(&self) -> Option<(f64, f64)> {
        match &self.source {
            Source::Multipole { .. } => None,
            Source::PaperPanel => Some(HydroTable::paper_panel().range_rad_s()),
            Source::Table { table, .. } => Some(table.range_rad_s()),
        }
    }

    /// The wire name of the source, for messages.
    pub fn name(&self) -> &'static str {
        match &self.source {
            Source::Multipole { .. } => "multipole",
            Source::PaperPanel => "paper_panel",
            Source::Table { from, .. } => from,
        }
    }

    /// The source of `buoy`'s sphere in its fluid.
    pub fn source_for(&self, buoy: &Buoy) -> Result<Arc<dyn HydroSource>, ModelError> {
        Ok(match &self.source {
            Source::PaperPanel => Arc::new(HydroTable::paper_panel().clone()),
            Source::Table { table, .. } => table.clone(),
            Source::Multipole { rel_tol } => Arc::new(Multipole::new(
                buoy.spec.geometry(),
                buoy.env,
                MultipoleSettings {
                    rel_tol: *rel_tol,
                    ..MultipoleSettings::default()
                },
            )?),
        })
    }

    /// Coefficients of `buoy` at `omega_rad_s`, with the multipole
    /// truncation order (`None` for a table). For one-off use (the CLI);
    /// a run uses a [`HydroProvider`].
    pub fn coefficients(
        &self,
        buoy: &Buoy,
        omega_rad_s: f64,
    ) -> Result<(HydroCoefficients, Option<usize>), ModelError> {
        match &self.source {
            Source::PaperPanel => Ok((HydroTable::paper_panel().coefficients(omega_rad_s)?, None)),
            Source::Table { table, .. } => Ok((table.coefficients(omega_rad_s)?, None)),
            Source::Multipole { rel_tol } => {
                let settings = MultipoleSettings {
                    rel_tol: *rel_tol,
                    ..MultipoleSettings::default()
                };
                let solved =
                    Multipole::new(buoy.spec.geometry(), buoy.env, settings)?.solve(omega_rad_s)?;
                Ok((solved.coefficients, Some(solved.truncation_order)))
            }
        }
    }
}

/// Key of a sphere in a fluid: the bits of every input that changes its
/// coefficients.
pub(crate) type GeometryKey = [u64; 5];

/// The geometry key of `buoy`.
pub(crate) fn geometry_key(buoy: &Buoy) -> GeometryKey {
    let g = buoy.spec.geometry();
    [
        g.radius_m.to_bits(),
        g.centre_depth_m.to_bits(),
        g.water_depth.metres().to_bits(),
        buoy.env.rho_kg_m3.to_bits(),
        buoy.env.g_m_s2.to_bits(),
    ]
}

/// Coefficients and the multipole truncation order (`None` for a table).
type Entry = (HydroCoefficients, Option<usize>);

/// The hydrodynamics of one run: built once, shared by every case.
pub(crate) struct HydroProvider {
    choice: HydroChoice,
    sources: HashMap<GeometryKey, Arc<dyn HydroSource>>,
    bank: HashMap<(GeometryKey, u64), Entry>,
}

impl HydroProvider {
    /// Computes, in parallel on the current rayon pool, the coefficients of
    /// every distinct (geometry, fluid, frequency) of `buoys` at
    /// `frequencies_rad_s`.
    pub fn build<'b>(
        choice: HydroChoice,
        buoys: impl IntoIterator<Item = &'b Buoy>,
        frequencies_rad_s: &[f64],
    ) -> Result<Self, StudyError> {
        let fail = |e: ModelError| StudyError::Failure(format!("hydrodynamics: {e}"));
        let mut geometries: Vec<(GeometryKey, Buoy)> = Vec::new();
        let mut seen = HashSet::new();
        for b in buoys {
            let k = geometry_key(b);
            if seen.insert(k) {
                geometries.push((k, *b));
            }
        }
        let mut sources = HashMap::new();
        for (k, buoy) in &geometries {
            sources.insert(*k, choice.source_for(buoy).map_err(fail)?);
        }
        let wanted: Vec<(GeometryKey, Buoy, f64)> = geometries
            .iter()
            .flat_map(|(k, b)| frequencies_rad_s.iter().map(move |&w| (*k, *b, w)))
            .collect();
        type Keyed = ((GeometryKey, u64), Entry);
        let computed: Result<Vec<Keyed>, ModelError> = wanted
            .par_iter()
            .map(|(k, buoy, w)| Ok(((*k, w.to_bits()), choice.coefficients(buoy, *w)?)))
            .collect();
        Ok(Self {
            choice,
            sources,
            bank: computed.map_err(fail)?.into_iter().collect(),
        })
    }

    /// The coefficients of `buoy`'s sphere at `omega_rad_s` and the
    /// multipole truncation order, if any; computed now when the run did
    /// not plan for them.
    pub fn get(&self, buoy: &Buoy, omega_rad_s: f64) -> Result<Entry, ModelError> {
        match self.bank.get(&(geometry_key(buoy), omega_rad_s.to_bits())) {
            Some(e) => Ok(*e),
            None => self.choice.coefficients(buoy, omega_rad_s),
        }
    }

    /// The source of `buoy`'s sphere (for kinds that sample it, such as the
    /// radiation kernel of the time-domain check).
    pub fn source(&self, buoy: &Buoy) -> Result<Arc<dyn HydroSource>, ModelError> {
        match self.sources.get(&geometry_key(buoy)) {
            Some(s) => Ok(s.clone()),
            None => self.choice.source_for(buoy),
        }
    }
}
