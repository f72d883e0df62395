//! Amplitude, stroke and force limits (SPEC section 9) and their names.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use spamd_model::Complex;

use super::error::ConstrainedError;

/// Which limit a constraint is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitName {
    /// Tether stroke amplitude |dL| = |dL_dot| / omega, m.
    Stroke,
    /// Surge amplitude |u_x| / omega (watch circle), m.
    Surge,
    /// Heave amplitude |u_z| / omega, m.
    Heave,
    /// Pitch amplitude |u_theta| / omega, rad.
    Pitch,
    /// PTO force amplitude |f|, N.
    PtoForce,
    /// Taut tether: |f| <= F_pre - margin, N.
    Taut,
}

impl LimitName {
    /// The name used in reports and JSON: `stroke`, `surge`, `heave`,
    /// `pitch`, `pto_force`, `taut`.
    pub fn as_str(self) -> &'static str {
        match self {
            LimitName::Stroke => "stroke",
            LimitName::Surge => "surge",
            LimitName::Heave => "heave",
            LimitName::Pitch => "pitch",
            LimitName::PtoForce => "pto_force",
            LimitName::Taut => "taut",
        }
    }

    /// Whether the limit bounds a motion amplitude (as opposed to a force).
    pub fn is_amplitude(self) -> bool {
        matches!(self.map(0.0), LimitMap::Motion(_))
    }
}

/// The linear map whose modulus a limit bounds (SPEC 9.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LimitMap {
    /// A motion amplitude |c . X| of the displacement phasors
    /// X = u / (j omega) (surge m, heave m, pitch rad), i.e. |c . u| / omega
    /// of the velocities, for a real row c.
    Motion([f64; 3]),
    /// The PTO force amplitude |f| along the tether.
    Force,
}

impl LimitName {
    /// This limit's map, for the pitch lever r sin(alpha) of the tether
    /// (the stroke is dL = X_z + r sin(alpha) X_theta, the tether Jacobian).
    pub(crate) fn map(self, lever_m: f64) -> LimitMap {
        match self {
            LimitName::Stroke => LimitMap::Motion([0.0, 1.0, lever_m]),
            LimitName::Surge => LimitMap::Motion([1.0, 0.0, 0.0]),
            LimitName::Heave => LimitMap::Motion([0.0, 1.0, 0.0]),
            LimitName::Pitch => LimitMap::Motion([0.0, 0.0, 1.0]),
            LimitName::PtoForce | LimitName::Taut => LimitMap::Force,
        }
    }
}

impl LimitMap {
    /// c . v for the motion row `c` and phasors `v` (velocities or
    /// displacements); terms with c_i = 0 are left out.
    pub(crate) fn combine(c: &[f64; 3], v: &Vector3<Complex>) -> Complex {
        c.iter()
            .zip(v.iter())
            .filter(|(c, _)| **c != 0.0)
            .map(|(&c, &v)| v * c)
            .reduce(|a, b| a + b)
            .unwrap_or_default()
    }

    /// The limited quantity: |c . motion| / `per` for a motion limit
    /// (`per` = omega for velocities, 1 for displacements), |`force_n`| for a
    /// force limit.
    pub(crate) fn value(&self, motion: &Vector3<Complex>, per: f64, force_n: Complex) -> f64 {
        match self {
            LimitMap::Motion(c) => Self::combine(c, motion).norm() / per,
            LimitMap::Force => force_n.norm(),
        }
    }
}

impl std::fmt::Display for LimitName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Amplitude and force limits. `None` means unlimited. All amplitudes are
/// of the phasors (half the peak-to-peak excursion).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Limits {
    /// Tether stroke amplitude |dL|, m.
    pub max_stroke_m: Option<f64>,
    /// Surge amplitude (watch circle radius), m.
    pub max_surge_m: Option<f64>,
    /// Heave amplitude, m.
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude, rad.
    pub max_pitch_rad: Option<f64>,
    /// PTO force amplitude, N.
    pub max_pto_force_n: Option<f64>,
    /// Taut-tether margin m, N: `Some(m)` imposes |f| <= F_pre - m.
    pub taut_margin_n: Option<f64>,
}

