//! A valid config whose run reaches a sample outside the supported range
//! (issue 28, item 18): the run keeps the whole batches before that sample
//! and says where and why it stopped (`stopped`), in the core, the CLI and
//! a results document read back.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, temp_path, write_config};
use halfcar::config::Config;
use halfcar::montecarlo::RunSpec;
use halfcar::output::RunOutput;

/// ks1 mean 1000 N/m at CoV 0.99 (truncated normal), seed 1: sample 3335
/// draws ks1 = 0.0139 N/m, whose mode 1 is overdamped beyond ζ = 50, which
/// the solver refuses. Found by running seeds 1–3 of means 100, 300 and 1000
/// through `halfcar run` of main (which fails naming the sample): the first
/// refused sample of this one is in batch 3, so batches 0–2 are kept.
const STOPS_AT_3335: &str = r#"{"parameters":{"ks1":{"mean":1000,"cov":0.99}},"samples":5000,"seed":1}"#;

/// ks1 mean 100 N/m at CoV 0.99, seed 9: the first refused sample is 48, in
/// batch 0 (found as above, seeds 4–20 at N = 1000).
const STOPS_AT_48: &str = r#"{"parameters":{"ks1":{"mean":100,"cov":0.99}},"samples":5000,"seed":9}"#;

fn spec(text: &str) -> RunSpec {
    Config::from_json(text).and_then(|c| c.to_spec()).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn with(text: &str, extra: &str) -> String {
    format!("{},{extra}}}", text.strip_suffix('}').unwrap())
}

#[test]
fn a_run_reaching_an_unsupported_sample_keeps_the_batches_before_it() {
    let s = spec(STOPS_AT_3335);
    let acc = s.run(1).unwrap();
    let got = acc.summary(s.seed);
    assert_eq!(got.samples, 3000);
    let st = got.stopped.clone().expect("stopped");
    assert_eq!(st.sample, 3335);
    assert!(
        st.reason.starts_with("sample 3335 (") && st.reason.contains("ζ > 50") && st.reason.contains("ks1=1.39"),
        "{}",
        st.reason
    );
    assert!(st.reason.ends_with("(outside the supported range)"), "{}", st.reason);
    // Thread count changes nothing, the stop included.
    assert_eq!(s.run(4).unwrap().summary(s.seed), got);
    // Independent check: a run of N = 3000 with the same seed draws the same
    // first 3000 vehicles (random sampling: sample i does not depend on N) and
    // gives, bit for bit, the same statistics, with no stop.
    let short = spec(&STOPS_AT_3335.replace("5000", "3000"));
    let want = short.run(2).unwrap().summary(short.seed);
    assert!(want.stopped.is_none());
    assert_eq!(halfcar::montecarlo::RunSummary { stopped: None, ..got.clone() }, want);
    // The document prints `stopped` only when there is one: a complete run's is unchanged.
    let doc = serde_json::to_value(RunOutput::new(&short, want)).unwrap();
    assert!(doc.get("stopped").is_none());
}

#[test]
fn a_run_refused_in_its_first_batch_fails_as_before() {
    let s = spec(STOPS_AT_48);
    let e = s.run(2).unwrap_err();
    assert_eq!(e.kind(), "numerical");
    assert!(e.to_string().starts_with("sample 48 ("), "{e}");
}

#[test]
fn a_target_met_before_the_stop_ends_the_run_there() {
    // omega_1's mean is known to 1 % after the first batch: the run ends at
    // 1000 samples, and sample 3335 is never reached.
    let s = spec(&with(STOPS_AT_3335, r#""target":{"output":"omega_1","statistic":"mean","relative_se":0.5}"#));
    let got = s.run(3).unwrap().summary(s.seed);
    assert_eq!((got.samples, got.stopped.is_none()), (1000, true));
    assert!(got.target.unwrap().met);
    // A target not met by then: the stop is reported, the target not met.
    let s = spec(&with(STOPS_AT_3335, r#""target":{"output":"omega_1","statistic":"mean","relative_se":1e-9}"#));
    let got = s.run(3).unwrap().summary(s.seed);
    assert_eq!((got.samples, got.stopped.as_ref().map(|st| st.sample)), (3000, Some(3335)));
    assert!(!got.target.as_ref().unwrap().met);
    let doc = serde_json::to_value(RunOutput::new(&s, got)).unwrap();
    assert_eq!(RunOutput::from_document(doc.clone()).unwrap(), RunOutput::from_document(doc).unwrap());
}

#[test]
fn a_stopped_document_reads_back_and_an_inconsistent_one_is_refused() {
    let s = spec(STOPS_AT_3335);
    let out = RunOutput::new(&s, s.run(2).unwrap().summary(s.seed));
    let doc = serde_json::to_value(&out).unwrap();
    assert_eq!(doc["stopped"]["sample"], 3335);
    assert_eq!(RunOutput::from_document(doc.clone()).unwrap(), out);
    let refused = |edit: &dyn Fn(&mut serde_json::Value), field: &str| {
        let mut d = doc.clone();
        edit(&mut d);
        let e = RunOutput::from_document(d).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.starts_with(&format!("{field} = ")), "{field}: {e}");
    };
    // Without `stopped`, 3000 of N = 5000 is an incomplete run.
    refused(&|d| drop(d.as_object_mut().unwrap().remove("stopped")), "samples");
    // The sample must be in the batch after the samples kept.
    refused(&|d| d["stopped"]["sample"] = 2999.into(), "stopped.sample");
    refused(&|d| d["stopped"]["sample"] = 4000.into(), "stopped.sample");
    refused(&|d| d["stopped"]["reason"] = " ".into(), "stopped.reason");
    // A stop keeps whole batches, at least one, below N.
    refused(&|d| d["config"]["samples"] = 3000.into(), "samples");
    refused(&|d| d["config"]["samples"] = 3300.into(), "stopped.sample");
    let mut d = doc.clone();
    d["stopped"]["bogus"] = 1.into();
    let e = RunOutput::from_document(d).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.starts_with("stopped.bogus: unknown field"), "{e}");
}

#[test]
fn halfcar_run_prints_the_samples_kept_and_says_why_it_stopped() {
    let cfg = write_config("stops_at_3335.json", STOPS_AT_3335);
    let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "2"]);
    assert_eq!(code, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!((v["samples"].as_u64(), v["stopped"]["sample"].as_u64()), (Some(3000), Some(3335)));
    assert!(
        err.starts_with(
            "halfcar: error: the run stopped at sample 3335 of N = 5000; the results are those of the 3000 samples \
             before it (`stopped` in the document): sample 3335 ("
        ) && err.trim_end().ends_with("(outside the supported range)")
            && err.lines().count() == 1,
        "{err}"
    );
    // The report of that run says so at its head, and the command as `run` does.
    let html = temp_path("stops_at_3335.html");
    let (code, out, err) = halfcar(&["report", "--config", &cfg, "--out", &html, "--date", "today"]);
    assert_eq!(code, 3, "{err}");
    assert!(out.starts_with("halfcar: wrote ") && err.contains("stopped at sample 3335 of N = 5000"), "{out}{err}");
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("Stopped at sample 3335 of 5000: sample 3335 (mean squares)"), "no note in the report");
    assert!(page.contains("The results are those of the 3000 samples before it."));
    // A first batch refused: nothing printed, status 3 as before.
    let cfg = write_config("stops_at_48.json", STOPS_AT_48);
    let (code, out, err) = halfcar(&["run", "--config", &cfg]);
    assert_eq!((code, out.as_str()), (3, ""), "{err}");
    assert!(err.starts_with("halfcar: error: sample 48 ("), "{err}");
}

#[test]
fn a_study_row_or_a_sweep_speed_that_stopped_fails_with_its_reason() {
    // Their tables compare the same N at every row or speed: a short one would not be.
    let s = spec(STOPS_AT_3335);
    let got = s.run(2).unwrap().summary(s.seed);
    let e = halfcar::study::complete(halfcar::study::Varied::One(halfcar::params::Param::Ks1), &got).unwrap_err();
    assert_eq!(e.kind(), "numerical");
    assert!(e.to_string().starts_with("the study's row ks1: stopped at sample 3335: sample 3335 ("), "{e}");
    let short = spec(&STOPS_AT_3335.replace("5000", "3000"));
    halfcar::study::complete(halfcar::study::Varied::All, &short.run(2).unwrap().summary(short.seed)).unwrap();
    let cfg = write_config("sweep_stops.json", STOPS_AT_3335);
    let (code, out, err) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:20:2", "--json"]);
    assert_eq!((code, out.as_str()), (3, ""), "{err}");
    assert!(err.contains("stopped at sample 3335: sample 3335 ("), "{err}");
}
