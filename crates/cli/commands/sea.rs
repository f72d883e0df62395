//! Irregular-sea flags shared by `spamd evaluate` and `spamd optimise`:
//! `--spectrum` instead of `--omega` gives a sea state (SPEC section 10),
//! solved on a converged quadrature, its limits held as statistics of the
//! sea state.

use spamd_model::limits::{Admissibility, SeaStatistic};
use spamd_model::sea::{
    ParametricSpectrum, PeriodKind, SeaDragSettings, SeaResponse, SpectralQuadrature, Spectrum,
    SpectrumShape,
};
use spamd_model::{Buoy, HydroCoefficients, LimitName, LimitValue, ModalAnalysis, PtoSettings};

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

/// A validated sea state from the flags.
pub struct SeaFlags {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// The statistic the limits bound.
    pub statistic: SeaStatistic,
    /// The quadrature.
    pub quadrature: SpectralQuadrature,
    /// The spectral drag settings.
    pub drag: SeaDragSettings,
}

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
        let p = ParametricSpectrum::new(shape, hs, tp, PeriodKind::Peak).map_err(|e| match e {
            spamd_model::ModelError::InvalidInput { field, value, rule } => {
                let flag = match field {
                    f if f.contains("gamma") => "--gamma",
                    f if f.contains("hs") => "--hs",
                    f if f.contains("period") || f.contains("tp") => "--tp",
                    _ => "--spectrum",
                };
                CliError::Input(format!("{flag}: {rule}, got {value}"))
            }
            other => CliError::Input(format!("--spectrum: {other}")),
        })?;
        let statistic = if self.significant {
            SeaStatistic::Significant
        } else {
            SeaStatistic::MostProbableMaximum {
                duration_s: self.exposure.unwrap_or(10800.0),
            }
        };
        statistic.validate().map_err(|e| match e {
            spamd_model::ModelError::InvalidInput { value, rule, .. } => {
                CliError::Input(format!("--exposure: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })?;
        let quadrature = SpectralQuadrature {
            rel_tol: self.quadrature_tol.unwrap_or(1e-3),
            ..SpectralQuadrature::default()
        };
        // The range a study's sea_states.quadrature.rel_tol takes.
        let tol = quadrature.rel_tol;
        if !(tol.is_finite() && (1e-6..=0.1).contains(&tol)) {
            return Err(CliError::Input(format!(
                "--quadrature-tol: must be in [1e-6, 0.1], got {tol}"
            )));
        }
        let model = DragArg::sea(drag)?;
        Ok(Some(SeaFlags {
            spectrum: Spectrum::Parametric(p),
            statistic,
            quadrature,
            drag: SeaDragSettings::with_model(model),
        }))
    }
}

/// A design in a sea state as `--json` prints it.
#[derive(serde::Serialize)]
pub struct SeaJson {
    /// Hs, m.
    pub hs_m: f64,
    /// Tp, s.
    pub tp_s: f64,
    /// The spectrum's shape.
    pub spectrum: SpectrumShape,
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
/// frequency (see [`SeaJson::unstable`]).
pub fn unstable_in_sea(buoy: &Buoy, hydro: &[HydroCoefficients], pto: &PtoSettings) -> bool {
    hydro
        .first()
        .and_then(|h| ModalAnalysis::new(buoy, h, pto))
        .is_some_and(|m| m.unstable)
}

impl SeaJson {
    /// The record of `pto` with `response` and `checks` in `sea`.
    pub fn new(
        sea: &SeaFlags,
        pto: &PtoSettings,
        response: &SeaResponse,
        checks: &Admissibility,
        quadrature_error_rel: f64,
        components: usize,
        unstable: bool,
    ) -> Self {
        let (hs_m, tp_s, spectrum) = match &sea.spectrum {
            Spectrum::Parametric(p) => (p.hs_m, p.tp_s, p.shape),
            Spectrum::Table(_) => (
                sea.spectrum.hs_m(),
                f64::NAN,
                SpectrumShape::PiersonMoskowitz,
            ),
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

    /// The record as text lines.
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec![
            format!(
                "sea state Hs {} m, Tp {} s; limits as {}",
                self.hs_m,
                self.tp_s,
                match self.statistic {
                    SeaStatistic::Significant => "significant amplitudes (2 sigma)".to_string(),
                    SeaStatistic::MostProbableMaximum { duration_s } =>
                        format!("most probable maxima in {duration_s} s"),
                }
            ),
            format!(
                "  design            K {:.6e} N/m, B {:.6e} N s/m, L {:.6} m",
                self.pto_stiffness_n_m, self.pto_damping_n_s_m, self.tether_length_m
            ),
            format!(
                "  mean power        {:.6e} W (RCW {:.6}; quadrature error {:.1e}, {} components)",
                self.power_w, self.rcw, self.quadrature_error_rel, self.components
            ),
            format!(
                "  significant double amplitudes (4 sigma)  surge {:.4} m, heave {:.4} m, pitch {:.3} deg, stroke {:.4} m, PTO force {:.4e} N",
                self.surge_significant_m,
                self.heave_significant_m,
                self.pitch_significant_deg,
                self.stroke_significant_m,
                self.pto_force_significant_n
            ),
        ];
        // The significant double amplitude is 4 sigma: its half, 2 sigma,
        // is the significant amplitude a small-angle check compares.
        out.extend(
            linearity_warning(
                0.5 * self.surge_significant_m,
                0.5 * self.pitch_significant_deg,
                self.tether_length_m,
                "significant amplitude (2 sigma): ",
            )
            .map(|w| format!("  {w}")),
        );
        out.extend(check_lines(&self.limit_checks).map(|l| format!("  {l}")));
        out.push(format!(
            "  {}",
            verdict(&self.limit_checks, &self.violated, self.unstable)
        ));
        out
    }
}
