//! `time_domain_check` cases: one simulation per (variant, frequency,
//! design, amplitude), compared with the frequency-domain response of the
//! same design in the same wave.
//!
//! `"design": "optimum"` is the frequency-domain optimum (K, B and L) at the
//! variant's `wave.amplitude_m` (default 0.1 m, the paper's operating
//! point), held fixed across the amplitudes: the check asks how far the
//! linear model of that one design drifts as the wave grows.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use serde_json::{json, Map, Value};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::time_domain::{DragVelocity, KernelSettings, TimeDomainModel};
use spamd_model::{solve_response, DragModel, DragSettings, HydroCoefficients, PtoSettings};
use spamd_optimise::passive::{optimise_frequency, Bounds, Problem, TetherChoice, Variable};

use crate::domain::{Study, Variant};
use crate::plan::Item;

/// The items of one (variant, frequency): design-major, then amplitude.
pub fn items(study: &Study) -> Vec<Item> {
    let Some(td) = &study.time_domain else {
        return Vec::new();
    };
    let designs: Vec<Option<usize>> = if td.optimum {
        vec![None]
    } else {
        (0..study.designs.len()).map(Some).collect()
    };
    designs
        .into_iter()
        .flat_map(|design| {
            (0..td.amplitudes_m.len()).map(move |amplitude| Item::TimeDomain { design, amplitude })
        })
        .collect()
}

/// Sampled radiation spectra, shared by every case of the process with the
/// same sphere, fluid, multipole tolerance and kernel settings (sampling
/// costs about 1100 multipole solves; the result is deterministic, so a
/// race only computes it twice).
type SpectrumKey = [u64; 10];
static SPECTRA: OnceLock<Mutex<HashMap<SpectrumKey, Arc<TimeDomainModel>>>> = OnceLock::new();

