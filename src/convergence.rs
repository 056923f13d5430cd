//! Convergence targets and exceedance probabilities of a Monte-Carlo run
//! (config keys `target` and `limits`).
//!
//! - **Target** `{"output", "statistic", "relative_se"}`: the run proceeds
//!   batch by batch ([`crate::montecarlo::BATCH_SIZE`] samples, merged in batch
//!   order) and stops after the first batch count k at which the statistic's
//!   standard error over its absolute value is at most `relative_se`; the
//!   config's `samples` is then the maximum. The decision after k batches is a
//!   function of the first k merged batches only, so 1 or 8 threads, and the
//!   page's workers, stop at the same N with the same bits (batches computed
//!   beyond it are discarded).
//!   The standard errors (i.i.d. samples):
//!   - `mean`: s/√N ([`Moments::se_mean`]);
//!   - `std`: the delta method from the fourth central moment,
//!     se(s) ≈ √((m₄ − s⁴(N−3)/(N−1))/N)/(2s) ([`Moments::se_std`]);
//!   - `p95`: the distribution-free order-statistic interval
//!     [x₍ₗ₎, x₍ᵤ₎] of the 95 % quantile (binomial counts, [`stats::quantile_se`])
//!     over the samples its quantile uses (the first [`crate::montecarlo::KEEP_CAP`]), as
//!     se = (x₍ᵤ₎ − x₍ₗ₎)/(2·1.96).
//! - **Limits** `{NAME: threshold}`: P(output > threshold) = k/N over every
//!   sample (not only the kept ones), counted per batch, with Wilson's 95 %
//!   score interval ([`stats::wilson_interval`]).
//! - **Trace**: after every merged batch, each output's mean and std with
//!   their 95 % intervals (± 1.96 se), the running estimate the page and the
//!   report draw against N.
//!
//! Names are those of [`outputs`] (the method's columns: `omega_1`, `body`, …)
//! and of [`rms_outputs`] (`body_rms`, …, `ride_av`: the r.m.s. √(mean square)
//! of a mean square, in its own unit).

use crate::catalogue::{outputs, rms_of, rms_outputs};
use crate::error::{Error, Num};
use crate::spectral::Method;
use crate::stats::{self, Moments, Z95};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The statistic a convergence target is set on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Statistic {
    /// The mean; se = s/√N.
    Mean,
    /// The standard deviation; se by the delta method from the fourth moment.
    Std,
    /// The 95 % quantile; se from its order-statistic interval.
    P95,
}

impl Statistic {
    /// Every statistic, in the order the page lists them.
    pub const ALL: [Statistic; 3] = [Statistic::Mean, Statistic::Std, Statistic::P95];

    /// The config's name (`mean`, `std`, `p95`).
    pub fn name(self) -> &'static str {
        match self {
            Statistic::Mean => "mean",
            Statistic::Std => "std",
            Statistic::P95 => "p95",
        }
    }
}

/// A convergence target (config key `target`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// The output (a name of [`outputs`] or [`rms_outputs`]).
    pub output: String,
    /// The statistic.
    pub statistic: Statistic,
    /// The largest accepted se/|statistic|, > 0.
    pub relative_se: f64,
}

/// Exceedance thresholds by output name (config key `limits`), in the output's unit.
pub type Limits = BTreeMap<String, f64>;

/// Where a named output's values are: a column of the batch, or the r.m.s.
/// (√ of a mean-square column) of the mean square at index `r` of [`crate::spectral::Response::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    /// Column `c` of the run's outputs.
    Column(usize),
    /// The r.m.s. of mean-square column `c` (its `r`-th response).
    Rms {
        /// Column of the mean square.
        column: usize,
        /// Index in [`crate::spectral::Response::ALL`].
        response: usize,
    },
}

impl Series {
    /// The output called `name` in a run with `method`, if any.
    pub fn of(method: Method, name: &str) -> Option<Series> {
        if let Some(c) = outputs(method).iter().position(|o| o.key == name) {
            return Some(Series::Column(c));
        }
        let start = crate::catalogue::Quantity::MeanSquare.columns().start;
        rms_outputs().iter().position(|o| o.key == name).map(|r| Series::Rms { column: start + r, response: r })
    }

    /// A sample's value of this output from its column's value.
    fn value(self, x: f64) -> f64 {
        match self {
            Series::Column(_) => x,
            Series::Rms { .. } => rms_of(x),
        }
    }

