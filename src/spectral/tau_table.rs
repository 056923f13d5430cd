//! The delay values `F(w) − F(0)` and `F(w̄) − F(0)` of *fixed* poles w (the
//! frequency weightings'), `F(p) = ∫_a^b e^{−iωτ}/(ω − p) dω` ([`delay`]), as
//! Chebyshev series in the delay τ, so that a sample pays a few dozen
//! multiply–adds per value instead of the scaled exponential integrals.
//!
//! With `ε(z) = e^z E₁(z)` ([`exp_e1`]) and the edge phases `e_a = e^{−iaτ}`,
//! `e_b = e^{−ibτ}` (which oscillate in τ and are computed per sample),
//!
//! `F(p) − F(0) = e_a·[ε(i(a − p)τ) − ε(iaτ)] − e_b·[ε(i(b − p)τ) − ε(ibτ)] − [Im p < 0, a < Re p ≤ b]·2πi·e^{−ipτ}`.
//!
//! For fixed p, a, b each bracket is an analytic function of τ > 0: `τ ↦ ε(τc)`
//! runs along the ray of c, where ε is analytic (its only singularity on the
//! ray is the logarithm's at τ = 0; the branch cut of E₁ is not crossed, and a
//! ray on it is taken from above throughout, as `exp_e1` takes the cut). So on
//! a τ interval `[τ₀, τ₁]` with `τ₁/τ₀ ≤ 5/4` the nearest singularity is 9
//! half-widths from the centre, the Bernstein ellipse parameter is
//! `ρ = 9 + √80 ≈ 17.9`, and an interpolant in [`NODES`] Chebyshev points
//! converges like `ρ^{−NODES}` (about 3e-18 for 14 nodes; mpmath at 30 digits
//! measured 13–14 coefficients above 2e-16 of the bracket's size, for the
//! weightings' poles, both ISO band edges and τ from 0.004 to 30 s; against
//! the direct values the test finds 6e-15 of the terms' size with 12, 14 or
//! 16 nodes, which is the direct values' own rounding, and failures with 11). The
//! intervals are the binary quarter-octaves (a τ's exponent and top two
//! mantissa bits), so a value depends only on τ and the table's bin, never on
//! which samples came first: results stay bit-identical for any thread or
//! worker count. Tables are built on first use (14 evaluations of 4 ε per
//! pole, ~0.1 ms) and kept per thread; the jump term is evaluated directly.
//!
//! [`delay`]: super::delay
//! [`exp_e1`]: crate::numerics::exp_e1

use crate::numerics::{cis, exp_e1, Complex};
use crate::road::Band;
use std::f64::consts::PI;

/// Chebyshev points (and coefficients) per interval.
pub(super) const NODES: usize = 14;
/// Mantissa bits that, with the exponent, name a τ interval: 2 → quarter-octaves.
const BIN_BITS: u32 = 2;
/// Intervals kept per table (a run's τ spans a few; a speed sweep a few per speed).
const MAX_BINS: usize = 64;
/// Functions per pole: the brackets at a and at b, for w and for w̄.
const PER_POLE: usize = 4;

/// The τ interval a positive finite τ falls in: its key and bounds `[lo, hi)`.
fn bin(tau_s: f64) -> (u64, f64, f64) {
    let shift = 52 - BIN_BITS;
    let key = tau_s.to_bits() >> shift;
    (key, f64::from_bits(key << shift), f64::from_bits((key + 1) << shift))
}

/// The four brackets of the module doc for pole `w` (Im w > 0) at delay τ:
/// `[ε(i(a − w)τ) − ε(iaτ), ε(i(b − w)τ) − ε(ibτ), ε(i(a − w̄)τ) − ε(iaτ), ε(i(b − w̄)τ) − ε(ibτ)]`,
/// each argument formed as `Edges::f` forms it (`τ·Im p + iτ(ω − Re p)`).
fn brackets(w: Complex, a: f64, b: f64, tau: f64) -> [Complex; PER_POLE] {
    let eps = |omega: f64, p: Complex| exp_e1(Complex::new(tau * p.im, tau * (omega - p.re)));
    let zero = Complex::new(0.0, 0.0);
    let (ea0, eb0) = (eps(a, zero), eps(b, zero));
    [eps(a, w) - ea0, eps(b, w) - eb0, eps(a, w.conj()) - ea0, eps(b, w.conj()) - eb0]
}

/// Chebyshev coefficients of every bracket of every pole on one τ interval,
/// stored by coefficient then function, so that the evaluation runs over
/// the functions in its inner loop.
#[derive(Debug, Clone)]
struct Bin<const M: usize> {
    key: u64,
    /// Centre and inverse half-width of the interval: `x = (τ − mid)·inv_half ∈ [−1, 1)`.
    mid: f64,
    inv_half: f64,
    /// `coef[j][4u + f]`: coefficient j of bracket f of pole u (coefficient 0 halved).
    coef: [[Complex; M]; NODES],
}

