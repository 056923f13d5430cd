//! Statistics of Monte-Carlo outputs: streaming moments that merge exactly
//! in a fixed order, quantiles, histograms and standard errors.

use crate::numerics::{max_num, min_num};
use serde::Serialize;

/// Running central moments of one output (count, mean, M2, M3, M4, min, max).
///
/// Updated one value at a time (Welford) and merged pairwise with the
/// formulas of Chan et al. (1979) and Pébay (2008), so that batches computed
/// anywhere and merged in batch order give bit-identical totals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    n: u64,
    mean: f64,
    m2: f64,
    m3: f64,
    m4: f64,
    min: f64,
    max: f64,
}

impl Default for Moments {
    fn default() -> Self {
        Moments { n: 0, mean: 0.0, m2: 0.0, m3: 0.0, m4: 0.0, min: f64::INFINITY, max: f64::NEG_INFINITY }
    }
}

impl Moments {
    /// Add one value.
    pub fn push(&mut self, x: f64) {
        let n1 = self.n as f64;
        self.n += 1;
        let n = self.n as f64;
        let delta = x - self.mean;
        let delta_n = delta / n;
        let delta_n2 = delta_n * delta_n;
        let term1 = delta * delta_n * n1;
        self.mean += delta_n;
        self.m4 += term1 * delta_n2 * (n * n - 3.0 * n + 3.0) + 6.0 * delta_n2 * self.m2 - 4.0 * delta_n * self.m3;
        self.m3 += term1 * delta_n * (n - 2.0) - 3.0 * delta_n * self.m2;
        self.m2 += term1;
        self.min = min_num(self.min, x);
        self.max = max_num(self.max, x);
    }

    /// Moments of a batch of values in two passes (mean first, then the sums
    /// of powers of the deviations `d = x − x̄`, corrected for the rounding of
    /// x̄ by the shift `δ = Σd/n`: `M₂ = S₂ − nδ²`, `M₃ = S₃ − 3δS₂ + 2nδ³`,
    /// `M₄ = S₄ − 4δS₃ + 6δ²S₂ − 3nδ⁴`). The same moments as pushing the
    /// values one by one, to rounding, with no division per value: what a
    /// Monte-Carlo batch is reduced with before [`Moments::merge`].
    pub fn of_values<I: Iterator<Item = f64> + Clone>(values: I) -> Self {
        let (mut n, mut sum, mut min, mut max) = (0u64, 0.0, f64::INFINITY, f64::NEG_INFINITY);
        for x in values.clone() {
            n += 1;
            sum += x;
            min = min_num(min, x);
            max = max_num(max, x);
        }
        if n == 0 {
            return Moments::default();
        }
        let nf = n as f64;
        let mean = sum / nf;
        let (mut s1, mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0, 0.0);
        for x in values {
            let d = x - mean;
            let d2 = d * d;
            s1 += d;
            s2 += d2;
            s3 += d2 * d;
            s4 += d2 * d2;
        }
        let delta = s1 / nf;
        let (delta2, delta3) = (delta * delta, delta * delta * delta);
        Moments {
            n,
            mean: mean + delta,
            m2: (s2 - nf * delta2).max(0.0),
            m3: s3 - 3.0 * delta * s2 + 2.0 * nf * delta3,
            m4: (s4 - 4.0 * delta * s3 + 6.0 * delta2 * s2 - 3.0 * nf * delta2 * delta2).max(0.0),
            min,
            max,
        }
    }

