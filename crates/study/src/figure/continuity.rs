//! Curves that stay continuous along a sweep although the records are
//! solved one point at a time: eigenvector signs (an eigenvector is
//! defined up to its sign, and the model's convention, largest component
//! positive, flips it wherever another component becomes the largest),
//! the modal phase difference psi that flips with them, and the regime
//! boundaries that the sampling only brackets.
//!
//! Only the figures use this: records keep what the model computed.

use super::axes::{Band, MarkerShape, Marks, PALETTE};

/// Overlap |cos| with the previous point's mode below which a mode's sign
/// cannot be told from its neighbour's (the mode changed character, e.g.
/// two modes swapped order); such points are marked on the figures.
pub(crate) const WEAK_OVERLAP: f64 = 0.5;

/// The mode shapes of a sweep with signs made continuous.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Aligned {
    /// `shapes[k][m]`: mode m at point k, times `signs[k][m]`.
    pub shapes: Vec<[[f64; 3]; 3]>,
    /// The sign (+1 or -1) applied to each mode at each point.
    pub signs: Vec<[f64; 3]>,
    /// `(point, mode)` where the overlap with the previous point is weaker
    /// than [`WEAK_OVERLAP`]: a jump there is not a sign convention.
    pub weak: Vec<(usize, usize)>,
}

/// The cosine of the angle between `a` and `b` (NaN for a zero or
/// non-finite vector).
fn cosine(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let norm = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let c = dot / (norm(a) * norm(b));
    if c.is_finite() {
        c
    } else {
        f64::NAN
    }
}

/// Signs of `shapes` (points in sweep order, `shapes[k][m]` mode m) made
/// continuous: each mode is flipped where its dot product with the same
/// mode at the previous finite point is negative. The first point keeps
/// its sign; a point without a finite shape keeps +1 and is skipped.
pub(crate) fn align_signs(shapes: &[[[f64; 3]; 3]]) -> Aligned {
    let mut out = Aligned {
        shapes: shapes.to_vec(),
        signs: vec![[1.0; 3]; shapes.len()],
        weak: Vec::new(),
    };
    for m in 0..3 {
        let mut previous: Option<[f64; 3]> = None;
        for (k, modes) in shapes.iter().enumerate() {
            let v = modes[m];
            if !v.iter().all(|x| x.is_finite()) {
                continue;
            }
            let sign = match previous {
                Some(p) => {
                    let c = cosine(&p, &v);
                    if c.abs() < WEAK_OVERLAP {
                        out.weak.push((k, m));
                    }
                    if c < 0.0 {
                        -1.0
                    } else {
                        1.0
                    }
                }
                None => 1.0,
            };
            let aligned = v.map(|x| sign * x);
            out.signs[k][m] = sign;
            out.shapes[k][m] = aligned;
            previous = Some(aligned);
        }
    }
    out.weak.sort_unstable();
    out
}

/// psi = arg(X₂/X₁) in degrees made continuous along the sweep: 180 deg
/// added where the aligned signs of Modes 1 and 2 differ (flipping a mode
/// flips its modal amplitude), then unwrapped so that no step exceeds
/// 180 deg. The first finite value is brought into (-180, 180]; NaN stays.
pub(crate) fn continuous_psi_deg(psi_deg: &[f64], signs: &[[f64; 3]]) -> Vec<f64> {
    let mut previous: Option<f64> = None;
    psi_deg
        .iter()
        .enumerate()
        .map(|(k, &psi)| {
            if !psi.is_finite() {
                return psi;
            }
            let s = signs.get(k).copied().unwrap_or([1.0; 3]);
            let flipped = if s[0] * s[1] < 0.0 { psi + 180.0 } else { psi };
            let reference = previous.unwrap_or(0.0);
            let value = flipped - 360.0 * ((flipped - reference) / 360.0).round();
            previous = Some(value);
            value
        })
        .collect()
}

