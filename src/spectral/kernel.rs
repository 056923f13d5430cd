//! The band kernel: for one pole set and band `[a, b]`, the integrals of
//! eq. (18) of products of the partial fractions `1/ω` and `1/(ω − q_k)` in
//! closed form (complex logarithms), shared by every output and both wheels.

use crate::numerics::{max_num, Complex};
use crate::road::Band;

/// `Log z₁ − Log z₂` for z₁, z₂ in the open lower half plane (as `ω − q` is for
/// real ω and Im q > 0): `½ ln(|z₁|²/|z₂|²) + i·arg(z₁ z̄₂)`. The argument
/// difference lies in (−π, π), so `arg(z₁ z̄₂)` is it exactly (no wrap); one
/// logarithm and one atan2 instead of two of each.
#[inline]
fn log_ratio(z1: Complex, z2: Complex) -> Complex {
    let p = z1 * z2.conj();
    Complex::new(0.5 * libm::log(z1.norm_sqr() / z2.norm_sqr()), libm::atan2(p.im, p.re))
}

/// Closed-form band integrals over `[a, b]` for one pole set:
/// `∫_a^b |g₀/ω + Σ_k s_k/(ω − q_k)|² dω` by partial fractions, with
/// `L_k = ∫_a^b dω/(ω − q_k) = Log(b − q_k) − Log(a − q_k)` (no branch cut is
/// crossed since Im q_k > 0 on the whole path).
pub(super) struct BandKernel {
    /// `1/a − 1/b` = ∫ dω/ω².
    pub(super) inv_diff: f64,
    /// `√(1/a − 1/b)` = ‖1/ω‖ on [a, b], for the cancellation bounds.
    pub(super) inv_norm: f64,
    /// `(conj L_k − ln(b/a)) / conj q_k` = ∫ dω / (ω (ω − q̄_k)).
    pub(super) v: [Complex; 8],
    /// `(L_k − conj L_l)/(q_k − q̄_l)` = ∫ dω / ((ω − q_k)(ω − q̄_l)), Hermitian:
    /// the Gram matrix of the functions 1/(ω − q_k) on [a, b].
    pub(super) w: [[Complex; 8]; 8],
    /// `√W_kk`, the L² norms of 1/(ω − q_k) on [a, b].
    pub(super) norms: [f64; 8],
}

impl BandKernel {
    pub(super) fn new(poles: &[Complex; 8], band: &Band) -> Self {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        let ln_ba = libm::log(b / a);
        let l: [Complex; 8] = poles.map(|q| log_ratio(Complex::new(b, 0.0) - q, Complex::new(a, 0.0) - q));
        let mut v = [Complex::new(0.0, 0.0); 8];
        let mut w = [[Complex::new(0.0, 0.0); 8]; 8];
        for k in 0..8 {
            v[k] = (l[k].conj() - ln_ba) / poles[k].conj();
            for m in k..8 {
                w[k][m] = (l[k] - l[m].conj()) / (poles[k] - poles[m].conj());
                w[m][k] = w[k][m].conj();
            }
        }
        let norms = std::array::from_fn(|k| max_num(0.0, w[k][k].re).sqrt());
        let inv_diff = 1.0 / a - 1.0 / b;
        BandKernel { inv_diff, inv_norm: inv_diff.sqrt(), v, w, norms }
    }

    /// The integral `‖g₀/ω + Σ s_k/(ω − q_k)‖²` and, by the triangle
    /// inequality, the square of the sum of its terms' norms: their ratio
    /// bounds how much rounding the partial fractions' cancellation amplifies.
    pub(super) fn integrate_with_bound(&self, g0: Complex, s: &[Complex; 8]) -> (f64, f64) {
        // √(norm_sqr) rather than hypot: sqrt is exact everywhere and far cheaper.
        let mut bound = g0.norm_sqr().sqrt() * self.inv_norm;
        for (sk, norm) in s.iter().zip(&self.norms) {
            bound += sk.norm_sqr().sqrt() * norm;
        }
        (self.integrate(g0, s), bound * bound)
    }

    fn integrate(&self, g0: Complex, s: &[Complex; 8]) -> f64 {
        let mut cross = Complex::new(0.0, 0.0);
        let mut quad = 0.0;
        for k in 0..8 {
            cross += s[k].conj() * self.v[k];
            // Hermitian form: diagonal plus twice the real part above it.
            quad += (s[k] * s[k].conj() * self.w[k][k]).re;
            let mut row = Complex::new(0.0, 0.0);
            for (sm, wkm) in s[k + 1..].iter().zip(&self.w[k][k + 1..]) {
                row += sm.conj() * wkm;
            }
            quad += 2.0 * (s[k] * row).re;
        }
        g0.norm_sqr() * self.inv_diff + 2.0 * (g0 * cross).re + quad
    }
}
