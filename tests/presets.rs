//! The vehicle presets (`src/presets.rs`, `presets/*.json`): each is a config
//! the strict reader accepts, the paper's is Table 1, and each mean vehicle's
//! modes lie in the ranges `docs/presets.md` states (the documentation is the
//! independent statement: the design targets, read from its table here).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::halfcar;
use halfcar::config::Config;
use halfcar::output::MeanVehicle;
use halfcar::params::Param;
use halfcar::presets::{Preset, ALL};

/// A range "a–b" (en dash) of the documentation's table.
fn range(cell: &str) -> (f64, f64) {
    let (a, b) = cell.trim().split_once('–').unwrap_or_else(|| panic!("not a range: {cell:?}"));
    (a.trim().parse().unwrap(), b.trim().parse().unwrap())
}

/// The rows `| key | body modes Hz | wheel hop Hz | body ζ |` of docs/presets.md.
fn documented_ranges() -> Vec<(String, [(f64, f64); 3])> {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/presets.md")).unwrap();
    let table = doc.split("| key | body modes Hz | wheel hop Hz | body ζ |").nth(1).expect("the ranges table");
    table
        .lines()
        .skip(2) // the rest of the header line and the separator
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            (cells[0].to_string(), [range(cells[1]), range(cells[2]), range(cells[3])])
        })
        .collect()
}

#[test]
fn every_preset_is_a_valid_complete_config() {
    for p in &ALL {
        let cfg = p.config().unwrap_or_else(|e| panic!("{}: {e}", p.key));
        let spec = cfg.validate().unwrap_or_else(|e| panic!("{}: {e:?}", p.key));
        // Complete: the document is what the reader makes of it, field for field.
        let written: serde_json::Value = serde_json::from_str(p.source).unwrap();
        let normalised = serde_json::to_value(Config::from_spec(&spec)).unwrap();
        assert_eq!(written, normalised, "{} is not written complete", p.key);
        assert!(!p.summary().unwrap().is_empty());
    }
}

#[test]
fn every_file_in_presets_is_listed() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/presets");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".json").map(str::to_string))
        .collect();
    files.sort();
    let mut keys: Vec<String> = ALL.iter().map(|p| p.key.to_string()).collect();
    keys.sort();
    assert_eq!(files, keys);
}

#[test]
fn the_paper_preset_is_table_1() {
    let spec = Preset::find("paper").unwrap().config().unwrap().to_spec().unwrap();
    let mean = spec.uncertainty.mean_vehicle();
    for q in Param::ALL {
        assert_eq!(mean.get(q), q.info().table1, "{}", q.key());
    }
}

#[test]
fn mean_vehicles_lie_in_the_documented_ranges() {
    let ranges = documented_ranges();
    let mut listed: Vec<&str> = ranges.iter().map(|(k, _)| k.as_str()).collect();
    listed.sort();
    let mut keys: Vec<&str> = ALL.iter().map(|p| p.key).collect();
    keys.sort();
    assert_eq!(listed, keys, "docs/presets.md must state the ranges of every preset");
    for (key, [body, hop, zeta]) in &ranges {
        let spec = Preset::find(key).unwrap().config().unwrap().to_spec().unwrap();
        let mv = MeanVehicle::new(&spec).unwrap();
        let inside = |x: f64, (lo, hi): (f64, f64)| lo <= x && x <= hi;
        for j in 0..2 {
            assert!(
                inside(mv.frequency_hz[j], *body),
                "{key}: body mode {} at {} Hz, not in {body:?}",
                j + 1,
                mv.frequency_hz[j]
            );
            assert!(inside(mv.zeta[j], *zeta), "{key}: body mode {} ζ = {}, not in {zeta:?}", j + 1, mv.zeta[j]);
        }
        for j in 2..4 {
            assert!(
                inside(mv.frequency_hz[j], *hop),
                "{key}: wheel hop mode {} at {} Hz, not in {hop:?}",
                j + 1,
                mv.frequency_hz[j]
            );
        }
    }
}

/// The paper's vehicle against the paper's own Table 2 (n = 0 row, rad/s; the
/// printed digits: within one unit of the last, 10⁻⁴ rad/s).
#[test]
fn the_paper_preset_has_table_2s_frequencies() {
    let spec = Preset::find("paper").unwrap().config().unwrap().to_spec().unwrap();
    let mv = MeanVehicle::new(&spec).unwrap();
    for (got, printed) in mv.omega_rad_s.iter().zip([4.6806, 6.3951, 29.2741, 44.2143]) {
        assert!((got - printed).abs() <= 1e-4, "{got} vs {printed}");
    }
}

#[test]
fn cli_lists_the_presets_and_prints_each_config() {
    let (code, out, err) = halfcar(&["presets", "--json"]);
    assert_eq!(code, 0, "{err}");
    let list: serde_json::Value = serde_json::from_str(&out).unwrap();
    let keys: Vec<&str> = list.as_array().unwrap().iter().map(|r| r["key"].as_str().unwrap()).collect();
    assert_eq!(keys, ALL.iter().map(|p| p.key).collect::<Vec<_>>());
    for p in &ALL {
        let (code, out, err) = halfcar(&["presets", p.key]);
        assert_eq!(code, 0, "{err}");
        // Usable as --config: the same document, read by the same reader.
        assert_eq!(out.trim_end(), p.source.trim_end());
    }
    let (code, _, err) = halfcar(&["presets", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown preset 'nope'") && err.contains("compact"), "{err}");
    let (code, _, _) = halfcar(&["presets", "suv", "--json"]);
    assert_eq!(code, 2);
}
