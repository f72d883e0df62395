//! Results that several cases of a run share (the generic counterpart's
//! optimum of designs that differ only in what the generic buoy does not
//! see), computed once per distinct input by the first case that needs it,
//! on the run's rayon pool, and dropped after the last case the run
//! planned for it.
//!
//! The key of a result is the SHA-256 of the CBOR encoding of every input
//! it depends on ([`MemoKey::of`]), cut to 128 bits. CBOR writes an `f64`
//! in the narrowest width that holds it exactly (so `-0.0` and each
//! infinity stay themselves) and delimits every field, so the encodings of
//! two inputs are equal exactly when every input is bit for bit the same,
//! and a field added to an input type later is in the key without anyone
//! remembering it; two different encodings share a digest with a
//! probability below 1e-24 for the 1e7 cases a study may have. A shared
//! result is then the one the case would have computed itself, whatever the
//! thread count, the scheduling or the shard. (The keys were the inputs'
//! `Debug` text, equally exact, until formatting a design sweep's 60,000
//! keys in decimal took a tenth of its run and holding them 90 MB.)

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use sha2::{Digest, Sha256};

/// The exact inputs of a shared result, as a digest (see the module
/// documentation); a key whose inputs do not encode is shared with nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct MemoKey(Option<[u8; 16]>);

impl MemoKey {
    /// The key of a result computed from `inputs` (a tuple of everything it
    /// reads) and nothing else.
    pub fn of(inputs: impl serde::Serialize) -> Self {
        let mut hasher = DigestWriter(Sha256::new());
        let encoded = ciborium::into_writer(&inputs, &mut hasher).is_ok();
        let digest = hasher.0.finalize();
        let mut key = [0; 16];
        key.copy_from_slice(&digest[..16]);
        Self(encoded.then_some(key))
    }

    /// False for a key that must not be shared.
    fn shareable(&self) -> bool {
        self.0.is_some()
    }
}

/// Feeds an encoding to a digest as it is written, without holding it.
struct DigestWriter(Sha256);

impl std::io::Write for DigestWriter {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.update(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The memo's map: its keys are digests, none from an adversary.
type Slots<V> = HashMap<MemoKey, Slot<V>, foldhash::fast::RandomState>;

/// One shared result and the planned cases that have not taken it yet.
struct Slot<V> {
    /// Planned uses not yet made.
    pending: usize,
    /// The result, set by the first use.
    cell: Arc<OnceLock<V>>,
}

/// Results shared by the cases of a run, by key. Only keys the run planned
/// for at least two cases are kept; any other key is computed where it is
/// asked for, as without a memo ([`Memo::default`] shares nothing).
pub(crate) struct Memo<V> {
    slots: Mutex<Slots<V>>,
    computed: AtomicUsize,
}

impl<V> Default for Memo<V> {
    fn default() -> Self {
        Self {
            slots: Mutex::new(Slots::default()),
            computed: AtomicUsize::new(0),
        }
    }
}

impl<V: Clone> Memo<V> {
    /// A memo for the planned uses `keys` (one key per use, in any order).
    pub fn expecting(keys: impl IntoIterator<Item = MemoKey>) -> Self {
        let mut counts: HashMap<MemoKey, usize, foldhash::fast::RandomState> = HashMap::default();
        for k in keys.into_iter().filter(MemoKey::shareable) {
            *counts.entry(k).or_default() += 1;
        }
        let slots = counts
            .into_iter()
            .filter(|(_, n)| *n >= 2)
            .map(|(k, pending)| {
                let cell = Arc::new(OnceLock::new());
                (k, Slot { pending, cell })
            })
            .collect();
        Self {
            slots: Mutex::new(slots),
            computed: AtomicUsize::new(0),
        }
    }

    /// The result of `key`: computed by `compute` at its first use (a use
    /// of the same key meanwhile waits for it), shared by the others, and
    /// dropped from the memo at its last planned use. `compute` must not
    /// wait on rayon work (a worker waiting here could steal a case that
    /// waits for the same key).
    pub fn get(&self, key: MemoKey, compute: impl FnOnce() -> V) -> V {
        let cell = {
            let mut slots = self.slots.lock().unwrap_or_else(|e| e.into_inner());
            match slots.get_mut(&key) {
                None => None,
                Some(slot) => {
                    slot.pending = slot.pending.saturating_sub(1);
                    let cell = slot.cell.clone();
                    if slot.pending == 0 {
                        slots.remove(&key);
                    }
                    Some(cell)
                }
            }
        };
        let counted = || {
            self.computed.fetch_add(1, Ordering::Relaxed);
            compute()
        };
        match cell {
            None => counted(),
            Some(cell) => cell.get_or_init(counted).clone(),
        }
    }

    /// How many results were computed (shared or not).
    #[cfg(test)]
    pub fn computed(&self) -> usize {
        self.computed.load(Ordering::Relaxed)
    }

    /// Keys still held (planned uses not yet made).
    #[cfg(test)]
    pub fn held(&self) -> usize {
        self.slots.lock().unwrap_or_else(|e| e.into_inner()).len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rayon::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any multiset of keys, used in parallel: each distinct key is
        /// computed once, every use gets its own key's value, and nothing
        /// is held after the last planned use.
        #[test]
        fn prop_memo_computes_each_key_once(keys in prop::collection::vec(0u8..12, 0..200)) {
            let memo = Memo::expecting(keys.iter().map(MemoKey::of));
            let got: Vec<u64> = keys
                .par_iter()
                .map(|k| memo.get(MemoKey::of(k), || u64::from(*k) * 7))
                .collect();
            let distinct: std::collections::HashSet<_> = keys.iter().collect();
            prop_assert_eq!(memo.computed(), distinct.len());
            prop_assert!(got.iter().zip(&keys).all(|(g, k)| *g == u64::from(*k) * 7));
            prop_assert_eq!(memo.held(), 0);
        }
    }

    /// A key the run did not plan for, or planned once, is computed where
    /// it is asked for and not kept; the default memo shares nothing.
    #[test]
    fn regress_memo_unplanned_keys_not_kept() {
        let memo = Memo::expecting([MemoKey::of(1), MemoKey::of(2), MemoKey::of(2)]);
        assert_eq!(memo.held(), 1);
        assert_eq!(memo.get(MemoKey::of(1), || 10), 10);
        assert_eq!(memo.get(MemoKey::of(3), || 30), 30);
        assert_eq!(memo.get(MemoKey::of(3), || 31), 31);
        assert_eq!(memo.computed(), 3);
        let none = Memo::default();
        assert_eq!(
            none.get(MemoKey::of(1), || 1) + none.get(MemoKey::of(1), || 1),
            2
        );
        assert_eq!(none.computed(), 2);
    }

    /// Keys are exact: values one ulp apart, zeros of either sign, the
    /// infinities and the largest number are different inputs.
    #[test]
    fn regress_memo_key_exact_bits() {
        let x = 0.1_f64;
        assert_ne!(MemoKey::of(x), MemoKey::of(f64::from_bits(x.to_bits() + 1)));
        assert_ne!(MemoKey::of(0.0_f64), MemoKey::of(-0.0_f64));
        assert_ne!(MemoKey::of(f64::INFINITY), MemoKey::of(f64::NEG_INFINITY));
        assert_ne!(MemoKey::of(f64::INFINITY), MemoKey::of(f64::MAX));
        assert_ne!(
            MemoKey::of((Some(1.0_f64), 2)),
            MemoKey::of((None::<f64>, 2))
        );
        assert_eq!(MemoKey::of((x, 2)), MemoKey::of((0.1_f64, 2)));
    }
}