    fn column(self) -> usize {
        match self {
            Series::Column(c) | Series::Rms { column: c, .. } => c,
        }
    }
}

/// Every name a target or a limit accepts for `method`, in table order.
pub fn output_names(method: Method) -> Vec<String> {
    outputs(method).into_iter().chain(rms_outputs()).map(|o| o.key).collect()
}

fn unknown(field: String, name: &str, method: Method) -> Error {
    Error::invalid(
        field,
        name,
        format!("is not an output of the {} method (one of: {})", method.name(), output_names(method).join(", ")),
    )
}

/// Every rule `target` and `limits` break for a run with `method`, in field
/// order (`target.output`, `target.relative_se`, then `limits.NAME` by name).
pub fn errors(method: Method, target: Option<&Target>, limits: &Limits) -> Vec<Error> {
    let mut errors = Vec::new();
    if let Some(t) = target {
        if Series::of(method, &t.output).is_none() {
            errors.push(unknown("target.output".into(), &t.output, method));
        }
        if !(t.relative_se.is_finite() && t.relative_se > 0.0) {
            errors.push(Error::invalid("target.relative_se", Num(t.relative_se), "must be a finite number > 0"));
        }
    }
    for (name, &x) in limits {
        let field = format!("limits.{name}");
        if Series::of(method, name).is_none() {
            errors.push(unknown(field, name, method));
        } else if !x.is_finite() {
            errors.push(Error::invalid(field, Num(x), "must be a finite number (the threshold, in the output's unit)"));
        } else if x < 0.0 {
            // Every output (frequency, damping ratio, mean square, r.m.s.) is ≥ 0.
            errors.push(Error::invalid(
                field,
                Num(x),
                "must be ≥ 0: the output is never negative, so every sample would exceed it",
            ));
        }
    }
    errors
}

/// Each limit as a threshold on a histogram of the run's columns (the
/// histograms are of the columns): a column's own limit as it is, an r.m.s.
/// limit t ≥ 0 on its mean square's histogram at t² (P(√x > t) = P(x > t²));
/// where a column has both, its own. Keyed by column name.
pub fn histogram_thresholds(method: Method, limits: &Limits) -> BTreeMap<String, f64> {
    let keys: Vec<String> = outputs(method).into_iter().map(|o| o.key).collect();
    let mut out = BTreeMap::new();
    for (name, &t) in limits {
        match Series::of(method, name) {
            Some(Series::Column(c)) => {
                out.insert(keys[c].clone(), t);
            }
            Some(Series::Rms { column, .. }) if t >= 0.0 && !limits.contains_key(&keys[column]) => {
                out.insert(keys[column].clone(), t * t);
            }
            _ => {}
        }
    }
    out
}

/// What a run with a target reports (`"target"` of `halfcar run`): the target,
/// whether it was met and at how many samples, and the estimate and its
/// standard error there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetOutcome {
    /// The output.
    pub output: String,
    /// The statistic.
    pub statistic: Statistic,
    /// The relative standard error asked for.
    pub relative_se: f64,
    /// True when se/|estimate| ≤ `relative_se` after `samples` samples.
    pub met: bool,
    /// Samples used: where the target was met, else every sample of the run so far.
    pub samples: u64,
    /// The statistic after `samples` samples (null before any estimate).
    pub estimate: Option<f64>,
    /// Its standard error (null where it has none: N < 2, std = 0).
    pub se: Option<f64>,
}

/// P(output > threshold) over every sample (`"exceedance"` of `halfcar run`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Exceedance {
    /// The threshold, in the output's unit.
    pub threshold: f64,
    /// k/N.
    pub probability: f64,
    /// Wilson's 95 % score interval of the probability; null (None) for an
    /// LHS or Sobol' design, whose samples are not independent draws.
    pub ci95: Option<[f64; 2]>,
    /// k, the samples above the threshold.
    pub count: u64,
}

impl Exceedance {
    /// `count` of `n` samples above `threshold` (None for n = 0); the interval
    /// only when the samples are `independent` (random sampling).
    pub fn new(threshold: f64, count: u64, n: u64, independent: bool) -> Option<Self> {
        let ci95 = stats::wilson_interval(count, n, Z95)?;
        Some(Exceedance { threshold, probability: count as f64 / n as f64, ci95: independent.then_some(ci95), count })
    }
}

