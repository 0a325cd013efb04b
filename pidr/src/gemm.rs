//! Plain CPU matrix products on f32 storage, shared by the fused training pass (`fused`) and
//! the inference rows of [`crate::mlp::InferenceWeights::forward_rows`]: row-major matrix
//! views into a flat buffer (plain or transposed, so transposes cost no copies) and candle's
//! CPU gemm ([`BackendStorage::matmul`] with strided layouts).

use candle_core::backend::BackendStorage;
use candle_core::{CpuStorage, Layout, Result};

/// The f32 values of a CPU storage (an error for any other dtype).
pub(crate) fn f32s(s: &CpuStorage) -> Result<&[f32]> {
    match s {
        CpuStorage::F32(v) => Ok(v),
        other => Err(candle_core::Error::UnsupportedDTypeForOp(
            other.dtype(),
            "fused MLP (f32 only)",
        )),
    }
}

/// The f32 values of a CPU storage, by value (an error for any other dtype).
fn into_f32s(s: CpuStorage) -> Result<Vec<f32>> {
    match s {
        CpuStorage::F32(v) => Ok(v),
        other => Err(candle_core::Error::UnsupportedDTypeForOp(
            other.dtype(),
            "fused MLP (f32 only)",
        )),
    }
}

/// Row-major (rows, cols) matrix starting at `offset` of its storage.
pub(crate) fn mat(rows: usize, cols: usize, offset: usize) -> Layout {
    Layout::new((rows, cols).into(), vec![cols, 1], offset)
}

/// Transpose view of a row-major (rows, cols) matrix at `offset`: shape (cols, rows).
pub(crate) fn mat_t(rows: usize, cols: usize, offset: usize) -> Layout {
    Layout::new((cols, rows).into(), vec![1, cols], offset)
}

/// C (m x n) = A (m x k) B (k x n) through candle's CPU gemm.
pub(crate) fn gemm(
    a: &CpuStorage,
    la: &Layout,
    b: &CpuStorage,
    lb: &Layout,
    (m, n, k): (usize, usize, usize),
) -> Result<Vec<f32>> {
    into_f32s(a.matmul(b, (1, m, n, k), la, lb)?)
}

// ---------------------------------------------------------------------------------------------
// Register-tiled products on host slices (the windowed network's training step)
// ---------------------------------------------------------------------------------------------

/// Rows of a register tile.
const TILE_ROWS: usize = 6;
/// Lanes of one vector (f32 in 256 bits).
const LANES: usize = 8;

/// The right factor B (k x n) of a product, packed into column panels: each panel holds
/// `width` columns (16, or 8 for a last panel of at most 8 columns; unused columns are zero)
/// of all k rows, row after row, so the kernel reads it front to back.
#[derive(Clone, Debug, Default)]
pub(crate) struct Packed {
    k: usize,
    n: usize,
    data: Vec<f32>,
}

impl Packed {
    /// Panels as (first column, width, offset in `data`).
    fn panels(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let full = self.n / (2 * LANES);
        let rest = self.n % (2 * LANES);
        let last = match rest {
            0 => None,
            r if r <= LANES => Some(LANES),
            _ => Some(2 * LANES),
        };
        (0..full)
            .map(|p| (2 * LANES * p, 2 * LANES))
            .chain(last.map(|w| (2 * LANES * full, w)))
            .scan(0, move |off, (j0, w)| {
                let here = *off;
                *off += w * self.k;
                Some((j0, w, here))
            })
    }

    fn len_for(k: usize, n: usize) -> usize {
        let full = n / (2 * LANES) * 2 * LANES;
        let rest = match n - full {
            0 => 0,
            r if r <= LANES => LANES,
            _ => 2 * LANES,
        };
        (full + rest) * k
    }

    /// Rows (k) and columns (n).
    pub(crate) fn dims(&self) -> (usize, usize) {
        (self.k, self.n)
    }

