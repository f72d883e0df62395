//! Trajectories and mode shapes (Figs. 9, 11, 13-15): for each frequency
//! whose record holds `trajectory_t_x_z_theta`, the x-z path of the buoy
//! centre over one period and the x-z directions of Modes 1-3 as lines
//! through the origin, each scaled by its modal displacement amplitude
//! |X_i| / omega (given in the legend); generic buoy and SPAMD side by
//! side on equal scales.

use std::path::Path;

use serde_json::Value;

use super::axes::{Figure, Panel, Series, Stroke, PALETTE};
use super::data::{abs_pair, generic, mode_component, num, tag, Run};
use super::tether::MODE_COLORS;
use super::{emit, variant_tag, Rendered};
use crate::error::StudyError;

/// The centre's path (closed) from the trajectory samples.
fn path(r: &Value) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = r
        .get("trajectory_t_x_z_theta")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .map(|s| {
                    let at = |i: usize| s.get(i).and_then(Value::as_f64).unwrap_or(f64::NAN);
                    (at(1), at(2))
                })
                .collect()
        })
        .unwrap_or_default();
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    pts
}

/// Mode `i` as a segment through the origin, half-length |X_i| / omega.
fn mode_line(r: &Value, i: usize) -> Vec<(f64, f64)> {
    let w = num(r, "omega_rad_s");
    let amp = abs_pair(r.get("modal_amplitudes").and_then(|a| a.get(i))) / w;
    let (vx, vz) = (mode_component(r, i, 0), mode_component(r, i, 1));
    vec![(-amp * vx, -amp * vz), (amp * vx, amp * vz)]
}

fn panel(r: &Value, title: &str, half: f64) -> Panel {
    let traj = path(r);
    let start: Vec<(f64, f64)> = traj.first().copied().into_iter().collect();
    let mut series = vec![Series::line("centre path", traj, PALETTE[7]).widened(3)];
    for (i, c) in MODE_COLORS.iter().enumerate() {
        let amp =
            abs_pair(r.get("modal_amplitudes").and_then(|a| a.get(i))) / num(r, "omega_rad_s");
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

fn reach(r: &Value) -> f64 {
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
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    for v in 0..run.study.variants.len() {
        let (suffix, note) = variant_tag(run, v);
        for r in run.variant_records(v) {
            if r.get("trajectory_t_x_z_theta").is_none() {
                continue;
            }
            let w = num(r, "omega_rad_s");
            let g = generic(r).filter(|g| g.get("trajectory_t_x_z_theta").is_some());
            let half = 1.35 * g.map_or(0.0, reach).max(reach(r)).max(1e-6);
            let mut panels = Vec::new();
            if let Some(g) = g {
                panels.push(panel(g, "(a) generic buoy", half));
            }
            let label = if g.is_some() { "(b) SPAMD" } else { "SPAMD" };
            panels.push(panel(r, label, half));
            let fig = Figure {
                title: format!("Trajectory and mode shapes at ω = {w:.3} rad/s{note}"),
                cols: panels.len(),
                panels,
                panel_px: (620, 620),
            };
            emit(
                &fig,
                out,
                &format!("trajectory-w{}{suffix}.svg", tag(w)),
                figures,
            )?;
        }
    }
    Ok(())
}
