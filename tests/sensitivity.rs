//! Sensitivity, perturbation and interval analyses on the half car, against
//! independent references: analytic eigenvalue derivatives, Monte Carlo,
//! and the one-at-a-time variances of the paper's study.
#![cfg(not(target_arch = "wasm32"))]

use halfcar::config::Config;
use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::montecarlo::{evaluate, outputs, RunSpec};
use halfcar::params::{Param, ParamValues};
use halfcar::sensitivity::{fosm, interval, IntervalBox, SobolAccumulator, SobolBatch, SobolPlan};
use halfcar::stats::Moments;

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

/// The batched, shifted, merged moments give the estimators written out
/// directly over the whole design (f(A), f(B), f(A_B⁽ⁱ⁾) from `evaluate`):
/// V the variance of the 2N values f(A) ∪ f(B), Sᵢ = (1/N) Σ (f(B) − f₀)(f(A_B⁽ⁱ⁾) − f(A))/V,
/// S_Ti = (1/2N) Σ (f(A) − f(A_B⁽ⁱ⁾))²/V.
#[test]
fn sobol_batches_give_the_estimators_over_the_whole_design() {
    let n = 230; // five batches, the last one short
    let spec = all_cov(0.1, n);
    let plan = SobolPlan::new(&spec, n).unwrap();
    let r = plan.run(2).unwrap();
    let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
    let n_out = keys.len();
    let (mut fa, mut fb) = (vec![vec![0.0; n_out]; n as usize], vec![vec![0.0; n_out]; n as usize]);
    let mut fab = vec![vec![vec![0.0; n_out]; n as usize]; 12];
    for j in 0..n as usize {
        let [a, b] = plan.rows(j as u64).unwrap();
        evaluate(&a, &spec, &mut fa[j]).unwrap();
        evaluate(&b, &spec, &mut fb[j]).unwrap();
        for p in Param::ALL {
            evaluate(&a.with(p, b.get(p)).unwrap(), &spec, &mut fab[p.index()][j]).unwrap();
        }
    }
    for (c, key) in keys.iter().enumerate() {
        let mut m = Moments::default();
        for j in 0..n as usize {
            m.push(fa[j][c]);
            m.push(fb[j][c]);
        }
        let (v, f0) = (m.std() * m.std(), m.mean());
        let o = &r.outputs[key];
        assert!((o.variance - v).abs() <= 1e-12 * v, "{key}: V {} vs {v}", o.variance);
        for p in Param::ALL {
            let i = p.index();
            let s: f64 =
                (0..n as usize).map(|j| (fb[j][c] - f0) * (fab[i][j][c] - fa[j][c])).sum::<f64>() / n as f64 / v;
            let st: f64 =
                (0..n as usize).map(|j| (fa[j][c] - fab[i][j][c]).powi(2)).sum::<f64>() / (2.0 * n as f64) / v;
            assert!(
                (o.first_order[p.key()] - s).abs() < 1e-12,
                "{key} S_{}: {} vs {s}",
                p.key(),
                o.first_order[p.key()]
            );
            assert!((o.total[p.key()] - st).abs() < 1e-12, "{key} S_T{}: {} vs {st}", p.key(), o.total[p.key()]);
            for ci in [o.first_order_ci[p.key()], o.total_ci[p.key()]] {
                assert!(ci[0].is_finite() && ci[0] <= ci[1], "{key} {}: {ci:?}", p.key());
            }
        }
    }
}

