//! The paper's study, re-done on simulated data: `pidr-bench reproduce`.
//!
//! | module | job |
//! |---|---|
//! | [`consistency`] | the Monte Carlo consistency test: the average NEES and NIS over runs, epoch by epoch, against their chi-square band |
//! | [`profile`] | quick / paper profiles (data files) |
//! | [`reference`](mod@reference) | unaided-INS drift reference curves (linear covariance analysis along the true path) |
//! | [`study`] | shared context: datasets and trained models, computed once |
//! | [`parts`] | the six parts: rosbot, auv, crossval, ablation, protocols, consistency; and the benchmark of a dataset folder |
//! | [`results`] | the stored results (`results/study.json`) |
//! | [`paper`] | the paper's published numbers |
//! | [`render`] | tables, figures and the report from stored results |
//! | [`sweep`] | the study's sweeps: grid parameters applied to a dataset, every method of a run point |
//! | [`sweep_render`] | the curves of a finished sweep |

pub mod consistency;
pub mod paper;
pub mod parts;
pub mod profile;
pub mod reference;
pub mod render;
pub mod results;
pub mod study;
pub mod sweep;
pub mod sweep_render;
