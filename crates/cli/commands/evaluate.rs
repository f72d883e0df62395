//! `spamd evaluate`: one design at one frequency.

use spamd_model::sea::FrequencyGrid;
use spamd_model::{DragSettings, Evaluation, ModelError, PtoSettings, WaveCase};
use spamd_study::single::{evaluate_regular, evaluate_sea};

use super::common::{
    describe_buoy, human_name, linearity_warning, stability_warning, BuoyArgs, DragArg, HydroArgs,
    ResolvedBuoy, WaveArgs,
};
use super::limits::{check_lines, verdict, LimitArgs};
use super::sea::{sea_lines, SeaFlags, SpectrumArgs};
use super::CliError;

/// Arguments of `spamd evaluate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The wave: frequency, amplitude, drag, depth factor.
    #[command(flatten)]
    wave: WaveArgs,
    /// PTO spring stiffness K_pto, N/m (negative: a reactive spring).
    #[arg(long, value_name = "N_M", allow_hyphen_values = true)]
    pto_stiffness: f64,
    /// PTO damping B_pto, N s/m (>= 0).
    #[arg(long, value_name = "N_S_M", allow_hyphen_values = true)]
    pto_damping: f64,
    /// Nominal tether length L, m.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    tether_length: f64,
    /// The buoy: a preset, a study's buoy object, design flags.
    #[command(flatten)]
    buoy: BuoyArgs,
    /// The hydrodynamic coefficient source.
    #[command(flatten)]
    hydro: HydroArgs,
    /// Print one JSON object instead of a table (fields: docs/OUTPUTS.md
    /// sections 4 and 10; `mode_shapes[i][j]` is DOF j of mode i+1).
    #[arg(long)]
    json: bool,
    /// A sea state instead of a regular wave.
    #[command(flatten)]
    sea: SpectrumArgs,
    /// Bin the sea state's spectrum at these component frequencies instead
    /// of a converged quadrature (rad/s, comma-separated, increasing), as a
    /// study's `study_frequencies` quadrature bins it at the study's
    /// frequencies (bins between midpoints): reproduces a binned study's
    /// sea state exactly.
    #[arg(
        long,
        value_name = "RAD_S,...",
        requires = "spectrum",
        conflicts_with = "quadrature_tol",
        value_delimiter = ','
    )]
    bins_at: Option<Vec<f64>>,
    /// Physical admissibility margins and engineering limits the design is
    /// checked against.
    #[command(flatten)]
    limits: LimitArgs,
}

/// A model error as bad input naming the flag behind its field.
fn flag_error(e: ModelError) -> CliError {
    match e {
        ModelError::InvalidInput { field, value, rule } => {
            let flag = match field {
                "pto_stiffness_n_m" => "--pto-stiffness",
                "pto_damping_n_s_m" => "--pto-damping",
                "tether_length_m" => "--tether-length",
                "wave_amplitude_m" => "--wave-amplitude",
                other => other,
            };
            CliError::Input(format!(
                "{flag}: {rule}, got {}",
                spamd_model::error::Shown(value)
            ))
        }
        other => CliError::input(other),
    }
}

/// The PTO design of the flags; errors name the flag.
fn design(args: &Args, b: &ResolvedBuoy) -> Result<PtoSettings, CliError> {
    let pto = PtoSettings {
        stiffness_n_m: args.pto_stiffness,
        damping_n_s_m: args.pto_damping,
        tether_length_m: args.tether_length,
    };
    pto.validate(&b.buoy).map_err(flag_error)?;
    Ok(pto)
}

