//! Monte-Carlo simulation (paper section 3): random vehicles, batches, and
//! the accumulation of their outputs.
//!
//! Reproducibility: sample `i` draws its parameters from its own ChaCha8
//! stream (key from the seed, stream number `i`: [`crate::stream`]), always
//! twelve draws in [`Param::ALL`] order, so a sample's values depend only on
//! `(seed, i)`.
//! Samples are grouped in batches of [`BATCH_SIZE`]; batch statistics are
//! merged in batch order. Results are therefore bit-identical for any number
//! of threads or web workers, and between native and wasm builds (all
//! transcendental functions come from the `libm` crate).

use crate::error::{Error, Num, Result, Rule};
use crate::inputs::marginal::four_digits as sig4;
use crate::inputs::{Copula, Correlation, Marginal, Wheelbase};
use crate::numerics::max_num;
use crate::params::{Param, ParamValues, N_PARAMS};
use crate::ride::{road_words, Comfort, Seat};
use crate::road::{Band, Road};
use crate::sampling::{Design, Scheme};
use crate::spectral::Options;
use crate::spectral::{Method, Response, ResponseAnalysis, N_RESPONSES};
use crate::stats::{histogram, Histogram, Moments, Summary};
use crate::stream::{SampleStream, SampleStreams};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeMap;

/// Samples per batch (fixed: part of the reproducibility contract). 1000
/// keeps the per-batch cost of a page worker (messages, typed arrays, the
/// merge on the main thread) near 1 % of a batch (3 ms modal, 10 ms exact).
pub const BATCH_SIZE: usize = 1000;
/// Largest accepted number of samples.
pub const MAX_SAMPLES: u64 = 10_000_000;
/// Largest seed: 2⁵³ − 1, so that JavaScript numbers carry it exactly.
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Samples kept per output for quantiles, histograms and export; beyond
/// this, quantiles use the first `KEEP_CAP` samples (moments use all).
pub const KEEP_CAP: usize = 200_000;
/// Redraws allowed for one parameter of one sample before giving up: never
/// reached by a config that validates. A draw x = μ + σz is ≤ 0 with
/// p = Φ(−1/CoV) < Φ(−1) = 0.1587 for every accepted CoV < 1, so one
/// parameter of one sample fails with p^(MAX_REDRAWS + 1) < 10^−7992 and a
/// run of 12 parameters × [`MAX_SAMPLES`] with less than 10^−7984
/// (`tests::redraws_never_run_out`); a sample that succeeds today used fewer.
const MAX_REDRAWS: u32 = 10_000;

/// Largest accepted probability that a run stops at a sample its laws
/// allow but the run cannot take (an unbounded l1 reaching a fixed
/// wheelbase's L): one run in a million.
pub const MAX_RUN_FAILURE: f64 = 1e-6;

/// A truncated normal whose mean moves up by more than this fraction of the
/// given mean gets a note ([`Uncertainty::warnings`]).
const TRUNCATION_NOTE: f64 = 1e-3;

pub use crate::inputs::Distribution;

/// Mean, coefficient of variation and distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParamSpec {
    /// Mean μ (units of the parameter).
    pub mean: f64,
    /// Coefficient of variation ν = σ/μ, in [0, 1).
    pub cov: f64,
    /// Distribution.
    pub distribution: Distribution,
}

/// The uncertain vehicle: a validated [`ParamSpec`] for each parameter, the
/// Gaussian copula of their correlations and the wheelbase constraint.
///
/// How sample i is drawn (every path a pure function of the seed, i and N):
/// - **the paper's draw** (random sampling, every parameter `normal` or
///   `fixed`, no correlation; the wheelbase either way): the numbers of the
///   releases before these input models, bit for bit. Parameter k takes the
///   k-th polar-method normal of sample i's stream, x = μ + σz, redrawn
///   (from the next normal) while x ≤ 0.
/// - **every other random-sampling run** (another family, or a correlation):
///   the twelve z_k are the first twelve polar-method normals of the stream
///   (the paper's draw's, without redraws, so runs that differ only in a
///   family or a correlation share their random numbers), z' = L z, and
///   x_k = F_k⁻¹(Φ(z'_k)) ([`Marginal::from_normal`]). A normal marginal
///   there is its truncated normal's exact inverse (the distribution the
///   redraw samples), which equals μ + σz' bit for bit wherever the mass cut
///   off is below the doubles' resolution; no redraws are counted.
/// - **LHS and Sobol'** ([`crate::sampling::Design`]): the design's point
///   u ∈ (0, 1)¹² (coordinate k for parameter k); without a correlation
///   x_k = F_k⁻¹(u_k), with one z = Φ⁻¹(u), z' = L z, x_k = F_k⁻¹(Φ(z'_k)).
///
/// With `geometry.wheelbase = "fixed"`, l2 = L − l1 replaces the drawn l2
/// (whose CoV is 0), L = mean(l1) + mean(l2).
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    specs: [ParamSpec; N_PARAMS],
    mean: ParamValues,
    marginals: [Marginal; N_PARAMS],
    correlation: Vec<Correlation>,
    copula: Option<Copula>,
    wheelbase: Wheelbase,
    /// Whether the paper's draw (the first path above) applies to random sampling.
    paper_draw: bool,
}

impl Uncertainty {
    /// Validate: each mean finite, > 0 and within the parameter's accepted
    /// range; each CoV finite, in [0, 1) and one its family can take. The
    /// first of [`Uncertainty::errors`]. No correlation, free wheelbase.
    pub fn new(specs: [ParamSpec; N_PARAMS]) -> Result<Self> {
        Self::with_model(specs, &[], Wheelbase::Free)
    }

    /// [`Uncertainty::new`] with correlated inputs and a wheelbase
    /// constraint: the first of [`Uncertainty::model_errors`].
    pub fn with_model(specs: [ParamSpec; N_PARAMS], correlation: &[Correlation], wheelbase: Wheelbase) -> Result<Self> {
        if let Some(e) = Self::model_errors(&specs, correlation, wheelbase, 0).into_iter().next() {
            return Err(e);
        }
        let mean = ParamValues::new(specs.map(|s| s.mean))?;
        let mut marginals = [Marginal::Fixed { x: 0.0 }; N_PARAMS];
        for p in Param::ALL {
            let s = specs[p.index()];
            marginals[p.index()] = Marginal::new(p, s.distribution, s.mean, s.cov)?;
        }
        let copula = Copula::new(correlation)?;
        let paper_draw = copula.is_none()
            && specs.iter().all(|s| matches!(s.distribution, Distribution::Normal | Distribution::Fixed));
        Ok(Uncertainty { specs, mean, marginals, correlation: correlation.to_vec(), copula, wheelbase, paper_draw })
    }

