//! Determinism, term independence, deterministic terms, bad input and presets of the IMU error
//! model.

use nav::units::{DEG_PER_H, MILLI_G, STANDARD_GRAVITY};
use nav::{Body, ImuIncrement, ImuSample, Vec3};
use sim::imu_errors::{ErrorTerm, ImuErrorModel, ImuErrorSpec, Triad};
use sim::presets;
use sim::rng::{StreamKey, Term};
use sim::Error;

const RATE_HZ: f64 = 100.0;

/// A moving ideal IMU: every axis non-zero and time-varying, so that matrices and
/// g-sensitivity act on every element.
fn moving_imu(n: usize) -> Vec<ImuSample> {
    (0..n)
        .map(|k| {
            let t = k as f64 / RATE_HZ;
            ImuSample {
                t,
                f_b: Vec3::new(
                    0.3 * t.sin(),
                    -0.2 * (0.7 * t).cos(),
                    -STANDARD_GRAVITY + 0.1 * t.sin(),
                ),
                w_b: Vec3::new(0.05 * (0.3 * t).sin(), 0.02, 0.4 * (0.5 * t).cos()),
            }
        })
        .collect()
}

fn moving_increments(n: usize) -> Vec<ImuIncrement> {
    nav::increments_from_rates(&moving_imu(n + 1))
}

/// Every term on, with DOT-like magnitudes.
fn full_spec() -> ImuErrorSpec {
    let mut s = presets::load("xsens-dot").unwrap().errors;
    s.accel.random_walk_ug_per_sqrt_s = 5.0;
    s.accel.turn_on_bias_mg = 2.0;
    s.accel.turn_on_bias_fixed_mg = Some([0.5, -0.5, 1.0]);
    s.accel.scale_factor_ppm = 1000.0;
    s.accel.misalignment_mrad = 1.0;
    s.accel.quantization_mg = 0.1;
    s.accel.velocity_quantization_mm_per_s = 0.01;
    s.gyro.random_walk_deg_per_h_per_sqrt_h = 5.0;
    s.gyro.turn_on_bias_deg_per_h = 100.0;
    s.gyro.scale_factor_ppm = 1000.0;
    s.gyro.misalignment_mrad = 1.0;
    s.gyro.g_sensitivity_deg_per_h_per_g = 10.0;
    s.gyro.quantization_deg_per_s = 0.001;
    s.gyro.angle_quantization_urad = 1.0;
    s
}

fn model(spec: &ImuErrorSpec) -> ImuErrorModel {
    ImuErrorModel::from_spec(spec, "imu").unwrap()
}

fn key(run: u64) -> StreamKey {
    StreamKey::new(42, run, 1, Term::Experiment)
}

fn bits(samples: &[ImuSample]) -> Vec<u64> {
    samples
        .iter()
        .flat_map(|s| {
            [
                s.t,
                s.f_b.x(),
                s.f_b.y(),
                s.f_b.z(),
                s.w_b.x(),
                s.w_b.y(),
                s.w_b.z(),
            ]
        })
        .map(f64::to_bits)
        .collect()
}

fn inc_bits(incs: &[ImuIncrement]) -> Vec<u64> {
    incs.iter()
        .flat_map(|i| {
            [
                i.t,
                i.dt,
                i.dv.x(),
                i.dv.y(),
                i.dv.z(),
                i.dtheta.x(),
                i.dtheta.y(),
                i.dtheta.z(),
            ]
        })
        .map(f64::to_bits)
        .collect()
}

fn vec_bits(v: &[Vec3<Body>]) -> Vec<u64> {
    v.iter()
        .flat_map(|x| x.to_array())
        .map(f64::to_bits)
        .collect()
}

#[test]
fn same_key_gives_same_bytes_for_rates_and_increments() {
    let m = model(&full_spec());
    let imu = moving_imu(2000);
    let a = m.corrupt_rates(&imu, RATE_HZ, key(3)).unwrap();
    let b = m.corrupt_rates(&imu, RATE_HZ, key(3)).unwrap();
    assert_eq!(bits(&a), bits(&b));
    let incs = moving_increments(2000);
    let a = m.corrupt_increments(&incs, RATE_HZ, key(3)).unwrap();
    let b = m.corrupt_increments(&incs, RATE_HZ, key(3)).unwrap();
    assert_eq!(inc_bits(&a), inc_bits(&b));
}

