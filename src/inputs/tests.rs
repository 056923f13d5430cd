use super::*;
use crate::params::N_PARAMS;

fn marginal(d: Distribution, mean: f64, cov: f64) -> Marginal {
    Marginal::new(Param::Ks1, d, mean, cov).unwrap()
}

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!((got - want).abs() <= rel * want.abs(), "{what}: {got:e} vs {want:e} (rel {:e})", (got / want - 1.0));
}

/// The u at which the references below are taken (1 − 2⁻⁴⁰ is exact).
const U: [f64; 7] = [1e-15, 1e-6, 0.02, 0.3, 0.5, 0.8, 1.0 - 1.0 / (1u64 << 40) as f64];

/// The truncated normal's F⁻¹ against the formula at 50 digits in mpmath:
/// `x = μ + σ Φ⁻¹(Φ(α) + u(1 − Φ(α)))`, Φ⁻¹ by Newton from scipy's ndtri
/// (`m.findroot(lambda x: m.ncdf(x) - t, x0)`), σ = mpf(cov)·mean exactly
/// as the doubles; with the exact mean μ + σλ and std σ√(1 + αλ − λ²),
/// λ = φ(α)/Φ(−α).
#[test]
fn truncated_normal_matches_mpmath() {
    let cases: [(f64, f64, [f64; 7], f64, f64); 2] = [
        (
            2.0,
            0.6,
            [
                1.1486574615432206262e-14,
                0.000011486482990612479876,
                0.20025330578260381617,
                1.4835229663173645799,
                2.0719186194509413107,
                3.0515226993534016478,
                10.465415921137933467,
            ],
            2.1253637440412696543,
            1.0833081018793386704,
        ),
        (
            1.0,
            0.1,
            [
                0.20586546747739766704,
                0.52465756911771007803,
                0.79462510893681768417,
                0.94755994872919591549,
                1.0,
                1.0841621233572914411,
                1.7047700256664409117,
            ],
            1.0,
            0.10000000000000000555,
        ),
    ];
    for (mean, cov, want, m_want, s_want) in cases {
        let m = marginal(Distribution::Normal, mean, cov);
        for (u, w) in U.into_iter().zip(want) {
            close(m.inverse_cdf(u), w, 1e-13, &format!("normal({mean}, {cov}) F⁻¹({u:e})"));
        }
        close(m.mean(), m_want, 1e-14, "truncated mean");
        close(m.std(), s_want, 1e-14, "truncated std");
    }
    // Either side of the switch to the series at the cut (d·|α| = 0.05 at u ≈ 3.1e-3).
    let m = marginal(Distribution::Normal, 2.0, 0.6);
    for (u, want) in [
        (1e-4, 0.0011477423501121882338),
        (3e-3, 0.033664856365788668953),
        (3.3e-3, 0.036947345997231753454),
        (0.01, 0.10670962229221069078),
    ] {
        close(m.inverse_cdf(u), want, 1e-13, &format!("normal(2, 0.6) F⁻¹({u:e}) near the cut"));
    }
    // From a standard normal, both tails (same reference, u = Φ(z)).
    let m = marginal(Distribution::Normal, 2.0, 0.6);
    for (z, want) in [
        (-3.0, 0.015341516099230006379),
        (0.7, 2.8850357202951481169),
        (4.0, 6.8138885212566551557),
        (9.0, 12.80644966549831952),
    ] {
        close(m.from_normal(z), want, 2e-14, &format!("normal from z = {z}"));
    }
}

/// Where the cut-off mass is below the doubles' resolution, the truncated
/// F⁻¹(Φ(z)) is μ + σz bit for bit (the value the redraw path gives).
#[test]
fn negligible_truncation_is_the_plain_normal() {
    let (mu, cov) = (66824.4, 0.1);
    let sigma = cov * mu;
    let m = marginal(Distribution::Normal, mu, cov);
    for z in [-5.0, -2.5, -0.3, 0.0, 0.4, 3.0, 7.0] {
        assert_eq!(m.from_normal(z).to_bits(), (mu + sigma * z).to_bits(), "z = {z}");
    }
    // Deep in the tail (α = −10) the truncation shows: F⁻¹(Φ(z)) > μ + σz, and > 0.
    let deep = m.from_normal(-10.5);
    assert!(deep > 0.0 && mu + sigma * -10.5 < 0.0, "{deep}");
}

