//! `time_domain_check`: one simulation per (variant, frequency, design,
//! amplitude), compared with the frequency-domain response of the same
//! design in the same wave (docs/SPEC.md section 11).
//!
//! `"design": "optimum"` is the frequency-domain optimum (K, B and L) at the
//! variant's `wave.amplitude_m` (default 0.1 m, the paper's operating
//! point), held fixed across the amplitudes: the check asks how far the
//! linear model of that one design drifts as the wave grows.

mod figures;
mod summary;
mod validate;
mod wire;

use std::collections::HashMap;

use rayon::prelude::*;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use spamd_model::time_domain::{
    DragVelocity, KernelSettings, SimulationSettings, SimulationStatus, TetherModel,
    TimeDomainModel,
};
use spamd_model::{solve_response, DragModel, DragSettings, DragStatus, PtoSettings};
use spamd_optimise::passive::{optimise_frequency, Status};

use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::PtoWire;
use crate::hydro::{geometry_key, GeometryKey};
use crate::kinds::{Kind, StudyKind};
use crate::study::{designs, Common, Ctx, Variant};

pub(crate) use summary::TimeDomainSummary;

/// A named design choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DesignChoiceWire {
    /// The frequency-domain optimum (K, B and L) at each frequency.
    Optimum,
}

/// The time-domain check's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainCheckWire {
    /// The designs to simulate at every frequency (or `design`).
    #[serde(default)]
    pub designs: Vec<PtoWire>,
    /// `"optimum"` checks the frequency-domain optimum (K, B, L at each
    /// frequency, at `wave.amplitude_m`) instead of `designs`.
    #[serde(default)]
    pub design: Option<DesignChoiceWire>,
    /// Wave amplitudes and simulator options.
    pub time_domain: wire::TimeDomainWire,
}

/// The validated `time_domain` section.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TimeDomainStudy {
    /// Wave amplitudes, m, in file order.
    pub amplitudes_m: Vec<f64>,
    /// Check the frequency-domain optimum at each frequency (instead of designs).
    pub optimum: bool,
    /// Simulator settings (drag is switched off per variant when its
    /// `wave.drag` is off).
    pub settings: SimulationSettings,
    /// Radiation kernel settings.
    pub kernel: KernelSettings,
}

/// A validated time-domain check.
pub(crate) struct TimeDomainCheck {
    designs: Vec<PtoSettings>,
    td: TimeDomainStudy,
}

/// One case.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TimeDomainItem {
    omega_rad_s: f64,
    /// Design index, or `None` for the optimum.
    design: Option<usize>,
    amplitude: usize,
}

/// Which design a record checks: an index into `designs` or `"optimum"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub(crate) enum DesignRef {
    /// Index into `designs`.
    Index(usize),
    /// The frequency-domain optimum.
    Named(DesignChoiceWire),
}

/// Per-DOF values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Dof {
    /// Surge.
    pub surge: f64,
    /// Heave.
    pub heave: f64,
    /// Pitch.
    pub pitch: f64,
}

/// Mean offsets of the steady time-domain motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct TdMean {
    /// Mean surge, m.
    pub surge_m: f64,
    /// Mean heave, m.
    pub heave_m: f64,
    /// Mean pitch, degrees.
    pub pitch_deg: f64,
    /// Mean tether extension, m.
    pub extension_m: f64,
}

/// The radiation kernel used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct KernelFields {
    /// Truncation time, s.
    pub t_max_s: f64,
    /// Frequency cut-off of the damping integral, rad/s.
    pub cutoff_rad_s: f64,
    /// Relative size of the kernel at its truncation.
    pub truncation_rel: f64,
    /// Infinite-frequency surge added mass, kg.
    pub added_mass_inf_surge_kg: f64,
    /// Infinite-frequency heave added mass, kg.
    pub added_mass_inf_heave_kg: f64,
}

