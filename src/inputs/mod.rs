//! Input models (issue 18): each parameter's marginal distribution
//! ([`marginal`]), their dependence by a Gaussian copula ([`copula`]), the
//! fixed-wheelbase constraint, and the standard normal functions they are
//! built on ([`normal`], libm only). [`crate::montecarlo::Uncertainty`]
//! puts them together into the draw of one sample.

pub mod copula;
pub mod marginal;
pub mod normal;

pub use copula::{Copula, Correlation};
pub use marginal::{Distribution, Marginal};

use crate::error::{Error, Result};
use crate::params::Param;
use serde::{Deserialize, Serialize};

/// The wheelbase constraint (config key `geometry.wheelbase`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Wheelbase {
    /// l1 and l2 drawn as any two parameters (the paper).
    #[default]
    Free,
    /// l1 + l2 = L = mean(l1) + mean(l2): l1 drawn, l2 = L − l1 (the centre
    /// of gravity moves, the car does not stretch); l2's CoV must be 0.
    Fixed,
}

impl Wheelbase {
    /// The config key.
    pub fn key(self) -> &'static str {
        match self {
            Wheelbase::Free => "free",
            Wheelbase::Fixed => "fixed",
        }
    }
}

/// A density sketch of one parameter's marginal, for the page: `n` points
/// across [`Marginal::support`] and the density there (a fixed value: its
/// one point, density 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensitySketch {
    /// The parameter's key.
    pub param: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// The family.
    pub distribution: Distribution,
    /// Abscissae, ascending, in the parameter's unit.
    pub x: Vec<f64>,
    /// f(x), per unit of x.
    pub pdf: Vec<f64>,
    /// The marginal's exact mean and standard deviation.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
}

impl DensitySketch {
    /// The sketch of `p`'s marginal with `n` points (2 to 1000). Bounded
    /// families get their end points and the value just outside each, so the
    /// steps of a uniform show.
    pub fn new(p: Param, m: &Marginal, distribution: Distribution, n: usize) -> Result<Self> {
        if !(2..=1000).contains(&n) {
            return Err(Error::invalid("points", n, "must be from 2 to 1000"));
        }
        let info = p.info();
        let (lo, hi) = m.support();
        let x: Vec<f64> = if lo == hi {
            vec![lo]
        } else {
            let step = (hi - lo) / (n - 1) as f64;
            let mut x: Vec<f64> = (0..n).map(|i| if i + 1 == n { hi } else { lo + step * i as f64 }).collect();
            if m.upper_bound().is_finite() {
                // Uniform: its density jumps at the ends; show 0 just outside.
                x.insert(0, lo - 1e-9 * (hi - lo));
                x.push(hi + 1e-9 * (hi - lo));
            }
            x
        };
        let pdf = x.iter().map(|&v| m.pdf(v)).collect();
        Ok(DensitySketch { param: info.key, unit: info.unit, distribution, x, pdf, mean: m.mean(), std: m.std() })
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
// The references are pasted with the digits mpmath printed.
#[allow(clippy::excessive_precision)]
mod tests;
