//! Speed-dependent vibration (`sim::vibration`, docs/physics.md section 10).
//!
//! Physics: a wheel of diameter d rolling at v turns at v / (pi d) rev/s; a propeller of pitch
//! P and slip s at speed through water v_w turns at v_w / (P (1 - s)), its blades passing B
//! times per turn. The vibration's lines sit at those rates and their multiples, with
//! amplitudes a_ref (v / v_ref)^p, nothing at rest and nothing above the anti-alias cutoff.
//! Vibration is sensed, not flown: truth and ideal IMU are those of the same scenario
//! without it, and every other error draw is unchanged, so measured(with) - measured(without)
//! is the term itself for an IMU whose error model is additive.

use sha2::{Digest, Sha256};
use sim::simulate::vibration_term;
use sim::{datasets, simulate, Error, ImuStreams, Scenario};
use std::f64::consts::PI;

/// Relative tolerance of a line amplitude read from the DFT. The window holds a whole number
/// of periods of every line (on-bin), so leakage is zero; what remains is the broadband noise
/// (off in these tests) and rounding.
const AMPLITUDE_REL_TOL: f64 = 0.01;
/// Largest DFT magnitude (as an amplitude) accepted where no line should be [m/s^2].
const ABSENT_MPS2: f64 = 1e-9;

/// A scenario at constant speed `speed` on a large circle (1 s ramp, no rest at the start),
/// one IMU (errors off unless `errors` says otherwise), and the vibration table `vibration`.
fn scenario(speed: f64, vibration: &str, errors: &str) -> Scenario {
    let text = format!(
        r#"
name = "vib"
seed = 11
imu_rate_hz = 100.0
earth_model = "flat"
[trajectory]
kind = "circle"
radius_m = 1000.0
speed_mps = {speed}
duration_s = 12.0
start_still_s = 0.0
end_still_s = 0.0
ramp_s = 1.0
{vibration}
[[imus]]
name = "a"
{errors}
"#
    );
    Scenario::from_toml_str(&text, "vib.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// A wheel whose rotation rate is 2.5 Hz at 1 m/s: d = 1 / (2.5 pi).
fn wheel_table(lines: &str, broadband: f64) -> String {
    format!(
        r#"
[vibration]
source = "wheel"
wheel_diameter_m = {d}
reference_speed_mps = 1.0
speed_exponent = 2.0
broadband_sigma_mps2 = {broadband}
cutoff_fraction = 0.8
{lines}
"#,
        d = 1.0 / (2.5 * PI)
    )
}

const WHEEL_LINES: &str = r#"
[[vibration.harmonics]]
order = 1
accel_mps2 = 0.2
axes = [0.0, 0.0, 1.0]
gyro_radps = 0.01
gyro_axes = [1.0, 0.0, 0.0]
[[vibration.harmonics]]
order = 2
accel_mps2 = 0.1
axes = [0.0, 0.0, 1.0]
[[vibration.harmonics]]
order = 17
accel_mps2 = 0.3
axes = [0.0, 0.0, 1.0]
"#;

/// The window of constant speed: 800 samples from t = 2 s (0.125 Hz bins at 100 Hz).
const WINDOW: std::ops::Range<usize> = 200..1000;

/// DFT amplitude spectrum (single-sided: 2 |X_k| / N) of `x`, bins 0 .. N/2.
fn amplitude_spectrum(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..=n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let a = 2.0 * PI * (k * i) as f64 / n as f64;
                re += v * a.cos();
                im -= v * a.sin();
            }
            2.0 * (re * re + im * im).sqrt() / n as f64
        })
        .collect()
}

fn bin_hz(n: usize, rate_hz: f64) -> f64 {
    rate_hz / n as f64
}

/// The vibration part of the z specific force in the constant-speed window.
fn accel_z_window(s: &Scenario) -> Vec<f64> {
    let out = simulate(s, 0).expect("simulates");
    let imu = &out.imus[0];
    WINDOW
        .map(|k| imu.rates[k].f_b.z() - imu.ideal_rates[k].f_b.z())
        .collect()
}

