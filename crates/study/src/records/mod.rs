//! JSON records of results. Keys carry units; complex numbers are `[re, im]`
//! (exp(+j omega t)). The same shapes are printed by the CLI.

use nalgebra::Vector3;
use serde_json::{json, Map, Value};
use spamd_model::{Buoy, Complex, Evaluation, HydroCoefficients};

/// `[re, im]`.
pub fn complex_pair(z: Complex) -> [f64; 2] {
    [z.re, z.im]
}

fn dof_object(v: &Vector3<Complex>) -> Value {
    json!({ "surge": complex_pair(v[0]), "heave": complex_pair(v[1]), "pitch": complex_pair(v[2]) })
}

/// Hydrodynamic coefficients as a JSON object.
pub fn hydro_json(h: &HydroCoefficients) -> Map<String, Value> {
    let v = json!({
        "omega_rad_s": h.omega_rad_s,
        "wavenumber_rad_m": h.wavenumber_rad_m,
        "added_mass_surge_kg": h.added_mass_surge_kg,
        "added_mass_heave_kg": h.added_mass_heave_kg,
        "damping_surge_n_s_m": h.damping_surge_n_s_m,
        "damping_heave_n_s_m": h.damping_heave_n_s_m,
        "excitation_surge_n_m": complex_pair(h.excitation_surge_n_m),
        "excitation_heave_n_m": complex_pair(h.excitation_heave_n_m),
    });
    into_map(v)
}

/// Everything about one evaluation as a JSON object: response, power split,
/// RCW and limits, modes, modal response, drag.
pub fn evaluation_json(
    e: &Evaluation,
    buoy: &Buoy,
    trajectory_samples: usize,
) -> Map<String, Value> {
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
    let amplitude = |i: usize| r.displacement[i].norm();
    let mut v = into_map(json!({
        "omega_rad_s": r.omega_rad_s,
        "wave_amplitude_m": r.wave_amplitude_m,
        "velocity": dof_object(&r.velocity),
        "displacement": dof_object(&r.displacement),
        "surge_amplitude_m": amplitude(0),
        "heave_amplitude_m": amplitude(1),
        "pitch_amplitude_deg": amplitude(2).to_degrees(),
        "surge_velocity_amplitude_m_s": r.velocity[0].norm(),
        "heave_velocity_amplitude_m_s": r.velocity[1].norm(),
        "pitch_velocity_amplitude_rad_s": r.velocity[2].norm(),
        "tether_extension_m": complex_pair(r.tether_extension_m),
        "tether_velocity_m_s": complex_pair(r.tether_velocity_m_s),
        "stroke_amplitude_m": r.tether_extension_m.norm(),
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
    }));
    if trajectory_samples > 0 {
        let t: Vec<[f64; 4]> = r
            .trajectory(trajectory_samples)
            .iter()
            .map(|s| [s.t_s, s.x_m, s.z_m, s.theta_rad])
            .collect();
        v.insert("trajectory_t_x_z_theta".into(), json!(t));
    }
    v
}

/// Unwraps a JSON object.
pub fn into_map(v: Value) -> Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => unreachable!("json! object literal"),
    }
}
