//! One design or one optimum at one wave: what `spamd evaluate` and
//! `spamd optimise` compute, for a regular wave or a sea state, with the
//! records their `--json` prints (docs/OUTPUTS.md section 10). The CLI
//! and the Python package both call these functions, so the two give the
//! same numbers under the same field names; each front end only turns its
//! own arguments (flags, keyword arguments) into the validated inputs here
//! and names its own argument in errors.

mod sea;

/// A spectrum from two columns in stated units (as a study's spectrum
/// file is read), and those units.
pub use crate::kinds::sea_states::table_spectrum;
pub use crate::kinds::sea_states::wire::{DensityUnitWire, FrequencyUnitWire};
pub use sea::{
    evaluate_sea, optimise_sea, unstable_in_sea, SeaCase, SeaOptimum, SeaOptimumRecord, SeaRecord,
    SeaSpectrumKind,
};

use serde_json::{Map, Value};
use spamd_model::limits::{regular_checks, Admissibility};
use spamd_model::{
    evaluate, Buoy, Complex, DragModel, Evaluation, HydroCoefficients, LimitName, LimitValue,
    Limits, ModelError, PtoSettings, WaveCase,
};
use spamd_optimise::admissible::{optimise_admissible, AdmissibleOptimum, Headline};
use spamd_optimise::constrained::{ConstrainedError, ConstrainedSettings};
use spamd_optimise::passive::{classify_regime, Method, Optimum, Problem, Regime, Settings};
use spamd_optimise::Tether;

use crate::records::{ConstrainedFields, EvaluationFields};

/// The label of a study buoy object: its `name`, else its `preset`, else
/// `spamd` (the default preset).
pub fn buoy_label(object: &Map<String, Value>) -> String {
    object
        .get("name")
        .or_else(|| object.get("preset"))
        .and_then(Value::as_str)
        .unwrap_or("spamd")
        .to_string()
}

/// The sphere of radius `radius_m` whose depth is given as exactly one of
/// `centre_depth_m` (the centre) or `submergence_m` (the top of the
/// sphere, as studies give it: the centre is then submergence + radius), in
/// `water_depth`. Errors name `submergence_m` or `centre_depth_m`; the
/// geometry itself is checked by [`spamd_model::SphereGeometry::validate`] when solved.
pub fn sphere_geometry(
    radius_m: f64,
    centre_depth_m: Option<f64>,
    submergence_m: Option<f64>,
    water_depth: spamd_model::WaterDepth,
) -> Result<spamd_model::SphereGeometry, ModelError> {
    let centre_depth_m = match (submergence_m, centre_depth_m) {
        (Some(d), None) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(ModelError::InvalidInput {
                    field: "submergence_m",
                    value: d,
                    rule: "must be finite and > 0 (the top of the sphere under the surface)".into(),
                });
            }
            d + radius_m
        }
        (None, Some(f)) => f,
        (Some(d), Some(_)) => {
            return Err(ModelError::InvalidInput {
                field: "submergence_m",
                value: d,
                rule: "give exactly one of submergence_m and centre_depth_m".into(),
            })
        }
        (None, None) => {
            return Err(ModelError::InvalidInput {
                field: "submergence_m",
                value: f64::NAN,
                rule: "give exactly one of submergence_m and centre_depth_m".into(),
            })
        }
    };
    Ok(spamd_model::SphereGeometry {
        radius_m,
        centre_depth_m,
        water_depth,
    })
}

/// Checks a regular wave's frequency `omega_rad_s` is finite and in the
/// range a study takes ([`MIN_OMEGA_RAD_S`](spamd_model::error::ranges::MIN_OMEGA_RAD_S)
/// to [`MAX_OMEGA_RAD_S`](crate::MAX_OMEGA_RAD_S)); the error names
/// `omega_rad_s`.
pub fn check_omega(omega_rad_s: f64) -> Result<f64, ModelError> {
    let min = spamd_model::error::ranges::MIN_OMEGA_RAD_S;
    let max = crate::MAX_OMEGA_RAD_S;
    let rule = if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
        "must be finite and > 0".to_string()
    } else if omega_rad_s < min {
        format!("must be >= {min} rad/s (periods of hours are not waves)")
    } else if omega_rad_s > max {
        format!("must be <= {max} rad/s (far beyond ocean waves)")
    } else {
        return Ok(omega_rad_s);
    };
    Err(ModelError::InvalidInput {
        field: "omega_rad_s",
        value: omega_rad_s,
        rule,
    })
}

