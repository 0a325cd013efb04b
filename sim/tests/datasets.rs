//! The built-in datasets: every scenario builds, the trajectory lists and splits are
//! consistent, and durations, rates and path lengths match the paper's datasets.

use sim::datasets;
use sim::simulate::simulate_ideal;

fn path_length(s: &sim::Scenario, horizontal: bool, run: u64) -> f64 {
    let run = simulate_ideal(s, run).expect("simulates");
    run.kinematics
        .windows(2)
        .map(|w| {
            let d = w[1].p_n - w[0].p_n;
            if horizontal {
                d.x().hypot(d.y())
            } else {
                d.norm()
            }
        })
        .sum()
}

#[test]
fn every_built_in_scenario_is_valid_and_unknown_names_are_errors() {
    for name in datasets::names() {
        let s = datasets::scenario(&name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name(), name);
    }
    assert!(matches!(
        datasets::scenario("nope"),
        Err(sim::Error::UnknownName { .. })
    ));
    assert!(matches!(
        datasets::dataset("nope"),
        Err(sim::Error::UnknownName { .. })
    ));
}

#[test]
fn dataset_trajectories_and_splits_refer_to_existing_scenarios_and_imus() {
    for name in datasets::dataset_names() {
        let ds = datasets::dataset(name).expect("built-in");
        for t in &ds.trajectories {
            let s = datasets::scenario(&t.scenario).expect("scenario exists");
            assert!(
                s.imu_index(&t.imu).is_some(),
                "{}: no IMU {}",
                t.name,
                t.imu
            );
        }
        for split in &ds.splits {
            for n in split.train.iter().chain(&split.test) {
                assert!(
                    ds.trajectory(n).is_some(),
                    "split {} names unknown {n}",
                    split.name
                );
            }
            assert!(
                split.train.iter().all(|n| !split.test.contains(n)),
                "split {} overlaps",
                split.name
            );
        }
    }
}

#[test]
fn rosbot_sessions_match_the_paper_dataset() {
    let ds = datasets::dataset("rosbot").expect("built-in");
    let names: Vec<&str> = ds.trajectories.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["R1", "R2", "R3", "R4", "R5", "R6"]);
    assert_eq!(ds.splits[0].train, ["R1", "R4"]);
    for scenario in ["rosbot-circle", "rosbot-rect"] {
        let s = datasets::scenario(scenario).expect("built-in");
        assert_eq!(
            (s.duration_s(), s.imu_rate_hz(), s.ground_truth().rate_hz),
            (300.0, 120.0, 5.0)
        );
        assert_eq!(s.imus().len(), 3);
        assert!(!s.earth_model().is_full());
        // paper: about 38 m per trajectory (76 m for two, 154 m for four)
        let d = path_length(&s, true, 0);
        assert!((36.0..40.0).contains(&d), "{scenario}: {d} m");
    }
}

/// Distance flown through the water over the scenario (speed channel, speed variation
/// included, current excluded), trapezoid rule at the IMU rate \[m\].
fn through_water(s: &sim::Scenario, run: u64) -> f64 {
    let motion = s.motion_of_run(run);
    let h = 1.0 / s.imu_rate_hz();
    let mut hint = 0;
    let v: Vec<f64> = (0..=s.intervals())
        .map(|k| motion.state(k as f64 * h, &mut hint).speed)
        .collect();
    v.windows(2).map(|w| 0.5 * (w[0] + w[1]) * h).sum()
}

fn depth_range(s: &sim::Scenario, run: u64) -> (f64, f64) {
    let run = simulate_ideal(s, run).expect("simulates");
    let depths: Vec<f64> = run.kinematics.iter().map(|k| k.p_n.z()).collect();
    (
        depths.iter().fold(f64::MAX, |a, b| a.min(*b)),
        depths.iter().fold(f64::MIN, |a, b| a.max(*b)),
    )
}

