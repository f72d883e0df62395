//! Shared figure machinery: a figure is a grid of [`Panel`]s, each a list of
//! [`Series`] in data coordinates with optional regime [`Band`]s, [`Marks`]
//! on special points and a secondary y axis, or a [`Heatmap`] (a labelled
//! cell grid with a colour bar). [`save`] lays the grid out on one SVG and
//! returns the number of series drawn.
//!
//! Layout rules, so that no text overlaps: every panel reserves a strip above
//! its plotting area for its title (left) and the regime labels (over their
//! bands); legends are drawn inside the plotting area in the corner that
//! covers the fewest data points. Lines are clipped to the axes in data
//! space, so reference lines that leave the range (such as the 3/k limit)
//! never draw outside the frame.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::StudyError;

/// The files each figure is written as.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum FigureFormat {
    /// SVG only (scalable, small; the default).
    #[default]
    Svg,
    /// SVG and a PNG of the same drawing beside it (for viewers, slides
    /// and documents that take no SVG).
    SvgAndPng,
}

impl FigureFormat {
    /// True if a PNG is written beside each SVG.
    pub fn png(self) -> bool {
        self == Self::SvgAndPng
    }
}

/// Registers the embedded font with plotters once.
pub(crate) fn ensure_font() -> Result<(), StudyError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(
                FONT,
                plotters::style::FontStyle::Normal,
                dejavu::sans::regular(),
            )
            .map_err(|_| "the embedded DejaVu Sans font did not load".to_string())
        })
        .clone()
        .map_err(StudyError::Plot)
}

/// Font family used for all text (registered with the embedded DejaVu Sans).
pub const FONT: &str = "sans-serif";
// Sizes are plotters' nominal sizes: its SVG backend writes
// `font-size = nominal / 1.24`, so 18 gives 14.5 px on the page.
/// Tick label size (nominal; 14.5 px in the SVG).
pub const TICK_PX: u32 = 18;
/// Axis description size (nominal; 16.9 px).
pub const AXIS_PX: u32 = 21;
/// Panel title size (nominal; 18.5 px).
pub const TITLE_PX: u32 = 23;
/// Figure title size (nominal; 21 px).
pub const FIGURE_TITLE_PX: u32 = 26;
/// Legend and regime label size (nominal; 14.5 px).
pub const LEGEND_PX: u32 = 18;

/// Palette: blue, vermilion, bluish green, reddish purple, orange, sky blue,
/// yellow-brown, black (Okabe-Ito, colour-blind safe), then greys.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(150, 120, 20),
    RGBColor(0, 0, 0),
    RGBColor(120, 120, 120),
    RGBColor(90, 60, 160),
];

/// Colour of the SPAMD in comparisons.
pub const SPAMD: RGBColor = PALETTE[0];
/// Colour of the generic buoy in comparisons.
pub const GENERIC: RGBColor = PALETTE[1];
/// Colour of reference lines (limits, decoupled estimates).
pub const REFERENCE: RGBColor = RGBColor(70, 70, 70);

/// Colour of the marks of inadmissible designs (a dark red, apart from
/// the palette's vermilion) and of the hatch over inadmissible cells.
pub const INADMISSIBLE: RGBColor = RGBColor(190, 0, 30);

/// Outline of heatmap cells whose mean power is capped at the rated power.
pub const CAPPED: RGBColor = RGBColor(230, 159, 0);

/// Fill of heatmap cells without a value.
pub const NO_VALUE: RGBColor = RGBColor(222, 222, 222);

/// Stops of the sequential colour scale of heatmaps (ColorBrewer Blues:
/// near-white to deep blue, monotone in lightness, colour-blind safe).
const SEQUENTIAL: [(u8, u8, u8); 9] = [
    (247, 251, 255),
    (222, 235, 247),
    (198, 219, 239),
    (158, 202, 225),
    (107, 174, 214),
    (66, 146, 198),
    (33, 113, 181),
    (8, 81, 156),
    (8, 48, 107),
];

/// The heatmap colour of `t` in 0..=1 (clamped): near-white to deep blue.
pub fn sequential(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (SEQUENTIAL.len() - 1) as f64;
    let k = (x.floor() as usize).min(SEQUENTIAL.len() - 2);
    let f = x - k as f64;
    let (a, b) = (SEQUENTIAL[k], SEQUENTIAL[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Text colour readable on [`sequential`]`(t)`.
fn ink_on(t: f64) -> RGBColor {
    if t > 0.58 {
        WHITE
    } else {
        BLACK
    }
}

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// Solid line.
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dashes.
    Dotted,
}

/// One line (optionally with point markers) in data coordinates. A
/// non-finite coordinate breaks the line.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Points in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Stroke pattern.
    pub stroke: Stroke,
    /// Line width, px.
    pub width: u32,
    /// Circles at the points.
    pub markers: bool,
    /// Drawn against the secondary y axis.
    pub secondary: bool,
    /// Takes part in the automatic axis range (reference lines may not).
    pub fit: bool,
}

/// Builders of series.
impl Series {
    /// A solid 2 px line without markers, fitted into the axes.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            stroke: Stroke::Solid,
            width: 2,
            markers: false,
            secondary: false,
            fit: true,
        }
    }

    /// This series with markers at its points.
    pub fn with_markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// This series with another stroke.
    pub fn stroked(mut self, stroke: Stroke) -> Self {
        self.stroke = stroke;
        self
    }

    /// This series on the secondary axis.
    pub fn on_secondary(mut self) -> Self {
        self.secondary = true;
        self
    }

    /// This series left out of the automatic range (clipped if outside).
    pub fn unfitted(mut self) -> Self {
        self.fit = false;
        self
    }

    /// This series with another width.
    pub fn widened(mut self, width: u32) -> Self {
        self.width = width;
        self
    }

    /// The points with finite coordinates.
    fn finite_points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// A shaded x interval (an operating regime) with a label above the axes,
/// or a hatched one (the gap between the samples of two regimes, where
/// the boundary lies somewhere).
#[derive(Debug, Clone)]
pub struct Band {
    /// Left edge, data units.
    pub x0: f64,
    /// Right edge, data units.
    pub x1: f64,
    /// Label, e.g. "I" (empty: none).
    pub label: String,
    /// The x interval the label is centred over and must fit in (a regime
    /// sampled once has no shaded width, but half of each gap beside it).
    pub label_span: (f64, f64),
    /// Hatched in grey instead of shaded in the regime's colour.
    pub hatched: bool,
}

/// Shape of a point marker, [`Marks`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    /// Filled circle.
    Circle,
    /// Hollow circle (rings a point that already has a marker).
    Ring,
    /// Filled triangle.
    Triangle,
    /// Diagonal cross.
    Cross,
}

/// Special points of a panel (slack cases, optima, limits) marked with a
/// shape over the series, against the primary axes, listed in the legend
/// by their marker. They take part in the automatic axis range.
#[derive(Debug, Clone)]
pub struct Marks {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Points in data coordinates (non-finite ones are skipped).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Marker shape.
    pub shape: MarkerShape,
    /// Marker half-size, px.
    pub size: u32,
}

