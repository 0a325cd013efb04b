//! Command-line definition of `pidr-bench` (clap derive). Each subcommand's arguments map to
//! one function in [`crate::commands`].

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Simulation-and-benchmark suite for inertial dead reckoning (the PiDR study, re-done on
/// physically exact simulated IMU data).
#[derive(Debug, Parser)]
#[command(name = "pidr-bench", version, about, long_about = None)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (a TOML file or a built-in name) into truth, IMU and GT CSV files.
    Simulate(SimulateArgs),
    /// Run a navigation method on an IMU CSV file; writes the solution in the truth schema.
    Navigate(NavigateArgs),
    /// Compare an estimate with the truth: PRMSE, MATE, FDE, TDE as JSON and a one-line table.
    Evaluate(EvaluateArgs),
    /// Convert a trajectory CSV to another format (TUM).
    Export(ExportArgs),
    /// Fit a method on a dataset: train a network (PiDR, MoRPI-PINN, PiDR-EKF's PiDR, the
    /// windowed network of PiDR-window-EKF), fit MoRPI-A's or MoRPI-G's gain, or store a floor's
    /// training GT (train-mean, motion-prior).
    Train(TrainArgs),
    /// Reproduce the paper's study end to end and write a report directory.
    Reproduce(ReproduceArgs),
    /// Run a Monte Carlo sweep described by a TOML spec.
    Sweep(SweepArgs),
    /// Merge the outputs of sharded sweeps.
    Merge(MergeArgs),
    /// Re-render a report from stored results without recomputing (a study, a benchmark or a
    /// sweep).
    Report(ReportArgs),
    /// Benchmark methods on a dataset folder (`dataset.toml`): train and fit on its training
    /// split, score on its test split beside the floors, write tables, figures and a report.
    Benchmark(BenchmarkArgs),
    /// Import vendor IMU and reference logs into a dataset folder, with a column map.
    Import(ImportArgs),
}

/// Arguments of `import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// Column map TOML (columns, units, axes, time alignment; see `benchmarks/maps/xsens-dot.toml`).
    #[arg(long)]
    pub map: PathBuf,
    /// A recording `NAME=IMU.csv,REFERENCE.csv` (repeatable); NAME becomes its folder. Two
    /// IMUs of one run are two recordings that share the reference file.
    #[arg(long, required = true)]
    pub recording: Vec<String>,
    /// The reference's time offset of one recording, `NAME=SECONDS` or `NAME=auto`
    /// (repeatable; each IMU has its own clock): overrides the map's `time_offset_s` for it.
    #[arg(long)]
    pub offset: Vec<String>,
    /// `robot` or `auv`: how the dataset is scored (horizontal or 3D errors).
    #[arg(long, value_parser = ["robot", "auv"])]
    pub platform: String,
    /// Dataset name in `dataset.toml`.
    #[arg(long, default_value = "imported")]
    pub name: String,
    /// Training recordings of the split (default: all).
    #[arg(long, value_delimiter = ',')]
    pub train: Vec<String>,
    /// Test recordings of the split (default: all).
    #[arg(long, value_delimiter = ',')]
    pub test: Vec<String>,
    /// Output dataset folder: new, empty, or an earlier `import` output (with --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an earlier output of this command (only the files its manifest lists).
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `benchmark`.
#[derive(Debug, Args)]
pub struct BenchmarkArgs {
    /// Dataset folder with `dataset.toml` (from `simulate --dataset`, or a recording in the
    /// same layout).
    #[arg(long)]
    pub dataset: PathBuf,
    /// Method ids (see `benchmark --help`).
    #[arg(long, value_delimiter = ',', help = crate::registry::methods_help())]
    pub methods: Vec<String>,
    /// Split name in `dataset.toml` (default: the first).
    #[arg(long)]
    pub split: Option<String>,
    /// Profile: `quick`, `paper`, or a path to a profile TOML (training and baselines settings).
    #[arg(long, default_value = "quick")]
    pub profile: String,
    /// Master seed of the trainings (initialisation, batching, collocation draws, dropout) and
    /// the `{seed}` of outside methods.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output report directory: new, empty, or an earlier `benchmark` output (with --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an earlier output of this command (only the files its manifest lists).
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scenario TOML file or built-in scenario name (see --list).
    #[arg(long, required_unless_present_any = ["list", "dataset"], conflicts_with = "dataset")]
    pub scenario: Option<String>,
    /// Built-in dataset to write whole (see --list): one folder per trajectory, named as in
    /// the report's tables, and `dataset.toml` (splits, IMUs, rates, run); exactly the data
    /// `reproduce --run N` uses.
    #[arg(long)]
    pub dataset: Option<String>,
    /// Master seed: replaces the master seed of the scenario (of every scenario of a
    /// --dataset); default, each scenario's own.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Monte Carlo run index: which realisation of the scenario's random draws (environment,
    /// IMU errors, GT noise) is written; default 0 with --scenario, 1 with --dataset (the run
    /// `reproduce` uses by default).
    #[arg(long)]
    pub run: Option<u64>,
    /// Output directory: new, empty, or an earlier `simulate` output (with --force).
    #[arg(long, required_unless_present = "list")]
    pub out: Option<PathBuf>,
    /// Replace an earlier output of this command (only the files its manifest lists).
    #[arg(long)]
    pub force: bool,
    /// Also write the error-free IMU of each sensor (`imu-<name>-ideal.csv`).
    #[arg(long)]
    pub ideal: bool,
    /// List the built-in scenarios, datasets and IMU presets and exit.
    #[arg(long)]
    pub list: bool,
}

