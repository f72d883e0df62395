//! Converged spectral integrals: the sea-state statistics of a design as
//! integrals over the spectrum, evaluated to a target relative error with an
//! error estimate, instead of as sums over a user's frequency list.
//!
//! ## The rule
//!
//! Every statistic of [`super::response`] is a sum over components of
//! 1/2 |Z_i|^2 with Z_i proportional to the component amplitude a_i, i.e. a
//! quadrature of int S(omega) |H(omega)|^2 d omega for some transfer function
//! H. With nodes omega_i and positive weights w_i of any quadrature rule the
//! components a_i = sqrt(2 S(omega_i) w_i) make the existing
//! [`DiscreteSea`] / [`SeaSystem`] sums exactly that rule (the component's
//! `width_rad_s` holds the weight). The rule here is composite
//! Gauss-Legendre: panels [omega_j, omega_{j+1}] with
//! [`SpectralQuadrature::points_per_panel`] nodes each (exact for
//! polynomials of degree 2 n - 1 on a panel), between the frequencies that
//! leave a fraction `tail_fraction / 2` of the variance below and above
//! ([`tail_frequencies_rad_s`], a faster [`Spectrum::tail_frequencies_rad_s`]),
//! clipped to the hydrodynamic source's range when one is given.
//!
//! Initial panels ([`QuadratureGrid::initial`]) depend on the spectrum only:
//! `initial_panels` panels holding equal shares of the variance (narrow where
//! the spectral peak is), every panel then split geometrically until
//! omega_hi / omega_lo <= `max_panel_ratio` (so a response peak in the
//! spectral tail is not hidden inside one wide panel), plus the knots of a
//! table spectrum (where its S has kinks) when they are few enough.
//!
//! For a given design ([`converged_sea_response`]) two things are added:
//!
//! - its natural frequencies, where they are self-consistent with the added
//!   mass ([`resonances_rad_s`]), and +-[`RESONANCE_BAND_REL`] around them
//!   become edges. A lightly damped resonance can be far narrower than any
//!   panel, and a peak that falls between the nodes of both the coarse and
//!   the fine rule is invisible to their difference; at a panel edge it is
//!   seen (the panel's integrand falls steeply from one end). Without these
//!   edges the pitch mode near 2.1 rad/s of the SPAMD with B = 8 kN s/m lost
//!   3e-4 of the pitch variance while the estimate said 2.6e-4.
//! - the span grows to cover each resonance and twice its band: a mode just
//!   outside the spectral span makes the little variance there matter more
//!   than the frozen-transfer truncation estimate below assumes
//!   (Pierson-Moskowitz Tp 7 s: span from 0.54 rad/s, above the SPAMD's 0.44
//!   and 0.49 rad/s modes; estimate 4.4e-4, actual 6.8e-4 on the power).
//!
//! ## Refinement: adaptive bisection per panel
//!
//! The integrand S |H|^2 has two kinds of peaks in different places: the
//! spectral peak (width ~0.07 omega_p for JONSWAP) and the response peaks
//! near the natural frequencies of the design (width set by the damping,
//! possibly far narrower). Uniform doubling would refine the whole band as
//! much as the worst spot needs; bisecting only the panels whose error
//! estimate is large spends the components where the integrand needs them.
//! Each leaf panel is integrated twice: once with its own n nodes ("coarse")
//! and once with the n nodes of each of its two halves ("fine"). The result
//! is the fine sum over all leaves. With drag the fine grid's fixed point
//! ([`SeaSystem::solve`]) fixes the shared dampers and the coarse sums are
//! evaluated at those same dampers, so each panel's difference is local;
//! the RMS velocities that set the dampers are among the checked quantities,
//! so the dampers themselves are converged too.
//!
//! ## Error estimate
//!
//! For each quantity q (mean power; variances of surge, heave, pitch,
//! stroke, PTO force; the surge and heave velocity variances of the drag
//! fixed point):
//!
//! ```text
//! e_q = ( sum_panels |fine_p - coarse_p| + tail_q ) / |fine|
//! ```
//!
//! The panel sum bounds |fine - coarse| and cannot cancel between panels. It
//! measures the coarse rule's error, so as an estimate of the returned fine
//! sum's error it is conservative (for smooth integrands by about 2^{2n}).
//! tail_q is the truncation estimate: the variance outside the span times
//! the transfer |H_q|^2 frozen at the outermost node on each side. The
//! reported `quadrature_error_rel` is max_q e_q. Panels are bisected,
//! largest first, while their share exceeds the target over twice the number
//! of panels, until the estimate is at most `rel_tol` (default 1e-3) or the
//! next bisection would exceed `max_components`. (Defaults: against
//! 200 000-point midpoint sums for 64 cases, both buoys, four seas, four
//! designs, drag off and stochastic, the actual error never exceeded the
//! estimate, at most 0.79 of it, and was at most 1.8e-4; with
//! `max_panel_ratio` 2 three quantities exceeded their estimate.) Hitting
//! the cap, or a
//! truncation estimate that refinement cannot reduce (a table source whose
//! range cuts the spectrum), is a [`QuadratureStatus`], not an error.
//!
//! ## Fixed grids for optimisers
//!
//! An optimiser needs one fixed, smooth objective: choose the grid once at a
//! seed design ([`grid_for`], or [`ConvergedSea::grid`]), optimise on
//! [`QuadratureGrid::sea`] with the coefficients of
//! [`QuadratureGrid::hydro`] (both design-independent), then check the grid
//! at the optimum with [`grid_error`] (the grid against its bisection
//! [`QuadratureGrid::refined`]) and re-optimise on a grid chosen at the
//! optimum if the error exceeds the tolerance:
//!
//! ```
//! use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
//! use spamd_model::sea::*;
//! use spamd_model::{Buoy, BuoySpec, DepthFactor, Environment, PtoSettings};
//!
//! let buoy = Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap();
//! let source =
//!     Multipole::new(buoy.spec.geometry(), buoy.env, MultipoleSettings::default()).unwrap();
//! let spectrum = Spectrum::Parametric(
//!     ParametricSpectrum::new(SpectrumShape::Jonswap { gamma: 3.3 }, 2.0, 10.0, PeriodKind::Peak)
//!         .unwrap(),
//! );
//! let (drag, depth) = (SeaDragSettings::default(), DepthFactor::GroupVelocity);
//! let settings = SpectralQuadrature::default();
//! let seed = PtoSettings { stiffness_n_m: 1.27e5, damping_n_s_m: 7.5e4, tether_length_m: 17.6 };
//! // 1. One grid, chosen at the seed design.
//! let mut grid =
//!     grid_for(&buoy, &source, &spectrum, &seed, &drag, depth, &settings, None).unwrap();
//! for _round in 0..3 {
//!     // 2. The optimiser's objective: fixed sea and coefficients.
//!     let (sea, hydro) = (grid.sea(&spectrum).unwrap(), grid.hydro(&source).unwrap());
//!     let objective = |pto: &PtoSettings| {
//!         solve_sea_response(&buoy, &hydro, &sea, pto, &drag, depth).map(|r| r.mean_power_w)
//!     };
//!     let optimum = seed; // ... the optimiser's result, using `objective`
//!     assert!(objective(&optimum).unwrap() > 0.0);
//!     // 3. The grid's error at the optimum; accept, or choose a new grid there.
//!     let check =
//!         grid_error(&grid, &buoy, &source, &spectrum, &optimum, &drag, depth).unwrap();
//!     if check.error_rel <= settings.rel_tol {
//!         break;
//!     }
//!     grid = grid_for(&buoy, &source, &spectrum, &optimum, &drag, depth, &settings, None)
//!         .unwrap();
//! }
//! ```

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::response::{SeaDragSettings, SeaResponse, SeaSystem};
use super::spectrum::{
    discretise, DiscreteSea, FrequencyGrid, Normalisation, SeaComponent, Spectrum,
};
use crate::buoy::Buoy;
use crate::error::ModelError;
use crate::hydro::{HydroCoefficients, HydroSource};
use crate::power::DepthFactor;
use crate::response::PtoSettings;
use crate::Complex;