/// Lognormal F⁻¹ against mpmath (mean 3, cov 0.5: σ_ln² = ln 1.25,
/// μ_ln = ln 3 − σ_ln²/2; `m.exp(mln + m.sqrt(s2)*inv(u))` with the same Φ⁻¹).
#[test]
fn lognormal_matches_mpmath() {
    let want = [
        0.063020326224777883429,
        0.28411235067037601019,
        1.0170325366954815699,
        2.0945187587050869364,
        2.6832815729997476357,
        3.9932529053382535026,
        74.906321373954893493,
    ];
    let m = marginal(Distribution::Lognormal, 3.0, 0.5);
    for (u, w) in U.into_iter().zip(want) {
        close(m.inverse_cdf(u), w, 1e-14, &format!("lognormal F⁻¹({u:e})"));
    }
    close(m.mean(), 3.0, 1e-15, "lognormal mean");
    close(m.std(), 1.5, 1e-15, "lognormal std");
}

/// Uniform and triangular: F(F⁻¹(u)) = u by their closed-form CDFs, and the
/// requested mean and σ.
#[test]
fn uniform_and_triangular_invert_their_cdfs() {
    let (mean, cov) = (10.0, 0.3);
    let sigma = mean * cov;
    let uni = marginal(Distribution::Uniform, mean, cov);
    let tri = marginal(Distribution::Triangular, mean, cov);
    let (w, h) = (3f64.sqrt() * sigma, 6f64.sqrt() * sigma);
    // F(F⁻¹(u)) = u to a few ulps of the scale: x is accurate to ulps of
    // the mean, which in u is ~1e-16 absolute.
    for u in U {
        let x = uni.inverse_cdf(u);
        let f = (x - (mean - w)) / (2.0 * w);
        assert!((f - u).abs() < 1e-15, "uniform F(F⁻¹({u:e})) = {f:e}");
        let y = tri.inverse_cdf(u);
        let f = if y <= mean {
            (y - mean + h).powi(2) / (2.0 * h * h)
        } else {
            1.0 - (mean + h - y).powi(2) / (2.0 * h * h)
        };
        assert!((f - u).abs() < 1e-15, "triangular F(F⁻¹({u:e})) = {f:e}");
        // The same from a normal score.
        let z = normal::inverse(u);
        close(tri.from_normal(z), y, 1e-12, "triangular from z");
        close(uni.from_normal(z), x, 1e-12, "uniform from z");
    }
    close(uni.mean(), mean, 1e-15, "uniform mean");
    close(uni.std(), sigma, 1e-15, "uniform std");
    close(tri.mean(), mean, 1e-15, "triangular mean");
    close(tri.std(), sigma, 1e-15, "triangular std");
}

/// Every density integrates to 1 and has the stated mean and standard
/// deviation (Simpson's rule on 20 001 points over the support, the
/// unbounded families' tails beyond 10⁻⁹·(range) neglected).
#[test]
fn densities_integrate_to_their_moments() {
    for d in [Distribution::Normal, Distribution::Lognormal, Distribution::Uniform, Distribution::Triangular] {
        for (mean, cov) in [(5.0, 0.05), (5.0, 0.35)] {
            let m = marginal(d, mean, cov);
            let (lo, hi) = (m.inverse_cdf(1e-12), m.inverse_cdf(1.0 - 1e-12));
            let (lo, hi) = if m.upper_bound().is_finite() { m.support() } else { (lo, hi) };
            let n = 20_000;
            let step = (hi - lo) / n as f64;
            let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
            for i in 0..=n {
                let x = lo + step * i as f64;
                let wgt = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let f = m.pdf(x) * wgt * step / 3.0;
                s0 += f;
                s1 += f * x;
                s2 += f * x * x;
            }
            let what = format!("{d:?}({mean}, {cov})");
            // Uniform: the jumps at the ends cost Simpson's rule O(step).
            let tol = if d == Distribution::Uniform { 1e-4 } else { 1e-9 };
            assert!((s0 - 1.0).abs() < tol, "{what}: ∫f = {s0}");
            close(s1 / s0, m.mean(), tol, &format!("{what} mean"));
            close((s2 / s0 - (s1 / s0).powi(2)).sqrt(), m.std(), 10.0 * tol, &format!("{what} std"));
            if d != Distribution::Normal {
                close(m.mean(), mean, 1e-14, &format!("{what}: the requested mean"));
                close(m.std(), mean * cov, 1e-14, &format!("{what}: the requested σ"));
            }
        }
    }
}

