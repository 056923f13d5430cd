//! The inputs in which two runs differ, in words.
//!
//! Derived from the config structure itself: both runs' complete configs
//! ([`Config::from_spec`], defaults filled) are serialised and their JSON
//! trees compared leaf by leaf, in the order the config writes its fields.
//! Every changed leaf is one [`ChangedInput`], named by a table of labels
//! for the known paths and, for a path without one (a field added later),
//! by a readable fallback made from the path itself, so that no field can be
//! left out of a comparison. Arrays (the band, the correlation list) are
//! compared as one leaf and read as a whole.

use crate::config::Config;
use crate::error::Num;
use crate::montecarlo::RunSpec;
use crate::params::Param;
use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Serialize;
use serde_json::Value;

/// One input that differs between two runs: its config field path, its
/// label, both values as JSON (null where the config does not write the
/// field: its default) and in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChangedInput {
    /// Field path, as the config and its errors name it (`parameters.cs2.mean`, `band_rad_s`).
    pub field: String,
    /// The field in words (`Rear suspension damping, mean`; symbols in the `x_y` notation of the page's
    /// and the report's `rich`).
    pub label: String,
    /// The value in the baseline's config (null: not written, its default).
    pub baseline: Value,
    /// The value in the current config (null: not written, its default).
    pub current: Value,
    /// The baseline's value in words, with its unit (`1000 N s/m`, `none`).
    pub baseline_text: String,
    /// The current value in words.
    pub current_text: String,
}

/// The inputs in which `b` differs from `a`, in config order (parameters in
/// [`Param::ALL`] order, mean, CoV, distribution; correlation; geometry;
/// sampling; road; seat; band; method; N; seed; target; limits; and any
/// field added later where the config writes it). A road given by its ISO
/// class is compared by class (the A_b it means is not a second input);
/// between a class and a free A_b both fields change.
pub fn changed_inputs(a: &RunSpec, b: &RunSpec) -> Vec<ChangedInput> {
    let (ta, tb) = (tree(a), tree(b));
    let mut out = Vec::new();
    diff(&mut Vec::new(), Some(&ta), Some(&tb), &mut out);
    out
}

/// A JSON tree whose objects keep the order in which they were written.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    /// A number, string, boolean, null or array (compared whole).
    Leaf(Value),
    /// An object's entries in written order.
    Object(Vec<(String, Node)>),
}

impl Node {
    fn value(&self) -> Value {
        match self {
            Node::Leaf(v) => v.clone(),
            Node::Object(entries) => Value::Object(entries.iter().map(|(k, n)| (k.clone(), n.value())).collect()),
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Node;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_bool<E>(self, x: bool) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(x.into()))
            }
            fn visit_i64<E>(self, x: i64) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(x.into()))
            }
            fn visit_u64<E>(self, x: u64) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(x.into()))
            }
            fn visit_f64<E>(self, x: f64) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(x.into()))
            }
            fn visit_str<E>(self, x: &str) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(x.into()))
            }
            fn visit_unit<E>(self) -> std::result::Result<Node, E> {
                Ok(Node::Leaf(Value::Null))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> std::result::Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(x) = s.next_element::<Value>()? {
                    items.push(x);
                }
                Ok(Node::Leaf(Value::Array(items)))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> std::result::Result<Node, A::Error> {
                let mut entries = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, Node>()? {
                    entries.push((k, v));
                }
                Ok(Node::Object(entries))
            }
        }
        d.deserialize_any(V)
    }
}

/// The complete config of `spec` as an ordered tree (the text the config
/// writes, read back keeping its order: serde_json's own maps sort keys).
fn tree(spec: &RunSpec) -> Node {
    let text = serde_json::to_string(&Config::from_spec(spec)).unwrap_or_default();
    serde_json::from_str(&text).unwrap_or(Node::Object(Vec::new()))
}

