//! The input model: each parameter's law, their dependence, and the sampler
//! that turns sample i of a run into a vehicle.

use super::*;
use crate::error::Rule;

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
