//! Variance-based sensitivity: Sobol first-order (Saltelli 2010) and total
//! (Jansen 1999) indices of every output on a Saltelli design, with
//! asymptotic 95 % intervals by the delta method.
//!
//! Each batch of base rows is reduced where it is computed (a native thread,
//! a page worker) to the means and centred co-moments of the estimators' row
//! terms ([`SaltelliMoments`]); the batches are merged in batch order (Chan,
//! Golub & LeVeque 1979), so the cost is linear in N, the memory does not grow
//! with N, and the numbers are the same for any thread or worker count and
//! any arrival order.

#[cfg(not(target_arch = "wasm32"))]
use super::threads::map_on_threads;
use crate::error::{Error, Result};
use crate::montecarlo::{evaluate, outputs, RunSpec};
use crate::params::{Param, N_PARAMS};
use crate::stream::SampleStreams;
use serde::Serialize;
use std::collections::BTreeMap;

/// Base samples per Sobol batch.
pub const SOBOL_BATCH: usize = 50;
/// Largest base sample size N (the model is evaluated N·(k + 2) times).
pub const SOBOL_MAX_BASE: u64 = 100_000;

/// The smallest N at which the intervals' coverage was checked (tests/coverage.rs,
/// docs/validation.md §10); below it a result says that its intervals may be too narrow.
pub const SOBOL_CHECKED_BASE: u64 = 1000;
/// z₀.₉₇₅ = Φ⁻¹(0.975), the half-width of the 95 % intervals in standard
/// errors (`python3 -c "from scipy.stats import norm; print(repr(norm.ppf(0.975)))"`).
pub const Z_95: f64 = 1.959963984540054;

/// Saltelli sampling plan: matrices A and B of N rows each (independent
/// draws of the twelve parameters), and A_B⁽ⁱ⁾ = A with column i from B.
/// Rows j of A and B read streams 2j and 2j + 1 of one key, that of seed
/// `seed ⊕ SOBOL_TAG`, so the plan is deterministic from the seed, and the
/// plans of two seeds share no stream (with one tag per matrix, `seed ⊕ A_TAG`
/// and `seed ⊕ B_TAG`, the B of seed s was the A of seed s ⊕ 3: runs of
/// seeds 1 and 2 shared a matrix).
#[derive(Debug, Clone)]
pub struct SobolPlan {
    spec: RunSpec,
    base: u64,
}

const SOBOL_TAG: u64 = 0x5A17_E111_0000_0000;

/// The key of a plan's streams and the stream numbers of base row j in A and in B.
fn plan_streams(seed: u64) -> SampleStreams {
    SampleStreams::new(seed ^ SOBOL_TAG)
}
const fn a_stream(j: u64) -> u64 {
    2 * j
}
const fn b_stream(j: u64) -> u64 {
    2 * j + 1
}

