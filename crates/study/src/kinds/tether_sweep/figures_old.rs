//! Figs. 10 (SPAMD) and 8 (generic buoy): the tether sweep at one wave
//! frequency vs L/r: (a) natural frequencies of Modes 1 and 2 with the
//! decoupled estimates (P15, P16) dashed, (b) mode-shape components of
//! Modes 1 and 2, (c) modal PTO velocities |dL_1|, |dL_2| and the total
//! with the modal phase difference psi on a right-hand axis,
//! (d) RCW of the SPAMD and the generic buoy.

use std::path::Path;

use serde_json::Value;

use super::axes::{Figure, Panel, Series, Stroke, GENERIC, PALETTE, REFERENCE, SPAMD};
use super::data::{abs_pair, generic, has_data, mode_component, num, tag, xy, Run};
use super::{emit, variant_tag, Rendered};
use crate::error::StudyError;

const L_OVER_R: &str = "tether length / radius L/r (–)";

/// Components of a mode shape: name and colour.
pub const COMPONENTS: [(&str, usize); 3] = [("surge x", 0), ("heave z", 1), ("pitch θ", 2)];

/// Colours of Modes 1, 2, 3.
pub const MODE_COLORS: [plotters::style::RGBColor; 3] = [PALETTE[0], PALETTE[1], PALETTE[2]];

/// Colours of the x, z, theta components.
pub const COMPONENT_COLORS: [plotters::style::RGBColor; 3] = [PALETTE[0], PALETTE[2], PALETTE[3]];

/// Writes `fig10-tether-spamd*.svg` and, with a generic comparison,
/// `fig08-tether-generic*.svg`, per variant and frequency.
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    let freqs = &run.study.frequencies_rad_s;
    for v in 0..run.study.variants.len() {
        let all = run.variant_records(v);
        for &w in freqs {
            let mut recs: Vec<&Value> = all
                .iter()
                .copied()
                .filter(|r| num(r, "omega_rad_s") == w)
                .collect();
            if recs.is_empty() {
                continue;
            }
            recs.sort_by(|a, b| {
                num(a, "tether_length_over_radius").total_cmp(&num(b, "tether_length_over_radius"))
            });
            let (mut suffix, note) = variant_tag(run, v);
            if freqs.len() > 1 {
                suffix.push_str(&format!("-w{}", tag(w)));
            }
            let own: Vec<&Value> = recs.clone();
            let fig = figure(run, &recs, &own, w, "SPAMD", "Fig. 10", &note);
            emit(
                &fig,
                out,
                &format!("fig10-tether-spamd{suffix}.svg"),
                figures,
            )?;
            let gen: Vec<&Value> = recs.iter().filter_map(|r| generic(r)).collect();
            if gen.len() == recs.len() {
                let fig = figure(run, &recs, &gen, w, "generic buoy", "Fig. 8", &note);
                emit(
                    &fig,
                    out,
                    &format!("fig08-tether-generic{suffix}.svg"),
                    figures,
                )?;
            }
        }
    }
    Ok(())
}

