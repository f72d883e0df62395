//! The modes of a discretised spectrum: where a sea state's scan over L is
//! seeded besides its largest component.
//!
//! The scan's closed-form seed matches the PTO to one component (the one
//! of largest amplitude) and continues (K, B) along L from it. In a sea
//! with two spectral peaks (a swell and a wind sea) the best setting can
//! be tuned to the other peak, a basin that continuation from the first
//! never reaches: for the generic buoy in the 14 s + 6 s example sea the
//! scan seeded at the swell alone found 27.4 kW where 37.4 kW exists. A
//! second scan is seeded at each other mode, so a unimodal spectrum (every
//! parametric one) is searched exactly as before. (The numbers: that
//! example's table, limits off, the converged quadrature; the unit test
//! `prop_bimodal_sea_optimum_beats_a_brute_force_grid` builds a similar
//! sea of its own.)

use spamd_model::sea::DiscreteSea;

/// A peak of S smaller than this share of the largest is not a mode.
const MIN_MODE_SHARE: f64 = 0.1;

/// A peak is a mode of its own when S falls by at least this share of its
/// height on the way to every higher peak (its prominence): noise on a
/// measured spectrum's flank is not a mode.
const MIN_PROMINENCE_SHARE: f64 = 0.5;

/// Most extra modes seeded (the largest first).
const MAX_SECONDARY_MODES: usize = 2;

/// The component at the top of each mode of `sea` (S over the components
/// in frequency order) other than the mode that holds `primary`, largest
/// first, at most [`MAX_SECONDARY_MODES`].
pub(crate) fn secondary_modes(sea: &DiscreteSea, primary: usize) -> Vec<usize> {
    let s: Vec<f64> = sea
        .components
        .iter()
        .map(|c| {
            if c.density_m2_s_rad.is_finite() {
                c.density_m2_s_rad
            } else {
                0.0
            }
        })
        .collect();
    let n = s.len();
    if n < 3 || primary >= n {
        return Vec::new();
    }
    let top = s.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return Vec::new();
    }
    // The peak whose basin holds the primary component: uphill from it.
    let mut own = primary;
    loop {
        let left = own.checked_sub(1).filter(|&i| s[i] > s[own]);
        let right = Some(own + 1).filter(|&i| i < n && s[i] > s[own]);
        match (left, right) {
            (Some(l), Some(r)) => own = if s[l] >= s[r] { l } else { r },
            (Some(l), None) => own = l,
            (None, Some(r)) => own = r,
            (None, None) => break,
        }
    }
    // A flat top is one peak: the whole run of equal S around `own` is its
    // mode (equal samples of a table's flat segment, or its rounding).
    let (mut own_lo, mut own_hi) = (own, own);
    while own_lo > 0 && s[own_lo - 1] == s[own] {
        own_lo -= 1;
    }
    while own_hi + 1 < n && s[own_hi + 1] == s[own] {
        own_hi += 1;
    }
    let is_peak =
        |i: usize| (i == 0 || s[i] > s[i - 1]) && (i + 1 == n || s[i] >= s[i + 1]) && s[i] > 0.0;
    // The lowest S between peak i and the nearest higher S on one side
    // (to the end of the list where there is none).
    let valley = |i: usize, step: isize| {
        let mut lowest = s[i];
        let mut j = i as isize + step;
        while j >= 0 && (j as usize) < n {
            let v = s[j as usize];
            if v > s[i] {
                return lowest;
            }
            lowest = lowest.min(v);
            j += step;
        }
        // No higher S this side: no valley separates it from one there.
        f64::NEG_INFINITY
    };
    let mut modes: Vec<usize> = (0..n)
        .filter(|&i| !(own_lo..=own_hi).contains(&i) && is_peak(i) && s[i] >= MIN_MODE_SHARE * top)
        .filter(|&i| {
            // The higher of the two valleys to a higher peak is the col;
            // none on either side: the highest peak, a mode.
            let col = valley(i, -1).max(valley(i, 1));
            !col.is_finite() || s[i] - col >= MIN_PROMINENCE_SHARE * s[i]
        })
        .collect();
    modes.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    modes.truncate(MAX_SECONDARY_MODES);
    modes
}

#[cfg(test)]
mod tests {
    use super::*;
    use spamd_model::sea::{discretise, FrequencyGrid, Normalisation, Spectrum, TableSpectrum};

    fn sea(omega: Vec<f64>, s: Vec<f64>) -> DiscreteSea {
        let grid = FrequencyGrid::from_centres(&omega).unwrap();
        let t = TableSpectrum::new(omega, s).unwrap();
        discretise(&Spectrum::Table(t), &grid, Normalisation::AsIs).unwrap()
    }

    #[test]
    fn analytic_two_peaks_with_a_deep_valley_are_two_modes() {
        // Peaks at 0.5 (S = 2) and 1.0 (S = 1), valley 0.1 between.
        let d = sea(
            vec![0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2],
            vec![0.1, 1.0, 2.0, 1.0, 0.1, 0.1, 0.5, 1.0, 0.5, 0.1],
        );
        assert_eq!(secondary_modes(&d, 2), vec![7]);
        // Seeded from the smaller peak, the larger one is the other mode.
        assert_eq!(secondary_modes(&d, 7), vec![2]);
        // From the primary's flank the same: its own mode is uphill.
        assert_eq!(secondary_modes(&d, 3), vec![7]);
    }

    #[test]
    fn analytic_a_flat_top_is_one_mode() {
        // The top is flat over three components; seeded from any of them
        // there is no other mode.
        let d = sea(
            vec![0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
            vec![0.1, 1.0, 2.0, 2.0, 2.0, 1.0, 0.5, 0.1],
        );
        for primary in [2, 3, 4] {
            assert!(secondary_modes(&d, primary).is_empty(), "{primary}");
        }
    }

    #[test]
    fn analytic_unimodal_shoulders_and_small_peaks_are_not_modes() {
        // One peak with a shoulder bump (valley 0.9 of a 1.0 bump: not
        // prominent) and a far small peak (below a tenth of the top).
        let d = sea(
            vec![0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2],
            vec![0.5, 2.0, 1.5, 0.9, 1.0, 0.6, 0.01, 0.15, 0.01, 0.0],
        );
        assert!(
            secondary_modes(&d, 1).is_empty(),
            "{:?}",
            secondary_modes(&d, 1)
        );
    }
}
