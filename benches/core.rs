//! Criterion benchmarks: one sample's work (modal analysis + all mean
//! squares) by each method, with independent and with delayed rear input
//! (`sample/<method>_delayed`, the wheelbase delay at the default 50 m/s),
//! one batch, the draw of one sample by each sampling scheme through the
//! input models (`sample/draw_<scheme>`), the whole paper study, and one
//! 12-coordinate design point of each sampling scheme (`sampling/lhs_point`,
//! `sampling/sobol_point`).
//! Run with `cargo bench` (or `make bench`).

// criterion_group! and criterion_main! generate undocumented public functions.
#![allow(missing_docs)]

// Native only (criterion needs threads and a clock); for wasm32 (`make lint`
// checks every target there too) the bench is an empty program.
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(native::benches);

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{criterion_group, Criterion};
    use halfcar::config::{Config, RoadEntry};
    use halfcar::montecarlo::{evaluate, outputs, Uncertainty};
    use halfcar::road::{Band, RearInput};
    use halfcar::sampling::{Design, Scheme};
    use halfcar::spectral::Method;
    use halfcar::study;
    use std::hint::black_box;

    fn one_sample(c: &mut Criterion) {
        let u = Uncertainty::table1_with_cov(0.1).unwrap();
        let (p, _) = u.draw(1, 0).unwrap();
        for method in [Method::Modal, Method::Exact] {
            for (rear, suffix) in [(RearInput::Independent, ""), (RearInput::Delayed, "_delayed")] {
                let road = (rear == RearInput::Delayed)
                    .then_some(RoadEntry { rear_input: Some(RearInput::Delayed), ..RoadEntry::default() });
                let spec = Config { method: Some(method), road, ..Config::default() }.to_spec().unwrap();
                let mut out = vec![0.0; outputs(method).len()];
                c.bench_function(&format!("sample/{}{suffix}", method.name()), |b| {
                    b.iter(|| evaluate(black_box(&p), &spec, &mut out).unwrap())
                });
            }
        }
        c.bench_function("sample/draw", |b| b.iter(|| u.draw(black_box(1), black_box(12345)).unwrap()));
    }

    /// One draw per sampling scheme through the input models (issue 18): all
    /// twelve parameters random (CoV 0.1, normal), two correlated pairs, so
    /// each scheme's path with Φ⁻¹, L z and the marginals; against
    /// `sample/modal` the target is < 10 %.
    fn input_draws(c: &mut Criterion) {
        use halfcar::sampling::Scheme;
        for scheme in Scheme::ALL {
            let text = format!(
                r#"{{"parameters":{{{}}},"correlation":[{{"a":"ks1","b":"ks2","rho":0.5}},{{"a":"ms","b":"Is","rho":0.3}}],
                   "sampling":"{}","samples":100000,"seed":1}}"#,
                halfcar::params::Param::ALL.map(|p| format!(r#""{}":{{"cov":0.1}}"#, p.key())).join(","),
                scheme.key()
            );
            let spec = Config::from_json(&text).unwrap().to_spec().unwrap();
            let sampler = spec.sampler();
            let mut i = 0u64;
            c.bench_function(&format!("sample/draw_{}", scheme.key()), |b| {
                b.iter(|| {
                    i = (i + 7919) % 100_000;
                    sampler.draw(black_box(i)).unwrap()
                })
            });
        }
    }

    fn paper_study(c: &mut Criterion) {
        let mut g = c.benchmark_group("paper_study");
        g.sample_size(10);
        for method in [Method::Modal, Method::Exact] {
            g.bench_function(format!("{}_1_thread", method.name()), |b| {
                b.iter(|| study::run(Band::iso2631(), method, 10_000, 1, 1).unwrap())
            });
        }
        g.finish();
    }

    /// All 12 coordinates of one point of a 10^4-point design, stepping through
    /// the points (an LHS point's cycle-walks and a Sobol' point's set bits vary with i).
    fn sampling(c: &mut Criterion) {
        let n = 10_000;
        let mut g = c.benchmark_group("sampling");
        for (scheme, name) in [(Scheme::Lhs, "lhs_point"), (Scheme::Sobol, "sobol_point")] {
            let design = Design::new(scheme, 1, n).unwrap();
            let mut i = 0;
            g.bench_function(name, |b| {
                b.iter(|| {
                    i = if i + 1 == n { 0 } else { i + 1 };
                    design.point(black_box(i))
                })
            });
        }
        g.finish();
    }

    criterion_group!(benches, one_sample, input_draws, paper_study, sampling);
}
