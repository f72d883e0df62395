//! Motion and force limits, and whether a design is admissible (SPEC
//! sections 9.2 and 9.8).
//!
//! A limit bounds the amplitude of one linear quantity of the response: a
//! real combination of the displacement phasors (possibly relative to the
//! incident free surface) or the PTO force. Two families share the type:
//!
//! - **physical admissibility**: the sphere's top stays below the free
//!   surface (`submerged`), its bottom above the sea bed (`off_bed`) and the
//!   tether taut (`taut`), each with a margin; on by default in studies
//!   ([`Limits::admissible`]);
//! - **engineering limits**: stroke, surge, heave, pitch and PTO force
//!   amplitudes, opt-in.
//!
//! In regular waves a limited quantity is the modulus of its phasor. In a sea
//! state it is a statistic of the Gaussian process ([`SeaStatistic`]).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::buoy::Buoy;
use crate::error::ModelError;
use crate::response::{PtoSettings, Response};
use crate::Complex;

/// Relative tolerance on "meets the limit": a value up to (1 + 1e-3) times
/// its limit is met (the constrained optimisers' feasibility tolerance).
pub const LIMIT_TOL: f64 = 1e-3;

/// Relative tolerance on "binds": value / limit >= 1 - 1e-5.
pub const ACTIVE_TOL: f64 = 1e-5;

/// Which limit a constraint is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitName {
    /// Tether stroke amplitude |dL| (dL = X_z + r sin(alpha) X_theta), m.
    Stroke,
    /// Surge amplitude |X_x| (watch circle), m.
    Surge,
    /// Heave amplitude |X_z|, m.
    Heave,
    /// Pitch amplitude |X_theta|, rad.
    Pitch,
    /// PTO force amplitude |f|, N.
    PtoForce,
    /// Taut tether: |f| <= F_pre - margin, N.
    Taut,
    /// Hull under the free surface: the heave of the sphere's top relative to
    /// the incident surface above its centre, |X_z - eta|, at most
    /// d - margin (d the submergence of the top), m.
    Submerged,
    /// Hull off the sea bed: |X_z| at most h - d - 2 r - margin, m (finite
    /// depth only).
    OffBed,
}

impl LimitName {
    /// The name used in reports and JSON: `stroke`, `surge`, `heave`,
    /// `pitch`, `pto_force`, `taut`, `submerged`, `off_bed`.
    pub fn as_str(self) -> &'static str {
        match self {
            LimitName::Stroke => "stroke",
            LimitName::Surge => "surge",
            LimitName::Heave => "heave",
            LimitName::Pitch => "pitch",
            LimitName::PtoForce => "pto_force",
            LimitName::Taut => "taut",
            LimitName::Submerged => "submerged",
            LimitName::OffBed => "off_bed",
        }
    }

    /// Whether the limit bounds a motion amplitude (as opposed to a force).
    pub fn is_amplitude(self) -> bool {
        matches!(self.map(0.0), LimitMap::Motion { .. })
    }

    /// Whether the limit is one of physical admissibility (the hull stays
    /// submerged and off the bed, the tether taut).
    pub fn is_physical(self) -> bool {
        matches!(
            self,
            LimitName::Taut | LimitName::Submerged | LimitName::OffBed
        )
    }

    /// This limit's map, for the pitch lever r sin(alpha) of the tether.
    pub fn map(self, lever_m: f64) -> LimitMap {
        let motion = |row| LimitMap::Motion {
            row,
            relative_to_surface: false,
        };
        match self {
            LimitName::Stroke => motion([0.0, 1.0, lever_m]),
            LimitName::Surge => motion([1.0, 0.0, 0.0]),
            LimitName::Heave | LimitName::OffBed => motion([0.0, 1.0, 0.0]),
            LimitName::Pitch => motion([0.0, 0.0, 1.0]),
            LimitName::Submerged => LimitMap::Motion {
                row: [0.0, 1.0, 0.0],
                relative_to_surface: true,
            },
            LimitName::PtoForce | LimitName::Taut => LimitMap::Force,
        }
    }
}

impl std::fmt::Display for LimitName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The linear map whose modulus a limit bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitMap {
    /// |c . X - s eta| for the displacement phasors X (surge m, heave m,
    /// pitch rad), a real row c, and s = 1 when relative to the incident
    /// surface elevation eta = A_w above the centre (exp(+j omega t), crest
    /// over the centre at t = 0), else 0. In velocities u = j omega X:
    /// |c . u - s j omega A_w| / omega.
    Motion {
        /// The real combination c of (surge, heave, pitch).
        row: [f64; 3],
        /// Whether the incident surface elevation is subtracted.
        relative_to_surface: bool,
    },
    /// The PTO force amplitude |f| along the tether.
    Force,
}

