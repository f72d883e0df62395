//! One-sided wave spectra S(omega) in m^2 s/rad and their discretisation
//! into regular-wave components.
//!
//! ## Spectra
//!
//! With s = omega_p / omega (omega_p = 2 pi / Tp):
//!
//! - Pierson-Moskowitz / Bretschneider (two-parameter, ITTC):
//!   S(omega) = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 s^4). Its variance is
//!   exactly m0 = Hs^2 / 16.
//! - JONSWAP (DNV-RP-C205 form): S_J(omega) = C(gamma) S_PM(omega) gamma^r,
//!   r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)), sigma = 0.07 for
//!   omega <= omega_p and 0.09 above. The normaliser C(gamma) is not the
//!   usual approximation 1 - 0.287 ln(gamma): it is computed by quadrature so
//!   that m0 = Hs^2 / 16 to ~1e-12 for every gamma.
//! - A user table of (omega, S) pairs, linearly interpolated and zero outside
//!   its range; its Hs is 4 sqrt(m0) with m0 by the (exact) trapezoid rule.
//!
//! Energy period Te = 2 pi m_{-1} / m0. For Pierson-Moskowitz
//! Te / Tp = Gamma(5/4) / (5/4)^{1/4} = 0.857 223 exactly ([`PM_TE_OVER_TP`]);
//! for JONSWAP the ratio is computed by the same quadrature (0.9033 at
//! gamma = 3.3; DNV's fit 0.8255 + 0.03852 gamma - 0.005537 gamma^2 +
//! 0.0003154 gamma^3 gives 0.9037), see [`SpectrumShape::te_over_tp`].
//!
//! Quadrature: in s = omega_p / omega every integrand above is smooth on
//! [0, 3] and negligible beyond (exp(-5/4 3^4) ~ 1e-44); composite Simpson
//! with [`QUADRATURE_INTERVALS`] intervals.
//!
//! ## Discretisation
//!
//! A [`FrequencyGrid`] is a list of bins (centre omega_i, width d omega_i).
//! Component i gets the amplitude a_i = sqrt(2 S(omega_i) d omega_i) (the
//! midpoint rule: sum a_i^2 / 2 approximates m0 over the grid's span). Grids:
//! - [`FrequencyGrid::uniform`]: N equal bins tiling [omega_min, omega_max];
//! - [`FrequencyGrid::auto`]: the same between the frequencies below and above
//!   which a fraction tail/2 of the variance lies ([`Spectrum::tail_frequencies_rad_s`]);
//! - [`FrequencyGrid::from_centres`]: given centres, widths from the midpoints
//!   between neighbours (end bins symmetric about their centre).
//!
//! [`Normalisation::AsIs`] (the default) keeps the midpoint amplitudes, and
//! [`DiscreteSea`] reports the discrete variance next to the spectrum's;
//! [`Normalisation::Variance`] scales every amplitude by one factor so the
//! discrete variance is exactly m0 = Hs^2 / 16.

use serde::{Deserialize, Serialize};

use crate::error::{positive, ModelError};

/// Te / Tp of the Pierson-Moskowitz spectrum, Gamma(5/4) / (5/4)^{1/4}.
pub const PM_TE_OVER_TP: f64 = 0.857_222_537_054_911_2;

/// Simpson intervals of the spectral quadrature on s = omega_p / omega in [0, 3].
pub const QUADRATURE_INTERVALS: usize = 6000;

/// Upper end of the quadrature in s = omega_p / omega.
const S_MAX: f64 = 3.0;

/// The shape of a parametric spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumShape {
    /// Pierson-Moskowitz / Bretschneider (JONSWAP with gamma = 1).
    PiersonMoskowitz,
    /// JONSWAP with peak enhancement factor `gamma` (>= 1; 3.3 is the North
    /// Sea mean), sigma 0.07 below the peak and 0.09 above.
    Jonswap {
        /// Peak enhancement factor gamma, >= 1.
        gamma: f64,
    },
}

