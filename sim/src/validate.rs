//! The simulator's shorthand for a parameter error; the checks themselves are
//! [`nav::validate`]'s, whose [`InvalidParameter`] converts into [`Error::InvalidParameter`].

use crate::Error;
use nav::validate::InvalidParameter;

/// An [`Error::InvalidParameter`] naming the field, the value and what is allowed.
pub(crate) fn invalid(field: &str, value: impl std::fmt::Display, allowed: &str) -> Error {
    InvalidParameter::new(field, value, allowed).into()
}