/// Per pole `(F(w) − F(0), F(w̄) − F(0))` for a fixed pole set and band, by
/// Chebyshev series in τ (module doc). `M` is `4 × ` the largest pole count.
#[derive(Debug, Clone)]
pub(super) struct PoleTable<const M: usize> {
    poles: Vec<Complex>,
    a: f64,
    b: f64,
    bins: Vec<Box<Bin<M>>>,
}

impl<const M: usize> PoleTable<M> {
    /// The table of `poles` (each with Im w > 0, at most `M / 4`) over `band`; no interval built yet.
    pub(super) fn new(poles: &[Complex], band: &Band) -> Self {
        assert!(PER_POLE * poles.len() <= M, "at most {} poles", M / PER_POLE);
        PoleTable { poles: poles.to_vec(), a: band.lo_rad_s(), b: band.hi_rad_s(), bins: Vec::new() }
    }

    /// `(F(w_u) − F(0), F(w̄_u) − F(0))` for each pole u (in `out[u]`) at delay
    /// `tau_s` > 0; the interval's coefficients are built if not yet at hand.
    pub(super) fn values(&mut self, tau_s: f64, out: &mut [(Complex, Complex)]) {
        let (a, b) = (self.a, self.b);
        let n = self.poles.len();
        let (key, lo, hi) = bin(tau_s);
        let pos = match self.bins.iter().position(|t| t.key == key) {
            Some(pos) => pos,
            None => {
                if self.bins.len() == MAX_BINS {
                    self.bins.clear();
                }
                self.bins.push(Box::new(self.build(key, lo, hi)));
                self.bins.len() - 1
            }
        };
        let t = &self.bins[pos];
        // Clenshaw, all functions at once: b_j = c_j + 2x b_{j+1} − b_{j+2}, f = c_0 + x b_1 − b_2.
        let x = (tau_s - t.mid) * t.inv_half;
        let zero = Complex::new(0.0, 0.0);
        let (mut b1, mut b2) = ([zero; M], [zero; M]);
        for c in t.coef[1..].iter().rev() {
            for f in 0..PER_POLE * n {
                let v = c[f] + b1[f] * (2.0 * x) - b2[f];
                b2[f] = b1[f];
                b1[f] = v;
            }
        }
        let (ea, eb) = (cis(-a * tau_s), cis(-b * tau_s));
        for (u, (o, &w)) in out.iter_mut().zip(&self.poles).enumerate() {
            let s = |f: usize| t.coef[0][PER_POLE * u + f] + b1[PER_POLE * u + f] * x - b2[PER_POLE * u + f];
            let upper = ea * s(0) - eb * s(1);
            let mut lower = ea * s(2) - eb * s(3);
            if a < w.re && w.re <= b {
                // e^{−iw̄τ} = cis(−τ Re w)·e^{−τ Im w}, as Edges::f_pair forms it.
                let e = cis(-tau_s * w.re) / libm::exp(tau_s * w.im);
                lower -= Complex::new(0.0, 2.0 * PI) * e;
            }
            *o = (upper, lower);
        }
    }

