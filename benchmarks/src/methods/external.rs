//! Outside methods: a navigation method run as a command (any language), declared in a profile:
//!
//! ```toml
//! [[external]]
//! id = "gyro-dr"                       # letters, digits, '-', '_'
//! name = "gyro DR (Python)"            # display name in tables and figures (default: id)
//! navigate = ["python3", "examples/external/gyro_dr.py", "navigate", "--imu", "{imu}",
//!             "--gt0", "{gt}", "--model", "{model_dir}", "--out", "{out}"]
//! train = ["python3", "examples/external/gyro_dr.py", "train", "--list", "{train_list}",
//!          "--model", "{model_dir}"]  # optional
//! timeout_s = 600                      # per command
//! ```
//!
//! Placeholders (an unknown `{...}` is an error):
//!
//! | placeholder | value |
//! |---|---|
//! | `{imu}` | the test trajectory's IMU CSV (`t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps`, body forward-right-down) |
//! | `{gt}` | the GT the method may see: the first GT sample only (truth schema, one row), as every method in the study starts from it |
//! | `{out}` | where the method writes its estimate: `t_s,north_m,east_m,down_m` at least (the truth schema's other columns optional) |
//! | `{train_list}` | a CSV `name,imu,gt` of the training trajectories (their IMU files and full GT) |
//! | `{model_dir}` | a folder the train command fills and the navigate command reads (empty without a train command) |
//! | `{seed}` | the master seed of the trainings (`--seed`; in a sweep, the run point's seed) |
//! | `{name}` | the trajectory's name |
//!
//! The suite checks the exit code and the output's schema, scores the estimate like a built-in
//! method, and keeps a failure (non-zero exit, timeout, a missing or malformed output) as a
//! failed cell whose reason carries the command's last stderr lines.

use crate::vocabulary::evaluation::{score, Evaluation};
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The placeholders a command may use.
pub const PLACEHOLDERS: [&str; 7] = [
    "{imu}",
    "{gt}",
    "{out}",
    "{train_list}",
    "{model_dir}",
    "{seed}",
    "{name}",
];

/// Lines of stderr kept in a failure's reason.
const STDERR_LINES: usize = 5;

fn default_timeout() -> f64 {
    600.0
}

/// One `[[external]]` entry as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalSpec {
    /// Method id.
    pub id: String,
    /// Display name (default: the id).
    #[serde(default)]
    pub name: Option<String>,
    /// The navigate command (program and arguments).
    pub navigate: Vec<String>,
    /// The train command, if the method learns.
    #[serde(default)]
    pub train: Option<Vec<String>>,
    /// Time limit of each command \[s\].
    #[serde(default = "default_timeout")]
    pub timeout_s: f64,
}

/// A checked outside method.
#[derive(Debug, Clone, PartialEq)]
pub struct External {
    /// Method id.
    pub(crate) id: String,
    /// Display name.
    pub(crate) name: String,
    navigate: Vec<String>,
    train: Option<Vec<String>>,
    timeout: Duration,
}

fn check_command(id: &str, what: &str, argv: &[String]) -> Result<()> {
    if argv.is_empty() {
        bail!("external '{id}': `{what}` is empty; give the program and its arguments");
    }
    for a in argv {
        let mut rest = a.as_str();
        while let Some(i) = rest.find('{') {
            let Some(j) = rest[i..].find('}') else {
                break;
            };
            let p = &rest[i..i + j + 1];
            if !PLACEHOLDERS.contains(&p) {
                bail!(
                    "external '{id}': `{what}` uses the unknown placeholder {p}; placeholders: {}",
                    PLACEHOLDERS.join(", ")
                );
            }
            rest = &rest[i + j + 1..];
        }
    }
    Ok(())
}

impl ExternalSpec {
    /// Checks the entry.
    ///
    /// # Errors
    /// A bad id, an empty command, an unknown placeholder, a timeout that is not positive.
    pub fn check(&self) -> Result<External> {
        let ok = !self.id.is_empty()
            && self
                .id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c));
        if !ok {
            bail!(
                "external id '{}': letters, digits, '-' and '_' only",
                self.id
            );
        }
        check_command(&self.id, "navigate", &self.navigate)?;
        if let Some(t) = &self.train {
            check_command(&self.id, "train", t)?;
        }
        if !(self.timeout_s.is_finite() && self.timeout_s > 0.0) {
            bail!(
                "external '{}': timeout_s = {}: a finite value > 0",
                self.id,
                self.timeout_s
            );
        }
        Ok(External {
            id: self.id.clone(),
            name: self.name.clone().unwrap_or_else(|| self.id.clone()),
            navigate: self.navigate.clone(),
            train: self.train.clone(),
            timeout: Duration::from_secs_f64(self.timeout_s),
        })
    }
}

/// The values of the placeholders of one command.
struct Values<'a> {
    imu: &'a str,
    gt: &'a str,
    out: &'a str,
    train_list: &'a str,
    model_dir: &'a str,
    seed: String,
    name: &'a str,
}

fn fill(argv: &[String], v: &Values<'_>) -> Vec<String> {
    argv.iter()
        .map(|a| {
            a.replace("{imu}", v.imu)
                .replace("{gt}", v.gt)
                .replace("{out}", v.out)
                .replace("{train_list}", v.train_list)
                .replace("{model_dir}", v.model_dir)
                .replace("{seed}", &v.seed)
                .replace("{name}", v.name)
        })
        .collect()
}

