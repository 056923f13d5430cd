//! wasm32 tests, run headless in Node by `wasm-pack test --node`: the wasm
//! build gives bit-identical numbers to the native build (the fixture is
//! checked natively by tests/determinism.rs), and the bindings report bad
//! input as errors that keep their structure (kind, field, value, rule).
#![cfg(target_arch = "wasm32")]

mod common;

use common::assert_same;
use halfcar::config::Config;
use halfcar::montecarlo::Accumulator;
use halfcar::output::RunOutput;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

#[wasm_bindgen_test]
fn wasm_matches_the_native_fixture_bit_for_bit() {
    let s = Config::from_json(include_str!("fixtures/small_config.json")).unwrap().to_spec().unwrap();
    let mut acc = Accumulator::new(&s);
    // Out of order on purpose: merging is in batch order regardless.
    for b in (0..s.n_batches()).rev() {
        acc.add(s.run_batch(b).unwrap()).unwrap();
    }
    let got = serde_json::to_value(RunOutput::new(&s, acc.summary(s.seed))).unwrap();
    let mut want: serde_json::Value = serde_json::from_str(include_str!("fixtures/small_run.json")).unwrap();
    want["version"] = got["version"].clone();
    assert_same(&got, &want, "");
}

#[wasm_bindgen_test]
fn bindings_reject_bad_config_with_the_field_named() {
    let cfg = js_sys::JSON::parse(r#"{"parameters":{"ms":{"cov":2}}}"#).unwrap();
    let err = halfcar::wasm::Runner::new(cfg).err().expect("must fail");
    let msg: js_sys::Error = err.into();
    let text: String = msg.message().into();
    assert!(text.contains("parameters.ms.cov"), "{text}");
    let arr = js_sys::JSON::parse(r#"{"parameters":[]}"#).unwrap();
    assert!(halfcar::wasm::Runner::new(arr).is_err());
    let nan = js_sys::Object::new();
    let road = js_sys::Object::new();
    js_sys::Reflect::set(&road, &"speed".into(), &f64::NAN.into()).unwrap();
    js_sys::Reflect::set(&nan, &"road".into(), &road).unwrap();
    let err = halfcar::wasm::Runner::new(nan.into()).err().expect("NaN must fail");
    let text: String = js_sys::Error::from(err).message().into();
    assert!(text.contains("road.speed"), "{text}");
}

#[wasm_bindgen_test]
fn accumulator_compute_batch_equals_the_native_fixture() {
    // The binding a worker uses to reduce a whole run itself (the paper study's
    // rows): the same numbers as Runner batches merged on the main thread.
    let cfg = js_sys::JSON::parse(include_str!("fixtures/small_config.json")).unwrap();
    let mut acc = halfcar::wasm::Accumulator::new(cfg).unwrap();
    let n = acc.n_batches();
    assert!(n > 1, "the fixture has several batches");
    for b in 0..n {
        acc.compute_batch(b).unwrap();
    }
    assert!(acc.is_complete());
    assert!(acc.compute_batch(n).is_err(), "an index past the run is rejected");
    assert!(acc.compute_batch(0).is_err(), "a batch cannot be added twice");
    let summary = acc.summary().unwrap();
    let text: String = js_sys::JSON::stringify(&summary).unwrap().into();
    let got: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut want: serde_json::Value = serde_json::from_str(include_str!("fixtures/small_run.json")).unwrap();
    want["version"] = got["version"].clone();
    assert_same(&got, &want, "");
}

fn prop(v: &wasm_bindgen::JsValue, key: &str) -> wasm_bindgen::JsValue {
    js_sys::Reflect::get(v, &key.into()).unwrap()
}

#[wasm_bindgen_test]
fn a_thrown_error_keeps_its_parts() {
    let cfg = js_sys::JSON::parse(r#"{"parameters":{"ms":{"cov":1.5}}}"#).unwrap();
    let err = halfcar::wasm::Runner::new(cfg).err().expect("must fail");
    assert!(err.is_instance_of::<js_sys::Error>());
    assert_eq!(prop(&err, "kind").as_string().as_deref(), Some("invalid"));
    assert_eq!(prop(&err, "field").as_string().as_deref(), Some("parameters.ms.cov"));
    assert_eq!(prop(&err, "value").as_string().as_deref(), Some("1.5"));
    assert_eq!(prop(&err, "rule").as_string().as_deref(), Some("must be in [0, 1)"));
    assert!(prop(&err, "context").is_null());
    let msg: String = js_sys::Error::from(err).message().into();
    assert_eq!(msg, "parameters.ms.cov = 1.5: must be in [0, 1)");
    let shape = js_sys::JSON::parse(r#"{"road": [1, 2]}"#).unwrap();
    let err = halfcar::wasm::Runner::new(shape).err().expect("must fail");
    assert_eq!(prop(&err, "kind").as_string().as_deref(), Some("parse"));
    assert_eq!(prop(&err, "field").as_string().as_deref(), Some("road"));
}

#[wasm_bindgen_test]
fn validate_config_returns_every_field_error_at_once() {
    let cfg = js_sys::JSON::parse(
        r#"{"parameters":{"ms":{"mean":-1,"cov":2},"l2":{"cov":-0.1}},"road":{"speed":0},"band_rad_s":[5,1],"samples":0}"#,
    )
    .unwrap();
    let out = halfcar::wasm::validate_config(cfg).unwrap();
    assert!(prop(&out, "config").is_null());
    let errors = js_sys::Array::from(&prop(&out, "errors"));
    let fields: Vec<String> = errors.iter().map(|e| prop(&e, "field").as_string().unwrap()).collect();
    assert_eq!(
        fields,
        ["parameters.ms.mean", "parameters.ms.cov", "parameters.l2.cov", "road.speed", "band_rad_s", "samples"]
    );
    for e in errors.iter() {
        assert_eq!(prop(&e, "kind").as_string().as_deref(), Some("invalid"));
    }
    let good = halfcar::wasm::validate_config(js_sys::Object::new().into()).unwrap();
    assert_eq!(js_sys::Array::from(&prop(&good, "errors")).length(), 0);
    assert_eq!(prop(&prop(&good, "config"), "samples").as_f64(), Some(10_000.0));
}
