//! The command-line contract: JSON shape, thread independence, and exit
//! status 2 with one clear message for every class of bad input.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

fn halfcar(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_halfcar")).args(args).output().expect("run halfcar");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn write_config(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("halfcar-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn run_prints_the_documented_json_shape() {
    let cfg = write_config("ok.json", r#"{"parameters":{"ms":{"cov":0.1}},"samples":300,"seed":5}"#);
    let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["samples"], 300);
    assert_eq!(v["seed"], 5);
    let names = [
        "omega_1",
        "omega_2",
        "omega_3",
        "omega_4",
        "zeta_1",
        "zeta_4",
        "body",
        "pitch",
        "front_wheel",
        "rear_wheel",
        "front_tyre_load",
        "body_accel",
    ];
    for n in names {
        for k in ["mean", "std", "min", "max", "p05", "p50", "p95"] {
            assert!(v["outputs"][n][k].is_number(), "{n}.{k} missing");
        }
    }
    // Thread count never changes a bit of the output.
    let (_, out4, _) = halfcar(&["run", "--config", &cfg, "--threads", "4"]);
    assert_eq!(out, out4);
}

#[test]
fn bad_input_exits_2_with_a_message_naming_the_field() {
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["run".into(), "--config".into(), "/nonexistent/x.json".into()], "cannot read config file"),
        (vec!["run".into(), "--config".into(), write_config("a.json", "{not json")], "invalid input"),
        (vec!["run".into(), "--config".into(), write_config("b.json", r#"{"sample": 10}"#)], "unknown field `sample`"),
        (
            vec!["run".into(), "--config".into(), write_config("c.json", r#"{"parameters":{"ks1":{"mean":-5}}}"#)],
            "parameters.ks1.mean = -5",
        ),
        (
            vec!["run".into(), "--config".into(), write_config("d.json", r#"{"parameters":{"l1":{"cov":1.2}}}"#)],
            "parameters.l1.cov",
        ),
        (vec!["run".into(), "--config".into(), write_config("e.json", r#"{"band_rad_s":[10, 1]}"#)], "band_rad_s"),
        (vec!["run".into(), "--config".into(), write_config("f.json", r#"{"method":"fem"}"#)], "method"),
        (vec!["run".into(), "--config".into(), write_config("g.json", r#"{"samples":0}"#)], "samples"),
        (vec!["run".into(), "--config".into(), write_config("h.json", r#"{"seed":-1}"#)], "seed"),
        (vec!["run".into(), "--config".into(), write_config("i.json", "[]")], "expected an object"),
        (vec!["run".into()], "run needs --config"),
        (
            vec!["run".into(), "--config".into(), write_config("j.json", "{}"), "--threads".into(), "0".into()],
            "--threads",
        ),
        (vec!["paper".into(), "--samples".into(), "ten".into()], "--samples"),
        (vec!["paper".into(), "--band".into(), "5".into()], "--band"),
        (vec!["paper".into(), "--method".into(), "x".into()], "--method"),
        (vec!["frobnicate".into()], "unknown command"),
        (vec![], "missing command"),
    ];
    for (args, expect) in &cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = halfcar(&a);
        assert_eq!(code, 2, "{a:?}: stdout {out} stderr {err}");
        assert!(err.contains(expect), "{a:?}: stderr should mention {expect:?}: {err}");
        assert!(!err.contains("panicked"), "{a:?}: {err}");
        assert!(out.is_empty(), "{a:?} printed to stdout");
    }
}

#[test]
fn paper_json_has_fourteen_rows() {
    let (code, out, err) = halfcar(&["paper", "--samples", "20", "--json", "--threads", "2"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 14);
    assert_eq!(rows[0]["varied"], "none");
    assert_eq!(rows[13]["varied"], "all");
    assert!(rows[1]["outputs"]["omega_1"]["mean"].is_number());
}

#[test]
fn mean_prints_matrices_and_both_methods() {
    let (code, out, err) = halfcar(&["mean"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["paper_matrices"]["mass"][1][0].as_f64().unwrap(), 3443.05 / (1.271 + 1.716));
    assert!(v["mean_square_exact"]["body"].as_f64().unwrap() > 0.0);
}
