//! `sea_states`: K, B and L optimised per irregular sea state of an
//! (Hs, T) grid of parametric spectra (docs/SPEC.md section 10), for each
//! buoy and its generic counterpart; power matrix, annual energy at the
//! site's occurrence table and capacity factor. The same per-sea-state
//! optimum serves `design_sweep` with the annual-energy objective.

pub(crate) mod figures;
mod section;
mod summary;
mod validate;
pub(crate) mod wire;

use serde::{Deserialize, Serialize};
use spamd_model::DragStatus;
use spamd_model::{Buoy, HydroCoefficients};
use spamd_optimise::passive::Status;
use spamd_optimise::sea_state::{
    optimise_sea_state, per_frequency_optimal, SeaStateOptimum, SeaStateSettings,
};

use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::default_true;
use crate::kinds::{Kind, StudyKind};
use crate::study::{Common, Ctx, Layout, Variant};

pub(crate) use section::SeaStudy;
pub(crate) use summary::{ranking, sea_digest, RankedDesign, SeaDigest};
pub(crate) use validate::sea_study;
use wire::SeaStatesWire;

/// The sea-state study's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeaStatesStudyWire {
    /// The (Hs, T) grid, spectrum, site occurrence and rated power;
    /// `frequencies` are the spectral components.
    pub sea_states: SeaStatesWire,
    /// Also optimise each buoy's generic counterpart (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
}

/// A validated sea-state study.
pub(crate) struct SeaStates {
    /// The grid and site.
    pub sea: SeaStudy,
}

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
    pub capture_width_ratio: f64,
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
    fn new(o: &SeaStateOptimum, buoy: &Buoy, rated_power_w: Option<f64>) -> Self {
        let r = &o.response;
        Self {
            power_w: r.mean_power_w,
            capped_power_w: rated_power_w.map(|rated| r.mean_power_w.min(rated)),
            power_heave_w: r.power.heave_w,
            power_pitch_w: r.power.pitch_w,
            power_cross_w: r.power.cross_w,
            incident_power_w_m: r.incident_power_w_m,
            capture_width_ratio: r.capture_width_ratio,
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
            per_frequency_power_w: None,
            power_over_per_frequency: None,
            per_frequency_not_converged: None,
        }
    }
}

/// One sea state's record body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct SeaBody {
    /// Index of the sea state (row-major in (Hs, T)).
    pub sea_state: usize,
    /// Row (Hs index).
    pub row: usize,
    /// Column (period index).
    pub column: usize,
    /// Significant wave height, m.
    pub hs_m: f64,
    /// The grid's period (Tp or Te), s.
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
    /// Spectral components.
    pub components: usize,
    /// Discrete over spectral variance.
    pub variance_ratio: f64,
    /// The buoy's optimum.
    #[serde(flatten)]
    pub optimum: SeaOptimumFields,
    /// Power / generic power.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_ratio_vs_generic: Option<f64>,
    /// CWR / generic CWR.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// The generic counterpart's optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generic: Option<SeaOptimumFields>,
}

/// One buoy in sea state `s`: the optimum and, if asked, the reference.
fn solve(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    buoy: &Buoy,
    s: usize,
    hydro: &[HydroCoefficients],
) -> Result<SeaOptimumFields, String> {
    let (_, d) = sea.sea(s).map_err(|e| e.to_string())?;
    let problem = v.free_problem();
    let o = optimise_sea_state(
        buoy,
        hydro,
        &d,
        &sea.drag,
        v.wave.depth_factor,
        &problem,
        &SeaStateSettings::default(),
    )
    .map_err(|e| e.to_string())?;
    let mut m = SeaOptimumFields::new(&o, buoy, sea.rated_power_w);
    if sea.per_frequency_reference {
        let r = per_frequency_optimal(buoy, hydro, &d, &v.wave, &problem, &run.common.optimiser)
            .map_err(|e| e.to_string())?;
        m.per_frequency_power_w = Some(r.mean_power_w);
        m.power_over_per_frequency = Some(o.response.mean_power_w / r.mean_power_w);
        m.per_frequency_not_converged = Some(r.not_converged);
    }
    Ok(m)
}

