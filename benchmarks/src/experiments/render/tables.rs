//! The study's other tables: verdict, training cost, cross-validation, ablation, protocols,
//! filter consistency.

use super::{
    below_floor, best_floor, failed_cell, improvement_cell, mean, mean_over_test, mean_prmse,
    BELOW_FLOOR,
};
use crate::experiments::consistency::{McConsistency, MonteCarlo};
use crate::experiments::paper::PaperTables;
use crate::experiments::results::{Group, PartResults, StudyResults};
use crate::vocabulary::evaluation::Evaluation;
use crate::vocabulary::names;
use reports::{Cell, Table};

pub(super) fn training_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        format!("{}: training cost (CPU)", part.title),
        vec![
            "Training".into(),
            "Epochs".into(),
            "Steps".into(),
            "Wall [s]".into(),
            "ms / step".into(),
            "Stop".into(),
        ],
    );
    let mut seen = std::collections::BTreeSet::new();
    for r in part
        .trainings
        .iter()
        .filter(|r| seen.insert(r.label.clone()))
    {
        t.push_row(vec![
            Cell::text(&r.label),
            Cell::number(r.epochs as f64, 0),
            Cell::number(r.steps as f64, 0),
            Cell::number(r.wall_s, 1),
            Cell::number(r.ms_per_step, 2),
            Cell::text(&r.stop),
        ]);
    }
    t.with_note(format!(
        "Paper: {:.1} s training and {:.2} GB peak GPU memory on an NVIDIA RTX 4090 (Table 'Software configuration').",
        paper.training.time_s, paper.training.peak_gpu_memory_gb
    ))
}

pub(super) fn crossval_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        "Cross-validation on the AUV: PRMSE [m]",
        vec![
            "Set".into(),
            "Train".into(),
            "Test".into(),
            "PiDR".into(),
            "PiDR-EKF".into(),
            "Improvement [%]".into(),
            "Best floor".into(),
        ],
    );
    for (i, g) in part.groups.iter().enumerate() {
        let p = paper.crossval.get(i);
        for (j, tr) in g.test.iter().enumerate() {
            let a = g.get(names::PIDR, tr).map(|e| e.prmse_m);
            let b = g.get(names::PIDR_EKF, tr).map(|e| e.prmse_m);
            let imp = match (a, b) {
                (Some(a), Some(b)) if a > 0.0 => Some((a - b) / a * 100.0),
                _ => None,
            };
            let floor = crate::registry::floor_names()
                .iter()
                .filter_map(|f| g.get(f, tr).map(|e| (*f, e.prmse_m)))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            let mark = |v: Option<f64>| match (v, floor) {
                (Some(v), Some((_, f))) => v >= f,
                _ => false,
            };
            let cell = |v: Option<f64>, paper: Option<f64>, method: &str| {
                if let Some(c) = failed_cell(g, method, tr) {
                    return c;
                }
                let c = Cell::compare(v, paper, 2);
                if mark(v) {
                    Cell::text(format!("{}{BELOW_FLOOR}", c.display()))
                } else {
                    c
                }
            };
            t.push_row(vec![
                Cell::text(&g.name),
                Cell::text(g.train.join(",")),
                Cell::text(tr),
                cell(
                    a,
                    p.and_then(|p| p.pidr_prmse_m.get(j).copied()),
                    names::PIDR,
                ),
                cell(
                    b,
                    p.and_then(|p| p.pidr_ekf_prmse_m.get(j).copied()),
                    names::PIDR_EKF,
                ),
                improvement_cell(imp, p.and_then(|p| p.improvement_pct.get(j).copied())),
                Cell::text(
                    floor
                        .map(|(f, v)| format!("{v:.2} ({f})"))
                        .unwrap_or_else(|| "-".into()),
                ),
            ]);
        }
    }
    t.with_note("Paper: Table 'Cross-validation results'. The paper's sets are transcribed in benchmarks/data/paper_tables.toml.")
        .with_note(format!("Best floor: the lowest PRMSE [m] of stay-at-start, train-mean and motion-prior on the same mission; a cell marked{BELOW_FLOOR} does not beat it."))
}

