//! `spamd optimise`: the globally optimal passive PTO (K >= 0, B >= 0) and
//! tether length of a buoy (a preset, a study's buoy object, design flags)
//! at one wave frequency or in a sea state.

use spamd_model::{Buoy, DragSettings, LimitName, WaveCase};
use spamd_optimise::admissible::Headline;
use spamd_optimise::passive::{Method, OptimiseError, Problem};
use spamd_study::single::{optimise_regular, optimise_sea, Motion};

use super::common::{
    describe_buoy, human_name, linearity_warning, stability_warning, wire_name, BuoyArgs, DragArg,
    Hydro, HydroArgs, ResolvedBuoy, WaveArgs,
};
use super::limits::check_lines;
use super::sea::{sea_lines, SeaFlags, SpectrumArgs};
use spamd_optimise::constrained::ConstrainedError;
use spamd_optimise::Tether;

use super::CliError;

/// Local refinement method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodChoice {
    /// Damped Newton on finite differences (default).
    Newton,
    /// Nelder-Mead (derivative free).
    NelderMead,
    /// L-BFGS with More-Thuente line search and finite-difference gradients.
    Lbfgs,
}

/// Arguments of `spamd optimise`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The wave: frequency, amplitude, drag, depth factor.
    #[command(flatten)]
    pub wave: WaveArgs,
    /// The buoy: a preset, a study's buoy object, design flags.
    #[command(flatten)]
    pub buoy: BuoyArgs,
    /// The hydrodynamic coefficient source.
    #[command(flatten)]
    pub hydro: HydroArgs,
    /// Hold the tether length fixed at L metres.
    #[arg(
        long,
        value_name = "L",
        conflicts_with = "tether_range",
        allow_hyphen_values = true
    )]
    pub tether_length: Option<f64>,
    /// Search the tether length in MIN:MAX metres (default: r to 9 r,
    /// clipped to the room under the buoy).
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    pub tether_range: Option<String>,
    /// Local refinement method.
    #[arg(long, value_enum, default_value = "newton")]
    pub method: MethodChoice,
    /// A sea state instead of a regular wave.
    #[command(flatten)]
    pub sea: SpectrumArgs,
    /// In a sea state, also the reactive and any-force bounds under the
    /// same limits (cone programs; seconds rather than milliseconds).
    #[arg(long, requires = "spectrum")]
    pub bounds: bool,
    /// Print one JSON object instead of text (fields: docs/OUTPUTS.md
    /// section 10).
    #[arg(long)]
    pub json: bool,
    /// Motion, force and taut-tether limits (SPEC 9).
    #[command(flatten)]
    pub limits: super::limits::LimitArgs,
}

fn parse_range(text: &str) -> Result<Tether, CliError> {
    let bad = |why: &str| CliError::Input(format!("--tether-range {text}: {why}"));
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| bad("must be MIN:MAX in metres, e.g. 5:45"))?;
    let min: f64 = a
        .trim()
        .parse()
        .map_err(|_| bad("MIN is not a number (expected MIN:MAX in metres)"))?;
    let max: f64 = b
        .trim()
        .parse()
        .map_err(|_| bad("MAX is not a number (expected MIN:MAX in metres)"))?;
    Ok(Tether::Range {
        min_m: min,
        max_m: max,
    })
}

/// Names the flag behind an optimiser input error.
fn flag_error(err: OptimiseError, args: &Args) -> CliError {
    if let OptimiseError::InvalidInput { field, .. } = &err {
        let flag = match *field {
            "tether" => Some(format!(
                "--tether-length {}",
                args.tether_length.unwrap_or(f64::NAN)
            )),
            f if f.starts_with("tether.") => Some(match &args.tether_range {
                Some(r) => format!("--tether-range {r}"),
                None => "default tether range".to_string(),
            }),
            "wave_amplitude_m" => Some(format!("--wave-amplitude {}", args.wave.wave_amplitude)),
            "omega_rad_s" => Some(format!("--omega {}", args.wave.omega.unwrap_or(f64::NAN))),
            _ => None,
        };
        if let Some(flag) = flag {
            return CliError::Input(format!("{flag}: {err}"));
        }
    }
    CliError::input(err)
}