    /// Merge another set of moments into this one (Pébay 2008, eqs. 3.1–3.3).
    pub fn merge(&mut self, o: &Moments) {
        if o.n == 0 {
            return;
        }
        if self.n == 0 {
            *self = *o;
            return;
        }
        let (na, nb) = (self.n as f64, o.n as f64);
        let n = na + nb;
        let delta = o.mean - self.mean;
        let d2 = delta * delta;
        let d3 = d2 * delta;
        let d4 = d2 * d2;
        let mean = self.mean + delta * nb / n;
        let m2 = self.m2 + o.m2 + d2 * na * nb / n;
        let m3 = self.m3 + o.m3 + d3 * na * nb * (na - nb) / (n * n) + 3.0 * delta * (na * o.m2 - nb * self.m2) / n;
        let m4 = self.m4
            + o.m4
            + d4 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n)
            + 6.0 * d2 * (na * na * o.m2 + nb * nb * self.m2) / (n * n)
            + 4.0 * delta * (na * o.m3 - nb * self.m3) / n;
        *self =
            Moments { n: self.n + o.n, mean, m2, m3, m4, min: min_num(self.min, o.min), max: max_num(self.max, o.max) };
    }

    /// The moments as seven numbers `[n, mean, M2, M3, M4, min, max]`: how a
    /// worker hands a batch's moments to the thread that merges them.
    pub fn to_parts(&self) -> [f64; 7] {
        [self.n as f64, self.mean, self.m2, self.m3, self.m4, self.min, self.max]
    }

    /// The moments of [`Moments::to_parts`]; None unless `n` is a whole
    /// number below 2⁵³ (every other part is taken as given, as merging
    /// takes what a batch computed).
    pub fn from_parts(p: [f64; 7]) -> Option<Self> {
        let [n, mean, m2, m3, m4, min, max] = p;
        ((0.0..9_007_199_254_740_992.0).contains(&n) && n.fract() == 0.0).then_some(Moments {
            n: n as u64,
            mean,
            m2,
            m3,
            m4,
            min,
            max,
        })
    }

    /// Number of values.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Sample mean.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample standard deviation with the N − 1 (Bessel) divisor; 0 for N < 2.
    pub fn std(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            (self.m2 / (self.n as f64 - 1.0)).max(0.0).sqrt()
        }
    }

    /// Smallest value.
    pub fn min(&self) -> f64 {
        self.min
    }

    /// Largest value.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Standard error of the mean, s/√N (None for N < 2).
    pub fn se_mean(&self) -> Option<f64> {
        (self.n >= 2).then(|| self.std() / (self.n as f64).sqrt())
    }

    /// Standard error of the standard deviation from the fourth moment,
    /// `se(s) ≈ √((m₄ − s⁴(N−3)/(N−1))/N) / (2s)` (delta method; no normality
    /// assumed). None for N < 4 or s = 0.
    pub fn se_std(&self) -> Option<f64> {
        let n = self.n as f64;
        let s = self.std();
        if self.n < 4 || s == 0.0 {
            return None;
        }
        let mu4 = self.m4 / n;
        let s2 = s * s;
        let var_s2 = (mu4 - s2 * s2 * (n - 3.0) / (n - 1.0)) / n;
        Some(var_s2.max(0.0).sqrt() / (2.0 * s))
    }

    /// Sample skewness g₁ = √N·M3/M2^{3/2} (None when undefined).
    pub fn skewness(&self) -> Option<f64> {
        (self.n >= 3 && self.m2 > 0.0).then(|| (self.n as f64).sqrt() * self.m3 / (self.m2 * self.m2.sqrt()))
    }
}

