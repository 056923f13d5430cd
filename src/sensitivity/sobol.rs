//! Variance-based sensitivity: Sobol first-order (Saltelli 2010) and total
//! (Jansen 1999) indices of every output on a Saltelli design, computed in
//! batches (native threads or the page's workers) and estimated output by
//! output with bootstrap 95 % intervals.

#[cfg(not(target_arch = "wasm32"))]
use super::threads::map_on_threads;
use crate::error::{Error, Result};
use crate::montecarlo::{evaluate, outputs, RunSpec};
use crate::params::{Param, N_PARAMS};
use crate::stats::Moments;
use crate::stream::SampleStreams;
use rand::RngExt;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::collections::BTreeMap;

/// Base samples per Sobol batch.
pub const SOBOL_BATCH: usize = 50;
/// Largest base sample size N (the model is evaluated N·(k + 2) times).
pub const SOBOL_MAX_BASE: u64 = 100_000;
/// Bootstrap resamples for the confidence intervals.
pub const BOOTSTRAP: usize = 200;

/// Saltelli sampling plan: matrices A and B of N rows each (independent
/// draws of the twelve parameters), and A_B⁽ⁱ⁾ = A with column i from B.
/// Row j of A is Monte-Carlo sample j of seed `seed ⊕ A_TAG`, of B of seed
/// `seed ⊕ B_TAG`, so the plan is deterministic from the seed.
#[derive(Debug, Clone)]
pub struct SobolPlan {
    spec: RunSpec,
    base: u64,
}

const A_TAG: u64 = 0x5A17_E111_0000_0001;
const B_TAG: u64 = 0x5A17_E111_0000_0002;

/// Model outputs of one Sobol batch: for each base row j, `2 + k` output
/// vectors (f(A_j), f(B_j), f(A_B⁽¹⁾_j) … f(A_B⁽ᵏ⁾_j)).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct SobolBatch {
    /// Batch number.
    pub index: usize,
    /// Base rows in the batch.
    pub count: usize,
    /// `count × (2 + k) × n_outputs` values.
    pub values: Vec<f64>,
}

impl SobolPlan {
    /// Plan for the config's means and CoVs with `base` rows (N).
    pub fn new(spec: &RunSpec, base: u64) -> Result<Self> {
        super::accepts(spec, super::Analysis::Sobol)?;
        if !(2..=SOBOL_MAX_BASE).contains(&base) {
            return Err(Error::invalid(
                "samples",
                base,
                format!("Sobol base sample size must be from 2 to {SOBOL_MAX_BASE}"),
            ));
        }
        Ok(SobolPlan { spec: spec.clone(), base })
    }

    /// Model evaluations in total: N·(k + 2).
    pub fn evaluations(&self) -> u64 {
        self.base * (N_PARAMS as u64 + 2)
    }

    /// Number of batches.
    pub fn n_batches(&self) -> usize {
        (self.base as usize).div_ceil(SOBOL_BATCH)
    }

    /// Evaluate batch `index`.
    pub fn run_batch(&self, index: usize) -> Result<SobolBatch> {
        if index >= self.n_batches() {
            return Err(Error::invalid("batch", index, format!("must be below {}", self.n_batches())));
        }
        let n_out = outputs(self.spec.method).len();
        let start = index * SOBOL_BATCH;
        let count = SOBOL_BATCH.min(self.base as usize - start);
        let mut values = vec![0.0; count * (N_PARAMS + 2) * n_out];
        let u = &self.spec.uncertainty;
        let s = &self.spec;
        let (streams_a, streams_b) = (SampleStreams::new(s.seed ^ A_TAG), SampleStreams::new(s.seed ^ B_TAG));
        for (r, chunk) in values.chunks_mut((N_PARAMS + 2) * n_out).enumerate() {
            let j = (start + r) as u64;
            let a = u.draw_from(&streams_a, j)?.0;
            let b = u.draw_from(&streams_b, j)?.0;
            let mut rows = chunk.chunks_mut(n_out);
            evaluate(&a, s, rows.next().expect("row"))?;
            evaluate(&b, s, rows.next().expect("row"))?;
            for (p, row) in Param::ALL.iter().zip(rows) {
                let ab = a.with(*p, b.get(*p))?;
                evaluate(&ab, s, row)?;
            }
        }
        Ok(SobolBatch { index, count, values })
    }

