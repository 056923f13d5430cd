//! The marginal distribution of one parameter, given by its mean μ and CoV
//! n (σ = n·μ) whatever its family, so that switching the family keeps the
//! first two moments (the truncated normal's only up to its truncation).
//!
//! | family | support | parameters from (μ, σ) |
//! | --- | --- | --- |
//! | normal | (0, ∞) | N(μ, σ²) conditioned on x > 0; α = −μ/σ |
//! | lognormal | (0, ∞) | σ_ln² = ln(1 + n²), μ_ln = ln μ − σ_ln²/2 |
//! | uniform | [μ − w, μ + w] | w = √3·σ (needs n < 1/√3 ≈ 0.577 to stay > 0) |
//! | triangular (symmetric) | [μ − h, μ + h] | h = √6·σ (needs n < 1/√6 ≈ 0.408) |
//! | fixed | {μ} | the CoV must be 0 |
//!
//! Each has its inverse distribution function from a uniform u ∈ (0, 1)
//! ([`Marginal::inverse_cdf`]) and from a standard normal z, x = F⁻¹(Φ(z))
//! ([`Marginal::from_normal`], what the Gaussian copula needs), its density
//! and its exact mean and standard deviation.

use super::normal;
use crate::error::{Error, Num, Result};
use crate::params::Param;
use serde::{Deserialize, Serialize};

/// The family of a parameter's distribution (config key `parameters.P.distribution`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Distribution {
    /// Normal with the given mean and σ = CoV·mean, truncated to > 0 (the
    /// paper's reading; it states only mean and σ).
    #[default]
    Normal,
    /// Lognormal with the given mean and CoV.
    Lognormal,
    /// Uniform on mean ± √3·σ.
    Uniform,
    /// Symmetric triangular on mean ± √6·σ.
    Triangular,
    /// Not random: the mean (the CoV must be 0).
    Fixed,
}

impl Distribution {
    /// Every family, in the order the page lists them.
    pub const ALL: [Distribution; 5] = [
        Distribution::Normal,
        Distribution::Lognormal,
        Distribution::Uniform,
        Distribution::Triangular,
        Distribution::Fixed,
    ];

    /// The config key (`normal`, `lognormal`, …).
    pub fn key(self) -> &'static str {
        match self {
            Distribution::Normal => "normal",
            Distribution::Lognormal => "lognormal",
            Distribution::Uniform => "uniform",
            Distribution::Triangular => "triangular",
            Distribution::Fixed => "fixed",
        }
    }
}

/// 2⁵³: a probability changed by a factor 1 ± 2⁻⁵³ is the same double.
const TWO_53: f64 = 9_007_199_254_740_992.0;

/// One parameter's marginal distribution, ready to sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Marginal {
    /// The point μ (CoV 0, or the family `fixed`).
    Fixed {
        /// The value.
        x: f64,
    },
    /// N(μ, σ²) conditioned on x > 0: F(x) = (Φ((x − μ)/σ) − Φ(α))/Φ(−α), α = −μ/σ.
    Normal {
        /// μ.
        mu: f64,
        /// σ > 0.
        sigma: f64,
        /// Φ(α), the probability mass cut off.
        cut: f64,
        /// Φ(−α) = 1 − Φ(α), the mass kept.
        kept: f64,
        /// φ(α), the density at the cut.
        density_cut: f64,
        /// z above which the truncation changes F⁻¹(Φ(z)) by less than the
        /// doubles resolve (Φ(α) ≤ 2⁻⁵³·Φ(z)): there x = μ + σz exactly as
        /// the untruncated normal (+∞ when no such z is below 0).
        z_exact: f64,
    },
    /// ln x ~ N(μ_ln, σ_ln²).
    Lognormal {
        /// μ_ln = ln μ − σ_ln²/2.
        mu_ln: f64,
        /// σ_ln = √ln(1 + n²).
        sigma_ln: f64,
    },
    /// Uniform on [c − w, c + w].
    Uniform {
        /// Centre c = μ.
        c: f64,
        /// Half-width w = √3·σ < μ.
        w: f64,
    },
    /// Symmetric triangular on [c − h, c + h], mode c.
    Triangular {
        /// Centre and mode c = μ.
        c: f64,
        /// Half-width h = √6·σ < μ.
        h: f64,
    },
}

