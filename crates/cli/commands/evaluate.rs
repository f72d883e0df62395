//! `spamd evaluate`: one design at one frequency.

use spamd_model::limits::regular_checks;
use spamd_model::sea::converged_sea_response;
use spamd_model::{evaluate, DragSettings, Evaluation, PtoSettings, WaveCase};
use spamd_optimise::sea_state::{sea_checks, SeaLimits};

use super::common::{buoy_hydro, buoy_source, omega_flag, positive_flag, BuoyPreset, DragArg};
use super::limits::{check_lines, verdict, LimitArgs};
use super::sea::{SeaFlags, SeaJson, SpectrumArgs};
use super::CliError;
use spamd_study::EvaluationFields;

/// Arguments of `spamd evaluate`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Wave frequency omega, rad/s (or a sea state with --spectrum).
    #[arg(long, required_unless_present = "spectrum")]
    omega: Option<f64>,
    /// PTO spring stiffness K_pto, N/m.
    #[arg(long)]
    pto_stiffness: f64,
    /// PTO damping B_pto, N s/m.
    #[arg(long)]
    pto_damping: f64,
    /// Nominal tether length L, m.
    #[arg(long)]
    tether_length: f64,
    /// Buoy preset.
    #[arg(long, value_enum, default_value = "spamd")]
    buoy: BuoyPreset,
    /// Viscous drag linearisation [default: amplitude; stochastic in a sea
    /// state].
    #[arg(long, value_enum)]
    drag: Option<DragArg>,
    /// Incident wave amplitude, m (regular waves).
    #[arg(long, default_value_t = 0.1, conflicts_with = "spectrum")]
    wave_amplitude: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// A sea state instead of a regular wave.
    #[command(flatten)]
    sea: SpectrumArgs,
    /// Physical admissibility margins and engineering limits the design is
    /// checked against.
    #[command(flatten)]
    limits: LimitArgs,
}

/// The evaluation record of `--json`: the response and the design against
/// the limits.
#[derive(serde::Serialize)]
struct EvaluateJson {
    #[serde(flatten)]
    evaluation: EvaluationFields,
    pto_force_amplitude_n: f64,
    admissible: bool,
    violated: Vec<spamd_model::LimitName>,
    limit_checks: Vec<spamd_model::LimitValue>,
}

/// Runs `spamd evaluate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let buoy = args.buoy.buoy()?;
    let pto = PtoSettings {
        stiffness_n_m: args.pto_stiffness,
        damping_n_s_m: args.pto_damping,
        tether_length_m: args.tether_length,
    };
    let limits = args.limits.limits(&buoy)?;
    if let Some(sea) = args.sea.sea(args.drag)? {
        return run_sea(args, &buoy, &pto, &limits, &sea);
    }
    let omega = omega_flag(args.omega.unwrap_or(f64::NAN))?;
    positive_flag("--wave-amplitude", args.wave_amplitude)?;
    let hydro = buoy_hydro(&buoy, omega)?;
    let wave = WaveCase {
        amplitude_m: args.wave_amplitude,
        drag: DragSettings::with_model(DragArg::regular(args.drag)?),
        ..WaveCase::default()
    };
    let eval = evaluate(&buoy, &hydro, &pto, &wave).map_err(CliError::input)?;
    let checks = regular_checks(&buoy, &limits, &eval.response, &pto);
    if args.json {
        let out = EvaluateJson {
            evaluation: EvaluationFields::new(&eval, &buoy, 0),
            pto_force_amplitude_n: (spamd_model::Complex::new(
                pto.damping_n_s_m,
                -pto.stiffness_n_m / omega,
            ) * eval.response.tether_velocity_m_s)
                .norm(),
            admissible: checks.admissible,
            violated: checks.violated.clone(),
            limit_checks: checks.checks.clone(),
        };
        say!(
            "{}",
            serde_json::to_string(&out).map_err(CliError::failure)?
        );
    } else {
        print_table(&eval)?;
        for line in check_lines(&checks.checks) {
            say!("{line}");
        }
        say!("{}", verdict(&checks.checks, &checks.violated));
    }
    Ok(())
}

/// `spamd evaluate --spectrum ...`: the design in a sea state, converged.
fn run_sea(
    args: &Args,
    buoy: &spamd_model::Buoy,
    pto: &PtoSettings,
    limits: &spamd_model::Limits,
    sea: &SeaFlags,
) -> Result<(), CliError> {
    let source = buoy_source(buoy)?;
    let c = converged_sea_response(
        buoy,
        &source,
        &sea.spectrum,
        pto,
        &sea.drag,
        spamd_model::DepthFactor::GroupVelocity,
        &sea.quadrature,
        None,
    )
    .map_err(CliError::input)?;
    let checks = sea_checks(
        buoy,
        &c.hydro,
        &c.sea,
        pto,
        &sea.drag,
        &SeaLimits {
            limits: *limits,
            statistic: sea.statistic,
        },
    )
    .map_err(CliError::input)?;
    let out = SeaJson::new(
        sea,
        pto,
        &c.response,
        &checks,
        c.quadrature_error_rel,
        c.components,
    );
    if args.json {
        say!(
            "{}",
            serde_json::to_string(&out).map_err(CliError::failure)?
        );
    } else {
        for line in out.lines() {
            say!("{line}");
        }
    }
    Ok(())
}

fn print_table(e: &Evaluation) -> Result<(), CliError> {
    let r = &e.response;
    say!("omega                {:>14.6} rad/s", r.omega_rad_s);
    say!("wave amplitude       {:>14.6} m", r.wave_amplitude_m);
    say!();
    say!(
        "{:<8}{:>14}{:>14}{:>14}{:>12}",
        "dof",
        "|velocity|",
        "|amplitude|",
        "phase(deg)",
        "unit"
    );
    for (i, (name, unit)) in [("surge", "m"), ("heave", "m"), ("pitch", "rad")]
        .iter()
        .enumerate()
    {
        let v = r.velocity[i];
        say!(
            "{:<8}{:>14.6}{:>14.6}{:>14.3}{:>12}",
            name,
            v.norm(),
            r.displacement[i].norm(),
            v.arg().to_degrees(),
            unit
        );
    }
    say!();
    say!("power total          {:>14.3} W", r.power.total_w);
    say!(
        "  heave / pitch / cross {:.3} / {:.3} / {:.3} W",
        r.power.heave_w,
        r.power.pitch_w,
        r.power.cross_w
    );
    say!(
        "RCW                  {:>14.6}   (3/k limit {:.6})",
        e.rcw,
        e.limits.total_rcw
    );
    let f = e.modal.natural_frequencies_rad_s;
    say!(
        "natural frequencies  {:.6}, {:.6}, {:.6} rad/s",
        f[0],
        f[1],
        f[2]
    );
    say!(
        "psi (mode 2 vs 1)    {:>14.3} deg",
        e.modal_response.psi_deg
    );
    say!(
        "drag                 {:?} after {} solves",
        r.drag.status,
        r.drag.iterations
    );
    Ok(())
}