fn spectrum(
    study: &Study,
    v: &Variant,
    kernel: KernelSettings,
) -> Result<Arc<TimeDomainModel>, String> {
    let g = v.buoy.spec.geometry();
    let key = [
        g.radius_m.to_bits(),
        g.centre_depth_m.to_bits(),
        g.water_depth.metres().to_bits(),
        v.buoy.env.rho_kg_m3.to_bits(),
        v.buoy.env.g_m_s2.to_bits(),
        study.hydro.rel_tol.to_bits(),
        kernel.d_omega_rad_s.to_bits(),
        kernel.cutoff_rel.to_bits(),
        kernel.omega_limit_rad_s.to_bits(),
        kernel.t_max_s.to_bits(),
    ];
    let cache = SPECTRA.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(m) = cache.lock().map_err(|e| e.to_string())?.get(&key) {
        return Ok(m.clone());
    }
    let multipole = Multipole::new(
        g,
        v.buoy.env,
        MultipoleSettings {
            rel_tol: study.hydro.rel_tol,
            ..MultipoleSettings::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let model = Arc::new(TimeDomainModel::new(&multipole, kernel).map_err(|e| e.to_string())?);
    cache
        .lock()
        .map_err(|e| e.to_string())?
        .insert(key, model.clone());
    Ok(model)
}

fn dof(v: [f64; 3]) -> Value {
    json!({ "surge": v[0], "heave": v[1], "pitch": v[2] })
}

/// Runs one time-domain case.
pub fn run(
    study: &Study,
    v: &Variant,
    hydro: &HydroCoefficients,
    design: Option<usize>,
    amplitude: usize,
) -> Result<Map<String, Value>, String> {
    let td = study
        .time_domain
        .as_ref()
        .ok_or("time_domain_check without a time_domain section")?;
    let amp = td.amplitudes_m[amplitude];
    let mut m = Map::new();
    let pto: PtoSettings = match design {
        Some(d) => {
            m.insert("design".into(), json!(d));
            study.designs[d]
        }
        None => {
            let problem = Problem {
                stiffness: Variable::Free,
                damping: Variable::Free,
                tether: TetherChoice::Range(Bounds {
                    min: v.tether_min_m,
                    max: v.tether_max_m,
                }),
            };
            let settings = crate::execute_optimise::settings(study);
            let best = optimise_frequency(&v.buoy, hydro, &v.wave, &problem, &settings)
                .map_err(|e| e.to_string())?;
            m.insert("design".into(), json!("optimum"));
            m.insert("optimum_at_amplitude_m".into(), json!(v.wave.amplitude_m));
            m.insert("optimiser_status".into(), json!(best.status));
            best.pto
        }
    };
    m.insert("pto_stiffness_n_m".into(), json!(pto.stiffness_n_m));
    m.insert("pto_damping_n_s_m".into(), json!(pto.damping_n_s_m));
    m.insert("tether_length_m".into(), json!(pto.tether_length_m));
    m.insert("wave_amplitude_m".into(), json!(amp));

    let mut settings = td.settings;
    let drag_on = v.wave.drag.model != DragModel::Off && v.buoy.spec.drag_coefficient > 0.0;
    if !drag_on {
        settings.drag = DragVelocity::Off;
    }
    let model = spectrum(study, v, td.kernel)?;
    let kernel = model
        .kernel(hydro.omega_rad_s, &settings)
        .map_err(|e| e.to_string())?;
    let sim = spamd_model::time_domain::simulate(&v.buoy, &pto, hydro, &kernel, amp, &settings)
        .map_err(|e| e.to_string())?;
    let fd = solve_response(&v.buoy, hydro, &pto, amp, &v.wave.drag).map_err(|e| e.to_string())?;
    let c = sim.compare(&fd);
    let l = &sim.last;

    m.insert("status".into(), json!(sim.status));
    m.insert("td_drag".into(), json!(settings.drag));
    m.insert("td_tether".into(), json!(settings.tether));
    m.insert("fd_drag".into(), json!(v.wave.drag.model));
    m.insert("fd_drag_status".into(), json!(fd.drag.status));
    m.insert("td_power_w".into(), json!(l.power_w));
    m.insert("fd_power_w".into(), json!(fd.power.total_w));
    m.insert("power_ratio".into(), json!(c.power_ratio));
    let td_amp = [
        l.amplitudes[0],
        l.amplitudes[1],
        l.amplitudes[2].to_degrees(),
    ];
    let fd_amp = [
        fd.displacement[0].norm(),
        fd.displacement[1].norm(),
        fd.displacement[2].norm().to_degrees(),
    ];
    for (i, name) in ["surge", "heave"].iter().enumerate() {
        m.insert(format!("td_{name}_amplitude_m"), json!(td_amp[i]));
        m.insert(format!("fd_{name}_amplitude_m"), json!(fd_amp[i]));
        m.insert(format!("{name}_ratio"), json!(c.amplitude_ratios[i]));
    }
    m.insert("td_pitch_amplitude_deg".into(), json!(td_amp[2]));
    m.insert("fd_pitch_amplitude_deg".into(), json!(fd_amp[2]));
    m.insert("pitch_ratio".into(), json!(c.amplitude_ratios[2]));
    m.insert("td_stroke_amplitude_m".into(), json!(l.amplitudes[3]));
    m.insert(
        "fd_stroke_amplitude_m".into(),
        json!(fd.tether_extension_m.norm()),
    );
    m.insert("stroke_ratio".into(), json!(c.amplitude_ratios[3]));
    m.insert("phasor_rel_error".into(), dof(c.phasor_rel_errors));
    m.insert(
        "phase_error_deg".into(),
        dof(c.phase_errors_rad.map(f64::to_degrees)),
    );
    m.insert(
        "td_mean".into(),
        json!({
            "surge_m": l.means[0],
            "heave_m": l.means[1],
            "pitch_deg": l.means[2].to_degrees(),
            "extension_m": l.means[3],
        }),
    );
    if drag_on {
        let lorentz = solve_response(
            &v.buoy,
            hydro,
            &pto,
            amp,
            &DragSettings {
                model: DragModel::Lorentz,
                ..v.wave.drag
            },
        )
        .map_err(|e| e.to_string())?;
        m.insert(
            "power_ratio_vs_lorentz".into(),
            json!(l.power_w / lorentz.power.total_w),
        );
    }
    m.insert("pretension_n".into(), json!(v.buoy.pretension_n));
    m.insert("tension_min_n".into(), json!(l.tension_min_n));
    m.insert("tension_max_n".into(), json!(l.tension_max_n));
    m.insert("tension_min_run_n".into(), json!(sim.tension_min_run_n));
    m.insert("slack".into(), json!(l.tension_min_n <= 0.0));
    m.insert("heave_max_m".into(), json!(l.heave_max_m));
    m.insert(
        "emerged".into(),
        json!(l.heave_max_m > v.buoy.spec.submergence_m),
    );
    m.insert("excitation_power_w".into(), json!(l.excitation_power_w));
    m.insert("radiation_power_w".into(), json!(l.radiation_power_w));
    m.insert("drag_power_w".into(), json!(l.drag_power_w));
    m.insert("energy_residual".into(), json!(sim.energy_residual));
    m.insert("steps".into(), json!(sim.steps));
    m.insert("periods".into(), json!(sim.periods));
    m.insert("dt_s".into(), json!(sim.dt_s));
    m.insert("steady_change".into(), json!(sim.steady_change));
    m.insert(
        "kernel".into(),
        json!({
            "t_max_s": kernel.t_max_s,
            "cutoff_rad_s": kernel.cutoff_rad_s,
            "truncation_rel": kernel.truncation_rel,
            "added_mass_inf_surge_kg": kernel.added_mass_inf_kg[0],
            "added_mass_inf_heave_kg": kernel.added_mass_inf_kg[1],
        }),
    );
    if !sim.series.is_empty() {
        let s: Vec<[f64; 7]> = sim
            .series
            .iter()
            .map(|p| {
                [
                    p.t_s,
                    p.x_m,
                    p.z_m,
                    p.theta_rad,
                    p.extension_m,
                    p.tension_n,
                    p.power_w,
                ]
            })
            .collect();
        m.insert("series_t_x_z_theta_ext_tension_power".into(), json!(s));
    }
    Ok(m)
}
