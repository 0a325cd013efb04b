//! Simulator and mechanization throughput (issue targets: simulator >= 5 million samples/s/core
//! for truth + ideal IMU + errors; full mechanization >= 10 million steps/s/core). Run with
//! `cargo bench -p benchmarks --bench simulator`; pin to one core with `taskset -c 0` and
//! `RAYON_NUM_THREADS=1` for per-core numbers.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use nav::state::{FullState, LocalState, PlanarState};
use nav::strapdown::{
    integrate_increments, integrate_rates, FlatMechanization, FullMechanization, Mechanization,
    PlanarMechanization,
};
use nav::LocalFrame;
use nav::{CompensatedIncrement, ImuIncrement};
use std::hint::black_box;

// the allocator of the `pidr-bench` binary, so that output vectors cost what they cost there
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn simulator(c: &mut Criterion) {
    let scenario = sim::datasets::scenario("auv-t10").expect("built-in scenario");
    let n = (scenario.intervals() + 1) as u64 * scenario.imus().len() as u64;
    let mut g = c.benchmark_group("simulator");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n));
    g.bench_function("truth+ideal IMU (auv-t10, 400 s at 100 Hz)", |b| {
        b.iter(|| black_box(sim::simulate::simulate_ideal(&scenario, 0).expect("simulates")))
    });
    g.bench_function("truth+ideal IMU+errors+GT (auv-t10)", |b| {
        b.iter(|| black_box(sim::simulate(&scenario, 0).expect("simulates")))
    });
    g.bench_function("rates only: truth+ideal IMU+errors+GT (auv-t10)", |b| {
        b.iter(|| {
            black_box(
                sim::simulate_streams(&scenario, 0, sim::ImuStreams::Rates).expect("simulates"),
            )
        })
    });
    // the robot session: three IMUs share one truth on a flat Earth
    let robot = sim::datasets::scenario("rosbot-circle").expect("built-in scenario");
    g.throughput(Throughput::Elements(
        (robot.intervals() + 1) as u64 * robot.imus().len() as u64,
    ));
    g.bench_function("truth+ideal IMU+errors+GT (rosbot-circle, 3 IMUs)", |b| {
        b.iter(|| black_box(sim::simulate(&robot, 0).expect("simulates")))
    });
    g.bench_function(
        "rates only: truth+ideal IMU+errors+GT (rosbot-circle, 3 IMUs)",
        |b| {
            b.iter(|| {
                black_box(
                    sim::simulate_streams(&robot, 0, sim::ImuStreams::Rates).expect("simulates"),
                )
            })
        },
    );
    let ideal = sim::simulate::simulate_ideal(&scenario, 0).expect("simulates");
    let imu = &scenario.imus()[0];
    let rates = ideal.imus[0].rates.clone();
    g.throughput(Throughput::Elements(rates.len() as u64));
    g.bench_function("errors only (corrupt_rates)", |b| {
        let key = sim::rng::StreamKey::new(1, 0, 0, sim::rng::Term::AccelWhiteNoise);
        b.iter(|| {
            black_box(
                imu.model
                    .corrupt_rates(&rates, scenario.imu_rate_hz(), key)
                    .expect("ok"),
            )
        })
    });
    g.finish();
}

fn mechanization(c: &mut Criterion) {
    let scenario = sim::datasets::scenario("auv-t10").expect("built-in scenario");
    let out = sim::simulate(&scenario, 0).expect("simulates");
    let frame = LocalFrame::new(out.origin);
    let truth = out.truth_trajectory();
    let rates = &out.imus[0].ideal_rates;
    let incs = &out.imus[0].ideal_increments;
    let full0 = FullState::from_pose(&truth[0], &frame);
    let mut g = c.benchmark_group("mechanization");
    g.throughput(Throughput::Elements(incs.len() as u64));
    g.sample_size(20);
    g.bench_function("full, increments", |b| {
        b.iter_batched(
            || full0,
            |s| black_box(integrate_increments(&FullMechanization, s, incs)),
            BatchSize::SmallInput,
        )
    });
    // the step alone: the state advanced in place, nothing stored
    let compensated = compensate(incs);
    g.bench_function("full, step only", |b| {
        b.iter(|| {
            let mut s = full0;
            for c in &compensated {
                FullMechanization.step(&mut s, c);
            }
            black_box(s)
        })
    });
    g.bench_function("full, rates", |b| {
        b.iter_batched(
            || full0,
            |s| black_box(integrate_rates(&FullMechanization, s, rates)),
            BatchSize::SmallInput,
        )
    });
    let flat = FlatMechanization::at(out.origin.lat, out.origin.height);
    let local0 = LocalState::from_pose(&truth[0]);
    g.bench_function("flat, increments", |b| {
        b.iter_batched(
            || local0,
            |s| black_box(integrate_increments(&flat, s, incs)),
            BatchSize::SmallInput,
        )
    });
    g.bench_function("flat, step only", |b| {
        b.iter(|| {
            let mut s = local0;
            for c in &compensated {
                flat.step(&mut s, c);
            }
            black_box(s)
        })
    });
    let planar0 = PlanarState::from_pose(&truth[0]);
    g.bench_function("planar, rates", |b| {
        b.iter_batched(
            || planar0,
            |s| black_box(integrate_rates(&PlanarMechanization, s, rates)),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

/// The compensated increments of a stream (coning and sculling), as the integrators form them.
fn compensate(incs: &[ImuIncrement]) -> Vec<CompensatedIncrement> {
    let mut previous = None;
    incs.iter()
        .map(|inc| {
            let c = CompensatedIncrement::from_increments(previous, inc);
            previous = Some(inc);
            c
        })
        .collect()
}

criterion_group!(benches, simulator, mechanization);
criterion_main!(benches);