/// Builders of marks.
impl Marks {
    /// Points marked with `shape` in `color` at the default size (6 px).
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        shape: MarkerShape,
        color: RGBColor,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            shape,
            size: 6,
        }
    }

    /// These marks with another half-size, px.
    pub fn sized(mut self, size: u32) -> Self {
        self.size = size;
        self
    }

    /// The points with finite coordinates.
    fn finite_points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// A grid of values drawn as coloured cells, each labelled with its value,
/// with a colour bar beside the axes (a power matrix over (Hs, T)). Column
/// `j` of row `i` is drawn at x = `x_ticks[j]`, y = `y_ticks[i]` (row 0 at
/// the bottom); the panel's `x_label` and `y_label` describe the axes.
#[derive(Debug, Clone, Default)]
pub struct Heatmap {
    /// Labels of the columns, left to right.
    pub x_ticks: Vec<String>,
    /// Labels of the rows, bottom to top.
    pub y_ticks: Vec<String>,
    /// Rows of cells; `None` (or non-finite) cells are drawn grey, unlabelled.
    pub values: Vec<Vec<Option<f64>>>,
    /// Colour scale (default: from min(0, least value) to the largest value);
    /// give the same range to panels that are compared.
    pub range: Option<(f64, f64)>,
    /// Decimals of the cell labels.
    pub decimals: usize,
    /// Colour bar description, e.g. "mean power (kW)".
    pub bar_label: String,
    /// Rows of cell flags, as `values` (missing: no flag): capped cells
    /// get an orange outline, inadmissible ones a red hatch.
    pub flags: Vec<Vec<CellFlags>>,
    /// Text under the plot (explaining the flags); lines split at '\n'.
    pub note: String,
}

/// What a heatmap cell is flagged with over its colour.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CellFlags {
    /// The cell's mean power is capped at the rated power (orange outline).
    pub capped: bool,
    /// The cell's design violates a limit (red diagonal hatch).
    pub inadmissible: bool,
}

/// Height of one line of a heatmap's note, px.
const NOTE_LINE_H: u32 = 22;

/// The extra panel height a heatmap note of `note` takes, px.
pub fn note_px(note: &str) -> u32 {
    if note.is_empty() {
        0
    } else {
        NOTE_LINE_H * note.lines().count() as u32 + 6
    }
}

/// The grid and colour scale of a heatmap.
impl Heatmap {
    /// The finite cell values.
    fn finite(&self) -> impl Iterator<Item = f64> + '_ {
        self.values
            .iter()
            .flatten()
            .filter_map(|c| c.filter(|v| v.is_finite()))
    }

    /// The colour scale: `range`, or min(0, least)..largest, never empty.
    pub fn scale(&self) -> (f64, f64) {
        let (lo, hi) = self.range.unwrap_or_else(|| {
            let (lo, hi) = self
                .finite()
                .fold((0.0f64, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
            (lo, if hi.is_finite() { hi } else { 1.0 })
        });
        if hi > lo {
            (lo, hi)
        } else {
            pad(lo, hi, 0.05)
        }
    }

    /// Columns of the grid (the longest row or the tick count).
    fn cols(&self) -> usize {
        self.values
            .iter()
            .map(Vec::len)
            .max()
            .unwrap_or(0)
            .max(self.x_ticks.len())
            .max(1)
    }

    /// Rows of the grid.
    fn rows(&self) -> usize {
        self.values.len().max(self.y_ticks.len()).max(1)
    }
}

/// One chart of a figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the plot, e.g. "(a) Natural frequencies".
    pub title: String,
    /// x axis quantity and unit.
    pub x_label: String,
    /// y axis quantity and unit.
    pub y_label: String,
    /// Secondary y axis quantity and unit (drawn when a series uses it).
    pub y2_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Shaded regimes.
    pub bands: Vec<Band>,
    /// Fixed x range (default: the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (default: the fitted data, padded).
    pub y_range: Option<(f64, f64)>,
    /// Include y = 0 in the automatic y range.
    pub y_from_zero: bool,
    /// Same data scale on both axes (trajectories).
    pub equal_aspect: bool,
    /// Special points marked over the series.
    pub marks: Vec<Marks>,
    /// Draw this heatmap instead (series, bands and marks are then not drawn).
    pub heatmap: Option<Heatmap>,
    /// Lines of text listed under the legend entries (what is off-scale,
    /// left out or marked), placed with the legend clear of the data.
    pub notes: Vec<String>,
    /// Draw the legend right of the axes instead of in a free corner
    /// inside (for panels whose lines leave no corner free).
    pub legend_outside: bool,
}

/// A grid of panels in one SVG.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Lines under the title that apply to every panel, split at '\n'
    /// (empty: none).
    pub note: String,
    /// Panels, row-major.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub cols: usize,
    /// Size of one panel, px.
    pub panel_px: (u32, u32),
}

/// Band colours by regime label.
fn band_color(label: &str) -> RGBAColor {
    match label {
        "I" => RGBColor(0, 158, 115).mix(0.13),
        "II" => RGBColor(230, 159, 0).mix(0.16),
        "III" => RGBColor(86, 110, 233).mix(0.13),
        _ => RGBColor(128, 128, 128).mix(0.12),
    }
}

/// A plotters failure as a study error.
fn plot_err(e: impl std::fmt::Display) -> StudyError {
    StudyError::Plot(e.to_string())
}

/// Black text of nominal size `px` in the figure font.
fn text(px: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, px).into_font()).color(&BLACK)
}

// Panel layout, px.
/// Strip above the axes for the panel title and regime labels, px.
const MARGIN_TOP: u32 = 62;
/// Margin right of the axes, px.
const MARGIN_RIGHT: u32 = 24;
/// Margin left of the y labels, px.
const MARGIN_LEFT: u32 = 8;
/// Margin under the x labels, px.
const MARGIN_BOTTOM: u32 = 8;
/// Height of the x tick labels and description, px.
const X_LABEL_AREA: u32 = 66;
/// Width of the y tick labels and description, px.
const Y_LABEL_AREA: u32 = 100;
/// Width of the secondary y axis, px.
const Y2_LABEL_AREA: u32 = 80;

/// Renders `fig` to the SVG file `path` and, when `format` asks for it, to
/// a PNG beside it (same name, `.png`); returns the number of series drawn
/// (a series counts once however many clipped pieces it has, a set of
/// [`Marks`] once if any of its points shows, a [`Heatmap`] by its cells
/// with a value).
pub fn save(fig: &Figure, path: &Path, format: FigureFormat) -> Result<usize, StudyError> {
    ensure_font()?;
    let size = figure_px(fig);
    let mut svg = String::new();
    let drawn = draw_figure(
        SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        fig,
    )?;
    crate::engine::output::write_atomic(path, svg.as_bytes())?;
    if format.png() {
        // The same drawing code on a pixel buffer: the PNG shows exactly
        // what the SVG does, without an SVG renderer on the machine.
        let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
        draw_figure(
            BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(),
            fig,
        )?;
        let png = encode_png(&rgb, size)?;
        crate::engine::output::write_atomic(&path.with_extension("png"), &png)?;
    }
    Ok(drawn)
}