/// Largest number of Gauss-Legendre nodes per panel accepted.
pub const MAX_POINTS_PER_PANEL: usize = 16;

/// Largest component cap accepted.
pub const MAX_COMPONENTS_LIMIT: usize = 1 << 20;

/// Number of quantities whose integrals are checked.
const NQ: usize = 8;

/// Settings of the converged spectral quadrature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpectralQuadrature {
    /// Target estimated relative error (max over the checked quantities,
    /// truncation included), in [1e-10, 0.5]. Default 1e-3.
    pub rel_tol: f64,
    /// Fraction of the spectral variance left outside the span, half below
    /// and half above, in (0, 0.1]. Default 1e-4.
    pub tail_fraction: f64,
    /// Number of equal-variance panels to start from, 1..=512. Default 8.
    pub initial_panels: usize,
    /// Gauss-Legendre nodes per panel, 1..=[`MAX_POINTS_PER_PANEL`]. Default 4.
    pub points_per_panel: usize,
    /// Largest omega_hi / omega_lo of an initial panel, in (1, 100]. Default 1.5.
    pub max_panel_ratio: f64,
    /// Cap on the number of components of the fine grid, at least
    /// 2 `points_per_panel` `initial_panels`, at most [`MAX_COMPONENTS_LIMIT`].
    /// Default 1024. A starting grid that already exceeds it (split panels,
    /// resonance edges) is evaluated as it is, with status
    /// [`QuadratureStatus::ComponentCap`].
    pub max_components: usize,
}

impl Default for SpectralQuadrature {
    fn default() -> Self {
        Self {
            rel_tol: 1e-3,
            tail_fraction: 1e-4,
            initial_panels: 8,
            points_per_panel: 4,
            max_panel_ratio: 1.5,
            max_components: 1024,
        }
    }
}

fn invalid(field: &'static str, value: f64, rule: &str) -> ModelError {
    ModelError::InvalidInput {
        field,
        value,
        rule: rule.into(),
    }
}

impl SpectralQuadrature {
    /// Checks every field against the ranges in its documentation.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.rel_tol.is_finite() && (1e-10..=0.5).contains(&self.rel_tol)) {
            return Err(invalid(
                "quadrature.rel_tol",
                self.rel_tol,
                "must be finite and in [1e-10, 0.5]",
            ));
        }
        if !(self.tail_fraction > 0.0 && self.tail_fraction <= 0.1) {
            return Err(invalid(
                "quadrature.tail_fraction",
                self.tail_fraction,
                "must be in (0, 0.1]",
            ));
        }
        if !(1..=512).contains(&self.initial_panels) {
            return Err(invalid(
                "quadrature.initial_panels",
                self.initial_panels as f64,
                "must be in 1..=512",
            ));
        }
        if !(1..=MAX_POINTS_PER_PANEL).contains(&self.points_per_panel) {
            return Err(invalid(
                "quadrature.points_per_panel",
                self.points_per_panel as f64,
                "must be in 1..=16",
            ));
        }
        if !(self.max_panel_ratio > 1.0 && self.max_panel_ratio <= 100.0) {
            return Err(invalid(
                "quadrature.max_panel_ratio",
                self.max_panel_ratio,
                "must be in (1, 100]",
            ));
        }
        let least = 2 * self.points_per_panel * self.initial_panels;
        if self.max_components < least || self.max_components > MAX_COMPONENTS_LIMIT {
            return Err(ModelError::InvalidInput {
                field: "quadrature.max_components",
                value: self.max_components as f64,
                rule: format!(
                    "must be in [2 points_per_panel initial_panels = {least}, {MAX_COMPONENTS_LIMIT}]"
                ),
            });
        }
        Ok(())
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1], ascending (Newton on the
/// Legendre recurrence from Tricomi's initial guesses, to rounding).
pub fn gauss_legendre(points: usize) -> (Vec<f64>, Vec<f64>) {
    let n = points.max(1);
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() <= 1e-16 {
                break;
            }
        }
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
    (x, w)
}