    /// Compute every batch on `threads` threads and estimate the indices.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run(&self, threads: usize) -> Result<SobolResult> {
        let mut acc = SobolAccumulator::new(self);
        for b in map_on_threads(self.n_batches(), threads, "Sobol", |b| self.run_batch(b))? {
            acc.add(b)?;
        }
        acc.finish_threads(threads)
    }
}

/// Collects Sobol batches (any order) and estimates the indices.
#[derive(Debug, Clone)]
pub struct SobolAccumulator {
    plan: SobolPlan,
    batches: Vec<Option<SobolBatch>>,
}

impl SobolAccumulator {
    /// Empty accumulator for `plan`.
    pub fn new(plan: &SobolPlan) -> Self {
        SobolAccumulator { plan: plan.clone(), batches: vec![None; plan.n_batches()] }
    }

    /// Add a batch.
    pub fn add(&mut self, b: SobolBatch) -> Result<()> {
        let n_out = outputs(self.plan.spec.method).len();
        let expected = SOBOL_BATCH.min(self.plan.base as usize - (b.index * SOBOL_BATCH).min(self.plan.base as usize));
        match self.batches.get_mut(b.index) {
            Some(slot @ None) if b.count == expected && b.values.len() == b.count * (N_PARAMS + 2) * n_out => {
                *slot = Some(b);
                Ok(())
            }
            Some(Some(_)) => Err(Error::invalid("batch", b.index, "was already added")),
            _ => Err(Error::invalid("batch", b.index, "does not belong to this Sobol run")),
        }
    }

    /// Batches added so far.
    pub fn done(&self) -> usize {
        self.batches.iter().filter(|b| b.is_some()).count()
    }

    /// Base sample size N.
    pub fn base_samples(&self) -> u64 {
        self.plan.base
    }

    /// Model evaluations, N·(k + 2).
    pub fn evaluations(&self) -> u64 {
        self.plan.evaluations()
    }

    /// Output keys in column order.
    pub fn keys(&self) -> Vec<String> {
        outputs(self.plan.spec.method).into_iter().map(|o| o.key).collect()
    }

    /// The model outputs of output column `c` over the N base rows, with the
    /// seed of its bootstrap: what [`OutputIndices::estimate`] needs, so that
    /// the outputs can be estimated apart (on threads, or in the page's workers).
    pub fn output_sample(&self, c: usize) -> Result<OutputSample> {
        let n_out = outputs(self.plan.spec.method).len();
        if c >= n_out {
            return Err(Error::invalid("output column", c, format!("must be below {n_out}")));
        }
        let stride = (N_PARAMS + 2) * n_out;
        let mut rows: Vec<&[f64]> = Vec::with_capacity(self.plan.base as usize);
        for b in &self.batches {
            let b = b.as_ref().ok_or_else(|| Error::internal("Sobol", "not every batch has been computed"))?;
            rows.extend(b.values.chunks(stride));
        }
        Ok(OutputSample {
            fa: rows.iter().map(|r| r[c]).collect(),
            fb: rows.iter().map(|r| r[n_out + c]).collect(),
            fab: (0..N_PARAMS).map(|i| rows.iter().map(|r| r[(2 + i) * n_out + c]).collect()).collect(),
            seed: bootstrap_seed(self.plan.spec.seed, c),
        })
    }

    /// The result from every output's indices (in any order).
    pub fn result(&self, outputs: BTreeMap<String, OutputIndices>) -> SobolResult {
        SobolResult { base_samples: self.plan.base, evaluations: self.plan.evaluations(), outputs }
    }

    /// Estimate first-order (Saltelli 2010) and total (Jansen 1999) indices
    /// with bootstrap 95 % intervals, for every output.
    pub fn finish(&self) -> Result<SobolResult> {
        let mut out = BTreeMap::new();
        for (c, key) in self.keys().into_iter().enumerate() {
            out.insert(key, OutputIndices::estimate(&self.output_sample(c)?));
        }
        Ok(self.result(out))
    }

    /// [`SobolAccumulator::finish`] with the outputs shared among `threads`
    /// native threads (the bootstrap is most of a Sobol run's time). The
    /// result does not depend on `threads`.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn finish_threads(&self, threads: usize) -> Result<SobolResult> {
        let keys = self.keys();
        let est =
            map_on_threads(keys.len(), threads, "Sobol", |c| Ok(OutputIndices::estimate(&self.output_sample(c)?)))?;
        Ok(self.result(keys.into_iter().zip(est).collect()))
    }
}

