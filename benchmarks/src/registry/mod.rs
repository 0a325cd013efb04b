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
//! Adding a built-in method: the algorithm in its crate, one file in `crate::methods` with its
//! row and adapter functions, and the row's line in [`BUILTIN`]. Nothing else lists methods.
//! The registry stands on `crate::methods` and `crate::vocabulary`; nothing below imports it.
//!
//! The metrics are [`METRICS`] (see [`metrics`]).

mod builtin;
pub mod metrics;

pub use builtin::BUILTIN;
pub use metrics::{metric, Metric, METRICS};

pub use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateFn, NavigateInput, RunFn, Split, TrainFn,
    TrainRequest,
};
pub use crate::vocabulary::names;

use anyhow::{bail, Result};
use reports::Rgb;
use sim::datasets::Platform;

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
    pub fn new(externals: &[crate::methods::external::External]) -> Result<Self> {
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
    fn a_method_trains_exactly_when_it_has_a_fit_and_the_floors_agree() {
        for m in BUILTIN {
            assert_eq!(m.train.is_some(), m.fit != Fit::Nothing, "{}", m.id);
        }
        assert_eq!(floor_names(), crate::methods::floors::FLOORS);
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
