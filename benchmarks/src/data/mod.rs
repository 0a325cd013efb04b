//! Where trajectory records come from, below the methods:
//!
//! | module | job |
//! |---|---|
//! | [`simulated`] | a built-in dataset simulated and cut into the paper's trajectories |
//! | [`dataset_folder`] | a built-in dataset written as a dataset folder (`simulate --dataset`) |
//! | [`disk`] | a dataset folder on disk (`dataset.toml`), the reference put onto the IMU's epochs |
//! | [`training`] | the training set `train --dataset` names (built-in, dataset folder or run folder) |

pub mod dataset_folder;
pub mod disk;
pub mod simulated;
pub mod training;
