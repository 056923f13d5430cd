//! Reading a configuration document, one way at every entry point (the
//! CLI's `--config`, the page's links, imported files and reports): bytes to
//! text (UTF-8, a leading byte-order mark allowed; UTF-16 when it starts with
//! its byte-order mark), and text to a JSON value, bounded in size and depth,
//! with a key given twice refused rather than the last one quietly winning.

use crate::error::{Error, Result};
use serde::de::{DeserializeSeed, Deserializer, Error as _, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::cell::RefCell;
use std::fmt;

/// Deepest nesting accepted in a configuration document.
pub const MAX_JSON_DEPTH: usize = 32;
/// Largest configuration document accepted, bytes (of UTF-8 text).
pub const MAX_JSON_BYTES: usize = 1 << 20;

const BOM: char = '\u{feff}';

/// The text of a document's bytes: UTF-8, or UTF-16 (little or big endian)
/// when the bytes start with its byte-order mark; a leading byte-order mark
/// is dropped. Anything else is refused, naming the first bad byte.
pub fn decode_text(bytes: &[u8]) -> Result<String> {
    let utf16 = |be: bool| {
        let body = &bytes[2..];
        if !body.len().is_multiple_of(2) {
            return Err(Error::parse(".", "UTF-16 text with an odd number of bytes"));
        }
        let units = body.chunks_exact(2).map(|c| {
            if be {
                u16::from_be_bytes([c[0], c[1]])
            } else {
                u16::from_le_bytes([c[0], c[1]])
            }
        });
        char::decode_utf16(units)
            .collect::<std::result::Result<String, _>>()
            .map_err(|e| Error::parse(".", format!("not valid UTF-16 text ({e})")))
    };
    let text = match bytes {
        [0xFF, 0xFE, ..] => utf16(false)?,
        [0xFE, 0xFF, ..] => utf16(true)?,
        _ => String::from_utf8(bytes.to_vec()).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            Error::parse(
                ".",
                format!("not UTF-8 text (byte {at} is not part of a UTF-8 character; save the file as UTF-8)"),
            )
        })?,
    };
    Ok(text.strip_prefix(BOM).map(str::to_string).unwrap_or(text))
}

/// Parse JSON text into a value: at most [`MAX_JSON_BYTES`] bytes and
/// [`MAX_JSON_DEPTH`] levels, a leading byte-order mark dropped, every key of
/// an object given once (`parameters.ms: duplicate key`, naming its path).
pub fn parse_json(text: &str) -> Result<Value> {
    parse_json_limited(text, MAX_JSON_BYTES)
}

/// [`parse_json`] with another size limit, for the larger documents halfcar
/// itself writes (results files, a report's embedded data).
pub fn parse_json_limited(text: &str, max_bytes: usize) -> Result<Value> {
    let text = text.strip_prefix(BOM).unwrap_or(text);
    if text.len() > max_bytes {
        return Err(Error::parse(".", format!("document larger than {max_bytes} bytes")));
    }
    if json_depth(text) > MAX_JSON_DEPTH {
        return Err(Error::parse(".", format!("nested deeper than {MAX_JSON_DEPTH} levels")));
    }
    let duplicate = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = Strict { path: String::new(), duplicate: &duplicate }.deserialize(&mut de).and_then(|v| {
        de.end()?;
        Ok(v)
    });
    match (parsed, duplicate.into_inner()) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        // serde_json appends " at line L column C": keep it (it helps), on one line.
        (Err(e), None) => Err(Error::parse(".", e.to_string().replace('\n', " "))),
    }
}

/// Builds a [`Value`] as serde_json's own does, but refuses a repeated key,
/// leaving the error (with the key's path) in `duplicate`.
struct Strict<'a> {
    path: String,
    duplicate: &'a RefCell<Option<Error>>,
}

