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

use crate::error::{Error, Num};
use crate::montecarlo::{outputs, rms_outputs};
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
        let start = crate::montecarlo::Quantity::MeanSquare.columns().start;
        rms_outputs().iter().position(|o| o.key == name).map(|r| Series::Rms { column: start + r, response: r })
    }

    /// A sample's value of this output from its column's value.
    fn value(self, x: f64) -> f64 {
        match self {
            Series::Column(_) => x,
            // As the r.m.s. moments: a mean square is ≥ 0, max(0) keeps a rounding −0 from NaN.
            Series::Rms { .. } => x.max(0.0).sqrt(),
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
        }
    }
    errors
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
    /// Wilson's 95 % score interval of the probability.
    pub ci95: [f64; 2],
    /// k, the samples above the threshold.
    pub count: u64,
}

impl Exceedance {
    /// `count` of `n` samples above `threshold` (None for n = 0).
    pub fn new(threshold: f64, count: u64, n: u64) -> Option<Self> {
        let ci95 = stats::wilson_interval(count, n, Z95)?;
        Some(Exceedance { threshold, probability: count as f64 / n as f64, ci95, count })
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
            let root = |x: f64| if rms { x.max(0.0).sqrt() } else { x };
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

    /// Count the exceedances of column `c`'s batch values.
    pub fn count(&mut self, c: usize, column: &[f64]) {
        for (_, threshold, series, count) in self.limits.iter_mut().filter(|l| l.2.column() == c) {
            *count += column.iter().filter(|&&x| series.value(x) > *threshold).count() as u64;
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

    /// The exceedance of each limit over `n` samples merged (empty before any).
    pub fn exceedance(&self, n: u64) -> BTreeMap<String, Exceedance> {
        self.limits
            .iter()
            .filter_map(|(k, x, _, count)| Exceedance::new(*x, *count, n).map(|e| (k.clone(), e)))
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
