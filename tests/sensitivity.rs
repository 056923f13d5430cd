//! Sensitivity, perturbation and interval analyses on the half car, against
//! independent references: analytic eigenvalue derivatives, Monte Carlo,
//! and the one-at-a-time variances of the paper's study.
#![cfg(not(target_arch = "wasm32"))]

use halfcar::config::Config;
use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::montecarlo::{evaluate, outputs, RunSpec};
use halfcar::params::{Param, ParamValues};
use halfcar::sensitivity::{fosm, interval, IntervalBox, OutputIndices, OutputSample, SobolAccumulator, SobolPlan};

fn all_cov(n: f64, samples: u64) -> RunSpec {
    let entries: Vec<String> = Param::ALL.iter().map(|p| format!("\"{}\":{{\"cov\":{n}}}", p.key())).collect();
    Config::from_json(&format!("{{\"parameters\":{{{}}},\"samples\":{samples},\"seed\":11}}", entries.join(",")))
        .unwrap()
        .to_spec()
        .unwrap()
}

/// dω_j/dp = (φ_jᵀ ∂K/∂p φ_j − ω_j² φ_jᵀ ∂M/∂p φ_j) / (2ω_j) for mass-normalised φ_j;
/// [K] and [M] are linear in the masses, springs and tyres, so the matrix
/// derivatives are exact differences.
#[test]
fn fosm_gradients_match_analytic_eigenvalue_derivatives() {
    let spec = all_cov(0.1, 10);
    let f = fosm(&spec).unwrap();
    let p0 = ParamValues::table1();
    let s0 = SystemMatrices::new(&p0);
    let m = ModalAnalysis::new(&s0).unwrap();
    for p in [Param::Ms, Param::Is, Param::Mu1, Param::Mu2, Param::Ks1, Param::Ks2, Param::Kt1, Param::Kt2] {
        let s1 = SystemMatrices::new(&p0.with(p, p0.get(p) + 1.0).unwrap());
        let dk = s1.stiffness - s0.stiffness;
        let dm = s1.mass() - s0.mass();
        for j in 0..4 {
            let phi = m.shapes.column(j);
            let w = m.omega_rad_s[j];
            let exact = (phi.dot(&(dk * phi)) - w * w * phi.dot(&(dm * phi))) / (2.0 * w);
            let got = f[&format!("omega_{}", j + 1)].gradient[p.key()];
            // Relative 1e-6, except for near-zero derivatives (elasticity below 1e-4),
            // which are held to 1e-6 of that floor.
            let scale = exact.abs().max(1e-4 * w / p0.get(p));
            assert!((got - exact).abs() <= 1e-6 * scale, "dω{}/d{}: {got:e} vs {exact:e}", j + 1, p.key());
        }
    }
}

/// At small CoV the linearisation holds: FOSM std within 3 % of Monte Carlo.
#[test]
fn fosm_agrees_with_monte_carlo_at_small_cov() {
    let spec = all_cov(0.01, 20_000);
    let f = fosm(&spec).unwrap();
    let mc = spec.run(2).unwrap().summary(spec.seed);
    for (key, o) in &mc.outputs {
        let e = &f[key];
        assert!(
            (e.mean - o.mean).abs() < 1e-3 * o.mean.abs() + 4.0 * o.se_mean.unwrap(),
            "{key} mean {} vs {}",
            e.mean,
            o.mean
        );
        assert!((e.std / o.std - 1.0).abs() < 0.03, "{key} std {} vs {}", e.std, o.std);
    }
}