/// Seed of output column `c`'s bootstrap resamples.
pub fn bootstrap_seed(run_seed: u64, c: usize) -> u64 {
    run_seed ^ c as u64
}

/// One output's model values on the Saltelli design: `f(A)`, `f(B)` and
/// `f(A_B⁽ⁱ⁾)` for each parameter i, over the N base rows, and the seed of
/// its bootstrap resamples.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSample {
    /// f(A), N values.
    pub fa: Vec<f64>,
    /// f(B), N values.
    pub fb: Vec<f64>,
    /// f(A_B⁽ⁱ⁾), one vector of N values per parameter.
    pub fab: Vec<Vec<f64>>,
    /// Seed of the bootstrap resamples ([`bootstrap_seed`]).
    pub seed: u64,
}

impl OutputSample {
    /// `f(A), f(B), f(A_B⁽¹⁾) … f(A_B⁽¹²⁾)`, N values each, one after the
    /// other: the layout the page hands to a worker.
    pub fn packed(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.fa.len() * (N_PARAMS + 2));
        v.extend_from_slice(&self.fa);
        v.extend_from_slice(&self.fb);
        for f in &self.fab {
            v.extend_from_slice(f);
        }
        v
    }

    /// The inverse of [`OutputSample::packed`]; the length must be a
    /// positive multiple of 14.
    pub fn from_packed(data: &[f64], seed: u64) -> Result<Self> {
        let k = N_PARAMS + 2;
        if data.is_empty() || !data.len().is_multiple_of(k) {
            return Err(Error::invalid("Sobol output sample", data.len(), format!("must hold {k} × N values")));
        }
        let n = data.len() / k;
        let mut cols = data.chunks_exact(n).map(<[f64]>::to_vec);
        let fa = cols.next().expect("14 columns");
        let fb = cols.next().expect("14 columns");
        Ok(OutputSample { fa, fb, fab: cols.collect(), seed })
    }
}

/// Sobol indices of every output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolResult {
    /// Base sample size N.
    pub base_samples: u64,
    /// Model evaluations, N·(k + 2).
    pub evaluations: u64,
    /// Per output.
    pub outputs: BTreeMap<String, OutputIndices>,
}

/// Indices of one output with respect to each parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputIndices {
    /// First-order indices S_i.
    pub first_order: BTreeMap<&'static str, f64>,
    /// Total indices S_Ti.
    pub total: BTreeMap<&'static str, f64>,
    /// Bootstrap 95 % percentile intervals of S_i.
    pub first_order_ci: BTreeMap<&'static str, [f64; 2]>,
    /// Bootstrap 95 % percentile intervals of S_Ti.
    pub total_ci: BTreeMap<&'static str, [f64; 2]>,
    /// Total variance of the output (0: the output does not vary, indices are 0).
    pub variance: f64,
}

/// First-order and total indices from model outputs on A, B and A_B⁽ⁱ⁾
/// rows `idx`: `V = Var(f(A) ∪ f(B))`,
/// `S_i = (1/N) Σ (f(B) − f̄)(f(A_B⁽ⁱ⁾) − f(A)) / V` (Saltelli et al. 2010, eq. b, centred),
/// `S_Ti = (1/2N) Σ (f(A) − f(A_B⁽ⁱ⁾))² / V` (Jansen 1999).
pub fn sobol_estimates(fa: &[f64], fb: &[f64], fab: &[Vec<f64>], idx: &[usize]) -> (f64, Vec<f64>, Vec<f64>) {
    let mut m = Moments::default();
    for &j in idx {
        m.push(fa[j]);
        m.push(fb[j]);
    }
    let v = m.std() * m.std();
    // Centring f(B) leaves the estimator's expectation unchanged (E[f(A_B) − f(A)] = 0)
    // and removes the variance that a large mean adds (ω₃ ≈ 29 ± 2 rad/s).
    let f0 = m.mean();
    let n = idx.len() as f64;
    let k = fab.len();
    if !(v > 0.0) {
        return (0.0, vec![0.0; k], vec![0.0; k]);
    }
    let mut s = vec![0.0; k];
    let mut st = vec![0.0; k];
    for i in 0..k {
        let (mut a, mut b) = (0.0, 0.0);
        for &j in idx {
            a += (fb[j] - f0) * (fab[i][j] - fa[j]);
            let d = fa[j] - fab[i][j];
            b += d * d;
        }
        s[i] = a / n / v;
        st[i] = b / (2.0 * n) / v;
    }
    (v, s, st)
}

