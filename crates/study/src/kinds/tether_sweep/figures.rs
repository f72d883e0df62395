//! Figs. 10 (SPAMD) and 8 (generic buoy): the tether sweep at one wave
//! frequency vs L/r: (a) natural frequencies of Modes 1 and 2 with the
//! decoupled estimates (P15, P16) dashed, (b) mode-shape components of
//! Modes 1 and 2, (c) modal PTO velocities |dL_1|, |dL_2| and the total
//! with the modal phase difference psi on a right-hand axis,
//! (d) RCW of the SPAMD and the generic buoy.

use plotters::style::RGBColor;

use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, GENERIC, PALETTE, REFERENCE, SPAMD};
use crate::figure::continuity::{align_signs, continuous_psi_deg, weak_overlap_marks};
use crate::figure::{has_data, tag, variant_bodies, variant_tag, xy, Figures, UNCONSTRAINED};
use crate::kinds::frequency_sweep::marks::inadmissible_marks;
use crate::kinds::frequency_sweep::OptimumBody;
use crate::records::OptimumFields;
use crate::study::Common;

/// The x-axis label of every panel.
const L_OVER_R: &str = "tether length / radius L/r (–)";

/// Components of a mode shape: name and DOF index (also the index into
/// [`COMPONENT_COLORS`]).
pub(crate) const COMPONENTS: [(&str, usize); 3] = [("surge x", 0), ("heave z", 1), ("pitch θ", 2)];

/// Colours of Modes 1, 2, 3.
pub(crate) const MODE_COLORS: [RGBColor; 3] = [PALETTE[0], PALETTE[1], PALETTE[2]];

/// Colours of the x, z, theta components.
pub(crate) const COMPONENT_COLORS: [RGBColor; 3] = [PALETTE[0], PALETTE[2], PALETTE[3]];

/// |z| of an `[re, im]` pair.
fn magnitude(z: [f64; 2]) -> f64 {
    z[0].hypot(z[1])
}

/// What one figure shows, besides its data.
struct Caption<'a> {
    /// The wave frequency, rad/s.
    omega: f64,
    /// The buoy drawn in panels (a)-(c).
    who: &'a str,
    /// The paper's figure number.
    fig_no: &'a str,
    /// The variant note of the title.
    note: &'a str,
}