/// The limits a design is held to: physical admissibility (hull under the
/// surface and off the bed, tether taut; each margin 0 unless given) unless
/// `admissibility` is false, and the engineering limits given (SPEC 9).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LimitOptions {
    /// Drop physical admissibility when false (unconstrained linear theory).
    pub admissibility: bool,
    /// Tether stroke amplitude limit, m.
    pub max_stroke_m: Option<f64>,
    /// Surge amplitude limit, m.
    pub max_surge_m: Option<f64>,
    /// Heave amplitude limit, m.
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, rad.
    pub max_pitch_rad: Option<f64>,
    /// PTO force amplitude limit, N.
    pub max_pto_force_n: Option<f64>,
    /// Least tether tension margin, N (admissibility only).
    pub taut_margin_n: Option<f64>,
    /// Least clearance of the top under the incident surface, m
    /// (admissibility only).
    pub surface_margin_m: Option<f64>,
    /// Least clearance of the bottom above the bed, m (admissibility only).
    pub bed_margin_m: Option<f64>,
}

impl LimitOptions {
    /// The limits for `buoy`, validated (errors name the [`Limits`] field).
    pub fn limits(&self, buoy: &Buoy) -> Result<Limits, ModelError> {
        let margin = |v: Option<f64>| self.admissibility.then(|| v.unwrap_or(0.0));
        let limits = Limits {
            max_stroke_m: self.max_stroke_m,
            max_surge_m: self.max_surge_m,
            max_heave_m: self.max_heave_m,
            max_pitch_rad: self.max_pitch_rad,
            max_pto_force_n: self.max_pto_force_n,
            taut_margin_n: margin(self.taut_margin_n),
            surface_margin_m: margin(self.surface_margin_m),
            bed_margin_m: margin(self.bed_margin_m),
        };
        limits.validate(buoy)?;
        Ok(limits)
    }
}

/// The PTO force amplitude |(B - j K / omega) v_t|, N, of `pto` moving the
/// tether at `tether_velocity_m_s`.
fn pto_force_amplitude_n(pto: &PtoSettings, omega_rad_s: f64, tether_velocity_m_s: Complex) -> f64 {
    (Complex::new(pto.damping_n_s_m, -pto.stiffness_n_m / omega_rad_s) * tether_velocity_m_s).norm()
}

/// One design in a regular wave and its limit checks.
#[derive(Debug, Clone)]
pub struct RegularEvaluation {
    /// The design.
    pub pto: PtoSettings,
    /// Response, power, modes.
    pub evaluation: Evaluation,
    /// The design against the limits.
    pub checks: Admissibility,
}

/// The record of one design in a regular wave (`spamd evaluate --json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct EvaluateRecord {
    /// The buoy's label.
    pub buoy: String,
    /// Response, power, RCW, modes.
    #[serde(flatten)]
    pub evaluation: EvaluationFields,
    /// PTO force amplitude, N.
    pub pto_force_amplitude_n: f64,
    /// The design meets every limit.
    pub admissible: bool,
    /// The limits it misses.
    pub violated: Vec<LimitName>,
    /// Every limit's value, bound and ratio (SI units).
    pub limit_checks: Vec<LimitValue>,
}

/// Evaluates `pto` on `buoy` in the regular wave `wave` with coefficients
/// `hydro` (at the wave's frequency) and checks it against `limits`.
/// Errors name the [`PtoSettings`] or [`WaveCase`] field.
pub fn evaluate_regular(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    pto: &PtoSettings,
    wave: &WaveCase,
    limits: &Limits,
) -> Result<RegularEvaluation, ModelError> {
    pto.validate(buoy)?;
    let evaluation = evaluate(buoy, hydro, pto, wave)?;
    let checks = regular_checks(buoy, limits, &evaluation.response, pto);
    Ok(RegularEvaluation {
        pto: *pto,
        evaluation,
        checks,
    })
}

