//! Frequency-sweep figures, with the operating regimes I / II / III shaded:
//! Fig. 12 (modal analysis of the optimal designs), Fig. 16 (power split
//! and velocity amplitudes), Fig. 17 (optimal PTO stiffness and damping),
//! Fig. 18 (motion amplitudes with the paper's 3 m heave and 10 deg pitch
//! lines).

use std::path::Path;

use serde_json::Value;

use super::axes::{
    regime_bands, Band, Figure, Panel, Series, Stroke, GENERIC, PALETTE, REFERENCE, SPAMD,
};
use super::data::{generic, has_data, mode_component, num, num_at, xy, Run};
use super::tether::{COMPONENTS, COMPONENT_COLORS, MODE_COLORS};
use super::{emit, variant_tag, Rendered};
use crate::error::StudyError;

const OMEGA: &str = "wave frequency ω (rad/s)";

/// Records of one variant sorted by omega, with the shared x range and bands.
struct Sweep<'a> {
    recs: Vec<&'a Value>,
    x_range: Option<(f64, f64)>,
    bands: Vec<Band>,
}

impl<'a> Sweep<'a> {
    fn new(recs: Vec<&'a Value>) -> Self {
        let ws: Vec<f64> = recs
            .iter()
            .map(|r| num(r, "omega_rad_s"))
            .filter(|w| w.is_finite())
            .collect();
        let x_range = match (ws.first(), ws.last()) {
            (Some(&a), Some(&b)) if a < b => Some((a, b)),
            _ => None,
        };
        let regimes: Vec<(f64, String)> = recs
            .iter()
            .filter_map(|r| {
                Some((
                    num(r, "omega_rad_s"),
                    r.get("regime")?.as_str()?.to_string(),
                ))
            })
            .filter(|(w, _)| w.is_finite())
            .collect();
        let bands = x_range.map_or_else(Vec::new, |xr| regime_bands(&regimes, xr));
        Self {
            recs,
            x_range,
            bands,
        }
    }

    /// `(omega, f(record))`.
    fn of(&self, f: impl Fn(&Value) -> f64) -> Vec<(f64, f64)> {
        xy(&self.recs, |r| num(r, "omega_rad_s"), f)
    }

    /// `(omega, f(generic record))`, NaN where there is none.
    fn of_generic(&self, f: impl Fn(&Value) -> f64) -> Vec<(f64, f64)> {
        xy(
            &self.recs,
            |r| num(r, "omega_rad_s"),
            |r| generic(r).map_or(f64::NAN, &f),
        )
    }

    fn panel(&self, title: &str, y: &str, series: Vec<Series>) -> Panel {
        Panel {
            title: title.into(),
            x_label: OMEGA.into(),
            y_label: y.into(),
            series,
            bands: self.bands.clone(),
            x_range: self.x_range,
            ..Panel::default()
        }
    }

    /// SPAMD and (if present) generic series of one key, scaled.
    fn both(&self, key: &str, scale: f64) -> Vec<Series> {
        let mut out =
            vec![Series::line("SPAMD", self.of(|r| num(r, key) * scale), SPAMD).with_markers()];
        let g = self.of_generic(|r| num(r, key) * scale);
        if has_data(&g) {
            out.push(
                Series::line("generic buoy", g, GENERIC)
                    .stroked(Stroke::Dashed)
                    .with_markers(),
            );
        }
        out
    }

    /// A horizontal reference line across the sweep.
    fn level(&self, label: &str, y: f64) -> Option<Series> {
        self.x_range.map(|(a, b)| {
            Series::line(label, vec![(a, y), (b, y)], REFERENCE).stroked(Stroke::Dotted)
        })
    }
}

/// Writes `fig12-modal.svg`, `fig16-power.svg`, `fig17-pto.svg` and
/// `fig18-motion.svg` per variant.
pub fn render(run: &Run, out: &Path, figures: &mut Vec<Rendered>) -> Result<(), StudyError> {
    for v in 0..run.study.variants.len() {
        let recs = run.variant_records(v);
        if recs.is_empty() {
            continue;
        }
        let sweep = Sweep::new(recs);
        let (suffix, note) = variant_tag(run, v);
        let name = &run.study.name;
        emit(
            &fig12(&sweep, name, &note),
            out,
            &format!("fig12-modal{suffix}.svg"),
            figures,
        )?;
        emit(
            &fig16(&sweep, name, &note),
            out,
            &format!("fig16-power{suffix}.svg"),
            figures,
        )?;
        emit(
            &fig17(&sweep, name, &note),
            out,
            &format!("fig17-pto{suffix}.svg"),
            figures,
        )?;
        emit(
            &fig18(&sweep, name, &note),
            out,
            &format!("fig18-motion{suffix}.svg"),
            figures,
        )?;
    }
    Ok(())
}

