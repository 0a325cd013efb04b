//! Simulator throughput: IMU samples per second for truth + ideal IMU, and for the full run
//! (truth + ideal IMU + error model + ground truth), on the built-in scenarios.
//!
//! `RAYON_NUM_THREADS=1 cargo run --release -p sim --example throughput` measures one core.
//! A sample is one IMU epoch of one IMU (a rate sample and an increment).

use std::time::Instant;

// the allocator of the benchmark binary (docs/physics.md section 7: about 20 % faster than glibc
// malloc on large buffers, which glibc maps and clears on every run)
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = 5;
    println!(
        "{:>14} {:>6} {:>5} {:>8} {:>14} {:>14}",
        "scenario", "earth", "imus", "epochs", "ideal [MS/s]", "full run [MS/s]"
    );
    for name in [
        "rosbot-circle",
        "rosbot-rect",
        "snake",
        "auv-t01",
        "auv-t11",
        "static",
    ] {
        let s = sim::datasets::scenario(name)?;
        let samples = (s.intervals() + 1) as f64 * s.imus().len() as f64;
        let mut best_ideal = f64::INFINITY;
        let mut best_full = f64::INFINITY;
        for _ in 0..repeats {
            let t0 = Instant::now();
            let ideal = sim::simulate::simulate_ideal(&s, 0)?;
            best_ideal = best_ideal.min(t0.elapsed().as_secs_f64());
            std::hint::black_box(&ideal);
            let t0 = Instant::now();
            let out = sim::simulate(&s, 0)?;
            best_full = best_full.min(t0.elapsed().as_secs_f64());
            std::hint::black_box(&out);
        }
        println!(
            "{:>14} {:>6} {:>5} {:>8} {:>14.2} {:>14.2}",
            name,
            if s.earth_model().is_full() {
                "full"
            } else {
                "flat"
            },
            s.imus().len(),
            s.intervals() + 1,
            samples / best_ideal / 1e6,
            samples / best_full / 1e6
        );
    }
    Ok(())
}
