//! MoRPI on simulated snake motion: the gain is calibrated on training runs only, and on
//! held-out runs of the same motion family (other seeds, other speed, period and amplitude
//! on the training relation) the travelled distance is within 5 % and the position error is
//! below the plain 2D INS's (the MoRPI paper's claim for periodic motion).
//!
//! The motion family. MoRPI's stride law maps a signal range to the path length of one
//! period, v T = k (range)^(1/4). For MoRPI-G the range of w_z is 2 A (2 pi / T) (heading
//! amplitude A), so the family keeps v T^(5/4) / A^(1/4) fixed; for MoRPI-A the range of
//! f_y = v psi' is 2 v A (2 pi / T), so it keeps v^(3/4) T^(5/4) / A^(1/4) fixed. Each
//! variant's held-out runs move period and amplitude and set the speed from its relation
//! (docs/physics.md section 4: one gain is right only while speed, period and amplitude keep the
//! training relation).
//!
//! The IMU is the Xsens DOT preset (white noise and in-run bias drawn per seed) plus one fixed
//! residual turn-on bias, the same unit in every run: accelerometer (1, -1, 0.5) mg, gyro
//! 0.1 deg/s per axis. That is an uncalibrated consumer IMU, as MoRPI targets, and still 10x
//! below the raw DOT gyro bias of about 1 deg/s seen on real data (docs/physics.md section 2).
//! A fixed unit makes the INS comparison deterministic; a per-run draw would let a lucky small
//! bias decide it. MoRPI's guard against noise strides takes the preset's white-noise density
//! (as the study does from each record's IMU figures).

use baselines::ins::{Ins2d, Ins2dParams};
use baselines::metrics::{
    evaluate_at_estimate_epochs, evaluate_at_truth_epochs, polyline_length, ErrorPlane,
};
use baselines::morpi::{Morpi, MorpiCalibration, MorpiParams, MorpiVariant, TrainingRun};
use nav::{ImuSample, Navigator, PoseSample};
use sim::datasets;
use sim::trajectory::{SegmentSpec, TrajectorySpec};

/// Held-out distance error bound (the brief's acceptance level).
const DISTANCE_TOL: f64 = 0.05;
/// Base of the family: the built-in `snake` scenario's period \[s\], amplitude \[deg\], speed [m/s].
const BASE: (f64, f64, f64) = (3.5, 35.0, 0.8);
/// Training seeds and held-out seeds (disjoint).
const TRAIN_SEEDS: [u64; 3] = [101, 102, 103];
const TEST_SEEDS: [u64; 2] = [201, 202];
/// Held-out (period \[s\], amplitude \[deg\]) pairs; the speed follows the variant's relation.
const HELD_OUT: [(f64, f64); 2] = [(3.2, 32.0), (3.8, 38.0)];

struct Run {
    imu: Vec<ImuSample>,
    truth: Vec<PoseSample>,
    length: f64,
    /// White-noise density of the accelerometer [m/s^2/sqrt(Hz)] and gyro [rad/s/sqrt(Hz)].
    densities: (f64, f64),
}

impl Run {
    /// The density of the axis `variant` segments.
    fn density(&self, variant: MorpiVariant) -> Option<f64> {
        Some(match variant {
            MorpiVariant::Accel => self.densities.0,
            MorpiVariant::Gyro => self.densities.1,
        })
    }
}

/// The speed that keeps the variant's relation for period `t` and amplitude `a`.
fn speed_on_relation(variant: MorpiVariant, t: f64, a: f64) -> f64 {
    let (t0, a0, v0) = BASE;
    match variant {
        // v T^(5/4) / A^(1/4) = const
        MorpiVariant::Gyro => v0 * (a / a0).powf(0.25) * (t / t0).powf(-1.25),
        // v^(3/4) T^(5/4) / A^(1/4) = const
        MorpiVariant::Accel => v0 * (a / a0).powf(1.0 / 3.0) * (t / t0).powf(-5.0 / 3.0),
    }
}