    /// Every rule the specs break, in [`Param::ALL`] order, at most one error
    /// per field (`parameters.P.mean`, `parameters.P.cov`).
    pub fn errors(specs: &[ParamSpec; N_PARAMS]) -> Vec<Error> {
        let mut errors = Vec::new();
        for p in Param::ALL {
            let s = specs[p.index()];
            let info = p.info();
            let field = format!("parameters.{}.mean", info.key);
            let mut mean_ok = false;
            if !(s.mean.is_finite() && s.mean > 0.0) {
                errors.push(Error::invalid(field, Num(s.mean), "must be finite and > 0").with(Rule::Positive));
            } else if s.mean < info.min || s.mean > info.max {
                errors.push(
                    Error::invalid(
                        field,
                        Num(s.mean),
                        format!("must lie within [{:e}, {:e}] {} (supported range)", info.min, info.max, info.unit),
                    )
                    .with(Rule::Range {
                        lo: info.min,
                        hi: info.max,
                        lo_open: false,
                        hi_open: false,
                        unit: info.unit.into(),
                        supported: true,
                    }),
                );
            } else {
                mean_ok = true;
            }
            if !(s.cov.is_finite() && (0.0..1.0).contains(&s.cov)) {
                errors.push(
                    Error::invalid(format!("parameters.{}.cov", info.key), Num(s.cov), "must be in [0, 1)").with(
                        Rule::Range {
                            lo: 0.0,
                            hi: 1.0,
                            lo_open: false,
                            hi_open: true,
                            unit: String::new(),
                            supported: false,
                        },
                    ),
                );
            } else if mean_ok {
                if let Err(e) = Marginal::new(p, s.distribution, s.mean, s.cov) {
                    errors.push(e);
                }
            }
        }
        errors
    }

    /// [`Uncertainty::errors`], then the wheelbase's (`parameters.l2.cov`
    /// must be 0 when it is fixed; a bounded l1 must stay below L; an
    /// unbounded l1 must reach L in none of the run's `samples` samples but
    /// with a probability below [`MAX_RUN_FAILURE`]) and the correlation's
    /// ([`Copula::errors`]). `samples` 0: the laws alone, for no run.
    pub fn model_errors(
        specs: &[ParamSpec; N_PARAMS],
        correlation: &[Correlation],
        wheelbase: Wheelbase,
        samples: u64,
    ) -> Vec<Error> {
        let mut errors = Self::errors(specs);
        if wheelbase == Wheelbase::Fixed {
            let (l1, l2) = (specs[Param::L1.index()], specs[Param::L2.index()]);
            let field_l2 = "parameters.l2.cov";
            if l2.cov != 0.0 && !errors.iter().any(|e| e.field() == field_l2) {
                errors.push(Error::invalid(
                    field_l2,
                    Num(l2.cov),
                    "with geometry.wheelbase = \"fixed\", l2 = L − l1 is not drawn: its cov must be 0 (or left out)",
                ));
            }
            let wheelbase_m = l1.mean + l2.mean;
            if let Ok(m) = Marginal::new(Param::L1, l1.distribution, l1.mean, l1.cov) {
                // A bounded family must stay below L.
                let top = m.upper_bound();
                if top.is_finite()
                    && top >= wheelbase_m
                    && !errors.iter().any(|e| e.field().starts_with("parameters.l"))
                {
                    errors.push(Error::invalid(
                        "parameters.l1.cov",
                        Num(l1.cov),
                        format!(
                            "with geometry.wheelbase = \"fixed\", l1 reaches {} m ≥ L = {} m, where l2 = L − l1 ≤ 0",
                            Num(m.upper_bound()),
                            Num(wheelbase_m)
                        ),
                    ));
                }
                // Unbounded (normal, lognormal): each sample's l1 has the marginal's
                // law whatever the scheme (a design's points are uniform one by one)
                // or the copula, so P(some sample reaches L) ≤ N·P(l1 ≥ L), the union
                // bound. A run that would stop at such a sample with a fair chance is
                // refused here rather than at sample 298 758.
                let per_sample = m.upper_tail(wheelbase_m);
                let run = (samples as f64 * per_sample).min(1.0);
                if top.is_infinite()
                    && run > MAX_RUN_FAILURE
                    && !errors.iter().any(|e| e.field().starts_with("parameters.l"))
                {
                    errors.push(Error::invalid(
                        "parameters.l1.cov",
                        Num(l1.cov),
                        format!(
                            "with geometry.wheelbase = \"fixed\", {} l1 reaches L = {} m (where l2 = L − l1 ≤ 0) \
                             with probability {:.1e} per sample, up to {:.1e} in N = {samples} samples (above {:e}), \
                             and the run would stop at that sample: reduce l1's cov or N, or bound l1 (uniform, \
                             triangular)",
                            l1.distribution.key(),
                            Num(wheelbase_m),
                            per_sample,
                            run,
                            MAX_RUN_FAILURE,
                        ),
                    ));
                }
            }
            if correlation.iter().any(|c| c.a == Param::L2 || c.b == Param::L2) {
                errors.push(Error::invalid(
                    "correlation",
                    "l2",
                    "with geometry.wheelbase = \"fixed\", l2 = L − l1 is not drawn: it takes no correlation",
                ));
            }
        }
        errors.extend(Copula::errors(correlation));
        errors
    }

    /// Table 1 means with the same CoV `n` for every parameter.
    pub fn table1_with_cov(n: f64) -> Result<Self> {
        Self::new(Param::ALL.map(|p| ParamSpec { mean: p.info().table1, cov: n, distribution: Distribution::Normal }))
    }

    /// The spec of one parameter.
    pub fn spec(&self, p: Param) -> ParamSpec {
        self.specs[p.index()]
    }

    /// All specs in [`Param::ALL`] order.
    pub fn specs(&self) -> &[ParamSpec; N_PARAMS] {
        &self.specs
    }

    /// The marginal distribution of one parameter.
    pub fn marginal(&self, p: Param) -> &Marginal {
        &self.marginals[p.index()]
    }

