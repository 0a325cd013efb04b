//! A smooth random process with the autocorrelation of a first-order Gauss-Markov process,
//! band-limited so that a truth built on it has continuous derivatives of every order.
//!
//! | symbol | meaning |
//! |---|---|
//! | sigma | standard deviation of the process |
//! | tau | correlation time; beta = 1 / tau |
//! | omega_max | band limit, 2 pi / (shortest period) |
//! | K | number of spectral components |
//! | A | amplitude of each component, sigma sqrt(2 / K) |
//! | h | grid step, (shortest period) / N, N = [`NODES_PER_PERIOD`] |
//! | M | cells per chunk, [`CHUNK_CELLS`] |
//!
//! A first-order Gauss-Markov process has the autocorrelation sigma^2 exp(-beta |lag|) and the
//! one-sided power spectral density 2 sigma^2 beta / (pi (beta^2 + omega^2)) over omega >= 0:
//! a half-Cauchy density of scale beta times sigma^2. Its sample paths are continuous but
//! nowhere differentiable, so a velocity built from them would give the IMU an unbounded
//! acceleration. The spectral representation (Shinozuka's method of random frequencies)
//!
//! `x(t) = sigma sqrt(2 / K) sum_k cos(omega_k t + phi_k)`,
//!
//! with omega_k drawn from that density truncated to [0, omega_max] and phi_k uniform on
//! [0, 2 pi), has variance sigma^2 exactly for every draw and, over the ensemble of draws, the
//! autocorrelation `sigma^2 E[cos(omega lag)]`, which is the Gauss-Markov one up to the part of
//! the spectrum above omega_max (the truncation removes the fraction
//! 1 - (2 / pi) atan(omega_max / beta) of the variance's spectrum, 2 % for tau = 600 s and a
//! 60 s shortest period, and renormalises the rest). Draw with the inverse CDF:
//! omega = beta tan(u atan(omega_max / beta)), u uniform on [0, 1).
//!
//! Evaluation ([`SpectralProcess::eval`]): the sum costs K sines and cosines per time, and the
//! truth asks for it at three times per IMU interval that do not form one regular stream
//! (the interval end and two Lobatto nodes, intervals split at breakpoints, random access).
//! The process the truth is built on is therefore the quintic Hermite interpolant of the sum
//! on the grid t_n = n h (the `hermite` module): each cell's polynomial takes the sum's value,
//! first and second derivative at both of its nodes, so the interpolant is twice continuously
//! differentiable and its derivatives, which the truth uses as the process's, are its own to
//! the last bit. The nodes form a regular stream: a chunk of M cells takes its first and last
//! node from the sum and the nodes between by rotating each component's phasor
//! exp(i (omega_k t_n + phi_k)) on by exp(i omega_k h), one complex multiplication per
//! component and node (round-off grows by about one unit in the last place per node, and the
//! next chunk starts afresh; the `tabulated` module). Chunks are computed on first use and
//! kept (the `chunks` module); a chunk is a pure function of its index, so the value at t does
//! not depend on what was evaluated before, nor on threads. The cost per evaluation is one
//! table look-up and three polynomials of degree at most 5, whatever K; the nodes add K
//! complex multiplications per h (N / (shortest period) per second, 6.4 per second for a 5 s
//! period). The current's three axes share one grid and are evaluated together, as three
//! lanes of one table ([`super::current::WaterCurrent::eval`]).
//!
//! Error against the sum: |f^(6)| <= A sum_k omega_k^6, so the value is within
//! A sum_k omega_k^6 h^6 / 46 080 (the Hermite remainder) and the k-th derivative within
//! A sum_k omega_k^6 h^(6 - k) / (6 - k)! (the error's k-th derivative has 6 - k zeros in the
//! cell, so it is the error of interpolating f^(k) there at degree 5 - k). With
//! omega_k < omega_max and omega_max h = 2 pi / N: the value is within
//! sqrt(2 K) (2 pi / N)^6 / 46 080 sigma = 7.0e-9 sigma for K = 16, N = 32, which changes the
//! variance and the autocorrelation by under 2e-8 of sigma^2.

use super::tabulated::Tabulated;
use crate::validate::invalid;
use crate::Result;
use rand::Rng;
use std::f64::consts::PI;
use std::sync::OnceLock;

pub use super::tabulated::CHUNK_CELLS;

/// Largest number of spectral components of one process.
pub const MAX_COMPONENTS: usize = 1024;

/// Grid nodes per shortest period (h = shortest period / N).
pub const NODES_PER_PERIOD: usize = 32;

