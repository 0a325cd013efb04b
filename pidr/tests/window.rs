//! The windowed network and its filter on analytic data: the physics pairs hold for the truth,
//! training is deterministic, a checkpoint round-trips, and the filter navigates a circle it
//! was not trained on (another heading and radius) far better than the unaided INS.

mod common;

use common::{position_rmse, trajectory, ImuErrors, Motion};
use nav::Navigator;
use pidr::window::{examples, train_window, WindowConfig, WindowEkf, WindowModel, WindowSpec};
use std::sync::Arc;

const RATE_HZ: f64 = 50.0;

fn config(epochs: usize) -> WindowConfig {
    WindowSpec {
        epochs,
        hidden_width: 32,
        batch_size: 64,
        ..WindowSpec::default()
    }
    .check()
    .unwrap()
}

fn circle(radius: f64) -> Motion {
    Motion {
        radius,
        ..Motion::circle()
    }
}

fn rotate(c: &[f64; 9], v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|j| c[3 * i + j] * v[j]).sum())
}

#[test]
fn physics_pairs_hold_for_the_truth() {
    let m = circle(20.0);
    let data = trajectory("c", &m, 30.0, RATE_HZ, 10, &ImuErrors::none());
    let ex = examples::build(&config(1), &[data]).unwrap();
    assert!(ex.pairs.len() > 50, "{}", ex.pairs.len());
    let mut worst = 0.0f64;
    for p in &ex.pairs {
        let body = |t: f64| {
            let pose = m.pose(t);
            let v = pose.c_b_n.matrix().transpose() * pose.v_n.vector();
            [v.x, v.y, v.z]
        };
        let (va, vb) = (rotate(&p.c_a, &body(p.t_a)), rotate(&p.c_b, &body(p.t_b)));
        for i in 0..3 {
            worst = worst.max((vb[i] - va[i] - p.dv_n[i]).abs());
        }
    }
    // trapezoidal integration at 50 Hz of a 2 m/s circle: well below the 0.05 m/s scale
    assert!(worst < 5e-3, "worst residual {worst} m/s");
}

#[test]
fn one_seed_gives_the_same_network_and_another_a_different_one() {
    let data = vec![trajectory(
        "c",
        &circle(20.0),
        40.0,
        RATE_HZ,
        10,
        &ImuErrors::mems(3, 1.0),
    )];
    let imu = &data[0].imu;
    let ends = [150, 900, 1500];
    let run = |seed: u64| {
        let (m, _) = train_window(&config(3).with_seed(seed), &data, |_| {}).unwrap();
        m.predict_at(imu, &ends).unwrap()
    };
    let (a, b, c) = (run(5), run(5), run(6));
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn a_checkpoint_round_trips_and_a_tampered_one_is_refused() {
    let data = vec![trajectory(
        "c",
        &circle(20.0),
        30.0,
        RATE_HZ,
        10,
        &ImuErrors::mems(3, 1.0),
    )];
    let (m, _) = train_window(&config(2), &data, |_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    m.save(dir.path()).unwrap();
    let back = WindowModel::load(dir.path()).unwrap();
    assert_eq!(back.correlation_time_s(), m.correlation_time_s());
    let ends = [100, 700];
    assert_eq!(
        m.predict_at(&data[0].imu, &ends).unwrap(),
        back.predict_at(&data[0].imu, &ends).unwrap()
    );
    let w = dir.path().join(pidr::window::model::WEIGHTS_FILE);
    let mut bytes = std::fs::read(&w).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&w, bytes).unwrap();
    let e = WindowModel::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("SHA-256"), "{e}");
}

