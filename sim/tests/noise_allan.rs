//! Statistics: a long static simulation recovers its own noise parameters from the Allan
//! deviation.
//!
//! A static, level IMU (f = (0, 0, -g), w = 0) is corrupted by one error term at a time and by
//! all stochastic terms together; the overlapping Allan deviation of the three axes, pooled
//! (the axes are independent with the same parameters), is fitted with the standard model. The
//! fit must return the white-noise density N, the bias instability B (the Gauss-Markov Allan
//! maximum, as the error model defines it) and the random walk K that went in, within the fit's
//! 95 % interval or [`REL_TOL`]. Record lengths are chosen for power: the Gauss-Markov records
//! span thousands of correlation times, so a mix-up of the GM mapping (B/0.617 vs B/0.664, 7 %)
//! is caught by the sharper peak check [`PEAK_TOL`].

use nav::units::STANDARD_GRAVITY;
use nav::{Body, ImuIncrement, ImuSample, Vec3};
use sim::allan::{self, AllanPoint};
use sim::imu_errors::{process, ImuErrorModel, ImuErrorSpec};
use sim::rng::{StreamKey, Term};

/// Relative tolerance allowed by the test brief when the truth is outside the fit interval.
const REL_TOL: f64 = 0.15;
/// Confidence level of the Allan and fit intervals.
const CONFIDENCE: f64 = 0.95;
/// Tolerance of the Allan maximum against B in the GM-only run: the pooled point at
/// tau = 1.89 T has edf of several thousand (sigma of the deviation about 1 %), so 4 % is
/// four standard errors and still below the 7 % of the wrong (flicker) mapping.
const PEAK_TOL: f64 = 0.04;
/// Log-spaced cluster sizes per decade.
const PER_DECADE: usize = 8;

fn static_imu(rate_hz: f64, seconds: f64) -> Vec<ImuSample> {
    let n = (rate_hz * seconds).round() as usize;
    (0..n)
        .map(|k| ImuSample {
            t: k as f64 / rate_hz,
            f_b: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
            w_b: Vec3::zeros(),
        })
        .collect()
}

fn key(seed: u64) -> StreamKey {
    StreamKey::new(seed, 0, 0, Term::Experiment)
}

/// Pooled Allan curve of the three axes of `series` (one Vec3 per sample).
fn pooled_allan(series: &[Vec3<Body>], dt: f64) -> Vec<AllanPoint> {
    let curves: Vec<Vec<AllanPoint>> = (0..3)
        .map(|axis| {
            let y: Vec<f64> = series.iter().map(|v| v.to_array()[axis]).collect();
            allan::allan_deviation(&y, dt, PER_DECADE, CONFIDENCE).unwrap()
        })
        .collect();
    allan::pool(&curves, CONFIDENCE).unwrap()
}

fn gyro_allan(spec: &ImuErrorSpec, rate_hz: f64, seconds: f64, seed: u64) -> Vec<AllanPoint> {
    let model = ImuErrorModel::from_spec(spec, "imu").unwrap();
    let out = model
        .corrupt_rates(&static_imu(rate_hz, seconds), rate_hz, key(seed))
        .unwrap();
    let w: Vec<Vec3<Body>> = out.iter().map(|s| s.w_b).collect();
    pooled_allan(&w, 1.0 / rate_hz)
}

fn accel_allan(spec: &ImuErrorSpec, rate_hz: f64, seconds: f64, seed: u64) -> Vec<AllanPoint> {
    let model = ImuErrorModel::from_spec(spec, "imu").unwrap();
    let out = model
        .corrupt_rates(&static_imu(rate_hz, seconds), rate_hz, key(seed))
        .unwrap();
    // Remove the constant gravity reading; the Allan deviation ignores it anyway.
    let f: Vec<Vec3<Body>> = out.iter().map(|s| s.f_b).collect();
    pooled_allan(&f, 1.0 / rate_hz)
}

fn assert_recovered(what: &str, est: allan::Estimate, truth: f64) {
    eprintln!(
        "{what}: truth {truth:.4e} fit {:.4e} [{:.4e}, {:.4e}] ratio {:.4}",
        est.value,
        est.lo,
        est.hi,
        est.value / truth
    );
    assert!(
        est.contains(truth) || est.relative_error(truth) < REL_TOL,
        "{what}: truth {truth:e}, fit {:e} in [{:e}, {:e}]",
        est.value,
        est.lo,
        est.hi
    );
}

#[test]
fn white_noise_alone_is_recovered_as_noise_density() {
    let mut spec = ImuErrorSpec::default();
    spec.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    let truth = ImuErrorModel::from_spec(&spec, "")
        .unwrap()
        .gyro()
        .noise_density();
    let pts = gyro_allan(&spec, 100.0, 600.0, 1);
    let fit = allan::fit_standard(&pts, CONFIDENCE).unwrap();
    assert_recovered("gyro N (white only)", fit.white_noise, truth);
}

