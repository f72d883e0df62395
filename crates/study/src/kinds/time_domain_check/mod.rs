//! `time_domain_check`: one simulation per (variant, frequency, design,
//! amplitude), compared with the frequency-domain response of the same
//! design in the same wave (docs/SPEC.md section 11).
//!
//! `"design": "optimum"` is the frequency-domain optimum (K, B and L) at the
//! variant's `wave.amplitude_m` (default 0.1 m, the paper's operating
//! point), held fixed across the amplitudes: the check asks how far the
//! linear model of that one design drifts as the wave grows.

mod figures;
mod record;
mod summary;
mod validate;
mod wire;

use std::collections::HashMap;

use rayon::prelude::*;
use spamd_model::time_domain::{DragVelocity, TimeDomainModel};
use spamd_model::{solve_response, DragModel, DragSettings, PtoSettings};
use spamd_optimise::passive::optimise_frequency;

use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::{Case, Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::hydro::{geometry_key, GeometryKey};
use crate::kinds::{Kind, StudyKind};
use crate::study::{designs, Common, Ctx, Variant};

use record::{DesignRef, Dof, KernelFields, TdMean, TimeDomainBody, TimeDomainStudy};
use summary::{time_domain_table, TimeDomainDigest, TimeDomainSummary};
use wire::{DesignChoiceWire, TimeDomainCheckWire};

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

impl Kind for TimeDomainCheck {
    const KIND: StudyKind = StudyKind::TimeDomainCheck;
    const TITLE: &'static str = "time-domain check";
    type Wire = TimeDomainCheckWire;
    type Item = TimeDomainItem;
    type Body = TimeDomainBody;
    type Digest = TimeDomainDigest;
    type Summary = TimeDomainSummary;
    /// Sampled radiation spectra, one per sphere geometry of the study
    /// (sampling costs about 1100 solves of the source).
    type Shared = HashMap<GeometryKey, TimeDomainModel>;

    fn csv_case_columns() -> Vec<&'static str> {
        vec!["omega_rad_s", "design", "wave_amplitude_m"]
    }

    fn schema_rules() -> serde_json::Value {
        // Either "design": "optimum" or a non-empty list of designs.
        serde_json::json!([
            { "required": ["frequencies"] },
            { "oneOf": [
                { "required": ["design"] },
                { "required": ["designs"], "properties": { "designs": { "minItems": 1 } } },
            ] },
        ])
    }

    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError> {
        let designs = cx.ok(designs(cx, &wire.designs, &common.variants));
        let td = validate::check(
            cx,
            &wire.time_domain,
            wire.design.is_some(),
            !wire.designs.is_empty(),
            &common.hydro,
        )?;
        Ok(Self {
            designs: designs.unwrap_or_default(),
            td,
        })
    }

    fn items_per_variant(&self, common: &Common) -> usize {
        common
            .frequencies_rad_s
            .len()
            .saturating_mul(if self.td.optimum {
                1
            } else {
                self.designs.len()
            })
            .saturating_mul(self.td.amplitudes_m.len())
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

    fn prepare(
        &self,
        run: &RunContext<'_>,
        _cases: &[&Case<TimeDomainItem>],
    ) -> Result<Self::Shared, StudyError> {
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
            .map_err(|e| StudyError::Failure(format!("radiation kernel: {e}")))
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

    fn digest(
        &self,
        _common: &Common,
        _variant: &Variant,
        records: &[Record<TimeDomainBody>],
    ) -> TimeDomainDigest {
        summary::digest(&records.iter().collect::<Vec<_>>())
    }

    fn summary(
        &self,
        _common: &Common,
        variants: Vec<VariantSummary<TimeDomainDigest>>,
    ) -> TimeDomainSummary {
        TimeDomainSummary { variants }
    }

    fn table(&self, _common: &Common, summary: &TimeDomainSummary) -> SummaryTable {
        time_domain_table(summary)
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
    let checks = spamd_model::limits::regular_checks(&v.buoy, &v.limits, &fd, &pto);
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
        fd_admissible: checks.admissible,
        fd_violated: checks.violated,
        fd_limit_checks: checks.checks,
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
