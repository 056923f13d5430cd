//! `halfcar sweep` and the ride config fields at the command line: the sweep
//! is the run repeated at each speed (bit for bit), its JSON shape, the
//! comfort shares against the samples, and exit 2 naming the field for bad input.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, temp_path, write_config};
use halfcar::config::Config;
use halfcar::montecarlo::RunSpec;
use halfcar::output::{RunOutput, SweepOutput};
use halfcar::ride::COMFORT_SCALE;
use halfcar::sweep::Speeds;

const CONFIG: &str = r#"{"parameters":{"ms":{"cov":0.1},"ks2":{"cov":0.1},"l1":{"cov":0.05}},
    "road":{"class":"C","rear_input":"delayed"},"seat":{"x":0.5},"samples":400,"seed":11}"#;

fn spec(text: &str) -> RunSpec {
    Config::from_json(text).unwrap().to_spec().unwrap()
}

/// Each speed of a sweep is exactly `halfcar run` at that speed; the JSON
/// has the documented shape; thread counts change nothing.
#[test]
fn a_sweep_is_the_run_at_each_speed() {
    let cfg = write_config("sweep.json", CONFIG);
    let (code, out, err) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:30:3", "--json", "--threads", "2"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["speeds"], serde_json::json!([10.0, 20.0, 30.0]));
    assert!(v["config"]["road"].get("speed").is_none(), "the varying speed is left out of the config");
    assert_eq!(v["config"]["road"]["class"], "C");
    for (i, speed) in [10.0, 20.0, 30.0].into_iter().enumerate() {
        let run = &v["runs"][i];
        assert_eq!(run["speed"], speed);
        let text = CONFIG.replace(r#""rear_input":"delayed""#, &format!(r#""rear_input":"delayed","speed":{speed}"#));
        let one = write_config(&format!("at{i}.json"), &text);
        let (code, single, err) = halfcar(&["run", "--config", &one, "--threads", "1"]);
        assert_eq!(code, 0, "{err}");
        let single: serde_json::Value = serde_json::from_str(&single).unwrap();
        for key in ["outputs", "rms", "comfort", "quadrature_fallbacks", "modal_coupled"] {
            assert_eq!(run[key], single[key], "speed {speed}: {key}");
        }
        for key in ["seat_accel_wk", "pitch_accel_we", "ride_av_sq"] {
            assert!(run["rms"][key]["mean"].as_f64().unwrap() > 0.0, "{key}");
        }
    }
    let (_, out1, _) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:30:3", "--json", "--threads", "1"]);
    assert_eq!(out, out1);
    let (code, text, _) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:30:3"]);
    assert_eq!(code, 0);
    assert!(text.contains("on a class C road, the rear wheel on the front's track, at 20 m/s"), "{text}");
}

/// The shares are the fractions of the kept samples' a_v in each band,
/// counted here from the samples themselves, and they describe overlapping bands.
#[test]
fn comfort_shares_count_the_samples() {
    let s = spec(CONFIG);
    let acc = s.run(2).unwrap();
    let doc = RunOutput::new(&s, acc.summary(s.seed));
    let csv = acc.samples_csv();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "ride_av_sq").unwrap();
    let av: Vec<f64> = lines.map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap().sqrt()).collect();
    assert_eq!(av.len(), 400);
    let c = &doc.summary.comfort["ride_av"];
    for (band, r) in c.bands.iter().zip(COMFORT_SCALE) {
        let n = av.iter().filter(|&&a| a >= r.lo_m_s2 && a < r.hi_m_s2).count();
        assert_eq!(band.share, n as f64 / 400.0, "{}", band.reaction);
        assert_eq!(band.reaction, r.words);
    }
    assert!(c.verdict.ends_with("on a class C road, the rear wheel on the front's track, at 50 m/s"), "{}", c.verdict);
    let json = serde_json::to_value(&doc).unwrap();
    assert!(json["comfort"]["ride_av"]["bands"][5]["hi"].is_null());
    assert_eq!(json["comfort"]["ride_av"]["bands"][0]["reaction"], "not uncomfortable");
}

