//! Applying the model: the per-triad stochastic generators and the output chain
//! (sensitivity matrix, biases, noise, saturation, quantization), for rates and increments.

use super::constants::RunConstants;
use super::model::TriadErrors;
use super::process::{GaussMarkovTriad, RandomWalkTriad, WhiteTriad};
use super::ImuErrorModel;
use crate::rng::{StreamKey, Term};
use nalgebra::Matrix3;
use nav::{Body, ImuIncrement, ImuSample, Vec3};

/// The stochastic error parts of one triad, one entry per sample (rates) or per interval
/// (increments: the integral over the interval). Terms that are off hold zeros.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StochasticSeries {
    /// White noise [unit] (increments: [unit s]).
    pub white: Vec<Vec3<Body>>,
    /// Bias instability (Gauss-Markov) [unit] (increments: [unit s]).
    pub bias_instability: Vec<Vec3<Body>>,
    /// Random walk [unit] (increments: [unit s]).
    pub random_walk: Vec<Vec3<Body>>,
}

/// Every random part of one IMU run, as the model adds it.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorRealisation {
    /// The per-run constants.
    pub constants: RunConstants,
    /// Accelerometer stochastic parts [m/s^2] (increments: [m/s]).
    pub accel: StochasticSeries,
    /// Gyro stochastic parts [rad/s] (increments: \[rad\]).
    pub gyro: StochasticSeries,
}

/// The three stochastic generators of one triad; `None` for a term that is off.
struct TriadStreams {
    white: Option<WhiteTriad>,
    gm: Option<GaussMarkovTriad>,
    rw: Option<RandomWalkTriad>,
}

/// The streams of one triad.
#[derive(Clone, Copy)]
struct TriadTerms {
    white: Term,
    gm: Term,
    gm_integral: Term,
    rw: Term,
    rw_integral: Term,
}

const ACCEL_TERMS: TriadTerms = TriadTerms {
    white: Term::AccelWhiteNoise,
    gm: Term::AccelBiasInstability,
    gm_integral: Term::AccelBiasInstabilityIntegral,
    rw: Term::AccelRandomWalk,
    rw_integral: Term::AccelRandomWalkIntegral,
};
const GYRO_TERMS: TriadTerms = TriadTerms {
    white: Term::GyroWhiteNoise,
    gm: Term::GyroBiasInstability,
    gm_integral: Term::GyroBiasInstabilityIntegral,
    rw: Term::GyroRandomWalk,
    rw_integral: Term::GyroRandomWalkIntegral,
};

/// One epoch of stochastic errors: (white, bias instability, random walk).
type Parts = (Vec3<Body>, Vec3<Body>, Vec3<Body>);

impl TriadStreams {
    fn new(t: &TriadErrors, key: StreamKey, terms: TriadTerms) -> Self {
        Self {
            white: (t.noise_density > 0.0)
                .then(|| WhiteTriad::new(t.noise_density, key.with_term(terms.white).rng())),
            gm: (t.bias_instability > 0.0).then(|| {
                GaussMarkovTriad::new(
                    t.gauss_markov_sigma(),
                    t.correlation_time,
                    key.with_term(terms.gm).rng(),
                    key.with_term(terms.gm_integral).rng(),
                )
            }),
            rw: (t.random_walk > 0.0).then(|| {
                RandomWalkTriad::new(
                    t.random_walk,
                    key.with_term(terms.rw).rng(),
                    key.with_term(terms.rw_integral).rng(),
                )
            }),
        }
    }

    /// The parts at the next rate sample, `h` after the previous one.
    #[inline]
    fn sample(&mut self, h: f64, rate_hz: f64) -> Parts {
        let z = Vec3::zeros();
        (
            self.white.as_mut().map_or(z, |p| p.next_sample(rate_hz)),
            self.gm.as_mut().map_or(z, |p| p.next_sample(h)),
            self.rw.as_mut().map_or(z, |p| p.next_sample(h)),
        )
    }

    /// The integrals of the parts over the next interval of length `h`.
    fn increment(&mut self, h: f64) -> Parts {
        let z = Vec3::zeros();
        (
            self.white.as_mut().map_or(z, |p| p.next_increment(h)),
            self.gm.as_mut().map_or(z, |p| p.next_increment(h)),
            self.rw.as_mut().map_or(z, |p| p.next_increment(h)),
        )
    }
}

/// The deterministic output chain of one triad.
struct Output<'a> {
    t: &'a TriadErrors,
    matrix: Option<Matrix3<f64>>,
    bias: Vec3<Body>,
    /// Quantization residual carried between increments.
    carry: Vec3<Body>,
}

impl<'a> Output<'a> {
    fn new(t: &'a TriadErrors, matrix: Matrix3<f64>, bias: Vec3<Body>) -> Self {
        Self {
            t,
            matrix: t.has_matrix().then_some(matrix),
            bias,
            carry: Vec3::zeros(),
        }
    }

    #[inline]
    fn sensed(&self, x: Vec3<Body>) -> Vec3<Body> {
        match &self.matrix {
            Some(c) => Vec3::from_vector(c * x.vector()),
            None => x,
        }
    }

    /// A rate sample: `x` the ideal value, `extra` the g-sensitivity term.
    #[inline]
    fn rate(&self, x: Vec3<Body>, extra: Option<Vec3<Body>>, p: Parts) -> Vec3<Body> {
        let mut y = self.sensed(x);
        if let Some(e) = extra {
            y += e;
        }
        y = y + self.bias + p.1 + p.2 + p.0;
        if let Some(r) = self.t.range {
            y = clamp(y, r);
        }
        if self.t.quantization > 0.0 {
            y = round_to(y, self.t.quantization);
        }
        y
    }