/// One Sobol batch, reduced: for each output (in [`outputs`] order) the
/// [`SaltelliMoments`] of the batch's base rows, packed
/// ([`SaltelliMoments::pack`], [`SaltelliMoments::packed_len`] values each).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct SobolBatch {
    /// Batch number.
    pub index: usize,
    /// Base rows in the batch.
    pub count: usize,
    /// `n_outputs × SaltelliMoments::packed_len(k)` values.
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

    /// Base row j of A and of B (the parameters of f(A_j) and f(B_j); row j
    /// of A_B⁽ⁱ⁾ is A_j with parameter i from B_j).
    pub fn rows(&self, j: u64) -> Result<[crate::params::ParamValues; 2]> {
        let u = &self.spec.uncertainty;
        let streams = plan_streams(self.spec.seed);
        Ok([u.draw_from(&streams, a_stream(j))?.0, u.draw_from(&streams, b_stream(j))?.0])
    }

    /// Evaluate batch `index` (f(A_j), f(B_j), f(A_B⁽ⁱ⁾_j) of its rows) and
    /// reduce it to each output's [`SaltelliMoments`], shifted by that
    /// output's f(A₀) (base row 0 of A: the same shift in every batch, and
    /// within a few standard deviations of the mean, which keeps the raw
    /// second moments of the row terms well conditioned).
    pub fn run_batch(&self, index: usize) -> Result<SobolBatch> {
        if index >= self.n_batches() {
            return Err(Error::invalid("batch", index, format!("must be below {}", self.n_batches())));
        }
        let n_out = outputs(self.spec.method).len();
        let start = index * SOBOL_BATCH;
        let count = SOBOL_BATCH.min(self.base as usize - start);
        let width = N_PARAMS + 2;
        let mut raw = vec![0.0; count * width * n_out];
        let u = &self.spec.uncertainty;
        let s = &self.spec;
        let streams = plan_streams(s.seed);
        let mut shift = vec![0.0; n_out];
        evaluate(&u.draw_from(&streams, a_stream(0))?.0, s, &mut shift)?;
        for (r, chunk) in raw.chunks_mut(width * n_out).enumerate() {
            let j = (start + r) as u64;
            let a = u.draw_from(&streams, a_stream(j))?.0;
            let b = u.draw_from(&streams, b_stream(j))?.0;
            let mut rows = chunk.chunks_mut(n_out);
            evaluate(&a, s, rows.next().expect("row"))?;
            evaluate(&b, s, rows.next().expect("row"))?;
            for (p, row) in Param::ALL.iter().zip(rows) {
                let ab = a.with(*p, b.get(*p))?;
                evaluate(&ab, s, row)?;
            }
        }
        // Per output, its `count × 14` values row by row, then the batch's moments.
        let mut values = Vec::with_capacity(n_out * SaltelliMoments::packed_len(N_PARAMS));
        let mut rows = vec![0.0; count * width];
        for (c, &shift) in shift.iter().enumerate() {
            for (dst, src) in rows.iter_mut().zip(raw.iter().skip(c).step_by(n_out)) {
                *dst = *src;
            }
            SaltelliMoments::from_rows(N_PARAMS, &rows, shift)?.pack(&mut values);
        }
        Ok(SobolBatch { index, count, values })
    }

    /// Compute every batch on `threads` threads and estimate the indices.
    /// The batches run in waves of 64 per thread, each wave merged in batch
    /// order as it ends, so that at most one wave of reduced batches is held.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run(&self, threads: usize) -> Result<SobolResult> {
        let mut acc = SobolAccumulator::new(self);
        let n = self.n_batches();
        let wave = 64 * threads.clamp(1, 256);
        let mut first = 0;
        while first < n {
            let len = wave.min(n - first);
            for b in map_on_threads(len, threads, "Sobol", |b| self.run_batch(first + b))? {
                acc.add(b)?;
            }
            first += len;
        }
        acc.finish()
    }
}

/// Collects Sobol batches (any order) and merges them in batch order: a
/// batch that arrives early waits (reduced, a few kB per output) until
/// every batch before it is in.
#[derive(Debug, Clone)]
pub struct SobolAccumulator {
    plan: SobolPlan,
    n_out: usize,
    merged: Vec<SaltelliMoments>,
    next: usize,
    pending: BTreeMap<usize, Vec<SaltelliMoments>>,
}

impl SobolAccumulator {
    /// Empty accumulator for `plan`.
    pub fn new(plan: &SobolPlan) -> Self {
        let n_out = outputs(plan.spec.method).len();
        SobolAccumulator {
            plan: plan.clone(),
            n_out,
            merged: vec![SaltelliMoments::empty(N_PARAMS); n_out],
            next: 0,
            pending: BTreeMap::new(),
        }
    }

    /// Add a batch (checked: its number, row count and length, and each
    /// output's row count).
    pub fn add(&mut self, b: SobolBatch) -> Result<()> {
        if b.index >= self.plan.n_batches() {
            return Err(Error::invalid("batch", b.index, "does not belong to this Sobol run"));
        }
        if b.index < self.next || self.pending.contains_key(&b.index) {
            return Err(Error::invalid("batch", b.index, "was already added"));
        }
        let expected = SOBOL_BATCH.min(self.plan.base as usize - b.index * SOBOL_BATCH);
        let len = SaltelliMoments::packed_len(N_PARAMS);
        if b.count != expected || b.values.len() != self.n_out * len {
            return Err(Error::invalid("batch", b.index, "does not belong to this Sobol run"));
        }
        let mut m = Vec::with_capacity(self.n_out);
        for chunk in b.values.chunks_exact(len) {
            let x = SaltelliMoments::unpack(N_PARAMS, chunk)?;
            if x.n != b.count as u64 {
                return Err(Error::invalid("batch", b.index, "its moments do not count its rows"));
            }
            m.push(x);
        }
        self.pending.insert(b.index, m);
        while let Some(m) = self.pending.remove(&self.next) {
            for (acc, x) in self.merged.iter_mut().zip(&m) {
                acc.merge(x)?;
            }
            self.next += 1;
        }
        Ok(())
    }

