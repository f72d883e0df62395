//! The study file as written on disk: serde wire types. The file is one flat
//! JSON object: the common sections below ([`CommonFile`]) plus the fields of
//! its `kind` (each kind's wire type lives in its folder under
//! `crate::kinds`). Unknown fields are rejected for both parts, with the
//! JSON path, line and column of the offender. The study module turns the
//! wire types into domain types that hold no wire types.
//!
//! Units are in the field names; angles in files are degrees (`_deg`).

mod limits;
mod locate;
pub(crate) mod parameters;
pub(crate) mod ranges;
pub(crate) mod schema;

use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::error::{JsonPath, StudyError};
pub use limits::{LimitsWire, StatisticWire};
pub(crate) use locate::locate;
pub use ranges::MAX_OMEGA_RAD_S;
use ranges::{frequency_values, positive};

/// The kinds of study (the `kind` field of a study file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// Hydrodynamic coefficients of each buoy's sphere at each frequency.
    Hydro,
    /// Given designs evaluated at each frequency, for each buoy.
    Evaluate,
    /// K and B optimised at each tether length and frequency (paper 5.1).
    TetherSweep,
    /// K, B and L optimised at each frequency (paper 5.2).
    FrequencySweep,
    /// A frequency sweep (or a site's sea states) for every point of a
    /// parameter grid.
    DesignSweep,
    /// K, B and L optimised per irregular sea state of an (Hs, T) grid;
    /// power matrix and annual energy (see `sea_states`).
    SeaStates,
    /// Time-domain simulation (exact tether, quadratic drag) of designs at
    /// several wave amplitudes, compared with the frequency-domain model.
    TimeDomainCheck,
    /// The best design over continuous design variables for a band or a
    /// site under the limits, or a Pareto front against a cost proxy.
    DesignOptimisation,
}

impl StudyKind {
    /// The name as written in study files, e.g. `frequency_sweep`.
    pub fn wire_name(self) -> String {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    /// Every kind, in declaration order (from the schema of the enum, so
    /// the list cannot fall out of step with it).
    pub fn all() -> Vec<StudyKind> {
        let schema = serde_json::to_value(schemars::schema_for!(StudyKind)).unwrap_or_default();
        let names: Vec<serde_json::Value> = schema
            .get("oneOf")
            .and_then(|v| v.as_array())
            .map(|variants| {
                variants
                    .iter()
                    .filter_map(|v| v.get("const").or_else(|| v.get("enum")?.get(0)))
                    .cloned()
                    .collect()
            })
            .or_else(|| schema.get("enum").and_then(|v| v.as_array()).cloned())
            .unwrap_or_default();
        names
            .into_iter()
            .filter_map(|n| serde_json::from_value(n).ok())
            .collect()
    }
}

impl std::fmt::Display for StudyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.wire_name())
    }
}

/// The schema version this build reads.
pub const SCHEMA_VERSION: u32 = 1;

/// Largest study file accepted, bytes: far above any real study (the
/// largest shipped one is a few KB), low enough that a wrong path such as
/// a device file cannot exhaust memory.
pub const MAX_STUDY_BYTES: u64 = 16 * 1024 * 1024;

/// The sections every study file has, whatever its kind.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CommonFile {
    /// Must equal the version this build reads (1).
    #[schemars(extend("const" = SCHEMA_VERSION))]
    pub schema_version: u32,
    /// Short name, used in output files (not blank).
    #[schemars(extend("pattern" = "\\S"))]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// What to compute for each case.
    pub kind: StudyKind,
    /// Fluid constants (default rho = 1025 kg/m^3, g = 9.81 m/s^2).
    #[serde(default)]
    pub environment: EnvironmentWire,
    /// Buoys, each a preset with optional overrides (default: the paper's SPAMD).
    #[serde(default = "default_buoys")]
    #[schemars(extend("minItems" = 1))]
    pub buoys: Vec<BuoyWire>,
    /// Wave frequencies, rad/s. Required by every kind except sea states
    /// (and annual-energy design sweeps) with the default converged
    /// quadrature, which choose their own spectral components.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(transform = frequency_values)]
    pub frequencies: Option<ValuesWire>,
    /// Wave amplitude, drag and depth-factor options.
    #[serde(default)]
    pub wave: WaveWire,
    /// Hydrodynamic coefficient source.
    #[serde(default)]
    pub hydro: HydroWire,
    /// Optimiser options and tether bounds.
    #[serde(default)]
    pub optimiser: OptimiserWire,
    /// Physical admissibility (default on) and engineering limits.
    #[serde(default)]
    pub limits: LimitsWire,
}

