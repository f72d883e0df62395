//! Planning: a study becomes a flat, ordered list of independent cases. The
//! plan is made on one thread and is the same on every machine, so case
//! indices identify work across runs, resumes and shards.

use crate::domain::Study;
use crate::wire::StudyKind;

/// What one case computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Item {
    /// Hydrodynamic coefficients.
    Hydro,
    /// Evaluate `Study::designs[i]`.
    Design(usize),
    /// Optimise K and B at this tether length, m.
    Tether(f64),
    /// Optimise K, B and L.
    Optimum,
    /// Optimise K, B and L for sea state `s` of `Study::sea_states`
    /// (row-major in (Hs, T)).
    SeaState(usize),
    /// Time-domain check of `Study::designs[design]` (`None`: the
    /// frequency-domain optimum) at `TimeDomainStudy::amplitudes_m[amplitude]`.
    TimeDomain {
        /// Design index, or `None` for the optimum.
        design: Option<usize>,
        /// Amplitude index.
        amplitude: usize,
    },
}

/// One unit of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Position in the plan: the identity of the case.
    pub index: usize,
    /// Index into `Study::variants`.
    pub variant: usize,
    /// Index into `Study::frequencies_rad_s`.
    pub omega_index: usize,
    /// Wave frequency, rad/s.
    pub omega_rad_s: f64,
    /// What to compute.
    pub item: Item,
}

/// All cases of `study`: variant-major, then frequency, then design or
/// tether length.
pub fn plan(study: &Study) -> Vec<Case> {
    let items: Vec<Item> = match study.kind {
        StudyKind::Hydro => vec![Item::Hydro],
        StudyKind::Evaluate => (0..study.designs.len()).map(Item::Design).collect(),
        StudyKind::TetherSweep => study
            .tether_lengths_m
            .iter()
            .map(|&l| Item::Tether(l))
            .collect(),
        // A design sweep scored by annual energy: cases per sea state.
        StudyKind::DesignSweep if study.sea_states.is_some() => {
            return crate::execute_sea::plan(study)
        }
        StudyKind::FrequencySweep | StudyKind::DesignSweep => vec![Item::Optimum],
        StudyKind::SeaStates => return crate::execute_sea::plan(study),
        StudyKind::TimeDomainCheck => crate::execute_time_domain::items(study),
    };
    let mut cases = Vec::new();
    for v in 0..study.variants.len() {
        for (w, &omega) in study.frequencies_rad_s.iter().enumerate() {
            for &item in &items {
                cases.push(Case {
                    index: cases.len(),
                    variant: v,
                    omega_index: w,
                    omega_rad_s: omega,
                    item,
                });
            }
        }
    }
    cases
}

/// A deterministic 1/N of the cases: shard `k` of `n` (1-based) takes the
/// cases whose index is congruent to k - 1 modulo n, which balances the
/// work of every shard across variants and frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with 1 <= K <= N.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--shard: expected K/N with 1 <= K <= N, got {text:?}");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// True if this shard owns case `index`.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }
}
