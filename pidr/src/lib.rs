//! Physics-informed networks for inertial dead reckoning in candle, trained on CPU: PiDR (Sahoo
//! and Klein) and the planar MoRPI-PINN, re-derived here from its description because its
//! internals are not public.
//!
//! # What PiDR is
//!
//! An MLP maps u = (t, f_x, f_y, f_z, w_x, w_y, w_z) to (p, v, eta) (4 hidden layers of 128,
//! ReLU, dropout 0.1). It is trained on a weighted sum of a data loss at sparse GT epochs and a
//! physics loss: the strapdown equations evaluated on the network output and its exact time
//! derivative at collocation points drawn from the IMU epochs of all training trajectories.
//!
//! # Modules
//!
//! | module | job |
//! |---|---|
//! | [`config`] | `PidrSpec` (TOML) -> validated `PidrConfig`; ablation variants |
//! | [`data`] | [`TrajectoryData`]: IMU stream plus sparse GT |
//! | [`layout`] | tensor column layout, normalisation, the f64 <-> f32 cast |
//! | [`mlp`] | parameters, seeded init and dropout, graph pass with the time tangent |
//! | `fused` | the same pass as one CustomOp with a hand-written backward (the fast path) |
//! | `gemm` | CPU matrix products on f32 storage (shared by `fused`, the inference rows and the window network's training step) |
//! | [`physics`] | strapdown residuals on plain tensors (3D DCM form; planar) |
//! | `physics_fused` | the 3D physics loss as one CustomOp with a hand-written backward |
//! | [`loss`] | data and physics losses, their weighted total |
//! | [`optim`] | AdamW parameters, gradient clipping, ReduceLROnPlateau |
//! | [`train`](mod@train) | Algorithm 1: [`Trainer`], progress callback |
//! | [`record`] | the loss curve: per-epoch rows, stop reason |
//! | [`model`] | [`TrainedModel`]: inference, `nav::Navigator`, checkpoints |
//! | [`protocol`] | paper / unseen-path / aided splits |
//! | [`window`] | the windowed network (body velocity with a learned variance) and its EKF, `pidr-window-ekf` |
//!
//! # Speed
//!
//! A paper-configuration step (batch 512 + 1400 collocation points with the time tangent) is
//! about 1 GFLOP of matrix products. The default `fused` pass (module `fused`) stacks data,
//! collocation and tangent rows into one product per layer, splits the rows into two
//! independent halves run side by side, computes the 7-input first layer by plain loops, reads
//! the ReLU/dropout masks back from the stored activations, and uses a hand-written backward
//! pass for both the MLP and the 3D physics loss; dropout masks come from xoshiro256++ streams
//! seeded by ChaCha8. Binaries should use mimalloc (`benches/train_step.rs`, the examples).
//! `implementation = "graph"` is the straightforward candle graph, kept as the reference the
//! fused pass is tested against.
//!
//! # Example
//!
//! ```no_run
//! use pidr::{ModelKind, PidrConfig, TrajectoryData};
//! # fn data() -> Vec<TrajectoryData> { unimplemented!() }
//! let config = PidrConfig::paper();
//! let (model, report) = pidr::train(&config, ModelKind::Pidr, &data(), |e| {
//!     eprintln!("epoch {} loss {:.4}", e.epoch, e.loss.total)
//! })?;
//! let poses = model.predict(&data()[0].imu)?;
//! # Ok::<(), pidr::Error>(())
//! ```

pub mod config;
pub mod data;
pub mod error;
mod fused;
mod gemm;
pub mod layout;
pub mod loss;
pub mod mlp;
pub mod model;
pub mod optim;
pub mod physics;
mod physics_fused;
pub mod pidr_ekf;
pub mod protocol;
pub mod record;
pub mod train;
pub mod window;

pub use config::{Implementation, InputSet, PidrConfig, PidrSpec, Variant};
pub use data::TrajectoryData;
pub use error::{Error, Result};
pub use layout::{ModelKind, Normalisation};
pub use model::TrainedModel;
pub use pidr_ekf::{PidrEkf, PidrEkfConfig, PidrEkfSpec};
pub use protocol::{Protocol, ProtocolOutcome, ProtocolPlan};
pub use train::{train, EpochRecord, StepReport, Trainer, TrainingReport};
