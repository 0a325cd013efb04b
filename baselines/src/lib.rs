//! The baselines of the PiDR study and the paper's metrics: unaided INS (2D and 3D), MoRPI
//! (variants A and G), an aided 15-state error-state EKF (NHC + ZUPT for ground robots, and
//! generic position/velocity/attitude fixes for the PiDR-EKF), the closed-form drift reference
//! of an unaided INS, and PRMSE / MATE / FDE / TDE.
//!
//! Every method implements [`nav::Navigator`] and is configured by a TOML section
//! ([`config::BaselinesSpec`]) that is validated into checked parameters before use.
//!
//! | module | job |
//! |---|---|
//! | [`ins`] | `ins-2d`, `ins-3d`: strapdown integration from the first ground-truth sample, optional static bias calibration |
//! | [`morpi`] | `morpi-a`, `morpi-g`: peak segmentation, quarter-root stride law, gain calibration, heading |
//! | [`ekf`] | error-state EKF core, measurement models, `ekf-nhc`, NEES/NIS |
//! | [`floors`] | `stay-at-start`, `train-mean`, `motion-prior`: the trivial predictors every method must beat |
//! | [`drift`] | closed-form position-error growth of an unaided INS per error source |
//! | [`epochs`] | a reference at its own times onto the IMU's epochs (interpolated) |
//! | [`metrics`] | ATE series, PRMSE, MATE, FDE, TDE, interpolation to evaluation epochs |
//! | [`robust`] | median and MAD-based standard deviation (noise estimates of the metrics and MoRPI) |
//! | [`stationary`] | stationarity statistics and stop detection |
//! | [`local_origin`] | the local NED origin a full-Earth navigator reports relative to, solved from the initial pose |
//! | [`config`] | the method registry and the whole configuration file |

pub mod config;
pub mod drift;
pub mod ekf;
pub mod epochs;
pub mod error;
pub mod floors;
pub mod ins;
pub mod local_origin;
pub mod metrics;
pub mod morpi;
pub mod robust;
pub mod stationary;

mod check;

pub use config::{Baseline, BaselinesConfig, BaselinesSpec, Method};
pub use error::{Error, Result};
