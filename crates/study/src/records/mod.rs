//! Record bodies shared by several kinds and by the CLI's `--json` output:
//! hydrodynamic coefficients, a full evaluation, an optimum, and the
//! constrained results. Keys carry units; complex numbers are `[re, im]`
//! (exp(+j omega t)); docs/OUTPUTS.md defines every field.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use spamd_model::{
    Buoy, BuoySpec, Complex, DragStatus, Environment, Evaluation, HydroCoefficients,
};
use spamd_optimise::constrained::{ConstrainedReport, LimitValue, SolveStatus};
use spamd_optimise::passive::{Optimum, Status};

/// The numbers of a design that stand in for its cost, in every record
/// whose case is one design (the record header's `descriptors`) and in a
/// design optimisation's evaluated designs: computed here only, from the
/// model's [`BuoySpec::mass_properties`], so a design that breaks a rule
/// has them too. A generic counterpart has the same ones (same hull, total
/// mass and site).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Descriptors {
    /// Hull radius, m.
    pub radius_m: f64,
    /// Displaced volume, m^3.
    pub displaced_volume_m3: f64,
    /// Total (structural) mass, hull and offset mass, kg.
    pub mass_kg: f64,
    /// Hull surface area, m^2.
    pub surface_area_m2: f64,
    /// Static tether pretension, N.
    pub pretension_n: f64,
}

impl Descriptors {
    /// Those of the design `spec` in the fluid `env`, no rule checked.
    pub fn of_spec(spec: &BuoySpec, env: &Environment) -> Self {
        let m = spec.mass_properties(env);
        let r = spec.radius_m;
        Self {
            radius_m: r,
            displaced_volume_m3: m.volume_m3,
            mass_kg: m.mass_kg,
            surface_area_m2: 4.0 * std::f64::consts::PI * r * r,
            pretension_n: m.pretension_n,
        }
    }

    /// Those of a validated buoy.
    pub fn of(buoy: &Buoy) -> Self {
        Self::of_spec(&buoy.spec, &buoy.env)
    }
}

/// `[re, im]`.
pub fn complex_pair(z: Complex) -> [f64; 2] {
    [z.re, z.im]
}

/// A complex quantity per degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DofPhasors {
    /// Surge, `[re, im]`.
    pub surge: [f64; 2],
    /// Heave, `[re, im]`.
    pub heave: [f64; 2],
    /// Pitch, `[re, im]`.
    pub pitch: [f64; 2],
}

impl DofPhasors {
    fn new(v: &Vector3<Complex>) -> Self {
        Self {
            surge: complex_pair(v[0]),
            heave: complex_pair(v[1]),
            pitch: complex_pair(v[2]),
        }
    }
}

/// Hydrodynamic coefficients at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HydroFields {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Wavenumber, rad/m.
    pub wavenumber_rad_m: f64,
    /// Surge added mass A11, kg.
    pub added_mass_surge_kg: f64,
    /// Heave added mass A33, kg.
    pub added_mass_heave_kg: f64,
    /// Surge radiation damping B11, N s/m.
    pub damping_surge_n_s_m: f64,
    /// Heave radiation damping B33, N s/m.
    pub damping_heave_n_s_m: f64,
    /// Surge excitation per unit wave amplitude, N/m.
    pub excitation_surge_n_m: [f64; 2],
    /// Heave excitation per unit wave amplitude, N/m.
    pub excitation_heave_n_m: [f64; 2],
}

impl From<&HydroCoefficients> for HydroFields {
    fn from(h: &HydroCoefficients) -> Self {
        Self {
            omega_rad_s: h.omega_rad_s,
            wavenumber_rad_m: h.wavenumber_rad_m,
            added_mass_surge_kg: h.added_mass_surge_kg,
            added_mass_heave_kg: h.added_mass_heave_kg,
            damping_surge_n_s_m: h.damping_surge_n_s_m,
            damping_heave_n_s_m: h.damping_heave_n_s_m,
            excitation_surge_n_m: complex_pair(h.excitation_surge_n_m),
            excitation_heave_n_m: complex_pair(h.excitation_heave_n_m),
        }
    }
}

