//! The sweep spec: the TOML file layer ([`SweepSpecFile`]), the caller's schema
//! ([`SweepSchema`]) and the validated spec the engine runs on ([`SweepSpec`]).
//!
//! ```toml
//! name = "window-length"
//! base = "rosbot"                 # validated against SweepSchema::bases
//! methods = ["ins", "pidr"]       # validated against SweepSchema::methods
//! seeds = 8                       # or an explicit list of seed indices: [0, 1, 5]
//! master_seed = 2024
//! common_random_numbers = true    # optional: every grid point sees the same seeds
//!
//! [grid]                          # names validated against SweepSchema::params
//! window_s = [0.5, 1, 2]
//! imu = ["consumer", "tactical"]
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::error::{Error, Result};
use super::value::{quoted_list, ParamKind, ParamValue};

/// Largest accepted seed count (or seed list length).
pub const MAX_SEEDS: u64 = 1_000_000;
/// Largest accepted number of runs (grid points times seeds).
pub const MAX_RUNS: usize = 10_000_000;
/// Column names of `results.csv` / `summary.csv` that a grid parameter may not take.
pub const RESERVED_NAMES: [&str; 13] = [
    "index",
    "key",
    "point",
    "seed_index",
    "seed",
    "method",
    "metric",
    "value",
    "n",
    "n_nonfinite",
    "mean",
    "std",
    "ci95_half_width",
];

/// The sweep spec as written in the TOML file (unvalidated).
///
/// Read it alone with [`SweepSpecFile::read`] when the schema depends on a field (for
/// example pick the parameter schema from `base`), then call [`SweepSpecFile::validate`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpecFile {
    /// Label of the sweep (non-empty).
    pub name: String,
    /// The base experiment or data set the grid modifies (opaque to the engine).
    pub base: String,
    /// Methods every run evaluates.
    pub methods: Vec<String>,
    /// A seed count `N` (seed indices `0..N`) or an explicit list of distinct seed indices.
    pub seeds: toml::Value,
    /// Master seed every run seed derives from.
    pub master_seed: u64,
    /// Common random numbers: when true a run's seed depends on its seed index only, so every
    /// grid point sees the same noise realisations (paired comparisons along the grid, with
    /// the realisation's variance cancelled); when false (the default) each grid point draws
    /// its own.
    #[serde(default)]
    pub common_random_numbers: bool,
    /// Grid parameter name -> list of values; the runs are the cartesian product.
    #[serde(default)]
    pub grid: BTreeMap<String, Vec<toml::Value>>,
}

/// What a caller accepts in a spec: the base names, the method names and the grid
/// parameters with their kinds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepSchema {
    /// Allowed values of `base`.
    pub bases: Vec<String>,
    /// Allowed method names.
    pub methods: Vec<String>,
    /// Allowed grid parameters.
    pub params: BTreeMap<String, ParamKind>,
}

impl SweepSchema {
    /// A schema with the given bases and methods and no grid parameters yet.
    pub fn new<S: AsRef<str>, T: AsRef<str>>(bases: &[S], methods: &[T]) -> Self {
        Self {
            bases: bases.iter().map(|s| s.as_ref().to_owned()).collect(),
            methods: methods.iter().map(|s| s.as_ref().to_owned()).collect(),
            params: BTreeMap::new(),
        }
    }

    /// Adds (or replaces) a grid parameter.
    #[must_use]
    pub fn with_param(mut self, name: &str, kind: ParamKind) -> Self {
        self.params.insert(name.to_owned(), kind);
        self
    }

    /// Checks the schema itself (reserved names, ranges); a failure is the caller's bug.
    fn check(&self) -> Result<()> {
        for (name, kind) in &self.params {
            if name.is_empty() || RESERVED_NAMES.contains(&name.as_str()) {
                return Err(Error::InvalidSchema {
                    name: name.clone(),
                    problem: format!(
                        "the name must be non-empty and not one of {}",
                        quoted_list(&RESERVED_NAMES)
                    ),
                });
            }
            kind.check().map_err(|problem| Error::InvalidSchema {
                name: name.clone(),
                problem,
            })?;
        }
        Ok(())
    }
}

/// One grid axis: a parameter and its values, in the order written.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// Parameter name.
    pub name: String,
    /// Its values (non-empty, distinct, all of the schema's kind).
    pub values: Vec<ParamValue>,
}

