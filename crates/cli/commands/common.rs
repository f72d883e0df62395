//! Options shared by several subcommands: the buoy (a preset or a study's
//! buoy object, any design parameter overridden by a flag), the wave
//! (frequency, amplitude, drag, depth factor), the coefficient source, and
//! the checks of numeric flags. Flags carry the study file's names, units
//! dropped (`radius_m` is `--radius`); `--help` gives the units.

use std::path::PathBuf;
use std::sync::Arc;

use serde_json::{Map, Value};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::hydro::wamit::read_wamit;
use spamd_model::sea::SeaDragModel;
use spamd_model::{
    Buoy, BuoySpec, DepthFactor, DragModel, Environment, HydroCoefficients, HydroSource,
    HydroTable, MassDistribution, ModelError, OffsetPosition, WaterDepth,
};
use spamd_study::StudyError;

use super::CliError;

/// The paper's buoy presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BuoyPreset {
    /// The SPAMD of the paper's Table 1.
    Spamd,
    /// The paper's generic buoy: same hull and mass, mass spread uniformly.
    Generic,
}

impl BuoyPreset {
    /// The preset's name as the flag (and a study's `preset`) takes it.
    pub fn name(self) -> &'static str {
        match self {
            BuoyPreset::Spamd => "spamd",
            BuoyPreset::Generic => "generic",
        }
    }
}

/// The buoy: a preset or a study's buoy object, with any design parameter
/// overridden by a flag (a study's buoy field names, units dropped).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct BuoyArgs {
    /// Base buoy (study: `preset`) [default: spamd, or the preset of
    /// --buoy-file]. The flags below override its design parameters.
    #[arg(long, value_enum)]
    pub buoy: Option<BuoyPreset>,
    /// A study's buoy object as a JSON file: one entry of a study's
    /// `buoys`, e.g. {"preset": "spamd", "radius_m": 6}, with the study's
    /// rules and errors. The flags below override its fields.
    #[arg(long, value_name = "FILE")]
    pub buoy_file: Option<PathBuf>,
    /// Sphere radius r, m (study: `radius_m`).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Submergence d: depth of the top of the sphere below the still water
    /// surface, m; the centre is d + r deep (study: `submergence_m`).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub submergence: Option<f64>,
    /// Water depth h, m, or `inf` for deep water (study: `water_depth_m`).
    #[arg(long, value_name = "M|inf", allow_hyphen_values = true)]
    pub water_depth: Option<String>,
    /// Weight-to-buoyancy ratio m / (rho V), in (0, 1) (study:
    /// `weight_to_buoyancy`).
    #[arg(long, value_name = "RATIO", allow_hyphen_values = true)]
    pub weight_to_buoyancy: Option<f64>,
    /// Mass ratio m1 / m2 of the hull to the offset mass, > 0 (study:
    /// `mass_ratio`).
    #[arg(long, value_name = "RATIO", allow_hyphen_values = true)]
    pub mass_ratio: Option<f64>,
    /// Offset-mass radius r_gy from the sphere centre, m (study:
    /// `offset.polar.radius_m`; the angle stays the base buoy's).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub offset_radius: Option<f64>,
    /// Offset-mass angle phi, degrees from +x, positive below the centre
    /// (study: `offset.polar.angle_deg`; the radius stays the base buoy's).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub offset_angle_deg: Option<f64>,
    /// Mass spread uniformly over the shell, no offset mass (study:
    /// `"offset": "uniform"`).
    #[arg(long, conflicts_with_all = ["offset_radius", "offset_angle_deg"])]
    pub uniform_mass: bool,
    /// Morison drag coefficient C_D, >= 0 (study: `drag_coefficient`).
    #[arg(long, value_name = "CD", allow_hyphen_values = true)]
    pub drag_coefficient: Option<f64>,
}

