//! PiDR-EKF: the error-state EKF of `baselines` updated with PiDR-like (p, v, eta) fixes.
//!
//! Data: the simulator's built-in `snake` scenario (60 s of MoRPI-like weave at 0.8 m/s, flat
//! Earth model, one Xsens DOT preset IMU at 120 Hz: white noise and Gauss-Markov bias
//! instability, the same noise model as the filter's default `FilterSpec`), truth at every
//! IMU epoch. A "fake network" is the truth plus seeded Gaussian errors of known sigma, so the
//! filter tests need no training; one short end-to-end test trains a tiny network.
//!
//! Consistency (Bar-Shalom et al. 2001, section 5.4): with white measurement errors of the
//! modelled covariance, each NIS is chi-square(9) and the NIS sequence is white, so K times the
//! mean of K NIS values is chi-square(9 K).

use baselines::ekf::{
    chi_square_quantile, h_eta, ErrorVector, FilterSpec, MeasurementModel, Nominal, ATT, BA, BG, N,
    POS, VEL,
};
use baselines::ins::MechanizationKind;
use nav::{Euler, Geodetic, ImuSample, Navigator, PoseSample, Trajectory, Vec3};
use pidr::pidr_ekf::{
    measurement_noise_from_training,
    noise::{MIN_SIGMA, NOISE_FILE},
    pva_measurement, MeasurementBlocks, MeasurementNoise, PidrEkf, PidrEkfConfig, PidrEkfSpec,
    PidrFix,
};
use pidr::{Error, ModelKind, PidrConfig, TrajectoryData};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Fake-network error sigmas: position N, E, D \[m\], velocity [m/s], roll, pitch, yaw \[rad\].
/// Chosen near what a trained PiDR reaches on the robot data (tens of cm, a few cm/s, about
/// a degree), not tuned.
const SIGMA: [f64; 9] = [
    0.3,
    0.3,
    0.2,
    0.05,
    0.05,
    0.03,
    0.5 * nav::units::DEG,
    0.5 * nav::units::DEG,
    2.0 * nav::units::DEG,
];
/// GT / update interval of the snake scenario (5 Hz) \[s\].
const GT_INTERVAL_S: f64 = 0.2;
/// Seed of the fake network's errors.
const FAKE_SEED: u64 = 7;
/// Central differences with step 1e-6: truncation O(h^2) and round-off 1e-16 / h stay below
/// 1e-8 (the same bound as the baselines H_eta test); 1e-7 leaves a margin.
const FD_TOL: f64 = 1e-7;
/// Single-epoch chi-square(3) 0.999 quantile: a consistent filter's position NEES averaged over
/// time has expectation 3 and cannot exceed this unless the filter is badly over-confident.
const NEES3_BOUND_PROBABILITY: f64 = 0.999;

struct Run {
    imu: Vec<ImuSample>,
    truth: Trajectory,
}

fn snake(run: u64) -> Run {
    let scenario = sim::datasets::scenario("snake").expect("built-in scenario");
    let out = sim::simulate(&scenario, run).expect("simulation");
    let imu = out.imus[0].rates.clone();
    let truth = out.truth_trajectory();
    assert_eq!(imu.len(), truth.len());
    Run { imu, truth }
}

fn perturbed(p: &PoseSample, e: &[f64; 9]) -> PoseSample {
    let eta = p.euler();
    PoseSample {
        t: p.t,
        p_n: p.p_n + Vec3::new(e[0], e[1], e[2]),
        v_n: p.v_n + Vec3::new(e[3], e[4], e[5]),
        c_b_n: Euler::new(eta.roll + e[6], eta.pitch + e[7], eta.yaw + e[8]).to_rotation(),
        geodetic: None,
    }
}

/// Truth plus white Gaussian errors of `SIGMA` at every epoch.
fn white_fake(truth: &[PoseSample], seed: u64) -> Trajectory {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    truth
        .iter()
        .map(|p| {
            let e: [f64; 9] = std::array::from_fn(|i| {
                let z: f64 = StandardNormal.sample(&mut rng);
                SIGMA[i] * z
            });
            perturbed(p, &e)
        })
        .collect()
}

