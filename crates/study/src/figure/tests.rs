//! Tests of the figures: each family rendered from a small real run in a
//! temporary folder; file existence, SVG text, axis labels and the number of
//! series drawn; bad folders give errors.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::axes::{clip_polyline, regime_bands};
use crate::{render, run_study, NoProgress, Rendered, RunOptions, StudyError};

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
    let figs = render(&dir.0).expect("renders");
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
    // Rendering again writes the same figures.
    let again = render(&dir.0).expect("renders again");
    assert_eq!(
        again.iter().map(|f| f.path.clone()).collect::<Vec<_>>(),
        figs.iter().map(|f| f.path.clone()).collect::<Vec<_>>()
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
    let figs = render(&dir.0).expect("renders");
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
    check(find(&figs, "fig08-tether-generic.svg"), &labels, 17);
}

/// A frequency sweep at four frequencies with trajectories.
const SWEEP: &str = r#"{"schema_version": 1, "name": "t-sweep", "kind": "frequency_sweep",
  "frequencies": {"list": [0.4, 0.6, 0.9, 1.2]},
  "hydro": {"source": "multipole"}, "trajectory_samples": 16}"#;

/// Figs. 12, 16, 17, 18 and the trajectories of a frequency sweep.
#[test]
fn frequency_and_trajectory_figures() {
    let dir = run("sweep", SWEEP);
    let figs = render(&dir.0).expect("renders");
    assert_eq!(figs.len(), 4 + 4, "{figs:?}");
    let f12 = find(&figs, "fig12-modal.svg");
    // (a) 3 modes + P15 + P16 + diagonal, (b) 3, (c) 3, (d) 1, (e) 2,
    // (f) 2 RCW + q, plus the 3/k and 1/k limits where they enter the axes.
    check(
        f12,
        &["ψ (deg)", "tether length L (m)", "RCW (–)", "q (–)"],
        f12.series,
    );
    assert!((6 + 3 + 3 + 1 + 2 + 3..=6 + 3 + 3 + 1 + 2 + 5).contains(&f12.series));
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
        4 + 2 + 2 + 2,
    );
    check(
        find(&figs, "fig17-pto.svg"),
        &["K_pto (kN/m)", "B_pto (kN s/m)", "generic buoy"],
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
        2 + 3 + 3,
    );
    // Every optimum of this sweep is admissible: nothing marked.
    for f in &figs {
        assert!(!svg(f).contains("inadmissible"), "{}", f.path.display());
    }
    for w in ["0.4", "0.6", "0.9", "1.2"] {
        // Two panels of centre path + 3 modes + start marker.
        check(
            find(&figs, &format!("trajectory-w{w}.svg")),
            &[
                "surge x (m)",
                "heave z (m)",
                "Mode 1",
                "generic buoy",
                "SPAMD",
            ],
            10,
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
    let figs = render(&dir.0).expect("renders");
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
    let figs = render(&dir.0).expect("renders");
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
    let figs = render(&dir.0).expect("renders");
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
    let figs = render(&dir.0).expect("renders");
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
    match render(&dir.0) {
        Err(e @ StudyError::Output { .. }) => {
            assert!(e.is_input());
            assert!(e.to_string().contains("no such run folder"), "{e}");
        }
        other => panic!("expected an output error, got {other:?}"),
    }
    std::fs::create_dir_all(&dir.0).expect("mkdir");
    let e = render(&dir.0).expect_err("empty folder");
    assert!(e.to_string().contains("manifest.json"), "{e}");
}

/// An incomplete run is refused before any figure is written.
#[test]
fn incomplete_run_is_an_error() {
    let dir = run("incomplete", HYDRO);
    let manifest = dir.0.join("manifest.json");
    let text = std::fs::read_to_string(&manifest).expect("manifest");
    std::fs::write(&manifest, text.replace("\"complete\"", "\"interrupted\"")).expect("write");
    let e = render(&dir.0).expect_err("incomplete run");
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

/// Regime bands change halfway between frequencies.
#[test]
fn regime_bands_split_halfway() {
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
    let got: Vec<(f64, f64, &str)> = bands
        .iter()
        .map(|b| (b.x0, b.x1, b.label.as_str()))
        .collect();
    assert_eq!(got.len(), 3);
    assert_eq!(got[0], (0.4, 0.55, "I"));
    assert!((got[1].0 - 0.55).abs() < 1e-12 && (got[1].1 - 0.7).abs() < 1e-12);
    assert_eq!(got[2], (0.7, 1.0, "III"));
}
