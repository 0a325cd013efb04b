//! Behaviour of the report writer: Markdown links, self-contained HTML,
//! escaping, validation before writing and atomic output.

use std::fs;
use std::path::Path;

use reports::Chart;
use reports::{BarChart, BarGroup, Cell, Error, LineChart, Report, Section, Series, Size, Table};

fn line() -> LineChart {
    LineChart::new("ATE", "time [s]", "ATE [m]").with_series(Series::new(
        "PiDR",
        vec![0.0, 1.0, 2.0],
        vec![0.0, 0.5, 0.7],
    ))
}

fn report_with_external_figure(dir: &Path) -> Report {
    // A pre-rendered figure given by path, next to charts rendered by write().
    fs::create_dir_all(dir.join("pre")).unwrap();
    line()
        .render(
            dir.join("pre/given.svg"),
            reports::Format::Svg,
            Size::new(300, 200),
        )
        .unwrap();
    Report::new("Run <1>")
        .with_intro("Intro with <script>alert(1)</script> and **bold**.")
        .with_section(
            Section::new("Errors")
                .paragraph("ATE per method.")
                .chart(line(), "figs/ate", "ATE over time")
                .figure("pre/given.svg", "A pre-rendered <svg> figure"),
        )
        .with_section(
            Section::new("Summary")
                .chart(
                    BarChart::new("Final", "error [m]", vec!["t1".into()])
                        .with_group(BarGroup::new("PiDR", vec![Some(1.0)])),
                    "figs/bars",
                    "Final error",
                )
                .table(
                    Table::new("ATE [m]", vec!["method".into(), "ATE".into()]).with_row(vec![
                        Cell::text("PiDR"),
                        Cell::compare(Some(5.02), Some(5.0), 2),
                    ]),
                ),
        )
}

#[test]
fn index_html_embeds_every_figure_without_external_resources() {
    let dir = tempfile::tempdir().unwrap();
    let files = report_with_external_figure(dir.path())
        .write(dir.path())
        .unwrap();
    let html = fs::read_to_string(&files.html).unwrap();
    assert_eq!(html.matches("<img src=\"data:image/png;base64,").count(), 2);
    assert_eq!(
        html.matches("<img src=\"data:image/svg+xml;base64,")
            .count(),
        1
    );
    assert_eq!(html.matches("<figure>").count(), 3);
    for bad in ["src=\"http", "href=\"http", "<link", "<script", "url("] {
        assert!(!html.contains(bad), "found {bad:?}");
    }
    assert!(html.contains("(paper 5.0, +0.4 %)"));
    assert_eq!(files.rendered.len(), 4);
}

#[test]
fn index_html_images_decode_to_the_figure_files_they_embed() {
    let dir = tempfile::tempdir().unwrap();
    let files = report_with_external_figure(dir.path())
        .write(dir.path())
        .unwrap();
    let html = fs::read_to_string(&files.html).unwrap();
    let payloads: Vec<&str> = html
        .split("<img src=\"data:")
        .skip(1)
        .map(|rest| {
            let uri = &rest[..rest.find('"').unwrap()];
            &uri[uri.find(";base64,").unwrap() + ";base64,".len()..]
        })
        .collect();
    // In document order: the rendered line chart, the given SVG, the bars.
    let embedded = ["figs/ate.png", "pre/given.svg", "figs/bars.png"];
    assert_eq!(payloads.len(), embedded.len());
    for (payload, rel) in payloads.iter().zip(embedded) {
        let decoded = base64::decode(payload).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(decoded, fs::read(dir.path().join(rel)).unwrap(), "{rel}");
    }
}

#[test]
fn index_html_escapes_text_when_it_contains_markup() {
    let dir = tempfile::tempdir().unwrap();
    let files = report_with_external_figure(dir.path())
        .write(dir.path())
        .unwrap();
    let html = fs::read_to_string(files.html).unwrap();
    assert!(html.contains("<title>Run &lt;1&gt;</title>"));
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(html.contains("<strong>bold</strong>"));
    assert!(html.contains("A pre-rendered &lt;svg&gt; figure"));
}

#[test]
fn report_md_links_figures_relatively_and_lists_tables() {
    let dir = tempfile::tempdir().unwrap();
    let files = report_with_external_figure(dir.path())
        .write(dir.path())
        .unwrap();
    let md = fs::read_to_string(files.markdown).unwrap();
    assert!(md.starts_with("# Run"));
    assert!(md.contains("](figs/ate.png)"), "{md}");
    assert!(md.contains("](figs/bars.png)"));
    assert!(md.contains("](pre/given.svg)"));
    assert!(md.contains("## Summary"));
    assert!(md.contains("| PiDR | 5.02 (paper 5.0, +0.4 %) |"));
    assert!(dir.path().join("figs/ate.png").is_file());
    assert!(dir.path().join("figs/ate.svg").is_file());
}

#[test]
fn report_with_bad_chart_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let bad = LineChart::new("bad", "x [s]", "y [m]").with_series(Series::new(
        "INS",
        vec![0.0, 1.0],
        vec![f64::NAN, 1.0],
    ));
    let r = Report::new("r").with_section(
        Section::new("s")
            .chart(line(), "figs/good", "good")
            .chart(bad, "figs/bad", "bad"),
    );
    let err = r.write(&out).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    assert!(!out.exists());
}

#[test]
fn report_rejects_figure_paths_outside_the_report_folder() {
    let dir = tempfile::tempdir().unwrap();
    for p in ["../x.png", "/abs/x.png", "figs/x.jpg"] {
        let r = Report::new("r").with_section(Section::new("s").figure(p, "c"));
        assert!(
            matches!(r.write(dir.path()), Err(Error::InvalidFigurePath { .. })),
            "{p}"
        );
    }
}

#[test]
fn report_with_missing_figure_file_gives_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let r = Report::new("r").with_section(Section::new("s").figure("nope.png", "c"));
    assert!(matches!(r.write(dir.path()), Err(Error::Io { .. })));
    assert!(!dir.path().join("index.html").exists());
}

#[test]
fn report_write_leaves_no_temp_files() {
    let dir = tempfile::tempdir().unwrap();
    report_with_external_figure(dir.path())
        .write(dir.path())
        .unwrap();
    let mut stack = vec![dir.path().to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            assert!(!name.starts_with('.') && !name.contains(".tmp"), "{name}");
            if e.path().is_dir() {
                stack.push(e.path());
            }
        }
    }
}