    /// Notes on parameters whose drawn law does not have the mean and σ the
    /// config gives: a `normal` is conditioned on x > 0, which moves its mean
    /// up by σ·φ(α)/Φ(−α) (α = −1/CoV; [`Marginal::mean`]). Below CoV ≈ 0.3
    /// the shift is under 0.1 % of the mean and nothing is said; at CoV 0.5
    /// it is 2.8 %, at 0.99 28 %. Then the correlation pairs that have no
    /// effect because a parameter of theirs is not drawn (CoV 0).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        for p in Param::ALL {
            let m = &self.marginals[p.index()];
            let Marginal::Normal { cut, .. } = *m else { continue };
            let s = self.specs[p.index()];
            let (mean, std, sigma) = (m.mean(), m.std(), s.cov * s.mean);
            if mean - s.mean <= TRUNCATION_NOTE * s.mean {
                continue;
            }
            let unit = p.info().unit;
            let pct = |x: f64, of: f64| format!("{:+.1} %", 100.0 * (x / of - 1.0));
            w.push(format!(
                "parameters.{key}: its normal distribution with CoV {cov} is cut off at 0, which removes \
                 {cut:.1} % of it, so the values drawn have mean {mean} {unit} ({dm}) and σ {std} {unit} ({ds}), \
                 not the {mu} and {sigma} {unit} given; the lognormal family keeps both (docs/validation.md, \
                 section 8)",
                key = p.key(),
                cov = Num(s.cov),
                cut = 100.0 * cut,
                mean = sig4(mean),
                dm = pct(mean, s.mean),
                std = sig4(std),
                ds = pct(std, sigma),
                mu = sig4(s.mean),
                sigma = sig4(sigma),
            ));
        }
        // A pair with a parameter that is not drawn (CoV 0, or `fixed`) correlates
        // nothing: the joint law of the drawn parameters is the copula's on their
        // own pairs. Accepted as before (a config that ran still runs), but said.
        for (i, c) in self.correlation.iter().enumerate() {
            let constant: Vec<&str> =
                [c.a, c.b].into_iter().filter(|p| self.specs[p.index()].cov == 0.0).map(|p| p.key()).collect();
            if constant.is_empty() {
                continue;
            }
            w.push(format!(
                "correlation[{i}]: the pair {a}–{b} (ρ = {rho}) has no effect: {which} {has} CoV 0 (not drawn), so \
                 no sample changes; give {which} a CoV or remove the pair",
                a = c.a.key(),
                b = c.b.key(),
                rho = Num(c.rho),
                which = constant.join(" and "),
                has = if constant.len() == 1 { "has" } else { "have" },
            ));
        }
        w
    }

    /// The correlation pairs, as given.
    pub fn correlation(&self) -> &[Correlation] {
        &self.correlation
    }

    /// The wheelbase constraint.
    pub fn wheelbase(&self) -> Wheelbase {
        self.wheelbase
    }

    /// Whether every parameter is independent (no correlation, free wheelbase).
    pub fn independent(&self) -> bool {
        self.copula.is_none() && self.wheelbase == Wheelbase::Free
    }

    /// The most redraws parameter `p` can have in `samples` samples drawn by
    /// `scheme`: only the paper's draw (random sampling) redraws, only a
    /// normal parameter with a CoV > 0 (x = μ > 0 otherwise), at most
    /// [`MAX_REDRAWS`] per sample; 0 for every other path.
    pub fn max_redraws(&self, p: Param, scheme: Scheme, samples: u64) -> u64 {
        let s = self.specs[p.index()];
        let can = scheme == Scheme::Random && self.paper_draw && s.distribution == Distribution::Normal && s.cov > 0.0;
        if can {
            u64::from(MAX_REDRAWS).saturating_mul(samples)
        } else {
            0
        }
    }

    /// Whether every parameter is `normal` or `fixed`.
    pub fn all_normal(&self) -> bool {
        self.specs.iter().all(|s| matches!(s.distribution, Distribution::Normal | Distribution::Fixed))
    }

    /// The mean vehicle.
    pub fn mean_vehicle(&self) -> ParamValues {
        self.mean
    }

    /// Draw sample `index` of a run seeded `seed` with **random** sampling:
    /// its parameters and the number of redraws per parameter caused by
    /// truncation at zero (the paper's draw only). A run's sample under any
    /// scheme is [`RunSpec::sample`].
    pub fn draw(&self, seed: u64, index: u64) -> Result<(ParamValues, [u32; N_PARAMS])> {
        self.draw_from(&SampleStreams::new(seed), index)
    }

    /// [`Uncertainty::draw`] with the run's key already derived from its
    /// seed (once per batch rather than once per sample).
    pub fn draw_from(&self, streams: &SampleStreams, index: u64) -> Result<(ParamValues, [u32; N_PARAMS])> {
        let mut rng = streams.stream(index);
        let mut normal = PolarNormal::new(&mut rng);
        let mut values = [0.0; N_PARAMS];
        let mut redraws = [0u32; N_PARAMS];
        if self.paper_draw {
            for p in Param::ALL {
                let s = self.specs[p.index()];
                let sigma = s.cov * s.mean;
                let mut x = s.mean + sigma * normal.next();
                while x <= 0.0 {
                    redraws[p.index()] += 1;
                    if redraws[p.index()] > MAX_REDRAWS {
                        return Err(Error::invalid(
                            format!("parameters.{}.cov", p.key()),
                            Num(s.cov),
                            "too large: positive values cannot be drawn",
                        ));
                    }
                    x = s.mean + sigma * normal.next();
                }
                values[p.index()] = x;
            }
        } else {
            let mut z: [f64; N_PARAMS] = std::array::from_fn(|_| normal.next());
            if let Some(c) = &self.copula {
                c.correlate(&mut z);
            }
            for (x, (m, z)) in values.iter_mut().zip(self.marginals.iter().zip(z)) {
                *x = m.from_normal(z);
            }
        }
        Ok((self.finish(values, index)?, redraws))
    }

    /// The vehicle at a design point u ∈ (0, 1)¹² (coordinate k for
    /// parameter k in [`Param::ALL`] order): x_k = F_k⁻¹(u_k), or through
    /// the copula z = Φ⁻¹(u), z' = L z, x_k = F_k⁻¹(Φ(z'_k)).
    pub fn draw_point(&self, u: &[f64; N_PARAMS], index: u64) -> Result<ParamValues> {
        let mut values = [0.0; N_PARAMS];
        match &self.copula {
            None => {
                for (x, (m, &u)) in values.iter_mut().zip(self.marginals.iter().zip(u)) {
                    *x = m.inverse_cdf(u);
                }
            }
            Some(c) => {
                let mut z = u.map(crate::inputs::normal::inverse);
                c.correlate(&mut z);
                for (x, (m, z)) in values.iter_mut().zip(self.marginals.iter().zip(z)) {
                    *x = m.from_normal(z);
                }
            }
        }
        self.finish(values, index)
    }

    /// The wheelbase constraint, then the checks of [`ParamValues::new`].
    fn finish(&self, mut values: [f64; N_PARAMS], index: u64) -> Result<ParamValues> {
        if self.wheelbase == Wheelbase::Fixed {
            let (l1, l2) = (Param::L1.index(), Param::L2.index());
            let wheelbase_m = self.mean.get(Param::L1) + self.mean.get(Param::L2);
            let rest = wheelbase_m - values[l1];
            if !(rest > 0.0) {
                return Err(Error::invalid(
                    "geometry.wheelbase",
                    "fixed",
                    format!(
                        "sample {index} draws l1 = {} m ≥ L = {} m, so l2 = L − l1 ≤ 0: reduce l1's cov or \
                         bound it (uniform, triangular)",
                        Num(values[l1]),
                        Num(wheelbase_m)
                    ),
                ));
            }
            values[l2] = rest;
        }
        ParamValues::new(values)
    }
}

/// Where a run's samples come from: the per-sample streams (random
/// sampling) or an LHS / Sobol' design. Made once per batch.
pub struct Sampler<'a> {
    uncertainty: &'a Uncertainty,
    streams: SampleStreams,
    design: Option<Design>,
}

impl<'a> Sampler<'a> {
    /// The sampler of a run of `samples` samples seeded `seed`.
    pub fn new(uncertainty: &'a Uncertainty, scheme: Scheme, seed: u64, samples: u64) -> Self {
        Sampler { uncertainty, streams: SampleStreams::new(seed), design: Design::new(scheme, seed, samples) }
    }

    /// Sample `index`: its parameters and its redraws per parameter.
    pub fn draw(&self, index: u64) -> Result<(ParamValues, [u32; N_PARAMS])> {
        match &self.design {
            None => self.uncertainty.draw_from(&self.streams, index),
            Some(d) => Ok((self.uncertainty.draw_point(&d.point(index), index)?, [0; N_PARAMS])),
        }
    }
}

