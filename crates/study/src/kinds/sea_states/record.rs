//! The record body of one sea state: the cell, the spectrum's
//! discretisation, and the optimum of the buoy and its generic counterpart.

use serde::{Deserialize, Serialize};
use spamd_model::sea::DiscreteSea;
use spamd_model::{Buoy, DragStatus, LimitName, LimitValue};
use spamd_optimise::admissible::Headline;
use spamd_optimise::passive::Status;
use spamd_optimise::sea_state::{AdmissibleSeaOptimum, SeaStateOptimum};

use crate::engine::csv::{CsvError, CsvRows};

/// The optimum of one buoy in one sea state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct SeaOptimumFields {
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Mean power capped at the rated power, W.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capped_power_w: Option<f64>,
    /// Heave part of the power, W.
    pub power_heave_w: f64,
    /// Pitch part, W.
    pub power_pitch_w: f64,
    /// Cross part, W.
    pub power_cross_w: f64,
    /// Incident power per metre of crest, W/m.
    pub incident_power_w_m: f64,
    /// Mean power / (incident power x diameter).
    pub rcw: f64,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// L / r.
    pub tether_length_over_radius: f64,
    /// L on its lower bound.
    pub at_lower_tether_bound: bool,
    /// L on its upper bound.
    pub at_upper_tether_bound: bool,
    /// Significant surge (4 standard deviations), m.
    pub surge_significant_m: f64,
    /// Significant heave (4 standard deviations), m.
    pub heave_significant_m: f64,
    /// Significant pitch (4 standard deviations), degrees.
    pub pitch_significant_deg: f64,
    /// Significant stroke (4 standard deviations), m.
    pub stroke_significant_m: f64,
    /// Significant PTO force (4 standard deviations), N.
    pub pto_force_significant_n: f64,
    /// RMS surge velocity, m/s.
    pub surge_rms_velocity_m_s: f64,
    /// RMS heave velocity, m/s.
    pub heave_rms_velocity_m_s: f64,
    /// Stochastic surge drag damping, N s/m.
    pub drag_damping_surge_n_s_m: f64,
    /// Stochastic heave drag damping, N s/m.
    pub drag_damping_heave_n_s_m: f64,
    /// How the drag fixed point ended.
    pub drag_status: DragStatus,
    /// Drag fixed-point solves.
    pub drag_iterations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
    /// How the optimiser ended.
    pub optimiser_status: Status,
    /// Why not converged, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimiser_note: Option<String>,
    /// The setting meets every limit (statistics of the sea state).
    pub admissible: bool,
    /// The limits it misses (empty when admissible).
    pub violated: Vec<LimitName>,
    /// Every limit's statistic at the setting (value, bound, ratio; SI
    /// units: m, rad, N).
    pub limit_checks: Vec<LimitValue>,
    /// Whether the setting is the unconstrained optimum (it meets the
    /// limits) or the constrained search's.
    pub headline: Headline,
    /// The unconstrained optimum's mean power when it violates a limit, W.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unconstrained_power_w: Option<f64>,
    /// The limits the unconstrained optimum violates, when it does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unconstrained_violated: Option<Vec<LimitName>>,
    /// Spectral components of the quadrature the setting was found on.
    pub components: usize,
    /// Discrete over spectral variance of those components.
    pub variance_ratio: f64,
    /// Estimated relative error of the mean power and variances at the
    /// setting (the components against a converged quadrature).
    pub quadrature_error_rel: f64,
    /// Mean power with every component at its own regular-wave optimum, W.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_frequency_power_w: Option<f64>,
    /// power_w / per_frequency_power_w.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_over_per_frequency: Option<f64>,
    /// Components whose per-frequency optimum did not converge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_frequency_not_converged: Option<usize>,
}

