//! Power matrices of a `sea_states` study: mean absorbed power (kW) over
//! the (Hs, T) grid as a colour map with each cell's value written in it,
//! the buoy beside its generic counterpart on one colour scale.

use std::path::Path;

use plotters::prelude::*;
use serde_json::Value;

use super::data::{slug, Run};
use super::{axes, ensure_font, Rendered};
use crate::error::StudyError;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// Rows (Hs) of cells (T), kW; `None` where a cell has no value.
fn matrix_kw(v: &Value) -> Vec<Vec<Option<f64>>> {
    v.as_array()
        .map(|rows| {
            rows.iter()
                .map(|row| {
                    row.as_array()
                        .map(|cells| cells.iter().map(|c| c.as_f64().map(|w| w / 1e3)).collect())
                        .unwrap_or_default()
                })
                .collect()
        })
        .unwrap_or_default()
}

/// White to deep blue as `t` goes from 0 to 1.
fn shade(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(mix(255.0, 8.0), mix(255.0, 48.0), mix(255.0, 107.0))
}

fn plot_err(e: impl std::fmt::Display) -> StudyError {
    StudyError::Plot(e.to_string())
}

/// Renders one power-matrix figure per variant.
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    ensure_font()?;
    let variants = run.summary["variants"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    for (v, s) in variants.iter().enumerate() {
        let hs = floats(&s["hs_m"]);
        let periods = floats(&s["periods_s"]);
        if hs.is_empty() || periods.is_empty() {
            continue;
        }
        let buoy = s["buoy"].as_str().unwrap_or("buoy").to_string();
        let mut panels = vec![(
            buoy.clone(),
            matrix_kw(&s["power_matrix_w"]),
            s["annual"].clone(),
        )];
        if s["generic"].is_object() {
            panels.push((
                "generic".into(),
                matrix_kw(&s["generic"]["power_matrix_w"]),
                s["generic"]["annual"].clone(),
            ));
        }
        let top = panels
            .iter()
            .flat_map(|(_, m, _)| m.iter().flatten().flatten().copied())
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let period_label = if s["period"] == "energy" {
            "Te (s)"
        } else {
            "Tp (s)"
        };
        let path = out.join(format!("power-matrix-v{v}-{}.svg", slug(&buoy)));
        let mut cells = 0;
        {
            let root = SVGBackend::new(&path, (620 * panels.len() as u32, 560)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let areas = root.split_evenly((1, panels.len()));
            for (area, (name, m, annual)) in areas.iter().zip(&panels) {
                let energy = annual["annual_energy_mwh"].as_f64();
                let caption = match energy {
                    Some(e) => format!("{name}: mean power (kW), {e:.0} MWh/yr"),
                    None => format!("{name}: mean power (kW)"),
                };
                let (nx, ny) = (periods.len() as f64, hs.len() as f64);
                let mut chart = ChartBuilder::on(area)
                    .caption(caption, (axes::FONT, 24))
                    .margin(14)
                    .x_label_area_size(56)
                    .y_label_area_size(70)
                    .build_cartesian_2d(-0.5..nx - 0.5, -0.5..ny - 0.5)
                    .map_err(plot_err)?;
                let p = periods.clone();
                let h = hs.clone();
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_labels(periods.len())
                    .y_labels(hs.len())
                    .x_label_formatter(&move |x| {
                        p.get(x.round().max(0.0) as usize)
                            .map_or(String::new(), |t| format!("{t}"))
                    })
                    .y_label_formatter(&move |y| {
                        h.get(y.round().max(0.0) as usize)
                            .map_or(String::new(), |v| format!("{v}"))
                    })
                    .x_desc(period_label)
                    .y_desc("Hs (m)")
                    .label_style((axes::FONT, 20))
                    .axis_desc_style((axes::FONT, 22))
                    .draw()
                    .map_err(plot_err)?;
                for (i, row) in m.iter().enumerate() {
                    for (j, cell) in row.iter().enumerate() {
                        let Some(kw) = cell else { continue };
                        let (x, y) = (j as f64, i as f64);
                        let t = kw / top;
                        chart
                            .draw_series(std::iter::once(Rectangle::new(
                                [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                                shade(t).filled(),
                            )))
                            .map_err(plot_err)?;
                        let ink = if t > 0.55 { WHITE } else { BLACK };
                        let style = TextStyle::from((axes::FONT, 18).into_font())
                            .color(&ink)
                            .pos(plotters::style::text_anchor::Pos::new(
                                plotters::style::text_anchor::HPos::Center,
                                plotters::style::text_anchor::VPos::Center,
                            ));
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!("{kw:.0}"),
                                (x, y),
                                style,
                            )))
                            .map_err(plot_err)?;
                        cells += 1;
                    }
                }
            }
            root.present().map_err(plot_err)?;
        }
        figures.push(Rendered {
            path,
            series: cells,
        });
    }
    Ok(())
}