impl LimitMap {
    /// c . v for the row `c` and phasors `v` (velocities or displacements);
    /// terms with c_i = 0 are left out.
    pub fn combine(c: &[f64; 3], v: &Vector3<Complex>) -> Complex {
        c.iter()
            .zip(v.iter())
            .filter(|(c, _)| **c != 0.0)
            .map(|(&c, &v)| v * c)
            .reduce(|a, b| a + b)
            .unwrap_or_default()
    }

    /// The velocity-phasor offset subtracted from c . u: j omega A_w when
    /// relative to the surface, else 0.
    pub fn velocity_offset(&self, omega_rad_s: f64, wave_amplitude_m: f64) -> Complex {
        match self {
            LimitMap::Motion {
                relative_to_surface: true,
                ..
            } => Complex::new(0.0, omega_rad_s * wave_amplitude_m),
            _ => Complex::new(0.0, 0.0),
        }
    }

    /// The limited phasor of one regular component: c . X - s A_w for a
    /// motion limit (X the displacements), `force_n` for a force limit.
    pub fn phasor(
        &self,
        displacement: &Vector3<Complex>,
        wave_amplitude_m: f64,
        force_n: Complex,
    ) -> Complex {
        match self {
            LimitMap::Motion {
                row,
                relative_to_surface,
            } => {
                let s = if *relative_to_surface {
                    wave_amplitude_m
                } else {
                    0.0
                };
                Self::combine(row, displacement) - s
            }
            LimitMap::Force => force_n,
        }
    }
}

/// Amplitude, force and admissibility limits. `None` means unlimited. All
/// amplitudes are of the phasors (half the peak-to-peak excursion).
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
    /// Surface margin m, m: `Some(m)` imposes |X_z - eta| <= d - m (the top
    /// of the sphere stays at least m under the incident surface).
    pub surface_margin_m: Option<f64>,
    /// Bed margin m, m: `Some(m)` imposes |X_z| <= h - d - 2 r - m (ignored
    /// in deep water).
    pub bed_margin_m: Option<f64>,
}

impl Limits {
    /// No limits at all (unconstrained linear theory).
    pub fn none() -> Self {
        Self::default()
    }

    /// Physical admissibility with zero margins: the hull stays submerged
    /// and off the bed, the tether taut.
    pub fn admissible() -> Self {
        Self {
            taut_margin_n: Some(0.0),
            surface_margin_m: Some(0.0),
            bed_margin_m: Some(0.0),
            ..Self::default()
        }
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
        *self == Self::default()
    }

    /// Checks every amplitude and force limit is finite and > 0, the taut
    /// margin in [0, F_pre), the surface margin in [0, d) and the bed margin
    /// in [0, h - d - 2 r) for `buoy`.
    pub fn validate(&self, buoy: &Buoy) -> Result<(), ModelError> {
        let positive = |field: &'static str, v: Option<f64>| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(ModelError::InvalidInput {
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
        let margin = |field: &'static str, v: Option<f64>, room: f64, what: &str| match v {
            Some(m) if !(m.is_finite() && m >= 0.0 && m < room) => Err(ModelError::InvalidInput {
                field,
                value: m,
                rule: format!(
                    "must be finite and in [0, {what} = {})",
                    crate::error::Shown(room)
                ),
            }),
            _ => Ok(()),
        };
        margin(
            "taut_margin_n",
            self.taut_margin_n,
            buoy.pretension_n,
            "the pretension F_pre, N",
        )?;
        margin(
            "surface_margin_m",
            self.surface_margin_m,
            buoy.spec.submergence_m,
            "the submergence d of the sphere's top, m",
        )?;
        if let Some(gap) = bed_gap_m(buoy) {
            margin(
                "bed_margin_m",
                self.bed_margin_m,
                gap,
                "the room under the sphere h - d - 2r, m",
            )?;
        }
        Ok(())
    }

    /// The set limits as (name, bound) pairs, bounds in SI units (m, rad, N),
    /// in a fixed order, for `buoy` (the margins become bounds; the bed
    /// limit is left out in deep water).
    pub fn entries(&self, buoy: &Buoy) -> Vec<(LimitName, f64)> {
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
            self.taut_margin_n.map(|m| buoy.pretension_n - m),
        );
        push(
            LimitName::Submerged,
            self.surface_margin_m.map(|m| buoy.spec.submergence_m - m),
        );
        push(
            LimitName::OffBed,
            self.bed_margin_m
                .and_then(|m| bed_gap_m(buoy).map(|gap| gap - m)),
        );
        out
    }
}

/// The room between the sphere's bottom and the bed at rest, h - d - 2 r
/// (`None` in deep water).
pub fn bed_gap_m(buoy: &Buoy) -> Option<f64> {
    let h = buoy.spec.water_depth.metres();
    h.is_finite()
        .then(|| h - buoy.spec.submergence_m - 2.0 * buoy.radius_m())
}

