//! Checks of the sampling schemes: LHS stratification, the Sobol' points
//! against SciPy, nets and t-values, determinism, range, discrepancy.

use super::joe_kuo::DIMENSIONS_2_TO_12;
use super::sobol::{laine_karras, unscrambled, BITS, DIRECTIONS};
use super::*;
use crate::stream::SampleStreams;

const SEEDS: [u64; 3] = [0, 1, 0xdead_beef_5eed];

/// The stratum k of u (k/n < u < (k+1)/n) in exact arithmetic, or None if u
/// is not strictly inside one (on a bound, or outside (0, 1)).
fn exact_stratum(u: f64, n: u64) -> Option<u64> {
    if !(u > 0.0 && u < 1.0 && u.is_normal()) {
        return None;
    }
    // u = mantissa · 2^(e − 1075) exactly; u·n = mantissa·n / 2^shift.
    let bits = u.to_bits();
    let e = (bits >> 52) & 0x7ff;
    let mantissa = u128::from((bits & ((1 << 52) - 1)) | (1 << 52));
    let shift = 1075 - e as u32;
    assert!(shift < 128, "u = {u:e} too small for this check");
    let product = mantissa * u128::from(n);
    let remainder = product & ((1u128 << shift) - 1);
    (remainder != 0).then_some((product >> shift) as u64)
}

#[test]
fn scheme_keys_round_trip() {
    for scheme in Scheme::ALL {
        assert_eq!(Scheme::parse(scheme.key()), Some(scheme));
        let json = serde_json::to_string(&scheme).unwrap();
        assert_eq!(json, format!("\"{}\"", scheme.key()));
        assert_eq!(serde_json::from_str::<Scheme>(&json).unwrap(), scheme);
    }
    assert_eq!(Scheme::default(), Scheme::Random);
    for bad in ["LHS", "Sobol", "", "latin", "sobol "] {
        assert_eq!(Scheme::parse(bad), None, "{bad:?}");
        assert!(serde_json::from_str::<Scheme>(&format!("\"{bad}\"")).is_err());
    }
    assert!(Design::new(Scheme::Random, 1, 100).is_none());
}

#[test]
fn lhs_hits_every_stratum_of_every_coordinate_once() {
    for n in [1u64, 2, 3, 7, 1000, 1024, 4097] {
        for seed in SEEDS {
            let design = Design::new(Scheme::Lhs, seed, n).unwrap();
            for d in 0..DIM {
                let mut hits = vec![0u32; n as usize];
                for i in 0..n {
                    let u = design.coordinate(i, d);
                    let k = exact_stratum(u, n).unwrap_or_else(|| panic!("n {n}, d {d}, i {i}: u = {u:e} on a bound"));
                    hits[k as usize] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "n {n}, seed {seed}, d {d}: {hits:?}");
            }
        }
    }
    // The longest cycle-walks: n just above a power of two, and the largest n.
    for n in [(1u64 << 20) + 1, (1 << 16) - 1] {
        let design = Design::new(Scheme::Lhs, 3, n).unwrap();
        let mut hits = vec![false; n as usize];
        for i in 0..n {
            let k = exact_stratum(design.coordinate(i, 5), n).unwrap() as usize;
            assert!(!hits[k], "n {n}: stratum {k} twice");
            hits[k] = true;
        }
    }
    let n = MAX_POINTS;
    let design = Design::new(Scheme::Lhs, 9, n).unwrap();
    for i in [0, 1, n / 2, n - 2, n - 1] {
        for d in 0..DIM {
            assert!(exact_stratum(design.coordinate(i, d), n).is_some());
        }
    }
}

#[test]
fn lhs_extreme_jitters_stay_inside_their_strata() {
    // The jitters nearest each end of a stratum, for every stratum: the one
    // rounding of (π + j)/n never reaches the stratum's bounds (a naive
    // (π + 53-bit j)/n rounds onto the upper bound for some π here).
    for n in [1u64, 2, 3, 7, 1000, 1024, 4097, 1_000_003, 9_999_999, 10_000_000] {
        let lhs = super::lhs::Lhs::new(1, n);
        let strata: Vec<u64> = if n <= 5000 { (0..n).collect() } else { (0..2000).chain(n - 2000..n).collect() };
        for k in strata {
            for m in [0, 1, lhs.max_m() - 1, lhs.max_m()] {
                assert_eq!(exact_stratum(lhs.unit(k, m), n), Some(k), "n {n}, stratum {k}, m {m}");
            }
        }
    }
}

/// Pearson's χ² of counts against equal expected counts.
fn chi_square(counts: &[u64]) -> f64 {
    let expected = counts.iter().sum::<u64>() as f64 / counts.len() as f64;
    counts.iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum()
}

