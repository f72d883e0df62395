//! Validation of a `time_domain_check` study: its `time_domain` section and
//! the `design` / `designs` choice.

use spamd_model::time_domain::{DragVelocity, KernelSettings, SimulationSettings, TetherModel};

use super::record::TimeDomainStudy;
use super::wire::{DragVelocityWire, TetherModelWire, TimeDomainWire};
use crate::error::StudyError;
use crate::hydro::HydroChoice;
use crate::study::{root, Ctx};

/// Validates the `time_domain` section and the choice between `designs`
/// (`has_designs`: a non-empty list) and `"design": "optimum"`; the
/// hydrodynamic source must cover the frequencies the radiation kernel
/// samples. Every error is listed.
pub(super) fn check(
    cx: &Ctx,
    td: &TimeDomainWire,
    optimum: bool,
    has_designs: bool,
    hydro: &HydroChoice,
) -> Result<TimeDomainStudy, StudyError> {
    let mut errors = Vec::new();
    if optimum && has_designs {
        errors.push(cx.err(
            &root().key("designs"),
            "[...]",
            "give either designs or \"design\": \"optimum\", not both",
        ));
    }
    if !optimum && !has_designs {
        errors.push(cx.err(
            &root(),
            "no designs",
            "a time_domain_check needs designs or \"design\": \"optimum\"",
        ));
    }
    let p = root().key("time_domain");
    if td.amplitudes_m.is_empty() {
        errors.push(cx.err(&p.key("amplitudes_m"), "[]", "must not be empty"));
    }
    for (i, &a) in td.amplitudes_m.iter().enumerate() {
        errors.extend(cx.positive(&p.key("amplitudes_m").index(i), a).err());
    }
    if !(16..=10_000).contains(&td.steps_per_period) {
        errors.push(cx.err(
            &p.key("steps_per_period"),
            td.steps_per_period,
            "must be in 16..=10000",
        ));
    }
    if !(td.ramp_periods.is_finite() && (0.0..=1000.0).contains(&td.ramp_periods)) {
        errors.push(cx.err(
            &p.key("ramp_periods"),
            td.ramp_periods,
            "must be in [0, 1000]",
        ));
    }
    let min_periods = 10usize.max(td.ramp_periods.ceil() as usize + 2);
    if td.max_periods < min_periods || td.max_periods > 100_000 {
        errors.push(cx.err(
            &p.key("max_periods"),
            td.max_periods,
            format!("must be in {min_periods}..=100000 (the ramp plus two periods, at least 10)"),
        ));
    }
    let tol = td.steady_tol;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        errors.push(cx.err(&p.key("steady_tol"), tol, "must be in (0, 1)"));
    }
    errors.extend(
        cx.positive(&p.key("kernel_t_max_s"), td.kernel_t_max_s)
            .err(),
    );
    if td.kernel_t_max_s > 1000.0 {
        errors.push(cx.err(
            &p.key("kernel_t_max_s"),
            td.kernel_t_max_s,
            "must be <= 1000",
        ));
    }
    cx.all(errors)?;
    // Drag is switched off per variant at run time when `wave.drag` is off.
    let settings = SimulationSettings {
        steps_per_period: td.steps_per_period,
        ramp_periods: td.ramp_periods,
        min_periods,
        max_periods: td.max_periods,
        steady_tol: tol,
        drag: match td.drag_velocity {
            DragVelocityWire::Body => DragVelocity::Body,
            DragVelocityWire::Relative => DragVelocity::Relative,
        },
        tether: match td.tether {
            TetherModelWire::Exact => TetherModel::Exact,
            TetherModelWire::Linear => TetherModel::Linear,
        },
        record_every: td.series_every,
    };
    let kernel = KernelSettings {
        t_max_s: td.kernel_t_max_s,
        ..KernelSettings::default()
    };
    if let Some((lo, hi)) = hydro.range_rad_s() {
        // The kernel integrates B(omega) from its first sample to its limit.
        if lo > kernel.d_omega_rad_s || hi < kernel.omega_limit_rad_s {
            return Err(cx.err(
                &root().key("hydro").key("source"),
                format!("\"{}\"", hydro.name()),
                format!(
                    "a time_domain_check samples B(omega) over [{}, {}] rad/s for its radiation kernel; this source covers only [{lo}, {hi}] rad/s: use \"multipole\"",
                    kernel.d_omega_rad_s, kernel.omega_limit_rad_s
                ),
            ));
        }
    }
    Ok(TimeDomainStudy {
        amplitudes_m: td.amplitudes_m.clone(),
        optimum,
        settings,
        kernel,
    })
}
