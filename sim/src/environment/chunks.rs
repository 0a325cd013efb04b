//! A lazily filled, append-only table of chunks, readable from many threads without locks.
//!
//! | symbol | meaning |
//! |---|---|
//! | c | chunk index, 0, 1, 2, ... |
//! | b | bucket of chunk c: floor(log2(c + 1)); bucket b holds the 2^b chunks 2^b - 1 .. 2^(b+1) - 2 |
//! | B | number of buckets, [`BUCKETS`]: chunks 0 .. 2^B - 2 are stored |
//!
//! A chunk is computed by the caller's `fill` on first use and kept; a read of a stored chunk
//! is two atomic loads (the bucket's and the chunk's `OnceLock`). The buckets double in size,
//! so the table grows with the largest index asked for and needs no bound up front. A chunk
//! past the last bucket is computed on every use and not kept. Since `fill` is a pure function
//! of the index, what a reader sees never depends on the order or the thread of earlier reads.

use std::fmt;
use std::sync::OnceLock;

/// Number of buckets: chunks 0 ..= 2^16 - 2 are kept.
pub const BUCKETS: usize = 16;

/// The slots of one bucket, each a chunk once filled.
type Bucket<T> = Box<[OnceLock<Box<T>>]>;

/// The chunks of one table (see the module doc).
pub struct Chunks<T> {
    buckets: [OnceLock<Bucket<T>>; BUCKETS],
}

impl<T> Chunks<T> {
    /// An empty table.
    pub fn new() -> Self {
        Self {
            buckets: std::array::from_fn(|_| OnceLock::new()),
        }
    }

    /// The bucket of chunk `c` and its place there (bucket indices past the table included).
    #[inline]
    fn locate(c: usize) -> (usize, usize) {
        let k = c + 1;
        let b = (usize::BITS - 1 - k.leading_zeros()) as usize;
        (b, k - (1 << b))
    }

    /// `read` applied to chunk `c`, which `fill` computes if it is not stored yet (a chunk
    /// past the table is computed for this call only).
    #[inline]
    pub fn with<R>(&self, c: usize, fill: impl FnOnce() -> T, read: impl FnOnce(&T) -> R) -> R {
        let (b, off) = Self::locate(c);
        let Some(bucket) = self.buckets.get(b) else {
            return read(&fill());
        };
        let slots = bucket.get_or_init(|| (0..1usize << b).map(|_| OnceLock::new()).collect());
        read(slots[off].get_or_init(|| Box::new(fill())))
    }

    /// Number of chunks stored.
    pub fn stored(&self) -> usize {
        self.buckets
            .iter()
            .filter_map(OnceLock::get)
            .map(|s| s.iter().filter(|c| c.get().is_some()).count())
            .sum()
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
        for c in 0..5000 {
            let (b, off) = Chunks::<u8>::locate(c);
            assert_eq!((b, off), next, "chunk {c}");
            next = if off + 1 == 1 << b {
                (b + 1, 0)
            } else {
                (b, off + 1)
            };
        }
    }

    #[test]
    fn a_chunk_is_filled_once_and_one_past_the_table_every_time() {
        let t = Chunks::new();
        let calls = Cell::new(0);
        let fill = |c: usize| {
            calls.set(calls.get() + 1);
            c * 10
        };
        for _ in 0..3 {
            assert_eq!(t.with(7, || fill(7), |x| *x), 70);
        }
        assert_eq!((calls.get(), t.stored()), (1, 1));
        let past = (1 << BUCKETS) - 1;
        for _ in 0..2 {
            assert_eq!(t.with(past, || fill(past), |x| *x), past * 10);
        }
        assert_eq!((calls.get(), t.stored()), (3, 1));
        assert_eq!(t.clone().stored(), 0);
    }
}