/// Checks a component count (1 ..= [`MAX_COMPONENTS`]) for the field `field`.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming the field, the value and the allowed range.
pub fn check_components(field: &str, components: usize) -> Result<usize> {
    if components == 0 || components > MAX_COMPONENTS {
        return Err(invalid(
            field,
            components,
            &format!("an integer in [1, {MAX_COMPONENTS}]"),
        ));
    }
    Ok(components)
}

/// The terms of a spectral sum.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Terms {
    /// Amplitude of each component, A = sigma sqrt(2 / K).
    pub amplitude: f64,
    /// Angular frequencies omega_k \[rad/s\].
    pub omega: Vec<f64>,
    /// Phases phi_k \[rad\].
    pub phase: Vec<f64>,
}

impl Terms {
    /// The sum and its first two time derivatives at `t`, each term's (cos, sin) of its phase
    /// handed to `visit`.
    #[inline]
    pub fn sum(&self, t: f64, mut visit: impl FnMut(f64, f64)) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (w, p) in self.omega.iter().zip(&self.phase) {
            let (s, c) = (w * t + p).sin_cos();
            visit(c, s);
            out[0] += c;
            out[1] -= w * s;
            out[2] -= w * w * c;
        }
        out.map(|x| x * self.amplitude)
    }
}

/// One realisation of the band-limited Gauss-Markov process.
#[derive(Clone, Debug)]
pub struct SpectralProcess {
    /// The spectral sum.
    terms: Terms,
    /// Its grid step h \[s\] (0 for the zero process).
    step_s: f64,
    /// Its interpolant, made on first use.
    table: OnceLock<Tabulated<1>>,
}

/// Two realisations are equal when their sums and grids are (the interpolant is a cache).
impl PartialEq for SpectralProcess {
    fn eq(&self, other: &Self) -> bool {
        self.terms == other.terms && self.step_s == other.step_s
    }
}

impl SpectralProcess {
    /// Draws a realisation: standard deviation `sigma`, correlation time `tau_s` \[s\], no
    /// component faster than `shortest_period_s` \[s\], `components` terms. A zero `sigma`
    /// or zero `components` gives the zero process, and draws nothing.
    pub fn draw<R: Rng + ?Sized>(
        rng: &mut R,
        sigma: f64,
        tau_s: f64,
        shortest_period_s: f64,
        components: usize,
    ) -> Self {
        if sigma == 0.0 || components == 0 {
            return Self::zero();
        }
        let beta = 1.0 / tau_s;
        let span = (2.0 * PI / shortest_period_s / beta).atan();
        let mut omega = Vec::with_capacity(components);
        let mut phase = Vec::with_capacity(components);
        for _ in 0..components {
            let u: f64 = rng.random();
            omega.push(beta * (u * span).tan());
            phase.push(2.0 * PI * rng.random::<f64>());
        }
        let terms = Terms {
            amplitude: sigma * (2.0 / components as f64).sqrt(),
            omega,
            phase,
        };
        Self {
            terms,
            step_s: shortest_period_s / NODES_PER_PERIOD as f64,
            table: OnceLock::new(),
        }
    }

    /// The zero process.
    pub fn zero() -> Self {
        Self {
            terms: Terms::default(),
            step_s: 0.0,
            table: OnceLock::new(),
        }
    }

    /// Whether this is the zero process.
    pub fn is_zero(&self) -> bool {
        self.terms.omega.is_empty()
    }

    /// The grid step h \[s\] (`None` for the zero process).
    pub fn grid_step_s(&self) -> Option<f64> {
        (!self.is_zero()).then_some(self.step_s)
    }

    /// The terms of the sum (for tabulating several processes on one grid).
    pub(super) fn terms(&self) -> &Terms {
        &self.terms
    }

    /// The sum on its grid (the zero process on any grid: it has no terms).
    #[cold]
    fn tabulated(&self) -> Tabulated<1> {
        let step_s = if self.is_zero() { 1.0 } else { self.step_s };
        Tabulated::new(step_s, [self.terms.clone()])
    }

