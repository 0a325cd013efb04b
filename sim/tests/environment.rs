//! The environment (water current, speed variation): the drawn realisations follow their
//! configured distributions, the current makes a vehicle crab without turning it, and
//! switching the current off leaves every other random draw of a run unchanged.

use nalgebra::Vector3;
use sim::environment::{CurrentSpec, EnvironmentSpec, SpeedVariationSpec};
use sim::simulate::simulate;
use sim::Scenario;

/// Mean and variance of a sample.
fn moments(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (
        m,
        x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0),
    )
}

/// Over 4000 seeds: the magnitude is uniform on [0.05, 0.35] (mean 0.2, variance
/// 0.3^2 / 12 = 0.0075), the direction uniform on the circle (mean resultant length ~0), the
/// slow variation has variance sigma^2 at a fixed time, and the speed factor has mean 1 and the
/// standard deviation of a normal truncated at 3 sigma (0.98658 sigma). Tolerances are about
/// four standard errors of each estimate.
#[test]
fn per_run_draws_follow_their_configured_distributions() {
    let spec = EnvironmentSpec {
        current: Some(CurrentSpec {
            speed_mps: [0.05, 0.35],
            variation_sigma_mps: 0.04,
            vertical_sigma_mps: 0.01,
            ..CurrentSpec::default()
        }),
        speed_variation: Some(SpeedVariationSpec {
            run_sigma: 0.05,
            fluctuation_sigma: 0.02,
            ..SpeedVariationSpec::default()
        }),
    }
    .check()
    .expect("valid");
    let n = 4000;
    let (mut mag, mut cos, mut sin, mut var_n, mut var_d, mut factor, mut fluct) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for seed in 0..n {
        let env = spec.draw(seed, 3);
        let c = env.current.expect("current");
        let m = c.mean_n.norm();
        mag.push(m);
        cos.push(c.mean_n.x / m);
        sin.push(c.mean_n.y / m);
        let [at, _, _] = c.eval(123.0);
        var_n.push(at.x - c.mean_n.x);
        var_d.push(at.z);
        let v = env.speed.expect("speed");
        factor.push(v.factor);
        fluct.push(v.fluctuation.eval(50.0)[0]);
    }
    let (m, v) = moments(&mag);
    assert!(
        (m - 0.2).abs() < 4.0 * (0.0075f64 / n as f64).sqrt(),
        "mean magnitude {m}"
    );
    assert!((v / 0.0075 - 1.0).abs() < 0.06, "magnitude variance {v}");
    assert!(mag.iter().all(|x| (0.05..=0.35).contains(x)));
    let (mc, _) = moments(&cos);
    let (ms, _) = moments(&sin);
    // each mean has standard error sqrt(1/2 / n) = 0.011
    assert!(
        mc.abs() < 0.045 && ms.abs() < 0.045,
        "direction mean {mc}, {ms}"
    );
    let (_, vn) = moments(&var_n);
    let (_, vd) = moments(&var_d);
    assert!(
        (vn.sqrt() / 0.04 - 1.0).abs() < 0.05,
        "variation sigma {}",
        vn.sqrt()
    );
    assert!(
        (vd.sqrt() / 0.01 - 1.0).abs() < 0.05,
        "vertical sigma {}",
        vd.sqrt()
    );
    let (mf, vf) = moments(&factor);
    let sigma_truncated = 0.05 * 0.986_58;
    assert!(
        (mf - 1.0).abs() < 4.0 * sigma_truncated / (n as f64).sqrt(),
        "factor mean {mf}"
    );
    assert!(
        (vf.sqrt() / sigma_truncated - 1.0).abs() < 0.05,
        "factor sigma {}",
        vf.sqrt()
    );
    assert!(factor.iter().all(|k| (k - 1.0).abs() <= 3.0 * 0.05 + 1e-12));
    let (_, vfl) = moments(&fluct);
    assert!(
        (vfl.sqrt() / 0.02 - 1.0).abs() < 0.05,
        "fluctuation sigma {}",
        vfl.sqrt()
    );
}

fn straight_north(current: &str) -> Scenario {
    let text = format!(
        r#"name = "crab"
seed = 5
imu_rate_hz = 100.0
earth_model = "flat"
duration_s = 60.0
[trajectory]
kind = "segments"
start_speed_mps = 0.8
[[trajectory.segments]]
kind = "straight"
duration_s = 60.0
{current}
[[imus]]
name = "ins"
preset = "tactical-mems"
"#
    );
    Scenario::from_toml_str(&text, "<crab test>").expect("valid")
}

