//! The one list of methods and metrics that every command, table, figure and sweep reads.
//!
//! A method is a [`MethodInfo`]: its id (the word on every command line, in profiles, sweep
//! specs and result files), its display name (the row of the tables and the legend of the
//! figures), its [`Kind`], the profile table that holds its settings, its colour, where the
//! paper reports it, and the functions that run it: [`MethodInfo::run`] on a training/test
//! split (the study, `benchmark`, sweeps), [`MethodInfo::navigate`] on one IMU file
//! (`navigate`), [`MethodInfo::fit`] for what `train` stores, and [`MethodInfo::show_config`]
//! for `navigate --show-config`. The built-in methods are [`BUILTIN`], in table order; a
//! profile's outside methods (`[[external]]`) join them at run time in a [`Registry`].
//!
//! Adding a built-in method: its own module (the algorithm, in its crate, and its adapter
//! functions beside the others in `experiments::methods` or `crate::experiments::learned`), and its entry
//! in [`BUILTIN`]. Nothing else lists methods.
//!
//! The metrics are [`METRICS`] (see [`metrics`]).

mod builtin;
pub mod metrics;

pub use builtin::{names, BUILTIN};
pub use metrics::{metric, Metric, METRICS};

use crate::experiments::data::TrajectoryRecord;
use crate::experiments::methods::Evaluation;
use anyhow::{bail, Result};
use nav::{ImuSample, PoseSample, Trajectory};
use reports::Rgb;
use sim::datasets::Platform;
use std::path::Path;
use std::sync::Arc;

/// What a method is, for the reader of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A classical navigator (INS, MoRPI, an aided filter).
    Baseline,
    /// A trained network, alone or fused in a filter.
    Learned,
    /// A trivial predictor every method must beat (`baselines::floors`).
    Floor,
    /// A profile's outside method, run as a command (see [`crate::external`]).
    External,
}

impl Kind {
    /// The word shown in `--help` and the docs.
    pub fn label(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Learned => "learned",
            Self::Floor => "floor",
            Self::External => "external",
        }
    }
}

/// What `pidr-bench train --method ID` fits and stores for `navigate --model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fit {
    /// Nothing: the method runs from its configuration alone.
    Nothing,
    /// A network of this kind (checkpoint, loss curve, PiDR-EKF noise).
    Network(pidr::ModelKind),
    /// The MoRPI gain of this variant (`morpi.json`).
    MorpiGain(baselines::Method),
    /// The training runs' GT a floor is fitted on (`floor.json` and `floor-gt-*.csv`).
    FloorGt,
    /// The windowed network (`window.json`, `window.safetensors`).
    Window,
}

/// A training/test split a method runs on.
#[derive(Debug, Clone, Copy)]
pub struct Split<'a> {
    /// The dataset's name (labels of trainings).
    pub dataset: &'a str,
    /// Training records (their GT and IMU).
    pub train: &'a [TrajectoryRecord],
    /// Test records.
    pub test: &'a [TrajectoryRecord],
}

