//! Statistical consistency of the NHC + ZUPT aided EKF on a simulated ground robot, and its
//! error against the plain INS.
//!
//! Monte Carlo: the `rosbot-circle` motion cut to 60 s (2 s at rest, 3 s pulling away, then a
//! 1.5 m circle at 0.13 m/s), one Xsens DOT at the reference point (so the non-holonomic
//! constraint holds exactly), datasheet noise and in-run bias from the `xsens-dot` preset, and
//! a turn-on bias drawn per run with the filter's prior sigma (1 mg, 100 deg/h). The initial
//! estimate is the truth perturbed by a draw from the filter's initial covariance. For a
//! consistent filter the NEES of the 9 navigation errors (position, velocity, attitude) is
//! chi-square with 9 dof, and its average over M runs lies in the two-sided interval of
//! chi-square(9 M) / M (Bar-Shalom et al. 2001, section 5.4); it is tested at six epochs and
//! averaged over them.

use baselines::ekf::{mean_nees_interval, EkfNhc, EkfNhcParams, EkfNhcSpec};
use baselines::ins::{Ins2d, Ins2dParams};
use baselines::metrics::ErrorPlane;
use nalgebra::Vector3;
use nav::{Navigator, PoseSample};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use sim::datasets;

/// Monte Carlo runs (50 x 9 dof: the 99 % interval of the mean NEES is about +-17 %).
const RUNS: u64 = 50;
/// Duration \[s\].
const DURATION_S: f64 = 60.0;
/// Epochs at which the mean NEES is tested \[s\].
const EPOCHS_S: [f64; 6] = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0];
/// Two-sided probability of the interval of the epoch-averaged mean NEES. The six epoch means
/// are positively correlated (the same runs), so the average has at most the variance of one
/// epoch mean and the 50-run interval is a conservative test for it.
const MEAN_PROBABILITY: f64 = 0.99;
/// Two-sided probability of each epoch's interval: 99.9 % per epoch keeps the family of six
/// tests at 99.4 % or more (Bonferroni).
const EPOCH_PROBABILITY: f64 = 0.999;
/// The EKF's RMS final error must be below this fraction of the plain INS's.
const EKF_OVER_INS_MAX: f64 = 0.2;
/// Seed of the initial-error draws (the simulator's own streams are keyed by the run index).
const INITIAL_ERROR_SEED: u64 = 7;

fn scenario() -> sim::Scenario {
    let mut spec = datasets::scenario_spec("rosbot-circle").unwrap();
    spec.duration_s = Some(DURATION_S);
    let mut imu = spec.imus[0].clone();
    imu.name = "dot".into();
    imu.lever_arm_m = [0.0; 3];
    imu.preset = Some("xsens-dot".into());
    let errors = "[accel]\nturn_on_bias_mg = 1.0\n[gyro]\nturn_on_bias_deg_per_h = 100.0\n";
    imu.errors = Some(toml::from_str(errors).unwrap());
    spec.imus = vec![imu];
    sim::Scenario::from_spec(&spec, "ekf nees test").unwrap()
}

/// The filter's pseudo-measurement noise set to the simulated world, everything else default:
///
/// - flat mechanization (the `[ekf-nhc]` default): the scenario is simulated on the flat
///   Earth model;
/// - vertical NHC sigma 1 mm/s: the simulated robot rolls on a perfectly flat floor with no
///   suspension, so the vertical constraint is exact (the default 0.02 m/s is for real floors
///   and makes the vertical channel conservative);
/// - ZUPT sigma 2 mm/s: the detector ends a stop within about 0.1 s of pulling away, by when
///   the simulated robot has reached 2 mm/s (its start is very smooth);
/// - lateral NHC sigma 1 cm/s: the lateral constraint is exact too; 1 mm/s is tested on its own
///   below, with and without the observability constraint (the `[ekf-nhc]` default, on here).
fn filter_params() -> EkfNhcParams {
    let toml = "[nhc]\nlateral_sigma_mps = 0.01\nvertical_sigma_mps = 0.001\n\
                [zupt]\nsigma_mps = 0.002";
    EkfNhcSpec::from_toml(toml).unwrap().validate().unwrap()
}

/// The truth perturbed by a draw from the filter's initial covariance.
fn perturbed(truth: &PoseSample, params: &EkfNhcParams, rng: &mut ChaCha8Rng) -> PoseSample {
    let s = params.filter().initial_sigma();
    let mut n = || -> f64 { StandardNormal.sample(rng) };
    let dp = Vector3::new(n(), n(), n()) * s.position();
    let dv = Vector3::new(n(), n(), n()) * s.velocity();
    let psi = Vector3::new(n() * s.tilt(), n() * s.tilt(), n() * s.yaw());
    PoseSample {
        p_n: truth.p_n + nav::Vec3::from_vector(dp),
        v_n: truth.v_n + nav::Vec3::from_vector(dv),
        // C_est = exp([psi x]) C_true
        c_b_n: truth.c_b_n.rotated_target(-psi),
        ..*truth
    }
}

