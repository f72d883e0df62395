//! Tests of the figures: each family rendered from a small real run in a
//! temporary folder; file existence, SVG text, axis labels and the number of
//! series drawn; bad folders give errors.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use proptest::prelude::*;

use super::axes::clip_polyline;
use super::continuity::{
    align_signs, boundary_note, continuous_psi_deg, regime_bands, regime_layout,
};
use super::power_independent_of_tether;
use crate::{render, run_study, FigureFormat, NoProgress, Rendered, RunOptions, StudyError};

/// A fresh temporary folder, removed on drop.
struct TempDir(PathBuf);

/// Naming a temporary folder.
impl TempDir {
    /// A path unique to this process and call, under the system temporary
    /// folder, emptied (the folder itself is not created).
    fn new(tag: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "spamd-plot-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&p);
        Self(p)
    }
}

/// Removes the folder and its contents.
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `study` into a fresh temporary folder; every case must succeed.
fn run(tag: &str, study: &str) -> TempDir {
    let dir = TempDir::new(tag);
    let options = RunOptions {
        out_dir: dir.0.clone(),
        resume: false,
        force: false,
        shard: None,
        threads: Some(2),
    };
    let report = run_study(
        study,
        "t.json",
        &options,
        &NoProgress,
        &AtomicBool::new(false),
    )
    .expect("study runs");
    assert_eq!(report.failed, 0);
    dir
}

/// The SVG text of a written figure.
fn svg(r: &Rendered) -> String {
    std::fs::read_to_string(&r.path).expect("figure written")
}

/// The figure named `name` among `figs`.
fn find<'a>(figs: &'a [Rendered], name: &str) -> &'a Rendered {
    figs.iter()
        .find(|f| f.path.file_name().and_then(|n| n.to_str()) == Some(name))
        .unwrap_or_else(|| panic!("{name} not among {figs:?}"))
}

/// Checks the SVG shape and that each label appears as text.
fn check(r: &Rendered, labels: &[&str], series: usize) {
    let text = svg(r);
    assert!(text.contains("<svg"), "{}: not SVG", r.path.display());
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{}: truncated",
        r.path.display()
    );
    for l in labels {
        assert!(text.contains(l), "{}: no text {l:?}", r.path.display());
    }
    assert_eq!(r.series, series, "{}: series drawn", r.path.display());
    // Readable text: every font size at least 14 px.
    for size in text.split("font-size=\"").skip(1) {
        let px: f64 = size
            .split('"')
            .next()
            .and_then(|v| v.parse().ok())
            .expect("font size");
        assert!(px >= 14.0, "{}: font size {px}", r.path.display());
    }
    let polylines = text.matches("<polyline").count();
    assert!(
        polylines >= series,
        "{}: {polylines} polylines",
        r.path.display()
    );
}

/// A hydro study: five frequencies, multipole coefficients.
const HYDRO: &str = r#"{"schema_version": 1, "name": "t-hydro", "kind": "hydro",
  "frequencies": {"range": {"from": 0.2, "to": 1.6, "count": 5}},
  "hydro": {"source": "multipole"}}"#;

/// Fig. 3 of a hydro run: one figure, six lines, in `figures/`.
#[test]
fn hydro_figure() {
    let dir = run("hydro", HYDRO);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    assert_eq!(figs.len(), 1);
    let f = find(&figs, "fig03-hydro.svg");
    check(
        f,
        &[
            "added mass (t)",
            "damping (kN s/m)",
            "wave frequency ω (rad/s)",
            "surge",
            "heave",
        ],
        6,
    );
    assert!(f.path.starts_with(dir.0.join("figures")));
    assert!(f.png_path.is_none());
    // Rendering again writes the same figures, now with a PNG beside each.
    let again = render(&dir.0, FigureFormat::SvgAndPng).expect("renders again");
    assert_eq!(
        again.iter().map(|f| f.path.clone()).collect::<Vec<_>>(),
        figs.iter().map(|f| f.path.clone()).collect::<Vec<_>>()
    );
    let png = again[0].png_path.as_ref().expect("a PNG path");
    assert_eq!(png, &dir.0.join("figures").join("fig03-hydro.png"));
    let bytes = std::fs::read(png).expect("PNG written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    // The PNG has the SVG's size (width and height in the IHDR chunk).
    let text = svg(&again[0]);
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
        u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
    );
    assert!(
        text.contains(&format!("width=\"{w}\" height=\"{h}\"")),
        "PNG {w} x {h} unlike the SVG"
    );
}