impl SpectrumShape {
    fn gamma(self) -> f64 {
        match self {
            SpectrumShape::PiersonMoskowitz => 1.0,
            SpectrumShape::Jonswap { gamma } => gamma,
        }
    }

    /// Checks gamma is finite and in [1, 1e4].
    pub fn validate(self) -> Result<(), ModelError> {
        let g = self.gamma();
        if !(g.is_finite() && (1.0..=1e4).contains(&g)) {
            return Err(ModelError::InvalidInput {
                field: "gamma",
                value: g,
                rule: "must be finite and in [1, 1e4]".into(),
            });
        }
        Ok(())
    }

    /// The peak enhancement gamma^r at s = omega_p / omega.
    fn enhancement(self, s: f64) -> f64 {
        let g = self.gamma();
        if g == 1.0 || s <= 0.0 {
            return 1.0;
        }
        let x = 1.0 / s - 1.0; // (omega - omega_p) / omega_p
        let sigma = if x <= 0.0 { 0.07 } else { 0.09 };
        g.powf((-x * x / (2.0 * sigma * sigma)).exp())
    }

    /// The un-normalised integrand of the n-th moment in s, per Hs^2/16 and
    /// per omega_p^n: 5 s^{3-n} exp(-5/4 s^4) gamma^r.
    fn moment_integrand(self, s: f64, n: i32) -> f64 {
        let s4 = s * s * s * s;
        5.0 * s.powi(3 - n) * (-1.25 * s4).exp() * self.enhancement(s)
    }

    /// Simpson integral of the n-th moment integrand over s in [0, S_MAX].
    fn moment_integral(self, n: i32) -> f64 {
        let m = QUADRATURE_INTERVALS;
        let h = S_MAX / m as f64;
        let mut sum = self.moment_integrand(0.0, n) + self.moment_integrand(S_MAX, n);
        for i in 1..m {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * self.moment_integrand(i as f64 * h, n);
        }
        sum * h / 3.0
    }

    /// The normaliser C(gamma) that makes m0 = Hs^2 / 16 (1 for
    /// Pierson-Moskowitz).
    pub fn normaliser(self) -> f64 {
        match self {
            SpectrumShape::PiersonMoskowitz => 1.0,
            SpectrumShape::Jonswap { .. } => 1.0 / self.moment_integral(0),
        }
    }

    /// Te / Tp = int 5 s^4 e^{-5/4 s^4} gamma^r ds / int 5 s^3 e^{-5/4 s^4} gamma^r ds
    /// (exactly [`PM_TE_OVER_TP`] for Pierson-Moskowitz).
    pub fn te_over_tp(self) -> f64 {
        match self {
            SpectrumShape::PiersonMoskowitz => PM_TE_OVER_TP,
            SpectrumShape::Jonswap { .. } => self.moment_integral(-1) / self.moment_integral(0),
        }
    }
}

/// How the period of a sea state is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeriodKind {
    /// Peak period Tp.
    #[default]
    Peak,
    /// Energy period Te = 2 pi m_{-1} / m0, converted with
    /// [`SpectrumShape::te_over_tp`].
    Energy,
}

/// A parametric spectrum fixed by Hs and Tp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParametricSpectrum {
    /// The shape.
    pub shape: SpectrumShape,
    /// Significant wave height Hs = 4 sqrt(m0), m.
    pub hs_m: f64,
    /// Peak period Tp, s.
    pub tp_s: f64,
    /// C(gamma), so that m0 = Hs^2 / 16.
    pub normaliser: f64,
}

impl ParametricSpectrum {
    /// The spectrum of `shape` with significant height `hs_m` (> 0) and
    /// period `period_s` (> 0) of kind `period`.
    pub fn new(
        shape: SpectrumShape,
        hs_m: f64,
        period_s: f64,
        period: PeriodKind,
    ) -> Result<Self, ModelError> {
        shape.validate()?;
        positive("hs_m", hs_m)?;
        let t = positive(
            match period {
                PeriodKind::Peak => "tp_s",
                PeriodKind::Energy => "te_s",
            },
            period_s,
        )?;
        let tp_s = match period {
            PeriodKind::Peak => t,
            PeriodKind::Energy => t / shape.te_over_tp(),
        };
        Ok(Self {
            shape,
            hs_m,
            tp_s,
            normaliser: shape.normaliser(),
        })
    }

