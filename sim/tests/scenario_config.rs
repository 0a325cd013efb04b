//! Scenario files: every bad value is an error naming the field, the value and what is
//! allowed; a resolved scenario serialises back to TOML that reproduces it.

use sim::{Error, Scenario};

const BASE: &str = r#"
name = "cfg"
seed = 5
imu_rate_hz = 100.0
[trajectory]
kind = "circle"
radius_m = 5.0
speed_mps = 1.0
duration_s = 20.0
[[imus]]
name = "a"
"#;

fn parse(text: &str) -> sim::Result<Scenario> {
    Scenario::from_toml_str(text, "cfg.toml")
}

fn expect_invalid(text: &str, field: &str, allowed: &str) {
    match parse(text) {
        Err(Error::InvalidParameter(p)) => {
            let (f, a) = (p.field, p.allowed);
            assert_eq!(f, field);
            assert!(
                a.contains(allowed),
                "allowed '{a}' should mention '{allowed}'"
            );
        }
        other => panic!("expected an invalid {field}, got {other:?}"),
    }
}

fn expect_toml(text: &str, needles: &[&str]) {
    match parse(text) {
        Err(Error::Toml { path, message }) => {
            assert_eq!(path, "cfg.toml");
            for n in needles {
                assert!(message.contains(n), "'{message}' should mention '{n}'");
            }
        }
        other => panic!("expected a TOML error, got {other:?}"),
    }
}

#[test]
fn base_scenario_is_valid_and_defaults_are_resolved() {
    let s = parse(BASE).expect("valid");
    assert_eq!(s.intervals(), 2000);
    assert_eq!(s.ground_truth().every, 100);
    assert!(s.earth_model().is_full(), "default earth model is full");
    assert!(
        (s.origin().lat - 32.8 * nav::units::DEG).abs() < 1e-15,
        "default origin is Haifa"
    );
    let toml = s.to_toml().expect("serialises");
    for key in [
        "earth_model = \"full\"",
        "lat_deg = 32.8",
        "rate_hz = 1.0",
        "start_still_s = 2.0",
        "[imus.errors.accel]",
    ] {
        assert!(toml.contains(key), "resolved TOML lacks {key}:\n{toml}");
    }
}

#[test]
fn resolved_scenario_round_trips_through_toml() {
    let text = format!("{BASE}preset = \"xsens-dot\"\nnoise_scale = 2.0\n[imus.errors.gyro]\nturn_on_bias_fixed_deg_per_h = [1.0, 2.0, 3.0]\n");
    let s = parse(&text).expect("valid");
    let t1 = s.to_toml().expect("serialises");
    let again = parse(&t1).expect("resolved TOML is valid");
    assert_eq!(again.to_toml().expect("serialises"), t1);
    assert_eq!(again.sha256().expect("hash"), s.sha256().expect("hash"));
    assert_eq!(
        sim::simulate(&again, 0).expect("simulates"),
        sim::simulate(&s, 0).expect("simulates")
    );
    assert_eq!(
        s.imus()[0].errors.gyro.turn_on_bias_fixed_deg_per_h,
        Some([1.0, 2.0, 3.0])
    );
    assert_eq!(
        s.imus()[0].errors.gyro.noise_density_deg_per_s_per_sqrt_hz,
        0.007,
        "preset kept"
    );
}

/// `error_scale` scales every error magnitude of the merged spec (preset and override), as
/// `ImuErrorSpec::with_error_scale` does, and the resolved scenario holds it folded in: it
/// resolves to itself and simulates the same data.
#[test]
fn error_scale_scales_the_merged_spec_and_is_folded_into_the_resolved_one() {
    let plain = parse(&format!("{BASE}preset = \"xsens-dot\"\n")).expect("valid");
    let scaled = parse(&format!(
        "{BASE}preset = \"xsens-dot\"\nerror_scale = 2.5\n"
    ))
    .expect("valid");
    assert_eq!(
        scaled.imus()[0].errors,
        plain.imus()[0]
            .errors
            .with_error_scale(2.5)
            .expect("scales")
    );
    let t1 = scaled.to_toml().expect("serialises");
    assert!(!t1.contains("error_scale"), "folded into errors:\n{t1}");
    let again = parse(&t1).expect("resolved TOML is valid");
    assert_eq!(again.imus()[0].errors, scaled.imus()[0].errors);
    assert_eq!(
        sim::simulate(&again, 0).expect("simulates"),
        sim::simulate(&scaled, 0).expect("simulates")
    );
    expect_invalid(
        &format!("{BASE}error_scale = -1.0\n"),
        "imus[0].error_scale",
        ">= 0",
    );
}

