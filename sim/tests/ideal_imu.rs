//! The ideal IMU against closed forms: a level IMU at rest senses specific force -g along body z
//! ("up") and, on the full model, the Earth rate; a spinning IMU on a lever arm senses the
//! centripetal acceleration; increments are the exact integrals of the rates.

use nav::earth::{normal_gravity, EARTH_RATE};
use nav::units::DEG;
use sim::simulate::simulate_ideal;
use sim::Scenario;

/// Round-off level of rates built from unit-size trigonometry and a 9.8 m/s^2 gravity [SI].
const ROUND_OFF: f64 = 1e-12;

fn scenario(body: &str) -> Scenario {
    Scenario::from_toml_str(
        &format!("name = \"t\"\nseed = 3\nimu_rate_hz = 100.0\n{body}"),
        "<test>",
    )
    .expect("valid scenario")
}

#[test]
fn level_imu_at_rest_senses_minus_g_along_z_and_the_earth_rate_on_the_full_model() {
    let s = scenario("earth_model = \"full\"\n[trajectory]\nkind = \"static\"\nduration_s = 5.0\n[[imus]]\nname = \"a\"");
    let run = simulate_ideal(&s, 0).expect("simulates");
    let lat = 32.8 * DEG;
    let g = normal_gravity(lat, 0.0);
    for x in &run.imus[0].rates {
        assert!(
            (x.f_b.vector() - nalgebra::Vector3::new(0.0, 0.0, -g)).norm() < ROUND_OFF,
            "{:?}",
            x.f_b
        );
        // heading north, level: omega_ib^b = omega_ie^n = [Omega cos lat, 0, -Omega sin lat]
        let w = nalgebra::Vector3::new(EARTH_RATE * lat.cos(), 0.0, -EARTH_RATE * lat.sin());
        assert!((x.w_b.vector() - w).norm() < 1e-18, "{:?}", x.w_b);
    }
    for inc in &run.imus[0].increments {
        assert!((inc.dv.z() + g * inc.dt).abs() < ROUND_OFF);
        assert!((inc.dtheta.x() - EARTH_RATE * lat.cos() * inc.dt).abs() < 1e-18);
    }
}

#[test]
fn level_imu_at_rest_senses_minus_g0_and_no_rotation_on_the_flat_model() {
    let s = scenario("earth_model = \"flat\"\n[trajectory]\nkind = \"static\"\nduration_s = 5.0\nheading_deg = 75.0\n[[imus]]\nname = \"a\"");
    let run = simulate_ideal(&s, 0).expect("simulates");
    let g0 = normal_gravity(32.8 * DEG, 0.0);
    for x in &run.imus[0].rates {
        assert!(
            (x.f_b.z() + g0).abs() < ROUND_OFF
                && x.f_b.x().abs() < ROUND_OFF
                && x.f_b.y().abs() < ROUND_OFF
        );
        assert_eq!(x.w_b.norm(), 0.0);
    }
}

#[test]
fn heading_rotates_the_sensed_earth_rate_into_body_axes() {
    let s = scenario("earth_model = \"full\"\n[trajectory]\nkind = \"static\"\nduration_s = 1.0\nheading_deg = 90.0\n[[imus]]\nname = \"a\"");
    let run = simulate_ideal(&s, 0).expect("simulates");
    let lat = 32.8 * DEG;
    // facing east: the north Earth-rate component lies along body -y
    let w = run.imus[0].rates[0].w_b;
    assert!(
        (w.y() + EARTH_RATE * lat.cos()).abs() < 1e-18 && w.x().abs() < 1e-18,
        "{w:?}"
    );
}

#[test]
fn spinning_imu_on_a_lever_arm_senses_the_centripetal_acceleration() {
    // spin in place at 0.5 rad/s about z (after its ramp), IMU 0.4 m ahead of the axis
    let s = scenario(
        "earth_model = \"flat\"\n[trajectory]\nkind = \"segments\"\n[[trajectory.segments]]\nkind = \"turn\"\nangle_deg = 1000.0\nrate_deg_per_s = 28.64788975654116\nramp_s = 2.0\n[[imus]]\nname = \"a\"\nlever_arm_m = [0.4, 0.0, 0.0]",
    );
    let run = simulate_ideal(&s, 0).expect("simulates");
    let x = &run.imus[0].rates[1000]; // t = 10 s, constant rate
    let w: f64 = 0.5;
    assert!((x.w_b.z() - w).abs() < ROUND_OFF);
    assert!((x.f_b.x() + w * w * 0.4).abs() < ROUND_OFF, "{:?}", x.f_b);
    assert!(x.f_b.y().abs() < ROUND_OFF);
}

