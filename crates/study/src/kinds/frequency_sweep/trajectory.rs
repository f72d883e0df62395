//! Trajectories and mode shapes (Figs. 9, 11, 13-15): for each frequency
//! whose record holds `trajectory_t_x_z_theta`, the x-z path of the buoy
//! centre over one period and the x-z directions of Modes 1-3 as lines
//! through the origin, each scaled by its modal displacement amplitude
//! |X_i| / omega (given in the legend); the hull's circle at the mean
//! position of the centre, to scale; an arrowhead on the path for the
//! direction of motion; generic buoy and SPAMD side by side on equal
//! scales.

use super::record::OptimumBody;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, PALETTE};
use crate::figure::{power_independent_of_tether, tag, variant_bodies, variant_tag, Figures};
use crate::kinds::tether_sweep::figures::MODE_COLORS;
use crate::records::OptimumFields;
use crate::study::Common;

/// The centre's path (closed) from the trajectory samples.
fn path(r: &OptimumFields) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = r
        .evaluation
        .trajectory_t_x_z_theta
        .as_deref()
        .unwrap_or_default()
        .iter()
        .map(|s| (s[1], s[2]))
        .collect();
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    pts
}

/// |X_i| / omega, the displacement amplitude of mode `i` (NaN if absent).
fn mode_amplitude(r: &OptimumFields, i: usize) -> f64 {
    let e = &r.evaluation;
    e.modal_amplitudes
        .get(i)
        .map_or(f64::NAN, |z| z[0].hypot(z[1]))
        / e.omega_rad_s
}

/// Mode `i` as a segment through the origin, half-length |X_i| / omega.
fn mode_line(r: &OptimumFields, i: usize) -> Vec<(f64, f64)> {
    let amp = mode_amplitude(r, i);
    let shape = r.evaluation.mode_shapes[i];
    let (vx, vz) = (shape[0], shape[1]);
    vec![(-amp * vx, -amp * vz), (amp * vx, amp * vz)]
}

/// The hull's outline: a circle of `radius_m` about the centre's mean
/// position (the origin of the path).
fn hull(radius_m: f64) -> Vec<(f64, f64)> {
    (0..=90)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 90.0;
            (radius_m * t.cos(), radius_m * t.sin())
        })
        .collect()
}

/// An arrowhead on the closed path `traj` an eighth of a period after the
/// start, pointing the way the centre moves, `size` long (data units);
/// empty where the path does not move.
fn arrowhead(traj: &[(f64, f64)], size: f64) -> Vec<(f64, f64)> {
    let n = traj.len();
    if n < 3 {
        return Vec::new();
    }
    let k = (n - 1) / 8;
    let (p, q) = (traj[k], traj[k + 1]);
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let len = dx.hypot(dy);
    if !(len > 0.0 && len.is_finite()) {
        return Vec::new();
    }
    let (ux, uy) = (dx / len, dy / len);
    let tip = (0.5 * (p.0 + q.0), 0.5 * (p.1 + q.1));
    // Two barbs at ±25 deg behind the tip.
    let (c, s) = (25f64.to_radians().cos(), 25f64.to_radians().sin());
    let barb = |sign: f64| {
        let (bx, by) = (-(ux * c - sign * uy * s), -(uy * c + sign * ux * s));
        (tip.0 + size * bx, tip.1 + size * by)
    };
    vec![barb(1.0), tip, barb(-1.0)]
}