#[test]
fn wheel_line_sits_at_speed_over_pi_d_with_its_amplitude() {
    let s = scenario(1.0, &wheel_table(WHEEL_LINES, 0.0), "");
    let x = accel_z_window(&s);
    let spec = amplitude_spectrum(&x);
    let df = bin_hz(x.len(), 100.0);
    let peak = (1..spec.len())
        .max_by(|a, b| spec[*a].total_cmp(&spec[*b]))
        .unwrap();
    let d = 1.0 / (2.5 * PI);
    let expected_hz = 1.0 / (PI * d);
    assert!(
        (peak as f64 * df - expected_hz).abs() <= df,
        "peak at {} Hz, v / (pi d) = {expected_hz} Hz",
        peak as f64 * df
    );
    let a1 = spec[(2.5 / df).round() as usize];
    let a2 = spec[(5.0 / df).round() as usize];
    assert!(
        (a1 - 0.2).abs() < AMPLITUDE_REL_TOL * 0.2,
        "first line {a1}"
    );
    assert!(
        (a2 - 0.1).abs() < AMPLITUDE_REL_TOL * 0.1,
        "second line {a2}"
    );
}

#[test]
fn lines_above_the_cutoff_are_absent() {
    // order 17 at 2.5 Hz is 42.5 Hz, above 0.8 x 50 Hz = 40 Hz: not in the output, neither at
    // 42.5 Hz nor aliased
    let s = scenario(1.0, &wheel_table(WHEEL_LINES, 0.0), "");
    let x = accel_z_window(&s);
    let spec = amplitude_spectrum(&x);
    let df = bin_hz(x.len(), 100.0);
    for (k, a) in spec.iter().enumerate() {
        let f = k as f64 * df;
        if (f - 2.5).abs() > 0.01 && (f - 5.0).abs() > 0.01 {
            assert!(a.abs() < ABSENT_MPS2, "{a} m/s^2 at {f} Hz");
        }
    }
    let freqs = s.vibration().unwrap().line_frequencies_hz(1.0);
    assert!((freqs[2] - 42.5).abs() < 1e-9);
    assert!(freqs[2] > s.vibration().unwrap().cutoff_hz(100.0));
}

#[test]
fn propeller_blade_pass_line_follows_speed_through_water_not_over_ground() {
    // v_w = 1 m/s, P = 0.1 m, s = 0.2: shaft 12.5 Hz, blade pass (B = 3) 37.5 Hz, twice blade
    // pass 75 Hz (above the cutoff: absent, also at its 25 Hz alias); a 0.5 m/s current
    // changes the speed over ground, not the lines
    let table = r#"
[current]
speed_mps = [0.5, 0.5]
direction_deg = [90.0, 90.0]
variation_sigma_mps = 0.0
[vibration]
source = "propeller"
pitch_m = 0.1
slip = 0.2
blades = 3
reference_speed_mps = 1.0
broadband_sigma_mps2 = 0.0
[[vibration.harmonics]]
order = 1
of = "rotation"
accel_mps2 = 0.05
axes = [0.0, 0.0, 1.0]
[[vibration.harmonics]]
order = 1
of = "blade_pass"
accel_mps2 = 0.1
axes = [0.0, 0.0, 1.0]
[[vibration.harmonics]]
order = 2
of = "blade_pass"
accel_mps2 = 0.1
axes = [0.0, 0.0, 1.0]
"#;
    let s = scenario(1.0, table, "");
    let x = accel_z_window(&s);
    let spec = amplitude_spectrum(&x);
    let df = bin_hz(x.len(), 100.0);
    let at = |f: f64| spec[(f / df).round() as usize];
    assert!(
        (at(12.5) - 0.05).abs() < AMPLITUDE_REL_TOL * 0.05,
        "{}",
        at(12.5)
    );
    assert!(
        (at(37.5) - 0.1).abs() < AMPLITUDE_REL_TOL * 0.1,
        "{}",
        at(37.5)
    );
    assert!(
        at(25.0) < ABSENT_MPS2,
        "alias of 2 x blade pass: {}",
        at(25.0)
    );
    let peak = (1..spec.len())
        .max_by(|a, b| spec[*a].total_cmp(&spec[*b]))
        .unwrap();
    assert!((peak as f64 * df - 37.5).abs() <= df);
}

