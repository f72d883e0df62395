//! `spamd optimise`: the globally optimal passive PTO (K >= 0, B >= 0) and
//! tether length of a buoy (a preset, a study's buoy object, design flags)
//! at one wave frequency or in a sea state.

use spamd_model::{Buoy, DragSettings, LimitName, WaveCase};
use spamd_optimise::admissible::{optimise_admissible, Headline};
use spamd_optimise::passive::{classify_regime, Method, OptimiseError, Optimum, Problem, Settings};

use spamd_optimise::sea_state::{
    optimise_sea_state_converged, sea_bounds, SeaLimits, SeaStateSettings, SpectralSea,
};

use super::common::{
    describe_buoy, human_name, linearity_warning, stability_warning, wire_name, BuoyArgs, DragArg,
    Hydro, HydroArgs, ResolvedBuoy, WaveArgs,
};
use super::limits::check_lines;
use super::sea::{SeaFlags, SeaJson, SpectrumArgs};
use spamd_optimise::constrained::{ConstrainedError, ConstrainedSettings};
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

/// A design's motion amplitudes and PTO force amplitude.
#[derive(serde::Serialize)]
struct Motion {
    surge_amplitude_m: f64,
    heave_amplitude_m: f64,
    pitch_amplitude_deg: f64,
    stroke_amplitude_m: f64,
    pto_force_amplitude_n: f64,
}

impl Motion {
    fn of(o: &Optimum) -> Self {
        let r = &o.evaluation.response;
        let w = r.omega_rad_s;
        let z = spamd_model::Complex::new(o.pto.damping_n_s_m, -o.pto.stiffness_n_m / w);
        Self {
            surge_amplitude_m: r.displacement[0].norm(),
            heave_amplitude_m: r.displacement[1].norm(),
            pitch_amplitude_deg: r.displacement[2].norm().to_degrees(),
            stroke_amplitude_m: r.tether_extension_m.norm(),
            pto_force_amplitude_n: (z * r.tether_velocity_m_s).norm(),
        }
    }
}

/// The unconstrained optimum beside the headline.
#[derive(serde::Serialize)]
struct UnconstrainedJson {
    tether_length_m: f64,
    pto_stiffness_n_m: f64,
    pto_damping_n_s_m: f64,
    power_w: f64,
    rcw: f64,
    admissible: bool,
    violated: Vec<LimitName>,
    #[serde(flatten)]
    motion: Motion,
}

/// The `--json` output of `spamd optimise`: the headline (the best design
/// under the limits), the unconstrained optimum beside it and, with limits,
/// the bounds (docs/OUTPUTS.md section 10).
#[derive(serde::Serialize)]
struct OptimiseJson {
    omega_rad_s: f64,
    buoy: String,
    method: Method,
    drag: spamd_model::DragModel,
    wave_amplitude_m: f64,
    tether_bounds_m: Option<[f64; 2]>,
    headline: Headline,
    tether_length_m: f64,
    pto_stiffness_n_m: f64,
    pto_damping_n_s_m: f64,
    power_w: f64,
    rcw: f64,
    admissible: bool,
    violated: Vec<LimitName>,
    limit_checks: Vec<spamd_model::LimitValue>,
    #[serde(flatten)]
    motion: Motion,
    evaluations: usize,
    optimiser_status: spamd_optimise::passive::Status,
    optimiser_note: Option<String>,
    drag_status: spamd_model::DragStatus,
    drag_iterations: usize,
    regime: spamd_optimise::passive::Regime,
    at_lower_tether_bound: bool,
    natural_frequencies_rad_s: [f64; 3],
    unstable: bool,
    power_heave_w: f64,
    power_pitch_w: f64,
    power_cross_w: f64,
    psi_deg: f64,
    rcw_limit_heave: f64,
    rcw_limit_surge: f64,
    rcw_limit_total: f64,
    wave_power_w_m: f64,
    unconstrained: UnconstrainedJson,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    constrained: Option<spamd_study::ConstrainedFields>,
}