/// A buoy resolved from [`BuoyArgs`].
pub struct ResolvedBuoy {
    /// The validated buoy.
    pub buoy: Buoy,
    /// Its label: the buoy file's `name`, else the base preset's name.
    pub name: String,
}

/// The study key behind each buoy flag, for errors that name the flag.
const BUOY_FLAGS: &[(&str, &str)] = &[
    ("preset", "--buoy"),
    ("radius_m", "--radius"),
    ("submergence_m", "--submergence"),
    ("water_depth_m", "--water-depth"),
    ("weight_to_buoyancy", "--weight-to-buoyancy"),
    ("mass_ratio", "--mass-ratio"),
    (
        "offset",
        "--offset-radius / --offset-angle-deg / --uniform-mass",
    ),
    ("drag_coefficient", "--drag-coefficient"),
];

impl BuoyArgs {
    /// The buoy these flags describe, validated by a study's rules. Errors
    /// name the flag (or the buoy file's field), the value and the rule.
    pub fn resolve(&self) -> Result<ResolvedBuoy, CliError> {
        let env = Environment::default();
        let file = match &self.buoy_file {
            Some(path) => Some((
                path.display().to_string(),
                std::fs::read_to_string(path).map_err(|e| {
                    CliError::Input(format!(
                        "--buoy-file {}: cannot be read ({e})",
                        path.display()
                    ))
                })?,
            )),
            None => None,
        };
        let mut object = Map::new();
        if let Some((name, text)) = &file {
            let alone = spamd_study::parse_buoy(text, name, env);
            match alone {
                // Flags cannot mend a file that is not a buoy object.
                Err(e @ StudyError::Parse { .. }) => return Err(buoy_file_error(e)),
                Err(e) if !self.any_override() => return Err(buoy_file_error(e)),
                Ok(buoy) if !self.any_override() => {
                    let object: Map<String, Value> =
                        serde_json::from_str(text.trim_start_matches('\u{feff}'))
                            .unwrap_or_default();
                    return Ok(ResolvedBuoy {
                        buoy,
                        name: label(&object),
                    });
                }
                _ => {}
            }
            object = serde_json::from_str(text.trim_start_matches('\u{feff}'))
                .map_err(|e| CliError::Input(format!("--buoy-file {name}: {e}")))?;
        }
        let from_file: Vec<String> = object.keys().cloned().collect();
        let set = self.overrides(&object)?;
        for (key, value) in &set {
            object.insert((*key).to_string(), value.clone());
        }
        let text = serde_json::to_string_pretty(&object).map_err(CliError::failure)?;
        let buoy = spamd_study::parse_buoy(&text, "buoy flags", env).map_err(|e| match e {
            StudyError::Invalid {
                path, value, rule, ..
            } => {
                let key = path.split(['.', '[']).next().unwrap_or_default();
                let flag = BUOY_FLAGS
                    .iter()
                    .find(|(k, _)| *k == key)
                    .map_or(key, |(_, f)| f);
                let at = if set.iter().any(|(k, _)| *k == key) {
                    flag.to_string()
                } else if from_file.iter().any(|k| k == key) {
                    format!(
                        "--buoy-file {}: {path} (with the buoy flags given)",
                        file.as_ref().map_or("", |f| f.0.as_str())
                    )
                } else {
                    format!("{flag} (not given: the base buoy's value)")
                };
                CliError::Input(format!("{at}: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })?;
        let name = match object.get("name") {
            None if set.iter().any(|(k, _)| *k != "preset") => {
                format!("{} (modified by flags)", label(&object))
            }
            _ => label(&object),
        };
        Ok(ResolvedBuoy { buoy, name })
    }

    /// True if any flag overrides the base buoy.
    fn any_override(&self) -> bool {
        self.buoy.is_some()
            || self.radius.is_some()
            || self.submergence.is_some()
            || self.water_depth.is_some()
            || self.weight_to_buoyancy.is_some()
            || self.mass_ratio.is_some()
            || self.offset_radius.is_some()
            || self.offset_angle_deg.is_some()
            || self.uniform_mass
            || self.drag_coefficient.is_some()
    }

    /// The study fields the flags set, over the buoy object `base`.
    fn overrides(&self, base: &Map<String, Value>) -> Result<Vec<(&'static str, Value)>, CliError> {
        let mut out: Vec<(&'static str, Value)> = Vec::new();
        if let Some(p) = self.buoy {
            out.push(("preset", Value::from(p.name())));
        }
        for (key, flag, value) in [
            ("radius_m", "--radius", self.radius),
            ("submergence_m", "--submergence", self.submergence),
            (
                "weight_to_buoyancy",
                "--weight-to-buoyancy",
                self.weight_to_buoyancy,
            ),
            ("mass_ratio", "--mass-ratio", self.mass_ratio),
            (
                "drag_coefficient",
                "--drag-coefficient",
                self.drag_coefficient,
            ),
        ] {
            if let Some(v) = value {
                out.push((key, json_number(flag, v)?));
            }
        }
        if let Some(text) = &self.water_depth {
            let depth = match parse_depth("--water-depth", text)? {
                WaterDepth::Infinite => Value::from("inf"),
                WaterDepth::Finite(h) => json_number("--water-depth", h)?,
            };
            out.push(("water_depth_m", depth));
        }
        if self.uniform_mass {
            out.push(("offset", Value::from("uniform")));
        } else if self.offset_radius.is_some() || self.offset_angle_deg.is_some() {
            let preset = self
                .buoy
                .map(BuoyPreset::name)
                .or_else(|| base.get("preset").and_then(Value::as_str))
                .unwrap_or("spamd");
            let (radius_m, angle_deg) = match base_polar(base, preset) {
                Some(polar) => polar,
                None if self.offset_radius.is_some() && self.offset_angle_deg.is_some() => {
                    (f64::NAN, f64::NAN)
                }
                None => {
                    return Err(CliError::Input(format!(
                        "{}: the base buoy has no polar offset mass (it is uniform or given in body coordinates): give both --offset-radius and --offset-angle-deg",
                        if self.offset_radius.is_some() { "--offset-radius" } else { "--offset-angle-deg" }
                    )))
                }
            };
            let radius = self.offset_radius.unwrap_or(radius_m);
            let angle = self.offset_angle_deg.unwrap_or(angle_deg);
            out.push((
                "offset",
                serde_json::json!({"polar": {
                    "radius_m": json_number("--offset-radius", radius)?,
                    "angle_deg": json_number("--offset-angle-deg", angle)?,
                }}),
            ));
        }
        Ok(out)
    }
}

/// The polar offset (radius m, angle deg) of the buoy object `base`, or of
/// its preset when it gives no offset; `None` if uniform or in body
/// coordinates.
fn base_polar(base: &Map<String, Value>, preset: &str) -> Option<(f64, f64)> {
    match base.get("offset") {
        Some(offset) => {
            let polar = offset.get("polar")?;
            Some((
                polar.get("radius_m")?.as_f64()?,
                polar.get("angle_deg")?.as_f64()?,
            ))
        }
        None if preset == "spamd" => match BuoySpec::paper_spamd().mass {
            MassDistribution::Offset {
                position:
                    OffsetPosition::Polar {
                        radius_m,
                        angle_rad,
                    },
                ..
            } => Some((radius_m, angle_rad.to_degrees())),
            _ => None,
        },
        None => None,
    }
}

/// The label of the buoy object `object` (the library's rule).
fn label(object: &Map<String, Value>) -> String {
    spamd_study::single::buoy_label(object)
}

/// A `--buoy-file` error as the study gives it (file:line:column: field:
/// rule, got value).
fn buoy_file_error(e: StudyError) -> CliError {
    CliError::Input(format!("--buoy-file {e}"))
}

/// `value` as a JSON number; flags must be finite (a study file cannot
/// hold anything else).
fn json_number(flag: &str, value: f64) -> Result<Value, CliError> {
    serde_json::Number::from_f64(value)
        .filter(|_| value.is_finite())
        .map(Value::Number)
        .ok_or_else(|| {
            CliError::Input(format!(
                "{flag}: must be finite, got {}",
                spamd_model::error::Shown(value)
            ))
        })
}

/// Parses a water depth given to `flag`: metres or `inf`.
pub fn parse_depth(flag: &str, text: &str) -> Result<WaterDepth, CliError> {
    let t = text.trim();
    if matches!(
        t.to_ascii_lowercase().as_str(),
        "inf" | "infinite" | "infinity"
    ) {
        return Ok(WaterDepth::Infinite);
    }
    let h: f64 = t.parse().map_err(|_| {
        CliError::Input(format!(
            "{flag}: `{t}` is neither a depth in metres nor `inf`"
        ))
    })?;
    if h.is_infinite() && h > 0.0 {
        return Ok(WaterDepth::Infinite);
    }
    Ok(WaterDepth::Finite(h))
}

/// Drag linearisation as a flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DragArg {
    /// The paper's: b = 1/2 rho C_D S |U|.
    Amplitude,
    /// Equal energy per cycle: 8/(3 pi) of the paper's.
    Lorentz,
    /// No viscous drag.
    Off,
    /// In a sea state (--spectrum): b = sqrt(8/pi) 1/2 rho C_D S sigma_v.
    Stochastic,
}

impl DragArg {
    /// The regular-wave linearisation `--drag` asks for (default
    /// amplitude); `stochastic` belongs to sea states.
    pub fn regular(flag: Option<DragArg>) -> Result<DragModel, CliError> {
        match flag.unwrap_or(DragArg::Amplitude) {
            DragArg::Amplitude => Ok(DragModel::Amplitude),
            DragArg::Lorentz => Ok(DragModel::Lorentz),
            DragArg::Off => Ok(DragModel::Off),
            DragArg::Stochastic => Err(CliError::Input(
                "--drag stochastic: the sea-state linearisation; needs --spectrum".into(),
            )),
        }
    }

    /// The sea-state linearisation `--drag` asks for (default stochastic);
    /// `amplitude` and `lorentz` belong to regular waves.
    pub fn sea(flag: Option<DragArg>) -> Result<SeaDragModel, CliError> {
        match flag.unwrap_or(DragArg::Stochastic) {
            DragArg::Stochastic => Ok(SeaDragModel::Stochastic),
            DragArg::Off => Ok(SeaDragModel::Off),
            other => Err(CliError::Input(format!(
                "--drag {}: a regular-wave linearisation; in a sea state use stochastic or off",
                wire_name(&Self::regular(Some(other))?)
            ))),
        }
    }
}

/// The depth factor D(kh) as a flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DepthFactorArg {
    /// tanh(kh) (1 + 2kh / sinh 2kh), the group-velocity form.
    GroupVelocity,
    /// The paper's printed 1 - e^{-2kh}.
    Paper,
}

/// The wave: a regular wave's frequency and amplitude, the drag
/// linearisation and the depth factor (a study's `wave` section).
#[derive(Debug, Clone, clap::Args)]
pub struct WaveArgs {
    /// Wave frequency omega, rad/s (or a sea state with --spectrum).
    #[arg(
        long,
        value_name = "RAD_S",
        required_unless_present = "spectrum",
        allow_hyphen_values = true
    )]
    pub omega: Option<f64>,
    /// Incident wave amplitude A_w, m, regular waves (study:
    /// `wave.amplitude_m`).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.1,
        conflicts_with = "spectrum",
        allow_hyphen_values = true
    )]
    pub wave_amplitude: f64,
    /// Viscous drag linearisation (study: `wave.drag`) [default:
    /// amplitude; stochastic in a sea state].
    #[arg(long, value_enum)]
    pub drag: Option<DragArg>,
    /// Depth factor D(kh) of the incident wave power, hence of RCW (study:
    /// `wave.depth_factor`).
    #[arg(long, value_enum, default_value = "group-velocity")]
    pub depth_factor: DepthFactorArg,
}

