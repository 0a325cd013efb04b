//! End to end: `reproduce` on a reduced profile (tiny networks, two epochs) writes every table,
//! figure and a self-contained HTML report; `report` re-renders the same from stored results;
//! a second `reproduce` with the same profile and seed reuses every stored part.

use benchmarks::cli::{Part, ReportArgs, ReproduceArgs};
use benchmarks::commands::{report, reproduce};
use std::fs;
use std::path::Path;

mod common;
use common::TINY_PROFILE as TINY;

fn is_png(p: &Path) -> bool {
    fs::read(p)
        .map(|b| b.len() > 100 && b.starts_with(b"\x89PNG\r\n\x1a\n"))
        .unwrap_or(false)
}

/// Every table of a Markdown file (a run of consecutive `|` lines; the protocols file holds
/// one per platform, of different widths) has the same number of cells in every row.
fn markdown_table_is_rectangular(text: &str) -> bool {
    let cols = |l: &str| l.matches('|').count();
    let mut tables: Vec<Vec<&str>> = Vec::new();
    let mut in_table = false;
    for l in text.lines() {
        if l.starts_with('|') {
            if !in_table {
                tables.push(Vec::new());
            }
            tables.last_mut().unwrap().push(l);
        }
        in_table = l.starts_with('|');
    }
    !tables.is_empty()
        && tables
            .iter()
            .all(|rows| rows.iter().all(|r| cols(r) == cols(rows[0])))
}