/// Everything about one design at one frequency: response, power split,
/// RCW and limits, modes, modal response, drag.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationFields {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// Wave amplitude, m.
    pub wave_amplitude_m: f64,
    /// Velocity phasors (m/s, m/s, rad/s).
    pub velocity: DofPhasors,
    /// Displacement phasors (m, m, rad).
    pub displacement: DofPhasors,
    /// |surge|, m.
    pub surge_amplitude_m: f64,
    /// |heave|, m.
    pub heave_amplitude_m: f64,
    /// |pitch|, degrees.
    pub pitch_amplitude_deg: f64,
    /// |surge velocity|, m/s.
    pub surge_velocity_amplitude_m_s: f64,
    /// |heave velocity|, m/s.
    pub heave_velocity_amplitude_m_s: f64,
    /// |pitch velocity|, rad/s.
    pub pitch_velocity_amplitude_rad_s: f64,
    /// Tether extension phasor, m.
    pub tether_extension_m: [f64; 2],
    /// Tether extension rate phasor, m/s.
    pub tether_velocity_m_s: [f64; 2],
    /// |tether extension| (stroke amplitude), m.
    pub stroke_amplitude_m: f64,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Heave part of the power, W.
    pub power_heave_w: f64,
    /// Pitch part of the power, W.
    pub power_pitch_w: f64,
    /// Cross part of the power, W.
    pub power_cross_w: f64,
    /// Incident wave power per metre of crest, W/m.
    pub wave_power_w_m: f64,
    /// Relative capture width P / (2 r J).
    pub rcw: f64,
    /// Heave-only limit 1/k as RCW.
    pub rcw_limit_heave: f64,
    /// Three-DOF limit 3/k as RCW.
    pub rcw_limit_total: f64,
    /// Natural frequencies of modes 1-3, rad/s (negative: unstable mode).
    pub natural_frequencies_rad_s: [f64; 3],
    /// `mode_shapes[i][j]`: DOF j (surge, heave, pitch) of mode i.
    pub mode_shapes: [[f64; 3]; 3],
    /// True if a mode is statically unstable.
    pub unstable: bool,
    /// Decoupled heave natural frequency estimate, rad/s.
    pub decoupled_heave_rad_s: f64,
    /// Decoupled surge (pendulum) natural frequency estimate, rad/s.
    pub decoupled_surge_rad_s: f64,
    /// Modal amplitudes, `[re, im]` each.
    pub modal_amplitudes: Vec<[f64; 2]>,
    /// Tether velocity contributed by each mode, m/s.
    pub modal_pto_velocities_m_s: [[f64; 2]; 3],
    /// Phase of mode 2 relative to mode 1 at the PTO, degrees.
    pub psi_deg: f64,
    /// Linear solves of the drag fixed point.
    pub drag_iterations: usize,
    /// Linearised surge drag damping, N s/m.
    pub drag_damping_surge_n_s_m: f64,
    /// Linearised heave drag damping, N s/m.
    pub drag_damping_heave_n_s_m: f64,
    /// How the drag fixed point ended (record version 1: `status`).
    pub drag_status: DragStatus,
    /// Static tether angle alpha, degrees.
    pub alpha_deg: f64,
    /// Tether pretension, N.
    pub pretension_n: f64,
    /// Trajectory samples `[t, x, z, theta]` over one period, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory_t_x_z_theta: Option<Vec<[f64; 4]>>,
}

impl EvaluationFields {
    /// The fields of `e` of `buoy`, with `trajectory_samples` samples per
    /// period (0: none).
    pub fn new(e: &Evaluation, buoy: &Buoy, trajectory_samples: usize) -> Self {
        let r = &e.response;
        let m = &e.modal;
        let shape = |i: usize| {
            [
                m.mode_shapes[(0, i)],
                m.mode_shapes[(1, i)],
                m.mode_shapes[(2, i)],
            ]
        };
        let amplitude = |i: usize| r.displacement[i].norm();
        Self {
            omega_rad_s: r.omega_rad_s,
            wave_amplitude_m: r.wave_amplitude_m,
            velocity: DofPhasors::new(&r.velocity),
            displacement: DofPhasors::new(&r.displacement),
            surge_amplitude_m: amplitude(0),
            heave_amplitude_m: amplitude(1),
            pitch_amplitude_deg: amplitude(2).to_degrees(),
            surge_velocity_amplitude_m_s: r.velocity[0].norm(),
            heave_velocity_amplitude_m_s: r.velocity[1].norm(),
            pitch_velocity_amplitude_rad_s: r.velocity[2].norm(),
            tether_extension_m: complex_pair(r.tether_extension_m),
            tether_velocity_m_s: complex_pair(r.tether_velocity_m_s),
            stroke_amplitude_m: r.tether_extension_m.norm(),
            power_w: r.power.total_w,
            power_heave_w: r.power.heave_w,
            power_pitch_w: r.power.pitch_w,
            power_cross_w: r.power.cross_w,
            wave_power_w_m: e.flux.power_per_metre_w_m,
            rcw: e.rcw,
            rcw_limit_heave: e.limits.heave_rcw,
            rcw_limit_total: e.limits.total_rcw,
            natural_frequencies_rad_s: m.natural_frequencies_rad_s,
            mode_shapes: [shape(0), shape(1), shape(2)],
            unstable: m.unstable,
            decoupled_heave_rad_s: m.decoupled.heave_rad_s,
            decoupled_surge_rad_s: m.decoupled.surge_rad_s,
            modal_amplitudes: e
                .modal_response
                .amplitudes
                .iter()
                .map(|z| complex_pair(*z))
                .collect(),
            modal_pto_velocities_m_s: e.modal_response.pto_velocities_m_s.map(complex_pair),
            psi_deg: e.modal_response.psi_deg,
            drag_iterations: r.drag.iterations,
            drag_damping_surge_n_s_m: r.drag.damping_surge_n_s_m,
            drag_damping_heave_n_s_m: r.drag.damping_heave_n_s_m,
            drag_status: r.drag.status,
            alpha_deg: buoy.alpha_rad.to_degrees(),
            pretension_n: buoy.pretension_n,
            trajectory_t_x_z_theta: (trajectory_samples > 0).then(|| {
                r.trajectory(trajectory_samples)
                    .iter()
                    .map(|s| [s.t_s, s.x_m, s.z_m, s.theta_rad])
                    .collect()
            }),
        }
    }
}