impl RegularEvaluation {
    /// Its record, the buoy labelled `name`.
    pub fn record(&self, name: &str, buoy: &Buoy) -> EvaluateRecord {
        let r = &self.evaluation.response;
        EvaluateRecord {
            buoy: name.to_string(),
            evaluation: EvaluationFields::new(&self.evaluation, buoy, 0),
            pto_force_amplitude_n: pto_force_amplitude_n(
                &self.pto,
                r.omega_rad_s,
                r.tether_velocity_m_s,
            ),
            admissible: self.checks.admissible,
            violated: self.checks.violated.clone(),
            limit_checks: self.checks.checks.clone(),
        }
    }
}

/// A design's motion amplitudes and PTO force amplitude in a regular wave.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Motion {
    /// Surge amplitude, m.
    pub surge_amplitude_m: f64,
    /// Heave amplitude, m.
    pub heave_amplitude_m: f64,
    /// Pitch amplitude, degrees.
    pub pitch_amplitude_deg: f64,
    /// Tether stroke amplitude, m.
    pub stroke_amplitude_m: f64,
    /// PTO force amplitude, N.
    pub pto_force_amplitude_n: f64,
}

impl Motion {
    /// The amplitudes of the optimum `o`.
    pub fn of(o: &Optimum) -> Self {
        let r = &o.evaluation.response;
        Self {
            surge_amplitude_m: r.displacement[0].norm(),
            heave_amplitude_m: r.displacement[1].norm(),
            pitch_amplitude_deg: r.displacement[2].norm().to_degrees(),
            stroke_amplitude_m: r.tether_extension_m.norm(),
            pto_force_amplitude_n: pto_force_amplitude_n(
                &o.pto,
                r.omega_rad_s,
                r.tether_velocity_m_s,
            ),
        }
    }
}

/// The unconstrained optimum beside the headline.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UnconstrainedRecord {
    /// Tether length, m.
    pub tether_length_m: f64,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Relative capture width.
    pub rcw: f64,
    /// It meets every limit.
    pub admissible: bool,
    /// The limits it misses.
    pub violated: Vec<LimitName>,
    /// Its amplitudes.
    #[serde(flatten)]
    pub motion: Motion,
}

/// The record of the optimum at one frequency (`spamd optimise --json`):
/// the headline (the best design under the limits), the unconstrained
/// optimum beside it and, with limits, the bounds (docs/OUTPUTS.md
/// section 10).
#[derive(Debug, Clone, serde::Serialize)]
#[allow(missing_docs)] // every field is defined in docs/OUTPUTS.md section 10
pub struct OptimiseRecord {
    pub omega_rad_s: f64,
    pub buoy: String,
    pub method: Method,
    pub drag: DragModel,
    pub wave_amplitude_m: f64,
    pub tether_bounds_m: Option<[f64; 2]>,
    pub headline: Headline,
    pub tether_length_m: f64,
    pub pto_stiffness_n_m: f64,
    pub pto_damping_n_s_m: f64,
    pub power_w: f64,
    pub rcw: f64,
    pub admissible: bool,
    pub violated: Vec<LimitName>,
    pub limit_checks: Vec<LimitValue>,
    #[serde(flatten)]
    pub motion: Motion,
    pub evaluations: usize,
    pub optimiser_status: spamd_optimise::passive::Status,
    pub optimiser_note: Option<String>,
    pub drag_status: spamd_model::DragStatus,
    pub drag_iterations: usize,
    pub regime: Regime,
    pub at_lower_tether_bound: bool,
    pub natural_frequencies_rad_s: [f64; 3],
    pub unstable: bool,
    pub power_heave_w: f64,
    pub power_pitch_w: f64,
    pub power_cross_w: f64,
    pub psi_deg: f64,
    pub rcw_limit_heave: f64,
    pub rcw_limit_surge: f64,
    pub rcw_limit_total: f64,
    pub wave_power_w_m: f64,
    pub unconstrained: UnconstrainedRecord,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub constrained: Option<ConstrainedFields>,
}