    /// Peak frequency omega_p = 2 pi / Tp, rad/s.
    pub fn peak_rad_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.tp_s
    }

    /// S(omega), m^2 s/rad (0 for omega <= 0).
    pub fn density_m2_s_rad(&self, omega_rad_s: f64) -> f64 {
        if omega_rad_s.is_nan() || omega_rad_s <= 0.0 {
            return 0.0;
        }
        let wp = self.peak_rad_s();
        let s = wp / omega_rad_s;
        let s4 = s * s * s * s;
        self.normaliser * 5.0 / 16.0 * self.hs_m * self.hs_m * s4 / omega_rad_s
            * (-1.25 * s4).exp()
            * self.shape.enhancement(s)
    }

    /// Fraction of the variance at frequencies below `omega_rad_s`.
    pub fn cumulative_fraction(&self, omega_rad_s: f64) -> f64 {
        if omega_rad_s.is_nan() || omega_rad_s <= 0.0 {
            return 0.0;
        }
        let s0 = self.peak_rad_s() / omega_rad_s;
        match self.shape {
            SpectrumShape::PiersonMoskowitz => (-1.25 * s0.powi(4)).exp(),
            SpectrumShape::Jonswap { .. } => {
                if s0 >= S_MAX {
                    return 0.0;
                }
                // Below omega means s > s0: Simpson over [s0, S_MAX].
                let m = 2 * (QUADRATURE_INTERVALS / 4).max(8);
                let h = (S_MAX - s0) / m as f64;
                let f = |s: f64| self.shape.moment_integrand(s, 0);
                let mut sum = f(s0) + f(S_MAX);
                for i in 1..m {
                    let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                    sum += w * f(s0 + i as f64 * h);
                }
                (sum * h / 3.0 * self.normaliser).clamp(0.0, 1.0)
            }
        }
    }
}

/// A user-supplied spectrum: (omega, S) pairs, linearly interpolated, zero
/// outside the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableSpectrum {
    omega_rad_s: Vec<f64>,
    density_m2_s_rad: Vec<f64>,
}

impl TableSpectrum {
    /// Checks >= 2 rows, omega finite, >= 0 and strictly increasing, S finite
    /// and >= 0, and a positive variance.
    pub fn new(omega_rad_s: Vec<f64>, density_m2_s_rad: Vec<f64>) -> Result<Self, ModelError> {
        let bad = |msg: String| Err(ModelError::InvalidTable(msg));
        if omega_rad_s.len() != density_m2_s_rad.len() {
            return bad(format!(
                "spectrum table: {} frequencies but {} densities",
                omega_rad_s.len(),
                density_m2_s_rad.len()
            ));
        }
        if omega_rad_s.len() < 2 {
            return bad("spectrum table needs at least 2 rows".into());
        }
        for (i, (&w, &s)) in omega_rad_s.iter().zip(&density_m2_s_rad).enumerate() {
            if !(w.is_finite() && w >= 0.0) {
                return bad(format!(
                    "spectrum table row {i}: omega {w} must be finite and >= 0"
                ));
            }
            if i > 0 && w <= omega_rad_s[i - 1] {
                return bad(format!(
                    "spectrum table row {i}: omega {w} must exceed the previous"
                ));
            }
            if !(s.is_finite() && s >= 0.0) {
                return bad(format!(
                    "spectrum table row {i}: S {s} must be finite and >= 0"
                ));
            }
        }
        let t = Self {
            omega_rad_s,
            density_m2_s_rad,
        };
        if t.variance_m2().is_nan() || t.variance_m2() <= 0.0 {
            return bad("spectrum table has zero variance".into());
        }
        Ok(t)
    }

    /// Tabulated frequencies, rad/s.
    pub fn omega_rad_s(&self) -> &[f64] {
        &self.omega_rad_s
    }

