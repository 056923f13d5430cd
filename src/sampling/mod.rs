//! STAND-IN for the `sampling` branch's module (issue 18, part 1), with its
//! agreed interface only, so that the input models compile and can be tested
//! before it lands. Replaced wholesale by `git merge sampling`.
//!
//! LHS here: a cyclic shift of the strata per dimension (stratified, not a
//! random permutation); Sobol' here: a shifted Halton point. Neither is the
//! real design.

use serde::{Deserialize, Serialize};

/// The sampling scheme of a run (config key `sampling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Independent samples from per-sample streams.
    #[default]
    Random,
    /// Latin hypercube.
    Lhs,
    /// Scrambled Sobol'.
    Sobol,
}

impl Scheme {
    /// Every scheme.
    pub const ALL: [Scheme; 3] = [Scheme::Random, Scheme::Lhs, Scheme::Sobol];

    /// The config key.
    pub fn key(self) -> &'static str {
        match self {
            Scheme::Random => "random",
            Scheme::Lhs => "lhs",
            Scheme::Sobol => "sobol",
        }
    }

    /// From the config key.
    pub fn parse(s: &str) -> Option<Scheme> {
        Scheme::ALL.into_iter().find(|x| x.key() == s)
    }
}

/// The points of a design of `n` points in (0,1)^12.
#[derive(Debug, Clone)]
pub struct Design {
    scheme: Scheme,
    n: u64,
    shift: [u64; 12],
}

const PRIMES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

impl Design {
    /// None for Scheme::Random.
    pub fn new(scheme: Scheme, seed: u64, n: u64) -> Option<Design> {
        if scheme == Scheme::Random {
            return None;
        }
        let mut h = seed ^ 0x9E37_79B9_7F4A_7C15;
        let shift = std::array::from_fn(|_| {
            h = h.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            h >> 11
        });
        Some(Design { scheme, n: n.max(1), shift })
    }

    /// Coordinate `d` of point `i`, strictly inside (0, 1).
    pub fn coordinate(&self, i: u64, d: usize) -> f64 {
        match self.scheme {
            Scheme::Lhs => ((i + self.shift[d]) % self.n) as f64 / self.n as f64 + 0.5 / self.n as f64,
            _ => {
                let b = PRIMES[d];
                let (mut f, mut r, mut k) = (1.0, 0.0, i + 1);
                while k > 0 {
                    f /= b as f64;
                    r += f * (k % b) as f64;
                    k /= b;
                }
                let x = (r + (self.shift[d] as f64) * (1.0 / (1u64 << 53) as f64)).fract();
                x.clamp(1e-16, 1.0 - 1e-16)
            }
        }
    }

    /// All 12 coordinates of point i.
    pub fn point(&self, i: u64) -> [f64; 12] {
        std::array::from_fn(|d| self.coordinate(i, d))
    }
}
