//! A lazily filled, append-only table of chunks, readable from many threads without locks.
//!
//! | symbol | meaning |
//! |---|---|
//! | c | chunk index, 0, 1, 2, ... |
//! | F | chunks in the first slots, [`FIRST`], allocated with the table |
//! | b | bucket of chunk c >= F: floor(log2(floor(c / F))); bucket b holds the F 2^b chunks from F 2^b |
//! | B | number of buckets, [`BUCKETS`]: chunks below F 2^B are stored |
//!
//! A chunk is computed by the caller's `fill` on first use and kept. A read of one of the
//! first F chunks is one atomic load (its slot's `OnceLock`), of a later one two (its bucket's
//! too). The buckets double in size, allocated on first use, so the table grows with the
//! largest index asked for and needs no bound up front. A chunk past the last bucket is not
//! kept (the caller computes it for each use). Since `fill` is a pure function
//! of the index, what a reader sees never depends on the order or the thread of earlier reads.

use std::fmt;
use std::sync::OnceLock;

/// Chunks in the first slots (with 64 cells of h = 5 s / 32 per chunk, the first 2.8 hours of
/// the speed fluctuation).
pub const FIRST: usize = 1024;
/// Number of buckets after the first slots: chunks below F 2^10, about a million, are kept
/// (the largest bucket has 2^19 slots, 12 MiB).
pub const BUCKETS: usize = 10;

/// The slots of one bucket, each a chunk once filled.
type Bucket<T> = Box<[OnceLock<T>]>;

/// The chunks of one table (see the module doc).
pub struct Chunks<T> {
    first: Bucket<T>,
    buckets: [OnceLock<Bucket<T>>; BUCKETS],
}

impl<T> Chunks<T> {
    /// An empty table.
    pub fn new() -> Self {
        Self {
            first: (0..FIRST).map(|_| OnceLock::new()).collect(),
            buckets: std::array::from_fn(|_| OnceLock::new()),
        }
    }

    /// The bucket of chunk `c` >= F and its place there (bucket indices past the table
    /// included).
    #[inline]
    fn locate(c: usize) -> (usize, usize) {
        let k = c / FIRST;
        let b = (usize::BITS - 1 - k.leading_zeros()) as usize;
        (b, c - (FIRST << b))
    }

    /// Chunk `c`, which `fill` computes if it is not stored yet; `None` past the table (the
    /// caller computes such a chunk itself). A chunk is kept in its slot, so a large one is
    /// best a `Box`.
    #[inline]
    pub fn get(&self, c: usize, fill: impl FnOnce() -> T) -> Option<&T> {
        if let Some(slot) = self.first.get(c) {
            return Some(slot.get_or_init(fill));
        }
        self.get_later(c, fill)
    }

    /// [`Self::get`] past the first slots.
    #[cold]
    #[inline(never)]
    fn get_later(&self, c: usize, fill: impl FnOnce() -> T) -> Option<&T> {
        let (b, off) = Self::locate(c);
        let bucket = self.buckets.get(b)?;
        let slots = bucket.get_or_init(|| (0..FIRST << b).map(|_| OnceLock::new()).collect());
        Some(slots[off].get_or_init(fill))
    }

    /// Number of chunks stored.
    pub fn stored(&self) -> usize {
        let filled = |s: &Bucket<T>| s.iter().filter(|c| c.get().is_some()).count();
        filled(&self.first)
            + self
                .buckets
                .iter()
                .filter_map(OnceLock::get)
                .map(filled)
                .sum::<usize>()
    }
}

impl<T> Default for Chunks<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// A clone is empty: the table is a cache of a pure function of the chunk index.
impl<T> Clone for Chunks<T> {
    fn clone(&self) -> Self {
        Self::new()
    }
}

/// Two tables are always equal: each is a cache of a function that its owner defines.
impl<T> PartialEq for Chunks<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<T> fmt::Debug for Chunks<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Chunks")
            .field("stored", &self.stored())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn buckets_tile_the_chunk_indices_without_gaps() {
        let mut next = (0, 0);
        for c in FIRST..FIRST * 20 {
            let (b, off) = Chunks::<u8>::locate(c);
            assert_eq!((b, off), next, "chunk {c}");
            next = if off + 1 == FIRST << b {
                (b + 1, 0)
            } else {
                (b, off + 1)
            };
        }
    }

    #[test]
    fn a_chunk_is_filled_once_and_one_past_the_table_never() {
        let t = Chunks::new();
        let calls = Cell::new(0);
        let fill = |c: usize| {
            calls.set(calls.get() + 1);
            c * 10
        };
        for c in [7, FIRST + 5] {
            for _ in 0..3 {
                assert_eq!(t.get(c, || fill(c)), Some(&(c * 10)));
            }
        }
        assert_eq!((calls.get(), t.stored()), (2, 2));
        let past = FIRST << BUCKETS;
        assert_eq!(t.get(past - 1, || fill(past - 1)), Some(&((past - 1) * 10)));
        assert_eq!((calls.get(), t.stored()), (3, 3));
        assert_eq!(t.get(past, || fill(past)), None);
        assert_eq!((calls.get(), t.stored()), (3, 3));
        assert_eq!(t.clone().stored(), 0);
    }
}