#[test]
fn the_filter_navigates_an_unseen_circle_better_than_the_ins() {
    // trained on circles of 20 m and 12 m radius (2.1 and 1.3 m/s), tested on a 16 m circle
    // (1.7 m/s) with other sensor errors: the speed comes from the centripetal acceleration,
    // which the network must have learned rather than recalled. (A circle flown at another
    // start heading gives the same body-frame IMU stream, so heading is no test of a
    // body-frame input; `Motion::yaw0` would be a sideslip, not a heading.)
    let errors = |s| ImuErrors::mems(s, 1.0);
    let training = vec![
        trajectory("a", &circle(20.0), 60.0, RATE_HZ, 10, &errors(1)),
        trajectory("b", &circle(12.0), 60.0, RATE_HZ, 10, &errors(2)),
    ];
    let (model, report) = train_window(&config(40), &training, |_| {}).unwrap();
    assert!(report.epochs.last().unwrap().total < report.epochs[0].total);
    // overlapping windows (2 s long, one per 0.1 s GT sample) share most of their samples,
    // so the held-out errors are correlated over many GT intervals: the filter's correlation
    // factor comes from that
    eprintln!("correlation time {:?} s", report.correlation_time_s);
    for t in report.correlation_time_s {
        assert!(t.is_finite() && t > 0.3, "{:?}", report.correlation_time_s);
    }
    let test_motion = circle(16.0);
    let test = trajectory("t", &test_motion, 60.0, RATE_HZ, 10, &errors(9));
    let initial = test_motion.pose(0.0);
    let filter = baselines::ekf::FilterParams::default()
        .with_mechanization(baselines::ins::MechanizationKind::Flat);
    let nhc = baselines::ekf::NonHolonomic {
        lateral_sigma: 0.05,
        vertical_sigma: 0.05,
    };
    let mut f = WindowEkf::new(Arc::new(model), filter, nhc);
    let est = f.navigate(&test.imu, &initial).unwrap();
    let window_rmse = position_rmse(&est, &test_motion);
    let mut ins = baselines::ins::Ins3d::new(
        baselines::ins::Ins3dParams::default()
            .with_mechanization(baselines::ins::MechanizationKind::Flat),
    );
    let ins_rmse = position_rmse(&ins.navigate(&test.imu, &initial).unwrap(), &test_motion);
    // the network's speed on the unseen circle: 16 m * omega
    let v_true = 16.0 * test_motion.omega;
    let run = f.last_run().unwrap();
    let mean_v: f64 =
        run.estimates.iter().map(|e| e.v_b[0]).sum::<f64>() / run.estimates.len() as f64;
    assert!(
        (mean_v / v_true - 1.0).abs() < 0.1,
        "mean forward speed {mean_v} m/s, truth {v_true} m/s"
    );
    assert!(
        window_rmse < 0.25 * ins_rmse,
        "window EKF {window_rmse} m vs INS {ins_rmse} m"
    );
}

#[test]
fn training_is_identical_on_one_and_two_threads() {
    // the examples are built side by side and every step splits its batch in two fixed halves:
    // the weights (and so the predictions) must be the same bits whatever the thread count
    let data = vec![
        trajectory(
            "a",
            &circle(20.0),
            40.0,
            RATE_HZ,
            10,
            &ImuErrors::mems(3, 1.0),
        ),
        trajectory(
            "b",
            &circle(12.0),
            40.0,
            RATE_HZ,
            10,
            &ImuErrors::mems(4, -1.0),
        ),
    ];
    let ends = [150, 900, 1500, 1999];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (m, report) = train_window(&config(3), &data, |_| {}).unwrap();
            let bits: Vec<u64> = m
                .predict_at(&data[1].imu, &ends)
                .unwrap()
                .iter()
                .flat_map(|e| e.v_b.iter().chain(&e.variance).map(|x| x.to_bits()))
                .collect();
            (bits, report)
        })
    };
    let (one, r1) = run(1);
    let (two, r2) = run(2);
    assert!(r1.steps >= 6 && r1.pairs > 0, "{r1:?}");
    assert_eq!(one, two);
    assert_eq!(r1, r2);
}

#[test]
fn a_cross_fitted_calibration_sees_the_error_on_an_unseen_run() {
    // trained on two circles of other radius and speed: a network fitted on one and asked
    // about the other extrapolates, so the left-out errors exceed the held-out tails' (the
    // last fifth of runs the fit has seen)
    let errors = |s| ImuErrors::mems(s, 1.0);
    let training = vec![
        trajectory("a", &circle(20.0), 40.0, RATE_HZ, 10, &errors(1)),
        trajectory("b", &circle(12.0), 40.0, RATE_HZ, 10, &errors(2)),
    ];
    let tail = config(10);
    let cross = WindowSpec {
        epochs: 10,
        hidden_width: 32,
        batch_size: 64,
        cross_fit: true,
        ..WindowSpec::default()
    }
    .check()
    .unwrap();
    let (_, t) = train_window(&tail, &training, |_| {}).unwrap();
    let (_, x) = train_window(&cross, &training, |_| {}).unwrap();
    // every labelled window of both runs is a left-out error, and none is held out of the fit
    assert_eq!(x.validation, x.labelled);
    assert!(
        x.variance_scale[0] > 2.0 * t.variance_scale[0],
        "{:?} vs {:?}",
        x.variance_scale,
        t.variance_scale
    );
    // one run cannot be left out of a fit on the others
    let e = train_window(&cross, &training[..1], |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("cross_fit"), "{e}");
}