#[test]
fn different_runs_and_sensors_give_different_errors() {
    let m = model(&full_spec());
    let imu = moving_imu(100);
    let a = bits(&m.corrupt_rates(&imu, RATE_HZ, key(3)).unwrap());
    let b = bits(&m.corrupt_rates(&imu, RATE_HZ, key(4)).unwrap());
    let other_sensor = StreamKey {
        sensor: 2,
        ..key(3)
    };
    let c = bits(&m.corrupt_rates(&imu, RATE_HZ, other_sensor).unwrap());
    assert_ne!(a, b);
    assert_ne!(a, c);
}

#[test]
fn corrupt_never_changes_its_input() {
    let m = model(&full_spec());
    let imu = moving_imu(500);
    let copy = imu.clone();
    let _ = m.corrupt_rates(&imu, RATE_HZ, key(1)).unwrap();
    assert_eq!(bits(&imu), bits(&copy));
    let incs = moving_increments(500);
    let copy = incs.clone();
    let _ = m.corrupt_increments(&incs, RATE_HZ, key(1)).unwrap();
    assert_eq!(inc_bits(&incs), inc_bits(&copy));
}

#[test]
fn ideal_model_returns_the_input_bit_for_bit() {
    let imu = moving_imu(300);
    let out = ImuErrorModel::ideal()
        .corrupt_rates(&imu, RATE_HZ, key(1))
        .unwrap();
    assert_eq!(bits(&out), bits(&imu));
    let default_spec = model(&ImuErrorSpec::default());
    assert!(default_spec.is_ideal());
}

#[test]
fn switching_one_term_off_leaves_every_other_contribution_bit_identical() {
    let full = model(&full_spec());
    let times: Vec<f64> = moving_imu(3000).iter().map(|s| s.t).collect();
    let all = full.realise_rates(&times, RATE_HZ, key(7)).unwrap();
    for term in ErrorTerm::ALL {
        for triad in [Triad::Accel, Triad::Gyro] {
            let reduced = model(&full_spec().without(triad, term));
            let r = reduced.realise_rates(&times, RATE_HZ, key(7)).unwrap();
            let same = |a: &[Vec3<Body>], b: &[Vec3<Body>], on: bool| {
                // A term that was switched off is all zeros; every other term is unchanged.
                if on {
                    assert_eq!(vec_bits(a), vec_bits(b), "{term:?} off on {triad:?}");
                } else {
                    assert!(b.iter().all(|v| v.norm() == 0.0));
                }
            };
            let acc_on = |t: ErrorTerm| !(triad == Triad::Accel && term == t);
            let gyr_on = |t: ErrorTerm| !(triad == Triad::Gyro && term == t);
            same(
                &all.accel.white,
                &r.accel.white,
                acc_on(ErrorTerm::WhiteNoise),
            );
            same(
                &all.accel.bias_instability,
                &r.accel.bias_instability,
                acc_on(ErrorTerm::BiasInstability),
            );
            same(
                &all.accel.random_walk,
                &r.accel.random_walk,
                acc_on(ErrorTerm::RandomWalk),
            );
            same(
                &all.gyro.white,
                &r.gyro.white,
                gyr_on(ErrorTerm::WhiteNoise),
            );
            same(
                &all.gyro.bias_instability,
                &r.gyro.bias_instability,
                gyr_on(ErrorTerm::BiasInstability),
            );
            same(
                &all.gyro.random_walk,
                &r.gyro.random_walk,
                gyr_on(ErrorTerm::RandomWalk),
            );
            let (c, rc) = (all.constants, r.constants);
            if acc_on(ErrorTerm::TurnOnBias) {
                assert_eq!(c.accel_bias.to_array(), rc.accel_bias.to_array());
            }
            if gyr_on(ErrorTerm::TurnOnBias) {
                assert_eq!(c.gyro_bias.to_array(), rc.gyro_bias.to_array());
            }
            // Matrices of the other triad are unchanged (shared streams draw fixed counts).
            if triad == Triad::Accel {
                assert_eq!(c.gyro_matrix, rc.gyro_matrix, "{term:?}");
                assert_eq!(c.g_sensitivity, rc.g_sensitivity, "{term:?}");
            } else {
                assert_eq!(c.accel_matrix, rc.accel_matrix, "{term:?}");
            }
        }
    }
}

