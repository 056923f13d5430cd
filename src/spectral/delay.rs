//! The wheelbase delay: the rear wheel runs on the front wheel's track,
//! `x_r2(t) = x_r1(t − τ)`, `τ = (l1 + l2)/v`. For an output with transfer
//! functions `G₁` (front, index 0) and `G₂` (rear, index 1) per unit road
//! velocity, the PSD becomes `A_b·v·|G₁ + G₂e^{−iωτ}|²` =
//! `A_b·v·(|G₁|² + |G₂|² + 2 Re{conj(G₁)·G₂·e^{−iωτ}})`; the first two terms
//! are the independent inputs' (eq. 10), the last is the cross term, whose band
//! integral this module gives in closed form.
//!
//! With `G_i(ω) = g0_i/ω + Σ_k s_ik/(ω − q_k)` (Im q_k > 0), partial fractions
//! reduce `∫_a^b conj(G₁)G₂e^{−iωτ} dω` to
//! `F(p) = ∫_a^b e^{−iωτ}/(ω − p) dω` for `p ∈ {q_k} ∪ {q̄_k} ∪ {0}` and
//! `D = ∫_a^b e^{−iωτ}/ω² dω`. With `s = i(ω − p)τ` (so `ds/s = dω/(ω − p)`,
//! `e^{−iωτ} = e^{−ipτ}e^{−s}`), `F(p) = e^{−ipτ}[E₁(s_a) − E₁(s_b)]`, written
//! with the scaled `ε(z) = e^z E₁(z)` ([`exp_e1`]) as
//!
//! `F(p) = e^{−iaτ}·ε(i(a − p)τ) − e^{−ibτ}·ε(i(b − p)τ) − [a < Re p ≤ b]·2πi·e^{−ipτ}`,
//!
//! where no exponential can overflow (`|e^{−ipτ}| = e^{τ Im p} ≤ 1` where the
//! last term is used). The path `s(ω)` runs at `Re s = τ Im p`: for p in the
//! upper half plane (and p = 0) it stays right of the cut of `E₁`; for p in the
//! lower half plane it crosses the negative real axis upwards where ω passes
//! Re p, and continuing `E₁` across the cut there adds `2πi` (hence the last
//! term). Then `D = e^{−iaτ}/a − e^{−ibτ}/b − iτ·F(0)` (by parts), and
//!
//! - `X_kl = ∫ e^{−iωτ}/((ω − q̄_k)(ω − q_l)) = (F(q̄_k) − F(q_l))/(q̄_k − q_l)`,
//! - `Y_l = ∫ e^{−iωτ}/(ω(ω − q_l)) = (F(q_l) − F(0))/q_l`,
//! - `Z_k = ∫ e^{−iωτ}/(ω(ω − q̄_k)) = (F(q̄_k) − F(0))/q̄_k`,
//!
//! so that `∫ conj(G₁)G₂e^{−iωτ} = Σ_kl conj(s_1k)s_2l X_kl + conj(g0_1)Σ_l s_2l Y_l
//! + g0_2 Σ_k conj(s_1k) Z_k + conj(g0_1) g0_2 D`.
//!
//! Rounding: each `ε` is good to ~1e-14 relative, so each F to ~1e-14 of the
//! size of its terms, which like the logarithms of [`BandKernel`] are O(1)
//! to O(ln(1/τ|ω − p|)); the kernel entries then carry the same relative
//! error as the band kernel's Gram entries, amplified by the partial
//! fractions' cancellation as those are. By Cauchy–Schwarz the cross term is
//! at most `‖G₁‖‖G₂‖ ≤ B₁B₂` with `B_i = |g0_i|·‖1/ω‖ + Σ_k |s_ik|·‖1/(ω − q_k)‖`
//! (norms on [a, b]), so `2B₁B₂` bounds the rounding it can amplify; added to
//! the independent terms' `B₁² + B₂²` it gives `(B₁ + B₂)²`, the triangle
//! bound on `∫|G₁ + G₂e^{−iωτ}|²`.
//!
//! [`exp_e1`]: crate::numerics::exp_e1
//! [`BandKernel`]: super::kernel::BandKernel

