//! Irregular-sea flags shared by `spamd evaluate` and `spamd optimise`:
//! `--spectrum` instead of `--omega` gives a sea state (SPEC section 10),
//! solved on a converged quadrature, its limits held as statistics of the
//! sea state.

use spamd_model::limits::SeaStatistic;
use spamd_model::sea::SpectrumShape;
use spamd_study::single::{SeaCase, SeaRecord};

use super::common::{linearity_warning, positive_flag, DragArg};
use super::limits::{check_lines, verdict};
use super::CliError;

/// Spectrum shapes as flag values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SpectrumChoice {
    /// JONSWAP (DNV form), peak enhancement `--gamma`.
    Jonswap,
    /// Pierson-Moskowitz / Bretschneider.
    PiersonMoskowitz,
}

/// A sea state instead of a regular wave.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SpectrumArgs {
    /// Solve in a sea state of this spectrum instead of a regular wave
    /// (`--omega`); needs --hs and --tp. Its `*_significant_*` outputs are
    /// 4 sigma, four standard deviations (docs/OUTPUTS.md section 10).
    #[arg(long, value_enum, conflicts_with = "omega", requires_all = ["hs", "tp"])]
    pub spectrum: Option<SpectrumChoice>,
    /// Significant wave height Hs, m.
    #[arg(
        long,
        value_name = "M",
        requires = "spectrum",
        allow_hyphen_values = true
    )]
    pub hs: Option<f64>,
    /// Peak period Tp, s.
    #[arg(
        long,
        value_name = "S",
        requires = "spectrum",
        allow_hyphen_values = true
    )]
    pub tp: Option<f64>,
    /// JONSWAP peak enhancement gamma, in [1, 1e4] [default: 3.3].
    #[arg(
        long,
        value_name = "G",
        requires = "spectrum",
        allow_hyphen_values = true
    )]
    pub gamma: Option<f64>,
    /// Hold limits to the most probable maximum over this exposure, s
    /// [default: 10800, 3 hours].
    #[arg(
        long,
        value_name = "S",
        requires = "spectrum",
        conflicts_with = "significant",
        allow_hyphen_values = true
    )]
    pub exposure: Option<f64>,
    /// Hold limits to the significant amplitude 2 sigma instead.
    #[arg(long, requires = "spectrum")]
    pub significant: bool,
    /// Target relative error of the spectral integrals [default: 1e-3].
    #[arg(
        long,
        value_name = "E",
        requires = "spectrum",
        allow_hyphen_values = true
    )]
    pub quadrature_tol: Option<f64>,
}

/// A validated sea state from the flags (the library's [`SeaCase`]).
pub type SeaFlags = SeaCase;

impl SpectrumArgs {
    /// The sea state, `None` without `--spectrum`. `drag` is the `--drag`
    /// flag (default stochastic; only stochastic or off in a sea).
    pub fn sea(&self, drag: Option<DragArg>) -> Result<Option<SeaFlags>, CliError> {
        let Some(choice) = self.spectrum else {
            return Ok(None);
        };
        let hs = positive_flag("--hs", self.hs.unwrap_or(f64::NAN))?;
        let tp = positive_flag("--tp", self.tp.unwrap_or(f64::NAN))?;
        let shape = match choice {
            SpectrumChoice::Jonswap => SpectrumShape::Jonswap {
                gamma: self.gamma.unwrap_or(3.3),
            },
            SpectrumChoice::PiersonMoskowitz => {
                if self.gamma.is_some() {
                    return Err(CliError::Input(
                        "--gamma: applies to --spectrum jonswap only".into(),
                    ));
                }
                SpectrumShape::PiersonMoskowitz
            }
        };
        let statistic = if self.significant {
            SeaStatistic::Significant
        } else {
            SeaStatistic::MostProbableMaximum {
                duration_s: self.exposure.unwrap_or(10800.0),
            }
        };
        let model = DragArg::sea(drag)?;
        let case = SeaCase::parametric(
            shape,
            hs,
            tp,
            statistic,
            self.quadrature_tol.unwrap_or(1e-3),
            model,
        )
        .map_err(|e| match e {
            spamd_model::ModelError::InvalidInput { field, value, rule } => {
                let flag = match field {
                    "quadrature_rel_tol" => "--quadrature-tol",
                    "duration_s" => "--exposure",
                    f if f.contains("duration") => "--exposure",
                    f if f.contains("gamma") => "--gamma",
                    f if f.contains("hs") => "--hs",
                    f if f.contains("period") || f.contains("tp") => "--tp",
                    _ => "--spectrum",
                };
                CliError::Input(format!("{flag}: {rule}, got {value}"))
            }
            other => CliError::Input(format!("--spectrum: {other}")),
        })?;
        Ok(Some(case))
    }
}

/// The sea-state record as text lines.
pub fn sea_lines(r: &SeaRecord) -> Vec<String> {
    let mut out = vec![
        format!(
            "sea state Hs {} m, Tp {} s; limits as {}",
            r.hs_m,
            r.tp_s,
            match r.statistic {
                SeaStatistic::Significant => "significant amplitudes (2 sigma)".to_string(),
                SeaStatistic::MostProbableMaximum { duration_s } =>
                    format!("most probable maxima in {duration_s} s"),
            }
        ),
        format!(
            "  design            K {:.6e} N/m, B {:.6e} N s/m, L {:.6} m",
            r.pto_stiffness_n_m, r.pto_damping_n_s_m, r.tether_length_m
        ),
        format!(
            "  mean power        {:.6e} W (RCW {:.6}; quadrature error {:.1e}, {} components)",
            r.power_w, r.rcw, r.quadrature_error_rel, r.components
        ),
        format!(
            "  significant double amplitudes (4 sigma)  surge {:.4} m, heave {:.4} m, pitch {:.3} deg, stroke {:.4} m, PTO force {:.4e} N",
            r.surge_significant_m,
            r.heave_significant_m,
            r.pitch_significant_deg,
            r.stroke_significant_m,
            r.pto_force_significant_n
        ),
    ];
    // The significant double amplitude is 4 sigma: its half, 2 sigma,
    // is the significant amplitude a small-angle check compares.
    out.extend(
        linearity_warning(
            0.5 * r.surge_significant_m,
            0.5 * r.pitch_significant_deg,
            r.tether_length_m,
            "significant amplitude (2 sigma): ",
        )
        .map(|w| format!("  {w}")),
    );
    out.extend(check_lines(&r.limit_checks).map(|l| format!("  {l}")));
    out.push(format!(
        "  {}",
        verdict(&r.limit_checks, &r.violated, r.unstable)
    ));
    out
}