#[test]
fn switching_a_process_off_leaves_the_other_increment_contributions_bit_identical() {
    let dts = vec![0.01; 2000];
    let all = model(&full_spec())
        .realise_increments(&dts, key(8))
        .unwrap();
    let no_gm = model(&full_spec().without(Triad::Both, ErrorTerm::BiasInstability))
        .realise_increments(&dts, key(8))
        .unwrap();
    assert_eq!(vec_bits(&all.accel.white), vec_bits(&no_gm.accel.white));
    assert_eq!(
        vec_bits(&all.gyro.random_walk),
        vec_bits(&no_gm.gyro.random_walk)
    );
    assert!(no_gm.gyro.bias_instability.iter().all(|v| v.norm() == 0.0));
    assert!(all.gyro.bias_instability.iter().any(|v| v.norm() > 0.0));
}

#[test]
fn corrupt_rates_adds_exactly_the_realised_contribution_of_a_single_term() {
    // With only the white noise on, the output is ideal + the white-noise series that the
    // full model realises for the same key (bit for bit): corrupt_* and realise_* share the
    // streams, and the other terms do not disturb them.
    let imu = moving_imu(1000);
    let times: Vec<f64> = imu.iter().map(|s| s.t).collect();
    let all = model(&full_spec())
        .realise_rates(&times, RATE_HZ, key(9))
        .unwrap();
    for (terms, pick) in [
        (ErrorTerm::WhiteNoise, 0usize),
        (ErrorTerm::BiasInstability, 1),
        (ErrorTerm::RandomWalk, 2),
    ] {
        let only = model(&full_spec().only(Triad::Both, &[terms]));
        let out = only.corrupt_rates(&imu, RATE_HZ, key(9)).unwrap();
        let series = |s: &sim::imu_errors::StochasticSeries| match pick {
            0 => s.white.clone(),
            1 => s.bias_instability.clone(),
            _ => s.random_walk.clone(),
        };
        let (ea, eg) = (series(&all.accel), series(&all.gyro));
        for (k, s) in out.iter().enumerate() {
            assert_eq!(
                (imu[k].f_b + ea[k]).to_array(),
                s.f_b.to_array(),
                "{terms:?} k={k}"
            );
            assert_eq!(
                (imu[k].w_b + eg[k]).to_array(),
                s.w_b.to_array(),
                "{terms:?} k={k}"
            );
        }
    }
}

#[test]
fn increments_use_the_same_run_constants_as_rates() {
    let spec = full_spec().only(Triad::Both, &[ErrorTerm::TurnOnBias]);
    let m = model(&spec);
    let c = m.run_constants(key(5));
    let incs = moving_increments(50);
    let out = m.corrupt_increments(&incs, RATE_HZ, key(5)).unwrap();
    for (i, o) in incs.iter().zip(&out) {
        assert!((o.dv - i.dv - c.accel_bias * i.dt).norm() < 1e-15);
        assert!((o.dtheta - i.dtheta - c.gyro_bias * i.dt).norm() < 1e-15);
    }
}

