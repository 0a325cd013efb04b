//! The fused training pass: one candle [`CustomOp2`] computing the MLP on the data and
//! collocation rows together with the time tangent of the collocation rows, with a hand-written
//! backward pass. It computes the same function as [`crate::mlp::forward_graph`] (tested
//! against it, outputs and gradients).
//!
//! Rows of every activation buffer: data rows, collocation rows (together the "primal" rows)
//! and one tangent row per collocation row. Each layer is one matrix product over all rows (bias
//! only on primal rows), followed by one in-place pass applying ReLU and dropout to the primal
//! rows and the primal collocation rows' mask to the tangent rows. Because
//! a = relu(z) * keep * scale is positive exactly where the combined mask is non-zero, the
//! backward pass reads the mask back from the stored activations and stores no masks.
//!
//! The rows are split into [`PARTITIONS`] independent sub-batches (each with its share of data
//! and collocation rows) run side by side with `rayon::join`; their weight gradients are summed.
//! The split is fixed, so results do not depend on the number of threads. The first layer
//! (7 inputs) and its weight gradient are plain loops; the other products are candle's CPU gemm
//! through the `gemm` module (strided layouts, so transposes cost no copies).

use crate::gemm::{f32s, gemm, mat, mat_t};
use crate::layout::TIME_COLUMN;
use crate::mlp::{DropoutMasks, MlpShape};
use candle_core::{CpuStorage, CustomOp2, Layout, Result, Shape, Tensor};
use std::sync::{Arc, Mutex};

/// Number of row partitions of a step (one per core of the 2-core target machine).
pub(crate) const PARTITIONS: usize = 2;

/// The op of one training step (created per step: it holds the step's dropout masks and, after
/// the forward pass, the activations the backward pass needs).
pub(crate) struct FusedMlp {
    shape: MlpShape,
    n_data: usize,
    n_col: usize,
    time_scale: f32,
    masks: Arc<DropoutMasks>,
    cache: Mutex<Option<Vec<PartCache>>>,
}

/// One sub-batch: global data rows `data.0..data.1` and collocation rows `col.0..col.1`.
#[derive(Clone, Copy, Debug)]
struct Part {
    data: (usize, usize),
    col: (usize, usize),
}

impl Part {
    fn nd(&self) -> usize {
        self.data.1 - self.data.0
    }
    fn nc(&self) -> usize {
        self.col.1 - self.col.0
    }
    fn n_primal(&self) -> usize {
        self.nd() + self.nc()
    }
    fn n_rows(&self) -> usize {
        self.nd() + 2 * self.nc()
    }
}

struct PartCache {
    part: Part,
    /// Normalised inputs of the part's primal rows (n_primal x in).
    x0: Vec<f32>,
    /// Activations after each hidden layer (rows x width): primal rows, then tangent rows.
    acts: Vec<CpuStorage>,
}

fn lock_err<T>(_: T) -> candle_core::Error {
    candle_core::Error::Msg("fused MLP cache poisoned".into())
}

impl FusedMlp {
    pub(crate) fn new(
        shape: MlpShape,
        n_data: usize,
        n_col: usize,
        time_scale: f64,
        masks: Arc<DropoutMasks>,
    ) -> Self {
        Self {
            shape,
            n_data,
            n_col,
            time_scale: time_scale as f32,
            masks,
            cache: Mutex::new(None),
        }
    }

    fn parts(&self) -> Vec<Part> {
        let split = |n: usize, k: usize| (n * k / PARTITIONS, n * (k + 1) / PARTITIONS);
        (0..PARTITIONS)
            .map(|k| {
                let d = split(self.n_data, k);
                let c = split(self.n_col, k);
                Part {
                    data: d,
                    col: (self.n_data + c.0, self.n_data + c.1),
                }
            })
            .filter(|p| p.n_primal() > 0)
            .collect()
    }