#[test]
fn every_trajectory_kind_round_trips_through_toml() {
    for name in sim::datasets::names() {
        let s = sim::datasets::scenario(&name).expect("built-in");
        let t = s.to_toml().expect("serialises");
        let again = parse(&t).unwrap_or_else(|e| panic!("{name}: {e}\n{t}"));
        assert_eq!(again.to_toml().expect("serialises"), t, "{name}");
        assert_eq!(again.motion(), s.motion(), "{name}");
    }
}

#[test]
fn unknown_fields_are_rejected_with_their_name() {
    expect_toml(&format!("{BASE}colour = \"red\"\n"), &["colour"]);
    expect_toml(
        &BASE.replace("radius_m = 5.0", "radius_m = 5.0\nradius_ft = 16.0"),
        &["radius_ft"],
    );
    expect_toml(
        &format!("{BASE}[origin]\nlat = 1.0\n"),
        &["unknown field `lat`"],
    );
    expect_toml(
        &format!("{BASE}[imus.errors.accel]\nnoise = 1.0\n"),
        &["imus[0].errors", "noise"],
    );
}

#[test]
fn unknown_kinds_and_enum_values_list_what_is_allowed() {
    expect_toml(
        &BASE.replace("kind = \"circle\"", "kind = \"spiral\""),
        &["spiral", "circle"],
    );
    expect_toml(
        &BASE.replace("seed = 5", "seed = 5\nearth_model = \"round\""),
        &["unknown variant `round`", "flat", "full"],
    );
    expect_toml(
        &BASE.replace("duration_s = 20.0", "duration_s = 20.0\ndirection = \"up\""),
        &["up", "cw"],
    );
}

#[test]
fn missing_required_fields_are_named() {
    expect_toml(&BASE.replace("radius_m = 5.0\n", ""), &["radius_m"]);
    expect_toml(&BASE.replace("seed = 5\n", ""), &["seed"]);
}

#[test]
fn out_of_range_values_name_field_and_range() {
    expect_invalid(
        &BASE.replace("imu_rate_hz = 100.0", "imu_rate_hz = -100.0"),
        "imu_rate_hz",
        "> 0",
    );
    expect_invalid(
        &BASE.replace("radius_m = 5.0", "radius_m = -5.0"),
        "trajectory.radius_m",
        "> 0",
    );
    expect_invalid(
        &BASE.replace("duration_s = 20.0", "duration_s = 5.0"),
        "trajectory.duration_s",
        "at least",
    );
    expect_invalid(
        &format!("{BASE}lever_arm_m = [0.0, nan, 0.0]\n"),
        "imus[0].lever_arm_m",
        "finite",
    );
    expect_invalid(
        &format!("{BASE}noise_scale = -1.0\n"),
        "imus[0].noise_scale",
        ">= 0",
    );
    expect_invalid(
        &format!("{BASE}[ground_truth]\nrate_hz = 3.0\n"),
        "ground_truth.rate_hz",
        "divides",
    );
    expect_invalid(
        &format!("{BASE}[ground_truth]\nposition_noise_m = [0.1, -0.1, 0.1]\n"),
        "ground_truth.position_noise_m",
        ">= 0",
    );
    expect_invalid(
        &format!("{BASE}[origin]\nlat_deg = 95.0\n"),
        "origin.lat_deg",
        "[-89, 89]",
    );
    expect_invalid(
        &BASE.replace("name = \"cfg\"", "name = \"a b\""),
        "name",
        "letters",
    );
}

#[test]
fn imu_list_errors_are_named() {
    expect_invalid(
        &format!("{BASE}[[imus]]\nname = \"a\"\n"),
        "imus[1].name",
        "not used",
    );
    expect_invalid(
        &BASE.replace("name = \"a\"", "name = \"../x\""),
        "imus[0].name",
        "letters",
    );
    let none = BASE
        .replace("imu_rate_hz = 100.0", "imu_rate_hz = 100.0\nimus = []")
        .replace("[[imus]]\nname = \"a\"\n", "");
    expect_invalid(&none, "imus", "at least one");
    match parse(&format!("{BASE}preset = \"nope\"\n")) {
        Err(Error::UnknownName {
            kind,
            name,
            available,
        }) => {
            assert!(kind.contains("preset") && name == "nope", "{kind} {name}");
            assert!(available.contains("xsens-dot"));
        }
        other => panic!("expected an unknown preset, got {other:?}"),
    }
    expect_invalid(
        &format!("{BASE}[imus.errors.gyro]\nnoise_density_deg_per_s_per_sqrt_hz = -1.0\n"),
        "imus[0].errors.gyro.noise_density_deg_per_s_per_sqrt_hz",
        "",
    );
}