/// Height of one line of the figure title, px.
const FIGURE_TITLE_H: u32 = 44;
/// Height of one line of the figure note under the title, px.
const FIGURE_NOTE_H: u32 = 24;

/// `line` broken at spaces into lines no wider than `max_w` px in the
/// figure font at nominal size `px` (a word wider than that stays whole).
fn wrap(line: &str, px: u32, max_w: u32) -> Vec<String> {
    let font = (FONT, px).into_font();
    let fits = |t: &str| font.box_size(t).map_or(true, |(w, _)| w <= max_w);
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in line.split(' ') {
        let candidate = if current.is_empty() {
            word.to_string()
        } else {
            format!("{current} {word}")
        };
        if fits(&candidate) || current.is_empty() {
            current = candidate;
        } else {
            lines.push(std::mem::replace(&mut current, word.to_string()));
        }
    }
    lines.push(current);
    lines
}

/// The title and note lines of `fig`, each wrapped to the figure's width
/// (a long title or note on a narrow figure would run off its edges).
fn title_lines(fig: &Figure) -> (Vec<String>, Vec<String>) {
    let max_w = (fig.panel_px.0 * fig.cols.max(1) as u32).saturating_sub(24);
    let title = wrap(&fig.title, FIGURE_TITLE_PX, max_w);
    let note = fig
        .note
        .lines()
        .flat_map(|l| wrap(l, LEGEND_PX, max_w))
        .collect();
    (title, note)
}

/// Height of the strip above the panels: the title's and the note's lines, px.
fn title_strip_px(fig: &Figure) -> u32 {
    let (title, note) = title_lines(fig);
    FIGURE_TITLE_H * title.len() as u32 - 12 * (title.len() as u32 - 1)
        + FIGURE_NOTE_H * note.len() as u32
}

/// The size of the whole figure, px.
fn figure_px(fig: &Figure) -> (u32, u32) {
    let cols = fig.cols.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    (
        fig.panel_px.0 * cols as u32,
        fig.panel_px.1 * rows as u32 + title_strip_px(fig),
    )
}

/// Draws `fig` on `root` (of [`figure_px`] size); returns the series drawn.
fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<usize, StudyError> {
    let cols = fig.cols.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let size = root.dim_in_pixel();
    let mut drawn = 0;
    root.fill(&WHITE).map_err(plot_err)?;
    let (top, body) = root.split_vertically(title_strip_px(fig));
    let (title, note) = title_lines(fig);
    // Title lines 32 px apart, the first centred in the first 44 px.
    let title_line_h = FIGURE_TITLE_H as i32 - 12;
    for (k, line) in title.iter().enumerate() {
        top.draw(&Text::new(
            line.clone(),
            (
                size.0 as i32 / 2,
                FIGURE_TITLE_H as i32 / 2 + title_line_h * k as i32,
            ),
            text(FIGURE_TITLE_PX).pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(plot_err)?;
    }
    let note_top = FIGURE_TITLE_H as i32 + title_line_h * (title.len() as i32 - 1);
    for (k, line) in note.iter().enumerate() {
        top.draw(&Text::new(
            line.clone(),
            (
                size.0 as i32 / 2,
                note_top + (FIGURE_NOTE_H as i32) * k as i32 + FIGURE_NOTE_H as i32 / 2 - 4,
            ),
            text(LEGEND_PX).pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(plot_err)?;
    }
    let areas = body.split_evenly((rows, cols));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        drawn += match &panel.heatmap {
            Some(heatmap) => draw_heatmap(&root, area, panel, heatmap)?,
            None => draw_panel(&root, area, panel)?,
        };
    }
    root.present().map_err(plot_err)?;
    Ok(drawn)
}

/// An 8-bit RGB buffer of `size` as PNG bytes.
fn encode_png(rgb: &[u8], size: (u32, u32)) -> Result<Vec<u8>, StudyError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(plot_err)?;
    writer.write_image_data(rgb).map_err(plot_err)?;
    writer.finish().map_err(plot_err)?;
    Ok(out)
}

/// A padded range around `lo..hi`; a degenerate range gets a unit width.
fn pad(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - frac * span, hi + frac * span)
}

/// The extent of the series' finite points on x (or y).
fn extent<'a>(series: impl Iterator<Item = &'a Series>, axis_y: bool) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in series {
        for (x, y) in s.finite_points() {
            let v = if axis_y { y } else { x };
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The extent of the marks' points on x (or y).
fn marks_extent(marks: &[Marks], axis_y: bool) -> Option<(f64, f64)> {
    let (lo, hi) = marks
        .iter()
        .flat_map(Marks::finite_points)
        .map(|(x, y)| if axis_y { y } else { x })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

/// The union of two optional extents.
fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, b) => a.or(b),
    }
}

/// The automatic (padded) range of the primary or secondary y axis.
fn y_range_of(panel: &Panel, secondary: bool) -> (f64, f64) {
    let fitted = panel
        .series
        .iter()
        .filter(|s| s.secondary == secondary && s.fit);
    let all = panel.series.iter().filter(|s| s.secondary == secondary);
    let marks = if secondary {
        None
    } else {
        marks_extent(&panel.marks, true)
    };
    let (mut lo, mut hi) = union(extent(fitted, true), marks)
        .or_else(|| extent(all, true))
        .unwrap_or((0.0, 1.0));
    if panel.y_from_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let (a, b) = pad(lo, hi, 0.06);
    // Do not pad below zero a quantity that starts at zero.
    if panel.y_from_zero && lo >= 0.0 {
        (0.0, b)
    } else {
        (a, b)
    }
}

/// Decimals for ticks over a span.
fn decimals(lo: f64, hi: f64) -> usize {
    let step = (hi - lo).abs() / 6.0;
    if !(step.is_finite()) || step <= 0.0 {
        return 2;
    }
    let d = -step.log10().floor();
    d.clamp(0.0, 8.0) as usize
}

