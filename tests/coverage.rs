//! Coverage of the Sobol indices' 95 % intervals (delta method, issue 20):
//! over many independent replicates, how often the interval of each index
//! holds the true index, on the Ishigami function (closed-form indices) and
//! on the half car (true indices from a very large N). A CI-sized version
//! runs in `make test`; the full size (`--ignored`) gives the figures of
//! docs/validation.md, "Sobol intervals: method and coverage".
#![cfg(not(target_arch = "wasm32"))]

use halfcar::config::Config;
use halfcar::montecarlo::RunSpec;
use halfcar::params::Param;
use halfcar::sensitivity::{SaltelliMoments, SobolPlan, SobolResult, SOBOL_BATCH};
use rand::RngExt;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Interval hits per index over the replicates.
struct Coverage {
    /// (index name, replicates whose interval held the truth).
    hits: Vec<(String, usize)>,
    /// The true value of each index (in `hits` order).
    truth: Vec<f64>,
    reps: usize,
    /// Indices left out: exactly 0 with a zero-width interval in every run (ω does not depend on the dampers).
    exact_zeros: usize,
}

impl Coverage {
    /// The indices whose true value is at least `min`.
    fn at_least(&self, min: f64) -> Coverage {
        let keep: Vec<usize> = (0..self.hits.len()).filter(|&i| self.truth[i] >= min).collect();
        Coverage {
            hits: keep.iter().map(|&i| self.hits[i].clone()).collect(),
            truth: keep.iter().map(|&i| self.truth[i]).collect(),
            reps: self.reps,
            exact_zeros: self.exact_zeros,
        }
    }

    /// Those below `max`.
    fn below(&self, max: f64) -> Coverage {
        let keep: Vec<usize> = (0..self.hits.len()).filter(|&i| self.truth[i] < max).collect();
        Coverage {
            hits: keep.iter().map(|&i| self.hits[i].clone()).collect(),
            truth: keep.iter().map(|&i| self.truth[i]).collect(),
            reps: self.reps,
            exact_zeros: self.exact_zeros,
        }
    }

    fn pooled(&self) -> f64 {
        self.hits.iter().map(|h| h.1).sum::<usize>() as f64 / (self.hits.len() * self.reps) as f64
    }

    fn worst(&self) -> (&str, f64) {
        let (name, h) = self.hits.iter().min_by_key(|h| h.1).expect("indices");
        (name, *h as f64 / self.reps as f64)
    }

    fn best(&self) -> (&str, f64) {
        let (name, h) = self.hits.iter().max_by_key(|h| h.1).expect("indices");
        (name, *h as f64 / self.reps as f64)
    }

    /// Indices whose coverage is outside 95 ± `tol` %.
    fn outside(&self, tol: f64) -> Vec<String> {
        let r = self.reps as f64;
        self.hits
            .iter()
            .filter(|(_, h)| (*h as f64 / r - 0.95).abs() > tol)
            .map(|(n, h)| format!("{n} {:.1} %", 100.0 * *h as f64 / r))
            .collect()
    }

    fn report(&self, what: &str) {
        let (wn, w) = self.worst();
        let (bn, b) = self.best();
        println!(
            "{what}: {} replicates, {} indices (+{} exact zeros): pooled {:.2} %, lowest {:.1} % ({wn}), highest {:.1} % ({bn}), outside 95 ± 3 %: {:?}",
            self.reps,
            self.hits.len(),
            self.exact_zeros,
            100.0 * self.pooled(),
            100.0 * w,
            100.0 * b,
            self.outside(0.03)
        );
    }
}

// ---- Ishigami --------------------------------------------------------------

/// Ishigami function, a = 7, b = 0.1, on [−π, π]³.
fn ishigami(x: &[f64; 3]) -> f64 {
    libm::sin(x[0]) + 7.0 * libm::sin(x[1]).powi(2) + 0.1 * x[2].powi(4) * libm::sin(x[0])
}

