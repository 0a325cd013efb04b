//! A windowed physics-informed network for dead reckoning on paths it never saw, and its
//! filter (`pidr-window-ekf`).
//!
//! PiDR maps (t, f, w) at one instant to an absolute pose, so on a new path it can only recall
//! the training motion. The methods that generalise in the literature (RoNIN, TLIO, AI-IMU)
//! are local instead: a network reads a short window of IMU samples in a frame that does not
//! depend on heading or position, predicts a local quantity with its uncertainty, and a
//! filter integrates it. This module is that design with a physics loss in PiDR's spirit.
//!
//! | module | job |
//! |---|---|
//! | [`config`] | `[window]` keys, validated [`WindowConfig`] |
//! | [`features`] | one window's input in the body frame at its end (block means, accelerometer spectrum, vibration level, centripetal speed) |
//! | [`examples`] | labelled windows (GT body velocity) and physics pairs (strapdown velocity change with the training attitude) |
//! | [`train`](mod@train) | Gaussian NLL + physics loss, AdamW, seeded: [`WindowTrainer`], [`train_window`] |
//! | `step` | one batch's loss and gradient on host buffers (register-tiled products, hand-written backward pass) |
//! | `adamw` | AdamW and the gradient clip on the host (candle-nn's arithmetic) |
//! | [`model`] | [`WindowModel`]: inference at chosen epochs, checkpoints |
//! | [`filter`] | [`WindowEkf`]: the error-state EKF with the network's body velocity as a measurement |
//! | [`nhc_filter`] | [`WindowNhc`]: EKF-NHC (ZUPT, NHC) with the network's forward speed as one more measurement |
//!
//! # Output and losses
//!
//! The network maps the window ending at IMU sample k to the body-frame velocity v^b_k and a
//! log-variance per component. The data loss is the Gaussian negative log-likelihood of the GT
//! body velocity at GT epochs; the physics loss ties the outputs of two windows Delta apart
//! through the strapdown velocity equation, C_b v_b - C_a v_a = sum (C f + g) dt, with the
//! training attitude ([`examples`]). Weights lambda_d = 3, lambda_p = 2 as PiDR's.
//!
//! # Use
//!
//! ```no_run
//! use nav::Navigator;
//! use pidr::window::{train_window, WindowConfig, WindowEkf};
//! # fn get() -> (Vec<pidr::TrajectoryData>, Vec<nav::ImuSample>, nav::PoseSample) { unimplemented!() }
//! let (training, imu, initial) = get();
//! let (model, _report) = train_window(&WindowConfig::default(), &training, |_| {})?;
//! let nhc = baselines::ekf::NonHolonomic { lateral_sigma: 0.05, vertical_sigma: 0.05 };
//! let mut nav = WindowEkf::new(model.into(), baselines::ekf::FilterParams::default(), nhc);
//! let poses = nav.navigate(&imu, &initial)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod adamw;
pub mod config;
pub mod examples;
pub mod features;
pub mod filter;
pub mod model;
pub mod nhc_filter;
mod step;
pub mod train;

pub use config::{WindowConfig, WindowSpec};
pub use features::WindowLayout;
pub use filter::{WindowEkf, WindowRun};
pub use model::{VelocityEstimate, WindowModel, WindowNorm};
pub use nhc_filter::{WindowNhc, WindowNhcRun};
pub use train::{train_window, WindowEpoch, WindowStepLoss, WindowTrainer, WindowTraining};