/// Standard normal deviates by Marsaglia's polar method, both of each
/// accepted pair used (libm logarithm; the square root is IEEE, correctly
/// rounded on every platform). Parameter k of a sample takes deviate k of
/// its stream (plus its redraws), so runs that vary different parameters
/// share their draws (common random numbers across the study's rows).
struct PolarNormal<'a> {
    rng: &'a mut SampleStream,
    spare: Option<f64>,
}

impl<'a> PolarNormal<'a> {
    fn new(rng: &'a mut SampleStream) -> Self {
        PolarNormal { rng, spare: None }
    }

    fn next(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        loop {
            let u = 2.0 * self.rng.next_f64() - 1.0;
            let v = 2.0 * self.rng.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * libm::log(s) / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }
}

/// A complete, validated Monte-Carlo run description.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Parameter means, CoVs and distributions.
    pub uncertainty: Uncertainty,
    /// Road roughness, speed and rear input.
    pub road: Road,
    /// Seat position (the seat-acceleration outputs).
    pub seat: Seat,
    /// Integration band.
    pub band: Band,
    /// Response method.
    pub method: Method,
    /// Number of samples N, 1 ≤ N ≤ [`MAX_SAMPLES`].
    pub samples: u64,
    /// Seed, 0 ≤ seed ≤ [`MAX_SEED`].
    pub seed: u64,
    /// Sampling scheme (config key `sampling`): random, LHS or Sobol'.
    pub sampling: Scheme,
    /// Convergence target: stop after the first batch at which it is met
    /// (`samples` is then the maximum); see [`crate::convergence`].
    pub target: Option<crate::convergence::Target>,
    /// Exceedance thresholds by output name: P(output > threshold) with its
    /// Wilson interval ([`crate::convergence`]).
    pub limits: crate::convergence::Limits,
}

/// Whether sample i of two runs takes the same random numbers (common
/// random numbers), so that their differences are correlated rather than
/// independent. Each run is its spec and its summary (for the redraws).
///
/// The rule, from how sample i is drawn ([`Uncertainty`], [`Sampler`]):
/// - the same seed and the same scheme (random, LHS and Sobol' place their
///   points differently);
/// - for LHS the same N: its strata and their pairing depend on N. Random
///   streams and the Sobol' sequence do not (point i is a function of the
///   seed and i alone), so runs of different N share their first samples;
/// - no redraws in either run: the paper's draw takes the k-th normal of the
///   stream for parameter k only until a draw is redrawn at x ≤ 0, which
///   shifts every later parameter of that sample onto other numbers.
///
/// Everything else (means, CoVs, families, correlation, wheelbase, road,
/// seat, band, method) maps the same random numbers to other vehicles: the
/// numbers stay common (the paper's draw and the copula's path both take
/// the first twelve normals of the stream; LHS and Sobol' the design point).
pub fn common_random_numbers(a: (&RunSpec, &RunSummary), b: (&RunSpec, &RunSummary)) -> bool {
    let ((sa, ra), (sb, rb)) = (a, b);
    let redrew = |r: &RunSummary| r.redraws.values().any(|&n| n > 0);
    sa.seed == sb.seed
        && sa.sampling == sb.sampling
        && (sa.sampling != Scheme::Lhs || sa.samples == sb.samples)
        && !redrew(ra)
        && !redrew(rb)
}

/// The quantities a run outputs, each a block of consecutive columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// ω₁…ω₄: undamped natural frequencies, ascending (eq. 13), rad/s.
    Omega,
    /// ζ₁…ζ₄: modal damping ratios (eq. 14).
    Zeta,
    /// The twelve mean squares (eqs. 16–21), in [`Response::ALL`] order.
    MeanSquare,
    /// Damped natural frequencies Im λ of the coupled system (exact method only), rad/s.
    OmegaDamped,
    /// True damping ratios −Re λ/|λ| of the coupled system (exact method only).
    ZetaExact,
}

/// The column table, in column order: each quantity, its number of
/// columns, and whether only the exact method outputs it. The exact-only
/// quantities come last, so a modal run's columns are a prefix of an exact
/// run's. Column offsets, counts, keys and labels all derive from this.
const COLUMNS: [(Quantity, usize, bool); 5] = [
    (Quantity::Omega, 4, false),
    (Quantity::Zeta, 4, false),
    (Quantity::MeanSquare, N_RESPONSES, false),
    (Quantity::OmegaDamped, 4, true),
    (Quantity::ZetaExact, 4, true),
];

impl Quantity {
    /// The columns this quantity occupies.
    pub const fn columns(self) -> std::ops::Range<usize> {
        let mut start = 0;
        let mut k = 0;
        while k < COLUMNS.len() {
            let (q, width, _) = COLUMNS[k];
            if q as usize == self as usize {
                return start..start + width;
            }
            start += width;
            k += 1;
        }
        panic!("every quantity is in the column table")
    }

    /// Description of column `j` (0-based) of this quantity.
    fn info(self, j: usize) -> OutputInfo {
        let n = j + 1;
        let (key, label, unit, group) = match self {
            Quantity::Omega => {
                (format!("omega_{n}"), format!("natural frequency ω{n} (undamped)"), "rad/s".into(), "frequency")
            }
            Quantity::Zeta => {
                (format!("zeta_{n}"), format!("modal damping ratio ζ{n} (eq. 14)"), "–".into(), "damping")
            }
            Quantity::MeanSquare => {
                let r = Response::ALL[j].info();
                (r.key.into(), format!("mean square of {}", r.label), r.unit.into(), "mean_square")
            }
            Quantity::OmegaDamped => (
                format!("omega_damped_{n}"),
                format!("damped natural frequency ω{n},d (exact)"),
                "rad/s".into(),
                "damped_mode",
            ),
            Quantity::ZetaExact => {
                (format!("zeta_exact_{n}"), format!("true damping ratio ζ{n} (exact)"), "–".into(), "damped_mode")
            }
        };
        OutputInfo { key, label, unit, group, of: None }
    }
}

/// Number of output columns of a run with `method`.
pub const fn n_outputs(method: Method) -> usize {
    let mut n = 0;
    let mut k = 0;
    while k < COLUMNS.len() {
        let (_, width, exact_only) = COLUMNS[k];
        if !exact_only || matches!(method, Method::Exact) {
            n += width;
        }
        k += 1;
    }
    n
}

/// Description of one Monte-Carlo output column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputInfo {
    /// Output name (`omega_1`, `body`, …).
    pub key: String,
    /// Meaning.
    pub label: String,
    /// Unit.
    pub unit: String,
    /// `frequency`, `damping`, `mean_square`, `damped_mode`, or `rms`.
    pub group: &'static str,
    /// For an r.m.s.: the mean-square output it is the root of (its key in
    /// [`RunSummary::rms`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub of: Option<String>,
}

/// Output columns of a run with `method`, in column order: ω₁…ω₄ (rad/s),
/// ζ₁…ζ₄ (eq. 14), the twelve mean squares, and for the exact method the
/// damped natural frequencies and true damping ratios (the column table).
pub fn outputs(method: Method) -> Vec<OutputInfo> {
    COLUMNS
        .iter()
        .filter(|&&(_, _, exact_only)| !exact_only || method == Method::Exact)
        .flat_map(|&(q, width, _)| (0..width).map(move |j| q.info(j)))
        .collect()
}

