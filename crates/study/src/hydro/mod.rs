//! Hydrodynamic coefficients computed once per (geometry, fluid, frequency)
//! and shared by every case that needs them.

use std::collections::HashMap;

use rayon::prelude::*;
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{Buoy, HydroCoefficients, HydroSource, HydroTable, ModelError};

use crate::domain::{HydroChoice, Study};
use crate::wire::HydroSourceWire;

/// Key of a coefficient set: the bits of every input that changes it.
type Key = [u64; 6];

/// Coefficients and the multipole truncation order (`None` for a table).
type Entry = (HydroCoefficients, Option<usize>);

fn key(buoy: &Buoy, omega_rad_s: f64) -> Key {
    let g = buoy.spec.geometry();
    [
        g.radius_m.to_bits(),
        g.centre_depth_m.to_bits(),
        g.water_depth.metres().to_bits(),
        buoy.env.rho_kg_m3.to_bits(),
        buoy.env.g_m_s2.to_bits(),
        omega_rad_s.to_bits(),
    ]
}

/// All coefficient sets a study needs.
#[derive(Debug, Default)]
pub struct HydroBank {
    map: HashMap<Key, Entry>,
}

impl HydroBank {
    /// Computes, in parallel on the current rayon pool, the coefficients of
    /// every distinct (geometry, fluid, frequency) in `study`.
    pub fn build(study: &Study) -> Result<Self, ModelError> {
        let mut wanted: Vec<(Key, Buoy, f64)> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for v in &study.variants {
            for &w in &study.frequencies_rad_s {
                let k = key(&v.buoy, w);
                if seen.insert(k) {
                    wanted.push((k, v.buoy, w));
                }
            }
        }
        let computed: Result<Vec<(Key, Entry)>, ModelError> = wanted
            .par_iter()
            .map(|(k, buoy, w)| Ok((*k, coefficients(&study.hydro, buoy, *w)?)))
            .collect();
        Ok(Self {
            map: computed?.into_iter().collect(),
        })
    }

    /// The coefficients of `buoy`'s sphere at `omega_rad_s` (must have been
    /// built) and the multipole truncation order, if any.
    pub fn get(&self, buoy: &Buoy, omega_rad_s: f64) -> (&HydroCoefficients, Option<usize>) {
        let (h, order) = &self.map[&key(buoy, omega_rad_s)];
        (h, *order)
    }
}

/// Coefficients from the chosen source, with the multipole truncation order
/// used (`None` for a table).
pub fn coefficients(
    choice: &HydroChoice,
    buoy: &Buoy,
    omega_rad_s: f64,
) -> Result<Entry, ModelError> {
    match choice.source {
        HydroSourceWire::PaperPanel => {
            Ok((HydroTable::paper_panel().coefficients(omega_rad_s)?, None))
        }
        HydroSourceWire::Multipole => {
            let settings = MultipoleSettings {
                rel_tol: choice.rel_tol,
                ..MultipoleSettings::default()
            };
            let solved =
                Multipole::new(buoy.spec.geometry(), buoy.env, settings)?.solve(omega_rad_s)?;
            Ok((solved.coefficients, Some(solved.truncation_order)))
        }
    }
}
