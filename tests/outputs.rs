//! Convergence targets and exceedance limits through the command line:
//! `run` honours both, `sensitivity`, `interval` and `sweep` refuse them
//! (exit 2, naming the field), `paper` takes no config at all.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, write_config};

const CONFIG: &str = r#"{"parameters":{"ms":{"cov":0.1},"ks2":{"cov":0.1},"cs2":{"cov":0.1}},"samples":40000,"seed":3,
  "target":{"output":"rear_suspension_rms","statistic":"mean","relative_se":0.002},
  "limits":{"rear_suspension_rms":0.05,"omega_1":4.8}}"#;

#[test]
fn run_stops_at_the_target_on_any_thread_count_and_reports_exceedance() {
    let path = write_config("outputs-target.json", CONFIG);
    let (code, one, err) = halfcar(&["run", "--config", &path, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    for t in ["2", "5"] {
        assert_eq!(halfcar(&["run", "--config", &path, "--threads", t]).1, one, "threads {t}");
    }
    let d: serde_json::Value = serde_json::from_str(&one).unwrap();
    let n = d["samples"].as_u64().unwrap();
    assert!(n < 40000 && n.is_multiple_of(1000), "{n}");
    assert_eq!(d["target"]["samples"].as_u64(), Some(n));
    assert_eq!(d["target"]["met"], true);
    assert_eq!(d["config"]["samples"], 40000, "the config keeps the maximum");
    let se = d["target"]["se"].as_f64().unwrap() / d["target"]["estimate"].as_f64().unwrap();
    assert!(se <= 0.002, "{se}");
    assert_eq!(d["target"]["estimate"], d["rms"]["rear_suspension"]["mean"]);
    let e = &d["exceedance"]["rear_suspension_rms"];
    let (p, k) = (e["probability"].as_f64().unwrap(), e["count"].as_u64().unwrap());
    assert_eq!(p, k as f64 / n as f64);
    let [lo, hi] = [e["ci95"][0].as_f64().unwrap(), e["ci95"][1].as_f64().unwrap()];
    assert!(lo < p && p < hi && hi - lo < 0.1, "{e}");
    assert!(d["exceedance"]["omega_1"]["count"].as_u64().unwrap() > 0);
}

#[test]
fn fixed_n_commands_refuse_a_target_or_limits() {
    let with_target = write_config("outputs-refused.json", CONFIG);
    let with_limits = write_config("outputs-limits.json", r#"{"limits":{"body":1e-3},"samples":100}"#);
    for (args, field) in [
        (vec!["sensitivity", "--config", &with_target], "target"),
        (vec!["interval", "--config", &with_target], "target"),
        (vec!["sweep", "--config", &with_target, "--speeds", "10:20:2"], "target"),
        (vec!["sensitivity", "--config", &with_limits], "limits.body"),
        (vec!["interval", "--config", &with_limits], "limits.body"),
        (vec!["sweep", "--config", &with_limits, "--speeds", "10:20:2"], "limits.body"),
    ] {
        let (code, _, err) = halfcar(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(&format!("{field} =")) && err.contains("remove"), "{args:?}: {err}");
    }
    let (code, _, err) = halfcar(&["paper", "--config", &with_target]);
    assert_eq!(code, 2, "paper takes no config: {err}");
    let bad = write_config("outputs-bad.json", r#"{"target":{"output":"body","statistic":"mean","relative_se":-0.1}}"#);
    let (code, _, err) = halfcar(&["run", "--config", &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("target.relative_se"), "{err}");
}

/// `report --study`, `--sobol` and `--interval` compute their sections at the
/// config's samples as N: a target (which may stop the run earlier) is
/// refused with any of them, naming it, before any work and without writing
/// the report; limits are honoured (they add to the run's own section), and a
/// plain report with a target still stops at it.
#[test]
fn report_sections_at_the_configs_n_refuse_a_target() {
    let with_target = write_config("outputs-report-target.json", CONFIG);
    let out = common::temp_path("outputs-report-target.html");
    let _ = std::fs::remove_file(&out);
    for flags in [vec!["--study"], vec!["--sobol"], vec!["--interval", "1"], vec!["--study", "--sobol"]] {
        let mut args = vec!["report", "--config", &with_target, "--out", &out];
        args.extend(&flags);
        let t0 = std::time::Instant::now();
        let (code, _, err) = halfcar(&args);
        assert_eq!(code, 2, "{flags:?}: {err}");
        assert!(err.contains(&format!("halfcar report {} takes no convergence target", flags[0])), "{err}");
        assert!(err.contains("target =") && err.contains("remove"), "{flags:?}: {err}");
        assert!(t0.elapsed().as_secs_f64() < 5.0, "refused before the work");
        assert!(!std::path::Path::new(&out).exists(), "{flags:?}: no report written");
    }
    let with_limits = write_config("outputs-report-limits.json", r#"{"limits":{"body":1e-3},"samples":200}"#);
    let (code, _, err) = halfcar(&["report", "--config", &with_limits, "--out", &out, "--interval", "1"]);
    assert_eq!(code, 0, "limits are honoured: {err}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("<h2>Exceedance probabilities</h2>"));
    let (code, _, err) = halfcar(&["report", "--config", &with_target, "--out", &out, "--threads", "2"]);
    assert_eq!(code, 0, "a plain report honours the target: {err}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("<h2>Convergence target and limits</h2>"));
}

/// An LHS or Sobol' design is not a set of independent draws: its exceedance
/// keeps the count and k/N but no Wilson interval (null), its standard errors
/// are null, the document reads back, and a target is refused naming it.
#[test]
fn designs_report_no_interval_and_refuse_a_target() {
    for scheme in ["lhs", "sobol"] {
        let cfg = write_config(
            &format!("design_{scheme}.json"),
            &format!(
                r#"{{"parameters":{{"ks2":{{"cov":0.1}},"cs2":{{"cov":0.1}}}},"sampling":"{scheme}","samples":2048,
                   "limits":{{"rear_suspension_rms":0.045}}}}"#
            ),
        );
        let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "2"]);
        assert_eq!(code, 0, "{err}");
        let d: serde_json::Value = serde_json::from_str(&out).unwrap();
        let e = &d["exceedance"]["rear_suspension_rms"];
        assert!(e["ci95"].is_null(), "{scheme}: {e}");
        assert_eq!(e["probability"].as_f64().unwrap(), e["count"].as_f64().unwrap() / 2048.0);
        assert!(d["outputs"]["body"]["se_mean"].is_null() && d["rms"]["body"]["se_std"].is_null());
        let back = halfcar::output::RunOutput::from_document(d.clone());
        assert!(back.is_ok(), "{scheme}: {back:?}");
        let target = write_config(
            &format!("design_target_{scheme}.json"),
            &format!(r#"{{"sampling":"{scheme}","target":{{"output":"body","statistic":"mean","relative_se":0.01}}}}"#),
        );
        let (code, _, err) = halfcar(&["run", "--config", &target]);
        assert_eq!(code, 2);
        assert!(err.contains("target") && err.contains("needs random sampling"), "{err}");
    }
}