impl Split<'_> {
    /// The training trajectories' names joined by commas.
    pub fn train_names(&self) -> String {
        self.train
            .iter()
            .map(|r| r.name.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// What a method may ask of the command running it: the profile's settings and trained
/// networks (cached by the study, trained fresh by a sweep point).
pub trait MethodContext {
    /// The baselines configuration.
    fn baselines(&self) -> &baselines::BaselinesConfig;
    /// The PiDR-EKF configuration (the profile's `[pidr_ekf]`).
    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig;
    /// A network of `kind` trained on `split.train` (the same one for every call with the
    /// same kind and split).
    ///
    /// # Errors
    /// Training failures.
    fn network(&mut self, kind: pidr::ModelKind, split: &Split) -> Result<Arc<pidr::TrainedModel>>;
    /// The windowed network trained on `split.train` (the same one for every call with the
    /// same split).
    ///
    /// # Errors
    /// Training failures.
    fn window(&mut self, split: &Split) -> Result<Arc<pidr::window::WindowModel>>;
}

/// One result per test record (a failure is that record's failed cell); the outer error is a
/// failure of the whole command (a training that failed).
pub type Cells = Result<Vec<Result<Evaluation>>>;

/// Runs a method on a split: fitted or trained on `split.train`, scored on `split.test`.
pub type RunFn = fn(&mut dyn MethodContext, &Split) -> Cells;

/// What `navigate` hands a method.
#[derive(Debug, Clone, Copy)]
pub struct NavigateInput<'a> {
    /// The method's id.
    pub id: &'a str,
    /// IMU samples from the first GT epoch on.
    pub imu: &'a [ImuSample],
    /// The initial state (the first GT sample, at the first IMU epoch).
    pub initial: &'a PoseSample,
    /// The whole GT file.
    pub gt: &'a [PoseSample],
    /// The `--config` file's text and path.
    pub config: Option<(&'a str, &'a Path)>,
    /// The `--model` directory.
    pub model: Option<&'a Path>,
}

/// Runs a method on one IMU file (`navigate`).
pub type NavigateFn = fn(&NavigateInput) -> Result<Trajectory>;

/// A built-in method.
#[derive(Debug, Clone, Copy)]
pub struct MethodInfo {
    /// Id: the word on the command line, in profiles, sweep specs and sweep results.
    pub id: &'static str,
    /// Display name: the tables' rows and the figures' legends.
    pub display: &'static str,
    /// Baseline, learned or floor.
    pub kind: Kind,
    /// One line for `--help`.
    pub summary: &'static str,
    /// The profile table holding its settings (`baselines.<id>` is the `[<id>]` table of a
    /// baselines config, which `navigate --config` also reads); `None` without settings.
    pub config_section: Option<&'static str>,
    /// Its colour in every figure.
    pub colour: Rgb,
    /// The paper's row name, where the paper reports it.
    pub paper_row: Option<&'static str>,
    /// Outputs one independent position per epoch (drawn as points, not a line).
    pub pointwise: bool,
    /// The platforms whose study tables run it when a profile names no methods.
    pub platforms: &'static [Platform],
    /// What `train` stores for it.
    pub fit: Fit,
    /// Runs it on a split.
    pub run: RunFn,
    /// Runs it on one IMU file.
    pub navigate: NavigateFn,
    /// Its `--config` keys with their defaults (a valid config file), given its id.
    pub show_config: fn(&str) -> Result<String>,
}

impl MethodInfo {
    /// Whether the study runs it on `platform` by default.
    pub fn runs_on(&self, platform: Platform) -> bool {
        self.platforms.contains(&platform)
    }
}

/// The built-in method `id`.
///
/// # Errors
/// An unknown id; the message lists the ids.
pub fn builtin(id: &str) -> Result<&'static MethodInfo> {
    match BUILTIN.iter().find(|m| m.id == id) {
        Some(m) => Ok(m),
        None => bail!("{}", unknown(id, &builtin_ids())),
    }
}

/// The built-in method whose display name is `display`.
pub fn by_display(display: &str) -> Option<&'static MethodInfo> {
    BUILTIN.iter().find(|m| m.display == display)
}

/// The ids of the built-in methods, in table order.
pub fn builtin_ids() -> Vec<&'static str> {
    BUILTIN.iter().map(|m| m.id).collect()
}

/// The help of `benchmark --methods`: every built-in id, the non-floors and floors apart.
pub fn methods_help() -> String {
    let of = |floor: bool| -> Vec<&str> {
        BUILTIN
            .iter()
            .filter(|m| (m.kind == Kind::Floor) == floor)
            .map(|m| m.id)
            .collect()
    };
    format!(
        "Comma-separated method ids: {} (default: those of the profile's tables for the dataset's platform; the floors {} always run; a profile's outside methods are ids too)",
        of(false).join(", "),
        of(true).join(", ")
    )
}