/// Over 84 000 seeds, the χ² of (π(i), π(j)) against the law of a uniformly
/// random permutation: on the n(n − 1) ordered pairs of distinct strata if n ≤ 7,
/// else on 7 × 7 groups of strata (their expected counts from the group sizes).
fn pair_chi_square(n: u64, i: u64, j: u64) -> (f64, usize) {
    let seeds = 84_000u64;
    let groups = n.min(7);
    let size = |g: u64| ((g + 1) * n).div_ceil(groups) - (g * n).div_ceil(groups);
    let mut cells = vec![0u64; (groups * groups) as usize];
    for seed in 0..seeds {
        // A different coordinate for each seed: every coordinate's keys take part.
        let lhs = super::lhs::Lhs::new(seed, n);
        let d = (seed % 12) as usize;
        let (x, y) = (lhs.stratum(i, d), lhs.stratum(j, d));
        assert_ne!(x, y);
        cells[(x * groups / n * groups + y * groups / n) as usize] += 1;
    }
    let mut chi = 0.0;
    let mut kept = 0;
    for (k, &count) in cells.iter().enumerate() {
        let (gx, gy) = (k as u64 / groups, k as u64 % groups);
        let (sx, sy) = (size(gx) as f64, size(gy) as f64);
        let pairs = sx * sy - if gx == gy { sx } else { 0.0 };
        if pairs > 0.0 {
            let expected = seeds as f64 * pairs / (n as f64 * (n as f64 - 1.0));
            chi += (count as f64 - expected).powi(2) / expected;
            kept += 1;
        }
    }
    (chi, kept)
}

#[test]
fn lhs_permutations_are_uniform_over_seeds() {
    // As for a uniformly random permutation (what McKay's unbiasedness and
    // variance results assume): pairs of points, among them pairs with the same
    // low Feistel half (i = 3 and j = 3 + k·b), which few rounds leave dependent.
    // Bounds: the 1 − 10⁻⁶ quantiles, `scipy.stats.chi2.ppf(1 - 1e-6, k)` = 99.2
    // for k = 41 (n = 7), 109.7 for k = 48, 23.9 for k = 1.
    for (n, b) in [(7u64, 3u64), (20, 4), (65, 8), (257, 16), (1000, 32), (4097, 64)] {
        for (i, j) in [(0, 1), (0, n - 1), (3, 3 + b), (3, 3 + b * ((n - 4) / b))] {
            let (chi, cells) = pair_chi_square(n, i, j);
            let bound = if cells == 42 { 99.2 } else { 109.7 };
            println!("n {n}, (π({i}), π({j})): χ² {chi:.1} on {cells} cells");
            assert!(chi < bound, "n {n}, ({i}, {j}): χ² {chi} on {cells} cells");
        }
    }
    let mut two = [0u64; 2];
    for seed in 0..84_000 {
        two[super::lhs::Lhs::new(seed, 2).stratum(0, 0) as usize] += 1;
    }
    assert!(chi_square(&two) < 23.9, "{two:?}");
}