/// The keys of two objects in written order: `a`'s, each of `b`'s own keys
/// placed before the key that follows it in `b` (or last), so that a key
/// that only one side writes keeps its place among the others.
fn merged_keys<'a>(a: &'a [(String, Node)], b: &'a [(String, Node)]) -> Vec<&'a str> {
    let mut keys: Vec<&str> = a.iter().map(|(k, _)| k.as_str()).collect();
    let mut next: Option<&str> = None;
    for (k, _) in b.iter().rev() {
        if !keys.contains(&k.as_str()) {
            let at = next.and_then(|n| keys.iter().position(|x| *x == n)).unwrap_or(keys.len());
            keys.insert(at, k);
        }
        next = Some(k);
    }
    keys
}

fn diff(path: &mut Vec<String>, a: Option<&Node>, b: Option<&Node>, out: &mut Vec<ChangedInput>) {
    let entries = |n: Option<&Node>| match n {
        Some(Node::Object(e)) => Some(e.clone()),
        None => Some(Vec::new()),
        Some(Node::Leaf(_)) => None,
    };
    let objects = matches!(a, Some(Node::Object(_))) || matches!(b, Some(Node::Object(_)));
    if let (true, Some(ea), Some(eb)) = (objects, entries(a), entries(b)) {
        for k in merged_keys(&ea, &eb) {
            let child = |e: &[(String, Node)]| e.iter().find(|(x, _)| x == k).map(|(_, n)| n.clone());
            path.push(k.to_string());
            diff(path, child(&ea).as_ref(), child(&eb).as_ref(), out);
            path.pop();
        }
        return;
    }
    let (x, y) = (a.map_or(Value::Null, Node::value), b.map_or(Value::Null, Node::value));
    if x != y {
        out.push(ChangedInput {
            field: path.join("."),
            label: label(path),
            baseline_text: words(path, &x),
            current_text: words(path, &y),
            baseline: x,
            current: y,
        });
    }
}

fn param(key: &str) -> Option<Param> {
    Param::ALL.into_iter().find(|p| p.key() == key)
}

/// An output's words and unit by its key (any method's, or an r.m.s.).
fn output(key: &str) -> Option<crate::montecarlo::OutputInfo> {
    crate::montecarlo::outputs(crate::spectral::Method::Exact)
        .into_iter()
        .chain(crate::montecarlo::rms_outputs())
        .find(|o| o.key == key)
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// The label of a config path: the table of known paths, else the path's
/// own words (`geometry.wheelbase` → `Geometry: wheelbase`, underscores as spaces).
pub(crate) fn label(path: &[String]) -> String {
    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    known_label(&p).unwrap_or_else(|| fallback_label(&p))
}

/// The label of a path of the table, if it has one.
fn known_label(p: &[&str]) -> Option<String> {
    match p {
        ["parameters", key, what] => param(key).and_then(|q| {
            let what = match *what {
                "mean" => "mean",
                "cov" => "CoV",
                "distribution" => "distribution",
                _ => return None,
            };
            Some(format!("{}, {what}", capital(q.info().label)))
        }),
        ["correlation"] => Some("Correlations".into()),
        ["geometry", "wheelbase"] => Some("Wheelbase".into()),
        ["sampling"] => Some("Sampling".into()),
        ["road", "a_b"] => Some("Road roughness A_b".into()),
        ["road", "speed"] => Some("Speed v".into()),
        ["road", "class"] => Some("Road class".into()),
        ["road", "rear_input"] => Some("Rear wheel input".into()),
        ["seat", "x"] => Some("Seat position x".into()),
        ["band_rad_s"] => Some("Band".into()),
        ["method"] => Some("Response method".into()),
        ["samples"] => Some("Samples N".into()),
        ["seed"] => Some("Seed".into()),
        ["target", "output"] => Some("Target: output".into()),
        ["target", "statistic"] => Some("Target: statistic".into()),
        ["target", "relative_se"] => Some("Target: relative standard error".into()),
        ["limits", key] => Some(format!("Limit on {}", output(key).map_or_else(|| key.replace('_', " "), |o| o.label))),
        _ => None,
    }
}

/// A path without a label in words: its segments, underscores as spaces.
fn fallback_label(p: &[&str]) -> String {
    let mut s = p.iter().map(|x| x.replace('_', " ")).collect::<Vec<_>>().join(": ");
    s = capital(&s);
    if s.is_empty() {
        "Inputs".into()
    } else {
        s
    }
}

/// Whether `label` came from the table of known paths (for the test that every field has one).
#[cfg(all(test, not(target_arch = "wasm32")))]
pub(crate) fn is_known(path: &[String]) -> bool {
    known_label(&path.iter().map(String::as_str).collect::<Vec<_>>()).is_some()
}

/// A value of path `path` in words, with its unit; `null` is the field
/// not written, read as its default.
pub(crate) fn words(path: &[String], v: &Value) -> String {
    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    if v.is_null() {
        return match p.as_slice() {
            ["sampling"] => "random".into(),
            ["geometry", "wheelbase"] => "free".into(),
            ["correlation"] => "none".into(),
            ["road", "a_b"] => "none (a road class is given)".into(),
            ["road", "class"] => "none (A_b is given)".into(),
            ["target", ..] => "no target".into(),
            ["limits", ..] => "no limit".into(),
            _ => "not given (its default)".into(),
        };
    }
    let number = |unit: &str| match v.as_f64() {
        Some(x) if unit.is_empty() => number_words(v, x),
        Some(x) => format!("{} {unit}", number_words(v, x)),
        None => plain(v),
    };
    match p.as_slice() {
        ["parameters", key, "mean"] => number(param(key).map_or("", |q| q.info().unit)),
        ["road", "a_b"] | ["seat", "x"] => number("m"),
        ["road", "speed"] => number("m/s"),
        ["limits", key] => number(&output(key).map_or_else(String::new, |o| o.unit)),
        ["band_rad_s"] => match v.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect::<Vec<_>>()) {
            Some(b) if b.len() == 2 => {
                let two_pi = 2.0 * std::f64::consts::PI;
                format!("{}–{} rad/s ({}–{} Hz)", Num(b[0]), Num(b[1]), Num(b[0] / two_pi), Num(b[1] / two_pi))
            }
            _ => plain(v),
        },
        ["correlation"] => match v.as_array() {
            Some(pairs) if pairs.is_empty() => "none".into(),
            Some(pairs) => pairs
                .iter()
                .map(|c| match (c["a"].as_str(), c["b"].as_str(), c["rho"].as_f64()) {
                    (Some(x), Some(y), Some(rho)) => format!("{x}–{y} ρ = {}", Num(rho)),
                    _ => plain(c),
                })
                .collect::<Vec<_>>()
                .join(", "),
            None => plain(v),
        },
        _ => plain(v),
    }
}