#[test]
fn amplitudes_scale_with_the_speed_law_and_vanish_at_rest() {
    // half the speed, exponent 2: a quarter of the amplitude, at half the frequency (1.25 Hz
    // is bin 10 of the 0.125 Hz grid)
    let table = wheel_table(WHEEL_LINES, 0.0);
    let fast = amplitude_spectrum(&accel_z_window(&scenario(1.0, &table, "")));
    let slow = amplitude_spectrum(&accel_z_window(&scenario(0.5, &table, "")));
    let df = 0.125;
    let (a_fast, a_slow) = (fast[(2.5 / df) as usize], slow[(1.25 / df) as usize]);
    assert!(
        (a_slow / a_fast - 0.25).abs() < AMPLITUDE_REL_TOL * 0.25,
        "{a_slow} / {a_fast}"
    );
    let rest = Scenario::from_toml_str(
        &format!(
            "name = \"rest\"\nseed = 1\nimu_rate_hz = 100.0\n[trajectory]\nkind = \"static\"\n\
             duration_s = 5.0\n{}\n[[imus]]\nname = \"a\"\n",
            wheel_table(WHEEL_LINES, 0.5)
        ),
        "rest.toml",
    )
    .expect("valid");
    let term = vibration_term(&rest, 0, 0, 0, ImuStreams::RatesAndIncrements)
        .expect("simulates")
        .expect("has vibration");
    assert!(term
        .rates
        .iter()
        .all(|r| r.f_b.norm() == 0.0 && r.w_b.norm() == 0.0));
    assert!(term
        .increments
        .iter()
        .all(|i| i.dv.norm() == 0.0 && i.dtheta.norm() == 0.0));
}

#[test]
fn truth_and_ideal_imu_are_unchanged_and_other_draws_too() {
    // an IMU whose error model is additive (no scale factor, misalignment, g-sensitivity,
    // range or quantization): measured(with) - measured(without) is the term itself
    let errors = r#"
[imus.errors.accel]
noise_density_ug_per_sqrt_hz = 100.0
bias_instability_mg = 0.05
bias_correlation_time_s = 100.0
turn_on_bias_mg = 1.0
[imus.errors.gyro]
noise_density_deg_per_s_per_sqrt_hz = 0.01
turn_on_bias_deg_per_h = 20.0
"#;
    let off = scenario(1.0, "", errors);
    let on = scenario(1.0, &wheel_table(WHEEL_LINES, 0.05), errors);
    let (a, b) = (simulate(&off, 3).unwrap(), simulate(&on, 3).unwrap());
    assert_eq!(a.truth, b.truth);
    assert_eq!(a.gt, b.gt);
    let (ia, ib) = (&a.imus[0], &b.imus[0]);
    assert_eq!(ia.ideal_rates, ib.ideal_rates);
    assert_eq!(ia.ideal_increments, ib.ideal_increments);
    let term = vibration_term(&on, 3, 3, 0, ImuStreams::RatesAndIncrements)
        .unwrap()
        .unwrap();
    // (x + v) + e - (x + e) = v up to the rounding of sums of numbers of order g
    const ROUNDING: f64 = 1e-12;
    for ((ra, rb), v) in ia.rates.iter().zip(&ib.rates).zip(&term.rates) {
        assert!(((rb.f_b - ra.f_b) - v.f_b).norm() < ROUNDING);
        assert!(((rb.w_b - ra.w_b) - v.w_b).norm() < ROUNDING);
    }
    for ((ra, rb), v) in ia
        .increments
        .iter()
        .zip(&ib.increments)
        .zip(&term.increments)
    {
        assert!(((rb.dv - ra.dv) - v.dv).norm() < ROUNDING);
        assert!(((rb.dtheta - ra.dtheta) - v.dtheta).norm() < ROUNDING);
    }
    assert!(term.rates.iter().any(|r| r.f_b.norm() > 0.01));
}

#[test]
fn same_seed_same_term_and_another_run_another_phase() {
    let s = scenario(1.0, &wheel_table(WHEEL_LINES, 0.05), "");
    let t = |run| vibration_term(&s, 0, run, 0, ImuStreams::RatesAndIncrements).unwrap();
    assert_eq!(t(0), t(0));
    assert_ne!(t(0), t(1));
    assert_eq!(
        simulate(&s, 2).unwrap(),
        simulate(&s, 2).unwrap(),
        "deterministic for a seed"
    );
}