/// Bit-identical for any thread count and any order in which the batches
/// arrive (they are merged in batch order); wrong batches are refused.
#[test]
fn sobol_result_is_the_same_for_any_thread_count_and_batch_order() {
    let spec = all_cov(0.1, 420);
    let plan = SobolPlan::new(&spec, 420).unwrap();
    let whole = plan.run(1).unwrap();
    for threads in [2, 3] {
        assert_eq!(plan.run(threads).unwrap(), whole, "{threads} threads");
    }
    let batches: Vec<SobolBatch> = (0..plan.n_batches()).map(|b| plan.run_batch(b).unwrap()).collect();
    // Reversed, and interleaved from both ends.
    let orders: [Vec<usize>; 2] = [
        (0..batches.len()).rev().collect(),
        (0..batches.len()).map(|i| if i % 2 == 0 { i / 2 } else { batches.len() - 1 - i / 2 }).collect(),
    ];
    for order in orders {
        let mut acc = SobolAccumulator::new(&plan);
        for (k, &b) in order.iter().enumerate() {
            assert!(acc.finish().is_err(), "not every batch in");
            acc.add(batches[b].clone()).unwrap();
            assert_eq!(acc.done(), k + 1);
        }
        assert_eq!(acc.finish().unwrap(), whole, "order {order:?}");
        assert!(acc.add(batches[0].clone()).is_err(), "a batch twice");
    }
    let mut acc = SobolAccumulator::new(&plan);
    let mut bad = batches[1].clone();
    bad.values.pop();
    assert!(acc.add(bad).is_err(), "short values");
    let mut bad = batches[1].clone();
    bad.index = plan.n_batches();
    assert!(acc.add(bad).is_err(), "an index past the run");
    let mut bad = batches[1].clone();
    bad.values[0] = 49.0; // the first output's row count
    assert!(acc.add(bad).is_err(), "moments that do not count the batch's rows");
    let mut bad = batches[1].clone();
    bad.values[5] = f64::NAN;
    assert!(acc.add(bad).is_err(), "NaN");
    assert!(acc.moments(0).is_err(), "no moments before every batch is in");
}

/// Below the N at which the intervals' coverage was checked, a result says
/// that its intervals may be too narrow, and the report shows the note; from
/// that N on, none. (With one random parameter, S = S_T = 1 exactly: at N = 5
/// the intervals of most seeds exclude it, which is what the note is for.)
/// A normal moved by its cut-off at 0 is named as in a run's warnings.
#[test]
fn a_sobol_result_says_when_its_intervals_or_its_inputs_are_not_what_they_seem() {
    use halfcar::sensitivity::SOBOL_CHECKED_BASE;
    let spec = all_cov(0.1, 50);
    let small = SobolPlan::new(&spec, 50).unwrap().run(1).unwrap();
    assert_eq!(small.warnings.len(), 1, "{:?}", small.warnings);
    assert!(
        small.warnings[0].starts_with("with N = 50 the 95 % intervals may be much too narrow"),
        "{}",
        small.warnings[0]
    );
    let json = serde_json::to_value(&small).unwrap();
    assert_eq!(json["warnings"][0], small.warnings[0].as_str());
    let report = halfcar::report::SobolReport::from_result(&small).unwrap();
    assert_eq!(report.warnings, small.warnings);
    // One random parameter: every index of an output that varies is 1; at N = 5 most intervals miss it.
    let one: RunSpec =
        halfcar::config::Config::from_json(r#"{"parameters":{"ms":{"cov":0.1}}}"#).unwrap().to_spec().unwrap();
    let mut missed = 0;
    for seed in 1..=20 {
        let r = SobolPlan::new(&RunSpec { seed, ..one.clone() }, 5).unwrap().run(1).unwrap();
        let [lo, hi] = r.outputs["omega_1"].total_ci["ms"];
        missed += usize::from(!(lo <= 1.0 && 1.0 <= hi));
    }
    println!("N = 5: {missed} of 20 intervals miss S_T = 1");
    assert!(missed >= 5, "a 95 % interval would miss about 1 of 20; {missed} missed");
    let checked = SobolPlan::new(&spec, SOBOL_CHECKED_BASE).unwrap().run(2).unwrap();
    assert!(checked.warnings.is_empty() && serde_json::to_value(&checked).unwrap().get("warnings").is_none());
    // A normal moved by its cut-off at 0 is named here too, as in a run, before the N note.
    let wide: RunSpec =
        halfcar::config::Config::from_json(r#"{"parameters":{"ms":{"cov":0.6}}}"#).unwrap().to_spec().unwrap();
    let w = SobolPlan::new(&wide, 50).unwrap().run(1).unwrap().warnings;
    assert_eq!(w.len(), 2, "{w:?}");
    assert_eq!(w[0], wide.warnings()[0]);
    assert!(
        w[0].starts_with("parameters.ms: its normal distribution with CoV 0.6 is cut off at 0")
            && w[1].starts_with("with N = 50")
    );
}