fn number_words(v: &Value, x: f64) -> String {
    if v.is_u64() || v.is_i64() {
        v.to_string()
    } else {
        Num(x).to_string()
    }
}

/// Any JSON value in words: numbers short, strings bare, lists joined,
/// objects as `key value` pairs.
fn plain(v: &Value) -> String {
    match v {
        Value::Null => "none".into(),
        Value::Bool(b) => (if *b { "yes" } else { "no" }).into(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), |x| number_words(v, x)),
        Value::String(s) => s.clone(),
        Value::Array(a) if a.is_empty() => "none".into(),
        Value::Array(a) => a.iter().map(plain).collect::<Vec<_>>().join(", "),
        Value::Object(m) => {
            m.iter().map(|(k, x)| format!("{} {}", k.replace('_', " "), plain(x))).collect::<Vec<_>>().join(", ")
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn spec(v: &Value) -> crate::error::Result<RunSpec> {
        Config::from_value(v.clone()).and_then(|c| c.to_spec())
    }

    /// Every leaf of `v` with its path (an array is one leaf).
    fn leaves(v: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
        match v {
            Value::Object(m) => m.iter().for_each(|(k, x)| {
                path.push(k.clone());
                leaves(x, path, out);
                path.pop();
            }),
            _ => out.push(path.clone()),
        }
    }

    /// Another value for a leaf: numbers moved, strings to another of their
    /// kind, arrays with their last number moved.
    fn other(path: &[String], v: &Value) -> Value {
        match v {
            Value::Number(n) if n.is_u64() => (n.as_u64().unwrap() + 1).into(),
            Value::Number(n) => {
                let x = n.as_f64().unwrap();
                (if x == 0.0 { 0.01 } else { x * 1.05 }).into()
            }
            Value::String(s) => {
                let alt = [
                    ("normal", "lognormal"),
                    ("lognormal", "normal"),
                    ("modal", "exact"),
                    ("independent", "delayed"),
                    ("C", "D"),
                    ("lhs", "sobol"),
                    ("fixed", "free"),
                    ("mean", "std"),
                    ("body", "pitch"),
                ];
                let (_, to) = alt
                    .iter()
                    .find(|(from, _)| from == s)
                    .unwrap_or_else(|| panic!("{}: add another value for {s:?} to this test", path.join(".")));
                (*to).into()
            }
            Value::Array(items) => {
                let mut items = items.clone();
                match items.last_mut() {
                    Some(Value::Object(pair)) => pair["rho"] = (pair["rho"].as_f64().unwrap() / 2.0).into(),
                    Some(x) => *x = (x.as_f64().unwrap() * 0.9).into(),
                    None => panic!("{}: an empty list", path.join(".")),
                }
                Value::Array(items)
            }
            other => panic!("{}: a leaf {other} this test cannot change", path.join(".")),
        }
    }

    fn set(v: &mut Value, path: &[String], x: Value) {
        let mut at = v;
        for k in path {
            at = &mut at[k.as_str()];
        }
        *at = x;
    }

    /// Every field of the config, changed alone, is listed, under a label of
    /// the table, with both values in words: the walk goes over the complete
    /// configs' JSON trees, so a field added to the config is tried too.
    #[test]
    fn every_config_field_changed_alone_is_listed_in_words() {
        let bases = [
            r#"{"parameters":{"ms":{"cov":0.1},"ks1":{"cov":0.1},"ks2":{"cov":0.1}},
                "correlation":[{"a":"ks1","b":"ks2","rho":0.5}],"geometry":{"wheelbase":"fixed"},
                "sampling":"lhs","seat":{"x":0.2},"limits":{"body":0.05},"samples":64}"#,
            r#"{"road":{"class":"C"},"target":{"output":"body","statistic":"mean","relative_se":0.05},"samples":64}"#,
        ];
        let mut all = std::collections::BTreeSet::new();
        let mut covered = std::collections::BTreeSet::new();
        for text in bases {
            let base = Config::from_json(text).unwrap().to_spec().unwrap();
            let tree = serde_json::to_value(Config::from_spec(&base)).unwrap();
            let mut paths = Vec::new();
            leaves(&tree, &mut Vec::new(), &mut paths);
            for path in paths {
                let field = path.join(".");
                all.insert(field.clone());
                let mut changed = tree.clone();
                let mut at = &tree;
                for k in &path {
                    at = &at[k.as_str()];
                }
                set(&mut changed, &path, other(&path, at));
                let Ok(b) = spec(&changed) else { continue }; // e.g. l2's CoV under a fixed wheelbase
                covered.insert(field.clone());
                let list = changed_inputs(&base, &b);
                let c =
                    list.iter().find(|c| c.field == field).unwrap_or_else(|| panic!("{field} not listed: {list:?}"));
                assert!(is_known(&path), "{field}: add a label for it (its fallback reads {:?})", c.label);
                assert!(
                    !c.baseline_text.is_empty() && c.baseline_text != c.current_text,
                    "{field}: {} → {}",
                    c.baseline_text,
                    c.current_text
                );
                for t in [&c.baseline_text, &c.current_text] {
                    assert!(!t.contains("null") && !t.contains('{') && !t.contains("[object"), "{field}: {t}");
                }
            }
        }
        let missed: Vec<_> = all.difference(&covered).collect();
        assert!(missed.is_empty(), "no valid change tried for {missed:?}");
        // Every top-level key of the config is among them (sampling, geometry, correlation, target, limits too).
        for key in ["parameters", "correlation", "geometry", "sampling", "road", "seat", "band_rad_s", "method"] {
            assert!(all.iter().any(|f| f == key || f.starts_with(&format!("{key}."))), "{key}");
        }
        for key in ["samples", "seed", "target", "limits"] {
            assert!(all.iter().any(|f| f == key || f.starts_with(&format!("{key}."))), "{key}");
        }
    }

    fn listed(a: &str, b: &str) -> Vec<String> {
        let (a, b) =
            (Config::from_json(a).unwrap().to_spec().unwrap(), Config::from_json(b).unwrap().to_spec().unwrap());
        changed_inputs(&a, &b)
            .into_iter()
            .map(|c| format!("{}: {} → {}", c.label, c.baseline_text, c.current_text))
            .collect()
    }

    /// Keys written by one side only keep their config order.
    #[test]
    fn keys_of_one_side_keep_their_place() {
        let o = |keys: &[&str]| keys.iter().map(|k| (k.to_string(), Node::Leaf(Value::Null))).collect::<Vec<_>>();
        let (a, b) = (o(&["speed", "class", "rear"]), o(&["a_b", "speed", "rear"]));
        assert_eq!(merged_keys(&a, &b), ["a_b", "speed", "class", "rear"]);
        let (a, b) = (o(&["seed", "target"]), o(&["seed", "limits"]));
        assert_eq!(merged_keys(&a, &b), ["seed", "target", "limits"]);
        let (a, b) = (o(&["x"]), o(&["p", "q", "x", "r"]));
        assert_eq!(merged_keys(&a, &b), ["p", "q", "x", "r"]);
    }

    /// The inputs the comparison used not to see, and the objects it showed
    /// raw: each in words, the default of a field not written named.
    #[test]
    fn sampling_correlation_wheelbase_target_and_limits_read_in_words() {
        assert_eq!(listed("{}", r#"{"sampling":"sobol"}"#), ["Sampling: random → sobol"]);
        assert_eq!(listed("{}", r#"{"geometry":{"wheelbase":"fixed"}}"#), ["Wheelbase: free → fixed"]);
        assert_eq!(
            listed(
                r#"{"correlation":[{"a":"ms","b":"Is","rho":-0.2}]}"#,
                r#"{"correlation":[{"a":"ms","b":"Is","rho":-0.2},{"a":"ks1","b":"ks2","rho":0.5}]}"#
            ),
            ["Correlations: ms–Is ρ = -0.2 → ms–Is ρ = -0.2, ks1–ks2 ρ = 0.5"]
        );
        assert_eq!(
            listed("{}", r#"{"correlation":[{"a":"ks1","b":"ks2","rho":0.5}]}"#),
            ["Correlations: none → ks1–ks2 ρ = 0.5"]
        );
        assert_eq!(
            listed(
                "{}",
                r#"{"target":{"output":"body","statistic":"mean","relative_se":0.01},"limits":{"pitch":1e-4}}"#
            ),
            [
                "Target: output: no target → body",
                "Target: statistic: no target → mean",
                "Target: relative standard error: no target → 0.01",
                "Limit on mean square of body pitch angle θ: no limit → 0.0001 rad²",
            ]
        );
        assert_eq!(
            listed(r#"{"limits":{"pitch":1e-4}}"#, r#"{"limits":{"pitch":2e-4}}"#),
            ["Limit on mean square of body pitch angle θ: 0.0001 rad² → 0.0002 rad²"]
        );
        assert_eq!(listed("{}", r#"{"band_rad_s":[6.283185307179586,314.1592653589793]}"#), ["Band: 3.141592653589793–502.6548245743669 rad/s (0.5–80 Hz) → 6.283185307179586–314.1592653589793 rad/s (1–50 Hz)"]);
        assert_eq!(listed("{}", r#"{"samples":20,"seed":3}"#), ["Samples N: 10000 → 20", "Seed: 1 → 3"]);
        assert!(listed(r#"{"sampling":"random"}"#, "{}").is_empty(), "random is the default, written or not");
    }

    /// A path without a label (a field added later) still reads in words.
    #[test]
    fn a_path_without_a_label_reads_in_words() {
        let path: Vec<String> = ["suspension_model", "kind"].map(String::from).into();
        assert_eq!(label(&path), "Suspension model: kind");
        assert!(!is_known(&path));
        assert_eq!(words(&path, &Value::Null), "not given (its default)");
        assert_eq!(words(&path, &serde_json::json!({"a_b": 2.5, "on": true})), "a b 2.5, on yes");
        assert_eq!(words(&path, &serde_json::json!([1, "x"])), "1, x");
    }
}