/// The sea-state optimum under the limits as `--json` prints it.
#[derive(serde::Serialize)]
struct SeaOptimiseJson {
    buoy: String,
    headline: Headline,
    #[serde(flatten)]
    design: SeaJson,
    evaluations: usize,
    optimiser_status: spamd_optimise::passive::Status,
    unconstrained_power_w: f64,
    unconstrained_violated: Vec<LimitName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reactive_bound_w: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    any_force_bound_w: Option<f64>,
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
    let limits = SeaLimits {
        limits: args.limits.limits(buoy)?,
        statistic: sea.statistic,
    };
    let c = optimise_sea_state_converged(
        buoy,
        SpectralSea {
            spectrum: &sea.spectrum,
            source: &*hydro.source,
            range_rad_s: hydro.range_rad_s,
            quadrature: &sea.quadrature,
        },
        &sea.drag,
        args.wave.depth_factor(),
        problem,
        &SeaStateSettings::default(),
        &limits,
    )
    .map_err(|e| flag_error(e, args))?;
    let o = &c.optimum;
    let bounds = if args.bounds {
        Some(
            sea_bounds(
                buoy,
                &c.hydro,
                &c.sea,
                &sea.drag,
                problem.tether,
                &limits,
                &ConstrainedSettings::default(),
            )
            .map_err(|e| flag_error(e, args))?,
        )
    } else {
        None
    };
    let (free_power, free_violated) = match &o.unconstrained {
        Some(u) => (u.0.response.mean_power_w, u.1.violated.clone()),
        None => (o.optimum.response.mean_power_w, Vec::new()),
    };
    let unstable = super::sea::unstable_in_sea(buoy, &c.hydro, &o.optimum.pto);
    let out = SeaOptimiseJson {
        buoy: b.name.clone(),
        headline: o.headline,
        design: SeaJson::new(
            sea,
            &o.optimum.pto,
            &o.optimum.response,
            &o.admissibility,
            c.quadrature_error_rel,
            c.sea.components.len(),
            unstable,
        ),
        evaluations: o.optimum.evaluations,
        optimiser_status: o.optimum.status,
        unconstrained_power_w: free_power,
        unconstrained_violated: free_violated,
        reactive_bound_w: bounds.as_ref().map(|b| b.reactive.power_w),
        any_force_bound_w: bounds.as_ref().map(|b| b.any_force.power_w),
    };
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
    for line in out.design.lines() {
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
    let settings = Settings::with_method(method);
    problem
        .tether
        .validate(&buoy)
        .map_err(|e| flag_error(e, args))?;
    let limits = args.limits.limits(&buoy)?;
    let best = optimise_admissible(
        &buoy,
        &hydro,
        &wave,
        &problem,
        &settings,
        &limits,
        &ConstrainedSettings::default(),
        true,
    )
    .map_err(|e| match e {
        ConstrainedError::InvalidSetting { field, value, rule } => {
            flag_error(OptimiseError::InvalidInput { field, value, rule }, args)
        }
        other => CliError::input(other),
    })?;
    let opt = &best.optimum;
    let regime = classify_regime(opt, omega, settings.regime_tol);
    let (free, free_checks) = match &best.unconstrained {
        Some(u) => (&u.0, &u.1),
        None => (opt, &best.admissibility),
    };
    let constrained = best.report.as_deref();
    let ev = &opt.evaluation;
    let power = ev.response.power;
    let freqs = ev.modal.natural_frequencies_rad_s;
    if args.json {
        let out = OptimiseJson {
            omega_rad_s: omega,
            buoy: b.name.clone(),
            method,
            drag,
            wave_amplitude_m: wave.amplitude_m,
            tether_bounds_m: match problem.tether {
                Tether::Fixed { .. } => None,
                Tether::Range { min_m, max_m } => Some([min_m, max_m]),
            },
            headline: best.headline,
            tether_length_m: opt.pto.tether_length_m,
            pto_stiffness_n_m: opt.pto.stiffness_n_m,
            pto_damping_n_s_m: opt.pto.damping_n_s_m,
            power_w: opt.power_w,
            rcw: opt.rcw,
            admissible: best.admissibility.admissible,
            violated: best.admissibility.violated.clone(),
            limit_checks: best.admissibility.checks.clone(),
            motion: Motion::of(opt),
            evaluations: opt.evaluations,
            optimiser_status: opt.status,
            optimiser_note: opt.note.clone(),
            drag_status: ev.response.drag.status,
            drag_iterations: ev.response.drag.iterations,
            regime,
            at_lower_tether_bound: opt.at_lower_tether_bound,
            natural_frequencies_rad_s: freqs,
            unstable: ev.modal.unstable,
            power_heave_w: power.heave_w,
            power_pitch_w: power.pitch_w,
            power_cross_w: power.cross_w,
            psi_deg: ev.modal_response.psi_deg,
            rcw_limit_heave: ev.limits.heave_rcw,
            rcw_limit_surge: ev.limits.surge_rcw,
            rcw_limit_total: ev.limits.total_rcw,
            wave_power_w_m: ev.flux.power_per_metre_w_m,
            unconstrained: UnconstrainedJson {
                tether_length_m: free.pto.tether_length_m,
                pto_stiffness_n_m: free.pto.stiffness_n_m,
                pto_damping_n_s_m: free.pto.damping_n_s_m,
                power_w: free.power_w,
                rcw: free.rcw,
                admissible: free_checks.admissible,
                violated: free_checks.violated.clone(),
                motion: Motion::of(free),
            },
            constrained: constrained.map(spamd_study::ConstrainedFields::from),
        };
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