/// Quantile of sorted data by linear interpolation between order statistics
/// (Hyndman–Fan type 7, the default of R and NumPy): `h = (N−1)p`.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n as f64 - 1.0) * p.clamp(0.0, 1.0);
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// Order-preserving map of `f64` to `u64`: `total_order_key(x) < total_order_key(y)`
/// exactly when `x.total_cmp(&y)` is `Less` (IEEE 754 totalOrder: −NaN < −∞ < … < −0 <
/// +0 < … < +∞ < +NaN). Negative numbers have all bits flipped, the others the sign bit set.
pub fn total_order_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// Inverse of [`total_order_key`].
pub fn from_total_order_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The order statistics of `keys` at `ranks` (0-based, each below the
/// length, in any order; at most 254 ranks): one radix step, then selection
/// in small buckets. The keys are counted per bucket of width 2^shift above
/// the smallest key (about N/4 buckets, at most 2^11, over the keys' range),
/// the bucket holding each wanted rank is found from the counts, and only
/// those buckets' keys are gathered and selected in. Exact for any data; with
/// every key in one bucket (a range dominated by a few outliers) it degrades
/// to one selection over that bucket.
pub fn order_statistics<const R: usize>(keys: &[u64], ranks: [usize; R]) -> [u64; R] {
    let (lo, hi) = keys.iter().fold((u64::MAX, 0), |(a, b), &k| (a.min(k), b.max(k)));
    order_statistics_in(keys, lo, hi, ranks)
}

/// [`order_statistics`] with the smallest and largest key already known.
fn order_statistics_in<const R: usize>(keys: &[u64], lo: u64, hi: u64, ranks: [usize; R]) -> [u64; R] {
    const NONE: u8 = u8::MAX;
    const { assert!(R < NONE as usize, "group numbers are u8, NONE excluded") };
    if lo >= hi {
        return [lo; R]; // all equal (or no keys, which no caller passes)
    }
    // About four keys per bucket, between 2^4 and 2^11 buckets: a few
    // hundred values (a PSD band) do not pay for zeroing thousands of counts.
    let bits = (usize::BITS - keys.len().leading_zeros()).saturating_sub(2).clamp(4, 11);
    let buckets = 1usize << bits;
    let shift = (u64::BITS - (hi - lo).leading_zeros()).saturating_sub(bits);
    let bucket = |k: u64| ((k - lo) >> shift) as usize;
    // Counts per bucket at b + 1, then summed in place: starts[b] = keys in buckets below b.
    let mut starts = vec![0u32; buckets + 1];
    for &k in keys {
        starts[bucket(k) + 1] += 1;
    }
    for b in 0..buckets {
        starts[b + 1] += starts[b];
    }
    let place = ranks.map(|r| {
        let b = starts.partition_point(|&s| s as usize <= r) - 1;
        (b, r - starts[b] as usize)
    });
    let mut slot = vec![NONE; buckets];
    let mut groups: Vec<Vec<u64>> = Vec::with_capacity(R);
    for &(b, _) in &place {
        if slot[b] == NONE {
            slot[b] = groups.len() as u8;
            groups.push(Vec::with_capacity((starts[b + 1] - starts[b]) as usize));
        }
    }
    for &k in keys {
        let s = slot[bucket(k)];
        if s != NONE {
            groups[s as usize].push(k);
        }
    }
    place.map(|(b, offset)| *groups[slot[b] as usize].select_nth_unstable(offset).1)
}

/// Equal-width histogram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    /// `bins + 1` bin edges, ascending.
    pub edges: Vec<f64>,
    /// Count per bin (the last bin includes its right edge).
    pub counts: Vec<u64>,
    /// Expected count per bin of a normal distribution with the data's
    /// mean and standard deviation: `n·(Φ((b−μ)/σ) − Φ((a−μ)/σ))`
    /// (empty when σ = 0).
    pub normal_counts: Vec<f64>,
    /// The same fitted normal as a smooth curve in counts per bin,
    /// `y = n·w·φ((x − μ)/σ)/σ` (w the bin width) at points across the range.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normal: Option<NormalCurve>,
}

/// A fitted normal density scaled to histogram counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormalCurve {
    /// Abscissae, ascending.
    pub x: Vec<f64>,
    /// Counts per bin of width w at each abscissa.
    pub y: Vec<f64>,
}

/// Points of the smooth fitted-normal curve.
const CURVE_POINTS: usize = 121;