    /// Batches added so far.
    pub fn done(&self) -> usize {
        self.next + self.pending.len()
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

    /// The merged moments of output column `c` over the N base rows (once
    /// every batch is in).
    pub fn moments(&self, c: usize) -> Result<&SaltelliMoments> {
        if self.next < self.plan.n_batches() {
            return Err(Error::internal("Sobol", "not every batch has been computed"));
        }
        self.merged.get(c).ok_or_else(|| Error::invalid("output column", c, format!("must be below {}", self.n_out)))
    }

    /// Estimate first-order (Saltelli 2010) and total (Jansen 1999) indices
    /// with delta-method 95 % intervals, for every output (instant: the
    /// sums are already merged).
    pub fn finish(&self) -> Result<SobolResult> {
        let mut out = BTreeMap::new();
        for (c, key) in self.keys().into_iter().enumerate() {
            out.insert(key, OutputIndices::from_moments(self.moments(c)?)?);
        }
        Ok(SobolResult {
            base_samples: self.plan.base,
            evaluations: self.plan.evaluations(),
            outputs: out,
            // The inputs' notes (a normal moved by its cut-off at 0), then the intervals' at small N.
            warnings: self
                .plan
                .spec
                .uncertainty
                .warnings()
                .into_iter()
                .chain(small_n_warning(self.plan.base))
                .collect(),
        })
    }
}

/// Shared row terms: `a, b, a², b²` with `a = f(A) − c`, `b = f(B) − c`.
const NS: usize = 4;
/// Row terms per parameter i: `b·wᵢ, wᵢ, wᵢ²` with `wᵢ = f(A_B⁽ⁱ⁾) − f(A)`.
const NT: usize = 3;

/// Means and centred co-moments of the Saltelli/Jansen estimators' row terms
/// over n base rows of one output: what the indices and their delta-method
/// intervals need ([`SaltelliMoments::estimate`]), mergeable, of a size
/// independent of n.
///
/// Row j gives the shared terms `s = (a, b, a², b²)`, `a = f(A_j) − c`,
/// `b = f(B_j) − c` (c a shift common to every row, which leaves every index
/// unchanged), and for each parameter i `tᵢ = (b·wᵢ, wᵢ, wᵢ²)`,
/// `wᵢ = f(A_B⁽ⁱ⁾_j) − f(A_j)`. Kept: n, the means s̄ and t̄ᵢ, and the
/// co-moments Σ(s − s̄)(s − s̄)ᵀ, Σ(s − s̄)(tᵢ − t̄ᵢ)ᵀ, Σ(tᵢ − t̄ᵢ)(tᵢ − t̄ᵢ)ᵀ
/// (not those between two parameters, which no interval needs).
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliMoments {
    n: u64,
    mean_s: [f64; NS],
    mean_t: Vec<[f64; NT]>,
    c_ss: [[f64; NS]; NS],
    c_st: Vec<[[f64; NT]; NS]>,
    c_tt: Vec<[[f64; NT]; NT]>,
}

/// One output's indices and their standard errors ([`SaltelliMoments::estimate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliEstimates {
    /// Variance of the output, V.
    pub variance: f64,
    /// First-order indices Sᵢ.
    pub first_order: Vec<f64>,
    /// Total indices S_Ti.
    pub total: Vec<f64>,
    /// Delta-method standard errors of Sᵢ.
    pub first_order_se: Vec<f64>,
    /// Delta-method standard errors of S_Ti.
    pub total_se: Vec<f64>,
}

/// The row terms (s, tᵢ) of one row `[f(A), f(B), f(A_B⁽¹⁾) … f(A_B⁽ᵏ⁾)]`.
fn row_terms(row: &[f64], shift: f64, t: &mut [[f64; NT]]) -> [f64; NS] {
    let (a, b) = (row[0] - shift, row[1] - shift);
    for (ti, fab) in t.iter_mut().zip(&row[2..]) {
        let w = fab - row[0];
        *ti = [b * w, w, w * w];
    }
    [a, b, a * a, b * b]
}

