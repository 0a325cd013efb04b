//! Error type of the navigation core.

/// Errors raised by the navigation core and by navigators implementing [`crate::Navigator`].
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input stream had no samples.
    #[error("empty input: {what}")]
    EmptyInput {
        /// Which input was empty.
        what: String,
    },
    /// Time stamps must increase strictly.
    #[error("time is not strictly increasing at sample {index}: t = {t} s after {previous} s")]
    NonMonotonicTime {
        /// Index of the offending sample.
        index: usize,
        /// Its time stamp \[s\].
        t: f64,
        /// The previous time stamp \[s\].
        previous: f64,
    },
    /// A state or input became NaN or infinite.
    #[error("non-finite {what} at t = {t} s")]
    NonFinite {
        /// Which quantity.
        what: String,
        /// When \[s\].
        t: f64,
    },
    /// A navigation solution that cannot be physical (see [`crate::plausibility`]).
    #[error("implausible navigation solution at epoch {index} (t = {t} s): {what}")]
    Implausible {
        /// Index of the pose in the solution.
        index: usize,
        /// Its time \[s\].
        t: f64,
        /// What is wrong, with the value.
        what: String,
    },
    /// A parameter is outside its allowed range (see [`crate::validate`]).
    #[error(transparent)]
    InvalidParameter(#[from] crate::validate::InvalidParameter),
    /// A navigation method failed; the source carries the method's own error.
    #[error("{method}: {source}")]
    Method {
        /// Name of the method.
        method: String,
        /// The method's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Result alias of the navigation core.
pub type Result<T> = std::result::Result<T, Error>;