/// Two depths of one sphere: overlaid in one figure, a line style each.
#[test]
fn hydro_depths_overlay_in_one_figure() {
    let study = r#"{"schema_version": 1, "name": "t-hydro-depths", "kind": "hydro",
      "buoys": [{"name": "h60", "preset": "spamd"},
                {"name": "deep", "preset": "spamd", "water_depth_m": "inf"}],
      "frequencies": {"range": {"from": 0.2, "to": 1.6, "count": 4}},
      "hydro": {"source": "multipole"}}"#;
    let dir = run("hydro-depths", study);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    assert_eq!(figs.len(), 1, "{figs:?}");
    check(
        find(&figs, "fig03-hydro.svg"),
        &["surge, h60 (h = 60 m)", "heave, deep (deep water)"],
        12,
    );
}

/// A tether sweep at one frequency over five lengths.
const TETHER: &str = r#"{"schema_version": 1, "name": "t-tether", "kind": "tether_sweep",
  "frequencies": {"list": [0.48]},
  "tether_lengths_m": {"range": {"from": 8.0, "to": 40.0, "count": 5}},
  "hydro": {"source": "multipole"}}"#;

/// Figs. 10 and 8 of a tether sweep, 17 series each.
#[test]
fn tether_figures() {
    let dir = run("tether", TETHER);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    assert_eq!(figs.len(), 2);
    // (a) 2 modes + P15 + P16 + omega, (b) 6 components, (c) 3 + psi, (d) 2.
    let labels = [
        "tether length / radius L/r (–)",
        "natural frequency (rad/s)",
        "eigenvector component (–)",
        "velocity amplitude (m/s)",
        "RCW (–)",
        "decoupled heave (P15)",
    ];
    check(find(&figs, "fig10-tether-spamd.svg"), &labels, 17);
    // The generic buoy's heave and pendulum modes swap order as L grows:
    // the swap is ringed (one more set of marks), not drawn as a flip.
    let generic = find(&figs, "fig08-tether-generic.svg");
    check(
        generic,
        // The SVG escapes "<".
        &[&labels[..], &["mode changes character (overlap &lt; 0.5)"]].concat(),
        18,
    );
}

/// A frequency sweep at four frequencies with trajectories.
const SWEEP: &str = r#"{"schema_version": 1, "name": "t-sweep", "kind": "frequency_sweep",
  "frequencies": {"list": [0.4, 0.6, 0.9, 1.2]},
  "hydro": {"source": "multipole"}, "trajectory_samples": 16}"#;

