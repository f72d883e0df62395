//! One design, or the best single setting, in an irregular sea state
//! (SPEC section 10): the spectral integrals on a converged quadrature (or
//! binned at given frequencies), the limits held as statistics of the sea
//! state.

use spamd_model::limits::{Admissibility, SeaStatistic};
use spamd_model::sea::{
    converged_sea_response, discretise, solve_sea_response, FrequencyGrid, Normalisation,
    ParametricSpectrum, PeriodKind, SeaDragModel, SeaDragSettings, SeaResponse, SpectralQuadrature,
    Spectrum, SpectrumShape, TableSpectrum,
};
use spamd_model::{
    Buoy, DepthFactor, HydroCoefficients, HydroSource, LimitName, LimitValue, Limits,
    ModalAnalysis, ModelError, PtoSettings,
};
use spamd_optimise::admissible::Headline;
use spamd_optimise::constrained::ConstrainedSettings;
use spamd_optimise::passive::Problem;
use spamd_optimise::sea_state::{
    optimise_sea_state_converged, sea_bounds, sea_checks, ConvergedSeaOptimum, SeaBounds,
    SeaLimits, SeaStateSettings, SpectralSea,
};
use spamd_optimise::OptimiseError;

/// A validated sea state: spectrum, the statistic the limits bound, the
/// quadrature and the spectral drag.
#[derive(Debug, Clone)]
pub struct SeaCase {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// The statistic the limits bound.
    pub statistic: SeaStatistic,
    /// The quadrature.
    pub quadrature: SpectralQuadrature,
    /// The spectral drag settings.
    pub drag: SeaDragSettings,
}

/// The range a study's `sea_states.quadrature.rel_tol` takes.
const QUADRATURE_TOL_RANGE: (f64, f64) = (1e-6, 0.1);

impl SeaCase {
    /// A parametric sea state (Hs, peak period Tp) of `shape`, its limits
    /// held as `statistic`, its integrals converged to `quadrature_rel_tol`
    /// (in [1e-6, 0.1]). Errors name the spectrum's field (`hs_m`, `tp_s`,
    /// `gamma`), `duration_s` or `quadrature_rel_tol`.
    pub fn parametric(
        shape: SpectrumShape,
        hs_m: f64,
        tp_s: f64,
        statistic: SeaStatistic,
        quadrature_rel_tol: f64,
        drag: SeaDragModel,
    ) -> Result<Self, ModelError> {
        let p = ParametricSpectrum::new(shape, hs_m, tp_s, PeriodKind::Peak)?;
        Self::of(Spectrum::Parametric(p), statistic, quadrature_rel_tol, drag)
    }

    /// A sea state of a tabulated spectrum (see [`crate::single::table_spectrum`]),
    /// otherwise as [`SeaCase::parametric`].
    pub fn table(
        spectrum: TableSpectrum,
        statistic: SeaStatistic,
        quadrature_rel_tol: f64,
        drag: SeaDragModel,
    ) -> Result<Self, ModelError> {
        Self::of(
            Spectrum::Table(spectrum),
            statistic,
            quadrature_rel_tol,
            drag,
        )
    }

    /// `spectrum` with the rest checked.
    fn of(
        spectrum: Spectrum,
        statistic: SeaStatistic,
        quadrature_rel_tol: f64,
        drag: SeaDragModel,
    ) -> Result<Self, ModelError> {
        statistic.validate()?;
        let (lo, hi) = QUADRATURE_TOL_RANGE;
        if !(quadrature_rel_tol.is_finite() && (lo..=hi).contains(&quadrature_rel_tol)) {
            return Err(ModelError::InvalidInput {
                field: "quadrature_rel_tol",
                value: quadrature_rel_tol,
                rule: format!("must be in [{lo:e}, {hi}]"),
            });
        }
        Ok(Self {
            spectrum,
            statistic,
            quadrature: SpectralQuadrature {
                rel_tol: quadrature_rel_tol,
                ..SpectralQuadrature::default()
            },
            drag: SeaDragSettings::with_model(drag),
        })
    }
}

/// Which spectrum a sea-state record is of.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeaSpectrumKind {
    /// JONSWAP with its peak enhancement.
    Jonswap {
        /// gamma.
        gamma: f64,
    },
    /// Pierson-Moskowitz / Bretschneider.
    PiersonMoskowitz,
    /// A tabulated spectrum (Hs from its m0, Tp from its largest density).
    Table,
}

