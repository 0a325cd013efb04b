//! Measurements of the IMU error model.
//!
//! - `cargo run --release -p sim --example error_model_bench`: throughput of `corrupt_rates`
//!   and `corrupt_increments` (the `xsens-dot` preset, and every term switched on).
//! - `cargo run --release -p sim --example error_model_bench -- allan`: spread over seeds of the
//!   Allan-fit estimates for the designs of `tests/noise_allan.rs` (three axes pooled), and the
//!   coverage of the fit's nominal 95 % intervals.

use nav::{Body, ImuSample, Vec3};
use sim::allan::{self, AllanPoint, Estimate};
use sim::imu_errors::{ImuErrorModel, ImuErrorSpec};
use sim::presets;
use sim::rng::{StreamKey, Term};
use std::time::Instant;

fn main() -> Result<(), sim::Error> {
    if std::env::args().nth(1).as_deref() == Some("allan") {
        return allan_spread();
    }
    throughput()
}

fn throughput() -> Result<(), sim::Error> {
    let preset = presets::load("xsens-dot")?;
    let mut spec = preset.errors.clone();
    spec.accel.random_walk_ug_per_sqrt_s = 5.0;
    spec.accel.turn_on_bias_mg = 2.0;
    spec.accel.scale_factor_ppm = 1000.0;
    spec.accel.misalignment_mrad = 1.0;
    spec.accel.quantization_mg = 0.1;
    spec.accel.velocity_quantization_mm_per_s = 0.01;
    spec.gyro.random_walk_deg_per_h_per_sqrt_h = 5.0;
    spec.gyro.turn_on_bias_deg_per_h = 100.0;
    spec.gyro.scale_factor_ppm = 1000.0;
    spec.gyro.misalignment_mrad = 1.0;
    spec.gyro.g_sensitivity_deg_per_h_per_g = 10.0;
    spec.gyro.angle_quantization_urad = 1.0;
    let full = ImuErrorModel::from_spec(&spec, "imu")?;
    let dot = preset.model()?;
    let rate = preset.rate_hz;
    let n = 2_000_000;
    let ideal: Vec<ImuSample> = (0..n)
        .map(|k| ImuSample {
            t: k as f64 / rate,
            f_b: Vec3::new(0.1, -0.2, -9.8),
            w_b: Vec3::new(0.01, 0.02, 0.3),
        })
        .collect();
    let increments = nav::increments_from_rates(&ideal);
    let key = StreamKey::new(1, 0, 0, Term::Experiment);
    for (name, model) in [("xsens-dot preset", &dot), ("every term on", &full)] {
        let start = Instant::now();
        let out = model.corrupt_rates(&ideal, rate, key)?;
        let rates_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let out_inc = model.corrupt_increments(&increments, rate, key)?;
        let inc_s = start.elapsed().as_secs_f64();
        println!(
            "{name:>16}: corrupt_rates {:.2} M samples/s, corrupt_increments {:.2} M samples/s ({} / {} samples; last f_z {:.4})",
            n as f64 / rates_s / 1e6,
            increments.len() as f64 / inc_s / 1e6,
            out.len(),
            out_inc.len(),
            out[n - 1].f_b.z()
        );
    }
    Ok(())
}

/// Mean and standard deviation of `estimate / truth`, and how often the interval held the truth.
#[derive(Default)]
struct Tally {
    ratios: Vec<f64>,
    covered: usize,
}

impl Tally {
    fn add(&mut self, e: Estimate, truth: f64) {
        if truth > 0.0 {
            self.ratios.push(e.value / truth);
            self.covered += usize::from(e.contains(truth));
        }
    }
    fn show(&self) -> String {
        if self.ratios.is_empty() {
            return "-".into();
        }
        let n = self.ratios.len() as f64;
        let mean = self.ratios.iter().sum::<f64>() / n;
        let var = self.ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0);
        format!(
            "{mean:.4} +- {:.4} (covered {}/{})",
            var.sqrt(),
            self.covered,
            self.ratios.len()
        )
    }
}