/// A vehicle holding heading north at 0.8 m/s through water that flows east at 0.2 m/s
/// moves over ground along atan(0.2 / 0.8) = 14.04 deg east of north, at sqrt(0.68) m/s,
/// while its heading stays 0 (it crabs), and its IMU senses no acceleration.
#[test]
fn a_cross_current_makes_the_vehicle_crab() {
    let s = straight_north(
        "[current]\nspeed_mps = [0.2, 0.2]\ndirection_deg = [90.0, 90.0]\nvariation_sigma_mps = 0.0",
    );
    let out = simulate(&s, 0).expect("simulates");
    let last = out.truth.last().expect("truth");
    let track = last.p_n.y().atan2(last.p_n.x()).to_degrees();
    assert!(
        (track - 0.2f64.atan2(0.8).to_degrees()).abs() < 1e-9,
        "track {track}"
    );
    assert!((last.v_n.norm() - 0.68f64.sqrt()).abs() < 1e-12);
    assert!(last.euler().yaw.abs() < 1e-12);
    let f = out.imus[0].ideal_rates[3000].f_b.vector();
    let g = nav::earth::normal_gravity(s.origin().lat, s.origin().height);
    assert!(
        (f + Vector3::new(0.0, 0.0, g)).norm() < 1e-9,
        "specific force {f:?}, g {g}"
    );
}

/// The current has its own stream: with it switched off the speed variation, the IMU errors
/// (the AUV's error model is additive, so measured - ideal is the drawn error) and the GT
/// noise of the same run are the same draws.
#[test]
fn switching_the_current_off_changes_no_other_draw() {
    let on = sim::datasets::scenario("auv-t10").expect("built-in");
    let mut spec = on.resolved_spec().clone();
    assert!(spec.current.is_some() && spec.speed_variation.is_some());
    spec.current = None;
    let off = Scenario::from_spec(&spec, "<current off>").expect("valid");
    let run = 4;
    assert_eq!(
        on.motion_of_run(run).environment().speed,
        off.motion_of_run(run).environment().speed
    );
    assert!(off.motion_of_run(run).environment().current.is_none());
    let (a, b) = (
        simulate(&on, run).expect("simulates"),
        simulate(&off, run).expect("simulates"),
    );
    // the truths differ (the current moves the vehicle) ...
    let (ta, tb) = (
        a.truth.last().expect("truth"),
        b.truth.last().expect("truth"),
    );
    assert!((ta.p_n - tb.p_n).norm() > 1.0);
    // ... the drawn errors do not
    let err = |o: &sim::SimulationOutput, k: usize| {
        let i = &o.imus[0];
        (
            i.rates[k].f_b.vector() - i.ideal_rates[k].f_b.vector(),
            i.rates[k].w_b.vector() - i.ideal_rates[k].w_b.vector(),
        )
    };
    for k in (0..a.imus[0].rates.len()).step_by(997) {
        let ((fa, wa), (fb, wb)) = (err(&a, k), err(&b, k));
        assert!(
            (fa - fb).norm() < 1e-12 && (wa - wb).norm() < 1e-15,
            "epoch {k}"
        );
    }
    let truth_a = a.truth_trajectory();
    let truth_b = b.truth_trajectory();
    for (ga, gb) in a.gt.iter().zip(&b.gt) {
        let k = (ga.t * 100.0).round() as usize;
        let na = ga.p_n - truth_a[k].p_n;
        let nb = gb.p_n - truth_b[k].p_n;
        assert!((na - nb).norm() < 1e-9, "GT noise at {}", ga.t);
    }
}

/// A re-recording keeps the motion of one run (its current and speed draws) and takes the
/// sensor errors and GT noise of another.
#[test]
fn a_recording_takes_the_motion_of_one_run_and_the_errors_of_another() {
    let s = sim::datasets::scenario("auv-t02").expect("built-in");
    let rec = sim::simulate_recording(&s, 3, 9, sim::ImuStreams::RatesAndIncrements).expect("ok");
    let (motion, errors) = (simulate(&s, 3).expect("ok"), simulate(&s, 9).expect("ok"));
    assert_eq!(rec.truth, motion.truth);
    assert_eq!(rec.run, 9);
    let k = 12_345;
    let err = |o: &sim::SimulationOutput| {
        o.imus[0].rates[k].f_b.vector() - o.imus[0].ideal_rates[k].f_b.vector()
    };
    assert!((err(&rec) - err(&errors)).norm() < 1e-12);
    assert!((err(&rec) - err(&motion)).norm() > 1e-6);
}