/// Truth plus first-order Gauss-Markov errors with the same marginal sigma and correlation time
/// `tau` \[s\] (what a smooth network's error looks like: slowly varying).
fn correlated_fake(truth: &[PoseSample], tau: f64, seed: u64) -> Trajectory {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut e: [f64; 9] = std::array::from_fn(|i| {
        let z: f64 = StandardNormal.sample(&mut rng);
        SIGMA[i] * z
    });
    let mut out = Vec::with_capacity(truth.len());
    for (k, p) in truth.iter().enumerate() {
        if k > 0 {
            let a = (-(p.t - truth[k - 1].t) / tau).exp();
            for (x, sigma) in e.iter_mut().zip(SIGMA) {
                let z: f64 = StandardNormal.sample(&mut rng);
                *x = a * *x + sigma * (1.0 - a * a).sqrt() * z;
            }
        }
        out.push(perturbed(p, &e));
    }
    out
}

/// The filter config for the snake data: flat mechanization (the scenario's Earth model), R
/// exactly the fake network's (no inflation), updates at the GT rate.
fn exact_r_config() -> PidrEkfConfig {
    let spec = PidrEkfSpec {
        filter: FilterSpec {
            mechanization: MechanizationKind::Flat,
            ..FilterSpec::default()
        },
        r_inflation: 1.0,
        ..PidrEkfSpec::default()
    };
    spec.validate().expect("valid config")
}

fn fake_navigator(
    measured: Trajectory,
    config: PidrEkfConfig,
) -> PidrEkf<impl Fn(&[ImuSample]) -> pidr::Result<Trajectory>> {
    let source = move |_: &[ImuSample]| Ok(measured.clone());
    PidrEkf::new(
        source,
        config,
        MeasurementNoise::from_sigmas(SIGMA, Some(GT_INTERVAL_S)),
    )
    .expect("navigator")
}

fn position_rms_at(est: &[PoseSample], truth: &[PoseSample], epochs: &[usize]) -> f64 {
    let ss: f64 = epochs
        .iter()
        .map(|&k| {
            let d = est[k].p_n - truth[k].p_n;
            d.dot(&d)
        })
        .sum();
    (ss / epochs.len() as f64).sqrt()
}

/// Indices of the IMU epochs at which the filter updated.
fn update_epochs(imu: &[ImuSample], times: &[f64]) -> Vec<usize> {
    times
        .iter()
        .map(|t| {
            imu.iter()
                .position(|s| (s.t - t).abs() < 1e-9)
                .expect("update at an IMU epoch")
        })
        .collect()
}

/// Runs the navigator, returning the poses and the mean position NEES over all epochs.
fn run_with_nees<S: pidr::pidr_ekf::MeasurementSource>(
    nav: &mut PidrEkf<S>,
    run: &Run,
) -> (Trajectory, f64) {
    let mut nees_sum = 0.0;
    let truth = &run.truth;
    let poses = nav
        .run_observed(&run.imu, &truth[0], |k, ekf| {
            nees_sum += ekf
                .nees_position(&truth[k])
                .map_err(|e| Error::InvalidData {
                    trajectory: "nees".into(),
                    reason: e.to_string(),
                })?;
            Ok(())
        })
        .expect("filter run");
    (poses, nees_sum / run.imu.len() as f64)
}

