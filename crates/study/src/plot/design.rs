//! Design sweeps: the per-design summary (band-mean RCW and band-mean q vs
//! the first swept parameter, one line per value of the other parameters
//! and buoy) and RCW vs omega for every design.

use std::path::Path;

use super::axes::{Figure, Panel, Series, PALETTE};
use super::data::{num, Run};
use super::{emit, Rendered};
use crate::error::StudyError;

/// Writes `design-summary.svg` and `design-rcw.svg`.
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    let variants = &run.study.variants;
    let Some(first) = variants.first().and_then(|v| v.parameters.first()) else {
        return Ok(());
    };
    let x_name = first.0.clone();
    // Lines keyed by buoy and the other parameters, in first-seen order.
    let mut keys: Vec<String> = Vec::new();
    let mut rcw: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut q: Vec<Vec<(f64, f64)>> = Vec::new();
    let several_buoys = variants
        .iter()
        .any(|v| v.buoy_name != variants[0].buoy_name);
    for v in variants {
        let x = v.parameters.first().map_or(f64::NAN, |p| p.1);
        let mut key: Vec<String> = Vec::new();
        if several_buoys {
            key.push(v.buoy_name.clone());
        }
        key.extend(
            v.parameters
                .iter()
                .skip(1)
                .map(|(n, x)| format!("{n} = {x}")),
        );
        let key = key.join(", ");
        let i = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
            keys.push(key.clone());
            rcw.push(Vec::new());
            q.push(Vec::new());
            keys.len() - 1
        });
        let s = run.variant_summary(v.index);
        rcw[i].push((x, s.map_or(f64::NAN, |s| num(s, "band_mean_rcw"))));
        q[i].push((x, s.map_or(f64::NAN, |s| num(s, "band_mean_q"))));
    }
    let lines = |data: &[Vec<(f64, f64)>]| -> Vec<Series> {
        data.iter()
            .zip(&keys)
            .enumerate()
            .map(|(i, (pts, k))| {
                let mut pts = pts.clone();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let label = if keys.len() <= 12 {
                    k.clone()
                } else {
                    String::new()
                };
                Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
            })
            .collect()
    };
    let panels = vec![
        Panel {
            title: "(a) Band-mean RCW".into(),
            x_label: x_name.clone(),
            y_label: "band-mean RCW (–)".into(),
            series: lines(&rcw),
            y_from_zero: true,
            ..Panel::default()
        },
        Panel {
            title: "(b) Band-mean q".into(),
            x_label: x_name,
            y_label: "band-mean q = RCW / RCW generic (–)".into(),
            series: lines(&q),
            y_from_zero: true,
            ..Panel::default()
        },
    ];
    let fig = Figure {
        title: format!("Design sweep — per-design summary ({})", run.study.name),
        panels,
        cols: 2,
        panel_px: (780, 540),
    };
    emit(&fig, out, "design-summary.svg", figures)?;
    // RCW vs omega, one line per design.
    let series: Vec<Series> = variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let mut label = v
                .parameters
                .iter()
                .map(|(n, x)| format!("{} = {x}", n.rsplit('.').next().unwrap_or(n)))
                .collect::<Vec<_>>()
                .join(", ");
            if several_buoys {
                label = format!("{}: {label}", v.buoy_name);
            }
            if variants.len() > 12 {
                label.clear();
            }
            let pts = run
                .variant_records(v.index)
                .iter()
                .map(|r| (num(r, "omega_rad_s"), num(r, "rcw")))
                .collect();
            Series::line(label, pts, PALETTE[i % PALETTE.len()]).with_markers()
        })
        .collect();
    let fig = Figure {
        title: format!("Design sweep — RCW of each design ({})", run.study.name),
        panels: vec![Panel {
            title: "RCW vs wave frequency".into(),
            x_label: "wave frequency ω (rad/s)".into(),
            y_label: "RCW (–)".into(),
            series,
            y_from_zero: true,
            ..Panel::default()
        }],
        cols: 1,
        panel_px: (1100, 640),
    };
    emit(&fig, out, "design-rcw.svg", figures)
}
