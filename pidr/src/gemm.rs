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