    /// Tabulated densities, m^2 s/rad.
    pub fn density_table_m2_s_rad(&self) -> &[f64] {
        &self.density_m2_s_rad
    }

    /// S(omega) by linear interpolation, 0 outside the table, m^2 s/rad.
    pub fn density_m2_s_rad(&self, omega_rad_s: f64) -> f64 {
        let w = &self.omega_rad_s;
        if !(omega_rad_s >= w[0] && omega_rad_s <= w[w.len() - 1]) {
            return 0.0;
        }
        let i = w
            .partition_point(|&x| x <= omega_rad_s)
            .clamp(1, w.len() - 1);
        let t = (omega_rad_s - w[i - 1]) / (w[i] - w[i - 1]);
        let s = &self.density_m2_s_rad;
        s[i - 1] + t * (s[i] - s[i - 1])
    }

    /// Exact variance of the piecewise-linear table (trapezoid rule), m^2.
    pub fn variance_m2(&self) -> f64 {
        self.cumulative_m2(f64::INFINITY)
    }

    /// Variance below `omega_rad_s`, m^2 (exact for the piecewise-linear S).
    fn cumulative_m2(&self, omega_rad_s: f64) -> f64 {
        let (w, s) = (&self.omega_rad_s, &self.density_m2_s_rad);
        let mut sum = 0.0;
        for i in 1..w.len() {
            if omega_rad_s <= w[i - 1] {
                break;
            }
            let hi = omega_rad_s.min(w[i]);
            let s_hi = self.density_m2_s_rad(hi);
            sum += 0.5 * (s[i - 1] + s_hi) * (hi - w[i - 1]);
        }
        sum
    }

    /// The spectral moment m_{-1} = integral of S / omega, m^2 s/rad,
    /// exact for the piecewise-linear S: on a segment from (w0, s0) with
    /// slope b and relative width d = (w1 - w0) / w0 it is
    /// s0 ln(1 + d) + b w0 (d - ln(1 + d)), the bracket from its series
    /// for small d (no cancellation on a fine table); infinite when the
    /// table starts at omega = 0 with S > 0 there.
    pub fn inverse_moment_m2_s_rad(&self) -> f64 {
        let (w, s) = (&self.omega_rad_s, &self.density_m2_s_rad);
        let mut sum = 0.0;
        for i in 1..w.len() {
            let (w0, w1, s0) = (w[i - 1], w[i], s[i - 1]);
            let b = (s[i] - s0) / (w1 - w0);
            if w0 == 0.0 {
                // S = s0 + b omega from the origin: finite only for s0 = 0.
                if s0 > 0.0 {
                    return f64::INFINITY;
                }
                sum += b * w1;
                continue;
            }
            let d = (w1 - w0) / w0;
            let log = d.ln_1p();
            // d - ln(1 + d) = d^2/2 - d^3/3 + d^4/4 - ...
            let rest = if d < 1e-3 {
                d * d * (0.5 - d * (1.0 / 3.0 - d * (0.25 - d / 5.0)))
            } else {
                d - log
            };
            sum += s0 * log + b * w0 * rest;
        }
        sum
    }

    /// Energy period Te = 2 pi m_{-1} / m0, s (infinite as
    /// [`TableSpectrum::inverse_moment_m2_s_rad`] is).
    pub fn energy_period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.inverse_moment_m2_s_rad() / self.variance_m2()
    }

    /// Significant wave height 4 sqrt(m0), m.
    pub fn hs_m(&self) -> f64 {
        4.0 * self.variance_m2().sqrt()
    }

    /// Peak period 2 pi / omega of the largest tabulated density, s (the
    /// table's resolution, as a wave buoy's processing reports it).
    pub fn peak_period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.peak_rad_s()
    }

    /// Frequency of the largest tabulated density, rad/s.
    pub fn peak_rad_s(&self) -> f64 {
        let i = (0..self.density_m2_s_rad.len())
            .max_by(|&a, &b| self.density_m2_s_rad[a].total_cmp(&self.density_m2_s_rad[b]))
            .unwrap_or(0);
        self.omega_rad_s[i]
    }
}

