//! The windowed network (`pidr-window-ekf`) on 2 x 300 s of 120 Hz IMU data (circles, MEMS
//! errors, GT at 5 Hz; default configuration):
//!
//! - `window/step`: exactly one training step, the same work as the JAX peer
//!   `benchmarks/peers/jax_window_step.py`: MLP 184 -> 128 -> ReLU -> 128 -> ReLU -> 6 (f32), a
//!   batch of 256 labelled windows (X 256 x 184, Gaussian NLL of the 3 normalised GT velocity
//!   components with the log-variance clamped to [-12, 8]) and 256 physics pairs (512 more rows
//!   of 184 through the same MLP; r = C_b v_b - C_a v_a - Delta v, sigma_p = 0.05 m/s), total =
//!   3 L_d + 2 L_p, gradient of all 40 966 parameters, global-norm clip 1.0, AdamW (lr 1e-3,
//!   weight decay 1e-5); after 20 warm-up steps, the batches cycling through the epochs (an
//!   epoch's shorter last batch is run but not timed); it also prints the median and minimum
//!   of 200 single steps, the peer's statistics;
//! - `window/features_2x300s`: building the training examples alone (the features of the
//!   labelled windows and of both windows of every physics pair, the pairs' attitudes);
//! - `window/train_1_epoch_2x300s`, `window/train_3_epochs_2x300s`: whole trainings (examples,
//!   normalisation, epochs, calibration);
//! - `window/inference_300s`: network inference over 300 s at the default update interval;
//! - `window/filter_300s`: the whole filter run over those 300 s (inference, 36 000 EKF
//!   predictions, the velocity updates).
//!
//! `cargo bench -p pidr --bench window`; real-time factor = 300 s / the measured time. Run
//! with `RAYON_NUM_THREADS=1 taskset -c 0` for the one-core figure.

use criterion::{criterion_group, criterion_main, Criterion};
use mimalloc::MiMalloc;
use nav::Navigator;
use pidr::window::{examples, train_window, WindowConfig, WindowEkf, WindowTrainer};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

#[global_allocator]
static GLOBAL: MiMalloc = MiMalloc;

#[path = "../tests/common/mod.rs"]
mod common;

const DURATION_S: f64 = 300.0;
const RATE_HZ: f64 = 120.0;

fn data() -> Vec<pidr::TrajectoryData> {
    let m = common::Motion::circle();
    vec![
        common::trajectory(
            "a",
            &m,
            DURATION_S,
            RATE_HZ,
            24,
            &common::ImuErrors::mems(1, 1.0),
        ),
        common::trajectory(
            "b",
            &m,
            DURATION_S,
            RATE_HZ,
            24,
            &common::ImuErrors::mems(2, -1.0),
        ),
    ]
}

fn window(c: &mut Criterion) {
    let data = data();
    // a training of 1 and of 3 epochs at the default configuration: the difference over the
    // steps of two epochs is the cost of one step (batch 256 labelled windows + 256 pairs);
    // the 1-epoch time minus one epoch of steps is the cost of building the examples
    let one_epoch = WindowConfig::default().with_epochs(1).expect("valid");
    let three_epochs = WindowConfig::default().with_epochs(3).expect("valid");
    let mut g = c.benchmark_group("window");
    g.sample_size(40).measurement_time(Duration::from_secs(5));
    // one full step: an epoch's last batch is shorter (80 windows here) and is run but not
    // timed, so every timed step has the JAX peer's shapes
    let mut trainer = WindowTrainer::new(&WindowConfig::default(), &data).expect("valid data");
    for _ in 0..20 {
        trainer.step().expect("finite warm-up");
    }
    let bs = WindowConfig::default().batch_size();
    let mut full_step = move || loop {
        let t0 = std::time::Instant::now();
        let s = black_box(trainer.step().expect("finite step"));
        let dt = t0.elapsed();
        if s.rows == bs && s.pairs == bs {
            return dt;
        }
    };
    g.bench_function("step", |b| {
        b.iter_custom(|iters| (0..iters).map(|_| full_step()).sum())
    });
    // the JAX peer's statistic too: median and minimum of 200 single full steps
    let mut times: Vec<f64> = (0..200).map(|_| full_step().as_secs_f64() * 1e3).collect();
    times.sort_by(f64::total_cmp);
    eprintln!(
        "window/step, 200 single steps: median {:.3} ms, min {:.3} ms",
        times[100], times[0]
    );
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    let ex = examples::build(&one_epoch, &data).expect("builds");
    eprintln!(
        "examples: {} labelled windows, {} pairs ({} windows)",
        ex.labelled.len(),
        ex.pairs.len(),
        ex.labelled.len() + 2 * ex.pairs.len()
    );
    g.bench_function("features_2x300s", |b| {
        b.iter(|| black_box(examples::build(&one_epoch, &data).expect("builds")))
    });
    g.bench_function("train_1_epoch_2x300s", |b| {
        b.iter(|| black_box(train_window(&one_epoch, &data, |_| {}).expect("trains")))
    });
    g.bench_function("train_3_epochs_2x300s", |b| {
        b.iter(|| black_box(train_window(&three_epochs, &data, |_| {}).expect("trains")))
    });
    let (model, report) = train_window(&one_epoch, &data, |_| {}).expect("trains");
    eprintln!("one epoch = {} steps", report.steps);
    let model = Arc::new(model);
    let filter = baselines::ekf::FilterParams::default()
        .with_mechanization(baselines::ins::MechanizationKind::Flat);
    let nhc = baselines::ekf::NonHolonomic {
        lateral_sigma: 0.05,
        vertical_sigma: 0.05,
    };
    let mut ekf = WindowEkf::new(model.clone(), filter, nhc);
    let imu = &data[0].imu;
    let ends = ekf.update_epochs(imu);
    g.bench_function("inference_300s", |b| {
        b.iter(|| black_box(model.predict_at(imu, &ends).expect("infers")))
    });
    let initial = common::Motion::circle().pose(0.0);
    g.bench_function("filter_300s", |b| {
        b.iter(|| black_box(ekf.navigate(imu, &initial).expect("navigates")))
    });
    g.finish();
}

criterion_group!(benches, window);
criterion_main!(benches);
