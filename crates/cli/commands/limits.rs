//! Amplitude and force limit flags shared by `spamd optimise` (SPEC
//! section 9). Flatten [`LimitArgs`] into a command's `Args`, turn it into
//! [`Limits`] with [`LimitArgs::limits`], and report it with `spamd_study::ConstrainedFields`.

use spamd_optimise::constrained::{ConstrainedError, Limits};

use super::CliError;

/// Motion and force limits; any set flag switches on the constrained
/// sub-problems (SOCP bounds and the constrained passive design).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LimitArgs {
    /// Tether stroke amplitude limit |dL|, m.
    #[arg(long = "max-stroke", value_name = "S", allow_hyphen_values = true)]
    pub max_stroke_m: Option<f64>,
    /// Heave amplitude limit, m (paper: 3, so the buoy stays submerged).
    #[arg(long = "max-heave", value_name = "Z", allow_hyphen_values = true)]
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, degrees (paper: 10).
    #[arg(long = "max-pitch-deg", value_name = "T", allow_hyphen_values = true)]
    pub max_pitch_deg: Option<f64>,
    /// Surge amplitude limit (watch circle), m.
    #[arg(long = "max-surge", value_name = "X", allow_hyphen_values = true)]
    pub max_surge_m: Option<f64>,
    /// PTO force amplitude limit, N.
    #[arg(long = "max-pto-force", value_name = "F", allow_hyphen_values = true)]
    pub max_pto_force_n: Option<f64>,
    /// Keep the tether taut: |f| <= F_pre - M, N (0 allowed).
    #[arg(long = "taut-margin", value_name = "M", allow_hyphen_values = true)]
    pub taut_margin_n: Option<f64>,
}

impl LimitArgs {
    /// True when no limit flag is given.
    pub fn is_empty(&self) -> bool {
        self.max_stroke_m.is_none()
            && self.max_heave_m.is_none()
            && self.max_pitch_deg.is_none()
            && self.max_surge_m.is_none()
            && self.max_pto_force_n.is_none()
            && self.taut_margin_n.is_none()
    }

    /// The limits, validated for a buoy with pretension `pretension_n`
    /// (N); `None` when no flag is set. Errors name the flag, the value and
    /// the rule (exit code 2).
    pub fn limits(&self, pretension_n: f64) -> Result<Option<Limits>, CliError> {
        if self.is_empty() {
            return Ok(None);
        }
        let limits = Limits {
            max_stroke_m: self.max_stroke_m,
            max_surge_m: self.max_surge_m,
            max_heave_m: self.max_heave_m,
            max_pitch_rad: self.max_pitch_deg.map(f64::to_radians),
            max_pto_force_n: self.max_pto_force_n,
            taut_margin_n: self.taut_margin_n,
        };
        limits.validate(pretension_n).map_err(|e| match e {
            ConstrainedError::InvalidLimit { field, value, rule } => {
                let (flag, value) = match field {
                    "max_stroke_m" => ("--max-stroke", value),
                    "max_surge_m" => ("--max-surge", value),
                    "max_heave_m" => ("--max-heave", value),
                    "max_pitch_rad" => ("--max-pitch-deg", value.to_degrees()),
                    "max_pto_force_n" => ("--max-pto-force", value),
                    "taut_margin_n" => ("--taut-margin", value),
                    other => (other, value),
                };
                CliError::Input(format!("{flag}: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })?;
        Ok(Some(limits))
    }
}