/// Top-level keys of [`CommonFile`] (a test keeps this in step with the
/// struct); every other key belongs to the kind.
pub(crate) const COMMON_KEYS: &[&str] = &[
    "schema_version",
    "name",
    "description",
    "kind",
    "environment",
    "buoys",
    "frequencies",
    "wave",
    "hydro",
    "optimiser",
    "limits",
];

/// A study file split into its common part and the raw fields of its kind.
#[derive(Debug, Clone)]
pub(crate) struct SplitFile {
    /// The common sections.
    pub common: CommonFile,
    /// The remaining top-level fields, for the kind to parse.
    pub kind_fields: Map<String, Value>,
}

/// Parses the file's JSON and its common sections, with the JSON path,
/// line and column of any error. Text after the JSON value is an error.
pub(crate) fn parse_common(text: &str, file: &str) -> Result<SplitFile, StudyError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Value::Object(mut map) = parse_json(text, file)? else {
        return Err(StudyError::Parse {
            file: file.to_string(),
            path: "$".into(),
            line: 1,
            column: 1,
            message: "a study file is one JSON object".into(),
        });
    };
    let kind_fields: Map<String, Value> = map
        .keys()
        .filter(|k| !COMMON_KEYS.contains(&k.as_str()))
        .cloned()
        .collect::<Vec<_>>()
        .into_iter()
        .filter_map(|k| map.remove_entry(&k))
        .collect();
    let common = from_value::<CommonFile>(Value::Object(map), text, file)?;
    Ok(SplitFile {
        common,
        kind_fields,
    })
}

/// Parses `text` as one JSON value, duplicate keys refused, with the JSON
/// path, line and column of any syntax error; text after it is an error.
fn parse_json(text: &str, file: &str) -> Result<Value, StudyError> {
    let syntax = |path: String, inner: serde_json::Error| StudyError::Parse {
        file: file.to_string(),
        path: if path == "." { "$".into() } else { path },
        line: inner.line(),
        column: inner.column(),
        message: serde_message(&inner),
    };
    let mut de = serde_json::Deserializer::from_str(text);
    let strict: Strict = serde_path_to_error::deserialize(&mut de)
        .map_err(|err| syntax(err.path().to_string(), err.into_inner()))?;
    de.end().map_err(|e| syntax("$".into(), e))?;
    Ok(strict.0)
}

/// Parses `text` (named `file` in errors) as one `T`, with the errors of a
/// study file: syntax, duplicate and unknown keys, wrong types, each with
/// its JSON path, line and column.
pub(crate) fn parse_object<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, StudyError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    from_value(parse_json(text, file)?, text, file)
}

/// A JSON value read with duplicate keys refused at any depth (serde_json's
/// own map keeps the last silently, so `"name"` given twice would pass).
struct Strict(Value);

impl<'de> Deserialize<'de> for Strict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(StrictVisitor).map(Strict)
    }
}

struct StrictVisitor;