pub(super) fn ablation_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        "Ablation on AUV Set-1: MATE [m] averaged over the test missions",
        vec!["Variant".into(), "MATE [m]".into()],
    );
    let mean_mate = |g: &Group, method: &str| mean_over_test(g, method, |e| e.mate_m);
    let floors = part
        .groups
        .iter()
        .find(|g| g.name == crate::experiments::parts::FLOORS_GROUP);
    let best = floors.and_then(|g| {
        crate::registry::floor_names()
            .iter()
            .filter_map(|f| mean_mate(g, f))
            .min_by(f64::total_cmp)
    });
    for g in part
        .groups
        .iter()
        .filter(|g| g.name != crate::experiments::parts::FLOORS_GROUP)
    {
        let avg = mean_mate(g, &g.name);
        let label = match (avg, best) {
            (Some(a), Some(b)) if a >= b => format!("{}{BELOW_FLOOR}", g.name),
            _ => g.name.clone(),
        };
        let failed = g.test.iter().find_map(|tr| failed_cell(g, &g.name, tr));
        t.push_row(vec![
            Cell::text(label),
            failed.unwrap_or_else(|| Cell::compare(avg, paper.ablation_mate(&g.name), 1)),
        ]);
    }
    if let Some(g) = floors {
        for f in crate::registry::floor_names() {
            t.push_row(vec![
                Cell::text(format!("{f} (floor)")),
                Cell::maybe_number(mean_mate(g, f), 1),
            ]);
        }
    }
    t.with_note("Paper: Table 'Ablation and sensitivity analysis'. Same training budget for every variant (the profile's).")
}

/// The protocols part in long form (every group a column), for the CSV.
pub(super) fn protocols_table(part: &PartResults) -> Table {
    let groups: Vec<&Group> = part.groups.iter().collect();
    let columns = groups
        .iter()
        .map(|g| format!("{} [{}]", g.name, g.test.join(", ")))
        .collect();
    protocols_of(part, "Mean PRMSE [m] under each protocol", &groups, columns)
}

/// The short column header of a protocols group: the platform prefix and the long
/// explanations (kept in the notes) removed.
fn short_protocol(name: &str) -> String {
    let s = name
        .trim_start_matches("robot: ")
        .trim_start_matches("AUV: ")
        .replace(" (test IMU as collocation points)", "")
        .replace(" (test GT in training)", "");
    s.replace("(same motion, other IMU)", "(other IMU)")
}

/// The protocols part as the report shows it: one table per platform, short column headers,
/// the test trajectories of each column in a note.
pub(super) fn protocols_tables(part: &PartResults) -> Vec<Table> {
    let tables = [("robot", "Robot"), ("AUV", "AUV")]
        .iter()
        .filter_map(|(prefix, title)| {
            let groups: Vec<&Group> = part
                .groups
                .iter()
                .filter(|g| g.name.starts_with(prefix))
                .collect();
            if groups.is_empty() {
                return None;
            }
            let columns = groups.iter().map(|g| short_protocol(&g.name)).collect();
            let t = protocols_of(
                part,
                &format!("{title}: mean PRMSE [m] under each protocol and dataset variant"),
                &groups,
                columns,
            );
            let tests = groups
                .iter()
                .map(|g| format!("{}: {}", short_protocol(&g.name), g.test.join(", ")))
                .collect::<Vec<_>>()
                .join("; ");
            Some((t, format!("Test trajectories per column: {tests}.")))
        })
        .collect::<Vec<_>>();
    // the shared notes once, under the last table
    let n = tables.len();
    tables
        .into_iter()
        .enumerate()
        .map(|(i, (mut t, tests))| {
            if i + 1 < n {
                t.notes.clear();
            }
            t.notes.insert(0, tests);
            t
        })
        .collect()
}

