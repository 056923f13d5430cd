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
//! **The permutation** is a keyed Feistel network on the pairs
//! (L, R) ∈ [0, a) × [0, b), a = ⌈√n⌉, b = ⌈n/a⌉, x = L·b + R (Black and
//! Rogaway 2002, the Feistel construction with modular addition of FFX),
//! restricted to 0 … n−1 by cycle-walking: apply the network again until
//! the value falls below n. A round (L, R) ↦ (R, (L + F(R)) mod p), p the
//! current radix of L, is a bijection [0, p) × [0, q) → [0, q) × [0, p)
//! (undone by L = (R′ − F(L′)) mod p) whatever F is; the radices swap every
//! round and an even number of rounds restores them, so the network is a
//! bijection of [0, a·b). Cycle-walking from x < n follows x's cycle of that
//! bijection to the next element below n: a bijection of 0 … n−1 (its inverse
//! walks the cycle backwards). a·b − n < a, so a walk repeats with probability
//! below 1/b ≈ 1/√n (none at n = 10^4 = 100·100). F is a 64-bit multiply–xorshift
//! hash of R and the round's key, taken to [0, p) by its top 32 bits times p
//! (Lemire's multiply-shift range reduction); the keys are drawn per
//! coordinate from the seed.
//!
//! **The jitter** j_d(i) = (2m + 1)·2^{−(53−e)}, m the top 52 − e bits of a
//! hash of (seed, d, i) and e = ⌈log₂ n⌉, is uniform on the 2^{52−e} midpoints
//! of a grid on (0, 1): so a stratum's point is uniform within it (to 2^{−53}).
//! π + j is then an integer < 2^53 times 2^{−(53−e)}, exact in f64, at least
//! 2^{−(53−e)} from either end of its stratum; after the one division by n it
//! is at least 2^{−53} from the stratum's bounds in exact arithmetic, more than
//! the division's rounding error (≤ 2^{−54} below 1). So the computed u_d(i) lies
//! strictly inside stratum π_d(i): exact stratification, and 0 < u < 1.

use super::{derive_key, splitmix64, DIM};

/// Feistel rounds at radices b ≥ 32 (n > 992). Four rounds (Luby and
/// Rackoff's) leave two inputs with the same low half visibly dependent (over
/// seeds, χ² of the pair (π(0), π(32)) at n = 1000: 394 on 49 cells); six pass
/// (`tests::lhs_permutations_are_uniform_over_seeds`).
const ROUNDS: usize = 6;
/// Feistel rounds at smaller radices, where each round's function has few
/// values (p^q): at n = 7 (radices 3 and 3) six rounds still give χ² 295 on
/// 42 cells for (π(0), π(1)), ten 47; at n = 257 six rounds give four pairs'
/// χ² summing to 250 on 196 cells, eight 206.
const ROUNDS_SMALL: usize = 12;
const _: () = assert!(ROUNDS.is_multiple_of(2) && ROUNDS_SMALL.is_multiple_of(2));

/// Key-derivation tags: the permutation's round keys and the jitter's key.
const TAG_PERMUTATION: u64 = 0x4c48_5350_4552_4d31; // "LHSPERM1"
const TAG_JITTER: u64 = 0x4c48_534a_4954_5431; // "LHSJITT1"

/// The keys and sizes of one n-point Latin hypercube design.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Lhs {
    n: u64,
    /// The radices of the Feistel halves, a = ⌈√n⌉ and b = ⌈n/a⌉ (a·b ≥ n, both ≤ 2^16).
    a: u64,
    b: u64,
    /// 53 − ⌈log₂ n⌉: the jitter's numerator counts units of 2^{−jitter_shift}.
    jitter_shift: u32,
    /// n·2^{jitter_shift} (≤ 2^53, exact), the divisor that turns the numerator into u.
    denominator: f64,
    /// Rounds of the network: [`ROUNDS`], or [`ROUNDS_SMALL`] if b < 32.
    rounds: usize,
    /// Round keys of each coordinate's permutation (the first `rounds` used).
    round_keys: [[u64; ROUNDS_SMALL]; DIM],
    /// Each coordinate's jitter key.
    jitter_keys: [u64; DIM],
}