/// The library's sweep equals the CLI's, and a sweep assembled from runs
/// refuses runs that differ in more than their speed or do not ascend.
#[test]
fn sweep_documents_are_checked() {
    let s = spec(CONFIG);
    let speeds = Speeds::parse("15:25:2").unwrap();
    let doc = SweepOutput::run(&s, &speeds, 1).unwrap();
    let run = |text: &str, v: f64| {
        let s = halfcar::sweep::at_speed(&spec(text), v).unwrap();
        RunOutput::new(&s, s.run(1).unwrap().summary(s.seed))
    };
    let again = SweepOutput::from_runs(vec![run(CONFIG, 15.0), run(CONFIG, 25.0)]).unwrap();
    assert_eq!(doc, again);
    assert!(SweepOutput::from_runs(vec![run(CONFIG, 25.0), run(CONFIG, 15.0)]).is_err());
    let other = CONFIG.replace(r#""seed":11"#, r#""seed":12"#);
    let e = SweepOutput::from_runs(vec![run(CONFIG, 15.0), run(&other, 25.0)]).unwrap_err();
    assert_eq!(e.field(), "runs[1].config");
    assert!(SweepOutput::from_runs(vec![run(CONFIG, 15.0)]).is_err());
}

#[test]
fn bad_ride_input_exits_2_naming_the_field() {
    let cfg = write_config("ok.json", CONFIG);
    for (speeds, words) in [
        ("10:30", "LO:HI:N"),
        ("0:30:3", "LO must be a number > 0"),
        ("-1:30:3", "LO must be a number > 0"),
        ("30:10:3", "above LO"),
        ("10:30:1", "from 2 to 200"),
        ("10:30:201", "from 2 to 200"),
        ("a:b:c", "LO:HI:N"),
        ("10:30:2.5", "whole number"),
    ] {
        let (code, out, err) = halfcar(&["sweep", "--config", &cfg, "--speeds", speeds]);
        assert_eq!((code, out.as_str()), (2, ""), "{speeds}: {err}");
        assert!(err.contains("speeds") && err.contains(words), "{speeds}: {err}");
    }
    let (code, _, err) = halfcar(&["sweep", "--config", &cfg]);
    assert!(code == 2 && err.contains("--speeds"), "{err}");
    for (text, field) in [
        (r#"{"road":{"class":"Z"}}"#, "road.class"),
        (r#"{"road":{"class":"c"}}"#, "road.class"),
        (r#"{"road":{"rear_input":"sideways"}}"#, "road.rear_input"),
        (r#"{"road":{"class":"B","a_b":1e-5}}"#, "road.class"),
        (r#"{"seat":{"x":2.0}}"#, "seat.x"),
        (r#"{"seat":{"x":-1.8}}"#, "seat.x"),
        (r#"{"seat":{"y":0}}"#, "seat"),
        (r#"{"seat":[0]}"#, "seat"),
    ] {
        let f = write_config("bad.json", text);
        let (code, out, err) = halfcar(&["run", "--config", &f]);
        assert_eq!((code, out.as_str()), (2, ""), "{text}: {err}");
        assert!(err.contains(field), "{text}: {err}");
    }
    // A sample's own wheelbase may not reach the seat: not an error.
    let far = write_config("far.json", r#"{"parameters":{"l1":{"cov":0.3}},"seat":{"x":1.27},"samples":200}"#);
    let (code, _, err) = halfcar(&["run", "--config", &far]);
    assert_eq!(code, 0, "{err}");
}

/// A sweep report: one chart per charted output, the comfort table, no external references.
#[test]
fn sweep_report() {
    let cfg = write_config("rep.json", CONFIG);
    let out = temp_path("r.html");
    let (code, _, err) = halfcar(&["report", "--config", &cfg, "--speeds", "10:40:4", "--out", &out, "--date", "x"]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&out).unwrap();
    assert_eq!(html.matches("against speed\"").count(), 8);
    assert!(html.contains("Ride comfort at each speed") && html.contains("class C"));
    for bad in ["http://", "https://", "src=", "<script src"] {
        assert!(!html.contains(bad), "{bad}");
    }
    let (code, _, err) = halfcar(&["report", "--config", &cfg, "--speeds", "10:40:4", "--out", &out, "--study"]);
    assert_eq!(code, 2, "{err}");
}

/// The comfort verdicts across speeds in one sentence (issue 29), in the text
/// output and the JSON document alike: here the verdict's band changes from
/// 20 to 30 m/s on a class C road, as the per-speed lines above it say.
#[test]
fn the_sweep_reads_its_comfort_verdicts_in_one_sentence() {
    let cfg = write_config(
        "sweep-reading.json",
        r#"{"samples":100,"road":{"class":"C"},"parameters":{"cs1":{"cov":0.1},"ks1":{"cov":0.1}}}"#,
    );
    let (code, text, err) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:30:3", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = text.lines().collect();
    // The per-speed verdicts: the same reaction at 10 and 20 m/s, another at 30 m/s.
    let quoted = |l: &str| l.split('“').nth(1).and_then(|x| x.split('”').next()).map(str::to_string);
    let at = |v: &str| lines.iter().find(|l| l.trim_start().starts_with(v)).and_then(|l| quoted(l)).unwrap();
    let (r10, r20, r30) = (at("10.0000 m/s"), at("20.0000 m/s"), at("30.0000 m/s"));
    assert_eq!(r10, r20);
    assert_ne!(r20, r30);
    let reading = format!("The comfort verdict goes from “{r10}” at 10–20 m/s to “{r30}” at 30 m/s.");
    assert_eq!(lines.iter().rev().find(|l| !l.is_empty()).copied(), Some(reading.as_str()));
    let (_, json, _) = halfcar(&["sweep", "--config", &cfg, "--speeds", "10:30:3", "--threads", "1", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["comfort_reading"], reading.as_str());
}
