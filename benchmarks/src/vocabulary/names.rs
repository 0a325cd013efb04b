//! Display names (table rows, legends) and the ids the code refers to by name.

/// Planar INS.
pub const INS_2D: &str = "2D INS";
/// 3D INS.
pub const INS_3D: &str = "3D INS";
/// MoRPI, accelerometer variant.
pub const MORPI_A: &str = "MoRPI-A";
/// MoRPI, gyro variant.
pub const MORPI_G: &str = "MoRPI-G";
/// Aided EKF baseline (NHC + ZUPT).
pub const EKF_NHC: &str = "EKF-NHC";
/// MoRPI-PINN (re-derivation).
pub const MORPI_PINN: &str = "MoRPI-PINN";
/// PiDR.
pub const PIDR: &str = "PiDR";
/// PiDR-EKF.
pub const PIDR_EKF: &str = "PiDR-EKF";
/// Id of PiDR-EKF.
pub const PIDR_EKF_ID: &str = "pidr-ekf";
/// The windowed network fused in the EKF.
pub const WINDOW_EKF: &str = "PiDR-window-EKF";
/// Id of the windowed network fused in the EKF.
pub const WINDOW_EKF_ID: &str = "pidr-window-ekf";
/// EKF-NHC with the windowed network's forward speed.
pub const WINDOW_NHC: &str = "PiDR-window-NHC";
/// Id of EKF-NHC with the windowed network's forward speed.
pub const WINDOW_NHC_ID: &str = "pidr-window-nhc";
/// Closed-form physical reference (a curve in the ATE figures, not a method).
pub const INS_REFERENCE: &str = "unaided-INS reference";
/// Floor: the first GT pose held.
pub const STAY_AT_START: &str = "stay-at-start";
/// Floor: the mean of the training runs' GT at the same time since start.
pub const TRAIN_MEAN: &str = "train-mean";
/// Floor: gyro attitude times the training runs' mean speed.
pub const MOTION_PRIOR: &str = "motion-prior";
