//! Determinism: the same scenario and seed give the same bytes, on one thread or two; another
//! seed or run gives other noise and the same truth.

use std::path::Path;

fn scenario() -> sim::Scenario {
    let mut s = sim::datasets::scenario("rosbot-rect").expect("built-in");
    // keep the test short: 30 s of the session, GT at 5 Hz
    let mut spec = s.resolved_spec().clone();
    spec.duration_s = Some(30.0);
    s = sim::Scenario::from_spec(&spec, "<determinism>").expect("valid");
    s
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("lists")
        .map(|e| {
            let e = e.expect("entry");
            (
                e.file_name().to_string_lossy().to_string(),
                std::fs::read(e.path()).expect("reads"),
            )
        })
        .collect();
    v.sort();
    v
}

fn run_files(
    s: &sim::Scenario,
    run: u64,
    threads: usize,
    root: &Path,
    name: &str,
) -> Vec<(String, Vec<u8>)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let out = pool.install(|| sim::simulate(s, run)).expect("simulates");
    let dir = root.join(name);
    sim::io::write_run(&dir, &out, s, true).expect("writes");
    files(&dir)
}

#[test]
fn same_seed_gives_identical_bytes_on_one_and_two_threads() {
    let s = scenario();
    let root = tempfile::tempdir().expect("tempdir");
    let a = run_files(&s, 0, 1, root.path(), "a");
    let b = run_files(&s, 0, 1, root.path(), "b");
    let c = run_files(&s, 0, 2, root.path(), "c");
    // truth, gt, four files per IMU, scenario.toml, manifest.json
    assert_eq!(
        a.len(),
        16,
        "{:?}",
        a.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert_eq!(a, b, "two runs on one thread differ");
    assert_eq!(a, c, "one thread and two threads differ");
}

#[test]
fn another_run_changes_the_measurements_but_not_the_truth() {
    let s = scenario();
    let root = tempfile::tempdir().expect("tempdir");
    let a = run_files(&s, 0, 2, root.path(), "a");
    let b = run_files(&s, 1, 2, root.path(), "b");
    let get =
        |v: &[(String, Vec<u8>)], n: &str| v.iter().find(|f| f.0 == n).expect("file").1.clone();
    assert_eq!(get(&a, "truth.csv"), get(&b, "truth.csv"));
    assert_eq!(
        get(&a, "imu-dot-a-ideal.csv"),
        get(&b, "imu-dot-a-ideal.csv")
    );
    assert_ne!(get(&a, "imu-dot-a.csv"), get(&b, "imu-dot-a.csv"));
    assert_ne!(get(&a, "gt.csv"), get(&b, "gt.csv"));
}

#[test]
fn imus_of_one_run_get_independent_noise() {
    let s = scenario();
    let out = sim::simulate(&s, 0).expect("simulates");
    let noise = |i: usize| -> Vec<f64> {
        out.imus[i]
            .rates
            .iter()
            .zip(&out.imus[i].ideal_rates)
            .map(|(m, t)| m.w_b.x() - t.w_b.x())
            .collect()
    };
    let (a, b) = (noise(0), noise(1));
    let n = a.len() as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
    let (ma, mb) = (mean(&a), mean(&b));
    let cov: f64 = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - ma) * (y - mb))
        .sum::<f64>()
        / n;
    let var = |v: &[f64], m: f64| v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    let corr = cov / (var(&a, ma) * var(&b, mb)).sqrt();
    // 3601 samples of independent white noise: |corr| < 4 / sqrt(n) = 0.07 with overwhelming
    // probability (4 sigma); the in-run bias terms make the samples slightly correlated in time,
    // so the bound is doubled
    assert!(corr.abs() < 0.14, "correlation {corr}");
}

#[test]
fn rates_only_simulation_gives_the_rates_of_the_full_one() {
    // the experiments simulate rate samples only; they must be the very samples `simulate`
    // writes, for the flat robot (IMUs with lever arms) and a full-Earth AUV mission
    for name in ["rosbot-rect", "auv-t03"] {
        let mut spec = sim::datasets::scenario(name)
            .expect("built-in")
            .resolved_spec()
            .clone();
        spec.duration_s = Some(20.0);
        let s = sim::Scenario::from_spec(&spec, "<rates-only>").expect("valid");
        let both = sim::simulate(&s, 3).expect("simulates");
        let rates = sim::simulate_streams(&s, 3, sim::ImuStreams::Rates).expect("simulates");
        assert_eq!(both.truth, rates.truth, "{name}: truth");
        assert_eq!(both.gt, rates.gt, "{name}: ground truth");
        for (a, b) in both.imus.iter().zip(&rates.imus) {
            assert_eq!(
                a.ideal_rates, b.ideal_rates,
                "{name}/{}: ideal rates",
                a.name
            );
            assert_eq!(a.rates, b.rates, "{name}/{}: measured rates", a.name);
            assert!(!a.increments.is_empty(), "{name}: full run has increments");
            assert!(b.increments.is_empty() && b.ideal_increments.is_empty());
        }
    }
}