impl WaveArgs {
    /// The validated `--omega`.
    pub fn omega(&self) -> Result<f64, CliError> {
        omega_flag(self.omega.unwrap_or(f64::NAN))
    }

    /// The validated `--wave-amplitude`.
    pub fn amplitude_m(&self) -> Result<f64, CliError> {
        positive_flag("--wave-amplitude", self.wave_amplitude)
    }

    /// The model's depth factor.
    pub fn depth_factor(&self) -> DepthFactor {
        match self.depth_factor {
            DepthFactorArg::GroupVelocity => DepthFactor::GroupVelocity,
            DepthFactorArg::Paper => DepthFactor::Paper,
        }
    }
}

/// Hydrodynamic coefficient sources as flag values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HydroSourceArg {
    /// The multipole method, any sphere and frequency.
    Multipole,
    /// The bundled panel table of the paper's sphere (0.2-2 rad/s only).
    PaperPanel,
    /// WAMIT `.1` and `.3` files of the buoy's sphere, interpolated.
    Wamit,
}

/// The multipole solver's target accuracy, shared by every subcommand that
/// solves it.
#[derive(Debug, Clone, clap::Args)]
pub struct HydroTolArg {
    /// Target relative accuracy of the multipole truncation, in (0, 1)
    /// (study: `hydro.rel_tol`; formerly `spamd hydro --tol`) [default:
    /// 1e-8].
    #[arg(long, alias = "tol", value_name = "TOL", allow_hyphen_values = true)]
    pub hydro_tol: Option<f64>,
}