#[test]
fn matrices_and_g_sensitivity_act_as_drawn() {
    let spec = full_spec().only(
        Triad::Both,
        &[
            ErrorTerm::ScaleFactor,
            ErrorTerm::Misalignment,
            ErrorTerm::GSensitivity,
        ],
    );
    let m = model(&spec);
    let c = m.run_constants(key(2));
    // Drawn matrices are close to the identity at the spec's magnitudes and not equal to it.
    assert!((c.accel_matrix - nalgebra::Matrix3::identity()).norm() > 0.0);
    assert!((c.accel_matrix - nalgebra::Matrix3::identity()).amax() < 6.0 * 1.0e-3);
    let imu = moving_imu(200);
    let out = m.corrupt_rates(&imu, RATE_HZ, key(2)).unwrap();
    for (i, o) in imu.iter().zip(&out) {
        let f = c.accel_matrix * i.f_b.vector();
        let w = c.gyro_matrix * i.w_b.vector() + c.g_sensitivity * i.f_b.vector();
        assert!((o.f_b.vector() - f).norm() < 1e-14);
        assert!((o.w_b.vector() - w).norm() < 1e-16);
    }
}

#[test]
fn fixed_turn_on_bias_override_is_added_to_every_sample() {
    let b_a = Vec3::new(1.0, -2.0, 0.5) * MILLI_G;
    let b_g = Vec3::new(10.0, 0.0, -5.0) * DEG_PER_H;
    let m =
        model(&full_spec().only(Triad::Both, &[ErrorTerm::TurnOnBias])).with_turn_on_bias(b_a, b_g);
    let imu = moving_imu(100);
    let out = m.corrupt_rates(&imu, RATE_HZ, key(1)).unwrap();
    for (i, o) in imu.iter().zip(&out) {
        assert_eq!((i.f_b + b_a).to_array(), o.f_b.to_array());
        assert_eq!((i.w_b + b_g).to_array(), o.w_b.to_array());
    }
}

#[test]
fn saturation_clips_at_the_range() {
    let mut spec = ImuErrorSpec::default();
    spec.gyro.range_deg_per_s = Some(10.0);
    let m = model(&spec);
    let fast = vec![ImuSample {
        t: 0.0,
        f_b: Vec3::zeros(),
        w_b: Vec3::new(1.0, -1.0, 0.1),
    }];
    let out = m.corrupt_rates(&fast, RATE_HZ, key(1)).unwrap();
    let r = 10f64.to_radians();
    assert_eq!(out[0].w_b.to_array(), [r, -r, 0.1]);
}

#[test]
fn rate_quantization_rounds_to_the_lsb() {
    let mut spec = ImuErrorSpec::default();
    spec.accel.quantization_mg = 1.0;
    let m = model(&spec);
    let out = m.corrupt_rates(&moving_imu(200), RATE_HZ, key(1)).unwrap();
    for s in &out {
        for v in s.f_b.to_array() {
            let q = v / MILLI_G;
            assert!((q - q.round()).abs() < 1e-9, "{q}");
        }
    }
}

#[test]
fn increment_quantization_carries_the_residual() {
    // Without the carry the summed error would grow like sqrt(n) LSB (or n/2 LSB for a
    // constant sub-LSB input); with it the sum stays within half an LSB of the input sum.
    let mut spec = ImuErrorSpec::default();
    spec.gyro.angle_quantization_urad = 100.0;
    let lsb = 100.0e-6;
    let m = model(&spec);
    let incs = moving_increments(5000);
    let out = m.corrupt_increments(&incs, RATE_HZ, key(1)).unwrap();
    let (mut sum_in, mut sum_out) = (Vec3::<Body>::zeros(), Vec3::<Body>::zeros());
    for (i, o) in incs.iter().zip(&out) {
        sum_in += i.dtheta;
        sum_out += o.dtheta;
        for (a, b) in (sum_out - sum_in).to_array().iter().zip([0.0; 3]) {
            assert!((a - b).abs() <= 0.5 * lsb * (1.0 + 1e-9), "{a}");
        }
        for v in o.dtheta.to_array() {
            assert!(((v / lsb) - (v / lsb).round()).abs() < 1e-6);
        }
    }
}

fn invalid_field(e: &Error) -> (String, String) {
    match e {
        Error::InvalidParameter(p) => (p.field.clone(), p.allowed.clone()),
        other => panic!("expected InvalidParameter, got {other}"),
    }
}

