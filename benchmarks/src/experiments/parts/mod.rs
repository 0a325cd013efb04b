//! The six parts of the study, and the benchmark of a dataset folder. Each returns plain
//! [`PartResults`](crate::experiments::results::PartResults); a method that cannot run on a
//! trajectory (MoRPI finding no periodic peaks on an AUV mission, say) becomes a note, not a
//! failure of the study.
//!
//! | module | part |
//! |---|---|
//! | [`main`] | `rosbot` and `auv`: the paper's two main tables |
//! | [`crossval`](mod@crossval) | `crossval`: AUV Sets 1-3 |
//! | [`ablation`](mod@ablation) | `ablation`: PiDR's loss variants |
//! | [`protocols`](mod@protocols) | `protocols`: paper protocol, unseen paths, dataset variants, exposure |
//! | [`consistency`](mod@consistency) | `consistency`: the Monte Carlo consistency test of every filter |
//! | [`benchmark`](mod@benchmark) | `benchmark`: a dataset folder |
//! | `common` | what they share: the study's method context, a split's methods, the floors |

pub mod ablation;
pub mod benchmark;
mod common;
pub mod consistency;
pub mod crossval;
pub mod main;
pub mod protocols;

pub use ablation::{ablation, variant_label, FLOORS_GROUP};
pub use benchmark::benchmark;
pub use consistency::consistency;
pub use crossval::crossval;
pub use main::{auv, rosbot};
pub use protocols::{
    protocols, Exposure, RERUNS_GROUP, TEMPLATE_GROUP, VIB_AUV_GROUP, VIB_ROBOT_GROUP,
    VIB_UNSEEN_GROUP,
};
