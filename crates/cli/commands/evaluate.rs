//! `spamd evaluate`: one design at one frequency.

use serde_json::json;
use spamd_model::{evaluate, DragSettings, Evaluation, PtoSettings, WaveCase};

use super::common::{buoy_hydro, positive_flag, BuoyPreset, DragArg};
use super::{complex_pair, CliError};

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
    positive_flag("--omega", args.omega)?;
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
        println!("{}", evaluation_json(&eval, &buoy));
    } else {
        print_table(&eval);
    }
    Ok(())
}

fn dof_object(v: &nalgebra::Vector3<num_complex::Complex64>) -> serde_json::Value {
    json!({ "surge": complex_pair(v[0]), "heave": complex_pair(v[1]), "pitch": complex_pair(v[2]) })
}

/// The JSON object describing one evaluation (shared with other commands).
pub fn evaluation_json(e: &Evaluation, buoy: &spamd_model::Buoy) -> serde_json::Value {
    let r = &e.response;
    let m = &e.modal;
    let shapes: Vec<[f64; 3]> = (0..3)
        .map(|i| {
            [
                m.mode_shapes[(0, i)],
                m.mode_shapes[(1, i)],
                m.mode_shapes[(2, i)],
            ]
        })
        .collect();
    json!({
        "omega_rad_s": r.omega_rad_s,
        "wave_amplitude_m": r.wave_amplitude_m,
        "velocity": dof_object(&r.velocity),
        "displacement": dof_object(&r.displacement),
        "tether_extension_m": complex_pair(r.tether_extension_m),
        "tether_velocity_m_s": complex_pair(r.tether_velocity_m_s),
        "power_w": r.power.total_w,
        "power_heave_w": r.power.heave_w,
        "power_pitch_w": r.power.pitch_w,
        "power_cross_w": r.power.cross_w,
        "wave_power_w_m": e.flux.power_per_metre_w_m,
        "rcw": e.rcw,
        "rcw_limit_heave": e.limits.heave_rcw,
        "rcw_limit_total": e.limits.total_rcw,
        "natural_frequencies_rad_s": m.natural_frequencies_rad_s,
        "mode_shapes": shapes,
        "unstable": m.unstable,
        "decoupled_heave_rad_s": m.decoupled.heave_rad_s,
        "decoupled_surge_rad_s": m.decoupled.surge_rad_s,
        "modal_amplitudes": e.modal_response.amplitudes.iter().map(|z| complex_pair(*z)).collect::<Vec<_>>(),
        "modal_pto_velocities_m_s": e.modal_response.pto_velocities_m_s.map(complex_pair),
        "psi_deg": e.modal_response.psi_deg,
        "drag_iterations": r.drag.iterations,
        "drag_damping_surge_n_s_m": r.drag.damping_surge_n_s_m,
        "drag_damping_heave_n_s_m": r.drag.damping_heave_n_s_m,
        "status": r.drag.status,
        "alpha_deg": buoy.alpha_rad.to_degrees(),
        "pretension_n": buoy.pretension_n,
    })
}

fn print_table(e: &Evaluation) {
    let r = &e.response;
    println!("omega                {:>14.6} rad/s", r.omega_rad_s);
    println!("wave amplitude       {:>14.6} m", r.wave_amplitude_m);
    println!();
    println!(
        "{:<8}{:>14}{:>14}{:>14}{:>12}",
        "dof", "|velocity|", "|amplitude|", "phase(deg)", "unit"
    );
    for (i, (name, unit)) in [("surge", "m"), ("heave", "m"), ("pitch", "rad")]
        .iter()
        .enumerate()
    {
        let v = r.velocity[i];
        println!(
            "{:<8}{:>14.6}{:>14.6}{:>14.3}{:>12}",
            name,
            v.norm(),
            r.displacement[i].norm(),
            v.arg().to_degrees(),
            unit
        );
    }
    println!();
    println!("power total          {:>14.3} W", r.power.total_w);
    println!(
        "  heave / pitch / cross {:.3} / {:.3} / {:.3} W",
        r.power.heave_w, r.power.pitch_w, r.power.cross_w
    );
    println!(
        "RCW                  {:>14.6}   (3/k limit {:.6})",
        e.rcw, e.limits.total_rcw
    );
    let f = e.modal.natural_frequencies_rad_s;
    println!(
        "natural frequencies  {:.6}, {:.6}, {:.6} rad/s",
        f[0], f[1], f[2]
    );
    println!(
        "psi (mode 2 vs 1)    {:>14.3} deg",
        e.modal_response.psi_deg
    );
    println!(
        "drag                 {:?} after {} solves",
        r.drag.status, r.drag.iterations
    );
}