/// A validated sweep spec.
///
/// Grid axes are sorted by name; the cartesian product varies the first axis slowest and the
/// seeds fastest (see [`SweepSpec::plan`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub(crate) name: String,
    pub(crate) base: String,
    pub(crate) methods: Vec<String>,
    pub(crate) seeds: Vec<u64>,
    pub(crate) master_seed: u64,
    pub(crate) common_random_numbers: bool,
    pub(crate) grid: Vec<GridAxis>,
}

impl SweepSpec {
    /// Reads and validates a spec file.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read, [`Error::SpecParse`] for bad TOML or an
    /// unknown/missing field, [`Error::InvalidSpec`] naming the field, the value and what is
    /// allowed, [`Error::InvalidSchema`] if the schema itself is unusable.
    pub fn load(path: &Path, schema: &SweepSchema) -> Result<Self> {
        SweepSpecFile::read(path)?.validate(schema, &path.display().to_string())
    }

    /// Parses and validates spec text; `origin` labels error messages (a path or `<inline>`).
    ///
    /// # Errors
    /// As [`SweepSpec::load`], without the I/O error.
    pub fn from_toml_str(text: &str, origin: &str, schema: &SweepSchema) -> Result<Self> {
        SweepSpecFile::from_toml_str(text, origin)?.validate(schema, origin)
    }

    /// Label of the sweep.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The base experiment or data set.
    pub fn base(&self) -> &str {
        &self.base
    }

    /// Methods every run evaluates, in spec order.
    pub fn methods(&self) -> &[String] {
        &self.methods
    }

    /// Seed indices, in spec order (`0..N` for a count `N`).
    pub fn seed_indices(&self) -> &[u64] {
        &self.seeds
    }

    /// The master seed.
    pub fn master_seed(&self) -> u64 {
        self.master_seed
    }

    /// Whether every grid point shares the seeds (see [`SweepSpecFile::common_random_numbers`]).
    pub fn common_random_numbers(&self) -> bool {
        self.common_random_numbers
    }

    /// Grid axes, sorted by parameter name.
    pub fn grid(&self) -> &[GridAxis] {
        &self.grid
    }

    /// Number of grid points (1 for an empty grid).
    pub fn n_points(&self) -> usize {
        self.grid.iter().map(|a| a.values.len()).product()
    }

    /// Number of runs: grid points times seeds.
    pub fn n_runs(&self) -> usize {
        self.n_points() * self.seeds.len()
    }
}