/// An optimum at one frequency: its evaluation and the design behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimumFields {
    /// The evaluation at the optimum.
    #[serde(flatten)]
    pub evaluation: EvaluationFields,
    /// Optimal PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// Optimal PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Optimal tether length, m.
    pub tether_length_m: f64,
    /// L / r.
    pub tether_length_over_radius: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// How the local refinement ended.
    pub optimiser_status: Status,
    /// L on its lower bound.
    pub at_lower_tether_bound: bool,
    /// L on its upper bound.
    pub at_upper_tether_bound: bool,
    /// Why the optimiser status is not `converged`, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimiser_note: Option<String>,
}

impl OptimumFields {
    /// The fields of `o` of `buoy`.
    pub fn new(o: &Optimum, buoy: &Buoy, trajectory_samples: usize) -> Self {
        Self {
            evaluation: EvaluationFields::new(&o.evaluation, buoy, trajectory_samples),
            pto_stiffness_n_m: o.pto.stiffness_n_m,
            pto_damping_n_s_m: o.pto.damping_n_s_m,
            tether_length_m: o.pto.tether_length_m,
            tether_length_over_radius: o.pto.tether_length_m / buoy.radius_m(),
            evaluations: o.evaluations,
            optimiser_status: o.status,
            at_lower_tether_bound: o.at_lower_tether_bound,
            at_upper_tether_bound: o.at_upper_tether_bound,
            optimiser_note: o.note.clone(),
        }
    }
}

/// The limits applied, pitch in degrees (`null`: not limited).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitsFields {
    /// Stroke amplitude limit, m.
    pub max_stroke_m: Option<f64>,
    /// Surge amplitude limit, m.
    pub max_surge_m: Option<f64>,
    /// Heave amplitude limit, m.
    pub max_heave_m: Option<f64>,
    /// Pitch amplitude limit, degrees.
    pub max_pitch_deg: Option<f64>,
    /// PTO force amplitude limit, N.
    pub max_pto_force_n: Option<f64>,
    /// Taut-tether margin, N.
    pub taut_margin_n: Option<f64>,
    /// Surface clearance margin, m.
    pub surface_margin_m: Option<f64>,
    /// Bed clearance margin, m.
    pub bed_margin_m: Option<f64>,
}

/// The best passive design within the limits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassiveConstrainedFields {
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Mean power, W.
    pub power_w: f64,
    /// RCW.
    pub rcw: f64,
    /// Largest relative limit excess (0 when feasible).
    pub violation: f64,
    /// Meets every limit.
    pub feasible: bool,
    /// Binding limits.
    pub active: Vec<&'static str>,
}

/// The reactive (complex PTO force) optimum of the cone program.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReactiveFields {
    /// Solver status.
    pub status: SolveStatus,
    /// Optimal tether force, N, `[re, im]`.
    pub force_n: [f64; 2],
    /// Equivalent PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Equivalent PTO stiffness, N/m (negative: reactive control).
    pub pto_stiffness_n_m: f64,
    /// True when the stiffness is negative.
    pub reactive_control: bool,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Drag fixed-point solves.
    pub drag_iterations: usize,
}

/// A design found on the full model with signed K (drag on).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedFields {
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Mean power, W.
    pub power_w: f64,
    /// Meets every limit.
    pub feasible: bool,
}

/// A (K, B, L) design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefinedDesign {
    /// PTO stiffness, N/m (negative: reactive control).
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
}

