//! Stochastic error processes with exact discretisation, per axis and vectorised over a triad.
//!
//! | process | continuous model | rate sample k | increment over (t - h, t] |
//! |---|---|---|---|
//! | white noise, density N | E[n(t) n(s)] = N^2 delta(t - s) | N sqrt(rate_hz) z | N sqrt(h) z |
//! | Gauss-Markov (sigma, T) | db = -b/T dt + sqrt(2 sigma^2 / T) dW | b(t_k) | integral of b |
//! | random walk K | db = K dW | b(t_k) | integral of b |
//!
//! The white-noise convention: N is the white-noise intensity, i.e. the Allan deviation at
//! tau = 1 s, which is how datasheets quote "noise density" (0.007 deg/s/sqrt(Hz) is an angle
//! random walk of 0.42 deg/sqrt(h)). In PSD terms N^2 is the level of the two-sided PSD; the
//! one-sided PSD level is 2 N^2. A rate sample is the sensor's average over one output period,
//! so its standard deviation is N / sqrt(1 / rate_hz) = N sqrt(rate_hz).
//!
//! The Gauss-Markov process is stationary from the first sample (b(t_0) ~ N(0, sigma^2)) and
//! is propagated with phi = exp(-h/T) and driving variance sigma^2 (1 - phi^2), exact for any
//! step h, so its statistics do not depend on the sample rate. The increment version draws the
//! end value and the integral over the step jointly from their exact 2x2 covariance. The random
//! walk starts at zero (the turn-on bias holds the initial offset) and uses the same joint
//! draw (the T -> infinity limit).

