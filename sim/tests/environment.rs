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

/// The bounds of `sim::environment::spectral` on the interpolant's error against the spectral
/// sum, for a process of `sigma`, `components` and shortest period `period_s`: value, first
/// and second derivative, sigma sqrt(2 K) omega_max^k (2 pi / N)^(6 - k) / c_k with c_k =
/// 46 080, 120, 24.
fn hermite_bounds(sigma: f64, components: usize, period_s: f64) -> [f64; 3] {
    use sim::environment::spectral::NODES_PER_PERIOD;
    let w_max = 2.0 * std::f64::consts::PI / period_s;
    let theta = 2.0 * std::f64::consts::PI / NODES_PER_PERIOD as f64;
    let a = sigma * (2.0 * components as f64).sqrt();
    // plus round-off: 1e-14 of the k-th derivative's scale
    let r = |k: i32| 1e-14 * a * w_max.powi(k);
    [
        a * theta.powi(6) / 46_080.0 + r(0),
        a * w_max * theta.powi(5) / 120.0 + r(1),
        a * w_max * w_max * theta.powi(4) / 24.0 + r(2),
    ]
}

/// What the truth flies (the current and the speed multiplier of `auv-t10`'s runs) against
/// the spectral sums they interpolate, at random times: within the bounds of the Hermite
/// remainder, about 1e-10 m/s on the current and 1e-10 on the multiplier.
#[test]
fn the_flown_current_and_speed_are_their_spectral_sums_at_random_times() {
    use rand::{Rng, SeedableRng};
    let s = sim::datasets::scenario("auv-t10").expect("built-in");
    let (cs, vs) = (
        s.environment().current.clone().expect("a current"),
        s.environment()
            .speed_variation
            .clone()
            .expect("a speed variation"),
    );
    let current = hermite_bounds(cs.variation_sigma_mps, cs.components, cs.shortest_period_s);
    let speed = hermite_bounds(
        vs.fluctuation_sigma,
        vs.components,
        vs.fluctuation_shortest_period_s,
    );
    assert!(
        current[0] < 2e-10 && speed[0] < 2e-10,
        "{current:?} {speed:?}"
    );
    let mut times = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for run in 0..4 {
        let env = s.environment().draw(s.seed(), run);
        let (c, v) = (env.current.expect("current"), env.speed.expect("speed"));
        for _ in 0..2000 {
            let t = s.duration_s() * times.random::<f64>();
            let flown = c.eval(t);
            let sums = c.variation().each_ref().map(|p| p.spectral_sum(t));
            for (axis, sum) in sums.iter().enumerate() {
                let mean = [c.mean_n[axis], 0.0, 0.0];
                // the three axes are lanes of one table, with one process's arithmetic each
                let alone = c.variation()[axis].eval(t);
                assert_eq!([flown[1][axis], flown[2][axis]], [alone[1], alone[2]]);
                assert_eq!(flown[0][axis], mean[0] + alone[0]);
                for k in 0..3 {
                    let e = (flown[k][axis] - mean[k] - sum[k]).abs();
                    assert!(
                        e <= current[k],
                        "run {run}, t {t}, axis {axis}, order {k}: {e:e}"
                    );
                }
            }
            let (m, sum) = (v.eval(t), v.fluctuation.spectral_sum(t));
            let want = [
                v.factor * (1.0 + sum[0]),
                v.factor * sum[1],
                v.factor * sum[2],
            ];
            for k in 0..3 {
                let e = (m[k] - want[k]).abs();
                assert!(
                    e <= v.factor * speed[k] + 1e-15,
                    "run {run}, t {t}, order {k}: {e:e}"
                );
            }
        }
    }
}

/// SHA-256 of the truth and of every ideal and measured sample and increment of run 1 of the
/// first 20 s of `scenario`.
fn run_digest(scenario: &Scenario) -> String {
    use sha2::{Digest, Sha256};
    let out = simulate(scenario, 1).expect("simulates");
    let mut h = Sha256::new();
    let mut put = |xs: &[f64]| xs.iter().for_each(|x| h.update(x.to_le_bytes()));
    for k in &out.truth {
        let (p, v) = (k.p_n, k.v_n);
        let q = k.c_b_n.quaternion();
        put(&[k.t, p.x(), p.y(), p.z(), v.x(), v.y(), v.z()]);
        put(&[q.w, q.i, q.j, q.k]);
    }
    for imu in &out.imus {
        for r in imu.ideal_rates.iter().chain(&imu.rates) {
            put(&[r.t, r.f_b.x(), r.f_b.y(), r.f_b.z()]);
            put(&[r.w_b.x(), r.w_b.y(), r.w_b.z()]);
        }
        for i in imu.ideal_increments.iter().chain(&imu.increments) {
            put(&[i.t, i.dt, i.dv.x(), i.dv.y(), i.dv.z()]);
            put(&[i.dtheta.x(), i.dtheta.y(), i.dtheta.z()]);
        }
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// An AUV mission without a current and without a speed variation gives the bytes it gave
/// before the environment's processes were interpolated (digest produced by this test on
/// commit a82a1ce, where they were summed term by term): the interpolation touches only what
/// flies in an environment.
#[test]
fn an_auv_mission_in_still_water_gives_the_bytes_it_gave_before_the_interpolation() {
    let mut spec = sim::datasets::scenario_spec("auv-t01").expect("built-in");
    spec.duration_s = Some(20.0);
    spec.current = None;
    spec.speed_variation = None;
    let s = Scenario::from_spec(&spec, "<still water>").expect("valid");
    assert!(s.environment().is_empty());
    assert_eq!(
        run_digest(&s),
        "4b626af4e3cb357ba5bf278437e52c4adef7e6295f5a248462498585c6097e3c"
    );
}
