//! The standard normal distribution from libm-only arithmetic: its density φ,
//! its distribution function Φ (libm's `erfc`) and the inverse Φ⁻¹ (Wichura's
//! algorithm AS 241, PPND16), identical on every platform.

use std::f64::consts::FRAC_1_SQRT_2;

/// 1/√(2π).
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;

/// Density φ(z) = exp(−z²/2)/√(2π).
#[inline]
pub fn pdf(z: f64) -> f64 {
    FRAC_1_SQRT_2PI * libm::exp(-0.5 * z * z)
}

/// Distribution function Φ(z) = ½ erfc(−z/√2): in the lower tail accurate
/// to about (1 + z²)·10⁻¹⁶ relative (the rounding of z/√2, amplified by
/// erfc's slope: 1e-13 at z = −37, where Φ ≈ 1e-300), and for z > 0 to a few
/// ulps absolute (use Φ(−z) for the upper tail's probability).
#[inline]
pub fn cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z * FRAC_1_SQRT_2)
}

// AS 241's coefficients as published (Wichura 1988, PPND16), lowest power
// first; more digits than a double holds, kept so they can be checked
// against the paper (its hash sums: AB 55.8831928806149014439, CD
// 49.33206503301610289036, EF 47.52583317549289671629).
#[allow(clippy::excessive_precision)]
const A: [f64; 8] = [
    3.3871328727963666080e0,
    1.3314166789178437745e2,
    1.9715909503065514427e3,
    1.3731693765509461125e4,
    4.5921953931549871457e4,
    6.7265770927008700853e4,
    3.3430575583588128105e4,
    2.5090809287301226727e3,
];
#[allow(clippy::excessive_precision)]
const B: [f64; 8] = [
    1.0,
    4.2313330701600911252e1,
    6.8718700749205790830e2,
    5.3941960214247511077e3,
    2.1213794301586595867e4,
    3.9307895800092710610e4,
    2.8729085735721942674e4,
    5.2264952788528545610e3,
];
#[allow(clippy::excessive_precision)]
const C: [f64; 8] = [
    1.42343711074968357734e0,
    4.63033784615654529590e0,
    5.76949722146069140550e0,
    3.64784832476320460504e0,
    1.27045825245236838258e0,
    2.41780725177450611770e-1,
    2.27238449892691845833e-2,
    7.74545014278341407640e-4,
];
#[allow(clippy::excessive_precision)]
const D: [f64; 8] = [
    1.0,
    2.05319162663775882187e0,
    1.67638483018380384940e0,
    6.89767334985100004550e-1,
    1.48103976427480074590e-1,
    1.51986665636164571966e-2,
    5.47593808499534494600e-4,
    1.05075007164441684324e-9,
];
#[allow(clippy::excessive_precision)]
const E: [f64; 8] = [
    6.65790464350110377720e0,
    5.46378491116411436990e0,
    1.78482653991729133580e0,
    2.96560571828504891230e-1,
    2.65321895265761230930e-2,
    1.24266094738807843860e-3,
    2.71155556874348757815e-5,
    2.01033439929228813265e-7,
];
#[allow(clippy::excessive_precision)]
const F: [f64; 8] = [
    1.0,
    5.99832206555887937690e-1,
    1.36929880922735805310e-1,
    1.48753612908506148525e-2,
    7.86869131145613259100e-4,
    1.84631831751005468180e-5,
    1.42151175831644588870e-7,
    2.04426310338993978564e-15,
];

/// p(r) / q(r) by Horner's rule, coefficients lowest power first.
#[inline]
fn ratio(p: &[f64; 8], q: &[f64; 8], r: f64) -> f64 {
    let (mut n, mut d) = (p[7], q[7]);
    for k in (0..7).rev() {
        n = n * r + p[k];
        d = d * r + q[k];
    }
    n / d
}