    /// Packs B given as `k` rows of at least `n` values each (B[kk][j] = rows[kk][j]), reusing
    /// the buffer.
    pub(crate) fn pack_rows<'a>(
        &mut self,
        rows: impl ExactSizeIterator<Item = &'a [f32]>,
        n: usize,
    ) {
        self.k = rows.len();
        self.n = n;
        let len = Self::len_for(self.k, n);
        self.data.clear();
        self.data.resize(len, 0.0);
        let panels: Vec<(usize, usize, usize)> = self.panels().collect();
        let k = self.k;
        for (kk, row) in rows.enumerate() {
            for &(j0, w, off) in &panels {
                let cols = (n - j0).min(w);
                self.data[off + kk * w..][..cols].copy_from_slice(&row[j0..j0 + cols]);
            }
        }
        debug_assert_eq!(k, self.k);
    }

    /// Packs B = W^T for W (n x k) row-major with row stride `ld` (B[kk][j] = W[j][kk]).
    pub(crate) fn pack_transposed(&mut self, w: &[f32], ld: usize, n: usize, k: usize) {
        self.k = k;
        self.n = n;
        let len = Self::len_for(k, n);
        self.data.clear();
        self.data.resize(len, 0.0);
        let panels: Vec<(usize, usize, usize)> = self.panels().collect();
        for (j0, width, off) in panels {
            let cols = (n - j0).min(width);
            for j in 0..cols {
                let src = &w[(j0 + j) * ld..][..k];
                for (kk, &v) in src.iter().enumerate() {
                    self.data[off + kk * width + j] = v;
                }
            }
        }
    }
}

/// The left factor of a product, as a list of row slices of a matrix A.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Lhs<'a> {
    /// op(A) = A: output row i is rows[i] (each at least k long).
    Rows(&'a [&'a [f32]]),
    /// op(A) = A^T: the contraction runs over the rows, output row i is column i of A.
    Cols(&'a [&'a [f32]]),
}

/// What the kernel does to each result before storing it.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Epilogue<'a> {
    /// Store the product.
    Plain,
    /// Add a bias per column.
    Bias(&'a [f32]),
    /// Add a bias per column, then ReLU.
    BiasRelu(&'a [f32]),
    /// Keep the product where the same element of the given matrix (rows of at least n values)
    /// is positive, else 0: the ReLU backward pass read from the stored activations.
    MaskPositive(&'a [&'a [f32]]),
}

/// Vector arithmetic of the kernel: 8 f32 lanes with fused multiply-add.
trait Lanes: Copy {
    type V: Copy;
    fn splat(self, x: f32) -> Self::V;
    fn fma(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    fn load(self, x: [f32; LANES]) -> Self::V;
    fn store(self, v: Self::V) -> [f32; LANES];
}

#[cfg(target_arch = "x86_64")]
impl Lanes for pulp::x86::V3 {
    type V = pulp::f32x8;
    #[inline(always)]
    fn splat(self, x: f32) -> Self::V {
        self.splat_f32x8(x)
    }
    #[inline(always)]
    fn fma(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        self.mul_add_f32x8(a, b, c)
    }
    #[inline(always)]
    fn load(self, x: [f32; LANES]) -> Self::V {
        pulp::cast(x)
    }
    #[inline(always)]
    fn store(self, v: Self::V) -> [f32; LANES] {
        pulp::cast(v)
    }
}

/// The same arithmetic lane by lane (`f32::mul_add` is fused too, so results are the same
/// bits as the vector path's).
#[derive(Clone, Copy)]
struct Portable;

impl Lanes for Portable {
    type V = [f32; LANES];
    #[inline(always)]
    fn splat(self, x: f32) -> Self::V {
        [x; LANES]
    }
    #[inline(always)]
    fn fma(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        std::array::from_fn(|i| a[i].mul_add(b[i], c[i]))
    }
    #[inline(always)]
    fn load(self, x: [f32; LANES]) -> Self::V {
        x
    }
    #[inline(always)]
    fn store(self, v: Self::V) -> [f32; LANES] {
        v
    }
}

/// One product C = op(A) B with its epilogue.
struct Product<'a> {
    c: &'a mut [f32],
    ldc: usize,
    lhs: Lhs<'a>,
    b: &'a Packed,
    m: usize,
    epilogue: Epilogue<'a>,
}