/// Histogram of `values` over [min, max] with `bins` equal bins (a single
/// bin of zero width around the value when all values are equal).
pub fn histogram(values: &[f64], bins: usize) -> Histogram {
    let bins = bins.max(1);
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (min_num(a, x), max_num(b, x)));
    if values.is_empty() {
        return Histogram { edges: vec![0.0, 0.0], counts: vec![0], normal_counts: vec![], normal: None };
    }
    if hi <= lo {
        return Histogram {
            edges: vec![lo, hi],
            counts: vec![values.len() as u64],
            normal_counts: vec![],
            normal: None,
        };
    }
    let width = (hi - lo) / bins as f64;
    let edges = (0..=bins).map(|i| if i == bins { hi } else { lo + width * i as f64 }).collect();
    let mut counts = vec![0u64; bins];
    for &x in values {
        let k = (((x - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    Histogram { edges, counts, normal_counts: vec![], normal: None }
}

/// Standard normal CDF Φ(x) = ½ erfc(−x/√2) (libm).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

impl Histogram {
    /// Fill [`Histogram::normal_counts`] for `n` values with mean `mu` and std `sigma`.
    pub fn with_normal_fit(mut self, n: u64, mu: f64, sigma: f64) -> Self {
        if sigma > 0.0 && self.counts.len() + 1 == self.edges.len() {
            let cdf: Vec<f64> = self.edges.iter().map(|e| normal_cdf((e - mu) / sigma)).collect();
            self.normal_counts = cdf.windows(2).map(|w| n as f64 * (w[1] - w[0])).collect();
            let (lo, hi) = (self.edges[0], self.edges[self.edges.len() - 1]);
            let width = (hi - lo) / self.counts.len() as f64;
            let x: Vec<f64> =
                (0..CURVE_POINTS).map(|i| lo + (hi - lo) * i as f64 / (CURVE_POINTS - 1) as f64).collect();
            let k = n as f64 * width / (sigma * (2.0 * std::f64::consts::PI).sqrt());
            let y = x
                .iter()
                .map(|&v| {
                    let t = (v - mu) / sigma;
                    k * libm::exp(-0.5 * t * t)
                })
                .collect();
            self.normal = Some(NormalCurve { x, y });
        }
        self
    }
}

/// Summary of one output, as printed by `halfcar run` and returned to the page.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Sample mean.
    pub mean: f64,
    /// Sample standard deviation (N − 1 divisor).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// 5 % quantile (type 7).
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95 % quantile.
    pub p95: f64,
    /// Coefficient of variation std/|mean| (None when the mean is 0).
    pub cov: Option<f64>,
    /// Standard error of the mean.
    pub se_mean: Option<f64>,
    /// Standard error of the standard deviation.
    pub se_std: Option<f64>,
}

impl Summary {
    /// Summarise moments plus the kept samples used for the quantiles.
    pub fn new(m: &Moments, kept: &[f64]) -> Self {
        Self::with_quantiles(m, Self::quantiles(kept))
    }

    /// The 5, 50 and 95 % quantiles of `values` (type 7, as
    /// [`quantile_sorted`] gives them after sorting, bit for bit).
    /// The six order statistics they interpolate come from one
    /// [`order_statistics`] call: a counting pass and a few small selections
    /// instead of three selections over the whole data (every output of
    /// every summary, during a run and for each of the study's rows).
    pub fn quantiles(values: &[f64]) -> [f64; 3] {
        let n = values.len();
        match values {
            [] => return [f64::NAN; 3],
            [x] => return [*x; 3],
            _ => {}
        }
        let h = [0.05, 0.50, 0.95].map(|p| (n as f64 - 1.0) * p);
        let lo = h.map(|h| h.floor() as usize);
        let ranks = [lo[0], (lo[0] + 1).min(n - 1), lo[1], (lo[1] + 1).min(n - 1), lo[2], (lo[2] + 1).min(n - 1)];
        let (mut lo_key, mut hi_key) = (u64::MAX, 0);
        let keys: Vec<u64> = values
            .iter()
            .map(|&x| {
                let k = total_order_key(x);
                lo_key = lo_key.min(k);
                hi_key = hi_key.max(k);
                k
            })
            .collect();
        let x = order_statistics_in(&keys, lo_key, hi_key, ranks).map(from_total_order_key);
        std::array::from_fn(|q| {
            let (a, b) = (x[2 * q], x[2 * q + 1]);
            a + (h[q] - lo[q] as f64) * (b - a)
        })
    }

    /// Summarise moments with quantiles from [`Summary::quantiles`].
    pub fn with_quantiles(m: &Moments, [p05, p50, p95]: [f64; 3]) -> Self {
        let mean = m.mean();
        Summary {
            mean,
            std: m.std(),
            min: m.min(),
            max: m.max(),
            p05,
            p50,
            p95,
            cov: (mean != 0.0).then(|| m.std() / mean.abs()),
            se_mean: m.se_mean(),
            se_std: m.se_std(),
        }
    }
}

// ---- intervals for a convergence target and an exceedance probability -------------------

/// z₀.₉₇₅ = Φ⁻¹(0.975), the two-sided 95 % normal quantile
/// (`scipy.stats.norm.ppf(0.975)` = 1.959963984540054).
pub const Z95: f64 = 1.959963984540054;

/// Wilson's score interval for a binomial proportion: `k` successes in `n`
/// trials, two-sided at the normal quantile `z` (95 %: [`Z95`]):
///
/// `(p̂ + z²/2n ± z·√(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n)`, p̂ = k/n.
///
/// Unlike p̂ ± z·√(p̂(1−p̂)/n) it stays inside [0, 1] and does not collapse to
/// a point at k = 0 or k = n; its ends are exactly 0 at k = 0 and 1 at k = n.
/// None for n = 0 (or k > n).
pub fn wilson_interval(k: u64, n: u64, z: f64) -> Option<[f64; 2]> {
    if n == 0 || k > n {
        return None;
    }
    let nf = n as f64;
    let p = k as f64 / nf;
    let z2 = z * z;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    let lo = if k == 0 { 0.0 } else { (centre - half).max(0.0) };
    let hi = if k == n { 1.0 } else { (centre + half).min(1.0) };
    Some([lo, hi])
}

/// The 0-based ranks of the order statistics that bound a distribution-free
/// confidence interval for the `p`-quantile of `n` values: the binomial count
/// of values below the quantile is B(n, p), approximately normal, so
/// `[x₍ₗ₎, x₍ᵤ₎]` with `l = ⌊np − z√(np(1−p))⌋`, `u = ⌈np + z√(np(1−p))⌉`
/// (1-based, clamped to 1…n) covers it with probability ≈ 95 % at z = [`Z95`]
/// (Conover, *Practical Nonparametric Statistics*, §3.2). None for n = 0.
pub fn quantile_interval_ranks(n: usize, p: f64, z: f64) -> Option<[usize; 2]> {
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let half = z * (nf * p * (1.0 - p)).sqrt();
    let l = ((nf * p - half).floor() as i64).clamp(1, n as i64) as usize;
    let u = ((nf * p + half).ceil() as i64).clamp(1, n as i64) as usize;
    Some([l - 1, u - 1])
}

/// The distribution-free 95 % interval `[x₍ₗ₎, x₍ᵤ₎]` of the `p`-quantile of
/// `values` ([`quantile_interval_ranks`]), and the standard error it implies,
/// `(x₍ᵤ₎ − x₍ₗ₎)/(2z)` (the half-width over z, as for a normal estimate).
/// None for fewer than two values.
pub fn quantile_se(values: &[f64], p: f64) -> Option<([f64; 2], f64)> {
    if values.len() < 2 {
        return None;
    }
    let [l, u] = quantile_interval_ranks(values.len(), p, Z95)?;
    let keys: Vec<u64> = values.iter().map(|&x| total_order_key(x)).collect();
    let [a, b] = order_statistics(&keys, [l, u]).map(from_total_order_key);
    Some(([a, b], (b - a) / (2.0 * Z95)))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn moments_round_trip_through_their_parts() {
        let m = Moments::of_values([1.5, -2.0, 7.25, 0.125].into_iter());
        assert_eq!(Moments::from_parts(m.to_parts()), Some(m));
        assert_eq!(Moments::from_parts(Moments::default().to_parts()), Some(Moments::default()));
        for n in [-1.0, 2.5, f64::NAN, f64::INFINITY, 2f64.powi(53)] {
            let mut p = m.to_parts();
            p[0] = n;
            assert_eq!(Moments::from_parts(p), None, "n = {n}");
        }
    }

    fn naive(xs: &[f64]) -> (f64, f64, f64, f64) {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let c = |p: i32| xs.iter().map(|x| (x - mean).powi(p)).sum::<f64>();
        (mean, c(2), c(3), c(4))
    }

    #[test]
    fn welford_and_merge_agree_with_two_pass_formulas() {
        let xs: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 1013) as f64 * 0.01 + 1e3).collect();
        let (mean, m2, m3, m4) = naive(&xs);
        let mut all = Moments::default();
        xs.iter().for_each(|&x| all.push(x));
        let mut merged = Moments::default();
        let mut batched = Moments::default();
        for chunk in xs.chunks(77) {
            let mut b = Moments::default();
            chunk.iter().for_each(|&x| b.push(x));
            merged.merge(&b);
            batched.merge(&Moments::of_values(chunk.iter().copied()));
        }
        assert_eq!((batched.min, batched.max, batched.n), (all.min, all.max, all.n));
        for m in [all, merged, batched, Moments::of_values(xs.iter().copied())] {
            assert!((m.mean - mean).abs() < 1e-12 * mean);
            assert!((m.m2 - m2).abs() < 1e-9 * m2);
            assert!((m.m3 - m3).abs() < 1e-7 * m2.powf(1.5));
            assert!((m.m4 - m4).abs() < 1e-9 * m4);
        }
        assert_eq!(merged.count(), 1000);
    }

    #[test]
    fn constant_data_has_exactly_zero_spread() {
        let mut m = Moments::default();
        (0..100).for_each(|_| m.push(4.6806));
        let b = Moments::of_values(std::iter::repeat_n(4.6806, 100));
        for m in [m, b] {
            assert_eq!(m.std(), 0.0);
            assert_eq!(m.mean(), 4.6806);
            assert_eq!(m.se_std(), None);
        }
        assert_eq!(Moments::of_values(std::iter::empty()), Moments::default());
    }

    /// Normal data: se(s) tends to σ/√(2(N−1)).
    #[test]
    fn se_std_matches_normal_theory() {
        // Deterministic normal-ish sample: Φ⁻¹ at plotting positions is not
        // available, so use the sum of 12 uniforms (kurtosis 2.9).
        let mut centred = crate::numerics::tests::centred_uniform(12345);
        let mut u = || centred() + 0.5;
        let mut m = Moments::default();
        for _ in 0..20000 {
            m.push((0..12).map(|_| u()).sum::<f64>() - 6.0);
        }
        let theory = m.std() / (2.0 * (m.count() as f64 - 1.0)).sqrt();
        let se = m.se_std().unwrap();
        assert!((se / theory - 1.0).abs() < 0.05, "{se} vs {theory}");
    }

    #[test]
    fn quantiles_are_type_7() {
        let s = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile_sorted(&s, 0.5), 2.5);
        assert_eq!(quantile_sorted(&s, 0.0), 1.0);
        assert_eq!(quantile_sorted(&s, 1.0), 4.0);
        assert!((quantile_sorted(&s, 0.05) - 1.15).abs() < 1e-15);
    }

    #[test]
    fn selection_quantiles_equal_sorted_ones_bit_for_bit() {
        let mut u = crate::numerics::tests::centred_uniform(99);
        for n in [1usize, 2, 3, 4, 5, 6, 7, 10, 20, 21, 22, 41, 101, 1000, 4097] {
            let data: Vec<f64> = (0..n).map(|_| (u() + 0.2) * 1e3).collect();
            let mut sorted = data.clone();
            sorted.sort_by(f64::total_cmp);
            let q = Summary::quantiles(&data);
            for (k, p) in [0.05, 0.5, 0.95].into_iter().enumerate() {
                assert_eq!(q[k].to_bits(), quantile_sorted(&sorted, p).to_bits(), "n {n} p {p}");
            }
        }
    }

    /// The bucketed order statistics equal sorting: spread data, clustered
    /// data with outliers (one bucket holds almost everything), ties, tiny inputs.
    #[test]
    fn order_statistics_equal_sorting() {
        let mut u = crate::numerics::tests::centred_uniform(5);
        let mut cases: Vec<Vec<u64>> =
            vec![vec![3], vec![2, 1], vec![5, 5, 5, 5], (0..1000).map(|i| (i * 7919) % 13).collect()];
        cases.push((0..5000).map(|_| total_order_key(1.0 + u())).collect());
        let mut outliers: Vec<u64> = (0..3000).map(|_| total_order_key(2.0 + 1e-9 * u())).collect();
        outliers.extend([total_order_key(-1e300), total_order_key(1e300), 0, u64::MAX]);
        cases.push(outliers);
        for keys in cases {
            let mut sorted = keys.clone();
            sorted.sort_unstable();
            let n = keys.len();
            let ranks = [0, n - 1, n / 2, (n / 3).min(n - 1), n / 2, (n * 19 / 20).min(n - 1)];
            assert_eq!(order_statistics(&keys, ranks), ranks.map(|r| sorted[r]), "n {n}");
        }
    }

    /// The integer keys order every kind of f64 as `total_cmp` does, and invert exactly.
    #[test]
    fn total_order_keys_follow_total_cmp() {
        let mut xs = vec![
            f64::NEG_INFINITY,
            -f64::MAX,
            -1.5,
            -f64::MIN_POSITIVE,
            -5e-324,
            -0.0,
            0.0,
            5e-324,
            f64::MIN_POSITIVE,
            1.0,
            1.0 + f64::EPSILON,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        let mut u = crate::numerics::tests::centred_uniform(7);
        xs.extend((0..200).map(|_| u() * 1e3));
        for &x in &xs {
            assert_eq!(from_total_order_key(total_order_key(x)).to_bits(), x.to_bits());
            for &y in &xs {
                assert_eq!(total_order_key(x).cmp(&total_order_key(y)), x.total_cmp(&y), "{x:e} vs {y:e}");
            }
        }
    }

    /// Nested quantiles with many ties (values on a coarse grid) equal sorting.
    #[test]
    fn nested_quantiles_with_ties_equal_sorted_ones() {
        for n in [4usize, 9, 40, 333, 2000] {
            let data: Vec<f64> = (0..n).map(|i| ((i * 37) % 7) as f64).collect();
            let mut sorted = data.clone();
            sorted.sort_by(f64::total_cmp);
            let q = Summary::quantiles(&data);
            for (k, p) in [0.05, 0.5, 0.95].into_iter().enumerate() {
                assert_eq!(q[k].to_bits(), quantile_sorted(&sorted, p).to_bits(), "n {n} p {p}");
            }
        }
    }

    #[test]
    fn histogram_counts_everything() {
        let xs: Vec<f64> = (0..101).map(f64::from).collect();
        let h = histogram(&xs, 10);
        assert_eq!(h.counts.iter().sum::<u64>(), 101);
        assert_eq!(h.edges.len(), 11);
        assert_eq!(*h.edges.last().unwrap(), 100.0);
        assert_eq!(histogram(&[2.0, 2.0], 5).counts, vec![2]);
    }

    #[test]
    fn normal_fit_integrates_to_the_mass_inside_the_range() {
        let h = Histogram { edges: vec![-1.0, 0.0, 1.0], counts: vec![0, 0], normal_counts: vec![], normal: None }
            .with_normal_fit(1000, 0.0, 1.0);
        // Φ(1) − Φ(0) = 0.341344746068543 (tables).
        assert!((h.normal_counts[1] - 341.344746068543).abs() < 1e-9);
        assert!((h.normal_counts[0] - h.normal_counts[1]).abs() < 1e-9);
        assert!((normal_cdf(1.96) - 0.975002104851780).abs() < 1e-14);
        // Peak of the curve: n·w/(σ√(2π)) = 1000/√(2π) at x = 0 (the middle point).
        let c = h.normal.unwrap();
        assert!((c.y[60] - 1000.0 / (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-9 && c.x[60] == 0.0);
    }

    /// Wilson's interval against scipy's, computed independently with
    /// `python3 -c "from scipy.stats import binomtest; ci = binomtest(k, n).proportion_ci(0.95, method='wilson'); print(ci.low, ci.high)"`
    /// (scipy 1.17.1) for each (k, n).
    #[test]
    fn wilson_interval_matches_scipy() {
        let cases = [
            (0, 10, 0.0, 0.27753279986288926),
            (1, 10, 0.017876213095072896, 0.4041500267952385),
            (5, 10, 0.236593090512564, 0.7634069094874361),
            (10, 10, 0.7224672001371109, 1.0),
            (3, 1000, 0.0010207838811386186, 0.008783014053503173),
            (250, 1000, 0.2241530989836914, 0.27776028025908617),
            (17, 4000, 0.002655247608755385, 0.006796040412983639),
            (1, 1, 0.20654931437723745, 1.0),
        ];
        for (k, n, lo, hi) in cases {
            let [a, b] = wilson_interval(k, n, Z95).unwrap();
            assert!((a - lo).abs() <= 1e-14 && (b - hi).abs() <= 1e-14, "({k}, {n}): [{a}, {b}] vs [{lo}, {hi}]");
        }
        assert_eq!(wilson_interval(0, 0, Z95), None);
        assert_eq!(wilson_interval(3, 2, Z95), None);
        // z₀.₉₇₅ as scipy.stats.norm.ppf(0.975) prints it, and Φ(z) = 0.975.
        assert!((normal_cdf(Z95) - 0.975).abs() < 1e-15);
    }

    /// The order-statistic ranks of the 95 % quantile's interval (1-based l, u
    /// from `math.floor(n*p - h)`, `math.ceil(n*p + h)`, h = z√(np(1−p)),
    /// in Python with z = scipy.stats.norm.ppf(0.975)): n = 1000 → 936, 964;
    /// 2000 → 1880, 1920; 10000 → 9457, 9543.
    #[test]
    fn quantile_interval_ranks_are_the_binomial_ones() {
        assert_eq!(quantile_interval_ranks(1000, 0.95, Z95), Some([935, 963]));
        assert_eq!(quantile_interval_ranks(2000, 0.95, Z95), Some([1879, 1919]));
        assert_eq!(quantile_interval_ranks(10000, 0.95, Z95), Some([9456, 9542]));
        assert_eq!(quantile_interval_ranks(3, 0.95, Z95), Some([1, 2]), "clamped to the sample");
        assert_eq!(quantile_interval_ranks(0, 0.95, Z95), None);
    }

    /// On uniform data the true 95 % quantile is 0.95: the interval covers it
    /// in about 95 % of 400 samples of 1000 (binomial sd 1.1 %), and its
    /// standard error is near the asymptotic √(p(1−p)/n)/f(q) = √(0.0475/1000)
    /// = 0.006892 (f = 1).
    #[test]
    fn the_p95_interval_covers_the_true_quantile() {
        let mut centred = crate::numerics::tests::centred_uniform(2024);
        let (mut covered, mut se_sum) = (0, 0.0);
        let reps = 400;
        for _ in 0..reps {
            let x: Vec<f64> = (0..1000).map(|_| centred() + 0.5).collect();
            let ([a, b], se) = quantile_se(&x, 0.95).unwrap();
            covered += usize::from(a <= 0.95 && 0.95 <= b);
            se_sum += se;
        }
        let coverage = covered as f64 / reps as f64;
        assert!((0.92..=0.98).contains(&coverage), "coverage {coverage}");
        let se = se_sum / reps as f64;
        assert!((se / 0.006892024376045111 - 1.0).abs() < 0.1, "se {se}");
        assert_eq!(quantile_se(&[1.0], 0.95), None);
    }
}