/// What one Monte Carlo of [`RUNS`] runs measured.
struct MonteCarlo {
    /// Mean 9-dof NEES over the runs at each of [`EPOCHS_S`].
    means: Vec<f64>,
    /// Its average over the epochs.
    average: f64,
    /// Mean position NEES (3 dof) at each epoch.
    position: Vec<f64>,
    /// Mean yaw NEES (1 dof) at each epoch.
    yaw: Vec<f64>,
    /// RMS final horizontal error of the EKF and of the plain INS \[m\].
    ekf_rms: f64,
    ins_rms: f64,
}

fn monte_carlo(params: EkfNhcParams) -> MonteCarlo {
    let sc = scenario();
    let mut rng = ChaCha8Rng::seed_from_u64(INITIAL_ERROR_SEED);
    let rate = sc.imu_rate_hz();
    let epoch_index: Vec<usize> = EPOCHS_S
        .iter()
        .map(|t| (t * rate).round() as usize)
        .collect();
    let mut nees_sum = [0.0; EPOCHS_S.len()];
    let mut nees_pos_sum = [0.0; EPOCHS_S.len()];
    let mut yaw_sum = [0.0; EPOCHS_S.len()];
    let (mut ekf_sq, mut ins_sq) = (0.0, 0.0);
    let mut zupts = 0;
    for run in 0..RUNS {
        let out = sim::simulate(&sc, run).unwrap();
        let truth = out.imu_truth(0).unwrap();
        let imu = &out.imus[0].rates;
        let start = perturbed(&truth[0], &params, &mut rng);
        let mut ekf = EkfNhc::new(params);
        let est = ekf
            .run_observed(imu, &start, |k, f| {
                if let Some(j) = epoch_index.iter().position(|&e| e == k) {
                    nees_sum[j] += f.nees_navigation(&truth[k])?;
                    nees_pos_sum[j] += f.nees_position(&truth[k])?;
                    let yaw = f.error_against(&truth[k], None)[baselines::ekf::ATT + 2];
                    let var = f.covariance()[(baselines::ekf::ATT + 2, baselines::ekf::ATT + 2)];
                    yaw_sum[j] += yaw * yaw / var;
                }
                Ok(())
            })
            .unwrap();
        zupts += ekf.stats().zupt_updates;
        let ins = Ins2d::new(Ins2dParams::default())
            .navigate(imu, &truth[0])
            .unwrap();
        let last = truth.len() - 1;
        let err = |p: &PoseSample| ErrorPlane::Horizontal.norm(&(p.p_n - truth[last].p_n));
        ekf_sq += err(&est[last]).powi(2);
        ins_sq += err(&ins[last]).powi(2);
    }
    let n = RUNS as f64;
    let means: Vec<f64> = nees_sum.iter().map(|s| s / n).collect();
    let average = means.iter().sum::<f64>() / means.len() as f64;
    let constrained = params.filter().observability_constrained();
    let second_order = params.nhc().second_order();
    for (j, t) in EPOCHS_S.iter().enumerate() {
        println!(
            "observability-constrained {constrained}, second-order {second_order}, t = {t} s: \
             mean NEES nav {:.2}, position {:.2}, yaw (1 dof) {:.2}",
            means[j],
            nees_pos_sum[j] / n,
            yaw_sum[j] / n
        );
    }
    let ekf_rms = (ekf_sq / n).sqrt();
    let ins_rms = (ins_sq / n).sqrt();
    println!(
        "final horizontal error RMS over {RUNS} runs: EKF {ekf_rms:.3} m, INS {ins_rms:.3} m; \
         ZUPTs per run {}",
        zupts / RUNS as usize
    );
    MonteCarlo {
        means,
        average,
        position: nees_pos_sum.iter().map(|s| s / n).collect(),
        yaw: yaw_sum.iter().map(|s| s / n).collect(),
        ekf_rms,
        ins_rms,
    }
}

/// The mean NEES, epoch by epoch and averaged, inside its chi-square intervals.
fn assert_consistent(mc: &MonteCarlo) {
    let runs = RUNS as usize;
    let (lo, hi) = mean_nees_interval(9, runs, MEAN_PROBABILITY).unwrap();
    let (elo, ehi) = mean_nees_interval(9, runs, EPOCH_PROBABILITY).unwrap();
    println!(
        "epoch-averaged mean 9-dof NEES {:.2} in [{lo:.2}, {hi:.2}]; per-epoch interval \
         [{elo:.2}, {ehi:.2}]",
        mc.average
    );
    assert!(
        mc.average > lo && mc.average < hi,
        "average NEES {} outside [{lo}, {hi}]",
        mc.average
    );
    for (j, t) in EPOCHS_S.iter().enumerate() {
        let m = mc.means[j];
        assert!(
            m > elo && m < ehi,
            "t = {t} s: mean NEES {m} outside [{elo}, {ehi}]"
        );
    }
}

