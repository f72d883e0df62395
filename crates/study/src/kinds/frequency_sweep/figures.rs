//! Frequency-sweep figures, with the operating regimes I / II / III shaded:
//! Fig. 12 (modal analysis of the optimal designs), Fig. 16 (power split
//! and velocity amplitudes), Fig. 17 (optimal PTO stiffness and damping),
//! Fig. 18 (motion amplitudes with the paper's 3 m heave and 10 deg pitch
//! lines).

use spamd_optimise::passive::Regime;

use super::marks::inadmissible_marks;
use super::record::{OptimumBody, UnconstrainedFields};
use super::summary::FrequencySummary;
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{
    Band, Figure, Marks, Panel, Series, Stroke, GENERIC, PALETTE, REFERENCE, SPAMD,
};
use crate::figure::continuity::{
    align_signs, boundary_note, continuous_psi_deg, regime_bands, regime_layout,
    weak_overlap_marks, Aligned,
};
use crate::figure::{
    has_data, power_independent_of_tether, variant_bodies, variant_tag, xy, Figures,
    GENERIC_L_FREE, UNCONSTRAINED,
};
use crate::kinds::tether_sweep::figures::{COMPONENTS, COMPONENT_COLORS, MODE_COLORS};
use crate::records::OptimumFields;
use crate::study::common::Variant;
use crate::study::Common;

/// The x axis of every panel.
const OMEGA: &str = "wave frequency ω (rad/s)";

/// The wave frequency of an optimum body, rad/s.
fn omega(b: &OptimumBody) -> f64 {
    b.optimum.evaluation.omega_rad_s
}

/// The regime's name as it is written in records ("I", "II", "III").
fn regime_name(r: &Regime) -> Option<String> {
    serde_json::to_value(r)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
}

/// Records of one variant sorted by omega, with the shared x range and bands.
struct Sweep<'a> {
    /// The successful bodies, by increasing frequency.
    recs: Vec<&'a OptimumBody>,
    /// The frequency range swept (none for a single frequency).
    x_range: Option<(f64, f64)>,
    /// The regime bands over the sweep.
    bands: Vec<Band>,
    /// The regime boundaries with their uncertainty (empty without one).
    regime_note: String,
    /// The generic buoy is compared and its power does not depend on L:
    /// its L-dependent curves are left out.
    generic_l_free: bool,
    /// The SPAMD's mode shapes with signs continuous along the sweep.
    aligned: Aligned,
    /// The SPAMD's psi continuous along the sweep, deg.
    psi_deg: Vec<f64>,
}

impl<'a> Sweep<'a> {
    /// The sweep of `recs` (any order) of `variant`.
    fn new(mut recs: Vec<&'a OptimumBody>, variant: &Variant) -> Self {
        recs.sort_by(|a, b| omega(a).total_cmp(&omega(b)));
        let ws: Vec<f64> = recs
            .iter()
            .map(|r| omega(r))
            .filter(|w| w.is_finite())
            .collect();
        let x_range = match (ws.first(), ws.last()) {
            (Some(&a), Some(&b)) if a < b => Some((a, b)),
            _ => None,
        };
        let regimes: Vec<(f64, String)> = recs
            .iter()
            .filter_map(|r| Some((omega(r), regime_name(r.regime.as_ref()?)?)))
            .filter(|(w, _)| w.is_finite())
            .collect();
        let bands = x_range.map_or_else(Vec::new, |xr| regime_bands(&regimes, xr));
        let regime_note = x_range.map_or_else(String::new, |xr| {
            boundary_note(&regime_layout(&regimes, xr), "rad/s")
        });
        let generic_l_free = recs.iter().any(|r| r.generic.is_some())
            && variant
                .generic
                .as_ref()
                .is_some_and(power_independent_of_tether);
        let shapes: Vec<[[f64; 3]; 3]> = recs
            .iter()
            .map(|r| r.optimum.evaluation.mode_shapes)
            .collect();
        let aligned = align_signs(&shapes);
        let psi: Vec<f64> = recs.iter().map(|r| r.optimum.evaluation.psi_deg).collect();
        let psi_deg = continuous_psi_deg(&psi, &aligned.signs);
        Self {
            recs,
            x_range,
            bands,
            regime_note,
            generic_l_free,
            aligned,
            psi_deg,
        }
    }