#[test]
fn lhs_points_are_uniform_within_strata_and_coordinates_unpaired() {
    // n·u − π over 12 coordinates × 4097 points: uniform on (0, 1), so mean ½,
    // variance 1/12 (the variance of the sample variance of U(0,1) is (1/80 − 1/144)/N),
    // Kolmogorov–Smirnov distance below 1.63/√N (the 1 % critical value).
    let n = 4097u64;
    for seed in SEEDS {
        let design = Design::new(Scheme::Lhs, seed, n).unwrap();
        let mut offsets = Vec::new();
        let mut strata = vec![vec![0f64; n as usize]; DIM];
        for i in 0..n {
            for (d, s) in strata.iter_mut().enumerate() {
                let u = design.coordinate(i, d);
                let k = exact_stratum(u, n).unwrap();
                s[i as usize] = k as f64;
                offsets.push(u * n as f64 - k as f64);
            }
        }
        let count = offsets.len() as f64;
        let mean = offsets.iter().sum::<f64>() / count;
        let var = offsets.iter().map(|x| (x - 0.5) * (x - 0.5)).sum::<f64>() / count;
        assert!((mean - 0.5).abs() < 5.0 * (1.0 / 12.0 / count).sqrt(), "seed {seed}: mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 5.0 * ((1.0 / 80.0 - 1.0 / 144.0) / count).sqrt(), "seed {seed}: var {var}");
        offsets.sort_by(f64::total_cmp);
        let ks = offsets
            .iter()
            .enumerate()
            .map(|(r, &x)| (x - r as f64 / count).max((r + 1) as f64 / count - x))
            .fold(0.0, f64::max);
        assert!(ks < 1.63 / count.sqrt(), "seed {seed}: KS {ks}");
        // Strata of two coordinates: rank correlation ~ N(0, 1/(n − 1)) if independent.
        let c = (n as f64 - 1.0) / 2.0;
        for a in 0..DIM {
            for b in a + 1..DIM {
                let r: f64 = strata[a].iter().zip(&strata[b]).map(|(x, y)| (x - c) * (y - c)).sum::<f64>()
                    / (n as f64 * (n as f64 * n as f64 - 1.0) / 12.0);
                assert!(r.abs() < 5.0 / (n as f64 - 1.0).sqrt(), "seed {seed}, coordinates {a}, {b}: r = {r}");
            }
        }
    }
}

/// The first 16 unscrambled points ×2^32, from SciPy 1.17.1:
/// `(qmc.Sobol(d=12, scramble=False, bits=32).random(16) * 2.0**32).astype(np.uint64)`
/// (`from scipy.stats import qmc; import numpy as np`).
const SCIPY_FIRST: [[u32; 12]; 16] = [
    [
        0x00000000, 0x00000000, 0x00000000, 0x00000000, 0x00000000, 0x00000000, 0x00000000, 0x00000000, 0x00000000,
        0x00000000, 0x00000000, 0x00000000,
    ],
    [
        0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000,
        0x80000000, 0x80000000, 0x80000000,
    ],
    [
        0xc0000000, 0x40000000, 0x40000000, 0x40000000, 0xc0000000, 0xc0000000, 0x40000000, 0xc0000000, 0xc0000000,
        0xc0000000, 0xc0000000, 0xc0000000,
    ],
    [
        0x40000000, 0xc0000000, 0xc0000000, 0xc0000000, 0x40000000, 0x40000000, 0xc0000000, 0x40000000, 0x40000000,
        0x40000000, 0x40000000, 0x40000000,
    ],
    [
        0x60000000, 0x60000000, 0xa0000000, 0xe0000000, 0x60000000, 0x20000000, 0x60000000, 0xe0000000, 0xe0000000,
        0xa0000000, 0xe0000000, 0x60000000,
    ],
    [
        0xe0000000, 0xe0000000, 0x20000000, 0x60000000, 0xe0000000, 0xa0000000, 0xe0000000, 0x60000000, 0x60000000,
        0x20000000, 0x60000000, 0xe0000000,
    ],
    [
        0xa0000000, 0x20000000, 0xe0000000, 0xa0000000, 0xa0000000, 0xe0000000, 0x20000000, 0x20000000, 0x20000000,
        0x60000000, 0x20000000, 0xa0000000,
    ],
    [
        0x20000000, 0xa0000000, 0x60000000, 0x20000000, 0x20000000, 0x60000000, 0xa0000000, 0xa0000000, 0xa0000000,
        0xe0000000, 0xa0000000, 0x20000000,
    ],
    [
        0x30000000, 0x50000000, 0xf0000000, 0x70000000, 0x90000000, 0x50000000, 0x70000000, 0xf0000000, 0xf0000000,
        0x50000000, 0xb0000000, 0x10000000,
    ],
    [
        0xb0000000, 0xd0000000, 0x70000000, 0xf0000000, 0x10000000, 0xd0000000, 0xf0000000, 0x70000000, 0x70000000,
        0xd0000000, 0x30000000, 0x90000000,
    ],
    [
        0xf0000000, 0x10000000, 0xb0000000, 0x30000000, 0x50000000, 0x90000000, 0x30000000, 0x30000000, 0x30000000,
        0x90000000, 0x70000000, 0xd0000000,
    ],
    [
        0x70000000, 0x90000000, 0x30000000, 0xb0000000, 0xd0000000, 0x10000000, 0xb0000000, 0xb0000000, 0xb0000000,
        0x10000000, 0xf0000000, 0x50000000,
    ],
    [
        0x50000000, 0x30000000, 0x50000000, 0x90000000, 0xf0000000, 0x70000000, 0x10000000, 0x10000000, 0x10000000,
        0xf0000000, 0x50000000, 0x70000000,
    ],
    [
        0xd0000000, 0xb0000000, 0xd0000000, 0x10000000, 0x70000000, 0xf0000000, 0x90000000, 0x90000000, 0x90000000,
        0x70000000, 0xd0000000, 0xf0000000,
    ],
    [
        0x90000000, 0x70000000, 0x10000000, 0xd0000000, 0x30000000, 0xb0000000, 0x50000000, 0xd0000000, 0xd0000000,
        0x30000000, 0x90000000, 0xb0000000,
    ],
    [
        0x10000000, 0xf0000000, 0x90000000, 0x50000000, 0xb0000000, 0x30000000, 0xd0000000, 0x50000000, 0x50000000,
        0xb0000000, 0x10000000, 0x30000000,
    ],
];

/// Points 2^k − 1 (k = 1 … 32) ×2^32, whose Gray code is 2^{k−1}: they are the
/// direction numbers v_{d,k}. SciPy 1.17.1, for each k:
/// `s = qmc.Sobol(d=12, scramble=False, bits=32); s.fast_forward(2**k - 1);`
/// `(s.random(1) * 2.0**32).astype(np.uint64)`.
const SCIPY_DIRECTIONS: [[u32; 12]; 32] = [
    [
        0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000, 0x80000000,
        0x80000000, 0x80000000, 0x80000000,
    ],
    [
        0x40000000, 0xc0000000, 0xc0000000, 0xc0000000, 0x40000000, 0x40000000, 0xc0000000, 0x40000000, 0x40000000,
        0x40000000, 0x40000000, 0x40000000,
    ],
    [
        0x20000000, 0xa0000000, 0x60000000, 0x20000000, 0x20000000, 0x60000000, 0xa0000000, 0xa0000000, 0xa0000000,
        0xe0000000, 0xa0000000, 0x20000000,
    ],
    [
        0x10000000, 0xf0000000, 0x90000000, 0x50000000, 0xb0000000, 0x30000000, 0xd0000000, 0x50000000, 0x50000000,
        0xb0000000, 0x10000000, 0x30000000,
    ],
    [
        0x08000000, 0x88000000, 0xe8000000, 0xf8000000, 0xf8000000, 0xc8000000, 0x58000000, 0x88000000, 0x28000000,
        0x98000000, 0x08000000, 0x58000000,
    ],
    [
        0x04000000, 0xcc000000, 0x5c000000, 0x74000000, 0xdc000000, 0x24000000, 0x94000000, 0x24000000, 0xd4000000,
        0x94000000, 0x6c000000, 0xac000000,
    ],
    [
        0x02000000, 0xaa000000, 0x8e000000, 0xa2000000, 0x7a000000, 0x56000000, 0x3e000000, 0x12000000, 0x6a000000,
        0x8a000000, 0x9e000000, 0x96000000,
    ],
    [
        0x01000000, 0xff000000, 0xc5000000, 0x93000000, 0x9d000000, 0xfb000000, 0xe3000000, 0x2d000000, 0x71000000,
        0x5b000000, 0x23000000, 0x2b000000,
    ],
    [
        0x00800000, 0x80800000, 0x68800000, 0xd8800000, 0x5a800000, 0xe0800000, 0xbe800000, 0x76800000, 0x38800000,
        0x33800000, 0x57800000, 0xd4800000,
    ],
    [
        0x00400000, 0xc0c00000, 0x9cc00000, 0x25400000, 0x2fc00000, 0x70400000, 0x23c00000, 0x9e400000, 0x58400000,
        0xd9c00000, 0xadc00000, 0x09400000,
    ],
    [
        0x00200000, 0xa0a00000, 0xee600000, 0x59e00000, 0xa1600000, 0xa8600000, 0x1e200000, 0x08200000, 0xea200000,
        0x72200000, 0x7fa00000, 0xe2a00000,
    ],
    [
        0x00100000, 0xf0f00000, 0x55900000, 0xe6d00000, 0xf0b00000, 0x14300000, 0xf3100000, 0x64100000, 0x31100000,
        0x3f100000, 0x91d00000, 0x52500000,
    ],
    [
        0x00080000, 0x88880000, 0x80680000, 0x78080000, 0xda880000, 0x9ec80000, 0x46780000, 0xb2280000, 0x98a80000,
        0xc1b80000, 0x49880000, 0x4e280000,
    ],
    [
        0x00040000, 0xcccc0000, 0xc09c0000, 0xb40c0000, 0x6fc40000, 0xdf240000, 0x67840000, 0x7d140000, 0x08540000,
        0xa6ec0000, 0xced40000, 0xc71c0000,
    ],
    [
        0x00020000, 0xaaaa0000, 0x60ee0000, 0x82020000, 0x81620000, 0xb6d60000, 0x78460000, 0xfea20000, 0xc22a0000,
        0x53860000, 0x880a0000, 0x629e0000,
    ],
    [
        0x00010000, 0xffff0000, 0x90550000, 0xc3050000, 0x40bb0000, 0x8bbb0000, 0x84670000, 0xba490000, 0xe5250000,
        0x29f50000, 0x2c0f0000, 0x12670000,
    ],
    [
        0x00008000, 0x80008000, 0xe8808000, 0x208f8000, 0x22878000, 0x48008000, 0xc6788000, 0x1a248000, 0xf2b28000,
        0x0a3a8000, 0x3e0d8000, 0x6e138000,
    ],
    [
        0x00004000, 0xc000c000, 0x5cc0c000, 0x51474000, 0xb3c9c000, 0x64004000, 0xa784c000, 0x491b4000, 0x79484000,
        0x1b2ac000, 0x3317c000, 0xf731c000,
    ],
    [
        0x00002000, 0xa000a000, 0x8e606000, 0xfbea2000, 0xfb65a000, 0x36006000, 0xd846a000, 0xc4b5a000, 0xfaa42000,
        0xd392e000, 0x5fb06000, 0x3a98a000,
    ],
    [
        0x00001000, 0xf000f000, 0xc5909000, 0x75d93000, 0xddb2d000, 0xcb003000, 0x5467d000, 0xe3739000, 0xbd731000,
        0x69ff7000, 0xc1f8b000, 0xbe449000,
    ],
    [
        0x00000800, 0x88008800, 0x6868e800, 0xa0858800, 0x78022800, 0x2880c800, 0x9e78d800, 0xf6800800, 0x18a80800,
        0xea380800, 0xe18d8800, 0xf83b8800,
    ],
    [
        0x00000400, 0xcc00cc00, 0x9c9c5c00, 0x914e5400, 0x9c0b3c00, 0x54402400, 0x33845400, 0xde400400, 0x48540400,
        0xab2c0400, 0xb2d7c400, 0xdc2dc400,
    ],
    [
        0x00000200, 0xaa00aa00, 0xeeee8e00, 0xdbe79e00, 0x5a0fb600, 0xfe605600, 0xe6469e00, 0xa8200a00, 0x622a0a00,
        0x4ba60e00, 0x1e106a00, 0xee06a200,
    ],
    [
        0x00000100, 0xff00ff00, 0x5555c500, 0x25db6d00, 0x2d0ddb00, 0xef30fb00, 0xb7673300, 0x34100500, 0xb5250500,
        0xfde50b00, 0x6328b100, 0xb7239300,
    ],
    [
        0x00000080, 0x80808080, 0x8000e880, 0x58800080, 0xa2878080, 0x7e48e080, 0x20f86680, 0x3a280880, 0xdab28280,
        0x60028980, 0xf7858880, 0x1aa80d80,
    ],
    [
        0x00000040, 0xc0c0c0c0, 0xc0005cc0, 0xe54000c0, 0xf3c9c040, 0xaf647040, 0x104477c0, 0x59140240, 0xad484d40,
        0xf006c940, 0xbdc3c2c0, 0x8e5c0ec0,
    ],
    [
        0x00000020, 0xa0a0a0a0, 0x60008e60, 0x79e00020, 0xdb65a020, 0x1eb6a860, 0xf8668020, 0xeca20120, 0x90a426a0,
        0x7834e8a0, 0x77ba63e0, 0xa03e0b60,
    ],
    [
        0x00000010, 0xf0f0f0f0, 0x9000c590, 0xb6d00050, 0x6db2d0b0, 0x9f8b1430, 0x4477c010, 0x974902d0, 0xcc731710,
        0x241a75b0, 0xfdf7b330, 0x703701b0,
    ],
    [
        0x00000008, 0x88888888, 0xe8006868, 0x800800f8, 0x800228f8, 0xd6c81ec8, 0x668020f8, 0x6ca48768, 0x20280b88,
        0x123a8b38, 0xd7800df8, 0x783b88c8,
    ],
    [
        0x00000004, 0xcccccccc, 0x5c009c9c, 0xc00c0074, 0x400b3cdc, 0xbb249f24, 0x77c01044, 0xd75b49e4, 0x10140184,
        0xcf2ac99c, 0xedc0081c, 0x9c2dca54,
    ],
    [
        0x00000002, 0xaaaaaaaa, 0x8e00eeee, 0x200200a2, 0x200fb67a, 0x80d6d6d6, 0x8020f866, 0xcc95a082, 0x880a04a2,
        0xb992e922, 0xdfa0041a, 0xce06a74a,
    ],
    [
        0x00000001, 0xffffffff, 0xc5005555, 0x50050093, 0xb00ddb9d, 0x40bbbbbb, 0xc0104477, 0x87639641, 0x84350611,
        0x82ff78f1, 0x81d00a2d, 0x87239795,
    ],
];

/// Further points ×2^32, SciPy 1.17.1: `s.fast_forward(i); s.random(1)` as above.
const SCIPY_FAR: [(u64, [u32; 12]); 4] = [
    (
        1000,
        [
            0x38400000, 0x18c00000, 0x84c00000, 0xad400000, 0x47c00000, 0xe8400000, 0x0bc00000, 0xe6400000, 0x80400000,
            0x11c00000, 0x15c00000, 0x41400000,
        ],
    ),
    (
        12345,
        [
            0xa4140000, 0xd03c0000, 0x290c0000, 0x86dc0000, 0xe3740000, 0x0f140000, 0x20940000, 0x1d040000, 0xcd440000,
            0x6dfc0000, 0x13040000, 0x994c0000,
        ],
    ),
    (
        1048575,
        [
            0x00001000, 0xf000f000, 0xc5909000, 0x75d93000, 0xddb2d000, 0xcb003000, 0x5467d000, 0xe3739000, 0xbd731000,
            0x69ff7000, 0xc1f8b000, 0xbe449000,
        ],
    ),
    (
        9999999,
        [
            0x02bb2b00, 0xda0d7d00, 0x7010c300, 0x59ec5b00, 0x9e64e500, 0xa6a50500, 0xc0f6d500, 0x5076a700, 0x03142700,
            0xc092ed00, 0x09783300, 0x57271900,
        ],
    ),
];

#[test]
fn unscrambled_sobol_points_are_scipys() {
    for (i, row) in SCIPY_FIRST.iter().enumerate() {
        for (d, &x) in row.iter().enumerate() {
            assert_eq!(unscrambled(i as u64, d), x, "point {i}, dimension {}", d + 1);
        }
    }
    for (k, row) in SCIPY_DIRECTIONS.iter().enumerate() {
        for (d, &v) in row.iter().enumerate() {
            assert_eq!(DIRECTIONS[d][k], v, "v_{{{},{}}}", d + 1, k + 1);
            assert_eq!(unscrambled((2u64 << k) - 1, d), v);
        }
    }
    for (i, row) in SCIPY_FAR {
        for (d, &x) in row.iter().enumerate() {
            assert_eq!(unscrambled(i, d), x, "point {i}, dimension {}", d + 1);
        }
    }
}

#[test]
fn scramble_flips_each_bit_only_by_the_bits_above_it() {
    // LK: bit k of the output depends only on bits 0 … k of the input, so in
    // the reversed domain bit k (from the top) depends on the bits above it.
    let mut streams = SampleStreams::new(11).stream(0);
    for _ in 0..2000 {
        let (x, seed) = (streams.next_u64() as u32, streams.next_u64() as u32);
        let y = laine_karras(x, seed);
        for j in 0..32 {
            let flipped = laine_karras(x ^ (1 << j), seed);
            // Bits below j unchanged, bit j flipped (a bijection at each level).
            assert_eq!((y ^ flipped) & ((1u32 << j) - 1), 0, "x {x:#x}, bit {j}");
            assert_eq!((y ^ flipped) >> j & 1, 1, "x {x:#x}, bit {j}");
        }
    }
}

/// Coordinate d of point i as the 32-bit integer y with u = (y + ½)/2^32.
fn integer(design: &Design, i: u64, d: usize) -> u32 {
    let u = design.coordinate(i, d);
    let y = (u * (1u64 << 32) as f64) as u32;
    assert_eq!((f64::from(y) + 0.5) / (1u64 << 32) as f64, u, "not a cell centre");
    y
}

#[test]
fn sobol_first_points_stratify_each_coordinate() {
    let designs: Vec<Design> = SEEDS.iter().map(|&s| Design::new(Scheme::Sobol, s, 1 << 14).unwrap()).collect();
    for k in 0..=14u32 {
        let n = 1u64 << k;
        for d in 0..DIM {
            let mut plain = vec![0u32; n as usize];
            let mut scrambled = vec![vec![0u32; n as usize]; designs.len()];
            for i in 0..n {
                plain[(u64::from(unscrambled(i, d)) >> (32 - k)) as usize] += 1;
                for (hits, design) in scrambled.iter_mut().zip(&designs) {
                    let u = design.coordinate(i, d);
                    hits[exact_stratum(u, n).unwrap() as usize] += 1;
                }
            }
            assert!(plain.iter().all(|&h| h == 1), "unscrambled, 2^{k}, dimension {}", d + 1);
            for (hits, seed) in scrambled.iter().zip(SEEDS) {
                assert!(hits.iter().all(|&h| h == 1), "seed {seed}, 2^{k}, dimension {}", d + 1);
            }
        }
    }
}

/// The smallest t for which the first 2^m points (x, y) form a (t, m, 2)-net:
/// every box [a/2^q1, (a+1)/2^q1) × [b/2^q2, (b+1)/2^q2), q1 + q2 = m − t, holds 2^t points.
fn counted_t(points: &[(u32, u32)], m: u32) -> u32 {
    (0..=m)
        .find(|&t| {
            (0..=m - t).all(|q1| {
                let q2 = m - t - q1;
                let mut boxes = vec![0u32; 1 << (m - t)];
                for &(x, y) in points {
                    let a = u64::from(x) >> (32 - q1);
                    let b = u64::from(y) >> (32 - q2);
                    boxes[((a << q2) | b) as usize] += 1;
                }
                boxes.iter().all(|&c| c == 1 << t)
            })
        })
        .unwrap()
}

/// Rank over GF(2) of rows given as bit masks.
fn rank(mut rows: Vec<u64>) -> u32 {
    let mut r = 0;
    for bit in (0..64).rev() {
        let Some(p) = (r..rows.len()).find(|&j| rows[j] >> bit & 1 == 1) else { continue };
        rows.swap(r, p);
        for j in 0..rows.len() {
            if j != r && rows[j] >> bit & 1 == 1 {
                rows[j] ^= rows[r];
            }
        }
        r += 1;
    }
    r as u32
}

/// The t-value of the digital net of dimensions a, b from their generator
/// matrices alone (Niederreiter 1992): the first 2^m points form a (t, m, 2)-net iff for
/// every q1 + q2 = m − t the first q1 rows of C_a (m columns) and the first q2 rows of C_b
/// are linearly independent. Row r of C_d holds bit 31 − r of v_{d,1} … v_{d,m}.
fn matrix_t(a: usize, b: usize, m: u32) -> u32 {
    let row = |d: usize, r: u32| -> u64 {
        (0..m as usize).fold(0, |acc, c| acc | (u64::from(DIRECTIONS[d][c] >> (31 - r) & 1) << c))
    };
    (0..=m)
        .find(|&t| {
            (0..=m - t).all(|q1| {
                let rows: Vec<u64> = (0..q1).map(|r| row(a, r)).chain((0..m - t - q1).map(|r| row(b, r))).collect();
                rank(rows) == m - t
            })
        })
        .unwrap()
}

/// Degree of dimension d's primitive polynomial (dimension 1: x, degree 1).
fn degree(d: usize) -> u32 {
    if d == 0 {
        1
    } else {
        DIMENSIONS_2_TO_12[d - 1].s
    }
}

#[test]
fn sobol_pairs_fill_the_elementary_intervals_of_their_t_value() {
    // For each pair and m = 1 … 12: t counted from the points (unscrambled,
    // and scrambled with two seeds) equals t from the generator matrices, and
    // is at most the sequence's bound (deg p_a − 1) + (deg p_b − 1) (Sobol' 1967).
    const M: u32 = 12;
    let n = 1u64 << M;
    let designs: Vec<Design> = [7u64, 8].iter().map(|&s| Design::new(Scheme::Sobol, s, n).unwrap()).collect();
    let plain: Vec<Vec<u32>> = (0..DIM).map(|d| (0..n).map(|i| unscrambled(i, d)).collect()).collect();
    let scrambled: Vec<Vec<Vec<u32>>> =
        designs.iter().map(|g| (0..DIM).map(|d| (0..n).map(|i| integer(g, i, d)).collect()).collect()).collect();
    let mut worst = 0;
    let mut t_sum = 0;
    for a in 0..DIM {
        for b in a + 1..DIM {
            for m in 1..=M {
                let count = 1usize << m;
                let t = matrix_t(a, b, m);
                let pairs =
                    |xs: &Vec<Vec<u32>>| -> Vec<(u32, u32)> { (0..count).map(|i| (xs[a][i], xs[b][i])).collect() };
                assert_eq!(counted_t(&pairs(&plain), m), t, "dimensions {}, {}, m {m}", a + 1, b + 1);
                for (s, xs) in scrambled.iter().enumerate() {
                    assert_eq!(counted_t(&pairs(xs), m), t, "scramble {s}, dimensions {}, {}, m {m}", a + 1, b + 1);
                }
                assert!(t <= (degree(a) - 1) + (degree(b) - 1), "dimensions {}, {}, m {m}: t = {t}", a + 1, b + 1);
                worst = worst.max(t);
                if m == M {
                    t_sum += t;
                }
            }
        }
    }
    println!("worst t over the 66 pairs, m ≤ {M}: {worst}; mean t at m = {M}: {:.2}", f64::from(t_sum) / 66.0);
}

#[test]
fn same_inputs_same_bits_other_seeds_other_points() {
    for scheme in [Scheme::Lhs, Scheme::Sobol] {
        for n in [1u64, 5, 1000, 1024] {
            let a = Design::new(scheme, 42, n).unwrap();
            let b = Design::new(scheme, 42, n).unwrap();
            let c = Design::new(scheme, 43, n).unwrap();
            assert_eq!(a, b);
            assert_eq!((a.n(), a.scheme()), (n, scheme));
            let mut same = 0;
            // Backwards: no state carried from one point to the next.
            for i in (0..n).rev() {
                let (p, q, r) = (a.point(i), b.point(i), c.point(i));
                for d in 0..DIM {
                    assert_eq!(p[d].to_bits(), q[d].to_bits());
                    assert_eq!(p[d].to_bits(), a.coordinate(i, d).to_bits(), "{scheme:?}: point vs coordinate");
                    same += usize::from(p[d] == r[d]);
                }
            }
            assert_eq!(same, 0, "{scheme:?}, n {n}: seeds 42 and 43 share coordinates");
        }
    }
    // The scrambles and permutations of the 12 coordinates differ from one another.
    let g = Design::new(Scheme::Sobol, 5, 64).unwrap();
    for d in 1..DIM {
        assert!((0..64).any(|i| g.coordinate(i, d) != g.coordinate(i, 0)));
    }
}

#[test]
fn every_coordinate_is_strictly_inside_the_unit_interval() {
    for scheme in [Scheme::Lhs, Scheme::Sobol] {
        for n in [1u64, 2, 3, 1000, 1 << 20, MAX_POINTS, u64::MAX] {
            let design = Design::new(scheme, 77, n).unwrap();
            let n = design.n();
            assert!(n <= MAX_POINTS);
            let last = n - 1;
            let indices: Vec<u64> = (0..n.min(2000)).chain([last / 3, last / 2, last - 1, last]).collect();
            for i in indices.into_iter().filter(|&i| i < n) {
                for u in design.point(i) {
                    assert!(u > 0.0 && u < 1.0, "{scheme:?}, n {n}, i {i}: {u}");
                }
            }
        }
    }
}

#[test]
fn sobol_coordinate_means_are_within_one_cell_of_one_half() {
    // 2^12 scrambled points stratify each coordinate (one point per 2^−12), so
    // each mean is within 2^−13 of ½; the bound tested is 2^−12.
    let n = 1u64 << 12;
    for seed in SEEDS {
        let design = Design::new(Scheme::Sobol, seed, n).unwrap();
        for d in 0..DIM {
            let mean = (0..n).map(|i| design.coordinate(i, d)).sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() <= 1.0 / n as f64, "seed {seed}, dimension {}: {mean}", d + 1);
        }
    }
}