/// One tile: `R` output rows from `i0`, one panel of `NV` vectors from column `j0`.
#[inline(always)]
fn tile<L: Lanes, const R: usize, const NV: usize>(
    simd: L,
    p: &mut Product<'_>,
    i0: usize,
    (j0, panel): (usize, &[f32]),
) {
    let k = p.b.k;
    let zero = simd.splat(0.0);
    let mut acc = [[zero; NV]; R];
    let (bk, _) = pulp::as_arrays::<LANES, f32>(&panel[..k * NV * LANES]);
    match p.lhs {
        Lhs::Rows(rows) => {
            let a: [&[f32]; R] = std::array::from_fn(|r| &rows[i0 + r][..k]);
            for (kk, b) in bk.chunks_exact(NV).enumerate() {
                let b: [L::V; NV] = std::array::from_fn(|v| simd.load(b[v]));
                for r in 0..R {
                    let x = simd.splat(a[r][kk]);
                    for v in 0..NV {
                        acc[r][v] = simd.fma(x, b[v], acc[r][v]);
                    }
                }
            }
        }
        Lhs::Cols(rows) => {
            for (row, b) in rows[..k].iter().zip(bk.chunks_exact(NV)) {
                let b: [L::V; NV] = std::array::from_fn(|v| simd.load(b[v]));
                let a = &row[i0..i0 + R];
                for r in 0..R {
                    let x = simd.splat(a[r]);
                    for v in 0..NV {
                        acc[r][v] = simd.fma(x, b[v], acc[r][v]);
                    }
                }
            }
        }
    }
    let cols = (p.b.n - j0).min(NV * LANES);
    for (r, acc) in acc.iter().enumerate() {
        let i = i0 + r;
        let out = &mut p.c[i * p.ldc + j0..][..cols];
        for (v, a) in acc.iter().enumerate() {
            let vals = simd.store(*a);
            let lo = v * LANES;
            if lo >= cols {
                break;
            }
            let hi = (lo + LANES).min(cols);
            let dst = &mut out[lo..hi];
            let vals = &vals[..hi - lo];
            match p.epilogue {
                Epilogue::Plain => dst.copy_from_slice(vals),
                Epilogue::Bias(b) => {
                    for ((d, &x), &bj) in dst.iter_mut().zip(vals).zip(&b[j0 + lo..]) {
                        *d = x + bj;
                    }
                }
                Epilogue::BiasRelu(b) => {
                    for ((d, &x), &bj) in dst.iter_mut().zip(vals).zip(&b[j0 + lo..]) {
                        *d = (x + bj).max(0.0);
                    }
                }
                Epilogue::MaskPositive(act) => {
                    let act = &act[i][j0 + lo..j0 + hi];
                    for ((d, &x), &a) in dst.iter_mut().zip(vals).zip(act) {
                        *d = if a > 0.0 { x } else { 0.0 };
                    }
                }
            }
        }
    }
}

/// One tile of `r` (1..=6) rows and a panel of `width` (8 or 16) columns.
#[inline(always)]
fn tile_any<L: Lanes>(
    simd: L,
    p: &mut Product<'_>,
    (i0, r): (usize, usize),
    (j0, width, data): (usize, usize, &[f32]),
) {
    macro_rules! rows {
        ($nv:literal) => {
            match r {
                1 => tile::<L, 1, $nv>(simd, p, i0, (j0, data)),
                2 => tile::<L, 2, $nv>(simd, p, i0, (j0, data)),
                3 => tile::<L, 3, $nv>(simd, p, i0, (j0, data)),
                4 => tile::<L, 4, $nv>(simd, p, i0, (j0, data)),
                5 => tile::<L, 5, $nv>(simd, p, i0, (j0, data)),
                _ => tile::<L, TILE_ROWS, $nv>(simd, p, i0, (j0, data)),
            }
        };
    }
    if width == 2 * LANES {
        rows!(2)
    } else {
        rows!(1)
    }
}