/// One limit's state at a design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitValue {
    /// Which limit.
    pub name: LimitName,
    /// The bound (m, rad or N).
    pub limit: f64,
    /// The limited quantity at the design (same unit as `limit`).
    pub value: f64,
    /// value / limit (<= 1 when met).
    pub ratio: f64,
    /// Shadow price dP*/d(limit): watts per unit of the limit (W/m, W/rad,
    /// W/N), from the cone dual; 0 for an inactive limit. `None` where no
    /// dual exists (a passive design, a limit met implicitly, a check);
    /// left out of JSON then.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dual_w_per_unit: Option<f64>,
    /// Whether the limit binds (ratio >= 1 - [`ACTIVE_TOL`]).
    pub active: bool,
}

impl LimitValue {
    /// A limit's state with no dual.
    pub fn new(name: LimitName, limit: f64, value: f64) -> Self {
        let ratio = value / limit;
        Self {
            name,
            limit,
            value,
            ratio,
            dual_w_per_unit: None,
            active: ratio >= 1.0 - ACTIVE_TOL,
        }
    }

    /// Whether the limit is met (ratio <= 1 + [`LIMIT_TOL`]).
    pub fn met(&self) -> bool {
        self.ratio <= 1.0 + LIMIT_TOL
    }
}

/// Whether a design meets its limits, and by how much it misses those it
/// does not.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Admissibility {
    /// Every limit met (within [`LIMIT_TOL`]).
    pub admissible: bool,
    /// Each limit checked, with its value and bound.
    pub checks: Vec<LimitValue>,
    /// The names of the limits not met.
    pub violated: Vec<LimitName>,
}

impl Admissibility {
    /// The verdict over `checks`.
    pub fn of(checks: Vec<LimitValue>) -> Self {
        let violated: Vec<LimitName> = checks.iter().filter(|c| !c.met()).map(|c| c.name).collect();
        Self {
            admissible: violated.is_empty(),
            checks,
            violated,
        }
    }

    /// The largest relative violation max(0, value / limit - 1).
    pub fn violation(&self) -> f64 {
        self.checks
            .iter()
            .map(|c| (c.ratio - 1.0).max(0.0))
            .fold(0.0, f64::max)
    }
}

/// The limits of `limits` at one regular-wave design: `response` of `buoy`
/// with `pto` (the PTO force is (B + K / (j omega)) dL_dot).
pub fn regular_checks(
    buoy: &Buoy,
    limits: &Limits,
    response: &Response,
    pto: &PtoSettings,
) -> Admissibility {
    let w = response.omega_rad_s;
    let z_pto = Complex::new(pto.damping_n_s_m, -pto.stiffness_n_m / w);
    let force = z_pto * response.tether_velocity_m_s;
    let lever = buoy.pitch_lever_m();
    Admissibility::of(
        limits
            .entries(buoy)
            .into_iter()
            .map(|(name, limit)| {
                let v = name
                    .map(lever)
                    .phasor(&response.displacement, response.wave_amplitude_m, force)
                    .norm();
                LimitValue::new(name, limit, v)
            })
            .collect(),
    )
}

/// Which statistic of a Gaussian sea-state response a limit bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaStatistic {
    /// The significant amplitude 2 sigma (half the 4 sigma significant
    /// double amplitude; the mean of the highest third of Rayleigh
    /// amplitudes is 2.0 sigma to 0.1 %).
    Significant,
    /// The most probable largest amplitude in `duration_s` seconds,
    /// sigma sqrt(2 ln N) with N = duration / Tz the number of
    /// zero up-crossings (Tz = 2 pi sigma / sigma_dot of the quantity
    /// itself), N at least 2 (default: 3 hours).
    MostProbableMaximum {
        /// The exposure, s (>= 60).
        duration_s: f64,
    },
}

impl Default for SeaStatistic {
    fn default() -> Self {
        SeaStatistic::MostProbableMaximum {
            duration_s: 3.0 * 3600.0,
        }
    }
}

impl SeaStatistic {
    /// Checks a duration is finite and >= 60 s.
    pub fn validate(&self) -> Result<(), ModelError> {
        match *self {
            SeaStatistic::Significant => Ok(()),
            SeaStatistic::MostProbableMaximum { duration_s } => {
                if duration_s.is_finite() && duration_s >= 60.0 {
                    Ok(())
                } else {
                    Err(ModelError::InvalidInput {
                        field: "statistic.duration_s",
                        value: duration_s,
                        rule: "must be finite and >= 60 s".into(),
                    })
                }
            }
        }
    }

    /// The statistic of a zero-mean Gaussian process with standard deviation
    /// `sigma` and derivative standard deviation `sigma_dot`.
    pub fn amplitude(&self, sigma: f64, sigma_dot: f64) -> f64 {
        match *self {
            SeaStatistic::Significant => 2.0 * sigma,
            SeaStatistic::MostProbableMaximum { duration_s } => {
                if sigma <= 0.0 || sigma_dot <= 0.0 {
                    return 0.0;
                }
                let tz = 2.0 * std::f64::consts::PI * sigma / sigma_dot;
                let n = (duration_s / tz).max(2.0);
                sigma * (2.0 * n.ln()).sqrt()
            }
        }
    }
}