#[test]
fn combinations_that_cannot_stay_positive_say_which_cov_fits() {
    let e = Marginal::new(Param::Ms, Distribution::Uniform, 1794.4, 0.7).unwrap_err();
    assert_eq!(e.field(), "parameters.ms.cov");
    let text = e.to_string();
    // μ(1 − √3·0.7) = 1794.4 × (−0.2124) = −381.2 kg.
    assert!(text.contains("uniform with cov 0.7 reaches -381.2 kg") && text.contains("cov must be < 0.577"), "{text}");
    let e = Marginal::new(Param::L1, Distribution::Triangular, 1.271, 0.45).unwrap_err();
    assert!(e.to_string().contains("cov must be < 0.408"), "{e}");
    assert!(Marginal::new(Param::L1, Distribution::Triangular, 1.271, 0.40).is_ok());
    assert!(Marginal::new(Param::L1, Distribution::Uniform, 1.271, 0.57).is_ok());
    let e = Marginal::new(Param::Cs2, Distribution::Fixed, 1000.0, 0.1).unwrap_err();
    assert_eq!(e.field(), "parameters.cs2.cov");
    assert!(e.to_string().contains("its cov must be 0"), "{e}");
    // CoV 0 is the mean, whatever the family.
    for d in Distribution::ALL {
        assert_eq!(Marginal::new(Param::Cs2, d, 1000.0, 0.0).unwrap(), Marginal::Fixed { x: 1000.0 });
    }
}

#[test]
fn density_sketch_covers_the_support() {
    let m = marginal(Distribution::Uniform, 10.0, 0.1);
    let s = DensitySketch::new(Param::Ks1, &m, Distribution::Uniform, 50).unwrap();
    assert_eq!(s.x.len(), 52);
    assert_eq!((s.pdf[0], s.pdf[51]), (0.0, 0.0));
    assert!(s.x.windows(2).all(|w| w[0] < w[1]));
    close(s.pdf[10], 1.0 / (2.0 * 3f64.sqrt()), 1e-15, "uniform height");
    assert_eq!(s.unit, "N/m");
    assert!(DensitySketch::new(Param::Ks1, &m, Distribution::Uniform, 1).is_err());
    let f = DensitySketch::new(Param::Ks1, &Marginal::Fixed { x: 3.0 }, Distribution::Fixed, 50).unwrap();
    assert_eq!((f.x, f.pdf), (vec![3.0], vec![0.0]));
}

fn pair(a: Param, b: Param, rho: f64) -> Correlation {
    Correlation { a, b, rho }
}

#[test]
fn correlation_rules() {
    let ok = [pair(Param::Ks1, Param::Ks2, 0.5), pair(Param::Cs1, Param::Cs2, -0.3)];
    assert!(Copula::errors(&ok).is_empty());
    let bad = [
        pair(Param::Ks1, Param::Ks2, 0.5),
        pair(Param::Ms, Param::Ms, 0.5),
        pair(Param::Ks2, Param::Ks1, 0.1),
        pair(Param::Cs1, Param::Cs2, 1.0),
        pair(Param::Cs1, Param::Kt1, f64::NAN),
    ];
    let fields: Vec<String> = Copula::errors(&bad).iter().map(|e| e.field().to_string()).collect();
    assert_eq!(fields, ["correlation[1].b", "correlation[2]", "correlation[3].rho", "correlation[4].rho"]);
    assert!(Copula::errors(&bad)[1].to_string().contains("already given at correlation[0]"));
    // Three pairwise-valid correlations that cannot hold together:
    // R = [[1, .9, .9], [.9, 1, −.9], [.9, −.9, 1]] has R (1, −1, −1) = −0.8 (1, −1, −1):
    // eigenvalues −0.8, 1.9, 1.9 (and 1 for the other nine parameters).
    let triangle =
        [pair(Param::Ms, Param::Is, 0.9), pair(Param::Ms, Param::Mu1, 0.9), pair(Param::Is, Param::Mu1, -0.9)];
    let e = Copula::errors(&triangle);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].field(), "correlation");
    let text = e[0].to_string();
    assert!(text.contains("smallest eigenvalue -8.000e-1") && text.contains("ms–Is (0.9)"), "{text}");
    assert!(text.contains("Is–mu1 (-0.9)") && text.contains("not positive definite"), "{text}");
}