impl SweepSpecFile {
    /// Reads a spec file without validating it.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read, [`Error::SpecParse`] for bad TOML or an
    /// unknown/missing field.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses spec text without validating it; `origin` labels error messages.
    ///
    /// # Errors
    /// [`Error::SpecParse`] for bad TOML or an unknown/missing field.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        toml::from_str(text).map_err(|source| Error::SpecParse {
            origin: origin.to_owned(),
            source,
        })
    }

    /// Validates the spec against the caller's schema.
    ///
    /// # Errors
    /// [`Error::InvalidSpec`] naming the first bad field (`name`, `base`, `methods[i]`,
    /// `seeds`, `seeds[i]`, `grid.<param>`, `grid.<param>[i]`), the value and what is allowed;
    /// [`Error::InvalidSchema`] if the schema itself is unusable.
    pub fn validate(self, schema: &SweepSchema, origin: &str) -> Result<SweepSpec> {
        schema.check()?;
        let invalid = |field: &str, value: String, allowed: String| Error::InvalidSpec {
            origin: origin.to_owned(),
            field: field.to_owned(),
            value,
            allowed,
        };
        if self.name.trim().is_empty() {
            return Err(invalid(
                "name",
                format!("{:?}", self.name),
                "a non-empty string".into(),
            ));
        }
        if !schema.bases.contains(&self.base) {
            return Err(invalid(
                "base",
                format!("{:?}", self.base),
                format!("one of {}", quoted_list(&schema.bases)),
            ));
        }
        if self.methods.is_empty() {
            return Err(invalid(
                "methods",
                "[]".into(),
                format!(
                    "a non-empty list of distinct names from {}",
                    quoted_list(&schema.methods)
                ),
            ));
        }
        for (i, method) in self.methods.iter().enumerate() {
            let field = format!("methods[{i}]");
            if !schema.methods.contains(method) {
                return Err(invalid(
                    &field,
                    format!("{method:?}"),
                    format!("one of {}", quoted_list(&schema.methods)),
                ));
            }
            if let Some(j) = self.methods[..i].iter().position(|m| m == method) {
                return Err(invalid(
                    &field,
                    format!("{method:?}"),
                    format!("distinct methods (duplicate of methods[{j}])"),
                ));
            }
        }
        let seeds = validate_seeds(&self.seeds).map_err(|(f, v, a)| invalid(&f, v, a))?;
        let mut grid = Vec::with_capacity(self.grid.len());
        for (name, raw) in &self.grid {
            let field = format!("grid.{name}");
            let Some(kind) = schema.params.get(name) else {
                let known: Vec<&String> = schema.params.keys().collect();
                return Err(invalid(
                    &field,
                    toml_list(raw),
                    format!("grid parameters {}", quoted_list(&known)),
                ));
            };
            if raw.is_empty() {
                return Err(invalid(
                    &field,
                    "[]".into(),
                    format!("a non-empty list of values, each {}", kind.describe()),
                ));
            }
            let mut values: Vec<ParamValue> = Vec::with_capacity(raw.len());
            for (i, item) in raw.iter().enumerate() {
                let field = format!("{field}[{i}]");
                let Some(value) = kind.accept(item) else {
                    return Err(invalid(&field, item.to_string(), kind.describe()));
                };
                if let Some(j) = values
                    .iter()
                    .position(|v| v.canonical() == value.canonical())
                {
                    return Err(invalid(
                        &field,
                        item.to_string(),
                        format!("distinct values (duplicate of grid.{name}[{j}])"),
                    ));
                }
                values.push(value);
            }
            grid.push(GridAxis {
                name: name.clone(),
                values,
            });
        }
        let runs = grid
            .iter()
            .try_fold(seeds.len(), |acc, axis| acc.checked_mul(axis.values.len()))
            .filter(|&n| n <= MAX_RUNS);
        if runs.is_none() {
            let sizes: Vec<String> = std::iter::once(seeds.len())
                .chain(grid.iter().map(|a| a.values.len()))
                .map(|n| n.to_string())
                .collect();
            return Err(invalid(
                "grid",
                format!("{} runs (seeds x grid sizes)", sizes.join(" x ")),
                format!("at most {MAX_RUNS} runs"),
            ));
        }
        Ok(SweepSpec {
            name: self.name,
            base: self.base,
            methods: self.methods,
            seeds,
            master_seed: self.master_seed,
            common_random_numbers: self.common_random_numbers,
            grid,
        })
    }
}

/// `(field, value, allowed)` of a bad `seeds` entry.
type FieldProblem = (String, String, String);

fn validate_seeds(raw: &toml::Value) -> Result<Vec<u64>, FieldProblem> {
    let allowed = format!(
        "a count in 1..={MAX_SEEDS}, or a non-empty list of at most {MAX_SEEDS} distinct \
         non-negative integer seed indices"
    );
    match raw {
        toml::Value::Integer(n) => match u64::try_from(*n) {
            Ok(count) if (1..=MAX_SEEDS).contains(&count) => Ok((0..count).collect()),
            _ => Err(("seeds".into(), n.to_string(), allowed)),
        },
        toml::Value::Array(items) if !items.is_empty() && items.len() as u64 <= MAX_SEEDS => {
            let mut seeds = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                let field = format!("seeds[{i}]");
                let index = item
                    .as_integer()
                    .and_then(|n| u64::try_from(n).ok())
                    .ok_or_else(|| {
                        (
                            field.clone(),
                            item.to_string(),
                            "a non-negative integer".into(),
                        )
                    })?;
                if let Some(j) = seeds.iter().position(|&s| s == index) {
                    return Err((
                        field,
                        item.to_string(),
                        format!("distinct seed indices (duplicate of seeds[{j}])"),
                    ));
                }
                seeds.push(index);
            }
            Ok(seeds)
        }
        other => Err(("seeds".into(), other.to_string(), allowed)),
    }
}