impl Marginal {
    /// The marginal of parameter `p` with mean `mean` (valid, > 0) and CoV
    /// `cov` (in [0, 1)); an error at `parameters.P.cov` when the family cannot
    /// take that CoV (uniform or triangular reaching ≤ 0, fixed with a CoV).
    pub fn new(p: Param, distribution: Distribution, mean: f64, cov: f64) -> Result<Marginal> {
        let sigma = cov * mean;
        let bounded = |half: f64, factor: f64, name: &str| {
            let lo = mean - half;
            if lo > 0.0 {
                return Ok(());
            }
            Err(Error::invalid(
                format!("parameters.{}.cov", p.key()),
                Num(cov),
                format!(
                    "{name} with cov {} reaches {} {} (mean − {name_w}); cov must be < {:.3} for the values to stay > 0",
                    Num(cov),
                    four_digits(lo),
                    p.info().unit,
                    1.0 / factor,
                    name_w = if factor == SQRT_3 { "√3·σ" } else { "√6·σ" },
                ),
            ))
        };
        if cov == 0.0 {
            return Ok(Marginal::Fixed { x: mean });
        }
        Ok(match distribution {
            Distribution::Fixed => {
                return Err(Error::invalid(
                    format!("parameters.{}.cov", p.key()),
                    Num(cov),
                    "a fixed parameter is its mean: its cov must be 0 (or left out)",
                ))
            }
            Distribution::Normal => {
                let alpha = -mean / sigma;
                let cut = normal::cdf(alpha);
                let kept = normal::cdf(-alpha);
                let z_exact = if TWO_53 * cut < 0.5 { normal::inverse(TWO_53 * cut) } else { f64::INFINITY };
                Marginal::Normal { mu: mean, sigma, cut, kept, density_cut: normal::pdf(alpha), z_exact }
            }
            Distribution::Lognormal => {
                let s2 = libm::log1p(cov * cov);
                Marginal::Lognormal { mu_ln: libm::log(mean) - 0.5 * s2, sigma_ln: s2.sqrt() }
            }
            Distribution::Uniform => {
                let w = SQRT_3 * sigma;
                bounded(w, SQRT_3, "uniform")?;
                Marginal::Uniform { c: mean, w }
            }
            Distribution::Triangular => {
                let h = SQRT_6 * sigma;
                bounded(h, SQRT_6, "triangular")?;
                Marginal::Triangular { c: mean, h }
            }
        })
    }

    /// Whether the value is a constant.
    pub fn is_fixed(&self) -> bool {
        matches!(self, Marginal::Fixed { .. })
    }

    /// x = F⁻¹(u) for u ∈ (0, 1). Each family reads the tail it is accurate
    /// in: for u ≥ ½, 1 − u is exact (Sterbenz), so the upper tail is taken
    /// from it rather than from F⁻¹ near 1.
    pub fn inverse_cdf(&self, u: f64) -> f64 {
        match *self {
            Marginal::Fixed { x } => x,
            Marginal::Normal { .. } => {
                if u < 0.5 {
                    self.normal_lower(u, normal::inverse(u))
                } else {
                    self.normal_upper(1.0 - u, -normal::inverse(1.0 - u))
                }
            }
            Marginal::Lognormal { mu_ln, sigma_ln } => libm::exp(mu_ln + sigma_ln * normal::inverse(u)),
            Marginal::Uniform { c, w } => {
                if u < 0.5 {
                    c - w + 2.0 * w * u
                } else {
                    c + w - 2.0 * w * (1.0 - u)
                }
            }
            Marginal::Triangular { c, h } => {
                if u < 0.5 {
                    c - h + h * (2.0 * u).sqrt()
                } else {
                    c + h - h * (2.0 * (1.0 - u)).sqrt()
                }
            }
        }
    }

    /// x = F⁻¹(Φ(z)) for a standard normal z: the value whose probability
    /// below is that of z, computed from Φ(z) for z < 0 and from the upper
    /// tail Φ(−z) for z ≥ 0 (never 1 − Φ(z)). A lognormal needs no Φ:
    /// x = exp(μ_ln + σ_ln z).
    pub fn from_normal(&self, z: f64) -> f64 {
        match *self {
            Marginal::Fixed { x } => x,
            Marginal::Normal { mu, sigma, z_exact, .. } => {
                if z >= z_exact {
                    mu + sigma * z
                } else if z < 0.0 {
                    self.normal_lower(normal::cdf(z), z)
                } else {
                    self.normal_upper(normal::cdf(-z), z)
                }
            }
            Marginal::Lognormal { mu_ln, sigma_ln } => libm::exp(mu_ln + sigma_ln * z),
            Marginal::Uniform { c, w } => {
                if z < 0.0 {
                    c - w + 2.0 * w * normal::cdf(z)
                } else {
                    c + w - 2.0 * w * normal::cdf(-z)
                }
            }
            Marginal::Triangular { c, h } => {
                if z < 0.0 {
                    c - h + h * (2.0 * normal::cdf(z)).sqrt()
                } else {
                    c + h - h * (2.0 * normal::cdf(-z)).sqrt()
                }
            }
        }
    }