use crate::numerics::{cabs, cis, e1_series_pair, e1_uses_series, exp_e1, max_num, Complex};
use crate::road::Band;
use std::f64::consts::PI;

/// The band `[a, b]`, the delay τ and `e^{−iaτ}`, `e^{−ibτ}`: what every `F(p)` needs.
#[derive(Debug, Clone, Copy)]
struct Edges {
    a: f64,
    b: f64,
    tau: f64,
    ea: Complex,
    eb: Complex,
}

impl Edges {
    fn new(band: &Band, tau_s: f64) -> Self {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        Edges { a, b, tau: tau_s, ea: cis(-a * tau_s), eb: cis(-b * tau_s) }
    }

    /// `F(p) = ∫_a^b e^{−iωτ}/(ω − p) dω` for any p off the band (see the module doc).
    fn f(&self, p: Complex) -> Complex {
        let Edges { a, b, tau, ea, eb } = *self;
        // s = i(ω − p)τ = τ·Im p + iτ(ω − Re p), formed by parts so that a pole
        // with Re p = ω gives an exact +0 imaginary part (the cut from above).
        let sa = Complex::new(tau * p.im, tau * (a - p.re));
        let sb = Complex::new(tau * p.im, tau * (b - p.re));
        let mut f = ea * exp_e1(sa) - eb * exp_e1(sb);
        if p.im < 0.0 && a < p.re && p.re <= b {
            // e^{−ipτ} = e^{τ Im p}·e^{−iτ Re p}, |·| < 1 here.
            let e = cis(-tau * p.re) * libm::exp(tau * p.im);
            f -= Complex::new(0.0, 2.0 * PI) * e;
        }
        f
    }

    /// `(F(q), F(q̄))` for Im q > 0, as [`Edges::f`] twice but sharing what
    /// the pair has in common: at an edge ω, `s = i(ω − q)τ` and
    /// `i(ω − q̄)τ = −s̄` have the same modulus, and where both take the power
    /// series one series gives both ([`e1_series_pair`]); the edge's
    /// `e^{−iωτ}·e^{s}` is `e^{−iqτ}` at either edge, so the series'
    /// `e^{−iqτ}`, `e^{−iq̄τ}` (and the jump's) come from one `cis` and one `exp`.
    fn f_pair(&self, q: Complex) -> (Complex, Complex) {
        let Edges { a, b, tau, ea, eb } = *self;
        let (re, im) = (tau * q.re, tau * q.im);
        // e^{−iqτ} = cis(−τ Re q)·e^{τ Im q} and e^{−iq̄τ} = cis(−τ Re q)·e^{−τ Im q}, when needed.
        let mut phases: Option<(Complex, Complex)> = None;
        let mut phase = || {
            *phases.get_or_insert_with(|| {
                let c = cis(-re);
                let e = libm::exp(im);
                (c * e, c / e)
            })
        };
        let mut edge = |omega: f64, e_omega: Complex| {
            let s = Complex::new(im, tau * omega - re);
            let n = cabs(s);
            let (up_series, low_series) = (e1_uses_series(n, n + im), e1_uses_series(n, n - im));
            let pair = if up_series || low_series { Some(e1_series_pair(s, n)) } else { None };
            let up = match pair {
                Some((e1, _)) if up_series => phase().0 * e1,
                _ => e_omega * exp_e1(s),
            };
            let low = match pair {
                Some((_, e1)) if low_series => phase().1 * e1,
                _ => e_omega * exp_e1(-s.conj()),
            };
            (up, low)
        };
        let (ua, la) = edge(a, ea);
        let (ub, lb) = edge(b, eb);
        let mut low = la - lb;
        if a < q.re && q.re <= b {
            low -= Complex::new(0.0, 2.0 * PI) * phase().1;
        }
        (ua - ub, low)
    }