#[test]
fn ekf_nhc_nees_is_consistent_and_error_is_far_below_ins() {
    let mc = monte_carlo(filter_params());
    assert_consistent(&mc);
    assert!(
        mc.ekf_rms < EKF_OVER_INS_MAX * mc.ins_rms,
        "EKF {} m vs INS {} m",
        mc.ekf_rms,
        mc.ins_rms
    );
}

/// The NHC at the sigma of the simulated world (1 mm/s both ways: it holds exactly).
///
/// - **Without the observability constraint** the linearised filter learns an absolute heading
///   it cannot observe: its yaw NEES (1 dof) leaves the interval within 30 s and reaches about
///   140 at 60 s (the 9-dof NEES about 1000), the known EKF inconsistency along an unobservable
///   direction.
/// - **With it** the yaw and position NEES stay in their intervals.
/// - **The second-order terms.** Without them the 9-dof NEES still grows (about 35 at 60 s):
///   the NHC's first-order H drops the product of the forward-speed error and the yaw error
///   (here up to 0.17 m/s times 0.04 rad, 7 mm/s against a 1 mm/s sigma). With them
///   (`baselines::ekf::second_order`, on by default) it stays within a factor 1.5 of its 9
///   dof (about 11 at 60 s).
#[test]
fn an_exact_nhc_keeps_yaw_and_position_consistent_with_the_observability_constraint_only() {
    let exact_with = |constrained: bool, second_order: bool| {
        let toml = format!(
            "[filter]\nmechanization = \"flat\"\nobservability_constrained = {constrained}\n\
             [nhc]\nlateral_sigma_mps = 0.001\nvertical_sigma_mps = 0.001\n\
             second_order = {second_order}\n[zupt]\nsigma_mps = 0.002"
        );
        EkfNhcSpec::from_toml(&toml).unwrap().validate().unwrap()
    };
    let exact = |constrained: bool| exact_with(constrained, true);
    let runs = RUNS as usize;
    let (ylo, yhi) = mean_nees_interval(1, runs, EPOCH_PROBABILITY).unwrap();
    let (plo, phi) = mean_nees_interval(3, runs, MEAN_PROBABILITY).unwrap();
    let constrained = monte_carlo(exact(true));
    for (j, t) in EPOCHS_S.iter().enumerate() {
        let y = constrained.yaw[j];
        assert!(
            y > ylo && y < yhi,
            "t = {t} s: yaw NEES {y} outside [{ylo}, {yhi}]"
        );
    }
    let position = constrained.position.iter().sum::<f64>() / EPOCHS_S.len() as f64;
    assert!(
        position > plo && position < phi,
        "average position NEES {position} outside [{plo}, {phi}]"
    );
    for (j, t) in EPOCHS_S.iter().enumerate() {
        let nav = constrained.means[j];
        assert!(
            nav < 1.5 * 9.0,
            "t = {t} s: 9-dof NEES {nav} with the second-order terms"
        );
    }
    let first_order = monte_carlo(exact_with(true, false));
    let nav = first_order.means[EPOCHS_S.len() - 1];
    assert!(
        nav > 2.0 * 9.0,
        "without the second-order terms: 9-dof NEES {nav} at 60 s"
    );
    let plain = monte_carlo(exact(false));
    let last = plain.yaw[EPOCHS_S.len() - 1];
    assert!(
        last > yhi,
        "without the constraint: yaw NEES {last} at 60 s (interval top {yhi})"
    );
}

/// An IMU cannot tell rest from constant velocity: on the rectangle's first straight side
/// (2 s at rest, 3 s pulling away, then 0.13 m/s straight ahead for about 30 s) its windows
/// are as quiet as at rest. The stop detector must not take the straight side for a stop (it
/// did, before a stop needed the filter's speed to be confidently low: EKF-NHC then held the
/// robot still, PRMSE 5-7 m on R5 and R6).
#[test]
fn a_straight_leg_at_constant_speed_is_not_a_stop() {
    let mut spec = datasets::scenario_spec("rosbot-rect").unwrap();
    spec.duration_s = Some(30.0);
    let mut imu = spec.imus[0].clone();
    imu.name = "dot".into();
    imu.lever_arm_m = [0.0; 3];
    imu.preset = Some("xsens-dot".into());
    imu.errors = None;
    spec.imus = vec![imu];
    let scenario = sim::Scenario::from_spec(&spec, "straight leg test").unwrap();
    for run in 0..3 {
        let out = sim::simulate_streams(&scenario, run, sim::ImuStreams::Rates).unwrap();
        let imu = &out.imus[0].rates;
        let mut ekf = EkfNhc::new(EkfNhcParams::default());
        ekf.navigate(imu, &out.gt[0]).unwrap();
        let rate = 1.0 / (imu[1].t - imu[0].t);
        // at most the 2 s at rest
        let at_rest = (2.0 * rate).round() as usize;
        assert!(
            ekf.stats().stop_epochs <= at_rest,
            "run {run}: {:?} (at rest: {at_rest} epochs)",
            ekf.stats()
        );
    }
}
