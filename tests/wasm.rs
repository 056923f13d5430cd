//! wasm32 tests, run headless in Node by `wasm-pack test --node`: the wasm
//! build gives bit-identical numbers to the native build (the fixture is
//! checked natively by tests/determinism.rs), and the bindings report bad
//! input as errors naming the field.
#![cfg(target_arch = "wasm32")]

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

/// Bit-for-bit comparison that names the first differing field.
fn assert_same(got: &serde_json::Value, want: &serde_json::Value, path: &str) {
    match (got, want) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "keys of {path}");
            for (k, v) in a {
                assert_same(v, &b[k], &format!("{path}.{k}"));
            }
        }
        (serde_json::Value::Number(a), serde_json::Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!(x.to_bits() == y.to_bits(), "{path}: {x:e} != {y:e}");
        }
        _ => assert_eq!(got, want, "{path}"),
    }
}