fn fig12(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let mut a: Vec<Series> = (0..3)
        .map(|i| {
            Series::line(
                format!("Mode {}", i + 1),
                s.of(|r| num_at(r, "natural_frequencies_rad_s", i)),
                MODE_COLORS[i],
            )
            .with_markers()
        })
        .collect();
    a.push(
        Series::line(
            "decoupled heave (P15)",
            s.of(|r| num(r, "decoupled_heave_rad_s")),
            PALETTE[4],
        )
        .stroked(Stroke::Dashed),
    );
    a.push(
        Series::line(
            "decoupled surge (P16)",
            s.of(|r| num(r, "decoupled_surge_rad_s")),
            PALETTE[5],
        )
        .stroked(Stroke::Dashed),
    );
    if let Some((lo, hi)) = s.x_range {
        a.push(
            Series::line("ω_n = ω", vec![(lo, lo), (hi, hi)], REFERENCE).stroked(Stroke::Dotted),
        );
    }
    let shape = |m: usize| -> Vec<Series> {
        COMPONENTS
            .iter()
            .map(|&(n, c)| {
                Series::line(n, s.of(|r| mode_component(r, m, c)), COMPONENT_COLORS[c])
                    .with_markers()
            })
            .collect()
    };
    let d = vec![Series::line("ψ = arg(X₂/X₁)", s.of(|r| num(r, "psi_deg")), SPAMD).with_markers()];
    let mut e =
        vec![Series::line("SPAMD", s.of(|r| num(r, "tether_length_m")), SPAMD).with_markers()];
    let eg = s.of_generic(|r| num(r, "tether_length_m"));
    if has_data(&eg) {
        e.push(
            Series::line("generic buoy", eg, GENERIC)
                .stroked(Stroke::Dashed)
                .with_markers(),
        );
    }
    let mut f = s.both("rcw", 1.0);
    f.push(
        Series::line("limit 3/k", s.of(|r| num(r, "rcw_limit_total")), REFERENCE)
            .stroked(Stroke::Dashed)
            .unfitted(),
    );
    f.push(
        Series::line(
            "heave limit 1/k",
            s.of(|r| num(r, "rcw_limit_heave")),
            PALETTE[8],
        )
        .stroked(Stroke::Dotted)
        .unfitted(),
    );
    let q = s.of(|r| num(r, "q"));
    let has_q = has_data(&q);
    if has_q {
        f.push(
            Series::line("q = RCW / RCW generic (right)", q, PALETTE[2])
                .with_markers()
                .on_secondary(),
        );
    }
    let panels = vec![
        s.panel("(a) Natural frequencies", "natural frequency (rad/s)", a),
        Panel {
            y_range: Some((-1.05, 1.05)),
            ..s.panel("(b) Mode 1 eigenvector", "component (–)", shape(0))
        },
        Panel {
            y_range: Some((-1.05, 1.05)),
            ..s.panel("(c) Mode 2 eigenvector", "component (–)", shape(1))
        },
        s.panel("(d) Phase difference of Modes 1 and 2", "ψ (deg)", d),
        Panel {
            y_from_zero: true,
            ..s.panel("(e) Optimal tether length", "tether length L (m)", e)
        },
        Panel {
            y_from_zero: true,
            y2_label: if has_q {
                "q (–)".into()
            } else {
                String::new()
            },
            ..s.panel("(f) Relative capture width", "RCW (–)", f)
        },
    ];
    Figure {
        title: format!("Fig. 12 — SPAMD with optimal PTO and tether length ({name}){note}"),
        panels,
        cols: 3,
        panel_px: (680, 500),
    }
}

fn fig16(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let kw = 1e-3;
    let a = vec![
        Series::line(
            "P heave",
            s.of(|r| num(r, "power_heave_w") * kw),
            PALETTE[0],
        )
        .with_markers(),
        Series::line(
            "P pitch",
            s.of(|r| num(r, "power_pitch_w") * kw),
            PALETTE[1],
        )
        .with_markers(),
        Series::line(
            "P cross",
            s.of(|r| num(r, "power_cross_w") * kw),
            PALETTE[2],
        )
        .with_markers(),
        Series::line("P total", s.of(|r| num(r, "power_w") * kw), PALETTE[7])
            .stroked(Stroke::Dashed)
            .widened(3),
    ];
    let panels = vec![
        s.panel("(a) Power split of the SPAMD (P27)", "mean power (kW)", a),
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(b) Surge velocity",
                "velocity amplitude (m/s)",
                s.both("surge_velocity_amplitude_m_s", 1.0),
            )
        },
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(c) Heave velocity",
                "velocity amplitude (m/s)",
                s.both("heave_velocity_amplitude_m_s", 1.0),
            )
        },
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(d) Pitch velocity",
                "angular velocity amplitude (rad/s)",
                s.both("pitch_velocity_amplitude_rad_s", 1.0),
            )
        },
    ];
    Figure {
        title: format!("Fig. 16 — power analysis and velocity amplitudes ({name}){note}"),
        panels,
        cols: 2,
        panel_px: (760, 500),
    }
}

fn fig17(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let panels = vec![
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(a) Optimal PTO stiffness",
                "K_pto (kN/m)",
                s.both("pto_stiffness_n_m", 1e-3),
            )
        },
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(b) Optimal PTO damping",
                "B_pto (kN s/m)",
                s.both("pto_damping_n_s_m", 1e-3),
            )
        },
    ];
    Figure {
        title: format!("Fig. 17 — optimal PTO of the SPAMD and the generic buoy ({name}){note}"),
        panels,
        cols: 2,
        panel_px: (760, 520),
    }
}

fn fig18(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let mut heave = s.both("heave_amplitude_m", 1.0);
    heave.extend(s.level("3 m (stays submerged)", 3.0));
    let mut pitch = s.both("pitch_amplitude_deg", 1.0);
    pitch.extend(s.level("10 deg", 10.0));
    let panels = vec![
        Panel {
            y_from_zero: true,
            ..s.panel(
                "(a) Surge",
                "surge amplitude (m)",
                s.both("surge_amplitude_m", 1.0),
            )
        },
        Panel {
            y_from_zero: true,
            ..s.panel("(b) Heave", "heave amplitude (m)", heave)
        },
        Panel {
            y_from_zero: true,
            ..s.panel("(c) Pitch", "pitch amplitude (deg)", pitch)
        },
    ];
    Figure {
        title: format!("Fig. 18 — motion amplitudes with optimal PTO ({name}){note}"),
        panels,
        cols: 3,
        panel_px: (620, 500),
    }
}