fn protocols_of(part: &PartResults, title: &str, groups: &[&Group], columns: Vec<String>) -> Table {
    let mut methods: Vec<String> = Vec::new();
    for g in groups {
        for m in g.methods() {
            if !methods.contains(&m) {
                methods.push(m);
            }
        }
    }
    let mut header = vec!["Method".to_string()];
    header.extend(columns);
    let mut t = Table::new(title, header);
    for m in &methods {
        let label = if crate::registry::is_floor(m) {
            format!("{m} (floor)")
        } else {
            m.clone()
        };
        let mut row = vec![Cell::text(label)];
        for g in groups {
            let failed = g.test.iter().find_map(|tr| failed_cell(g, m, tr));
            row.push(match (mean_prmse(g, m), failed) {
                (_, Some(cell)) => cell,
                (Some(v), None) if below_floor(g, m) => Cell::text(format!("{v:.2}{BELOW_FLOOR}")),
                (v, None) => Cell::maybe_number(v, 2),
            });
        }
        t.push_row(row);
    }
    let mut row = vec![Cell::text(format!(
        "{} (RMS of 1-sigma; covariance analysis along the path)",
        names::INS_REFERENCE
    ))];
    for g in groups {
        let v: Vec<f64> = g
            .test
            .iter()
            .filter_map(|tr| part.reference_curves.get(tr))
            .map(|c| (c.iter().map(|p| p[1] * p[1]).sum::<f64>() / c.len().max(1) as f64).sqrt())
            .collect();
        row.push(Cell::maybe_number(mean(&v), 2));
    }
    t.push_row(row);
    t.with_note(format!("A cell marked{BELOW_FLOOR} does not beat the best floor of its column (stay-at-start, train-mean, motion-prior; see the main tables' notes); 'failed: ...' is a run in which the method could not work, with the reason in the notes."))
        .with_note("Paper protocol on the robot: test trajectories are the training motions recorded by other IMUs. Separate runs (rosbot-reruns): R2, R3, R5, R6 are other runs of the nominal circle and rectangle (speed and size within 3 %, another start time). Unseen path: other radius, speed, direction, start heading and timing.")
        .with_note("AUV: the missions fly through a water current drawn per run (0-0.3 m/s, any direction) at speeds through the water drawn around each mission's nominal speed. Template (auv-template): all 13 missions fly one survey pattern from one launch point with small variations (heading within 2 deg, 2-6 s launch timing, 0-0.05 m/s current), the structure under which a map from time to position can work.")
        .with_note("Transductive: PiDR trained with the test trajectories' IMU streams as extra collocation points (the paper's 'collocation points from all trajectories', read literally; no test GT). Aided: PiDR trained with the test trajectories and their GT, the upper bound of recall. Both show what the paper's numbers would need of the protocol; the floors are fitted on the training runs alone.")
        .with_note("A network mapping (t, f, w) to absolute position can carry position only through t: under the unseen-path protocol it has no information about where the vehicle is. EKF-NHC uses motion constraints (information the paper's methods do not use) and is the classical aided baseline.")
}

/// NEES and NIS of the filters of a group on this one run, described by their means.
pub(super) fn consistency_table(title: &str, g: &Group) -> Option<Table> {
    let rows: Vec<&Evaluation> = g
        .evaluations
        .iter()
        .filter(|e| e.consistency.is_some())
        .collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(
        format!("{title}: filter consistency on this run (mean NEES against the truth, mean NIS of the updates)"),
        vec![
            "Filter".into(),
            "Trajectory".into(),
            "Position NEES (3 dof): mean".into(),
            "NEES / dof".into(),
            "NIS: mean".into(),
            "NIS / dof".into(),
        ],
    );
    let show = |s: &Option<crate::vocabulary::evaluation::Statistic>| match s {
        Some(s) => (
            format!("{:.2} ({} dof, {} values)", s.mean, s.dof, s.count),
            format!("{:.2}", s.factor()),
        ),
        None => ("-".into(), "-".into()),
    };
    for e in rows {
        let c = e.consistency.as_ref()?;
        let (nees, nees_f) = show(&c.nees_position);
        let (nis, nis_f) = show(&c.nis);
        t.push_row(vec![
            Cell::text(&e.method),
            Cell::text(&e.trajectory),
            Cell::text(nees),
            Cell::text(nees_f),
            Cell::text(nis),
            Cell::text(nis_f),
        ]);
    }
    Some(t
        .with_note("A consistent filter has a mean NEES equal to the error's dimension and a mean NIS equal to the measurement's: a ratio to the dof above 1 means the filter's covariance is too small (its errors are larger than it believes), below 1 too large.")
        .with_note("These are the means of one run, a description: along a run the values are correlated in time, so no chi-square interval applies. The Monte Carlo test (section 'Filter consistency: the Monte Carlo test') is the one with a probability attached. EKF-NHC's NIS is that of its non-holonomic updates (2 dof); PiDR-EKF's that of the network's pose fixes; PiDR-window-EKF's of its velocity updates (3 dof), PiDR-window-NHC's of its speed updates (1 dof)."))
}