impl Limits {
    /// No limits at all.
    pub fn none() -> Self {
        Self::default()
    }

    /// The paper's limits: heave amplitude 3 m (the buoy stays submerged,
    /// d = 3 m) and pitch amplitude 10 deg.
    pub fn paper() -> Self {
        Self {
            max_heave_m: Some(3.0),
            max_pitch_rad: Some(10f64.to_radians()),
            ..Self::default()
        }
    }

    /// Adds the taut-tether limit |f| <= F_pre - `margin_n`.
    pub fn with_taut_margin(self, margin_n: f64) -> Self {
        Self {
            taut_margin_n: Some(margin_n),
            ..self
        }
    }

    /// True when no limit is set.
    pub fn is_empty(&self) -> bool {
        self.entries(f64::INFINITY).is_empty()
    }

    /// Checks every amplitude and force limit is finite and > 0, and the taut
    /// margin is finite and in [0, F_pre) for pretension `pretension_n`.
    pub fn validate(&self, pretension_n: f64) -> Result<(), ConstrainedError> {
        let positive = |field: &'static str, v: Option<f64>| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(ConstrainedError::InvalidLimit {
                field,
                value: x,
                rule: "must be finite and > 0".into(),
            }),
            _ => Ok(()),
        };
        positive("max_stroke_m", self.max_stroke_m)?;
        positive("max_surge_m", self.max_surge_m)?;
        positive("max_heave_m", self.max_heave_m)?;
        positive("max_pitch_rad", self.max_pitch_rad)?;
        positive("max_pto_force_n", self.max_pto_force_n)?;
        if let Some(m) = self.taut_margin_n {
            if !(m.is_finite() && m >= 0.0 && m < pretension_n) {
                return Err(ConstrainedError::InvalidLimit {
                    field: "taut_margin_n",
                    value: m,
                    rule: format!(
                        "must be finite and in [0, F_pre) with pretension F_pre = {pretension_n:.6e} N"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The set limits as (name, bound) pairs, bounds in SI units (m, rad, N),
    /// in a fixed order. `pretension_n` turns the taut margin into a force.
    pub fn entries(&self, pretension_n: f64) -> Vec<(LimitName, f64)> {
        let mut out = Vec::new();
        let mut push = |name, v: Option<f64>| {
            if let Some(x) = v {
                out.push((name, x));
            }
        };
        push(LimitName::Stroke, self.max_stroke_m);
        push(LimitName::Surge, self.max_surge_m);
        push(LimitName::Heave, self.max_heave_m);
        push(LimitName::Pitch, self.max_pitch_rad);
        push(LimitName::PtoForce, self.max_pto_force_n);
        push(
            LimitName::Taut,
            self.taut_margin_n.map(|m| pretension_n - m),
        );
        out
    }
}

/// One limit's state at an optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitValue {
    /// Which limit.
    pub name: LimitName,
    /// The bound (m, rad or N).
    pub limit: f64,
    /// The constrained quantity at the optimum (same unit as `limit`).
    pub value: f64,
    /// value / limit (<= 1 when met).
    pub ratio: f64,
    /// Shadow price dP*/d(limit): watts per unit of the limit (W/m, W/rad,
    /// W/N), from the cone dual; 0 for an inactive limit. `None` where no
    /// dual exists (the passive design, a limit met implicitly).
    pub dual_w_per_unit: Option<f64>,
    /// Whether the limit binds (ratio >= 1 - active tolerance).
    pub active: bool,
}

/// Builds [`LimitValue`]s; `active_tol` is the relative tolerance for
/// "binds".
pub(crate) fn limit_value(
    name: LimitName,
    limit: f64,
    value: f64,
    dual: Option<f64>,
    active_tol: f64,
) -> LimitValue {
    let ratio = value / limit;
    LimitValue {
        name,
        limit,
        value,
        ratio,
        dual_w_per_unit: dual,
        active: ratio >= 1.0 - active_tol,
    }
}

/// Names of the active limits.
pub(crate) fn active_names(values: &[LimitValue]) -> Vec<LimitName> {
    values.iter().filter(|v| v.active).map(|v| v.name).collect()
}
