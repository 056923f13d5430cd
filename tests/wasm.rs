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

/// The delayed rear input, an ISO class, the seat and the weighted outputs:
/// the same bits as natively (tests/determinism.rs checks the fixture there).
#[wasm_bindgen_test]
fn wasm_matches_the_native_ride_fixture_bit_for_bit() {
    let s = Config::from_json(include_str!("fixtures/ride_config.json")).unwrap().to_spec().unwrap();
    let mut acc = Accumulator::new(&s);
    for b in 0..s.n_batches() {
        acc.add(s.run_batch(b).unwrap()).unwrap();
    }
    let got = serde_json::to_value(RunOutput::new(&s, acc.summary(s.seed))).unwrap();
    let mut want: serde_json::Value = serde_json::from_str(include_str!("fixtures/ride_run.json")).unwrap();
    want["version"] = got["version"].clone();
    assert_same(&got, &want, "");
}

/// The time-domain ride: the same bits as natively (tests/simulate.rs checks
/// the fixture there), through the page's binding too.
#[wasm_bindgen_test]
fn wasm_matches_the_native_simulate_fixture_bit_for_bit() {
    use halfcar::montecarlo::of_run;
    use halfcar::simulate::{SimulationOutput, VehicleChoice};
    let s = Config::from_json(include_str!("fixtures/ride_config.json")).unwrap().to_spec().unwrap();
    let choice = VehicleChoice::Sample(3);
    let sim_spec = of_run(&s, choice, 8.0, 1e-3).unwrap();
    let got = serde_json::to_value(SimulationOutput::new(&sim_spec, choice, &sim_spec.run().unwrap())).unwrap();
    let want: serde_json::Value = serde_json::from_str(include_str!("fixtures/simulate_run.json")).unwrap();
    assert_same(&got, &want, "");
    let config = js_sys::JSON::parse(include_str!("fixtures/ride_config.json")).unwrap();
    let js = halfcar::wasm::simulate_ride(config, 8.0.into(), 1e-3.into(), "3", 50).unwrap();
    let doc = js_sys::Reflect::get(&js, &"doc".into()).unwrap();
    let doc: serde_json::Value = serde_wasm_bindgen::from_value(doc).unwrap();
    assert_same(&doc, &want, "");
    let bad = halfcar::wasm::simulate_ride(js_sys::JSON::parse("{}").unwrap(), 8.0.into(), 1e-3.into(), "front", 50);
    assert!(bad.is_err());
}

/// The input models (every family, the copula, the fixed wheelbase) under
/// each sampling scheme: the same bits as natively (tests/inputs.rs checks
/// the fixtures there).
#[wasm_bindgen_test]
fn wasm_matches_the_input_model_fixtures_bit_for_bit() {
    for (config, run) in [
        (include_str!("fixtures/inputs_random_config.json"), include_str!("fixtures/inputs_random_run.json")),
        (include_str!("fixtures/inputs_lhs_config.json"), include_str!("fixtures/inputs_lhs_run.json")),
        (include_str!("fixtures/inputs_sobol_config.json"), include_str!("fixtures/inputs_sobol_run.json")),
    ] {
        let s = Config::from_json(config).unwrap().to_spec().unwrap();
        let mut acc = Accumulator::new(&s);
        for b in (0..s.n_batches()).rev() {
            acc.add(s.run_batch(b).unwrap()).unwrap();
        }
        let got = serde_json::to_value(RunOutput::new(&s, acc.summary(s.seed))).unwrap();
        let mut want: serde_json::Value = serde_json::from_str(run).unwrap();
        want["version"] = got["version"].clone();
        assert_same(&got, &want, s.sampling.key());
    }
}