/// Figs. 12, 16, 17, 18 and the trajectories of a frequency sweep.
#[test]
fn frequency_and_trajectory_figures() {
    let dir = run("sweep", SWEEP);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    assert_eq!(figs.len(), 4 + 4, "{figs:?}");
    let f12 = find(&figs, "fig12-modal.svg");
    // (a) 3 modes + P15 + P16 + diagonal, (b) 3, (c) 3, (d) 1, (e) 2,
    // (f) 2 RCW + q, plus the 3/k and 1/k limits where they enter the axes.
    check(
        f12,
        &["ψ (deg)", "tether length L (m)", "RCW (–)", "q (–)"],
        f12.series,
    );
    // (a) Mode 3 may be off-scale, (e) the generic buoy's L is left out,
    // rings may mark weak mode overlaps.
    assert!(
        (5 + 3 + 3 + 1 + 1 + 3..=6 + 3 + 3 + 1 + 1 + 5 + 3).contains(&f12.series),
        "{}",
        f12.series
    );
    // Regime labels above the panels.
    let text = svg(f12);
    assert!(["\nRegime I", "\nI\n", "\nII\n", "\nIII\n"]
        .iter()
        .any(|l| text.contains(l)));
    check(
        find(&figs, "fig16-power.svg"),
        &[
            "mean power (kW)",
            "P heave",
            "P cross",
            "angular velocity amplitude (rad/s)",
        ],
        // The generic buoy's surge and pitch are left out (L-free).
        4 + 1 + 2 + 1,
    );
    check(
        find(&figs, "fig17-pto.svg"),
        &["Kₚₜₒ (kN/m)", "Bₚₜₒ (kN s/m)", "generic buoy"],
        4,
    );
    check(
        find(&figs, "fig18-motion.svg"),
        &[
            "surge amplitude (m)",
            "heave amplitude (m)",
            "pitch amplitude (deg)",
            "10 deg",
        ],
        1 + 3 + 2,
    );
    // The generic buoy's L-dependent curves are left out with a note,
    // where they would be drawn; its PTO (Fig. 17) does not depend on L.
    for name in ["fig12-modal.svg", "fig16-power.svg", "fig18-motion.svg"] {
        let text = svg(find(&figs, name));
        assert!(
            text.contains(crate::figure::GENERIC_L_FREE),
            "{name}: no note"
        );
        assert!(
            text.contains("regime boundaries (hatched: between samples)"),
            "{name}"
        );
    }
    assert!(!svg(find(&figs, "fig17-pto.svg")).contains("power independent of L"));
    assert!(svg(f12).contains("signs kept continuous along ω"));
    // Every optimum of this sweep is admissible: nothing marked.
    for f in &figs {
        assert!(!svg(f).contains("inadmissible"), "{}", f.path.display());
    }
    for w in ["0.4", "0.6", "0.9", "1.2"] {
        // Two panels of centre path, its arrowhead, start marker and the
        // modes large enough to draw (the hull where it fits).
        let f = find(&figs, &format!("trajectory-w{w}.svg"));
        check(
            f,
            &[
                "surge x (m)",
                "heave z (m)",
                "Mode 1",
                "generic buoy",
                "SPAMD",
                "direction of motion (arrowhead)",
                "surge x: set by an arbitrary L",
            ],
            f.series,
        );
        assert!((2 * 4..=2 * 7).contains(&f.series), "{w}: {}", f.series);
        let text = svg(f);
        assert!(
            text.contains("hull (r = 5 m)"),
            "{w}: neither the hull nor where it is"
        );
    }
}

/// A design sweep over a 2 x 2 grid at two frequencies.
const DESIGN: &str = r#"{"schema_version": 1, "name": "t-design", "kind": "design_sweep",
  "frequencies": {"list": [0.5, 1.0]},
  "hydro": {"source": "multipole"},
  "parameters": [
    {"name": "buoy.weight_to_buoyancy", "values": {"list": [0.4, 0.6]}},
    {"name": "buoy.offset_angle_deg", "values": {"list": [0.0, 30.0]}}
  ]}"#;

/// The design summary, RCW per design and each design's figures.
#[test]
fn design_figures() {
    let dir = run("design", DESIGN);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    // Summary + the one parameter-pair map + RCW per design + 4 frequency
    // figures for each of 4 designs.
    assert_eq!(figs.len(), 3 + 4 * 4, "{figs:?}");
    check(
        find(&figs, "design-map-0-1.svg"),
        &[
            "buoy.weight_to_buoyancy",
            "buoy.offset_angle_deg",
            "band-mean RCW",
        ],
        4,
    );
    check(
        find(&figs, "design-summary.svg"),
        &[
            "buoy.weight_to_buoyancy",
            "band-mean RCW (–)",
            "buoy.offset_angle_deg = 30",
        ],
        2 + 2,
    );
    check(
        find(&figs, "design-rcw.svg"),
        &["RCW (–)", "weight_to_buoyancy = 0.4"],
        4,
    );
    assert!(figs
        .iter()
        .any(|f| f.path.ends_with("fig12-modal-v3-spamd.svg")));
    // No limit swept: no power-vs-limit figure; every optimum admissible
    // and no limit binding: nothing marked.
    assert!(!figs
        .iter()
        .any(|f| f.path.to_string_lossy().contains("design-power-vs-")));
    for f in &figs {
        let text = svg(f);
        assert!(!text.contains("inadmissible"), "{}", f.path.display());
        assert!(!text.contains("unconstrained"), "{}", f.path.display());
    }
}

/// The SVG colour of the inadmissible marks and hatch.
const RED: &str = "#BE001E";

/// A design sweep of the heave limit in 2.5 m waves with 2 m of the 3 m
/// submergence kept clear: at a 0.5 m heave limit the hull cannot both
/// stay still and follow the surface (inadmissible), at 3 m it can.
const HEAVE_LIMIT: &str = r#"{"schema_version": 1, "name": "t-heave-limit", "kind": "design_sweep",
  "frequencies": {"list": [0.5, 0.8]},
  "hydro": {"source": "multipole"},
  "wave": {"amplitude_m": 2.5},
  "limits": {"surface_margin_m": 2.0},
  "parameters": [{"name": "limits.max_heave_m", "values": {"list": [0.5, 3.0]}}]}"#;