    /// The truncated normal's F⁻¹ from the probability u < ½ below:
    /// x = μ + σ Φ⁻¹(Φ(α) + u·Φ(−α)). `z` = Φ⁻¹(u) is the untruncated value,
    /// exact where the truncation is below the doubles' resolution.
    ///
    /// Next to the cut (x ≪ μ) the sum μ + σ·w cancels: there x = σh, h =
    /// w − α, solving g(h) = (Φ(α + h) − Φ(α))/φ(α) = d = u·Φ(−α)/φ(α)
    /// ([`cut_offset`]), used where d·max(1, |α|) < 0.05. So x > 0 always,
    /// accurate to a few ulps relative there, and beyond it to about
    /// 10⁻¹⁴·α² relative (the cancellation, bounded by |α|/h) and a few ulps
    /// of μ in absolute terms.
    fn normal_lower(&self, u: f64, z: f64) -> f64 {
        let Marginal::Normal { mu, sigma, cut, kept, density_cut, z_exact } = *self else {
            unreachable!("a normal marginal")
        };
        if z >= z_exact {
            return mu + sigma * z;
        }
        let alpha = -mu / sigma;
        let d = u * kept / density_cut;
        if d * alpha.abs().max(1.0) < 0.05 {
            return sigma * cut_offset(alpha, d);
        }
        mu + sigma * normal::inverse(cut + u * kept)
    }

    /// The truncated normal's F⁻¹ from the probability q ≤ ½ above: the
    /// upper tail P(X > x) = Φ(−(x − μ)/σ)/Φ(−α) = q, so
    /// x = μ − σ Φ⁻¹(q·Φ(−α)), accurate however small q is.
    fn normal_upper(&self, q: f64, z: f64) -> f64 {
        let Marginal::Normal { mu, sigma, kept, z_exact, .. } = *self else { unreachable!("a normal marginal") };
        if z >= z_exact {
            return mu + sigma * z;
        }
        mu - sigma * normal::inverse(q * kept)
    }

    /// Probability density f(x) (for the page's sketch; a fixed value has
    /// none: 0 everywhere, its [`Marginal::support`] is the point).
    pub fn pdf(&self, x: f64) -> f64 {
        match *self {
            Marginal::Fixed { .. } => 0.0,
            Marginal::Normal { mu, sigma, kept, .. } => {
                if x <= 0.0 {
                    0.0
                } else {
                    normal::pdf((x - mu) / sigma) / (sigma * kept)
                }
            }
            Marginal::Lognormal { mu_ln, sigma_ln } => {
                if x <= 0.0 {
                    0.0
                } else {
                    normal::pdf((libm::log(x) - mu_ln) / sigma_ln) / (x * sigma_ln)
                }
            }
            Marginal::Uniform { c, w } => {
                if (x - c).abs() <= w {
                    0.5 / w
                } else {
                    0.0
                }
            }
            Marginal::Triangular { c, h } => ((h - (x - c).abs()) / (h * h)).max(0.0),
        }
    }

    /// Exact mean. The truncated normal's: μ + σ φ(α)/Φ(−α).
    pub fn mean(&self) -> f64 {
        match *self {
            Marginal::Fixed { x } => x,
            Marginal::Normal { mu, sigma, kept, .. } => mu + sigma * normal::pdf(mu / sigma) / kept,
            Marginal::Lognormal { mu_ln, sigma_ln } => libm::exp(mu_ln + 0.5 * sigma_ln * sigma_ln),
            Marginal::Uniform { c, .. } | Marginal::Triangular { c, .. } => c,
        }
    }