#[test]
fn gauss_markov_alone_peaks_at_the_bias_instability() {
    // T = 1 s over 4000 s: the record spans 4000 correlation times.
    let mut spec = ImuErrorSpec::default();
    spec.gyro.bias_instability_deg_per_h = 10.0;
    spec.gyro.bias_correlation_time_s = 1.0;
    let m = ImuErrorModel::from_spec(&spec, "").unwrap();
    let (b, t) = (m.gyro().bias_instability(), m.gyro().correlation_time());
    let pts = gyro_allan(&spec, 50.0, 4000.0, 2);
    let peak = pts.iter().max_by(|a, b| a.adev.total_cmp(&b.adev)).unwrap();
    eprintln!(
        "GM peak {:.4e} at tau {:.3} s (B {b:.4e}, expected tau {:.3} s), edf {:.0}",
        peak.adev,
        peak.tau,
        process::GM_ALLAN_PEAK_TAU_OVER_T * t,
        peak.edf
    );
    assert!(
        (peak.adev / b - 1.0).abs() < PEAK_TOL,
        "peak {} vs B {b}",
        peak.adev
    );
    let fit = allan::fit_gauss_markov(&pts, CONFIDENCE).unwrap();
    assert_recovered("gyro B (GM only)", fit.bias_instability(), b);
    eprintln!("fitted T {:?} s (truth {t})", fit.correlation_time);
    assert!((fit.correlation_time.value / t - 1.0).abs() < REL_TOL);
}

#[test]
fn random_walk_alone_is_recovered_as_rate_random_walk() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.random_walk_ug_per_sqrt_s = 10.0;
    let truth = ImuErrorModel::from_spec(&spec, "")
        .unwrap()
        .accel()
        .random_walk();
    let pts = accel_allan(&spec, 50.0, 2000.0, 3);
    let fit = allan::fit_standard(&pts, CONFIDENCE).unwrap();
    assert_recovered("accel K (RW only)", fit.random_walk, truth);
}

/// A spec with the three stochastic terms separated on the Allan plot: white noise dominates
/// below about 2 s, the Gauss-Markov bump sits at 19 s, the random walk takes over above 200 s.
/// A day at 5 Hz gives about 400 random-walk-dominated clusters of 200 s: the spread of the
/// fitted K over seeds is about 3 % (B 0.6 %, N 0.1 %; `examples/error_model_bench.rs -- allan`), so 15 % is
/// a five-sigma check.
fn gyro_all_terms() -> ImuErrorSpec {
    let mut spec = ImuErrorSpec::default();
    spec.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    spec.gyro.bias_instability_deg_per_h = 20.0;
    spec.gyro.bias_correlation_time_s = 10.0;
    spec.gyro.random_walk_deg_per_h_per_sqrt_h = 150.0;
    spec
}

#[test]
fn all_stochastic_terms_together_are_each_recovered() {
    let spec = gyro_all_terms();
    let m = ImuErrorModel::from_spec(&spec, "").unwrap();
    let g = m.gyro();
    let pts = gyro_allan(&spec, 5.0, 24.0 * 3600.0, 4);
    let fit = allan::fit_gauss_markov(&pts, CONFIDENCE).unwrap();
    eprintln!(
        "fitted T {:?} s (truth {})",
        fit.correlation_time,
        g.correlation_time()
    );
    assert_recovered("gyro N (together)", fit.white_noise, g.noise_density());
    assert_recovered(
        "gyro B (together)",
        fit.bias_instability(),
        g.bias_instability(),
    );
    assert_recovered("gyro K (together)", fit.random_walk, g.random_walk());
}

#[test]
fn increments_carry_the_same_allan_signature_as_rates() {
    // The increment model integrates the same processes: dtheta / dt has the rate signature.
    let spec = gyro_all_terms();
    let m = ImuErrorModel::from_spec(&spec, "").unwrap();
    let g = m.gyro();
    let rate = 5.0;
    let dt = 1.0 / rate;
    let n = (24.0 * 3600.0 * rate) as usize;
    let ideal: Vec<ImuIncrement> = (1..=n)
        .map(|k| ImuIncrement {
            t: k as f64 * dt,
            dt,
            dtheta: Vec3::zeros(),
            dv: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY * dt),
        })
        .collect();
    let out = m.corrupt_increments(&ideal, rate, key(5)).unwrap();
    let w: Vec<Vec3<Body>> = out.iter().map(|i| i.dtheta * (1.0 / dt)).collect();
    let fit = allan::fit_gauss_markov(&pooled_allan(&w, dt), CONFIDENCE).unwrap();
    assert_recovered("gyro N (increments)", fit.white_noise, g.noise_density());
    assert_recovered(
        "gyro B (increments)",
        fit.bias_instability(),
        g.bias_instability(),
    );
    assert_recovered("gyro K (increments)", fit.random_walk, g.random_walk());
}

#[test]
fn standard_fit_recovers_white_noise_and_random_walk_of_an_accelerometer() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.noise_density_ug_per_sqrt_hz = 120.0;
    spec.accel.random_walk_ug_per_sqrt_s = 20.0;
    let a = ImuErrorModel::from_spec(&spec, "").unwrap().accel().clone();
    // Crossover at 10 s; 12 h gives about 4000 random-walk-dominated clusters.
    let pts = accel_allan(&spec, 5.0, 12.0 * 3600.0, 6);
    let fit = allan::fit_standard(&pts, CONFIDENCE).unwrap();
    assert_recovered("accel N (white + RW)", fit.white_noise, a.noise_density());
    assert_recovered("accel K (white + RW)", fit.random_walk, a.random_walk());
}