/// A tick label with `d` decimals (never "-0").
fn tick(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    // "-0.00" reads as a glitch.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Clips the segment p-q to the box (Liang-Barsky).
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

/// The visible pieces of a polyline inside the box; non-finite points break it.
pub fn clip_polyline(
    points: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let inside = |p: &(f64, f64)| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1;
    if points.len() == 1 && finite(&points[0]) && inside(&points[0]) {
        return vec![points.to_vec()];
    }
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        if !(finite(&p) && finite(&q)) {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            continue;
        }
        match clip_segment(p, q, xr, yr) {
            Some((a, b)) => {
                if current.last() != Some(&a) {
                    if !current.is_empty() {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.push(a);
                }
                current.push(b);
            }
            None => {
                if !current.is_empty() {
                    pieces.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// The chart of a line panel.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws one series' clipped pieces and markers on `chart`; true if anything showed.
fn draw_series_on<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    s: &Series,
    xr: (f64, f64),
    yr: (f64, f64),
) -> Result<bool, StudyError> {
    let style = ShapeStyle::from(&s.color).stroke_width(s.width);
    let pieces = clip_polyline(&s.points, xr, yr);
    let mut any = false;
    for piece in pieces {
        any = true;
        if piece.len() < 2 {
            continue;
        }
        match s.stroke {
            Stroke::Solid => {
                chart
                    .draw_series(LineSeries::new(piece, style))
                    .map_err(plot_err)?;
            }
            Stroke::Dashed => {
                chart
                    .draw_series(DashedLineSeries::new(piece, 10, 6, style))
                    .map_err(plot_err)?;
            }
            Stroke::Dotted => {
                chart
                    .draw_series(DashedLineSeries::new(piece, 3, 4, style))
                    .map_err(plot_err)?;
            }
        }
    }
    if s.markers {
        let visible: Vec<(f64, f64)> = s
            .finite_points()
            .filter(|p| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1)
            .collect();
        any |= !visible.is_empty();
        if s.secondary {
            chart
                .draw_series(
                    visible
                        .into_iter()
                        .map(|p| TriangleMarker::new(p, 4, s.color.filled())),
                )
                .map_err(plot_err)?;
        } else {
            chart
                .draw_series(
                    visible
                        .into_iter()
                        .map(|p| Circle::new(p, 3, s.color.filled())),
                )
                .map_err(plot_err)?;
        }
    }
    Ok(any)
}

/// Expands the shorter data span so that one data unit is as many pixels
/// on x as on y.
fn equalise(xr: (f64, f64), yr: (f64, f64), plot_w: f64, plot_h: f64) -> ((f64, f64), (f64, f64)) {
    let (sx, sy) = ((xr.1 - xr.0) / plot_w, (yr.1 - yr.0) / plot_h);
    if sx > sy {
        let c = 0.5 * (yr.0 + yr.1);
        let h = 0.5 * sx * plot_h;
        (xr, (c - h, c + h))
    } else {
        let c = 0.5 * (xr.0 + xr.1);
        let h = 0.5 * sy * plot_w;
        ((c - h, c + h), yr)
    }
}

/// Maps a secondary-axis value into primary y coordinates.
fn to_primary(y: f64, yr: (f64, f64), y2r: (f64, f64)) -> f64 {
    yr.0 + (y - y2r.0) / (y2r.1 - y2r.0) * (yr.1 - yr.0)
}

/// The series as drawn against the primary axes (secondary ones mapped).
fn primary_points(s: &Series, yr: (f64, f64), y2r: (f64, f64)) -> Vec<(f64, f64)> {
    if s.secondary {
        s.points
            .iter()
            .map(|&(x, y)| (x, to_primary(y, yr, y2r)))
            .collect()
    } else {
        s.points.clone()
    }
}

/// Round tick positions in `lo..=hi` (about six).
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 6.0;
    if !(raw.is_finite() && raw > 0.0) {
        return vec![lo];
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|st| *st >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// One line of a legend: a line sample and/or a marker, then the label.
struct Entry<'a> {
    /// Legend text.
    label: &'a str,
    /// Colour of the sample and marker.
    color: RGBColor,
    /// Line sample: stroke and width.
    line: Option<(Stroke, u32)>,
    /// Marker at the middle of the sample: shape and half-size.
    marker: Option<(MarkerShape, u32)>,
}

impl<'a> Entry<'a> {
    /// The legend line of a series.
    fn of_series(s: &'a Series) -> Self {
        let marker = match (s.markers, s.secondary) {
            (false, _) => None,
            (true, true) => Some((MarkerShape::Triangle, 4)),
            (true, false) => Some((MarkerShape::Circle, 3)),
        };
        Self {
            label: &s.label,
            color: s.color,
            line: Some((s.stroke, s.width)),
            marker,
        }
    }

    /// The legend line of a set of marks.
    fn of_marks(m: &'a Marks) -> Self {
        Self {
            label: &m.label,
            color: m.color,
            line: None,
            marker: Some((m.shape, m.size)),
        }
    }
}

/// The labelled series and marks that show inside the ranges, in order.
fn legend_entries(
    panel: &Panel,
    xr: (f64, f64),
    yr: (f64, f64),
    y2r: (f64, f64),
) -> Vec<Entry<'_>> {
    let series = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .filter(move |s| !clip_polyline(&primary_points(s, yr, y2r), xr, yr).is_empty())
        .map(Entry::of_series);
    let marks = panel
        .marks
        .iter()
        .filter(|m| !m.label.is_empty())
        .filter(move |m| m.finite_points().any(|p| inside(p, xr, yr)))
        .map(Entry::of_marks);
    let notes = panel.notes.iter().map(|n| Entry {
        label: n,
        color: BLACK,
        line: None,
        marker: None,
    });
    series.chain(marks).chain(notes).collect()
}

/// True if `p` lies in the box.
fn inside(p: (f64, f64), xr: (f64, f64), yr: (f64, f64)) -> bool {
    p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1
}

/// Pixels covered by the marks inside the box (centres and box corners),
/// for legend placement.
fn mark_pixels(
    marks: &[Marks],
    xr: (f64, f64),
    yr: (f64, f64),
    map: impl Fn((f64, f64)) -> (i32, i32),
    out: &mut Vec<(i32, i32)>,
) {
    for m in marks {
        let r = m.size as i32;
        for p in m.finite_points().filter(|&p| inside(p, xr, yr)) {
            let (x, y) = map(p);
            out.extend([
                (x, y),
                (x - r, y - r),
                (x + r, y - r),
                (x - r, y + r),
                (x + r, y + r),
            ]);
        }
    }
}

/// Draws one marker centred on the pixel `(x, y)` of `root`.
fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shape: MarkerShape,
    (x, y): (i32, i32),
    size: u32,
    color: RGBColor,
) -> Result<(), StudyError> {
    let r = size as i32;
    let fill = color.filled();
    match shape {
        MarkerShape::Circle => root.draw(&Circle::new((x, y), size, fill)),
        MarkerShape::Ring => root.draw(&Circle::new(
            (x, y),
            size,
            ShapeStyle::from(&color).stroke_width(2),
        )),
        MarkerShape::Triangle => root.draw(&TriangleMarker::new((x, y), size, fill)),
        MarkerShape::Cross => {
            let st = ShapeStyle::from(&color).stroke_width(2);
            root.draw(&PathElement::new(vec![(x - r, y - r), (x + r, y + r)], st))
                .map_err(plot_err)?;
            root.draw(&PathElement::new(vec![(x - r, y + r), (x + r, y - r)], st))
        }
    }
    .map_err(plot_err)
}

/// Legend box size, px.
fn legend_size<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[Entry<'_>],
) -> Result<(i32, i32), StudyError> {
    let mut text_w = 0;
    for s in entries {
        text_w = text_w.max(
            root.estimate_text_size(s.label, &text(LEGEND_PX))
                .map_err(plot_err)?
                .0 as i32,
        );
    }
    Ok((
        LEGEND_SAMPLE_W + 16 + text_w + 10,
        legend_line_h() * entries.len() as i32 + 8,
    ))
}

/// Width of a legend line sample, px.
const LEGEND_SAMPLE_W: i32 = 30;
/// Distance of the legend from the axes, px.
const LEGEND_INSET: i32 = 8;

/// Height of one legend line, px.
fn legend_line_h() -> i32 {
    (LEGEND_PX as f64 / 1.24) as i32 + 8
}

/// Candidate legend corners inside the plot rectangle, in order of preference.
fn legend_candidates(
    px: &std::ops::Range<i32>,
    py: &std::ops::Range<i32>,
    (w, h): (i32, i32),
) -> [(i32, i32); 8] {
    let i = LEGEND_INSET;
    let xs = [px.end - w - i, px.start + i, (px.start + px.end - w) / 2];
    let ys = [py.start + i, py.end - h - i, (py.start + py.end - h) / 2];
    [
        (xs[0], ys[0]),
        (xs[1], ys[0]),
        (xs[0], ys[1]),
        (xs[1], ys[1]),
        (xs[2], ys[0]),
        (xs[2], ys[1]),
        (xs[0], ys[2]),
        (xs[1], ys[2]),
    ]
}

/// Occupied pixels a legend box at `(x, y)` would cover.
fn legend_cost(occupied: &[(i32, i32)], (x, y): (i32, i32), (w, h): (i32, i32)) -> usize {
    occupied
        .iter()
        .filter(|p| p.0 >= x && p.0 <= x + w && p.1 >= y && p.1 <= y + h)
        .count()
}

/// Draws a line panel (series, bands, marks, legend); returns the number
/// of series and mark sets drawn.
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<usize, StudyError> {
    let has_y2 = panel.series.iter().any(|s| s.secondary);
    let mut xr = panel.x_range.unwrap_or_else(|| {
        let fitted = extent(panel.series.iter().filter(|s| s.fit), false);
        let (lo, hi) = union(fitted, marks_extent(&panel.marks, false))
            .or_else(|| extent(panel.series.iter(), false))
            .unwrap_or((0.0, 1.0));
        if lo < hi {
            (lo, hi)
        } else {
            pad(lo, hi, 0.05)
        }
    });
    let mut yr = panel.y_range.unwrap_or_else(|| y_range_of(panel, false));
    let mut y2r = y_range_of(panel, true);
    // The plot rectangle, known before plotters lays it out.
    let outside_w = if panel.legend_outside {
        let wh = legend_size(root, &legend_entries(panel, xr, yr, y2r))?;
        (wh.0 + 2 * LEGEND_INSET) as u32
    } else {
        0
    };
    let right = MARGIN_RIGHT + outside_w + if has_y2 { Y2_LABEL_AREA } else { 0 };
    let (aw, ah) = area.dim_in_pixel();
    let (ax, ay) = area.get_base_pixel();
    let plot_w = (aw as i32 - (MARGIN_LEFT + Y_LABEL_AREA + right) as i32).max(10);
    let plot_h = (ah as i32 - (MARGIN_TOP + MARGIN_BOTTOM + X_LABEL_AREA) as i32).max(10);
    if panel.equal_aspect {
        (xr, yr) = equalise(xr, yr, plot_w as f64, plot_h as f64);
    }
    // Legend entries: labelled series and marks that show inside the axes.
    let legend = legend_entries(panel, xr, yr, y2r);
    let legend_wh = legend_size(root, &legend)?;
    // Room for the legend: if every corner would hide data, raise the top
    // of the y axes until the upper corners are clear (equal-aspect panels:
    // zoom out about the centre instead, keeping the aspect).
    if !legend.is_empty() && !panel.legend_outside {
        let px = (ax + (MARGIN_LEFT + Y_LABEL_AREA) as i32)
            ..(ax + (MARGIN_LEFT + Y_LABEL_AREA) as i32 + plot_w);
        let py = (ay + MARGIN_TOP as i32)..(ay + MARGIN_TOP as i32 + plot_h);
        let is_free = |xr: (f64, f64), yr: (f64, f64), y2r: (f64, f64)| {
            let map = |p: (f64, f64)| {
                (
                    px.start + ((p.0 - xr.0) / (xr.1 - xr.0) * plot_w as f64) as i32,
                    py.end - ((p.1 - yr.0) / (yr.1 - yr.0) * plot_h as f64) as i32,
                )
            };
            let mut occupied = Vec::new();
            for s in &panel.series {
                sample_pixels(&primary_points(s, yr, y2r), xr, yr, map, &mut occupied);
            }
            mark_pixels(&panel.marks, xr, yr, map, &mut occupied);
            legend_candidates(&px, &py, legend_wh)
                .iter()
                .any(|&c| legend_cost(&occupied, c, legend_wh) == 0)
        };
        if panel.equal_aspect {
            let zoom = |r: (f64, f64), k: f64| {
                let (c, h) = (0.5 * (r.0 + r.1), 0.5 * (r.1 - r.0) * k);
                (c - h, c + h)
            };
            for k in [1.0, 1.15, 1.3, 1.5] {
                let (zx, zy) = (zoom(xr, k), zoom(yr, k));
                if is_free(zx, zy, y2r) || k == 1.5 {
                    (xr, yr) = (zx, zy);
                    break;
                }
            }
        } else {
            let room = plot_h - legend_wh.1 - 2 * LEGEND_INSET - 6;
            if !is_free(xr, yr, y2r) && room > plot_h / 3 {
                let k = plot_h as f64 / room as f64;
                yr.1 = yr.0 + (yr.1 - yr.0) * k;
                y2r.1 = y2r.0 + (y2r.1 - y2r.0) * k;
            }
        }
    }
    let legend = legend_entries(panel, xr, yr, y2r);
    let legend_wh = legend_size(root, &legend)?;
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(MARGIN_TOP)
        .margin_right(right)
        .margin_left(MARGIN_LEFT)
        .margin_bottom(MARGIN_BOTTOM)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    let mut chart = builder
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(plot_err)?;
    let (dx, dy) = (decimals(xr.0, xr.1), decimals(yr.0, yr.1));
    let fx = move |v: &f64| tick(*v, dx);
    let fy = move |v: &f64| tick(*v, dy);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.clone())
        .y_desc(panel.y_label.clone())
        .label_style(text(TICK_PX))
        .axis_desc_style(text(AXIS_PX))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(RGBColor(245, 245, 245))
        .draw()
        .map_err(plot_err)?;
    // Regime bands, then their labels in the strip above the axes.
    let plot_area = chart.plotting_area().clone();
    let (px_range, py_range) = plot_area.get_pixel_range();
    for band in &panel.bands {
        let (a, b) = (band.x0.max(xr.0), band.x1.min(xr.1));
        if a < b {
            if band.hatched {
                let (pa, pb) = (
                    plot_area.map_coordinate(&(a, yr.1)),
                    plot_area.map_coordinate(&(b, yr.0)),
                );
                let st = ShapeStyle::from(&RGBColor(150, 150, 150)).stroke_width(1);
                hatch(root, (pa, pb), st, 10)?;
            } else {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(a, yr.0), (b, yr.1)],
                        band_color(&band.label).filled(),
                    )))
                    .map_err(plot_err)?;
            }
        }
        let (la, lb) = (band.label_span.0.max(xr.0), band.label_span.1.min(xr.1));
        if band.label.is_empty() || la >= lb {
            continue;
        }
        let (xa, _) = plot_area.map_coordinate(&(la, yr.1));
        let (xb, _) = plot_area.map_coordinate(&(lb, yr.1));
        // "Regime II" where it fits, else "II", else nothing.
        let long = format!("Regime {}", band.label);
        let mut label = None;
        for candidate in [long, band.label.clone()] {
            let w = root
                .estimate_text_size(&candidate, &text(LEGEND_PX))
                .map_err(plot_err)?
                .0 as i32;
            if xb - xa >= w + 6 {
                label = Some(candidate);
                break;
            }
        }
        if let Some(label) = label {
            root.draw(&Text::new(
                label,
                ((xa + xb) / 2, py_range.start - 5),
                text(LEGEND_PX).pos(Pos::new(HPos::Center, VPos::Bottom)),
            ))
            .map_err(plot_err)?;
        }
    }
    // Panel title, top left of the panel, above the regime labels.
    root.draw(&Text::new(
        panel.title.clone(),
        (ax + MARGIN_LEFT as i32 + 6, ay + 8),
        text(TITLE_PX).pos(Pos::new(HPos::Left, VPos::Top)),
    ))
    .map_err(plot_err)?;
    if has_y2 {
        draw_secondary_axis(root, &px_range, &py_range, y2r, &panel.y2_label)?;
    }
    let mut drawn = 0;
    let mut occupied: Vec<(i32, i32)> = Vec::new();
    for s in &panel.series {
        let mapped = Series {
            points: primary_points(s, yr, y2r),
            ..s.clone()
        };
        if draw_series_on(&mut chart, &mapped, xr, yr)? {
            drawn += 1;
        }
        sample_pixels(
            &mapped.points,
            xr,
            yr,
            |p| plot_area.map_coordinate(&p),
            &mut occupied,
        );
    }
    for m in &panel.marks {
        let mut any = false;
        for p in m.finite_points().filter(|&p| inside(p, xr, yr)) {
            draw_marker(root, m.shape, plot_area.map_coordinate(&p), m.size, m.color)?;
            any = true;
        }
        drawn += usize::from(any);
    }
    mark_pixels(
        &panel.marks,
        xr,
        yr,
        |p| plot_area.map_coordinate(&p),
        &mut occupied,
    );
    if !legend.is_empty() {
        let at = panel.legend_outside.then(|| {
            let y2 = if has_y2 { Y2_LABEL_AREA as i32 } else { 0 };
            (px_range.end + y2 + LEGEND_INSET, py_range.start)
        });
        draw_legend(
            root,
            (px_range, py_range),
            &legend,
            legend_wh,
            &occupied,
            at,
        )?;
    }
    Ok(drawn)
}

