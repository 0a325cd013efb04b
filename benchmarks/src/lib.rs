//! Experiments, sweeps and the `pidr-bench` command line: the only crate that decides what
//! runs. It wires the simulator (`sim`), the baselines, the PiDR networks and the report
//! renderer into the commands `simulate`, `navigate`, `evaluate`, `export`, `train`,
//! `reproduce`, `sweep`, `merge` and `report`.

pub mod cli;
pub mod commands;
pub mod data;
pub mod dataset_dir;
pub mod errors;
pub mod experiments;
pub mod export;
pub mod import;
pub mod methods;
pub mod output;
pub mod registry;
pub mod sweep;
pub mod vocabulary;