// Index loops over the small fixed matrices read as the formulas.
#[allow(clippy::needless_range_loop)]
impl SaltelliMoments {
    /// No rows, k parameters.
    pub fn empty(k: usize) -> Self {
        SaltelliMoments {
            n: 0,
            mean_s: [0.0; NS],
            mean_t: vec![[0.0; NT]; k],
            c_ss: [[0.0; NS]; NS],
            c_st: vec![[[0.0; NT]; NS]; k],
            c_tt: vec![[[0.0; NT]; NT]; k],
        }
    }

    /// Parameters k.
    pub fn k(&self) -> usize {
        self.mean_t.len()
    }

    /// Rows n.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// The moments of `rows`, row after row `[f(A), f(B), f(A_B⁽¹⁾) … f(A_B⁽ᵏ⁾)]`
    /// (k + 2 values each), shifted by `shift` (two passes: means, then
    /// centred products).
    pub fn from_rows(k: usize, rows: &[f64], shift: f64) -> Result<Self> {
        let width = k + 2;
        if rows.is_empty() || !rows.len().is_multiple_of(width) {
            return Err(Error::invalid(
                "Sobol rows",
                rows.len(),
                format!("must hold (k + 2) × n = {width} × n values"),
            ));
        }
        let mut m = Self::empty(k);
        let n = rows.len() / width;
        let mut t = vec![[0.0; NT]; k];
        for row in rows.chunks_exact(width) {
            let s = row_terms(row, shift, &mut t);
            for p in 0..NS {
                m.mean_s[p] += s[p];
            }
            for (mt, ti) in m.mean_t.iter_mut().zip(&t) {
                for q in 0..NT {
                    mt[q] += ti[q];
                }
            }
        }
        let nf = n as f64;
        m.mean_s.iter_mut().for_each(|x| *x /= nf);
        m.mean_t.iter_mut().flatten().for_each(|x| *x /= nf);
        for row in rows.chunks_exact(width) {
            let s = row_terms(row, shift, &mut t);
            let ds: [f64; NS] = std::array::from_fn(|p| s[p] - m.mean_s[p]);
            for p in 0..NS {
                for q in 0..NS {
                    m.c_ss[p][q] += ds[p] * ds[q];
                }
            }
            for i in 0..k {
                let dt: [f64; NT] = std::array::from_fn(|q| t[i][q] - m.mean_t[i][q]);
                for p in 0..NS {
                    for q in 0..NT {
                        m.c_st[i][p][q] += ds[p] * dt[q];
                    }
                }
                for p in 0..NT {
                    for q in 0..NT {
                        m.c_tt[i][p][q] += dt[p] * dt[q];
                    }
                }
            }
        }
        m.n = n as u64;
        Ok(m)
    }

    /// Add the rows of `o` (Chan et al. 1979: with δ = x̄_o − x̄, the means
    /// move by δ·n_o/(n + n_o) and the co-moments gain δδᵀ·n·n_o/(n + n_o)).
    pub fn merge(&mut self, o: &Self) -> Result<()> {
        if o.k() != self.k() {
            return Err(Error::internal("Sobol", "moments of different parameter counts"));
        }
        if o.n == 0 {
            return Ok(());
        }
        if self.n == 0 {
            *self = o.clone();
            return Ok(());
        }
        let (na, nb) = (self.n as f64, o.n as f64);
        let n = na + nb;
        let (f, r) = (na * nb / n, nb / n);
        let ds: [f64; NS] = std::array::from_fn(|p| o.mean_s[p] - self.mean_s[p]);
        for p in 0..NS {
            for q in 0..NS {
                self.c_ss[p][q] += o.c_ss[p][q] + ds[p] * ds[q] * f;
            }
        }
        for i in 0..self.k() {
            let dt: [f64; NT] = std::array::from_fn(|q| o.mean_t[i][q] - self.mean_t[i][q]);
            for p in 0..NS {
                for q in 0..NT {
                    self.c_st[i][p][q] += o.c_st[i][p][q] + ds[p] * dt[q] * f;
                }
            }
            for p in 0..NT {
                for q in 0..NT {
                    self.c_tt[i][p][q] += o.c_tt[i][p][q] + dt[p] * dt[q] * f;
                }
            }
            for q in 0..NT {
                self.mean_t[i][q] += dt[q] * r;
            }
        }
        for p in 0..NS {
            self.mean_s[p] += ds[p] * r;
        }
        self.n += o.n;
        Ok(())
    }

    /// Values of [`SaltelliMoments::pack`] for k parameters: 21 + 24k (309 for 12).
    pub const fn packed_len(k: usize) -> usize {
        1 + NS + NT * k + NS * NS + NS * NT * k + NT * NT * k
    }