impl Lhs {
    /// The design of `n` points (1 ≤ n ≤ 2^32, the caller clamps).
    pub(super) fn new(seed: u64, n: u64) -> Self {
        debug_assert!((1..=super::MAX_POINTS).contains(&n));
        // a = ⌈√n⌉ (sqrt is correctly rounded; the loops make it exact).
        let mut a = (n as f64).sqrt() as u64;
        while a * a < n {
            a += 1;
        }
        while a > 1 && (a - 1) * (a - 1) >= n {
            a -= 1;
        }
        let b = n.div_ceil(a);
        // ⌈log₂ n⌉: every stratum index < n ≤ 2^⌈log₂ n⌉.
        let log2 = u64::BITS - (n - 1).leading_zeros();
        let jitter_shift = 53 - log2;
        let round_keys = std::array::from_fn(|d| std::array::from_fn(|r| derive_key(seed, TAG_PERMUTATION, d, r)));
        let jitter_keys = std::array::from_fn(|d| derive_key(seed, TAG_JITTER, d, 0));
        let rounds = if b >= 32 { ROUNDS } else { ROUNDS_SMALL };
        let denominator = (n << jitter_shift) as f64;
        Lhs { n, a, b, jitter_shift, denominator, rounds, round_keys, jitter_keys }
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

    /// The Feistel network on [0, a·b) (x < a·b).
    #[inline]
    fn feistel(&self, keys: &[u64; ROUNDS_SMALL], x: u64) -> u64 {
        // x = l·q + r with l ∈ [0, p), r ∈ [0, q).
        let (mut p, mut q) = (self.a, self.b);
        let (mut l, mut r) = self.split(x);
        for &key in &keys[..self.rounds] {
            (l, r) = (r, add_mod(l, round_function(r, key, p), p));
            (p, q) = (q, p);
        }
        l * q + r
    }

    /// x ↦ (⌊x/b⌋, x mod b). x < a·b ≤ 2^32 (a = 2^16 gives b ≤ 2^16, a < 2^16 gives
    /// b ≤ a), so a 32-bit division does.
    #[inline]
    fn split(&self, x: u64) -> (u64, u64) {
        let (x, b) = (x as u32, self.b as u32);
        (u64::from(x / b), u64::from(x % b))
    }

    /// The jitter's m for point i, coordinate d: the top 52 − e bits of a hash.
    #[inline]
    fn jitter_m(&self, i: u64, d: usize) -> u64 {
        let h = splitmix64(self.jitter_keys[d].wrapping_add(i));
        if self.jitter_shift > 1 {
            h >> (65 - self.jitter_shift)
        } else {
            0
        }
    }

    /// u_d(i) = (π_d(i) + j_d(i)) / n, strictly inside stratum π_d(i).
    #[inline]
    pub(super) fn coordinate(&self, i: u64, d: usize) -> f64 {
        self.unit(self.stratum(i, d), self.jitter_m(i, d))
    }

    /// All 12 coordinates, the same numbers as [`Lhs::coordinate`]: the 12
    /// networks run round by round side by side (independent work the processor
    /// overlaps), sharing the first split of i; then the rare repeated walks.
    #[inline]
    pub(super) fn point(&self, i: u64) -> [f64; DIM] {
        let (mut p, mut q) = (self.a, self.b);
        let (l0, r0) = self.split(i);
        let (mut l, mut r) = ([l0; DIM], [r0; DIM]);
        for round in 0..self.rounds {
            for d in 0..DIM {
                let s = add_mod(l[d], round_function(r[d], self.round_keys[d][round], p), p);
                (l[d], r[d]) = (r[d], s);
            }
            (p, q) = (q, p);
        }
        std::array::from_fn(|d| {
            let mut x = l[d] * q + r[d];
            while x >= self.n {
                x = self.feistel(&self.round_keys[d], x);
            }
            self.unit(x, self.jitter_m(i, d))
        })
    }

    /// (π + (2m + 1)·2^{−(53−e)}) / n for a stratum π < n and m < 2^{52−e}: one rounding.
    #[inline]
    pub(super) fn unit(&self, stratum: u64, m: u64) -> f64 {
        // < 2^53: exact as a signed integer too, whose conversion is the cheaper one.
        let numerator = (stratum << self.jitter_shift) | (2 * m + 1);
        numerator as i64 as f64 / self.denominator
    }

    /// The largest m of [`Lhs::unit`], 2^{52−e} − 1 (the point nearest the stratum's upper bound).
    #[cfg(test)]
    pub(super) fn max_m(&self) -> u64 {
        (1 << (self.jitter_shift - 1)) - 1
    }
}

/// F(r) = ⌊(h ≫ 32)·p / 2^32⌋ ∈ [0, p), h a multiply–xorshift hash of r and the
/// round's key (the range reduction is Lemire's multiply-shift; p ≤ 2^16 + 1).
#[inline(always)]
fn round_function(r: u64, key: u64, p: u64) -> u64 {
    let h = (r ^ key).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let h = (h ^ (h >> 29)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    ((h >> 32) * p) >> 32
}

/// (l + f) mod p for l, f < p: s − p if that does not wrap, else s, taken as
/// a minimum (branch-free).
#[inline(always)]
fn add_mod(l: u64, f: u64, p: u64) -> u64 {
    let s = l + f;
    s.min(s.wrapping_sub(p))
}
