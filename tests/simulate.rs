//! `halfcar simulate`: the time-domain ride's JSON and CSV, its agreement with
//! the spectral values the same vehicle gives in `halfcar run`, and its errors.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, write_config};

const RIDE: &str = r#"{"parameters":{"ks1":{"cov":0.1},"l1":{"cov":0.05}},
 "road":{"class":"C","speed":20,"rear_input":"delayed"},"seat":{"x":0.3},"samples":50,"seed":5}"#;

/// The documented shape, one period of the road (N a power of two), and
/// every r.m.s. within 1 % of the spectral value (the hold's loss at the band's top).
#[test]
fn json_has_the_documented_shape_and_matches_the_spectral_values() {
    let cfg = write_config("sim_ride.json", RIDE);
    let (code, out, err) = halfcar(&["simulate", "--config", &cfg, "--duration", "30", "--vehicle", "3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["seed"], 5);
    assert_eq!(v["vehicle"], 3);
    assert_eq!(v["steps"], 32768);
    assert_eq!(v["duration"], 30.0);
    assert_eq!(v["dt"].as_f64().unwrap(), 30.0 / 32768.0);
    for name in ["seat_accel", "pitch_accel", "front_suspension", "rear_suspension", "front_tyre", "rear_tyre"] {
        let o = &v["outputs"][name];
        let (rms, spectral) = (o["rms"].as_f64().unwrap(), o["spectral_rms"].as_f64().unwrap());
        assert!((rms / spectral - 1.0).abs() < 0.01, "{name}: {rms} vs {spectral}");
    }
}

/// The spectral figure is the exact method's band value for that vehicle:
/// a one-sample run of the same vehicle (cov 0) gives it too.
#[test]
fn spectral_rms_is_the_runs_value_for_the_mean_vehicle() {
    let cfg = write_config(
        "sim_mean.json",
        r#"{"road":{"class":"C","speed":20,"rear_input":"delayed"},"seat":{"x":0.3},"method":"exact","samples":1,"seed":5}"#,
    );
    let (code, out, err) = halfcar(&["simulate", "--config", &cfg, "--duration", "8", "--json"]);
    assert_eq!(code, 0, "{err}");
    let sim: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let run: serde_json::Value = serde_json::from_str(&out).unwrap();
    for name in ["seat_accel", "pitch_accel", "front_suspension", "rear_tyre"] {
        let ms = run["outputs"][name]["mean"].as_f64().unwrap();
        let spectral = sim["outputs"][name]["spectral_rms"].as_f64().unwrap();
        assert!((spectral - ms.sqrt()).abs() <= 1e-12 * spectral, "{name}: {spectral} vs √{ms}");
    }
}

#[test]
fn csv_has_a_row_per_step() {
    let cfg = write_config("sim_csv.json", RIDE);
    let (code, out, err) = halfcar(&["simulate", "--config", &cfg, "--duration", "8", "--dt", "0.002", "--csv"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("t_s,road_front_m,road_rear_m,body_m,pitch_rad"), "{}", lines[0]);
    assert_eq!(lines.len(), 1 + 4096);
    assert_eq!(lines[1].split(',').count(), 13);
}

#[test]
fn bad_requests_name_the_field() {
    let cfg = write_config("sim_bad.json", RIDE);
    for (args, needle) in [
        (vec!["--vehicle", "50"], "vehicle = 50"),
        (vec!["--vehicle", "front"], "vehicle = front"),
        (vec!["--dt", "0.01"], "dt = 0.01"),
        (vec!["--duration", "2"], "duration = 2"),
        (vec!["--duration", "x"], "--duration = x"),
    ] {
        let mut a = vec!["simulate", "--config", &cfg];
        a.extend(args);
        let (code, _, err) = halfcar(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    let (code, _, err) = halfcar(&["simulate", "--config", &cfg, "--json", "--csv"]);
    assert_eq!(code, 2, "{err}");
}

/// A step too small for the duration is the step's error, and a band no
/// ride can follow is the band's (naming the edge to change and the bound),
/// numbers in short form; a band above 250 Hz gets a step of its own when no
/// --dt is given (1 ms cannot resolve it), while the 0.5–80 Hz band keeps
/// 1 ms. Every bound stated below is worked by hand from its rule.
#[test]
fn impossible_steps_and_bands_name_what_to_change() {
    let def = write_config("sim_default.json", "{}");
    // 60 s / 2^22 steps = 1.4305e-5 s: a step of 1e-12 s is the one to change.
    let (code, _, err) = halfcar(&["simulate", "--config", &def, "--dt", "1e-12"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("dt = 1e-12: too small for a ride of 60 s"), "{err}");
    assert!(err.contains("at least 1.431e-5 s"), "{err}");
    assert!(!err.contains("0.000000000001") && !err.contains("duration ="), "{err}");
    // Lower edge 0.005 rad/s: four periods are 4·2π/0.005 = 5026.5 s > 3600 s; the lowest edge that
    // fits is 4·2π/3600 = 0.0069813 rad/s (4/3600 = 0.0011111 Hz).
    let low = write_config("sim_low_band.json", r#"{"band_rad_s": [0.005, 502.6548245743669]}"#);
    let (code, _, err) = halfcar(&["simulate", "--config", &low]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("band_rad_s = [0.005, "), "{err}");
    assert!(
        err.contains("at least 5027 s")
            && err.contains("raise the lower edge to at least 0.006982 rad/s (0.001112 Hz)"),
        "{err}"
    );
    assert!(!err.contains("5026.548"), "{err}");
    // Upper edge 6000 rad/s = 954.93 Hz: 1 ms is above 1/(4·954.93 Hz) = 2.618e-4 s, so the default step is
    // 2.618e-4 s and 60 s take 2^18 steps of 60/262144 s.
    let wide = write_config("sim_high_band.json", r#"{"band_rad_s": [3.14159, 6000]}"#);
    let (code, out, err) = halfcar(&["simulate", "--config", &wide, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!((v["steps"].as_u64(), v["dt"].as_f64()), (Some(262_144), Some(60.0 / 262_144.0)), "{out}");
    // Too long for that band's step: 2^22 · 2.618e-4 s = 1098.1 s at most.
    let (code, _, err) = halfcar(&["simulate", "--config", &wide, "--duration", "3000"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("duration = 3000: must be in [8.001, 1098] s"), "{err}");
}

/// The cross-platform fixture tests/wasm.rs checks the wasm build against:
/// `cargo run --release -- simulate --config tests/fixtures/ride_config.json --duration 8 --vehicle 3 --json > tests/fixtures/simulate_run.json`.
/// Not a correctness reference (the tests above are): it pins native = wasm.
#[test]
fn native_matches_the_simulate_fixture() {
    let (code, out, err) = halfcar(&[
        "simulate",
        "--config",
        "tests/fixtures/ride_config.json",
        "--duration",
        "8",
        "--vehicle",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let got: serde_json::Value = serde_json::from_str(&out).unwrap();
    let want: serde_json::Value = serde_json::from_str(include_str!("fixtures/simulate_run.json")).unwrap();
    common::assert_same(&got, &want, "");
}

/// `--vehicle I` is the run's sample I whatever the scheme, the correlation
/// and the wheelbase: the vehicle `of_run` picks gives, bit for bit, the
/// outputs `run_batch` computed as sample I (which draws through the run's
/// sampler, independently of `of_run`). Before the fix, LHS and Sobol' took
/// sample I from the random stream: another car.
#[test]
fn the_simulated_vehicle_is_the_runs_sample_under_every_scheme() {
    use halfcar::config::Config;
    use halfcar::montecarlo::evaluate;
    use halfcar::montecarlo::of_run;
    use halfcar::simulate::VehicleChoice;
    for sampling in ["random", "lhs", "sobol"] {
        let json = format!(
            r#"{{"parameters":{{"ms":{{"cov":0.2}},"ks1":{{"cov":0.2,"distribution":"lognormal"}},"ks2":{{"cov":0.2}},
                 "l1":{{"cov":0.05}}}},"correlation":[{{"a":"ks1","b":"ks2","rho":0.6}}],
                 "geometry":{{"wheelbase":"fixed"}},"sampling":"{sampling}","samples":8,"method":"exact","seed":5}}"#
        );
        let spec = Config::from_json(&json).unwrap().to_spec().unwrap();
        let batch = spec.run_batch(0).unwrap();
        let n_out = spec.n_outputs();
        let mut row = vec![0.0; n_out];
        for i in 0..8u64 {
            let sim = of_run(&spec, VehicleChoice::Sample(i), 8.0, 0.002).unwrap();
            evaluate(&sim.vehicle, &spec, &mut row).unwrap();
            for (c, &x) in row.iter().enumerate() {
                let want = batch.values[c * batch.count + i as usize];
                assert_eq!(x.to_bits(), want.to_bits(), "{sampling}, sample {i}, output {c}: {x} vs {want}");
            }
        }
    }
}

/// The issue's case through the CLI: under Sobol' at N = 1 the run's mean
/// is sample 0's exact mean square, so `simulate --vehicle 0` must give its
/// root as the spectral r.m.s. (0.0438974 m for the body, not the random
/// stream's 0.0487897 m).
#[test]
fn simulate_vehicle_0_under_sobol_is_the_runs_sample() {
    let cfg = write_config(
        "sim_sobol.json",
        r#"{"parameters":{"ms":{"cov":0.2},"ks1":{"cov":0.2},"ks2":{"cov":0.2}},"sampling":"sobol","samples":1,
            "method":"exact","seed":5}"#,
    );
    let (code, out, err) = halfcar(&["simulate", "--config", &cfg, "--duration", "8", "--vehicle", "0", "--json"]);
    assert_eq!(code, 0, "{err}");
    let sim: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let run: serde_json::Value = serde_json::from_str(&out).unwrap();
    for name in ["body", "pitch", "seat_accel", "front_suspension", "rear_tyre"] {
        let ms = run["outputs"][name]["mean"].as_f64().unwrap();
        let spectral = sim["outputs"][name]["spectral_rms"].as_f64().unwrap();
        assert!((spectral - ms.sqrt()).abs() <= 1e-12 * spectral, "{name}: {spectral} vs √{ms}");
    }
    let body = sim["outputs"]["body"]["spectral_rms"].as_f64().unwrap();
    assert!((body - 0.0438974).abs() < 1e-7, "{body}");
}