/// One simulation against the frequency-domain model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct TimeDomainBody {
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// The design checked.
    pub design: DesignRef,
    /// The amplitude the optimum was found at, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum_at_amplitude_m: Option<f64>,
    /// How that optimisation ended.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimiser_status: Option<Status>,
    /// PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Tether length, m.
    pub tether_length_m: f64,
    /// Wave amplitude simulated, m.
    pub wave_amplitude_m: f64,
    /// How the simulation ended (record version 1: `status`).
    pub simulation_status: SimulationStatus,
    /// Drag of the simulator.
    pub td_drag: DragVelocity,
    /// Tether model of the simulator.
    pub td_tether: TetherModel,
    /// Drag linearisation of the frequency-domain reference.
    pub fd_drag: DragModel,
    /// Its fixed-point status.
    pub fd_drag_status: DragStatus,
    /// Time-domain mean power, W.
    pub td_power_w: f64,
    /// Frequency-domain power, W.
    pub fd_power_w: f64,
    /// td / fd power.
    pub power_ratio: f64,
    /// Time-domain surge amplitude, m.
    pub td_surge_amplitude_m: f64,
    /// Frequency-domain surge amplitude, m.
    pub fd_surge_amplitude_m: f64,
    /// td / fd surge amplitude.
    pub surge_ratio: f64,
    /// Time-domain heave amplitude, m.
    pub td_heave_amplitude_m: f64,
    /// Frequency-domain heave amplitude, m.
    pub fd_heave_amplitude_m: f64,
    /// td / fd heave amplitude.
    pub heave_ratio: f64,
    /// Time-domain pitch amplitude, degrees.
    pub td_pitch_amplitude_deg: f64,
    /// Frequency-domain pitch amplitude, degrees.
    pub fd_pitch_amplitude_deg: f64,
    /// td / fd pitch amplitude.
    pub pitch_ratio: f64,
    /// Time-domain stroke amplitude, m.
    pub td_stroke_amplitude_m: f64,
    /// Frequency-domain stroke amplitude, m.
    pub fd_stroke_amplitude_m: f64,
    /// td / fd stroke amplitude.
    pub stroke_ratio: f64,
    /// Relative error of the first-harmonic phasors.
    pub phasor_rel_error: Dof,
    /// Phase error of the first harmonic, degrees.
    pub phase_error_deg: Dof,
    /// Mean offsets.
    pub td_mean: TdMean,
    /// Time-domain power over the Lorentz-linearised power (drag on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_ratio_vs_lorentz: Option<f64>,
    /// Pretension, N.
    pub pretension_n: f64,
    /// Least tension of the last period, N.
    pub tension_min_n: f64,
    /// Largest tension of the last period, N.
    pub tension_max_n: f64,
    /// Least tension of the whole run, N.
    pub tension_min_run_n: f64,
    /// The tether went slack in the last period.
    pub slack: bool,
    /// Largest heave of the last period, m.
    pub heave_max_m: f64,
    /// The sphere's top rose above the surface.
    pub emerged: bool,
    /// Excitation power, W.
    pub excitation_power_w: f64,
    /// Radiated power, W.
    pub radiation_power_w: f64,
    /// Drag power, W.
    pub drag_power_w: f64,
    /// Energy balance residual (relative).
    pub energy_residual: f64,
    /// Time steps.
    pub steps: usize,
    /// Periods simulated.
    pub periods: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Last period-to-period relative change.
    pub steady_change: f64,
    /// The radiation kernel.
    pub kernel: KernelFields,
    /// Every n-th step `[t, x, z, theta, extension, tension, power]`, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series_t_x_z_theta_ext_tension_power: Option<Vec<[f64; 7]>>,
}