    /// `D = ∫_a^b e^{−iωτ}/ω² dω` from `F(0)`.
    fn d(&self, f0: Complex) -> Complex {
        self.ea / self.a - self.eb / self.b - Complex::new(0.0, self.tau) * f0
    }
}

/// `‖1/(ω − q)‖` on [a, b] for Im q > 0: `√((atan((b − Re q)/Im q) − atan((a − Re q)/Im q))/Im q)`.
fn pole_norm(q: Complex, a: f64, b: f64) -> f64 {
    let w = (libm::atan2(b - q.re, q.im) - libm::atan2(a - q.re, q.im)) / q.im;
    max_num(0.0, w).sqrt()
}

/// The delay kernel of one pole set `q_k` (Im q_k > 0), band and delay: the
/// integrals `X`, `Y`, `Z` and `D` of the module doc, shared by every output,
/// from which [`DelayKernel::cross`] and the forms of `integrals.rs` build the
/// cross term.
#[derive(Debug, Clone)]
pub(super) struct DelayKernel<const N: usize> {
    /// `X_kl = ∫ e^{−iωτ}/((ω − q̄_k)(ω − q_l))` (row k: the conjugated pole).
    pub(super) x: [[Complex; N]; N],
    /// `Y_l = ∫ e^{−iωτ}/(ω(ω − q_l))`.
    pub(super) y: [Complex; N],
    /// `Z_k = ∫ e^{−iωτ}/(ω(ω − q̄_k))`.
    pub(super) z: [Complex; N],
    /// `D = ∫ e^{−iωτ}/ω²`.
    pub(super) d: Complex,
}

impl<const N: usize> DelayKernel<N> {
    /// The kernel of `poles` (all with Im q > 0) over `band` for delay `tau_s` > 0:
    /// `2N + 1` values of F (`Edges::f_pair` per pole: at most `4N + 2` values of
    /// [`exp_e1`], fewer where one series serves a pole and its conjugate), then `N²` divisions.
    ///
    /// [`exp_e1`]: crate::numerics::exp_e1
    pub(super) fn new(poles: &[Complex; N], band: &Band, tau_s: f64) -> Self {
        let edges = Edges::new(band, tau_s);
        let f0 = edges.f(Complex::new(0.0, 0.0));
        let pairs = poles.map(|q| edges.f_pair(q));
        let upper = pairs.map(|p| p.0);
        let lower = pairs.map(|p| p.1);
        DelayKernel {
            x: std::array::from_fn(|k| std::array::from_fn(|l| (lower[k] - upper[l]) / (poles[k].conj() - poles[l]))),
            y: std::array::from_fn(|l| (upper[l] - f0) / poles[l]),
            z: std::array::from_fn(|k| (lower[k] - f0) / poles[k].conj()),
            d: edges.d(f0),
        }
    }

    /// The cross term `∫_a^b 2 Re{conj(G₁)G₂e^{−iωτ}} dω` for
    /// `G_i = g0[i]/ω + Σ_k s[i][k]/(ω − q_k)`, and its rounding bound `2B₁B₂`
    /// (module doc), given `norms[k] = ‖1/(ω − q_k)‖` and `inv_norm = ‖1/ω‖` on
    /// the band (as [`BandKernel`] has them).
    ///
    /// [`BandKernel`]: super::kernel::BandKernel
    pub(super) fn cross(&self, g0: [Complex; 2], s: [&[Complex; N]; 2], norms: &[f64; N], inv_norm: f64) -> (f64, f64) {
        let mut total = g0[0].conj() * g0[1] * self.d;
        for k in 0..N {
            let s1k = s[0][k].conj();
            let mut row = Complex::new(0.0, 0.0);
            for (s2l, xkl) in s[1].iter().zip(&self.x[k]) {
                row += s2l * xkl;
            }
            total += s1k * (row + g0[1] * self.z[k]) + g0[0].conj() * s[1][k] * self.y[k];
        }
        let bound = |i: usize| {
            let mut b = g0[i].norm_sqr().sqrt() * inv_norm;
            for (sk, n) in s[i].iter().zip(norms) {
                b += sk.norm_sqr().sqrt() * n;
            }
            b
        };
        (2.0 * total.re, 2.0 * bound(0) * bound(1))
    }
}