/// The loop order: with op(A) = A, a tile's rows of A stay in L1 while every panel of B (a
/// weight matrix, in L2) passes by; with op(A) = A^T, one panel of B stays in L1 while the
/// tiles pass by.
#[inline(always)]
fn run<L: Lanes>(simd: L, mut p: Product<'_>) {
    let b = p.b;
    let m = p.m;
    let tiles =
        (0..m.div_ceil(TILE_ROWS)).map(|t| (t * TILE_ROWS, (m - t * TILE_ROWS).min(TILE_ROWS)));
    match p.lhs {
        Lhs::Rows(_) => {
            let panels: Vec<(usize, usize, usize)> = b.panels().collect();
            for tile in tiles {
                for &(j0, width, off) in &panels {
                    tile_any(
                        simd,
                        &mut p,
                        tile,
                        (j0, width, &b.data[off..off + width * b.k]),
                    );
                }
            }
        }
        Lhs::Cols(_) => {
            for (j0, width, off) in b.panels() {
                let data = &b.data[off..off + width * b.k];
                for tile in tiles.clone() {
                    tile_any(simd, &mut p, tile, (j0, width, data));
                }
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
struct WithV3<'a>(pulp::x86::V3, Product<'a>);

#[cfg(target_arch = "x86_64")]
impl pulp::WithSimd for WithV3<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        run(self.0, self.1);
    }
}

/// C (m x n, row stride `ldc`) = op(A) B, then the epilogue. Every element is one fused
/// multiply-add chain over k in order, so the result does not depend on the tiling or on the
/// CPU's vector width (AVX2 + FMA where the CPU has it, the same operations lane by lane
/// otherwise).
///
/// # Errors
/// When the factors' sizes do not match (an internal error).
pub(crate) fn matmul(
    c: &mut [f32],
    ldc: usize,
    lhs: Lhs<'_>,
    b: &Packed,
    m: usize,
    epilogue: Epilogue<'_>,
) -> Result<()> {
    let (k, n) = b.dims();
    let ok = match lhs {
        Lhs::Rows(rows) => rows.len() == m && rows.iter().all(|r| r.len() >= k),
        Lhs::Cols(rows) => rows.len() == k && rows.iter().all(|r| r.len() >= m),
    } && ldc >= n
        && (m == 0 || c.len() >= (m - 1) * ldc + n)
        && match epilogue {
            Epilogue::Plain => true,
            Epilogue::Bias(b) | Epilogue::BiasRelu(b) => b.len() >= n,
            Epilogue::MaskPositive(a) => a.len() >= m && a.iter().all(|r| r.len() >= n),
        };
    if !ok {
        candle_core::bail!("matmul: factors of ({m} x {k}) by ({k} x {n}) do not fit");
    }
    let p = Product {
        c,
        ldc,
        lhs,
        b,
        m,
        epilogue,
    };
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        pulp::Simd::vectorize(simd, WithV3(simd, p));
        return Ok(());
    }
    run(Portable, p);
    Ok(())
}