    /// Append `n, s̄, t̄₁ … t̄ₖ, C_ss, C_st₁ … C_stₖ, C_tt₁ … C_ttₖ` to `out`
    /// (row-major matrices): how a worker posts a batch.
    pub fn pack(&self, out: &mut Vec<f64>) {
        out.push(self.n as f64);
        out.extend_from_slice(&self.mean_s);
        self.mean_t.iter().for_each(|x| out.extend_from_slice(x));
        self.c_ss.iter().for_each(|x| out.extend_from_slice(x));
        self.c_st.iter().flatten().for_each(|x| out.extend_from_slice(x));
        self.c_tt.iter().flatten().for_each(|x| out.extend_from_slice(x));
    }

    /// The inverse of [`SaltelliMoments::pack`], checked: the length, a
    /// whole row count, finite values.
    pub fn unpack(k: usize, data: &[f64]) -> Result<Self> {
        let len = Self::packed_len(k);
        if data.len() != len {
            return Err(Error::invalid("Sobol moments", data.len(), format!("must hold {len} values")));
        }
        let n = data[0];
        if !(n >= 0.0 && n.fract() == 0.0 && n <= SOBOL_MAX_BASE as f64) || data.iter().any(|x| !x.is_finite()) {
            return Err(Error::invalid("Sobol moments", n, "need a whole row count and finite values"));
        }
        let mut it = data[1..].iter().copied();
        let mut next = || it.next().unwrap_or(0.0);
        let mut m = Self::empty(k);
        m.n = n as u64;
        m.mean_s = std::array::from_fn(|_| next());
        m.mean_t.iter_mut().flatten().for_each(|x| *x = next());
        m.c_ss.iter_mut().flatten().for_each(|x| *x = next());
        m.c_st.iter_mut().flatten().flatten().for_each(|x| *x = next());
        m.c_tt.iter_mut().flatten().flatten().for_each(|x| *x = next());
        Ok(m)
    }

    /// The indices and their delta-method standard errors.
    ///
    /// With θ the row-term means (s̄, t̄ᵢ) over n rows, f₀ = (ā + b̄)/2 and
    /// β = 2n/(2n − 1) (the variance of the 2n values f(A) ∪ f(B) with the
    /// Bessel divisor):
    /// - V = β·((a²‾ + b²‾)/2 − f₀²),
    /// - Sᵢ = ((b·wᵢ)‾ − f₀·w̄ᵢ)/V = (1/n) Σ (f(B) − f₀)(f(A_B⁽ⁱ⁾) − f(A))/V
    ///   (Saltelli et al. 2010, centred),
    /// - S_Ti = (wᵢ²)‾/(2V) = (1/2n) Σ (f(A) − f(A_B⁽ⁱ⁾))²/V (Jansen 1999).
    ///
    /// Each index is a smooth function g(θ) of the means of i.i.d. row
    /// vectors, so by the CLT and the delta method
    /// Var(ĝ) ≈ ∇gᵀ Σ ∇g / n, with Σ the sample covariance of the row
    /// vector (s, tᵢ) (co-moments / (n − 1)) and ∇g at θ̂. A constant output
    /// (V ≤ 0) has indices 0 with standard errors 0.
    pub fn estimate(&self) -> SaltelliEstimates {
        let k = self.k();
        let zeros = || vec![0.0; k];
        let n = self.n as f64;
        let [ma, mb, maa, mbb] = self.mean_s;
        let f0 = 0.5 * (ma + mb);
        let beta = 2.0 * n / (2.0 * n - 1.0);
        let v = beta * (0.5 * (maa + mbb) - f0 * f0);
        if !(v > 0.0 && self.n >= 2) {
            return SaltelliEstimates {
                variance: 0.0,
                first_order: zeros(),
                total: zeros(),
                first_order_se: zeros(),
                total_se: zeros(),
            };
        }
        // ∂V/∂s̄.
        let dv = [-beta * f0, -beta * f0, 0.5 * beta, 0.5 * beta];
        let scale = 1.0 / ((n - 1.0) * n);
        let (mut s, mut st, mut s_se, mut st_se) = (zeros(), zeros(), zeros(), zeros());
        for i in 0..k {
            let [mbw, mw, mww] = self.mean_t[i];
            s[i] = (mbw - f0 * mw) / v;
            st[i] = mww / (2.0 * v);
            // ∇Sᵢ = (∇num − Sᵢ ∇V)/V, num = (b·w)‾ − f₀ w̄; ∇S_Ti = (∇(w²)‾/2 − S_Ti ∇V)/V.
            let gs_s: [f64; NS] = std::array::from_fn(|p| {
                let dnum = if p < 2 { -0.5 * mw } else { 0.0 };
                (dnum - s[i] * dv[p]) / v
            });
            let gs_t = [1.0 / v, -f0 / v, 0.0];
            let gt_s: [f64; NS] = std::array::from_fn(|p| -st[i] * dv[p] / v);
            let gt_t = [0.0, 0.0, 0.5 / v];
            s_se[i] = (self.quadratic(i, &gs_s, &gs_t) * scale).max(0.0).sqrt();
            st_se[i] = (self.quadratic(i, &gt_s, &gt_t) * scale).max(0.0).sqrt();
        }
        SaltelliEstimates { variance: v, first_order: s, total: st, first_order_se: s_se, total_se: st_se }
    }