/// A matrix that is positive definite but nearly singular is refused for
/// what it is, with the threshold: ρ = ±(1 − 1e-11) has eigenvalues 1 ± ρ,
/// the smallest 1e-11, under the 1e-10 the Cholesky pivots need (before,
/// "not positive definite (smallest eigenvalue 1.000e-11)", which contradicts
/// itself). ρ = 0.99999 (eigenvalue 1e-5) is accepted.
#[test]
fn a_nearly_singular_matrix_is_called_so_with_its_threshold() {
    for rho in [0.99999999999, -0.99999999999] {
        let e = Copula::errors(&[pair(Param::Ks1, Param::Ks2, rho)]);
        assert_eq!(e.len(), 1, "{rho}");
        let text = e[0].to_string();
        assert!(text.contains("too close to singular (smallest eigenvalue 1.000e-11, at most the 1e-10"), "{text}");
        assert!(!text.contains("not positive definite") && text.contains("ks1–ks2"), "{text}");
    }
    assert!(Copula::errors(&[pair(Param::Ks1, Param::Ks2, 0.99999)]).is_empty());
}

/// L Lᵀ = R, and the sample correlation of z' = L z over 200 000 pseudo-random
/// normals is R within 4.5 standard errors ((1 − ρ²)/√n for each entry).
#[test]
fn correlated_normals_have_the_matrix() {
    let pairs = [
        pair(Param::Ks1, Param::Ks2, 0.6),
        pair(Param::Ks1, Param::Kt1, -0.4),
        pair(Param::Ms, Param::Is, 0.8),
        pair(Param::L1, Param::L2, -0.5),
    ];
    let c = Copula::new(&pairs).unwrap().unwrap();
    let r = copula::matrix(&pairs);
    let l = c.factor();
    for i in 0..N_PARAMS {
        for j in 0..N_PARAMS {
            let llt: f64 = (0..N_PARAMS).map(|k| l[i][k] * l[j][k]).sum();
            assert!((llt - r[i][j]).abs() < 1e-15, "({i}, {j}): {llt} vs {}", r[i][j]);
        }
    }
    let streams = crate::stream::SampleStreams::new(5);
    let n = 200_000;
    let mut sums = [[0.0; N_PARAMS]; N_PARAMS];
    for i in 0..n {
        let mut rng = streams.stream(i);
        // Φ⁻¹ of uniforms strictly inside (0, 1).
        let mut z: [f64; N_PARAMS] =
            std::array::from_fn(|_| normal::inverse(((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64));
        c.correlate(&mut z);
        for a in 0..N_PARAMS {
            for b in 0..N_PARAMS {
                sums[a][b] += z[a] * z[b];
            }
        }
    }
    for a in 0..N_PARAMS {
        for b in 0..a {
            let rho_hat = sums[a][b] / (sums[a][a] * sums[b][b]).sqrt();
            let se = (1.0 - r[a][b] * r[a][b]) / (n as f64).sqrt();
            assert!((rho_hat - r[a][b]).abs() < 4.5 * se, "({a}, {b}): {rho_hat} vs {}", r[a][b]);
        }
    }
    // Uncorrelated parameters keep their z bit for bit.
    let mut z = [0.3; N_PARAMS];
    z[Param::Cs1.index()] = -1.7;
    c.correlate(&mut z);
    assert_eq!(z[Param::Cs1.index()], -1.7);
}