#[test]
fn nis_is_chi_square_consistent_and_position_beats_the_fake_network_under_white_errors() {
    let run = snake(0);
    let fake = white_fake(&run.truth, FAKE_SEED);
    let mut nav = fake_navigator(fake.clone(), exact_r_config());
    let (poses, nees) = run_with_nees(&mut nav, &run);
    assert_eq!(poses.len(), run.imu.len());
    assert!(poses.iter().zip(&run.imu).all(|(p, s)| p.t == s.t));
    let last = nav.last_run().expect("run record");
    // one update every 0.2 s after the start of a 60 s run
    assert_eq!(last.updates.len(), 300);
    let s = last.nis_summary().unwrap().expect("updates");
    let times: Vec<f64> = last.updates.iter().map(|u| u.t).collect();
    let epochs = update_epochs(&run.imu, &times);
    let filter_rms = position_rms_at(&poses, &run.truth, &epochs);
    let fake_rms = position_rms_at(&fake, &run.truth, &epochs);
    eprintln!(
        "white: NIS mean {:.3} (95% interval {:.3}..{:.3}, dof {}, {} updates), fraction above \
         the 95% quantile {:.3}; position NEES mean {nees:.2}; position RMS filter {filter_rms:.4} m \
         vs fake network {fake_rms:.4} m (ratio {:.3})",
        s.mean,
        s.mean_interval.0,
        s.mean_interval.1,
        s.dof,
        s.count,
        s.fraction_above,
        filter_rms / fake_rms
    );
    assert_eq!(s.dof, 9);
    assert!(s.mean_is_consistent(), "{s:?}");
    assert!(filter_rms < fake_rms, "{filter_rms} vs {fake_rms}");
    let nees_bound = chi_square_quantile(3.0, NEES3_BOUND_PROBABILITY).unwrap();
    assert!(nees < nees_bound, "{nees}");
}

#[test]
fn time_correlated_errors_make_the_filter_over_confident_which_only_nees_reveals() {
    // the docs/physics.md section 5 failure mode: errors that are not white (as a network's)
    let run = snake(0);
    let fake = correlated_fake(&run.truth, 20.0, FAKE_SEED);
    let mut nav = fake_navigator(fake, exact_r_config());
    let (_, nees) = run_with_nees(&mut nav, &run);
    let s = nav.last_run().unwrap().nis_summary().unwrap().unwrap();
    let nees_bound = chi_square_quantile(3.0, NEES3_BOUND_PROBABILITY).unwrap();
    eprintln!(
        "correlated (tau 20 s): NIS mean {:.3} (95% interval {:.3}..{:.3}); position NEES mean \
         {nees:.2} (bound {nees_bound:.2})",
        s.mean, s.mean_interval.0, s.mean_interval.1
    );
    assert!(nees > nees_bound, "{nees}");
    // the innovations follow the slow error, so NIS does not flag the over-confidence
    assert!(s.mean <= s.mean_interval.1, "{s:?}");
}

#[test]
fn r_from_training_recovers_the_fake_network_variance() {
    let run = snake(0);
    let fake = white_fake(&run.truth, FAKE_SEED + 1);
    let every = (GT_INTERVAL_S * 120.0).round() as usize;
    let gt: Vec<PoseSample> = run.truth.iter().step_by(every).copied().collect();
    let data = TrajectoryData::new("snake-0", run.imu.clone(), gt).unwrap();
    let source = move |_: &[ImuSample]| Ok(fake.clone());
    let noise = measurement_noise_from_training(&source, std::slice::from_ref(&data)).unwrap();
    assert_eq!(noise.samples, data.gt.len());
    assert!((noise.gt_interval_s.unwrap() - GT_INTERVAL_S).abs() < 1e-9);
    // n * mean_square / sigma^2 is chi-square(n); two-sided 0.999 interval per component
    let n = noise.samples as f64;
    let lo = chi_square_quantile(n, 0.0005).unwrap() / n;
    let hi = chi_square_quantile(n, 0.9995).unwrap() / n;
    for (i, (ms, sigma)) in noise.mean_square.iter().zip(SIGMA).enumerate() {
        let ratio = ms / sigma.powi(2);
        assert!(
            ratio > lo && ratio < hi,
            "component {i}: {ratio} not in {lo}..{hi}"
        );
    }
    // R is the mean square (default inflation 1) times the correlation factor of updates
    // at the GT interval, overrides used as given
    let config = PidrEkfConfig::from_toml_str(
        "[filter]\nmechanization = \"flat\"\n[r_override]\nvelocity_sigma_mps = [0.1, 0.2, 0.3]",
    )
    .unwrap();
    let dt = noise.gt_interval_s.unwrap();
    let r = noise.r_diagonal(&config, dt);
    for i in [0, 1, 2, 6, 7, 8] {
        let want = noise.mean_square[i] * noise.correlation_factor(i, dt);
        assert!(noise.correlation_factor(i, dt) >= 1.0);
        assert!((r[i] - want).abs() < 1e-15 * r[i].max(1.0));
    }
    assert_eq!(
        [r[3], r[4], r[5]],
        [0.1f64.powi(2), 0.2f64.powi(2), 0.3f64.powi(2)]
    );
}

