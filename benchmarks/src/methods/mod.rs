//! Every method, one file per family, each holding everything about it: its rows (id, display
//! name, kind, colour, paper row: a `vocabulary::method::MethodInfo` the registry lists), its
//! run on a training/test split, its fit for `train` and the fit's file format, its `navigate`
//! and its configuration text. The families stand on `crate::vocabulary` and `crate::data`
//! and on each other's helpers (`pidr_ekf` gives `window_ekf` its filter set-up); nothing here
//! imports the registry, the study or a command.
//!
//! | module | methods |
//! |---|---|
//! | [`floors`] | `stay-at-start`, `train-mean`, `motion-prior` |
//! | [`ins`] | `ins-2d`, `ins-3d` |
//! | [`morpi`] | `morpi-a`, `morpi-g` (`morpi.json`) |
//! | [`ekf_nhc`] | `ekf-nhc` |
//! | [`networks`] | `morpi-pinn`, `pidr` (a checkpoint) |
//! | [`pidr_ekf`] | `pidr-ekf` (PiDR's checkpoint and its measurement noise) |
//! | [`window_ekf`] | `pidr-window-ekf` (`window.json`, `window.safetensors`) |
//! | [`window_nhc`] | `pidr-window-nhc` (the same network, in EKF-NHC as a forward speed) |
//! | [`external`] | a profile's outside methods, run as commands (`[[external]]`) |
//! | [`shared`] | `navigate`'s `--model` and baselines `--config`, a baseline without a fit, the `--show-config` texts |
//! | [`fit_files`] | a fit's JSON read back, a model directory claimed, filled and committed |
//!
//! Adding a method: a new file here with its row and functions, and its row in
//! `crate::registry::BUILTIN` (and the README's methods table, which a test checks).

pub mod ekf_nhc;
pub mod external;
pub mod fit_files;
pub mod floors;
pub mod ins;
pub mod morpi;
pub mod networks;
pub mod pidr_ekf;
pub mod shared;
pub mod window_ekf;
pub mod window_nhc;