/// The density sketch binding: the core's sketch; a bad entry throws naming its field.
#[wasm_bindgen_test]
fn marginal_density_is_the_cores_sketch() {
    let cfg = r#"{"parameters":{"ks1":{"cov":0.2,"distribution":"triangular"},"ms":{"mean":-1}}}"#;
    let got = halfcar::wasm::marginal_density(js_sys::JSON::parse(cfg).unwrap(), "ks1", 30).unwrap();
    let want = Config::from_json(cfg).unwrap().marginal_sketch(halfcar::params::Param::Ks1, 30).unwrap();
    let got: serde_json::Value = serde_wasm_bindgen::from_value(got).unwrap();
    assert_same(&got, &serde_json::to_value(&want).unwrap(), "sketch");
    let e = halfcar::wasm::marginal_density(js_sys::JSON::parse(cfg).unwrap(), "ms", 30).unwrap_err();
    let field = js_sys::Reflect::get(&e, &"field".into()).unwrap().as_string().unwrap();
    assert_eq!(field, "parameters.ms.mean");
}

/// The page's sweep: runs at the speeds of `sweepSpeeds`, assembled by
/// `sweepDocument`, equal the library's sweep; bad speeds throw naming `speeds`.
#[wasm_bindgen_test]
fn the_sweep_bindings_give_the_library_sweep() {
    let base =
        r#"{"parameters":{"ms":{"cov":0.1}},"road":{"class":"B","rear_input":"delayed"},"samples":150,"seed":4}"#;
    let speeds = halfcar::wasm::sweep_speeds(10.0, 30.0, 3.0).unwrap();
    assert_eq!(speeds, [10.0, 20.0, 30.0]);
    let runs = js_sys::Array::new();
    for v in &speeds {
        let cfg = base.replace(r#""class":"B""#, &format!(r#""class":"B","speed":{v}"#));
        let mut acc = halfcar::wasm::Accumulator::new(js_sys::JSON::parse(&cfg).unwrap()).unwrap();
        for b in 0..acc.n_batches() {
            acc.compute_batch(b).unwrap();
        }
        runs.push(&acc.summary().unwrap());
    }
    let doc = halfcar::wasm::sweep_document(runs.into()).unwrap();
    let got: serde_json::Value = serde_json::from_str(&String::from(js_sys::JSON::stringify(&doc).unwrap())).unwrap();
    let spec = Config::from_json(base).unwrap().to_spec().unwrap();
    let native_runs = halfcar::sweep::Speeds::new(10.0, 30.0, 3)
        .unwrap()
        .values()
        .into_iter()
        .map(|v| {
            let s = halfcar::sweep::at_speed(&spec, v).unwrap();
            let mut acc = Accumulator::new(&s);
            for b in 0..s.n_batches() {
                acc.add(s.run_batch(b).unwrap()).unwrap();
            }
            RunOutput::new(&s, acc.summary(s.seed))
        })
        .collect();
    let want = serde_json::to_value(halfcar::output::SweepOutput::from_runs(native_runs).unwrap()).unwrap();
    assert_same(&got, &want, "");
    for (lo, hi, n) in [(0.0, 30.0, 3.0), (10.0, 5.0, 3.0), (10.0, 30.0, 1.0), (10.0, 30.0, 2.5), (10.0, 30.0, 201.0)] {
        let e = halfcar::wasm::sweep_speeds(lo, hi, n).unwrap_err();
        assert_eq!(prop(&e, "field").as_string().as_deref(), Some("speeds"), "{lo}:{hi}:{n}");
    }
    let html = halfcar::wasm::render_sweep_report(doc, "2026-12-17").unwrap();
    assert_eq!(html.matches("against speed\"").count(), 8);
    let classes = halfcar::wasm::road_classes().unwrap();
    assert_eq!(js_sys::Array::from(&classes).length(), 8);
    let of = halfcar::wasm::road_class_of(1.4e-5).unwrap();
    assert_eq!(prop(&of, "class").as_string().as_deref(), Some("C"));
    assert!(halfcar::wasm::road_class_of(-1.0).is_err());
}

/// `readConfigJson` gives a document refused for its values back whole (the
/// page's links then show every error at its field) and throws on a wrong shape.
#[wasm_bindgen_test]
fn read_config_json_keeps_refused_values_and_throws_on_shape() {
    let text = r#"{"correlation":[{"a":"ms","b":"Is","rho":1.5}],"samples":77}"#;
    assert!(halfcar::wasm::parse_config_json(text).is_err());
    let c = halfcar::wasm::read_config_json(text).unwrap();
    let json: String = js_sys::JSON::stringify(&c).unwrap().into();
    let back: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(back["correlation"][0]["rho"], 1.5);
    assert_eq!(back["samples"], 77);
    assert_eq!(back["parameters"]["ms"]["cov"], 0.0, "the defaults are added");
    assert!(halfcar::wasm::read_config_json(r#"{"method":"fast"}"#).is_err());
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

/// The rule as data of the error `config` throws (`check`), as JSON text.
fn check_of(config: &str) -> String {
    let err = halfcar::wasm::Runner::new(js_sys::JSON::parse(config).unwrap()).err().expect("must fail");
    js_sys::JSON::stringify(&prop(&err, "check")).unwrap().as_string().unwrap()
}

#[wasm_bindgen_test]
fn a_thrown_error_carries_its_rule_as_data() {
    assert_eq!(
        check_of(r#"{"parameters":{"ms":{"cov":1.5}}}"#),
        r#"{"code":"range","lo":0,"hi":1,"lo_open":false,"hi_open":true,"unit":"","supported":false}"#
    );
    assert_eq!(check_of(r#"{"samples":0}"#), r#"{"code":"integer","lo":1,"hi":10000000}"#);
    assert_eq!(check_of(r#"{"band_rad_s":[5,1]}"#), r#"{"code":"ordered"}"#);
    assert_eq!(
        check_of(r#"{"road":{"class":"Z"}}"#),
        r#"{"code":"one_of","allowed":["A","B","C","D","E","F","G","H"]}"#
    );
    assert_eq!(check_of(r#"{"samples":-5}"#), r#"{"code":"integer","lo":0,"hi":null}"#);
    // A rule stated in words only: no data.
    assert_eq!(check_of(r#"{"limits":{"body_rsm":0.04}}"#), "null");
    // validateConfig's list carries it too.
    let out = halfcar::wasm::validate_config(js_sys::JSON::parse(r#"{"road":{"speed":-1}}"#).unwrap()).unwrap();
    let first = js_sys::Array::from(&prop(&out, "errors")).get(0);
    assert_eq!(js_sys::JSON::stringify(&prop(&first, "check")).unwrap().as_string().unwrap(), r#"{"code":"positive"}"#);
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

/// The message the CLI gives for the same document (`halfcar run --config`).
fn cli_message(json: &str) -> String {
    Config::from_json(json).and_then(|c| c.to_spec()).map(|_| String::new()).unwrap_or_else(|e| e.to_string())
}

fn js_message(v: wasm_bindgen::JsValue) -> String {
    match halfcar::wasm::Runner::new(v) {
        Ok(_) => String::new(),
        Err(e) => js_sys::Error::from(e).message().into(),
    }
}

/// A JS object is read as strictly as the CLI reads the JSON document
/// `JSON.stringify` makes of it, with the same message: unknown fields at any
/// level, `null` where an object belongs, a wrong-length band.
#[wasm_bindgen_test]
fn js_objects_are_read_as_strictly_as_the_cli_reads_json() {
    for json in [
        r#"{"method": "modal", "smaples": 5}"#,
        r#"{"samplez": 5}"#,
        r#"{"parameters": {"mz": {"mean": 1}}}"#,
        r#"{"parameters": {"ms": {"sd": 0.1}}}"#,
        r#"{"road": {"spd": 3}}"#,
        r#"{"band_rad_s": [1, 2, 3]}"#,
        r#"{"parameters": {"ms": null}}"#,
        r#"{"road": null}"#,
        r#"{"__proto__": {"samples": 5}}"#,
        r#"{"constructor": 1}"#,
        r#"{"samples": 2.5}"#,
        r#"{"seed": null}"#,
    ] {
        let want = cli_message(json);
        assert!(!want.is_empty(), "the CLI refuses {json}");
        assert_eq!(js_message(js_sys::JSON::parse(json).unwrap()), want, "{json}");
    }
    // What the CLI accepts, a JS object gives the same run.
    let ok = r#"{"parameters": {"ms": {"mean": 1500, "cov": 0.1}}, "samples": 5, "seed": 7}"#;
    assert_eq!(js_message(js_sys::JSON::parse(ok).unwrap()), "");
}

/// Only own properties of plain objects count: nothing inherited is read,
/// and a Map, a Date, a function or NaN is refused rather than dropped.
#[wasm_bindgen_test]
fn inherited_properties_and_other_objects_are_refused() {
    let proto = js_sys::JSON::parse(r#"{"samples": 1234}"#).unwrap();
    let child = js_sys::Object::create(proto.unchecked_ref::<js_sys::Object>());
    let msg = js_message(child.into());
    assert!(msg.contains("expected a plain object"), "{msg}");
    for (v, want) in [
        (js_sys::Map::new().into(), "found a Map"),
        (js_sys::Date::new_0().into(), "found a Date"),
        (js_sys::Array::new().into(), "expected an object, found an array"),
    ] {
        let msg = js_message(v);
        assert!(msg.contains(want), "{msg}");
    }
    let with_fn = js_sys::Object::new();
    js_sys::Reflect::set(&with_fn, &"samples".into(), &js_sys::Function::new_no_args("return 5")).unwrap();
    assert!(js_message(with_fn.into()).contains("samples: expected a JSON value, found a function"));
    let nan = js_sys::JSON::parse(r#"{"road": {}}"#).unwrap();
    js_sys::Reflect::set(&prop(&nan, "road"), &"a_b".into(), &f64::NAN.into()).unwrap();
    assert_eq!(js_message(nan), "road.a_b = NaN: must be a finite number");
    // Undefined properties are left out, as JSON.stringify leaves them out.
    let undef = js_sys::JSON::parse(r#"{"samples": 5}"#).unwrap();
    js_sys::Reflect::set(&undef, &"seed".into(), &wasm_bindgen::JsValue::UNDEFINED).unwrap();
    assert_eq!(js_message(undef), "");
}

/// Size and depth are bounded before anything is converted, and a whole
/// number passed as a BigInt keeps every digit in the message.
#[wasm_bindgen_test]
fn limits_and_bigints() {
    let big = js_sys::Object::new();
    js_sys::Reflect::set(&big, &"k".repeat(2 << 20).into(), &1.into()).unwrap();
    assert_eq!(js_message(big.into()), "invalid input: document larger than 1048576 bytes");
    let deep = js_sys::JSON::parse(&format!("{}1{}", "[".repeat(40), "]".repeat(40))).unwrap();
    let outer = js_sys::Object::new();
    js_sys::Reflect::set(&outer, &"band_rad_s".into(), &deep).unwrap();
    assert!(js_message(outer.into()).contains("nested deeper than 32 levels"));
    let seed = js_sys::Object::new();
    js_sys::Reflect::set(&seed, &"seed".into(), &js_sys::BigInt::from(9007199254740993u64).into()).unwrap();
    assert_eq!(js_message(seed.into()), cli_message(r#"{"seed": 9007199254740993}"#));
    // Beyond u64: refused by the field's own range rule, as the CLI refuses the same document
    // ("samples = 1e20: must be an integer from 1 to …"), not "is out of range".
    let big = js_sys::Object::new();
    let digits = js_sys::BigInt::new(&"100000000000000000000".into()).unwrap();
    js_sys::Reflect::set(&big, &"samples".into(), &digits.into()).unwrap();
    let cli = cli_message(r#"{"samples": 100000000000000000000}"#);
    assert!(cli.starts_with("samples = 1e20: must be an integer from 1 to"), "{cli}");
    assert_eq!(js_message(big.into()), cli);
}

/// `k` of the interval bounds must be a number: no "2" → 2, no null → 0.
#[wasm_bindgen_test]
fn interval_k_is_not_coerced() {
    let cfg = || js_sys::JSON::parse(r#"{"samples": 10}"#).unwrap();
    for (k, shown) in [
        ("2".into(), "k = \"2\" (text): must be a number"),
        (wasm_bindgen::JsValue::NULL, "k = null: must be a number"),
    ] {
        let e = halfcar::wasm::interval_bounds(cfg(), k).expect_err("refused");
        assert_eq!(String::from(js_sys::Error::from(e).message()), shown);
    }
}

/// The workbench's bindings: a run's summary read back and compared
/// (compareRuns), the changed inputs (configChanges), a results document's
/// results restored or refused with the field named (importRun).
#[wasm_bindgen_test]
fn runs_are_compared_and_results_restored_through_the_bindings() {
    let run = |text: &str| {
        let mut acc = halfcar::wasm::Accumulator::new(js_sys::JSON::parse(text).unwrap()).unwrap();
        for b in 0..acc.n_batches() {
            acc.compute_batch(b).unwrap();
        }
        acc.summary().unwrap()
    };
    let a = run(r#"{"parameters":{"cs2":{"cov":0.1}},"samples":1200,"seed":3}"#);
    let b = run(r#"{"parameters":{"cs2":{"mean":1500,"cov":0.1}},"samples":1200,"seed":3}"#);
    let c = halfcar::wasm::compare_runs(a.clone(), b.clone()).unwrap();
    let c: serde_json::Value = serde_wasm_bindgen::from_value(c).unwrap();
    assert_eq!(c["changed"][0]["field"], "parameters.cs2.mean");
    assert_eq!(
        (c["changed"][0]["baseline"].as_f64(), c["changed"][0]["current"].as_f64()),
        (Some(1000.0), Some(1500.0))
    );
    let (x, y): (serde_json::Value, serde_json::Value) =
        (serde_wasm_bindgen::from_value(a.clone()).unwrap(), serde_wasm_bindgen::from_value(b.clone()).unwrap());
    let m = &c["outputs"]["rear_wheel"]["mean"];
    let (xm, ym) =
        (x["outputs"]["rear_wheel"]["mean"].as_f64().unwrap(), y["outputs"]["rear_wheel"]["mean"].as_f64().unwrap());
    assert_eq!(m["difference"].as_f64().unwrap(), ym - xm);
    let se = (x["outputs"]["rear_wheel"]["se_mean"].as_f64().unwrap().powi(2)
        + y["outputs"]["rear_wheel"]["se_mean"].as_f64().unwrap().powi(2))
    .sqrt();
    assert_eq!(m["z"].as_f64().unwrap(), (ym - xm) / se);
    // A results document: restored as it was written; altered numbers are refused naming the field.
    let text: String = js_sys::JSON::stringify(&a).unwrap().into();
    let r: serde_json::Value = serde_wasm_bindgen::from_value(halfcar::wasm::import_run(&text).unwrap()).unwrap();
    assert_eq!((r["source"].as_str(), &r["run"], &r["run_error"]), (Some("results"), &x, &serde_json::Value::Null));
    let bad = text.replacen("\"se_mean\":", "\"se_mean\":1e-9,\"x\":", 1);
    let r: serde_json::Value = serde_wasm_bindgen::from_value(halfcar::wasm::import_run(&bad).unwrap()).unwrap();
    assert!(r["run"].is_null() && r["run_error"]["message"].as_str().unwrap().contains("unknown field `x`"), "{r}");
    let err = halfcar::wasm::compare_runs(a, js_sys::JSON::parse(r#"{"version":"0"}"#).unwrap()).err().unwrap();
    assert_eq!(prop(&err, "field").as_string().as_deref(), Some("current.version"));
    let ch = halfcar::wasm::config_changes(
        js_sys::JSON::parse("{}").unwrap(),
        js_sys::JSON::parse(r#"{"seed":5}"#).unwrap(),
    )
    .unwrap();
    let ch: serde_json::Value = serde_wasm_bindgen::from_value(ch).unwrap();
    assert_eq!(ch.as_array().map(Vec::len), Some(1));
    assert_eq!(
        (ch[0]["field"].as_str(), ch[0]["baseline"].as_f64(), ch[0]["current"].as_f64()),
        (Some("seed"), Some(1.0), Some(5.0))
    );
}

/// A batch handed from a worker to the main thread through the bindings
/// (`Runner.runBatch`'s arrays into `Accumulator.addBatch`, as the page
/// does) merges to the same summary as the library's run; moments that are
/// not groups of seven, or whose count is not a whole number or not the
/// batch's, are refused with a message.
#[wasm_bindgen_test]
fn batches_through_the_bindings_merge_as_the_library_does() {
    let cfg = r#"{"parameters":{"ks1":{"cov":0.1}},"limits":{"body":1e-4},"samples":2300,"seed":5}"#;
    let runner = halfcar::wasm::Runner::new(js_sys::JSON::parse(cfg).unwrap()).unwrap();
    let mut acc = halfcar::wasm::Accumulator::new(js_sys::JSON::parse(cfg).unwrap()).unwrap();
    let add = |acc: &mut halfcar::wasm::Accumulator, b: &halfcar::wasm::Batch, moments: Vec<f64>| {
        acc.add_batch(
            b.index,
            b.count,
            b.values.to_vec(),
            b.redraws.to_vec(),
            b.quadrature_fallbacks,
            b.modal_coupled,
            moments,
            b.exceedances.to_vec(),
            b.stopped_sample,
            b.stopped_reason.clone(),
        )
    };
    for i in 0..runner.n_batches() {
        let b = runner.run_batch(i).unwrap();
        assert_eq!(b.exceedances.length(), 1);
        if i == 0 {
            let mut short = b.moments.to_vec();
            short.pop();
            let e = add(&mut acc, &b, short).unwrap_err();
            assert!(format!("{e:?}").contains("groups of seven"), "{e:?}");
            let mut bad = b.moments.to_vec();
            bad[0] = 0.5;
            assert!(add(&mut acc, &b, bad).is_err());
            bad = b.moments.to_vec();
            bad[7] += 1.0; // the second column's count
            assert!(add(&mut acc, &b, bad).is_err());
        }
        add(&mut acc, &b, b.moments.to_vec()).unwrap();
    }
    let got: serde_json::Value =
        serde_json::from_str(&String::from(js_sys::JSON::stringify(&acc.summary().unwrap()).unwrap())).unwrap();
    let s = Config::from_json(cfg).unwrap().to_spec().unwrap();
    let mut lib = Accumulator::new(&s);
    for b in 0..s.n_batches() {
        lib.add(s.run_batch(b).unwrap()).unwrap();
    }
    let want = serde_json::to_value(RunOutput::new(&s, lib.summary(s.seed))).unwrap();
    assert_same(&got, &want, "");
}

/// Sobol's blockers through the bindings: every reason at once, in the form's
/// words, and the supported config with its changes (issue 29); the glossary.
#[wasm_bindgen_test]
fn sobol_blockers_and_the_supported_config_through_the_bindings() {
    let cfg = r#"{"parameters":{"ms":{"cov":0.1},"Is":{"cov":0.1},"l1":{"cov":0.02}},"correlation":[{"a":"ms","b":"Is","rho":0.3}],
        "geometry":{"wheelbase":"fixed"},"sampling":"lhs","samples":50}"#;
    let json = |v: wasm_bindgen::JsValue| -> serde_json::Value {
        serde_json::from_str(&String::from(js_sys::JSON::stringify(&v).unwrap())).unwrap()
    };
    let b = json(halfcar::wasm::sobol_blockers(js_sys::JSON::parse(cfg).unwrap()).unwrap());
    let fields: Vec<&str> = b.as_array().unwrap().iter().map(|x| x["field"].as_str().unwrap()).collect();
    assert_eq!(fields, ["correlation", "geometry.wheelbase", "sampling"]);
    assert_eq!(b[2]["setting"], "Latin hypercube");
    let s = json(halfcar::wasm::sobol_supported(js_sys::JSON::parse(cfg).unwrap()).unwrap());
    assert!(s["config"]["sampling"].is_null() || s["config"]["sampling"] == "random", "{}", s["config"]);
    assert_eq!(s["changes"].as_array().unwrap().len(), 3);
    let again = halfcar::wasm::sobol_blockers(js_sys::JSON::parse(&s["config"].to_string()).unwrap()).unwrap();
    assert_eq!(json(again), serde_json::json!([]));
    let g = json(halfcar::wasm::glossary().unwrap());
    assert_eq!(g.as_array().unwrap().len(), 5);
}