/// Writes `fig10-tether-spamd*.svg` and, with a generic comparison,
/// `fig08-tether-generic*.svg`, per variant and frequency.
pub(crate) fn render(
    common: &Common,
    records: &[Record<OptimumBody>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let freqs = &common.frequencies_rad_s;
    for v in 0..common.variants.len() {
        let all = variant_bodies(records, v);
        for &w in freqs {
            let mut recs: Vec<&OptimumBody> = all
                .iter()
                .copied()
                .filter(|b| b.optimum.evaluation.omega_rad_s == w)
                .collect();
            if recs.is_empty() {
                continue;
            }
            recs.sort_by(|a, b| {
                a.optimum
                    .tether_length_over_radius
                    .total_cmp(&b.optimum.tether_length_over_radius)
            });
            let (mut suffix, note) = variant_tag(common, v);
            if freqs.len() > 1 {
                suffix.push_str(&format!("-w{}", tag(w)));
            }
            let own: Vec<&OptimumFields> = recs.iter().map(|b| &b.optimum).collect();
            let caption = Caption {
                omega: w,
                who: "SPAMD",
                fig_no: "Fig. 10",
                note: &note,
            };
            let fig = figure(common, &recs, &own, &caption);
            figures.emit(&fig, &format!("fig10-tether-spamd{suffix}.svg"))?;
            let gen: Vec<&OptimumFields> = recs.iter().filter_map(|b| b.generic.as_ref()).collect();
            if gen.len() == recs.len() {
                let caption = Caption {
                    who: "generic buoy",
                    fig_no: "Fig. 8",
                    ..caption
                };
                let fig = figure(common, &recs, &gen, &caption);
                figures.emit(&fig, &format!("fig08-tether-generic{suffix}.svg"))?;
            }
        }
    }
    Ok(())
}

/// The four panels for the buoy whose optima are `own` (aligned with the
/// SPAMD records `recs`, which carry the x values and the RCW pair).
fn figure(
    common: &Common,
    recs: &[&OptimumBody],
    own: &[&OptimumFields],
    caption: &Caption<'_>,
) -> Figure {
    let omega = caption.omega;
    let xs: Vec<f64> = recs
        .iter()
        .map(|b| b.optimum.tether_length_over_radius)
        .collect();
    let along = |f: &dyn Fn(&OptimumFields) -> f64| -> Vec<(f64, f64)> {
        xs.iter().zip(own).map(|(x, o)| (*x, f(o))).collect()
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
            along(&|o| o.evaluation.natural_frequencies_rad_s[i]),
            *c,
        ));
    }
    a.push(
        Series::line(
            "decoupled heave (P15)",
            along(&|o| o.evaluation.decoupled_heave_rad_s),
            PALETTE[4],
        )
        .stroked(Stroke::Dashed),
    );
    a.push(
        Series::line(
            "decoupled surge (P16)",
            along(&|o| o.evaluation.decoupled_surge_rad_s),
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
    // (b) mode shapes, signs continuous along L (the model's convention
    // flips a mode wherever its largest component changes).
    let shapes: Vec<[[f64; 3]; 3]> = own.iter().map(|o| o.evaluation.mode_shapes).collect();
    let aligned = align_signs(&shapes);
    let psi: Vec<f64> = own.iter().map(|o| o.evaluation.psi_deg).collect();
    let psi = continuous_psi_deg(&psi, &aligned.signs);
    let at = |g: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        xs.iter().enumerate().map(|(k, x)| (*x, g(k))).collect()
    };
    let mut b = Vec::new();
    for m in 0..2 {
        for (name, c) in COMPONENTS {
            let s = Series::line(
                format!("Mode {} {name}", m + 1),
                at(&|k| aligned.shapes[k][m][c]),
                COMPONENT_COLORS[c],
            );
            b.push(if m == 1 { s.stroked(Stroke::Dashed) } else { s });
        }
    }
    let weak: Vec<(f64, f64)> = aligned
        .weak
        .iter()
        .filter(|(_, m)| *m < 2)
        .map(|&(k, m)| (xs[k], aligned.shapes[k][m][1]))
        .collect();
    let b_marks = weak_overlap_marks(weak);
    // (c) modal PTO velocities.
    let pto =
        |i: usize| move |o: &OptimumFields| magnitude(o.evaluation.modal_pto_velocities_m_s[i]);
    let c = vec![
        Series::line("|ΔL̇₁| Mode 1", along(&pto(0)), MODE_COLORS[0]),
        Series::line("|ΔL̇₂| Mode 2", along(&pto(1)), MODE_COLORS[1]),
        Series::line(
            "|ΔL̇| total",
            along(&|o| magnitude(o.evaluation.tether_velocity_m_s)),
            PALETTE[7],
        )
        .stroked(Stroke::Dashed),
        Series::line("ψ = arg(X₂/X₁) (right)", at(&|k| psi[k]), PALETTE[3])
            .stroked(Stroke::Dotted)
            .on_secondary(),
    ];
    // (d) RCW of both buoys.
    let l_over_r = |b: &OptimumBody| b.optimum.tether_length_over_radius;
    let spamd_rcw = xy(recs, l_over_r, |b| b.optimum.evaluation.rcw);
    let generic_rcw = xy(recs, l_over_r, |b| {
        b.generic.as_ref().map_or(f64::NAN, |g| g.evaluation.rcw)
    });
    let mut d = vec![Series::line("SPAMD", spamd_rcw, SPAMD).widened(3)];
    if has_data(&generic_rcw) {
        d.push(
            Series::line("generic buoy", generic_rcw, GENERIC)
                .stroked(Stroke::Dashed)
                .widened(3),
        );
    }
    if recs.iter().any(|b| b.unconstrained.is_some()) {
        let u = xy(recs, l_over_r, |b| {
            b.unconstrained
                .as_ref()
                .map_or(b.optimum.evaluation.rcw, |u| u.rcw)
        });
        d.push(
            Series::line(UNCONSTRAINED, u, SPAMD)
                .stroked(Stroke::Dashed)
                .widened(1),
        );
    }
    let d_marks = inadmissible_marks(recs, l_over_r, |o| o.evaluation.rcw, true);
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
            marks: b_marks,
            notes: vec!["signs kept continuous along L".into()],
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
            marks: d_marks,
            ..panel("(d) Relative capture width", "RCW (–)", d)
        },
    ];
    Figure {
        note: String::new(),
        title: format!(
            "{} — {} vs tether length at ω = {omega} rad/s ({}){}",
            caption.fig_no, caption.who, common.name, caption.note
        ),
        panels,
        cols: 2,
        panel_px: (760, 520),
    }
}