fn pooled(series: &[Vec3<Body>], dt: f64) -> Result<Vec<AllanPoint>, sim::Error> {
    let curves = (0..3)
        .map(|a| {
            let y: Vec<f64> = series.iter().map(|v| v.to_array()[a]).collect();
            allan::allan_deviation(&y, dt, 8, 0.95)
        })
        .collect::<Result<Vec<_>, _>>()?;
    allan::pool(&curves, 0.95)
}

fn spread(
    name: &str,
    spec: &ImuErrorSpec,
    rate: f64,
    seconds: f64,
    gm: bool,
) -> Result<(), sim::Error> {
    let m = ImuErrorModel::from_spec(spec, "")?;
    let g = m.gyro();
    let dt = 1.0 / rate;
    let ideal: Vec<ImuSample> = (0..(rate * seconds) as usize)
        .map(|k| ImuSample {
            t: k as f64 * dt,
            f_b: Vec3::zeros(),
            w_b: Vec3::zeros(),
        })
        .collect();
    let (mut n, mut b, mut k, mut t) = (
        Tally::default(),
        Tally::default(),
        Tally::default(),
        Tally::default(),
    );
    for seed in 0..24 {
        let out = m.corrupt_rates(&ideal, rate, StreamKey::new(seed, 0, 0, Term::Experiment))?;
        let w: Vec<Vec3<Body>> = out.iter().map(|s| s.w_b).collect();
        let pts = pooled(&w, dt)?;
        if gm {
            let f = allan::fit_gauss_markov(&pts, 0.95)?;
            n.add(f.white_noise, g.noise_density());
            b.add(f.bias_instability(), g.bias_instability());
            k.add(f.random_walk, g.random_walk());
            t.add(
                f.correlation_time,
                if g.bias_instability() > 0.0 {
                    g.correlation_time()
                } else {
                    0.0
                },
            );
        } else {
            let f = allan::fit_standard(&pts, 0.95)?;
            n.add(f.white_noise, g.noise_density());
            k.add(f.random_walk, g.random_walk());
        }
    }
    println!(
        "{name}\n  N {}\n  B {}\n  T {}\n  K {}",
        n.show(),
        b.show(),
        t.show(),
        k.show()
    );
    Ok(())
}

fn allan_spread() -> Result<(), sim::Error> {
    let mut s = ImuErrorSpec::default();
    s.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    spread("white only, 600 s at 100 Hz", &s, 100.0, 600.0, false)?;
    let mut s = ImuErrorSpec::default();
    s.gyro.bias_instability_deg_per_h = 10.0;
    s.gyro.bias_correlation_time_s = 1.0;
    spread(
        "Gauss-Markov only (T = 1 s), 4000 s at 50 Hz",
        &s,
        50.0,
        4000.0,
        true,
    )?;
    let mut s = ImuErrorSpec::default();
    s.gyro.random_walk_deg_per_h_per_sqrt_h = 100.0;
    spread("random walk only, 2000 s at 50 Hz", &s, 50.0, 2000.0, false)?;
    let mut s = ImuErrorSpec::default();
    s.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    s.gyro.random_walk_deg_per_h_per_sqrt_h = 100.0;
    spread("white + random walk, 1 h at 50 Hz", &s, 50.0, 3600.0, false)?;
    let mut s = ImuErrorSpec::default();
    s.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
    s.gyro.bias_instability_deg_per_h = 20.0;
    s.gyro.bias_correlation_time_s = 10.0;
    s.gyro.random_walk_deg_per_h_per_sqrt_h = 150.0;
    spread(
        "all three (T = 10 s), 24 h at 5 Hz",
        &s,
        5.0,
        24.0 * 3600.0,
        true,
    )?;
    Ok(())
}