/// The portable path of [`matmul`] (tests compare it bit for bit with the vector path).
#[cfg(test)]
pub(crate) fn matmul_portable(
    c: &mut [f32],
    ldc: usize,
    lhs: Lhs<'_>,
    b: &Packed,
    m: usize,
    epilogue: Epilogue<'_>,
) {
    run(
        Portable,
        Product {
            c,
            ldc,
            lhs,
            b,
            m,
            epilogue,
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(n: usize, seed: usize) -> Vec<f32> {
        (0..n)
            .map(|i| ((i * 37 + seed * 11) % 101) as f32 / 50.0 - 1.0)
            .collect()
    }

    /// Sizes with every row and column remainder: full tiles, 1..5 leftover rows, an 8-wide
    /// and a 16-wide last panel.
    const SIZES: [(usize, usize, usize); 6] = [
        (13, 7, 5),
        (6, 16, 3),
        (20, 40, 9),
        (7, 6, 128),
        (1, 33, 2),
        (48, 128, 17),
    ];

    #[test]
    fn products_match_the_definition_and_the_portable_path_bit_for_bit() {
        for (m, n, k) in SIZES {
            let a = values(m * k, 1);
            let b = values(k * n, 2);
            let bias = values(n, 3);
            let act = values(m * n, 4);
            let a_rows: Vec<&[f32]> = a.chunks_exact(k).collect();
            let b_rows: Vec<&[f32]> = b.chunks_exact(n).collect();
            let act_rows: Vec<&[f32]> = act.chunks_exact(n).collect();
            let mut pb = Packed::default();
            pb.pack_rows(b_rows.iter().copied(), n);
            // A^T stored as (k x m) rows: at[kk][i] = a[i][kk]
            let at: Vec<f32> = (0..k * m).map(|x| a[(x % m) * k + x / m]).collect();
            let at_rows: Vec<&[f32]> = at.chunks_exact(m).collect();
            let epilogues = [
                Epilogue::Plain,
                Epilogue::Bias(&bias),
                Epilogue::BiasRelu(&bias),
                Epilogue::MaskPositive(&act_rows),
            ];
            for (e, epilogue) in epilogues.into_iter().enumerate() {
                for lhs in [Lhs::Rows(&a_rows), Lhs::Cols(&at_rows)] {
                    let mut c = vec![f32::NAN; m * n];
                    matmul(&mut c, n, lhs, &pb, m, epilogue).unwrap();
                    let mut d = vec![f32::NAN; m * n];
                    matmul_portable(&mut d, n, lhs, &pb, m, epilogue);
                    assert_eq!(
                        c.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                        d.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                        "({m}, {n}, {k}) epilogue {e}"
                    );
                    for i in 0..m {
                        for j in 0..n {
                            let mut s = (0..k)
                                .map(|kk| f64::from(a[i * k + kk]) * f64::from(b[kk * n + j]))
                                .sum::<f64>();
                            match epilogue {
                                Epilogue::Plain => {}
                                Epilogue::Bias(b) => s += f64::from(b[j]),
                                Epilogue::BiasRelu(b) => s = (s + f64::from(b[j])).max(0.0),
                                Epilogue::MaskPositive(_) => {
                                    if act[i * n + j] <= 0.0 {
                                        s = 0.0;
                                    }
                                }
                            }
                            // f32 rounding of k products of magnitude <= 1
                            let tol = 1e-6 * (k as f64 + 1.0);
                            assert!((f64::from(c[i * n + j]) - s).abs() < tol, "{i} {j}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_transposed_pack_is_the_transpose() {
        let (n, k) = (21, 10);
        let w = values(n * k, 5);
        let mut t = Packed::default();
        t.pack_transposed(&w, k, n, k);
        let wt: Vec<f32> = (0..k * n).map(|x| w[(x % n) * k + x / n]).collect();
        let mut r = Packed::default();
        r.pack_rows(wt.chunks_exact(n), n);
        assert_eq!((t.dims(), &t.data), (r.dims(), &r.data));
    }

    #[test]
    fn mismatched_factors_are_errors() {
        let a = values(12, 1);
        let rows: Vec<&[f32]> = a.chunks_exact(4).collect();
        let mut b = Packed::default();
        b.pack_rows(a.chunks_exact(3), 3);
        let mut c = vec![0.0; 9];
        // A rows have 4 values, B has 4 rows: fine; a C too short is refused
        assert!(matmul(&mut c, 3, Lhs::Rows(&rows), &b, 3, Epilogue::Plain).is_ok());
        assert!(matmul(&mut c[..5], 3, Lhs::Rows(&rows), &b, 3, Epilogue::Plain).is_err());
        assert!(matmul(&mut c, 3, Lhs::Cols(&rows), &b, 3, Epilogue::Plain).is_err());
    }
}
