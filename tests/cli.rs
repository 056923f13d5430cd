//! The command-line contract: JSON shape, thread independence, and exit
//! status 2 with one clear message for every class of bad input.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, temp_dir, write_config};
use std::process::Command;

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

/// halfcar with its stdout set up by `setup`, the child's exit code and stderr.
fn halfcar_with(args: &[&str], stdout: std::process::Stdio) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_halfcar"))
        .args(args)
        .stdout(stdout)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("run halfcar");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into())
}

/// A config file larger than the limit is refused after reading at most the
/// limit + 1 bytes: `/dev/zero` (endless) ends at once with the limit named.
#[test]
fn config_files_are_read_only_up_to_the_limit() {
    let t0 = std::time::Instant::now();
    let (code, _, err) = halfcar(&["run", "--config", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("larger than 1048576 bytes"), "{err}");
    assert!(t0.elapsed().as_secs_f64() < 10.0, "read /dev/zero for {:?}", t0.elapsed());
    let big = write_config("big.json", &format!("{{\"samples\": 5{}}}", " ".repeat(3 << 20)));
    let (code, _, err) = halfcar(&["run", "--config", &big]);
    assert_eq!(code, 2);
    assert!(err.contains("larger than 1048576 bytes"), "{err}");
}

/// Text echoed from the input is cut to a short prefix with its length.
#[test]
fn messages_stay_short_whatever_the_input() {
    let key = "k".repeat(900_000);
    let cfg = write_config("longkey.json", &format!("{{\"{key}\": 1}}"));
    let (code, _, err) = halfcar(&["run", "--config", &cfg]);
    assert_eq!(code, 2);
    assert!(
        err.len() < 2048 && err.contains("(900000 characters)"),
        "{} bytes: {}",
        err.len(),
        &err[..err.len().min(300)]
    );
    let method = write_config("longmethod.json", &format!("{{\"method\": \"{}\"}}", "m".repeat(100_000)));
    let (code, _, err) = halfcar(&["run", "--config", &method]);
    assert_eq!(code, 2);
    assert!(err.len() < 2048, "{} bytes", err.len());
    let (code, _, err) = halfcar(&["run", "--config", &write_config("tiny.json", "{}"), &"x".repeat(50_000)]);
    assert_eq!(code, 2);
    // A usage error prints the usage (about 4.4 kB) after the clipped message.
    let message = err.lines().next().unwrap_or("");
    assert!(message.len() < 200 && err.len() < 8192, "{} bytes: {message}", err.len());
}

/// Numbers in messages print in short scientific form.
#[test]
fn numbers_in_messages_are_short() {
    let cfg = write_config("tinyab.json", r#"{"road": {"a_b": 1e-320}}"#);
    let (code, _, err) = halfcar(&["run", "--config", &cfg]);
    assert_eq!(code, 2);
    assert!(err.contains("road.a_b = 1e-320: must lie within"), "{err}");
    let (code, _, err) =
        halfcar(&["interval", "--config", &write_config("k.json", r#"{"samples": 10}"#), "--k", "1e308"]);
    assert_eq!(code, 2);
    assert!(err.contains("k = 1e308: must be a number from 0 to 10"), "{err}");
}

/// `halfcar … | head`: a closed pipe ends quietly with 141 (as a Unix tool
/// stopped by SIGPIPE); a full disk or a closed stdout is an error with a message.
#[test]
fn output_failures_are_reported_and_never_panic() {
    use std::io::Read;
    // The study's JSON (~200 kB) does not fit a pipe's buffer: the reader closes early.
    let mut child = Command::new(env!("CARGO_BIN_EXE_halfcar"))
        .args(["paper", "--samples", "200", "--json", "--threads", "1"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 100];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap(); // then dropped: the pipe closes
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(141), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "quiet: {}", String::from_utf8_lossy(&out.stderr));

    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let (code, err) = halfcar_with(&["paper", "--samples", "50", "--json"], full.into());
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cannot write the output") && !err.contains("panicked"), "{err}");

    // A closed stdout (`>&-`): refused before any work, never a silent exit 0.
    let out = Command::new("sh")
        .args(["-c", "exec \"$0\" paper --samples 50 --json >&-", env!("CARGO_BIN_EXE_halfcar")])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("the standard output is closed"), "{err}");

    // A report that cannot be written is an output failure too (1), not bad input (2).
    let cfg = write_config("unwritable_report.json", r#"{"samples": 20}"#);
    for out in ["/dev/full", "/nonexistent-dir/r.html"] {
        let (code, _, err) = halfcar(&["report", "--config", &cfg, "--out", out]);
        assert_eq!(code, 1, "{out}: {err}");
        assert!(err.contains("cannot write") && !err.contains("panicked"), "{err}");
    }
}

/// `/dev/null` opened read-write as the standard output (`1<>/dev/null`,
/// Python's `subprocess.DEVNULL`) is a place to write, not a closed output:
/// exit 0 and the report written. Only a descriptor really closed at start
/// (`>&-`, which Rust's runtime reopens read-write on `/dev/null`) is refused.
#[test]
fn stdout_on_dev_null_read_write_is_written_and_only_a_closed_one_refused() {
    let dir = temp_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = write_config("devnull_rw.json", r#"{"samples": 20}"#);
    let html = dir.join("devnull_rw.html");
    let _ = std::fs::remove_file(&html);
    let null = std::fs::OpenOptions::new().read(true).write(true).open("/dev/null").unwrap();
    let (code, err) = halfcar_with(&["report", "--config", &cfg, "--out", html.to_str().unwrap()], null.into());
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&html).unwrap().contains("</html>"), "the report is written");
    // The same through a shell's `1<>`, and a printed document.
    let out = Command::new("sh")
        .args(["-c", "exec \"$0\" mean 1<>/dev/null", env!("CARGO_BIN_EXE_halfcar")])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // Closed: still refused before any work, and no report written.
    let _ = std::fs::remove_file(&html);
    let out = Command::new("sh")
        .args(["-c", "exec \"$0\" report --config \"$1\" --out \"$2\" >&-", env!("CARGO_BIN_EXE_halfcar"), &cfg])
        .arg(&html)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("the standard output is closed"), "{err}");
    assert!(!html.exists(), "nothing written with a closed standard output");
}

/// A report whose `--out` cannot be written fails before the work: with
/// N = 10⁷ on one thread and `--study` (many minutes of computing), and for a
/// 200-speed sweep report, the error comes at once. A child still working
/// after 5 s is killed and fails the test (it would fail only after the work).
/// A bad `--interval` K is refused before the work too, without creating the
/// file. An existing longer file is replaced whole by the report.
#[test]
fn a_report_that_cannot_be_written_fails_before_the_work() {
    let big = write_config("report_big.json", r#"{"parameters":{"ms":{"cov":0.1}},"samples":10000000}"#);
    let missing = "/nonexistent-halfcar-dir/r.html";
    for extra in [vec!["--study", "--interval", "1"], vec!["--speeds", "10:30:200"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_halfcar"))
            .args(["report", "--config", &big, "--out", missing, "--threads", "1"])
            .args(&extra)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = std::time::Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if t0.elapsed().as_secs_f64() > 5.0 {
                let _ = child.kill();
                let _ = child.wait();
                panic!("{extra:?}: still working after 5 s with an --out that cannot be written");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(&format!("cannot write '{missing}'")), "{err}");
    }
    let dir = temp_dir();
    let out = dir.join("report_bad_k.html");
    let _ = std::fs::remove_file(&out);
    let (code, _, err) = halfcar(&["report", "--config", &big, "--out", out.to_str().unwrap(), "--interval", "1e308"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("k = 1e308"), "{err}");
    assert!(!out.exists(), "no file created for a refused input");
    // A longer file at the path is replaced whole (opened without truncating, emptied when written).
    std::fs::write(&out, "x".repeat(4 << 20)).unwrap();
    let small = write_config("report_small.json", r#"{"samples": 20}"#);
    let (code, said, err) = halfcar(&["report", "--config", &small, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.len() < 4 << 20 && html.trim_end().ends_with("</html>") && !html.contains("xxxx"));
    assert!(said.contains(&format!("({} bytes)", html.len())), "{said}");
}

/// One rule for a whole number, in a config and on the command line
/// (config::Whole): `1e3` is 1000 in both, and a value refused is echoed as
/// given, never saturated to 2^63 − 1 or 2^64 − 1.
#[test]
fn whole_numbers_by_one_rule_in_configs_and_arguments() {
    let refused = |args: &[&str], want: &str| {
        let (code, _, err) = halfcar(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("9223372036854775807") && !err.contains("18446744073709551615"), "{err}");
    };
    let cfg = |name: &str, text: &str| write_config(name, text);
    let range = "must be an integer from 1 to 10000000";
    refused(&["run", "--config", &cfg("w1.json", r#"{"samples": 1e20}"#)], &format!("samples = 1e20: {range}"));
    refused(&["run", "--config", &cfg("w2.json", r#"{"seed": 1e20}"#)], "seed = 1e20: must be an integer from 0 to");
    // 2^64 in a document: its digits are not kept by the parser, its value is (2^64 = 1.8446744073709552e19).
    refused(
        &["run", "--config", &cfg("w3.json", r#"{"samples": 18446744073709551616}"#)],
        &format!("samples = 1.8446744073709552e19: {range}"),
    );
    refused(&["paper", "--samples", "1e20"], &format!("samples = 1e20: {range}"));
    refused(&["paper", "--samples", "18446744073709551616"], &format!("samples = 18446744073709551616: {range}"));
    refused(&["paper", "--seed", "1e20"], "seed = 1e20: must be an integer from 0 to");
    refused(&["paper", "--samples", "2.5"], "--samples = 2.5: must be a whole number");
    refused(&["paper", "--seed", "-1"], "--seed = -1: must be a whole number ≥ 0");
    refused(&["paper", "--samples", "ten"], "--samples = ten: must be a whole number");
    refused(&["paper", "--threads", "1e3"], "--threads = 1000: must be a whole number from 1 to 256");
    refused(&["paper", "--threads", "1e20"], "--threads = 1e20: must be a whole number from 1 to 256");
    // Accepted alike: `paper --samples 1e3` is `--samples 1000`, as `"samples": 1e3` is 1000.
    let (code, plain, err) = halfcar(&["paper", "--samples", "1000", "--seed", "2", "--threads", "1", "--json"]);
    assert_eq!(code, 0, "{err}");
    let (code, floats, err) = halfcar(&["paper", "--samples", "1e3", "--seed", "2.0", "--threads", "1e0", "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(floats, plain);
    let doc = cfg("w4.json", r#"{"samples": 1e3, "seed": 2.0}"#);
    let (code, out, err) = halfcar(&["run", "--config", &doc, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!((v["samples"].as_u64(), v["seed"].as_u64()), (Some(1000), Some(2)));
}

/// Arguments need not be UTF-8: a path is taken as it is, other values are
/// refused with exit 2.
#[test]
fn non_utf8_arguments_are_accepted_as_paths_and_refused_as_values() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let dir = temp_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(OsStr::from_bytes(b"caf\xe9.json"));
    std::fs::write(&path, r#"{"samples": 20}"#).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_halfcar")).arg("run").arg("--config").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(env!("CARGO_BIN_EXE_halfcar"))
        .args([OsStr::new("paper"), OsStr::new("--seed"), OsStr::from_bytes(b"1\xff")])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--seed") && err.contains("must be UTF-8 text"), "{err}");
}

/// A key given twice is refused (not the last one quietly winning); a byte
/// order mark and UTF-16 are read as the page reads them; other encodings
/// are refused naming the byte.
#[test]
fn duplicate_keys_and_encodings() {
    for (text, field) in [
        (r#"{"samples": 0, "samples": 1000}"#, "samples: duplicate key"),
        (r#"{"parameters": {"ms": {"mean": -5}, "ms": {"mean": 1500}}}"#, "parameters.ms: duplicate key"),
    ] {
        let (code, _, err) = halfcar(&["run", "--config", &write_config("dup.json", text)]);
        assert_eq!(code, 2, "{text}");
        assert!(err.contains(field), "{err}");
    }
    let doc = r#"{"samples": 20, "seed": 3}"#;
    let dir = temp_dir();
    let plain = halfcar(&["run", "--config", &write_config("plain.json", doc)]);
    assert_eq!(plain.0, 0);
    let le: Vec<u8> = [0xFF, 0xFE].into_iter().chain(doc.encode_utf16().flat_map(u16::to_le_bytes)).collect();
    for (name, bytes) in [("bom.json", [&[0xEF, 0xBB, 0xBF][..], doc.as_bytes()].concat()), ("utf16.json", le)] {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let (code, out, err) = halfcar(&["run", "--config", p.to_str().unwrap()]);
        assert_eq!(code, 0, "{name}: {err}");
        assert_eq!(out, plain.1, "{name} gives the same run");
    }
    let p = dir.join("latin1.json");
    std::fs::write(&p, b"{\"method\": \"mod\xe9l\"}").unwrap();
    let (code, _, err) = halfcar(&["run", "--config", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("not UTF-8 text"), "{err}");
}

/// `halfcar report --baseline RESULTS --sobol`: a comparison report with the
/// baseline's results embedded, which a results file of another config, a
/// config or results that do not belong to their config cannot be.
#[test]
fn report_with_a_baseline_and_sobol_indices() {
    let base = write_config("base.json", r#"{"parameters":{"cs2":{"cov":0.1}},"samples":200,"seed":3}"#);
    let (code, results, err) = halfcar(&["run", "--config", &base, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let results_file = write_config("base-results.json", &results);
    let cfg = write_config("stiffer.json", r#"{"parameters":{"cs2":{"mean":1500,"cov":0.1}},"samples":200,"seed":3}"#);
    let out = temp_dir().join("cmp.html");
    let out_s = out.to_string_lossy().into_owned();
    let (code, _, err) =
        halfcar(&["report", "--config", &cfg, "--out", &out_s, "--baseline", &results_file, "--sobol", "--date", "d"]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.contains("Compared with a baseline") && html.contains("<h2>Sobol indices</h2>"));
    let imported = halfcar::report::import_run(&html).unwrap();
    let baseline: serde_json::Value = serde_json::to_value(imported.baseline.unwrap().unwrap()).unwrap();
    assert_eq!(baseline, serde_json::from_str::<serde_json::Value>(&results).unwrap());
    // The report itself as a baseline: its run.
    let (code, _, err) = halfcar(&["report", "--config", &base, "--out", &out_s, "--baseline", &out_s]);
    assert_eq!(code, 0, "{err}");
    // A config is not results; results that do not belong to their config are refused, naming the field.
    let (code, _, err) = halfcar(&["report", "--config", &cfg, "--out", &out_s, "--baseline", &base]);
    assert_eq!(code, 2);
    assert!(err.contains("a config, not results"), "{err}");
    let edited = write_config(
        "edited.json",
        &results.replacen("\"samples\": 200,\n  \"seed\"", "\"samples\": 199,\n  \"seed\"", 1),
    );
    assert_ne!(std::fs::read_to_string(&edited).unwrap(), results, "the edit applies");
    let (code, _, err) = halfcar(&["report", "--config", &cfg, "--out", &out_s, "--baseline", &edited]);
    assert_eq!(code, 2);
    assert!(err.contains("samples = 199: must be the config's N = 200"), "{err}");
}

/// `halfcar report --baseline`: every input that differs is listed in words
/// (sampling, correlation and the wheelbase among them, target and limits
/// readable), and common random numbers are claimed only where the draws
/// are the same (not for Sobol' against random with the same seed).
#[test]
fn a_comparison_report_lists_every_changed_input_in_words() {
    let base = write_config("cmp-base.json", r#"{"parameters":{"l1":{"cov":0.05}},"samples":64,"seed":3}"#);
    let (code, results, err) = halfcar(&["run", "--config", &base, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let results_file = write_config("cmp-base-results.json", &results);
    let report = |name: &str, config: &str| -> String {
        let cfg = write_config(name, config);
        let out = temp_dir().join(format!("{name}.html"));
        let out_s = out.to_string_lossy().into_owned();
        let (code, _, err) = halfcar(&["report", "--config", &cfg, "--out", &out_s, "--baseline", &results_file]);
        assert_eq!(code, 0, "{err}");
        std::fs::read_to_string(&out).unwrap()
    };
    let html = report(
        "cmp-other.json",
        r#"{"parameters":{"l1":{"cov":0.05},"ks1":{"cov":0.1},"ks2":{"cov":0.1}},
            "correlation":[{"a":"ks1","b":"ks2","rho":0.5}],"geometry":{"wheelbase":"fixed"},
            "sampling":"sobol","limits":{"body":0.05},"samples":64,"seed":3}"#,
    );
    for row in [
        "<td>Sampling</td><td class=\"n\">random</td><td class=\"n\">sobol</td>",
        "<td>Correlations</td><td class=\"n\">none</td><td class=\"n\">ks1–ks2 ρ = 0.5</td>",
        "<td>Wheelbase</td><td class=\"n\">free</td><td class=\"n\">fixed</td>",
        "<td>Limit on mean square of body bounce x<sub>s</sub> at the CG</td><td class=\"n\">no limit</td><td class=\"n\">0.05 m²</td>",
        "<td>Front suspension stiffness, CoV</td><td class=\"n\">0</td><td class=\"n\">0.1</td>",
    ] {
        assert!(html.contains(row), "{row} in {}", &html[html.find("Compared with").unwrap()..][..3000]);
    }
    let section = &html[html.find("Compared with a baseline").unwrap()..];
    let section = &section[..section.find("</section>").unwrap()];
    assert!(!section.contains("none (the same inputs)") && !section.contains("[object") && !section.contains("null"));
    assert!(!html.contains("common random numbers"), "Sobol' against random: other numbers");
    let html = report(
        "cmp-target.json",
        r#"{"parameters":{"l1":{"cov":0.05}},"target":{"output":"body","statistic":"mean","relative_se":0.5},"samples":64,"seed":3}"#,
    );
    assert!(html.contains("<td>Target: output</td><td class=\"n\">no target</td><td class=\"n\">body</td>"));
    assert!(html.contains("common random numbers"), "the same seed and scheme, no redraws");
}

/// Tampered results are refused through `--baseline` as from a file: a
/// comfort share of 7.5 ("750 %"), a coupled count above N, a verdict the
/// shares do not give.
#[test]
fn a_tampered_baseline_is_refused_with_the_reason() {
    let base = write_config("tamper-base.json", r#"{"samples":40,"seed":2}"#);
    let (code, results, err) = halfcar(&["run", "--config", &base, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&results).unwrap();
    let out = temp_dir().join("tamper.html").to_string_lossy().into_owned();
    type Edit = fn(&mut serde_json::Value);
    let edits: [(Edit, &str); 3] = [
        (|v| v["comfort"]["ride_av"]["bands"][2]["share"] = 7.5.into(), "comfort.ride_av.bands[2].share"),
        (
            |v| v["modal_coupled"] = 1_000_000_000u64.into(),
            "modal_coupled = 1000000000: counts samples: at most N = 40",
        ),
        (
            |v| {
                let t = v["comfort"]["ride_av"]["verdict"].as_str().unwrap().replace(" or better", "");
                let t = t.replace("“fairly uncomfortable”", "“extremely uncomfortable”");
                v["comfort"]["ride_av"]["verdict"] = t.into()
            },
            "comfort.ride_av.verdict",
        ),
    ];
    for (i, (edit, want)) in edits.into_iter().enumerate() {
        let mut v = doc.clone();
        edit(&mut v);
        assert_ne!(v, doc, "edit {i} applies");
        let file = write_config(&format!("tampered-{i}.json"), &serde_json::to_string_pretty(&v).unwrap());
        let (code, _, err) = halfcar(&["report", "--config", &base, "--out", &out, "--baseline", &file]);
        assert_eq!(code, 2, "edit {i}");
        assert!(err.contains(&format!("baseline.{want}")) || err.contains(want), "edit {i}: {err}");
    }
}

/// `halfcar sensitivity` names every reason it refuses a config in one error
/// (issue 29: correlation, fixed wheelbase and LHS took three tries), and the
/// config without them runs.
#[test]
fn sensitivity_lists_every_reason_at_once() {
    let cfg = write_config(
        "sens-three.json",
        r#"{"parameters":{"ms":{"cov":0.1},"Is":{"cov":0.1},"l1":{"cov":0.02}},"correlation":[{"a":"ms","b":"Is","rho":0.3}],
            "geometry":{"wheelbase":"fixed"},"sampling":"lhs","samples":20}"#,
    );
    let (code, out, err) = halfcar(&["sensitivity", "--config", &cfg, "--threads", "1"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert_eq!(err.lines().filter(|l| !l.trim().is_empty()).count(), 1, "one error: {err}");
    for piece in ["correlation = ms–Is", "and 2 more", "geometry.wheelbase = fixed", "sampling = lhs"] {
        assert!(err.contains(piece), "{piece}: {err}");
    }
    let fixed = write_config(
        "sens-three-fixed.json",
        r#"{"parameters":{"ms":{"cov":0.1},"Is":{"cov":0.1},"l1":{"cov":0.02}},"samples":20}"#,
    );
    let (code, _, err) = halfcar(&["sensitivity", "--config", &fixed, "--threads", "1", "--json"]);
    assert_eq!(code, 0, "{err}");
}
