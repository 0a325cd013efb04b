//! Profiles of `reproduce` and `sweep`: data files (`benchmarks/profiles/*.toml`) holding the
//! training configuration of each learned method and the baselines' configuration.

use anyhow::{Context, Result};
use serde::Deserialize;
use std::path::Path;

const QUICK: &str = include_str!("../../profiles/quick.toml");
const PAPER: &str = include_str!("../../profiles/paper.toml");

/// A profile file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSpec {
    /// Profile name.
    pub name: String,
    /// One line on what it is for.
    pub description: String,
    /// PiDR training configuration.
    #[serde(default)]
    pub pidr: pidr::PidrSpec,
    /// MoRPI-PINN training configuration.
    #[serde(default)]
    pub morpi_pinn: pidr::PidrSpec,
    /// Baselines configuration.
    #[serde(default)]
    pub baselines: baselines::BaselinesSpec,
    /// PiDR-EKF configuration.
    #[serde(default)]
    pub pidr_ekf: pidr::PidrEkfSpec,
    /// The windowed network's configuration (`pidr-window-ekf`).
    #[serde(default)]
    pub window: pidr::window::WindowSpec,
    /// Which dataset variant each platform's parts use.
    #[serde(default)]
    pub datasets: DatasetsSpec,
    /// Outside methods run as commands (see [`crate::methods::external`]).
    #[serde(default)]
    pub external: Vec<crate::methods::external::ExternalSpec>,
    /// The methods of the study's tables, per platform (registry ids).
    #[serde(default)]
    pub methods: MethodsSpec,
    /// The Monte Carlo consistency test (part `consistency`).
    #[serde(default)]
    pub consistency: ConsistencySpec,
}

/// The `[consistency]` section: the Monte Carlo consistency test of every filter (part
/// `consistency`, `experiments::consistency`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConsistencySpec {
    /// Independent runs per trajectory (M; runs `--run`, `--run` + 1, ...), at least 2.
    pub runs: usize,
    /// Epochs before this time since the start are not tested \[s\] (the filter's initial
    /// transient).
    pub settle_s: f64,
}

impl Default for ConsistencySpec {
    fn default() -> Self {
        Self {
            runs: 20,
            settle_s: 10.0,
        }
    }
}

impl ConsistencySpec {
    /// Checks the ranges.
    ///
    /// # Errors
    /// Fewer than 2 runs, more than 1000, or a negative or non-finite settling time, naming
    /// the field.
    pub fn check(self) -> Result<Self> {
        anyhow::ensure!(
            (2..=1000).contains(&self.runs),
            "consistency.runs = {}: allowed values are 2 to 1000",
            self.runs
        );
        anyhow::ensure!(
            self.settle_s.is_finite() && self.settle_s >= 0.0,
            "consistency.settle_s = {}: must be a finite number of seconds >= 0",
            self.settle_s
        );
        Ok(self)
    }
}

/// The `[methods]` section: the registry ids the study's method tables (main tables and the
/// protocols' groups) run on each platform. Default: the built-in methods made for the
/// platform (`crate::registry::MethodInfo::platforms`) and every outside method. The floors
/// run in every table whether listed or not.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MethodsSpec {
    /// Robot tables.
    pub robot: Option<Vec<String>>,
    /// AUV tables.
    pub auv: Option<Vec<String>>,
}

/// The `[datasets]` section: the built-in dataset behind the robot parts and the AUV parts
/// (main tables, cross-validation, ablation, and the protocols' paper-protocol columns).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetsSpec {
    /// Robot dataset (`rosbot` or `rosbot-reruns`; default `rosbot`).
    pub robot: Option<String>,
    /// AUV dataset (`auv` or `auv-template`; default `auv`).
    pub auv: Option<String>,
}

/// The validated `[datasets]` section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Datasets {
    /// Robot dataset.
    pub(crate) robot: String,
    /// AUV dataset.
    pub(crate) auv: String,
}

impl DatasetsSpec {
    /// Checks that each name is a built-in dataset of the right platform.
    ///
    /// # Errors
    /// An unknown name or one of the other platform, naming the field and the allowed values.
    pub fn check(&self) -> Result<Datasets> {
        let pick = |field: &str, v: &Option<String>, default: &str, platform| -> Result<String> {
            let name = v.clone().unwrap_or_else(|| default.to_string());
            let allowed: Vec<&str> = sim::datasets::dataset_names()
                .into_iter()
                .filter(|n| sim::datasets::dataset(n).is_ok_and(|d| d.platform == platform))
                .collect();
            if !allowed.contains(&name.as_str()) {
                anyhow::bail!(
                    "datasets.{field} = '{name}': allowed values are {}",
                    allowed.join(", ")
                );
            }
            Ok(name)
        };
        Ok(Datasets {
            robot: pick(
                "robot",
                &self.robot,
                "rosbot",
                sim::datasets::Platform::Robot,
            )?,
            auv: pick("auv", &self.auv, "auv", sim::datasets::Platform::Auv)?,
        })
    }
}