/// A right-hand axis for `y2r` along the plot rectangle.
fn draw_secondary_axis<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    px: &std::ops::Range<i32>,
    py: &std::ops::Range<i32>,
    y2r: (f64, f64),
    label: &str,
) -> Result<(), StudyError> {
    let x = px.end;
    let axis = ShapeStyle::from(&BLACK).stroke_width(1);
    root.draw(&PathElement::new(vec![(x, py.start), (x, py.end)], axis))
        .map_err(plot_err)?;
    let y_of =
        |t: f64| py.end - ((t - y2r.0) / (y2r.1 - y2r.0) * (py.end - py.start) as f64) as i32;
    right_scale(root, x, y2r, y_of, label, (py.start + py.end) / 2)
}

/// Ticks, tick labels and the rotated axis label right of the vertical line
/// at `x` (a secondary axis, a colour bar): `y_of` places a value.
fn right_scale<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    x: i32,
    (lo, hi): (f64, f64),
    y_of: impl Fn(f64) -> i32,
    label: &str,
    label_y: i32,
) -> Result<(), StudyError> {
    let axis = ShapeStyle::from(&BLACK).stroke_width(1);
    let d = decimals(lo, hi);
    let mut widest = 0;
    for t in nice_ticks(lo, hi) {
        let y = y_of(t);
        root.draw(&PathElement::new(vec![(x, y), (x + 5, y)], axis))
            .map_err(plot_err)?;
        let s = tick(t, d);
        widest = widest.max(
            root.estimate_text_size(&s, &text(TICK_PX))
                .map_err(plot_err)?
                .0 as i32,
        );
        root.draw(&Text::new(
            s,
            (x + 8, y),
            text(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(plot_err)?;
    }
    root.draw(&Text::new(
        label.to_string(),
        (x + 8 + widest + 10, label_y),
        text(AXIS_PX)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(plot_err)
}

/// Width right of a heatmap's axes for its colour bar, px.
const BAR_AREA: u32 = 124;
/// Gap between the axes and the colour bar, px.
const BAR_GAP: i32 = 16;
/// Width of the colour bar, px.
const BAR_W: i32 = 18;
/// Height of the "no value" swatch under the colour bar, px.
const SWATCH_H: i32 = 18;

/// A heatmap axis over `n` cells: the range -0.5..n-0.5 with a tick at
/// each cell centre 0, 1, .., n-1.
#[derive(Clone)]
struct CellAxis {
    /// The plain axis -0.5..n-0.5.
    range: RangedCoordf64,
    /// Number of cells.
    n: usize,
}

/// Construction.
impl CellAxis {
    /// The axis of `n` cells.
    fn new(n: usize) -> Self {
        Self {
            range: (-0.5..n as f64 - 0.5).into(),
            n,
        }
    }
}

/// Cell-centre ticks over the plain f64 mapping.
impl Ranged for CellAxis {
    /// Labels come from the panel's formatter.
    type FormatOption = DefaultFormatting;
    /// Cell coordinates.
    type ValueType = f64;

    /// As the plain f64 axis.
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    /// The cell centres, whatever the hint.
    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        (0..self.n).map(|k| k as f64).collect()
    }

    /// -0.5..n-0.5.
    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// The panel size that gives a `cols` x `rows` heatmap cells of `cell` px
/// (with the title strip, axis labels and colour bar around them).
pub fn heatmap_panel_px(cols: usize, rows: usize, cell: (u32, u32)) -> (u32, u32) {
    (
        cols as u32 * cell.0 + MARGIN_LEFT + Y_LABEL_AREA + MARGIN_RIGHT + BAR_AREA,
        rows as u32 * cell.1 + MARGIN_TOP + MARGIN_BOTTOM + X_LABEL_AREA,
    )
}

/// Draws a heatmap panel: cells coloured by value and labelled with it,
/// grey where there is none, the column and row labels on the axes and a
/// colour bar on the right; returns the number of cells with a value.
fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    hm: &Heatmap,
) -> Result<usize, StudyError> {
    let (nx, ny) = (hm.cols(), hm.rows());
    let (lo, hi) = hm.scale();
    let (ax, ay) = area.get_base_pixel();
    let (_, ah) = area.dim_in_pixel();
    let note_h = note_px(&hm.note);
    let mut chart = ChartBuilder::on(area)
        .margin_top(MARGIN_TOP)
        .margin_right(MARGIN_RIGHT + BAR_AREA)
        .margin_left(MARGIN_LEFT)
        .margin_bottom(MARGIN_BOTTOM + note_h)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(CellAxis::new(nx), CellAxis::new(ny))
        .map_err(plot_err)?;
    let label_of = |ticks: &[String], v: f64| {
        let k = v.round();
        (k >= 0.0)
            .then(|| ticks.get(k as usize).cloned())
            .flatten()
            .unwrap_or_default()
    };
    let fx = |v: &f64| label_of(&hm.x_ticks, *v);
    let fy = |v: &f64| label_of(&hm.y_ticks, *v);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(panel.x_label.clone())
        .y_desc(panel.y_label.clone())
        .label_style(text(TICK_PX))
        .axis_desc_style(text(AXIS_PX))
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(plot_err)?;
    let plot_area = chart.plotting_area().clone();
    let (px_range, py_range) = plot_area.get_pixel_range();
    let value_style = text(LEGEND_PX);
    let mut cells = 0;
    let mut any_empty = false;
    for i in 0..ny {
        for j in 0..nx {
            let value = hm
                .values
                .get(i)
                .and_then(|row| row.get(j))
                .copied()
                .flatten()
                .filter(|v| v.is_finite());
            let (x, y) = (j as f64, i as f64);
            let corners = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
            let t = value.map(|v| (v - lo) / (hi - lo));
            let fill = t.map_or(NO_VALUE, sequential);
            any_empty |= value.is_none();
            chart
                .draw_series([
                    Rectangle::new(corners, fill.filled()),
                    Rectangle::new(corners, ShapeStyle::from(&WHITE).stroke_width(1)),
                ])
                .map_err(plot_err)?;
            let (a, b) = (
                plot_area.map_coordinate(&corners[0]),
                plot_area.map_coordinate(&corners[1]),
            );
            let flags = hm
                .flags
                .get(i)
                .and_then(|row| row.get(j))
                .copied()
                .unwrap_or_default();
            draw_cell_flags(root, (a, b), flags)?;
            let (Some(v), Some(t)) = (value, t) else {
                continue;
            };
            cells += 1;
            let label = tick(v, hm.decimals);
            let w = root
                .estimate_text_size(&label, &value_style)
                .map_err(plot_err)?
                .0 as i32;
            // A label wider than its cell would run into the next one.
            if w + 4 <= (b.0 - a.0).abs() {
                root.draw(&Text::new(
                    label,
                    ((a.0 + b.0) / 2, (a.1 + b.1) / 2),
                    value_style
                        .clone()
                        .color(&ink_on(t))
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(plot_err)?;
            }
        }
    }
    root.draw(&Text::new(
        panel.title.clone(),
        (ax + MARGIN_LEFT as i32 + 6, ay + 8),
        text(TITLE_PX).pos(Pos::new(HPos::Left, VPos::Top)),
    ))
    .map_err(plot_err)?;
    draw_colour_bar(
        root,
        &px_range,
        &py_range,
        (lo, hi),
        &hm.bar_label,
        any_empty,
    )?;
    for (k, line) in hm.note.lines().enumerate() {
        root.draw(&Text::new(
            line.to_string(),
            (
                ax + MARGIN_LEFT as i32 + 6,
                ay + (ah - MARGIN_BOTTOM - note_h) as i32 + 6 + (NOTE_LINE_H as i32) * k as i32,
            ),
            text(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Top)),
        ))
        .map_err(plot_err)?;
    }
    Ok(cells)
}

/// Draws a cell's flags inside its pixel rectangle `a`-`b` (opposite
/// corners): a red diagonal hatch (inadmissible), an orange inner outline
/// (capped).
fn draw_cell_flags<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (a, b): ((i32, i32), (i32, i32)),
    flags: CellFlags,
) -> Result<(), StudyError> {
    let (x0, x1) = (a.0.min(b.0) + 1, a.0.max(b.0) - 1);
    let (y0, y1) = (a.1.min(b.1) + 1, a.1.max(b.1) - 1);
    let (w, h) = (x1 - x0, y1 - y0);
    if w <= 2 || h <= 2 {
        return Ok(());
    }
    if flags.inadmissible {
        let st = ShapeStyle::from(&INADMISSIBLE.mix(0.6)).stroke_width(2);
        hatch(root, ((x0, y0), (x1, y1)), st, 14)?;
    }
    if flags.capped {
        let st = ShapeStyle::from(&CAPPED).stroke_width(3);
        root.draw(&Rectangle::new([(x0 + 1, y0 + 1), (x1 - 1, y1 - 1)], st))
            .map_err(plot_err)?;
    }
    Ok(())
}

/// Lines up to the right at 45 degrees, every `step` px, clipped to the
/// pixel rectangle with opposite corners `a` and `b`.
fn hatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (a, b): ((i32, i32), (i32, i32)),
    st: ShapeStyle,
    step: usize,
) -> Result<(), StudyError> {
    let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
    let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
    let (w, h) = (x1 - x0, y1 - y0);
    for c in (-h..w).step_by(step) {
        let (t0, t1) = ((-c).max(0), h.min(w - c));
        if t0 < t1 {
            root.draw(&PathElement::new(
                vec![(x0 + c + t0, y1 - t0), (x0 + c + t1, y1 - t1)],
                st,
            ))
            .map_err(plot_err)?;
        }
    }
    Ok(())
}

/// The colour bar of a heatmap right of the plot rectangle: the scale
/// `lo..hi` with ticks, its description, and a "no value" swatch under it
/// when some cells are empty.
fn draw_colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    px: &std::ops::Range<i32>,
    py: &std::ops::Range<i32>,
    (lo, hi): (f64, f64),
    label: &str,
    any_empty: bool,
) -> Result<(), StudyError> {
    let (x0, x1) = (px.end + BAR_GAP, px.end + BAR_GAP + BAR_W);
    let top = py.start;
    let bottom = if any_empty {
        py.end - SWATCH_H - 14
    } else {
        py.end
    };
    let h = (bottom - top).max(2);
    let steps = (h / 2).max(1);
    for k in 0..steps {
        let (ya, yb) = (bottom - h * (k + 1) / steps, bottom - h * k / steps);
        let t = (k as f64 + 0.5) / steps as f64;
        root.draw(&Rectangle::new(
            [(x0, ya), (x1, yb)],
            sequential(t).filled(),
        ))
        .map_err(plot_err)?;
    }
    let frame = ShapeStyle::from(&RGBColor(160, 160, 160)).stroke_width(1);
    root.draw(&Rectangle::new([(x0, top), (x1, bottom)], frame))
        .map_err(plot_err)?;
    let y_of = |t: f64| bottom - ((t - lo) / (hi - lo) * h as f64).round() as i32;
    right_scale(root, x1, (lo, hi), y_of, label, (top + bottom) / 2)?;
    if any_empty {
        let corners = [(x0, py.end - SWATCH_H), (x1, py.end)];
        root.draw(&Rectangle::new(corners, NO_VALUE.filled()))
            .map_err(plot_err)?;
        root.draw(&Rectangle::new(corners, frame))
            .map_err(plot_err)?;
        root.draw(&Text::new(
            "no value",
            (x1 + 8, py.end - SWATCH_H / 2),
            text(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(plot_err)?;
    }
    Ok(())
}

/// Pixel samples along a polyline (about every 6 px), for legend placement.
fn sample_pixels(
    points: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
    map: impl Fn((f64, f64)) -> (i32, i32),
    out: &mut Vec<(i32, i32)>,
) {
    for piece in clip_polyline(points, xr, yr) {
        for w in piece.windows(2) {
            let (a, b) = (map(w[0]), map(w[1]));
            let len = ((b.0 - a.0).abs().max((b.1 - a.1).abs()) / 6).max(1);
            for k in 0..=len {
                let t = k as f64 / len as f64;
                out.push((
                    a.0 + ((b.0 - a.0) as f64 * t) as i32,
                    a.1 + ((b.1 - a.1) as f64 * t) as i32,
                ));
            }
        }
        if piece.len() == 1 {
            out.push(map(piece[0]));
        }
    }
}

/// Draws the legend at `at` (top left, px) or, without it, in the
/// candidate corner that covers the fewest occupied pixels.
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (px, py): (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[Entry<'_>],
    (w, h): (i32, i32),
    occupied: &[(i32, i32)],
    at: Option<(i32, i32)>,
) -> Result<(), StudyError> {
    let style = text(LEGEND_PX);
    let line_h = legend_line_h();
    let sample_w = LEGEND_SAMPLE_W;
    let candidates = legend_candidates(&px, &py, (w, h));
    let (x, y) = at.unwrap_or_else(|| {
        candidates
            .iter()
            .copied()
            .min_by_key(|&c| legend_cost(occupied, c, (w, h)))
            .unwrap_or(candidates[0])
    });
    root.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        WHITE.mix(0.88).filled(),
    ))
    .map_err(plot_err)?;
    root.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        ShapeStyle::from(&RGBColor(160, 160, 160)).stroke_width(1),
    ))
    .map_err(plot_err)?;
    for (i, s) in entries.iter().enumerate() {
        let cy = y + 4 + line_h * i as i32 + line_h / 2;
        let (x0, x1) = (x + 8, x + 8 + sample_w);
        if let Some((stroke, width)) = s.line {
            let st = ShapeStyle::from(&s.color).stroke_width(width);
            match stroke {
                Stroke::Solid => root
                    .draw(&PathElement::new(vec![(x0, cy), (x1, cy)], st))
                    .map_err(plot_err)?,
                Stroke::Dashed => {
                    for (a, b) in [(0, 11), (18, 30)] {
                        root.draw(&PathElement::new(vec![(x0 + a, cy), (x0 + b, cy)], st))
                            .map_err(plot_err)?;
                    }
                }
                Stroke::Dotted => {
                    for a in (0..sample_w).step_by(7) {
                        root.draw(&PathElement::new(vec![(x0 + a, cy), (x0 + a + 3, cy)], st))
                            .map_err(plot_err)?;
                    }
                }
            }
        }
        if let Some((shape, size)) = s.marker {
            draw_marker(root, shape, ((x0 + x1) / 2, cy), size, s.color)?;
        }
        // A note has no sample: its text starts where the samples do.
        let text_x = if s.line.is_none() && s.marker.is_none() {
            x0
        } else {
            x1 + 8
        };
        root.draw(&Text::new(
            s.label.to_string(),
            (text_x, cy),
            style.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(plot_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! A heatmap with empty cells and a line panel with marks, rendered.

    use super::*;

    /// A line panel with two sets of marks (one outside the y range) and a
    /// heatmap with an empty cell: series counted, legend and colour-bar
    /// text written.
    #[test]
    fn marks_and_heatmap_render() {
        let dir = std::env::temp_dir().join(format!("spamd-axes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("marks-heatmap.svg");
        let line = Series::line(
            "power",
            vec![(0.0, 1.0), (1.0, 1.2), (2.0, 0.9)],
            PALETTE[0],
        )
        .with_markers();
        let lines = Panel {
            title: "(a) lines".into(),
            x_label: "x (m)".into(),
            y_label: "y (–)".into(),
            series: vec![line],
            marks: vec![
                Marks::new("slack", vec![(1.0, 1.2)], MarkerShape::Cross, PALETTE[7]),
                Marks::new("emerged", vec![(2.0, 0.9)], MarkerShape::Ring, PALETTE[7]).sized(8),
                Marks::new(
                    "hidden",
                    vec![(1.0, 9.0)],
                    MarkerShape::Triangle,
                    PALETTE[1],
                ),
            ],
            y_range: Some((0.8, 1.3)),
            ..Panel::default()
        };
        let heat = Panel {
            title: "(b) heatmap".into(),
            x_label: "Tp (s)".into(),
            y_label: "Hs (m)".into(),
            heatmap: Some(Heatmap {
                x_ticks: vec!["6".into(), "8".into(), "10".into()],
                y_ticks: vec!["1".into(), "2".into()],
                values: vec![
                    vec![Some(1.0), Some(20.0), None],
                    vec![Some(5.0), Some(80.0), Some(f64::NAN)],
                ],
                range: None,
                decimals: 0,
                bar_label: "mean power (kW)".into(),
                flags: vec![
                    vec![
                        CellFlags::default(),
                        CellFlags {
                            capped: true,
                            inadmissible: false,
                        },
                    ],
                    vec![CellFlags {
                        capped: false,
                        inadmissible: true,
                    }],
                ],
                note: "hatched: inadmissible\noutlined: capped".into(),
            }),
            ..Panel::default()
        };
        let fig = Figure {
            note: String::new(),
            title: "marks and heatmap".into(),
            panels: vec![lines, heat],
            cols: 2,
            panel_px: (640, 480),
        };
        let drawn = save(&fig, &path, FigureFormat::Svg).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // The line, two visible mark sets, four cells with a value.
        assert_eq!(drawn, 1 + 2 + 4);
        for text in [
            "slack",
            "emerged",
            "no value",
            "mean power (kW)",
            "\n80\n",
            "\n10\n",
            "hatched: inadmissible",
            "outlined: capped",
        ] {
            assert!(svg.contains(text), "no {text:?} in the SVG");
        }
        // The capped cell's outline and the inadmissible cell's hatch.
        assert!(svg.contains("stroke=\"#E69F00\""), "no capped outline");
        assert!(svg.contains("stroke=\"#BE001E\""), "no hatch");
        assert!(
            !svg.contains("hidden"),
            "an off-range mark set is in the legend"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The colour scale runs light to dark and clamps.
    #[test]
    fn sequential_scale_clamps() {
        assert_eq!(sequential(-1.0), sequential(0.0));
        assert_eq!(sequential(2.0), RGBColor(8, 48, 107));
        let lum = |c: RGBColor| c.0 as u32 + c.1 as u32 + c.2 as u32;
        assert!(lum(sequential(0.2)) > lum(sequential(0.7)));
    }

    /// The default heatmap scale starts at zero and ignores empty cells.
    #[test]
    fn heatmap_scale_defaults() {
        let h = Heatmap {
            values: vec![vec![Some(3.0), None, Some(f64::NAN)]],
            ..Heatmap::default()
        };
        assert_eq!(h.scale(), (0.0, 3.0));
        assert_eq!(Heatmap::default().scale(), (0.0, 1.0));
    }
}