/// The four panels for the buoy whose optimum records are `own` (aligned
/// with the SPAMD records `recs`, which carry the x values and the RCW pair).
fn figure(
    run: &Run,
    recs: &[&Value],
    own: &[&Value],
    omega: f64,
    who: &str,
    fig_no: &str,
    note: &str,
) -> Figure {
    let xs: Vec<f64> = recs
        .iter()
        .map(|r| num(r, "tether_length_over_radius"))
        .collect();
    let along = |f: &dyn Fn(&Value) -> f64| -> Vec<(f64, f64)> {
        xs.iter().zip(own).map(|(x, r)| (*x, f(r))).collect()
    };
    let x_range = {
        let lo = xs
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::INFINITY, f64::min);
        let hi = xs
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        (lo < hi).then_some((lo, hi))
    };
    // (a) natural frequencies.
    let mut a = Vec::new();
    for (i, c) in MODE_COLORS.iter().enumerate().take(2) {
        a.push(Series::line(
            format!("Mode {}", i + 1),
            along(&|r| super::data::num_at(r, "natural_frequencies_rad_s", i)),
            *c,
        ));
    }
    a.push(
        Series::line(
            "decoupled heave (P15)",
            along(&|r| num(r, "decoupled_heave_rad_s")),
            PALETTE[4],
        )
        .stroked(Stroke::Dashed),
    );
    a.push(
        Series::line(
            "decoupled surge (P16)",
            along(&|r| num(r, "decoupled_surge_rad_s")),
            PALETTE[5],
        )
        .stroked(Stroke::Dashed),
    );
    if let Some((lo, hi)) = x_range {
        a.push(
            Series::line(
                format!("ω = {omega} rad/s"),
                vec![(lo, omega), (hi, omega)],
                REFERENCE,
            )
            .stroked(Stroke::Dotted),
        );
    }
    // (b) mode shapes.
    let mut b = Vec::new();
    for m in 0..2 {
        for (name, c) in COMPONENTS {
            let s = Series::line(
                format!("Mode {} {name}", m + 1),
                along(&|r| mode_component(r, m, c)),
                COMPONENT_COLORS[c],
            );
            b.push(if m == 1 { s.stroked(Stroke::Dashed) } else { s });
        }
    }
    // (c) modal PTO velocities.
    let pto = |i: usize| {
        move |r: &Value| abs_pair(r.get("modal_pto_velocities_m_s").and_then(|a| a.get(i)))
    };
    let c = vec![
        Series::line("|ΔL̇₁| Mode 1", along(&pto(0)), MODE_COLORS[0]),
        Series::line("|ΔL̇₂| Mode 2", along(&pto(1)), MODE_COLORS[1]),
        Series::line(
            "|ΔL̇| total",
            along(&|r| abs_pair(r.get("tether_velocity_m_s"))),
            PALETTE[7],
        )
        .stroked(Stroke::Dashed),
        Series::line(
            "ψ = arg(X₂/X₁) (right)",
            along(&|r| num(r, "psi_deg")),
            PALETTE[3],
        )
        .stroked(Stroke::Dotted)
        .on_secondary(),
    ];
    // (d) RCW of both buoys.
    let spamd_rcw = xy(
        recs,
        |r| num(r, "tether_length_over_radius"),
        |r| num(r, "rcw"),
    );
    let generic_rcw = xy(
        recs,
        |r| num(r, "tether_length_over_radius"),
        |r| generic(r).map_or(f64::NAN, |g| num(g, "rcw")),
    );
    let mut d = vec![Series::line("SPAMD", spamd_rcw, SPAMD).widened(3)];
    if has_data(&generic_rcw) {
        d.push(
            Series::line("generic buoy", generic_rcw, GENERIC)
                .stroked(Stroke::Dashed)
                .widened(3),
        );
    }
    let panel = |title: &str, y: &str, series: Vec<Series>| Panel {
        title: title.into(),
        x_label: L_OVER_R.into(),
        y_label: y.into(),
        series,
        x_range,
        ..Panel::default()
    };
    let panels = vec![
        panel("(a) Natural frequencies", "natural frequency (rad/s)", a),
        Panel {
            y_range: Some((-1.05, 1.05)),
            ..panel(
                "(b) Mode shapes (eigenvectors)",
                "eigenvector component (–)",
                b,
            )
        },
        Panel {
            y_from_zero: true,
            y2_label: "ψ (deg)".into(),
            ..panel(
                "(c) PTO extension velocity by mode",
                "velocity amplitude (m/s)",
                c,
            )
        },
        Panel {
            y_from_zero: true,
            ..panel("(d) Relative capture width", "RCW (–)", d)
        },
    ];
    Figure {
        title: format!(
            "{fig_no} — {who} vs tether length at ω = {omega} rad/s ({}){note}",
            run.study.name
        ),
        panels,
        cols: 2,
        panel_px: (760, 520),
    }
}