/// The r.m.s. √max(0, x) of a mean square `x`: a mean square is ≥ 0, and the
/// max keeps a rounding −0 from becoming NaN. (`max_num`, not `f64::max`,
/// which is a call of libm's fmax in wasm: this runs once per value.)
#[inline]
pub fn rms_of(mean_square: f64) -> f64 {
    max_num(0.0, mean_square).sqrt()
}

/// The r.m.s. √(mean square) of each mean-square output, as
/// [`RunSummary::rms`] gives them (under the mean square's key, `of`):
/// keys `body_rms`, …, group `rms`, in m, rad, N, m/s², rad/s².
pub fn rms_outputs() -> Vec<OutputInfo> {
    Response::ALL
        .iter()
        .map(|r| {
            let i = r.info();
            OutputInfo {
                key: i.rms_key.into(),
                label: format!("r.m.s. of {}", i.label),
                unit: i.rms_unit.into(),
                group: "rms",
                of: Some(i.key.into()),
            }
        })
        .collect()
}

/// What the evaluation of one vehicle reports besides its outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SampleNotes {
    /// The band integrals fell back to adaptive quadrature.
    pub quadrature: bool,
    /// The modal analysis coupled a cluster of close modes
    /// ([`crate::modal::Coupling`]): the ζ outputs, and with the modal method
    /// the mean squares, are then not eq. (14)'s decoupled ones.
    pub modal_coupled: bool,
}

/// Evaluate one vehicle: write its outputs (in [`outputs`] order) into `out`,
/// which holds [`n_outputs`] values. Returns whether the band integrals fell
/// back to quadrature and whether a cluster of close modes was coupled.
pub fn evaluate(p: &ParamValues, spec: &RunSpec, out: &mut [f64]) -> Result<SampleNotes> {
    let method = spec.method;
    let options = Options { damped_modes: method == Method::Exact, seat: spec.seat };
    let a = ResponseAnalysis::with_options(p, &spec.road, &spec.band, method, &options)?;
    out[Quantity::Omega.columns()].copy_from_slice(&a.modal.omega_rad_s);
    out[Quantity::Zeta.columns()].copy_from_slice(&a.modal.zeta);
    out[Quantity::MeanSquare.columns()].copy_from_slice(&a.mean_square);
    if let Some(d) = &a.damped {
        for (x, m) in out[Quantity::OmegaDamped.columns()].iter_mut().zip(&d.modes) {
            *x = m.omega_d_rad_s;
        }
        for (x, m) in out[Quantity::ZetaExact.columns()].iter_mut().zip(&d.modes) {
            *x = m.zeta;
        }
    }
    if let Some(bad) = out.iter().position(|x| !x.is_finite()) {
        return Err(Error::numerical(format!("output {}", outputs(method)[bad].key), "result is not finite"));
    }
    Ok(SampleNotes { quadrature: a.used_quadrature, modal_coupled: a.modal_coupled() })
}

/// Outputs of one batch of samples, reduced where they were computed (a
/// thread, a worker): the merge in batch order then adds each column's
/// moments and copies values only while the run keeps samples.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchResult {
    /// Batch number.
    pub index: usize,
    /// Samples in this batch.
    pub count: usize,
    /// `n_outputs × count` values, column-major: output `c` of sample `k`
    /// at `c·count + k`, so that merging copies each output's values
    /// contiguously. Only for a batch that starts below [`KEEP_CAP`]
    /// ([`keeps_values`]); empty after it, where no value is kept (the
    /// moments carry the batch).
    pub values: Vec<f64>,
    /// [`Moments::of_values`] of each output column, then of each mean
    /// square's r.m.s. √max(0, x) in [`Response::ALL`] order: `n_outputs +
    /// N_RESPONSES` entries.
    pub moments: Vec<Moments>,
    /// Values above each limit's threshold, in the order of the run's limits
    /// (the config's, by name).
    pub exceedances: Vec<u64>,
    /// Redraws per parameter, in [`Param::ALL`] order.
    pub redraws: [u64; N_PARAMS],
    /// Samples whose band integrals used the quadrature fallback.
    pub quadrature_fallbacks: u64,
    /// Samples whose modal analysis coupled a cluster of close modes.
    pub modal_coupled: u64,
    /// A stop instead of results ([`RunSpec::run_batch`]): a sample of this
    /// batch is outside the supported range, so the run ends after the
    /// batches before it. Such a batch has no samples (`count` 0).
    pub stopped: Option<Stopped>,
}

/// Why a run ended before its N: the first sample the core refused (outside
/// the supported range, an [`Error::Numerical`]) and the core's message. The
/// run keeps the whole batches before that sample's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stopped {
    /// The sample refused (0-based, as `simulate --vehicle` counts).
    pub sample: u64,
    /// The core's message for it (with the sample's drawn parameters).
    pub reason: String,
}

/// Whether batch `index` carries its values: the run keeps the first
/// [`KEEP_CAP`] samples for quantiles, and batches merge in order, so a
/// batch starting at or after the cap has none to give.
pub fn keeps_values(index: usize) -> bool {
    index * BATCH_SIZE < KEEP_CAP
}

/// The moments of a batch's columns and of its mean squares' r.m.s., as
/// [`BatchResult::moments`] holds them.
fn batch_moments(values: &[f64], count: usize, n_out: usize) -> Vec<Moments> {
    let mean_squares = Quantity::MeanSquare.columns();
    let columns: Vec<&[f64]> = values.chunks_exact(count.max(1)).take(n_out).collect();
    let mut moments: Vec<Moments> = columns.iter().map(|c| Moments::of_values(c.iter().copied())).collect();
    let mut rms = Vec::with_capacity(count);
    for column in &columns[mean_squares] {
        // Rooted once into a buffer, as `of_values` reads its values twice.
        rms.clear();
        rms.extend(column.iter().map(|&x| rms_of(x)));
        moments.push(Moments::of_values(rms.iter().copied()));
    }
    moments
}

impl RunSpec {
    /// Number of output columns.
    pub fn n_outputs(&self) -> usize {
        n_outputs(self.method)
    }

    /// Number of batches.
    pub fn n_batches(&self) -> usize {
        (self.samples as usize).div_ceil(BATCH_SIZE)
    }