/// The optimum of `v` (and its generic counterpart) in sea state `s`.
pub(crate) fn sea_state_case(
    run: &RunContext<'_>,
    sea: &SeaStudy,
    v: &Variant,
    s: usize,
) -> Result<SeaBody, String> {
    let (i, j) = sea.cell(s);
    let (p, d) = sea.sea(s).map_err(|e| e.to_string())?;
    let hydro: Vec<HydroCoefficients> = d
        .components
        .iter()
        .map(|c| run.hydro.get(&v.buoy, c.omega_rad_s).map(|e| e.0))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mine = solve(run, sea, v, &v.buoy, s, &hydro)?;
    let generic = match &v.generic {
        Some(g) => Some(solve(run, sea, v, g, s, &hydro).map_err(|e| format!("generic: {e}"))?),
        None => None,
    };
    Ok(SeaBody {
        sea_state: s,
        row: i,
        column: j,
        hs_m: sea.hs_m[i],
        period_s: sea.periods_s[j],
        peak_omega_rad_s: 2.0 * std::f64::consts::PI / p.tp_s,
        occurrence_probability: sea.diagram.as_ref().map(|d| d.probability[i][j]),
        tp_s: p.tp_s,
        te_s: p.tp_s * p.shape.te_over_tp(),
        components: d.components.len(),
        variance_ratio: d.variance_ratio(),
        power_ratio_vs_generic: generic.as_ref().map(|g| mine.power_w / g.power_w),
        q: generic
            .as_ref()
            .map(|g| mine.capture_width_ratio / g.capture_width_ratio),
        optimum: mine,
        generic,
    })
}

/// The summary.
#[derive(Debug, Serialize)]
pub(crate) struct SeaSummary {
    /// Per variant.
    pub variants: Vec<crate::engine::summary::VariantSummary<SeaDigest>>,
    /// Variants by annual energy, best first (with an occurrence table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ranked_by_annual_energy: Option<Vec<RankedDesign>>,
}

/// Summarises sea-state records (shared with the design sweep).
pub(crate) fn sea_summary(
    sea: &SeaStudy,
    common: &Common,
    records: &[Record<SeaBody>],
) -> SeaSummary {
    let variants =
        crate::engine::summary::per_variant(common, records, |_, rs| sea_digest(sea, rs));
    let ranked_by_annual_energy = ranking(sea, &variants);
    SeaSummary {
        variants,
        ranked_by_annual_energy,
    }
}

impl Kind for SeaStates {
    const KIND: StudyKind = StudyKind::SeaStates;
    const TITLE: &'static str = "sea states";
    type Wire = SeaStatesStudyWire;
    type Item = usize;
    type Body = SeaBody;
    type Summary = SeaSummary;
    type Shared = ();

    fn layout(_cx: &Ctx, wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout {
            compare_generic: wire.compare_generic,
            ..Layout::single()
        })
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        let drag_tol = common.variants[0].wave.drag.rel_tol;
        Ok(Self {
            sea: sea_study(
                cx,
                &wire.sea_states,
                false,
                &common.frequencies_rad_s,
                drag_tol,
            )?,
        })
    }

    fn items(&self, _common: &Common, _variant: &Variant) -> Vec<usize> {
        (0..self.sea.count()).collect()
    }

    fn prepare(&self, _run: &RunContext<'_>) -> Result<(), StudyError> {
        Ok(())
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        _shared: &(),
        variant: &Variant,
        s: &usize,
    ) -> Result<SeaBody, String> {
        sea_state_case(run, &self.sea, variant, *s)
    }

    fn summarise(&self, common: &Common, records: &[Record<SeaBody>]) -> SeaSummary {
        sea_summary(&self.sea, common, records)
    }

    fn figures(
        &self,
        _common: &Common,
        _records: &[Record<SeaBody>],
        summary: &SeaSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(&self.sea, summary, figures)
    }
}