impl HydroTolArg {
    /// The multipole settings of the flag.
    pub fn settings(&self) -> MultipoleSettings {
        MultipoleSettings {
            rel_tol: self
                .hydro_tol
                .unwrap_or(MultipoleSettings::default().rel_tol),
            ..MultipoleSettings::default()
        }
    }
}

/// Where the hydrodynamic coefficients come from (a study's `hydro`
/// section).
#[derive(Debug, Clone, clap::Args)]
pub struct HydroArgs {
    /// Hydrodynamic coefficient source (study: `hydro.source`).
    #[arg(long, value_enum, default_value = "multipole")]
    pub hydro_source: HydroSourceArg,
    /// The multipole tolerance.
    #[command(flatten)]
    pub tol: HydroTolArg,
    /// The WAMIT `.1` file (added mass, damping; length scale 1 m) of
    /// --hydro-source wamit (study: `hydro.wamit.dot1`).
    #[arg(long, value_name = "FILE")]
    pub wamit_dot1: Option<PathBuf>,
    /// The WAMIT `.3` file (excitation) of --hydro-source wamit (study:
    /// `hydro.wamit.dot3`).
    #[arg(long, value_name = "FILE")]
    pub wamit_dot3: Option<PathBuf>,
}

/// A coefficient source for one buoy.
pub struct Hydro {
    /// The source.
    pub source: Arc<dyn HydroSource>,
    /// The frequencies it covers, rad/s (`None`: any).
    pub range_rad_s: Option<(f64, f64)>,
}

