//! Error type of the simulator.

use std::path::PathBuf;

/// Errors of the simulator: invalid configuration, bad files, numerical trouble.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A configuration value outside its allowed range: the field (dotted path, e.g.
    /// `imu.accel.noise_density_ug_per_sqrt_hz`), the value and what is allowed.
    #[error(transparent)]
    InvalidParameter(#[from] nav::validate::InvalidParameter),
    /// A TOML file that does not parse or has unknown fields.
    #[error("{path}: {message}")]
    Toml {
        /// The file (or `<built-in NAME>`).
        path: String,
        /// Parser message (names line, column and field).
        message: String,
    },
    /// A CSV file that is malformed.
    #[error("{path}:{line}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line number (0 when not tied to a line).
        line: u64,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// An unknown built-in name.
    #[error("unknown {kind} '{name}'; available: {available}")]
    UnknownName {
        /// What kind of thing (scenario, preset, ...).
        kind: String,
        /// The name given.
        name: String,
        /// The names available.
        available: String,
    },
    /// A value impossible for the stated sensor grade.
    #[error("preset '{preset}': {field} = {value} is implausible for grade {grade}: {allowed}")]
    Implausible {
        /// Preset name.
        preset: String,
        /// Grade.
        grade: String,
        /// Field.
        field: String,
        /// Value.
        value: String,
        /// Plausible range.
        allowed: String,
    },
    /// An I/O failure on a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// An error found in a file (a user preset, ...), with the file named.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: String,
        /// What is wrong (names the field).
        #[source]
        source: Box<Error>,
    },
    /// An Allan-deviation fit that could not be made (too few points, no non-negative fit).
    #[error("Allan fit: {0}")]
    AllanFit(String),
    /// An error from the navigation core.
    #[error(transparent)]
    Nav(#[from] nav::Error),
}

/// Result alias of the simulator.
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_parameter_reads_as_the_check_wrote_it_and_has_no_source() {
        let e: Error = nav::validate::in_range("imu.x", 2.0, 0.0, 1.0)
            .unwrap_err()
            .into();
        assert_eq!(
            e.to_string(),
            "invalid imu.x = 2: allowed a value in [0, 1]"
        );
        assert!(std::error::Error::source(&e).is_none());
    }
}