#[test]
fn increments_are_the_integral_of_the_rates() {
    // lines only (the broadband increment is its own white-noise integral): over one
    // h = 10 ms interval the trapezoid of the rate samples is within h^3 sum_j a_j w_j^2 / 12
    // of the exact integral: 1e-6 (0.2 (2 pi 2.5)^2 + 0.1 (2 pi 5)^2) / 12 = 1.23e-5 m/s
    const TRAPEZOID_MPS: f64 = 1.3e-5;
    let low_lines = WHEEL_LINES
        .split("[[vibration.harmonics]]\norder = 17")
        .next()
        .unwrap();
    let s = scenario(1.0, &wheel_table(low_lines, 0.0), "");
    let term = vibration_term(&s, 0, 0, 0, ImuStreams::RatesAndIncrements)
        .unwrap()
        .unwrap();
    assert_eq!(term.increments.len() + 1, term.rates.len());
    for (k, inc) in term.increments.iter().enumerate() {
        let (r0, r1) = (&term.rates[k], &term.rates[k + 1]);
        let trap_v = (r0.f_b + r1.f_b) * (0.5 * inc.dt);
        let trap_th = (r0.w_b + r1.w_b) * (0.5 * inc.dt);
        assert!((inc.dv - trap_v).norm() < TRAPEZOID_MPS, "interval {k}");
        assert!(
            (inc.dtheta - trap_th).norm() < TRAPEZOID_MPS,
            "interval {k}"
        );
    }
    // the broadband part: increment k is rate sample k's draw times dt
    let noisy = scenario(1.0, &wheel_table("harmonics = []", 0.05), "");
    let term = vibration_term(&noisy, 0, 0, 0, ImuStreams::RatesAndIncrements)
        .unwrap()
        .unwrap();
    for (k, inc) in term.increments.iter().enumerate() {
        let expected = term.rates[k + 1].f_b * inc.dt;
        assert!((inc.dv - expected).norm() < 1e-15, "interval {k}");
    }
    // at v_ref the broadband sigma on z is 0.05 m/s^2 (axis weight 1): the sample standard
    // deviation of 800 draws is within 3 x 2.5 % of it
    let z: Vec<f64> = WINDOW.map(|k| term.rates[k].f_b.z()).collect();
    let std = (z.iter().map(|x| x * x).sum::<f64>() / z.len() as f64).sqrt();
    assert!((std / 0.05 - 1.0).abs() < 0.075, "broadband std {std}");
    let rates_only = vibration_term(&noisy, 0, 0, 0, ImuStreams::Rates)
        .unwrap()
        .unwrap();
    assert_eq!(rates_only.rates, term.rates);
    assert!(rates_only.increments.is_empty());
}

fn expect_invalid(table: &str, field: &str, allowed: &str) {
    let text = format!(
        "name = \"bad\"\nseed = 1\nimu_rate_hz = 100.0\n[trajectory]\nkind = \"static\"\n\
         duration_s = 1.0\n{table}\n[[imus]]\nname = \"a\"\n"
    );
    match Scenario::from_toml_str(&text, "bad.toml") {
        Err(Error::InvalidParameter(p)) => {
            assert_eq!(p.field, field);
            assert!(
                p.allowed.contains(allowed),
                "{field}: allowed '{}'",
                p.allowed
            );
        }
        other => panic!("expected an invalid {field}, got {other:?}"),
    }
}

#[test]
fn bad_vibration_values_are_errors_naming_the_field() {
    let w = "[vibration]\nsource = \"wheel\"\n";
    let p = "[vibration]\nsource = \"propeller\"\n";
    expect_invalid(
        &format!("{w}wheel_diameter_m = 0.0\n"),
        "vibration.wheel_diameter_m",
        "(0, 10]",
    );
    expect_invalid(
        &format!("{w}pitch_m = 0.1\n"),
        "vibration.pitch_m",
        "propeller",
    );
    expect_invalid(
        &format!("{p}wheel_diameter_m = 0.1\n"),
        "vibration.wheel_diameter_m",
        "wheel",
    );
    expect_invalid(&format!("{p}slip = 1.0\n"), "vibration.slip", "[0, 0.9]");
    expect_invalid(&format!("{p}blades = 0\n"), "vibration.blades", "[1, 16]");
    expect_invalid(
        &format!("{w}speed_exponent = 0.0\n"),
        "vibration.speed_exponent",
        "(0, 4]",
    );
    expect_invalid(
        &format!("{w}reference_speed_mps = -1.0\n"),
        "vibration.reference_speed_mps",
        "(0, 100]",
    );
    expect_invalid(
        &format!("{w}cutoff_fraction = 1.5\n"),
        "vibration.cutoff_fraction",
        "(0, 1]",
    );
    expect_invalid(
        &format!("{w}broadband_sigma_mps2 = nan\n"),
        "vibration.broadband_sigma_mps2",
        "[0, 98]",
    );
    expect_invalid(
        &format!("{w}broadband_axes = [1.0, 2.0, 1.0]\n"),
        "vibration.broadband_axes[1]",
        "[0, 1]",
    );
    expect_invalid(
        &format!("{w}[[vibration.harmonics]]\norder = 0\naccel_mps2 = 0.1\n"),
        "vibration.harmonics[0].order",
        "[1, 64]",
    );
    expect_invalid(
        &format!("{w}[[vibration.harmonics]]\norder = 1\nof = \"blade_pass\"\naccel_mps2 = 0.1\n"),
        "vibration.harmonics[0].of",
        "propeller only",
    );
    expect_invalid(
        &format!("{w}[[vibration.harmonics]]\norder = 1\naccel_mps2 = -0.1\n"),
        "vibration.harmonics[0].accel_mps2",
        "[0, 98]",
    );
    expect_invalid(
        &format!("{w}[[vibration.harmonics]]\norder = 1\naccel_mps2 = 0.1\ngyro_axes = [0.0, 0.0, 1.5]\n"),
        "vibration.harmonics[0].gyro_axes[2]",
        "[-1, 1]",
    );
    // unknown fields and sources are TOML errors naming them
    let text = "name = \"bad\"\nseed = 1\nimu_rate_hz = 100.0\n[trajectory]\nkind = \"static\"\n\
                duration_s = 1.0\n[vibration]\nsource = \"track\"\n[[imus]]\nname = \"a\"\n";
    match Scenario::from_toml_str(text, "bad.toml") {
        Err(Error::Toml { message, .. }) => assert!(message.contains("track"), "{message}"),
        other => panic!("expected a TOML error, got {other:?}"),
    }
}