/// `spamd optimise --spectrum ...`: one (K, B, L) for the sea state under
/// the limits, on a converged quadrature.
fn run_sea(
    args: &Args,
    b: &ResolvedBuoy,
    hydro: &Hydro,
    problem: &Problem,
    sea: &SeaFlags,
) -> Result<(), CliError> {
    let buoy = &b.buoy;
    let limits = args.limits.limits(buoy)?;
    let solved = optimise_sea(
        buoy,
        &*hydro.source,
        hydro.range_rad_s,
        sea,
        args.wave.depth_factor(),
        problem,
        &limits,
        args.bounds,
    )
    .map_err(|e| flag_error(e, args))?;
    let o = &solved.converged.optimum;
    let bounds = &solved.bounds;
    let (free_power, _) = solved.unconstrained();
    let out = solved.record(&b.name);
    if args.json {
        let text = serde_json::to_string_pretty(&out).map_err(CliError::failure)?;
        say!("{text}");
        return Ok(());
    }
    say!("{}", describe_buoy(&b.name, buoy));
    say!(
        "best single setting in the sea state: {}",
        match o.headline {
            Headline::Unconstrained | Headline::Given =>
                "the unconstrained optimum meets every limit".to_string(),
            Headline::Constrained => format!(
                "constrained (the unconstrained optimum, {:.6e} W, violates {})",
                free_power,
                out.unconstrained_violated
                    .iter()
                    .map(|n| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    );
    for line in sea_lines(&out.design) {
        say!("{line}");
    }
    say!(
        "  status            {} after {} evaluations",
        human_name(&o.optimum.status),
        o.optimum.evaluations
    );
    if let Some(b) = &bounds {
        say!(
            "  reactive bound    {:.6e} W (a per-frequency impedance: no single K, B realises it)",
            b.reactive.power_w
        );
        say!(
            "  any-force bound   {:.6e} W (an ideal 3-DOF actuator)",
            b.any_force.power_w
        );
    }
    Ok(())
}

/// Runs `spamd optimise`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let b = args.buoy.resolve()?;
    let buoy: Buoy = b.buoy;
    let hydro = args.hydro.source(&buoy)?;
    let mut problem = Problem::paper(&buoy);
    if let Some(l) = args.tether_length {
        problem.tether = Tether::Fixed { length_m: l };
    } else if let Some(r) = &args.tether_range {
        problem.tether = parse_range(r)?;
    }
    if let Some(sea) = args.sea.sea(args.wave.drag)? {
        return run_sea(args, &b, &hydro, &problem, &sea);
    }
    let omega = args.wave.omega()?;
    let drag = DragArg::regular(args.wave.drag)?;
    let wave = WaveCase {
        amplitude_m: args.wave.amplitude_m()?,
        drag: DragSettings::with_model(drag),
        depth_factor: args.wave.depth_factor(),
    };
    let hydro = hydro.at(omega)?;
    let method = match args.method {
        MethodChoice::Newton => Method::Newton,
        MethodChoice::NelderMead => Method::NelderMead,
        MethodChoice::Lbfgs => Method::Lbfgs,
    };
    let limits = args.limits.limits(&buoy)?;
    let solved =
        optimise_regular(&buoy, &hydro, &wave, &problem, method, &limits).map_err(|e| match e {
            ConstrainedError::InvalidSetting { field, value, rule } => {
                flag_error(OptimiseError::InvalidInput { field, value, rule }, args)
            }
            other => CliError::input(other),
        })?;
    let best = &solved.best;
    let regime = solved.regime;
    let opt = &best.optimum;
    let (free, free_checks) = solved.unconstrained();
    let constrained = best.report.as_deref();
    let ev = &opt.evaluation;
    let power = ev.response.power;
    let freqs = ev.modal.natural_frequencies_rad_s;
    if args.json {
        let out = solved.record(&b.name);
        let text = serde_json::to_string_pretty(&out).map_err(CliError::failure)?;
        say!("{text}");
        return Ok(());
    }
    let names = |v: &[LimitName]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.iter().map(|n| n.as_str()).collect::<Vec<_>>().join(", ")
        }
    };
    say!("{}", describe_buoy(&b.name, &buoy));
    say!(
        "best design at omega = {} rad/s ({}, drag {})",
        omega,
        match method {
            Method::Newton => "Newton",
            Method::NelderMead => "Nelder-Mead",
            Method::Lbfgs => "L-BFGS",
        },
        wire_name(&drag)
    );
    say!(
        "  {}",
        match (best.headline, best.admissibility.admissible) {
            (Headline::Unconstrained | Headline::Given, true) =>
                "the unconstrained optimum meets every limit".to_string(),
            (Headline::Constrained, true) => format!(
                "constrained optimum (the unconstrained one violates {})",
                names(&free_checks.violated)
            ),
            (_, false) => format!(
                "WARNING: NOT ADMISSIBLE: no design found meets {}",
                names(&best.admissibility.violated)
            ),
        }
    );
    say!(
        "  tether length L   {:.6} m{}",
        opt.pto.tether_length_m,
        if opt.at_lower_tether_bound {
            " (at lower bound)"
        } else {
            ""
        }
    );
    say!("  PTO stiffness K   {:.6e} N/m", opt.pto.stiffness_n_m);
    say!("  PTO damping B     {:.6e} N s/m", opt.pto.damping_n_s_m);
    say!(
        "  power             {:.6e} W (heave {:.4e}, pitch {:.4e}, cross {:.4e})",
        opt.power_w,
        power.heave_w,
        power.pitch_w,
        power.cross_w
    );
    say!(
        "  RCW               {:.6} (3/k limit {:.4})",
        opt.rcw,
        ev.limits.total_rcw
    );
    let m = Motion::of(opt);
    say!(
        "  amplitudes        surge {:.4} m, heave {:.4} m, pitch {:.3} deg",
        m.surge_amplitude_m,
        m.heave_amplitude_m,
        m.pitch_amplitude_deg
    );
    say!(
        "  tether stroke     {:.4} m amplitude; PTO force {:.4e} N amplitude",
        m.stroke_amplitude_m,
        m.pto_force_amplitude_n
    );
    for line in check_lines(&best.admissibility.checks) {
        say!("  {line}");
    }
    say!(
        "  modes             {:.4}, {:.4}, {:.4} rad/s; psi {:.2} deg; regime {}",
        freqs[0],
        freqs[1],
        freqs[2],
        ev.modal_response.psi_deg,
        human_name(&regime)
    );
    if let Some(w) = stability_warning(ev.modal.unstable, freqs) {
        say!("  {w}");
    }
    if b.buoy.power_independent_of_tether() {
        say!("  note: this buoy's power does not depend on L (heave decouples from surge and pitch): L, surge and pitch above are one of many equal optima");
    }
    if let Some(w) = linearity_warning(
        m.surge_amplitude_m,
        m.pitch_amplitude_deg,
        opt.pto.tether_length_m,
        "",
    ) {
        say!("  {w}");
    }
    say!(
        "  status            {} after {} evaluations",
        human_name(&opt.status),
        opt.evaluations
    );
    if best.headline == Headline::Constrained {
        say!(
            "unconstrained optimum (violates {}): {:.6e} W (K {:.4e} N/m, B {:.4e} N s/m, L {:.4} m)",
            names(&free_checks.violated),
            free.power_w,
            free.pto.stiffness_n_m,
            free.pto.damping_n_s_m,
            free.pto.tether_length_m
        );
    }
    if let Some(r) = constrained {
        say!("bounds under the same limits:");
        say!("  reactive bound    {:.6e} W", r.reactive_bound_w);
        say!(
            "  any-force bound   {:.6e} W (an ideal 3-DOF actuator: no tether design realises it)",
            r.any_force_bound_w
        );
        say!(
            "  active at reactive optimum: {}",
            names(&r.active_constraints)
        );
    }
    Ok(())
}