/// Nodes and weights of the Gauss rule `(x, w)` on [lo, hi], appended.
fn panel_nodes(
    lo: f64,
    hi: f64,
    rule: &(Vec<f64>, Vec<f64>),
    omegas: &mut Vec<f64>,
    weights: &mut Vec<f64>,
) {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    for (x, w) in rule.0.iter().zip(&rule.1) {
        omegas.push(mid + half * x);
        weights.push(half * w);
    }
}

/// A composite Gauss-Legendre rule in omega: panel edges and nodes per panel.
/// Design-independent: the same grid serves every (K, B, L) of one sphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "QuadratureGridFields")]
pub struct QuadratureGrid {
    edges_rad_s: Vec<f64>,
    points_per_panel: usize,
}

/// The serialised form of a [`QuadratureGrid`], validated on the way in.
#[derive(Deserialize)]
struct QuadratureGridFields {
    edges_rad_s: Vec<f64>,
    points_per_panel: usize,
}

impl TryFrom<QuadratureGridFields> for QuadratureGrid {
    type Error = ModelError;

    fn try_from(f: QuadratureGridFields) -> Result<Self, ModelError> {
        Self::new(f.edges_rad_s, f.points_per_panel)
    }
}

impl QuadratureGrid {
    /// Panels between consecutive `edges_rad_s` (>= 2, finite, > 0, strictly
    /// increasing) with `points_per_panel` (1..=16) Gauss-Legendre nodes each.
    pub fn new(edges_rad_s: Vec<f64>, points_per_panel: usize) -> Result<Self, ModelError> {
        if edges_rad_s.len() < 2 {
            return Err(invalid(
                "quadrature_grid.edges_rad_s",
                edges_rad_s.len() as f64,
                "needs >= 2 edges",
            ));
        }
        for (i, &e) in edges_rad_s.iter().enumerate() {
            crate::error::positive("quadrature_grid.edges_rad_s", e)?;
            if i > 0 && e <= edges_rad_s[i - 1] {
                return Err(invalid(
                    "quadrature_grid.edges_rad_s",
                    e,
                    "edges must be strictly increasing",
                ));
            }
        }
        if !(1..=MAX_POINTS_PER_PANEL).contains(&points_per_panel) {
            return Err(invalid(
                "quadrature_grid.points_per_panel",
                points_per_panel as f64,
                "must be in 1..=16",
            ));
        }
        Ok(Self {
            edges_rad_s,
            points_per_panel,
        })
    }

    /// The starting grid of `settings` for `spectrum` (module docs): equal-
    /// variance panels between the tail frequencies, clipped to
    /// `hydro_range_rad_s` (the coefficient source's range, if finite), split
    /// to `max_panel_ratio`. Errors if the range misses the spectrum.
    pub fn initial(
        spectrum: &Spectrum,
        settings: &SpectralQuadrature,
        hydro_range_rad_s: Option<(f64, f64)>,
    ) -> Result<Self, ModelError> {
        settings.validate()?;
        let (lo, hi) = span_rad_s(spectrum, settings.tail_fraction, hydro_range_rad_s)?;
        Self::initial_on(spectrum, settings, lo, hi)
    }

    /// [`QuadratureGrid::initial`] on a given span [lo, hi] (validated settings).
    fn initial_on(
        spectrum: &Spectrum,
        settings: &SpectralQuadrature,
        lo: f64,
        hi: f64,
    ) -> Result<Self, ModelError> {
        let mut edges = equal_variance_edges(spectrum, lo, hi, settings.initial_panels)?;
        match spectrum {
            Spectrum::Table(t) => {
                let knots: Vec<f64> = t
                    .omega_rad_s()
                    .iter()
                    .copied()
                    .filter(|&w| w > lo && w < hi)
                    .collect();
                if knots.len() * 4 * settings.points_per_panel <= settings.max_components {
                    edges.extend(knots);
                    edges.sort_by(f64::total_cmp);
                    edges.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * *b);
                }
            }
            Spectrum::Parametric(p) => {
                // JONSWAP's sigma jumps at omega_p (S'' is discontinuous
                // there): make it an edge, dropping edges within 2 % of it.
                let wp = p.peak_rad_s();
                if wp > lo * 1.02 && wp < hi / 1.02 {
                    let last = edges.len() - 1;
                    let mut kept: Vec<f64> = edges
                        .iter()
                        .enumerate()
                        .filter(|&(i, &e)| i == 0 || i == last || (e / wp - 1.0).abs() > 0.02)
                        .map(|(_, &e)| e)
                        .collect();
                    kept.push(wp);
                    kept.sort_by(f64::total_cmp);
                    edges = kept;
                }
            }
        }
        let r = settings.max_panel_ratio;
        let mut split = vec![edges[0]];
        for pair in edges.windows(2) {
            let ratio = pair[1] / pair[0];
            let m = (ratio.ln() / r.ln() - 1e-9).ceil().max(1.0) as usize;
            for k in 1..m {
                split.push(pair[0] * ratio.powf(k as f64 / m as f64));
            }
            split.push(pair[1]);
        }
        Self::new(split, settings.points_per_panel)
    }

    /// Panel edges, rad/s.
    pub fn edges_rad_s(&self) -> &[f64] {
        &self.edges_rad_s
    }

    /// Gauss-Legendre nodes per panel.
    pub fn points_per_panel(&self) -> usize {
        self.points_per_panel
    }

    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.edges_rad_s.len() - 1
    }

    /// Number of components (nodes).
    pub fn len(&self) -> usize {
        self.panels() * self.points_per_panel
    }

    /// True if there are no nodes (never, for a validated grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// (lowest, highest) edge, rad/s.
    pub fn span_rad_s(&self) -> (f64, f64) {
        (
            self.edges_rad_s[0],
            self.edges_rad_s[self.edges_rad_s.len() - 1],
        )
    }

    /// Nodes omega_i (rad/s, increasing) and weights w_i (rad/s).
    pub fn nodes(&self) -> (Vec<f64>, Vec<f64>) {
        let rule = gauss_legendre(self.points_per_panel);
        let (mut w, mut d) = (
            Vec::with_capacity(self.len()),
            Vec::with_capacity(self.len()),
        );
        for p in self.edges_rad_s.windows(2) {
            panel_nodes(p[0], p[1], &rule, &mut w, &mut d);
        }
        (w, d)
    }

    /// Node frequencies, rad/s.
    pub fn omegas_rad_s(&self) -> Vec<f64> {
        self.nodes().0
    }

    /// The nodes as a [`FrequencyGrid`] whose bin widths are the weights.
    pub fn frequency_grid(&self) -> Result<FrequencyGrid, ModelError> {
        let (w, d) = self.nodes();
        FrequencyGrid::from_bins(w, d)
    }

    /// The same grid with every panel bisected (twice the components).
    pub fn refined(&self) -> Self {
        let mut e = Vec::with_capacity(2 * self.edges_rad_s.len());
        e.push(self.edges_rad_s[0]);
        for p in self.edges_rad_s.windows(2) {
            e.push(0.5 * (p[0] + p[1]));
            e.push(p[1]);
        }
        Self {
            edges_rad_s: e,
            points_per_panel: self.points_per_panel,
        }
    }

    /// The same grid with `extra` edges inserted (those strictly inside the
    /// span; duplicates within 1e-9 relative dropped).
    pub fn with_edges(&self, extra: &[f64]) -> Self {
        let (lo, hi) = self.span_rad_s();
        let mut e = self.edges_rad_s.clone();
        e.extend(extra.iter().copied().filter(|&w| w > lo && w < hi));
        e.sort_by(f64::total_cmp);
        e.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * *b);
        Self {
            edges_rad_s: e,
            points_per_panel: self.points_per_panel,
        }
    }

    /// `spectrum` on this grid: a_i = sqrt(2 S(omega_i) w_i), as is. Errors
    /// if S vanishes at every node.
    pub fn sea(&self, spectrum: &Spectrum) -> Result<DiscreteSea, ModelError> {
        discretise(spectrum, &self.frequency_grid()?, Normalisation::AsIs)
    }

    /// The coefficients of `source` at every node.
    pub fn hydro(&self, source: &dyn HydroSource) -> Result<Vec<HydroCoefficients>, ModelError> {
        self.omegas_rad_s()
            .into_iter()
            .map(|w| source.coefficients(w))
            .collect()
    }
}

