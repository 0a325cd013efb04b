//! Trajectory geometry: each kind flies the shape its parameters describe.

use sim::simulate::simulate_ideal;
use sim::Scenario;

/// Quadrature and round-off level of positions integrated over minutes \[m\].
const POS_TOL_M: f64 = 1e-8;

fn flat(body: &str) -> Scenario {
    Scenario::from_toml_str(
        &format!("name = \"g\"\nseed = 1\nimu_rate_hz = 50.0\nearth_model = \"flat\"\n{body}\n[[imus]]\nname = \"a\"\n"),
        "<trajectory test>",
    )
    .expect("valid")
}

#[test]
fn circle_stays_on_its_circle_including_the_ramps() {
    let s = flat("[trajectory]\nkind = \"circle\"\nradius_m = 4.0\nspeed_mps = 1.5\nduration_s = 60.0\nstart_heading_deg = 30.0\ndirection = \"ccw\"");
    let run = simulate_ideal(&s, 0).expect("simulates");
    // counter-clockwise from heading 30 deg: the centre is 4 m to the left
    let h = 30.0 * nav::units::DEG;
    let centre = nalgebra::Vector3::new(
        4.0 * (h - std::f64::consts::FRAC_PI_2).cos(),
        4.0 * (h - std::f64::consts::FRAC_PI_2).sin(),
        0.0,
    );
    let worst = run
        .kinematics
        .iter()
        .map(|k| ((k.p_n.vector() - centre).norm() - 4.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < POS_TOL_M, "off the circle by {worst:.3e} m");
    let v = run.kinematics[1500].v_n.norm();
    assert!((v - 1.5).abs() < 1e-12);
}

#[test]
fn rectangle_straights_lie_on_the_sides_and_corners_turn_90_degrees() {
    let (l, w, r, v) = (12.0, 7.0, 1.5, 0.8);
    let s = flat(&format!("[trajectory]\nkind = \"rectangle\"\nlength_m = {l}\nwidth_m = {w}\nspeed_mps = {v}\ncorner_radius_m = {r}\nduration_s = 200.0"));
    let run = simulate_ideal(&s, 0).expect("simulates");
    let motion = s.motion();
    // the first straight starts at the set-back d after the corner (-d, 0); find d from the
    // first straight's end: the path's northmost point is the side at north = l - d
    let max_n = run
        .kinematics
        .iter()
        .map(|k| k.p_n.x())
        .fold(f64::MIN, f64::max);
    let d = l - max_n;
    assert!(d > 0.5 * r && d < 2.0 * r, "set-back {d}");
    let sides = [(-d, 0.0), (l - d, w)];
    let mut hint = 0;
    let mut on_straights = 0;
    for k in &run.kinematics {
        let st = motion.state(k.t, &mut hint);
        if st.heading_dot == 0.0 && st.speed == v {
            on_straights += 1;
            let (n, e) = (k.p_n.x(), k.p_n.y());
            let dist = [
                (n - sides[0].0).abs(),
                (n - sides[1].0).abs(),
                (e - sides[0].1).abs(),
                (e - sides[1].1).abs(),
            ]
            .into_iter()
            .fold(f64::MAX, f64::min);
            assert!(
                dist < POS_TOL_M,
                "t = {}: ({n}, {e}) is {dist:.3e} m off the sides",
                k.t
            );
            let quarter = st.heading / std::f64::consts::FRAC_PI_2;
            assert!(
                (quarter - quarter.round()).abs() < 1e-12,
                "heading {} is not a multiple of 90 deg",
                st.heading
            );
        }
    }
    assert!(on_straights > run.kinematics.len() / 2);
    let east = run
        .kinematics
        .iter()
        .map(|k| k.p_n.y())
        .fold(f64::MIN, f64::max);
    assert!((east - w).abs() < POS_TOL_M, "the far side is at {east}");
}

#[test]
fn snake_weaves_with_the_given_amplitude_and_period() {
    let (amp_deg, period, v) = (35.0, 3.5, 0.8);
    let s = flat(&format!(
        "[trajectory]\nkind = \"snake\"\nperiod_s = {period}\namplitude_deg = {amp_deg}\nstart_s = 0.0\n[trajectory.base]\nkind = \"segments\"\nstart_speed_mps = {v}\n[[trajectory.base.segments]]\nkind = \"straight\"\nduration_s = 42.0"
    ));
    let motion = s.motion();
    let mut hint = 0;
    let (mut max_yaw, mut max_rate): (f64, f64) = (0.0, 0.0);
    let mut t = 10.0;
    while t < 30.0 {
        let st = motion.state(t, &mut hint);
        max_yaw = max_yaw.max(st.heading.abs());
        max_rate = max_rate.max(st.heading_dot.abs());
        t += 1e-3;
    }
    let a = amp_deg * nav::units::DEG;
    let omega = 2.0 * std::f64::consts::PI / period;
    assert!((max_yaw - a).abs() < 1e-6, "heading amplitude {max_yaw}");
    assert!(
        (max_rate - a * omega).abs() < 1e-5,
        "yaw-rate peak {max_rate} vs {}",
        a * omega
    );
    // lateral swing of the integrated path: y' = v sin(A sin(omega t)), peak to peak about
    let run = simulate_ideal(&s, 0).expect("simulates");
    let lateral: Vec<f64> = run
        .kinematics
        .iter()
        .filter(|k| k.t > 10.0 && k.t < 30.0)
        .map(|k| k.p_n.y())
        .collect();
    let swing = lateral.iter().fold(f64::MIN, |m, x| m.max(*x))
        - lateral.iter().fold(f64::MAX, |m, x| m.min(*x));
    // 2 v A / omega (1 - A^2 / 8) (first two terms of the Bessel series of sin(A sin u))
    let estimate = 2.0 * v * a / omega * (1.0 - a * a / 8.0);
    assert!(
        (swing / estimate - 1.0).abs() < 0.03,
        "lateral swing {swing} vs {estimate}"
    );
}

#[test]
fn segments_reach_their_lengths_angles_and_depths() {
    let s = flat(
        r#"[trajectory]
kind = "segments"
start_position_m = [1.0, 2.0, 10.0]
start_heading_deg = 45.0
[[trajectory.segments]]
kind = "speed"
to_mps = 2.0
duration_s = 4.0
[[trajectory.segments]]
kind = "straight"
length_m = 100.0
[[trajectory.segments]]
kind = "turn"
angle_deg = -135.0
radius_m = 25.0
[[trajectory.segments]]
kind = "depth"
change_m = 17.0
pitch_deg = 15.0
ramp_s = 4.0
[[trajectory.segments]]
kind = "depth"
change_m = -0.5
pitch_deg = 15.0
ramp_s = 4.0
[[trajectory.segments]]
kind = "stop"
duration_s = 3.0"#,
    );
    let motion = s.motion();
    let ph = motion.phases();
    // phase 0: speed-up (4 m), phase 1: the 100 m straight
    assert!((ph[1].duration * 2.0 - 100.0).abs() < 1e-12);
    let mut hint = 0;
    let end = motion.state(motion.natural_duration(), &mut hint);
    assert!(
        (end.heading - (45.0 - 135.0) * nav::units::DEG).abs() < 1e-12,
        "heading {}",
        end.heading
    );
    assert_eq!((end.speed, end.pitch), (0.0, 0.0));
    let run = simulate_ideal(&s, 0).expect("simulates");
    let last = run.kinematics.last().expect("epochs");
    assert!(
        (last.p_n.z() - (10.0 + 17.0 - 0.5)).abs() < 1e-6,
        "depth {}",
        last.p_n.z()
    );
    assert!(last.v_n.norm() < 1e-12);
}

#[test]
fn mission_legs_end_at_their_depths() {
    let s = flat(
        r#"[trajectory]
kind = "mission"
start_position_m = [0.0, 0.0, 5.0]
speed_mps = 1.0
[[trajectory.legs]]
length_m = 150.0
depth_m = 25.0
[[trajectory.legs]]
turn_deg = 90.0
length_m = 60.0
speed_mps = 1.5
depth_m = 24.0"#,
    );
    let run = simulate_ideal(&s, 0).expect("simulates");
    let truth = sim::simulate::truth_of(&s, 0);
    // the end of the first leg: the start of the turn phase
    let turn_start = s
        .motion()
        .phases()
        .iter()
        .find(|p| p.turn_rate.1 != 0.0)
        .expect("turn")
        .t0;
    let at = truth.kinematics_at(turn_start).expect("valid time");
    assert!(
        (at.p_n.z() - 25.0).abs() < 1e-6,
        "depth at the end of leg 0: {}",
        at.p_n.z()
    );
    let last = run.kinematics.last().expect("epochs");
    assert!(
        (last.p_n.z() - 24.0).abs() < 1e-6,
        "final depth {}",
        last.p_n.z()
    );
    assert!((last.v_n.norm() - 1.5).abs() < 1e-12);
}
