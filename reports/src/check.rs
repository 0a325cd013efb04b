//! Validation shared by the chart kinds: required labels, parallel
//! lengths, finite values (positive on a log axis) and whole series. Each
//! check returns the [`Error`] variant that names the chart and series.

use crate::data::Series;
use crate::error::{Error, Result};

/// Rejects an empty required text.
pub(crate) fn label(chart: &str, what: &'static str, text: &str) -> Result<()> {
    if text.trim().is_empty() {
        Err(Error::MissingLabel {
            chart: chart.to_string(),
            what,
        })
    } else {
        Ok(())
    }
}

/// Rejects a length different from `expected`.
pub(crate) fn len(
    chart: &str,
    series: &str,
    field: &'static str,
    expected: usize,
    found: usize,
) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            chart: chart.to_string(),
            series: series.to_string(),
            field,
            expected,
            found,
        })
    }
}

/// Rejects NaN / infinite values, and non-positive ones when `log`.
pub(crate) fn values<'a>(
    chart: &str,
    series: &str,
    field: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
    log: bool,
) -> Result<()> {
    for (index, &value) in values.into_iter().enumerate() {
        if !value.is_finite() {
            return Err(Error::NonFinite {
                chart: chart.to_string(),
                series: series.to_string(),
                field,
                index,
                value,
            });
        }
        if log && value <= 0.0 {
            return Err(Error::NonPositiveOnLogAxis {
                chart: chart.to_string(),
                series: series.to_string(),
                field,
                index,
                value,
            });
        }
    }
    Ok(())
}

/// Full check of one series: non-empty, parallel, finite.
pub(crate) fn series(chart: &str, s: &Series, log_y: bool) -> Result<()> {
    if s.x.is_empty() {
        return Err(Error::EmptySeries {
            chart: chart.to_string(),
            series: s.name.clone(),
        });
    }
    len(chart, &s.name, "y", s.x.len(), s.y.len())?;
    values(chart, &s.name, "x", &s.x, false)?;
    values(chart, &s.name, "y", &s.y, log_y)
}