/// One limit at the reactive optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitValueFields {
    /// Which limit.
    pub name: &'static str,
    /// The bound (m, rad or N).
    pub limit: f64,
    /// The quantity at the optimum.
    pub value: f64,
    /// value / limit.
    pub ratio: f64,
    /// Shadow price, W per unit of the limit.
    pub dual_w_per_unit: Option<f64>,
    /// The limit binds.
    pub active: bool,
}

impl From<&LimitValue> for LimitValueFields {
    fn from(v: &LimitValue) -> Self {
        Self {
            name: v.name.as_str(),
            limit: v.limit,
            value: v.value,
            ratio: v.ratio,
            dual_w_per_unit: v.dual_w_per_unit,
            active: v.active,
        }
    }
}

/// The constrained results at one frequency (docs/SPEC.md section 9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstrainedFields {
    /// The limits applied.
    pub limits: LimitsFields,
    /// Best passive design within the limits.
    pub passive_constrained: PassiveConstrainedFields,
    /// Reactive bound, W.
    pub reactive_bound_w: f64,
    /// The design that realises the reactive bound (evaluating it gives
    /// `reactive_bound_w`); `None` when none does.
    pub reactive_bound_design: Option<RefinedDesign>,
    /// Reactive bound as RCW.
    pub reactive_bound_rcw: f64,
    /// Any-force bound, W.
    pub any_force_bound_w: f64,
    /// Any-force bound as RCW.
    pub any_force_bound_rcw: f64,
    /// The cone program's reactive optimum.
    pub reactive: ReactiveFields,
    /// With drag: the best signed-K design on the full model.
    pub reactive_refined: Option<RefinedFields>,
    /// Solver status of the any-force problem.
    pub any_force_status: SolveStatus,
    /// Limits binding at the reactive optimum.
    pub active_constraints: Vec<&'static str>,
    /// Every limit at the reactive optimum.
    pub limit_values: Vec<LimitValueFields>,
}

impl From<&ConstrainedReport> for ConstrainedFields {
    fn from(report: &ConstrainedReport) -> Self {
        let l = &report.limits;
        let r = &report.reactive;
        let p = &report.passive;
        Self {
            limits: LimitsFields {
                max_stroke_m: l.max_stroke_m,
                max_surge_m: l.max_surge_m,
                max_heave_m: l.max_heave_m,
                max_pitch_deg: l.max_pitch_rad.map(f64::to_degrees),
                max_pto_force_n: l.max_pto_force_n,
                taut_margin_n: l.taut_margin_n,
                surface_margin_m: l.surface_margin_m,
                bed_margin_m: l.bed_margin_m,
            },
            passive_constrained: PassiveConstrainedFields {
                pto_stiffness_n_m: p.pto.stiffness_n_m,
                pto_damping_n_s_m: p.pto.damping_n_s_m,
                tether_length_m: p.pto.tether_length_m,
                power_w: p.power_w,
                rcw: report.passive_rcw,
                violation: p.violation,
                feasible: p.feasible,
                active: p.active.iter().map(|n| n.as_str()).collect(),
            },
            reactive_bound_w: report.reactive_bound_w,
            reactive_bound_design: report.reactive_bound_design.map(|p| RefinedDesign {
                pto_stiffness_n_m: p.stiffness_n_m,
                pto_damping_n_s_m: p.damping_n_s_m,
                tether_length_m: p.tether_length_m,
            }),
            reactive_bound_rcw: report.reactive_rcw,
            any_force_bound_w: report.any_force_bound_w,
            any_force_bound_rcw: report.any_force_rcw,
            reactive: ReactiveFields {
                status: r.status.clone(),
                force_n: complex_pair(r.force_n),
                pto_damping_n_s_m: r.pto_damping_n_s_m,
                pto_stiffness_n_m: r.pto_stiffness_n_m,
                reactive_control: r.reactive,
                tether_length_m: r.tether_length_m,
                drag_iterations: r.drag.iterations,
            },
            reactive_refined: report.reactive_refined.as_ref().map(|d| RefinedFields {
                pto_stiffness_n_m: d.pto.stiffness_n_m,
                pto_damping_n_s_m: d.pto.damping_n_s_m,
                tether_length_m: d.pto.tether_length_m,
                power_w: d.power_w,
                feasible: d.feasible,
            }),
            any_force_status: report.any_force.status.clone(),
            active_constraints: report
                .active_constraints
                .iter()
                .map(|n| n.as_str())
                .collect(),
            limit_values: report
                .limit_values
                .iter()
                .map(LimitValueFields::from)
                .collect(),
        }
    }
}