    /// The process the truth is built on, with its first two time derivatives, at `t` \[s\]:
    /// the quintic Hermite interpolant of [`Self::spectral_sum`] on the grid t_n = n h (see
    /// the module doc). Its derivatives are those of the interpolant, exactly. A non-finite
    /// `t`, or one beyond 2^52 grid steps, gives NaN.
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; 3] {
        // the zero process's table has no terms: its cells are zero
        let table = self.table.get_or_init(|| self.tabulated());
        let [[x], [x1], [x2]] = table.eval(t);
        [x, x1, x2]
    }

    /// The spectral sum x(t) and its first two time derivatives at `t` \[s\], term by term
    /// (K sines and cosines): what [`Self::eval`] interpolates.
    pub fn spectral_sum(&self, t: f64) -> [f64; 3] {
        self.terms.sum(t, |_, _| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    fn process(seed: u64, sigma: f64, tau: f64, period: f64, k: usize) -> SpectralProcess {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        SpectralProcess::draw(&mut rng, sigma, tau, period, k)
    }

    /// The derivatives are those of the value (central differences, h = 1e-3 s on a process
    /// whose fastest component has a 60 s period: truncation ~h^2 omega^3 sigma / 6 < 1e-10).
    #[test]
    fn derivatives_match_finite_differences() {
        let p = process(3, 0.1, 300.0, 60.0, 24);
        let h = 1e-3;
        for i in 0..50 {
            let t = i as f64 * 7.3;
            let [_, d1, d2] = p.eval(t);
            let (a, b) = (p.eval(t + h), p.eval(t - h));
            assert!(((a[0] - b[0]) / (2.0 * h) - d1).abs() < 1e-9);
            assert!(((a[1] - b[1]) / (2.0 * h) - d2).abs() < 1e-9);
        }
    }

    /// The interpolant against the spectral sum at random times, within the bounds of the
    /// module doc (A sum omega^6 h^(6 - k) / 46 080, / 120, / 24 for k = 0, 1, 2) plus
    /// round-off (1e-14 of the k-th derivative's scale A sum omega^k), and the derivatives
    /// within twice the leading term of their remainder, for the defaults of the current and
    /// the speed fluctuation and a process of the most components; the largest value error
    /// is also close to its bound (0.34-0.77 of it here; asserted within a factor 20), so the
    /// grid is the one the bound is for.
    #[test]
    fn the_interpolant_is_the_spectral_sum_within_the_hermite_bounds() {
        use rand::Rng;
        let mut times = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        for (seed, sigma, tau, period, k) in [
            (1, 0.02, 600.0, 60.0, 16),
            (2, 0.01, 30.0, 5.0, 16),
            (3, 0.1, 120.0, 30.0, MAX_COMPONENTS),
        ] {
            let p = process(seed, sigma, tau, period, k);
            let h = p.grid_step_s().expect("non-zero");
            let moment =
                |n: i32| p.terms.amplitude * p.terms.omega.iter().map(|w| w.powi(n)).sum::<f64>();
            let m6 = moment(6);
            let bound = [
                m6 * h.powi(6) / 46_080.0 + 1e-14 * moment(0),
                m6 * h.powi(5) / 120.0 + 1e-14 * moment(1),
                m6 * h.powi(4) / 24.0 + 1e-14 * moment(2),
            ];
            // the leading term of the derivatives' remainder, -f^(6) h^(6 - k) w^(k)(s) / 720
            // with w = (s (1 - s))^3, max |w'| = 0.0537, max |w''| = 0.375, doubled for the
            // next order (relative omega h <= 2 pi / N = 0.2)
            let leading = [
                bound[0],
                2.0 * m6 * h.powi(5) * 0.0537 / 720.0 + 1e-14 * moment(1),
                2.0 * m6 * h.powi(4) * 0.375 / 720.0 + 1e-14 * moment(2),
            ];
            let mut worst = [0.0f64; 3];
            for _ in 0..4000 {
                let t = 500.0 * times.random::<f64>();
                let (got, want) = (p.eval(t), p.spectral_sum(t));
                for o in 0..3 {
                    let e = (got[o] - want[o]).abs();
                    assert!(
                        e <= bound[o],
                        "K = {k}, t = {t}, order {o}: {e:e} > {:e}",
                        bound[o]
                    );
                    assert!(e <= leading[o], "K = {k}, t = {t}, order {o}: {e:e}");
                    worst[o] = worst[o].max(e);
                }
            }
            assert!(
                worst[0] > bound[0] / 20.0,
                "K = {k}: {worst:?} vs {bound:?}"
            );
        }
    }

    /// At the grid nodes the interpolant takes the sum's value and derivatives (to round-off:
    /// the chunk's first node is the sum itself, the others are reached by at most 63
    /// rotations, one unit in the last place each).
    #[test]
    fn the_interpolant_takes_the_spectral_sum_at_the_nodes() {
        let p = process(4, 0.02, 600.0, 60.0, 16);
        let h = p.grid_step_s().expect("non-zero");
        let scale = [0, 1, 2]
            .map(|n| p.terms.amplitude * p.terms.omega.iter().map(|w| w.powi(n)).sum::<f64>());
        for n in 0..300 {
            let t = n as f64 * h;
            let (got, want) = (p.eval(t), p.spectral_sum(t));
            for o in 0..3 {
                assert!(
                    (got[o] - want[o]).abs() <= 1e-13 * scale[o],
                    "node {n}, order {o}: {} vs {}",
                    got[o],
                    want[o]
                );
            }
        }
    }

    /// Value, first and second derivative are continuous across cell and chunk ends (the
    /// third derivative is not: it jumps by about h^3 |f^(6)|), including t = 0 and a
    /// negative time (whose chunk is computed on the fly).
    #[test]
    fn the_interpolant_is_twice_continuously_differentiable_across_cells_and_chunks() {
        let p = process(5, 0.01, 30.0, 5.0, 16);
        let h = p.grid_step_s().expect("non-zero");
        let scale = [0, 1, 2, 3]
            .map(|n| p.terms.amplitude * p.terms.omega.iter().map(|w| w.powi(n)).sum::<f64>());
        for n in [-(CHUNK_CELLS as i64), -1, 0, 1, 63, 64, 65, 128, 6400] {
            let t = n as f64 * h;
            let (lo, hi) = (p.eval(t - 1e-9), p.eval(t + 1e-9));
            for o in 0..3 {
                // the values 2 ns apart differ by about 2e-9 of the next derivative
                assert!(
                    (lo[o] - hi[o]).abs() <= 1e-8 * scale[o + 1],
                    "node {n}, order {o}: {} vs {}",
                    lo[o],
                    hi[o]
                );
            }
        }
    }

    /// A value does not depend on what was evaluated before or on which thread: fresh
    /// copies evaluated forwards, backwards and from four threads agree to the last bit.
    #[test]
    fn evaluation_order_and_threads_do_not_change_a_bit() {
        let p = process(6, 0.01, 30.0, 5.0, 16);
        let times: Vec<f64> = (0..2000)
            .map(|i| (i as f64 * 0.6180339887).fract() * 900.0)
            .collect();
        let forward: Vec<_> = times.iter().map(|t| p.clone().eval(*t)).collect();
        let q = p.clone();
        let mut backward: Vec<_> = times.iter().rev().map(|t| q.eval(*t)).collect();
        backward.reverse();
        assert_eq!(forward, backward);
        let shared = p.clone();
        let threaded: Vec<Vec<[f64; 3]>> = std::thread::scope(|s| {
            let hs: Vec<_> = (0..4)
                .map(|_| s.spawn(|| times.iter().map(|t| shared.eval(*t)).collect()))
                .collect();
            hs.into_iter().map(|h| h.join().expect("thread")).collect()
        });
        for v in threaded {
            assert_eq!(v, forward);
        }
        assert!(p.eval(f64::NAN)[0].is_nan() && p.eval(f64::INFINITY)[1].is_nan());
    }

    /// Over many draws, the sample variance at a fixed time is sigma^2 and the correlation at
    /// lag tau is exp(-1) (less the truncated tail, which raises it slightly).
    #[test]
    fn ensemble_statistics_are_those_of_the_gauss_markov_process() {
        let (sigma, tau) = (0.05, 300.0);
        let n = 4000;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut s00, mut s01) = (0.0, 0.0);
        for _ in 0..n {
            let p = SpectralProcess::draw(&mut rng, sigma, tau, 60.0, 16);
            let (a, b) = (p.eval(100.0)[0], p.eval(100.0 + tau)[0]);
            s00 += a * a;
            s01 += a * b;
        }
        let var = s00 / n as f64;
        let rho = s01 / s00;
        // variance of the estimate: 2 sigma^4 / n -> 2.2 % standard error of the variance
        assert!((var / (sigma * sigma) - 1.0).abs() < 0.08, "variance {var}");
        // standard error of rho ~ (1 - rho^2) / sqrt(n) = 0.014
        assert!((rho - (-1.0f64).exp()).abs() < 0.06, "correlation {rho}");
    }

    #[test]
    fn zero_sigma_is_the_zero_process_and_draws_nothing() {
        let mut a = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let b = a.clone();
        let p = SpectralProcess::draw(&mut a, 0.0, 300.0, 60.0, 16);
        assert!(p.is_zero());
        assert_eq!(p.eval(12.0), [0.0; 3]);
        assert_eq!(a, b);
    }
}