    /// Keep flags of hidden layer `l` for the part's primal rows (data rows, then collocation).
    fn keep_rows<'a>(&'a self, l: usize, part: &Part) -> [&'a [u8]; 2] {
        let w = self.shape.hidden_width;
        let k = self.masks.layer(l);
        [
            &k[part.data.0 * w..part.data.1 * w],
            &k[part.col.0 * w..part.col.1 * w],
        ]
    }

    /// ReLU and dropout in place on the primal rows of `z` (adding `bias`); the combined mask of
    /// the primal collocation rows on the tangent rows.
    fn activate(&self, part: &Part, z: &mut [f32], bias: &[f32], keep: [&[u8]; 2]) {
        let w = self.shape.hidden_width;
        let scale = self.masks.scale;
        let (primal, tangent) = z.split_at_mut(part.n_primal() * w);
        let keep_iter = keep[0].chunks_exact(w).chain(keep[1].chunks_exact(w));
        for (row, keep_row) in primal.chunks_exact_mut(w).zip(keep_iter) {
            for ((x, &b), &k) in row.iter_mut().zip(bias).zip(keep_row) {
                let v = *x + b;
                *x = if v > 0.0 && k != 0 { v * scale } else { 0.0 };
            }
        }
        let col_primal = &primal[part.nd() * w..];
        for (trow, arow) in tangent.chunks_exact_mut(w).zip(col_primal.chunks_exact(w)) {
            for (t, &a) in trow.iter_mut().zip(arow) {
                *t = if a > 0.0 { *t * scale } else { 0.0 };
            }
        }
    }

    /// d loss / d activation -> d loss / d pre-activation in place (mask read from `act`);
    /// accumulates the bias gradient over the primal rows.
    fn deactivate(&self, part: &Part, da: &mut [f32], act: &[f32], db: &mut [f32]) {
        let w = self.shape.hidden_width;
        let np = part.n_primal();
        let scale = self.masks.scale;
        let (primal, tangent) = da.split_at_mut(np * w);
        for (drow, arow) in primal.chunks_exact_mut(w).zip(act.chunks_exact(w)) {
            for ((d, &a), g) in drow.iter_mut().zip(arow).zip(db.iter_mut()) {
                *d = if a > 0.0 { *d * scale } else { 0.0 };
                *g += *d;
            }
        }
        let col_act = &act[part.nd() * w..np * w];
        for (drow, arow) in tangent.chunks_exact_mut(w).zip(col_act.chunks_exact(w)) {
            for (d, &a) in drow.iter_mut().zip(arow) {
                *d = if a > 0.0 { *d * scale } else { 0.0 };
            }
        }
    }

    /// First hidden layer by hand: z = x W0 + b0 on the primal rows, time_scale * W0[t, :] on
    /// the tangent rows, then [`Self::activate`].
    fn first_layer(&self, part: &Part, x0: &[f32], p: &[f32], p0: usize) -> Vec<f32> {
        let sh = &self.shape;
        let (din, w) = (sh.input_dim, sh.hidden_width);
        let w0 = &p[p0 + sh.weight_offset(0)..][..din * w];
        let b0 = &p[p0 + sh.bias_offset(0)..][..w];
        let mut z = vec![0f32; part.n_rows() * w];
        let (primal, tangent) = z.split_at_mut(part.n_primal() * w);
        for (row, x) in primal.chunks_exact_mut(w).zip(x0.chunks_exact(din)) {
            for (c, &xc) in x.iter().enumerate() {
                for (zj, &wj) in row.iter_mut().zip(&w0[c * w..(c + 1) * w]) {
                    *zj += xc * wj;
                }
            }
        }
        let w_t = &w0[TIME_COLUMN * w..(TIME_COLUMN + 1) * w];
        for row in tangent.chunks_exact_mut(w) {
            for (t, &wt) in row.iter_mut().zip(w_t) {
                *t = wt * self.time_scale;
            }
        }
        self.activate(part, &mut z, b0, self.keep_rows(0, part));
        z
    }

    /// Forward pass of one part: (output rows: primal then tangent, cache).
    fn forward_part(
        &self,
        part: Part,
        s1: &CpuStorage,
        p0: usize,
        x: &[f32],
    ) -> Result<(Vec<f32>, PartCache)> {
        let sh = &self.shape;
        let din = sh.input_dim;
        let p = f32s(s1)?;
        let mut x0 = Vec::with_capacity(part.n_primal() * din);
        x0.extend_from_slice(&x[part.data.0 * din..part.data.1 * din]);
        x0.extend_from_slice(&x[part.col.0 * din..part.col.1 * din]);
        let nr = part.n_rows();
        let mut acts: Vec<CpuStorage> = Vec::with_capacity(sh.hidden_layers);
        acts.push(CpuStorage::F32(self.first_layer(&part, &x0, p, p0)));
        for l in 1..=sh.hidden_layers {
            let (fan_in, fan_out) = sh.layer_dims(l);
            let w_off = p0 + sh.weight_offset(l);
            let b_off = p0 + sh.bias_offset(l);
            let mut z = gemm(
                &acts[l - 1],
                &mat(nr, fan_in, 0),
                s1,
                &mat(fan_in, fan_out, w_off),
                (nr, fan_out, fan_in),
            )?;
            let bias = &p[b_off..b_off + fan_out];
            if l < sh.hidden_layers {
                self.activate(&part, &mut z, bias, self.keep_rows(l, &part));
                acts.push(CpuStorage::F32(z));
            } else {
                for row in z[..part.n_primal() * fan_out].chunks_exact_mut(fan_out) {
                    for (x, &b) in row.iter_mut().zip(bias) {
                        *x += b;
                    }
                }
                return Ok((z, PartCache { part, x0, acts }));
            }
        }
        candle_core::bail!("fused MLP: network has no output layer")
    }

    /// Backward pass of one part given d loss / d output rows `g` (primal then tangent);
    /// returns the part's gradient of the flat parameters.
    fn backward_part(
        &self,
        cache: &PartCache,
        p_cpu: &CpuStorage,
        p0: usize,
        g: Vec<f32>,
    ) -> Result<Vec<f32>> {
        let sh = &self.shape;
        let (din, w, dout) = (sh.input_dim, sh.hidden_width, sh.output_dim);
        let part = &cache.part;
        let (np, nr) = (part.n_primal(), part.n_rows());
        let mut grad = vec![0f32; sh.n_params()];
        let last = sh.hidden_layers;
        let b_off = sh.bias_offset(last);
        for row in g[..np * dout].chunks_exact(dout) {
            for (acc, &x) in grad[b_off..b_off + dout].iter_mut().zip(row) {
                *acc += x;
            }
        }
        let g = CpuStorage::F32(g);
        let w_off = sh.weight_offset(last);
        let dw = gemm(
            &cache.acts[last - 1],
            &mat_t(nr, w, 0),
            &g,
            &mat(nr, dout, 0),
            (w, dout, nr),
        )?;
        grad[w_off..w_off + w * dout].copy_from_slice(&dw);
        let mut da = gemm(
            &g,
            &mat(nr, dout, 0),
            p_cpu,
            &mat_t(w, dout, p0 + w_off),
            (nr, w, dout),
        )?;
        for l in (0..last).rev() {
            let act = f32s(&cache.acts[l])?;
            let (fan_in, fan_out) = sh.layer_dims(l);
            let b_off = sh.bias_offset(l);
            self.deactivate(part, &mut da, act, &mut grad[b_off..b_off + fan_out]);
            let w_off = sh.weight_offset(l);
            if l > 0 {
                let dz = CpuStorage::F32(da);
                let dw = gemm(
                    &cache.acts[l - 1],
                    &mat_t(nr, fan_in, 0),
                    &dz,
                    &mat(nr, fan_out, 0),
                    (fan_in, fan_out, nr),
                )?;
                grad[w_off..w_off + fan_in * fan_out].copy_from_slice(&dw);
                da = gemm(
                    &dz,
                    &mat(nr, fan_out, 0),
                    p_cpu,
                    &mat_t(fan_in, fan_out, p0 + w_off),
                    (nr, fan_in, fan_out),
                )?;
            } else {
                // dW0 = X0^T dZ0 on the primal rows, plus time_scale * (column sums of the
                // tangent rows' dZ0) on the time row
                let dw0 = &mut grad[w_off..w_off + din * fan_out];
                let (dz_primal, dz_tangent) = da.split_at(np * fan_out);
                for (x, dz) in cache
                    .x0
                    .chunks_exact(din)
                    .zip(dz_primal.chunks_exact(fan_out))
                {
                    for (c, &xc) in x.iter().enumerate() {
                        for (acc, &d) in dw0[c * fan_out..(c + 1) * fan_out].iter_mut().zip(dz) {
                            *acc += xc * d;
                        }
                    }
                }
                let row_t = &mut dw0[TIME_COLUMN * fan_out..(TIME_COLUMN + 1) * fan_out];
                let mut acc = vec![0f32; fan_out];
                for dz in dz_tangent.chunks_exact(fan_out) {
                    for (s, &d) in acc.iter_mut().zip(dz) {
                        *s += d;
                    }
                }
                for (r, s) in row_t.iter_mut().zip(acc) {
                    *r += s * self.time_scale;
                }
                break;
            }
        }
        Ok(grad)
    }

    /// Runs `f` on every part, two at a time side by side.
    fn each_part<T: Send>(
        &self,
        parts: &[Part],
        f: &(dyn Fn(usize, Part) -> Result<T> + Sync),
    ) -> Result<Vec<T>> {
        match parts {
            [a, b] => {
                let (ra, rb) = rayon::join(|| f(0, *a), || f(1, *b));
                Ok(vec![ra?, rb?])
            }
            _ => parts.iter().enumerate().map(|(i, p)| f(i, *p)).collect(),
        }
    }
}

