//! Trajectories and mode shapes (Figs. 9, 11, 13-15): for each frequency
//! whose record holds `trajectory_t_x_z_theta`, the x-z path of the buoy
//! centre over one period and the x-z directions of Modes 1-3 as lines
//! through the origin, each scaled by its modal displacement amplitude
//! |X_i| / omega (given in the legend); generic buoy and SPAMD side by
//! side on equal scales.

use super::record::OptimumBody;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, Panel, Series, Stroke, PALETTE};
use crate::figure::{tag, variant_bodies, variant_tag, Figures};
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

/// One buoy's panel: its centre path, mode lines and start point.
fn panel(r: &OptimumFields, title: &str, half: f64) -> Panel {
    let traj = path(r);
    let start: Vec<(f64, f64)> = traj.first().copied().into_iter().collect();
    let mut series = vec![Series::line("centre path", traj, PALETTE[7]).widened(3)];
    for (i, c) in MODE_COLORS.iter().enumerate() {
        let amp = mode_amplitude(r, i);
        series.push(
            Series::line(format!("Mode {} ({amp:.2} m)", i + 1), mode_line(r, i), *c)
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
    for v in 0..common.variants.len() {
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
            let half = 1.35 * g.map_or(0.0, reach).max(reach(spamd)).max(1e-6);
            let mut panels = Vec::new();
            if let Some(g) = g {
                panels.push(panel(g, "(a) generic buoy", half));
            }
            let label = if g.is_some() { "(b) SPAMD" } else { "SPAMD" };
            panels.push(panel(spamd, label, half));
            let fig = Figure {
                title: format!("Trajectory and mode shapes at ω = {w:.3} rad/s{note}"),
                cols: panels.len(),
                panels,
                panel_px: (620, 620),
            };
            figures.emit(&fig, &format!("trajectory-w{}{suffix}.svg", tag(w)))?;
        }
    }
    Ok(())
}
