use super::*;
use crate::catalogue::COLUMNS;

/// The redraw limit is never what stops a valid run (issue 28): the
/// chance that a draw is ≤ 0, Φ(−1/CoV), grows with the CoV and stays
/// below Φ(−1) = 0.15866 for every CoV the config accepts (< 1), so
/// MAX_REDRAWS + 1 failures in a row have log10 probability
/// 10 001·log10(0.15866) = −7996.3 per parameter and sample, and
/// −7988.2 for 12 parameters × 10⁷ samples (the union bound).
#[test]
fn redraws_never_run_out() {
    use crate::inputs::normal::cdf;
    let largest_cov = 1.0 - f64::EPSILON / 2.0; // the largest double below 1
    assert!(Uncertainty::table1_with_cov(largest_cov).is_ok());
    let p = cdf(-1.0 / largest_cov);
    assert!(p < 0.15866 && cdf(-1.0 / 0.99) < p && cdf(-1.0 / 0.5) < cdf(-1.0 / 0.99), "{p}");
    let per_parameter = f64::from(MAX_REDRAWS + 1) * p.log10();
    assert!(per_parameter < -7992.0, "{per_parameter}");
    let run = per_parameter + (N_PARAMS as f64 * MAX_SAMPLES as f64).log10();
    assert!(run < -7984.0, "{run}");
    assert!(Uncertainty::table1_with_cov(1.0).is_err());
}

fn spec(n: f64, samples: u64) -> RunSpec {
    RunSpec {
        uncertainty: Uncertainty::table1_with_cov(n).unwrap(),
        road: Road::default(),
        seat: Seat::default(),
        band: Band::iso2631(),
        method: Method::Modal,
        samples,
        seed: 7,
        sampling: Scheme::Random,
        target: None,
        limits: Default::default(),
    }
}

/// The quantities' columns tile the output row in table order, the
/// exact-only ones last, and the descriptions match the counts.
#[test]
fn the_column_table_tiles_the_outputs() {
    let mut next = 0;
    for (q, width, _) in COLUMNS {
        assert_eq!(q.columns(), next..next + width, "{q:?}");
        next += width;
    }
    assert_eq!(next, n_outputs(Method::Exact));
    assert_eq!(Quantity::OmegaDamped.columns().start, n_outputs(Method::Modal));
    for method in [Method::Modal, Method::Exact] {
        let infos = outputs(method);
        assert_eq!(infos.len(), n_outputs(method));
        let keys: std::collections::BTreeSet<_> = infos.iter().map(|o| o.key.as_str()).collect();
        assert_eq!(keys.len(), infos.len(), "keys are unique");
    }
    assert_eq!(outputs(Method::Exact)[Quantity::MeanSquare.columns().start].key, "body");
    assert_eq!(outputs(Method::Exact)[Quantity::ZetaExact.columns().end - 1].key, "zeta_exact_4");
}

#[test]
fn a_sample_depends_only_on_seed_and_index() {
    let u = Uncertainty::table1_with_cov(0.1).unwrap();
    assert_eq!(u.draw(1, 5).unwrap(), u.draw(1, 5).unwrap());
    assert_ne!(u.draw(1, 5).unwrap().0, u.draw(1, 6).unwrap().0);
    assert_ne!(u.draw(1, 5).unwrap().0, u.draw(2, 5).unwrap().0);
}

/// A batch holds its samples' outputs column by column, and the
/// accumulator keeps each output's values in sample order.
#[test]
fn batches_are_column_major() {
    let s = spec(0.1, BATCH_SIZE as u64 + 7);
    let b = s.run_batch(1).unwrap();
    let n_out = s.n_outputs();
    assert_eq!((b.count, b.values.len()), (7, 7 * n_out));
    for k in 0..b.count {
        let (p, _) = s.uncertainty.draw(s.seed, (BATCH_SIZE + k) as u64).unwrap();
        let mut row = vec![0.0; n_out];
        evaluate(&p, &s, &mut row).unwrap();
        for (c, x) in row.iter().enumerate() {
            assert_eq!(b.values[c * b.count + k].to_bits(), x.to_bits(), "sample {k} output {c}");
        }
    }
    let acc = s.run(1).unwrap();
    let key = &acc.keys()[3];
    assert_eq!(acc.kept(key).unwrap()[BATCH_SIZE + 2].to_bits(), b.values[3 * b.count + 2].to_bits());
}