fn nominal_at(eta: Euler) -> Nominal {
    let pose = PoseSample {
        t: 0.0,
        p_n: Vec3::new(3.0, -4.0, 0.5),
        v_n: Vec3::new(1.2, -0.7, 0.1),
        c_b_n: eta.to_rotation(),
        geodetic: None,
    };
    Nominal::new(MechanizationKind::Flat, &pose, 0.0, Geodetic::haifa())
}

/// Central differences of the innovation under +-h error in every state (the nominal moved so
/// that estimate minus truth grows by dx) against the analytic H.
fn check_jacobian<const M: usize>(fix: &PidrFix<M>, base: &Nominal) {
    let m0 = fix.linearize(base);
    let h = 1e-6;
    for j in 0..N {
        let mut dx = ErrorVector::zeros();
        dx[j] = h;
        let (mut plus, mut minus) = (*base, *base);
        plus.correct(&(-dx));
        minus.correct(&dx);
        let numeric =
            (fix.linearize(&plus).innovation - fix.linearize(&minus).innovation) / (2.0 * h);
        let err = (numeric - m0.h.column(j)).norm();
        assert!(
            err < FD_TOL,
            "column {j}: {err}\n{numeric}\n{}",
            m0.h.column(j)
        );
    }
}

#[test]
fn h_eta_of_the_update_matches_finite_differences_of_euler_angles() {
    for eta in [
        Euler::new(0.3, -0.4, 2.5),
        Euler::new(-0.2, 0.6, -1.0),
        Euler::new(0.0, 0.0, 3.1),
    ] {
        let base = nominal_at(eta);
        let z = perturbed(
            &base.pose(),
            &[0.1, -0.2, 0.05, 0.01, 0.0, -0.02, 0.01, -0.01, 0.02],
        );
        let full = pva_measurement(&z, &SIGMA.map(|s| s * s));
        let all = PidrFix::<9> {
            full,
            rows: std::array::from_fn(|i| i),
        };
        check_jacobian(&all, &base);
        let m = all.linearize(&base);
        // the blocks of the paper's H: I, I, H_eta, zero bias columns
        let he = h_eta(&base.pose().euler());
        for i in 0..3 {
            for j in 0..3 {
                let id = if i == j { 1.0 } else { 0.0 };
                assert_eq!(m.h[(i, POS + j)], id);
                assert_eq!(m.h[(3 + i, VEL + j)], id);
                assert_eq!(m.h[(6 + i, ATT + j)], he[(i, j)]);
                assert_eq!(m.h[(6 + i, BA + j)], 0.0);
                assert_eq!(m.h[(6 + i, BG + j)], 0.0);
            }
        }
        // attitude only: the 3 rows of H_eta and their R
        let att = PidrFix::<3> {
            full,
            rows: [6, 7, 8],
        };
        check_jacobian(&att, &base);
        let ma = att.linearize(&base);
        assert_eq!(ma.h.fixed_view::<3, 3>(0, ATT).into_owned(), he);
        assert_eq!(ma.h.fixed_view::<3, 6>(0, POS).norm(), 0.0);
        assert_eq!(ma.r[(2, 2)], SIGMA[8].powi(2));
        assert_eq!(ma.innovation, m.innovation.fixed_rows::<3>(6).into_owned());
    }
}

#[test]
fn yaw_innovation_is_wrapped_across_plus_minus_pi() {
    let deg = nav::units::DEG;
    let base = nominal_at(Euler::new(0.0, 0.0, -179.9 * deg));
    let mut z = base.pose();
    z.c_b_n = Euler::new(0.0, 0.0, 179.9 * deg).to_rotation();
    let fix = PidrFix::<3> {
        full: pva_measurement(&z, &[1.0; 9]),
        rows: [6, 7, 8],
    };
    let y = fix.linearize(&base).innovation;
    // predicted minus measured: -179.9 - 179.9 = -359.8 deg, wrapped to +0.2 deg
    assert!((y[2] - 0.2 * deg).abs() < 1e-9, "{}", y[2] / deg);
}