impl SeaOptimumFields {
    pub(crate) fn new(
        a: &AdmissibleSeaOptimum,
        buoy: &Buoy,
        rated_power_w: Option<f64>,
        sea: &DiscreteSea,
        quadrature_error_rel: f64,
    ) -> Self {
        let o: &SeaStateOptimum = &a.optimum;
        let r = &o.response;
        Self {
            power_w: r.mean_power_w,
            capped_power_w: rated_power_w.map(|rated| r.mean_power_w.min(rated)),
            power_heave_w: r.power.heave_w,
            power_pitch_w: r.power.pitch_w,
            power_cross_w: r.power.cross_w,
            incident_power_w_m: r.incident_power_w_m,
            rcw: r.rcw,
            pto_stiffness_n_m: o.pto.stiffness_n_m,
            pto_damping_n_s_m: o.pto.damping_n_s_m,
            tether_length_m: o.pto.tether_length_m,
            tether_length_over_radius: o.pto.tether_length_m / buoy.radius_m(),
            at_lower_tether_bound: o.at_lower_tether_bound,
            at_upper_tether_bound: o.at_upper_tether_bound,
            surge_significant_m: r.surge_significant_m,
            heave_significant_m: r.heave_significant_m,
            pitch_significant_deg: r.pitch_significant_rad.to_degrees(),
            stroke_significant_m: r.stroke_significant_m,
            pto_force_significant_n: r.pto_force_significant_n,
            surge_rms_velocity_m_s: r.surge_rms_velocity_m_s,
            heave_rms_velocity_m_s: r.heave_rms_velocity_m_s,
            drag_damping_surge_n_s_m: r.drag.damping_surge_n_s_m,
            drag_damping_heave_n_s_m: r.drag.damping_heave_n_s_m,
            drag_status: r.drag.status,
            drag_iterations: r.drag.iterations,
            evaluations: o.evaluations,
            optimiser_status: o.status,
            optimiser_note: o.note.clone(),
            admissible: a.admissibility.admissible,
            violated: a.admissibility.violated.clone(),
            limit_checks: a.admissibility.checks.clone(),
            headline: a.headline,
            unconstrained_power_w: a.unconstrained.as_ref().map(|u| u.0.response.mean_power_w),
            unconstrained_violated: a.unconstrained.as_ref().map(|u| u.1.violated.clone()),
            components: sea.components.len(),
            variance_ratio: sea.variance_ratio(),
            quadrature_error_rel,
            per_frequency_power_w: None,
            power_over_per_frequency: None,
            per_frequency_not_converged: None,
        }
    }
}

/// Which sea state of the site a record is: its cell of the (Hs, T) grid
/// and the spectrum's periods.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct SeaCell {
    /// Index of the sea state (row-major in (Hs, T)).
    pub sea_state: usize,
    /// Row (Hs index).
    pub row: usize,
    /// Column (period index; the file's index for spectrum files).
    pub column: usize,
    /// The spectrum file's label (spectrum files only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<String>,
    /// Significant wave height, m (4 sqrt(m0) for a spectrum file).
    pub hs_m: f64,
    /// The grid's period (Tp or Te), s; a spectrum file's Tp.
    pub period_s: f64,
    /// Peak frequency 2 pi / Tp, rad/s.
    pub peak_omega_rad_s: f64,
    /// Occurrence probability of the cell, if the study has a table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub occurrence_probability: Option<f64>,
    /// Peak period, s.
    pub tp_s: f64,
    /// Energy period, s.
    pub te_s: f64,
}

/// One sea state's record body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct SeaBody {
    /// The sea state.
    #[serde(flatten)]
    pub cell: SeaCell,
    /// The buoy's optimum.
    #[serde(flatten)]
    pub optimum: SeaOptimumFields,
    /// Power / generic power.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_ratio_vs_generic: Option<f64>,
    /// RCW / generic RCW.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// The generic counterpart's optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic: Option<SeaOptimumFields>,
}

/// The columns of `results.csv` that say which sea state a row is, in
/// order (a design sweep of annual energy shares them).
pub(crate) const SEA_CASE_COLUMNS: [&str; 10] = [
    "sea_state",
    "row",
    "column",
    "spectrum",
    "hs_m",
    "period_s",
    "tp_s",
    "te_s",
    "peak_omega_rad_s",
    "occurrence_probability",
];

impl SeaBody {
    /// Its rows of `results.csv`: the buoy's (with the ratios to the
    /// generic counterpart), then the generic counterpart's in the same
    /// sea state, if compared.
    pub(crate) fn csv_rows(&self, rows: &mut CsvRows<'_>) -> Result<(), CsvError> {
        rows.design(self, &["generic"])?;
        if let Some(g) = &self.generic {
            rows.generic(&self.cell, g)?;
        }
        Ok(())
    }
}
