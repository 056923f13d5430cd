//! Reproducibility: the same config and seed give bit-identical results for
//! any thread count, and the same as the fixture that the wasm test (tests/wasm.rs)
//! also checks, so native and wasm builds agree bit for bit.
//!
//! The fixture is not a correctness reference (that is tests/accuracy.rs and
//! tests/table2.rs); it pins cross-platform identity. Regenerate it, when a
//! change to the numerics is intended, with:
//! `cargo run --release -- run --config tests/fixtures/small_config.json > tests/fixtures/small_run.json`
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::assert_same;
use halfcar::config::Config;
use halfcar::output::RunOutput;

fn spec() -> halfcar::montecarlo::RunSpec {
    Config::from_json(include_str!("fixtures/small_config.json")).unwrap().to_spec().unwrap()
}

#[test]
fn thread_count_does_not_change_any_bit() {
    let s = spec();
    let reference = s.run(1).unwrap().summary(s.seed);
    for t in [2, 3, 8] {
        assert_eq!(s.run(t).unwrap().summary(s.seed), reference, "threads = {t}");
    }
}

#[test]
fn native_matches_the_cross_platform_fixture() {
    let s = spec();
    let out = RunOutput::new(&s, s.run(2).unwrap().summary(s.seed));
    let got: serde_json::Value = serde_json::to_value(&out).unwrap();
    let mut want: serde_json::Value = serde_json::from_str(include_str!("fixtures/small_run.json")).unwrap();
    want["version"] = got["version"].clone();
    assert_same(&got, &want, "");
}

/// The ride outputs with the rear wheel on the front's track, an ISO class and
/// a seat ahead of the CG, as tests/wasm.rs checks the wasm build against:
/// `cargo run --release -- run --config tests/fixtures/ride_config.json > tests/fixtures/ride_run.json`.
#[test]
fn native_matches_the_ride_fixture() {
    let s = Config::from_json(include_str!("fixtures/ride_config.json")).unwrap().to_spec().unwrap();
    let out = RunOutput::new(&s, s.run(2).unwrap().summary(s.seed));
    let got: serde_json::Value = serde_json::to_value(&out).unwrap();
    let mut want: serde_json::Value = serde_json::from_str(include_str!("fixtures/ride_run.json")).unwrap();
    want["version"] = got["version"].clone();
    assert_same(&got, &want, "");
}

#[test]
fn repeated_runs_are_identical() {
    let s = spec();
    assert_eq!(s.run(2).unwrap().summary(s.seed), s.run(2).unwrap().summary(s.seed));
}
