//! Options shared by several subcommands: buoy presets, drag model, the
//! coefficient source.

use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::sea::SeaDragModel;
use spamd_model::{Buoy, BuoySpec, DragModel, Environment, HydroCoefficients, HydroSource};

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
    /// The preset's name as the flag takes it.
    pub fn name(self) -> &'static str {
        match self {
            BuoyPreset::Spamd => "spamd",
            BuoyPreset::Generic => "generic",
        }
    }

    /// The validated buoy for this preset.
    pub fn buoy(self) -> Result<Buoy, CliError> {
        let spec = match self {
            BuoyPreset::Spamd => BuoySpec::paper_spamd(),
            BuoyPreset::Generic => BuoySpec::paper_spamd().generic(),
        };
        Buoy::new(spec, Environment::default()).map_err(CliError::input)
    }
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

/// The default coefficient source of `buoy`'s sphere: the multipole solver
/// (tolerance 1e-8), any frequency.
pub fn buoy_source(buoy: &Buoy) -> Result<Multipole, CliError> {
    Multipole::new(buoy.spec.geometry(), buoy.env, MultipoleSettings::default())
        .map_err(CliError::input)
}

/// Hydrodynamic coefficients of `buoy`'s sphere at `omega_rad_s` from the
/// default source, the multipole solver (tolerance 1e-8).
pub fn buoy_hydro(buoy: &Buoy, omega_rad_s: f64) -> Result<HydroCoefficients, CliError> {
    Multipole::new(buoy.spec.geometry(), buoy.env, MultipoleSettings::default())
        .and_then(|m| m.coefficients(omega_rad_s))
        .map_err(|e| CliError::Input(format!("--omega: {e}")))
}

/// Checks `--omega` is finite, > 0 and at most 100 rad/s (the study limit).
pub fn omega_flag(value: f64) -> Result<f64, CliError> {
    positive_flag("--omega", value)?;
    let min = spamd_model::error::ranges::MIN_OMEGA_RAD_S;
    if value < min {
        return Err(CliError::Input(format!(
            "--omega: must be >= {min} rad/s (periods of hours are not waves), got {}",
            spamd_model::error::Shown(value)
        )));
    }
    let max = spamd_study::MAX_OMEGA_RAD_S;
    if value > max {
        return Err(CliError::Input(format!(
            "--omega: must be <= {max} rad/s (far beyond ocean waves), got {}",
            spamd_model::error::Shown(value)
        )));
    }
    Ok(value)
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
