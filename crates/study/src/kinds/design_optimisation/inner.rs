//! The inner problem of a trial design: its optimal (K, B, L) under the
//! study's limits at every frequency of the band, or in every sea state of
//! the site with a non-zero occurrence, with the existing optimisers; and
//! the measures and cost proxies of the design from them.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use spamd_model::sea::annual_energy;
use spamd_model::{Complex, LimitName, LimitValue};
use spamd_optimise::admissible::optimise_admissible;
use spamd_optimise::constrained::ConstrainedSettings;
use spamd_optimise::passive::Status;

use super::wire::{CostWire, MeasureWire};
use crate::engine::RunContext;
use crate::kinds::sea_states::{sea_state_optimum, SeaStudy};
use crate::study::Variant;

/// Where a design is scored.
#[derive(Debug, Clone)]
pub(crate) enum Site {
    /// The study's frequencies (regular waves of the study's amplitude).
    Band,
    /// The sea states of a site with an occurrence table.
    Seas(Box<SeaStudy>),
}

/// The optimal setting at one frequency or sea state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Setting {
    /// The frequency, rad/s (band).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_rad_s: Option<f64>,
    /// The sea state's index in the (Hs, T) grid (site).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea_state: Option<usize>,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Power over the incident power on the diameter.
    pub rcw: f64,
    /// PTO stiffness K, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping B, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length L, m.
    pub tether_length_m: f64,
    /// The setting meets every limit.
    pub admissible: bool,
    /// The largest value / limit ratio of its limit checks (<= 1 when
    /// met; 0 without limits).
    pub worst_limit_ratio: f64,
    /// The PTO force the setting needs, N: the amplitude in a regular
    /// wave; in a sea state the statistic the limits hold (the most
    /// probable maximum in 3 h by default), or 4 standard deviations
    /// without a force or taut limit.
    pub pto_force_n: f64,
    /// The optimiser converged.
    pub converged: bool,
}

/// The inner problem's result for one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Scored {
    /// Its measures, inadmissible settings producing nothing.
    #[serde(flatten)]
    pub measures: Measures,
    /// The largest PTO force of its settings, N.
    pub pto_force_rating_n: f64,
    /// Every setting meets the limits.
    pub admissible: bool,
    /// Settings that do not (counted as producing nothing).
    pub inadmissible_settings: usize,
    /// How far the design misses its limits: the largest worst limit
    /// ratio less 1 over its inadmissible settings (at least 1e-9 for
    /// each), 0 for an admissible design. The search scores a design that
    /// misses with this excess as a penalty (docs/SPEC.md 8.7).
    pub limit_excess: f64,
    /// The measures of a design that misses its limits with every setting
    /// counted as operated (what the search scores, less the penalty);
    /// absent for an admissible design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub all_operated: Option<Measures>,
    /// Settings whose optimiser did not converge.
    pub not_converged: usize,
    /// The settings, in frequency or sea-state order.
    pub settings: Vec<Setting>,
}

impl Scored {
    /// The measure `measure` with every setting counted as operated (the
    /// search's view of a design that misses its limits).
    pub fn search_measure(&self, measure: MeasureWire) -> Option<f64> {
        self.all_operated
            .as_ref()
            .unwrap_or(&self.measures)
            .get(measure)
    }

    /// The value of `measure`.
    pub fn measure(&self, measure: MeasureWire) -> Option<f64> {
        self.measures.get(measure)
    }

    /// The value of a cost: a descriptor of `d`, or the PTO force rating
    /// of its settings.
    pub fn cost(&self, cost: CostWire, d: &Descriptors) -> Option<f64> {
        match cost {
            CostWire::PtoForceRating => Some(self.pto_force_rating_n),
            c => d.cost(c),
        }
    }
}

/// The measures of a design's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Measures {
    /// Annual energy at the site (each cell capped at the rated power),
    /// MWh/yr.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub annual_energy_mwh: Option<f64>,
    /// Band-mean power, or the site's mean power after capping, W.
    pub mean_power_w: f64,
    /// Band-mean RCW (band only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_mean_rcw: Option<f64>,
}

impl Measures {
    /// The value of `measure`.
    pub fn get(&self, measure: MeasureWire) -> Option<f64> {
        match measure {
            MeasureWire::AnnualEnergy => self.annual_energy_mwh,
            MeasureWire::BandMeanPower => Some(self.mean_power_w),
            MeasureWire::BandMeanRcw => self.band_mean_rcw,
        }
    }
}

/// The cost proxies of a design (shared with every kind's records).
pub(crate) use crate::records::Descriptors;

impl Descriptors {
    /// The value of a descriptor cost (`None` for the PTO force rating,
    /// which needs the inner problem).
    pub fn cost(&self, cost: CostWire) -> Option<f64> {
        match cost {
            CostWire::DisplacedVolume => Some(self.displaced_volume_m3),
            CostWire::StructuralMass => Some(self.mass_kg),
            CostWire::SurfaceArea => Some(self.surface_area_m2),
            CostWire::PtoForceRating => None,
        }
    }
}

/// The excess of an inadmissible setting whose checks all pass (one
/// missed within the checks' tolerance).
const MIN_EXCESS: f64 = 1e-9;

/// The largest ratio of `checks` (0 without any).
fn worst_ratio(checks: &[LimitValue]) -> f64 {
    checks.iter().map(|c| c.ratio).fold(0.0, f64::max)
}

