//! The built-in methods, in table order: the floors first (every number is read against
//! them), then the baselines, then the learned methods. Each row is defined beside its
//! method, in `crate::methods`.

use crate::methods::{ekf_nhc, floors, ins, morpi, networks, pidr_ekf, window_ekf, window_nhc};
use crate::vocabulary::method::MethodInfo;
use reports::{Rgb, PALETTE};

/// The colour of the unaided-INS reference curve.
pub(super) const REFERENCE_COLOUR: Rgb = PALETTE[7];

/// Every built-in method.
pub const BUILTIN: &[MethodInfo] = &[
    floors::STAY_AT_START,
    floors::TRAIN_MEAN,
    floors::MOTION_PRIOR,
    ins::INS_2D,
    ins::INS_3D,
    morpi::MORPI_A,
    morpi::MORPI_G,
    ekf_nhc::EKF_NHC,
    networks::MORPI_PINN,
    networks::PIDR,
    pidr_ekf::PIDR_EKF,
    window_ekf::WINDOW_EKF,
    window_nhc::WINDOW_NHC,
];