/// Inadmissible designs are crossed in red with a legend entry naming the
/// limits, the unconstrained optimum is dashed beside constrained
/// headlines, and the limit sweep gets its power-vs-limit figure.
#[test]
fn limit_sweep_marks_inadmissible_designs() {
    let dir = run("heave-limit", HEAVE_LIMIT);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    let limit = find(&figs, "design-power-vs-max-heave-m.svg");
    // (a) 1 line + its reference + crosses, (b) 2 lines + 2 references + crosses.
    check(
        limit,
        &[
            "heave amplitude limit, limits.max_heave_m (m)",
            "band-mean power (kW)",
            "unconstrained optimum (dashed)",
            "ω = 0.5 rad/s",
            "inadmissible (violates heave, submerged)",
        ],
        3 + 5,
    );
    for name in [
        "design-summary.svg",
        "design-rcw.svg",
        "fig12-modal-v0-spamd.svg",
        "fig16-power-v0-spamd.svg",
        "fig18-motion-v0-spamd.svg",
    ] {
        let text = svg(find(&figs, name));
        assert!(text.contains("inadmissible (violates"), "{name}: no legend");
        assert!(text.contains(RED), "{name}: no red marks");
    }
    for name in [
        "design-rcw.svg",
        "fig12-modal-v0-spamd.svg",
        "fig16-power-v0-spamd.svg",
    ] {
        let text = svg(find(&figs, name));
        assert!(
            text.contains("unconstrained (violates limits)"),
            "{name}: no unconstrained comparison"
        );
    }
    // The admissible design at 3 m is not crossed in its own figures.
    let own = svg(find(&figs, "fig18-motion-v1-spamd.svg"));
    assert!(!own.contains("inadmissible"), "an admissible design marked");
}

/// A tether sweep under the same impossible limits: Fig. 10's RCW panel
/// crosses every length.
#[test]
fn tether_sweep_marks_inadmissible_lengths() {
    let study = r#"{"schema_version": 1, "name": "t-tether-limits", "kind": "tether_sweep",
      "frequencies": {"list": [0.6]},
      "tether_lengths_m": {"list": [10.0, 30.0]},
      "hydro": {"source": "multipole"},
      "wave": {"amplitude_m": 2.5},
      "limits": {"surface_margin_m": 2.0, "max_heave_m": 0.5}}"#;
    let dir = run("tether-limits", study);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    let text = svg(find(&figs, "fig10-tether-spamd.svg"));
    assert!(text.contains("inadmissible (violates"), "no legend");
    assert!(text.contains(RED), "no red marks");
}

/// A sea-state matrix with an inadmissible and capped cell (Hs 4 m under
/// a 0.6 m heave limit, rated 20 kW) and an admissible one (Hs 1 m):
/// hatched, outlined, explained under the plot.
#[test]
fn sea_state_matrix_flags_cells() {
    let study = r#"{"schema_version": 1, "name": "t-sea-limits", "kind": "sea_states",
      "compare_generic": false,
      "hydro": {"source": "multipole"},
      "limits": {"surface_margin_m": 1.5, "max_heave_m": 0.6},
      "sea_states": {"spectrum": "jonswap", "gamma": 3.3,
        "hs_m": {"list": [1.0, 4.0]}, "periods_s": {"list": [7.0]},
        "occurrence": {"unit": "probability", "table": [[0.5], [0.5]]},
        "rated_power_w": 20000}}"#;
    let dir = run("sea-limits", study);
    let figs = render(&dir.0, FigureFormat::Svg).expect("renders");
    let text = svg(find(&figs, "power-matrix-v0-spamd.svg"));
    for t in [
        "red hatch: inadmissible (violates",
        "orange outline: capped at the rated power (20 kW)",
        "mean power (kW)",
        RED,
        "#E69F00",
    ] {
        assert!(text.contains(t), "no {t:?} in the power matrix");
    }
}