impl OutputIndices {
    /// The indices of one output and their bootstrap intervals
    /// ([`BOOTSTRAP`] resamples of the N rows, with replacement).
    pub fn estimate(sample: &OutputSample) -> Self {
        let (fa, fb, fab, seed) = (&sample.fa[..], &sample.fb[..], &sample.fab[..], sample.seed);
        let n = fa.len();
        let all: Vec<usize> = (0..n).collect();
        let (v, s, st) = sobol_estimates(fa, fb, fab, &all);
        let k = fab.len();
        let mut boot_s = vec![Vec::with_capacity(BOOTSTRAP); k];
        let mut boot_st = vec![Vec::with_capacity(BOOTSTRAP); k];
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xB007_57A9);
        let mut idx = vec![0usize; n];
        for _ in 0..BOOTSTRAP {
            for x in idx.iter_mut() {
                *x = (rng.random::<u64>() % n as u64) as usize;
            }
            let (_, bs, bst) = sobol_estimates(fa, fb, fab, &idx);
            for i in 0..k {
                boot_s[i].push(bs[i]);
                boot_st[i].push(bst[i]);
            }
        }
        let ci = |mut xs: Vec<f64>| {
            xs.sort_by(f64::total_cmp);
            [crate::stats::quantile_sorted(&xs, 0.025), crate::stats::quantile_sorted(&xs, 0.975)]
        };
        let keys = Param::ALL.map(|p| p.key());
        OutputIndices {
            first_order: keys.iter().zip(&s).map(|(k, x)| (*k, *x)).collect(),
            total: keys.iter().zip(&st).map(|(k, x)| (*k, *x)).collect(),
            first_order_ci: keys.iter().zip(boot_s).map(|(k, x)| (*k, ci(x))).collect(),
            total_ci: keys.iter().zip(boot_st).map(|(k, x)| (*k, ci(x))).collect(),
            variance: v,
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// Ishigami function (a = 7, b = 0.1) on [−π, π]³, known indices:
    /// S = (0.3139, 0.4424, 0), S_T = (0.5576, 0.4424, 0.2437).
    #[test]
    fn estimators_recover_the_ishigami_indices() {
        let f = |x: &[f64; 3]| libm::sin(x[0]) + 7.0 * libm::sin(x[1]).powi(2) + 0.1 * x[2].powi(4) * libm::sin(x[0]);
        let n = 20_000;
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let pi = std::f64::consts::PI;
        let mut draw = || -> [f64; 3] { std::array::from_fn(|_| -pi + 2.0 * pi * rng.random::<f64>()) };
        let a: Vec<[f64; 3]> = (0..n).map(|_| draw()).collect();
        let b: Vec<[f64; 3]> = (0..n).map(|_| draw()).collect();
        let fa: Vec<f64> = a.iter().map(f).collect();
        let fb: Vec<f64> = b.iter().map(f).collect();
        let fab: Vec<Vec<f64>> = (0..3)
            .map(|i| {
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| {
                        let mut z = *x;
                        z[i] = y[i];
                        f(&z)
                    })
                    .collect()
            })
            .collect();
        let idx: Vec<usize> = (0..n).collect();
        let (v, s, st) = sobol_estimates(&fa, &fb, &fab, &idx);
        // V = a²/8 + b π⁴/5 + b² π⁸/18 + 1/2.
        let v_exact = 49.0 / 8.0 + 0.1 * pi.powi(4) / 5.0 + 0.01 * pi.powi(8) / 18.0 + 0.5;
        assert!((v / v_exact - 1.0).abs() < 0.03, "V {v} vs {v_exact}");
        let (s_exact, st_exact) = ([0.3139, 0.4424, 0.0], [0.5576, 0.4424, 0.2437]);
        for i in 0..3 {
            assert!((s[i] - s_exact[i]).abs() < 0.03, "S{} {} vs {}", i + 1, s[i], s_exact[i]);
            assert!((st[i] - st_exact[i]).abs() < 0.03, "ST{} {} vs {}", i + 1, st[i], st_exact[i]);
        }
    }
}