    /// The interval `[lo, hi)`'s coefficients: the brackets at the Chebyshev
    /// points `τ_k = mid + half·cos(π(k + ½)/NODES)` and
    /// `c_j = (2/NODES) Σ_k f(τ_k) cos(πj(k + ½)/NODES)`.
    fn build(&self, key: u64, lo: f64, hi: f64) -> Bin<M> {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let zero = Complex::new(0.0, 0.0);
        let mut values = [[zero; M]; NODES];
        for (k, v) in values.iter_mut().enumerate() {
            let tau = mid + half * libm::cos(PI * (k as f64 + 0.5) / NODES as f64);
            for (u, &w) in self.poles.iter().enumerate() {
                v[PER_POLE * u..PER_POLE * (u + 1)].copy_from_slice(&brackets(w, self.a, self.b, tau));
            }
        }
        let mut coef = [[zero; M]; NODES];
        for (j, c) in coef.iter_mut().enumerate() {
            let scale = if j == 0 { 1.0 } else { 2.0 } / NODES as f64;
            for (k, v) in values.iter().enumerate() {
                let t = scale * libm::cos(PI * (j as f64) * (k as f64 + 0.5) / NODES as f64);
                for (cf, vf) in c.iter_mut().zip(v) {
                    *cf += vf * t;
                }
            }
        }
        Bin { key, mid, inv_half: 1.0 / half, coef }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::numerics::max_num;

    /// Poles like the weightings' (from 0.4 Hz to 100 Hz, Q from 0.5 to 0.8).
    fn poles() -> Vec<Complex> {
        [(1.777, 1.777), (444.29, 444.29), (47.78, 62.33), (17.59, 11.57), (7.645, 9.973), (3.8225, 4.9867)]
            .iter()
            .flat_map(|&(x, y)| [Complex::new(x, y), Complex::new(-x, y)])
            .collect()
    }

    /// `(F(w) − F(0), F(w̄) − F(0))` from ε directly, and the size of its terms
    /// (the scale of its rounding: `|ε(·)|` of every term, and the jump's 2π|e^{−iw̄τ}|).
    fn direct(w: Complex, band: &Band, tau: f64) -> ((Complex, Complex), f64) {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        let eps = |omega: f64, p: Complex| exp_e1(Complex::new(tau * p.im, tau * (omega - p.re)));
        let f = |p: Complex| {
            let mut v = cis(-a * tau) * eps(a, p) - cis(-b * tau) * eps(b, p);
            if p.im < 0.0 && a < p.re && p.re <= b {
                v -= Complex::new(0.0, 2.0 * PI) * cis(-tau * p.re) * libm::exp(tau * p.im);
            }
            v
        };
        let zero = Complex::new(0.0, 0.0);
        let f0 = f(zero);
        let mut scale = 0.0f64;
        for p in [zero, w, w.conj()] {
            scale = max_num(scale, eps(a, p).norm() + eps(b, p).norm());
        }
        scale += 2.0 * PI * libm::exp(-tau * w.im);
        ((f(w) - f0, f(w.conj()) - f0), scale)
    }

    /// Against the direct evaluation at τ spread over eight decades (and on
    /// the intervals' edges), for three bands: within 1e-14 of its terms' size.
    #[test]
    fn matches_the_direct_values() {
        let q = poles();
        let mut rng = crate::numerics::tests::centred_uniform(7);
        let mut taus: Vec<f64> = (0..400).map(|_| libm::exp10(-3.0 + 2.0 * (rng() + 0.5) * 2.5)).collect();
        taus.extend([0.001, 0.0625, 0.078125, 0.5, 1.0, 1.25, 1.75 * (1.0 - f64::EPSILON), 12.0, 100.0]);
        let mut worst = 0.0f64;
        for band in [Band::iso2631(), Band::new(0.3, 60.0).unwrap(), Band::new(2.0, 9.0).unwrap()] {
            let mut table = PoleTable::<48>::new(&q, &band);
            let mut got = vec![(Complex::new(0.0, 0.0), Complex::new(0.0, 0.0)); q.len()];
            for &tau in &taus {
                table.values(tau, &mut got);
                for (g, &w) in got.iter().zip(&q) {
                    let ((up, low), scale) = direct(w, &band, tau);
                    let err = max_num((g.0 - up).norm(), (g.1 - low).norm()) / scale;
                    worst = worst.max(err);
                    assert!(err < 1e-14, "band {band:?} τ {tau} w {w}: {g:?} vs {:?} ({err:e})", (up, low));
                }
            }
        }
        println!("τ table: worst error {worst:.1e} of the terms' size");
    }

    /// A value depends on τ alone: the same bits whichever intervals were built
    /// before it, or after the cache was cleared.
    #[test]
    fn values_do_not_depend_on_the_order() {
        let q = poles();
        let band = Band::iso2631();
        let taus: Vec<f64> = (0..200).map(|k| 0.01 * 1.03f64.powi(k)).collect();
        let mut forward = PoleTable::<48>::new(&q, &band);
        let mut backward = PoleTable::<48>::new(&q, &band);
        let zero = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        let want: Vec<Vec<_>> = taus
            .iter()
            .map(|&t| {
                let mut v = vec![zero; q.len()];
                forward.values(t, &mut v);
                v
            })
            .collect();
        assert!(forward.bins.len() < MAX_BINS, "the cache was not cleared");
        for (t, w) in taus.iter().zip(&want).rev() {
            let mut v = vec![zero; q.len()];
            backward.values(*t, &mut v);
            assert_eq!(&v, w, "τ {t}");
            backward.bins.clear();
        }
    }

    /// The intervals are the binary quarter-octaves, contiguous across exponents.
    #[test]
    fn bins_are_quarter_octaves() {
        assert_eq!(bin(1.0).1..bin(1.0).2, 1.0..1.25);
        assert_eq!(bin(1.9).1..bin(1.9).2, 1.75..2.0);
        assert_eq!(bin(0.05).1..bin(0.05).2, 0.046875..0.0546875);
        let (_, lo, hi) = bin(3.0);
        assert!((lo..hi).contains(&3.0) && hi / lo <= 1.25);
    }
}