/// The estimate of `statistic` and its standard error: of the moments `m`
/// (mean, std) or of the kept samples `kept` (p95; mapped through √ for an
/// r.m.s., which is increasing, so its order statistics are the roots).
pub fn estimate(statistic: Statistic, m: &Moments, kept: &[f64], rms: bool) -> (Option<f64>, Option<f64>) {
    match statistic {
        Statistic::Mean => ((m.count() > 0).then(|| m.mean()), m.se_mean()),
        Statistic::Std => ((m.count() > 0).then(|| m.std()), m.se_std()),
        Statistic::P95 => {
            if kept.is_empty() {
                return (None, None);
            }
            let root = |x: f64| if rms { rms_of(x) } else { x };
            let q = root(crate::stats::Summary::quantiles(kept)[2]);
            let se = stats::quantile_se(kept, 0.95)
                .map(|([a, b], se)| if rms { (root(b) - root(a)) / (2.0 * Z95) } else { se });
            (Some(q), se)
        }
    }
}

/// One point of a running estimate: after `samples` samples, the mean and the
/// std of one output and their 95 % intervals (± 1.96 se; null where there is
/// no standard error).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TracePoint {
    mean: f64,
    std: f64,
    se_mean: Option<f64>,
    se_std: Option<f64>,
}

impl TracePoint {
    fn of(m: &Moments) -> Self {
        TracePoint { mean: m.mean(), std: m.std(), se_mean: m.se_mean(), se_std: m.se_std() }
    }
}

/// The running estimate of one output against N (after each merged batch):
/// what the page's convergence chart and the report's draw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trace {
    /// The output.
    pub output: String,
    /// Samples merged after each batch.
    pub samples: Vec<u64>,
    /// The mean after each batch.
    pub mean: Vec<f64>,
    /// mean − 1.96·s/√N (null for N < 2).
    pub mean_lo: Vec<Option<f64>>,
    /// mean + 1.96·s/√N.
    pub mean_hi: Vec<Option<f64>>,
    /// The std (N − 1) after each batch.
    pub std: Vec<f64>,
    /// std − 1.96·se(std) (null for N < 4 or std = 0).
    pub std_lo: Vec<Option<f64>>,
    /// std + 1.96·se(std).
    pub std_hi: Vec<Option<f64>>,
}

/// What the accumulator tracks for the target, the limits and the trace.
#[derive(Debug, Clone, Default)]
pub struct Monitor {
    target: Option<(Target, Series)>,
    limits: Vec<(String, f64, Series, u64)>,
    outcome: Option<TargetOutcome>,
    /// Batches merged when the target was met (the run stops there).
    met_after: Option<usize>,
    /// Per merged batch: the samples, then a point per column and per r.m.s.
    trace_samples: Vec<u64>,
    trace: Vec<Vec<TracePoint>>,
    names: Vec<String>,
}

/// The values of a batch (`values` column-major, `count` per column) above
/// each limit's threshold, in the order of `limits` (by name, as
/// [`Monitor`] counts them; an unknown name is left out, as there).
pub fn exceedances(method: Method, limits: &Limits, values: &[f64], count: usize) -> Vec<u64> {
    limits
        .iter()
        .filter_map(|(k, &threshold)| Series::of(method, k).map(|s| (threshold, s)))
        .map(|(threshold, series)| {
            let column = values.chunks_exact(count.max(1)).nth(series.column()).unwrap_or(&[]);
            column.iter().filter(|&&x| series.value(x) > threshold).count() as u64
        })
        .collect()
}

impl Monitor {
    /// The monitor of a run with `method`, `target` and `limits` (already
    /// validated: an unknown name is left out).
    pub fn new(method: Method, target: Option<&Target>, limits: &Limits) -> Self {
        let names = output_names(method);
        Monitor {
            target: target.and_then(|t| Series::of(method, &t.output).map(|s| (t.clone(), s))),
            limits: limits.iter().filter_map(|(k, &x)| Series::of(method, k).map(|s| (k.clone(), x, s, 0))).collect(),
            outcome: target.map(|t| TargetOutcome {
                output: t.output.clone(),
                statistic: t.statistic,
                relative_se: t.relative_se,
                met: false,
                samples: 0,
                estimate: None,
                se: None,
            }),
            trace: vec![Vec::new(); names.len()],
            names,
            ..Monitor::default()
        }
    }