/// [`Spectrum::tail_frequencies_rad_s`], faster for parametric spectra:
/// Newton steps on the cumulative variance (derivative S / m0) from the
/// Pierson-Moskowitz closed form scaled by C(gamma) (JONSWAP's enhancement
/// is 1 + O(1e-7) in the tails), to 1e-10 relative, in about a twentieth of
/// the time of the bisection, to which it falls back if a step misbehaves.
pub fn tail_frequencies_rad_s(
    spectrum: &Spectrum,
    tail_fraction: f64,
) -> Result<(f64, f64), ModelError> {
    let Spectrum::Parametric(p) = spectrum else {
        return spectrum.tail_frequencies_rad_s(tail_fraction);
    };
    if !(tail_fraction > 0.0 && tail_fraction < 1.0) {
        return spectrum.tail_frequencies_rad_s(tail_fraction);
    }
    let (m0, c, wp) = (spectrum.variance_m2(), p.normaliser, p.peak_rad_s());
    let half = 0.5 * tail_fraction;
    let newton = |target: f64, guess: f64| -> Option<f64> {
        let mut w = guess;
        for _ in 0..30 {
            if !(w.is_finite() && w > 0.0) {
                return None;
            }
            let f = spectrum.cumulative_fraction(w) - target;
            let d = spectrum.density_m2_s_rad(w) / m0;
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            let next = (w - f / d).clamp(0.5 * w, 2.0 * w);
            if (next - w).abs() <= 1e-10 * w {
                return Some(next);
            }
            w = next;
        }
        None
    };
    // PM: fraction below omega exp(-5/4 s^4), above 1 - exp(-5/4 s^4), with
    // s = omega_p / omega; times C(gamma) in the JONSWAP tails.
    let at = |ln_arg: f64| wp / (-ln_arg.clamp(1e-300, 1.0 - 1e-16).ln() / 1.25).powf(0.25);
    match (
        newton(half, at(half / c)),
        newton(1.0 - half, at(1.0 - half / c)),
    ) {
        (Some(a), Some(b)) if a < b => Ok((a, b)),
        _ => spectrum.tail_frequencies_rad_s(tail_fraction),
    }
}

/// The span of the quadrature: tail frequencies clipped to the range.
fn span_rad_s(
    spectrum: &Spectrum,
    tail_fraction: f64,
    hydro_range_rad_s: Option<(f64, f64)>,
) -> Result<(f64, f64), ModelError> {
    let (mut lo, mut hi) = tail_frequencies_rad_s(spectrum, tail_fraction)?;
    if let Some((a, b)) = hydro_range_rad_s {
        crate::error::positive("hydro_range_rad_s.min", a)?;
        if !(b.is_finite() && b > a) {
            return Err(invalid(
                "hydro_range_rad_s.max",
                b,
                "must be finite and exceed the range minimum",
            ));
        }
        lo = lo.max(a);
        hi = hi.min(b);
        if hi <= lo {
            return Err(ModelError::InvalidInput {
                field: "hydro_range_rad_s",
                value: a,
                rule: format!("[{a}, {b}] rad/s misses the spectrum's band [{lo}, {hi}] rad/s"),
            });
        }
    }
    Ok((lo, hi))
}

/// Half-width of the band around each natural frequency whose ends become
/// panel edges, relative to the frequency.
pub const RESONANCE_BAND_REL: f64 = 0.03;