#[test]
fn invalid_spec_fields_are_named_with_their_allowed_range() {
    let mut s = ImuErrorSpec::default();
    s.accel.noise_density_ug_per_sqrt_hz = -1.0;
    let (f, a) = invalid_field(&ImuErrorModel::from_spec(&s, "imus[2].errors").unwrap_err());
    assert_eq!(f, "imus[2].errors.accel.noise_density_ug_per_sqrt_hz");
    assert!(a.contains(">= 0"), "{a}");

    let mut s = ImuErrorSpec::default();
    s.gyro.bias_instability_deg_per_h = f64::NAN;
    let (f, _) = invalid_field(&ImuErrorModel::from_spec(&s, "imu").unwrap_err());
    assert_eq!(f, "imu.gyro.bias_instability_deg_per_h");

    let mut s = ImuErrorSpec::default();
    s.gyro.bias_instability_deg_per_h = 10.0;
    s.gyro.bias_correlation_time_s = 0.0;
    let (f, a) = invalid_field(&ImuErrorModel::from_spec(&s, "imu").unwrap_err());
    assert_eq!(f, "imu.gyro.bias_correlation_time_s");
    assert!(
        a.contains("> 0") && a.contains("bias_instability_deg_per_h"),
        "{a}"
    );

    let mut s = ImuErrorSpec::default();
    s.accel.turn_on_bias_fixed_mg = Some([0.0, f64::INFINITY, 0.0]);
    let (f, _) = invalid_field(&ImuErrorModel::from_spec(&s, "").unwrap_err());
    assert_eq!(f, "accel.turn_on_bias_fixed_mg[1]");

    let mut s = ImuErrorSpec::default();
    s.gyro.range_deg_per_s = Some(0.0);
    let (f, _) = invalid_field(&ImuErrorModel::from_spec(&s, "").unwrap_err());
    assert_eq!(f, "gyro.range_deg_per_s");

    let mut s = ImuErrorSpec::default();
    s.gyro.misalignment_mrad = 500.0;
    let (f, a) = invalid_field(&ImuErrorModel::from_spec(&s, "").unwrap_err());
    assert_eq!(f, "gyro.misalignment_mrad");
    assert!(a.contains("100"), "{a}");

    let (f, _) = invalid_field(&full_spec().with_error_scale(f64::NAN).unwrap_err());
    assert_eq!(f, "error_scale");
}

