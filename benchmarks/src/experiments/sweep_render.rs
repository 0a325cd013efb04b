//! The figures of a finished sweep: per metric and numeric grid parameter, the curve of every
//! method's mean with its 95 % confidence band, in the method's registry colour.

use crate::sweep;
use anyhow::Result;

/// Sweep curves (mean with 95 % confidence band) of every metric against every grid
/// parameter, as PNG and SVG under `out/figures/`.
///
/// # Errors
/// Rendering failures.
pub fn write_figures(
    summary: &[sweep::SummaryRow],
    params: Vec<String>,
    out: &std::path::Path,
) -> Result<()> {
    // a sweep killed while it drew its figures left their temporaries; the resumed sweep
    // owns the folder and draws every figure again
    reports::remove_interrupted_writes(out.join("figures"))?;
    for (stem, chart) in sweep_charts(summary, params) {
        reports::Chart::save(&chart, out.join("figures").join(stem))?;
    }
    Ok(())
}

/// The sweep curves of [`write_figures`]: (file stem `<metric>-vs-<param>`, chart) for every
/// metric and numeric grid parameter with at least one positive mean.
pub fn sweep_charts(
    summary: &[sweep::SummaryRow],
    params: Vec<String>,
) -> Vec<(String, reports::LineChart)> {
    let mut out = Vec::new();
    for p in params {
        let Ok(curves) = sweep::curves(summary, &p) else {
            continue;
        };
        let mut by_metric: std::collections::BTreeMap<String, Vec<&sweep::Curve>> =
            Default::default();
        for c in &curves {
            by_metric.entry(c.metric.clone()).or_default().push(c);
        }
        for (metric, cs) in by_metric {
            // the axis says the metric's name and unit where the registry knows it
            let axis = crate::registry::metric(metric.as_str())
                .map_or_else(|_| metric.clone(), |m| m.label());
            let mut chart =
                reports::LineChart::new(format!("sweep: {metric} against {p}"), p.clone(), axis)
                    .with_log_y(true);
            let mut any = false;
            for c in cs {
                let pts: Vec<_> = c
                    .points
                    .iter()
                    .filter(|q| q.stats.mean.is_some_and(|m| m > 0.0))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let label = if c.fixed.is_empty() {
                    c.method.clone()
                } else {
                    format!(
                        "{} ({})",
                        c.method,
                        c.fixed
                            .iter()
                            .map(|(k, v)| format!("{k}={}", v.canonical()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                let x: Vec<f64> = pts.iter().map(|q| q.x).collect();
                let y: Vec<f64> = pts
                    .iter()
                    .map(|q| q.stats.mean.unwrap_or(f64::NAN))
                    .collect();
                let half: Vec<f64> = pts
                    .iter()
                    .map(|q| q.stats.ci95_half_width.unwrap_or(0.0))
                    .collect();
                let lo: Vec<f64> = y
                    .iter()
                    .zip(&half)
                    .map(|(m, h)| (m - h).max(m * 1e-3))
                    .collect();
                let hi: Vec<f64> = y.iter().zip(&half).map(|(m, h)| m + h).collect();
                let mut band = reports::Band::new(&label, x.clone(), lo, hi);
                let mut curve = reports::Series::new(&label, x, y);
                if let Some(c) = crate::registry::colour_of(&c.method) {
                    band = band.with_color(c);
                    curve = curve.with_color(c);
                }
                chart = chart.with_band(band).with_series(curve);
                any = true;
            }
            if any {
                out.push((format!("{metric}-vs-{p}"), chart));
            }
        }
    }
    out
}