impl Kind for TimeDomainCheck {
    const KIND: StudyKind = StudyKind::TimeDomainCheck;
    const TITLE: &'static str = "time-domain check";
    type Wire = TimeDomainCheckWire;
    type Item = TimeDomainItem;
    type Body = TimeDomainBody;
    type Summary = TimeDomainSummary;
    /// Sampled radiation spectra, one per sphere geometry of the study
    /// (sampling costs about 1100 solves of the source).
    type Shared = HashMap<GeometryKey, TimeDomainModel>;

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        let designs = designs(cx, &wire.designs, &common.variants)?;
        let td = validate::check(
            cx,
            &wire.time_domain,
            wire.design.is_some(),
            &designs,
            &common.hydro,
        )?;
        Ok(Self { designs, td })
    }

    fn items(&self, common: &Common, _variant: &Variant) -> Vec<TimeDomainItem> {
        let designs: Vec<Option<usize>> = if self.td.optimum {
            vec![None]
        } else {
            (0..self.designs.len()).map(Some).collect()
        };
        let amplitudes = self.td.amplitudes_m.len();
        let mut items = Vec::new();
        for &omega_rad_s in &common.frequencies_rad_s {
            for &design in &designs {
                for amplitude in 0..amplitudes {
                    items.push(TimeDomainItem {
                        omega_rad_s,
                        design,
                        amplitude,
                    });
                }
            }
        }
        items
    }

    fn prepare(&self, run: &RunContext<'_>) -> Result<Self::Shared, StudyError> {
        let mut buoys = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for v in &run.common.variants {
            if seen.insert(geometry_key(&v.buoy)) {
                buoys.push(v.buoy);
            }
        }
        let kernel = self.td.kernel;
        buoys
            .par_iter()
            .map(|b| {
                let source = run.hydro.source(b)?;
                Ok((
                    geometry_key(b),
                    TimeDomainModel::new(source.as_ref(), kernel)?,
                ))
            })
            .collect::<Result<HashMap<_, _>, spamd_model::ModelError>>()
            .map_err(|e| StudyError::Request(format!("radiation kernel: {e}")))
    }

    fn run(
        &self,
        run: &RunContext<'_>,
        shared: &Self::Shared,
        v: &Variant,
        item: &TimeDomainItem,
    ) -> Result<TimeDomainBody, String> {
        simulate_case(self, run, shared, v, item)
    }

    fn summarise(&self, common: &Common, records: &[Record<TimeDomainBody>]) -> TimeDomainSummary {
        summary::summarise(common, records)
    }

    fn figures(
        &self,
        common: &Common,
        records: &[Record<TimeDomainBody>],
        _summary: &TimeDomainSummary,
        figures: &mut Figures,
    ) -> Result<(), StudyError> {
        figures::render(common, records, figures)
    }
}

