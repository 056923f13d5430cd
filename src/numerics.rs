//! Small numerical building blocks shared by the physics modules.
//!
//! Transcendental functions go through the pure-Rust `libm` crate, never the
//! platform's maths library, so native and wasm builds round identically.

use nalgebra::Matrix4;

/// Complex number type used throughout (nalgebra's re-export of num-complex).
pub type Complex = nalgebra::Complex<f64>;

/// Modulus |z| as `m·√((re/m)² + (im/m)²)`, `m = max(|re|, |im|)`: IEEE
/// operations only (so native and wasm agree bit for bit) and no overflow or
/// underflow; within 2 ulp of the exact modulus. Not libm's `hypot`, whose
/// internal software square root costs wasm ~8 % of the exact method's time.
#[inline]
pub fn cabs(z: Complex) -> f64 {
    let (a, b) = (z.re.abs(), z.im.abs());
    let m = max_num(a, b);
    if m == 0.0 || !m.is_finite() {
        return m + min_num(a, b); // 0, ∞ or NaN as appropriate
    }
    let (x, y) = (a / m, b / m);
    m * (x * x + y * y).sqrt()
}

/// `max(a, b)` as one comparison, ignoring a NaN `b` (as `f64::max` does)
/// when `a` is not NaN. `f64::max` itself compiles to a call of libm's
/// `fmax` in wasm (whose `f64.max` propagates NaN), which per-value loops
/// cannot afford; every use here folds from a non-NaN start.
#[inline]
pub fn max_num(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// `min(a, b)` as one comparison; see [`max_num`].
#[inline]
pub fn min_num(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// Principal square root (branch cut on the negative real axis) from
/// [`cabs`], not num-complex's `sqrt` (platform maths, polar form).
#[inline]
pub fn csqrt(z: Complex) -> Complex {
    if z.re == 0.0 && z.im == 0.0 {
        return Complex::new(0.0, z.im);
    }
    let t = ((z.re.abs() + cabs(z)) * 0.5).sqrt();
    if z.re >= 0.0 {
        Complex::new(t, z.im / (2.0 * t))
    } else {
        Complex::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

/// Solve `A x = b` for a complex 4 × 4 matrix by Gaussian elimination with
/// partial pivoting (what nalgebra's `lu().solve()` does, unrolled for 4 × 4
/// in the per-sample hot loop). `None` when a pivot is exactly zero.
pub fn solve4(a: &Matrix4<Complex>, b: &nalgebra::Vector4<Complex>) -> Option<nalgebra::Vector4<Complex>> {
    solve4_many(a, [*b]).map(|[x]| x)
}

/// [`solve4`] for `N` right-hand sides with one elimination.
pub fn solve4_many<const N: usize>(
    a: &Matrix4<Complex>,
    b: [nalgebra::Vector4<Complex>; N],
) -> Option<[nalgebra::Vector4<Complex>; N]> {
    let zero = Complex::new(0.0, 0.0);
    let mut m = [[zero; 4]; 4];
    let mut rhs = [[zero; N]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = a[(i, j)];
        }
        for (k, bk) in b.iter().enumerate() {
            rhs[i][k] = bk[i];
        }
    }
    for col in 0..4 {
        let piv = (col..4).max_by(|&x, &y| m[x][col].norm_sqr().total_cmp(&m[y][col].norm_sqr()))?;
        if m[piv][col].norm_sqr() == 0.0 {
            return None;
        }
        m.swap(col, piv);
        rhs.swap(col, piv);
        let inv = Complex::new(1.0, 0.0) / m[col][col];
        let (top, below) = m.split_at_mut(col + 1);
        let (rhs_top, rhs_below) = rhs.split_at_mut(col + 1);
        let (pivot_row, pivot_rhs) = (&top[col], &rhs_top[col]);
        for (row, row_rhs) in below.iter_mut().zip(rhs_below.iter_mut()) {
            let f = row[col] * inv;
            for (x, &t) in row[col + 1..].iter_mut().zip(&pivot_row[col + 1..]) {
                *x -= f * t;
            }
            for (x, &t) in row_rhs.iter_mut().zip(pivot_rhs) {
                *x -= f * t;
            }
        }
    }
    Some(std::array::from_fn(|k| {
        let mut x = nalgebra::Vector4::<Complex>::zeros();
        for r in (0..4).rev() {
            let mut acc = rhs[r][k];
            for c in r + 1..4 {
                acc -= m[r][c] * x[c];
            }
            x[r] = acc / m[r][r];
        }
        x
    }))
}

mod laguerre; // Gauss–Laguerre rules for exp_e1

/// The scaled exponential integral `e^z·E₁(z)` with `E₁(z) = ∫_z^∞ e^{−t}/t dt`
/// on the principal branch (cut along the negative real axis; a point on the
/// cut, with either sign of zero, is taken from above: `E₁(−x) = −Ei(x) − iπ`
/// for x > 0). Scaling by `e^z` keeps it of order `1/z` (or `−ln z` near 0)
/// everywhere, so no exponential over- or underflows.
///
/// By region, with `n = |z|` and `r = |z| + Re z = 2 (Re √z)²` (small near the cut):
/// - `n ≤ 2`, or `r < 4` and `n < 50`: the power series
///   `E₁(z) = −γ − Log z − Σ_{k≥1} (−z)^k/(k·k!)`, times `e^z`
///   ([`e1_series_pair`]). Its terms reach `e^n/n` against a result of
///   `e^{−Re z}/n`, so rounding is amplified by about `e^r` (≤ e⁴ here);
/// - otherwise `e^z E₁(z) = ∫_0^∞ e^{−t}/(z + t) dt` by an M-point
///   Gauss–Laguerre rule, `Σ_i w_i/(z + t_i)` ([`exp_e1_laguerre`]): the M-th
///   convergent of the continued fraction `1/(z + 1 − 1²/(z + 3 − 2²/(z + 5 −
///   …)))` (Padé approximants of a Stieltjes function are its Gauss rules),
///   but with M independent divisions instead of a chain of them. M comes
///   from a table by (n, r) measured against mpmath: 3–8 nodes for n ≥ 28,
///   up to 56 just outside the series' region. Far out near the cut (n ≥ 50,
///   Re z < −46) the rule gives the asymptotic value, which differs from the
///   principal one by `∓iπe^z` (< 1e-20 relative there).
///
/// Accuracy against mpmath: ≤ 1e-14 relative over the plane (the tests).
pub fn exp_e1(z: Complex) -> Complex {
    // −0 imaginary part: on the cut, taken from above (principal branch).
    let z = if z.im == 0.0 { Complex::new(z.re, 0.0) } else { z };
    let n = cabs(z);
    let r = n + z.re;
    if n <= 2.0 || (r < 4.0 && n < 50.0) {
        cexp(z) * e1_series_pair(z, n).0
    } else {
        exp_e1_laguerre(z, n, r)
    }
}

/// True where [`exp_e1`] uses the power series (`n = |z|`, `r = |z| + Re z`).
#[inline]
pub fn e1_uses_series(n: f64, r: f64) -> bool {
    n <= 2.0 || (r < 4.0 && n < 50.0)
}

/// Euler's constant γ.
#[allow(clippy::excessive_precision)]
const EULER_GAMMA: f64 = 0.577_215_664_901_532_860_606_512_090_082;

/// `e^z` from libm's `exp`, `cos` and `sin` (num-complex's `exp` uses the platform's).
#[inline]
pub fn cexp(z: Complex) -> Complex {
    let m = libm::exp(z.re);
    Complex::new(m * libm::cos(z.im), m * libm::sin(z.im))
}

/// `e^{iφ}` = (cos φ, sin φ) from libm.
#[inline]
pub fn cis(phi: f64) -> Complex {
    Complex::new(libm::cos(phi), libm::sin(phi))
}

/// Terms of the power series kept in [`EIN_COEFFICIENTS`]: enough for
/// |z| < 50 near the cut (about 130 are used there).
const SERIES_TERMS: usize = 160;

/// `1/(k·k!)` for k = 1 … [`SERIES_TERMS`] (index k − 1), the coefficients of
/// `Ein(z) = −Σ_k (−z)^k/(k·k!)`, so the series needs no division.
static EIN_COEFFICIENTS: [f64; SERIES_TERMS] = {
    let mut c = [0.0; SERIES_TERMS];
    let mut inv_factorial = 1.0;
    let mut k = 1;
    while k <= SERIES_TERMS {
        inv_factorial /= k as f64;
        c[k - 1] = inv_factorial / k as f64;
        k += 1;
    }
    c
};

/// `(E₁(s), E₁(−s̄))` (unscaled) from one power series, `n = |s|`: with
/// `P_e`, `P_o` the even and odd parts of `Σ_k s^k/(k·k!)`,
/// `Ein(s) = P_o − P_e` and `Ein(−s̄) = −conj(P_e + P_o)`, and
/// `Log(−s̄) = ln n + i(±π − arg s)` (+π for Im s ≥ 0). The mirror point
/// `−s̄` is what a pole's conjugate gives in the delay kernel
/// (`s = i(ω − q)τ`, `−s̄ = i(ω − q̄)τ`). Stops once the terms have passed their
/// peak (k > n) and fall below 1e-17 of the sums.
pub fn e1_series_pair(s: Complex, n: f64) -> (Complex, Complex) {
    let s2 = s * s;
    let zero = Complex::new(0.0, 0.0);
    let (mut even, mut odd) = (zero, zero);
    let mut power = s; // s^(2j+1)
    for (j, c) in EIN_COEFFICIENTS.chunks_exact(2).enumerate() {
        odd += power * c[0];
        let term = power * s * c[1];
        even += term;
        power *= s2;
        if (2 * j + 2) as f64 > n && term.norm_sqr() <= 1e-34 * (even.norm_sqr() + odd.norm_sqr()) {
            break;
        }
    }
    let ln_n = libm::log(n);
    let theta = libm::atan2(s.im, s.re);
    let mirror = if s.im >= 0.0 { std::f64::consts::PI } else { -std::f64::consts::PI } - theta;
    let e1 = odd - even - Complex::new(ln_n + EULER_GAMMA, theta);
    let e1_mirror = -(even + odd).conj() - Complex::new(ln_n + EULER_GAMMA, mirror);
    (e1, e1_mirror)
}

/// Offsets of each rule in [`laguerre::NODES`].
const LAGUERRE_OFFSETS: [usize; laguerre::SIZES.len()] = {
    let mut o = [0; laguerre::SIZES.len()];
    let mut i = 1;
    while i < o.len() {
        o[i] = o[i - 1] + laguerre::SIZES[i - 1];
        i += 1;
    }
    o
};

/// The Gauss–Laguerre rule for [`exp_e1`] at `n = |z|`, `r = |z| + Re z`
/// outside the series' region: [`LAGUERRE_RULE`] below n = 64, beyond it by
/// n alone (the need there is independent of the argument; measured need
/// plus one node: 6 + 1 below 100, 5 + 1 below 181, 4 + 1 below 600, 3 + 1
/// below 9000, 2 + 1 beyond).
#[inline]
fn laguerre_rule(n: f64, r: f64) -> usize {
    // The quarter-octave bin of x ≥ 1: its exponent and top two mantissa bits.
    let bin = |x: f64| (x.to_bits() >> 50) as usize;
    let m = if n < 64.0 {
        let row = bin(n) - bin(2.0);
        let col = (bin(max_num(r, 4.0)) - bin(4.0)).min(19);
        return usize::from(LAGUERRE_RULE[row][col]);
    } else if n < 100.0 {
        7
    } else if n < 181.0 {
        6
    } else if n < 600.0 {
        5
    } else if n < 9000.0 {
        4
    } else {
        3
    };
    laguerre::SIZES.iter().position(|&s| s == m).unwrap_or(0)
}

/// `e^z E₁(z) = Σ_i w_i/(z + t_i)` by the Gauss–Laguerre rule of [`laguerre_rule`].
fn exp_e1_laguerre(z: Complex, n: f64, r: f64) -> Complex {
    let rule = laguerre_rule(n, r);
    let start = LAGUERRE_OFFSETS[rule];
    let mut sum = Complex::new(0.0, 0.0);
    for &(t, w) in &laguerre::NODES[start..start + laguerre::SIZES[rule]] {
        let d = Complex::new(z.re + t, z.im);
        let f = w / d.norm_sqr();
        sum += Complex::new(d.re * f, -d.im * f);
    }
    sum
}

/// Index into [`laguerre::SIZES`] of the Gauss–Laguerre rule for `e^z E₁(z)`
/// with 2 < |z| < 64, by quarter-octave bins of `n = |z|` (rows, from 2) and of
/// `r = |z| + Re z` (columns, from 4; smaller r is taken as 4): at each bin's
/// lower corner (n, r), where the rules converge slowest, the smallest rule
/// within 1e-15 of mpmath's value, plus one node (measured with mpmath 1.3.0).
#[rustfmt::skip]
static LAGUERRE_RULE: [[u8; 20]; 20] = [
    [14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14], // n ≥ 2
    [14, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13], // n ≥ 2.5
    [14, 13, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12], // n ≥ 3
    [14, 12, 12, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11], // n ≥ 3.5
    [14, 12, 12, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11], // n ≥ 4
    [13, 12, 12, 11, 11, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10], // n ≥ 5
    [13, 12, 11, 11, 11, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10], // n ≥ 6
    [13, 12, 11, 11, 11, 10, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9], // n ≥ 7
    [12, 12, 11, 11, 11, 10, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9], // n ≥ 8
    [12, 11, 11, 11, 10, 10, 9, 9, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8], // n ≥ 10
    [12, 11, 11, 10, 10, 9, 9, 9, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8], // n ≥ 12
    [11, 11, 10, 10, 9, 9, 9, 8, 8, 8, 8, 7, 7, 7, 7, 7, 7, 7, 7, 7], // n ≥ 14
    [11, 10, 10, 9, 9, 9, 8, 8, 8, 8, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7], // n ≥ 16
    [10, 9, 9, 9, 8, 8, 8, 8, 8, 7, 7, 7, 7, 6, 6, 6, 6, 6, 6, 6], // n ≥ 20
    [9, 8, 8, 8, 8, 8, 8, 7, 7, 7, 7, 7, 6, 6, 6, 6, 6, 6, 6, 6], // n ≥ 24
    [8, 8, 8, 8, 7, 7, 7, 7, 7, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6], // n ≥ 28
    [7, 7, 7, 7, 7, 7, 7, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6], // n ≥ 32
    [6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 5, 5, 5, 5, 5, 5, 5, 5], // n ≥ 40
    [5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 4, 4], // n ≥ 48
    [5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 4, 4, 4, 4, 4, 4, 4, 4], // n ≥ 56
];

/// Gauss–Kronrod 7–15 nodes on [−1, 1] (QUADPACK `qk15`): abscissae of the
/// 15-point Kronrod rule, its weights, and the 7-point Gauss weights at the
/// odd-indexed abscissae.
#[allow(clippy::excessive_precision)] // QUADPACK's digits, as published
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
#[allow(clippy::excessive_precision)] // QUADPACK's digits, as published
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
#[allow(clippy::excessive_precision)] // QUADPACK's digits, as published
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Adaptive Gauss–Kronrod (7–15) integration of a vector-valued, non-negative
/// integrand over `[a, b]`, starting from the given break points (which
/// should bracket every sharp peak). A panel is accepted when every
/// component's Kronrod–Gauss difference is below `rel_tol` times that
/// component's running total; panels narrower than 1e-13 of the interval are
/// accepted as they are. Returns the integrals.
pub fn adaptive_gk15<const N: usize>(f: &mut impl FnMut(f64) -> [f64; N], breaks: &[f64], rel_tol: f64) -> [f64; N] {
    let mut panels: Vec<(f64, f64)> = breaks.windows(2).filter(|w| w[1] > w[0]).map(|w| (w[0], w[1])).collect();
    let width = breaks.last().copied().unwrap_or(0.0) - breaks.first().copied().unwrap_or(0.0);
    // First pass: integrate every panel to know the scale of each component.
    let mut results: Vec<([f64; N], [f64; N])> = panels.iter().map(|&(a, b)| gk15(f, a, b)).collect();
    let mut total = [0.0; N];
    for (k, _) in &results {
        for c in 0..N {
            total[c] += k[c];
        }
    }
    let mut accepted = [0.0; N];
    let mut guard = 0usize;
    while let Some((a, b)) = panels.pop() {
        let (k, e) = results.pop().expect("one result per panel");
        guard += 1;
        let ok = (0..N).all(|c| e[c] <= rel_tol * total[c].abs().max(f64::MIN_POSITIVE))
            || (b - a) <= 1e-13 * width
            || guard > 200_000;
        if ok {
            for c in 0..N {
                accepted[c] += k[c];
            }
        } else {
            let m = 0.5 * (a + b);
            let left = gk15(f, a, m);
            let right = gk15(f, m, b);
            for c in 0..N {
                total[c] += left.0[c] + right.0[c] - k[c];
            }
            panels.push((a, m));
            results.push(left);
            panels.push((m, b));
            results.push(right);
        }
    }
    accepted
}

/// One Gauss–Kronrod 7–15 panel: (Kronrod estimate, |Kronrod − Gauss|).
fn gk15<const N: usize>(f: &mut impl FnMut(f64) -> [f64; N], a: f64, b: f64) -> ([f64; N], [f64; N]) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut k = [0.0; N];
    let mut g = [0.0; N];
    let fc = f(c);
    for i in 0..N {
        k[i] = WGK[7] * fc[i];
        g[i] = WG[3] * fc[i];
    }
    for (j, &x) in XGK.iter().enumerate().take(7) {
        let f1 = f(c - h * x);
        let f2 = f(c + h * x);
        for i in 0..N {
            let s = f1[i] + f2[i];
            k[i] += WGK[j] * s;
            if j % 2 == 1 {
                g[i] += WG[j / 2] * s;
            }
        }
    }
    let mut err = [0.0; N];
    for i in 0..N {
        k[i] *= h;
        err[i] = (k[i] - g[i] * h).abs();
    }
    (k, err)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
pub(crate) mod tests {
    use super::*;
    use rand::RngExt;
    use rand_chacha::rand_core::SeedableRng;

    /// Uniform deviates on [−½, ½) from the project's ChaCha8 generator, for test data.
    pub(crate) fn centred_uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        move || rng.random::<f64>() - 0.5
    }

    /// `e^z E₁(z)` by the continued fraction run to convergence (modified
    /// Lentz, Numerical Recipes §6.3), an independent reference for the
    /// Gauss–Laguerre rules, and the number of terms it took.
    fn exp_e1_continued_fraction(z: Complex) -> (Complex, u32) {
        let tiny = 1e-300;
        let one = Complex::new(1.0, 0.0);
        let nonzero = |x: Complex| if x.norm_sqr() == 0.0 { Complex::new(tiny, 0.0) } else { x };
        let mut b = z + 1.0;
        let mut c = Complex::new(1.0 / tiny, 0.0);
        let mut d = one / b;
        let mut h = d;
        let mut i = 0;
        while i < 100_000 {
            i += 1;
            let an = -f64::from(i * i);
            b += 2.0;
            d = one / nonzero(d * an + b);
            c = nonzero(b + one / c * an);
            let delta = c * d;
            h *= delta;
            if (delta - one).norm() < 1e-16 {
                break;
            }
        }
        (h, i)
    }

    /// `e^z E₁(z)` from mpmath 1.3.0 at 40 digits (`mp.exp(z)*mp.e1(z)`, the
    /// principal branch, the cut taken from above): radii 1e-8 … 3e7 at angles
    /// 0 … ±0.999π, the negative real and the imaginary axis, both sides of the
    /// regions' boundaries (|z| = 2, 50; |z| + Re z = 4), and random points.
    #[rustfmt::skip]
    const EXP_E1_REFERENCE: [(f64, f64, f64, f64); 142] = [
        (1e-08, 0.0, 17.843465267485485, 0.0),
        (6.123233995736766e-25, 1e-08, 17.843465094758795, -1.5707961383602458),
        (-7.071067811865475e-09, 7.071067811865476e-09, 17.843464962468225, -2.3561943402881154),
        (-9.510565162951535e-09, 3.0901699437494753e-09, 17.84346490857608, -2.8274333031108156),
        (-9.995065603657317e-09, 3.1410759078128236e-10, 17.843464891686093, -3.1101766900485996),
        (6.123233995736766e-25, -1e-08, 17.843465094758795, 1.5707961383602458),
        (-9.510565162951535e-09, -3.0901699437494753e-09, 17.84346490857608, 2.8274333031108156),
        (-9.999950652018582e-09, -3.14158748587949e-11, 17.84346489071571, 3.138451028959864),
        (0.1, 0.0, 2.0146425447084515, 0.0),
        (6.123233995736766e-18, 0.1, 1.8660764089090893, -1.291004728309101),
        (-0.07071067811865475, 0.07071067811865477, 1.6881651537244178, -2.0128493416158584),
        (-0.09510565162951536, 0.030901699437494753, 1.5583077091781916, -2.494487852203224),
        (-0.09995065603657316, 0.0031410759078128237, 1.4773269764965236, -2.80672740452025),
        (6.123233995736766e-18, -0.1, 1.8660764089090893, 1.291004728309101),
        (-0.09510565162951536, -0.030901699437494753, 1.5583077091781916, 2.494487852203224),
        (-0.09999950652018583, -0.00031415874858794904, 1.469274952917181, 2.8390289488676856),
        (1.999, 0.0, 0.36146734395876456, 0.0),
        (1.2240344757477797e-16, 1.999, 0.14464633480093478, -0.3991655844043088),
        (-1.4135064555919084, 1.4135064555919086, -0.15842546093945892, -0.5091802753948697),
        (-1.901161976074012, 0.6177249717555201, -0.4322078256637989, -0.4966799308221457),
        (-1.9980136141710976, 0.06279010739717834, -0.6442469108276999, -0.4358825054482866),
        (1.2240344757477797e-16, -1.999, 0.14464633480093478, 0.3991655844043088),
        (-1.901161976074012, -0.6177249717555201, -0.4322078256637989, 0.4966799308221457),
        (-1.9989901353385147, -0.006280033384273101, -0.6679836566874149, 0.42665966380809967),
        (2.001, 0.0, 0.3611900011463172, 0.0),
        (1.2252591225469267e-16, 2.001, 0.1444443767284495, -0.39887649376308265),
        (-1.4149206691542815, 1.4149206691542817, -0.15848163474144505, -0.5086846235154562),
        (-1.9030640891066022, 0.6183430057442699, -0.43207908418969254, -0.4960029128870339),
        (-2.0000126272918286, 0.0628529289153346, -0.6439320108549622, -0.43505246318602236),
        (1.2252591225469267e-16, -2.001, 0.1444443767284495, 0.39887649376308265),
        (-1.9030640891066022, -0.6183430057442699, -0.43207908418969254, 0.4960029128870339),
        (-2.000990125468918, -0.00628631655924486, -0.6676453561844065, 0.42581139323578737),
        (7.0, 0.0, 0.12664109607663276, 0.0),
        (4.286263797015736e-16, 7.0, 0.01852091057301868, -0.13799099539087953),
        (-4.949747468305832, 4.949747468305833, -0.09435677563409743, -0.12379108902496316),
        (-6.657395614066075, 2.1631189606246326, -0.15462742704328036, -0.0651223703957791),
        (-6.996545922560121, 0.21987531354689765, -0.1738376716492596, -0.009790293882688103),
        (4.286263797015736e-16, -7.0, 0.01852091057301868, 0.13799099539087953),
        (-6.657395614066075, -2.1631189606246326, -0.15462742704328036, 0.0651223703957791),
        (-6.999965456413007, -0.02199111240115643, -0.17456507493322038, 0.003562881115234963),
        (30.0, 0.0, 0.03228973875898013, 0.0),
        (1.83697019872103e-15, 30.0, 0.0011038611810884184, -0.03326021586058568),
        (-21.213203435596423, 21.213203435596427, -0.02350977415099934, -0.02473283133684662),
        (-28.531695488854606, 9.270509831248425, -0.032646541042287, -0.011021809086493358),
        (-29.98519681097195, 0.9423227723438471, -0.03450807788352655, -0.0011248872496475533),
        (1.83697019872103e-15, -30.0, 0.0011038611810884184, 0.03326021586058568),
        (-28.531695488854606, -9.270509831248425, -0.032646541042287, 0.011021809086493358),
        (-29.999851956055746, -0.0942476245763847, -0.03452693132915244, 0.00011251167998584558),
        (49.9, 0.0, 0.01965367463539089, 0.0),
        (3.055493763872646e-15, 49.9, 0.0004006447396126782, -0.02002406043335717),
        (-35.28462838120872, 35.28462838120872, -0.014158072949117625, -0.014583399986246498),
        (-47.45772016312816, 15.41994801930988, -0.01939391111950676, -0.006442811132987588),
        (-49.875377362250006, 1.567396877998599, -0.020448074281237356, -0.0006563410310026192),
        (3.055493763872646e-15, -49.9, 0.0004006447396126782, 0.02002406043335717),
        (-47.45772016312816, -15.41994801930988, -0.01939391111950676, 0.006442811132987588),
        (-49.899753753572725, -0.15676521554538655, -0.02045872789032609, 6.564625846283912e-05),
        (50.1, 0.0, 0.019576696324722753, 0.0),
        (3.0677402318641197e-15, 50.1, 0.0003974598939805401, -0.019944250604966525),
        (-35.42604973744603, 35.426049737446036, -0.014101656370243496, -0.014523496713589878),
        (-47.64793146638719, 15.48175141818487, -0.019315119892265024, -0.006416037069977447),
        (-50.07527867432315, 1.5736790298142247, -0.02036471160757832, -0.0006536069530067301),
        (3.0677402318641197e-15, -50.1, 0.0003974598939805401, 0.019944250604966525),
        (-47.64793146638719, -15.48175141818487, -0.019315119892265024, 0.006416037069977447),
        (-50.0997527666131, -0.15739353304256246, -0.020375318898538736, 6.537279336434035e-05),
        (400.0, 0.0, 0.002493781017939885, 0.0),
        (2.4492935982947064e-14, 400.0, 6.249765654289341e-06, -0.002499968752343311),
        (-282.84271247461896, 282.842712474619, -0.0017677446198474938, -0.001774039048366392),
        (-380.4226065180614, 123.60679774997901, -0.002382716087658402, -0.0007762416508211151),
        (-399.80262414629266, 12.564303631251295, -0.0025050354141493915, -7.89223090743774e-05),
        (2.4492935982947064e-14, -400.0, 6.249765654289341e-06, 0.002499968752343311),
        (-380.4226065180614, -123.60679774997901, -0.002382716087658402, 0.0007762416508211151),
        (-399.9980260807433, -1.256634994351796, -0.0025062690249767878, 7.893535866976188e-06),
        (30000000.0, 0.0, 3.3333332222222295e-08, 0.0),
        (1.8369701987210299e-09, 30000000.0, 1.1111111131521817e-15, -3.333333333333326e-08),
        (-21213203.435596425, 21213203.43559643, -2.357022603955153e-08, -2.3570227150662748e-08),
        (-28531695.488854606, 9270509.831248425, -3.1701884775412934e-08, -1.0300567132259701e-08),
        (-29985196.81097195, 942322.7723438471, -3.3316886454443046e-08, -1.0470253723715253e-09),
        (1.8369701987210299e-09, -30000000.0, 1.1111111131521817e-15, 3.333333333333326e-08),
        (-28531695.488854606, -9270509.831248425, -3.1701884775412934e-08, 1.0300567132259701e-08),
        (-29999851.956055745, -94247.62457638471, -3.333316995115119e-08, 1.0471958984392145e-10),
        (-0.5, 0.0, -0.2754982985512703, -1.9054722647301798),
        (0.0, 0.5, 0.6726917928685491, -0.8605267657261586),
        (0.0, -0.5, 0.6726917928685491, 0.8605267657261586),
        (-3.0, 0.0, -0.4945764013486412, -0.15641068822825413),
        (0.0, 3.0, 0.07922152116436404, -0.29195771069207876),
        (0.0, -3.0, 0.07922152116436404, 0.29195771069207876),
        (-20.0, 0.0, -0.05279779527964813, -6.475305078172964e-09),
        (0.0, 20.0, 0.0024642063857782466, -0.04975700265902129),
        (0.0, -20.0, 0.0024642063857782466, 0.04975700265902129),
        (-45.0, 0.0, -0.02273960725452828, -8.992867343418258e-20),
        (0.0, 45.0, 0.0004923781305706371, -0.022200402534119264),
        (0.0, -45.0, 0.0004923781305706371, 0.022200402534119264),
        (-60.0, 0.0, -0.016954200394813285, -2.7509389883167347e-26),
        (0.0, 60.0, 0.00027731735740696813, -0.01665743801830768),
        (0.0, -60.0, 0.00027731735740696813, 0.01665743801830768),
        (-300.0, 0.0, -0.0033445192693037826, -1.6173547997938923e-130),
        (0.0, 300.0, 1.1110370534902667e-05, -0.003333259269132512),
        (0.0, -300.0, 1.1110370534902667e-05, 0.003333259269132512),
        (1.499999999, 2.0, 0.23574261165128008, -0.21572882860604364),
        (1.499999999, -2.0, 0.23574261165128008, 0.21572882860604364),
        (1.500000001, 2.0, 0.23574261164276528, -0.2157288283975013),
        (1.500000001, -2.0, 0.23574261164276528, 0.2157288283975013),
        (-1.000000001, 4.898979485566356, -0.002056552421176855, -0.19733860834568764),
        (-1.000000001, -4.898979485566356, -0.002056552421176855, 0.19733860834568764),
        (-0.999999999, 4.898979485566356, -0.0020565523452899578, -0.1973386083484465),
        (-0.999999999, -4.898979485566356, -0.0020565523452899578, 0.1973386083484465),
        (-6.000000001, 8.0, -0.05494240781590336, -0.08972985436131983),
        (-6.000000001, -8.0, -0.05494240781590336, 0.08972985436131983),
        (-5.999999999, 8.0, -0.05494240780578817, -0.08972985438077954),
        (-5.999999999, -8.0, -0.05494240780578817, 0.08972985438077954),
        (-21.000000001, 13.564659966250536, -0.034225753176629854, -0.02330039676743756),
        (-21.000000001, -13.564659966250536, -0.034225753176629854, 0.02330039676743756),
        (-20.999999999, 13.564659966250536, -0.03422575317788136, -0.02330039677063144),
        (-20.999999999, -13.564659966250536, -0.03422575317788136, 0.02330039677063144),
        (-44.000000001, 19.183326093250876, -0.019398452296157078, -0.008662388925518561),
        (-44.000000001, -19.183326093250876, -0.019398452296157078, 0.008662388925518561),
        (-43.999999999, 19.183326093250876, -0.019398452296759537, -0.008662388926191143),
        (-43.999999999, -19.183326093250876, -0.019398452296759537, 0.008662388926191143),
        (0.6714257067554065, 12.999599227045762, 0.009521428972321104, -0.07530759885400891),
        (-88.49818192201492, 33.47227199966027, -0.009970355940644488, -0.003815036984907822),
        (-44.21573006974881, 23.473308751082094, -0.017868597458682915, -0.009714060133359643),
        (0.01364002663003505, -0.0029929263701864183, 3.759163305327938, 0.20470225806919076),
        (308.9069724150376, 419.46372454774354, 0.0011393901337608853, -0.0015421929202999237),
        (-242.04452463038936, -208.5894352097992, -0.0023721881105088073, 0.0020528289142076384),
        (-0.047689949120651866, -2.21434120465908, 0.1190465617991939, 0.373985404957856),
        (4.678915921833582, 2.3449499410074273, 0.15195400460670336, -0.06528601471842269),
        (-0.0024134514649032227, -0.011376585229024561, 3.8850693247148493, 1.7200994368706137),
        (-0.2159907229765515, 0.1252843577535994, 0.7182556440460945, -1.9205304641856595),
        (-36.25340800013354, -56.81344610747462, -0.007882274158713586, 0.012708553808134286),
        (-62.258287420698174, -74.081638220599, -0.00662819738157386, 0.00801744664804768),
        (-8.551867389944954, -8.73645478306047, -0.055974852821039395, 0.0657764793559536),
        (-0.007052185359170531, 0.00737821866880132, 3.989291217397488, -2.2804819492423576),
        (-0.023994273125375443, -0.10888952297498165, 1.7263062341645998, 1.4588131574986558),
        (-568.0682240016368, 586.8811135312652, -0.0008514577731275082, -0.000881209646311477),
        (-0.27144280785762376, 0.06701405675082765, 0.4540259428475711, -2.1259624469620344),
        (2.176027303808302, 4.46526912901253, 0.10131086730451136, -0.15074339105302742),
        (-0.09847390533504165, 0.038291715772710705, 1.5162514623236047, -2.418155894420083),
        (-27.768641819321363, 5.921074754847186, -0.03565574685502119, -0.007910598347292349),
        (88.794457344742, -280.52697503082595, 0.0010349626166909424, 0.003233403035867895),
        (-0.32230053929130487, -0.5525288971584775, 0.31600918616101464, 1.0467322961043002),
        (-0.049098808427379216, -0.02129814353770014, 2.2451263002539297, 2.533372784609057),
        (0.25612944269644683, 0.1938469388780466, 1.1417713805126697, -0.4041027192224845),
    ];

    #[test]
    fn exp_e1_matches_mpmath() {
        let mut worst = 0.0f64;
        for &(re, im, want_re, want_im) in &EXP_E1_REFERENCE {
            let got = exp_e1(Complex::new(re, im));
            let want = Complex::new(want_re, want_im);
            let err = (got - want).norm() / want.norm();
            assert!(err < 1e-14, "e^z E1(z) at {re} + {im}i: {got} vs {want} ({err:e})");
            worst = worst.max(err);
        }
        println!("exp_e1: worst relative error against mpmath {worst:.1e}");
    }

    /// A zero imaginary part of either sign is the upper side of the cut;
    /// just below the cut the value differs by the jump 2πi·e^z.
    #[test]
    fn exp_e1_branch_cut() {
        for x in [0.5, 3.0, 30.0] {
            let above = exp_e1(Complex::new(-x, 0.0));
            assert_eq!(above, exp_e1(Complex::new(-x, -0.0)));
            let below = exp_e1(Complex::new(-x, -1e-300));
            let jump = above - below;
            let want = Complex::new(0.0, -2.0 * std::f64::consts::PI * libm::exp(-x));
            assert!((jump - want).norm() <= 1e-13 * above.norm(), "x = {x}: jump {jump} vs {want}");
        }
    }

    /// The Gauss–Laguerre region (|z| > 2 and |z| + Re z ≥ 4, or |z| ≥ 50),
    /// on a dense polar grid, against the continued fraction run to
    /// convergence; and the series pair against two single series.
    #[test]
    fn exp_e1_laguerre_matches_the_continued_fraction() {
        let mut worst = (0.0f64, Complex::new(0.0, 0.0));
        let mut most_terms = 0;
        for i in 0..=500 {
            let radius = 2.0 * 10f64.powf(f64::from(i) / 100.0); // 2 … 2e5
            for j in 0..=720 {
                let angle = std::f64::consts::PI * (f64::from(j) / 360.0 - 1.0);
                let z = Complex::new(radius * angle.cos(), radius * angle.sin());
                let n = z.norm();
                if e1_uses_series(n, n + z.re) {
                    continue;
                }
                let (want, terms) = exp_e1_continued_fraction(z);
                most_terms = most_terms.max(terms);
                let err = (exp_e1(z) - want).norm() / want.norm();
                if err > worst.0 {
                    worst = (err, z);
                }
            }
        }
        println!(
            "exp_e1: Gauss–Laguerre within {:.1e} of the continued fraction (at {}; up to {most_terms} terms)",
            worst.0, worst.1
        );
        assert!(worst.0 < 1e-14, "{worst:?}");
    }

    /// The pair of mirror points from one series equals the series at each.
    #[test]
    fn e1_series_pair_is_two_series() {
        for (re, im) in [(0.3, 0.2), (1.5, -1.2), (0.0, 1.9), (1.9, 0.0), (-1.0, 1.0), (0.5, -0.0)] {
            let s = Complex::new(re, im);
            let (a, b) = e1_series_pair(s, s.norm());
            let mirror = -s.conj();
            let want_a = exp_e1(s) * cexp(-s);
            let want_b = exp_e1(mirror) * cexp(-mirror);
            assert!((a - want_a).norm() <= 1e-14 * want_a.norm(), "{s}: {a} vs {want_a}");
            assert!((b - want_b).norm() <= 1e-14 * want_b.norm(), "{mirror}: {b} vs {want_b}");
        }
    }

    /// A Lorentzian peak of half-width 1e-4: ∫_0^1 ε/((x−½)²+ε²) dx = 2·atan(½/ε).
    #[test]
    fn adaptive_gk15_resolves_a_sharp_peak() {
        let eps = 1e-4;
        let exact = 2.0 * (0.5f64 / eps).atan();
        let got = adaptive_gk15(&mut |x: f64| [eps / ((x - 0.5) * (x - 0.5) + eps * eps)], &[0.0, 0.5, 1.0], 1e-12);
        assert!((got[0] - exact).abs() < 1e-10 * exact, "{} vs {exact}", got[0]);
    }

    #[test]
    fn adaptive_gk15_integrates_polynomials_exactly() {
        let got = adaptive_gk15(&mut |x: f64| [x.powi(20), 1.0], &[0.0, 2.0], 1e-14);
        let exact = 2f64.powi(21) / 21.0;
        assert!((got[0] - exact).abs() < 1e-12 * exact);
        assert!((got[1] - 2.0).abs() < 1e-14);
    }

    /// csqrt against num-complex's sqrt on every quadrant and the axes:
    /// squares back to z and has Re ≥ 0 (principal branch).
    #[test]
    fn csqrt_is_the_principal_root() {
        for (re, im) in [
            (4.0, 0.0),
            (-4.0, 0.0),
            (-4.0, -0.0),
            (0.0, 2.0),
            (0.0, -2.0),
            (3.0, 4.0),
            (-3.0, 4.0),
            (-3.0, -4.0),
            (3.0, -4.0),
            (1e-300, 1e300),
            (-1e200, 1e-200),
        ] {
            let z = Complex::new(re, im);
            let r = csqrt(z);
            let reference = z.sqrt();
            assert!((r - reference).norm() <= 1e-15 * reference.norm(), "{z}: {r} vs {reference}");
            assert!(r.re >= 0.0);
        }
        assert_eq!(csqrt(Complex::new(0.0, 0.0)), Complex::new(0.0, 0.0));
    }

    /// solve4 against nalgebra's LU on random and badly scaled systems.
    #[test]
    fn solve4_matches_lu() {
        let mut next = centred_uniform(7);
        for scale in [1.0, 1e-8, 1e8] {
            let a = Matrix4::from_fn(|i, _| Complex::new(next(), next()) * if i == 0 { scale } else { 1.0 });
            let b = nalgebra::Vector4::from_fn(|_, _| Complex::new(next(), next()));
            let x = solve4(&a, &b).unwrap();
            let y = a.lu().solve(&b).unwrap();
            assert!((x - y).norm() <= 1e-12 * y.norm(), "{x} vs {y}");
            assert!((a * x - b).norm() <= 1e-13 * a.norm() * x.norm(), "backward error");
        }
        assert!(solve4(&Matrix4::zeros(), &nalgebra::Vector4::zeros()).is_none());
    }

    /// Several right-hand sides in one elimination give each single solve, bit for bit.
    #[test]
    fn solve4_many_equals_single_solves() {
        let mut next = centred_uniform(8);
        let a = Matrix4::from_fn(|_, _| Complex::new(next(), next()));
        let b: [nalgebra::Vector4<Complex>; 3] =
            std::array::from_fn(|_| nalgebra::Vector4::from_fn(|_, _| Complex::new(next(), next())));
        let many = solve4_many(&a, b).unwrap();
        for k in 0..3 {
            assert_eq!(many[k], solve4(&a, &b[k]).unwrap());
            let y = a.lu().solve(&b[k]).unwrap();
            assert!((many[k] - y).norm() <= 1e-12 * y.norm());
        }
    }

    /// cabs against libm's hypot: within 2 ulp on random, tiny and huge
    /// values; exact special cases.
    #[test]
    fn cabs_matches_hypot() {
        let mut next = centred_uniform(11);
        for scale in [1.0, 1e-300, 1e300, 1e-160, 1e160] {
            for _ in 0..2000 {
                let (re, im) = (next() * scale, next() * scale * next());
                let (got, want) = (cabs(Complex::new(re, im)), libm::hypot(re, im));
                assert!((got - want).abs() <= 2.0 * f64::EPSILON * want, "{re} {im}: {got} vs {want}");
            }
        }
        assert_eq!(cabs(Complex::new(0.0, 0.0)), 0.0);
        assert_eq!(cabs(Complex::new(-3.0, 4.0)), 5.0);
        assert_eq!(cabs(Complex::new(f64::INFINITY, 1.0)), f64::INFINITY);
        assert_eq!(cabs(Complex::new(1.0, f64::NEG_INFINITY)), f64::INFINITY);
        assert!(cabs(Complex::new(f64::NAN, 1.0)).is_nan() && cabs(Complex::new(1.0, f64::NAN)).is_nan());
    }
}