/// A wave spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spectrum {
    /// Pierson-Moskowitz or JONSWAP from Hs and Tp.
    Parametric(ParametricSpectrum),
    /// A user table.
    Table(TableSpectrum),
}

impl Spectrum {
    /// S(omega), m^2 s/rad.
    pub fn density_m2_s_rad(&self, omega_rad_s: f64) -> f64 {
        match self {
            Spectrum::Parametric(p) => p.density_m2_s_rad(omega_rad_s),
            Spectrum::Table(t) => t.density_m2_s_rad(omega_rad_s),
        }
    }

    /// The continuous variance m0, m^2 (Hs^2 / 16 for the parametric spectra).
    pub fn variance_m2(&self) -> f64 {
        match self {
            Spectrum::Parametric(p) => p.hs_m * p.hs_m / 16.0,
            Spectrum::Table(t) => t.variance_m2(),
        }
    }

    /// Significant wave height 4 sqrt(m0), m.
    pub fn hs_m(&self) -> f64 {
        4.0 * self.variance_m2().sqrt()
    }

    /// Peak frequency, rad/s.
    pub fn peak_rad_s(&self) -> f64 {
        match self {
            Spectrum::Parametric(p) => p.peak_rad_s(),
            Spectrum::Table(t) => t.peak_rad_s(),
        }
    }

    /// Fraction of the variance below `omega_rad_s`, in [0, 1].
    pub fn cumulative_fraction(&self, omega_rad_s: f64) -> f64 {
        match self {
            Spectrum::Parametric(p) => p.cumulative_fraction(omega_rad_s),
            Spectrum::Table(t) => (t.cumulative_m2(omega_rad_s) / t.variance_m2()).clamp(0.0, 1.0),
        }
    }

    /// (omega_min, omega_max), rad/s: a fraction `tail_fraction / 2` of the
    /// variance lies below omega_min and as much above omega_max (bisection
    /// on the cumulative variance to 1e-12 relative). `tail_fraction` in (0, 1).
    pub fn tail_frequencies_rad_s(&self, tail_fraction: f64) -> Result<(f64, f64), ModelError> {
        if !(tail_fraction > 0.0 && tail_fraction < 1.0) {
            return Err(ModelError::InvalidInput {
                field: "tail_fraction",
                value: tail_fraction,
                rule: "must be in (0, 1)".into(),
            });
        }
        let (lo, hi) = match self {
            Spectrum::Parametric(p) => (1e-3 * p.peak_rad_s(), 1e3 * p.peak_rad_s()),
            Spectrum::Table(t) => (t.omega_rad_s[0], t.omega_rad_s[t.omega_rad_s.len() - 1]),
        };
        let invert = |target: f64| {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if self.cumulative_fraction(m) < target {
                    a = m;
                } else {
                    b = m;
                }
                if b - a <= 1e-12 * b {
                    break;
                }
            }
            0.5 * (a + b)
        };
        Ok((
            invert(0.5 * tail_fraction),
            invert(1.0 - 0.5 * tail_fraction),
        ))
    }
}

/// Frequency bins: centres and widths, rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyGrid {
    centres_rad_s: Vec<f64>,
    widths_rad_s: Vec<f64>,
}

impl FrequencyGrid {
    /// Bins with the given centres and widths: centres finite, > 0 and
    /// strictly increasing, widths finite and > 0, equal lengths >= 1.
    pub fn from_bins(centres_rad_s: Vec<f64>, widths_rad_s: Vec<f64>) -> Result<Self, ModelError> {
        if centres_rad_s.is_empty() || centres_rad_s.len() != widths_rad_s.len() {
            return Err(ModelError::InvalidInput {
                field: "frequency_grid",
                value: centres_rad_s.len() as f64,
                rule: format!(
                    "needs >= 1 bin and as many widths ({}) as centres",
                    widths_rad_s.len()
                ),
            });
        }
        for (i, (&c, &w)) in centres_rad_s.iter().zip(&widths_rad_s).enumerate() {
            positive("frequency_grid.centre_rad_s", c)?;
            positive("frequency_grid.width_rad_s", w)?;
            if i > 0 && c <= centres_rad_s[i - 1] {
                return Err(ModelError::InvalidInput {
                    field: "frequency_grid.centre_rad_s",
                    value: c,
                    rule: "centres must be strictly increasing".into(),
                });
            }
        }
        Ok(Self {
            centres_rad_s,
            widths_rad_s,
        })
    }