/// Closed-form indices (Ishigami & Homma 1990; Saltelli et al. 2008, §4.6):
/// V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V₁ = (1 + bπ⁴/5)²/2, V₂ = a²/8,
/// V₃ = 0, V₁₃ = 8b²π⁸/225; S = (V₁, V₂, 0)/V, S_T = (V₁ + V₁₃, V₂, V₁₃)/V.
fn ishigami_truth() -> ([f64; 3], [f64; 3]) {
    let (a, b, pi) = (7.0, 0.1, std::f64::consts::PI);
    let v = a * a / 8.0 + b * pi.powi(4) / 5.0 + b * b * pi.powi(8) / 18.0 + 0.5;
    let v1 = 0.5 * (1.0 + b * pi.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = 8.0 * b * b * pi.powi(8) / 225.0;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// One replicate's indices and standard errors, its rows merged in batches
/// of [`SOBOL_BATCH`] as the half car's are.
fn ishigami_replicate(n: usize, seed: u64) -> halfcar::sensitivity::SaltelliEstimates {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    let mut draw = || -> [f64; 3] { std::array::from_fn(|_| -pi + 2.0 * pi * rng.random::<f64>()) };
    let mut rows = Vec::with_capacity(n * 5);
    for _ in 0..n {
        let (a, b) = (draw(), draw());
        rows.extend([ishigami(&a), ishigami(&b)]);
        for i in 0..3 {
            let mut z = a;
            z[i] = b[i];
            rows.push(ishigami(&z));
        }
    }
    let shift = rows[0];
    let mut m = SaltelliMoments::empty(3);
    for chunk in rows.chunks(5 * SOBOL_BATCH) {
        m.merge(&SaltelliMoments::from_rows(3, chunk, shift).unwrap()).unwrap();
    }
    m.estimate()
}

fn ishigami_coverage(n: usize, reps: usize) -> Coverage {
    let (s, st) = ishigami_truth();
    let z = halfcar::sensitivity::Z_95;
    let mut hits = vec![0; 6];
    for r in 0..reps {
        let e = ishigami_replicate(n, 1_000 + r as u64);
        for i in 0..3 {
            hits[i] += usize::from((e.first_order[i] - s[i]).abs() <= z * e.first_order_se[i]);
            hits[3 + i] += usize::from((e.total[i] - st[i]).abs() <= z * e.total_se[i]);
        }
    }
    let names = ["S1", "S2", "S3", "ST1", "ST2", "ST3"];
    let truth = s.iter().chain(&st).copied().collect();
    Coverage { hits: names.iter().map(|n| n.to_string()).zip(hits).collect(), truth, reps, exact_zeros: 0 }
}

// ---- the half car ----------------------------------------------------------

/// Every parameter at CoV 0.1, modal method, the config's defaults otherwise.
fn half_car(seed: u64, samples: u64) -> RunSpec {
    let entries: Vec<String> = Param::ALL.iter().map(|p| format!("\"{}\":{{\"cov\":0.1}}", p.key())).collect();
    let json = format!("{{\"parameters\":{{{}}},\"samples\":{samples},\"seed\":{seed}}}", entries.join(","));
    Config::from_json(&json).unwrap().to_spec().unwrap()
}

/// `f(seed)` for each seed, on two threads (each run on one).
fn on_two_threads<T: Send>(seeds: &[u64], f: impl Fn(u64) -> T + Sync) -> Vec<T> {
    let half = seeds.len().div_ceil(2);
    std::thread::scope(|sc| {
        let (a, b) = seeds.split_at(half);
        let f = &f;
        let h = sc.spawn(move || b.iter().map(|s| f(*s)).collect::<Vec<_>>());
        let mut out: Vec<T> = a.iter().map(|s| f(*s)).collect();
        out.extend(h.join().unwrap());
        out
    })
}

/// An index and its interval from one output's indices.
type Get = fn(&halfcar::sensitivity::OutputIndices, &str) -> (f64, [f64; 2]);

fn run(seed: u64, n: u64) -> SobolResult {
    SobolPlan::new(&half_car(seed, n), n).unwrap().run(1).unwrap()
}

/// Coverage at base size `n` over `reps` replicates (seeds 1 … reps), the
/// truth the mean of `truth_runs` runs at N = 10⁵ (seeds 10⁶ + 1 …).
fn half_car_coverage(n: u64, reps: usize, truth_runs: usize) -> Coverage {
    // Any two seeds' plans share no stream (`SobolPlan`), so consecutive seeds are independent replicates.
    let truth_seeds: Vec<u64> = (1..=truth_runs as u64).map(|s| 1_000_000 + s).collect();
    let truth = on_two_threads(&truth_seeds, |s| run(s, 100_000));
    let seeds: Vec<u64> = (1..=reps as u64).collect();
    let reps_out = on_two_threads(&seeds, |s| run(s, n));
    let (mut hits, mut truths) = (Vec::new(), Vec::new());
    let mut exact_zeros = 0;
    for key in truth[0].outputs.keys() {
        for p in Param::ALL {
            let pk = p.key();
            let kinds: [(&str, Get); 2] =
                [("S", |o, p| (o.first_order[p], o.first_order_ci[p])), ("ST", |o, p| (o.total[p], o.total_ci[p]))];
            for (kind, get) in kinds {
                let zero_width = |r: &SobolResult| {
                    let (x, ci) = get(&r.outputs[key], pk);
                    x == 0.0 && ci == [0.0, 0.0]
                };
                if zero_width(&truth[0]) && reps_out.iter().all(zero_width) {
                    exact_zeros += 1;
                    continue;
                }
                let t = truth.iter().map(|r| get(&r.outputs[key], pk).0).sum::<f64>() / truth.len() as f64;
                let h = reps_out
                    .iter()
                    .filter(|r| {
                        let ci = get(&r.outputs[key], pk).1;
                        ci[0] <= t && t <= ci[1]
                    })
                    .count();
                hits.push((format!("{key} {kind}_{pk}"), h));
                truths.push(t);
            }
        }
    }
    Coverage { hits, truth: truths, reps, exact_zeros }
}

// ---- the tests -------------------------------------------------------------

/// Coverage by the size of the true index, and for the modal outputs (ω, ζ:
/// their labels follow the frequency order, so a rare crossing of two modes
/// makes a heavy tail) apart from the responses.
fn report_by_size(c: &Coverage, what: &str) {
    c.report(what);
    for (lo, hi) in [(-1.0, 1e-3), (1e-3, 1e-2), (1e-2, 0.1), (0.1, 2.0)] {
        c.at_least(lo).below(hi).report(&format!("  true index in [{lo}, {hi})"));
    }
    let modal = |n: &str| n.starts_with("omega_") || n.starts_with("zeta_");
    for (name, want) in [("modal outputs (ω, ζ)", true), ("responses", false)] {
        let keep: Vec<usize> = (0..c.hits.len()).filter(|&i| modal(&c.hits[i].0) == want).collect();
        let sub = Coverage {
            hits: keep.iter().map(|&i| c.hits[i].clone()).collect(),
            truth: keep.iter().map(|&i| c.truth[i]).collect(),
            reps: c.reps,
            exact_zeros: c.exact_zeros,
        };
        sub.report(&format!("  {name}"));
        sub.at_least(0.01).report(&format!("  {name}, true index ≥ 0.01"));
    }
}

/// CI size: 400 replicates at N = 2000 (about a second). Pooled and each
/// index within 95 ± 3 % (the bound; 2.75 binomial standard errors
/// of a 400-replicate proportion, 1.09 %).
#[test]
fn ishigami_intervals_cover_the_true_indices() {
    let c = ishigami_coverage(2000, 400);
    c.report("Ishigami, N = 2000");
    assert!((c.pooled() - 0.95).abs() <= 0.03, "pooled {}", c.pooled());
    assert!(c.outside(0.03).is_empty(), "{:?}", c.outside(0.03));
}

/// CI size: 400 replicates at N = 1000 against one run at N = 10⁵ (whose
/// error is √(1000/10⁵) = 10 % of a replicate's standard error), about
/// 15 s on two threads. Indices ≥ 0.1: pooled within 95 ± 3 %, each within
/// 95 ± 5 % (4.6 binomial standard errors). Smaller indices undercover
/// (heavy-tailed row terms; docs/validation.md): their pooled coverage is
/// only held above 85 %, so that a regression shows.
#[test]
fn half_car_intervals_cover_the_true_indices() {
    let c = half_car_coverage(1000, 400, 1);
    report_by_size(&c, "half car, N = 1000");
    let big = c.at_least(0.1);
    assert!((big.pooled() - 0.95).abs() <= 0.03, "pooled {}", big.pooled());
    assert!(big.outside(0.05).is_empty(), "{:?}", big.outside(0.05));
    assert!(c.pooled() >= 0.85, "all indices pooled {}", c.pooled());
}

/// Full size (`cargo test --release --test coverage -- --ignored --nocapture`,
/// about 2 min on two threads): Ishigami 1000 replicates at N = 2000; the half
/// car 1000 replicates at N = 2000 against the mean of ten runs at N = 10⁵
/// (10⁶ base rows). Prints the tables of docs/validation.md; asserts what
/// the CI-sized tests assert.
#[test]
#[ignore]
fn full_size_coverage() {
    let c = ishigami_coverage(2000, 1000);
    c.report("Ishigami, N = 2000");
    assert!(c.outside(0.03).is_empty(), "{:?}", c.outside(0.03));
    let c = half_car_coverage(2000, 1000, 10);
    report_by_size(&c, "half car, N = 2000");
    let big = c.at_least(0.1);
    assert!((big.pooled() - 0.95).abs() <= 0.03, "pooled {}", big.pooled());
    assert!(big.outside(0.05).is_empty(), "{:?}", big.outside(0.05));
}