/// A validated profile.
#[derive(Debug, Clone)]
pub struct Profile {
    /// Profile name.
    pub(crate) name: String,
    /// Description.
    pub(crate) description: String,
    /// PiDR training configuration.
    pub(crate) pidr: pidr::PidrConfig,
    /// MoRPI-PINN training configuration.
    pub(crate) morpi_pinn: pidr::PidrConfig,
    /// Baselines configuration.
    pub(crate) baselines: baselines::BaselinesConfig,
    /// PiDR-EKF configuration (the filter's mechanization and IMU noise are set per
    /// recording, see `methods::pidr_ekf::pidr_ekf_config`).
    pub(crate) pidr_ekf: pidr::PidrEkfConfig,
    /// The windowed network's configuration (seeded by the study).
    pub(crate) window: pidr::window::WindowConfig,
    /// The PiDR section as written (the ablation variants start from it).
    pidr_spec: pidr::PidrSpec,
    /// The dataset variant of each platform.
    pub(crate) datasets: Datasets,
    /// Outside methods, scored beside the built-in ones in every group.
    pub(crate) externals: Vec<crate::methods::external::External>,
    /// The built-in and outside methods.
    pub(crate) registry: crate::registry::Registry,
    /// The ids of the robot tables' methods, floors first, in registry order.
    pub(crate) robot_methods: Vec<String>,
    /// The ids of the AUV tables' methods.
    pub(crate) auv_methods: Vec<String>,
    /// The Monte Carlo consistency test's settings.
    pub(crate) consistency: ConsistencySpec,
    /// The profile file's text (hashed into the manifest).
    pub(crate) text: String,
}

impl Profile {
    /// Loads `quick`, `paper`, or a profile TOML file.
    ///
    /// # Errors
    /// An unknown name, a file that does not parse, or a section that does not validate; the
    /// message names the file and the field.
    pub fn load(name_or_path: &str) -> Result<Self> {
        let (text, origin) = match name_or_path {
            "quick" => (QUICK.to_string(), "<built-in profile quick>".to_string()),
            "paper" => (PAPER.to_string(), "<built-in profile paper>".to_string()),
            p => {
                let path = Path::new(p);
                if !path.exists() {
                    anyhow::bail!(
                        "unknown profile '{p}': use quick, paper, or the path of a profile TOML file"
                    );
                }
                (
                    std::fs::read_to_string(path)
                        .with_context(|| format!("reading profile {}", path.display()))?,
                    path.display().to_string(),
                )
            }
        };
        Self::parse(&text, &origin)
    }