    /// The source of this run's samples ([`Sampler`]): what [`RunSpec::run_batch`]
    /// evaluates, whatever the scheme, input models and wheelbase.
    pub fn sampler(&self) -> Sampler<'_> {
        Sampler::new(&self.uncertainty, self.sampling, self.seed, self.samples)
    }

    /// The run's sample `index`: the vehicle [`RunSpec::run_batch`] evaluates
    /// as sample `index` (its scheme's point, not the random stream's, under
    /// LHS and Sobol'). For one sample; a loop over many takes
    /// [`RunSpec::sampler`] once (the same draws).
    pub fn sample(&self, index: u64) -> Result<ParamValues> {
        Ok(self.sampler().draw(index)?.0)
    }

    /// Notes on this run's settings that its results should carry: normals
    /// whose cut-off at 0 moves their mean ([`Uncertainty::warnings`]); a Sobol'
    /// design whose N is not a power of two (its balance, and so its
    /// convergence benefit, holds only at powers of two); for LHS and Sobol',
    /// that the standard errors are not available.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.uncertainty.warnings();
        w.extend(crate::sampling::warning(self.sampling, self.samples));
        if self.sampling != Scheme::Random {
            w.push(format!(
                "standard errors are not available for a {} design (se_mean and se_std are null: the formulas \
                 for independent samples do not apply, and its error is usually much smaller, docs/validation.md, \
                 section 8); to measure it, repeat the run with other seeds",
                if self.sampling == Scheme::Lhs { "Latin hypercube" } else { "Sobol'" }
            ));
        }
        w
    }

    /// Compute batch `index` (samples `index·BATCH_SIZE …`).
    pub fn run_batch(&self, index: usize) -> Result<BatchResult> {
        if index >= self.n_batches() {
            return Err(Error::invalid("batch", index, format!("must be below {}", self.n_batches())));
        }
        let start = index * BATCH_SIZE;
        let count = BATCH_SIZE.min(self.samples as usize - start);
        let n_out = self.n_outputs();
        let mut values = vec![0.0; count * n_out];
        let mut row = vec![0.0; n_out];
        let mut redraws = [0u64; N_PARAMS];
        let mut fallbacks = 0;
        let mut coupled = 0;
        let sampler = self.sampler();
        for k in 0..count {
            let i = (start + k) as u64;
            let drawn = sampler.draw(i).and_then(|(p, r)| {
                let notes = evaluate(&p, self, &mut row).map_err(|e| annotate_sample(e, i, &p))?;
                Ok((r, notes))
            });
            let (r, notes) = match drawn {
                Ok(x) => x,
                // Batch 0 has nothing before it to keep: the run fails.
                Err(e @ Error::Numerical { .. }) if index > 0 => return Ok(self.stop_batch(index, i, &e)),
                Err(e) => return Err(e),
            };
            for (t, x) in redraws.iter_mut().zip(r) {
                *t += u64::from(x);
            }
            fallbacks += u64::from(notes.quadrature);
            coupled += u64::from(notes.modal_coupled);
            for (c, &x) in row.iter().enumerate() {
                values[c * count + k] = x;
            }
        }
        let moments = batch_moments(&values, count, n_out);
        let exceedances = crate::convergence::exceedances(self.method, &self.limits, &values, count);
        if !keeps_values(index) {
            values = Vec::new();
        }
        Ok(BatchResult {
            index,
            count,
            values,
            moments,
            exceedances,
            redraws,
            quadrature_fallbacks: fallbacks,
            modal_coupled: coupled,
            stopped: None,
        })
    }

    /// The batch that stands for a stop at sample `i` of batch `index` (no
    /// samples: the run keeps the whole batches before it).
    fn stop_batch(&self, index: usize, i: u64, e: &Error) -> BatchResult {
        BatchResult {
            index,
            count: 0,
            values: Vec::new(),
            moments: vec![Moments::default(); self.n_outputs() + N_RESPONSES],
            exceedances: vec![0; self.limits.len()],
            redraws: [0; N_PARAMS],
            quadrature_fallbacks: 0,
            modal_coupled: 0,
            stopped: Some(Stopped { sample: i, reason: e.to_string() }),
        }
    }

    /// Run every batch on `threads` native threads and accumulate in batch
    /// order. The result does not depend on `threads`: it is that of taking
    /// the batches in order and stopping at the first that fails or after
    /// which the target is met. Threads take batch indices in increasing
    /// order and stop taking them once the target is met or beyond a failed
    /// batch, so every batch before either point is computed; batches
    /// computed beyond the stop are discarded by the accumulator, and a
    /// failure beyond it is not an error of the run.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run(&self, threads: usize) -> Result<Accumulator> {
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        use std::sync::Mutex;
        let n = self.n_batches();
        let next = AtomicUsize::new(0);
        let done = AtomicBool::new(false);
        let acc = Mutex::new(Accumulator::new(self));
        let failed: Mutex<Option<(usize, Error)>> = Mutex::new(None);
        let first_failure = || failed.lock().map(|f| f.as_ref().map(|(i, _)| *i)).unwrap_or(Some(0));
        std::thread::scope(|s| {
            for _ in 0..threads.clamp(1, 256) {
                s.spawn(|| loop {
                    let b = next.fetch_add(1, Ordering::Relaxed);
                    // Indices only grow: once past a failure or the stop, so is every later one.
                    if b >= n || done.load(Ordering::Relaxed) || first_failure().is_some_and(|i| b > i) {
                        break;
                    }
                    let result = self.run_batch(b).and_then(|r| {
                        let mut a = acc.lock().map_err(|_| Error::internal("Monte Carlo", "accumulator poisoned"))?;
                        a.add(r)?;
                        if a.is_complete() {
                            done.store(true, Ordering::Relaxed);
                        }
                        Ok(())
                    });
                    if let Err(e) = result {
                        if let Ok(mut f) = failed.lock() {
                            // Keep the first failure in sample order, whatever the thread timing.
                            if f.as_ref().is_none_or(|(i, _)| b < *i) {
                                *f = Some((b, e));
                            }
                        }
                    }
                });
            }
        });
        let acc = acc.into_inner().map_err(|_| Error::internal("Monte Carlo", "a worker thread panicked"))?;
        if let Some((b, e)) = failed.into_inner().ok().flatten() {
            // Every batch before `b` was merged: a stop before it makes `b` one never needed.
            if !acc.ended_before(b) {
                return Err(e);
            }
        }
        Ok(acc)
    }
}

fn annotate_sample(e: Error, i: u64, p: &ParamValues) -> Error {
    match e {
        Error::Numerical { context, message } => Error::Numerical {
            context: format!("sample {i} ({context})"),
            message: format!(
                "{message}; drawn parameters: {}",
                Param::ALL.iter().map(|q| format!("{}={:.6e}", q.key(), p.get(*q))).collect::<Vec<_>>().join(", ")
            ),
        },
        other => other,
    }
}

/// Merges batch results in batch order, whatever order they arrive in.
#[derive(Debug, Clone)]
pub struct Accumulator {
    keys: Vec<String>,
    samples: u64,
    n_batches: usize,
    next: usize,
    pending: BTreeMap<usize, BatchResult>,
    moments: Vec<Moments>,
    /// Moments of the r.m.s. √(mean square) of each mean-square column, in
    /// [`Response::ALL`] order, over every sample.
    rms_moments: Vec<Moments>,
    kept: Vec<Vec<f64>>,
    redraws: [u64; N_PARAMS],
    fallbacks: u64,
    coupled: u64,
    merged_samples: u64,
    /// Quantiles and histogram counts of the kept samples, with the number
    /// of kept samples they were computed from. Once the keep cap is reached
    /// the kept samples no longer change, so the summaries and histograms a
    /// page redraws during a long run only recompute the moments' parts.
    cache: RefCell<KeptCache>,
    /// The road in a comfort verdict's words ([`crate::ride::road_words`]).
    road_words: String,
    /// Whether the samples are independent (random sampling): the standard
    /// errors s/√N and the delta method's hold only then, so LHS and Sobol'
    /// runs report them as not available (null).
    independent: bool,
    /// The convergence target, the exceedance counts and the running estimates.
    monitor: crate::convergence::Monitor,
    /// Set when the next batch in order was a stop ([`BatchResult::stopped`]):
    /// the run ends with the batches merged before it.
    stopped: Option<Stopped>,
}