/// The Monte Carlo consistency table of one protocol: per filter and trajectory (and pooled),
/// the average NEES and NIS over the runs against their 95 % band.
pub(super) fn monte_carlo_table(mc: &MonteCarlo, protocol: &str) -> Option<Table> {
    let rows: Vec<&McConsistency> = mc.rows.iter().filter(|r| r.protocol == protocol).collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(
        format!("{protocol}: Monte Carlo consistency over {} runs", mc.runs),
        vec![
            "Filter".into(),
            "Trajectory".into(),
            "Runs".into(),
            "PRMSE [m] (mean of runs)".into(),
            "ANEES (3 dof): mean".into(),
            "epochs in band [%]".into(),
            "above / below [%]".into(),
            "common to all runs [%]".into(),
            "ANIS: mean (dof)".into(),
            "NIS epochs in band [%]".into(),
        ],
    );
    let pct = |v: f64| Cell::number(100.0 * v, 0);
    for r in rows {
        let mut row = vec![
            Cell::text(&r.method),
            Cell::text(&r.trajectory),
            Cell::text(if r.failed.is_empty() {
                r.runs.to_string()
            } else {
                format!("{} ({} failed)", r.runs, r.failed.len())
            }),
            if r.runs == 0 {
                Cell::text("-")
            } else {
                Cell::number(r.prmse_m, 2)
            },
        ];
        match &r.nees {
            Some(s) => {
                row.push(Cell::number(s.mean, 2));
                row.push(pct(s.inside));
                row.push(Cell::text(format!(
                    "{:.0} / {:.0}",
                    100.0 * s.above,
                    100.0 * s.below
                )));
                row.push(match r.nees_common {
                    Some(c) if s.mean > 0.0 => pct(c / s.mean),
                    _ => Cell::text("-"),
                });
            }
            None => row.extend([
                Cell::text("-"),
                Cell::text("-"),
                Cell::text("-"),
                Cell::text("-"),
            ]),
        }
        match &r.nis {
            Some(s) => {
                row.push(Cell::text(format!("{:.2} ({})", s.mean, s.dof)));
                row.push(pct(s.inside));
            }
            None => row.extend([Cell::text("-"), Cell::text("-")]),
        }
        t.push_row(row);
    }
    let band = band_note(mc);
    Some(t
        .with_note(format!("Bar-Shalom, Li and Kirubarajan (2001), section 5.4: the same trajectory simulated {} times (Monte Carlo runs {} to {}: each its own IMU errors, GT noise and environment), the NEES averaged over the runs at each reference epoch (ANEES), and the share of epochs after the first {} s at which the ANEES lies inside its two-sided {:.0} % chi-square band{band}. A consistent filter is inside at about 95 % of the epochs; above the band its covariance is too small, below too large. The networks are trained once on the study run's training trajectories.", mc.runs, mc.first_run, mc.first_run + mc.runs as u64 - 1, mc.settle_s, 100.0 * mc.probability))
        .with_note(format!("'common to all runs': the NEES of the error averaged over the runs (against their mean covariance), as a share of the ANEES. The runs repeat one path, so an error that is a function of the path is the same in every run while the IMU noise is not: for independent consistent runs the share is about 1 / M ({:.0} % here); near 100 % the filter's error at an epoch is one all runs share, which a covariance of the noise cannot describe.", 100.0 / mc.runs.max(1) as f64))
        .with_note("'all (pooled)': every trajectory's runs averaged together at matching times since the start, with the band of M T values. The NIS is averaged at the update epochs every run shares (an update rejected by a gate still counts)."))
}

/// The band of M runs' ANEES (3 dof), for the table's note.
fn band_note(mc: &MonteCarlo) -> String {
    match baselines::ekf::mean_nees_interval(3, mc.runs, mc.probability) {
        Ok((lo, hi)) => format!(" ({lo:.2} to {hi:.2} for 3 dof and {} runs)", mc.runs),
        Err(_) => String::new(),
    }
}

