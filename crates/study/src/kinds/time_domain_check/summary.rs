//! Summary of a `time_domain_check`: per (frequency, design) the ratios of
//! time- to frequency-domain power and amplitudes against wave amplitude,
//! the slack and emergence onsets and the status counts.

use serde::Serialize;
use spamd_model::time_domain::SimulationStatus;

use super::record::{DesignRef, TimeDomainBody};
use crate::engine::table::{header_label, Cell, SummaryTable};
use crate::engine::Record;

/// One amplitude's row.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct AmplitudeRow {
    /// Wave amplitude, m.
    pub wave_amplitude_m: f64,
    /// How the simulation ended.
    pub simulation_status: SimulationStatus,
    /// td / fd power.
    pub power_ratio: f64,
    /// td power / Lorentz fd power.
    pub power_ratio_vs_lorentz: Option<f64>,
    /// td / fd surge.
    pub surge_ratio: f64,
    /// td / fd heave.
    pub heave_ratio: f64,
    /// td / fd pitch.
    pub pitch_ratio: f64,
    /// td / fd stroke.
    pub stroke_ratio: f64,
    /// Time-domain power, W.
    pub td_power_w: f64,
    /// Frequency-domain power, W.
    pub fd_power_w: f64,
    /// Least tension, N.
    pub tension_min_n: f64,
    /// Slack in the last period.
    pub slack: bool,
    /// Emerged in the last period.
    pub emerged: bool,
    /// Energy balance residual.
    pub energy_residual: f64,
}

/// One (frequency, design) group.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct DesignGroup {
    /// Frequency, rad/s.
    pub omega_rad_s: f64,
    /// The design.
    pub design: DesignRef,
    /// Its PTO stiffness, N/m.
    pub pto_stiffness_n_m: f64,
    /// Its PTO damping, N s/m.
    pub pto_damping_n_s_m: f64,
    /// Its tether length, m.
    pub tether_length_m: f64,
    /// Rows by increasing amplitude.
    pub by_amplitude: Vec<AmplitudeRow>,
    /// Least amplitude at which the tether went slack, m.
    pub slack_onset_amplitude_m: Option<f64>,
    /// Least amplitude at which the sphere emerged, m.
    pub emergence_onset_amplitude_m: Option<f64>,
    /// Largest |power ratio - 1|.
    pub max_abs_power_deviation: Option<f64>,
}

/// Per-variant digest.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct TimeDomainDigest {
    /// Groups in plan order (frequency, then design).
    pub time_domain: Vec<DesignGroup>,
    /// Cases that reached a steady state.
    pub steady: usize,
    /// Cases that did not.
    pub not_steady: usize,
    /// Cases stopped by a slack tether.
    pub slack: usize,
    /// Cases that diverged.
    pub diverged: usize,
}

/// The summary: every variant's digest.
pub(crate) type TimeDomainSummary = crate::engine::summary::PerVariant<TimeDomainDigest>;

/// The groups of one variant's records: (frequency, design) in plan order.
pub(crate) fn groups<'r>(records: &[&'r Record<TimeDomainBody>]) -> Vec<Vec<&'r TimeDomainBody>> {
    let mut groups: Vec<Vec<&TimeDomainBody>> = Vec::new();
    for b in records.iter().filter_map(|r| r.body()) {
        match groups.iter_mut().find(|g| {
            g[0].omega_rad_s.to_bits() == b.omega_rad_s.to_bits() && g[0].design == b.design
        }) {
            Some(g) => g.push(b),
            None => groups.push(vec![b]),
        }
    }
    for g in &mut groups {
        g.sort_by(|a, b| a.wave_amplitude_m.total_cmp(&b.wave_amplitude_m));
    }
    groups
}

fn group(rs: &[&TimeDomainBody]) -> DesignGroup {
    let onset =
        |f: fn(&TimeDomainBody) -> bool| rs.iter().find(|b| f(b)).map(|b| b.wave_amplitude_m);
    DesignGroup {
        omega_rad_s: rs[0].omega_rad_s,
        design: rs[0].design,
        pto_stiffness_n_m: rs[0].pto_stiffness_n_m,
        pto_damping_n_s_m: rs[0].pto_damping_n_s_m,
        tether_length_m: rs[0].tether_length_m,
        by_amplitude: rs
            .iter()
            .map(|b| AmplitudeRow {
                wave_amplitude_m: b.wave_amplitude_m,
                simulation_status: b.simulation_status,
                power_ratio: b.power_ratio,
                power_ratio_vs_lorentz: b.power_ratio_vs_lorentz,
                surge_ratio: b.surge_ratio,
                heave_ratio: b.heave_ratio,
                pitch_ratio: b.pitch_ratio,
                stroke_ratio: b.stroke_ratio,
                td_power_w: b.td_power_w,
                fd_power_w: b.fd_power_w,
                tension_min_n: b.tension_min_n,
                slack: b.slack,
                emerged: b.emerged,
                energy_residual: b.energy_residual,
            })
            .collect(),
        slack_onset_amplitude_m: onset(|b| b.slack),
        emergence_onset_amplitude_m: onset(|b| b.emerged),
        max_abs_power_deviation: rs
            .iter()
            .map(|b| (b.power_ratio - 1.0).abs())
            .filter(|x| x.is_finite())
            .reduce(f64::max),
    }
}

/// The digest of one variant's records.
pub(crate) fn digest(rs: &[&Record<TimeDomainBody>]) -> TimeDomainDigest {
    let count = |s: SimulationStatus| {
        rs.iter()
            .filter_map(|r| r.body())
            .filter(|b| b.simulation_status == s)
            .count()
    };
    TimeDomainDigest {
        time_domain: groups(rs).iter().map(|g| group(g)).collect(),
        steady: count(SimulationStatus::Steady),
        not_steady: count(SimulationStatus::NotSteady),
        slack: count(SimulationStatus::Slack),
        diverged: count(SimulationStatus::Diverged),
    }
}

/// The terminal table: per buoy, frequency and design, how far the
/// time-domain power strays from the frequency-domain one and where the
/// tether goes slack or the sphere emerges.
pub(crate) fn time_domain_table(summary: &TimeDomainSummary) -> SummaryTable {
    let mut table = SummaryTable::new(
        "time-domain check per design",
        &[
            ("buoy", None),
            ("omega", Some("rad/s")),
            ("design", None),
            ("amplitudes", None),
            ("max |P_td/P_fd - 1|", None),
            ("slack from", Some("m")),
            ("emerged from", Some("m")),
        ],
    );
    let mut counts = [0usize; 4];
    for v in &summary.variants {
        let d = &v.digest;
        for (c, n) in counts
            .iter_mut()
            .zip([d.steady, d.not_steady, d.slack, d.diverged])
        {
            *c += n;
        }
        for g in &d.time_domain {
            table.push(vec![
                header_label(&v.header),
                Cell::Number(g.omega_rad_s),
                Cell::Text(match g.design {
                    DesignRef::Index(i) => format!("design {i}"),
                    DesignRef::Named(_) => "optimum".into(),
                }),
                Cell::Count(g.by_amplitude.len()),
                Cell::number(g.max_abs_power_deviation),
                Cell::number(g.slack_onset_amplitude_m),
                Cell::number(g.emergence_onset_amplitude_m),
            ]);
        }
    }
    let [steady, not_steady, slack, diverged] = counts;
    table.notes.push(format!(
        "{steady} simulations steady, {not_steady} not steady, {slack} slack, {diverged} diverged; \
         \"slack from\" / \"emerged from\": the least wave amplitude at which it happened"
    ));
    table.finish()
}
