//! IMU presets: named sensor specifications stored as data files (`sim/presets/<name>.toml`,
//! embedded in the binary), each value with its source and the value as printed, and a
//! plausibility check per sensor grade (`sim/presets/grades.toml`).
//!
//! | preset | grade | what |
//! |---|---|---|
//! | `xsens-dot` | consumer | the PiDR robot's IMU (datasheet table; the paper's accelerometer "mg" corrected to micro-g) |
//! | `tactical-mems` | tactical | El-Sheimy and Youssef (2020) grade table, gyro bias 1-10 deg/h, accel bias 1-5 mg |
//! | `navigation-fog` | navigation | PHINS-class FOG INS, brochure values not checked against a datasheet |
//!
//! A preset file has the fields `name`, `grade`, `rate_hz`, `description`, an `[errors]` table
//! with the [`ImuErrorSpec`] schema and a list of `[[sources]]` (`field`, `printed`, `source`,
//! `note`). [`load`] takes a built-in name or the path of a user file of the same schema.

use crate::imu_errors::{ImuErrorModel, ImuErrorSpec};
use crate::validate::invalid;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

const BUILT_IN: [(&str, &str); 3] = [
    ("xsens-dot", include_str!("../presets/xsens-dot.toml")),
    (
        "tactical-mems",
        include_str!("../presets/tactical-mems.toml"),
    ),
    (
        "navigation-fog",
        include_str!("../presets/navigation-fog.toml"),
    ),
];

const GRADES: &str = include_str!("../presets/grades.toml");

/// Where one preset value comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// Dotted path of the field in the preset file (e.g. `errors.gyro.bias_instability_deg_per_h`).
    pub field: String,
    /// The value as printed in the source (with its unit as printed).
    pub printed: String,
    /// The source (document, table), or `assumption: ...`.
    pub source: String,
    /// Remarks (unit errors, interpretation).
    #[serde(default)]
    pub note: String,
}

/// A named IMU preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Name.
    pub name: String,
    /// Sensor grade (`consumer`/`industrial`, `tactical`, `navigation`).
    pub grade: String,
    /// Output rate \[Hz\].
    pub rate_hz: f64,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// Error specification.
    pub errors: ImuErrorSpec,
    /// Sources of the values.
    #[serde(default)]
    pub sources: Vec<Source>,
}

impl Preset {
    /// The validated error model of this preset.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `errors.<triad>.<field>` (cannot happen for a preset
    /// returned by [`load`], which validates).
    pub fn model(&self) -> Result<ImuErrorModel> {
        ImuErrorModel::from_spec(&self.errors, "errors")
    }
}

/// Names of the built-in presets.
pub fn names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(n, _)| *n).collect()
}

/// Loads a built-in preset by name, or a user preset file by path (anything that is not a
/// built-in name and names an existing file, or ends in `.toml`). The preset is parsed (unknown
/// fields rejected), validated and checked for plausibility against its grade.
///
/// # Errors
/// - [`Error::UnknownName`] for a name that is neither a built-in nor a file;
/// - [`Error::Io`] when the file cannot be read;
/// - [`Error::Toml`] naming the file, line and field for a parse error or unknown field;
/// - [`Error::InvalidParameter`] / [`Error::Implausible`] (wrapped in [`Error::InFile`] for a
///   user file) naming the field, its value and the allowed or plausible range.
pub fn load(name: &str) -> Result<Preset> {
    if let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) {
        return parse(text, &format!("<built-in {name}>"));
    }
    let path = Path::new(name);
    if path.is_file() || name.ends_with(".toml") {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let label = path.display().to_string();
        return parse(&text, &label).map_err(|e| match e {
            e @ Error::Toml { .. } => e,
            other => Error::InFile {
                path: label,
                source: Box::new(other),
            },
        });
    }
    Err(Error::UnknownName {
        kind: "IMU preset".into(),
        name: name.into(),
        available: format!(
            "{} (or the path of a preset .toml file)",
            names().join(", ")
        ),
    })
}

/// Parses, validates and plausibility-checks a preset from TOML text; `label` names the file in
/// parse errors.
///
/// # Errors
/// As [`load`] (without the [`Error::InFile`] wrapping).
pub fn parse(text: &str, label: &str) -> Result<Preset> {
    let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(label, e))?;
    let preset: Preset = toml::from_str(text).map_err(|e| toml_error(label, e))?;
    if !(preset.rate_hz.is_finite() && preset.rate_hz > 0.0) {
        return Err(invalid("rate_hz", preset.rate_hz, "finite and > 0 Hz"));
    }
    preset.model()?;
    for (i, s) in preset.sources.iter().enumerate() {
        if lookup(&table, &s.field).is_none() {
            return Err(invalid(
                &format!("sources[{i}].field"),
                &s.field,
                "the dotted path of a field set in this file",
            ));
        }
    }
    check_plausibility(&preset)?;
    Ok(preset)
}

fn toml_error(label: &str, e: toml::de::Error) -> Error {
    Error::Toml {
        path: label.to_string(),
        message: e.to_string(),
    }
}

fn lookup<'a>(table: &'a toml::Table, dotted: &str) -> Option<&'a toml::Value> {
    let mut parts = dotted.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// One plausible range of the grade table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Range {
    field: String,
    min: f64,
    max: f64,
}

/// One grade of the grade table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Grade {
    name: String,
    #[serde(default)]
    aliases: Vec<String>,
    description: String,
    ranges: Vec<Range>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GradeTable {
    grade: Vec<Grade>,
}

fn grades() -> Result<GradeTable> {
    toml::from_str(GRADES).map_err(|e| toml_error("<built-in grades>", e))
}

/// The names of the known grades (with their aliases).
pub fn grade_names() -> Vec<String> {
    grades()
        .map(|t| {
            t.grade
                .iter()
                .flat_map(|g| std::iter::once(g.name.clone()).chain(g.aliases.iter().cloned()))
                .collect()
        })
        .unwrap_or_default()
}

/// Checks every non-zero value of the preset that the grade table covers against the
/// plausible range of the preset's grade.
///
/// # Errors
/// [`Error::UnknownName`] for an unknown grade; [`Error::Implausible`] naming the preset, the
/// field (`errors.<triad>.<field>`), the value and the plausible range.
pub fn check_plausibility(preset: &Preset) -> Result<()> {
    let table = grades()?;
    let key = preset.grade.to_ascii_lowercase();
    let grade = table
        .grade
        .iter()
        .find(|g| g.name == key || g.aliases.contains(&key))
        .ok_or_else(|| Error::UnknownName {
            kind: "sensor grade".into(),
            name: preset.grade.clone(),
            available: grade_names().join(", "),
        })?;
    let spec = toml::Table::try_from(&preset.errors).map_err(|e| Error::Toml {
        path: format!("<preset {}>", preset.name),
        message: e.to_string(),
    })?;
    for r in &grade.ranges {
        let Some(value) = lookup(&spec, &r.field).and_then(toml::Value::as_float) else {
            continue;
        };
        if value != 0.0 && !(value >= r.min && value <= r.max) {
            let lower = if r.min > 0.0 {
                format!("[{}", r.min)
            } else {
                "(0".to_string()
            };
            return Err(Error::Implausible {
                preset: preset.name.clone(),
                grade: format!("{} ({})", grade.name, grade.description),
                field: format!("errors.{}", r.field),
                value: value.to_string(),
                allowed: format!("plausible {lower}, {}] (0 = off)", r.max),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grade_table_parses() {
        let t = grades().unwrap();
        assert_eq!(t.grade.len(), 3);
        assert!(grade_names().contains(&"industrial".to_string()));
    }
}