#[test]
fn reproduce_on_a_reduced_profile_writes_every_table_figure_and_the_html() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("tiny.toml");
    fs::write(&profile, TINY).unwrap();
    let out = dir.path().join("report");
    let args = || ReproduceArgs {
        only: vec![],
        profile: profile.display().to_string(),
        seed: 1,
        run: 1,
        out: out.clone(),
        threads: None,
    };
    reproduce::run(args()).unwrap();

    for t in [
        "rosbot",
        "auv",
        "crossval",
        "ablation",
        "protocols",
        "consistency-robot-paper-protocol-same-motion-other-imu",
        "consistency-auv-paper-split-unseen-missions-set-1",
    ] {
        let md = fs::read_to_string(out.join("tables").join(format!("{t}.md"))).unwrap();
        assert!(
            markdown_table_is_rectangular(&md),
            "{t}.md is not a well-formed table"
        );
        let csv = fs::read_to_string(out.join("tables").join(format!("{t}.csv"))).unwrap();
        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let width = reader.headers().unwrap().len();
        let rows: Vec<_> = reader.records().map(|r| r.unwrap()).collect();
        assert!(!rows.is_empty(), "{t}.csv has no rows");
        assert!(rows.iter().all(|r| r.len() == width));
    }
    // the paper's value stands beside ours in the main tables
    let rosbot = fs::read_to_string(out.join("tables/rosbot.md")).unwrap();
    assert!(
        rosbot.contains("paper 8.1"),
        "robot table lacks the paper's 2D INS average"
    );
    // every table carries the floors, and MoRPI on the robot's circles is a failure, not a number
    for t in ["rosbot", "auv", "protocols", "ablation"] {
        let md = fs::read_to_string(out.join("tables").join(format!("{t}.md"))).unwrap();
        for floor in [
            "stay-at-start (floor)",
            "train-mean (floor)",
            "motion-prior (floor)",
        ] {
            assert!(md.contains(floor), "{t}.md lacks {floor}");
        }
    }
    let crossval = fs::read_to_string(out.join("tables/crossval.md")).unwrap();
    assert!(crossval.contains("Best floor") && crossval.contains("train-mean"));
    // a failed cell carries a mark, the reason stands once under the table with its runs
    assert!(
        rosbot.contains("| MoRPI-A | failed |")
            && rosbot.contains("Failed: MoRPI-A on ")
            && rosbot.contains("no periodic peaks"),
        "MoRPI-A on the robot must be a failed cell:\n{rosbot}"
    );
    let auv = fs::read_to_string(out.join("tables/auv.md")).unwrap();
    assert!(
        auv.contains("paper 528.3"),
        "AUV table lacks the paper's 3D INS average"
    );

    let figures: Vec<_> = fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let pngs: Vec<_> = figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    assert!(pngs.len() >= 20, "only {} PNG figures", pngs.len());
    for p in &pngs {
        assert!(is_png(p), "{} is not a PNG", p.display());
        assert!(
            p.with_extension("svg").is_file(),
            "{} has no SVG twin",
            p.display()
        );
    }
    // every figure: data inside its plot rectangle, series colours apart (CIEDE2000 >= 20),
    // no text over another text
    for p in &pngs {
        let svg = fs::read_to_string(p.with_extension("svg")).unwrap();
        let problems = reports::svg_check::check_svg(&svg);
        assert!(problems.is_empty(), "{}: {problems:?}", p.display());
    }
    // the protocols part has the dataset variants as columns
    let protocols = fs::read_to_string(out.join("tables/protocols.md")).unwrap();
    for variant in ["(rosbot-reruns)", "(auv-template)"] {
        assert!(protocols.contains(variant), "protocols.md lacks {variant}");
    }
    for needed in [
        "rosbot-r2-trajectory.png",
        "auv-t10-depth.png",
        "auv-t11-ate.png",
        "rosbot-prmse-bars.png",
        "ablation-loss.png",
        "consistency-0-robot-paper-protocol-same-motion-other-imu.png",
    ] {
        assert!(
            out.join("figures").join(needed).is_file(),
            "missing figure {needed}"
        );
    }

    // rendered at 1400 px in headless Chromium (when installed), no table is wider than the
    // page: scripts/screenshot-report.sh exits non-zero naming the widest one
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/screenshot-report.sh");
    let shots = dir.path().join("screenshots");
    let o = std::process::Command::new("bash")
        .arg(&script)
        .arg(&out)
        .arg(&shots)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "screenshot check: {text}");
    eprintln!("screenshot check: {}", text.trim());

    let html = fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") || html.starts_with("<!doctype html>"));
    assert!(html.trim_end().ends_with("</html>"));
    assert!(
        !html.contains("src=\"http"),
        "index.html must be self-contained"
    );
    assert_eq!(
        html.matches("<img").count(),
        pngs.len(),
        "every figure is embedded once"
    );
    assert!(fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("figures/"));
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["seed"], 1);
    assert_eq!(manifest["parts"].as_array().unwrap().len(), 6);

    // re-render from stored results without recomputing
    let again = dir.path().join("again");
    report::run(ReportArgs {
        results: out.clone(),
        out: again.clone(),
        force: false,
    })
    .unwrap();
    assert_eq!(
        fs::read_to_string(again.join("tables/auv.csv")).unwrap(),
        fs::read_to_string(out.join("tables/auv.csv")).unwrap()
    );

    // a second run reuses every stored part: same tables, and the manifest says reused
    reproduce::run(ReproduceArgs {
        only: vec![Part::Rosbot],
        ..args()
    })
    .unwrap();
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(
        manifest["parts"][0][2], true,
        "rosbot was recomputed instead of reused"
    );
}

#[test]
fn bad_profile_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("bad.toml");
    fs::write(
        &profile,
        "name = 'x'\ndescription = 'y'\n[pidr.training]\nmax_epochs = 'many'\n",
    )
    .unwrap();
    let err = reproduce::run(ReproduceArgs {
        only: vec![Part::Rosbot],
        profile: profile.display().to_string(),
        seed: 1,
        run: 1,
        out: dir.path().join("out"),
        threads: None,
    })
    .unwrap_err();
    let msg = format!("{err:#}");
    assert!(
        msg.contains("max_epochs") && msg.contains("bad.toml"),
        "{msg}"
    );
    assert!(!dir.path().join("out").join("index.html").exists());
}
