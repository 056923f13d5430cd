//! Latin hypercube designs evaluated point by point (McKay, Beckman and
//! Conover 1979).
//!
//! Coordinate d of point i of an n-point design is
//!
//! u_d(i) = (π_d(i) + j_d(i)) / n,
//!
//! with π_d a permutation of 0 … n−1 (the stratum of point i in coordinate d)
//! and j_d(i) ∈ (0, 1) its position inside the stratum. Both are pure
//! functions of (seed, n, i, d), so any point is computed without the others.
//!
//! **The permutation** is a keyed Feistel network on the k-bit integers,
//! 2^k ≥ n (k ≥ 2), restricted to 0 … n−1 by cycle-walking (Black and Rogaway
//! 2002): apply the network again until the value falls below n. Each Feistel
//! round (hi, lo) ↦ (lo, hi ⊕ F(lo)) is a bijection of the k-bit integers
//! (it is undone by reading lo back and xoring F(lo) again), whatever F is,
//! so the network is one; cycle-walking from x < n follows x's cycle of that
//! bijection to the next element below n, which is a bijection of 0 … n−1
//! (its inverse walks the cycle backwards). 2^k < 2n, so a walk takes fewer
//! than two network evaluations on average. The halves have ⌊k/2⌋ and ⌈k/2⌉
//! bits and trade places every round; F is a 64-bit multiply–xorshift hash of
//! lo and the round's key, keys drawn per coordinate from the seed.
//!
//! **The jitter** j_d(i) = (2m + 1)·2^{−(53−b)}, m the top 52 − b bits of a
//! hash of (seed, d, i) and b = ⌈log₂ n⌉, is uniform on the 2^{52−b} midpoints
//! of a grid on (0, 1): so a stratum's point is uniform within it (to 2^{−53}).
//! π + j is then an integer < 2^53 times 2^{−(53−b)}, exact in f64, at least
//! 2^{−(53−b)} from either end of its stratum; after the one division by n it
//! is at least 2^{−53} from the stratum's bounds in exact arithmetic, more than
//! the division's rounding error (≤ 2^{−54} below 1). So the computed u_d(i) lies
//! strictly inside stratum π_d(i): exact stratification, and 0 < u < 1.

use super::{derive_key, splitmix64, DIM};

/// Feistel rounds (Luby and Rackoff's four, for a well-mixed permutation).
const ROUNDS: usize = 4;
/// Key-derivation tags: the permutation's round keys and the jitter's key.
const TAG_PERMUTATION: u64 = 0x4c48_5350_4552_4d31; // "LHSPERM1"
const TAG_JITTER: u64 = 0x4c48_534a_4954_5431; // "LHSJITT1"

/// The keys and sizes of one n-point Latin hypercube design.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Lhs {
    n: u64,
    /// Bits of the Feistel halves: the high half has `hi_bits` (⌊k/2⌋), the low half `lo_bits` (⌈k/2⌉).
    hi_bits: u32,
    lo_bits: u32,
    /// Bits b of the jitter grid's spacing: the numerator's unit is 2^{−(53−b)}.
    jitter_shift: u32,
    /// n·2^{53−b} (≤ 2^53, exact), the divisor that turns the numerator into u.
    denominator: u64,
    /// Round keys of each coordinate's permutation.
    round_keys: [[u64; ROUNDS]; DIM],
    /// Each coordinate's jitter key.
    jitter_keys: [u64; DIM],
}

impl Lhs {
    /// The design of `n` points (1 ≤ n ≤ 2^32, the caller clamps).
    pub(super) fn new(seed: u64, n: u64) -> Self {
        debug_assert!((1..=super::MAX_POINTS).contains(&n));
        // b = ⌈log₂ n⌉: every stratum index < n ≤ 2^b.
        let b = u64::BITS - (n - 1).leading_zeros();
        // The Feistel network needs two non-empty halves: k ≥ 2.
        let k = b.max(2);
        let hi_bits = k / 2;
        let lo_bits = k - hi_bits;
        let jitter_shift = 53 - b;
        let round_keys = std::array::from_fn(|d| std::array::from_fn(|r| derive_key(seed, TAG_PERMUTATION, d, r)));
        let jitter_keys = std::array::from_fn(|d| derive_key(seed, TAG_JITTER, d, 0));
        Lhs { n, hi_bits, lo_bits, jitter_shift, denominator: n << jitter_shift, round_keys, jitter_keys }
    }

    /// π_d(i): the stratum of point `i` in coordinate `d` (i < n).
    #[inline]
    pub(super) fn stratum(&self, i: u64, d: usize) -> u64 {
        let keys = &self.round_keys[d];
        let mut x = i;
        loop {
            x = self.feistel(keys, x);
            if x < self.n {
                return x;
            }
        }
    }

    /// The Feistel network on k = hi_bits + lo_bits bits (x < 2^k).
    #[inline]
    fn feistel(&self, keys: &[u64; ROUNDS], mut x: u64) -> u64 {
        let (mut hi_bits, mut lo_bits) = (self.hi_bits, self.lo_bits);
        for &key in keys {
            let lo = x & ((1 << lo_bits) - 1);
            let hi = x >> lo_bits;
            // F(lo): the top hi_bits bits of a multiply–xorshift hash (hi_bits ≥ 1).
            let h = (lo ^ key).wrapping_mul(0x9e37_79b9_7f4a_7c15);
            let h = (h ^ (h >> 29)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            let f = h >> (64 - hi_bits);
            // (hi, lo) ↦ (lo, hi ⊕ F(lo)): lo becomes the high part, of lo_bits bits.
            x = (lo << hi_bits) | (hi ^ f);
            std::mem::swap(&mut hi_bits, &mut lo_bits);
        }
        x
    }

    /// u_d(i) = (π_d(i) + j_d(i)) / n, strictly inside stratum π_d(i).
    #[inline]
    pub(super) fn coordinate(&self, i: u64, d: usize) -> f64 {
        let stratum = self.stratum(i, d);
        // 2m + 1 with m the top 52 − b bits of the hash: an odd numerator < 2^{53−b}.
        let h = splitmix64(self.jitter_keys[d].wrapping_add(i));
        let m = if self.jitter_shift > 1 { h >> (65 - self.jitter_shift) } else { 0 };
        let numerator = (stratum << self.jitter_shift) | (2 * m + 1);
        numerator as f64 / self.denominator as f64
    }
}