/// One buoy's panel: its hull, centre path with the direction of motion,
/// mode lines and start point.
fn panel(r: &OptimumFields, title: &str, half: f64, radius_m: f64) -> Panel {
    let traj = path(r);
    let start: Vec<(f64, f64)> = traj.first().copied().into_iter().collect();
    let arrow = arrowhead(&traj, 0.08 * half);
    let mut series = vec![
        Series::line(
            format!("hull (r = {radius_m} m)"),
            hull(radius_m),
            PALETTE[8],
        )
        .widened(1),
        Series::line("centre path", traj, PALETTE[7]).widened(3),
        Series::line("direction of motion (arrowhead)", arrow, PALETTE[7]).widened(3),
    ];
    let mut notes = Vec::new();
    for (i, c) in MODE_COLORS.iter().enumerate() {
        let amp = mode_amplitude(r, i);
        // A mode line shorter than a legend sample would show in the
        // legend only: say so instead.
        let label = if amp >= 0.02 * half {
            format!("Mode {} ({amp:.2} m)", i + 1)
        } else {
            notes.push(format!("Mode {}: {amp:.2} m, too small to draw", i + 1));
            String::new()
        };
        series.push(
            Series::line(label, mode_line(r, i), *c)
                .stroked(Stroke::Dashed)
                .widened(3),
        );
    }
    series.push(Series {
        markers: true,
        ..Series::line("t = 0", start, PALETTE[7])
    });
    Panel {
        title: title.into(),
        x_label: "surge x (m)".into(),
        y_label: "heave z (m)".into(),
        series,
        x_range: Some((-half, half)),
        y_range: Some((-half, half)),
        equal_aspect: true,
        // Seven entries and notes would hide part of a small path.
        legend_outside: true,
        notes,
        ..Panel::default()
    }
}

/// The largest |x| or |z| of the path and the mode lines.
fn reach(r: &OptimumFields) -> f64 {
    let mut m: f64 = 0.0;
    for (x, z) in path(r)
        .into_iter()
        .chain((0..3).flat_map(|i| mode_line(r, i)))
    {
        if x.is_finite() && z.is_finite() {
            m = m.max(x.abs()).max(z.abs());
        }
    }
    m
}

/// Writes `trajectory-w<omega>*.svg` for each record with trajectory samples.
pub(crate) fn render(
    common: &Common,
    records: &[Record<OptimumBody>],
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for var in &common.variants {
        let v = var.index;
        let (suffix, note) = variant_tag(common, v);
        let mut recs = variant_bodies(records, v);
        recs.sort_by(|a, b| {
            a.optimum
                .evaluation
                .omega_rad_s
                .total_cmp(&b.optimum.evaluation.omega_rad_s)
        });
        for r in recs {
            let spamd = &r.optimum;
            if spamd.evaluation.trajectory_t_x_z_theta.is_none() {
                continue;
            }
            let w = spamd.evaluation.omega_rad_s;
            let g = r
                .generic
                .as_ref()
                .filter(|g| g.evaluation.trajectory_t_x_z_theta.is_some());
            let radius_m = var.buoy.spec.radius_m;
            let motion = 1.35 * g.map_or(0.0, reach).max(reach(spamd)).max(1e-6);
            // The hull to scale where the motion stays readable beside it
            // (a path under a quarter of the radius would be a dot):
            // otherwise the axes zoom on the motion and say where the hull is.
            let hull_fits = motion >= 0.25 * 1.35 * radius_m;
            let half = if hull_fits {
                motion.max(1.1 * radius_m)
            } else {
                motion
            };
            let mut panels = Vec::new();
            let hull_note = (!hull_fits)
                .then(|| format!("hull (r = {radius_m} m) beyond the axes: motion under r/4"));
            if let Some(g) = g {
                let mut p = panel(g, "(a) generic buoy", half, radius_m);
                p.notes.extend(hull_note.clone());
                // Its heave decouples: the surge drawn belongs to whatever
                // L the optimiser stopped at.
                if var
                    .generic
                    .as_ref()
                    .is_some_and(power_independent_of_tether)
                {
                    p.notes.push("surge x: set by an arbitrary L".into());
                }
                panels.push(p);
            }
            let label = if g.is_some() { "(b) SPAMD" } else { "SPAMD" };
            let mut p = panel(spamd, label, half, radius_m);
            p.notes.extend(hull_note);
            panels.push(p);
            let fig = Figure {
                note: String::new(),
                title: format!("Trajectory and mode shapes at ω = {w:.3} rad/s{note}"),
                cols: panels.len(),
                panels,
                panel_px: (960, 620),
            };
            figures.emit(&fig, &format!("trajectory-w{}{suffix}.svg", tag(w)))?;
        }
    }
    Ok(())
}