/// `∫_a^b 2 Re{conj(G₁(ω))·G₂(ω)·e^{−iωτ}} dω` over `band` for
/// `G_i(ω) = Σ_k s_i[k]/(ω − q_k)` (any number of poles, all with Im q_k > 0,
/// no 1/ω term), and a bound `2B₁B₂` on the rounding its cancellation
/// amplifies (module doc): add it to the independent terms' `B₁² + B₂²` (as
/// [`BandKernel::integrate_with_bound`] returns them, one per wheel) for the
/// bound on `∫|G₁ + G₂e^{−iωτ}|²`, and compare with that integral as
/// `MAX_CANCELLATION` does. For the weighted outputs: poles of the vehicle and
/// of the weighting together, residues of `W·G_i`. Allocation-free; costs two
/// [`exp_e1`] per pole and a complex division per pole pair.
///
/// [`BandKernel::integrate_with_bound`]: super::kernel::BandKernel::integrate_with_bound
/// [`exp_e1`]: crate::numerics::exp_e1
#[cfg_attr(any(not(test), target_arch = "wasm32"), allow(dead_code))] // for the weighted outputs' closed forms
pub(super) fn cross_integral(poles: &[Complex], s1: &[Complex], s2: &[Complex], band: &Band, tau_s: f64) -> (f64, f64) {
    assert!(poles.len() == s1.len() && poles.len() == s2.len(), "one residue per pole");
    let edges = Edges::new(band, tau_s);
    let (a, b) = (edges.a, edges.b);
    // F(q_l) once per pole; F(q̄_k) in the outer loop.
    const MAX: usize = 64;
    assert!(poles.len() <= MAX, "at most {MAX} poles");
    let mut upper = [Complex::new(0.0, 0.0); MAX];
    let mut lower = [Complex::new(0.0, 0.0); MAX];
    for ((u, l), &q) in upper.iter_mut().zip(lower.iter_mut()).zip(poles) {
        (*u, *l) = edges.f_pair(q);
    }
    let mut total = Complex::new(0.0, 0.0);
    let (mut b1, mut b2) = (0.0, 0.0);
    for (k, &qk) in poles.iter().enumerate() {
        let lower = lower[k];
        let mut row = Complex::new(0.0, 0.0);
        for (l, &ql) in poles.iter().enumerate() {
            row += s2[l] * ((lower - upper[l]) / (qk.conj() - ql));
        }
        total += s1[k].conj() * row;
        let n = pole_norm(qk, a, b);
        b1 += s1[k].norm_sqr().sqrt() * n;
        b2 += s2[k].norm_sqr().sqrt() * n;
    }
    (2.0 * total.re, 2.0 * b1 * b2)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::numerics::adaptive_gk15;

    /// `(∫_a^b f(ω) dω, ∫_a^b M(ω) dω)` of a complex integrand `f` with a smooth
    /// majorant `M ≥ |f|` (`f` returns both), by adaptive Gauss–Kronrod of the
    /// non-negative `M ± Re f`, `M ± Im f` (so the tolerance is relative to ∫M),
    /// on panels of width ≤ π/(4τ) (a quarter period of e^{−iωτ}), with break
    /// points at the poles' real parts and ± their widths.
    fn quad(f: impl Fn(f64) -> (Complex, f64), band: &Band, tau: f64, poles: &[Complex]) -> (Complex, f64) {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        let step = PI / (4.0 * tau);
        let mut breaks: Vec<f64> = (0..).map(|k| a + step * k as f64).take_while(|&x| x < b).collect();
        breaks.push(b);
        for q in poles {
            for m in [-4.0, -1.0, 0.0, 1.0, 4.0] {
                breaks.push(q.re + m * q.im.abs());
            }
        }
        breaks.retain(|&x| x >= a && x <= b);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let r = adaptive_gk15(
            &mut |w| {
                let (v, m) = f(w);
                [m + v.re, m - v.re, m + v.im, m - v.im]
            },
            &breaks,
            1e-14,
        );
        (Complex::new(0.5 * (r[0] - r[1]), 0.5 * (r[2] - r[3])), 0.25 * (r[0] + r[1] + r[2] + r[3]))
    }

    fn cases() -> Vec<(Band, f64)> {
        let mut v = Vec::new();
        for band in [Band::iso2631(), Band::new(0.3, 60.0).unwrap(), Band::new(2.0, 9.0).unwrap()] {
            for tau in [0.003, 0.06, 0.4, 3.0] {
                v.push((band, tau));
            }
        }
        v
    }

    /// Poles like a vehicle's (both modal signs of Re q, light and heavy
    /// damping, an overdamped pair on the imaginary axis).
    fn poles() -> [Complex; 8] {
        [
            Complex::new(4.6, 0.9),
            Complex::new(-4.6, 0.9),
            Complex::new(6.3, 1.6),
            Complex::new(-6.3, 1.6),
            Complex::new(29.0, 0.02),
            Complex::new(-29.0, 0.02),
            Complex::new(0.0, 80.0),
            Complex::new(0.0, 0.7),
        ]
    }

    /// F(p) for poles above, below and on the real axis (p = 0), each against quadrature.
    #[test]
    fn f_matches_quadrature() {
        let mut worst = 0.0f64;
        for (band, tau) in cases() {
            let edges = Edges::new(&band, tau);
            for q in poles() {
                for p in [q, q.conj(), Complex::new(0.0, 0.0)] {
                    let got = edges.f(p);
                    let (want, scale) = quad(
                        |w| {
                            let r = Complex::new(1.0, 0.0) / (Complex::new(w, 0.0) - p);
                            (cis(-w * tau) * r, r.norm())
                        },
                        &band,
                        tau,
                        &[p],
                    );
                    // Relative to ∫|1/(ω − p)| (≥ |F|; the scale of its rounding).
                    let err = (got - want).norm() / scale;
                    worst = worst.max(err);
                    assert!(err < 1e-11, "band {band:?} τ {tau} p {p}: {got} vs {want} ({err:e})");
                }
            }
            let f0 = edges.f(Complex::new(0.0, 0.0));
            for q in poles() {
                let (u, l) = edges.f_pair(q);
                let (fu, fl) = (edges.f(q), edges.f(q.conj()));
                assert!((u - fu).norm() <= 1e-14 * (1.0 + fu.norm()), "τ {tau} q {q}: {u} vs {fu}");
                assert!((l - fl).norm() <= 1e-14 * (1.0 + fl.norm()), "τ {tau} q̄ {q}: {l} vs {fl}");
            }
            let (want, scale) = quad(|w| (cis(-w * tau) / (w * w), 1.0 / (w * w)), &band, tau, &[]);
            let err = (edges.d(f0) - want).norm() / scale;
            assert!(err < 1e-11, "D, band {band:?} τ {tau}: {err:e}");
        }
        println!("F(p): worst error {worst:.1e} of ∫|1/(ω − p)|");
    }

    /// The generic cross integral and the kernel's `cross` (with 1/ω terms)
    /// against quadrature of 2 Re{conj(G₁)G₂e^{−iωτ}}, for residues of mixed
    /// sizes and phases.
    #[test]
    fn cross_integral_matches_quadrature() {
        let q = poles();
        let s1: [Complex; 8] = std::array::from_fn(|k| Complex::new(1.0 + k as f64, 0.5 - 0.3 * k as f64));
        let s2: [Complex; 8] = std::array::from_fn(|k| Complex::new(0.7 - 0.2 * k as f64, 1.0 + 0.1 * k as f64));
        let g = |s: &[Complex; 8], g0: Complex, w: f64| {
            let mut x = g0 / w;
            for (sk, qk) in s.iter().zip(&q) {
                x += sk / (Complex::new(w, 0.0) - qk);
            }
            x
        };
        let mut worst = 0.0f64;
        for (band, tau) in cases() {
            let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
            let norms = q.map(|qk| pole_norm(qk, a, b));
            let inv_norm = (1.0 / a - 1.0 / b).sqrt();
            let kernel = DelayKernel::new(&q, &band, tau);
            for g0 in [[Complex::new(0.0, 0.0); 2], [Complex::new(0.0, -2.0), Complex::new(0.0, 1.5)]] {
                let (want, _) = quad(
                    |w| {
                        let (x1, x2) = (g(&s1, g0[0], w), g(&s2, g0[1], w));
                        let v = 2.0 * (x1.conj() * x2 * cis(-w * tau)).re;
                        (Complex::new(v, 0.0), 2.0 * x1.norm() * x2.norm())
                    },
                    &band,
                    tau,
                    &q,
                );
                let want = want.re;
                let (got, bound) = kernel.cross(g0, [&s1, &s2], &norms, inv_norm);
                let err = (got - want).abs() / bound;
                worst = worst.max(err);
                assert!(err < 1e-12, "band {band:?} τ {tau} g0 {g0:?}: {got} vs {want} (bound {bound})");
                if g0[0].norm() == 0.0 {
                    let (generic, generic_bound) = cross_integral(&q, &s1, &s2, &band, tau);
                    assert!((generic - got).abs() <= 1e-13 * bound, "{generic} vs {got}");
                    assert!((generic_bound - bound).abs() <= 1e-12 * bound, "{generic_bound} vs {bound}");
                }
                // The bound is what it claims: the cross term never exceeds it.
                assert!(want.abs() <= bound);
            }
        }
        println!("cross integral: worst error {worst:.1e} of the bound 2B₁B₂");
    }

    /// [`cross_integral`] with 14 poles (a vehicle's and a weighting's, some
    /// far above the band) against quadrature.
    #[test]
    fn cross_integral_takes_any_number_of_poles() {
        let mut q = poles().to_vec();
        q.extend(
            [(2.5, 2.5), (-2.5, 2.5), (0.0, 300.0), (400.0, 350.0), (-400.0, 350.0), (0.0, 0.05)]
                .map(|(re, im)| Complex::new(re, im)),
        );
        let s1: Vec<Complex> = (0..q.len()).map(|k| Complex::new((k as f64).cos(), 0.3 * k as f64)).collect();
        let s2: Vec<Complex> = (0..q.len()).map(|k| Complex::new(1.0 / (1.0 + k as f64), -(k as f64).sin())).collect();
        let g =
            |s: &[Complex], w: f64| s.iter().zip(&q).map(|(sk, qk)| sk / (Complex::new(w, 0.0) - qk)).sum::<Complex>();
        for (band, tau) in cases() {
            let (got, bound) = cross_integral(&q, &s1, &s2, &band, tau);
            let (want, _) = quad(
                |w| {
                    let (x1, x2) = (g(&s1, w), g(&s2, w));
                    (Complex::new(2.0 * (x1.conj() * x2 * cis(-w * tau)).re, 0.0), 2.0 * x1.norm() * x2.norm())
                },
                &band,
                tau,
                &q,
            );
            assert!(
                (got - want.re).abs() < 1e-12 * bound,
                "band {band:?} τ {tau}: {got} vs {} (bound {bound})",
                want.re
            );
        }
    }
}
