//! Parameter validation shared by every crate that turns a configuration (`*Spec`) into the
//! checked values code runs on: each check returns the value when it is allowed and otherwise an
//! [`InvalidParameter`] naming the field, the value given and what is allowed.
//!
//! | check | allowed (as the error words it) |
//! |---|---|
//! | [`finite`] | `a finite value` |
//! | [`positive`] | `a finite value > 0` |
//! | [`non_negative`] | `a finite value >= 0` |
//! | [`finite3`] | `three finite values` |
//! | [`non_negative3`] | `three finite values >= 0` |
//! | [`in_range`] | `a value in [lo, hi]` |
//! | [`in_interval`] | the [`Interval`]: `[lo, hi]`, `(lo, hi)`, `[lo, hi)` or `(lo, hi]` |
//! | [`count_in`] | `integer in [lo, hi]` |
//! | [`one_of`] | `one of [a, b, ...]` |
//!
//! Every real-valued check rejects NaN and infinities. Field names are the dotted paths of the
//! file (`ekf-nhc.zupt.window_s`); the checks take them as given. Each crate's error type wraps
//! [`InvalidParameter`], so `?` on a check inside a crate function gives that crate's error.
//!
//! ```
//! use nav::validate::{in_interval, positive, Interval};
//! assert_eq!(positive("rate_hz", 100.0), Ok(100.0));
//! let err = in_interval("dropout", 1.0, Interval::closed_open(0.0, 1.0)).unwrap_err();
//! assert_eq!(err.to_string(), "invalid dropout = 1: allowed [0, 1)");
//! ```

use std::fmt;

/// A parameter outside what is allowed: the field, the value given and what is allowed, each
/// as text ready for a message.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("invalid {field} = {value}: allowed {allowed}")]
pub struct InvalidParameter {
    /// Dotted path of the field (e.g. `imu.accel.noise_density_ug_per_sqrt_hz`).
    pub field: String,
    /// The value given.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl InvalidParameter {
    /// The error for `field` holding `value` (written with its `Display`) where `allowed` is.
    pub fn new(
        field: impl Into<String>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Result of a check.
pub type Result<T> = std::result::Result<T, InvalidParameter>;

/// An interval of the real line, each end open or closed; shown as `[lo, hi]`, `(lo, hi)`,
/// `[lo, hi)` or `(lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
    lo_open: bool,
    hi_open: bool,
}

impl Interval {
    /// `[lo, hi]`.
    pub fn closed(lo: f64, hi: f64) -> Self {
        Self::new(lo, hi, false, false)
    }
    /// `(lo, hi)`.
    pub fn open(lo: f64, hi: f64) -> Self {
        Self::new(lo, hi, true, true)
    }
    /// `[lo, hi)`.
    pub fn closed_open(lo: f64, hi: f64) -> Self {
        Self::new(lo, hi, false, true)
    }
    /// `(lo, hi]`.
    pub fn open_closed(lo: f64, hi: f64) -> Self {
        Self::new(lo, hi, true, false)
    }
    /// From the two ends and whether each is open.
    pub fn new(lo: f64, hi: f64, lo_open: bool, hi_open: bool) -> Self {
        Self {
            lo,
            hi,
            lo_open,
            hi_open,
        }
    }
    /// Whether `value` is finite and inside.
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.lo_open {
            value > self.lo
        } else {
            value >= self.lo
        };
        let below = if self.hi_open {
            value < self.hi
        } else {
            value <= self.hi
        };
        value.is_finite() && above && below
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = (self.lo, self.hi);
        write!(
            f,
            "{}{lo}, {hi}{}",
            if self.lo_open { "(" } else { "[" },
            if self.hi_open { ")" } else { "]" }
        )
    }
}

/// `value` when `ok`, else the error with `allowed`.
fn require<T: fmt::Display>(field: &str, value: T, ok: bool, allowed: &str) -> Result<T> {
    if ok {
        Ok(value)
    } else {
        Err(InvalidParameter::new(field, value, allowed))
    }
}

/// `value` must be finite.
///
/// # Errors
/// [`InvalidParameter`] allowing `a finite value`.
pub fn finite(field: &str, value: f64) -> Result<f64> {
    require(field, value, value.is_finite(), "a finite value")
}

/// `value` must be finite and > 0.
///
/// # Errors
/// [`InvalidParameter`] allowing `a finite value > 0`.
pub fn positive(field: &str, value: f64) -> Result<f64> {
    let ok = value.is_finite() && value > 0.0;
    require(field, value, ok, "a finite value > 0")
}

/// `value` must be finite and >= 0.
///
/// # Errors
/// [`InvalidParameter`] allowing `a finite value >= 0`.
pub fn non_negative(field: &str, value: f64) -> Result<f64> {
    let ok = value.is_finite() && value >= 0.0;
    require(field, value, ok, "a finite value >= 0")
}

/// Every component must be finite.
///
/// # Errors
/// [`InvalidParameter`] with the three values, allowing `three finite values`.
pub fn finite3(field: &str, v: [f64; 3]) -> Result<[f64; 3]> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(InvalidParameter::new(
            field,
            format!("{v:?}"),
            "three finite values",
        ))
    }
}