/// Where the model is nearly additive (small CoV), S_i ≈ Var(f | only x_i random)/Var(f).
#[test]
fn sobol_first_order_matches_one_at_a_time_variances_at_small_cov() {
    let cov = 0.03;
    let spec = all_cov(cov, 4000);
    let sobol = SobolPlan::new(&spec, 4000).unwrap().run(2).unwrap();
    let total_var = |s: &RunSpec, key: &str| s.run(2).unwrap().moments(key).map(|m| m.std() * m.std()).unwrap();
    for key in ["omega_1", "omega_2", "omega_3", "omega_4", "body", "rear_tyre_load"] {
        let v_all = total_var(&all_cov(cov, 8000), key);
        for p in Param::ALL {
            let mut one = all_cov(0.0, 8000);
            let specs = {
                let mut s = *one.uncertainty.specs();
                s[p.index()].cov = cov;
                s
            };
            one.uncertainty = halfcar::montecarlo::Uncertainty::new(specs).unwrap();
            let oat = total_var(&one, key) / v_all;
            let s = sobol.outputs[key].first_order[p.key()];
            let st = sobol.outputs[key].total[p.key()];
            assert!((s - oat).abs() < 0.05, "{key} {}: S = {s:.3}, one-at-a-time {oat:.3}", p.key());
            assert!((st - oat).abs() < 0.05, "{key} {}: S_T = {st:.3}, one-at-a-time {oat:.3}", p.key());
        }
    }
}

/// Every Monte-Carlo sample that falls inside the box lies within the bounds.
#[test]
fn interval_bounds_contain_the_monte_carlo_samples_inside_the_box() {
    let spec = all_cov(0.1, 3000);
    let k = 1.5;
    let bx = IntervalBox::from_sigma(&spec, k).unwrap();
    let r = interval(&spec, &bx, 2).unwrap();
    let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
    let mut inside = 0;
    let mut row = vec![0.0; keys.len()];
    for i in 0..spec.samples {
        let (p, _) = spec.uncertainty.draw(spec.seed, i).unwrap();
        let in_box = Param::ALL.iter().all(|q| {
            let s = spec.uncertainty.spec(*q);
            (p.get(*q) - s.mean).abs() <= k * s.cov * s.mean
        });
        if !in_box {
            continue;
        }
        inside += 1;
        evaluate(&p, &spec, &mut row).unwrap();
        for (c, key) in keys.iter().enumerate() {
            let b = &r.outputs[key];
            let tol = 1e-12 * b.bound_upper.abs();
            assert!(
                row[c] >= b.bound_lower - tol && row[c] <= b.bound_upper + tol,
                "{key}: sample {i} = {} outside [{}, {}]",
                row[c],
                b.bound_lower,
                b.bound_upper
            );
        }
    }
    assert!(inside > 20, "only {inside} samples inside the box");
}

#[test]
fn interval_rejects_a_box_reaching_zero() {
    let spec = all_cov(0.3, 10);
    let e = IntervalBox::from_sigma(&spec, 4.0).unwrap_err();
    assert!(e.field().starts_with("interval."), "{e}");
}

/// The outputs estimated apart (threads here, the page's workers through
/// `OutputSample::packed`) give exactly `finish`'s numbers.
#[test]
fn sobol_outputs_estimated_apart_equal_finish() {
    let spec = all_cov(0.1, 300);
    let plan = SobolPlan::new(&spec, 300).unwrap();
    let mut acc = SobolAccumulator::new(&plan);
    for b in (0..plan.n_batches()).rev() {
        acc.add(plan.run_batch(b).unwrap()).unwrap();
    }
    let whole = acc.finish().unwrap();
    for threads in [1, 2, 3] {
        assert_eq!(acc.finish_threads(threads).unwrap(), whole, "{threads} threads");
    }
    let keys = acc.keys();
    assert_eq!(keys.len(), whole.outputs.len());
    for (c, key) in keys.iter().enumerate() {
        let sample = acc.output_sample(c).unwrap();
        let packed = sample.packed();
        assert_eq!(packed.len(), 300 * 14);
        let back = OutputSample::from_packed(&packed, sample.seed).unwrap();
        assert_eq!(back, sample);
        assert_eq!(OutputIndices::estimate(&back), whole.outputs[key], "{key}");
    }
    assert!(acc.output_sample(keys.len()).is_err(), "a column past the outputs");
    assert!(OutputSample::from_packed(&[1.0; 13], 0).is_err(), "not 14 columns");
    assert!(OutputSample::from_packed(&[], 0).is_err());
    // Not every batch in: no sample yet.
    let partial = SobolAccumulator::new(&plan);
    assert!(partial.output_sample(0).is_err());
}