/// A missing or empty folder is an input error.
#[test]
fn missing_folder_is_an_error() {
    let dir = TempDir::new("missing");
    match render(&dir.0, FigureFormat::Svg) {
        Err(e @ StudyError::Output { .. }) => {
            assert!(e.is_input());
            assert!(e.to_string().contains("no such run folder"), "{e}");
        }
        other => panic!("expected an output error, got {other:?}"),
    }
    std::fs::create_dir_all(&dir.0).expect("mkdir");
    let e = render(&dir.0, FigureFormat::Svg).expect_err("empty folder");
    assert!(e.to_string().contains("manifest.json"), "{e}");
}

/// An incomplete run is refused before any figure is written.
#[test]
fn incomplete_run_is_an_error() {
    let dir = run("incomplete", HYDRO);
    let manifest = dir.0.join("manifest.json");
    let text = std::fs::read_to_string(&manifest).expect("manifest");
    std::fs::write(&manifest, text.replace("\"complete\"", "\"interrupted\"")).expect("write");
    let e = render(&dir.0, FigureFormat::Svg).expect_err("incomplete run");
    assert!(e.is_input());
    assert!(e.to_string().contains("not complete"), "{e}");
    assert!(!Path::new(&dir.0.join("figures")).exists());
}

/// Lines are cut at the axes and at NaN gaps.
#[test]
fn clipping_keeps_lines_inside_the_axes() {
    let pts = [
        (0.0, 0.0),
        (2.0, 2.0),
        (4.0, 0.0),
        (f64::NAN, 1.0),
        (5.0, 0.5),
        (6.0, 0.5),
    ];
    let pieces = clip_polyline(&pts, (0.0, 6.0), (0.0, 1.0));
    assert_eq!(pieces.len(), 3, "{pieces:?}");
    assert_eq!(pieces[0], vec![(0.0, 0.0), (1.0, 1.0)]);
    assert_eq!(pieces[1], vec![(3.0, 1.0), (4.0, 0.0)]);
    assert_eq!(pieces[2], vec![(5.0, 0.5), (6.0, 0.5)]);
    for p in pieces.iter().flatten() {
        assert!((0.0..=6.0).contains(&p.0) && (0.0..=1.0).contains(&p.1));
    }
    assert!(clip_polyline(&[(0.0, 5.0), (1.0, 6.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
}

/// Regime runs are shaded from their first to their last sample, the gaps
/// between runs hatched, each label centred over its run and half of each
/// gap beside it, and the note states each boundary as midpoint ± half gap.
#[test]
fn regime_bands_hatch_the_gaps_between_samples() {
    let pts: Vec<(f64, String)> = [
        (0.4, "I"),
        (0.5, "I"),
        (0.6, "II"),
        (0.8, "III"),
        (1.0, "III"),
    ]
    .iter()
    .map(|(w, r)| (*w, r.to_string()))
    .collect();
    let bands = regime_bands(&pts, (0.4, 1.0));
    let shaded: Vec<(f64, f64, &str)> = bands
        .iter()
        .filter(|b| !b.hatched)
        .map(|b| (b.x0, b.x1, b.label.as_str()))
        .collect();
    assert_eq!(
        shaded,
        vec![(0.4, 0.5, "I"), (0.6, 0.6, "II"), (0.8, 1.0, "III")]
    );
    let hatched: Vec<(f64, f64)> = bands
        .iter()
        .filter(|b| b.hatched)
        .map(|b| (b.x0, b.x1))
        .collect();
    assert_eq!(hatched, vec![(0.5, 0.6), (0.6, 0.8)]);
    let spans: Vec<(f64, f64)> = bands
        .iter()
        .filter(|b| !b.hatched)
        .map(|b| b.label_span)
        .collect();
    for (got, want) in spans.iter().zip([(0.4, 0.55), (0.55, 0.7), (0.7, 1.0)]) {
        assert!((got.0 - want.0).abs() < 1e-12 && (got.1 - want.1).abs() < 1e-12);
    }
    let note = boundary_note(&regime_layout(&pts, (0.4, 1.0)), "rad/s");
    assert_eq!(
        note,
        "regime boundaries (hatched: between samples): I|II at 0.550 ± 0.050, II|III at 0.700 ± 0.100 rad/s"
    );
    // One regime: no gap, no note.
    let one = [(0.4, "I".to_string()), (0.6, "I".to_string())];
    assert_eq!(regime_bands(&one, (0.3, 0.7)).len(), 1);
    assert!(boundary_note(&regime_layout(&one, (0.3, 0.7)), "rad/s").is_empty());
}

/// The user's case: four frequencies, true boundaries at 0.50 and 0.72
/// rad/s. The hatched gaps contain them (the midpoints 0.55 and 0.75
/// alone would misplace them).
#[test]
fn analytic_coarse_sampling_brackets_the_true_boundaries() {
    let regime = |w: f64| {
        if w < 0.50 {
            "I"
        } else if w < 0.72 {
            "II"
        } else {
            "III"
        }
    };
    let pts: Vec<(f64, String)> = [0.4, 0.6, 0.9, 1.2]
        .iter()
        .map(|&w| (w, regime(w).to_string()))
        .collect();
    let layout = regime_layout(&pts, (0.4, 1.2));
    assert_eq!(layout.gaps, vec![(0.4, 0.6), (0.6, 0.9)]);
    for (b, (lo, hi)) in [0.50, 0.72].iter().zip(&layout.gaps) {
        assert!(lo < b && b <= hi, "{b} outside ({lo}, {hi})");
    }
}

proptest! {
    /// Wherever the true boundaries lie and however the band is sampled,
    /// each lies in a hatched gap, and the gaps are no wider than the
    /// spacing of the samples around them.
    #[test]
    fn prop_true_boundaries_lie_in_hatched_gaps(
        mut ws in proptest::collection::vec(0.1f64..2.0, 2..30),
        b1 in 0.1f64..2.0,
        d in 0.0f64..1.0,
    ) {
        ws.sort_by(f64::total_cmp);
        ws.dedup();
        let b2 = b1 + d;
        let regime = |w: f64| if w < b1 { "I" } else if w < b2 { "II" } else { "III" };
        let pts: Vec<(f64, String)> = ws.iter().map(|&w| (w, regime(w).to_string())).collect();
        let layout = regime_layout(&pts, (ws[0], ws[ws.len() - 1]));
        for b in [b1, b2] {
            let changes = ws.windows(2).any(|p| regime(p[0]) != regime(p[1]) && p[0] < b && b <= p[1]);
            if changes {
                prop_assert!(
                    layout.gaps.iter().any(|&(lo, hi)| lo < b && b <= hi),
                    "{b} in no gap of {:?}", layout.gaps
                );
            }
        }
        for &(lo, hi) in &layout.gaps {
            prop_assert!(ws.windows(2).any(|p| p[0] == lo && p[1] == hi), "gap ({lo}, {hi}) spans samples");
        }
    }
}

/// A unit vector in the x-z plane at `deg` from x, with a small third
/// component (a mode rotating along a sweep).
fn mode_at(deg: f64) -> [f64; 3] {
    let t = deg.to_radians();
    [t.cos(), t.sin(), 0.1]
}

/// A mode rotating 10 deg a step with its sign flipped at every third
/// point, as the model's largest-component convention does: aligned, the
/// sweep is the unflipped rotation, and no overlap is weak.
#[test]
fn analytic_signs_follow_a_rotating_mode() {
    let truth: Vec<[[f64; 3]; 3]> = (0..18)
        .map(|k| {
            [
                mode_at(10.0 * k as f64),
                mode_at(90.0 + 10.0 * k as f64),
                [0.0, 0.0, 1.0],
            ]
        })
        .collect();
    let flip = |k: usize| if k % 3 == 1 { -1.0 } else { 1.0 };
    let recorded: Vec<[[f64; 3]; 3]> = truth
        .iter()
        .enumerate()
        .map(|(k, modes)| {
            [
                modes[0].map(|x| flip(k) * x),
                modes[1],
                modes[2].map(|x| flip(k + 1) * x),
            ]
        })
        .collect();
    let aligned = align_signs(&recorded);
    // Mode 3 starts flipped (flip(1) = -1): aligned to its first point.
    for (k, (got, want)) in aligned.shapes.iter().zip(&truth).enumerate() {
        assert_eq!(got[0], want[0], "mode 1 at {k}");
        assert_eq!(got[1], want[1], "mode 2 at {k}");
        assert_eq!(got[2], [0.0, 0.0, -1.0], "mode 3 at {k}");
        assert_eq!(aligned.signs[k][0], flip(k));
    }
    assert!(aligned.weak.is_empty(), "{:?}", aligned.weak);
}

/// A mode that turns 80 deg in one step is marked weak there, not
/// silently flipped.
#[test]
fn analytic_a_mode_that_turns_is_marked() {
    let shapes: Vec<[[f64; 3]; 3]> = [0.0, 5.0, 85.0, 90.0]
        .iter()
        .map(|&d| [mode_at(d), mode_at(d + 90.0), [0.0, 0.0, 1.0]])
        .collect();
    let aligned = align_signs(&shapes);
    assert_eq!(aligned.weak, vec![(2, 0), (2, 1)]);
}

/// psi = arg(X₂/X₁) rising from 100 to 400 deg, recorded wrapped into
/// (-180, 180] and shifted 180 deg wherever Mode 1's sign flipped: made
/// continuous, it is the ramp again.
#[test]
fn analytic_psi_unwraps_and_follows_flips() {
    let truth: Vec<f64> = (0..16).map(|k| 100.0 + 20.0 * k as f64).collect();
    let flipped = |k: usize| k % 4 == 2;
    let wrap = |d: f64| d - 360.0 * ((d - 1e-9) / 360.0).round();
    let recorded: Vec<f64> = truth
        .iter()
        .enumerate()
        .map(|(k, &p)| wrap(if flipped(k) { p + 180.0 } else { p }))
        .collect();
    let signs: Vec<[f64; 3]> = (0..truth.len())
        .map(|k| [if flipped(k) { -1.0 } else { 1.0 }, 1.0, 1.0])
        .collect();
    let psi = continuous_psi_deg(&recorded, &signs);
    for (got, want) in psi.iter().zip(&truth) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
}

proptest! {
    /// Any smooth sweep of modes (steps under 40 deg) with any recorded
    /// signs: aligned, each mode is ± its record and keeps a positive dot
    /// product with its previous point; psi made continuous steps by at
    /// most 180 deg and differs from the record by a multiple of 180.
    #[test]
    fn prop_aligned_modes_keep_positive_overlap(
        start in -180.0f64..180.0,
        steps in proptest::collection::vec(-40.0f64..40.0, 1..40),
        flips in proptest::collection::vec(any::<(bool, bool)>(), 40),
        psi in proptest::collection::vec(-180.0f64..180.0, 40),
    ) {
        let mut deg = start;
        let mut recorded = Vec::new();
        for (k, step) in steps.iter().enumerate() {
            deg += step;
            let s = |f: bool| if f { -1.0 } else { 1.0 };
            recorded.push([
                mode_at(deg).map(|x| s(flips[k].0) * x),
                mode_at(deg + 90.0).map(|x| s(flips[k].1) * x),
                [0.0, 0.0, 1.0],
            ]);
        }
        let aligned = align_signs(&recorded);
        for (k, modes) in recorded.iter().enumerate() {
            for (m, mode) in modes.iter().enumerate() {
                let sign = aligned.signs[k][m];
                prop_assert!(sign == 1.0 || sign == -1.0);
                prop_assert_eq!(aligned.shapes[k][m], mode.map(|x| sign * x));
                if k > 0 {
                    let (now, before) = (aligned.shapes[k][m], aligned.shapes[k - 1][m]);
                    let dot: f64 = now.iter().zip(&before).map(|(a, b)| a * b).sum();
                    prop_assert!(dot >= 0.0, "mode {m} at {k}: dot {dot}");
                }
            }
        }
        let psi = &psi[..recorded.len()];
        let out = continuous_psi_deg(psi, &aligned.signs);
        for k in 0..out.len() {
            let turns = (out[k] - psi[k]) / 180.0;
            prop_assert!((turns - turns.round()).abs() < 1e-9);
            if k > 0 {
                prop_assert!((out[k] - out[k - 1]).abs() <= 180.0 + 1e-9);
            }
        }
    }
}

/// The generic buoy (uniform mass, tether through the centre) is detected
/// as having a power independent of L from its data; the SPAMD (offset
/// mass off the vertical) and a uniform buoy with a tilted tether are not.
#[test]
fn generic_buoy_power_is_independent_of_tether() {
    use spamd_model::{Buoy, BuoySpec, Environment};
    let env = Environment::default();
    let spamd = BuoySpec::paper_spamd();
    let generic = Buoy::new(spamd.generic(), env).expect("generic buoy");
    let own = Buoy::new(spamd, env).expect("SPAMD");
    assert!(power_independent_of_tether(&generic));
    assert!(!power_independent_of_tether(&own));
    let tilted = Buoy {
        alpha_rad: 0.2,
        ..generic
    };
    assert!(!power_independent_of_tether(&tilted));
}