/// A design in a sea state (`spamd evaluate --spectrum ... --json`, and
/// the design part of `spamd optimise --spectrum ... --json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct SeaRecord {
    /// Hs, m.
    pub hs_m: f64,
    /// Tp, s.
    pub tp_s: f64,
    /// The spectrum: its parametric shape, or a table.
    pub spectrum: SeaSpectrumKind,
    /// The statistic the limits bound.
    pub statistic: SeaStatistic,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Capture width ratio.
    pub rcw: f64,
    /// Incident power per metre of crest, W/m.
    pub incident_power_w_m: f64,
    /// 4 sigma of surge, m.
    pub surge_significant_m: f64,
    /// 4 sigma of heave, m.
    pub heave_significant_m: f64,
    /// 4 sigma of pitch, degrees.
    pub pitch_significant_deg: f64,
    /// 4 sigma of stroke, m.
    pub stroke_significant_m: f64,
    /// 4 sigma of the PTO force, N.
    pub pto_force_significant_n: f64,
    /// The design meets every limit (as the statistic).
    pub admissible: bool,
    /// The limits it misses.
    pub violated: Vec<LimitName>,
    /// Every limit's statistic, bound and ratio (SI units).
    pub limit_checks: Vec<LimitValue>,
    /// Estimated relative error of the spectral integrals.
    pub quadrature_error_rel: f64,
    /// Quadrature components.
    pub components: usize,
    /// The drag fixed point's status.
    pub drag_status: spamd_model::DragStatus,
    /// True if a mode of the design is unstable (a negative stiffness
    /// eigenvalue: the same at every frequency, since the mass matrix with
    /// added mass is positive definite); its statistics are then not those
    /// of a physical steady state.
    pub unstable: bool,
}

/// Whether `pto` on `buoy` has an unstable mode, from the coefficients of
/// any spectral component (`hydro`): stability does not depend on the
/// frequency (see [`SeaRecord::unstable`]).
pub fn unstable_in_sea(buoy: &Buoy, hydro: &[HydroCoefficients], pto: &PtoSettings) -> bool {
    hydro
        .first()
        .and_then(|h| ModalAnalysis::new(buoy, h, pto))
        .is_some_and(|m| m.unstable)
}

impl SeaRecord {
    /// The record of `pto` with `response` and `checks` in `sea`.
    pub fn new(
        sea: &SeaCase,
        pto: &PtoSettings,
        response: &SeaResponse,
        checks: &Admissibility,
        quadrature_error_rel: f64,
        components: usize,
        unstable: bool,
    ) -> Self {
        let (hs_m, tp_s, spectrum) = match &sea.spectrum {
            Spectrum::Parametric(p) => (
                p.hs_m,
                p.tp_s,
                match p.shape {
                    SpectrumShape::Jonswap { gamma } => SeaSpectrumKind::Jonswap { gamma },
                    SpectrumShape::PiersonMoskowitz => SeaSpectrumKind::PiersonMoskowitz,
                },
            ),
            Spectrum::Table(t) => (t.hs_m(), t.peak_period_s(), SeaSpectrumKind::Table),
        };
        Self {
            hs_m,
            tp_s,
            spectrum,
            statistic: sea.statistic,
            pto_stiffness_n_m: pto.stiffness_n_m,
            pto_damping_n_s_m: pto.damping_n_s_m,
            tether_length_m: pto.tether_length_m,
            power_w: response.mean_power_w,
            rcw: response.rcw,
            incident_power_w_m: response.incident_power_w_m,
            surge_significant_m: response.surge_significant_m,
            heave_significant_m: response.heave_significant_m,
            pitch_significant_deg: response.pitch_significant_rad.to_degrees(),
            stroke_significant_m: response.stroke_significant_m,
            pto_force_significant_n: response.pto_force_significant_n,
            admissible: checks.admissible,
            violated: checks.violated.clone(),
            limit_checks: checks.checks.clone(),
            unstable,
            quadrature_error_rel,
            components,
            drag_status: response.drag.status,
        }
    }
}

/// `pto` on `buoy` in the sea state `sea`, with coefficients from
/// `source` (covering `range_rad_s`, `None`: any), on a converged
/// quadrature or, with `bins_at`, binned at those component frequencies as
/// a study's `study_frequencies` quadrature bins it (its quadrature error
/// then measured against the converged quadrature), checked against
/// `limits` as the sea's statistic.
#[allow(clippy::too_many_arguments)] // the inputs of one sea-state solve, each distinct
pub fn evaluate_sea(
    buoy: &Buoy,
    source: &dyn HydroSource,
    range_rad_s: Option<(f64, f64)>,
    sea: &SeaCase,
    pto: &PtoSettings,
    limits: &Limits,
    depth_factor: DepthFactor,
    bins_at: Option<&FrequencyGrid>,
) -> Result<SeaRecord, ModelError> {
    pto.validate(buoy)?;
    let converged = |quadrature: &SpectralQuadrature| {
        converged_sea_response(
            buoy,
            source,
            &sea.spectrum,
            pto,
            &sea.drag,
            depth_factor,
            quadrature,
            range_rad_s,
        )
    };
    let (components, hydro, response, quadrature_error_rel) = match bins_at {
        None => {
            let c = converged(&sea.quadrature)?;
            (c.sea, c.hydro, c.response, c.quadrature_error_rel)
        }
        Some(grid) => {
            let d = discretise(&sea.spectrum, grid, Normalisation::AsIs)?;
            let hydro = d
                .components
                .iter()
                .map(|c| source.coefficients(c.omega_rad_s))
                .collect::<Result<Vec<_>, _>>()?;
            let response = solve_sea_response(buoy, &hydro, &d, pto, &sea.drag, depth_factor)?;
            let reference = converged(&SpectralQuadrature::default())?
                .response
                .mean_power_w;
            let error = ((response.mean_power_w - reference) / reference).abs();
            (d, hydro, response, error)
        }
    };
    let checks = sea_checks(
        buoy,
        &hydro,
        &components,
        pto,
        &sea.drag,
        &SeaLimits {
            limits: *limits,
            statistic: sea.statistic,
        },
    )?;
    let unstable = unstable_in_sea(buoy, &hydro, pto);
    Ok(SeaRecord::new(
        sea,
        pto,
        &response,
        &checks,
        quadrature_error_rel,
        components.components.len(),
        unstable,
    ))
}