impl Hydro {
    /// The coefficients at `omega_rad_s`; an error names `--omega`.
    pub fn at(&self, omega_rad_s: f64) -> Result<HydroCoefficients, CliError> {
        self.source
            .coefficients(omega_rad_s)
            .map_err(|e| CliError::Input(format!("--omega {omega_rad_s}: {e}")))
    }
}

impl HydroArgs {
    /// The source of `buoy`'s sphere. Errors name the flag, the value and
    /// the rule.
    pub fn source(&self, buoy: &Buoy) -> Result<Hydro, CliError> {
        let files = match (&self.wamit_dot1, &self.wamit_dot3) {
            (Some(a), Some(b)) => Some((a, b)),
            (None, None) => None,
            _ => {
                return Err(CliError::Input(
                    "--wamit-dot1 / --wamit-dot3: give both files of --hydro-source wamit".into(),
                ))
            }
        };
        if files.is_some() != (self.hydro_source == HydroSourceArg::Wamit) {
            return Err(CliError::Input(format!(
                "--hydro-source {}: WAMIT files (--wamit-dot1, --wamit-dot3) go with --hydro-source wamit, and it needs them",
                wire_name_of_source(self.hydro_source)
            )));
        }
        if self.tol.hydro_tol.is_some() && self.hydro_source != HydroSourceArg::Multipole {
            return Err(CliError::Input(format!(
                "--hydro-tol: applies to --hydro-source multipole only, not {}",
                wire_name_of_source(self.hydro_source)
            )));
        }
        match (self.hydro_source, files) {
            (HydroSourceArg::PaperPanel, _) => {
                let paper = Buoy::new(BuoySpec::paper_spamd(), Environment::default())
                    .map_err(CliError::failure)?;
                if buoy.spec.geometry() != paper.spec.geometry() || buoy.env != paper.env {
                    return Err(CliError::Input(
                        "--hydro-source paper-panel: the panel table covers only the paper's sphere (radius 5 m, submergence 3 m, water depth 60 m); this buoy differs: use multipole".into(),
                    ));
                }
                let table = HydroTable::paper_panel();
                Ok(Hydro {
                    source: Arc::new(table.clone()),
                    range_rad_s: Some(table.range_rad_s()),
                })
            }
            (HydroSourceArg::Wamit, Some((dot1, dot3))) => {
                let read = |flag: &str, p: &PathBuf| {
                    std::fs::read_to_string(p).map_err(|e| {
                        CliError::Input(format!("{flag} {}: cannot be read ({e})", p.display()))
                    })
                };
                let depth = buoy.spec.water_depth;
                let table = read_wamit(
                    &read("--wamit-dot1", dot1)?,
                    &read("--wamit-dot3", dot3)?,
                    &buoy.env,
                    depth,
                )
                .and_then(|rows| HydroTable::new(rows, buoy.env.g_m_s2, depth))
                .map_err(|e| CliError::Input(format!("--wamit-dot1 / --wamit-dot3: {e}")))?;
                let range = table.range_rad_s();
                Ok(Hydro {
                    source: Arc::new(table),
                    range_rad_s: Some(range),
                })
            }
            _ => {
                let solver = Multipole::new(buoy.spec.geometry(), buoy.env, self.tol.settings())
                    .map_err(|e| match e {
                        ModelError::InvalidInput {
                            field: "rel_tol",
                            value,
                            rule,
                        } => CliError::Input(format!("--hydro-tol: {rule}, got {value}")),
                        other => CliError::input(other),
                    })?;
                Ok(Hydro {
                    source: Arc::new(solver),
                    range_rad_s: None,
                })
            }
        }
    }
}