/// The natural frequencies of `buoy` with `pto` where they are
/// self-consistent with the frequency-dependent added mass,
/// omega_n = omega_n(A(omega_n)) (SPEC section 6; fixed point from the
/// value at 0.5 rad/s, at most 20 steps, to 1e-9 relative), rad/s,
/// ascending. Unstable or zero modes, and modes the source cannot provide
/// (outside `hydro_range_rad_s`), are left out.
pub fn resonances_rad_s(
    buoy: &Buoy,
    source: &dyn HydroSource,
    pto: &PtoSettings,
    hydro_range_rad_s: Option<(f64, f64)>,
) -> Vec<f64> {
    let (a, b) = hydro_range_rad_s.unwrap_or((1e-3, 1e3));
    let natural = |w: f64| -> Option<[f64; 3]> {
        let h = source.coefficients(w.clamp(a, b)).ok()?;
        crate::modal::ModalAnalysis::new(buoy, &h, pto).map(|m| m.natural_frequencies_rad_s)
    };
    let Some(first) = natural(0.5_f64.clamp(a, b)) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (mode, &w0) in first.iter().enumerate() {
        let mut w = w0;
        for _ in 0..20 {
            if !(w.is_finite() && w > 0.0) {
                break;
            }
            let Some(next) = natural(w).map(|f| f[mode]) else {
                w = f64::NAN;
                break;
            };
            let done = (next - w).abs() <= 1e-9 * w;
            w = next;
            if done {
                break;
            }
        }
        if w.is_finite() && w >= a && w <= b {
            out.push(w);
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

/// Panel edges at each resonance and RESONANCE_BAND_REL either side.
fn resonance_edges(resonances_rad_s: &[f64]) -> Vec<f64> {
    resonances_rad_s
        .iter()
        .flat_map(|&w| {
            [
                w * (1.0 - RESONANCE_BAND_REL),
                w,
                w * (1.0 + RESONANCE_BAND_REL),
            ]
        })
        .collect()
}

/// Edges of `n` panels holding equal variance on [lo, hi] (trapezoids of S
/// on 2048 geometric points, inverted linearly: the edges need not be exact).
fn equal_variance_edges(
    spectrum: &Spectrum,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Vec<f64>, ModelError> {
    const M: usize = 2048;
    let t: Vec<f64> = (0..M)
        .map(|k| lo * (hi / lo).powf(k as f64 / (M - 1) as f64))
        .collect();
    let s: Vec<f64> = t.iter().map(|&w| spectrum.density_m2_s_rad(w)).collect();
    let mut c = vec![0.0; M];
    for k in 1..M {
        c[k] = c[k - 1] + 0.5 * (s[k] + s[k - 1]) * (t[k] - t[k - 1]);
    }
    let total = c[M - 1];
    if total.is_nan() || total <= 0.0 {
        return Err(invalid(
            "spectrum",
            total,
            "has no variance in the quadrature span",
        ));
    }
    let mut edges = vec![lo];
    for j in 1..n {
        let target = total * j as f64 / n as f64;
        let k = c.partition_point(|&v| v < target).clamp(1, M - 1);
        let f = if c[k] > c[k - 1] {
            (target - c[k - 1]) / (c[k] - c[k - 1])
        } else {
            0.0
        };
        let e = t[k - 1] + f * (t[k] - t[k - 1]);
        if e > edges[edges.len() - 1] * (1.0 + 1e-9) && e < hi * (1.0 - 1e-9) {
            edges.push(e);
        }
    }
    edges.push(hi);
    Ok(edges)
}

/// How the refinement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QuadratureStatus {
    /// The estimated error is at most `rel_tol`.
    Converged,
    /// The discretisation converged but the truncation estimate (variance
    /// outside the source's range or the tail fraction) keeps the total
    /// above `rel_tol`: refinement cannot help.
    TruncationLimited,
    /// The next bisection would exceed `max_components`.
    ComponentCap,
}

/// Estimated relative errors of each checked integral (variances, not
/// significant values: the relative error of 4 sigma is half of these),
/// truncation included.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct QuantityErrors {
    /// Mean absorbed power.
    pub mean_power_rel: f64,
    /// Surge displacement variance.
    pub surge_variance_rel: f64,
    /// Heave displacement variance.
    pub heave_variance_rel: f64,
    /// Pitch angle variance.
    pub pitch_variance_rel: f64,
    /// Tether extension (stroke) variance.
    pub stroke_variance_rel: f64,
    /// PTO force variance.
    pub pto_force_variance_rel: f64,
    /// Surge velocity variance (drives the surge drag damper).
    pub surge_velocity_variance_rel: f64,
    /// Heave velocity variance (drives the heave drag damper).
    pub heave_velocity_variance_rel: f64,
}

impl QuantityErrors {
    fn from_array(e: [f64; NQ]) -> Self {
        Self {
            mean_power_rel: e[0],
            surge_variance_rel: e[1],
            heave_variance_rel: e[2],
            pitch_variance_rel: e[3],
            stroke_variance_rel: e[4],
            pto_force_variance_rel: e[5],
            surge_velocity_variance_rel: e[6],
            heave_velocity_variance_rel: e[7],
        }
    }

    /// The largest of the errors.
    pub fn max(&self) -> f64 {
        [
            self.mean_power_rel,
            self.surge_variance_rel,
            self.heave_variance_rel,
            self.pitch_variance_rel,
            self.stroke_variance_rel,
            self.pto_force_variance_rel,
            self.surge_velocity_variance_rel,
            self.heave_velocity_variance_rel,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

/// A design's response in a sea, integrated to a target error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergedSea {
    /// The final (fine) grid; its nodes are the components of `sea`.
    pub grid: QuadratureGrid,
    /// The final components (`width_rad_s` holds the quadrature weight).
    pub sea: DiscreteSea,
    /// The coefficients at the components' frequencies.
    pub hydro: Vec<HydroCoefficients>,
    /// The statistics on the final grid (drag fixed point with the caller's
    /// settings).
    pub response: SeaResponse,
    /// Estimated relative error, max over the checked quantities of
    /// discretisation plus truncation (module docs).
    pub quadrature_error_rel: f64,
    /// The discretisation part alone (max over quantities of
    /// sum |fine - coarse| / |fine|).
    pub discretisation_error_rel: f64,
    /// The truncation part alone (max over quantities).
    pub truncation_error_rel: f64,
    /// Per-quantity estimates (discretisation plus truncation).
    pub errors: QuantityErrors,
    /// Number of components of the final grid.
    pub components: usize,
    /// Refinement passes (one fine and one coarse evaluation each).
    pub iterations: usize,
    /// How the refinement ended.
    pub status: QuadratureStatus,
    /// `status == Converged`.
    pub converged: bool,
    /// Fraction of the spectral variance outside the span of `grid`.
    pub tail_variance_fraction: f64,
}

/// Statistics of a fixed grid for one design against its bisection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridCheck {
    /// The response on the grid itself (what an optimiser on it saw).
    pub response: SeaResponse,
    /// The response on [`QuadratureGrid::refined`].
    pub refined_response: SeaResponse,
    /// Estimated relative error of the grid's values: per quantity the larger
    /// of sum_panels |refined - grid| at the refined dampers and the global
    /// difference with each grid's own dampers, plus truncation, over
    /// |refined|; the max over quantities.
    pub error_rel: f64,
    /// The truncation part alone.
    pub truncation_error_rel: f64,
    /// Per-quantity estimates.
    pub errors: QuantityErrors,
    /// Components of the grid.
    pub components: usize,
}

/// Per-component contributions 1/2 |Z|^2 of every checked quantity.
fn contributions(
    omegas: &[f64],
    velocities: &[Vector3<Complex>],
    lever_m: f64,
    pto: &PtoSettings,
) -> Vec<[f64; NQ]> {
    let (k, b) = (pto.stiffness_n_m, pto.damping_n_s_m);
    omegas
        .iter()
        .zip(velocities)
        .map(|(&w, u)| {
            let x = u.map(|v| v / Complex::new(0.0, w));
            let dl = x[1] + x[2] * lever_m;
            let dl_dot = u[1] + u[2] * lever_m;
            let f = dl * k + dl_dot * b;
            [
                0.5 * b * dl_dot.norm_sqr(),
                0.5 * x[0].norm_sqr(),
                0.5 * x[1].norm_sqr(),
                0.5 * x[2].norm_sqr(),
                0.5 * dl.norm_sqr(),
                0.5 * f.norm_sqr(),
                0.5 * u[0].norm_sqr(),
                0.5 * u[1].norm_sqr(),
            ]
        })
        .collect()
}

/// The spectrum on given nodes and weights, as is (no zero-variance check).
fn sea_on(spectrum: &Spectrum, omegas: &[f64], weights: &[f64]) -> DiscreteSea {
    let components: Vec<SeaComponent> = omegas
        .iter()
        .zip(weights)
        .map(|(&w, &d)| {
            let s = spectrum.density_m2_s_rad(w);
            SeaComponent {
                omega_rad_s: w,
                width_rad_s: d,
                density_m2_s_rad: s,
                amplitude_m: (2.0 * s * d).sqrt(),
            }
        })
        .collect();
    let raw = components
        .iter()
        .map(|c| c.density_m2_s_rad * c.width_rad_s)
        .sum();
    DiscreteSea {
        components,
        spectrum_variance_m2: spectrum.variance_m2(),
        raw_variance_m2: raw,
        variance_m2: raw,
        normalisation: Normalisation::AsIs,
    }
}

/// Truncation estimate per quantity: variance outside [lo, hi] times the
/// transfer |H_q|^2 = c_q / (S w) at the outermost node with S > 0.
fn tail_estimate(sea: &DiscreteSea, c: &[[f64; NQ]], below_m2: f64, above_m2: f64) -> [f64; NQ] {
    let mut t = [0.0; NQ];
    let transfer = |i: usize| {
        let comp = &sea.components[i];
        let sw = comp.density_m2_s_rad * comp.width_rad_s;
        // Below 1e-200 m^2 a component carries nothing and its ratio
        // would only be rounding.
        (sw > 1e-200).then(|| c[i].map(|v| v / sw))
    };
    let n = c.len();
    if let Some(h) = (0..n).find_map(transfer) {
        for q in 0..NQ {
            t[q] += below_m2 * h[q];
        }
    }
    if let Some(h) = (0..n).rev().find_map(transfer) {
        for q in 0..NQ {
            t[q] += above_m2 * h[q];
        }
    }
    t
}

fn ratio(d: f64, f: f64) -> f64 {
    if f > 0.0 {
        d / f
    } else if d > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// Variance below `lo` and above `hi`, m^2.
fn outside_m2(spectrum: &Spectrum, lo: f64, hi: f64) -> (f64, f64) {
    let m0 = spectrum.variance_m2();
    (
        m0 * spectrum.cumulative_fraction(lo),
        m0 * (1.0 - spectrum.cumulative_fraction(hi)).max(0.0),
    )
}

fn singular() -> ModelError {
    ModelError::InvalidDesign("singular impedance matrix".into())
}

/// One panel with its nodes and coefficients.
#[derive(Clone)]
struct Panel {
    lo: f64,
    hi: f64,
    omegas: Vec<f64>,
    weights: Vec<f64>,
    hydro: Vec<HydroCoefficients>,
}

impl Panel {
    fn new(
        lo: f64,
        hi: f64,
        rule: &(Vec<f64>, Vec<f64>),
        source: &dyn HydroSource,
    ) -> Result<Self, ModelError> {
        let (mut omegas, mut weights) = (Vec::new(), Vec::new());
        panel_nodes(lo, hi, rule, &mut omegas, &mut weights);
        let hydro = omegas
            .iter()
            .map(|&w| source.coefficients(w))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            lo,
            hi,
            omegas,
            weights,
            hydro,
        })
    }
}

/// A leaf panel with its two halves.
struct Leaf {
    own: Panel,
    halves: [Panel; 2],
}

impl Leaf {
    fn new(
        panel: Panel,
        rule: &(Vec<f64>, Vec<f64>),
        source: &dyn HydroSource,
    ) -> Result<Self, ModelError> {
        let mid = 0.5 * (panel.lo + panel.hi);
        let halves = [
            Panel::new(panel.lo, mid, rule, source)?,
            Panel::new(mid, panel.hi, rule, source)?,
        ];
        Ok(Self { own: panel, halves })
    }
}

/// Concatenated nodes, weights and coefficients of panels.
fn gather<'a>(
    panels: impl Iterator<Item = &'a Panel>,
) -> (Vec<f64>, Vec<f64>, Vec<HydroCoefficients>) {
    let (mut w, mut d, mut h) = (Vec::new(), Vec::new(), Vec::new());
    for p in panels {
        w.extend_from_slice(&p.omegas);
        d.extend_from_slice(&p.weights);
        h.extend_from_slice(&p.hydro);
    }
    (w, d, h)
}

/// Per-panel sums of per-component contributions, `per` components a panel.
fn panel_sums(c: &[[f64; NQ]], per: usize) -> Vec<[f64; NQ]> {
    c.chunks(per)
        .map(|ch| {
            let mut s = [0.0; NQ];
            for v in ch {
                for q in 0..NQ {
                    s[q] += v[q];
                }
            }
            s
        })
        .collect()
}

/// Per-panel sums of contributions at `omegas` for the panels between
/// `edges` (every omega inside the span).
fn panel_sums_by_edges(omegas: &[f64], c: &[[f64; NQ]], edges: &[f64]) -> Vec<[f64; NQ]> {
    let mut s = vec![[0.0; NQ]; edges.len() - 1];
    for (&w, v) in omegas.iter().zip(c) {
        let p = edges.partition_point(|&e| e <= w).clamp(1, edges.len() - 1) - 1;
        for q in 0..NQ {
            s[p][q] += v[q];
        }
    }
    s
}

/// Evaluates `buoy` with `pto` in `spectrum` to a converged spectral
/// integral (module docs): adaptive bisection of Gauss-Legendre panels
/// until the estimated relative error of the mean power and of every
/// variance is at most `settings.rel_tol`, or the component cap is hit
/// (a status). `hydro_range_rad_s`: the frequency range of a table source
/// (the quadrature is restricted to it and the variance outside counted in
/// the error); `None` for sources valid at every frequency (multipole).
///
/// Errors: invalid settings or design, a range that misses the spectrum, a
/// coefficient the source cannot provide, a singular system.
#[allow(clippy::too_many_arguments)]
pub fn converged_sea_response(
    buoy: &Buoy,
    source: &dyn HydroSource,
    spectrum: &Spectrum,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    settings: &SpectralQuadrature,
    hydro_range_rad_s: Option<(f64, f64)>,
) -> Result<ConvergedSea, ModelError> {
    drag.validate()?;
    pto.validate(buoy)?;
    settings.validate()?;
    let (mut lo, mut hi) = span_rad_s(spectrum, settings.tail_fraction, hydro_range_rad_s)?;
    let resonances = resonances_rad_s(buoy, source, pto, hydro_range_rad_s);
    // A resonance just outside the spectral span can dominate what lies
    // beyond the span's edge: cover it and its band.
    let (a, b) = hydro_range_rad_s.unwrap_or((0.0, f64::INFINITY));
    for &w in &resonances {
        lo = lo.min((w * (1.0 - 2.0 * RESONANCE_BAND_REL)).max(a));
        hi = hi.max((w * (1.0 + 2.0 * RESONANCE_BAND_REL)).min(b));
    }
    let start_grid = QuadratureGrid::initial_on(spectrum, settings, lo, hi)?
        .with_edges(&resonance_edges(&resonances));
    let rule = gauss_legendre(settings.points_per_panel);
    let n = settings.points_per_panel;
    let (lo, hi) = start_grid.span_rad_s();
    let (below_m2, above_m2) = outside_m2(spectrum, lo, hi);
    let lever = buoy.pitch_lever_m();

    let mut leaves = start_grid
        .edges_rad_s
        .windows(2)
        .map(|p| Leaf::new(Panel::new(p[0], p[1], &rule, source)?, &rule, source))
        .collect::<Result<Vec<_>, _>>()?;
    let mut start: Option<[f64; 2]> = None;
    let mut iterations = 0;
    loop {
        iterations += 1;
        let (fw, fd, fh) = gather(leaves.iter().flat_map(|l| l.halves.iter()));
        let fine_sea = sea_on(spectrum, &fw, &fd);
        let fine_sys = SeaSystem::new(buoy, &fh, &fine_sea, pto)?;
        let sol = fine_sys.solve(drag, start).ok_or_else(singular)?;
        if sol
            .rms_velocity_m_s
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
        {
            start = Some(sol.rms_velocity_m_s);
        }
        let fine_c = contributions(&fw, &sol.velocities, lever, pto);
        let (cw, cd, ch) = gather(leaves.iter().map(|l| &l.own));
        let coarse_sea = sea_on(spectrum, &cw, &cd);
        let coarse_sys = SeaSystem::assemble(buoy, &ch, &coarse_sea, pto);
        let cu = coarse_sys
            .velocities_with_dampers([sol.drag.damping_surge_n_s_m, sol.drag.damping_heave_n_s_m])
            .ok_or_else(singular)?;
        let coarse_c = contributions(&cw, &cu, lever, pto);

        let fine_p = panel_sums(&fine_c, 2 * n);
        let coarse_p = panel_sums(&coarse_c, n);
        let mut total = [0.0; NQ];
        let mut diff = [0.0; NQ];
        for (f, c) in fine_p.iter().zip(&coarse_p) {
            for q in 0..NQ {
                total[q] += f[q];
                diff[q] += (f[q] - c[q]).abs();
            }
        }
        let tail = tail_estimate(&fine_sea, &fine_c, below_m2, above_m2);
        let disc: [f64; NQ] = std::array::from_fn(|q| ratio(diff[q], total[q]));
        let trunc: [f64; NQ] = std::array::from_fn(|q| ratio(tail[q], total[q]));
        let errs: [f64; NQ] = std::array::from_fn(|q| disc[q] + trunc[q]);
        let max = |a: &[f64; NQ]| a.iter().copied().fold(0.0, f64::max);
        let (disc_err, trunc_err, err) = (max(&disc), max(&trunc), max(&errs));
        let target = settings.rel_tol - trunc_err.min(0.5 * settings.rel_tol);

        let mut status = None;
        if disc_err <= target {
            status = Some(if err <= settings.rel_tol {
                QuadratureStatus::Converged
            } else {
                QuadratureStatus::TruncationLimited
            });
        } else {
            // Leaves by their share of the error, largest first.
            let share: Vec<f64> = fine_p
                .iter()
                .zip(&coarse_p)
                .map(|(f, c)| {
                    (0..NQ)
                        .map(|q| ratio((f[q] - c[q]).abs(), total[q]))
                        .fold(0.0, f64::max)
                })
                .collect();
            let mut order: Vec<usize> = (0..leaves.len()).collect();
            order.sort_by(|&a, &b| share[b].total_cmp(&share[a]));
            let threshold = target / (2.0 * leaves.len() as f64);
            let room = settings.max_components.saturating_sub(fw.len()) / (2 * n);
            let chosen: Vec<usize> = order
                .iter()
                .copied()
                .enumerate()
                .take_while(|&(rank, i)| rank == 0 || share[i] > threshold)
                .map(|(_, i)| i)
                .take(room)
                .collect();
            if chosen.is_empty() {
                status = Some(QuadratureStatus::ComponentCap);
            } else {
                let mut split = vec![false; leaves.len()];
                for i in chosen {
                    split[i] = true;
                }
                let mut next = Vec::with_capacity(leaves.len() + split.len());
                for (leaf, s) in leaves.into_iter().zip(split) {
                    if s {
                        let [a, b] = leaf.halves;
                        next.push(Leaf::new(a, &rule, source)?);
                        next.push(Leaf::new(b, &rule, source)?);
                    } else {
                        next.push(leaf);
                    }
                }
                leaves = next;
            }
        }
        if let Some(status) = status {
            let mut edges: Vec<f64> = leaves
                .iter()
                .flat_map(|l| [l.halves[0].lo, l.halves[1].lo])
                .collect();
            edges.push(hi);
            let components = fw.len();
            return Ok(ConvergedSea {
                grid: QuadratureGrid {
                    edges_rad_s: edges,
                    points_per_panel: n,
                },
                response: fine_sys.statistics(buoy, &sol, depth_factor),
                sea: fine_sea,
                hydro: fh,
                quadrature_error_rel: err,
                discretisation_error_rel: disc_err,
                truncation_error_rel: trunc_err,
                errors: QuantityErrors::from_array(errs),
                components,
                iterations,
                status,
                converged: status == QuadratureStatus::Converged,
                tail_variance_fraction: (below_m2 + above_m2) / spectrum.variance_m2(),
            });
        }
    }
}

/// The grid [`converged_sea_response`] converges for this (seed) design: fix
/// it for an optimiser, then check the optimum with [`grid_error`].
#[allow(clippy::too_many_arguments)]
pub fn grid_for(
    buoy: &Buoy,
    source: &dyn HydroSource,
    spectrum: &Spectrum,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    settings: &SpectralQuadrature,
    hydro_range_rad_s: Option<(f64, f64)>,
) -> Result<QuadratureGrid, ModelError> {
    converged_sea_response(
        buoy,
        source,
        spectrum,
        pto,
        drag,
        depth_factor,
        settings,
        hydro_range_rad_s,
    )
    .map(|c| c.grid)
}

/// The error of a fixed `grid` for one design: the grid against its
/// bisection [`QuadratureGrid::refined`] with this design's resonance edges
/// added (see [`GridCheck::error_rel`]).
/// The span's truncation is counted as in [`converged_sea_response`].
pub fn grid_error(
    grid: &QuadratureGrid,
    buoy: &Buoy,
    source: &dyn HydroSource,
    spectrum: &Spectrum,
    pto: &PtoSettings,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
) -> Result<GridCheck, ModelError> {
    drag.validate()?;
    pto.validate(buoy)?;
    let lever = buoy.pitch_lever_m();
    let n = grid.points_per_panel;
    let solve = |g: &QuadratureGrid| -> Result<_, ModelError> {
        let (w, d) = g.nodes();
        let h = g.hydro(source)?;
        let sea = sea_on(spectrum, &w, &d);
        let sys = SeaSystem::new(buoy, &h, &sea, pto)?;
        let sol = sys.solve(drag, None).ok_or_else(singular)?;
        Ok((w, sea, sys, sol))
    };
    let (cw, coarse_sea, coarse_sys, coarse_sol) = solve(grid)?;
    let reference = grid
        .refined()
        .with_edges(&resonance_edges(&resonances_rad_s(
            buoy,
            source,
            pto,
            Some(grid.span_rad_s()),
        )));
    let (fw, fine_sea, fine_sys, fine_sol) = solve(&reference)?;
    if coarse_sea.raw_variance_m2.is_nan() || coarse_sea.raw_variance_m2 <= 0.0 {
        return Err(invalid(
            "quadrature_grid",
            coarse_sea.raw_variance_m2,
            "captures no variance of the spectrum",
        ));
    }
    let fine_c = contributions(&fw, &fine_sol.velocities, lever, pto);
    let own_c = contributions(&cw, &coarse_sol.velocities, lever, pto);
    let at_fine = coarse_sys
        .velocities_with_dampers([
            fine_sol.drag.damping_surge_n_s_m,
            fine_sol.drag.damping_heave_n_s_m,
        ])
        .ok_or_else(singular)?;
    let local_c = contributions(&cw, &at_fine, lever, pto);
    let fine_p = panel_sums_by_edges(&fw, &fine_c, grid.edges_rad_s());
    let local_p = panel_sums(&local_c, n);
    let (mut total, mut local, mut own) = ([0.0; NQ], [0.0; NQ], [0.0; NQ]);
    for ((f, c), o) in fine_p.iter().zip(&local_p).zip(panel_sums(&own_c, n)) {
        for q in 0..NQ {
            total[q] += f[q];
            local[q] += (f[q] - c[q]).abs();
            own[q] += o[q];
        }
    }
    let (lo, hi) = grid.span_rad_s();
    let (below_m2, above_m2) = outside_m2(spectrum, lo, hi);
    let tail = tail_estimate(&fine_sea, &fine_c, below_m2, above_m2);
    let errs: [f64; NQ] =
        std::array::from_fn(|q| ratio(local[q].max((own[q] - total[q]).abs()) + tail[q], total[q]));
    let trunc = (0..NQ)
        .map(|q| ratio(tail[q], total[q]))
        .fold(0.0, f64::max);
    let errors = QuantityErrors::from_array(errs);
    Ok(GridCheck {
        response: coarse_sys.statistics(buoy, &coarse_sol, depth_factor),
        refined_response: fine_sys.statistics(buoy, &fine_sol, depth_factor),
        error_rel: errors.max(),
        truncation_error_rel: trunc,
        errors,
        components: grid.len(),
    })
}