use nav::{Body, Vec3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Ratio of the Allan-deviation maximum of a first-order Gauss-Markov process to its standard
/// deviation: max over tau of sigma_A(tau) / sigma = 0.617364, reached at tau = 1.892618 T
/// (from sigma_A^2 = sigma^2 (T/tau)^2 (2 tau/T - 3 + 4 e^(-tau/T) - e^(-2 tau/T)); checked by
/// a unit test). A datasheet bias instability B (the Allan floor) maps to sigma = B / 0.617364.
pub const GM_ALLAN_PEAK_RATIO: f64 = 0.617_364_283_144_441_4;

/// The cluster time of the Gauss-Markov Allan maximum, in units of the correlation time.
pub const GM_ALLAN_PEAK_TAU_OVER_T: f64 = 1.892_617_831_248_386;

/// Allan variance of a first-order Gauss-Markov process with standard deviation `sigma` and
/// correlation time `t`, at cluster time `tau` (all > 0).
pub fn gauss_markov_allan_variance(sigma: f64, t: f64, tau: f64) -> f64 {
    let x = tau / t;
    sigma * sigma * gm_allan_shape(x)
}

/// (2x - 3 + 4 e^-x - e^-2x) / x^2, with a series for small x (the closed form cancels).
pub(crate) fn gm_allan_shape(x: f64) -> f64 {
    if x < 0.05 {
        // 2x - 3 + 4e^-x - e^-2x = sum_{n>=3} (-1)^n (4 - 2^n) x^n / n!.
        let mut term_sum = 0.0;
        let mut xn = x * x * x;
        let mut fact = 6.0;
        let mut pow2 = 8.0;
        for n in 3..14 {
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            term_sum += sign * (4.0 - pow2) * xn / fact;
            xn *= x;
            fact *= (n + 1) as f64;
            pow2 *= 2.0;
        }
        term_sum / (x * x)
    } else {
        (2.0 * x - 3.0 + 4.0 * (-x).exp() - (-2.0 * x).exp()) / (x * x)
    }
}

/// Whether step `h` can use the coefficients computed for step `cached`: equal up to the
/// round-off of a difference of sample times (t_k - t_{k-1} with t_k = k / rate varies by
/// parts in 1e12 from interval to interval). Over a relative change of 1e-9 every coefficient
/// below changes by less than 1e-9 of its value, far inside any statistical test, and reusing
/// them saves an `exp_m1` and a square root per sample.
#[inline]
fn same_step(cached: f64, h: f64) -> bool {
    (h - cached).abs() <= 1e-9 * cached.abs()
}

/// Draws a vector of three independent standard normals (x, y, z order).
#[inline]
pub(crate) fn normal3(rng: &mut ChaCha8Rng) -> Vec3<Body> {
    let x: f64 = rng.sample(StandardNormal);
    let y: f64 = rng.sample(StandardNormal);
    let z: f64 = rng.sample(StandardNormal);
    Vec3::new(x, y, z)
}

/// Coefficients of the exact one-step draw of (end value, integral) of a Gauss-Markov or
/// random-walk process over a step h, as a lower-triangular Cholesky factor applied to two
/// standard normals: b' = phi b + l11 z1, I = c b + l21 z1 + l22 z2.
#[derive(Clone, Copy, Debug, PartialEq)]
struct JointStep {
    h: f64,
    phi: f64,
    c: f64,
    l11: f64,
    l21: f64,
    l22: f64,
}

impl JointStep {
    /// For a Gauss-Markov process (`sigma`, `t`) over step `h`.
    fn gauss_markov(sigma: f64, t: f64, h: f64) -> Self {
        let x = h / t;
        let a = -(-x).exp_m1(); // 1 - phi
        let q = 2.0 * sigma * sigma / t;
        let var_end = sigma * sigma * a * (2.0 - a);
        let cov = q * t * t * a * a / 2.0;
        let var_int = q * t * t * t * integral_shape(x, a);
        Self::from_covariance(h, 1.0 - a, t * a, var_end, cov, var_int)
    }

    /// For a random walk of intensity `k` over step `h`.
    fn random_walk(k: f64, h: f64) -> Self {
        let q = k * k;
        Self::from_covariance(h, 1.0, h, q * h, q * h * h / 2.0, q * h * h * h / 3.0)
    }

    fn from_covariance(h: f64, phi: f64, c: f64, var_end: f64, cov: f64, var_int: f64) -> Self {
        let l11 = var_end.max(0.0).sqrt();
        let l21 = if l11 > 0.0 { cov / l11 } else { 0.0 };
        let l22 = (var_int - l21 * l21).max(0.0).sqrt();
        Self {
            h,
            phi,
            c,
            l11,
            l21,
            l22,
        }
    }
}

/// x - a - a^2/2 with a = 1 - e^-x: the integral variance of a GM step in units of q T^3.
/// The closed form cancels to x^3/3 for small x; the series is used there.
fn integral_shape(x: f64, a: f64) -> f64 {
    if x < 0.05 {
        // sum_{n>=3} (-1)^n (2 - 2^(n-1)) x^n / n!
        let mut s = 0.0;
        let mut xn = x * x * x;
        let mut fact = 6.0;
        let mut pow2 = 4.0; // 2^(n-1) at n = 3
        for n in 3..14 {
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            s += sign * (2.0 - pow2) * xn / fact;
            xn *= x;
            fact *= (n + 1) as f64;
            pow2 *= 2.0;
        }
        s
    } else {
        x - a - a * a / 2.0
    }
}

/// A first-order Gauss-Markov triad (three independent axes), stationary from the start.
///
/// One realisation serves rates and increments: `rng` drives the process's values at the
/// sample times (z1 of the joint step, the same numbers in the same order for a rate sample and
/// for the end of an increment), `integral_rng` the part of each interval's integral that those
/// values leave free (z2). Integrating the rate samples and summing the increments therefore
/// see the same bias path.
#[derive(Clone, Debug)]
pub(crate) struct GaussMarkovTriad {
    sigma: f64,
    t: f64,
    state: Vec3<Body>,
    rng: ChaCha8Rng,
    integral_rng: ChaCha8Rng,
    started: bool,
    rate_step: (f64, f64, f64), // (h, phi, driving sigma) cache
    joint: Option<JointStep>,
}

impl GaussMarkovTriad {
    pub(crate) fn new(sigma: f64, t: f64, rng: ChaCha8Rng, integral_rng: ChaCha8Rng) -> Self {
        Self {
            sigma,
            t,
            state: Vec3::zeros(),
            rng,
            integral_rng,
            started: false,
            rate_step: (f64::NAN, 0.0, 0.0),
            joint: None,
        }
    }

    fn start(&mut self) {
        self.state = normal3(&mut self.rng) * self.sigma;
        self.started = true;
    }

    /// The value at the next rate sample, `h` seconds after the previous one (ignored for the
    /// first sample, which is drawn from the stationary distribution).
    #[inline]
    pub(crate) fn next_sample(&mut self, h: f64) -> Vec3<Body> {
        if !self.started {
            self.start();
            return self.state;
        }
        if !same_step(self.rate_step.0, h) {
            let a = -(-h / self.t).exp_m1();
            self.rate_step = (h, 1.0 - a, self.sigma * (a * (2.0 - a)).sqrt());
        }
        let (_, phi, drive) = self.rate_step;
        self.state = self.state * phi + normal3(&mut self.rng) * drive;
        self.state
    }

    /// The integral of the process over the next step of length `h` (the process starts
    /// stationary at the beginning of the first step).
    pub(crate) fn next_increment(&mut self, h: f64) -> Vec3<Body> {
        if !self.started {
            self.start();
        }
        let step = match self.joint {
            Some(s) if same_step(s.h, h) => s,
            _ => {
                let s = JointStep::gauss_markov(self.sigma, self.t, h);
                self.joint = Some(s);
                s
            }
        };
        joint_advance(
            &mut self.state,
            &mut self.rng,
            &mut self.integral_rng,
            &step,
        )
    }
}

/// A random-walk triad starting at zero (one realisation for rates and increments, as
/// [`GaussMarkovTriad`]).
#[derive(Clone, Debug)]
pub(crate) struct RandomWalkTriad {
    k: f64,
    state: Vec3<Body>,
    rng: ChaCha8Rng,
    integral_rng: ChaCha8Rng,
    started: bool,
    rate_step: (f64, f64), // (h, k sqrt(h)) cache
    joint: Option<JointStep>,
}

impl RandomWalkTriad {
    pub(crate) fn new(k: f64, rng: ChaCha8Rng, integral_rng: ChaCha8Rng) -> Self {
        Self {
            k,
            state: Vec3::zeros(),
            rng,
            integral_rng,
            started: false,
            rate_step: (f64::NAN, 0.0),
            joint: None,
        }
    }

    /// The value at the next rate sample, `h` seconds after the previous one (zero at the first
    /// sample).
    #[inline]
    pub(crate) fn next_sample(&mut self, h: f64) -> Vec3<Body> {
        if !self.started {
            self.started = true;
            return self.state;
        }
        if !same_step(self.rate_step.0, h) {
            self.rate_step = (h, self.k * h.sqrt());
        }
        self.state += normal3(&mut self.rng) * self.rate_step.1;
        self.state
    }

    /// The integral of the walk over the next step of length `h`.
    pub(crate) fn next_increment(&mut self, h: f64) -> Vec3<Body> {
        let step = match self.joint {
            Some(s) if same_step(s.h, h) => s,
            _ => {
                let s = JointStep::random_walk(self.k, h);
                self.joint = Some(s);
                s
            }
        };
        joint_advance(
            &mut self.state,
            &mut self.rng,
            &mut self.integral_rng,
            &step,
        )
    }
}

/// One joint step: z1 (the end value's draw) from the path stream, z2 from the integral stream.
fn joint_advance(
    state: &mut Vec3<Body>,
    rng: &mut ChaCha8Rng,
    integral_rng: &mut ChaCha8Rng,
    s: &JointStep,
) -> Vec3<Body> {
    let z1 = normal3(rng);
    let z2 = normal3(integral_rng);
    let integral = *state * s.c + z1 * s.l21 + z2 * s.l22;
    *state = *state * s.phi + z1 * s.l11;
    integral
}

/// A white-noise triad: standard deviation `sigma` per rate sample, or `density sqrt(h)` per
/// increment.
#[derive(Clone, Debug)]
pub(crate) struct WhiteTriad {
    density: f64,
    rng: ChaCha8Rng,
    sigma: (f64, f64), // (rate or step, sigma) cache
}

impl WhiteTriad {
    pub(crate) fn new(density: f64, rng: ChaCha8Rng) -> Self {
        Self {
            density,
            rng,
            sigma: (f64::NAN, 0.0),
        }
    }
    /// One rate sample at output rate `rate_hz`.
    #[inline]
    pub(crate) fn next_sample(&mut self, rate_hz: f64) -> Vec3<Body> {
        if self.sigma.0 != rate_hz {
            self.sigma = (rate_hz, self.density * rate_hz.sqrt());
        }
        normal3(&mut self.rng) * self.sigma.1
    }
    /// The integral over a step of length `h`.
    pub(crate) fn next_increment(&mut self, h: f64) -> Vec3<Body> {
        if !same_step(self.sigma.0, h) {
            self.sigma = (h, self.density * h.sqrt());
        }
        normal3(&mut self.rng) * self.sigma.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    #[test]
    fn gm_allan_peak_constants_match_a_numerical_maximum() {
        // Golden-section search of the closed-form shape.
        let (mut a, mut b) = (0.5f64, 5.0f64);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if gm_allan_shape(c) > gm_allan_shape(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let x = 0.5 * (a + b);
        assert!((x - GM_ALLAN_PEAK_TAU_OVER_T).abs() < 1e-6);
        assert!((gm_allan_shape(x).sqrt() - GM_ALLAN_PEAK_RATIO).abs() < 1e-12);
    }

    #[test]
    fn series_and_closed_forms_agree_at_the_switch_point() {
        for x in [0.049_999f64, 0.05] {
            let closed = (2.0 * x - 3.0 + 4.0 * (-x).exp() - (-2.0 * x).exp()) / (x * x);
            assert!((gm_allan_shape(x) - closed).abs() / closed < 1e-9);
            let a = -(-x).exp_m1();
            let closed_int = x - a - a * a / 2.0;
            assert!((integral_shape(x, a) - closed_int).abs() / closed_int < 1e-8);
        }
    }

    #[test]
    fn gm_joint_step_tends_to_random_walk_for_long_correlation_time() {
        // sigma^2 = q T / 2 with q fixed: as T grows the GM step covariance tends to the RW one.
        let (q, h) = (4.0e-6f64, 0.01f64);
        let t = 1.0e7;
        let gm = JointStep::gauss_markov((q * t / 2.0).sqrt(), t, h);
        let rw = JointStep::random_walk(q.sqrt(), h);
        for (a, b) in [
            (gm.l11, rw.l11),
            (gm.l21, rw.l21),
            (gm.l22, rw.l22),
            (gm.c, rw.c),
        ] {
            assert!((a - b).abs() <= 1e-6 * b.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn gm_increment_variance_matches_closed_form() {
        // Var of the integral of a stationary GM over h: 2 sigma^2 T^2 (x - 1 + e^-x).
        let (sigma, t, h) = (1.0f64, 2.0f64, 1.0f64);
        let mut gm = GaussMarkovTriad::new(
            sigma,
            t,
            ChaCha8Rng::seed_from_u64(3),
            ChaCha8Rng::seed_from_u64(4),
        );
        let n = 100_000;
        let mut s2 = 0.0;
        for _ in 0..n {
            gm.started = false; // fresh stationary start each time: independent draws
            let v = gm.next_increment(h);
            s2 += v.x() * v.x();
        }
        let var = s2 / n as f64;
        let x = h / t;
        let exact = 2.0 * sigma * sigma * t * t * (x - 1.0 + (-x).exp());
        // 4.5 standard errors of a variance estimate from n normal draws: sqrt(2/n).
        assert!((var / exact - 1.0).abs() < 4.5 * (2.0 / n as f64).sqrt());
    }
}
