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
