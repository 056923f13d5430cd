//! One rule for a whole number, whether a document gives it (`"samples":
//! 1e3`) or the command line (`--samples 1e3`): any JSON number syntax whose
//! value is whole and ≥ 0. A value too large for an integer is kept as it
//! was given, so that the field's range check echoes it (`samples = 1e20:
//! must be an integer from 1 to …`), never a saturated 2^64 − 1.

use serde::de::{self, Unexpected, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// A whole number ≥ 0 as given: its value when it fits `u64`, else the
/// number as written (for the message that refuses it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Whole {
    /// The value.
    Int(u64),
    /// A whole number ≥ 2^64, as given (`1e20`, `18446744073709551616`).
    Big(String),
}

/// Why a number is not a [`Whole`]: as serde words it for a `u64`, so that a
/// document's message and the page's words for it are those of a `u64` field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotWhole {
    /// Below 0 (a whole number, or the float when beyond `i64`).
    Negative(f64),
    /// Not a whole number (`2.5`), or not finite.
    Fraction(f64),
}

impl Whole {
    /// The value, when it is at most `max`.
    pub fn at_most(&self, max: u64) -> Option<u64> {
        match self {
            Whole::Int(n) if *n <= max => Some(*n),
            _ => None,
        }
    }

    /// A JSON number (a document's, or the command line's text read as one)
    /// as a whole number; `shown` is how it was written, kept when too large.
    pub fn of_number(n: &serde_json::Number, shown: impl FnOnce() -> String) -> Result<Whole, NotWhole> {
        if let Some(u) = n.as_u64() {
            return Ok(Whole::Int(u));
        }
        if let Some(i) = n.as_i64() {
            return Err(NotWhole::Negative(i as f64));
        }
        let x = n.as_f64().unwrap_or(f64::NAN);
        Whole::of_f64(x, shown)
    }

    /// A float as a whole number: exactly its integer when below 2^64 (a
    /// cast would saturate beyond), kept as `shown` when larger.
    fn of_f64(x: f64, shown: impl FnOnce() -> String) -> Result<Whole, NotWhole> {
        const TWO_64: f64 = 18_446_744_073_709_551_616.0;
        if !(x.is_finite() && x.fract() == 0.0) {
            Err(NotWhole::Fraction(x))
        } else if x < 0.0 {
            Err(NotWhole::Negative(x))
        } else if x < TWO_64 {
            Ok(Whole::Int(x as u64))
        } else {
            Ok(Whole::Big(shown()))
        }
    }

    /// Text as a whole number, by the rule of a document's: JSON number
    /// syntax (`1000`, `1e3`, `1000.0`; no sign `+`, no spaces). `None` for
    /// text that is not a number at all.
    pub fn parse(text: &str) -> Option<Result<Whole, NotWhole>> {
        if text.trim() != text {
            return None; // JSON allows spaces around a number; an argument is the number alone
        }
        let n: serde_json::Number = serde_json::from_str(text).ok()?;
        Some(Whole::of_number(&n, || text.to_string()))
    }
}

impl From<u64> for Whole {
    fn from(n: u64) -> Self {
        Whole::Int(n)
    }
}

impl fmt::Display for Whole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Whole::Int(n) => write!(f, "{n}"),
            Whole::Big(text) => f.write_str(text),
        }
    }
}

impl fmt::Display for NotWhole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotWhole::Negative(_) => f.write_str("must be a whole number ≥ 0"),
            NotWhole::Fraction(_) => f.write_str("must be a whole number"),
        }
    }
}

impl Serialize for Whole {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Whole::Int(n) => s.serialize_u64(*n),
            // Never in a valid config; a refused one echoed (`Config::filled`) keeps its number.
            Whole::Big(text) => match text.parse::<f64>() {
                Ok(x) => s.serialize_f64(x),
                Err(_) => s.serialize_str(text),
            },
        }
    }
}

impl<'de> Deserialize<'de> for Whole {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Whole;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("u64")
            }
            fn visit_u64<E: de::Error>(self, n: u64) -> Result<Whole, E> {
                Ok(Whole::Int(n))
            }
            fn visit_i64<E: de::Error>(self, n: i64) -> Result<Whole, E> {
                u64::try_from(n).map(Whole::Int).map_err(|_| E::invalid_value(Unexpected::Signed(n), &self))
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Whole, E> {
                // The float in short form (`1e20`): the closest to its text a parsed document keeps.
                let shown = || crate::error::Num(x).to_string();
                Whole::of_f64(x, shown).map_err(|e| match e {
                    NotWhole::Negative(x) | NotWhole::Fraction(x) => E::invalid_type(Unexpected::Float(x), &self),
                })
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rule_for_text_and_documents() {
        for (text, want) in [
            ("1000", Whole::Int(1000)),
            ("1e3", Whole::Int(1000)),
            ("1000.0", Whole::Int(1000)),
            ("18446744073709551615", Whole::Int(u64::MAX)),
            ("1e20", Whole::Big("1e20".into())),
            ("18446744073709551616", Whole::Big("18446744073709551616".into())),
        ] {
            assert_eq!(Whole::parse(text), Some(Ok(want.clone())), "{text}");
            // A document's number reads the same (after the config's pre-pass), the large ones
            // shown as serde_json writes the parsed float.
            let doc: Whole = serde_json::from_value(crate::config::text::parse_json(text).unwrap()).unwrap();
            match (&doc, &want) {
                (Whole::Big(d), Whole::Big(_)) => assert!(d.parse::<f64>().unwrap() >= 1.8e19, "{d}"),
                _ => assert_eq!(doc, want, "{text}"),
            }
        }
        assert_eq!(Whole::parse("1e20").unwrap().unwrap().to_string(), "1e20");
        assert_eq!(Whole::parse("2.5"), Some(Err(NotWhole::Fraction(2.5))));
        assert_eq!(Whole::parse("-1"), Some(Err(NotWhole::Negative(-1.0))));
        assert_eq!(Whole::parse("-1e30"), Some(Err(NotWhole::Negative(-1e30))));
        for bad in ["", "abc", "0x10", "+5", " 5", "1e3.5", "NaN", "inf", "1e400"] {
            assert_eq!(Whole::parse(bad), None, "{bad:?}");
        }
        assert_eq!(Whole::Int(7).at_most(7), Some(7));
        assert_eq!(Whole::Int(8).at_most(7), None);
        assert_eq!(Whole::Big("1e20".into()).at_most(u64::MAX), None);
    }
}
