//! Limit flags shared by `spamd evaluate` and `spamd optimise` (SPEC
//! section 9). Physical admissibility (hull submerged and off the bed,
//! tether taut) is on unless `--no-admissibility`; engineering limits are
//! opt-in. Flatten [`LimitArgs`] into a command's `Args` and turn it into
//! [`Limits`] with [`LimitArgs::limits`].

use spamd_model::{Buoy, LimitName, LimitValue, Limits, ModelError};
use spamd_study::single::LimitOptions;

use super::CliError;

/// Physical admissibility margins and engineering limits.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LimitArgs {
    /// Tether stroke amplitude limit |dL|, m.
    #[arg(long = "max-stroke", value_name = "S", allow_hyphen_values = true)]
    pub max_stroke_m: Option<f64>,
    /// Heave amplitude limit, m.
    #[arg(long = "max-heave", value_name = "Z", allow_hyphen_values = true)]
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, degrees.
    #[arg(long = "max-pitch-deg", value_name = "T", allow_hyphen_values = true)]
    pub max_pitch_deg: Option<f64>,
    /// Surge amplitude limit (watch circle), m.
    #[arg(long = "max-surge", value_name = "X", allow_hyphen_values = true)]
    pub max_surge_m: Option<f64>,
    /// PTO force amplitude limit, N.
    #[arg(long = "max-pto-force", value_name = "F", allow_hyphen_values = true)]
    pub max_pto_force_n: Option<f64>,
    /// Least tether tension: |f| <= F_pre - M, N [default: 0].
    #[arg(long = "taut-margin", value_name = "N", allow_hyphen_values = true)]
    pub taut_margin_n: Option<f64>,
    /// Least clearance of the sphere's top under the incident surface, m
    /// [default: 0].
    #[arg(long = "surface-margin", value_name = "M", allow_hyphen_values = true)]
    pub surface_margin_m: Option<f64>,
    /// Least clearance of the sphere's bottom above the sea bed, m (finite
    /// depth) [default: 0].
    #[arg(long = "bed-margin", value_name = "M", allow_hyphen_values = true)]
    pub bed_margin_m: Option<f64>,
    /// Drop physical admissibility (unconstrained linear theory); the
    /// engineering limits given still apply.
    #[arg(long, conflicts_with_all = ["taut_margin_n", "surface_margin_m", "bed_margin_m"])]
    pub no_admissibility: bool,
}

impl LimitArgs {
    /// The limits for `buoy`, validated. Errors name the flag, the value
    /// and the rule (exit code 2).
    pub fn limits(&self, buoy: &Buoy) -> Result<Limits, CliError> {
        let options = LimitOptions {
            admissibility: !self.no_admissibility,
            max_stroke_m: self.max_stroke_m,
            max_surge_m: self.max_surge_m,
            max_heave_m: self.max_heave_m,
            max_pitch_rad: self.max_pitch_deg.map(f64::to_radians),
            max_pto_force_n: self.max_pto_force_n,
            taut_margin_n: self.taut_margin_n,
            surface_margin_m: self.surface_margin_m,
            bed_margin_m: self.bed_margin_m,
        };
        options.limits(buoy).map_err(|e| match e {
            ModelError::InvalidInput { field, value, rule } => {
                let (flag, value) = match field {
                    "max_stroke_m" => ("--max-stroke", value),
                    "max_surge_m" => ("--max-surge", value),
                    "max_heave_m" => ("--max-heave", value),
                    "max_pitch_rad" => ("--max-pitch-deg", value.to_degrees()),
                    "max_pto_force_n" => ("--max-pto-force", value),
                    "taut_margin_n" => ("--taut-margin", value),
                    "surface_margin_m" => ("--surface-margin", value),
                    "bed_margin_m" => ("--bed-margin", value),
                    other => (other, value),
                };
                CliError::Input(format!("{flag}: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })
    }
}

/// What a limit's value measures, the unit it is shown in and the factor
/// from its SI value (pitch is kept in radians, shown in degrees as given).
fn measured(name: LimitName) -> (&'static str, &'static str, f64) {
    match name {
        LimitName::Stroke => ("tether stroke", "m", 1.0),
        LimitName::Surge => ("surge amplitude", "m", 1.0),
        LimitName::Heave => ("heave amplitude", "m", 1.0),
        LimitName::Pitch => ("pitch amplitude", "deg", 1f64.to_degrees()),
        LimitName::PtoForce => ("PTO force amplitude", "N", 1.0),
        LimitName::Taut => ("PTO force vs pretension - margin", "N", 1.0),
        LimitName::Submerged => ("heave relative to the surface vs submergence", "m", 1.0),
        LimitName::OffBed => ("heave vs clearance above the bed", "m", 1.0),
    }
}

/// One line per limit: what it measures, its value against its bound with
/// their unit, and VIOLATED where it is not met.
pub fn check_lines(checks: &[LimitValue]) -> impl Iterator<Item = String> + '_ {
    use super::table::significant;
    checks.iter().map(|c| {
        let (what, unit, scale) = measured(c.name);
        format!(
            "limit {:<10} {} {unit} of {} {unit} ({:.1} %; {what}){}",
            c.name.as_str(),
            significant(c.value * scale),
            significant(c.limit * scale),
            100.0 * c.ratio,
            if c.met() { "" } else { "  VIOLATED" }
        )
    })
}

/// The verdict on a design's checks: admissible, not (naming the limits it
/// misses), or nothing checked; an unstable design is never called
/// admissible without saying so, since meeting the limits does not make its
/// steady state physical.
pub fn verdict(checks: &[LimitValue], violated: &[LimitName], unstable: bool) -> String {
    if checks.is_empty() {
        "no limits checked (--no-admissibility and no engineering limit)".to_string()
    } else if violated.is_empty() && unstable {
        "limits met, but the design is UNSTABLE: its motions are not a physical steady state"
            .to_string()
    } else if violated.is_empty() {
        "admissible".to_string()
    } else {
        let names: Vec<&str> = violated.iter().map(|n| n.as_str()).collect();
        format!("WARNING: NOT ADMISSIBLE: violates {}", names.join(", "))
    }
}
