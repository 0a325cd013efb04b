//! Block-sparse 15x15 matrices made of 3x3 blocks, for the propagation hot path: F and
//! Phi - I have at most 11 nonzero blocks out of 25, so (I + A) P (I + A)^T costs about a third
//! of the dense product. Fixed capacity, no heap allocation.

use super::state::{ErrorMatrix, N};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Largest number of nonzero blocks (25 would be a dense 15x15).
pub const MAX_BLOCKS: usize = 25;

/// A 15x15 matrix stored as its nonzero 3x3 blocks, each at (first row, first column).
#[derive(Clone, Copy, Debug)]
pub struct BlockMatrix {
    blocks: [(usize, usize, Matrix3<f64>); MAX_BLOCKS],
    len: usize,
}

impl Default for BlockMatrix {
    fn default() -> Self {
        Self {
            blocks: [(0, 0, Matrix3::zeros()); MAX_BLOCKS],
            len: 0,
        }
    }
}

impl BlockMatrix {
    /// The nonzero blocks.
    pub fn blocks(&self) -> &[(usize, usize, Matrix3<f64>)] {
        &self.blocks[..self.len]
    }

    /// Adds `m` to the block at (`row`, `col`) (both multiples of 3 below 15).
    pub fn add(&mut self, row: usize, col: usize, m: &Matrix3<f64>) {
        if let Some(b) = self.blocks[..self.len]
            .iter_mut()
            .find(|b| b.0 == row && b.1 == col)
        {
            b.2 += m;
            return;
        }
        // at most 25 distinct 3x3 blocks exist in a 15x15 matrix, so this never overflows
        self.blocks[self.len] = (row, col, *m);
        self.len += 1;
    }

    /// The block at (`row`, `col`), if it is nonzero.
    pub fn block(&self, row: usize, col: usize) -> Option<&Matrix3<f64>> {
        self.blocks()
            .iter()
            .find(|b| b.0 == row && b.1 == col)
            .map(|b| &b.2)
    }

    /// Sets column `j` (0-2) of the block at (`row`, `col`) to `v`, adding the block if absent.
    pub fn set_block_column(&mut self, row: usize, col: usize, j: usize, v: &Vector3<f64>) {
        let mut m = self.block(row, col).copied().unwrap_or_else(Matrix3::zeros);
        let delta = v - m.column(j);
        m.fill(0.0);
        m.set_column(j, &delta);
        self.add(row, col, &m);
    }

    /// Every block times `s`.
    pub fn scaled(&self, s: f64) -> Self {
        let mut out = *self;
        for b in &mut out.blocks[..out.len] {
            b.2 *= s;
        }
        out
    }

    /// The sum `self + other`.
    pub fn plus(&self, other: &Self) -> Self {
        let mut out = *self;
        for (r, c, m) in other.blocks() {
            out.add(*r, *c, m);
        }
        out
    }

    /// The product `self * other`.
    pub fn times(&self, other: &Self) -> Self {
        let mut out = Self::default();
        for (r, k, a) in self.blocks() {
            for (k2, c, b) in other.blocks() {
                if k == k2 {
                    out.add(*r, *c, &(a * b));
                }
            }
        }
        out
    }

    /// The dense matrix.
    pub fn to_dense(&self) -> ErrorMatrix {
        let mut d = ErrorMatrix::zeros();
        for (r, c, m) in self.blocks() {
            let mut v = d.fixed_view_mut::<3, 3>(*r, *c);
            v += m;
        }
        d
    }

    /// (I + A) X (I + A)^T with A = `self`, through the nonzero blocks only.
    pub fn sandwich(&self, x: &ErrorMatrix) -> ErrorMatrix {
        // M = (I + A) X: block row r of M gains A_rc times block row c of X
        let mut m = *x;
        for (r, c, a) in self.blocks() {
            let rows = a * x.fixed_rows::<3>(*c);
            let mut target = m.fixed_rows_mut::<3>(*r);
            target += rows;
        }
        // M (I + A)^T: block column r gains block column c of M times A_rc^T
        let mut out = m;
        for (r, c, a) in self.blocks() {
            let cols = m.fixed_columns::<3>(*c) * a.transpose();
            let mut target = out.fixed_columns_mut::<3>(*r);
            target += cols;
        }
        out
    }
}