#[test]
fn unknown_toml_field_is_rejected_with_its_name() {
    let text = "[gyro]\nbias_instabilty_deg_per_h = 10.0\n";
    let e = toml::from_str::<ImuErrorSpec>(text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bias_instabilty_deg_per_h"), "{e}");
}

#[test]
fn invalid_samples_are_rejected_with_their_index() {
    let m = model(&full_spec());
    let mut imu = moving_imu(10);
    imu[4].t = imu[3].t;
    let (f, _) = invalid_field(&m.corrupt_rates(&imu, RATE_HZ, key(1)).unwrap_err());
    assert_eq!(f, "imu[4].t");
    let mut imu = moving_imu(10);
    imu[2].w_b = Vec3::new(f64::NAN, 0.0, 0.0);
    let (f, _) = invalid_field(&m.corrupt_rates(&imu, RATE_HZ, key(1)).unwrap_err());
    assert_eq!(f, "imu[2].w_b");
    let (f, _) = invalid_field(&m.corrupt_rates(&moving_imu(3), 0.0, key(1)).unwrap_err());
    assert_eq!(f, "rate_hz");
    let mut incs = moving_increments(5);
    incs[1].dt = -0.01;
    let (f, _) = invalid_field(&m.corrupt_increments(&incs, RATE_HZ, key(1)).unwrap_err());
    assert_eq!(f, "imu[1].dt");
}

#[test]
fn scaled_spec_multiplies_every_magnitude_and_keeps_design_parameters() {
    let s = full_spec();
    let d = s.with_error_scale(2.0).unwrap();
    assert_eq!(
        d.gyro.noise_density_deg_per_s_per_sqrt_hz,
        2.0 * s.gyro.noise_density_deg_per_s_per_sqrt_hz
    );
    assert_eq!(
        d.accel.bias_instability_mg,
        2.0 * s.accel.bias_instability_mg
    );
    assert_eq!(d.accel.turn_on_bias_fixed_mg, Some([1.0, -1.0, 2.0]));
    assert_eq!(
        d.gyro.g_sensitivity_deg_per_h_per_g,
        2.0 * s.gyro.g_sensitivity_deg_per_h_per_g
    );
    assert_eq!(
        d.gyro.bias_correlation_time_s,
        s.gyro.bias_correlation_time_s
    );
    assert_eq!(d.gyro.range_deg_per_s, s.gyro.range_deg_per_s);
    assert_eq!(d.accel.quantization_mg, s.accel.quantization_mg);
    assert!(
        model(&s.with_error_scale(0.0).unwrap())
            .accel()
            .noise_density()
            == 0.0
    );
}

#[test]
fn built_in_presets_load_and_every_set_value_has_a_source() {
    for name in presets::names() {
        let p = presets::load(name).unwrap();
        assert_eq!(p.name, name);
        p.model().unwrap();
        // Every non-default errors field and rate_hz has a sources entry.
        let table = toml::Table::try_from(&p.errors).unwrap();
        let mut set = vec!["rate_hz".to_string()];
        for (triad, v) in &table {
            for (field, value) in v.as_table().unwrap() {
                let zero = value.as_float() == Some(0.0);
                if !zero {
                    set.push(format!("errors.{triad}.{field}"));
                }
            }
        }
        for field in set {
            assert!(
                p.sources.iter().any(|s| s.field == field),
                "{name}: {field} has no source"
            );
        }
    }
}

#[test]
fn xsens_dot_preset_carries_the_corrected_accelerometer_unit() {
    let p = presets::load("xsens-dot").unwrap();
    assert_eq!(p.errors.accel.noise_density_ug_per_sqrt_hz, 120.0);
    assert_eq!(p.rate_hz, 120.0);
    let src = p
        .sources
        .iter()
        .find(|s| s.field == "errors.accel.noise_density_ug_per_sqrt_hz")
        .unwrap();
    assert!(src.printed.contains("mg"));
    assert!(src.note.contains("unit error"));
}

#[test]
fn navigation_grade_with_mems_gyro_is_rejected_as_implausible() {
    let text = presets_text("navigation-fog").replace(
        "bias_instability_deg_per_h = 0.01",
        "bias_instability_deg_per_h = 10.0",
    );
    match presets::parse(&text, "test").unwrap_err() {
        Error::Implausible {
            preset,
            field,
            value,
            allowed,
            grade,
        } => {
            assert_eq!(preset, "navigation-fog");
            assert_eq!(field, "errors.gyro.bias_instability_deg_per_h");
            assert_eq!(value, "10");
            assert!(grade.contains("navigation"));
            assert!(allowed.contains("0.1"), "{allowed}");
        }
        other => panic!("expected Implausible, got {other}"),
    }
}

fn presets_text(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/presets/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn user_preset_file_loads_and_its_errors_name_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("my-imu.toml");
    std::fs::write(
        &good,
        presets_text("xsens-dot").replace("name = \"xsens-dot\"", "name = \"my-imu\""),
    )
    .unwrap();
    let p = presets::load(good.to_str().unwrap()).unwrap();
    assert_eq!(p.name, "my-imu");

    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        presets_text("xsens-dot").replace(
            "bias_correlation_time_s = 100.0",
            "bias_correlation_time_s = -1.0",
        ),
    )
    .unwrap();
    let e = presets::load(bad.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml") && e.contains("errors.accel.bias_correlation_time_s"),
        "{e}"
    );

    let unknown = dir.path().join("unknown.toml");
    std::fs::write(
        &unknown,
        presets_text("xsens-dot").replace("range_g = 16.0", "range_gg = 16.0"),
    )
    .unwrap();
    let e = presets::load(unknown.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown.toml") && e.contains("range_gg"), "{e}");

    let e = presets::load("no-such-imu").unwrap_err().to_string();
    assert!(e.contains("xsens-dot") && e.contains("no-such-imu"), "{e}");
}