/// Runs `spamd evaluate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let b = args.buoy.resolve()?;
    let buoy = &b.buoy;
    let pto = design(args, &b)?;
    let limits = args.limits.limits(buoy)?;
    let hydro = args.hydro.source(buoy)?;
    if let Some(sea) = args.sea.sea(args.wave.drag)? {
        return run_sea(args, &b, &hydro, &pto, &limits, &sea);
    }
    let omega = args.wave.omega()?;
    let wave = WaveCase {
        amplitude_m: args.wave.amplitude_m()?,
        drag: DragSettings::with_model(DragArg::regular(args.wave.drag)?),
        depth_factor: args.wave.depth_factor(),
    };
    let evaluated =
        evaluate_regular(buoy, &hydro.at(omega)?, &pto, &wave, &limits).map_err(flag_error)?;
    let (eval, checks) = (&evaluated.evaluation, &evaluated.checks);
    if args.json {
        let out = evaluated.record(&b.name, buoy);
        say!(
            "{}",
            serde_json::to_string(&out).map_err(CliError::failure)?
        );
    } else {
        say!("{}", describe_buoy(&b.name, buoy));
        if let Some(w) =
            stability_warning(eval.modal.unstable, eval.modal.natural_frequencies_rad_s)
        {
            say!("{w}");
        }
        let d = &eval.response.displacement;
        if let Some(w) = linearity_warning(
            d[0].norm(),
            d[2].norm().to_degrees(),
            pto.tether_length_m,
            "",
        ) {
            say!("{w}");
        }
        let verdict = verdict(&checks.checks, &checks.violated, eval.modal.unstable);
        // A broken limit is said first as well as last: the table is long.
        if !checks.violated.is_empty() {
            say!("{verdict}");
        }
        print_table(eval)?;
        for line in check_lines(&checks.checks) {
            say!("{line}");
        }
        say!("{verdict}");
    }
    Ok(())
}

/// `spamd evaluate --spectrum ...`: the design in a sea state, converged
/// (or on `--bins-at`).
fn run_sea(
    args: &Args,
    b: &ResolvedBuoy,
    hydro: &super::common::Hydro,
    pto: &PtoSettings,
    limits: &spamd_model::Limits,
    sea: &SeaFlags,
) -> Result<(), CliError> {
    let buoy = &b.buoy;
    let bins = match &args.bins_at {
        None => None,
        Some(w) => Some(FrequencyGrid::from_centres(w).map_err(|e| match e {
            ModelError::InvalidInput { value, rule, .. } => {
                CliError::Input(format!("--bins-at: {rule}, got {value}"))
            }
            other => CliError::input(other),
        })?),
    };
    let out = evaluate_sea(
        buoy,
        &*hydro.source,
        hydro.range_rad_s,
        sea,
        pto,
        limits,
        args.wave.depth_factor(),
        bins.as_ref(),
    )
    .map_err(CliError::input)?;
    if args.json {
        say!(
            "{}",
            serde_json::to_string(&out).map_err(CliError::failure)?
        );
    } else {
        say!("{}", describe_buoy(&b.name, buoy));
        for line in sea_lines(&out) {
            say!("{line}");
        }
    }
    Ok(())
}

/// The regular-wave table: each DOF's velocity and displacement phasor
/// (amplitude with its unit, phase in degrees), power, RCW, modes, drag.
fn print_table(e: &Evaluation) -> Result<(), CliError> {
    let r = &e.response;
    say!("omega                {:>14.6} rad/s", r.omega_rad_s);
    say!("wave amplitude       {:>14.6} m", r.wave_amplitude_m);
    say!("phases: degrees of exp(+j omega t), relative to the wave crest over the sphere centre");
    say!();
    say!(
        "{:<8}{:>22}{:>22}{:>26}{:>26}",
        "dof",
        "velocity amplitude",
        "velocity phase (deg)",
        "displacement amplitude",
        "displacement phase (deg)"
    );
    for (i, (name, velocity_unit, unit)) in [
        ("surge", "m/s", "m"),
        ("heave", "m/s", "m"),
        ("pitch", "rad/s", "rad"),
    ]
    .iter()
    .enumerate()
    {
        let v = r.velocity[i];
        let x = r.displacement[i];
        say!(
            "{:<8}{:>16.6} {:<5}{:>22.3}{:>20.6} {:<5}{:>26.3}",
            name,
            v.norm(),
            velocity_unit,
            v.arg().to_degrees(),
            x.norm(),
            unit,
            x.arg().to_degrees()
        );
    }
    say!(
        "{:<8}{:>16.6} {:<5}{:>22.3}{:>20.6} {:<5}{:>26.3}",
        "stroke",
        r.tether_velocity_m_s.norm(),
        "m/s",
        r.tether_velocity_m_s.arg().to_degrees(),
        r.tether_extension_m.norm(),
        "m",
        r.tether_extension_m.arg().to_degrees()
    );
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
        "natural frequencies  {:.6}, {:.6}, {:.6} rad/s{}",
        f[0],
        f[1],
        f[2],
        if e.modal.unstable {
            " (negative: unstable mode)"
        } else {
            ""
        }
    );
    say!(
        "psi (mode 2 vs 1)    {:>14.3} deg",
        e.modal_response.psi_deg
    );
    say!(
        "drag                 {} after {} solves",
        human_name(&r.drag.status),
        r.drag.iterations
    );
    Ok(())
}