/// 13 missions of 6.6 min at 100 Hz with 1 Hz GT on the full Earth model; the paper's
/// cumulative path lengths (training 2000 m in 7 missions, test 983 m in 3) within 5 % through
/// the water in every one of runs 0-3 (the per-run speed factor moves them by about 1-2 %);
/// over ground the current adds or removes up to about 7 % (printed, bound 10 %); every mission
/// changes depth within 4-45 m, and runs draw different currents.
#[test]
fn auv_missions_match_the_paper_dataset() {
    let ds = datasets::dataset("auv").expect("built-in");
    assert_eq!(ds.trajectories.len(), 13);
    assert_eq!(ds.platform, datasets::Platform::Auv);
    let primary = &ds.splits[0];
    assert_eq!(primary.test, ["T10", "T11", "T13"]);
    for run in 0..4 {
        let (mut train, mut test) = ((0.0, 0.0), (0.0, 0.0));
        for t in &ds.trajectories {
            let s = datasets::scenario(&t.scenario).expect("built-in");
            assert_eq!(
                (s.duration_s(), s.imu_rate_hz(), s.ground_truth().rate_hz),
                (396.0, 100.0, 1.0)
            );
            assert!(s.earth_model().is_full());
            let (w, g) = (through_water(&s, run), path_length(&s, false, run));
            let add = |acc: &mut (f64, f64)| {
                acc.0 += w;
                acc.1 += g;
            };
            if primary.train.contains(&t.name) {
                add(&mut train);
            }
            if primary.test.contains(&t.name) {
                add(&mut test);
            }
            if run == 0 {
                let (lo, hi) = depth_range(&s, run);
                assert!(lo > 4.0 && hi < 45.0, "{}: depth range {lo}..{hi}", t.name);
                assert!(hi - lo > 4.0, "{}: no depth change", t.name);
            }
        }
        eprintln!(
            "auv run {run}: training {:.0} m through the water, {:.0} m over ground; test {:.0} m, {:.0} m",
            train.0, train.1, test.0, test.1
        );
        for (what, (w, g), paper) in [("training", train, 2000.0), ("test", test, 983.0)] {
            assert!(
                (w / paper - 1.0).abs() < 0.05,
                "run {run} {what}: {w} m through the water"
            );
            assert!(
                (g / paper - 1.0).abs() < 0.10,
                "run {run} {what}: {g} m over ground"
            );
        }
    }
    let s = datasets::scenario("auv-t10").expect("built-in");
    let c = |run| {
        s.motion_of_run(run)
            .environment()
            .current
            .clone()
            .expect("current")
    };
    assert_ne!(c(0).mean_n, c(1).mean_n);
}

/// `auv-template`: the same 13 x 6.6 min, one launch point and one pattern for every
/// mission, heading offsets within 2 deg and rests of 2-6 s; every mission flies 270-330 m
/// through the water (0.76 m/s x 396 s = 301 m, less the rest, times the speed factor) and
/// ends within 40 m of every other mission's end.
#[test]
fn template_missions_fly_one_pattern_from_one_launch_point() {
    let ds = datasets::dataset("auv-template").expect("built-in");
    assert_eq!(ds.trajectories.len(), 13);
    assert_eq!(
        ds.splits,
        datasets::dataset("auv").expect("built-in").splits
    );
    let mut ends = Vec::new();
    for t in &ds.trajectories {
        let s = datasets::scenario(&t.scenario).expect("built-in");
        assert_eq!(
            (s.duration_s(), s.imu_rate_hz(), s.ground_truth().rate_hz),
            (396.0, 100.0, 1.0)
        );
        let sim::trajectory::TrajectorySpec::Mission(m) = &s.resolved_spec().trajectory else {
            panic!("{}: not a mission", t.name);
        };
        assert_eq!(m.start_position_m, [0.0, 0.0, 5.0]);
        assert!(m.start_heading_deg.abs() <= 2.0);
        assert!((2.0..=6.0).contains(&m.start_still_s));
        let w = through_water(&s, 0);
        assert!((270.0..330.0).contains(&w), "{}: {w} m", t.name);
        let run = simulate_ideal(&s, 0).expect("simulates");
        ends.push(run.kinematics.last().expect("truth").p_n);
    }
    for a in &ends {
        for b in &ends {
            assert!((*a - *b).norm() < 40.0, "ends {a:?} and {b:?}");
        }
    }
}

/// `rosbot-reruns`: R1 and R4 are the `rosbot` sessions; R2, R3, R5, R6 are other runs of
/// the same shapes, each within 3 % of the nominal path length (38.1 m) and recorded by the
/// IMU that records it in `rosbot`.
#[test]
fn rosbot_reruns_are_separate_runs_of_the_nominal_paths() {
    let base = datasets::dataset("rosbot").expect("built-in");
    let ds = datasets::dataset("rosbot-reruns").expect("built-in");
    assert_eq!(ds.platform, datasets::Platform::Robot);
    assert_eq!(ds.splits, base.splits);
    let nominal = path_length(
        &datasets::scenario("rosbot-circle").expect("built-in"),
        true,
        0,
    );
    for (t, b) in ds.trajectories.iter().zip(&base.trajectories) {
        assert_eq!((&t.name, &t.imu), (&b.name, &b.imu));
        let same = t.name == "R1" || t.name == "R4";
        assert_eq!(same, t.scenario == b.scenario, "{}", t.name);
        let s = datasets::scenario(&t.scenario).expect("built-in");
        let d = path_length(&s, true, 0);
        assert!((d / nominal - 1.0).abs() < 0.035, "{}: {d} m", t.name);
        if !same {
            assert_ne!(
                s.seed(),
                datasets::scenario(&b.scenario).expect("built-in").seed()
            );
        }
    }
}
