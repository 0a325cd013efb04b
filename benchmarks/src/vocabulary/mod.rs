//! The shared vocabulary of the benchmarks crate, below every method and command:
//!
//! | module | job |
//! |---|---|
//! | [`record`] | one trajectory ready for the methods (`TrajectoryRecord`), the error plane of a platform |
//! | [`evaluation`] | a method's score on one trajectory (`Evaluation`, NEES/NIS statistics) and the one scoring function |
//! | [`method`] | what a method is (`MethodInfo`: its row), the split it runs on, its context, what `train` hands it |
//! | [`names`] | the display names and ids the code refers to by name |
//!
//! It imports nothing else of the crate but the dataset folder's format (`crate::dataset_dir`).

pub mod evaluation;
pub mod method;
pub mod names;
pub mod record;
