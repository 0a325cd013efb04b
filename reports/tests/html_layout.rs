//! A report shaped like the study's widest: an ours-vs-paper table with a
//! metric column, method names, four trajectories, an average and an
//! improvement column, plus the figures. Its HTML keeps tables in a
//! scroll wrapper (last resort) and puts the paper's value beneath ours.
//!
//! Set `REPORTS_TEST_REPORT=<dir>` to keep the report, e.g. for
//! `scripts/screenshot-report.sh <dir> <shots>`.

use reports::{Cell, LineChart, Report, Section, Series, Table};

fn wide_table() -> Table {
    let mut t = Table::new(
        "Mobile robot, paper protocol: ours vs paper",
        [
            "Metric",
            "Method",
            "R2",
            "R3",
            "R5",
            "R6",
            "Average",
            "Improvement [%] using PiDR-EKF",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    );
    let methods = [
        "stay-at-start (floor)",
        "train-mean (floor)",
        "motion-prior (floor)",
        "2D INS (\u{2264} floor)",
        "EKF-NHC (\u{2264} floor)",
        "MoRPI-PINN (\u{2264} floor)",
        "PiDR (\u{2264} floor)",
        "PiDR-EKF",
    ];
    for metric in ["PRMSE [m]", "MATE [m]", "FDE [m]", "TDE [%]"] {
        for (k, m) in methods.iter().enumerate() {
            let v = 0.37 + 1.37 * k as f64;
            let mut row = vec![Cell::text(metric), Cell::text(*m)];
            for j in 0..5 {
                row.push(Cell::compare(
                    Some(v * (1.0 + 0.1 * j as f64)),
                    Some(10.61 + j as f64),
                    2,
                ));
            }
            row.push(Cell::compare(Some(13886.6), Some(68.0), 0));
            t = t.with_row(row);
        }
    }
    t
}

#[test]
fn report_tables_sit_in_a_scroll_wrapper_with_the_paper_value_beneath() {
    let keep = std::env::var_os("REPORTS_TEST_REPORT").map(std::path::PathBuf::from);
    let tmp = tempfile::tempdir().unwrap();
    let dir = keep.clone().unwrap_or_else(|| tmp.path().to_path_buf());
    let t: Vec<f64> = (0..100).map(f64::from).collect();
    let chart = LineChart::new("ATE", "time [s]", "ATE [m]").with_series(Series::new(
        "PiDR",
        t.clone(),
        t.iter().map(|v| 0.1 * v).collect(),
    ));
    let files = Report::new("Layout check")
        .with_section(Section::new("Accuracy").table(wide_table()).chart(
            chart,
            "figures/ate",
            "ATE of PiDR.",
        ))
        .write(&dir)
        .unwrap();
    let html = std::fs::read_to_string(files.html).unwrap();
    assert!(html.contains("<div class=\"table-wrap\">\n<table>"));
    assert!(
        html.contains("span.ref{display:block"),
        "paper value on its own line"
    );
    assert!(html.contains("th{background:#f0f0f0;text-align:left;white-space:normal"));
}