impl CustomOp2 for FusedMlp {
    fn name(&self) -> &'static str {
        "pidr-fused-mlp"
    }

    /// `s1` = flat parameters (n_params), `s2` = normalised inputs of the primal rows
    /// (n_primal x in). Output: (n_rows x out): data outputs, collocation outputs, collocation
    /// time derivatives, all in normalised output units.
    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let sh = &self.shape;
        let (din, dout) = (sh.input_dim, sh.output_dim);
        let (nd, nc) = (self.n_data, self.n_col);
        let np = nd + nc;
        if l1.contiguous_offsets().is_none()
            || l1.shape().elem_count() != sh.n_params()
            || l2.dims() != [np, din]
            || l2.contiguous_offsets().is_none()
            || self.masks.rows != np
            || self.masks.width != sh.hidden_width
        {
            candle_core::bail!(
                "fused MLP: expected contiguous params ({}), inputs ({np}, {din}) and masks for \
                 {np} rows, got {:?}, {:?} and {} rows",
                sh.n_params(),
                l1.dims(),
                l2.dims(),
                self.masks.rows
            );
        }
        let x = &f32s(s2)?[l2.start_offset()..l2.start_offset() + np * din];
        let p0 = l1.start_offset();
        let parts = self.parts();
        let results = self.each_part(&parts, &|_, part| self.forward_part(part, s1, p0, x))?;
        let mut out = vec![0f32; (np + nc) * dout];
        let mut caches = Vec::with_capacity(results.len());
        for (y, cache) in results {
            let p = cache.part;
            let (a, b) = (p.nd() * dout, p.n_primal() * dout);
            out[p.data.0 * dout..p.data.1 * dout].copy_from_slice(&y[..a]);
            out[p.col.0 * dout..p.col.1 * dout].copy_from_slice(&y[a..b]);
            out[(p.col.0 + nc) * dout..(p.col.1 + nc) * dout].copy_from_slice(&y[b..]);
            caches.push(cache);
        }
        *self.cache.lock().map_err(lock_err)? = Some(caches);
        Ok((CpuStorage::F32(out), Shape::from((np + nc, dout))))
    }

    fn bwd(
        &self,
        params: &Tensor,
        _x: &Tensor,
        _res: &Tensor,
        grad_res: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>)> {
        let dout = self.shape.output_dim;
        let nc = self.n_col;
        let guard = self.cache.lock().map_err(lock_err)?;
        let Some(caches) = guard.as_ref() else {
            candle_core::bail!("fused MLP: backward before forward");
        };
        let g = grad_res.contiguous()?;
        let (g_storage, g_layout) = g.storage_and_layout();
        let candle_core::Storage::Cpu(g_cpu) = &*g_storage else {
            candle_core::bail!("fused MLP: CPU only");
        };
        let gs = &f32s(g_cpu)?[g_layout.start_offset()..];
        let (p_storage, p_layout) = params.storage_and_layout();
        let candle_core::Storage::Cpu(p_cpu) = &*p_storage else {
            candle_core::bail!("fused MLP: CPU only");
        };
        let p0 = p_layout.start_offset();
        let parts: Vec<Part> = caches.iter().map(|c| c.part).collect();
        let grads = self.each_part(&parts, &|i, p| {
            let mut g = Vec::with_capacity(p.n_rows() * dout);
            g.extend_from_slice(&gs[p.data.0 * dout..p.data.1 * dout]);
            g.extend_from_slice(&gs[p.col.0 * dout..p.col.1 * dout]);
            g.extend_from_slice(&gs[(p.col.0 + nc) * dout..(p.col.1 + nc) * dout]);
            self.backward_part(&caches[i], p_cpu, p0, g)
        })?;
        let mut grads = grads.into_iter();
        let mut total = grads
            .next()
            .unwrap_or_else(|| vec![0f32; self.shape.n_params()]);
        for g in grads {
            for (t, x) in total.iter_mut().zip(g) {
                *t += x;
            }
        }
        let grad = Tensor::from_vec(total, self.shape.n_params(), params.device())?;
        Ok((Some(grad), None))
    }
}

/// Runs the fused pass: returns (data outputs, collocation outputs, collocation derivatives) as
/// views of the op's single output.
///
/// # Errors
/// Candle errors (shapes, dtype other than f32).
pub(crate) fn forward_fused(
    shape: &MlpShape,
    params: &Tensor,
    x: &Tensor,
    n_data: usize,
    n_col: usize,
    masks: Arc<DropoutMasks>,
    time_scale: f64,
) -> Result<crate::mlp::NetOutput> {
    let op = FusedMlp::new(*shape, n_data, n_col, time_scale, masks);
    let out = params.apply_op2(x, op)?;
    let part = |start: usize, len: usize| -> Result<Option<Tensor>> {
        if len == 0 {
            Ok(None)
        } else {
            Ok(Some(out.narrow(0, start, len)?))
        }
    };
    Ok(crate::mlp::NetOutput {
        y_data: part(0, n_data)?,
        y_col: part(n_data, n_col)?,
        dy_col: part(n_data + n_col, n_col)?,
    })
}
