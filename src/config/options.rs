//! The options of the page's scripting calls (`window.halfcar.run(config,
//! {workers})`, `.study`, `.sensitivity`, `.sweep`, `.simulate`), read as
//! strictly as a config: one reader for every call, so that an option name a
//! call does not know (`{worker: 2}`), a value of the wrong type (`duration:
//! "30"`, `vehicle: [3]`) or options that are not an object (`'fast'`) are
//! refused naming the option, never ignored or converted. The value comes in
//! as the JSON value the bindings' strict JS reader makes of it (a missing
//! options argument is an empty object).

use crate::error::{clip, Error, Result};
use serde::Serialize;
use serde_json::{Map, Value};

/// The most workers a page run uses (the form offers 1, 2, 4, 8 and auto;
/// the page's `workers.js` has the same bound for its choices).
pub const MAX_WORKERS: u64 = 8;

/// The speeds of a sweep: `lo` to `hi` m/s at `n` points (their rules are [`crate::sweep`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Speeds {
    /// Lowest speed, m/s.
    pub lo: f64,
    /// Highest speed, m/s.
    pub hi: f64,
    /// Number of speeds (a whole number, checked by the sweep).
    pub n: f64,
}

/// The vehicle of a ride: the mean one or sample `i` of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Vehicle {
    /// `"mean"`.
    Mean(String),
    /// A sample index (whether it is below N is the simulation's rule).
    Sample(u64),
}

/// The options of one call, each present only when given.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct CallOptions {
    /// Workers of the run, 1 to [`MAX_WORKERS`] (run, study, sensitivity, sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workers: Option<u64>,
    /// The sweep's speeds (required by sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speeds: Option<Speeds>,
    /// Simulated time, s (simulate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Time step asked for, s (simulate; default: the core's for the band).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// The vehicle (simulate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<Vehicle>,
}

/// The option names each call takes.
fn names(call: &str) -> Option<&'static [&'static str]> {
    Some(match call {
        "run" | "study" | "sensitivity" => &["workers"],
        "sweep" => &["speeds", "workers"],
        "simulate" => &["duration", "dt", "vehicle"],
        _ => return None,
    })
}

/// A value as a message shows it: text quoted and marked, anything else as its JSON.
fn shown(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{}\" (text)", clip(s)),
        other => clip(&other.to_string()),
    }
}

fn number(field: &str, v: &Value) -> Result<f64> {
    v.as_f64().filter(|_| v.is_number()).ok_or_else(|| Error::invalid(field, shown(v), "must be a number"))
}

/// Read the options of `call` (`run`, `study`, `sensitivity`, `sweep` or
/// `simulate`): an object whose keys are that call's options, each of its type.
pub fn read(call: &str, v: &Value) -> Result<CallOptions> {
    let known = names(call).ok_or_else(|| Error::internal("options", format!("no call named {call}")))?;
    let Value::Object(map) = v else {
        return Err(Error::invalid(
            "options",
            shown(v),
            format!("must be an object of {call}'s options ({})", known.join(", ")),
        ));
    };
    for key in map.keys() {
        if !known.contains(&key.as_str()) {
            return Err(Error::invalid(
                key.as_str(),
                shown(&map[key]),
                format!("is not an option of {call} (its options: {})", known.join(", ")),
            ));
        }
    }
    let mut out = CallOptions::default();
    if let Some(w) = map.get("workers") {
        let rule = format!("must be a whole number from 1 to {MAX_WORKERS}");
        out.workers = Some(
            w.as_u64()
                .filter(|n| (1..=MAX_WORKERS).contains(n))
                .ok_or_else(|| Error::invalid("workers", shown(w), rule))?,
        );
    }
    if call == "sweep" {
        out.speeds = Some(speeds(map.get("speeds"))?);
    }
    if let Some(d) = map.get("duration") {
        out.duration = Some(number("duration", d)?);
    }
    if let Some(d) = map.get("dt") {
        out.dt = Some(number("dt", d)?);
    }
    if let Some(x) = map.get("vehicle") {
        out.vehicle = Some(match x {
            Value::String(s) if s == "mean" => Vehicle::Mean(s.clone()),
            _ => Vehicle::Sample(x.as_u64().ok_or_else(|| {
                Error::invalid("vehicle", shown(x), "must be \"mean\" or a sample index (a whole number from 0)")
            })?),
        });
    }
    Ok(out)
}