    /// The note under a figure's title, a line each: the regime boundaries
    /// and, when `l_dependent` curves are left out, why the generic buoy's
    /// are.
    fn note(&self, l_dependent: bool) -> String {
        let generic = (l_dependent && self.generic_l_free).then_some(GENERIC_L_FREE);
        [Some(self.regime_note.as_str()), generic]
            .into_iter()
            .flatten()
            .filter(|n| !n.is_empty())
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// `(omega, g(k))` for each point index k.
    fn indexed(&self, g: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
        self.recs
            .iter()
            .enumerate()
            .map(|(k, r)| (omega(r), g(k)))
            .collect()
    }

    /// Rings over the points of `component(k)` where mode `m`'s overlap
    /// with its previous point is weak (a jump there is no sign flip).
    fn weak_marks(&self, modes: &[usize], component: impl Fn(usize) -> f64) -> Vec<Marks> {
        let points: Vec<(f64, f64)> = self
            .aligned
            .weak
            .iter()
            .filter(|(_, m)| modes.contains(m))
            .map(|&(k, _)| (omega(self.recs[k]), component(k)))
            .collect();
        weak_overlap_marks(points)
    }

    /// `(omega, f(body))`.
    fn of(&self, f: impl Fn(&OptimumBody) -> f64) -> Vec<(f64, f64)> {
        xy(&self.recs, omega, f)
    }

    /// `(omega, f(generic optimum))`, NaN where there is none.
    fn of_generic(&self, f: impl Fn(&OptimumFields) -> f64) -> Vec<(f64, f64)> {
        xy(&self.recs, omega, |r| {
            r.generic.as_ref().map_or(f64::NAN, &f)
        })
    }

    /// A panel over the sweep with its regime bands.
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

    /// SPAMD and (if present) generic series of one optimum field, scaled.
    fn both(&self, f: impl Fn(&OptimumFields) -> f64) -> Vec<Series> {
        let mut out = vec![Series::line("SPAMD", self.of(|r| f(&r.optimum)), SPAMD).with_markers()];
        let g = self.of_generic(&f);
        if has_data(&g) {
            out.push(
                Series::line("generic buoy", g, GENERIC)
                    .stroked(Stroke::Dashed)
                    .with_markers(),
            );
        }
        out
    }

    /// SPAMD and generic series of a quantity that depends on L: the
    /// generic buoy's left out when its power does not depend on L.
    fn both_l_dependent(&self, f: impl Fn(&OptimumFields) -> f64) -> Vec<Series> {
        let mut out = self.both(f);
        if self.generic_l_free {
            out.truncate(1);
        }
        out
    }

    /// This panel with the inadmissible optima of `f` marked: red crosses
    /// over the SPAMD's headline points that miss a limit and over the
    /// generic points whose optimum misses one (none when every optimum
    /// is admissible).
    fn flagged(&self, panel: Panel, f: impl Fn(&OptimumFields) -> f64) -> Panel {
        Panel {
            marks: inadmissible_marks(&self.recs, omega, f, true),
            ..panel
        }
    }

    /// [`Self::flagged`] for a quantity that depends on L: the generic
    /// points left out with its curve when its power does not depend on L.
    fn flagged_l_dependent(&self, panel: Panel, f: impl Fn(&OptimumFields) -> f64) -> Panel {
        Panel {
            marks: inadmissible_marks(&self.recs, omega, f, !self.generic_l_free),
            ..panel
        }
    }

    /// The unconstrained optimum's `u` as a thin dashed comparison line
    /// (`headline` where the headline is the unconstrained optimum), when
    /// some constrained headline differs from it.
    fn unconstrained(
        &self,
        u: impl Fn(&UnconstrainedFields) -> f64,
        headline: impl Fn(&OptimumFields) -> f64,
    ) -> Option<Series> {
        self.recs
            .iter()
            .any(|r| r.unconstrained.is_some())
            .then(|| {
                let pts = self.of(|r| r.unconstrained.as_ref().map_or(headline(&r.optimum), &u));
                Series::line(UNCONSTRAINED, pts, SPAMD)
                    .stroked(Stroke::Dashed)
                    .widened(1)
            })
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
pub(crate) fn render(
    common: &Common,
    records: &[Record<OptimumBody>],
    _summary: &FrequencySummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    for var in &common.variants {
        let v = var.index;
        let recs = variant_bodies(records, v);
        if recs.is_empty() {
            continue;
        }
        let sweep = Sweep::new(recs, var);
        let (suffix, note) = variant_tag(common, v);
        let name = &common.name;
        figures.emit(
            &fig12(&sweep, name, &note),
            &format!("fig12-modal{suffix}.svg"),
        )?;
        figures.emit(
            &fig16(&sweep, name, &note),
            &format!("fig16-power{suffix}.svg"),
        )?;
        figures.emit(
            &fig17(&sweep, name, &note),
            &format!("fig17-pto{suffix}.svg"),
        )?;
        figures.emit(
            &fig18(&sweep, name, &note),
            &format!("fig18-motion{suffix}.svg"),
        )?;
    }
    Ok(())
}

/// Fig. 12: natural frequencies, the eigenvectors of Modes 1 and 2, their
/// phase difference, the optimal tether length and the RCW with q.
fn fig12(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let natural = |i: usize| s.of(|r| r.optimum.evaluation.natural_frequencies_rad_s[i]);
    // Mode 3 (pitch) sits far above the wave band; fitting it would squash
    // Modes 1 and 2, which the reader compares with the diagonal.
    let (a_range, a_notes) = natural_frequency_range(s, &natural(2), &[natural(0), natural(1)]);
    let mut a: Vec<Series> = (0..3)
        .map(|i| Series::line(format!("Mode {}", i + 1), natural(i), MODE_COLORS[i]).with_markers())
        .collect();
    a.push(
        Series::line(
            "decoupled heave (P15)",
            s.of(|r| r.optimum.evaluation.decoupled_heave_rad_s),
            PALETTE[4],
        )
        .stroked(Stroke::Dashed),
    );
    a.push(
        Series::line(
            "decoupled surge (P16)",
            s.of(|r| r.optimum.evaluation.decoupled_surge_rad_s),
            PALETTE[5],
        )
        .stroked(Stroke::Dashed),
    );
    if let Some((lo, hi)) = s.x_range {
        a.push(Series::line("ωₙ = ω", vec![(lo, lo), (hi, hi)], REFERENCE).stroked(Stroke::Dotted));
    }
    let shape = |m: usize| -> Panel {
        let series = COMPONENTS
            .iter()
            .map(|&(n, c)| {
                Series::line(
                    n,
                    s.indexed(|k| s.aligned.shapes[k][m][c]),
                    COMPONENT_COLORS[c],
                )
                .with_markers()
            })
            .collect();
        let title = format!("({}) Mode {} eigenvector", ["b", "c"][m], m + 1);
        Panel {
            y_range: Some((-1.05, 1.05)),
            // The largest component marks where the weak overlap shows.
            marks: s.weak_marks(&[m], |k| {
                let v = s.aligned.shapes[k][m];
                v.into_iter()
                    .fold(0.0f64, |acc, x| if x.abs() > acc.abs() { x } else { acc })
            }),
            notes: vec![SIGNS_NOTE.into()],
            ..s.panel(&title, "component (–)", series)
        }
    };
    let d = vec![Series::line("ψ = arg(X₂/X₁)", s.indexed(|k| s.psi_deg[k]), SPAMD).with_markers()];
    let mut e = s.both_l_dependent(|o| o.tether_length_m);
    e.extend(s.unconstrained(|u| u.tether_length_m, |o| o.tether_length_m));
    let mut f = s.both(|o| o.evaluation.rcw);
    f.extend(s.unconstrained(|u| u.rcw, |o| o.evaluation.rcw));
    f.push(
        Series::line(
            "limit 3/k",
            s.of(|r| r.optimum.evaluation.rcw_limit_total),
            REFERENCE,
        )
        .stroked(Stroke::Dashed)
        .unfitted(),
    );
    f.push(
        Series::line(
            "heave limit 1/k",
            s.of(|r| r.optimum.evaluation.rcw_limit_heave),
            PALETTE[8],
        )
        .stroked(Stroke::Dotted)
        .unfitted(),
    );
    let q = s.of(|r| r.q.unwrap_or(f64::NAN));
    let has_q = has_data(&q);
    if has_q {
        f.push(
            Series::line("q = RCW / RCW generic (right)", q, PALETTE[2])
                .with_markers()
                .on_secondary(),
        );
    }
    let panels = vec![
        Panel {
            y_range: a_range,
            notes: a_notes,
            ..s.panel("(a) Natural frequencies", "natural frequency ωₙ (rad/s)", a)
        },
        shape(0),
        shape(1),
        Panel {
            marks: s.weak_marks(&[0, 1], |k| s.psi_deg[k]),
            notes: vec![SIGNS_NOTE.into()],
            ..s.panel("(d) Phase difference of Modes 1 and 2", "ψ (deg)", d)
        },
        s.flagged_l_dependent(
            Panel {
                y_from_zero: true,
                ..s.panel("(e) Optimal tether length", "tether length L (m)", e)
            },
            |o| o.tether_length_m,
        ),
        s.flagged(
            Panel {
                y_from_zero: true,
                y2_label: if has_q {
                    "q (–)".into()
                } else {
                    String::new()
                },
                ..s.panel("(f) Relative capture width", "RCW (–)", f)
            },
            |o| o.evaluation.rcw,
        ),
    ];
    Figure {
        title: format!("Fig. 12 — SPAMD with optimal PTO and tether length ({name}){note}"),
        note: s.note(true),
        panels,
        cols: 3,
        panel_px: (680, 500),
    }
}

/// Fig. 16: the power split of the SPAMD and the velocity amplitudes.
fn fig16(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let kw = 1e-3;
    let mut a = vec![
        Series::line(
            "P heave",
            s.of(|r| r.optimum.evaluation.power_heave_w * kw),
            PALETTE[0],
        )
        .with_markers(),
        Series::line(
            "P pitch",
            s.of(|r| r.optimum.evaluation.power_pitch_w * kw),
            PALETTE[1],
        )
        .with_markers(),
        Series::line(
            "P cross",
            s.of(|r| r.optimum.evaluation.power_cross_w * kw),
            PALETTE[2],
        )
        .with_markers(),
        Series::line(
            "P total",
            s.of(|r| r.optimum.evaluation.power_w * kw),
            PALETTE[7],
        )
        .stroked(Stroke::Dashed)
        .widened(3),
    ];
    a.extend(
        s.unconstrained(|u| u.power_w * kw, |o| o.evaluation.power_w * kw)
            .map(|u| Series {
                color: PALETTE[7],
                ..u
            }),
    );
    let velocity = |title: &str, y: &str, f: fn(&OptimumFields) -> f64, l_dependent: bool| {
        let panel = |series| Panel {
            y_from_zero: true,
            ..s.panel(title, y, series)
        };
        if l_dependent {
            s.flagged_l_dependent(panel(s.both_l_dependent(f)), f)
        } else {
            s.flagged(panel(s.both(f)), f)
        }
    };
    let panels = vec![
        s.flagged(
            s.panel("(a) Power split of the SPAMD (P27)", "mean power (kW)", a),
            |o| o.evaluation.power_w * kw,
        ),
        velocity(
            "(b) Surge velocity",
            "velocity amplitude (m/s)",
            |o| o.evaluation.surge_velocity_amplitude_m_s,
            true,
        ),
        velocity(
            "(c) Heave velocity",
            "velocity amplitude (m/s)",
            |o| o.evaluation.heave_velocity_amplitude_m_s,
            false,
        ),
        velocity(
            "(d) Pitch velocity",
            "angular velocity amplitude (rad/s)",
            |o| o.evaluation.pitch_velocity_amplitude_rad_s,
            true,
        ),
    ];
    Figure {
        title: format!("Fig. 16 — power analysis and velocity amplitudes ({name}){note}"),
        note: s.note(true),
        panels,
        cols: 2,
        panel_px: (760, 500),
    }
}

/// Fig. 17: the optimal PTO stiffness and damping.
fn fig17(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let pto =
        |title: &str, y: &str, f: fn(&OptimumFields) -> f64, u: fn(&UnconstrainedFields) -> f64| {
            let mut series = s.both(f);
            series.extend(s.unconstrained(u, f));
            s.flagged(
                Panel {
                    y_from_zero: true,
                    ..s.panel(title, y, series)
                },
                f,
            )
        };
    let panels = vec![
        pto(
            "(a) Optimal PTO stiffness",
            "PTO stiffness Kₚₜₒ (kN/m)",
            |o| o.pto_stiffness_n_m * 1e-3,
            |u| u.pto_stiffness_n_m * 1e-3,
        ),
        pto(
            "(b) Optimal PTO damping",
            "PTO damping Bₚₜₒ (kN s/m)",
            |o| o.pto_damping_n_s_m * 1e-3,
            |u| u.pto_damping_n_s_m * 1e-3,
        ),
    ];
    Figure {
        title: format!("Fig. 17 — optimal PTO of the SPAMD and the generic buoy ({name}){note}"),
        note: s.note(false),
        panels,
        cols: 2,
        panel_px: (760, 520),
    }
}

/// Fig. 18: the surge, heave and pitch amplitudes with the paper's limits.
fn fig18(s: &Sweep<'_>, name: &str, note: &str) -> Figure {
    let mut heave = s.both(|o| o.evaluation.heave_amplitude_m);
    heave.extend(s.level("3 m (stays submerged)", 3.0));
    let mut pitch = s.both_l_dependent(|o| o.evaluation.pitch_amplitude_deg);
    pitch.extend(s.level("10 deg", 10.0));
    let panels = vec![
        s.flagged_l_dependent(
            Panel {
                y_from_zero: true,
                ..s.panel(
                    "(a) Surge",
                    "surge amplitude (m)",
                    s.both_l_dependent(|o| o.evaluation.surge_amplitude_m),
                )
            },
            |o| o.evaluation.surge_amplitude_m,
        ),
        s.flagged(
            Panel {
                y_from_zero: true,
                ..s.panel("(b) Heave", "heave amplitude (m)", heave)
            },
            |o| o.evaluation.heave_amplitude_m,
        ),
        s.flagged_l_dependent(
            Panel {
                y_from_zero: true,
                ..s.panel("(c) Pitch", "pitch amplitude (deg)", pitch)
            },
            |o| o.evaluation.pitch_amplitude_deg,
        ),
    ];
    Figure {
        title: format!("Fig. 18 — motion amplitudes with optimal PTO ({name}){note}"),
        note: s.note(true),
        panels,
        cols: 3,
        panel_px: (620, 500),
    }
}

/// The panel note of the mode-shape and psi panels.
const SIGNS_NOTE: &str = "signs kept continuous along ω";

/// The y range of the natural-frequency panel: the `fitted` modes and the
/// diagonal ωₙ = ω over the sweep, with room; and, when `mode3` leaves
/// it, a note of Mode 3's range ("Mode 3: 3.10–5.93 rad/s (axes fit
/// Modes 1, 2)").
fn natural_frequency_range(
    s: &Sweep<'_>,
    mode3: &[(f64, f64)],
    fitted: &[Vec<(f64, f64)>],
) -> (Option<(f64, f64)>, Vec<String>) {
    let (lo, hi) = fitted
        .iter()
        .flatten()
        .map(|p| p.1)
        .chain(s.x_range.into_iter().flat_map(|(a, b)| [a, b]))
        .filter(|v| v.is_finite())
        .fold((0.0f64, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !hi.is_finite() || hi <= lo {
        return (None, Vec::new());
    }
    let top = lo + 1.15 * (hi - lo);
    let mode3: Vec<f64> = mode3
        .iter()
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .collect();
    let mut notes = Vec::new();
    if mode3.iter().any(|&v| v > top) {
        let (a, b) = mode3
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        // Said so that it holds however much room the legend adds on top.
        notes.push(format!("Mode 3: {a:.2}–{b:.2} rad/s (axes fit Modes 1, 2)"));
    }
    (Some((lo, top)), notes)
}