#[test]
fn a_source_alone_takes_its_defaults_and_round_trips() {
    let s = scenario(0.5, "[vibration]\nsource = \"propeller\"\n", "");
    let v = s.resolved_spec().vibration.clone().expect("resolved");
    assert_eq!(
        v,
        sim::vibration::VibrationSpec::default_for(sim::vibration::VibrationSource::Propeller)
    );
    let again = Scenario::from_toml_str(&s.to_toml().unwrap(), "again").unwrap();
    assert_eq!(again.to_toml().unwrap(), s.to_toml().unwrap());
    assert_eq!(again.vibration(), s.vibration());
}

#[test]
fn vib_datasets_mirror_their_bases_with_the_platform_vibration() {
    for base in ["rosbot", "rosbot-reruns", "auv", "auv-template"] {
        let b = datasets::dataset(base).unwrap();
        let v = datasets::dataset(&format!("{base}-vib")).unwrap();
        assert!(datasets::dataset_names().contains(&v.name.as_str()));
        assert_eq!(v.platform, b.platform);
        assert_eq!(v.splits, b.splits);
        assert_eq!(v.trajectories.len(), b.trajectories.len());
        for (tb, tv) in b.trajectories.iter().zip(&v.trajectories) {
            assert_eq!(tv.name, tb.name);
            assert_eq!(tv.imu, tb.imu);
            assert_eq!(tv.scenario, format!("{}-vib", tb.scenario));
            assert!(datasets::names().contains(&tv.scenario));
            let (sb, sv) = (
                datasets::scenario_spec(&tb.scenario).unwrap(),
                datasets::scenario_spec(&tv.scenario).unwrap(),
            );
            let source = sv.vibration.as_ref().expect("vibration on").source;
            let want = match b.platform {
                datasets::Platform::Robot => sim::vibration::VibrationSource::Wheel,
                datasets::Platform::Auv => sim::vibration::VibrationSource::Propeller,
            };
            assert_eq!(source, want, "{}", tv.scenario);
            assert_eq!(sv.seed, sb.seed);
            assert_eq!(sv.trajectory, sb.trajectory);
            assert_eq!(sv.imus, sb.imus);
        }
    }
    assert!(datasets::dataset("rosbot-vib-vib").is_err());
    assert!(datasets::scenario("static-vib").is_err());
}

#[test]
fn vib_variant_keeps_truth_and_ideal_imu_of_its_base() {
    for name in ["rosbot-circle", "auv-t01"] {
        let short = |n: &str| {
            let mut spec = datasets::scenario_spec(n).unwrap();
            spec.duration_s = Some(10.0);
            Scenario::from_spec(&spec, n).unwrap()
        };
        let (b, v) = (short(name), short(&format!("{name}-vib")));
        let (ob, ov) = (simulate(&b, 0).unwrap(), simulate(&v, 0).unwrap());
        assert_eq!(ob.truth, ov.truth, "{name}");
        for (ib, iv) in ob.imus.iter().zip(&ov.imus) {
            assert_eq!(ib.ideal_rates, iv.ideal_rates, "{name}");
            assert_eq!(ib.ideal_increments, iv.ideal_increments, "{name}");
            assert_ne!(ib.rates, iv.rates, "{name}: vibration is sensed");
        }
    }
}