/// The help of `train --method`: what `train` fits for each id.
pub fn train_help() -> String {
    let with = |f: fn(&Fit) -> bool| -> String {
        BUILTIN
            .iter()
            .filter(|m| f(&m.fit))
            .map(|m| m.id)
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "The method: a network ({}; pidr-ekf trains its PiDR network), the windowed network ({}), a MoRPI gain ({}), or the training GT of a floor ({})",
        with(|f| matches!(f, Fit::Network(_))),
        with(|f| matches!(f, Fit::Window)),
        with(|f| matches!(f, Fit::MorpiGain(_))),
        with(|f| matches!(f, Fit::FloorGt)),
    )
}

/// The display names of the floors, in table order.
pub fn floor_names() -> Vec<&'static str> {
    BUILTIN
        .iter()
        .filter(|m| m.kind == Kind::Floor)
        .map(|m| m.display)
        .collect()
}

/// Whether a display name is a floor's.
pub fn is_floor(display: &str) -> bool {
    by_display(display).is_some_and(|m| m.kind == Kind::Floor)
}

/// Whether a display name is a pointwise network's (drawn as points).
pub fn is_pointwise(display: &str) -> bool {
    by_display(display).is_some_and(|m| m.pointwise)
}

/// The paper's row name of a display name.
pub fn paper_row(display: &str) -> Option<&'static str> {
    by_display(display).and_then(|m| m.paper_row)
}

/// The colour of a series named for a method: by display name or id, or a display name
/// followed by a space and more (`"PiDR rosbot [R1,R4]"`, one training of PiDR). `None` for
/// other names (outside methods among them): the figure gives those a colour derived from
/// the name.
pub fn colour_of(series: &str) -> Option<Rgb> {
    if series == names::INS_REFERENCE {
        return Some(builtin::REFERENCE_COLOUR);
    }
    BUILTIN
        .iter()
        .find(|m| m.display == series || m.id == series)
        .or_else(|| {
            BUILTIN
                .iter()
                .filter(|m| {
                    series
                        .strip_prefix(m.display)
                        .is_some_and(|rest| rest.starts_with(' '))
                })
                .max_by_key(|m| m.display.len())
        })
        .map(|m| m.colour)
}

/// The command-line values of the built-in methods `keep` accepts, each with its kind and
/// summary for `--help`.
pub fn id_parser(keep: fn(&MethodInfo) -> bool) -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(BUILTIN.iter().filter(|m| keep(m)).map(|m| {
        clap::builder::PossibleValue::new(m.id).help(format!("{}: {}", m.kind.label(), m.summary))
    }))
}

/// The error message of an unknown id.
fn unknown(id: &str, ids: &[&str]) -> String {
    let hint = if id == "ins" {
        " (the INS is ins-2d on a ground robot, ins-3d on the full Earth model)"
    } else {
        ""
    };
    format!("unknown method '{id}'{hint}; methods: {}", ids.join(", "))
}

/// One method of a registry: built-in or outside.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Id.
    pub id: String,
    /// Display name.
    pub display: String,
    /// Kind.
    pub kind: Kind,
    /// The built-in method, `None` for an outside one.
    pub builtin: Option<&'static MethodInfo>,
}

/// The built-in methods and a profile's outside methods.
#[derive(Debug, Clone)]
pub struct Registry {
    entries: Vec<Entry>,
}

impl Registry {
    /// The built-in methods and `externals` (after them, in profile order).
    ///
    /// # Errors
    /// An outside method whose id or display name is a built-in's.
    pub fn new(externals: &[crate::external::External]) -> Result<Self> {
        let mut entries: Vec<Entry> = BUILTIN
            .iter()
            .map(|m| Entry {
                id: m.id.into(),
                display: m.display.into(),
                kind: m.kind,
                builtin: Some(m),
            })
            .collect();
        for e in externals {
            if entries.iter().any(|x| x.id == e.id || x.display == e.name) {
                bail!(
                    "[[external]] '{}' ('{}') takes the id or name of a built-in method; built-in ids: {}",
                    e.id,
                    e.name,
                    builtin_ids().join(", ")
                );
            }
            entries.push(Entry {
                id: e.id.clone(),
                display: e.name.clone(),
                kind: Kind::External,
                builtin: None,
            });
        }
        Ok(Self { entries })
    }