/// Hickernell's centred L2 discrepancy, squared:
/// CD² = (13/12)^s − (2/N) Σ_i Π_k (1 + ½|z_ik| − ½z_ik²) + (1/N²) Σ_ij Π_k (1 + ½|z_ik| + ½|z_jk| − ½|x_ik − x_jk|),
/// z = x − ½.
fn centred_discrepancy_sq(points: &[[f64; DIM]]) -> f64 {
    let n = points.len() as f64;
    let mut single = 0.0;
    let mut double = 0.0;
    for x in points {
        single += x.iter().map(|&u| 1.0 + 0.5 * (u - 0.5).abs() - 0.5 * (u - 0.5) * (u - 0.5)).product::<f64>();
        for y in points {
            double += x
                .iter()
                .zip(y)
                .map(|(&u, &v)| 1.0 + 0.5 * (u - 0.5).abs() + 0.5 * (v - 0.5).abs() - 0.5 * (u - v).abs())
                .product::<f64>();
        }
    }
    (13.0f64 / 12.0).powi(DIM as i32) - 2.0 * single / n + double / (n * n)
}

#[test]
fn discrepancy_sobol_below_lhs_below_random() {
    let n = 1024u64;
    // The test's formula against SciPy's on the unscrambled points: SciPy 1.17.1,
    // `qmc.discrepancy(qmc.Sobol(d=12, scramble=False, bits=32).random_base2(10), method="CD")`
    // = 0.002266313161881417 (it returns CD squared: the formula above in NumPy gives the same).
    let plain: Vec<[f64; DIM]> =
        (0..n).map(|i| std::array::from_fn(|d| f64::from(unscrambled(i, d)) / (1u64 << 32) as f64)).collect();
    let cd = centred_discrepancy_sq(&plain);
    assert!((cd - 0.002266313161881417).abs() < 1e-10 * cd, "{cd}");
    // Independent uniform points: E[CD²] = ((5/4)^s − (13/12)^s)/N (the diagonal
    // terms average (5/4)^s, the others (13/12)^s) = 0.011659 at s = 12, N = 1024.
    let expected_random = (1.25f64.powi(12) - (13.0f64 / 12.0).powi(12)) / n as f64;
    let seeds = 1..=8u64;
    let (mut random, mut lhs, mut sobol) = (0.0, 0.0, 0.0);
    for seed in seeds.clone() {
        let streams = SampleStreams::new(seed);
        let r: Vec<[f64; DIM]> = (0..n)
            .map(|i| {
                let mut s = streams.stream(i);
                std::array::from_fn(|_| s.next_f64())
            })
            .collect();
        let l = Design::new(Scheme::Lhs, seed, n).unwrap();
        let g = Design::new(Scheme::Sobol, seed, n).unwrap();
        let (cr, cl, cs) = (
            centred_discrepancy_sq(&r),
            centred_discrepancy_sq(&(0..n).map(|i| l.point(i)).collect::<Vec<_>>()),
            centred_discrepancy_sq(&(0..n).map(|i| g.point(i)).collect::<Vec<_>>()),
        );
        assert!(cs < cl && cl < cr, "seed {seed}: Sobol' {cs}, LHS {cl}, random {cr}");
        (random, lhs, sobol) = (random + cr, lhs + cl, sobol + cs);
    }
    let k = seeds.count() as f64;
    let (random, lhs, sobol) = (random / k, lhs / k, sobol / k);
    println!("CD² at N = {n}, mean of {k} seeds: random {random:.6} (expected {expected_random:.6}), LHS {lhs:.6}, Sobol' {sobol:.6}");
    assert!((random / expected_random - 1.0).abs() < 0.1, "random {random} against {expected_random}");
}

#[test]
fn warning_only_for_sobol_off_a_power_of_two() {
    let w = warning(Scheme::Sobol, 1000).unwrap();
    assert!(w.contains("1000") && w.contains("512") && w.contains("1024") && w.contains("power of two"), "{w}");
    assert!(warning(Scheme::Sobol, 3).unwrap().contains("2 or 4"));
    for n in [1, 2, 1024, 1 << 20] {
        assert_eq!(warning(Scheme::Sobol, n), None);
    }
    for scheme in [Scheme::Random, Scheme::Lhs] {
        for n in [1, 3, 1000, 1024] {
            assert_eq!(warning(scheme, n), None);
        }
    }
}

#[test]
fn joe_kuo_rows_are_well_formed() {
    // The Joe–Kuo table's m_k: odd and below 2^k (else the matrices are not invertible).
    for p in DIMENSIONS_2_TO_12 {
        for k in 0..p.s as usize {
            assert!(p.m[k] % 2 == 1 && p.m[k] < 1 << (k + 1), "{p:?}");
        }
        assert!(p.a < 1 << (p.s - 1), "{p:?}");
    }
    assert_eq!(BITS, 32);
}
