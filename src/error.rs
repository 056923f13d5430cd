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

/// What went wrong, with the field it concerns. Non-exhaustive: a new kind
/// of failure must not break the callers that match on the kinds they know.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A value that breaks a rule, e.g. `parameters.ms.mean = -3: must be finite and > 0`.
    Invalid {
        /// Dotted path of the field (`parameters.ms.mean`, `band_rad_s`, `samples`).
        field: String,
        /// The value as the user gave it.
        value: String,
        /// The rule it breaks, in words (the CLI's).
        rule: String,
        /// The same rule as data, for the page's own words ([`Error::with`]);
        /// `None` for a rule only its words state. Boxed: errors travel in
        /// every `Result`, and most have none.
        check: Option<Box<Rule>>,
    },
    /// The input could not be read as the expected shape (malformed JSON,
    /// unknown field, wrong type).
    Parse {
        /// Dotted path where parsing failed (`.` for the document itself).
        field: String,
        /// The parser's message.
        message: String,
        /// The parser's complaint as data ([`Rule::of_parser`]), when it is one
        /// the page words itself.
        check: Option<Box<Rule>>,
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

/// A rule as data: what a refused value had to be, with its numbers, so that
/// the page words it in the form's terms (Hz for the band, its own number
/// format) without reading the Rust or serde text. Serialised with its
/// `code` (`{"code": "range", "lo": 10, "hi": 1e6, "unit": "N s/m", …}`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "code", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Rule {
    /// `lo ≤ x ≤ hi` (an end excluded when `lo_open` / `hi_open`), in `unit`
    /// (`""` for a plain number); `supported` when the limits are what the
    /// solver is validated for rather than what makes sense physically.
    Range {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Whether `lo` itself is refused.
        lo_open: bool,
        /// Whether `hi` itself is refused.
        hi_open: bool,
        /// Unit of the ends (`m`, `rad/s`, `""`).
        unit: String,
        /// The range halfcar supports (not a physical limit).
        supported: bool,
    },
    /// A whole number from `lo` to `hi` (`hi` absent: no upper limit but the type's).
    Integer {
        /// Smallest accepted.
        lo: u64,
        /// Largest accepted.
        hi: Option<u64>,
    },
    /// A finite number above 0.
    Positive,
    /// A finite number (each of them, for a pair).
    Finite,
    /// A pair whose first must be below its second (a band's edges).
    Ordered,
    /// Within the mean vehicle's wheelbase, `lo = −l2 ≤ x ≤ hi = l1`, in m.
    Wheelbase {
        /// −l2, m.
        lo: f64,
        /// l1, m.
        hi: f64,
    },
    /// One of the listed names (serde's unknown variant).
    OneOf {
        /// The names accepted.
        allowed: Vec<String>,
    },
    /// A key given twice in one object.
    DuplicateKey,
    /// A key the object does not have (serde's unknown field).
    UnknownField {
        /// The keys it has.
        allowed: Vec<String>,
    },
    /// A value of another type (`found` as serde names it: `floating point`,
    /// `string`, `integer`, …; `value` the offending literal when serde quotes
    /// it) than `expected` (`u64`, `a string`, …).
    Type {
        /// What the field takes.
        expected: String,
        /// What was given.
        found: String,
        /// The given value, when quoted.
        value: Option<String>,
    },
}