impl<'de> serde::de::Visitor<'de> for StrictVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(Strict(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format!(
                    "duplicate field `{key}` (given twice; one would silently win)"
                )));
            }
            let Strict(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Deserialises a kind's wire type from its fields, located in `text`.
pub(crate) fn parse_kind<W: DeserializeOwned>(
    fields: &Map<String, Value>,
    kind: StudyKind,
    text: &str,
    file: &str,
) -> Result<W, StudyError> {
    from_value::<W>(Value::Object(fields.clone()), text, file).map_err(|e| match e {
        StudyError::Parse {
            file,
            path,
            line,
            column,
            message,
        } if message.starts_with("unknown field") => StudyError::Parse {
            file,
            path,
            line,
            column,
            message: format!(
                "{message} (fields of a {} study); the common fields are {}",
                kind.wire_name(),
                COMMON_KEYS.join(", ")
            ),
        },
        StudyError::Parse {
            file,
            path,
            line,
            column,
            message,
        } if message.starts_with("missing field") && path == "$" => {
            let field = message.split('`').nth(1).unwrap_or_default().to_string();
            StudyError::Parse {
                file,
                path,
                line,
                column,
                message: format!(
                    "{message}: a {} study needs a {field} section",
                    kind.wire_name()
                ),
            }
        }
        other => other,
    })
}

/// Deserialises `value`, locating any error at its path in `text`.
fn from_value<T: DeserializeOwned>(value: Value, text: &str, file: &str) -> Result<T, StudyError> {
    serde_path_to_error::deserialize::<_, T>(value).map_err(|err| {
        let mut path = JsonPath::default();
        for segment in err.path().iter() {
            use serde_path_to_error::Segment;
            match segment {
                Segment::Seq { index } => path = path.index(*index),
                Segment::Map { key } => path = path.key(key),
                Segment::Enum { variant } => path = path.key(variant),
                Segment::Unknown => {}
            }
        }
        // An unknown field is located at the key itself, one level down.
        let message = serde_message(err.inner());
        let unknown = message
            .strip_prefix("unknown field `")
            .and_then(|rest| rest.split('`').next());
        let at = match unknown {
            Some(k) if path.to_string().rsplit('.').next() != Some(k) => path.key(k),
            _ => path.clone(),
        };
        let (line, column) = locate(text, &at).unwrap_or((0, 0));
        StudyError::Parse {
            file: file.to_string(),
            path: path.to_string(),
            line,
            column,
            message,
        }
    })
}

/// serde_json's message without its own " at line L column C" suffix.
fn serde_message(e: &serde_json::Error) -> String {
    e.to_string()
        .split(" at line ")
        .next()
        .unwrap_or_default()
        .to_string()
}

/// A kind without fields of its own.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoFields {}

/// One PTO design (K, B, L), as `evaluate` and `time_domain_check` take them.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PtoWire {
    /// PTO stiffness, N/m.
    #[schemars(extend("minimum" = -spamd_model::error::ranges::MAX_PTO_STIFFNESS_N_M, "maximum" = spamd_model::error::ranges::MAX_PTO_STIFFNESS_N_M))]
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m (>= 0).
    #[schemars(extend("minimum" = 0, "maximum" = spamd_model::error::ranges::MAX_PTO_DAMPING_N_S_M))]
    pub pto_damping_n_s_m: f64,
    /// Tether length, m (at least a millimetre, at most the room under the buoy).
    #[schemars(extend("minimum" = spamd_model::error::ranges::MIN_TETHER_LENGTH_M))]
    pub tether_length_m: f64,
}

fn default_buoys() -> Vec<BuoyWire> {
    vec![BuoyWire::default()]
}

/// serde default of flags that are on unless turned off.
pub(crate) fn default_true() -> bool {
    true
}

/// A list of values, or a range.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ValuesWire {
    /// Explicit values (at least one).
    List(#[schemars(extend("minItems" = 1))] Vec<f64>),
    /// `count` values from `from` to `to` inclusive.
    Range(RangeWire),
}

/// An inclusive range of `count` values.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RangeWire {
    /// First value.
    pub from: f64,
    /// Last value (inclusive).
    pub to: f64,
    /// Number of values (>= 1; 1 gives `from`).
    #[schemars(extend("minimum" = 1))]
    pub count: usize,
    /// Linear (default) or geometric spacing.
    #[serde(default)]
    pub spacing: Spacing,
}

/// Spacing of a range.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal steps.
    #[default]
    Linear,
    /// Equal ratios (both ends > 0).
    Geometric,
}