    /// Number of limits (the length of [`exceedances`]' counts).
    pub fn n_limits(&self) -> usize {
        self.limits.len()
    }

    /// Add a batch's [`exceedances`].
    pub fn add_exceedances(&mut self, counts: &[u64]) {
        for (l, k) in self.limits.iter_mut().zip(counts) {
            l.3 += k;
        }
    }

    /// After batch number `merged − 1` is merged (in batch order), with
    /// `samples` samples in all: record the trace and decide the target.
    /// Returns true when the target is met now (the run stops here).
    pub fn after_merge(
        &mut self,
        merged: usize,
        samples: u64,
        moments: &[Moments],
        rms: &[Moments],
        kept: &[Vec<f64>],
    ) -> bool {
        self.trace_samples.push(samples);
        for (c, m) in moments.iter().chain(rms).enumerate() {
            self.trace[c].push(TracePoint::of(m));
        }
        let (Some((t, series)), Some(out)) = (&self.target, self.outcome.as_mut()) else { return false };
        if self.met_after.is_some() {
            return false;
        }
        let (m, rms_kind) = match *series {
            Series::Column(c) => (&moments[c], false),
            Series::Rms { response, .. } => (&rms[response], true),
        };
        // The p95 of an r.m.s. is the root of its mean square's (the summary's rule).
        let (estimate, se) = estimate(t.statistic, m, &kept[series.column()], rms_kind);
        out.samples = samples;
        out.estimate = estimate;
        out.se = se;
        out.met = match (estimate, se) {
            (Some(x), Some(s)) => x != 0.0 && s / x.abs() <= t.relative_se,
            _ => false,
        };
        if out.met {
            self.met_after = Some(merged);
        }
        out.met
    }

    /// Batches merged when the target was met, if it was.
    pub fn met_after(&self) -> Option<usize> {
        self.met_after
    }

    /// The target's outcome so far (None without a target).
    pub fn outcome(&self) -> Option<TargetOutcome> {
        self.outcome.clone()
    }

    /// The exceedance of each limit over `n` samples merged (empty before
    /// any), with Wilson's interval when the samples are `independent`.
    pub fn exceedance(&self, n: u64, independent: bool) -> BTreeMap<String, Exceedance> {
        self.limits
            .iter()
            .filter_map(|(k, x, _, count)| Exceedance::new(*x, *count, n, independent).map(|e| (k.clone(), e)))
            .collect()
    }

