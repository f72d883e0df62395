//! Plot of a `time_domain_check` run: time- over frequency-domain ratio of
//! mean power and of the surge, heave, pitch and stroke amplitudes against
//! wave amplitude, one SVG per (variant, frequency, design).
//!
//! Text uses the DejaVu Sans font embedded by [`crate::plot`] (no system
//! fonts are read). Figures go to `DIR/figures/` like every other figure.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use serde_json::Value;

use crate::error::StudyError;
use crate::output::load_records;

fn num(r: &Value, key: &str) -> Option<f64> {
    r.get(key).and_then(Value::as_f64).filter(|x| x.is_finite())
}

/// The series plotted: record key and legend label.
const SERIES: &[(&str, &str)] = &[
    ("power_ratio", "power"),
    ("surge_ratio", "surge"),
    ("heave_ratio", "heave"),
    ("pitch_ratio", "pitch"),
    ("stroke_ratio", "stroke"),
];

/// (variant, omega bits, design label).
type GroupKey = (u64, u64, String);

fn plot_err(dir: &Path, e: impl std::fmt::Display) -> StudyError {
    StudyError::Output {
        dir: dir.to_path_buf(),
        message: format!("time-domain plot: {e}"),
    }
}

/// Renders `time-domain-check-v{variant}-w{omega}-{design}.svg` in `dir` (a
/// finished `time_domain_check` output folder) for every (variant,
/// frequency, design) with at least one successful record, and returns the
/// paths written. Slack cases are marked with a cross on the power curve.
pub fn render_time_domain_check(dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    let records = load_records(dir)?;
    let mut groups: Vec<(GroupKey, Vec<&Value>)> = Vec::new();
    for r in &records {
        if r.get("power_ratio").is_none() {
            continue;
        }
        let key = (
            r["variant"].as_u64().unwrap_or(0),
            num(r, "omega_rad_s").unwrap_or(0.0).to_bits(),
            match &r["design"] {
                Value::String(s) => s.clone(),
                other => format!("design{other}"),
            },
        );
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some(g) => g.1.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    let text = crate::plot::ensure_font().is_ok();
    let figures = dir.join(crate::plot::FIGURES_DIR);
    std::fs::create_dir_all(&figures).map_err(|e| StudyError::io(&figures, e))?;
    let mut written = Vec::new();
    for ((variant, w_bits, design), mut rs) in groups {
        rs.sort_by(|a, b| {
            num(a, "wave_amplitude_m")
                .unwrap_or(0.0)
                .total_cmp(&num(b, "wave_amplitude_m").unwrap_or(0.0))
        });
        let omega = f64::from_bits(w_bits);
        let path = figures.join(format!(
            "time-domain-check-v{variant}-w{omega:.4}-{design}.svg"
        ));
        let amps: Vec<f64> = rs
            .iter()
            .filter_map(|r| num(r, "wave_amplitude_m"))
            .collect();
        let (x0, x1) = amps
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &a| {
                (l.min(a), h.max(a))
            });
        let (x0, x1) = if x1 > x0 {
            (x0, x1)
        } else {
            (x0 - 0.5, x0 + 0.5)
        };
        let mut y0 = 1.0f64;
        let mut y1 = 1.0f64;
        for r in &rs {
            for (k, _) in SERIES {
                if let Some(y) = num(r, k) {
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
        let pad = 0.05 * (y1 - y0).max(0.02);
        let (y0, y1) = (y0 - pad, y1 + pad);
        {
            let root = SVGBackend::new(&path, (800, 500)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| plot_err(dir, e))?;
            let mut builder = ChartBuilder::on(&root);
            builder.margin(15);
            if text {
                builder
                    .caption(
                        format!("time / frequency domain, omega = {omega} rad/s, {design}"),
                        ("sans-serif", 18),
                    )
                    .x_label_area_size(40)
                    .y_label_area_size(60);
            }
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| plot_err(dir, e))?;
            let mut mesh = chart.configure_mesh();
            if text {
                mesh.x_desc("wave amplitude (m)").y_desc("ratio td / fd");
            } else {
                mesh.disable_x_axis().disable_y_axis();
            }
            mesh.draw().map_err(|e| plot_err(dir, e))?;
            chart
                .draw_series(LineSeries::new(vec![(x0, 1.0), (x1, 1.0)], BLACK.mix(0.4)))
                .map_err(|e| plot_err(dir, e))?;
            for (i, (key, label)) in SERIES.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                let pts: Vec<(f64, f64)> = rs
                    .iter()
                    .filter_map(|r| Some((num(r, "wave_amplitude_m")?, num(r, key)?)))
                    .collect();
                let width = if i == 0 { 3 } else { 1 };
                let series = chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(width)))
                    .map_err(|e| plot_err(dir, e))?;
                if text {
                    series
                        .label(*label)
                        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
                }
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| plot_err(dir, e))?;
            }
            let slack: Vec<(f64, f64)> = rs
                .iter()
                .filter(|r| r["slack"] == true)
                .filter_map(|r| Some((num(r, "wave_amplitude_m")?, num(r, "power_ratio")?)))
                .collect();
            chart
                .draw_series(slack.iter().map(|&p| Cross::new(p, 8, RED.stroke_width(2))))
                .map_err(|e| plot_err(dir, e))?;
            if text {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(|e| plot_err(dir, e))?;
            }
            root.present().map_err(|e| plot_err(dir, e))?;
        }
        written.push(path);
    }
    Ok(written)
}