#[test]
fn mounting_rotation_resolves_the_signal_in_imu_axes() {
    // IMU turned by 90 deg about z: body x is IMU -y... a level IMU at rest still senses -g on z,
    // and an IMU rolled by 180 deg senses +g on its z
    let s = scenario("earth_model = \"flat\"\n[trajectory]\nkind = \"static\"\nduration_s = 1.0\n[[imus]]\nname = \"a\"\nmounting_deg = [180.0, 0.0, 0.0]");
    let run = simulate_ideal(&s, 0).expect("simulates");
    let g0 = normal_gravity(32.8 * DEG, 0.0);
    assert!((run.imus[0].rates[0].f_b.z() - g0).abs() < ROUND_OFF);
}

/// Quadrature error of the increments: each 100 Hz increment equals the sum of the eight
/// 800 Hz increments over the same interval (additivity of the integral); the difference is
/// the quadrature error of the production rule plus round-off.
#[test]
fn increment_quadrature_error_is_at_round_off_level() {
    /// Relative to the largest increment of the run: round-off of sums of ~30 terms of
    /// unit-size values is ~1e-15; a quadrature error would show at 1e-10 and above.
    const REL_TOL: f64 = 1e-13;
    let body = "earth_model = \"full\"\n[trajectory]\nkind = \"snake\"\nperiod_s = 2.5\namplitude_deg = 40.0\nstart_s = 1.0\nend_s = 19.0\n[trajectory.base]\nkind = \"segments\"\nstart_speed_mps = 1.1\n[[trajectory.base.segments]]\nkind = \"straight\"\nduration_s = 20.0\n[[imus]]\nname = \"a\"\nlever_arm_m = [0.3, 0.1, -0.2]\nmounting_deg = [3.0, 4.0, 5.0]";
    let coarse = simulate_ideal(&scenario(body), 0).expect("simulates");
    let fine_s = Scenario::from_toml_str(
        &format!("name = \"t\"\nseed = 3\nimu_rate_hz = 800.0\n{body}"),
        "<test>",
    )
    .expect("valid");
    let fine = simulate_ideal(&fine_s, 0).expect("simulates");
    let (c, f) = (&coarse.imus[0].increments, &fine.imus[0].increments);
    assert_eq!(f.len(), 8 * c.len());
    let scale_dv = c.iter().map(|x| x.dv.norm()).fold(0.0, f64::max);
    let scale_th = c.iter().map(|x| x.dtheta.norm()).fold(0.0, f64::max);
    let (mut worst_dv, mut worst_th): (f64, f64) = (0.0, 0.0);
    for (k, inc) in c.iter().enumerate() {
        let sum_dv = f[8 * k..8 * k + 8]
            .iter()
            .fold(nalgebra::Vector3::zeros(), |a, x| a + x.dv.vector());
        let sum_th = f[8 * k..8 * k + 8]
            .iter()
            .fold(nalgebra::Vector3::zeros(), |a, x| a + x.dtheta.vector());
        worst_dv = worst_dv.max((inc.dv.vector() - sum_dv).norm() / scale_dv);
        worst_th = worst_th.max((inc.dtheta.vector() - sum_th).norm() / scale_th);
    }
    eprintln!("quadrature: worst relative dv {worst_dv:.2e}, dtheta {worst_th:.2e}");
    assert!(
        worst_dv < REL_TOL && worst_th < REL_TOL,
        "dv {worst_dv:.3e}, dtheta {worst_th:.3e}"
    );
}

#[test]
fn random_access_kinematics_match_the_sequential_pass() {
    /// Two quadrature grids (10 ms steps from 1 s checkpoints vs 10 ms IMU epochs) of the same
    /// smooth velocity differ at round-off level.
    const POS_TOL_M: f64 = 1e-9;
    let s = scenario("earth_model = \"full\"\n[trajectory]\nkind = \"circle\"\nradius_m = 10.0\nspeed_mps = 2.0\nduration_s = 30.0\n[[imus]]\nname = \"a\"");
    let run = simulate_ideal(&s, 0).expect("simulates");
    let truth = sim::simulate::truth_of(&s, 0);
    for k in [0usize, 1, 777, 1500, 2999, 3000] {
        let a = &run.kinematics[k];
        let b = truth.kinematics_at(a.t).expect("valid time");
        assert!(
            (a.p_n - b.p_n).norm() < POS_TOL_M,
            "t = {}: {:?} vs {:?}",
            a.t,
            a.p_n,
            b.p_n
        );
        assert!((a.v_n - b.v_n).norm() < 1e-12);
        assert!(a.c_b_n.angle_to(&b.c_b_n) < 1e-12);
    }
    assert!(truth.kinematics_at(-1.0).is_err());
    assert!(truth.kinematics_at(f64::NAN).is_err());
}
