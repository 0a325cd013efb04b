//! A smooth random process with the autocorrelation of a first-order Gauss-Markov process,
//! band-limited so that a truth built on it has continuous derivatives of every order.
//!
//! | symbol | meaning |
//! |---|---|
//! | sigma | standard deviation of the process |
//! | tau | correlation time; beta = 1 / tau |
//! | omega_max | band limit, 2 pi / (shortest period) |
//! | K | number of spectral components |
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
//! 60 s shortest period, and renormalises the rest). Value and derivatives are analytic.
//! Draw with the inverse CDF: omega = beta tan(u atan(omega_max / beta)), u uniform on [0, 1).

use crate::validate::invalid;
use crate::Result;
use rand::Rng;
use std::f64::consts::PI;

/// Largest number of spectral components of one process.
pub const MAX_COMPONENTS: usize = 1024;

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

/// One realisation of the band-limited Gauss-Markov process.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralProcess {
    /// Amplitude of each component, sigma sqrt(2 / K).
    amplitude: f64,
    /// Angular frequencies omega_k \[rad/s\].
    omega: Vec<f64>,
    /// Phases phi_k \[rad\].
    phase: Vec<f64>,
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
        Self {
            amplitude: sigma * (2.0 / components as f64).sqrt(),
            omega,
            phase,
        }
    }

    /// The zero process.
    pub fn zero() -> Self {
        Self {
            amplitude: 0.0,
            omega: Vec::new(),
            phase: Vec::new(),
        }
    }

    /// The value and its first two time derivatives at `t` \[s\].
    pub fn eval(&self, t: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (w, p) in self.omega.iter().zip(&self.phase) {
            let (s, c) = (w * t + p).sin_cos();
            out[0] += c;
            out[1] -= w * s;
            out[2] -= w * w * c;
        }
        out.map(|x| x * self.amplitude)
    }

    /// Whether this is the zero process.
    pub fn is_zero(&self) -> bool {
        self.omega.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    /// The derivatives are those of the value (central differences, h = 1e-3 s on a process
    /// whose fastest component has a 60 s period: truncation ~h^2 omega^3 sigma / 6 < 1e-10).
    #[test]
    fn derivatives_match_finite_differences() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let p = SpectralProcess::draw(&mut rng, 0.1, 300.0, 60.0, 24);
        let h = 1e-3;
        for i in 0..50 {
            let t = i as f64 * 7.3;
            let [_, d1, d2] = p.eval(t);
            let (a, b) = (p.eval(t + h), p.eval(t - h));
            assert!(((a[0] - b[0]) / (2.0 * h) - d1).abs() < 1e-9);
            assert!(((a[1] - b[1]) / (2.0 * h) - d2).abs() < 1e-9);
        }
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