/// Every component must be finite and >= 0.
///
/// # Errors
/// [`InvalidParameter`] with the three values, allowing `three finite values >= 0`.
pub fn non_negative3(field: &str, v: [f64; 3]) -> Result<[f64; 3]> {
    if v.iter().all(|x| x.is_finite() && *x >= 0.0) {
        Ok(v)
    } else {
        Err(InvalidParameter::new(
            field,
            format!("{v:?}"),
            "three finite values >= 0",
        ))
    }
}

/// `value` must be finite and lie in `[lo, hi]`; the error words it `a value in [lo, hi]`
/// ([`in_interval`] gives the bare interval).
///
/// # Errors
/// [`InvalidParameter`] allowing `a value in [lo, hi]`.
pub fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    let interval = Interval::closed(lo, hi);
    let allowed = format!("a value in {interval}");
    require(field, value, interval.contains(value), &allowed)
}

/// `value` must be finite and lie in `interval`.
///
/// # Errors
/// [`InvalidParameter`] allowing the interval (`[lo, hi)`, ...).
pub fn in_interval(field: &str, value: f64, interval: Interval) -> Result<f64> {
    let allowed = interval.to_string();
    require(field, value, interval.contains(value), &allowed)
}

/// A count in `[lo, hi]`.
///
/// # Errors
/// [`InvalidParameter`] allowing `integer in [lo, hi]`.
pub fn count_in(field: &str, value: usize, lo: usize, hi: usize) -> Result<usize> {
    let allowed = format!("integer in [{lo}, {hi}]");
    require(field, value, (lo..=hi).contains(&value), &allowed)
}

/// A choice from a fixed set.
///
/// # Errors
/// [`InvalidParameter`] allowing `one of [a, b, ...]` (the set in `Debug` form).
pub fn one_of<T>(field: &str, value: T, allowed: &[T]) -> Result<T>
where
    T: PartialEq + fmt::Display + fmt::Debug,
{
    let ok = allowed.contains(&value);
    require(field, value, ok, &format!("one of {allowed:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_rejects_zero_and_names_the_field() {
        let err = positive("ekf-nhc.zupt_sigma_mps", 0.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid ekf-nhc.zupt_sigma_mps = 0: allowed a finite value > 0"
        );
        assert_eq!(positive("x", 2.5), Ok(2.5));
    }

    #[test]
    fn real_checks_reject_nan_and_infinity() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(finite("x", bad).is_err());
            assert!(positive("x", bad).is_err());
            assert!(non_negative("x", bad).is_err());
            assert!(in_range("x", bad, f64::NEG_INFINITY, f64::INFINITY).is_err());
            assert!(in_interval("x", bad, Interval::closed(-1e300, 1e300)).is_err());
        }
        assert!(finite3("x", [0.0, f64::NAN, 0.0]).is_err());
        assert!(non_negative3("x", [0.0, 1.0, -1.0]).is_err());
        assert_eq!(non_negative("x", 0.0), Ok(0.0));
    }

    #[test]
    fn interval_ends_are_open_or_closed_as_built() {
        assert!(in_interval("x", 1.0, Interval::closed(0.0, 1.0)).is_ok());
        assert!(in_interval("x", 1.0, Interval::open(0.0, 1.0)).is_err());
        assert!(in_interval("x", 0.0, Interval::closed_open(0.0, 1.0)).is_ok());
        assert!(in_interval("x", 1.0, Interval::closed_open(0.0, 1.0)).is_err());
        assert!(in_interval("x", 0.0, Interval::open_closed(0.0, 1.0)).is_err());
        assert!(in_interval("x", 1.0, Interval::open_closed(0.0, 1.0)).is_ok());
    }

    #[test]
    fn messages_name_the_field_the_value_and_what_is_allowed() {
        let text = |r: Result<f64>| r.unwrap_err().allowed;
        assert_eq!(text(in_range("x", 2.0, 0.0, 1.5)), "a value in [0, 1.5]");
        assert_eq!(
            text(in_interval("x", 2.0, Interval::open(0.0, 1.0))),
            "(0, 1)"
        );
        assert_eq!(
            text(in_interval("x", 2.0, Interval::open_closed(0.0, 1.0))),
            "(0, 1]"
        );
        let e = finite3("v", [1.0, f64::NAN, 2.0]).unwrap_err();
        assert_eq!(
            (e.value.as_str(), e.allowed.as_str()),
            ("[1.0, NaN, 2.0]", "three finite values")
        );
        let e = count_in("training.batch_size", 0, 1, 512).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid training.batch_size = 0: allowed integer in [1, 512]"
        );
        let e = one_of("order", 3u32, &[1, 2]).unwrap_err();
        assert_eq!(
            (e.value.as_str(), e.allowed.as_str()),
            ("3", "one of [1, 2]")
        );
        assert_eq!(one_of("order", 2u32, &[1, 2]), Ok(2));
    }
}
