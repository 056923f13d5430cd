//! Typed errors of the core. Every variant names the offending field so that
//! the CLI, the wasm bindings and the page can show one clear message.

use std::fmt;

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// What went wrong, with the field it concerns.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A value that breaks a rule, e.g. `parameters.ms.mean = -3: must be finite and > 0`.
    Invalid {
        /// Dotted path of the field (`parameters.ms.mean`, `band_rad_s`, `samples`).
        field: String,
        /// The value as the user gave it.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// The input could not be read as the expected shape (malformed JSON,
    /// unknown field, wrong type).
    Parse {
        /// Dotted path where parsing failed (`.` for the document itself).
        field: String,
        /// The parser's message.
        message: String,
    },
    /// A parameter set that is valid field by field but outside what the
    /// solver can answer accurately (ill-conditioned, non-finite result).
    Numerical {
        /// What was being computed.
        context: String,
        /// Why it failed.
        message: String,
    },
    /// A fault that is a bug, not a property of the input: a poisoned lock,
    /// a result that cannot be serialised, a batch that never arrived.
    Internal {
        /// What was being done.
        context: String,
        /// What went wrong.
        message: String,
    },
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(field: impl Into<String>, value: impl fmt::Display, rule: impl Into<String>) -> Self {
        Error::Invalid { field: field.into(), value: value.to_string(), rule: rule.into() }
    }

    /// Shorthand for [`Error::Numerical`].
    pub fn numerical(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Numerical { context: context.into(), message: message.into() }
    }

    /// Shorthand for [`Error::Internal`].
    pub fn internal(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Internal { context: context.into(), message: message.into() }
    }

    /// The field this error is about (`""` for numerical and internal failures).
    pub fn field(&self) -> &str {
        match self {
            Error::Invalid { field, .. } | Error::Parse { field, .. } => field,
            Error::Numerical { .. } | Error::Internal { .. } => "",
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Invalid { field, value, rule } => write!(f, "{field} = {value}: {rule}"),
            Error::Parse { field, message } if field.is_empty() || field == "." => {
                write!(f, "invalid input: {message}")
            }
            Error::Parse { field, message } => write!(f, "{field}: {message}"),
            Error::Numerical { context, message } => {
                write!(f, "{context}: {message} (outside the supported range)")
            }
            Error::Internal { context, message } => {
                write!(f, "{context}: {message} (an internal error of halfcar {}: please report it)", crate::VERSION)
            }
        }
    }
}

impl std::error::Error for Error {}