/// The best single setting in a sea state and, if asked, the bounds under
/// the same limits.
#[derive(Debug, Clone)]
pub struct SeaOptimum {
    /// The optimum under the limits on the converged quadrature.
    pub converged: ConvergedSeaOptimum,
    /// The sea state.
    pub sea: SeaCase,
    /// The reactive and any-force bounds, when asked for.
    pub bounds: Option<SeaBounds>,
    /// The headline design's stability.
    pub unstable: bool,
}

/// The sea-state optimum under the limits as `spamd optimise --spectrum
/// ... --json` prints it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SeaOptimumRecord {
    /// The buoy's label.
    pub buoy: String,
    /// Which design is the headline.
    pub headline: Headline,
    /// The headline design in the sea state.
    #[serde(flatten)]
    pub design: SeaRecord,
    /// Objective evaluations.
    pub evaluations: usize,
    /// The optimiser's status.
    pub optimiser_status: spamd_optimise::passive::Status,
    /// Mean power of the unconstrained optimum, W.
    pub unconstrained_power_w: f64,
    /// The limits the unconstrained optimum misses.
    pub unconstrained_violated: Vec<LimitName>,
    /// Reactive bound, W (when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reactive_bound_w: Option<f64>,
    /// Any-force bound, W (when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub any_force_bound_w: Option<f64>,
}

/// One (K, B, L) of `buoy` for the sea state `sea` under `limits` (as the
/// sea's statistic), on a converged quadrature, over `problem`'s tether;
/// with `bounds`, also the reactive and any-force bounds (cone programs;
/// seconds rather than milliseconds).
#[allow(clippy::too_many_arguments)] // the inputs of one sea-state search, each distinct
pub fn optimise_sea(
    buoy: &Buoy,
    source: &dyn HydroSource,
    range_rad_s: Option<(f64, f64)>,
    sea: &SeaCase,
    depth_factor: DepthFactor,
    problem: &Problem,
    limits: &Limits,
    bounds: bool,
) -> Result<SeaOptimum, OptimiseError> {
    let limits = SeaLimits {
        limits: *limits,
        statistic: sea.statistic,
    };
    let c = optimise_sea_state_converged(
        buoy,
        SpectralSea {
            spectrum: &sea.spectrum,
            source,
            range_rad_s,
            quadrature: &sea.quadrature,
        },
        &sea.drag,
        depth_factor,
        problem,
        &SeaStateSettings::default(),
        &limits,
    )?;
    let bounds = if bounds {
        Some(sea_bounds(
            buoy,
            &c.hydro,
            &c.sea,
            &sea.drag,
            problem.tether,
            &limits,
            &ConstrainedSettings::default(),
        )?)
    } else {
        None
    };
    let unstable = unstable_in_sea(buoy, &c.hydro, &c.optimum.optimum.pto);
    Ok(SeaOptimum {
        converged: c,
        sea: sea.clone(),
        bounds,
        unstable,
    })
}

impl SeaOptimum {
    /// Mean power of the unconstrained optimum, W, and the limits it
    /// misses (none when it is the headline).
    pub fn unconstrained(&self) -> (f64, Vec<LimitName>) {
        let o = &self.converged.optimum;
        match &o.unconstrained {
            Some(u) => (u.0.response.mean_power_w, u.1.violated.clone()),
            None => (o.optimum.response.mean_power_w, Vec::new()),
        }
    }

    /// Its record, the buoy labelled `name`.
    pub fn record(&self, name: &str) -> SeaOptimumRecord {
        let c = &self.converged;
        let o = &c.optimum;
        let (free_power, free_violated) = self.unconstrained();
        SeaOptimumRecord {
            buoy: name.to_string(),
            headline: o.headline,
            design: SeaRecord::new(
                &self.sea,
                &o.optimum.pto,
                &o.optimum.response,
                &o.admissibility,
                c.quadrature_error_rel,
                c.sea.components.len(),
                self.unstable,
            ),
            evaluations: o.optimum.evaluations,
            optimiser_status: o.optimum.status,
            unconstrained_power_w: free_power,
            unconstrained_violated: free_violated,
            reactive_bound_w: self.bounds.as_ref().map(|b| b.reactive.power_w),
            any_force_bound_w: self.bounds.as_ref().map(|b| b.any_force.power_w),
        }
    }
}
