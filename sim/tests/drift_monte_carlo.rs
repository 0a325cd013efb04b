//! Statistics: Monte Carlo drift of an unaided INS matches the closed forms.
//!
//! A static, level IMU (body axes = NED, f = (0, 0, -g), w = 0) is corrupted by the error model
//! and integrated by nav's flat-Earth mechanization from the exact initial state, so the whole
//! position error comes from the sensor errors. Over t the short-term closed forms
//! (docs/physics.md section 3; Woodman 2007, Groves 2013) are, per horizontal axis:
//!
//! | source | position error std |
//! |---|---|
//! | accelerometer white noise N_a | N_a t^1.5 / sqrt(3) |
//! | gyro white noise N_g through tilt | g N_g t^2.5 / sqrt(20) |
//! | constant gyro bias b through tilt | g b t^3 / 6 |
//!
//! The flat mechanization has constant gravity and no Schuler feedback, so these are exact to
//! first order in the tilt. The Monte Carlo runs use rayon; every run draws from its own keyed
//! stream, so the result is the same on 1 and 2 threads (tested bit for bit).

use nav::state::LocalState;
use nav::strapdown::{integrate_increments, integrate_rates, FlatMechanization};
use nav::units::DEG_PER_H;
use nav::{ImuIncrement, ImuSample, Rotation, Vec3};
use rayon::prelude::*;
use sim::imu_errors::{ImuErrorModel, ImuErrorSpec};
use sim::rng::{StreamKey, Term};

/// Relative tolerance of a Monte Carlo std against its closed form (the test brief's 10 %).
/// With M independent samples the relative standard error of an RMS is 1/sqrt(2M): 600
/// samples give 2.9 %, so 10 % is 3.4 standard errors.
const MC_TOL: f64 = 0.10;
/// Relative tolerance of the ratio of two independent Monte Carlo stds (each 2.9 % standard
/// error, so the ratio has about 4.1 %): 15 % is 3.7 standard errors.
const RATIO_TOL: f64 = 0.15;
/// Gravity of the flat mechanization [m/s^2].
const G: f64 = 9.81;
const MASTER_SEED: u64 = 2024;

fn static_imu(rate_hz: f64, seconds: f64) -> Vec<ImuSample> {
    let n = (rate_hz * seconds).round() as usize + 1;
    (0..n)
        .map(|k| ImuSample {
            t: k as f64 / rate_hz,
            f_b: Vec3::new(0.0, 0.0, -G),
            w_b: Vec3::zeros(),
        })
        .collect()
}

fn static_increments(rate_hz: f64, seconds: f64) -> Vec<ImuIncrement> {
    nav::increments_from_rates(&static_imu(rate_hz, seconds))
}

fn initial() -> LocalState {
    LocalState {
        t: 0.0,
        p_n: Vec3::zeros(),
        v_n: Vec3::zeros(),
        c_b_n: Rotation::identity(),
    }
}

/// Final position error (N, E, D) of one run.
fn run_rates(model: &ImuErrorModel, ideal: &[ImuSample], rate_hz: f64, run: u64) -> [f64; 3] {
    let key = StreamKey::new(MASTER_SEED, run, 0, Term::Experiment);
    let imu = model.corrupt_rates(ideal, rate_hz, key).unwrap();
    let states = integrate_rates(&FlatMechanization::new(G), initial(), &imu);
    states.last().unwrap().p_n.to_array()
}

fn run_increments(
    model: &ImuErrorModel,
    ideal: &[ImuIncrement],
    rate_hz: f64,
    run: u64,
) -> [f64; 3] {
    let key = StreamKey::new(MASTER_SEED, run, 0, Term::Experiment);
    let imu = model.corrupt_increments(ideal, rate_hz, key).unwrap();
    let states = integrate_increments(&FlatMechanization::new(G), initial(), &imu);
    states.last().unwrap().p_n.to_array()
}

/// Final errors of `runs` Monte Carlo runs, in run order, computed in parallel.
fn monte_carlo(spec: &ImuErrorSpec, rate_hz: f64, seconds: f64, runs: u64) -> Vec<[f64; 3]> {
    let model = ImuErrorModel::from_spec(spec, "imu").unwrap();
    let ideal = static_imu(rate_hz, seconds);
    (0..runs)
        .into_par_iter()
        .map(|r| run_rates(&model, &ideal, rate_hz, r))
        .collect()
}

/// RMS about zero (the true mean) over the chosen axes of all runs.
fn rms(errors: &[[f64; 3]], axes: &[usize]) -> f64 {
    let sum: f64 = errors
        .iter()
        .flat_map(|e| axes.iter().map(move |&a| e[a] * e[a]))
        .sum();
    (sum / (errors.len() * axes.len()) as f64).sqrt()
}

fn assert_ratio_within(what: &str, simulated: f64, closed_form: f64, tol: f64) {
    let ratio = simulated / closed_form;
    eprintln!("{what}: simulated {simulated:.5e} closed form {closed_form:.5e} ratio {ratio:.4}");
    assert!((ratio - 1.0).abs() < tol, "{what}: ratio {ratio}");
}

fn assert_ratio(what: &str, simulated: f64, closed_form: f64) {
    assert_ratio_within(what, simulated, closed_form, MC_TOL);
}