/// Inverse Φ⁻¹(p), 0 < p < 1: Wichura's AS 241 (PPND16, Appl. Statist. 37,
/// 477–484, 1988), relative error about 1e-16 in exact arithmetic (the
/// rational approximations), a few ulps in doubles. It is odd about ½ by
/// construction (the tails are computed from min(p, 1 − p)), so the upper
/// quantile of a small tail probability q is `−inverse(q)`, without forming
/// 1 − q. Returns ∓∞ at p = 0, 1 and NaN outside [0, 1].
pub fn inverse(p: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        return q * ratio(&A, &B, 0.180625 - q * q);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    if tail == 0.0 {
        return if q < 0.0 { f64::NEG_INFINITY } else { f64::INFINITY };
    }
    let r = libm::sqrt(-libm::log(tail));
    let x = if r <= 5.0 { ratio(&C, &D, r - 1.6) } else { ratio(&E, &F, r - 5.0) };
    if q < 0.0 {
        -x
    } else {
        x
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
// The references are pasted with the digits mpmath printed.
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    /// Φ⁻¹ against mpmath at 60 digits (the root of Φ(x) = p for the double p), from
    /// `python3 -c "import mpmath as m; from scipy.special import ndtri; m.mp.dps=60; P=m.mpf(float(p));
    /// print(m.nstr(m.findroot(lambda x: m.ncdf(x)-P, float(ndtri(float(p)))),20))"` for each p below.
    const INVERSE: [(f64, f64); 12] = [
        (1e-300, -37.047096299361199237),
        (1e-100, -21.273453560965324294),
        (1e-20, -9.2623400897984075796),
        (1e-10, -6.3613409024040561991),
        (1e-5, -4.2648907939228246102),
        (0.001, -3.0902323061678135354),
        (0.02425, -1.9729610513118848376),
        (0.075, -1.4395314709384559349),
        (0.3, -0.52440051270804081597),
        (0.5, 0.0),
        (0.7, 0.52440051270804065631),
        (0.975, 1.9599639845400538556),
    ];

    #[test]
    fn inverse_matches_mpmath() {
        for (p, want) in INVERSE {
            let got = inverse(p);
            let tol = 1e-15 * want.abs().max(1e-300);
            assert!((got - want).abs() <= tol, "Φ⁻¹({p:e}) = {got:e}, mpmath {want:e}");
        }
        assert_eq!(inverse(0.0), f64::NEG_INFINITY);
        assert_eq!(inverse(1.0), f64::INFINITY);
        assert!(inverse(-0.1).is_nan() && inverse(1.5).is_nan() && inverse(f64::NAN).is_nan());
    }

    /// Φ against mpmath at 60 digits:
    /// `python3 -c "import mpmath as m; m.mp.dps=60; print(m.nstr(m.ncdf(z),20))"` for each z below.
    const CDF: [(f64, f64); 10] = [
        (-37.0, 5.7255712225245768227e-300),
        (-20.0, 2.7536241186062336951e-89),
        (-8.0, 6.2209605742717841235e-16),
        (-6.0, 9.865876450376981407e-10),
        (-3.0, 1.3498980316300945267e-3),
        (-1.0, 0.15865525393145705141),
        (0.0, 0.5),
        (0.5, 0.69146246127401310364),
        (2.0, 0.9772498680518207928),
        (6.0, 0.99999999901341235496),
    ];

    #[test]
    fn cdf_matches_mpmath() {
        for (z, want) in CDF {
            let got = cdf(z);
            // The rounding of z/√2, times erfc's relative slope 2|z/√2|·|z/√2|.
            let tol = 4e-16 * (1.0 + z * z);
            assert!((got - want).abs() <= tol * want, "Φ({z}) = {got:e}, mpmath {want:e}");
        }
    }

    /// Φ⁻¹(Φ(z)) = z to a few ulps across both branches of AS 241 and both tails.
    #[test]
    fn inverse_undoes_cdf() {
        for k in -3000..=800 {
            let z = f64::from(k) * 0.0123;
            let back = if z < 0.0 { inverse(cdf(z)) } else { -inverse(cdf(-z)) };
            assert!((back - z).abs() <= 4e-15 * z.abs().max(1.0), "z = {z}: {back}");
        }
    }

    #[test]
    fn pdf_is_the_density() {
        assert!((pdf(0.0) - 0.398_942_280_401_432_7).abs() < 1e-17);
        // mpmath: m.npdf(2.5) = 0.017528300493568537362
        assert!((pdf(2.5) / 0.017_528_300_493_568_537 - 1.0).abs() < 1e-15);
    }
}