impl BlockMatrix {
    /// (I + A) X with A = `self`, for a 15 x K matrix X (the cross-covariance of the 15
    /// states with K states carried beside them).
    pub fn plus_identity_times<const K: usize>(
        &self,
        x: &SMatrix<f64, N, K>,
    ) -> SMatrix<f64, N, K> {
        let mut out = *x;
        for (r, c, a) in self.blocks() {
            let rows = a * x.fixed_rows::<3>(*c);
            let mut target = out.fixed_rows_mut::<3>(*r);
            target += rows;
        }
        out
    }
}

impl BlockMatrix {
    /// (I + A) D (I + A)^T with A = `self` and D block-diagonal with isotropic blocks
    /// `d[b] I` (block b at rows 3b..3b+3): only pairs of blocks sharing a column contribute
    /// to A D A^T, all 3x3 products.
    pub fn sandwich_isotropic(&self, d: &[f64; 5]) -> ErrorMatrix {
        let mut out = ErrorMatrix::zeros();
        for (b, v) in d.iter().enumerate() {
            for i in 0..3 {
                out[(3 * b + i, 3 * b + i)] = *v;
            }
        }
        for (r, c, a) in self.blocks() {
            let ad = a * d[*c / 3];
            // A D and D A^T
            let mut x = out.fixed_view_mut::<3, 3>(*r, *c);
            x += ad;
            let mut y = out.fixed_view_mut::<3, 3>(*c, *r);
            y += ad.transpose();
            // A D A^T: every block of A in the same column c
            for (r2, c2, a2) in self.blocks() {
                if c2 == c {
                    let mut z = out.fixed_view_mut::<3, 3>(*r, *r2);
                    z += ad * a2.transpose();
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> BlockMatrix {
        let mut a = BlockMatrix::default();
        a.add(0, 3, &Matrix3::identity());
        a.add(
            3,
            6,
            &Matrix3::new(0.0, -1.0, 2.0, 1.0, 0.0, -3.0, -2.0, 3.0, 0.0),
        );
        a.add(6, 12, &Matrix3::from_fn(|i, j| (i + 2 * j) as f64 * 0.1));
        a.add(3, 3, &(Matrix3::identity() * 0.5));
        a
    }

    #[test]
    fn sandwich_matches_the_dense_product() {
        let a = sample().scaled(0.01);
        let x = ErrorMatrix::from_fn(|i, j| {
            ((i * 7 + j * 3) % 11) as f64 + if i == j { 20.0 } else { 0.0 }
        });
        let x = (x + x.transpose()) * 0.5;
        let phi = ErrorMatrix::identity() + a.to_dense();
        let dense = phi * x * phi.transpose();
        assert!((a.sandwich(&x) - dense).abs().max() < 1e-12);
    }

    #[test]
    fn a_block_column_times_phi_matches_the_dense_product() {
        let a = sample().scaled(0.01);
        let x = SMatrix::<f64, N, 4>::from_fn(|i, j| ((i * 5 + j * 2) % 7) as f64 - 3.0);
        let phi = ErrorMatrix::identity() + a.to_dense();
        assert!((a.plus_identity_times(&x) - phi * x).abs().max() < 1e-12);
    }

    #[test]
    fn isotropic_sandwich_matches_the_dense_product() {
        let a = sample().scaled(0.01);
        let d = [1.0, 2.0, 3.0, 4.0, 5.0];
        let dense_d = ErrorMatrix::from_fn(|i, j| if i == j { d[i / 3] } else { 0.0 });
        let phi = ErrorMatrix::identity() + a.to_dense();
        let dense = phi * dense_d * phi.transpose();
        assert!((a.sandwich_isotropic(&d) - dense).abs().max() < 1e-12);
    }

    #[test]
    fn product_and_sum_match_dense() {
        let a = sample();
        let b = sample().scaled(-0.3);
        assert!(
            (a.times(&b).to_dense() - a.to_dense() * b.to_dense())
                .abs()
                .max()
                < 1e-12
        );
        assert!(
            (a.plus(&b).to_dense() - (a.to_dense() + b.to_dense()))
                .abs()
                .max()
                < 1e-12
        );
        // repeated adds accumulate in one block
        let mut c = BlockMatrix::default();
        c.add(0, 0, &Matrix3::identity());
        c.add(0, 0, &Matrix3::identity());
        assert_eq!(c.blocks().len(), 1);
        assert_eq!(c.to_dense()[(0, 0)], 2.0);
    }
}