    /// Parses and validates profile text.
    ///
    /// # Errors
    /// As [`Profile::load`].
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let spec: ProfileSpec =
            toml::from_str(text).with_context(|| format!("{origin}: invalid profile"))?;
        // the study seeds every training with `--seed`: a seed here would be overridden, so
        // it is refused rather than ignored
        for (section, spec) in [("pidr", &spec.pidr), ("morpi_pinn", &spec.morpi_pinn)] {
            if spec.training.seed.is_some() {
                anyhow::bail!(
                    "{origin}: [{section}.training] seed: the study's trainings are seeded by the command's --seed (default 1); remove it from the profile"
                );
            }
        }
        let pidr = spec
            .pidr
            .check()
            .with_context(|| format!("{origin}: section [pidr]"))?;
        let morpi_pinn = spec
            .morpi_pinn
            .check()
            .with_context(|| format!("{origin}: section [morpi_pinn]"))?;
        let baselines = spec
            .baselines
            .validate()
            .with_context(|| format!("{origin}: section [baselines]"))?;
        let pidr_ekf = spec
            .pidr_ekf
            .validate()
            .with_context(|| format!("{origin}: section [pidr_ekf]"))?;
        let window = spec
            .window
            .check()
            .with_context(|| format!("{origin}: section [window]"))?;
        let externals = {
            let mut v: Vec<crate::methods::external::External> = Vec::new();
            for e in &spec.external {
                let x = e
                    .check()
                    .with_context(|| format!("{origin}: [[external]]"))?;
                if v.iter().any(|o| o.id == x.id || o.name == x.name) {
                    anyhow::bail!("{origin}: [[external]] id '{}' is used twice", x.id);
                }
                v.push(x);
            }
            v
        };
        let registry = crate::registry::Registry::new(&externals)
            .with_context(|| format!("{origin}: [[external]]"))?;
        let methods_of =
            |field: &str, list: &Option<Vec<String>>, platform| -> Result<Vec<String>> {
                match list {
                    Some(ids) => {
                        registry.check_ids(ids, &format!("{origin}: methods.{field}"))?;
                        Ok(registry.with_floors(ids))
                    }
                    None => Ok(registry.defaults(platform)),
                }
            };
        let robot_methods =
            methods_of("robot", &spec.methods.robot, sim::datasets::Platform::Robot)?;
        let auv_methods = methods_of("auv", &spec.methods.auv, sim::datasets::Platform::Auv)?;
        Ok(Self {
            name: spec.name,
            description: spec.description,
            pidr,
            morpi_pinn,
            baselines,
            pidr_ekf,
            window,
            pidr_spec: spec.pidr.clone(),
            datasets: spec
                .datasets
                .check()
                .with_context(|| format!("{origin}: section [datasets]"))?,
            externals,
            registry,
            robot_methods,
            auv_methods,
            consistency: spec
                .consistency
                .check()
                .with_context(|| format!("{origin}: section [consistency]"))?,
            text: text.to_string(),
        })
    }

    /// The ids of the methods of `platform`'s tables (floors first, in registry order).
    pub fn methods(&self, platform: sim::datasets::Platform) -> &[String] {
        match platform {
            sim::datasets::Platform::Robot => &self.robot_methods,
            sim::datasets::Platform::Auv => &self.auv_methods,
        }
    }

    /// The PiDR configuration of an ablation variant: the profile's PiDR settings with the
    /// variant's loss preset.
    ///
    /// # Errors
    /// A configuration that does not validate.
    pub fn pidr_variant(&self, variant: pidr::Variant) -> Result<pidr::PidrConfig> {
        let mut spec = self.pidr_spec.clone();
        spec.variant = Some(variant);
        Ok(spec.check()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_profiles_validate() {
        for p in ["quick", "paper"] {
            let prof = Profile::load(p).unwrap();
            assert_eq!(prof.name, p);
        }
    }

    #[test]
    fn datasets_default_to_the_paper_stand_ins_and_reject_the_other_platform() {
        let p = Profile::load("quick").unwrap();
        assert_eq!(
            (p.datasets.robot.as_str(), p.datasets.auv.as_str()),
            ("rosbot", "auv")
        );
        let ok = Profile::parse(
            "name='x'\ndescription='y'\n[datasets]\nauv = 'auv-template'\nrobot = 'rosbot-reruns'\n",
            "t.toml",
        )
        .unwrap();
        assert_eq!(ok.datasets.auv, "auv-template");
        for (text, allowed) in [
            ("auv = 'rosbot'", "auv, auv-template"),
            ("robot = 'robot'", "rosbot, rosbot-reruns"),
        ] {
            let e = Profile::parse(
                &format!("name='x'\ndescription='y'\n[datasets]\n{text}\n"),
                "t.toml",
            )
            .unwrap_err();
            let msg = format!("{e:#}");
            assert!(msg.contains("[datasets]") && msg.contains(allowed), "{msg}");
        }
    }

    #[test]
    fn every_registry_id_is_accepted_in_a_profile_and_floors_are_always_run() {
        let ids = crate::registry::builtin_ids()
            .iter()
            .map(|i| format!("'{i}'"))
            .collect::<Vec<_>>()
            .join(", ");
        let p = Profile::parse(
            &format!("name='x'\ndescription='y'\n[methods]\nrobot = [{ids}]\nauv = ['pidr']\n"),
            "t.toml",
        )
        .unwrap();
        assert_eq!(p.robot_methods, crate::registry::builtin_ids());
        assert_eq!(
            p.auv_methods,
            ["stay-at-start", "train-mean", "motion-prior", "pidr"]
        );
        let e = Profile::parse(
            "name='x'\ndescription='y'\n[methods]\nauv = ['ins']\n",
            "t.toml",
        )
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("methods.auv") && msg.contains("ins-3d"),
            "{msg}"
        );
    }

    #[test]
    fn a_training_seed_in_a_profile_is_refused_not_overridden() {
        let e = Profile::parse(
            "name='x'\ndescription='y'\n[morpi_pinn.training]\nseed = 4\n",
            "t.toml",
        )
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("[morpi_pinn.training] seed") && msg.contains("--seed"),
            "{msg}"
        );
    }

    #[test]
    fn unknown_field_is_named() {
        let e = Profile::parse("name='x'\ndescription='y'\nbogus=1\n", "t.toml").unwrap_err();
        assert!(format!("{e:#}").contains("bogus"), "{e:#}");
    }

    #[test]
    fn bad_pidr_field_names_the_line_or_the_section() {
        // a value of the wrong type: the file's line and the field
        let e = Profile::parse(
            "name='x'\ndescription='y'\n[pidr.training]\nmax_epochs = -3\n",
            "t.toml",
        )
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("t.toml") && msg.contains("line 4") && msg.contains("max_epochs"),
            "{msg}"
        );
        // a value out of range: the section and the field
        let e = Profile::parse(
            "name='x'\ndescription='y'\n[pidr.network]\nhidden_width = 0\n",
            "t.toml",
        )
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("[pidr]") && msg.contains("hidden_width"),
            "{msg}"
        );
    }
}