/// The inner problem of `v` at `site`.
pub(crate) fn score(run: &RunContext<'_>, site: &Site, v: &Variant) -> Result<Scored, String> {
    let settings = match site {
        Site::Band => band(run, v)?,
        Site::Seas(sea) => seas(run, sea, v)?,
    };
    let inadmissible = settings.iter().filter(|s| !s.admissible).count();
    let rating = settings.iter().map(|s| s.pto_force_n).fold(0.0, f64::max);
    let not_converged = settings.iter().filter(|s| !s.converged).count();
    let limit_excess = settings
        .iter()
        .filter(|s| !s.admissible)
        .map(|s| (s.worst_limit_ratio - 1.0).max(MIN_EXCESS))
        .fold(0.0, f64::max);
    let measures_of_admissible = measures(site, &settings, false)?;
    let all_operated = match inadmissible {
        0 => None,
        _ => Some(measures(site, &settings, true)?),
    };
    Ok(Scored {
        measures: measures_of_admissible,
        pto_force_rating_n: rating,
        admissible: inadmissible == 0,
        inadmissible_settings: inadmissible,
        limit_excess,
        all_operated,
        not_converged,
        settings,
    })
}

/// The measures of `settings`: inadmissible settings produce nothing,
/// unless `all_operated`.
fn measures(site: &Site, settings: &[Setting], all_operated: bool) -> Result<Measures, String> {
    let counted = |s: &Setting| s.admissible || all_operated;
    let produced = |s: &Setting| if counted(s) { s.power_w } else { 0.0 };
    Ok(match site {
        Site::Band => {
            let n = settings.len().max(1) as f64;
            let mean = settings.iter().map(produced).sum::<f64>() / n;
            let rcw = settings
                .iter()
                .map(|s| if counted(s) { s.rcw } else { 0.0 })
                .sum::<f64>()
                / n;
            Measures {
                annual_energy_mwh: None,
                mean_power_w: mean,
                band_mean_rcw: Some(rcw),
            }
        }
        Site::Seas(sea) => {
            let diagram = sea
                .diagram
                .as_ref()
                .ok_or("internal: a site without an occurrence table")?;
            let mut matrix = vec![vec![Some(0.0); sea.columns()]; sea.rows()];
            for s in settings {
                if let Some(k) = s.sea_state {
                    let (i, j) = sea.cell(k);
                    matrix[i][j] = Some(produced(s));
                }
            }
            let e = annual_energy(&matrix, diagram, sea.rated_power_w);
            Measures {
                annual_energy_mwh: Some(e.annual_energy_mwh),
                mean_power_w: e.mean_power_w,
                band_mean_rcw: None,
            }
        }
    })
}

/// The optimum under the limits at every frequency of the study.
fn band(run: &RunContext<'_>, v: &Variant) -> Result<Vec<Setting>, String> {
    let problem = v.free_problem();
    // The frequencies in parallel (a lane's designs are sequential; with
    // fewer lanes than threads the rest would idle); collected in order.
    run.common
        .frequencies_rad_s
        .par_iter()
        .map(|&w| {
            let (h, _) = run.hydro.get(&v.buoy, w).map_err(|e| e.to_string())?;
            let a = optimise_admissible(
                &v.buoy,
                &h,
                &v.wave,
                &problem,
                &run.common.optimiser,
                &v.limits,
                &ConstrainedSettings::default(),
                false,
            )
            .map_err(|e| e.to_string())?;
            let o = &a.optimum;
            let r = &o.evaluation.response;
            let force =
                Complex::new(o.pto.damping_n_s_m, -o.pto.stiffness_n_m / w) * r.tether_velocity_m_s;
            Ok(Setting {
                omega_rad_s: Some(w),
                sea_state: None,
                power_w: o.power_w,
                rcw: o.rcw,
                pto_stiffness_n_m: o.pto.stiffness_n_m,
                pto_damping_n_s_m: o.pto.damping_n_s_m,
                tether_length_m: o.pto.tether_length_m,
                admissible: a.admissibility.admissible,
                worst_limit_ratio: worst_ratio(&a.admissibility.checks),
                pto_force_n: force.norm(),
                converged: o.status == Status::Converged,
            })
        })
        .collect()
}

/// The optimum under the limits in every sea state of the site that
/// occurs.
fn seas(run: &RunContext<'_>, sea: &SeaStudy, v: &Variant) -> Result<Vec<Setting>, String> {
    let diagram = sea
        .diagram
        .as_ref()
        .ok_or("internal: a site without an occurrence table")?;
    let occurring: Vec<usize> = (0..sea.count())
        .filter(|&s| {
            let (i, j) = sea.cell(s);
            diagram.probability[i][j] > 0.0
        })
        .collect();
    // The sea states in parallel, collected in order (as in `band`).
    occurring
        .par_iter()
        .map(|&s| {
            let a = sea_state_optimum(run, sea, v, s)?;
            let o = &a.optimum;
            let statistic = a
                .admissibility
                .checks
                .iter()
                .filter(|c| matches!(c.name, LimitName::PtoForce | LimitName::Taut))
                .map(|c| c.value)
                .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
            let r = &o.response;
            Ok(Setting {
                omega_rad_s: None,
                sea_state: Some(s),
                power_w: r.mean_power_w,
                rcw: r.rcw,
                pto_stiffness_n_m: o.pto.stiffness_n_m,
                pto_damping_n_s_m: o.pto.damping_n_s_m,
                tether_length_m: o.pto.tether_length_m,
                admissible: a.admissibility.admissible,
                worst_limit_ratio: worst_ratio(&a.admissibility.checks),
                pto_force_n: statistic.unwrap_or(r.pto_force_significant_n),
                converged: o.status == Status::Converged,
            })
        })
        .collect()
}