fn simulate_case(
    kind: &TimeDomainCheck,
    run: &RunContext<'_>,
    spectra: &HashMap<GeometryKey, TimeDomainModel>,
    v: &Variant,
    item: &TimeDomainItem,
) -> Result<TimeDomainBody, String> {
    let td = &kind.td;
    let amp = td.amplitudes_m[item.amplitude];
    let (hydro, _) = run
        .hydro
        .get(&v.buoy, item.omega_rad_s)
        .map_err(|e| e.to_string())?;
    let (design, pto, optimum_at_amplitude_m, optimiser_status) = match item.design {
        Some(d) => (DesignRef::Index(d), kind.designs[d], None, None),
        None => {
            let best = optimise_frequency(
                &v.buoy,
                &hydro,
                &v.wave,
                &v.free_problem(),
                &run.common.optimiser,
            )
            .map_err(|e| e.to_string())?;
            (
                DesignRef::Named(DesignChoiceWire::Optimum),
                best.pto,
                Some(v.wave.amplitude_m),
                Some(best.status),
            )
        }
    };
    let mut settings = td.settings;
    let drag_on = v.wave.drag.model != DragModel::Off && v.buoy.spec.drag_coefficient > 0.0;
    if !drag_on {
        settings.drag = DragVelocity::Off;
    }
    let model = spectra
        .get(&geometry_key(&v.buoy))
        .ok_or("internal: no radiation spectrum for this sphere")?;
    let kernel = model
        .kernel(hydro.omega_rad_s, &settings)
        .map_err(|e| e.to_string())?;
    let sim = spamd_model::time_domain::simulate(&v.buoy, &pto, &hydro, &kernel, amp, &settings)
        .map_err(|e| e.to_string())?;
    let fd = solve_response(&v.buoy, &hydro, &pto, amp, &v.wave.drag).map_err(|e| e.to_string())?;
    let c = sim.compare(&fd);
    let l = &sim.last;
    let power_ratio_vs_lorentz = if drag_on {
        let lorentz = solve_response(
            &v.buoy,
            &hydro,
            &pto,
            amp,
            &DragSettings {
                model: DragModel::Lorentz,
                ..v.wave.drag
            },
        )
        .map_err(|e| e.to_string())?;
        Some(l.power_w / lorentz.power.total_w)
    } else {
        None
    };
    let series = (!sim.series.is_empty()).then(|| {
        sim.series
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
            .collect()
    });
    let dof = |x: [f64; 3]| Dof {
        surge: x[0],
        heave: x[1],
        pitch: x[2],
    };
    Ok(TimeDomainBody {
        omega_rad_s: item.omega_rad_s,
        design,
        optimum_at_amplitude_m,
        optimiser_status,
        pto_stiffness_n_m: pto.stiffness_n_m,
        pto_damping_n_s_m: pto.damping_n_s_m,
        tether_length_m: pto.tether_length_m,
        wave_amplitude_m: amp,
        simulation_status: sim.status,
        td_drag: settings.drag,
        td_tether: settings.tether,
        fd_drag: v.wave.drag.model,
        fd_drag_status: fd.drag.status,
        td_power_w: l.power_w,
        fd_power_w: fd.power.total_w,
        power_ratio: c.power_ratio,
        td_surge_amplitude_m: l.amplitudes[0],
        fd_surge_amplitude_m: fd.displacement[0].norm(),
        surge_ratio: c.amplitude_ratios[0],
        td_heave_amplitude_m: l.amplitudes[1],
        fd_heave_amplitude_m: fd.displacement[1].norm(),
        heave_ratio: c.amplitude_ratios[1],
        td_pitch_amplitude_deg: l.amplitudes[2].to_degrees(),
        fd_pitch_amplitude_deg: fd.displacement[2].norm().to_degrees(),
        pitch_ratio: c.amplitude_ratios[2],
        td_stroke_amplitude_m: l.amplitudes[3],
        fd_stroke_amplitude_m: fd.tether_extension_m.norm(),
        stroke_ratio: c.amplitude_ratios[3],
        phasor_rel_error: dof(c.phasor_rel_errors),
        phase_error_deg: dof(c.phase_errors_rad.map(f64::to_degrees)),
        td_mean: TdMean {
            surge_m: l.means[0],
            heave_m: l.means[1],
            pitch_deg: l.means[2].to_degrees(),
            extension_m: l.means[3],
        },
        power_ratio_vs_lorentz,
        pretension_n: v.buoy.pretension_n,
        tension_min_n: l.tension_min_n,
        tension_max_n: l.tension_max_n,
        tension_min_run_n: sim.tension_min_run_n,
        slack: l.tension_min_n <= 0.0,
        heave_max_m: l.heave_max_m,
        emerged: l.heave_max_m > v.buoy.spec.submergence_m,
        excitation_power_w: l.excitation_power_w,
        radiation_power_w: l.radiation_power_w,
        drag_power_w: l.drag_power_w,
        energy_residual: sim.energy_residual,
        steps: sim.steps,
        periods: sim.periods,
        dt_s: sim.dt_s,
        steady_change: sim.steady_change,
        kernel: KernelFields {
            t_max_s: kernel.t_max_s,
            cutoff_rad_s: kernel.cutoff_rad_s,
            truncation_rel: kernel.truncation_rel,
            added_mass_inf_surge_kg: kernel.added_mass_inf_kg[0],
            added_mass_inf_heave_kg: kernel.added_mass_inf_kg[1],
        },
        series_t_x_z_theta_ext_tension_power: series,
    })
}
