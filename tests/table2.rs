//! Table 2 of the paper (natural frequencies) against the printed values.
//!
//! The printed numbers are the independent reference. Entries that no
//! correct computation reproduces are listed in `NOT_REPRODUCED` with the
//! reason in docs/validation.md; the test also checks that they stay
//! different, so the list cannot go stale silently.
#![cfg(not(target_arch = "wasm32"))]

use halfcar::road::Band;
use halfcar::spectral::Method;
use halfcar::study::{self, Varied};

/// ω₁ in the rows that randomise a body parameter (and all): the paper's
/// mean is low and its standard deviation ten times ours (docs/validation.md).
const NOT_REPRODUCED: [(&str, &str); 5] =
    [("ms", "omega_1"), ("Is", "omega_1"), ("l1", "omega_1"), ("l2", "omega_1"), ("all", "omega_1")];

/// ω₃ std in the all-parameters row: the paper's 2.0153 is 3.2 % above the
/// converged 1.951 ± 0.002 (N = 400 000, docs/validation.md), 4.3 of the
/// paper's own standard errors. At N = 10 000 the expected Δ is about −3 ± 1,
/// so this entry is checked against that band instead of |Δ| ≤ 3.
const MARGINAL: [(&str, &str, &str, f64, f64); 1] = [("all", "omega_3", "std", -6.5, -1.0)];

#[test]
fn mean_vehicle_row_is_exact_to_the_printed_digits() {
    let spec = study::row_spec(Varied::None, Band::iso2631(), Method::Modal, 10, 1).unwrap();
    let s = spec.run(1).unwrap().summary(1);
    let paper = study::table2(Varied::None).unwrap();
    for (j, key) in study::TABLE2_KEYS.iter().enumerate() {
        let o = &s.outputs[*key];
        assert!((o.mean - paper[j].0).abs() <= 0.5e-4, "{key}: {} vs {}", o.mean, paper[j].0);
        assert_eq!(o.std, 0.0);
    }
}

#[test]
fn single_parameter_rows_within_three_combined_standard_errors() {
    let rows = study::run(Band::iso2631(), Method::Modal, 10_000, 1, 2).unwrap();
    let mut checked = 0;
    let mut largest = 0.0f64;
    let mut failures = Vec::new();
    for row in &rows {
        let cmp = study::compare(row.varied, &row.summary);
        for c in &cmp.table2 {
            let d = c.deviation.unwrap();
            let excluded = NOT_REPRODUCED.contains(&(row.varied.name(), c.output.as_str()));
            let marginal = MARGINAL
                .iter()
                .find(|m| (m.0, m.1, m.2) == (row.varied.name(), c.output.as_str(), c.statistic.as_str()));
            if let Some(&(_, _, _, lo, hi)) = marginal {
                assert!(
                    d > lo && d < hi,
                    "{} {} {}: Δ = {d:.2} outside the expected [{lo}, {hi}]: update MARGINAL and docs/validation.md",
                    row.varied,
                    c.output,
                    c.statistic
                );
            } else if excluded {
                assert!(
                    d.abs() > 20.0,
                    "{} {} {} now agrees (Δ = {d:.1}): update NOT_REPRODUCED and docs/validation.md",
                    row.varied,
                    c.output,
                    c.statistic
                );
            } else {
                checked += 1;
                largest = largest.max(d.abs());
                if d.abs() > 3.0 {
                    failures.push(format!(
                        "{} {} {}: computed {} printed {} Δ = {d:.2}",
                        row.varied, c.output, c.statistic, c.computed, c.printed
                    ));
                }
            }
        }
    }
    assert_eq!(checked, 12 * 8 - 2 * NOT_REPRODUCED.len() - MARGINAL.len());
    eprintln!("largest |Δ| among the {checked} checked entries: {largest:.2}");
    assert!(
        failures.is_empty(),
        "{} of {checked} entries beyond 3 combined standard errors:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