/// Whether a summary of the kept samples must describe all of them now or
/// may be the one last computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fresh {
    Now,
    AsRefreshed,
}

#[derive(Debug, Clone, Default)]
struct KeptCache {
    quantiles: BTreeMap<usize, (usize, [f64; 3])>,
    comfort: Option<(usize, Option<Comfort>)>,
    histograms: BTreeMap<(usize, usize), (usize, Histogram)>,
}

/// Results of a run, in the shape printed by `halfcar run` (read back
/// strictly by [`crate::output::RunOutput::from_document`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSummary {
    /// Samples merged so far (N when the run is complete).
    pub samples: u64,
    /// Seed of the run.
    pub seed: u64,
    /// Per-output statistics.
    pub outputs: BTreeMap<String, Summary>,
    /// The r.m.s. √(mean square) of each mean-square output (`body`, …), in
    /// m, rad, m/s², rad/s², N: mean, std, min, max and their errors of the
    /// r.m.s. over every sample (its own statistics, not the square roots of
    /// the mean square's), and quantiles that are the square roots of the
    /// mean square's (√ is increasing, so P(r.m.s. ≤ √q) = P(mean square ≤ q)).
    pub rms: BTreeMap<String, Summary>,
    /// Redraws per parameter caused by truncating normal draws at zero.
    pub redraws: BTreeMap<String, u64>,
    /// Samples whose band integrals used the adaptive-quadrature fallback.
    pub quadrature_fallbacks: u64,
    /// Samples whose modal analysis coupled a cluster of close modes
    /// (ε_g above [`crate::modal::cluster::COUPLING_ONSET`]): their ζ, and
    /// with the modal method their mean squares, are not eq. (14)'s decoupled ones.
    pub modal_coupled: u64,
    /// Samples used for quantiles (at most [`KEEP_CAP`]).
    pub quantile_samples: u64,
    /// ISO 2631-1 comfort of the point vibration total value (`ride_av`):
    /// the share of the kept samples in each reaction band and the verdict
    /// (empty before any sample is merged).
    #[serde(default)]
    pub comfort: BTreeMap<String, Comfort>,
    /// The convergence target's outcome (only with a `target`): met or not,
    /// at how many samples (= `samples`), the estimate and its standard error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<crate::convergence::TargetOutcome>,
    /// P(output > threshold) of each limit over every sample, with its Wilson
    /// 95 % interval and count (only with `limits`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub exceedance: BTreeMap<String, crate::convergence::Exceedance>,
    /// Why the run ended before the config's N (only then): the sample
    /// outside the supported range and the core's message; `samples` are the
    /// whole batches before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped: Option<Stopped>,
}

impl Accumulator {
    /// An empty accumulator for `spec`.
    pub fn new(spec: &RunSpec) -> Self {
        let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
        let n = keys.len();
        Accumulator {
            keys,
            samples: spec.samples,
            n_batches: spec.n_batches(),
            next: 0,
            pending: BTreeMap::new(),
            moments: vec![Moments::default(); n],
            rms_moments: vec![Moments::default(); N_RESPONSES],
            // Reserved once: growing by doubling would copy every kept value again.
            kept: (0..n).map(|_| Vec::with_capacity((spec.samples as usize).min(KEEP_CAP))).collect(),
            redraws: [0; N_PARAMS],
            fallbacks: 0,
            coupled: 0,
            merged_samples: 0,
            cache: RefCell::default(),
            road_words: road_words(&spec.road),
            independent: spec.sampling == Scheme::Random,
            monitor: crate::convergence::Monitor::new(spec.method, spec.target.as_ref(), &spec.limits),
            stopped: None,
        }
    }

    /// Add a batch; it is merged once all earlier batches are in.
    /// A batch of the wrong shape, a duplicate or an out-of-range index is rejected.
    /// Once a target is met or a stop merged, later batches are accepted and
    /// discarded (the workers computing ahead of the stop may deliver a few).
    /// A stop is a batch of no samples naming a sample of its own batch, not
    /// the first (batch 0 fails instead: nothing would be kept).
    pub fn add(&mut self, batch: BatchResult) -> Result<()> {
        let n_out = self.keys.len();
        let start = batch.index * BATCH_SIZE;
        let full = BATCH_SIZE.min(self.samples as usize - start.min(self.samples as usize));
        let expected = match &batch.stopped {
            Some(s) if batch.index > 0 && (start as u64..(start + full) as u64).contains(&s.sample) => 0,
            Some(_) => usize::MAX,
            None => full,
        };
        let n_values = if keeps_values(batch.index) { batch.count * n_out } else { 0 };
        if batch.index >= self.n_batches
            || batch.count != expected
            || batch.values.len() != n_values
            || batch.moments.len() != n_out + N_RESPONSES
            || batch.moments.iter().any(|m| m.count() != batch.count as u64)
            || batch.exceedances.len() != self.monitor.n_limits()
        {
            return Err(Error::invalid("batch", batch.index, "does not belong to this run"));
        }
        if batch.index < self.next || self.pending.contains_key(&batch.index) {
            return Err(Error::invalid("batch", batch.index, "was already added"));
        }
        if self.monitor.met_after().is_some() || self.stopped.is_some() {
            return Ok(());
        }
        self.pending.insert(batch.index, batch);
        while let Some(b) = self.pending.remove(&self.next) {
            if let Some(s) = b.stopped {
                // `next` stays: the batches merged are those before the stop.
                self.stopped = Some(s);
                self.pending.clear();
                break;
            }
            self.merge(b);
            self.next += 1;
            if self.monitor.after_merge(self.next, self.merged_samples, &self.moments, &self.rms_moments, &self.kept) {
                self.pending.clear();
                break;
            }
        }
        Ok(())
    }

    fn merge(&mut self, b: BatchResult) {
        let n_out = self.keys.len();
        let (columns, rms) = b.moments.split_at(n_out);
        for (m, o) in self.moments.iter_mut().zip(columns).chain(self.rms_moments.iter_mut().zip(rms)) {
            m.merge(o);
        }
        self.monitor.add_exceedances(&b.exceedances);
        for (kept, column) in self.kept.iter_mut().zip(b.values.chunks_exact(b.count.max(1))) {
            let room = KEEP_CAP.saturating_sub(kept.len());
            kept.extend_from_slice(&column[..room.min(column.len())]);
        }
        for (t, r) in self.redraws.iter_mut().zip(b.redraws) {
            *t += r;
        }
        self.fallbacks += b.quadrature_fallbacks;
        self.coupled += b.modal_coupled;
        self.merged_samples += b.count as u64;
    }

    /// Samples merged so far.
    pub fn merged_samples(&self) -> u64 {
        self.merged_samples
    }

    /// True when every batch has been merged, the target was met, or the
    /// run stopped at a sample outside the supported range.
    pub fn is_complete(&self) -> bool {
        self.next == self.n_batches || self.monitor.met_after().is_some() || self.stopped.is_some()
    }

    /// True when the run ended (target met, or stopped) before batch `b`:
    /// batch `b` is then one the run never needed, and its failure none of the run's.
    #[cfg(not(target_arch = "wasm32"))]
    fn ended_before(&self, b: usize) -> bool {
        self.is_complete() && self.next <= b
    }

