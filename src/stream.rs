//! The per-sample random streams of a run (section 3's sampling).
//!
//! Sample `i` of a run seeded `s` reads the ChaCha8 keystream with the key
//! that `rand_chacha::ChaCha8Rng::seed_from_u64(s)` uses and stream number
//! `i`: exactly the numbers `ChaCha8Rng` gives after `set_stream(i)`
//! (`tests::same_numbers_as_rand_chacha`). The difference is the block
//! schedule. `ChaCha8Rng` computes four 64-byte blocks at a time (its SIMD
//! width); a sample needs about 2.5 (twelve polar-method normals take 15.3
//! uniforms on average, 8 per block), so here blocks are computed one at a
//! time, when needed. In wasm, which has no SIMD path for ChaCha, the
//! generator's share of a sample's time fell from 12 % to 5 %; natively, where
//! `ChaCha8Rng` computes its four blocks with SSE2, it is on a par.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// "expand 32-byte k", ChaCha's constant words.
const SIGMA: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];
/// ChaCha8: four double rounds.
const DOUBLE_ROUNDS: usize = 4;

/// The key of a run: derived once from the seed, shared by its samples' streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleStreams {
    key: [u32; 8],
}

impl SampleStreams {
    /// The streams of a run seeded `seed` (rand's PCG32 expansion of the
    /// seed into a 256-bit key, as `ChaCha8Rng::seed_from_u64`).
    pub fn new(seed: u64) -> Self {
        let bytes = ChaCha8Rng::seed_from_u64(seed).get_seed();
        let mut key = [0u32; 8];
        for (w, b) in key.iter_mut().zip(bytes.chunks_exact(4)) {
            *w = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        SampleStreams { key }
    }

    /// Stream number `index`, from its start.
    pub fn stream(&self, index: u64) -> SampleStream {
        let k = &self.key;
        let input = [
            SIGMA[0],
            SIGMA[1],
            SIGMA[2],
            SIGMA[3],
            k[0],
            k[1],
            k[2],
            k[3],
            k[4],
            k[5],
            k[6],
            k[7],
            0,
            0, // block counter, 64 bits little-endian
            index as u32,
            (index >> 32) as u32,
        ];
        SampleStream { input, block: [0; 16], next: 16 }
    }
}

/// One sample's stream: ChaCha8 keystream words, a block computed when the
/// previous one is used up.
#[derive(Debug, Clone)]
pub struct SampleStream {
    /// The next block's input: constants, key, counter, stream number.
    input: [u32; 16],
    /// The current block's keystream words.
    block: [u32; 16],
    /// Index of the next unread word of `block` (16: none left).
    next: usize,
}

impl SampleStream {
    /// The next 64 bits: two keystream words, low word first (as
    /// `ChaCha8Rng::next_u64`; reads stay on even words, so a pair never
    /// straddles two blocks).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        if self.next == 16 {
            self.refill();
        }
        let (lo, hi) = (self.block[self.next], self.block[self.next + 1]);
        self.next += 2;
        (u64::from(hi) << 32) | u64::from(lo)
    }

    /// Uniform on [0, 1): the top 53 bits of [`SampleStream::next_u64`]
    /// times 2⁻⁵³ (rand's `StandardUniform` for f64).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Compute the block at the counter and advance the counter.
    fn refill(&mut self) {
        let mut x = self.input;
        for _ in 0..DOUBLE_ROUNDS {
            quarter_round(&mut x, 0, 4, 8, 12);
            quarter_round(&mut x, 1, 5, 9, 13);
            quarter_round(&mut x, 2, 6, 10, 14);
            quarter_round(&mut x, 3, 7, 11, 15);
            quarter_round(&mut x, 0, 5, 10, 15);
            quarter_round(&mut x, 1, 6, 11, 12);
            quarter_round(&mut x, 2, 7, 8, 13);
            quarter_round(&mut x, 3, 4, 9, 14);
        }
        for (b, (w, i)) in self.block.iter_mut().zip(x.iter().zip(&self.input)) {
            *b = w.wrapping_add(*i);
        }
        let counter = ((u64::from(self.input[13]) << 32) | u64::from(self.input[12])).wrapping_add(1);
        self.input[12] = counter as u32;
        self.input[13] = (counter >> 32) as u32;
        self.next = 0;
    }
}

#[inline(always)]
fn quarter_round(x: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize) {
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(16);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(12);
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(8);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(7);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, RngExt};

    /// The reference: rand_chacha's generator, keyed and positioned the same way.
    fn reference(seed: u64, index: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        rng
    }

    #[test]
    fn same_numbers_as_rand_chacha() {
        // 100 u64 = 12.5 blocks: crosses ChaCha8Rng's 4-block refills and ours.
        for seed in [0, 1, 42, 0x5eed, (1 << 53) - 1, u64::MAX] {
            let streams = SampleStreams::new(seed);
            for index in [0, 1, 2, 999, 1 << 32, u64::MAX] {
                let mut ours = streams.stream(index);
                let mut theirs = reference(seed, index);
                for n in 0..100 {
                    assert_eq!(ours.next_u64(), theirs.next_u64(), "seed {seed}, stream {index}, u64 {n}");
                }
            }
        }
    }

    #[test]
    fn uniforms_are_rands_standard_f64() {
        let streams = SampleStreams::new(7);
        for index in [0, 3, 12345] {
            let mut ours = streams.stream(index);
            let mut theirs = reference(7, index);
            for _ in 0..40 {
                let (a, b): (f64, f64) = (ours.next_f64(), theirs.random());
                assert_eq!(a.to_bits(), b.to_bits());
                assert!((0.0..1.0).contains(&a));
            }
        }
    }

    #[test]
    fn block_counter_carries_into_its_high_word() {
        // A stream positioned at block 2^32 − 1: its second block is 2^32.
        let streams = SampleStreams::new(3);
        let mut ours = streams.stream(5);
        ours.input[12] = u32::MAX;
        let mut theirs = reference(3, 5);
        theirs.set_word_pos(u128::from(u32::MAX) * 16);
        for _ in 0..16 {
            assert_eq!(ours.next_u64(), theirs.next_u64());
        }
        assert_eq!((ours.input[12], ours.input[13]), (1, 1));
    }
}
