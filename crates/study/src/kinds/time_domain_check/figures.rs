//! Figures of a `time_domain_check` run: the time- over frequency-domain
//! ratio of mean power and of the surge, heave, pitch and stroke
//! amplitudes against wave amplitude, one figure per (variant, frequency,
//! design), with the slack-tether and emerged cases marked on the power
//! curve. Drawn through [`crate::figure::axes`] like every other figure.

use super::record::{DesignRef, TimeDomainBody};
use super::summary::groups;
use super::wire::DesignChoiceWire;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, MarkerShape, Marks, Panel, Series, Stroke, PALETTE, REFERENCE};
use crate::figure::{by_variant, has_data, variant_tag, xy, Figures};
use crate::study::Common;

/// A ratio drawn: how to read it from a body, and its legend label.
type Ratio = (fn(&TimeDomainBody) -> f64, &'static str);

/// The ratios drawn, power first (the widest line).
const RATIOS: [Ratio; 5] = [
    (|b| b.power_ratio, "power"),
    (|b| b.surge_ratio, "surge amplitude"),
    (|b| b.heave_ratio, "heave amplitude"),
    (|b| b.pitch_ratio, "pitch amplitude"),
    (|b| b.stroke_ratio, "stroke amplitude"),
];

/// The design's name in file names and titles.
fn design_name(d: DesignRef) -> String {
    match d {
        DesignRef::Index(i) => format!("design{i}"),
        DesignRef::Named(DesignChoiceWire::Optimum) => "optimum".into(),
    }
}

/// The x range: the amplitudes with a little room so that edge markers
/// stay inside the frame (a single amplitude: ±10 %).
fn amplitude_range(group: &[&TimeDomainBody]) -> Option<(f64, f64)> {
    let (lo, hi) = group
        .iter()
        .map(|b| b.wave_amplitude_m)
        .filter(|a| a.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), a| {
            (l.min(a), h.max(a))
        });
    if lo > hi {
        return None;
    }
    let d = if hi > lo {
        0.04 * (hi - lo)
    } else {
        0.1 * lo.abs().max(1e-3)
    };
    Some((lo - d, hi + d))
}

/// The figure of one (frequency, design) group, sorted by amplitude.
fn figure(common: &Common, v: usize, group: &[&TimeDomainBody]) -> Option<Figure> {
    let first = group.first()?;
    let x_range = amplitude_range(group)?;
    let amplitude = |b: &TimeDomainBody| b.wave_amplitude_m;
    let mut series = vec![Series::line(
        "ratio 1 (models agree)",
        vec![(x_range.0, 1.0), (x_range.1, 1.0)],
        REFERENCE,
    )
    .stroked(Stroke::Dashed)
    .widened(1)];
    for (i, (ratio, label)) in RATIOS.iter().enumerate() {
        let points = xy(group, amplitude, ratio);
        if !has_data(&points) {
            continue;
        }
        let line = Series::line(*label, points, PALETTE[i]).with_markers();
        series.push(if i == 0 { line.widened(3) } else { line });
    }
    let on_power = |keep: fn(&TimeDomainBody) -> bool| {
        let chosen: Vec<&TimeDomainBody> = group.iter().copied().filter(|b| keep(b)).collect();
        xy(&chosen, amplitude, |b| b.power_ratio)
    };
    let marks = vec![
        Marks::new(
            "tether slack (power)",
            on_power(|b| b.slack),
            MarkerShape::Cross,
            PALETTE[7],
        ),
        Marks::new(
            "sphere emerged (power)",
            on_power(|b| b.emerged),
            MarkerShape::Ring,
            PALETTE[7],
        )
        .sized(8),
    ];
    let design = match (first.design, first.optimum_at_amplitude_m) {
        (DesignRef::Named(DesignChoiceWire::Optimum), Some(a)) => {
            format!("frequency-domain optimum at A = {a} m")
        }
        (DesignRef::Named(DesignChoiceWire::Optimum), None) => "frequency-domain optimum".into(),
        (DesignRef::Index(i), _) => format!("design {i}"),
    };
    let (_, note) = variant_tag(common, v);
    Some(Figure {
        note: String::new(),
        title: format!(
            "Time- over frequency-domain model at ω = {} rad/s ({}){note}",
            first.omega_rad_s, common.name
        ),
        panels: vec![Panel {
            title: format!(
                "{design}: K = {:.1} kN/m, B = {:.1} kN s/m, L = {:.2} m",
                first.pto_stiffness_n_m / 1e3,
                first.pto_damping_n_s_m / 1e3,
                first.tether_length_m
            ),
            x_label: "wave amplitude A (m)".into(),
            y_label: "time domain / frequency domain (–)".into(),
            series,
            marks,
            x_range: Some(x_range),
            // Five ratios near 1 across the whole range leave no corner free.
            legend_outside: true,
            ..Panel::default()
        }],
        cols: 1,
        panel_px: (1240, 620),
    })
}

/// Renders `time-domain-check-v{variant}-w{omega:.4}-{design}.svg` for every
/// (variant, frequency, design) with at least one successful record.
pub(crate) fn render(
    common: &Common,
    records: &[Record<TimeDomainBody>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for (variant, rs) in by_variant(common, records) {
        for group in groups(&rs) {
            let Some(fig) = figure(common, variant.index, &group) else {
                continue;
            };
            let first = group[0];
            let name = format!(
                "time-domain-check-v{}-w{:.4}-{}.svg",
                variant.index,
                first.omega_rad_s,
                design_name(first.design)
            );
            figures.emit(&fig, &name)?;
        }
    }
    Ok(())
}