    /// `count` equal bins tiling [omega_min, omega_max]: d omega =
    /// (max - min) / count, centres min + (i + 1/2) d omega.
    pub fn uniform(
        omega_min_rad_s: f64,
        omega_max_rad_s: f64,
        count: usize,
    ) -> Result<Self, ModelError> {
        positive("omega_min_rad_s", omega_min_rad_s)?;
        positive("omega_max_rad_s", omega_max_rad_s)?;
        if omega_max_rad_s <= omega_min_rad_s || count == 0 {
            return Err(ModelError::InvalidInput {
                field: "omega_max_rad_s",
                value: omega_max_rad_s,
                rule: format!("must exceed omega_min_rad_s = {omega_min_rad_s} with count >= 1"),
            });
        }
        let d = (omega_max_rad_s - omega_min_rad_s) / count as f64;
        Self::from_bins(
            (0..count)
                .map(|i| omega_min_rad_s + (i as f64 + 0.5) * d)
                .collect(),
            vec![d; count],
        )
    }

    /// `count` equal bins between the tail frequencies of `spectrum` that
    /// leave `tail_fraction / 2` of its variance below and above
    /// ([`Spectrum::tail_frequencies_rad_s`]).
    pub fn auto(spectrum: &Spectrum, count: usize, tail_fraction: f64) -> Result<Self, ModelError> {
        let (lo, hi) = spectrum.tail_frequencies_rad_s(tail_fraction)?;
        Self::uniform(lo, hi, count)
    }

    /// Bins centred on `centres_rad_s` (>= 2, strictly increasing): interior
    /// widths (omega_{i+1} - omega_{i-1}) / 2, end widths the adjacent spacing,
    /// so the bins tile [omega_0 - d_0/2, omega_N + d_N/2] (a uniform list
    /// gives equal bins).
    pub fn from_centres(centres_rad_s: &[f64]) -> Result<Self, ModelError> {
        let n = centres_rad_s.len();
        if n < 2 {
            return Err(ModelError::InvalidInput {
                field: "frequency_grid",
                value: n as f64,
                rule: "needs >= 2 centres to infer bin widths".into(),
            });
        }
        let c = centres_rad_s;
        let widths = (0..n)
            .map(|i| match i {
                0 => c[1] - c[0],
                i if i == n - 1 => c[n - 1] - c[n - 2],
                i => 0.5 * (c[i + 1] - c[i - 1]),
            })
            .collect();
        Self::from_bins(c.to_vec(), widths)
    }

    /// Bin centres, rad/s.
    pub fn centres_rad_s(&self) -> &[f64] {
        &self.centres_rad_s
    }

    /// Bin widths, rad/s.
    pub fn widths_rad_s(&self) -> &[f64] {
        &self.widths_rad_s
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.centres_rad_s.len()
    }

    /// True if there are no bins (never, for a validated grid).
    pub fn is_empty(&self) -> bool {
        self.centres_rad_s.is_empty()
    }
}

/// Whether the discrete variance is forced to the spectrum's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalisation {
    /// a_i = sqrt(2 S(omega_i) d omega_i) as is; the discrete variance is
    /// reported (it misses the tails outside the grid). Default.
    #[default]
    AsIs,
    /// Every a_i scaled by one factor so sum a_i^2 / 2 = m0 exactly.
    Variance,
}

/// One regular-wave component of a discretised sea.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeaComponent {
    /// Bin centre omega_i, rad/s.
    pub omega_rad_s: f64,
    /// Bin width d omega_i, rad/s.
    pub width_rad_s: f64,
    /// S(omega_i), m^2 s/rad.
    pub density_m2_s_rad: f64,
    /// Amplitude a_i, m (sqrt(2 S d omega), times the normalisation factor).
    pub amplitude_m: f64,
}

