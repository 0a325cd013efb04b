//! MoRPI on the real recordings it was designed on: the four MoRPINet training runs (an RC car
//! in snake motion, Movella DOT at 120 Hz, RTK at 10 Hz; `../shared/realdata/morpinet/train`,
//! described in its README). Development data, never part of the product: a clone without
//! `../shared` skips these tests and says so.
//!
//! The guard against strides made of noise takes the sensor's white noise, the Xsens DOT's
//! datasheet densities (the `xsens-dot` preset: 120 ug/sqrt(Hz), 0.007 deg/s/sqrt(Hz)); the
//! moving signal's own spread on these runs (motion and vibration, 1.3-1.9 m/s^2 per sample in
//! f_y) put the old guard above every stride peak. Leave one run out: the gain is fitted on three
//! runs and scored on the fourth, the dense solution at every RTK epoch against the RTK and the
//! segment ends at their own epochs.

use baselines::metrics::{
    evaluate_at_estimate_epochs, evaluate_at_truth_epochs, path_length_denoised, ErrorPlane,
};
use baselines::morpi::{segments, Morpi, MorpiCalibration, MorpiParams, MorpiVariant, TrainingRun};
use nav::{ImuSample, PoseSample};
use std::path::{Path, PathBuf};

const RUNS: [&str; 4] = ["a", "j", "k", "n"];

struct Run {
    name: &'static str,
    imu: Vec<ImuSample>,
    gt: Vec<PoseSample>,
    length: f64,
}

/// The MoRPINet training runs, or `None` (with the reason printed) without `../shared`.
fn runs() -> Option<Vec<Run>> {
    let dir: PathBuf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/realdata/morpinet/train");
    if !dir.is_dir() {
        println!(
            "skipped: {} is absent (the real recordings live beside the repository, in \
             ../shared/realdata, only on the development machine)",
            dir.display()
        );
        return None;
    }
    Some(
        RUNS.iter()
            .map(|&name| {
                let imu = sim::io::read_imu(&dir.join(format!("{name}.imu.csv"))).unwrap();
                let gt = sim::io::read_poses(&dir.join(format!("{name}.gt.csv"))).unwrap();
                // RTK at 10 Hz with about 10 cm noise: the polyline decimated past it
                let length = path_length_denoised(&gt, ErrorPlane::Horizontal);
                Run {
                    name,
                    imu,
                    gt,
                    length,
                }
            })
            .collect(),
    )
}

/// The Xsens DOT datasheet density of the axis `variant` segments.
fn dot_density(variant: MorpiVariant) -> f64 {
    let model = sim::presets::load("xsens-dot").unwrap().model().unwrap();
    match variant {
        MorpiVariant::Accel => model.accel().noise_density(),
        MorpiVariant::Gyro => model.gyro().noise_density(),
    }
}

#[test]
fn realdata_morpi_finds_strides_on_every_snake_run_with_the_sensor_noise() {
    let Some(runs) = runs() else { return };
    for variant in [MorpiVariant::Accel, MorpiVariant::Gyro] {
        let params = MorpiParams::defaults(variant);
        for r in &runs {
            let n = segments(&params, &r.imu, Some(dot_density(variant)))
                .unwrap_or_else(|e| panic!("{} on run {}: {e}", variant.name(), r.name))
                .len();
            let unknown = segments(&params, &r.imu, None).map(|s| s.len());
            println!(
                "{} run {}: {n} segments over {:.1} m with the DOT's noise; noise unknown \
                 (quietest 2 s): {}",
                variant.name(),
                r.name,
                r.length,
                match unknown {
                    Ok(k) => format!("{k} segments"),
                    Err(e) => format!("refused ({e})"),
                }
            );
            // a stride is one swing of the snake: a segment is at least the 0.8 s spacing,
            // at most a period of a few seconds; the runs last 46-118 s
            assert!(n >= 10, "{} run {}: {n} segments", variant.name(), r.name);
        }
    }
}

#[test]
fn realdata_morpi_leave_one_run_out() {
    let Some(runs) = runs() else { return };
    for variant in [MorpiVariant::Accel, MorpiVariant::Gyro] {
        let params = MorpiParams::defaults(variant);
        let density = Some(dot_density(variant));
        let mut prmse = Vec::new();
        for (h, test) in runs.iter().enumerate() {
            let training: Vec<TrainingRun> = runs
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != h)
                .map(|(_, r)| TrainingRun {
                    imu: &r.imu,
                    path_length_m: r.length,
                    noise_density: density,
                })
                .collect();
            let cal = MorpiCalibration::fit_with_lengths(&params, &training).unwrap();
            let mut m = Morpi::new(params, cal.gain)
                .unwrap()
                .with_sensor_density(density);
            let sol = m.run(&test.imu, &test.gt[0]).unwrap();
            let dense = evaluate_at_truth_epochs(
                &sol.dense,
                &test.gt,
                ErrorPlane::Horizontal,
                Some(test.length),
            )
            .unwrap();
            let ends = evaluate_at_estimate_epochs(
                &sol.segment_ends,
                &test.gt,
                ErrorPlane::Horizontal,
                Some(test.length),
            )
            .unwrap();
            let travelled: f64 = sol.segments.iter().map(|s| s.length).sum();
            println!(
                "{} held-out {} (fit on the other three: gain {:.4}, per run {:.4?}): D {:.1} m, \
                 distance {:.1} m ({:+.1} %), {} segments; at the RTK epochs PRMSE {:.2} m, \
                 MATE {:.2} m, FDE {:.2} m, drift {:.1} %, RTE(60 s) {:.2} m; at the segment \
                 ends PRMSE {:.2} m",
                variant.name(),
                test.name,
                cal.gain,
                cal.per_trajectory,
                test.length,
                travelled,
                (travelled / test.length - 1.0) * 100.0,
                sol.segments.len(),
                dense.prmse,
                dense.mate,
                dense.fde,
                dense.drift_pct,
                dense.rte.unwrap_or(f64::NAN),
                ends.prmse
            );
            assert!(dense.prmse.is_finite() && cal.gain > 0.0);
            prmse.push(dense.prmse);
        }
        println!(
            "{}: mean PRMSE over the four held-out runs {:.2} m",
            variant.name(),
            prmse.iter().sum::<f64>() / prmse.len() as f64
        );
    }
}
