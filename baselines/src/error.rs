//! Error type of the baselines crate.

/// Errors of the baseline navigators, the metrics and the configuration.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A configuration value outside its allowed range: the field (dotted path, e.g.
    /// `ekf-nhc.nhc.lateral_sigma_mps`), the value and what is allowed.
    #[error(transparent)]
    InvalidParameter(#[from] nav::validate::InvalidParameter),
    /// A TOML section that does not parse or has unknown fields.
    #[error("config section [{section}]: {message}")]
    Toml {
        /// Section name.
        section: String,
        /// Parser message (names the field, line and column).
        message: String,
    },
    /// An unknown method name.
    #[error("unknown method '{name}'; available: {available}")]
    UnknownMethod {
        /// The name given.
        name: String,
        /// The names available.
        available: String,
    },
    /// Not enough data for the operation.
    #[error("not enough data for {what}: need {needed}, got {got}")]
    InsufficientData {
        /// What was being computed.
        what: String,
        /// Minimum number of samples.
        needed: usize,
        /// Number given.
        got: usize,
    },
    /// MoRPI found no periodic peaks: the run has no stride to measure, so MoRPI cannot
    /// navigate it (a plain circle or straight line, or peaks no larger than the noise).
    #[error(
        "no periodic peaks in {signal}: none passes the configured thresholds ({thresholds}) \
         and a prominence of {noise_sigmas} times {noise}, so MoRPI has no segment to navigate"
    )]
    NoPeriodicMotion {
        /// The signal (`f_y [m/s^2]`, `w_z [rad/s]`).
        signal: String,
        /// The configured peak thresholds (prominence, height, width, spacing).
        thresholds: String,
        /// The noise multiple in force.
        noise_sigmas: f64,
        /// The noise sigma of the guard and its source (`morpi::NoiseFloor`'s description).
        noise: String,
    },
    /// Bias calibration was required but the leading window is not stationary.
    #[error(
        "calibration window [{t_start} s, {t_end} s] is not stationary: {quantity} = {value} \
         exceeds {limit}"
    )]
    NotStationary {
        /// Window start \[s\].
        t_start: f64,
        /// Window end \[s\].
        t_end: f64,
        /// Which statistic failed (e.g. `accel std [m/s^2]`).
        quantity: String,
        /// Its value.
        value: f64,
        /// The allowed maximum.
        limit: f64,
    },
    /// A covariance matrix is not positive definite (its Cholesky factorisation failed).
    #[error("{matrix} is not positive definite at t = {t} s")]
    NotPositiveDefinite {
        /// Which matrix (`P after update`, `innovation covariance S`, ...).
        matrix: String,
        /// When \[s\].
        t: f64,
    },
    /// A state, input or result became NaN or infinite.
    #[error("non-finite {what} at t = {t} s")]
    NonFinite {
        /// Which quantity.
        what: String,
        /// When \[s\].
        t: f64,
    },
    /// The estimate and the truth do not overlap in time, or a series is not time-ordered.
    #[error("bad time series for {what}: {reason}")]
    TimeSeries {
        /// Which series.
        what: String,
        /// What is wrong.
        reason: String,
    },
    /// An estimate that does not span the reference it is scored against.
    #[error(
        "the estimate ({estimate_from_s} s to {estimate_to_s} s) does not span the reference \
         ({reference_from_s} s to {reference_to_s} s): {gap_from_s} s to {gap_to_s} s is not \
         covered (an estimate must reach to within one reference period of both ends)"
    )]
    Uncovered {
        /// First epoch of the estimate \[s\].
        estimate_from_s: f64,
        /// Last epoch of the estimate \[s\].
        estimate_to_s: f64,
        /// First reference epoch \[s\].
        reference_from_s: f64,
        /// Last reference epoch \[s\].
        reference_to_s: f64,
        /// Start of the uncovered interval \[s\].
        gap_from_s: f64,
        /// End of the uncovered interval \[s\].
        gap_to_s: f64,
    },
    /// MoRPI gain calibration failed.
    #[error("{reason} (MoRPI calibration, training trajectory {index})")]
    Calibration {
        /// Index of the training trajectory.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// An error from the navigation core.
    #[error(transparent)]
    Nav(#[from] nav::Error),
}

impl Error {
    /// Wraps this error for a [`nav::Navigator`] implementation named `method`.
    pub fn into_nav(self, method: &str) -> nav::Error {
        match self {
            Error::Nav(e) => e,
            other => nav::Error::Method {
                method: method.to_string(),
                source: Box::new(other),
            },
        }
    }
}

/// Result alias of the baselines crate.
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;
    use nav::validate::{in_interval, Interval};

    #[test]
    fn invalid_parameter_reads_as_the_check_wrote_it_and_has_no_source() {
        let e: Error = in_interval("ekf-nhc.zupt.window_s", 0.0, Interval::closed(0.01, 60.0))
            .unwrap_err()
            .into();
        assert_eq!(
            e.to_string(),
            "invalid ekf-nhc.zupt.window_s = 0: allowed [0.01, 60]"
        );
        assert!(std::error::Error::source(&e).is_none());
    }
}
