//! The one error type of the core. Every message names what was wrong and what is allowed.

use std::fmt::Display;

/// Everything that can go wrong before or around a sweep. A run that fails inside a sweep is
/// not an error: it is marked in its result (see `maneuver::Status`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter, setting or grid value is outside what is allowed.
    #[error("invalid {name} = {value}: {allowed}")]
    InvalidParameter {
        /// The field, as the user wrote it (e.g. `validation.mass_kg`, `--v`).
        name: String,
        /// The offending value as text.
        value: String,
        /// What is allowed instead.
        allowed: String,
    },
    /// A configuration file or string could not be read.
    #[error("cannot read {source_name}: {message}")]
    Config {
        /// The file or thing that was read.
        source_name: String,
        /// What was wrong with it.
        message: String,
    },
    /// The sweep was cancelled by the caller.
    #[error("the sweep was cancelled")]
    Cancelled,
    /// The parts of a sharded sweep do not make one sweep.
    #[error("cannot merge the parts: {message}")]
    Merge {
        /// Which parts and what is wrong with them.
        message: String,
    },
    /// A file or folder could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file or folder.
        path: String,
        /// What the system said.
        message: String,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        name: impl Into<String>,
        value: impl Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

impl Error {
    /// Shorthand for [`Error::Write`].
    pub fn write(path: impl AsRef<std::path::Path>, error: impl Display) -> Self {
        Error::Write {
            path: path.as_ref().display().to_string(),
            message: error.to_string(),
        }
    }
}

/// Result alias of the core.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, value, "must be a finite number > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, value, "must be a finite number >= 0"))
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub(crate) fn within(name: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            value,
            format!("must be a finite number in [{lo}, {hi}]"),
        ))
    }
}
