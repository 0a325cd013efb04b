//! Validation helpers shared by every `*Spec -> *Params` conversion: each returns
//! [`Error::InvalidParameter`] naming the dotted field, the bad value and the allowed range.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;

fn invalid(field: &str, value: impl ToString, allowed: &str) -> Error {
    Error::InvalidParameter {
        field: field.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

/// `value` must be finite and > 0.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(field, value, "a finite value > 0"))
    }
}

/// `value` must be finite and >= 0.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(field, value, "a finite value >= 0"))
    }
}

/// `value` must lie in the closed interval [lo, hi].
pub(crate) fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(invalid(field, value, &format!("[{lo}, {hi}]")))
    }
}

/// `value` must lie in the open interval (lo, hi).
pub(crate) fn in_open_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value > lo && value < hi {
        Ok(value)
    } else {
        Err(invalid(field, value, &format!("({lo}, {hi})")))
    }
}

/// An integer choice from a fixed set.
pub(crate) fn one_of(field: &str, value: u32, allowed: &[u32]) -> Result<u32> {
    if allowed.contains(&value) {
        Ok(value)
    } else {
        Err(invalid(field, value, &format!("one of {allowed:?}")))
    }
}

/// Parses one TOML section into its spec type; unknown fields are rejected by the spec's
/// `deny_unknown_fields` and reported with the section name.
pub(crate) fn parse_section<T: DeserializeOwned>(section: &str, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| Error::Toml {
        section: section.to_string(),
        message: e.to_string(),
    })
}

/// The first `toml` code block of the module doc (`//!` lines) at the top of `source`, parsed:
/// the tests of a hyperparameter module hold its documented defaults to the code's.
#[cfg(test)]
pub(crate) fn module_doc_toml(source: &str) -> toml::Table {
    let text: String = source
        .lines()
        .map_while(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .skip_while(|l| !l.starts_with("```toml"))
        .skip(1)
        .take_while(|l| !l.starts_with("```"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(!text.is_empty(), "no ```toml block in the module doc");
    text.parse()
        .unwrap_or_else(|e| panic!("the module doc's TOML block does not parse: {e}"))
}

/// Asserts that every value the doc block `doc` shows equals the code's value at the same key
/// of `code` (numbers to a relative `tol`; the code may have keys the doc leaves out).
#[cfg(test)]
pub(crate) fn assert_doc_matches(path: &str, doc: &toml::Value, code: &toml::Value, tol: f64) {
    use toml::Value;
    let number = |v: &Value| match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    match (doc, code) {
        (Value::Table(d), Value::Table(c)) => {
            for (key, value) in d {
                let at = format!("{path}.{key}");
                let code_value = c
                    .get(key)
                    .unwrap_or_else(|| panic!("{at} is documented but the code has no default"));
                assert_doc_matches(&at, value, code_value, tol);
            }
        }
        (Value::Array(d), Value::Array(c)) => {
            assert_eq!(d.len(), c.len(), "{path}: doc {doc}, code {code}");
            for (i, (a, b)) in d.iter().zip(c).enumerate() {
                assert_doc_matches(&format!("{path}[{i}]"), a, b, tol);
            }
        }
        _ => match (number(doc), number(code)) {
            (Some(a), Some(b)) => assert!(
                (a - b).abs() <= tol * a.abs().max(b.abs()),
                "{path}: the doc says {a}, the code's default is {b}"
            ),
            _ => assert_eq!(doc, code, "{path}"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_rejects_zero_and_names_the_field() {
        let err = positive("ekf-nhc.zupt_sigma_mps", 0.0).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("ekf-nhc.zupt_sigma_mps"), "{msg}");
        assert!(msg.contains("> 0"), "{msg}");
    }

    #[test]
    fn in_range_rejects_nan() {
        assert!(in_range("x", f64::NAN, 0.0, 1.0).is_err());
        assert!(in_range("x", 1.0, 0.0, 1.0).is_ok());
        assert!(in_open_range("x", 1.0, 0.0, 1.0).is_err());
    }
}