/// Arguments of `navigate`.
#[derive(Debug, Args)]
pub struct NavigateArgs {
    /// The method: an id of the method registry (the README's "Methods" table).
    #[arg(long, value_parser = crate::registry::id_parser(|_| true))]
    pub method: String,
    /// IMU CSV file (t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps).
    #[arg(long, required_unless_present = "show_config")]
    pub imu: Option<PathBuf>,
    /// Ground-truth CSV (truth schema); its first sample initialises the navigator.
    #[arg(long, required_unless_present = "show_config")]
    pub gt: Option<PathBuf>,
    /// Method configuration (TOML). Keys per method (print them with their defaults with
    /// --show-config; docs/methods.md documents each): ins-2d, ins-3d, morpi-a, morpi-g,
    /// ekf-nhc take a baselines config with one table per method (`[ins-2d]`: calibration;
    /// `[ins-3d]`: mechanization, origin_*, calibration; `[morpi-a]`/`[morpi-g]`: peak
    /// thresholds, heading, turn_threshold_deg, gain; `[ekf-nhc]`: filter, nhc, zupt); pidr-ekf
    /// takes `[filter]`, update_rate_hz, the measurement-noise factor and R overrides; pidr,
    /// morpi-pinn and the floors take none (the model holds the network).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Print the method's configuration keys with their default values (a valid --config
    /// file) and exit.
    #[arg(long)]
    pub show_config: bool,
    /// Trained model directory (PiDR, PiDR-EKF, MoRPI-PINN), a fitted MoRPI gain (morpi-a,
    /// morpi-g) or a floor's training GT (train-mean, motion-prior), from `pidr-bench train`.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Output CSV (truth schema).
    #[arg(long, required_unless_present = "show_config")]
    pub out: Option<PathBuf>,
    /// Replace an existing output file (never one of the inputs).
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Estimated trajectory CSV: `t_s,north_m,east_m,down_m` at least (the truth schema's
    /// velocity and attitude columns are optional; the metrics use positions only).
    #[arg(long)]
    pub estimate: PathBuf,
    /// Truth or GT CSV (truth schema).
    #[arg(long)]
    pub truth: PathBuf,
    /// Horizontal (north, east) errors only, as for the ground robot.
    #[arg(long)]
    pub planar: bool,
    /// Score an estimate that does not span the reference on the epochs it covers (the JSON's
    /// `coverage` says how many); without it such an estimate is an error.
    #[arg(long)]
    pub allow_partial: bool,
    /// Window of the relative trajectory error RTE \[s\] (RoNIN's one minute by default; a run
    /// shorter than the window has its whole-run drift scaled to the window).
    #[arg(long, default_value_t = baselines::metrics::RTE_WINDOW_S)]
    pub rte_window_s: f64,
}

/// Export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// TUM RGB-D format: `timestamp tx ty tz qx qy qz qw`.
    Tum,
}