fn simulate(seed: u64, period: f64, amplitude: f64, speed: f64) -> Run {
    let mut spec = datasets::scenario_spec("snake").unwrap();
    spec.seed = seed;
    let TrajectorySpec::Snake(snake) = &mut spec.trajectory else {
        panic!("the built-in snake scenario is a snake trajectory");
    };
    snake.period_s = period;
    snake.amplitude_deg = amplitude;
    let TrajectorySpec::Segments(base) = snake.base.as_mut() else {
        panic!("the built-in snake has a segment base");
    };
    for seg in &mut base.segments {
        if let SegmentSpec::Speed { to_mps, .. } = seg {
            *to_mps = speed;
        }
    }
    let errors = "[accel]\nturn_on_bias_fixed_mg = [1.0, -1.0, 0.5]\n\
                  [gyro]\nturn_on_bias_fixed_deg_per_h = [360.0, -360.0, 360.0]\n";
    spec.imus[0].errors = Some(toml::from_str(errors).unwrap());
    let scenario = sim::Scenario::from_spec(&spec, "morpi test").unwrap();
    let out = sim::simulate(&scenario, 0).unwrap();
    let truth = out.imu_truth(0).unwrap();
    let model = &scenario.imus()[0].model;
    Run {
        length: polyline_length(&truth, ErrorPlane::Horizontal),
        imu: out.imus[0].rates.clone(),
        truth,
        densities: (model.accel().noise_density(), model.gyro().noise_density()),
    }
}

fn check_variant(variant: MorpiVariant) {
    let params = MorpiParams::defaults(variant);
    let (t0, a0, v0) = BASE;
    let training: Vec<Run> = TRAIN_SEEDS
        .iter()
        .map(|&s| simulate(s, t0, a0, v0))
        .collect();
    let pairs: Vec<TrainingRun> = training
        .iter()
        .map(|r| TrainingRun {
            imu: &r.imu,
            path_length_m: r.length,
            noise_density: r.density(variant),
        })
        .collect();
    let cal = MorpiCalibration::fit_with_lengths(&params, &pairs).unwrap();
    println!(
        "{}: gain {:.4} (per run {:?})",
        variant.name(),
        cal.gain,
        cal.per_trajectory
    );
    for (&seed, &(t, a)) in TEST_SEEDS.iter().zip(HELD_OUT.iter()) {
        let v = speed_on_relation(variant, t, a);
        let run = simulate(seed, t, a, v);
        let mut morpi = Morpi::new(params, cal.gain)
            .unwrap()
            .with_sensor_density(run.density(variant));
        morpi.navigate(&run.imu, &run.truth[0]).unwrap();
        let distance: f64 = morpi.segments().iter().map(|s| s.length).sum();
        let rel = distance / run.length - 1.0;
        let m = evaluate_at_estimate_epochs(
            morpi.segment_end_poses(),
            &run.truth,
            ErrorPlane::Horizontal,
            Some(run.length),
        )
        .unwrap();
        let ins = Ins2d::new(Ins2dParams::default())
            .navigate(&run.imu, &run.truth[0])
            .unwrap();
        let i =
            evaluate_at_truth_epochs(&ins, &run.truth, ErrorPlane::Horizontal, Some(run.length))
                .unwrap();
        println!(
            "{} held-out T {t} s, A {a} deg, v {v:.3} m/s: D {:.1} m, distance error {:+.2} %, \
             PRMSE MoRPI {:.2} m vs INS {:.2} m, FDE {:.2} vs {:.2} m",
            variant.name(),
            run.length,
            rel * 100.0,
            m.prmse,
            i.prmse,
            m.fde,
            i.fde
        );
        assert!(rel.abs() < DISTANCE_TOL, "distance error {rel}");
        assert!(
            m.prmse < i.prmse,
            "MoRPI {} m vs INS {} m",
            m.prmse,
            i.prmse
        );
    }
}

#[test]
fn morpi_g_generalises_within_the_motion_family_and_beats_ins() {
    check_variant(MorpiVariant::Gyro);
}

#[test]
fn morpi_a_generalises_within_the_motion_family_and_beats_ins() {
    check_variant(MorpiVariant::Accel);
}

#[test]
fn morpi_finds_no_strides_on_a_plain_circle() {
    // rosbot-circle: constant turn rate and lateral force, no periodic swing. MoRPI has no
    // peaks to cut at, so its distance is meaningless there (see baselines::morpi docs).
    let sc = datasets::scenario("rosbot-circle").unwrap();
    let out = sim::simulate(&sc, 0).unwrap();
    for variant in [MorpiVariant::Accel, MorpiVariant::Gyro] {
        // every IMU of the circle (three mounting points): no peak stands out, so MoRPI refuses
        // the run instead of scoring a meaningless distance (with the sensor's noise figure,
        // as the study runs it)
        for (imu, cfg) in out.imus.iter().zip(sc.imus()) {
            let density = match variant {
                MorpiVariant::Accel => cfg.model.accel().noise_density(),
                MorpiVariant::Gyro => cfg.model.gyro().noise_density(),
            };
            let r = baselines::morpi::segments(
                &MorpiParams::defaults(variant),
                &imu.rates,
                Some(density),
            );
            assert!(
                matches!(r, Err(baselines::Error::NoPeriodicMotion { .. })),
                "{} on {}: {:?} segments",
                variant.name(),
                imu.name,
                r.map(|s| s.len())
            );
        }
    }
}