/// Batches past the keep cap carry moments only, and the run merges to
/// the same bits as reducing every sample's values on the merging side
/// (what the merge did before batches were reduced where computed), to
/// rounding the same as pushing each value one at a time, with the same
/// exceedance counts as counting the values.
#[test]
fn batches_reduced_where_computed_merge_as_their_values() {
    let mut s = spec(0.1, (KEEP_CAP + BATCH_SIZE + 500) as u64);
    let (ms_key, rms_key) =
        (outputs(s.method)[Quantity::MeanSquare.columns().start].key.clone(), rms_outputs()[1].key.clone());
    let n_out = s.n_outputs();
    let ms = Quantity::MeanSquare.columns();
    // Every sample's row, recomputed here.
    let rows: Vec<Vec<f64>> = (0..s.samples)
        .map(|i| {
            let (p, _) = s.uncertainty.draw(s.seed, i).unwrap();
            let mut row = vec![0.0; n_out];
            evaluate(&p, &s, &mut row).unwrap();
            row
        })
        .collect();
    let col = |c: usize| rows.iter().map(move |r| r[c]);
    let median = |c: usize, f: &dyn Fn(f64) -> f64| {
        let mut v: Vec<f64> = col(c).map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let root = |x: f64| x.max(0.0).sqrt();
    s.limits.insert(ms_key.clone(), median(ms.start, &|x| x));
    s.limits.insert(rms_key.clone(), median(ms.start + 1, &root));

    assert!(keeps_values(KEEP_CAP / BATCH_SIZE - 1) && !keeps_values(KEEP_CAP / BATCH_SIZE));
    let b = s.run_batch(KEEP_CAP / BATCH_SIZE).unwrap();
    assert!(b.values.is_empty());
    assert_eq!((b.moments.len(), b.exceedances.len()), (n_out + N_RESPONSES, 2));
    assert_eq!(s.run_batch(KEEP_CAP / BATCH_SIZE - 1).unwrap().values.len(), BATCH_SIZE * n_out);

    let acc = s.run(2).unwrap();
    let summary = acc.summary(s.seed);
    for c in 0..n_out {
        // The old merge: each batch's column reduced on the merging side.
        let mut by_batch = Moments::default();
        let mut pushed = Moments::default();
        for chunk in rows.chunks(BATCH_SIZE) {
            by_batch.merge(&Moments::of_values(chunk.iter().map(|r| r[c])));
        }
        col(c).for_each(|x| pushed.push(x));
        let m = acc.moments(&acc.keys()[c]).unwrap();
        assert_eq!(m.to_parts().map(f64::to_bits), by_batch.to_parts().map(f64::to_bits), "column {c}");
        assert!((m.mean() - pushed.mean()).abs() <= 1e-12 * pushed.mean().abs().max(1e-300), "column {c}");
        assert!((m.std() - pushed.std()).abs() <= 1e-10 * pushed.std().max(1e-300), "column {c}");
        if ms.contains(&c) {
            let mut rms = Moments::default();
            for chunk in rows.chunks(BATCH_SIZE) {
                rms.merge(&Moments::of_values(chunk.iter().map(|r| root(r[c]))));
            }
            let out = &summary.rms[&acc.keys()[c]];
            assert_eq!(
                (out.mean.to_bits(), out.std.to_bits()),
                (rms.mean().to_bits(), rms.std().to_bits()),
                "r.m.s. {c}"
            );
        }
    }
    let over = |c: usize, f: &dyn Fn(f64) -> f64, t: f64| col(c).filter(|&x| f(x) > t).count() as u64;
    assert_eq!(summary.exceedance[&ms_key].count, over(ms.start, &|x| x, s.limits[&ms_key]));
    assert_eq!(summary.exceedance[&rms_key].count, over(ms.start + 1, &root, s.limits[&rms_key]));
    let kept = acc.kept(&ms_key).unwrap();
    assert_eq!(kept.len(), KEEP_CAP);
    assert!(kept.iter().zip(col(ms.start)).all(|(a, b)| a.to_bits() == b.to_bits()));
}

/// A batch whose moments do not describe its samples is refused.
#[test]
fn a_batch_with_foreign_moments_is_refused() {
    let s = spec(0.1, 2 * BATCH_SIZE as u64);
    let mut acc = Accumulator::new(&s);
    let mut b = s.run_batch(0).unwrap();
    b.moments.pop();
    assert!(acc.add(b).is_err());
    let mut b = s.run_batch(0).unwrap();
    b.moments[3] = Moments::of_values([1.0, 2.0].into_iter());
    assert!(acc.add(b).is_err());
    let mut b = s.run_batch(0).unwrap();
    b.exceedances.push(1);
    assert!(acc.add(b).is_err());
    assert!(acc.add(s.run_batch(0).unwrap()).is_ok());
}

#[test]
fn zero_cov_gives_the_mean_vehicle() {
    let u = Uncertainty::table1_with_cov(0.0).unwrap();
    assert_eq!(u.draw(3, 9).unwrap().0, ParamValues::table1());
}

#[test]
fn draws_have_the_requested_mean_and_cov() {
    let u = Uncertainty::table1_with_cov(0.1).unwrap();
    let mut m = Moments::default();
    for i in 0..20000 {
        m.push(u.draw(11, i).unwrap().0.get(Param::Ks1));
    }
    let mu = Param::Ks1.info().table1;
    // 4 standard errors.
    assert!((m.mean() - mu).abs() < 4.0 * 0.1 * mu / 20000f64.sqrt());
    assert!((m.std() / mu - 0.1).abs() < 4.0 * 0.1 / (2.0 * 20000f64).sqrt());
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let s = spec(0.1, 1100);
    let a = s.run(1).unwrap().summary(s.seed);
    let b = s.run(3).unwrap().summary(s.seed);
    assert_eq!(a, b);
    assert_eq!(a.samples, 1100);
}

/// The cached quantiles and histogram counts (summaries redrawn during a
/// run) equal a fresh computation after every batch, before and after the
/// keep cap stops the kept samples from changing.
#[test]
fn cached_quantiles_and_histograms_equal_fresh_ones() {
    let s = spec(0.1, 6 * BATCH_SIZE as u64);
    let mut acc = Accumulator::new(&s);
    for b in 0..s.n_batches() {
        acc.add(s.run_batch(b).unwrap()).unwrap();
        if b == 3 {
            // Pretend the cap was reached here: the kept samples stop growing.
            for k in acc.kept.iter_mut() {
                k.truncate(2 * BATCH_SIZE);
            }
        }
        let cached = (acc.summary(7), acc.histogram("body", 30).unwrap());
        let again = (acc.summary(7), acc.histogram("body", 30).unwrap());
        assert_eq!(cached, again);
        let fresh = Accumulator { cache: RefCell::default(), ..acc.clone() };
        assert_eq!(cached.0, fresh.summary(7), "batch {b}");
        assert_eq!(cached.1, fresh.histogram("body", 30).unwrap(), "batch {b}");
        let c = acc.keys.iter().position(|k| k == "body").unwrap();
        assert_eq!(cached.0.outputs["body"], Summary::new(&acc.moments[c], &acc.kept[c]));
    }
}

/// Refreshing output by output, then summarising, gives the summary's
/// bits; between refreshes the progress summary keeps the quantiles last
/// computed and recomputes nothing.
#[test]
fn refreshed_outputs_give_the_summary_and_progress_reads_them() {
    let s = spec(0.1, 4 * BATCH_SIZE as u64);
    let mut acc = Accumulator::new(&s);
    acc.add(s.run_batch(0).unwrap()).unwrap();
    let first = acc.progress_summary(7);
    assert_eq!(first, acc.summary(7), "nothing cached yet: computed now");
    let h0 = acc.progress_histogram("body", 30).unwrap();
    for b in 1..s.n_batches() {
        acc.add(s.run_batch(b).unwrap()).unwrap();
    }
    // Not refreshed: the quantiles of the first batch, with their sample count.
    let stale = acc.progress_summary(7);
    assert_eq!(stale.outputs["body"].p50, first.outputs["body"].p50);
    assert_eq!(stale.quantile_samples, BATCH_SIZE as u64);
    assert_eq!(stale.samples, 4 * BATCH_SIZE as u64);
    assert_eq!(stale.outputs["body"].mean, acc.moments("body").unwrap().mean(), "moments are current");
    let h = acc.progress_histogram("body", 30).unwrap();
    assert_eq!(h.counts, h0.counts, "the histogram last computed, of the first batch");
    assert_eq!(h.counts.iter().sum::<u64>(), BATCH_SIZE as u64);
    let keys = acc.keys().to_vec();
    for k in &keys {
        assert!(acc.refresh(k, 30));
    }
    assert!(!acc.refresh("nope", 30));
    let fresh = Accumulator { cache: RefCell::default(), ..acc.clone() };
    assert_eq!(acc.progress_summary(7), fresh.summary(7));
    assert_eq!(acc.summary(7), fresh.summary(7));
    assert_eq!(acc.progress_histogram("body", 30).unwrap(), fresh.histogram("body", 30).unwrap());
    assert_ne!(h, fresh.histogram("body", 30).unwrap(), "the earlier histogram was of fewer samples");
}

/// The r.m.s. statistics against a direct two-pass computation over the
/// square roots of the kept samples (every sample is kept here).
#[test]
fn rms_statistics_are_those_of_the_square_roots() {
    let s = spec(0.1, 2 * BATCH_SIZE as u64 + 300);
    let acc = s.run(2).unwrap();
    let sum = acc.summary(s.seed);
    assert_eq!(sum.rms.len(), N_RESPONSES);
    for r in Response::ALL {
        let key = r.info().key;
        let x: Vec<f64> = acc.kept(key).unwrap().iter().map(|v| v.sqrt()).collect();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let std = (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt();
        let got = &sum.rms[key];
        assert!((got.mean - mean).abs() <= 1e-13 * mean, "{key}: mean {} vs {mean}", got.mean);
        assert!((got.std - std).abs() <= 1e-9 * std, "{key}: std {} vs {std}", got.std);
        let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!((got.min, got.max), (lo, hi), "{key}");
        let ms = &sum.outputs[key];
        assert_eq!([got.p05, got.p50, got.p95], [ms.p05.sqrt(), ms.p50.sqrt(), ms.p95.sqrt()], "{key}");
        // Jensen: (E√X)² ≤ E X.
        assert!(got.mean * got.mean <= ms.mean * (1.0 + 1e-12), "{key}");
    }
}

#[test]
fn out_of_order_batches_merge_identically() {
    let s = spec(0.1, 3 * BATCH_SIZE as u64 + 10);
    let batches: Vec<_> = (0..s.n_batches()).map(|b| s.run_batch(b).unwrap()).collect();
    let mut fwd = Accumulator::new(&s);
    batches.iter().for_each(|b| fwd.add(b.clone()).unwrap());
    let mut rev = Accumulator::new(&s);
    batches.iter().rev().for_each(|b| rev.add(b.clone()).unwrap());
    assert_eq!(fwd.summary(7), rev.summary(7));
    assert!(rev.add(batches[0].clone()).is_err(), "duplicate batch must be rejected");
}

#[test]
fn cov_rules() {
    for bad in [-0.1, 1.0, 1.5, f64::NAN] {
        let mut specs = *Uncertainty::table1_with_cov(0.1).unwrap().specs();
        specs[Param::L1.index()].cov = bad;
        assert_eq!(Uncertainty::new(specs).unwrap_err().field(), "parameters.l1.cov");
    }
}