    /// An increment over `h`.
    fn increment(
        &mut self,
        x: Vec3<Body>,
        extra: Option<Vec3<Body>>,
        p: Parts,
        h: f64,
    ) -> Vec3<Body> {
        let mut y = self.sensed(x);
        if let Some(e) = extra {
            y += e;
        }
        y = y + self.bias * h + p.1 + p.2 + p.0;
        if let Some(r) = self.t.range {
            y = clamp(y, r * h);
        }
        let q = self.t.increment_quantization;
        if q > 0.0 {
            let total = y + self.carry;
            y = round_to(total, q);
            self.carry = total - y;
        }
        y
    }
}

fn clamp(v: Vec3<Body>, r: f64) -> Vec3<Body> {
    Vec3::new(v.x().clamp(-r, r), v.y().clamp(-r, r), v.z().clamp(-r, r))
}

fn round_to(v: Vec3<Body>, q: f64) -> Vec3<Body> {
    let r = |a: f64| (a / q).round() * q;
    Vec3::new(r(v.x()), r(v.y()), r(v.z()))
}

fn g_term(m: &ImuErrorModel, c: &RunConstants, f: Vec3<Body>) -> Option<Vec3<Body>> {
    (m.g_sensitivity_sigma > 0.0).then(|| Vec3::from_vector(c.g_sensitivity * f.vector()))
}

pub(super) fn corrupt_rates(
    m: &ImuErrorModel,
    ideal: &[ImuSample],
    rate_hz: f64,
    key: StreamKey,
) -> Vec<ImuSample> {
    if m.is_ideal() {
        return ideal.to_vec();
    }
    let c = m.run_constants(key);
    let mut sa = TriadStreams::new(&m.accel, key, ACCEL_TERMS);
    let mut sg = TriadStreams::new(&m.gyro, key, GYRO_TERMS);
    let oa = Output::new(&m.accel, c.accel_matrix, c.accel_bias);
    let og = Output::new(&m.gyro, c.gyro_matrix, c.gyro_bias);
    let mut previous_t = ideal.first().map_or(0.0, |s| s.t);
    ideal
        .iter()
        .map(|s| {
            let h = s.t - previous_t;
            previous_t = s.t;
            ImuSample {
                t: s.t,
                f_b: oa.rate(s.f_b, None, sa.sample(h, rate_hz)),
                w_b: og.rate(s.w_b, g_term(m, &c, s.f_b), sg.sample(h, rate_hz)),
            }
        })
        .collect()
}

pub(super) fn corrupt_increments(
    m: &ImuErrorModel,
    ideal: &[ImuIncrement],
    key: StreamKey,
) -> Vec<ImuIncrement> {
    if m.is_ideal() {
        return ideal.to_vec();
    }
    let c = m.run_constants(key);
    let mut sa = TriadStreams::new(&m.accel, key, ACCEL_TERMS);
    let mut sg = TriadStreams::new(&m.gyro, key, GYRO_TERMS);
    let mut oa = Output::new(&m.accel, c.accel_matrix, c.accel_bias);
    let mut og = Output::new(&m.gyro, c.gyro_matrix, c.gyro_bias);
    ideal
        .iter()
        .map(|i| ImuIncrement {
            t: i.t,
            dt: i.dt,
            dv: oa.increment(i.dv, None, sa.increment(i.dt), i.dt),
            dtheta: og.increment(i.dtheta, g_term(m, &c, i.dv), sg.increment(i.dt), i.dt),
        })
        .collect()
}

fn push(series: &mut StochasticSeries, p: Parts) {
    series.white.push(p.0);
    series.bias_instability.push(p.1);
    series.random_walk.push(p.2);
}

fn with_capacity(n: usize) -> StochasticSeries {
    StochasticSeries {
        white: Vec::with_capacity(n),
        bias_instability: Vec::with_capacity(n),
        random_walk: Vec::with_capacity(n),
    }
}

pub(super) fn realise_rates(
    m: &ImuErrorModel,
    times: &[f64],
    rate_hz: f64,
    key: StreamKey,
) -> ErrorRealisation {
    let mut sa = TriadStreams::new(&m.accel, key, ACCEL_TERMS);
    let mut sg = TriadStreams::new(&m.gyro, key, GYRO_TERMS);
    let (mut accel, mut gyro) = (with_capacity(times.len()), with_capacity(times.len()));
    let mut previous_t = times.first().copied().unwrap_or(0.0);
    for t in times {
        let h = t - previous_t;
        previous_t = *t;
        push(&mut accel, sa.sample(h, rate_hz));
        push(&mut gyro, sg.sample(h, rate_hz));
    }
    ErrorRealisation {
        constants: m.run_constants(key),
        accel,
        gyro,
    }
}

pub(super) fn realise_increments(
    m: &ImuErrorModel,
    dts: &[f64],
    key: StreamKey,
) -> ErrorRealisation {
    let mut sa = TriadStreams::new(&m.accel, key, ACCEL_TERMS);
    let mut sg = TriadStreams::new(&m.gyro, key, GYRO_TERMS);
    let (mut accel, mut gyro) = (with_capacity(dts.len()), with_capacity(dts.len()));
    for h in dts {
        push(&mut accel, sa.increment(*h));
        push(&mut gyro, sg.increment(*h));
    }
    ErrorRealisation {
        constants: m.run_constants(key),
        accel,
        gyro,
    }
}