    /// Why the run ended before its N at a sample outside the supported range (None otherwise).
    pub fn stopped(&self) -> Option<&Stopped> {
        self.stopped.as_ref()
    }

    /// The running mean and std of output `key` (an output or r.m.s. name)
    /// with their 95 % intervals after each merged batch (None for an unknown key).
    pub fn trace(&self, key: &str) -> Option<crate::convergence::Trace> {
        self.monitor.trace(key)
    }

    /// Output keys in column order.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// Kept samples of one output (sample order).
    pub fn kept(&self, key: &str) -> Option<&[f64]> {
        self.keys.iter().position(|k| k == key).map(|c| self.kept[c].as_slice())
    }

    /// Moments of one output.
    pub fn moments(&self, key: &str) -> Option<&Moments> {
        self.keys.iter().position(|k| k == key).map(|c| &self.moments[c])
    }

    /// Histogram of one output's kept samples with a fitted normal curve.
    /// The fitted normal uses the mean and standard deviation of all samples.
    pub fn histogram(&self, key: &str, bins: usize) -> Option<Histogram> {
        let c = self.column(key)?;
        Some(self.histogram_of(c, bins, Fresh::Now))
    }

    /// Summary of everything merged so far.
    pub fn summary(&self, seed: u64) -> RunSummary {
        self.summary_with(seed, Fresh::Now)
    }

    /// Bring output `key`'s quantiles and `bins`-bin histogram up to date with
    /// the samples merged so far. A page refreshes its outputs one at a time
    /// between frames while a run goes on, so that no single task works
    /// through every output's kept samples; [`Accumulator::progress_summary`]
    /// and [`Accumulator::progress_histogram`] then show what was refreshed,
    /// and [`Accumulator::summary`] after refreshing every output costs only
    /// the moments. Returns false for an unknown key.
    pub fn refresh(&self, key: &str, bins: usize) -> bool {
        let Some(c) = self.column(key) else { return false };
        self.quantiles(c, Fresh::Now);
        self.histogram_of(c, bins, Fresh::Now);
        if c == Quantity::MeanSquare.columns().start + Response::RideAvSq as usize {
            self.comfort(Fresh::Now);
        }
        true
    }

    /// [`Accumulator::summary`] for showing a run's progress: the moments of
    /// everything merged, the quantiles as last computed for each output
    /// (computed now only for an output that has none yet).
    /// `quantile_samples` is then the fewest samples any output's quantiles used.
    pub fn progress_summary(&self, seed: u64) -> RunSummary {
        self.summary_with(seed, Fresh::AsRefreshed)
    }

    /// [`Accumulator::histogram`] as last computed for these bins (computed now
    /// only when there is none yet); the normal curve uses the moments of
    /// everything merged.
    pub fn progress_histogram(&self, key: &str, bins: usize) -> Option<Histogram> {
        let c = self.column(key)?;
        Some(self.histogram_of(c, bins, Fresh::AsRefreshed))
    }

    fn column(&self, key: &str) -> Option<usize> {
        self.keys.iter().position(|k| k == key)
    }

    /// `s` with its standard errors removed unless the samples are independent.
    fn honest(&self, mut s: Summary) -> Summary {
        if !self.independent {
            s.se_mean = None;
            s.se_std = None;
        }
        s
    }

    fn summary_with(&self, seed: u64, fresh: Fresh) -> RunSummary {
        let mut quantile_samples = self.kept.first().map_or(0, |k| k.len() as u64);
        let outputs = self
            .keys
            .iter()
            .enumerate()
            .map(|(c, k)| {
                let (used, q) = self.quantiles(c, fresh);
                quantile_samples = quantile_samples.min(used as u64);
                (k.clone(), self.honest(Summary::with_quantiles(&self.moments[c], q)))
            })
            .collect();
        let start = Quantity::MeanSquare.columns().start;
        let rms = Response::ALL
            .iter()
            .enumerate()
            .map(|(r, resp)| {
                let (_, q) = self.quantiles(start + r, fresh);
                (
                    resp.info().key.to_string(),
                    self.honest(Summary::with_quantiles(&self.rms_moments[r], q.map(f64::sqrt))),
                )
            })
            .collect();
        RunSummary {
            samples: self.merged_samples,
            seed,
            outputs,
            rms,
            redraws: Param::ALL.iter().map(|p| (p.key().to_string(), self.redraws[p.index()])).collect(),
            quadrature_fallbacks: self.fallbacks,
            comfort: self.comfort(fresh).map(|c| ("ride_av".to_string(), c)).into_iter().collect(),
            modal_coupled: self.coupled,
            quantile_samples,
            target: self.monitor.outcome(),
            exceedance: self.monitor.exceedance(self.merged_samples, self.independent),
            stopped: self.stopped.clone(),
        }
    }

    /// Quantiles of output `c`'s kept samples and how many samples they used:
    /// recomputed only when the kept samples changed (or, `AsRefreshed`, only
    /// when there are none yet).
    fn quantiles(&self, c: usize, fresh: Fresh) -> (usize, [f64; 3]) {
        let len = self.kept[c].len();
        let mut cache = self.cache.borrow_mut();
        match cache.quantiles.get(&c) {
            Some(&(n, q)) if n == len || fresh == Fresh::AsRefreshed => (n, q),
            _ => {
                let q = Summary::quantiles(&self.kept[c]);
                cache.quantiles.insert(c, (len, q));
                (len, q)
            }
        }
    }

    /// The comfort shares of the kept a_v² samples, recomputed as the quantiles are.
    fn comfort(&self, fresh: Fresh) -> Option<Comfort> {
        let c = Quantity::MeanSquare.columns().start + Response::RideAvSq as usize;
        let kept = &self.kept[c];
        let mut cache = self.cache.borrow_mut();
        match &cache.comfort {
            Some((n, comfort)) if *n == kept.len() || fresh == Fresh::AsRefreshed => comfort.clone(),
            _ => {
                let comfort = Comfort::from_squares(kept, &self.road_words);
                cache.comfort = Some((kept.len(), comfort.clone()));
                comfort
            }
        }
    }

    fn histogram_of(&self, c: usize, bins: usize, fresh: Fresh) -> Histogram {
        let m = &self.moments[c];
        let kept = &self.kept[c];
        let mut cache = self.cache.borrow_mut();
        let (used, h) = match cache.histograms.get(&(c, bins)) {
            Some((len, h)) if *len == kept.len() || fresh == Fresh::AsRefreshed => (*len, h.clone()),
            _ => {
                let h = histogram(kept, bins);
                cache.histograms.insert((c, bins), (kept.len(), h.clone()));
                (kept.len(), h)
            }
        };
        h.with_normal_fit(used as u64, m.mean(), m.std())
    }

    /// Kept samples as CSV: a header of output keys, one row per sample.
    pub fn samples_csv(&self) -> String {
        let mut s = String::from("sample,");
        s.push_str(&self.keys.join(","));
        s.push('\n');
        let rows = self.kept.first().map_or(0, Vec::len);
        for i in 0..rows {
            s.push_str(&i.to_string());
            for c in &self.kept {
                s.push(',');
                s.push_str(&format!("{:e}", c[i]));
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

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
}
