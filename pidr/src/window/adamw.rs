//! AdamW and the global-norm clip on a host parameter vector: the same f32 operations in the
//! same order as candle-nn's `AdamW` and [`crate::optim::clip_to_norm`] (tested bit for bit
//! against them), without a tensor per operation.
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | theta, g | parameters, gradient |
//! | m, v | first and second moments |
//! | t | step count (1 at the first step) |
//! | b1, b2, eps, lr, lambda | AdamW's betas, epsilon, learning rate, weight decay |
//!
//! Per element: m = b1 m + (1 - b1) g, v = b2 v + (1 - b2) g^2,
//! theta = (1 - lr lambda) theta - lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).

use candle_nn::ParamsAdamW;

/// AdamW state of one flat parameter vector.
#[derive(Clone, Debug)]
pub(crate) struct HostAdamW {
    params: ParamsAdamW,
    m: Vec<f32>,
    v: Vec<f32>,
    t: usize,
}

impl HostAdamW {
    /// Zero moments for `n` parameters.
    pub(crate) fn new(n: usize, params: ParamsAdamW) -> Self {
        Self {
            params,
            m: vec![0.0; n],
            v: vec![0.0; n],
            t: 0,
        }
    }

    /// One update of `theta` by the gradient `g`.
    pub(crate) fn step(&mut self, theta: &mut [f32], g: &[f32]) {
        self.t += 1;
        let p = &self.params;
        // candle's affine maps compute v * mul + add in the tensor's dtype, with the f64
        // factors cast to f32; `+ 0.0` is kept because it turns -0 into +0 as theirs does
        let f = |x: f64| x as f32;
        let (b1, b2) = (p.beta1, p.beta2);
        let scale_m = f(1.0 / (1.0 - b1.powi(self.t as i32)));
        let scale_v = f(1.0 / (1.0 - b2.powi(self.t as i32)));
        let (b1f, one_b1) = (f(b1), f(1.0 - b1));
        let (b2f, one_b2) = (f(b2), f(1.0 - b2));
        let decay = f(1.0 - p.lr * p.weight_decay);
        let (lr, eps) = (f(p.lr), f(p.eps));
        for (((th, &gi), m), v) in theta
            .iter_mut()
            .zip(g)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            let next_m = (*m * b1f + 0.0) + (gi * one_b1 + 0.0);
            let next_v = (*v * b2f + 0.0) + (gi * gi * one_b2 + 0.0);
            let m_hat = next_m * scale_m + 0.0;
            let v_hat = next_v * scale_v + 0.0;
            let decayed = *th * decay + 0.0;
            let adjusted = m_hat / (v_hat.sqrt() * 1.0 + eps);
            *th = decayed - (adjusted * lr + 0.0);
            *m = next_m;
            *v = next_v;
        }
    }
}

/// The global L2 norm of `g` (summed in f64).
pub(crate) fn norm(g: &[f32]) -> f64 {
    g.iter()
        .map(|&x| f64::from(x) * f64::from(x))
        .sum::<f64>()
        .sqrt()
}

/// Scales `g` to a norm of at most `max_norm` as [`crate::optim::clip_to_norm`] does (factor
/// max_norm / (norm + 1e-6), applied only when below 1).
pub(crate) fn clip(g: &mut [f32], norm: f64, max_norm: f64) {
    let factor = max_norm / (norm + 1e-6);
    if factor < 1.0 {
        let f = factor as f32;
        g.iter_mut().for_each(|x| *x = *x * f + 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, Tensor, Var};
    use candle_nn::Optimizer;

    #[test]
    fn the_host_update_is_candles_bit_for_bit() {
        let n = 257;
        let dev = Device::Cpu;
        let theta0: Vec<f32> = (0..n)
            .map(|i| ((i * 37 % 101) as f32 - 50.0) / 70.0)
            .collect();
        let params = ParamsAdamW {
            lr: 1e-3,
            weight_decay: 1e-5,
            ..ParamsAdamW::default()
        };
        let var = Var::from_tensor(&Tensor::new(theta0.as_slice(), &dev).unwrap()).unwrap();
        let mut reference = candle_nn::AdamW::new(vec![var.clone()], params.clone()).unwrap();
        let mut host = HostAdamW::new(n, params);
        let mut theta = theta0.clone();
        for step in 0..6 {
            // gradients with zeros, negative zeros and large values (clipped)
            let g: Vec<f32> = (0..n)
                .map(|i| match (i + step) % 7 {
                    0 => 0.0,
                    1 => -0.0,
                    k => (k as f32 - 3.5) * (1.0 + step as f32) * 0.3,
                })
                .collect();
            let gt = Tensor::new(g.as_slice(), &dev).unwrap();
            let norm_ref = crate::optim::global_norm(&[&gt]).unwrap();
            let clipped = crate::optim::clip_to_norm(&gt, norm_ref, 1.0).unwrap();
            let mut grads = var.as_tensor().backward().unwrap();
            grads.insert(var.as_tensor(), clipped);
            reference.step(&grads).unwrap();
            let mut gh = g.clone();
            clip(&mut gh, norm_ref, 1.0);
            host.step(&mut theta, &gh);
            let want = var.as_tensor().to_vec1::<f32>().unwrap();
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&theta), bits(&want), "step {step}");
            assert!((norm(&g) - norm_ref).abs() < 1e-5 * norm_ref);
        }
        assert_ne!(theta, theta0);
    }
}
