//! Typed errors of the core. Every variant names the offending field so that
//! the CLI, the wasm bindings and the page can show one clear message.
//!
//! Messages stay short whatever the input: text echoed from the user (a
//! value, an unknown key, a field path) is cut to [`MAX_ECHO_CHARS`] with its
//! length stated ([`clip`]), and numbers print in short form ([`Num`]).

use serde::Serialize;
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

/// Longest piece of user text a message repeats, in characters.
pub const MAX_ECHO_CHARS: usize = 64;

/// `text` as a message repeats it: whole when at most [`MAX_ECHO_CHARS`]
/// characters, else its beginning and its length (`abc… (900000 characters)`).
pub fn clip(text: &str) -> String {
    let n = text.chars().count();
    if n <= MAX_ECHO_CHARS {
        return text.to_string();
    }
    let head: String = text.chars().take(MAX_ECHO_CHARS - 16).collect();
    format!("{head}… ({n} characters)")
}

/// [`clip`] of every span between backticks (where serde quotes the
/// offending key or value), then of the message itself at 16 times the echo
/// length: a parser's message, with the user's text in it kept short.
fn clip_message(message: &str) -> String {
    let mut out = String::new();
    let mut parts = message.split('`');
    if let Some(first) = parts.next() {
        out.push_str(first);
    }
    for (i, part) in parts.enumerate() {
        out.push('`');
        // Odd pieces lie between a pair of backticks.
        out.push_str(&if i % 2 == 0 { clip(part) } else { part.to_string() });
    }
    let n = out.chars().count();
    if n > 16 * MAX_ECHO_CHARS {
        let head: String = out.chars().take(16 * MAX_ECHO_CHARS).collect();
        out = format!("{head}… ({n} characters)");
    }
    out
}

/// A number as messages print it: the shortest digits that read back to the
/// same `f64`, in scientific form outside [10⁻⁴, 10¹⁵) (`1e-320`, not 320 zeros).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

impl Error {
    /// Shorthand for [`Error::Invalid`]; the field and the value are [`clip`]ped.
    pub fn invalid(field: impl Into<String>, value: impl fmt::Display, rule: impl Into<String>) -> Self {
        Error::Invalid { field: clip(&field.into()), value: clip(&value.to_string()), rule: rule.into() }
    }

    /// Shorthand for [`Error::Parse`]; the field and the user's text quoted in
    /// the message are [`clip`]ped.
    pub fn parse(field: impl Into<String>, message: impl AsRef<str>) -> Self {
        Error::Parse { field: clip(&field.into()), message: clip_message(message.as_ref()) }
    }

    /// Shorthand for [`Error::Numerical`].
    pub fn numerical(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Numerical { context: context.into(), message: message.into() }
    }

    /// Shorthand for [`Error::Internal`].
    pub fn internal(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Internal { context: context.into(), message: message.into() }
    }

    /// `invalid`, `parse`, `numerical` or `internal`.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::Invalid { .. } => "invalid",
            Error::Parse { .. } => "parse",
            Error::Numerical { .. } => "numerical",
            Error::Internal { .. } => "internal",
        }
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

/// An error as the page receives it: its parts kept apart, so that a form
/// can put it at its field without reading the message back.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorInfo {
    /// [`Error::kind`].
    pub kind: &'static str,
    /// Dotted path of the field (`parameters.ms.cov`, `band_rad_s`); `""`
    /// for numerical and internal errors.
    pub field: String,
    /// The offending value as given (invalid values only).
    pub value: Option<String>,
    /// The rule broken (invalid), the parser's complaint (parse), or why the
    /// computation failed (numerical, internal).
    pub rule: String,
    /// What was being computed (numerical and internal errors only).
    pub context: Option<String>,
    /// The whole message, as the CLI prints it.
    pub message: String,
}

impl From<&Error> for ErrorInfo {
    fn from(e: &Error) -> Self {
        let message = e.to_string();
        let kind = e.kind();
        match e {
            Error::Invalid { field, value, rule } => ErrorInfo {
                kind,
                field: field.clone(),
                value: Some(value.clone()),
                rule: rule.clone(),
                context: None,
                message,
            },
            Error::Parse { field, message: why } => {
                ErrorInfo { kind, field: field.clone(), value: None, rule: why.clone(), context: None, message }
            }
            Error::Numerical { context, message: why } | Error::Internal { context, message: why } => ErrorInfo {
                kind,
                field: String::new(),
                value: None,
                rule: why.clone(),
                context: Some(context.clone()),
                message,
            },
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn info_keeps_the_parts_apart() {
        let e = Error::invalid("parameters.ms.cov", 1.5, "must be in [0, 1)");
        let i = ErrorInfo::from(&e);
        assert_eq!(
            (i.kind, i.field.as_str(), i.value.as_deref(), i.rule.as_str()),
            ("invalid", "parameters.ms.cov", Some("1.5"), "must be in [0, 1)")
        );
        assert_eq!(i.message, "parameters.ms.cov = 1.5: must be in [0, 1)");
        let n = ErrorInfo::from(&Error::numerical("modal analysis", "did not converge"));
        assert_eq!((n.kind, n.field.as_str(), n.context.as_deref()), ("numerical", "", Some("modal analysis")));
        assert!(n.message.ends_with("(outside the supported range)"));
        let b = ErrorInfo::from(&Error::internal("Monte Carlo", "accumulator poisoned"));
        assert_eq!(b.kind, "internal");
        assert!(!b.message.contains("outside the supported range") && b.message.contains("please report it"));
    }

    #[test]
    fn echoed_text_is_clipped_with_its_length() {
        assert_eq!(clip("short"), "short");
        let long = "k".repeat(900_000);
        let c = clip(&long);
        assert!(c.ends_with("… (900000 characters)") && c.chars().count() <= MAX_ECHO_CHARS + 8, "{c}");
        let e = Error::parse(".", format!("unknown field `{long}`, expected one of `samples`, `seed`"));
        let text = e.to_string();
        assert!(text.len() < 300 && text.contains("(900000 characters)`, expected one of `samples`"), "{text}");
        let v = Error::invalid("method", "é".repeat(100_000), "must be modal or exact").to_string();
        assert!(v.chars().count() < 200 && v.contains("(100000 characters)"), "{v}");
        // A long message without quotes is cut too.
        assert!(Error::parse(".", "x".repeat(1 << 20)).to_string().len() < 4 * 16 * MAX_ECHO_CHARS);
    }

    #[test]
    fn numbers_print_short() {
        for (x, want) in [
            (1e-320, "1e-320"),
            (1e308, "1e308"),
            (1794.4, "1794.4"),
            (0.1, "0.1"),
            (1.4e-5, "1.4e-5"),
            (0.0, "0"),
            (-2.5e20, "-2.5e20"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Num(x).to_string(), want);
        }
    }
}