/// The verdict: per platform and protocol, the best floor and every method that beats it, by
/// how much (mean PRMSE over the test trajectories).
pub(super) fn verdict_table(results: &StudyResults) -> Table {
    let mut t = Table::new(
        "Verdict: mean PRMSE [m] against the best floor, per platform and protocol",
        vec![
            "Platform and protocol".into(),
            "Best floor".into(),
            "Methods that beat it (PRMSE, change against the floor)".into(),
            "Best method".into(),
        ],
    );
    for part in &results.parts {
        let groups: Vec<&Group> = match part.part.as_str() {
            "rosbot" | "auv" => part.groups.iter().take(1).collect(),
            "protocols" => part
                .groups
                .iter()
                .filter(|g| {
                    g.name == "robot: unseen path"
                        || g.name.contains("re-recorded")
                        || g.name == crate::experiments::parts::RERUNS_GROUP
                        || g.name == crate::experiments::parts::TEMPLATE_GROUP
                        || g.name == crate::experiments::parts::VIB_ROBOT_GROUP
                        || g.name == crate::experiments::parts::VIB_UNSEEN_GROUP
                        || g.name == crate::experiments::parts::VIB_AUV_GROUP
                })
                .collect(),
            _ => Vec::new(),
        };
        for g in groups {
            let Some(cells) = verdict_cells(g) else {
                continue;
            };
            let label = if part.part == "protocols" {
                g.name.clone()
            } else {
                part.title.clone()
            };
            let mut row = vec![Cell::text(label)];
            row.extend(cells);
            t.push_row(row);
        }
    }
    t.with_note("Floors: stay-at-start (the first GT pose held), train-mean (the mean of the training runs' GT at the same time since start: all a map from time alone can know), motion-prior (gyro attitude times the training runs' mean speed). A method that does not beat the best floor has shown nothing the floor does not already know.")
        .with_note("Why the learned rows differ from the paper: PiDR and MoRPI-PINN map (t, f, w) to an absolute position. Where the test motion is the training motion (the robot's paper protocol, the AUV missions re-recorded) or every mission flies one survey pattern (auv-template), that map can recall where the vehicle was at time t; on paths it has not seen (the robot's unseen paths, the AUV's unseen missions) it has nothing but t, and it lands near the stay-at-start and train-mean floors. The simulated AUV missions fly through a water current drawn per run (0-0.3 m/s) at speeds through the water of 0.64-0.90 m/s, so a constant-speed dead reckoner (the motion-prior floor) drifts with the current instead of recovering the track from one speed; the template missions show the data structure the paper's AUV numbers need. Where a method fails (MoRPI without periodic peaks) it is not listed.")
}

/// A relative change in percent: whole percent, or one decimal below 1 % (so a small win does
/// not read "-0 %").
pub(super) fn change_pct(x: f64) -> String {
    if x.abs() < 1.0 {
        format!("{x:+.1} %")
    } else {
        format!("{x:+.0} %")
    }
}

/// The verdict of one group: the best floor, the methods that beat it (with the change
/// against it) and the best method; `None` without a floor scored on every trajectory.
pub(super) fn verdict_cells(g: &Group) -> Option<Vec<Cell>> {
    let (floor, fv) = best_floor(g)?;
    let mut scored: Vec<(String, f64)> = g
        .methods()
        .into_iter()
        .filter(|m| !crate::registry::is_floor(m))
        .filter_map(|m| mean_prmse(g, &m).map(|v| (m, v)))
        .collect();
    scored.sort_by(|a, b| a.1.total_cmp(&b.1));
    let beating: Vec<String> = scored
        .iter()
        .filter(|(_, v)| *v < fv)
        .map(|(m, v)| format!("{m} {v:.2} ({})", change_pct((v - fv) / fv * 100.0)))
        .collect();
    Some(vec![
        Cell::text(format!("{floor} {fv:.2}")),
        Cell::text(if beating.is_empty() {
            "none".to_string()
        } else {
            beating.join("; ")
        }),
        Cell::text(
            scored
                .first()
                .map_or_else(|| "-".into(), |(m, v)| format!("{m} {v:.2}")),
        ),
    ])
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_small_change_keeps_a_decimal_and_a_large_one_does_not() {
        assert_eq!(super::change_pct(-0.29), "-0.3 %");
        assert_eq!(super::change_pct(-14.2), "-14 %");
        assert_eq!(super::change_pct(72.0), "+72 %");
    }
}