#[test]
fn accelerometer_white_noise_drift_matches_n_t_to_the_1_5_over_sqrt3() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.noise_density_ug_per_sqrt_hz = 120.0;
    let n_a = ImuErrorModel::from_spec(&spec, "")
        .unwrap()
        .accel()
        .noise_density();
    let t = 60.0;
    let errors = monte_carlo(&spec, 100.0, t, 200);
    // No gyro error: the attitude stays exact and all three axes are independent samples.
    assert_ratio(
        "accel white, rates",
        rms(&errors, &[0, 1, 2]),
        n_a * t.powf(1.5) / 3f64.sqrt(),
    );
}

#[test]
fn accelerometer_white_noise_drift_from_increments_matches_the_same_closed_form() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.noise_density_ug_per_sqrt_hz = 120.0;
    let model = ImuErrorModel::from_spec(&spec, "").unwrap();
    let n_a = model.accel().noise_density();
    let (rate, t) = (100.0, 60.0);
    let ideal = static_increments(rate, t);
    let errors: Vec<[f64; 3]> = (0..200u64)
        .into_par_iter()
        .map(|r| run_increments(&model, &ideal, rate, r))
        .collect();
    assert_ratio(
        "accel white, increments",
        rms(&errors, &[0, 1, 2]),
        n_a * t.powf(1.5) / 3f64.sqrt(),
    );
}

#[test]
fn constant_gyro_bias_drift_matches_g_b_t_cubed_over_6() {
    // Turn-on bias drawn per run: b ~ N(0, sigma^2) per axis, constant in the run. A bias about
    // x tilts the east channel, about y the north channel.
    let mut spec = ImuErrorSpec::default();
    spec.gyro.turn_on_bias_deg_per_h = 10.0;
    let sigma = 10.0 * DEG_PER_H;
    let t = 30.0;
    let errors = monte_carlo(&spec, 100.0, t, 300);
    assert_ratio(
        "gyro bias",
        rms(&errors, &[0, 1]),
        G * sigma * t.powi(3) / 6.0,
    );
}

#[test]
fn fixed_gyro_bias_drift_equals_the_closed_form_to_first_order() {
    // A known bias: a deterministic check of the same closed form (no sampling error); the
    // remaining difference is second order in the tilt (b t = 0.15 deg here).
    let b = 30.0 * DEG_PER_H;
    let model = ImuErrorModel::ideal().with_turn_on_bias(Vec3::zeros(), Vec3::new(b, 0.0, 0.0));
    let t = 20.0;
    let e = run_rates(&model, &static_imu(100.0, t), 100.0, 0);
    let expected = G * b * t.powi(3) / 6.0;
    eprintln!(
        "fixed bias: east {:.6} m, closed form {expected:.6} m",
        e[1]
    );
    assert!(
        (e[1].abs() / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        e[1]
    );
}

/// Expected horizontal position std of a gyro Gauss-Markov bias (sigma, T) through tilt at
/// time t: p = g int_0^t (t-u)^2/2 b(u) du, so Var = g^2 sigma^2 int int (t-u)^2 (t-v)^2 / 4
/// exp(-|u-v|/T) du dv, by the midpoint rule.
fn gm_tilt_variance(sigma: f64, tc: f64, t: f64) -> f64 {
    let n = 600;
    let h = t / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| (t - (i as f64 + 0.5) * h).powi(2) / 2.0)
        .collect();
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += w[i] * w[j] * (-((i as f64 - j as f64).abs() * h) / tc).exp();
        }
    }
    G * G * sigma * sigma * s * h * h
}

#[test]
fn drift_statistics_do_not_depend_on_the_sample_rate() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.noise_density_ug_per_sqrt_hz = 120.0;
    spec.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    spec.gyro.bias_instability_deg_per_h = 10.0;
    spec.gyro.bias_correlation_time_s = 20.0;
    let m = ImuErrorModel::from_spec(&spec, "").unwrap();
    let t: f64 = 30.0;
    let expected = (m.accel().noise_density().powi(2) * t.powi(3) / 3.0
        + (G * m.gyro().noise_density()).powi(2) * t.powi(5) / 20.0
        + gm_tilt_variance(
            m.gyro().gauss_markov_sigma(),
            m.gyro().correlation_time(),
            t,
        ))
    .sqrt();
    let at_100 = rms(&monte_carlo(&spec, 100.0, t, 300), &[0, 1]);
    let at_400 = rms(&monte_carlo(&spec, 400.0, t, 300), &[0, 1]);
    assert_ratio("mixed, 100 Hz", at_100, expected);
    assert_ratio("mixed, 400 Hz", at_400, expected);
    assert_ratio_within("400 Hz vs 100 Hz", at_400, at_100, RATIO_TOL);
}

#[test]
fn monte_carlo_gives_the_same_bits_on_one_and_two_threads() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.noise_density_ug_per_sqrt_hz = 120.0;
    spec.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    spec.gyro.bias_instability_deg_per_h = 10.0;
    spec.gyro.bias_correlation_time_s = 20.0;
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| monte_carlo(&spec, 100.0, 5.0, 24))
    };
    let bits = |v: Vec<[f64; 3]>| -> Vec<u64> { v.iter().flatten().map(|x| x.to_bits()).collect() };
    let (one, two) = (bits(on(1)), bits(on(2)));
    assert_eq!(one, two);
    assert!(one.iter().any(|&b| b != 0), "errors must not be all zero");
}