/// The flag value of a source, as clap spells it (the one list of names).
fn wire_name_of_source(s: HydroSourceArg) -> String {
    use clap::ValueEnum as _;
    s.to_possible_value()
        .map_or_else(String::new, |v| v.get_name().to_string())
}

/// A one-line description of `buoy` in words, for text output.
pub fn describe_buoy(name: &str, buoy: &Buoy) -> String {
    let s = &buoy.spec;
    // Six significant decimals, trailing zeros dropped (30 deg, not
    // 29.999999999999996).
    let n = |x: f64| {
        let t = format!("{x:.6}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    let depth = match s.water_depth {
        WaterDepth::Infinite => "deep water".to_string(),
        WaterDepth::Finite(h) => format!("water depth {} m", n(h)),
    };
    let mass = match s.mass {
        MassDistribution::Uniform => "uniform mass".to_string(),
        MassDistribution::Offset {
            mass_ratio,
            position:
                OffsetPosition::Polar {
                    radius_m,
                    angle_rad,
                },
        } => format!(
            "offset mass: ratio {}, radius {} m, angle {} deg",
            n(mass_ratio),
            n(radius_m),
            n(angle_rad.to_degrees())
        ),
        MassDistribution::Offset {
            mass_ratio,
            position: OffsetPosition::Body { x_m, z_m },
        } => format!(
            "offset mass: ratio {}, at x {} m, z {} m",
            n(mass_ratio),
            n(x_m),
            n(z_m)
        ),
    };
    format!(
        "buoy {name}: radius {} m, submergence {} m (top of sphere), {depth}, weight/buoyancy {}, {mass}, C_D {}",
        n(s.radius_m),
        n(s.submergence_m),
        n(s.weight_to_buoyancy),
        n(s.drag_coefficient)
    )
}

/// Checks `--omega` is finite, > 0 and in the study's range (the
/// library's rule, the flag named).
pub fn omega_flag(value: f64) -> Result<f64, CliError> {
    spamd_study::single::check_omega(value).map_err(|e| match e {
        ModelError::InvalidInput { value, rule, .. } => CliError::Input(format!(
            "--omega: {rule}, got {}",
            spamd_model::error::Shown(value)
        )),
        other => CliError::input(other),
    })
}

/// Checks a flag value is finite and > 0.
pub fn positive_flag(flag: &str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::Input(format!(
            "{flag}: must be finite and > 0, got {}",
            spamd_model::error::Shown(value)
        )))
    }
}