#[test]
fn measurement_blocks_select_rows_in_order() {
    let b = PidrEkfConfig::from_toml_str("use_velocity = false")
        .unwrap()
        .blocks();
    assert!(b.position() && !b.velocity() && b.attitude());
    assert_eq!(b.rows(), vec![0, 1, 2, 6, 7, 8]);
    assert_eq!(MeasurementBlocks::ALL.rows(), (0..9).collect::<Vec<_>>());
}

fn config_error(text: &str) -> String {
    match PidrEkfConfig::from_toml_str(text) {
        Ok(c) => panic!("accepted {text}: {c:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_config_fields_give_errors_naming_the_field() {
    let cases = [
        ("r_inflation = 0.5", "pidr-ekf.r_inflation", "0.5"),
        ("r_inflation = inf", "pidr-ekf.r_inflation", "inf"),
        ("update_rate_hz = -1.0", "pidr-ekf.update_rate_hz", "-1"),
        (
            "use_position = false\nuse_velocity = false\nuse_attitude = false",
            "use_position/use_velocity/use_attitude",
            "all false",
        ),
        (
            "[r_override]\nposition_sigma_m = [0.1, 0.0, 0.1]",
            "pidr-ekf.r_override.position_sigma_m[1]",
            "0",
        ),
        (
            "[r_override]\nattitude_sigma_deg = [1.0, 1.0, nan]",
            "pidr-ekf.r_override.attitude_sigma_deg[2]",
            "NaN",
        ),
        (
            "[filter]\ndiscretisation_order = 3",
            "pidr-ekf.filter.discretisation_order",
            "3",
        ),
        (
            "[filter.noise]\nbias_correlation_time_s = -5.0",
            "pidr-ekf.filter.noise.bias_correlation_time_s",
            "-5",
        ),
    ];
    for (text, field, value) in cases {
        let msg = config_error(text);
        assert!(msg.contains(field) && msg.contains(value), "{text}: {msg}");
    }
    // unknown and mistyped fields are parse errors naming the field
    let msg = config_error("r_inflaton = 4.0");
    assert!(
        msg.contains("r_inflaton") && msg.contains("pidr-ekf"),
        "{msg}"
    );
    let msg = config_error("[r_override]\nposition_sigma_m = 0.5");
    assert!(msg.contains("position_sigma_m"), "{msg}");
    // no update rate and no GT rate to fall back on
    let source = |_: &[ImuSample]| Ok(Vec::new());
    let err = PidrEkf::new(
        source,
        PidrEkfConfig::default(),
        MeasurementNoise::from_sigmas(SIGMA, None),
    )
    .err()
    .expect("rejected")
    .to_string();
    assert!(err.contains("pidr-ekf.update_rate_hz"), "{err}");
}

#[test]
fn mismatched_measurements_are_errors_not_panics() {
    let run = snake(0);
    let imu = &run.imu[..240];
    let first = run.truth[0];
    let short = move |_: &[ImuSample]| Ok(vec![first]);
    let mut nav = PidrEkf::new(
        short,
        exact_r_config(),
        MeasurementNoise::from_sigmas(SIGMA, Some(0.2)),
    )
    .unwrap();
    let err = nav.navigate(imu, &run.truth[0]).unwrap_err().to_string();
    assert!(
        err.contains("returned 1 poses for 240 IMU samples"),
        "{err}"
    );
}

/// End to end with a tiny trained network (a few seconds). Checks the plumbing only: R from
/// the training data, the default update interval from the training GT rate, one finite pose
/// per IMU epoch on a held-out run, the noise file round trip and that a reloaded navigator
/// reproduces the run. It does NOT check accuracy (the network is far from converged).
#[test]
fn tiny_trained_model_runs_end_to_end_with_r_from_training() {
    let scenario = sim::datasets::scenario("snake").unwrap();
    let data = |run: u64| {
        let out = sim::simulate(&scenario, run).unwrap();
        TrajectoryData::new(
            format!("snake-{run}"),
            out.imus[0].rates.clone(),
            out.gt.clone(),
        )
        .unwrap()
    };
    let train = vec![data(0)];
    let test = data(1);
    let config = PidrConfig::from_toml_str(
        "[network]\nhidden_layers = 2\nhidden_width = 16\n\
         [loss]\ncollocation_points = 64\n\
         [training]\nmax_epochs = 3\nbatch_size = 128\nseed = 3",
    )
    .unwrap();
    let (model, _) = pidr::train(&config, ModelKind::Pidr, &train, |_| {}).unwrap();
    let ekf_config = PidrEkfConfig::from_toml_str("[filter]\nmechanization = \"flat\"").unwrap();
    let mut nav = PidrEkf::from_training(model.clone(), ekf_config, &train).unwrap();
    assert!((nav.update_interval_s() - GT_INTERVAL_S).abs() < 1e-9);
    let noise = nav.noise().clone();
    let r = nav.r_diagonal();
    // R = max(inflation * mean square * correlation factor, floor^2), default inflation 1
    let dt = nav.update_interval_s();
    for (i, (r, ms)) in r.iter().zip(&noise.mean_square).enumerate() {
        let want = (ms * noise.correlation_factor(i, dt)).max(MIN_SIGMA[i].powi(2));
        assert_eq!(*r, want, "component {i}");
    }
    let initial = test.gt[0];
    let poses = nav.navigate(&test.imu, &initial).unwrap();
    assert_eq!(poses.len(), test.imu.len());
    assert!(poses
        .iter()
        .zip(&test.imu)
        .all(|(p, s)| p.t == s.t && p.p_n.is_finite()));
    let s = nav.last_run().unwrap().nis_summary().unwrap().unwrap();
    eprintln!(
        "tiny model: R sigma {:?}; NIS mean {:.2} (interval {:.2}..{:.2})",
        r.map(f64::sqrt),
        s.mean,
        s.mean_interval.0,
        s.mean_interval.1
    );
    assert_eq!(s.count, 300);
    let dir = tempfile::tempdir().unwrap();
    model.save(dir.path()).unwrap();
    noise.save(dir.path()).unwrap();
    assert!(dir.path().join(NOISE_FILE).exists());
    // serde_json reads floats back to within one ulp (not bit-exact without float_roundtrip)
    let loaded = MeasurementNoise::load(dir.path()).unwrap();
    let close = |a: &[f64; 9], b: &[f64; 9]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-15 * y.abs())
    };
    assert!(close(&loaded.mean_square, &noise.mean_square));
    assert!(close(&loaded.mean, &noise.mean));
    assert_eq!(loaded.samples, noise.samples);
    let mut reloaded = PidrEkf::load(dir.path(), ekf_config).unwrap();
    let again = reloaded.navigate(&test.imu, &initial).unwrap();
    let diff = poses
        .iter()
        .zip(&again)
        .map(|(a, b)| (a.p_n - b.p_n).norm())
        .fold(0.0, f64::max);
    // f32 weights are stored exactly in safetensors; R differs from the run's by at most an
    // ulp (JSON round trip), so the filter reproduces the run to round-off
    assert!(diff < 1e-9, "{diff}");
}

#[test]
fn documented_example_section_parses_and_validates() {
    // the example in the doc of pidr::pidr_ekf::config, as a whole file
    let text = r#"
[pidr-ekf]
update_rate_hz = 5.0
r_inflation = 4.0
use_position = true
use_velocity = true
use_attitude = true

[pidr-ekf.r_override]
position_sigma_m = [0.5, 0.5, 0.2]
velocity_sigma_mps = [0.05, 0.05, 0.02]
attitude_sigma_deg = [1.0, 1.0, 3.0]

[pidr-ekf.filter]
mechanization = "flat"
"#;
    let file: toml::Table = text.parse().unwrap();
    let section = toml::to_string(&file["pidr-ekf"]).unwrap();
    let config = PidrEkfConfig::from_toml_str(&section).unwrap();
    assert_eq!(config.update_rate_hz(), Some(5.0));
    assert_eq!(config.blocks(), MeasurementBlocks::ALL);
    assert_eq!(config.filter().mechanization(), MechanizationKind::Flat);
    let yaw = config.r_override().attitude().unwrap()[2];
    assert!((yaw - 3.0 * nav::units::DEG).abs() < 1e-15);
}
