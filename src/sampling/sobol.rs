//! The 12-dimensional Sobol' sequence (Sobol' 1967) with the Joe–Kuo
//! direction numbers (2008) and a hash-based Owen scramble (Owen 1995,
//! Burley 2020), at 32-bit precision.
//!
//! **Unscrambled**: coordinate d of point i is the 32-bit integer
//! x_d(i) = ⊕_{k ≥ 1, g_k = 1} v_{d,k}, where g = i ⊕ ⌊i/2⌋ is i's Gray code and
//! g_k its k-th bit from the least significant; v_{d,k} = m_{d,k}·2^{32−k} are
//! the direction numbers: m_{d,1…s} from the Joe–Kuo table, then
//! m_{d,k} = 2a_1 m_{k−1} ⊕ 2²a_2 m_{k−2} ⊕ … ⊕ 2^{s−1}a_{s−1} m_{k−s+1} ⊕ 2^s m_{k−s} ⊕ m_{k−s}
//! (Bratley and Fox 1988, as Joe and Kuo's `sobol.cc` computes them); dimension
//! 1 has every m = 1 (the van der Corput sequence). The Gray code makes point i
//! the i-th point of Joe and Kuo's generator and of SciPy's
//! `qmc.Sobol(scramble=False)`, which step through the sequence in Gray-code
//! order; it maps 0 … 2^m−1 onto itself, so the first 2^m points are the same
//! set either way (the net). Here point i is computed from the bits of i alone.
//!
//! **Scrambled**: y_d = S_d(x_d) with S_d Burley's nested uniform scramble,
//! reverse_bits ∘ LK_{s_d} ∘ reverse_bits: LK is the Laine–Karras-style hash
//! x ← x + s; x ← x ⊕ x·c for four even constants c. Adding s and xoring with
//! x times an even number change bit k only as a function of the bits below it;
//! after the reversal, each bit of x_d is flipped as a function of the bits
//! above it, which is an Owen (nested) scramble: it maps every dyadic interval
//! [a/2^q, (a+1)/2^q) onto another one, one to one, so the points' net and
//! stratification properties (t-values) are kept. s_d is hashed from (seed, d).
//! The bit-reversed direction numbers are tabulated (reversal is linear under ⊕),
//! so one reversal per coordinate remains.
//!
//! **To (0, 1)**: u = (y + ½)·2^{−32}, the middle of y's cell of width 2^{−32}
//! (exact in f64): 2^{−33} ≤ u ≤ 1 − 2^{−33}. Indices are taken modulo 2^32
//! (32-bit precision; runs have at most 10^7 < 2^24 samples).

use super::joe_kuo::DIMENSIONS_2_TO_12;
use super::{derive_key, DIM};

/// Bits of precision of the direction numbers and points.
pub(crate) const BITS: usize = 32;
/// Key-derivation tag of the per-dimension scramble seeds.
const TAG_SCRAMBLE: u64 = 0x534f_424f_4c4f_574e; // "SOBOLOWN"

/// v_{d,k} for k = 1 … 32 (index k − 1), dimension d = 0 … 11 (index d).
pub(crate) const DIRECTIONS: [[u32; BITS]; DIM] = directions();
/// The same, bit-reversed and transposed: row k − 1 holds every dimension's v_{d,k}.
const REVERSED: [[u32; DIM]; BITS] = reversed(&DIRECTIONS);

/// The direction numbers from the Joe–Kuo table (a `const fn`: computed by the compiler).
const fn directions() -> [[u32; BITS]; DIM] {
    let mut v = [[0u32; BITS]; DIM];
    // Dimension 1: m_k = 1, v_k = 2^{32−k}.
    let mut k = 0;
    while k < BITS {
        v[0][k] = 1 << (BITS - 1 - k);
        k += 1;
    }
    let mut d = 1;
    while d < DIM {
        let p = DIMENSIONS_2_TO_12[d - 1];
        let s = p.s as usize;
        let mut k = 0; // index k ↔ direction number k + 1
        while k < BITS {
            v[d][k] = if k < s {
                p.m[k] << (BITS - 1 - k)
            } else {
                // v_k = v_{k−s} ⊕ (v_{k−s} ≫ s) ⊕ ⊕_{j=1}^{s−1} a_j v_{k−j}.
                let mut x = v[d][k - s] ^ (v[d][k - s] >> s);
                let mut j = 1;
                while j < s {
                    if (p.a >> (s - 1 - j)) & 1 == 1 {
                        x ^= v[d][k - j];
                    }
                    j += 1;
                }
                x
            };
            k += 1;
        }
        d += 1;
    }
    v
}

/// Transpose and bit-reverse the direction numbers.
const fn reversed(v: &[[u32; BITS]; DIM]) -> [[u32; DIM]; BITS] {
    let mut r = [[0u32; DIM]; BITS];
    let mut k = 0;
    while k < BITS {
        let mut d = 0;
        while d < DIM {
            r[k][d] = v[d][k].reverse_bits();
            d += 1;
        }
        k += 1;
    }
    r
}

/// Gray code of the index, modulo 2^32.
#[inline]
fn gray(i: u64) -> u32 {
    let i = i as u32;
    i ^ (i >> 1)
}

/// The unscrambled x_d(i) (bits in the usual order: x / 2^32 is the point).
#[cfg(test)]
pub(crate) fn unscrambled(i: u64, d: usize) -> u32 {
    let mut g = gray(i);
    let mut x = 0u32;
    while g != 0 {
        x ^= REVERSED[g.trailing_zeros() as usize][d];
        g &= g - 1;
    }
    x.reverse_bits()
}

/// Burley's improved Laine–Karras hash: bit k of the result depends only on bits 0 … k of x.
#[inline]
pub(crate) fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// y ↦ u = (y + ½)·2^{−32}.
#[inline]
fn to_unit(y: u32) -> f64 {
    (f64::from(y) + 0.5) * (1.0 / (1u64 << 32) as f64)
}

/// The scramble seeds of one scrambled Sobol' design.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Sobol {
    seeds: [u32; DIM],
}

impl Sobol {
    pub(super) fn new(seed: u64) -> Self {
        Sobol { seeds: std::array::from_fn(|d| (derive_key(seed, TAG_SCRAMBLE, d, 0) >> 32) as u32) }
    }

    /// The scrambled coordinate y_d(i) as a 32-bit integer.
    #[inline]
    pub(crate) fn scrambled(&self, i: u64, d: usize) -> u32 {
        let mut g = gray(i);
        let mut x = 0u32; // bit-reversed x_d(i)
        while g != 0 {
            x ^= REVERSED[g.trailing_zeros() as usize][d];
            g &= g - 1;
        }
        laine_karras(x, self.seeds[d]).reverse_bits()
    }

    #[inline]
    pub(super) fn coordinate(&self, i: u64, d: usize) -> f64 {
        to_unit(self.scrambled(i, d))
    }

    /// All 12 coordinates: one pass over i's bits, a row of 12 direction numbers per set bit.
    #[inline]
    pub(super) fn point(&self, i: u64) -> [f64; DIM] {
        let mut g = gray(i);
        let mut x = [0u32; DIM];
        while g != 0 {
            let row = &REVERSED[g.trailing_zeros() as usize];
            for (x, v) in x.iter_mut().zip(row) {
                *x ^= v;
            }
            g &= g - 1;
        }
        std::array::from_fn(|d| to_unit(laine_karras(x[d], self.seeds[d]).reverse_bits()))
    }
}