impl Strict<'_> {
    fn child(&self, path: String) -> Strict<'_> {
        Strict { path, duplicate: self.duplicate }
    }
}

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> std::result::Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> std::result::Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> std::result::Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E>(self, v: u64) -> std::result::Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> std::result::Result<Value, E> {
        Number::from_f64(v).map(Value::Number).ok_or_else(|| E::custom("not a finite number"))
    }

    fn visit_str<E>(self, v: &str) -> std::result::Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> std::result::Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> std::result::Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(x) = seq.next_element_seed(self.child(format!("{}[{}]", self.path, items.len())))? {
            items.push(x);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = if self.path.is_empty() { key.clone() } else { format!("{}.{key}", self.path) };
            if out.contains_key(&key) {
                *self.duplicate.borrow_mut() = Some(Error::parse(path, "duplicate key: each key may be given once"));
                return Err(A::Error::custom("duplicate key"));
            }
            let value = map.next_value_seed(self.child(path))?;
            out.insert(key, value);
        }
        Ok(Value::Object(out))
    }
}

/// Nesting depth of a JSON text (brackets outside strings), checked before
/// parsing so that hostile input cannot exhaust the stack.
fn json_depth(text: &str) -> usize {
    let (mut depth, mut max, mut in_str, mut esc) = (0usize, 0usize, false, false);
    for c in text.chars() {
        if in_str {
            match (esc, c) {
                (true, _) => esc = false,
                (false, '\\') => esc = true,
                (false, '"') => in_str = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '{' | '[' => {
                depth += 1;
                max = max.max(depth);
            }
            '}' | ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    max
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn a_key_given_twice_is_refused_with_its_path() {
        for (text, field) in [
            (r#"{"samples": 0, "samples": 1000}"#, "samples"),
            (r#"{"parameters": {"ms": {"mean": -5}, "ms": {"mean": 1500}}}"#, "parameters.ms"),
            (r#"{"parameters": {"ms": {"mean": 1, "mean": 2}}}"#, "parameters.ms.mean"),
            (r#"{"band_rad_s": [{"a": 1, "a": 2}]}"#, "band_rad_s[0].a"),
        ] {
            let e = parse_json(text).unwrap_err();
            assert_eq!(e.field(), field, "{text}: {e}");
            assert!(e.to_string().contains("duplicate key"), "{e}");
        }
        // Equal keys in different objects are fine.
        assert!(parse_json(r#"{"parameters": {"ms": {"mean": 1}, "Is": {"mean": 1}}, "road": {"speed": 1}}"#).is_ok());
    }

    #[test]
    fn same_values_as_serde_json() {
        let text = r#"{"a": [1, -2, 3.5, 1e-320, 18446744073709551615, true, null, "x\u00e9"], "b": {"c": {}}}"#;
        assert_eq!(parse_json(text).unwrap(), serde_json::from_str::<Value>(text).unwrap());
        assert!(parse_json(r#"{"a": 1} trailing"#).is_err());
        assert!(parse_json("").is_err());
    }

    #[test]
    fn bom_and_utf16_are_read_other_encodings_refused() {
        let doc = r#"{"samples": 5}"#;
        assert_eq!(decode_text(doc.as_bytes()).unwrap(), doc);
        let bom8 = [&[0xEF, 0xBB, 0xBF][..], doc.as_bytes()].concat();
        assert_eq!(decode_text(&bom8).unwrap(), doc);
        let le: Vec<u8> = [0xFF, 0xFE].into_iter().chain(doc.encode_utf16().flat_map(u16::to_le_bytes)).collect();
        let be: Vec<u8> = [0xFE, 0xFF].into_iter().chain(doc.encode_utf16().flat_map(u16::to_be_bytes)).collect();
        assert_eq!(decode_text(&le).unwrap(), doc);
        assert_eq!(decode_text(&be).unwrap(), doc);
        assert!(parse_json(&format!("{BOM}{doc}")).is_ok());
        let latin1 = b"{\"x\": \"caf\xe9\"}";
        let e = decode_text(latin1).unwrap_err();
        assert!(e.to_string().contains("not UTF-8 text (byte 10 "), "{e}");
        assert!(decode_text(&[0xFF, 0xFE, 0x41]).is_err(), "odd UTF-16 length");
    }
}