    /// Every method, in table order.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// Every id.
    pub fn ids(&self) -> Vec<&str> {
        self.entries.iter().map(|e| e.id.as_str()).collect()
    }

    /// The method `id`.
    ///
    /// # Errors
    /// An unknown id; the message lists the ids.
    pub fn get(&self, id: &str) -> Result<&Entry> {
        match self.entries.iter().find(|e| e.id == id) {
            Some(e) => Ok(e),
            None => bail!("{}", unknown(id, &self.ids())),
        }
    }

    /// Checks a list of ids (each known, none twice); `what` names the list in the message.
    ///
    /// # Errors
    /// An unknown or repeated id.
    pub fn check_ids(&self, ids: &[String], what: &str) -> Result<()> {
        for (k, id) in ids.iter().enumerate() {
            if let Err(e) = self.get(id) {
                bail!("{what}: {e}");
            }
            if ids[..k].contains(id) {
                bail!("{what}: method '{id}' is listed twice");
            }
        }
        Ok(())
    }

    /// The ids a study table on `platform` runs when nothing is named: the floors, the
    /// built-ins made for the platform, every outside method.
    pub fn defaults(&self, platform: Platform) -> Vec<String> {
        self.entries
            .iter()
            .filter(|e| e.builtin.is_none_or(|m| m.runs_on(platform)))
            .map(|e| e.id.clone())
            .collect()
    }

    /// `ids` with the floors added where missing, in registry order: a table always carries
    /// its floors.
    pub fn with_floors(&self, ids: &[String]) -> Vec<String> {
        self.entries
            .iter()
            .filter(|e| e.kind == Kind::Floor || ids.contains(&e.id))
            .map(|e| e.id.clone())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_and_display_names_are_unique_and_every_method_has_a_colour() {
        for (k, m) in BUILTIN.iter().enumerate() {
            for o in &BUILTIN[..k] {
                assert_ne!(m.id, o.id);
                assert_ne!(m.display, o.display);
                assert_ne!(m.colour, o.colour, "{} and {}", m.id, o.id);
            }
            assert!(!m.display.is_empty() && !m.summary.is_empty(), "{}", m.id);
            assert_eq!(colour_of(m.display), Some(m.colour));
            assert_eq!(colour_of(m.id), Some(m.colour));
            assert!(
                m.id.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{}",
                m.id
            );
        }
    }

    #[test]
    fn a_training_label_takes_its_method_colour() {
        assert_eq!(
            colour_of("PiDR-EKF auv [T1]"),
            Some(builtin(names::PIDR_EKF_ID).unwrap().colour)
        );
        assert_eq!(
            colour_of("PiDR rosbot [R1,R4]"),
            builtin("pidr").ok().map(|m| m.colour)
        );
        assert_eq!(colour_of("PiDRx"), None);
        assert_eq!(colour_of("my-net"), None);
    }

    #[test]
    fn an_unknown_id_lists_the_ids_and_ins_points_to_both() {
        let e = builtin("ins").unwrap_err().to_string();
        assert!(e.contains("ins-2d") && e.contains("ins-3d") && e.contains("pidr-ekf"));
        let r = Registry::new(&[]).unwrap();
        let e = r
            .check_ids(&["pidr".into(), "pidr".into()], "methods")
            .unwrap_err()
            .to_string();
        assert!(e.contains("twice"), "{e}");
    }

    #[test]
    fn defaults_follow_the_platforms_and_tables_keep_their_floors() {
        let r = Registry::new(&[]).unwrap();
        let robot = r.defaults(Platform::Robot);
        let auv = r.defaults(Platform::Auv);
        assert!(robot.contains(&"ins-2d".into()) && robot.contains(&"ekf-nhc".into()));
        assert!(!robot.contains(&"ins-3d".into()));
        assert!(auv.contains(&"ins-3d".into()) && !auv.contains(&"ekf-nhc".into()));
        let t = r.with_floors(&["pidr".into()]);
        assert_eq!(t, ["stay-at-start", "train-mean", "motion-prior", "pidr"]);
    }
}
