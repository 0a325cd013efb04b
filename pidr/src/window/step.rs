//! The windowed network's loss and gradient on host buffers: the forward pass of a batch's
//! labelled rows and physics-pair rows, the Gaussian NLL and strapdown physics heads, and a
//! hand-written backward pass. The fast path of the candle graph [`super::train`] keeps as its
//! reference (tested against it: loss and gradient).
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | X | normalised feature rows: the batch's labelled rows, then its pairs' a rows, then their b rows |
//! | A_l, Z_l | activation and pre-activation of layer l (A_-1 = X); A_l = relu(Z_l) on hidden layers |
//! | O | the output rows: mu (3) and raw log-variance s~ (3); s = clamp(s~, -12, 8) |
//! | dZ_l | d total / d Z_l; dZ_l = (dA_l) 1[A_l > 0] on hidden layers |
//! | n_d, n_p | labelled rows and pairs of the whole batch (the means' denominators) |
//!
//! # Heads
//!
//! Data: total += lambda_d / (2 n_d) sum_rows sum_c ((y - mu)^2 e^-s + s), so
//! d/d mu = -lambda_d / n_d (y - mu) e^-s and d/d s~ = lambda_d / (2 n_d) (1 - (y - mu)^2 e^-s)
//! inside the clamp (half of it on a bound, as candle's clamp; 0 outside).
//! Physics: v = m + sd mu, r = C_b v_b - C_a v_a - Delta v, total += lambda_p / (sigma_p^2 n_p)
//! sum_pairs |r|^2, so d/d v_b = 2 k C_b^T r and d/d v_a = -2 k C_a^T r, k = lambda_p /
//! (sigma_p^2 n_p). The heads run in f64 on the f32 outputs.
//!
//! # Order of the arithmetic
//!
//! The batch is split into [`PARTITIONS`] fixed halves (labelled rows and pairs each), run
//! side by side with `rayon::join`; each half's products go through [`crate::gemm::matmul`]
//! (one fused multiply-add chain per element) and the halves' gradients are added in order.
//! Nothing depends on the number of threads.

use crate::error::{CandleContext, Error, Result};
use crate::fused::PARTITIONS;
use crate::gemm::{matmul, Epilogue, Lhs, Packed};
use crate::mlp::MlpShape;

/// Outputs per row (mean and log-variance, 3 each).
const OUT: usize = super::train::OUTPUT_DIM;

/// The normalised training examples on the host (f32, row-major).
#[derive(Clone, Debug)]
pub(crate) struct TrainingSet {
    /// Features per row.
    pub d: usize,
    /// Labelled rows (n_labelled x d) and their normalised GT velocities (n_labelled x 3).
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    /// Pair rows at a and at b (n_pairs x d each).
    pub xa: Vec<f32>,
    pub xb: Vec<f32>,
    /// Attitudes C_b^n at a and at b (n_pairs x 9, row-major), velocity change (n_pairs x 3).
    pub ca: Vec<f32>,
    pub cb: Vec<f32>,
    pub dv: Vec<f32>,
    /// Velocity normalisation [m/s].
    pub v_mean: [f32; 3],
    pub v_std: [f32; 3],
}

/// The weights of the loss.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Objective {
    /// lambda_d.
    pub data_weight: f64,
    /// lambda_p.
    pub physics_weight: f64,
    /// sigma_p [m/s].
    pub physics_scale_mps: f64,
}

/// Loss values of one batch (f64).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BatchLoss {
    /// lambda_d L_d + lambda_p L_p.
    pub total: f64,
    /// L_d.
    pub data: f64,
    /// L_p (0 without pairs).
    pub physics: f64,
}

/// Reusable buffers of one partition.
#[derive(Debug, Default)]
struct Scratch {
    acts: Vec<Vec<f32>>,
    out: Vec<f32>,
    dz: Vec<f32>,
    dz_next: Vec<f32>,
    packed: Packed,
    grad: Vec<f32>,
}