/// Fluid constants.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentWire {
    /// Water density, kg/m^3.
    #[serde(default = "default_rho")]
    #[schemars(extend("minimum" = spamd_model::error::ranges::RHO_KG_M3.0, "maximum" = spamd_model::error::ranges::RHO_KG_M3.1))]
    pub rho_kg_m3: f64,
    /// Gravity, m/s^2.
    #[serde(default = "default_g")]
    #[schemars(extend("minimum" = spamd_model::error::ranges::G_M_S2.0, "maximum" = spamd_model::error::ranges::G_M_S2.1))]
    pub g_m_s2: f64,
}

fn default_rho() -> f64 {
    spamd_model::environment::DEFAULT_RHO_KG_M3
}

fn default_g() -> f64 {
    spamd_model::environment::DEFAULT_G_M_S2
}

impl Default for EnvironmentWire {
    fn default() -> Self {
        Self {
            rho_kg_m3: default_rho(),
            g_m_s2: default_g(),
        }
    }
}

/// Buoy presets.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BuoyPresetWire {
    /// The paper's Table 1 SPAMD.
    #[default]
    Spamd,
    /// The paper's generic buoy (uniform mass).
    Generic,
}

/// A buoy: a preset, with any field overridden.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BuoyWire {
    /// Label in outputs (default: the preset's name).
    #[serde(default)]
    pub name: Option<String>,
    /// Base preset (default spamd).
    #[serde(default)]
    pub preset: BuoyPresetWire,
    /// Sphere radius, m.
    #[serde(default)]
    #[schemars(extend("minimum" = spamd_model::error::ranges::RADIUS_M.0, "maximum" = spamd_model::error::ranges::RADIUS_M.1))]
    pub radius_m: Option<f64>,
    /// Top of sphere to free surface, m (> 0).
    #[serde(default)]
    #[schemars(transform = positive)]
    pub submergence_m: Option<f64>,
    /// Water depth, m; a number or the string "inf".
    #[serde(default)]
    pub water_depth_m: Option<DepthWire>,
    /// Weight-to-buoyancy ratio, in (0, 1).
    #[serde(default)]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub weight_to_buoyancy: Option<f64>,
    /// m1 / m2 (> 0); ignored for a uniform buoy.
    #[serde(default)]
    #[schemars(transform = positive)]
    pub mass_ratio: Option<f64>,
    /// Offset-mass position.
    #[serde(default)]
    pub offset: Option<OffsetWire>,
    /// Morison drag coefficient (>= 0).
    #[serde(default)]
    #[schemars(extend("minimum" = 0, "maximum" = spamd_model::error::ranges::MAX_DRAG_COEFFICIENT))]
    pub drag_coefficient: Option<f64>,
}

/// A water depth: metres, or `"inf"` for deep water.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum DepthWire {
    /// Finite depth, m (> 0).
    Metres(#[schemars(transform = positive)] f64),
    /// The string "inf" (no other string).
    Infinite(#[schemars(extend("const" = "inf"))] String),
}

/// Offset-mass position: uniform (no offset mass), polar (radius + angle,
/// positive below the centre) or body coordinates (z up).
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum OffsetWire {
    /// Mass spread uniformly over the shell (the generic buoy).
    Uniform,
    /// Offset radius and angle (degrees, positive below the centre).
    Polar {
        /// Offset radius r_gy, m (>= 0, at most the sphere radius).
        #[schemars(extend("minimum" = 0))]
        radius_m: f64,
        /// Offset angle phi, degrees from +x, positive below the centre.
        angle_deg: f64,
    },
    /// Body coordinates of the offset mass, m (z up).
    Body {
        /// x2, m.
        x_m: f64,
        /// z2, m.
        z_m: f64,
    },
}

/// Drag linearisations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DragWire {
    /// The paper's (c = 1).
    #[default]
    Amplitude,
    /// Equal energy per cycle (c = 8 / (3 pi)).
    Lorentz,
    /// No drag.
    Off,
}

/// D(kh) options.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DepthFactorWire {
    /// tanh(kh)(1 + 2kh / sinh 2kh).
    #[default]
    GroupVelocity,
    /// The paper's 1 - e^{-2kh}.
    Paper,
}