    /// Exact standard deviation. The truncated normal's:
    /// σ √(1 + αλ − λ²), λ = φ(α)/Φ(−α).
    pub fn std(&self) -> f64 {
        match *self {
            Marginal::Fixed { .. } => 0.0,
            Marginal::Normal { mu, sigma, kept, .. } => {
                let alpha = -mu / sigma;
                let lambda = normal::pdf(alpha) / kept;
                sigma * (1.0 + alpha * lambda - lambda * lambda).sqrt()
            }
            Marginal::Lognormal { mu_ln, sigma_ln } => {
                let s2 = sigma_ln * sigma_ln;
                libm::exp(mu_ln + 0.5 * s2) * libm::expm1(s2).sqrt()
            }
            Marginal::Uniform { w, .. } => w / SQRT_3,
            Marginal::Triangular { h, .. } => h / SQRT_6,
        }
    }

    /// The range a sketch of the density covers: the support where it is
    /// bounded, else the 0.05 % and 99.95 % quantiles.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Marginal::Fixed { x } => (x, x),
            Marginal::Uniform { c, w } => (c - w, c + w),
            Marginal::Triangular { c, h } => (c - h, c + h),
            _ => (self.inverse_cdf(5e-4), self.inverse_cdf(1.0 - 5e-4)),
        }
    }

    /// P(x > t), the upper tail at `t` > 0 of the law drawn (a normal's
    /// conditioned on x > 0), each family from its own tail (no 1 − F
    /// cancellation): accurate to a few ulps relative where it is above 1e-300.
    pub fn upper_tail(&self, t: f64) -> f64 {
        match *self {
            Marginal::Fixed { x } => f64::from(u8::from(x > t)),
            Marginal::Normal { mu, sigma, kept, .. } => (normal::cdf(-(t - mu) / sigma) / kept).min(1.0),
            Marginal::Lognormal { mu_ln, sigma_ln } => normal::cdf(-(libm::log(t) - mu_ln) / sigma_ln),
            Marginal::Uniform { c, w } => ((c + w - t) / (2.0 * w)).clamp(0.0, 1.0),
            Marginal::Triangular { c, h } => {
                let d = (c + h - t).clamp(0.0, 2.0 * h) / h; // 0 … 2
                if d <= 1.0 {
                    0.5 * d * d
                } else {
                    1.0 - 0.5 * (2.0 - d) * (2.0 - d)
                }
            }
        }
    }

    /// The upper end of the support (+∞ when unbounded).
    pub fn upper_bound(&self) -> f64 {
        match *self {
            Marginal::Fixed { x } => x,
            Marginal::Uniform { c, w } => c + w,
            Marginal::Triangular { c, h } => c + h,
            _ => f64::INFINITY,
        }
    }
}

/// The h > 0 with (Φ(α + h) − Φ(α))/φ(α) = d, for d·max(1, |α|) < 0.05:
/// Newton's method on the Taylor series g(h) = Σ_{k≥1} (−1)^{k−1}
/// He_{k−1}(α) h^k/k! (φ^{(n)} = (−1)^n He_n φ, He the probabilists'
/// Hermite polynomials, He_{n+1} = α He_n − n He_{n−1}), 16 terms (the rest
/// below 10⁻¹⁹ relative for h·max(1, |α|) < 0.1), g′(h) = exp(−αh − h²/2),
/// from h = d. Free of the cancellation of μ + σ Φ⁻¹(·) at the cut.
fn cut_offset(alpha: f64, d: f64) -> f64 {
    let mut h = d;
    for _ in 0..8 {
        let (mut he_prev, mut he) = (0.0, 1.0);
        let mut power = h; // h^k / k!
        let mut g = 0.0;
        for k in 1..=16 {
            let term = he * power;
            g += if k % 2 == 1 { term } else { -term };
            let next = alpha * he - (k - 1) as f64 * he_prev;
            he_prev = he;
            he = next;
            power *= h / (k + 1) as f64;
        }
        let step = (g - d) / libm::exp(-alpha * h - 0.5 * h * h);
        h -= step;
        if step.abs() <= 1e-16 * h {
            break;
        }
    }
    h
}

const SQRT_3: f64 = 1.732_050_807_568_877_2;
const SQRT_6: f64 = 2.449_489_742_783_178;

/// Four significant digits, for a message.
pub(crate) fn four_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return Num(x).to_string();
    }
    let decimals = (3.0 - libm::floor(libm::log10(x.abs()))).clamp(0.0, 20.0) as usize;
    format!("{x:.decimals$}")
}