/// Arguments of `export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Output format.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Input trajectory CSV (truth schema).
    #[arg(long = "in")]
    pub input: PathBuf,
    /// Output file.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output file (never one of the inputs).
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The method (see `train --help`).
    #[arg(long, help = crate::registry::train_help(), value_parser = crate::registry::id_parser(|m| m.fit != crate::registry::Fit::Nothing))]
    pub method: String,
    /// Built-in dataset name (rosbot, rosbot-reruns, auv, auv-template, or one of them with -vib), a dataset folder
    /// written by `simulate --dataset` (with `dataset.toml`; --train names trajectories), or a
    /// run folder written by `simulate --scenario` (--train names IMUs).
    #[arg(long)]
    pub dataset: String,
    /// Comma-separated training trajectories (default: the paper's split).
    #[arg(long, value_delimiter = ',')]
    pub train: Vec<String>,
    /// Training configuration TOML (defaults: the paper's); for morpi-a / morpi-g a baselines
    /// config (its `[morpi-a]` / `[morpi-g]` tables).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Master seed of the training (initialisation, batching, collocation draws, dropout).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Monte Carlo run of a built-in dataset (as `reproduce --run`); only with a built-in
    /// dataset name.
    #[arg(long, default_value_t = 1)]
    pub run: u64,
    /// Output model directory: new, empty, or an earlier `train` output (with --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an earlier output of this command (only the files its manifest lists).
    #[arg(long)]
    pub force: bool,
}

/// Parts of the study `reproduce` can be restricted to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Part {
    /// Mobile-robot table.
    Rosbot,
    /// AUV Set-1 table.
    Auv,
    /// AUV cross-validation Sets 1-3.
    Crossval,
    /// Ablation on AUV Set-1.
    Ablation,
    /// Paper protocol vs unseen-path protocol, and the dataset variants.
    Protocols,
    /// The Monte Carlo consistency test of every filter (the runs of the profile's `[consistency]`).
    Consistency,
}

/// Arguments of `reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Run only this part (repeatable); default: everything.
    #[arg(long, value_enum)]
    pub only: Vec<Part>,
    /// Profile: `quick`, `paper`, or a path to a profile TOML.
    #[arg(long, default_value = "quick")]
    pub profile: String,
    /// Master seed of the study's trainings (initialisation, batching, collocation draws,
    /// dropout) and the `{seed}` of outside methods.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Monte Carlo run index of every dataset: which realisation of each scenario's random
    /// draws (environment, IMU errors, GT noise) the study uses; every scenario keeps its own
    /// master seed.
    #[arg(long, default_value_t = 1)]
    pub run: u64,
    /// Output report directory: new, empty, or an earlier `reproduce` output (continued).
    #[arg(long, default_value = "pidr-report")]
    pub out: PathBuf,
    /// Worker threads for the parallel parts (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Arguments of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep spec TOML.
    #[arg(long)]
    pub spec: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Resume an interrupted sweep in --out, redoing nothing that finished.
    #[arg(long)]
    pub resume: bool,
    /// Run only the K-th of N disjoint slices (1-based), e.g. 3/16.
    #[arg(long)]
    pub shard: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Profile for training settings: `quick`, `paper`, or a TOML path.
    #[arg(long, default_value = "quick")]
    pub profile: String,
}

/// Arguments of `merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output directory of the merged sweep.
    #[arg(long)]
    pub out: PathBuf,
    /// Shard output directories.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

/// Arguments of `report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A results directory written by `reproduce` (its `results/` folder or the report dir).
    #[arg(long)]
    pub results: PathBuf,
    /// Output report directory: new, empty, or an earlier `report` output (with --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an earlier output of this command (only the files its manifest lists).
    #[arg(long)]
    pub force: bool,
}