/// SHA-256 of every measured sample and increment of run 1 of the first 20 s of `name`, and
/// of its resolved TOML.
fn digest(name: &str) -> String {
    let mut spec = datasets::scenario_spec(name).unwrap();
    spec.duration_s = Some(20.0);
    let s = Scenario::from_spec(&spec, "golden").unwrap();
    let out = simulate(&s, 1).unwrap();
    let mut h = Sha256::new();
    for imu in &out.imus {
        for r in &imu.rates {
            for x in [
                r.t,
                r.f_b.x(),
                r.f_b.y(),
                r.f_b.z(),
                r.w_b.x(),
                r.w_b.y(),
                r.w_b.z(),
            ] {
                h.update(x.to_le_bytes());
            }
        }
        for i in &imu.increments {
            let v = [i.t, i.dt, i.dv.x(), i.dv.y(), i.dv.z()];
            for x in v
                .into_iter()
                .chain([i.dtheta.x(), i.dtheta.y(), i.dtheta.z()])
            {
                h.update(x.to_le_bytes());
            }
        }
    }
    h.update(s.to_toml().unwrap().as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn scenarios_without_vibration_give_the_bytes_they_gave_before_it() {
    // produced by the same digest on commit dd39996 (before sim::vibration existed); the two
    // AUV entries, which fly a current and a speed variation, re-produced when those became
    // interpolated on a grid (docs/physics.md section 12; before, cc2c7638... and ad954fc1...):
    // the still-water AUV bytes are held to the older commit in tests/environment.rs
    let golden = [
        (
            "snake",
            "2d14a11b1ec5ee109b1a2760a0ce9039c756113f3c00f4e286d7719f2552860e",
        ),
        (
            "rosbot-circle",
            "d36c3ea41925bd47fb54ea2c71b8474ba038026fae6f10bf1eaaeee95166e1d2",
        ),
        (
            "auv-t01",
            "1381e8e6643a6304920018fd65e3fe826b8d4f901658e7e362463e6e39d8c6f0",
        ),
        (
            "auv-template-t02",
            "13071c2aae7f065a3c491d01dcbae3e654efcbb73f39915d635c6cc300ce8be4",
        ),
    ];
    for (name, want) in golden {
        assert_eq!(digest(name), want, "{name}");
    }
}

#[test]
fn vibration_is_sensed_through_the_scale_factor_and_misalignment() {
    // the sensor treats vibration as motion: with sensitivity matrices C_a, C_g drawn for the
    // run, measured(with) - measured(without) = C v (rates and increments alike)
    let errors = r#"
[imus.errors.accel]
scale_factor_ppm = 5000.0
misalignment_mrad = 5.0
[imus.errors.gyro]
scale_factor_ppm = 5000.0
misalignment_mrad = 5.0
"#;
    let off = scenario(1.0, "", errors);
    let on = scenario(1.0, &wheel_table(WHEEL_LINES, 0.05), errors);
    let (a, b) = (simulate(&off, 2).unwrap(), simulate(&on, 2).unwrap());
    let key = sim::rng::StreamKey::new(on.seed(), 2, 0, sim::rng::Term::AccelWhiteNoise);
    let c = on.imus()[0].model.run_constants(key);
    assert_ne!(c.accel_matrix, nalgebra::Matrix3::identity());
    let term = vibration_term(&on, 2, 2, 0, ImuStreams::RatesAndIncrements)
        .unwrap()
        .unwrap();
    const ROUNDING: f64 = 1e-12;
    for ((ra, rb), v) in a.imus[0]
        .rates
        .iter()
        .zip(&b.imus[0].rates)
        .zip(&term.rates)
    {
        let df = (rb.f_b - ra.f_b).vector();
        let dw = (rb.w_b - ra.w_b).vector();
        assert!((df - c.accel_matrix * v.f_b.vector()).norm() < ROUNDING);
        assert!((dw - c.gyro_matrix * v.w_b.vector()).norm() < ROUNDING);
    }
    let incs = a.imus[0].increments.iter().zip(&b.imus[0].increments);
    for ((ia, ib), v) in incs.zip(&term.increments) {
        let dv = (ib.dv - ia.dv).vector();
        assert!((dv - c.accel_matrix * v.dv.vector()).norm() < ROUNDING);
    }
}
