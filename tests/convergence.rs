//! The convergence benefit of Latin hypercube and Sobol' sampling on the
//! paper's all-parameter row (Table 1 means, CoV 0.1 for all twelve, modal
//! method): the error of the N-sample means of ω₁…ω₄ and of the four mean
//! squares of Table 3, root-mean-square over independent seeds (independent
//! scrambles / LHS designs), against random sampling's.
//!
//! `cargo test --release --test convergence -- --ignored --nocapture` prints
//! the ratios of docs/validation.md ("Convergence benefit"): the reference is
//! a 10⁶-sample random run, N = 1024 and 4096, 20 seeds. The always-run test
//! uses no reference: over 10 seeds the spread of the estimates is their
//! error (each seed's estimate is unbiased and independent of the others').
#![cfg(not(target_arch = "wasm32"))]

use halfcar::montecarlo::RunSpec;
use halfcar::road::Band;
use halfcar::sampling::Scheme;
use halfcar::spectral::Method;
use halfcar::study::{row_spec, Varied, TABLE3_KEYS};

const KEYS: [&str; 8] =
    ["omega_1", "omega_2", "omega_3", "omega_4", TABLE3_KEYS[0], TABLE3_KEYS[1], TABLE3_KEYS[2], TABLE3_KEYS[3]];

fn row(n: u64, seed: u64, sampling: Scheme) -> RunSpec {
    RunSpec { sampling, ..row_spec(Varied::All, Band::iso2631(), Method::Modal, n, seed).unwrap() }
}

fn means(s: &RunSpec) -> [f64; 8] {
    let sum = s.run(2).unwrap().summary(s.seed);
    KEYS.map(|k| sum.outputs[k].mean)
}

/// Per output, √(mean over seeds of (estimate − reference)²).
fn rms_error(n: u64, seeds: u64, scheme: Scheme, reference: &[f64; 8]) -> [f64; 8] {
    let mut sq = [0.0; 8];
    for seed in 0..seeds {
        let m = means(&row(n, 1000 + seed, scheme));
        for (s, (x, r)) in sq.iter_mut().zip(m.iter().zip(reference)) {
            *s += (x - r) * (x - r);
        }
    }
    sq.map(|s| (s / seeds as f64).sqrt())
}

/// Per output, the sample standard deviation of the estimates over seeds.
fn spread(n: u64, seeds: u64, scheme: Scheme) -> [f64; 8] {
    let runs: Vec<[f64; 8]> = (0..seeds).map(|seed| means(&row(n, 1000 + seed, scheme))).collect();
    std::array::from_fn(|k| {
        let m = runs.iter().map(|r| r[k]).sum::<f64>() / seeds as f64;
        (runs.iter().map(|r| (r[k] - m).powi(2)).sum::<f64>() / (seeds - 1) as f64).sqrt()
    })
}

/// N = 1024, 10 seeds each: LHS and Sobol' estimates spread less than
/// random sampling's for every one of the eight outputs, by a margin (ratio
/// of standard deviations < 0.7) that the 10-seed estimate of each ratio
/// (uncertain by a factor ≈ 1.8 at 95 %, √F(9, 9)) cannot fake: measured
/// 0.04–0.28 for LHS and 0.007–0.14 for Sobol'.
#[test]
fn lhs_and_sobol_beat_random_sampling_at_1024() {
    let random = spread(1024, 10, Scheme::Random);
    for scheme in [Scheme::Lhs, Scheme::Sobol] {
        let s = spread(1024, 10, scheme);
        let ratios: Vec<f64> = s.iter().zip(&random).map(|(a, b)| a / b).collect();
        eprintln!("{scheme:?} / random spread at N = 1024 over 10 seeds: {ratios:.3?}");
        for (k, r) in KEYS.iter().zip(&ratios) {
            assert!(*r < 0.7, "{scheme:?} {k}: spread ratio {r}");
        }
    }
}

/// The figures of docs/validation.md: RMS errors against a 10⁶-sample random
/// reference at N = 1024 and 4096 over 20 seeds, and their ratios to random.
#[test]
#[ignore = "about a minute on 2 threads: run with --ignored --nocapture for docs/validation.md"]
fn convergence_ratios_against_a_million_sample_reference() {
    let reference = means(&row(1_000_000, 77, Scheme::Random));
    eprintln!("reference (10^6 random samples, seed 77): {:?}", reference.map(|x| format!("{x:.6e}")));
    for n in [1024, 4096] {
        let random = rms_error(n, 20, Scheme::Random, &reference);
        eprintln!("N = {n}: random RMS error {:?}", random.map(|x| format!("{x:.3e}")));
        for scheme in [Scheme::Lhs, Scheme::Sobol] {
            let e = rms_error(n, 20, scheme, &reference);
            let ratios: Vec<f64> = e.iter().zip(&random).map(|(a, b)| a / b).collect();
            eprintln!("N = {n}: {scheme:?} / random RMS error: {ratios:.3?}");
            for (k, r) in KEYS.iter().zip(&ratios) {
                assert!(*r < 1.0, "N = {n} {scheme:?} {k}: ratio {r}");
            }
        }
        // The reference's own error is √(N/10⁶) of random's at N (0.03 at
        // 1024, 0.06 at 4096): ratios near that are limited by it. The
        // reference-free measure, the spread over the 20 seeds, has no floor.
        let random = spread(n, 20, Scheme::Random);
        for scheme in [Scheme::Lhs, Scheme::Sobol] {
            let s = spread(n, 20, scheme);
            let ratios: Vec<f64> = s.iter().zip(&random).map(|(a, b)| a / b).collect();
            eprintln!("N = {n}: {scheme:?} / random spread over 20 seeds: {ratios:.3?}");
        }
    }
}