fn speeds(v: Option<&Value>) -> Result<Speeds> {
    const RULE: &str = "must be {lo, hi, n}: the lowest and highest speed, m/s, and their number";
    let map: &Map<String, Value> = match v {
        Some(Value::Object(m)) => m,
        Some(other) => return Err(Error::invalid("speeds", shown(other), RULE)),
        None => return Err(Error::invalid("speeds", "none", RULE)),
    };
    if let Some(key) = map.keys().find(|k| !["lo", "hi", "n"].contains(&k.as_str())) {
        return Err(Error::invalid(format!("speeds.{key}"), shown(&map[key]), "is not a part of speeds (lo, hi, n)"));
    }
    let part = |k: &str| {
        let field = format!("speeds.{k}");
        map.get(k).ok_or_else(|| Error::invalid(&field, "none", RULE)).and_then(|x| number(&field, x))
    };
    Ok(Speeds { lo: part("lo")?, hi: part("hi")?, n: part("n")? })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use serde_json::json;

    fn refused(call: &str, v: Value) -> Error {
        read(call, &v).expect_err(&format!("{call} {v} should be refused"))
    }

    #[test]
    fn unknown_names_wrong_types_and_non_objects_are_refused_by_name() {
        for (call, v, field) in [
            ("run", json!({"worker": 99}), "worker"),
            ("run", json!("fast"), "options"),
            ("run", json!(null), "options"),
            ("run", json!([2]), "options"),
            ("run", json!({"workers": 99}), "workers"),
            ("run", json!({"workers": "2"}), "workers"),
            ("run", json!({"workers": 2.5}), "workers"),
            ("study", json!({"workers": 0}), "workers"),
            ("sensitivity", json!({"samples": 10}), "samples"),
            ("sweep", json!({}), "speeds"),
            ("sweep", json!({"speeds": "10:20:3"}), "speeds"),
            ("sweep", json!({"speeds": {"lo": 10, "hi": 20}}), "speeds.n"),
            ("sweep", json!({"speeds": {"lo": 10, "hi": 20, "n": "3"}}), "speeds.n"),
            ("sweep", json!({"speeds": {"lo": 10, "hi": 20, "n": 3, "m": 1}}), "speeds.m"),
            ("simulate", json!({"duration": " 0x10 "}), "duration"),
            ("simulate", json!({"duration": "30"}), "duration"),
            ("simulate", json!({"duration": [30]}), "duration"),
            ("simulate", json!({"vehicle": [3]}), "vehicle"),
            ("simulate", json!({"vehicle": "3"}), "vehicle"),
            ("simulate", json!({"vehicle": -1}), "vehicle"),
            ("simulate", json!({"dt": "0.002"}), "dt"),
            ("simulate", json!({"workers": 2}), "workers"),
        ] {
            let e = refused(call, v.clone());
            assert_eq!(e.field(), field, "{call} {v}: {e}");
            assert_eq!(e.kind(), "invalid", "{call} {v}: {e}");
        }
        let e = refused("run", json!({"worker": 99}));
        assert!(e.to_string().contains("is not an option of run (its options: workers)"), "{e}");
    }

    #[test]
    fn the_options_given_come_back_typed() {
        assert_eq!(read("run", &json!({})).unwrap(), CallOptions::default());
        assert_eq!(read("run", &json!({"workers": 2})).unwrap().workers, Some(2));
        let s = read("sweep", &json!({"speeds": {"lo": 10, "hi": 20.5, "n": 3}, "workers": 1})).unwrap();
        assert_eq!(s.speeds, Some(Speeds { lo: 10.0, hi: 20.5, n: 3.0 }));
        let r = read("simulate", &json!({"duration": 30, "dt": 0.002, "vehicle": 3})).unwrap();
        assert_eq!((r.duration, r.dt, r.vehicle), (Some(30.0), Some(0.002), Some(Vehicle::Sample(3))));
        assert_eq!(read("simulate", &json!({"vehicle": "mean"})).unwrap().vehicle, Some(Vehicle::Mean("mean".into())));
    }
}