/// The step's buffers: packed weights shared by the partitions, one scratch per partition.
#[derive(Debug, Default)]
pub(crate) struct Workspace {
    weights: Vec<Packed>,
    transposed: Vec<Packed>,
    parts: Vec<Scratch>,
}

/// One partition's rows: labelled indices and pair indices into the training set.
#[derive(Clone, Copy)]
struct Part<'a> {
    rows: &'a [u32],
    pairs: &'a [u32],
}

impl Part<'_> {
    fn n_rows(&self) -> usize {
        self.rows.len() + 2 * self.pairs.len()
    }
}

/// Partial sums of one partition: sum of the NLL rows, sum of |r|^2.
type Sums = (f64, f64);

/// Loss and gradient (written into `grad`, n_params) of the batch (`rows` labelled windows,
/// `pairs` physics pairs; empty `pairs` for no physics term).
///
/// # Errors
/// Internal size errors of the products.
pub(crate) fn loss_and_gradient(
    shape: &MlpShape,
    params: &[f32],
    set: &TrainingSet,
    (rows, pairs): (&[u32], &[u32]),
    objective: &Objective,
    ws: &mut Workspace,
    grad: &mut [f32],
) -> Result<BatchLoss> {
    if rows.is_empty() || params.len() != shape.n_params() || grad.len() != shape.n_params() {
        return Err(Error::InvalidData {
            trajectory: "training set".into(),
            reason: format!(
                "window step: {} rows, {} parameters for a network of {}",
                rows.len(),
                params.len(),
                shape.n_params()
            ),
        });
    }
    pack_weights(shape, params, ws);
    let split = |n: usize, k: usize| (n * k / PARTITIONS)..(n * (k + 1) / PARTITIONS);
    let parts: Vec<Part> = (0..PARTITIONS)
        .map(|k| Part {
            rows: &rows[split(rows.len(), k)],
            pairs: &pairs[split(pairs.len(), k)],
        })
        .collect();
    ws.parts.resize_with(PARTITIONS, Scratch::default);
    let (n_d, n_p) = (rows.len() as f64, pairs.len() as f64);
    let scale = Scale {
        data: objective.data_weight / n_d,
        physics: if pairs.is_empty() {
            0.0
        } else {
            objective.physics_weight / (objective.physics_scale_mps.powi(2) * n_p)
        },
    };
    let Workspace {
        weights,
        transposed,
        parts: scratch,
    } = ws;
    let ctx = Ctx {
        shape,
        params,
        set,
        weights,
        transposed,
        scale,
    };
    let (s0, s1) = scratch.split_at_mut(1);
    let (r0, r1) = rayon::join(
        || ctx.partition(parts[0], &mut s0[0]),
        || ctx.partition(parts[1], &mut s1[0]),
    );
    let sums = [r0?, r1?];
    grad.fill(0.0);
    for (part, s) in parts.iter().zip(scratch.iter()) {
        if part.rows.is_empty() && part.pairs.is_empty() {
            continue;
        }
        for (g, x) in grad.iter_mut().zip(&s.grad) {
            *g += x;
        }
    }
    let nll: f64 = sums.iter().map(|s| s.0).sum();
    let r2: f64 = sums.iter().map(|s| s.1).sum();
    let data = 0.5 * nll / n_d;
    let physics = if pairs.is_empty() {
        0.0
    } else {
        r2 / n_p / objective.physics_scale_mps.powi(2)
    };
    Ok(BatchLoss {
        total: objective.data_weight * data + objective.physics_weight * physics,
        data,
        physics,
    })
}

/// W_l for the forward pass and W_l^T for the backward pass (l >= 1), packed once per step.
fn pack_weights(shape: &MlpShape, params: &[f32], ws: &mut Workspace) {
    let n_linear = shape.n_linear();
    ws.weights.resize_with(n_linear, Packed::default);
    ws.transposed.resize_with(n_linear, Packed::default);
    for l in 0..n_linear {
        let (fan_in, fan_out) = shape.layer_dims(l);
        let w = &params[shape.weight_offset(l)..][..fan_in * fan_out];
        ws.weights[l].pack_rows(w.chunks_exact(fan_out), fan_out);
        if l > 0 {
            ws.transposed[l].pack_transposed(w, fan_out, fan_in, fan_out);
        }
    }
}

