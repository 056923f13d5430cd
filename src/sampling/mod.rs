//! Sampling schemes: where in the unit cube [0, 1)^12 the N samples of a run
//! are placed before the inputs' marginals (inverse CDFs) map them to
//! parameter values.
//!
//! - [`Scheme::Random`]: independent uniform points, the per-sample ChaCha8
//!   streams of [`crate::stream`] (no [`Design`]: the caller keeps its streams).
//! - [`Scheme::Lhs`]: a Latin hypercube (McKay, Beckman and Conover 1979):
//!   in every coordinate each of the N strata [k/N, (k+1)/N) holds exactly one
//!   point, the strata of different coordinates paired by independent seeded
//!   permutations, each point uniform within its stratum (`lhs.rs`).
//! - [`Scheme::Sobol`]: the Sobol' sequence (Sobol' 1967) with Joe and Kuo's
//!   direction numbers (2008), Owen-scrambled (Owen 1995) by Burley's hash
//!   (2020), 32-bit precision (`sobol.rs`). Best at N a power of two
//!   ([`warning`] otherwise).
//!
//! Coordinate d of point i is a pure function of (scheme, seed, N, i, d): no
//! state is carried from point to point, so batches are computed in any order
//! on any worker, native or wasm, with the same bits (integer arithmetic and
//! one correctly rounded f64 operation per coordinate, no transcendental
//! function). Coordinates follow [`Param::ALL`](crate::params::Param::ALL) and lie
//! strictly inside (0, 1), so inverse CDFs stay finite.

use serde::{Deserialize, Serialize};

use crate::params::N_PARAMS;

mod joe_kuo;
mod lhs;
mod sobol;
#[cfg(test)]
mod tests;

/// Dimension of a design: one coordinate per parameter.
pub const DIM: usize = N_PARAMS;
const _: () = assert!(DIM == 12, "the Sobol' table holds 12 dimensions");

/// Largest number of points of a design, 2^32 (the Sobol' points' precision);
/// a larger N is treated as 2^32. Runs have at most
/// [`MAX_SAMPLES`](crate::montecarlo::MAX_SAMPLES) = 10^7 samples.
pub const MAX_POINTS: u64 = 1 << 32;

/// The sampling scheme of a run (config key `sampling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Independent uniform points (plain Monte Carlo), the default.
    #[default]
    Random,
    /// Latin hypercube sampling.
    Lhs,
    /// Owen-scrambled Sobol' sequence.
    Sobol,
}

impl Scheme {
    /// Every scheme, in the order the page lists them.
    pub const ALL: [Scheme; 3] = [Scheme::Random, Scheme::Lhs, Scheme::Sobol];

    /// The config key: `"random"`, `"lhs"`, `"sobol"` (as serde writes it).
    pub fn key(self) -> &'static str {
        match self {
            Scheme::Random => "random",
            Scheme::Lhs => "lhs",
            Scheme::Sobol => "sobol",
        }
    }

    /// The scheme with config key `s` (exact, lowercase), if any.
    pub fn parse(s: &str) -> Option<Scheme> {
        Scheme::ALL.into_iter().find(|scheme| scheme.key() == s)
    }
}

/// The points of an LHS or Sobol' design of `n` points in [0,1)^dim, dim ≤ 12 (Param::ALL order).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Number of points N (1 ≤ N ≤ [`MAX_POINTS`]).
    n: u64,
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// Boxed: its 52 keys are ten times the Sobol' seeds' size.
    Lhs(Box<lhs::Lhs>),
    Sobol(sobol::Sobol),
}

impl Design {
    /// None for Scheme::Random (the caller keeps its per-sample streams).
    ///
    /// `n` is clamped to 1 … [`MAX_POINTS`]. The keys are derived from `seed`
    /// here, once per run; a point then costs only its own hashing.
    pub fn new(scheme: Scheme, seed: u64, n: u64) -> Option<Design> {
        let n = n.clamp(1, MAX_POINTS);
        let kind = match scheme {
            Scheme::Random => return None,
            Scheme::Lhs => Kind::Lhs(Box::new(lhs::Lhs::new(seed, n))),
            Scheme::Sobol => Kind::Sobol(sobol::Sobol::new(seed)),
        };
        Some(Design { n, kind })
    }

    /// The number of points N.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// The scheme ([`Scheme::Lhs`] or [`Scheme::Sobol`]).
    pub fn scheme(&self) -> Scheme {
        match self.kind {
            Kind::Lhs(_) => Scheme::Lhs,
            Kind::Sobol(_) => Scheme::Sobol,
        }
    }

    /// Coordinate `d` (0..12) of point `i` (0..n): a pure function of (scheme, seed, n, i, d),
    /// strictly inside (0, 1) so that inverse CDFs stay finite.
    ///
    /// An index `i ≥ n` is a caller's error (debug-asserted); in a release
    /// build it is taken modulo n, so the result is still a point of the design.
    #[inline]
    pub fn coordinate(&self, i: u64, d: usize) -> f64 {
        let i = self.index(i);
        match &self.kind {
            Kind::Lhs(l) => l.coordinate(i, d),
            Kind::Sobol(s) => s.coordinate(i, d),
        }
    }

    /// All 12 coordinates of point i.
    #[inline]
    pub fn point(&self, i: u64) -> [f64; 12] {
        let i = self.index(i);
        match &self.kind {
            Kind::Lhs(l) => l.point(i),
            Kind::Sobol(s) => s.point(i),
        }
    }

    #[inline]
    fn index(&self, i: u64) -> u64 {
        debug_assert!(i < self.n, "point {i} of a {}-point design", self.n);
        if i < self.n {
            i
        } else {
            i % self.n
        }
    }
}

/// The plain-words warning for a scheme at `n` samples, if any: Sobol' points
/// at N not a power of two.
pub fn warning(scheme: Scheme, n: u64) -> Option<String> {
    if scheme != Scheme::Sobol || n.is_power_of_two() {
        return None;
    }
    let below = if n > 1 { 1u64 << (63 - n.leading_zeros()) } else { 1 };
    let above = below.saturating_mul(2);
    Some(format!(
        "Sobol' sampling works best with a number of samples that is a power of two: with {n} samples \
         the points do not fill the cube as evenly as they do at {below} or {above}, and the run gains \
         less over random sampling"
    ))
}

/// SplitMix64's output function (Steele, Lea and Flood 2014): a bijective
/// 64-bit mixer, every output bit depending on every input bit.
#[inline]
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A key for part `r` of coordinate `d` of a design seeded `seed`; `tag`
/// separates the uses (LHS permutations, LHS jitter, Sobol' scrambles).
fn derive_key(seed: u64, tag: u64, d: usize, r: usize) -> u64 {
    splitmix64(splitmix64(splitmix64(seed ^ tag) ^ d as u64) ^ r as u64)
}