    /// The running estimate of output `name` (None for an unknown name).
    pub fn trace(&self, name: &str) -> Option<Trace> {
        let c = self.names.iter().position(|k| k == name)?;
        let points = &self.trace[c];
        let band = |x: f64, se: Option<f64>, sign: f64| se.map(|s| x + sign * Z95 * s);
        Some(Trace {
            output: name.to_string(),
            samples: self.trace_samples.clone(),
            mean: points.iter().map(|p| p.mean).collect(),
            mean_lo: points.iter().map(|p| band(p.mean, p.se_mean, -1.0)).collect(),
            mean_hi: points.iter().map(|p| band(p.mean, p.se_mean, 1.0)).collect(),
            std: points.iter().map(|p| p.std).collect(),
            std_lo: points.iter().map(|p| band(p.std, p.se_std, -1.0)).collect(),
            std_hi: points.iter().map(|p| band(p.std, p.se_std, 1.0)).collect(),
        })
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::montecarlo::{refuse, RunSpec, BATCH_SIZE};

    fn spec(extra: &str) -> RunSpec {
        let text = format!(
            r#"{{"parameters":{{"ms":{{"cov":0.1}},"ks2":{{"cov":0.1}},"cs2":{{"cov":0.15}},"kt2":{{"cov":0.1}}}},
                "seed":5{extra}}}"#
        );
        Config::from_json(&text).unwrap().to_spec().unwrap()
    }

    /// Mean, std and s/√N by plain two-pass sums over the first `n` values.
    fn naive(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
        (mean, var.sqrt())
    }

    /// The run stops after the first batch at which the relative standard
    /// error of the mean, recomputed here by two-pass sums over the samples of
    /// a run without a target (same seed: the same vehicles), is within the
    /// target; at that N and with the same bits on 1, 2, 3 and 8 threads.
    #[test]
    fn a_mean_target_stops_at_the_first_batch_that_meets_it() {
        let full = spec(r#","samples":20000"#).run(2).unwrap();
        let x = full.kept("rear_suspension").unwrap();
        let rel = |k: usize| {
            let (m, s) = naive(&x[..k * BATCH_SIZE]);
            s / ((k * BATCH_SIZE) as f64).sqrt() / m
        };
        // A target between the relative errors after batches 4 and 5 (never near a rounding tie).
        let (r4, r5) = (rel(4), rel(5));
        assert!(r5 < r4);
        let target = 0.5 * (r4 + r5);
        let want = (1..=20).find(|&k| rel(k) <= target).unwrap();
        let s = spec(&format!(
            r#","samples":20000,"target":{{"output":"rear_suspension","statistic":"mean","relative_se":{target}}}"#
        ));
        let reference = s.run(1).unwrap().summary(s.seed);
        assert_eq!(reference.samples, (want * BATCH_SIZE) as u64);
        let t = reference.target.clone().unwrap();
        assert!(t.met && t.samples == reference.samples, "{t:?}");
        assert_eq!(t.estimate, Some(reference.outputs["rear_suspension"].mean));
        assert_eq!(t.se, reference.outputs["rear_suspension"].se_mean);
        for threads in [2, 3, 8] {
            assert_eq!(s.run(threads).unwrap().summary(s.seed), reference, "threads = {threads}");
        }
        // The samples used are the first N of the run without a target, to the bit.
        let (m, _) = naive(&x[..want * BATCH_SIZE]);
        assert!((reference.outputs["rear_suspension"].mean / m - 1.0).abs() < 1e-13);
    }

    /// std and p95 targets, on an r.m.s. output: the stop N is the first batch
    /// count at which the independently recomputed error is within the target
    /// (std: the delta method from the fourth moment, two-pass; p95: the
    /// order statistics of the sorted r.m.s. values at the binomial ranks).
    #[test]
    fn std_and_p95_targets_stop_where_their_errors_say() {
        let full = spec(r#","samples":30000"#).run(2).unwrap();
        let ms = full.kept("rear_tyre_load").unwrap();
        let rms: Vec<f64> = ms.iter().map(|v| v.sqrt()).collect();
        let rel_std = |k: usize| {
            let x = &rms[..k * BATCH_SIZE];
            let n = x.len() as f64;
            let (m, s) = naive(x);
            let mu4 = x.iter().map(|v| (v - m).powi(4)).sum::<f64>() / n;
            let var_s2 = (mu4 - s.powi(4) * (n - 3.0) / (n - 1.0)) / n;
            var_s2.sqrt() / (2.0 * s) / s
        };
        let rel_p95 = |k: usize| {
            let mut x = rms[..k * BATCH_SIZE].to_vec();
            x.sort_by(f64::total_cmp);
            let n = x.len() as f64;
            let h = 1.959963984540054 * (n * 0.95 * 0.05).sqrt();
            let (l, u) = ((n * 0.95 - h).floor() as usize, (n * 0.95 + h).ceil() as usize);
            let mut sorted_ms = ms[..k * BATCH_SIZE].to_vec();
            sorted_ms.sort_by(f64::total_cmp);
            let q = crate::stats::quantile_sorted(&sorted_ms, 0.95).sqrt();
            (x[u - 1] - x[l - 1]) / (2.0 * 1.959963984540054) / q
        };
        for (stat, rel) in [("std", &rel_std as &dyn Fn(usize) -> f64), ("p95", &rel_p95)] {
            let (r3, r6) = (rel(3), rel(6));
            let target = 0.5 * (r3 + r6);
            let want = (1..=30).find(|&k| rel(k) <= target).unwrap();
            // Not within rounding of the target at the stop or the batch before.
            assert!(
                (rel(want) / target - 1.0).abs() > 1e-9 && (want == 1 || (rel(want - 1) / target - 1.0).abs() > 1e-9)
            );
            let s = spec(&format!(
                r#","samples":30000,"target":{{"output":"rear_tyre_load_rms","statistic":"{stat}","relative_se":{target}}}"#
            ));
            let a = s.run(1).unwrap().summary(s.seed);
            assert_eq!(a.samples, (want * BATCH_SIZE) as u64, "{stat}");
            assert_eq!(s.run(3).unwrap().summary(s.seed), a, "{stat}: 3 threads");
            let t = a.target.as_ref().unwrap();
            assert!(t.met, "{stat}");
            assert!((t.se.unwrap() / t.estimate.unwrap() / rel(want) - 1.0).abs() < 1e-9, "{stat}");
        }
    }

    /// A target not met by the maximum: every sample is used and `met` is false.
    #[test]
    fn an_unmet_target_runs_every_sample() {
        let s = spec(r#","samples":2500,"target":{"output":"omega_1","statistic":"mean","relative_se":1e-9}"#);
        let a = s.run(2).unwrap();
        assert!(a.is_complete());
        let sum = a.summary(s.seed);
        let t = sum.target.unwrap();
        assert_eq!((sum.samples, t.samples, t.met), (2500, 2500, false));
        assert_eq!(t.se, sum.outputs["omega_1"].se_mean);
    }

    /// Once the target is met, batches arriving later (computed ahead by
    /// other workers) are accepted and discarded; batches arriving out of
    /// order stop at the same point.
    #[test]
    fn batches_after_the_stop_are_discarded() {
        let s = spec(r#","samples":9000,"target":{"output":"body","statistic":"mean","relative_se":0.01}"#);
        let batches: Vec<_> = (0..s.n_batches()).map(|b| s.run_batch(b).unwrap()).collect();
        let mut fwd = crate::montecarlo::Accumulator::new(&s);
        for b in &batches {
            fwd.add(b.clone()).unwrap();
        }
        let mut rev = crate::montecarlo::Accumulator::new(&s);
        for b in batches.iter().rev() {
            rev.add(b.clone()).unwrap();
        }
        let (a, b) = (fwd.summary(s.seed), rev.summary(s.seed));
        assert_eq!(a, b);
        assert!(a.samples < 9000 && a.target.as_ref().unwrap().met, "{a:?}");
        assert_eq!(fwd.trace("body").unwrap().samples.len() as u64 * BATCH_SIZE as u64, a.samples);
    }

    /// P(output > threshold) against an independent count over the samples
    /// CSV (every sample is kept here), for a mean square, an r.m.s. (the
    /// root of the CSV's mean square) and a frequency; Wilson's interval of
    /// that count.
    #[test]
    fn exceedance_counts_every_sample_as_the_csv_does() {
        let s = spec(r#","samples":4321,"limits":{"rear_suspension":0.002,"front_tyre_load_rms":3050,"omega_1":4.9}"#);
        let acc = s.run(3).unwrap();
        let sum = acc.summary(s.seed);
        let csv = acc.samples_csv();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        assert_eq!(rows.len(), 4321);
        let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
        for (name, column, root, threshold) in [
            ("rear_suspension", col("rear_suspension"), false, 0.002),
            ("front_tyre_load_rms", col("front_tyre_load"), true, 3050.0),
            ("omega_1", col("omega_1"), false, 4.9),
        ] {
            let k =
                rows.iter().filter(|r| if root { r[column].sqrt() > threshold } else { r[column] > threshold }).count();
            let e = &sum.exceedance[name];
            assert_eq!((e.count, e.threshold), (k as u64, threshold), "{name}");
            assert!(0 < k && k < 4321, "{name}: a threshold inside the spread ({k})");
            assert_eq!(e.probability, k as f64 / 4321.0);
            assert_eq!(e.ci95, Some(stats::wilson_interval(k as u64, 4321, Z95).unwrap()));
        }
    }

    /// A known answer: with only m_s random (normal, CoV 0.1), the body-bounce
    /// frequency ω₁ decreases with m_s (checked on a grid), so
    /// P(ω₁ > ω₁(m*)) = P(m_s < m*) = Φ(0.5) = 0.691462461274013 for
    /// m* = μ + σ/2 (scipy.stats.norm.cdf(0.5); the truncation at 0 lies 10σ
    /// away). The count over 20 000 samples is within 4 binomial standard
    /// errors of it, and Wilson's interval covers it.
    #[test]
    fn exceedance_of_a_monotone_output_is_the_normal_tail() {
        use crate::params::{Param, ParamValues};
        let mu = Param::Ms.info().table1;
        let base = spec(r#","samples":1"#);
        let omega1 = |ms: f64| {
            let p = ParamValues::table1().with(Param::Ms, ms).unwrap();
            let mut row = vec![0.0; base.n_outputs()];
            crate::montecarlo::evaluate(&p, &base, &mut row).unwrap();
            row[0]
        };
        let grid: Vec<f64> = (0..41).map(|i| omega1(mu * (0.6 + 0.02 * i as f64))).collect();
        assert!(grid.windows(2).all(|w| w[1] < w[0]), "ω₁ decreases with m_s");
        let t = omega1(mu * 1.05);
        let s = Config::from_json(&format!(
            r#"{{"parameters":{{"ms":{{"cov":0.1}}}},"samples":20000,"seed":9,"limits":{{"omega_1":{t}}}}}"#
        ))
        .unwrap()
        .to_spec()
        .unwrap();
        let e = s.run(2).unwrap().summary(s.seed).exceedance["omega_1"].clone();
        let want = 0.691462461274013;
        let sd = (want * (1.0 - want) / 20000.0f64).sqrt();
        assert!((e.probability - want).abs() < 4.0 * sd, "{} vs {want}", e.probability);
        let [lo, hi] = e.ci95.unwrap();
        assert!(lo < want && want < hi, "{:?}", e.ci95);
    }

    /// Bad targets and limits are field-named errors (strict reader: unknown
    /// keys too); good ones are echoed in the complete config.
    #[test]
    fn bad_targets_and_limits_name_their_field() {
        let cases = [
            (r#"{"target":{"output":"nope","statistic":"mean","relative_se":0.01}}"#, "target.output"),
            (r#"{"target":{"output":"omega_damped_1","statistic":"mean","relative_se":0.01}}"#, "target.output"),
            (r#"{"target":{"output":"body","statistic":"median","relative_se":0.01}}"#, "target.statistic"),
            (r#"{"target":{"output":"body","statistic":"mean","relative_se":0}}"#, "target.relative_se"),
            (r#"{"target":{"output":"body","statistic":"mean","relative_se":-1}}"#, "target.relative_se"),
            (r#"{"target":{"output":"body","statistic":"mean","relative_se":"x"}}"#, "target.relative_se"),
            (r#"{"target":{"output":"body","statistic":"mean"}}"#, "target"),
            (r#"{"target":{"output":"body","statistic":"mean","relative_se":0.1,"n":3}}"#, "target"),
            (r#"{"target":["body","mean",0.1]}"#, "target"),
            (r#"{"limits":{"bodyy":1}}"#, "limits.bodyy"),
            (r#"{"limits":{"body":"1"}}"#, "limits.body"),
            (r#"{"limits":{"body":-1e-4}}"#, "limits.body"),
            (r#"{"limits":[1]}"#, "limits"),
        ];
        for (text, field) in cases {
            let e = Config::from_json(text).and_then(|c| c.to_spec()).unwrap_err();
            assert!(e.field().starts_with(field), "{text}: {e} (field {:?})", e.field());
        }
        // An unknown output names itself: field limits.NAME, value NAME (not the threshold).
        let e = Config::from_json(r#"{"limits":{"body_rsm":0.04}}"#).and_then(|c| c.to_spec()).unwrap_err();
        match &e {
            Error::Invalid { field, value, rule, .. } => {
                assert_eq!((field.as_str(), value.as_str()), ("limits.body_rsm", "body_rsm"));
                assert!(rule.starts_with("is not an output of the modal method (one of: omega_1,"), "{rule}");
            }
            _ => panic!("{e:?}"),
        }
        let text = r#"{"method":"exact","target":{"output":"omega_damped_1","statistic":"p95","relative_se":0.01},
                       "limits":{"ride_av":0.5,"zeta_exact_2":0.3}}"#;
        let s = Config::from_json(text).unwrap().to_spec().unwrap();
        let back = serde_json::to_value(Config::from_spec(&s)).unwrap();
        assert_eq!(back["target"], serde_json::json!({"output":"omega_damped_1","statistic":"p95","relative_se":0.01}));
        assert_eq!(back["limits"], serde_json::json!({"ride_av":0.5,"zeta_exact_2":0.3}));
        let plain = serde_json::to_value(Config::from_spec(&spec(""))).unwrap();
        assert!(plain.get("target").is_none() && plain.get("limits").is_none(), "not echoed when not given");
        let all = crate::config::validate_config(
            &Config::from_json(
                r#"{"target":{"output":"x","statistic":"std","relative_se":0},"limits":{"y":1,"body":2}}"#,
            )
            .unwrap(),
        );
        let fields: Vec<&str> = all.iter().map(Error::field).collect();
        assert_eq!(fields, ["target.output", "target.relative_se", "limits.y"]);
    }

    /// A results document with a target and limits reads back; one whose
    /// numbers do not belong to its config is refused, naming the field.
    #[test]
    fn results_with_target_and_limits_read_back_strictly() {
        use crate::output::RunOutput;
        let s = spec(
            r#","samples":8000,"target":{"output":"body_rms","statistic":"mean","relative_se":0.004},"limits":{"body":1e-4}"#,
        );
        let run = RunOutput::new(&s, s.run(2).unwrap().summary(s.seed));
        let doc = serde_json::to_value(&run).unwrap();
        assert!(
            doc["target"]["met"].as_bool().unwrap() && doc["samples"].as_u64().unwrap() < 8000,
            "{}",
            doc["target"]
        );
        assert_eq!(RunOutput::from_document(doc.clone()).unwrap(), run);
        let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut d = doc.clone();
            edit(&mut d);
            RunOutput::from_document(d).unwrap_err().field().to_string()
        };
        assert_eq!(refused(&|d| d["target"]["met"] = false.into()), "samples");
        assert_eq!(refused(&|d| d["target"]["samples"] = 8000.into()), "target.samples");
        assert_eq!(refused(&|d| d["target"]["relative_se"] = 0.1.into()), "target");
        assert_eq!(refused(&|d| d["target"]["se"] = 1.0.into()), "target.met");
        assert_eq!(refused(&|d| d["exceedance"]["body"]["count"] = 1.into()), "exceedance.body.probability");
        assert_eq!(refused(&|d| d["exceedance"]["body"]["threshold"] = 2e-4.into()), "exceedance.body.threshold");
        assert_eq!(
            refused(&|d| {
                d["exceedance"].as_object_mut().unwrap().remove("body");
            }),
            "exceedance"
        );
        assert_eq!(
            refused(&|d| {
                d.as_object_mut().unwrap().remove("target");
            }),
            "target"
        );
        assert_eq!(refused(&|d| d["exceedance"]["body"]["extra"] = 1.into()), "exceedance.body.extra");
    }

    /// The report prints the target (met, at what N) and the limits among
    /// the inputs, the exceedance table, the convergence charts and the
    /// threshold on the histogram, and its embedded run reads back.
    #[test]
    fn the_report_shows_target_limits_and_convergence() {
        let s = spec(
            r#","samples":6000,"target":{"output":"body","statistic":"mean","relative_se":0.01},"limits":{"body":0.002}"#,
        );
        let acc = s.run(2).unwrap();
        let sum = acc.summary(s.seed);
        assert!(sum.target.as_ref().unwrap().met && sum.samples < 6000);
        let html = crate::report::render(&crate::report::ReportInput::new(&s, &acc, "today")).unwrap();
        for part in
            ["<h2>Convergence target and limits</h2>", "<h2>Exceedance probabilities</h2>", "<h2>Convergence</h2>"]
        {
            assert!(html.contains(part), "{part}");
        }
        assert!(html.contains(&format!("N = {}, seed", sum.samples)) && !html.contains("Partial run"));
        assert!(html.contains("<title>threshold 0.0020000</title>"), "threshold on the body histogram");
        let imported = crate::report::import_run(&html).unwrap();
        assert_eq!(imported.run.unwrap().unwrap().summary, sum);
    }

    /// Sensitivity, interval bounds and sweeps refuse a target or limits, naming the field.
    #[test]
    fn fixed_n_analyses_refuse_targets_and_limits() {
        let t = spec(r#","target":{"output":"body","statistic":"mean","relative_se":0.01}"#);
        assert_eq!(refuse(&t, "halfcar sensitivity").unwrap_err().field(), "target");
        let l = spec(r#","limits":{"pitch_rms":0.01}"#);
        assert_eq!(refuse(&l, "halfcar interval").unwrap_err().field(), "limits.pitch_rms");
        assert!(refuse(&spec(""), "halfcar sweep").is_ok());
        let thresholds = histogram_thresholds(Method::Modal, &l.limits);
        assert_eq!(thresholds.get("pitch"), Some(&(0.01 * 0.01)));
    }
}