/// A spectrum discretised on a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscreteSea {
    /// The components, in grid order.
    pub components: Vec<SeaComponent>,
    /// m0 of the continuous spectrum, m^2.
    pub spectrum_variance_m2: f64,
    /// sum S(omega_i) d omega_i before normalisation, m^2.
    pub raw_variance_m2: f64,
    /// sum a_i^2 / 2 as used, m^2.
    pub variance_m2: f64,
    /// The normalisation applied.
    pub normalisation: Normalisation,
}

impl DiscreteSea {
    /// Checks `hydro` holds one coefficient set per component, each at the
    /// component's frequency (to 1e-12 relative).
    pub fn check_hydro(&self, hydro: &[crate::HydroCoefficients]) -> Result<(), ModelError> {
        if hydro.len() != self.components.len() {
            return Err(ModelError::InvalidInput {
                field: "hydro",
                value: hydro.len() as f64,
                rule: format!(
                    "needs one coefficient set per component ({})",
                    self.components.len()
                ),
            });
        }
        for (h, c) in hydro.iter().zip(&self.components) {
            if (h.omega_rad_s - c.omega_rad_s).abs() > 1e-12 * c.omega_rad_s {
                return Err(ModelError::InvalidInput {
                    field: "hydro.omega_rad_s",
                    value: h.omega_rad_s,
                    rule: format!("must equal the component frequency {}", c.omega_rad_s),
                });
            }
        }
        Ok(())
    }

    /// Significant height of the discrete sea 4 sqrt(sum a_i^2 / 2), m.
    pub fn hs_m(&self) -> f64 {
        4.0 * self.variance_m2.sqrt()
    }

    /// Discrete over continuous variance (1 when normalised).
    pub fn variance_ratio(&self) -> f64 {
        self.variance_m2 / self.spectrum_variance_m2
    }

    /// Component frequencies, rad/s.
    pub fn omegas_rad_s(&self) -> Vec<f64> {
        self.components.iter().map(|c| c.omega_rad_s).collect()
    }

    /// The same sea with every amplitude multiplied by `factor` (> 0):
    /// variances scale by factor^2.
    pub fn scaled(&self, factor: f64) -> DiscreteSea {
        let f2 = factor * factor;
        DiscreteSea {
            components: self
                .components
                .iter()
                .map(|c| SeaComponent {
                    density_m2_s_rad: c.density_m2_s_rad * f2,
                    amplitude_m: c.amplitude_m * factor,
                    ..*c
                })
                .collect(),
            spectrum_variance_m2: self.spectrum_variance_m2 * f2,
            raw_variance_m2: self.raw_variance_m2 * f2,
            variance_m2: self.variance_m2 * f2,
            normalisation: self.normalisation,
        }
    }
}

/// Discretises `spectrum` on `grid` (see the module docs). Errors if the
/// grid captures no variance.
pub fn discretise(
    spectrum: &Spectrum,
    grid: &FrequencyGrid,
    normalisation: Normalisation,
) -> Result<DiscreteSea, ModelError> {
    let mut components: Vec<SeaComponent> = grid
        .centres_rad_s
        .iter()
        .zip(&grid.widths_rad_s)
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
    let raw: f64 = components
        .iter()
        .map(|c| c.density_m2_s_rad * c.width_rad_s)
        .sum();
    if raw.is_nan() || raw <= 0.0 {
        return Err(ModelError::InvalidInput {
            field: "frequency_grid",
            value: raw,
            rule: "captures no variance of the spectrum (S = 0 at every bin centre)".into(),
        });
    }
    let m0 = spectrum.variance_m2();
    let variance = match normalisation {
        Normalisation::AsIs => raw,
        Normalisation::Variance => {
            let f = (m0 / raw).sqrt();
            for c in &mut components {
                c.amplitude_m *= f;
            }
            m0
        }
    };
    Ok(DiscreteSea {
        components,
        spectrum_variance_m2: m0,
        raw_variance_m2: raw,
        variance_m2: variance,
        normalisation,
    })
}
