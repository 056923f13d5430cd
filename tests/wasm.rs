//! wasm32 tests, run headless in Node by `wasm-pack test --node`: the wasm
//! build gives bit-identical numbers to the native build (the fixture is
//! checked natively by tests/determinism.rs), and the bindings report bad
//! input as errors naming the field.
#![cfg(target_arch = "wasm32")]

mod common;

use common::assert_same;
use halfcar::config::Config;
use halfcar::montecarlo::{Accumulator, RunOutput};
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
    let msg: js_sys::Error = wasm_bindgen::JsValue::from(err).into();
    let text: String = msg.message().into();
    assert!(text.contains("parameters.ms.cov"), "{text}");
    let arr = js_sys::JSON::parse(r#"{"parameters":[]}"#).unwrap();
    assert!(halfcar::wasm::Runner::new(arr).is_err());
    let nan = js_sys::Object::new();
    let road = js_sys::Object::new();
    js_sys::Reflect::set(&road, &"speed".into(), &f64::NAN.into()).unwrap();
    js_sys::Reflect::set(&nan, &"road".into(), &road).unwrap();
    let err = halfcar::wasm::Runner::new(nan.into()).err().expect("NaN must fail");
    let text: String = js_sys::Error::from(wasm_bindgen::JsValue::from(err)).message().into();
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