#[test]
fn geometry_that_cannot_be_flown_is_rejected_with_the_field() {
    let seg = |s: &str| {
        format!("name = \"g\"\nseed = 1\nimu_rate_hz = 10.0\n[trajectory]\nkind = \"segments\"\nstart_speed_mps = 1.0\n{s}\n[[imus]]\nname = \"a\"\n")
    };
    expect_invalid(
        &seg("[[trajectory.segments]]\nkind = \"turn\"\nangle_deg = 10.0\nrate_deg_per_s = 10.0\nramp_s = 5.0"),
        "trajectory.segments[0].ramp_s",
        "<=",
    );
    expect_invalid(
        &seg("[[trajectory.segments]]\nkind = \"turn\"\nangle_deg = 10.0"),
        "trajectory.segments[0]",
        "exactly one of radius_m, rate_deg_per_s",
    );
    expect_invalid(
        &seg("[[trajectory.segments]]\nkind = \"straight\"\nduration_s = 1.0\nlength_m = 1.0"),
        "trajectory.segments[0]",
        "exactly one",
    );
    expect_invalid(
        &seg("[[trajectory.segments]]\nkind = \"pitch\"\nto_deg = 5.0\nduration_s = 2.0\n[[trajectory.segments]]\nkind = \"depth\"\nchange_m = 5.0\npitch_deg = 10.0\nramp_s = 2.0"),
        "trajectory.segments[1]",
        "level",
    );
    let mission = "name = \"m\"\nseed = 1\nimu_rate_hz = 10.0\n[trajectory]\nkind = \"mission\"\nspeed_mps = 1.0\n[[trajectory.legs]]\nlength_m = 20.0\ndepth_m = 30.0\n[[imus]]\nname = \"a\"\n";
    expect_invalid(mission, "trajectory.legs[0].length_m", "at least");
    let snake = "name = \"s\"\nseed = 1\nimu_rate_hz = 10.0\n[trajectory]\nkind = \"snake\"\nperiod_s = 3.0\namplitude_deg = 30.0\n[trajectory.base]\nkind = \"snake\"\nperiod_s = 3.0\namplitude_deg = 30.0\n[trajectory.base.base]\nkind = \"static\"\nduration_s = 10.0\n[[imus]]\nname = \"a\"\n";
    expect_invalid(snake, "trajectory.base.kind", "any kind but snake");
    let rect = BASE.replace(
        "kind = \"circle\"\nradius_m = 5.0",
        "kind = \"rectangle\"\nlength_m = 2.0\nwidth_m = 1.0\ncorner_radius_m = 1.0",
    );
    expect_invalid(&rect, "trajectory.corner_radius_m", "set-back");
}

#[test]
fn duration_defaults_to_the_trajectory_and_longer_runs_hold_the_final_motion() {
    let s = parse(BASE).expect("valid");
    assert_eq!(s.duration_s(), 20.0);
    let longer = parse(&BASE.replace("seed = 5", "seed = 5\nduration_s = 30.0")).expect("valid");
    let run = sim::simulate::simulate_ideal(&longer, 0).expect("simulates");
    let last = run.kinematics.last().expect("epochs");
    assert_eq!(last.t, 30.0);
    assert!(
        last.v_n.norm() < 1e-12,
        "the circle ends at rest and stays there"
    );
}

#[test]
fn noise_scale_zero_switches_white_noise_off() {
    let text = format!("{BASE}noise_scale = 0.0\n[imus.errors.accel]\nnoise_density_ug_per_sqrt_hz = 100.0\n[imus.errors.gyro]\nnoise_density_deg_per_s_per_sqrt_hz = 0.01\n");
    let out = sim::simulate(&parse(&text).expect("valid"), 0).expect("simulates");
    assert_eq!(out.imus[0].rates, out.imus[0].ideal_rates);
    let noisy = sim::simulate(
        &parse(&text.replace("noise_scale = 0.0", "noise_scale = 1.0")).expect("valid"),
        0,
    )
    .expect("simulates");
    assert_ne!(noisy.imus[0].rates, noisy.imus[0].ideal_rates);
}