fn toml_list(values: &[toml::Value]) -> String {
    let items: Vec<String> = values.iter().map(toml::Value::to_string).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schema() -> SweepSchema {
        SweepSchema::new(&["rosbot"], &["ins", "pidr"])
            .with_param("window_s", ParamKind::float(0.1, 10.0))
            .with_param("layers", ParamKind::int(1, 8))
            .with_param("imu", ParamKind::choice(&["consumer", "tactical"]))
    }

    fn spec(text: &str) -> Result<SweepSpec> {
        SweepSpec::from_toml_str(text, "test.toml", &schema())
    }

    const HEAD: &str = "name = \"s\"\nbase = \"rosbot\"\nmethods = [\"ins\"]\nmaster_seed = 1\n";

    #[test]
    fn seed_count_expands_to_leading_indices() {
        let s = spec(&format!("{HEAD}seeds = 3\n")).expect("valid");
        assert_eq!(s.seed_indices(), &[0, 1, 2]);
        assert_eq!(s.n_points(), 1);
        assert_eq!(s.n_runs(), 3);
    }

    #[test]
    fn grid_axes_are_sorted_by_name_and_keep_value_order() {
        let s = spec(&format!(
            "{HEAD}seeds = [4, 2]\n[grid]\nwindow_s = [2, 0.5]\nimu = [\"tactical\", \"consumer\"]\n"
        ))
        .expect("valid");
        let names: Vec<&str> = s.grid().iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["imu", "window_s"]);
        assert_eq!(
            s.grid()[1].values,
            [ParamValue::Float(2.0), ParamValue::Float(0.5)]
        );
        assert_eq!(s.n_runs(), 8);
    }

    fn field_of(result: Result<SweepSpec>) -> String {
        match result {
            Err(Error::InvalidSpec { field, .. }) => field,
            other => panic!("expected InvalidSpec, got {other:?}"),
        }
    }

    #[test]
    fn duplicate_values_are_rejected_naming_the_index() {
        let r = spec(&format!(
            "{HEAD}seeds = 1\n[grid]\nwindow_s = [1, 2, 1.0]\n"
        ));
        assert_eq!(field_of(r), "grid.window_s[2]");
        let r = spec(&format!("{HEAD}seeds = [0, 3, 3]\n"));
        assert_eq!(field_of(r), "seeds[2]");
    }

    #[test]
    fn wrong_value_kinds_are_rejected() {
        let r = spec(&format!("{HEAD}seeds = 1\n[grid]\nlayers = [2.5]\n"));
        assert_eq!(field_of(r), "grid.layers[0]");
        let r = spec(&format!(
            "{HEAD}seeds = 1\n[grid]\nimu = [\"navigation\"]\n"
        ));
        assert_eq!(field_of(r), "grid.imu[0]");
        let r = spec(&format!("{HEAD}seeds = -2\n"));
        assert_eq!(field_of(r), "seeds");
        let r = spec(&format!("{HEAD}seeds = \"many\"\n"));
        assert_eq!(field_of(r), "seeds");
    }

    #[test]
    fn unknown_base_and_method_are_rejected() {
        let r =
            spec("name = \"s\"\nbase = \"car\"\nmethods = [\"ins\"]\nmaster_seed = 1\nseeds = 1\n");
        assert_eq!(field_of(r), "base");
        let r = spec(
            "name = \"s\"\nbase = \"rosbot\"\nmethods = [\"ins\", \"ekf\"]\nmaster_seed = 1\nseeds = 1\n",
        );
        assert_eq!(field_of(r), "methods[1]");
    }

    #[test]
    fn too_many_runs_are_rejected() {
        let r = spec(&format!(
            "{HEAD}seeds = {MAX_SEEDS}\n[grid]\nlayers = [1, 2, 3, 4, 5, 6, 7, 8, 1]\n"
        ));
        // The duplicate is found first; use distinct values to reach the size check.
        assert_eq!(field_of(r), "grid.layers[8]");
        let r = spec(&format!(
            "{HEAD}seeds = {MAX_SEEDS}\n[grid]\nlayers = [1, 2, 3, 4, 5, 6, 7, 8]\nimu = [\"consumer\", \"tactical\"]\n"
        ));
        assert_eq!(field_of(r), "grid");
    }

    #[test]
    fn reserved_parameter_name_is_a_schema_error() {
        let bad = schema().with_param("seed", ParamKind::int(0, 1));
        let r = SweepSpec::from_toml_str(&format!("{HEAD}seeds = 1\n"), "t", &bad);
        assert!(matches!(r, Err(Error::InvalidSchema { name, .. }) if name == "seed"));
    }
}
