//! `spamd evaluate`: one design at one frequency.

use spamd_model::{evaluate, DragSettings, Evaluation, PtoSettings, WaveCase};

use super::common::{buoy_hydro, omega_flag, positive_flag, BuoyPreset, DragArg};
use super::CliError;
use spamd_study::EvaluationFields;

/// Arguments of `spamd evaluate`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Wave frequency omega, rad/s.
    #[arg(long)]
    omega: f64,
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
    /// Viscous drag linearisation.
    #[arg(long, value_enum, default_value = "amplitude")]
    drag: DragArg,
    /// Incident wave amplitude, m.
    #[arg(long, default_value_t = 0.1)]
    wave_amplitude: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs `spamd evaluate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    omega_flag(args.omega)?;
    positive_flag("--wave-amplitude", args.wave_amplitude)?;
    let buoy = args.buoy.buoy()?;
    let hydro = buoy_hydro(&buoy, args.omega)?;
    let pto = PtoSettings {
        stiffness_n_m: args.pto_stiffness,
        damping_n_s_m: args.pto_damping,
        tether_length_m: args.tether_length,
    };
    let wave = WaveCase {
        amplitude_m: args.wave_amplitude,
        drag: DragSettings::with_model(args.drag.into()),
        ..WaveCase::default()
    };
    let eval = evaluate(&buoy, &hydro, &pto, &wave).map_err(CliError::input)?;
    if args.json {
        let fields = EvaluationFields::new(&eval, &buoy, 0);
        say!(
            "{}",
            serde_json::to_string(&fields).map_err(CliError::failure)?
        );
    } else {
        print_table(&eval)?;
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