/// The optimum at one frequency under the limits, with what its record
/// needs.
#[derive(Debug, Clone)]
pub struct RegularOptimum {
    /// Headline, unconstrained optimum, bounds.
    pub best: AdmissibleOptimum,
    /// The operating regime of the headline.
    pub regime: Regime,
    /// The wave.
    pub wave: WaveCase,
    /// The refinement method.
    pub method: Method,
    /// The tether length searched.
    pub tether: Tether,
}

impl RegularOptimum {
    /// The unconstrained optimum and its checks (the headline's when it is
    /// the unconstrained one).
    pub fn unconstrained(&self) -> (&Optimum, &Admissibility) {
        match &self.best.unconstrained {
            Some(u) => (&u.0, &u.1),
            None => (&self.best.optimum, &self.best.admissibility),
        }
    }

    /// Its record, the buoy labelled `name`.
    pub fn record(&self, name: &str) -> OptimiseRecord {
        let best = &self.best;
        let opt = &best.optimum;
        let (free, free_checks) = self.unconstrained();
        let ev = &opt.evaluation;
        let power = ev.response.power;
        OptimiseRecord {
            omega_rad_s: ev.response.omega_rad_s,
            buoy: name.to_string(),
            method: self.method,
            drag: self.wave.drag.model,
            wave_amplitude_m: self.wave.amplitude_m,
            tether_bounds_m: match self.tether {
                Tether::Fixed { .. } => None,
                Tether::Range { min_m, max_m } => Some([min_m, max_m]),
            },
            headline: best.headline,
            tether_length_m: opt.pto.tether_length_m,
            pto_stiffness_n_m: opt.pto.stiffness_n_m,
            pto_damping_n_s_m: opt.pto.damping_n_s_m,
            power_w: opt.power_w,
            rcw: opt.rcw,
            admissible: best.admissibility.admissible,
            violated: best.admissibility.violated.clone(),
            limit_checks: best.admissibility.checks.clone(),
            motion: Motion::of(opt),
            evaluations: opt.evaluations,
            optimiser_status: opt.status,
            optimiser_note: opt.note.clone(),
            drag_status: ev.response.drag.status,
            drag_iterations: ev.response.drag.iterations,
            regime: self.regime,
            at_lower_tether_bound: opt.at_lower_tether_bound,
            natural_frequencies_rad_s: ev.modal.natural_frequencies_rad_s,
            unstable: ev.modal.unstable,
            power_heave_w: power.heave_w,
            power_pitch_w: power.pitch_w,
            power_cross_w: power.cross_w,
            psi_deg: ev.modal_response.psi_deg,
            rcw_limit_heave: ev.limits.heave_rcw,
            rcw_limit_surge: ev.limits.surge_rcw,
            rcw_limit_total: ev.limits.total_rcw,
            wave_power_w_m: ev.flux.power_per_metre_w_m,
            unconstrained: UnconstrainedRecord {
                tether_length_m: free.pto.tether_length_m,
                pto_stiffness_n_m: free.pto.stiffness_n_m,
                pto_damping_n_s_m: free.pto.damping_n_s_m,
                power_w: free.power_w,
                rcw: free.rcw,
                admissible: free_checks.admissible,
                violated: free_checks.violated.clone(),
                motion: Motion::of(free),
            },
            constrained: best.report.as_deref().map(ConstrainedFields::from),
        }
    }
}

/// The globally optimal passive PTO (K >= 0, B >= 0) and tether length of
/// `buoy` in the regular wave `wave` (coefficients `hydro` at its
/// frequency) under `limits`, refined by `method` over `problem`'s tether.
/// Errors name the field (`tether.min`, `wave_amplitude_m`, a limit).
pub fn optimise_regular(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    problem: &Problem,
    method: Method,
    limits: &Limits,
) -> Result<RegularOptimum, ConstrainedError> {
    let settings = Settings::with_method(method);
    problem.tether.validate(buoy)?;
    let best = optimise_admissible(
        buoy,
        hydro,
        wave,
        problem,
        &settings,
        limits,
        &ConstrainedSettings::default(),
        true,
    )?;
    let regime = classify_regime(
        &best.optimum,
        best.optimum.evaluation.response.omega_rad_s,
        settings.regime_tol,
    );
    Ok(RegularOptimum {
        best,
        regime,
        wave: *wave,
        method,
        tether: problem.tether,
    })
}