/// The heads' factors: lambda_d / n_d and lambda_p / (sigma_p^2 n_p).
#[derive(Clone, Copy)]
struct Scale {
    data: f64,
    physics: f64,
}

/// What every partition reads.
struct Ctx<'a> {
    shape: &'a MlpShape,
    params: &'a [f32],
    set: &'a TrainingSet,
    weights: &'a [Packed],
    transposed: &'a [Packed],
    scale: Scale,
}

impl Ctx<'_> {
    /// Forward pass, heads and backward pass of one partition: its gradient in `s.grad`.
    fn partition(&self, part: Part<'_>, s: &mut Scratch) -> Result<Sums> {
        let sh = self.shape;
        let set = self.set;
        let nr = part.n_rows();
        s.grad.clear();
        s.grad.resize(sh.n_params(), 0.0);
        if nr == 0 {
            return Ok((0.0, 0.0));
        }
        let d = set.d;
        fn row(m: &[f32], d: usize, i: u32) -> &[f32] {
            &m[i as usize * d..][..d]
        }
        let x_rows: Vec<&[f32]> = part
            .rows
            .iter()
            .map(|&i| row(&set.x, d, i))
            .chain(part.pairs.iter().map(|&i| row(&set.xa, d, i)))
            .chain(part.pairs.iter().map(|&i| row(&set.xb, d, i)))
            .collect();
        self.forward(&x_rows, s)?;
        let sums = self.heads(part, s);
        self.backward(&x_rows, s)?;
        Ok(sums)
    }

    fn forward(&self, x_rows: &[&[f32]], s: &mut Scratch) -> Result<()> {
        let sh = self.shape;
        let p = self.params;
        let nr = x_rows.len();
        let w = sh.hidden_width;
        s.acts.resize_with(sh.hidden_layers, Vec::new);
        for l in 0..=sh.hidden_layers {
            let (_, fan_out) = sh.layer_dims(l);
            let bias = &p[sh.bias_offset(l)..][..fan_out];
            let (done, rest) = s.acts.split_at_mut(l);
            let input: Vec<&[f32]> = match done.last() {
                None => x_rows.to_vec(),
                Some(a) => a.chunks_exact(w).collect(),
            };
            let (c, epilogue) = if l < sh.hidden_layers {
                (&mut rest[0], Epilogue::BiasRelu(bias))
            } else {
                (&mut s.out, Epilogue::Bias(bias))
            };
            c.resize(nr * fan_out, 0.0);
            matmul(
                c,
                fan_out,
                Lhs::Rows(&input),
                &self.weights[l],
                nr,
                epilogue,
            )
            .ctx("window step: forward product")?;
        }
        Ok(())
    }

    /// Loss sums of the partition's rows; d total / d O into `s.out` (in place).
    fn heads(&self, part: Part<'_>, s: &mut Scratch) -> Sums {
        let set = self.set;
        let (lo, hi) = super::train::LOG_VARIANCE_RANGE;
        let nd = part.rows.len();
        let (data_rows, pair_rows) = s.out.split_at_mut(nd * OUT);
        let mut nll = 0.0;
        for (o, &i) in data_rows.chunks_exact_mut(OUT).zip(part.rows) {
            let y = &set.y[3 * i as usize..][..3];
            for c in 0..3 {
                let mu = f64::from(o[c]);
                let raw = f64::from(o[3 + c]);
                let sv = raw.clamp(lo, hi);
                let e = (-sv).exp();
                let err = f64::from(y[c]) - mu;
                nll += err * err * e + sv;
                let pass = if raw > lo && raw < hi {
                    1.0
                } else if raw == lo || raw == hi {
                    0.5
                } else {
                    0.0
                };
                o[c] = (-self.scale.data * err * e) as f32;
                o[3 + c] = (0.5 * self.scale.data * (1.0 - err * err * e) * pass) as f32;
            }
        }
        let np = part.pairs.len();
        let (a_rows, b_rows) = pair_rows.split_at_mut(np * OUT);
        let mut r2 = 0.0;
        let k2 = 2.0 * self.scale.physics;
        let v_std = set.v_std.map(f64::from);
        let v_mean = set.v_mean.map(f64::from);
        for ((oa, ob), &q) in a_rows
            .chunks_exact_mut(OUT)
            .zip(b_rows.chunks_exact_mut(OUT))
            .zip(part.pairs)
        {
            let q = q as usize;
            let mat = |m: &[f32]| -> [f64; 9] { std::array::from_fn(|i| f64::from(m[9 * q + i])) };
            let (ca, cb) = (mat(&set.ca), mat(&set.cb));
            let va: [f64; 3] = std::array::from_fn(|c| f64::from(oa[c]) * v_std[c] + v_mean[c]);
            let vb: [f64; 3] = std::array::from_fn(|c| f64::from(ob[c]) * v_std[c] + v_mean[c]);
            let r: [f64; 3] = std::array::from_fn(|i| {
                (0..3).map(|j| cb[3 * i + j] * vb[j]).sum::<f64>()
                    - (0..3).map(|j| ca[3 * i + j] * va[j]).sum::<f64>()
                    - f64::from(set.dv[3 * q + i])
            });
            r2 += r.iter().map(|x| x * x).sum::<f64>();
            for c in 0..3 {
                let gb: f64 = (0..3).map(|i| cb[3 * i + c] * r[i]).sum();
                let ga: f64 = (0..3).map(|i| ca[3 * i + c] * r[i]).sum();
                ob[c] = (k2 * gb * v_std[c]) as f32;
                oa[c] = (-k2 * ga * v_std[c]) as f32;
                ob[3 + c] = 0.0;
                oa[3 + c] = 0.0;
            }
        }
        (nll, r2)
    }

    /// Backward pass from d total / d O (in `s.out`) to the partition's gradient.
    fn backward(&self, x_rows: &[&[f32]], s: &mut Scratch) -> Result<()> {
        let sh = self.shape;
        let nr = x_rows.len();
        let w = sh.hidden_width;
        let Scratch {
            acts,
            out,
            dz,
            dz_next,
            packed,
            grad,
        } = s;
        std::mem::swap(dz, out);
        for l in (0..=sh.hidden_layers).rev() {
            let (fan_in, fan_out) = sh.layer_dims(l);
            let b_off = sh.bias_offset(l);
            for r in dz.chunks_exact(fan_out) {
                for (g, &x) in grad[b_off..b_off + fan_out].iter_mut().zip(r) {
                    *g += x;
                }
            }
            let input: Vec<&[f32]> = if l == 0 {
                x_rows.to_vec()
            } else {
                acts[l - 1].chunks_exact(w).collect()
            };
            packed.pack_rows(dz.chunks_exact(fan_out), fan_out);
            let w_off = sh.weight_offset(l);
            matmul(
                &mut grad[w_off..w_off + fan_in * fan_out],
                fan_out,
                Lhs::Cols(&input),
                packed,
                fan_in,
                Epilogue::Plain,
            )
            .ctx("window step: weight gradient")?;
            if l > 0 {
                let dz_rows: Vec<&[f32]> = dz.chunks_exact(fan_out).collect();
                dz_next.resize(nr * fan_in, 0.0);
                matmul(
                    dz_next,
                    fan_in,
                    Lhs::Rows(&dz_rows),
                    &self.transposed[l],
                    nr,
                    Epilogue::MaskPositive(&input),
                )
                .ctx("window step: backward product")?;
                std::mem::swap(dz, dz_next);
            }
        }
        // the output buffer is reused as the next step's output
        std::mem::swap(dz, out);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Device, Tensor, Var};

    /// The candle graph of the same loss (the window network's training pass before the host
    /// step), differentiated by candle's autograd.
    fn graph_loss(
        shape: &MlpShape,
        params: &Var,
        set: &TrainingSet,
        (rows, pairs): (&[u32], &[u32]),
        o: &Objective,
    ) -> (f64, Vec<f32>) {
        let dev = Device::Cpu;
        let t = |v: &[f32], s: &[usize]| Tensor::from_slice(v, s, &dev).unwrap();
        let forward = |x: &Tensor| {
            let mut h = x.clone();
            for l in 0..shape.n_linear() {
                let p = params.as_tensor();
                h = h
                    .matmul(&shape.weight(p, l).unwrap())
                    .unwrap()
                    .broadcast_add(&shape.bias(p, l).unwrap())
                    .unwrap();
                if l < shape.hidden_layers {
                    h = h.relu().unwrap();
                }
            }
            h
        };
        let (nl, np) = (set.y.len() / 3, set.dv.len() / 3);
        let idx = |v: &[u32]| Tensor::from_slice(v, v.len(), &dev).unwrap();
        let r = idx(rows);
        let x = t(&set.x, &[nl, set.d]).index_select(&r, 0).unwrap();
        let y = t(&set.y, &[nl, 3]).index_select(&r, 0).unwrap();
        let out = forward(&x);
        let (lo, hi) = super::super::train::LOG_VARIANCE_RANGE;
        let mu = out.narrow(1, 0, 3).unwrap();
        let s = out
            .narrow(1, 3, 3)
            .unwrap()
            .clamp(lo as f32, hi as f32)
            .unwrap();
        let nll = (((y - &mu).unwrap().sqr().unwrap() * s.neg().unwrap().exp().unwrap()).unwrap()
            + &s)
            .unwrap();
        let data = (nll.sum(1).unwrap().mean_all().unwrap() * 0.5).unwrap();
        let mut total = (&data * o.data_weight).unwrap();
        if !pairs.is_empty() {
            let pr = idx(pairs);
            let n = pairs.len();
            let xa = t(&set.xa, &[np, set.d]).index_select(&pr, 0).unwrap();
            let xb = t(&set.xb, &[np, set.d]).index_select(&pr, 0).unwrap();
            let mu = forward(&Tensor::cat(&[xa, xb], 0).unwrap())
                .narrow(1, 0, 3)
                .unwrap();
            let v = mu
                .broadcast_mul(&t(&set.v_std, &[1, 3]))
                .unwrap()
                .broadcast_add(&t(&set.v_mean, &[1, 3]))
                .unwrap();
            let (va, vb) = (v.narrow(0, 0, n).unwrap(), v.narrow(0, n, n).unwrap());
            let rot = |c: &[f32], v: &Tensor| {
                t(c, &[np, 3, 3])
                    .index_select(&pr, 0)
                    .unwrap()
                    .matmul(&v.unsqueeze(2).unwrap())
                    .unwrap()
                    .squeeze(2)
                    .unwrap()
            };
            let dv = t(&set.dv, &[np, 3]).index_select(&pr, 0).unwrap();
            let res = ((rot(&set.cb, &vb) - rot(&set.ca, &va)).unwrap() - dv).unwrap();
            let physics = (res.sqr().unwrap().sum(1).unwrap().mean_all().unwrap()
                / o.physics_scale_mps.powi(2))
            .unwrap();
            total = (total + (physics * o.physics_weight).unwrap()).unwrap();
        }
        let value = total
            .to_dtype(DType::F64)
            .unwrap()
            .to_scalar::<f64>()
            .unwrap();
        let grads = total.backward().unwrap();
        let g = grads
            .get(params.as_tensor())
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        (value, g)
    }

    fn values(n: usize, seed: u64, scale: f32) -> Vec<f32> {
        use rand::Rng;
        let mut rng = crate::mlp::stream_rng(seed, 99);
        (0..n).map(|_| rng.random_range(-scale..scale)).collect()
    }

    /// A random training set of `nl` labelled rows and `np` pairs with `d` features.
    fn set(d: usize, nl: usize, np: usize) -> TrainingSet {
        let rotations = |seed: u64| -> Vec<f32> {
            // rotations about z by random angles, row-major
            values(np, seed, 3.0)
                .iter()
                .flat_map(|a| {
                    let (s, c) = a.sin_cos();
                    [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]
                })
                .collect()
        };
        TrainingSet {
            d,
            x: values(nl * d, 1, 1.5),
            y: values(nl * 3, 2, 1.0),
            xa: values(np * d, 3, 1.5),
            xb: values(np * d, 4, 1.5),
            ca: rotations(5),
            cb: rotations(6),
            dv: values(np * 3, 7, 0.1),
            v_mean: [0.1, -0.2, 0.05],
            v_std: [1.5, 1.2, 0.4],
        }
    }

    #[test]
    fn loss_and_gradient_match_the_candle_graph() {
        // widths off the tile sizes (20 features, 21 neurons), batches with odd halves, with
        // and without pairs, and one log-variance output pushed above the clamp
        let shape = MlpShape {
            input_dim: 20,
            hidden_width: 21,
            hidden_layers: 2,
            output_dim: OUT,
        };
        let s = set(20, 40, 30);
        let mut p: Vec<f32> = shape.init_params(3).iter().map(|v| *v as f32).collect();
        p[shape.bias_offset(2) + 4] = 9.5;
        let o = Objective {
            data_weight: 3.0,
            physics_weight: 2.0,
            physics_scale_mps: 0.05,
        };
        let var = Var::from_tensor(&Tensor::new(p.as_slice(), &Device::Cpu).unwrap()).unwrap();
        let rows: Vec<u32> = (0..40).rev().step_by(3).collect();
        let pairs: Vec<u32> = (0..rows.len() as u32).map(|i| (i * 7) % 30).collect();
        for batch in [
            (&rows[..], &pairs[..]),
            (&rows[..], &[][..]),
            (&rows[..1], &pairs[..1]),
        ] {
            let mut grad = vec![0.0; shape.n_params()];
            let mut ws = Workspace::default();
            let loss = loss_and_gradient(&shape, &p, &s, batch, &o, &mut ws, &mut grad).unwrap();
            let (want, g_ref) = graph_loss(&shape, &var, &s, batch, &o);
            // f32 graph against f32 products with f64 heads: rounding only
            assert!(
                (loss.total - want).abs() < 1e-5 * want.abs().max(1.0),
                "{} vs {want}",
                loss.total
            );
            let scale = g_ref.iter().fold(0f32, |m, x| m.max(x.abs()));
            let worst = grad
                .iter()
                .zip(&g_ref)
                .fold(0f32, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                worst < 1e-4 * scale,
                "gradient differs by {worst} of {scale}"
            );
            assert!(scale > 1e-3, "the gradient is not trivially zero");
            // the clamped log-variance gets no gradient in either
            let b4 = shape.bias_offset(2) + 4;
            assert_eq!((grad[b4], g_ref[b4]), (0.0, 0.0));
        }
    }

    #[test]
    fn a_wrong_parameter_count_is_an_error() {
        let shape = MlpShape {
            input_dim: 4,
            hidden_width: 8,
            hidden_layers: 1,
            output_dim: OUT,
        };
        let s = set(4, 3, 0);
        let o = Objective {
            data_weight: 1.0,
            physics_weight: 0.0,
            physics_scale_mps: 0.05,
        };
        let mut grad = vec![0.0; shape.n_params()];
        let p = vec![0.0; shape.n_params() - 1];
        let r = loss_and_gradient(
            &shape,
            &p,
            &s,
            (&[0, 1], &[]),
            &o,
            &mut Workspace::default(),
            &mut grad,
        );
        assert!(r.is_err());
    }
}