/// Runs `argv` with a time limit; stderr goes to `log`.
///
/// # Errors
/// A command that cannot start, exits non-zero or runs past the limit; the message carries the
/// last lines of its stderr.
fn run_command(argv: &[String], timeout: Duration, log: &Path) -> Result<()> {
    let err = std::fs::File::create(log).with_context(|| format!("creating {}", log.display()))?;
    let mut child = Command::new(&argv[0])
        .args(&argv[1..])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(err)
        .spawn()
        .with_context(|| format!("starting `{}`", argv.join(" ")))?;
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait()? {
            break Some(s);
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut text = String::new();
    if let Ok(mut f) = std::fs::File::open(log) {
        let _ = f.read_to_string(&mut text);
    }
    let tail: Vec<&str> = text.lines().rev().take(STDERR_LINES).collect();
    let tail: String = tail.into_iter().rev().collect::<Vec<_>>().join(" | ");
    let tail = if tail.is_empty() {
        "no stderr".to_string()
    } else {
        format!("stderr: {tail}")
    };
    match status {
        None => bail!(
            "timed out after {:.0} s: `{}` ({tail})",
            timeout.as_secs_f64(),
            argv.join(" ")
        ),
        Some(s) if !s.success() => bail!("exit status {s}: `{}` ({tail})", argv.join(" ")),
        Some(_) => Ok(()),
    }
}

fn path_str(p: &Path) -> Result<&str> {
    p.to_str()
        .with_context(|| format!("{}: a path that is not UTF-8", p.display()))
}

impl External {
    /// Trains the method on `train` into `model_dir` (created; left empty without a train
    /// command), with the files it needs under `work`.
    ///
    /// # Errors
    /// The train command's failure (stderr lines included), I/O.
    pub fn train(
        &self,
        train: &[TrajectoryRecord],
        seed: u64,
        work: &Path,
        model_dir: &Path,
    ) -> Result<()> {
        std::fs::create_dir_all(model_dir)?;
        let Some(argv) = &self.train else {
            return Ok(());
        };
        let data = work.join("train");
        std::fs::create_dir_all(&data)?;
        let mut list = String::from("name,imu,gt\n");
        for (k, r) in train.iter().enumerate() {
            let imu = data.join(format!("{k}-imu.csv"));
            let gt = data.join(format!("{k}-gt.csv"));
            sim::io::write_imu(&imu, &r.imu)?;
            sim::io::write_poses(&gt, &r.gt, false)?;
            list.push_str(&format!(
                "{},{},{}\n",
                r.name,
                path_str(&imu)?,
                path_str(&gt)?
            ));
        }
        let list_path = data.join("train_list.csv");
        std::fs::write(&list_path, list)?;
        let v = Values {
            imu: "",
            gt: "",
            out: "",
            train_list: path_str(&list_path)?,
            model_dir: path_str(model_dir)?,
            seed: seed.to_string(),
            name: "",
        };
        run_command(
            &fill(argv, &v),
            self.timeout,
            &work.join("train-stderr.txt"),
        )
        .with_context(|| format!("training external method {}", self.id))
    }

    /// Navigates `rec` with the method (model in `model_dir`), files under `work`.
    ///
    /// # Errors
    /// The command's failure (stderr lines included), a missing or malformed estimate (file,
    /// line and column named).
    pub fn navigate(
        &self,
        rec: &TrajectoryRecord,
        seed: u64,
        work: &Path,
        model_dir: &Path,
    ) -> Result<Vec<nav::PoseSample>> {
        std::fs::create_dir_all(work)?;
        let imu = work.join("imu.csv");
        let gt = work.join("gt0.csv");
        let out = work.join("estimate.csv");
        sim::io::write_imu(&imu, &rec.imu)?;
        sim::io::write_poses(&gt, &rec.gt[..1.min(rec.gt.len())], false)?;
        let v = Values {
            imu: path_str(&imu)?,
            gt: path_str(&gt)?,
            out: path_str(&out)?,
            train_list: "",
            model_dir: path_str(model_dir)?,
            seed: seed.to_string(),
            name: &rec.name,
        };
        run_command(
            &fill(&self.navigate, &v),
            self.timeout,
            &work.join("navigate-stderr.txt"),
        )?;
        if !out.is_file() {
            bail!(
                "the command exited 0 but wrote no estimate to {}",
                out.display()
            );
        }
        Ok(sim::io::read_positions(&out)?)
    }
}

impl External {
    /// Every test record navigated with the model `model` (from [`External::train`]; its
    /// error fails every cell) and scored, each run in the folder `work(record name)` gives;
    /// one result per record, a failure carrying the method's id.
    pub fn cells(
        &self,
        model: &Result<PathBuf>,
        test: &[TrajectoryRecord],
        seed: u64,
        mut work: impl FnMut(&str) -> Result<PathBuf>,
    ) -> Vec<Result<Evaluation>> {
        test.iter()
            .map(|rec| {
                let r = match model {
                    Ok(dir) => work(&rec.name)
                        .and_then(|w| self.navigate(rec, seed, &w, dir))
                        .and_then(|est| score(&self.name, rec, &est)),
                    Err(e) => Err(anyhow::anyhow!("{e:#}")),
                };
                r.with_context(|| format!("external method {}", self.id))
            })
            .collect()
    }
}

/// A fresh working folder for outside methods under the system's temporary folder (removed by
/// the caller).
///
/// # Errors
/// I/O.
pub fn work_root() -> Result<PathBuf> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!(
        "pidr-bench-external-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}
