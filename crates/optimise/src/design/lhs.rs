//! Latin hypercubes from a seeded ChaCha8 stream.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` points of [0, 1)^dims, one in each of the n strata of every
/// coordinate, jittered inside its stratum; stream `lane` of `seed`.
pub(super) fn latin_hypercube(seed: u64, lane: usize, n: usize, dims: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(lane as u64);
    let mut points = vec![vec![0.0; dims]; n];
    let mut strata: Vec<usize> = (0..n).collect();
    for d in 0..dims {
        strata.shuffle(&mut rng);
        for (p, &s) in points.iter_mut().zip(&strata) {
            let jitter: f64 = rng.random();
            p[d] = (s as f64 + jitter) / n as f64;
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every coordinate has exactly one point per stratum.
    #[test]
    fn analytic_latin_hypercube_fills_every_stratum_once() {
        let n = 17;
        let pts = latin_hypercube(7, 3, n, 4);
        for d in 0..4 {
            let mut seen = vec![false; n];
            for p in &pts {
                assert!((0.0..1.0).contains(&p[d]));
                let s = (p[d] * n as f64).floor() as usize;
                assert!(!seen[s], "stratum {s} of dimension {d} twice");
                seen[s] = true;
            }
        }
    }

    /// Lanes and seeds give different designs; the same ones give the same.
    #[test]
    fn regress_latin_hypercube_is_keyed_by_seed_and_lane() {
        let a = latin_hypercube(1, 0, 8, 3);
        assert_eq!(a, latin_hypercube(1, 0, 8, 3));
        assert_ne!(a, latin_hypercube(1, 1, 8, 3));
        assert_ne!(a, latin_hypercube(2, 0, 8, 3));
    }
}