/// How regime boundaries sit between samples: shaded runs of one regime
/// and the hatched gaps between runs, where the boundary lies somewhere.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RegimeLayout {
    /// One run of equal regime each: (first sample, last sample, label),
    /// the ends of the sweep extended to the x range.
    pub runs: Vec<(f64, f64, String)>,
    /// Each change of regime: (last sample of one run, first sample of
    /// the next). The boundary is at the midpoint, ± half the gap.
    pub gaps: Vec<(f64, f64)>,
}

/// The regime runs and gaps of `(x, regime)` pairs sorted by x over
/// `x_range`.
pub(crate) fn regime_layout(points: &[(f64, String)], x_range: (f64, f64)) -> RegimeLayout {
    let mut runs: Vec<(f64, f64, String)> = Vec::new();
    let mut gaps = Vec::new();
    for (x, label) in points {
        match runs.last_mut() {
            Some(run) if &run.2 == label => run.1 = *x,
            last => {
                if let Some(run) = last {
                    gaps.push((run.1, *x));
                }
                runs.push((*x, *x, label.clone()));
            }
        }
    }
    if let Some(first) = runs.first_mut() {
        first.0 = first.0.min(x_range.0);
    }
    if let Some(last) = runs.last_mut() {
        last.1 = last.1.max(x_range.1);
    }
    RegimeLayout { runs, gaps }
}

/// Regime bands over x from `(x, regime)` pairs sorted by x: each run of
/// equal regime shaded from its first to its last sample (the ends of the
/// sweep to `x_range`), the gap to the next run hatched (the boundary lies
/// in it; [`boundary_note`] states it as midpoint ±
/// half the gap), each label over its run and half of each gap beside it.
pub fn regime_bands(points: &[(f64, String)], x_range: (f64, f64)) -> Vec<Band> {
    let layout = regime_layout(points, x_range);
    let mut bands = Vec::new();
    for (k, (x0, x1, label)) in layout.runs.iter().enumerate() {
        let mid = |g: Option<&(f64, f64)>| g.map(|&(a, b)| 0.5 * (a + b));
        let left = mid(k.checked_sub(1).and_then(|j| layout.gaps.get(j))).unwrap_or(*x0);
        let right = mid(layout.gaps.get(k)).unwrap_or(*x1);
        bands.push(Band {
            x0: *x0,
            x1: *x1,
            label: label.clone(),
            label_span: (left, right),
            hatched: false,
        });
    }
    bands.extend(layout.gaps.iter().map(|&(a, b)| Band {
        x0: a,
        x1: b,
        label: String::new(),
        label_span: (a, b),
        hatched: true,
    }));
    bands
}

/// The figure note of the regime boundaries, e.g. "regime boundaries
/// (hatched: between samples): I|II 0.50 ± 0.10, II|III 0.75 ± 0.05
/// rad/s"; empty without a boundary. `unit` follows the numbers.
pub(crate) fn boundary_note(layout: &RegimeLayout, unit: &str) -> String {
    if layout.gaps.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = layout
        .gaps
        .iter()
        .zip(layout.runs.windows(2))
        .map(|(&(a, b), pair)| {
            format!(
                "{}|{} at {:.3} ± {:.3}",
                pair[0].2,
                pair[1].2,
                0.5 * (a + b),
                0.5 * (b - a)
            )
        })
        .collect();
    format!(
        "regime boundaries (hatched: between samples): {} {unit}",
        parts.join(", ")
    )
}

/// Rings at `points` (on a mode-shape or psi curve) where a mode's
/// overlap with its previous point is weak, with their legend text; none
/// without such a point.
pub(crate) fn weak_overlap_marks(points: Vec<(f64, f64)>) -> Vec<Marks> {
    if points.is_empty() {
        return Vec::new();
    }
    vec![Marks::new(
        "mode changes character (overlap < 0.5)",
        points,
        MarkerShape::Ring,
        PALETTE[7],
    )
    .sized(8)]
}