/// The pieces of `text` between pairs of backticks, unquoted (serde's lists
/// of accepted names: `` `A`, `B` or `C` ``).
fn quoted(text: &str) -> Vec<String> {
    text.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

impl Rule {
    /// serde's complaint (`message`) as a rule, when it is one of the kinds
    /// serde words for every format: an unknown variant or field, a value of
    /// the wrong type or a negative whole number for a `u64`. This is the one
    /// place that reads serde's words; the unit tests below pin them, so a
    /// change in serde's wording fails here, not silently on the page.
    pub fn of_parser(message: &str) -> Option<Rule> {
        if message.starts_with("duplicate key") {
            return Some(Rule::DuplicateKey);
        }
        if let Some(rest) = message.strip_prefix("unknown variant `") {
            let (_, expected) = rest.split_once("`, expected ")?;
            return Some(Rule::OneOf { allowed: quoted(expected) });
        }
        if let Some(rest) = message.strip_prefix("unknown field `") {
            let (_, expected) = rest.split_once("`, expected ")?;
            return Some(Rule::UnknownField { allowed: quoted(expected) });
        }
        if let Some(rest) = message.strip_prefix("invalid value: integer `") {
            let (n, expected) = rest.split_once("`, expected ")?;
            if expected.starts_with("u64") && n.starts_with('-') {
                return Some(Rule::Integer { lo: 0, hi: None });
            }
            return None;
        }
        let rest = message.strip_prefix("invalid type: ")?;
        let (found, expected) = rest.split_once(", expected ")?;
        // serde quotes a number in backticks (`floating point `2.5``), a string in double quotes.
        let (found, value) = match found.find(" `").or_else(|| found.find(" \"")) {
            Some(i) if found.len() >= i + 3 => {
                (found[..i].to_string(), Some(found[i + 2..found.len() - 1].to_string()))
            }
            _ => (found.to_string(), None),
        };
        let expected = expected.split(" at line ").next().unwrap_or(expected).to_string();
        Some(Rule::Type { expected, found, value })
    }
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
    /// The rule as data is added with [`Error::with`].
    pub fn invalid(field: impl Into<String>, value: impl fmt::Display, rule: impl Into<String>) -> Self {
        Error::Invalid { field: clip(&field.into()), value: clip(&value.to_string()), rule: rule.into(), check: None }
    }

    /// Shorthand for [`Error::Parse`]; the field and the user's text quoted in
    /// the message are [`clip`]ped, and a parser's complaint the page words
    /// itself is kept as data ([`Rule::of_parser`], read before the clipping).
    pub fn parse(field: impl Into<String>, message: impl AsRef<str>) -> Self {
        let message = message.as_ref();
        Error::Parse {
            field: clip(&field.into()),
            message: clip_message(message),
            check: Rule::of_parser(message).map(Box::new),
        }
    }

    /// This error with its rule as data (for an invalid or a parse error;
    /// the others have no rule to state).
    pub fn with(mut self, rule: Rule) -> Self {
        if let Error::Invalid { check, .. } | Error::Parse { check, .. } = &mut self {
            *check = Some(Box::new(rule));
        }
        self
    }

    /// The rule as data, when the error states one.
    pub fn check(&self) -> Option<&Rule> {
        match self {
            Error::Invalid { check, .. } | Error::Parse { check, .. } => check.as_deref(),
            Error::Numerical { .. } | Error::Internal { .. } => None,
        }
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
            Error::Invalid { field, value, rule, .. } => write!(f, "{field} = {value}: {rule}"),
            Error::Parse { field, message, .. } if field.is_empty() || field == "." => {
                write!(f, "invalid input: {message}")
            }
            Error::Parse { field, message, .. } => write!(f, "{field}: {message}"),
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
    /// The rule as data ([`Rule`]), for the page's words; `None` when only
    /// the text states it.
    pub check: Option<Rule>,
    /// The whole message, as the CLI prints it.
    pub message: String,
}

impl From<&Error> for ErrorInfo {
    fn from(e: &Error) -> Self {
        let message = e.to_string();
        let kind = e.kind();
        match e {
            Error::Invalid { field, value, rule, check } => ErrorInfo {
                kind,
                field: field.clone(),
                value: Some(value.clone()),
                rule: rule.clone(),
                context: None,
                check: check.as_deref().cloned(),
                message,
            },
            Error::Parse { field, message: why, check } => ErrorInfo {
                kind,
                field: field.clone(),
                value: None,
                rule: why.clone(),
                context: None,
                check: check.as_deref().cloned(),
                message,
            },
            Error::Numerical { context, message: why } | Error::Internal { context, message: why } => ErrorInfo {
                kind,
                field: String::new(),
                value: None,
                rule: why.clone(),
                context: Some(context.clone()),
                check: None,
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

    /// The first error of a config, and its rule as data.
    fn refusal(text: &str) -> (String, Option<Rule>) {
        let e = crate::config::Config::from_json(text).and_then(|c| c.to_spec()).unwrap_err();
        (e.field().to_string(), e.check().cloned())
    }

    fn range(lo: f64, hi: f64, unit: &str, open: (bool, bool), supported: bool) -> Option<Rule> {
        Some(Rule::Range { lo, hi, lo_open: open.0, hi_open: open.1, unit: unit.into(), supported })
    }

    #[test]
    fn each_refusal_carries_its_rule_as_data() {
        let cases: Vec<(&str, &str, Option<Rule>)> = vec![
            (r#"{"band_rad_s":[600,500]}"#, "band_rad_s", Some(Rule::Ordered)),
            (r#"{"band_rad_s":[0,500]}"#, "band_rad_s", Some(Rule::Positive)),
            (r#"{"band_rad_s":[1e-9,500]}"#, "band_rad_s", range(1e-6, 1e7, "rad/s", (false, false), false)),
            (r#"{"samples":0}"#, "samples", Some(Rule::Integer { lo: 1, hi: Some(crate::montecarlo::MAX_SAMPLES) })),
            (r#"{"seed":1e20}"#, "seed", Some(Rule::Integer { lo: 0, hi: Some(crate::montecarlo::MAX_SEED) })),
            (r#"{"samples":-5}"#, "samples", Some(Rule::Integer { lo: 0, hi: None })),
            (r#"{"parameters":{"ms":{"cov":-0.1}}}"#, "parameters.ms.cov", range(0.0, 1.0, "", (false, true), false)),
            (
                r#"{"parameters":{"cs2":{"mean":1e9}}}"#,
                "parameters.cs2.mean",
                range(1e1, 1e6, "N s/m", (false, false), true),
            ),
            (r#"{"parameters":{"ms":{"mean":-3}}}"#, "parameters.ms.mean", Some(Rule::Positive)),
            (
                r#"{"road":{"speed":1e6}}"#,
                "road.speed",
                range(crate::road::MIN_SPEED_M_S, crate::road::MAX_SPEED_M_S, "m/s", (false, false), false),
            ),
            (r#"{"road":{"a_b":-1}}"#, "road.a_b", Some(Rule::Positive)),
            (r#"{"samples":1,"samples":2}"#, "samples", Some(Rule::DuplicateKey)),
            (
                r#"{"road":{"class":"Z"}}"#,
                "road.class",
                Some(Rule::OneOf { allowed: "ABCDEFGH".chars().map(String::from).collect() }),
            ),
            (
                r#"{"road":{"rear_input":"both"}}"#,
                "road.rear_input",
                Some(Rule::OneOf { allowed: vec!["independent".into(), "delayed".into()] }),
            ),
            (
                r#"{"samples":"many"}"#,
                "samples",
                Some(Rule::Type { expected: "u64".into(), found: "string".into(), value: Some("many".into()) }),
            ),
            (
                r#"{"samples":2.5}"#,
                "samples",
                Some(Rule::Type { expected: "u64".into(), found: "floating point".into(), value: Some("2.5".into()) }),
            ),
        ];
        for (text, field, want) in cases {
            assert_eq!(refusal(text), (field.to_string(), want), "{text}");
        }
        let (field, check) = refusal(r#"{"sampels":1}"#);
        match check {
            Some(Rule::UnknownField { allowed }) => {
                assert!(allowed.iter().any(|k| k == "samples"), "{field}: {allowed:?}")
            }
            other => panic!("{other:?}"),
        }
        let (field, check) = refusal(r#"{"correlation":[{"a":"ms","b":"Is","rho":1}]}"#);
        assert_eq!((field.as_str(), check), ("correlation[0].rho", range(-1.0, 1.0, "", (true, true), false)));
        let (field, check) = refusal(r#"{"seat":{"x":5}}"#);
        assert!(
            field == "seat.x" && matches!(check, Some(Rule::Wheelbase { lo, hi }) if lo < 0.0 && hi > 0.0),
            "{check:?}"
        );
        // A rule only words state has no data; the words are unchanged.
        let e = Error::invalid("method", "x", "must be modal or exact");
        assert_eq!((e.check(), e.to_string().as_str()), (None, "method = x: must be modal or exact"));
    }

    #[test]
    fn the_rule_serialises_with_its_code() {
        let e =
            Error::invalid("samples", 0, "must be an integer from 1 to 10").with(Rule::Integer { lo: 1, hi: Some(10) });
        let v = serde_json::to_value(ErrorInfo::from(&e)).unwrap();
        assert_eq!(v["check"], serde_json::json!({"code": "integer", "lo": 1, "hi": 10}));
        assert_eq!(v["rule"], "must be an integer from 1 to 10");
        let r = Rule::Range { lo: 0.0, hi: 1.0, lo_open: false, hi_open: true, unit: String::new(), supported: false };
        assert_eq!(
            serde_json::to_value(r).unwrap(),
            serde_json::json!({"code": "range", "lo": 0.0, "hi": 1.0, "lo_open": false, "hi_open": true, "unit": "", "supported": false})
        );
        assert_eq!(serde_json::to_value(Rule::DuplicateKey).unwrap(), serde_json::json!({"code": "duplicate_key"}));
        assert_eq!(ErrorInfo::from(&Error::numerical("a", "b")).check, None);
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