    /// gᵀ C g over the row vector (s, tᵢ), C the co-moments.
    fn quadratic(&self, i: usize, gs: &[f64; NS], gt: &[f64; NT]) -> f64 {
        let mut q = 0.0;
        for p in 0..NS {
            for r in 0..NS {
                q += gs[p] * self.c_ss[p][r] * gs[r];
            }
            for r in 0..NT {
                q += 2.0 * gs[p] * self.c_st[i][p][r] * gt[r];
            }
        }
        for p in 0..NT {
            for r in 0..NT {
                q += gt[p] * self.c_tt[i][p][r] * gt[r];
            }
        }
        q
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
    /// Notes on the result: the inputs' ([`crate::montecarlo::Uncertainty::warnings`],
    /// a normal whose cut-off at 0 moves its mean), then how far the intervals
    /// can be trusted at this N (none from [`SOBOL_CHECKED_BASE`] on); not
    /// written when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// The note of a result with N below [`SOBOL_CHECKED_BASE`]: the delta-method
/// intervals are asymptotic, and with few rows they are too narrow (with one
/// random parameter, S = S_T = 1, they held 1 in about a third of 30 runs at
/// N = 2 and in 6 to 7 of 10 at N = 5).
fn small_n_warning(base: u64) -> Option<String> {
    (base < SOBOL_CHECKED_BASE).then(|| {
        format!(
            "with N = {base} the 95 % intervals may be much too narrow: they rest on the normal approximation \
             of the estimators (delta method), whose coverage was checked from N = {SOBOL_CHECKED_BASE} on \
             (docs/validation.md, section 10); for intervals to rely on, run N ≥ {SOBOL_CHECKED_BASE}"
        )
    })
}

/// Indices of one output with respect to each parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputIndices {
    /// First-order indices S_i.
    pub first_order: BTreeMap<&'static str, f64>,
    /// Total indices S_Ti.
    pub total: BTreeMap<&'static str, f64>,
    /// 95 % intervals of S_i: Sᵢ ± z₀.₉₇₅·se (delta method, [`SaltelliMoments::estimate`]).
    pub first_order_ci: BTreeMap<&'static str, [f64; 2]>,
    /// 95 % intervals of S_Ti: S_Ti ± z₀.₉₇₅·se.
    pub total_ci: BTreeMap<&'static str, [f64; 2]>,
    /// Total variance of the output (0: the output does not vary, indices are 0).
    pub variance: f64,
}

impl OutputIndices {
    /// The indices of one output and their 95 % intervals from its merged
    /// moments over the twelve parameters.
    pub fn from_moments(m: &SaltelliMoments) -> Result<Self> {
        if m.k() != N_PARAMS {
            return Err(Error::internal("Sobol", "moments are not over the twelve parameters"));
        }
        let e = m.estimate();
        let keys = Param::ALL.map(|p| p.key());
        let ci = |x: f64, se: f64| [x - Z_95 * se, x + Z_95 * se];
        Ok(OutputIndices {
            first_order: keys.iter().zip(&e.first_order).map(|(k, x)| (*k, *x)).collect(),
            total: keys.iter().zip(&e.total).map(|(k, x)| (*k, *x)).collect(),
            first_order_ci: (0..N_PARAMS).map(|i| (keys[i], ci(e.first_order[i], e.first_order_se[i]))).collect(),
            total_ci: (0..N_PARAMS).map(|i| (keys[i], ci(e.total[i], e.total_se[i]))).collect(),
            variance: e.variance,
        })
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use rand::RngExt;
    use rand_chacha::rand_core::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Two seeds' plans share no row: the B of seed 1 is not the A of seed 2
    /// (it was, with one XOR tag per matrix), nor any row of another plan.
    #[test]
    fn plans_of_nearby_seeds_share_no_rows() {
        let plan = |seed: u64| {
            let spec =
                crate::config::Config::from_json(&format!(r#"{{"parameters":{{"ms":{{"cov":0.1}}}},"seed":{seed}}}"#))
                    .unwrap()
                    .to_spec()
                    .unwrap();
            SobolPlan::new(&spec, 10).unwrap()
        };
        let mut seen = Vec::new();
        for seed in 0..8 {
            let p = plan(seed);
            for j in 0..10 {
                let [a, b] = p.rows(j).unwrap();
                seen.push(a.get(Param::Ms).to_bits());
                seen.push(b.get(Param::Ms).to_bits());
            }
        }
        let n = seen.len();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), n, "a row of one plan repeats in another");
    }

    /// Ishigami function (a = 7, b = 0.1) on [−π, π]³.
    fn ishigami(x: &[f64; 3]) -> f64 {
        libm::sin(x[0]) + 7.0 * libm::sin(x[1]).powi(2) + 0.1 * x[2].powi(4) * libm::sin(x[0])
    }

    /// Rows `[f(A), f(B), f(A_B⁽¹⁾), f(A_B⁽²⁾), f(A_B⁽³⁾)]` of the Ishigami function.
    fn ishigami_rows(n: usize, seed: u64) -> Vec<f64> {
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
        rows
    }

    /// Known indices: S = (0.3139, 0.4424, 0), S_T = (0.5576, 0.4424, 0.2437).
    #[test]
    fn estimators_recover_the_ishigami_indices() {
        let pi = std::f64::consts::PI;
        let e = SaltelliMoments::from_rows(3, &ishigami_rows(20_000, 42), 0.0).unwrap().estimate();
        // V = a²/8 + b π⁴/5 + b² π⁸/18 + 1/2.
        let v_exact = 49.0 / 8.0 + 0.1 * pi.powi(4) / 5.0 + 0.01 * pi.powi(8) / 18.0 + 0.5;
        assert!((e.variance / v_exact - 1.0).abs() < 0.03, "V {} vs {v_exact}", e.variance);
        let (s_exact, st_exact) = ([0.3139, 0.4424, 0.0], [0.5576, 0.4424, 0.2437]);
        for i in 0..3 {
            assert!((e.first_order[i] - s_exact[i]).abs() < 0.03, "S{} {} vs {}", i + 1, e.first_order[i], s_exact[i]);
            assert!((e.total[i] - st_exact[i]).abs() < 0.03, "ST{} {} vs {}", i + 1, e.total[i], st_exact[i]);
            // Four standard errors hold the known value (a loose check; coverage is tests/coverage.rs).
            assert!((e.first_order[i] - s_exact[i]).abs() < 4.0 * e.first_order_se[i] + 1e-4, "S{} se", i + 1);
            assert!((e.total[i] - st_exact[i]).abs() < 4.0 * e.total_se[i] + 1e-4, "ST{} se", i + 1);
        }
    }

    /// The streaming moments against a direct two-pass computation over
    /// all rows: the point estimates of the old estimator (centred at the
    /// grand mean f₀), and the standard errors as the sample standard
    /// deviation of each index's influence values ψ_j / √n, written out here
    /// independently of the co-moment algebra:
    /// ψ_S = ((b − f₀)w − num_S − w̄·(a − ā + b − b̄)/2 − S·ψ_V)/V,
    /// ψ_ST = (w²/2 − num_ST − S_T·ψ_V)/V, ψ_V = ((a − f₀)² + (b − f₀)²)/2 − V.
    #[test]
    fn merged_moments_match_a_direct_two_pass_computation() {
        let n = 3_000;
        let rows = ishigami_rows(n, 7);
        let mut m = SaltelliMoments::empty(3);
        // Uneven batches, shifted by the first row's f(A) as the half car does.
        let shift = rows[0];
        for chunk in rows.chunks(5 * 37) {
            m.merge(&SaltelliMoments::from_rows(3, chunk, shift).unwrap()).unwrap();
        }
        assert_eq!(m.n(), n as u64);
        let e = m.estimate();
        let col = |c: usize| -> Vec<f64> { rows.chunks(5).map(|r| r[c]).collect() };
        let (fa, fb) = (col(0), col(1));
        let nf = n as f64;
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (ma, mb) = (mean(&fa), mean(&fb));
        let f0 = 0.5 * (ma + mb);
        let v = (fa.iter().chain(&fb).map(|x| (x - f0) * (x - f0)).sum::<f64>()) / (2.0 * nf - 1.0);
        let vp = v * (2.0 * nf - 1.0) / (2.0 * nf);
        assert!((e.variance / v - 1.0).abs() < 1e-12, "V {} vs {v}", e.variance);
        for i in 0..3 {
            let fab = col(2 + i);
            let w: Vec<f64> = fab.iter().zip(&fa).map(|(x, y)| x - y).collect();
            let mw = mean(&w);
            let num_s = fb.iter().zip(&w).map(|(b, w)| (b - f0) * w).sum::<f64>() / nf;
            let num_st = w.iter().map(|w| 0.5 * w * w).sum::<f64>() / nf;
            let (s, st) = (num_s / v, num_st / v);
            assert!((e.first_order[i] - s).abs() < 1e-12, "S{}: {} vs {s}", i + 1, e.first_order[i]);
            assert!((e.total[i] - st).abs() < 1e-12, "ST{}: {} vs {st}", i + 1, e.total[i]);
            let (mut ps, mut pt) = (Vec::new(), Vec::new());
            for j in 0..n {
                let psi_v = 0.5 * ((fa[j] - f0).powi(2) + (fb[j] - f0).powi(2)) - vp;
                let psi_num_s = (fb[j] - f0) * w[j] - num_s - mw * 0.5 * (fa[j] - ma + fb[j] - mb);
                ps.push((psi_num_s - s * psi_v) / vp);
                pt.push((0.5 * w[j] * w[j] - num_st - st * psi_v) / vp);
            }
            let sd = |x: &[f64]| {
                let m = mean(x);
                (x.iter().map(|y| (y - m) * (y - m)).sum::<f64>() / (nf - 1.0) / nf).sqrt()
            };
            // The Bessel factor β = 2n/(2n − 1) of V moves the two by 1/(2n) only.
            let (se_s, se_st) = (sd(&ps), sd(&pt));
            assert!(
                (e.first_order_se[i] / se_s - 1.0).abs() < 1e-3,
                "se S{}: {} vs {se_s}",
                i + 1,
                e.first_order_se[i]
            );
            assert!((e.total_se[i] / se_st - 1.0).abs() < 1e-3, "se ST{}: {} vs {se_st}", i + 1, e.total_se[i]);
        }
    }

    #[test]
    fn moments_pack_round_trip_and_reject_bad_data() {
        let m = SaltelliMoments::from_rows(3, &ishigami_rows(40, 1), 0.5).unwrap();
        let mut v = Vec::new();
        m.pack(&mut v);
        assert_eq!(v.len(), SaltelliMoments::packed_len(3));
        assert_eq!(SaltelliMoments::packed_len(N_PARAMS), 309);
        assert_eq!(SaltelliMoments::unpack(3, &v).unwrap(), m);
        assert!(SaltelliMoments::unpack(3, &v[1..]).is_err(), "short");
        let mut bad = v.clone();
        bad[0] = 2.5;
        assert!(SaltelliMoments::unpack(3, &bad).is_err(), "a fractional row count");
        let mut bad = v.clone();
        bad[7] = f64::NAN;
        assert!(SaltelliMoments::unpack(3, &bad).is_err(), "NaN");
        assert!(SaltelliMoments::from_rows(3, &[1.0; 7], 0.0).is_err(), "not 5 × n values");
        assert!(SaltelliMoments::from_rows(3, &[], 0.0).is_err());
        assert!(m.clone().merge(&SaltelliMoments::empty(2)).is_err(), "different k");
    }

    /// A constant output: indices and intervals 0, never NaN.
    #[test]
    fn a_constant_output_has_zero_indices() {
        let e = SaltelliMoments::from_rows(2, &[3.0; 40], 3.0).unwrap().estimate();
        assert_eq!(e.variance, 0.0);
        assert!(e.first_order.iter().chain(&e.total).chain(&e.first_order_se).chain(&e.total_se).all(|x| *x == 0.0));
    }
}