/// The wave and its options.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaveWire {
    /// Wave amplitude, m (default 0.1).
    #[serde(default = "default_amplitude")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = spamd_model::error::ranges::MAX_WAVE_AMPLITUDE_M))]
    pub amplitude_m: f64,
    /// Drag linearisation (default amplitude).
    #[serde(default)]
    pub drag: DragWire,
    /// Drag fixed-point relative tolerance, in (0, 0.1) (default 1e-8).
    #[serde(default = "default_drag_tol")]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 0.1))]
    pub drag_tol: f64,
    /// D(kh) option (default group_velocity).
    #[serde(default)]
    pub depth_factor: DepthFactorWire,
}

fn default_amplitude() -> f64 {
    0.1
}

fn default_drag_tol() -> f64 {
    1e-8
}

impl Default for WaveWire {
    fn default() -> Self {
        Self {
            amplitude_m: default_amplitude(),
            drag: DragWire::default(),
            drag_tol: default_drag_tol(),
            depth_factor: DepthFactorWire::default(),
        }
    }
}

/// Hydrodynamic coefficient sources.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum HydroSourceWire {
    /// Multipole method (default).
    #[default]
    Multipole,
    /// The bundled panel table of the paper's geometry (0.2-2 rad/s only).
    PaperPanel,
    /// WAMIT `.1` and `.3` files of the buoys' sphere (see `wamit`),
    /// interpolated over their frequency range.
    Wamit,
    /// A NetCDF file in Capytaine's layout of the buoys' sphere (see
    /// `capytaine`), interpolated over its frequency range.
    Capytaine,
}

/// WAMIT output files (as `spamd hydro --wamit`, WAMIT or a panel code
/// write them: length scale 1 m, exp(-i omega t) phases converted),
/// relative to the study file's folder. A run copies them into its
/// folder's `inputs/`.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WamitFilesWire {
    /// The `.1` file (added mass and damping).
    pub dot1: String,
    /// The `.3` file (excitation).
    pub dot3: String,
}

/// Hydrodynamics options.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HydroWire {
    /// Source (default multipole).
    #[serde(default)]
    pub source: HydroSourceWire,
    /// Multipole relative tolerance, in (0, 1e-2) (default 1e-8).
    #[serde(default = "default_hydro_tol")]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1e-2))]
    pub rel_tol: f64,
    /// The files of the `wamit` source.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wamit: Option<WamitFilesWire>,
    /// The NetCDF file of the `capytaine` source (NetCDF-3 or NetCDF-4, as
    /// Capytaine's `export_dataset` or `spamd hydro --netcdf` write it; the
    /// sphere centre at x = y = 0), relative to the study file's folder. A
    /// run copies it into its folder's `inputs/`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capytaine: Option<String>,
}

fn default_hydro_tol() -> f64 {
    1e-8
}

impl Default for HydroWire {
    fn default() -> Self {
        Self {
            source: HydroSourceWire::default(),
            rel_tol: default_hydro_tol(),
            wamit: None,
            capytaine: None,
        }
    }
}

/// Optimisation methods.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MethodWire {
    /// Damped Newton on finite differences (default).
    #[default]
    Newton,
    /// Nelder-Mead.
    NelderMead,
    /// L-BFGS.
    Lbfgs,
}

/// Optimiser options.
#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OptimiserWire {
    /// Local method.
    #[serde(default)]
    pub method: MethodWire,
    /// Lower tether bound, m (default: the buoy radius).
    #[serde(default)]
    #[schemars(transform = positive)]
    pub tether_min_m: Option<f64>,
    /// Upper tether bound, m (default: 9 radii, capped by the room under the buoy).
    #[serde(default)]
    #[schemars(transform = positive)]
    pub tether_max_m: Option<f64>,
    /// Regime tolerance on |omega_n / omega - 1| (default 0.1).
    #[serde(default)]
    #[schemars(transform = positive)]
    pub regime_tol: Option<f64>,
}

/// One swept design parameter: the name of a design parameter (the
/// schema lists them) and its values.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParameterWire {
    /// Which parameter, e.g. `buoy.radius_m`.
    #[schemars(schema_with = "parameters::name_schema")]
    pub name: String,
    /// Its values.
    pub values: ValuesWire,
}
