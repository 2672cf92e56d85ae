//! The crate's error type.

use core::fmt;

use crate::handle::BodyHandle;

/// What went wrong in a `blast-core` call.
///
/// Every variant names the offending parameter, its value and what would have been accepted, so
/// that a message can be shown to a user as it is.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum BlastError {
    /// A numeric parameter is NaN, infinite or outside its accepted range.
    InvalidParameter {
        /// The parameter's name as the caller knows it (for example `"tnt_mass_kg"`).
        parameter: &'static str,
        /// The value that was passed.
        value: f64,
        /// The accepted range, in words (for example `"a finite number > 0"`).
        expected: &'static str,
    },
    /// A triangle mesh cannot be used (not closed, degenerate, index out of range, ...).
    InvalidMesh {
        /// What is wrong with it.
        reason: &'static str,
        /// The index of the offending triangle or vertex, where there is one.
        index: Option<usize>,
    },
    /// An index into a collection (a body, a panel) does not exist.
    UnknownIndex {
        /// What kind of thing was looked up (for example `"body"`).
        what: &'static str,
        /// The index that was passed.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// A [`BodyHandle`] names no live body of the loader it was passed to: its body was
    /// removed, or the loader never issued it.
    UnknownHandle {
        /// The parameter's name (for example `"body"`).
        parameter: &'static str,
        /// The handle that was passed.
        handle: BodyHandle,
        /// True when the handle was issued and its body has been removed since.
        removed: bool,
        /// How many bodies are live.
        live: usize,
    },
    /// The pose given for a body is not finite.
    InvalidPose {
        /// The body whose pose it is.
        body: BodyHandle,
        /// The first non-finite coordinate (position, then rotation).
        value: f64,
    },
}

impl BlastError {
    /// Shorthand for [`BlastError::InvalidParameter`].
    pub const fn invalid(parameter: &'static str, value: f64, expected: &'static str) -> Self {
        Self::InvalidParameter {
            parameter,
            value,
            expected,
        }
    }
}

impl fmt::Display for BlastError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter {
                parameter,
                value,
                expected,
            } => {
                write!(f, "invalid {parameter}: {value} (expected {expected})")
            }
            Self::InvalidMesh {
                reason,
                index: Some(i),
            } => {
                write!(f, "invalid mesh: {reason} (at index {i})")
            }
            Self::InvalidMesh {
                reason,
                index: None,
            } => write!(f, "invalid mesh: {reason}"),
            Self::UnknownIndex { what, index, len } => {
                write!(f, "unknown {what} {index} (there are {len})")
            }
            Self::UnknownHandle {
                parameter,
                handle,
                removed,
                live,
            } => {
                let why = if *removed {
                    "its body was removed"
                } else {
                    "this loader never issued it"
                };
                write!(
                    f,
                    "unknown {parameter} handle {handle}: {why} (expected the handle of one of \
                     the {live} live bodies, as returned by add_body)"
                )
            }
            Self::InvalidPose { body, value } => write!(
                f,
                "invalid pose of body {body}: {value} (expected a finite position and rotation)"
            ),
        }
    }
}

impl core::error::Error for BlastError {}

/// Checks that `value` is finite and `> 0`.
pub(crate) fn positive(parameter: &'static str, value: f64) -> Result<f64, BlastError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BlastError::invalid(parameter, value, "a finite number > 0"))
    }
}

/// Checks that `value` is finite and `>= 0`.
pub(crate) fn non_negative(parameter: &'static str, value: f64) -> Result<f64, BlastError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(BlastError::invalid(
            parameter,
            value,
            "a finite number >= 0",
        ))
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(parameter: &'static str, value: f64) -> Result<f64, BlastError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BlastError::invalid(parameter, value, "a finite number"))
    }
}
