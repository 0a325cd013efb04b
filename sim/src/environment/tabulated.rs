//! Spectral sums tabulated on a grid: `L` processes that share a grid step, evaluated
//! together as the quintic Hermite interpolant of their sums (see the `spectral` module doc).
//!
//! | symbol | meaning |
//! |---|---|
//! | h | grid step \[s\]; nodes t_n = n h |
//! | u | grid coordinate t / h; cell floor(u), s = u - floor(u) |
//! | M | cells per chunk, [`CHUNK_CELLS`] |
//! | z_k | phasor of term k at a node, exp(i (omega_k t_n + phi_k)) |
//! | r_k | its rotation over one step, exp(i omega_k h) |
//!
//! Chunk c holds the cells c M .. c M + M - 1. Its first and last node are spectral sums; the
//! nodes between come from z_k <- z_k r_k, one complex multiplication per term and node, so
//! round-off grows by about one unit in the last place per node and every chunk starts afresh.

use super::chunks::Chunks;
use super::hermite::Quintic;
use super::spectral::Terms;

/// Cells per chunk, M.
pub const CHUNK_CELLS: usize = 64;

/// Largest grid coordinate the evaluation resolves (a cell index beyond it would lose the
/// position in the cell to rounding).
const MAX_GRID_COORDINATE: f64 = (1u64 << 52) as f64;

/// The cells of one chunk.
type Chunk<const L: usize> = Box<[Quintic<L>; CHUNK_CELLS]>;

/// `L` spectral sums on one grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated<const L: usize> {
    /// h \[s\].
    step_s: f64,
    /// 1 / h \[1/s\].
    inv_step: f64,
    /// The sums, one per lane.
    terms: [Terms; L],
    /// Per lane, (cos, sin) of omega_k h.
    rotor: [Vec<(f64, f64)>; L],
    /// The cells computed so far.
    chunks: Chunks<Chunk<L>>,
}

impl<const L: usize> Tabulated<L> {
    /// The sums `terms` on the grid of step `step_s` \[s\].
    pub fn new(step_s: f64, terms: [Terms; L]) -> Self {
        let rotor = std::array::from_fn(|l| {
            terms[l]
                .omega
                .iter()
                .map(|w| {
                    let (s, c) = (w * step_s).sin_cos();
                    (c, s)
                })
                .collect()
        });
        Self {
            step_s,
            inv_step: 1.0 / step_s,
            terms,
            rotor,
            chunks: Chunks::new(),
        }
    }

    /// The interpolant, its first and its second time derivative at `t` \[s\], each for
    /// every lane. A non-finite `t`, or one beyond 2^52 grid steps, gives NaN.
    #[inline]
    pub fn eval(&self, t: f64) -> [[f64; L]; 3] {
        // every path ends in the one polynomial evaluation below (a result merged from
        // several paths would go through memory)
        let u = t * self.inv_step;
        let held: Chunk<L>;
        let (cell, s) = if (0.0..MAX_GRID_COORDINATE).contains(&u) {
            // 0 <= u < 2^52: the cast is the floor, exactly
            let i = u as i64;
            let s = u - i as f64;
            let (c, j) = (i as usize / CHUNK_CELLS, i as usize % CHUNK_CELLS);
            match self.chunks.get(c, || self.chunk(c as i64)) {
                Some(cells) => (&cells[j], s),
                None => {
                    held = self.chunk(c as i64);
                    (&held[j], s)
                }
            }
        } else {
            let i = u.floor();
            if i.is_nan() || i.abs() >= MAX_GRID_COORDINATE {
                (&Quintic::ZERO, f64::NAN)
            } else {
                // a negative time: its chunk computed for this call
                let (i, m) = (i as i64, CHUNK_CELLS as i64);
                held = self.chunk(i.div_euclid(m));
                (&held[i.rem_euclid(m) as usize], u - i as f64)
            }
        };
        cell.jet(s)
    }

    /// Every lane's spectral sum at node `n`, each term's (cos, sin) of its phase pushed to
    /// `phasor` (one vector per lane).
    fn anchor(&self, n: i64, mut phasor: Option<&mut [Vec<(f64, f64)>; L]>) -> [[f64; 3]; L] {
        let t = n as f64 * self.step_s;
        std::array::from_fn(|l| match phasor.as_deref_mut() {
            Some(z) => self.terms[l].sum(t, |c, s| z[l].push((c, s))),
            None => self.terms[l].sum(t, |_, _| ()),
        })
    }

    /// The cells of chunk `c` (see the module doc).
    #[cold]
    #[inline(never)]
    fn chunk(&self, c: i64) -> Chunk<L> {
        let m = CHUNK_CELLS as i64;
        let mut phasor: [Vec<(f64, f64)>; L] =
            std::array::from_fn(|l| Vec::with_capacity(self.terms[l].omega.len()));
        let mut prev = self.anchor(c * m, Some(&mut phasor));
        let mut cells = Box::new([Quintic::ZERO; CHUNK_CELLS]);
        for (j, cell) in (1..=CHUNK_CELLS).zip(cells.iter_mut()) {
            let next = if j == CHUNK_CELLS {
                self.anchor(c * m + m, None)
            } else {
                std::array::from_fn(|l| {
                    let terms = &self.terms[l];
                    let mut out = [0.0; 3];
                    for ((z, r), w) in phasor[l].iter_mut().zip(&self.rotor[l]).zip(&terms.omega) {
                        let (c, s) = (z.0 * r.0 - z.1 * r.1, z.1 * r.0 + z.0 * r.1);
                        *z = (c, s);
                        out[0] += c;
                        out[1] -= w * s;
                        out[2] -= w * w * c;
                    }
                    out.map(|x| x * terms.amplitude)
                })
            };
            *cell = Quintic::between(&prev, &next, self.step_s);
            prev = next;
        }
        cells
    }
}