/// The name a value has in JSON output (`"amplitude"`, `"converged"`), for
/// text that must use the same words as the files.
pub fn wire_name<T: serde::Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => String::from("?"),
    }
}

/// The WARNING lines of a design's modes: an unstable mode (negative
/// eigenvalue, shown as a negative natural frequency) makes the linear
/// steady state meaningless, whatever power it gives.
pub fn stability_warning(unstable: bool, natural_frequencies_rad_s: [f64; 3]) -> Option<String> {
    unstable.then(|| {
        let f = natural_frequencies_rad_s;
        format!(
            "WARNING: UNSTABLE design: a mode has a negative stiffness eigenvalue (natural frequencies {:.4}, {:.4}, {:.4} rad/s; negative = unstable); its power and motions are not a physical steady state",
            f[0], f[1], f[2]
        )
    })
}

/// Largest pitch and tether angle, deg, the linear model's small-angle
/// assumptions take without a warning (sin x = x to 1.2 % at 15 deg).
pub const SMALL_ANGLE_DEG: f64 = 15.0;

/// A warning when the motions leave the small-angle range the linearised
/// model assumes: pitch amplitude, or the tether's swing atan(surge / L),
/// above [`SMALL_ANGLE_DEG`]. `what` prefixes the values, saying which
/// amplitude they are ("" in a regular wave; the significant amplitude in
/// a sea state).
pub fn linearity_warning(
    surge_m: f64,
    pitch_deg: f64,
    tether_length_m: f64,
    what: &str,
) -> Option<String> {
    let swing_deg = (surge_m / tether_length_m).atan().to_degrees();
    (pitch_deg > SMALL_ANGLE_DEG || swing_deg > SMALL_ANGLE_DEG).then(|| {
        format!(
            "WARNING: motions beyond small angles: {what}pitch {pitch_deg:.1} deg, tether swing {swing_deg:.1} deg (surge {surge_m:.2} m on L = {tether_length_m:.2} m); the linear model assumes both under about {SMALL_ANGLE_DEG} deg, so treat power and motions as indicative"
        )
    })
}

/// A value's JSON name in words (`max_iterations` as "max iterations"),
/// for text output: never a Rust debug name.
pub fn human_name<T: serde::Serialize>(value: &T) -> String {
    wire_name(value).replace('_', " ")
}
