//! ISO 2631-1 frequency weightings as ISO 8041-1 realises them (formulae
//! 1–5): band limiting (high-pass f₁, low-pass f₂, both Butterworth Q = 1/√2),
//! the acceleration–velocity transition and, for Wk, the upward step.
//!
//! With `s = iω` and `ω_k = 2π f_k`:
//! - high-pass `H_h = 1/(1 + √2 ω₁/s + (ω₁/s)²)`
//! - low-pass `H_l = 1/(1 + √2 s/ω₂ + (s/ω₂)²)`
//! - transition `H_t = K (1 + s/ω₃)/(1 + s/(Q₄ω₄) + (s/ω₄)²)`
//! - upward step `H_s = (ω₅/ω₆)² (1 + s/(Q₅ω₅) + (s/ω₅)²)/(1 + s/(Q₆ω₆) + (s/ω₆)²)`
//! - `W = H_h H_l H_t H_s` (no step for Wd and We).
//!
//! Each factor is rational in ω, so a weighted mean square is again the
//! band integral of a rational function. [`Weighting::pole_form`] gives W in
//! pole–residue form in ω, which the closed-form band integrals
//! (`weighted.rs`) use.

use crate::numerics::Complex;
use std::f64::consts::{PI, SQRT_2};
use std::sync::OnceLock;

/// Most poles of a weighting: Wk's four quadratic factors.
pub(super) const MAX_POLES: usize = 8;

/// A weighting in pole–residue form in the ω variable (`s = iω`):
/// `W(ω) = Σ_j ρ_j/(ω − w_j)`, `Im w_j > 0`. No polynomial part: W is
/// strictly proper (every W here falls as ω⁻³).
#[derive(Debug, Clone, Copy)]
pub(super) struct PoleForm {
    /// Number of poles (8 for Wk, 6 for Wd and We).
    pub(super) len: usize,
    /// Poles `w_j`, rad/s (the first `len`).
    pub(super) poles: [Complex; MAX_POLES],
    /// Residues `ρ_j`, rad/s (the first `len`).
    pub(super) residues: [Complex; MAX_POLES],
}

impl PoleForm {
    /// `W(ω) = Σ_j ρ_j/(ω − w_j)` at any complex ω off the poles (the tests'
    /// check of the form; the integrals sum it themselves).
    #[cfg(all(test, not(target_arch = "wasm32")))]
    pub(super) fn eval(&self, omega: Complex) -> Complex {
        let mut w = Complex::new(0.0, 0.0);
        for (r, p) in self.residues[..self.len].iter().zip(&self.poles[..self.len]) {
            w += r / (omega - p);
        }
        w
    }
}

/// A frequency weighting of ISO 2631-1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical (z) acceleration at the seat, for comfort and health.
    Wk,
    /// Horizontal (x, y) acceleration.
    Wd,
    /// Rotational (roll, pitch, yaw) acceleration, for comfort.
    We,
}

/// The constants of ISO 8041-1 Table 2 (frequencies in Hz).
#[derive(Debug, Clone, Copy)]
struct Constants {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    q4: f64,
    /// Upward step `(f₅, Q₅, f₆, Q₆)`, Wk only.
    step: Option<(f64, f64, f64, f64)>,
    k: f64,
}

impl Weighting {
    fn constants(self) -> Constants {
        match self {
            Weighting::Wk => Constants {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
                k: 1.0,
            },
            Weighting::Wd => Constants { f1: 0.4, f2: 100.0, f3: 2.0, f4: 2.0, q4: 0.63, step: None, k: 1.0 },
            Weighting::We => Constants { f1: 0.4, f2: 100.0, f3: 1.0, f4: 1.0, q4: 0.63, step: None, k: 1.0 },
        }
    }

    /// Name as ISO 2631-1 writes it (`Wk`, `Wd`, `We`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
        }
    }

    /// `W(iω)` at circular frequency `omega_rad_s` (> 0), complex (gain and phase).
    pub fn at(self, omega_rad_s: f64) -> Complex {
        let c = self.constants();
        let s = Complex::new(0.0, omega_rad_s);
        let one = Complex::new(1.0, 0.0);
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2, w3, w4) = (w(c.f1), w(c.f2), w(c.f3), w(c.f4));
        let r1 = Complex::new(w1, 0.0) / s;
        let h_h = one / (one + r1 * SQRT_2 + r1 * r1);
        let r2 = s / w2;
        let h_l = one / (one + r2 * SQRT_2 + r2 * r2);
        let r4 = s / w4;
        let h_t = (one + s / w3) * c.k / (one + r4 / c.q4 + r4 * r4);
        let h_s = match c.step {
            Some((f5, q5, f6, q6)) => {
                let (w5, w6) = (w(f5), w(f6));
                let (r5, r6) = (s / w5, s / w6);
                (one + r5 / q5 + r5 * r5) / (one + r6 / q6 + r6 * r6) * ((w5 / w6) * (w5 / w6))
            }
            None => one,
        };
        h_h * h_l * h_t * h_s
    }

    /// `|W(i 2π f)|` at `f_hz`.
    pub fn gain(self, f_hz: f64) -> f64 {
        self.at(2.0 * PI * f_hz).norm()
    }

    /// W in pole–residue form ([`PoleForm`]), computed once per weighting.
    pub(super) fn pole_form(self) -> &'static PoleForm {
        static FORMS: [OnceLock<PoleForm>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
        FORMS[self as usize].get_or_init(|| self.constants().pole_form())
    }
}

impl Constants {
    /// The pole–residue form of [`Weighting::at`]'s product, written over one
    /// denominator: with `D_{ω,Q}(s) = s² + (ω/Q)s + ω²`,
    ///
    /// `W(s) = K ω₂² ω₄² · s² (1 + s/ω₃) · D_{ω₅,Q₅}(s)
    ///         / (D_{ω₁,1/√2} D_{ω₂,1/√2} D_{ω₄,Q₄} D_{ω₆,Q₆})(s)`
    ///
    /// (H_s's gain (ω₅/ω₆)² cancels against its normalised quadratics; no
    /// D_{ω₅}, D_{ω₆} without the step). Every Q > ½, so each D has the
    /// complex pair `s = iw`, `w = ±ω√(1 − 1/(4Q²)) + iω/(2Q)`; with the
    /// denominator `Π_l (iω − iw_l) = iⁿ Π_l (ω − w_l)` the residues are
    /// `ρ_j = N(iw_j) / (iⁿ Π_{l≠j} (w_j − w_l))`, N the numerator. Only
    /// `+ − × ÷ √` (no transcendental), so every platform rounds it alike.
    fn pole_form(&self) -> PoleForm {
        let w = |f: f64| 2.0 * PI * f;
        let (w2, w3, w4) = (w(self.f2), w(self.f3), w(self.f4));
        let mut quads = vec![(w(self.f1), 1.0 / SQRT_2), (w2, 1.0 / SQRT_2), (w4, self.q4)];
        let mut num_quad = None;
        if let Some((f5, q5, f6, q6)) = self.step {
            quads.push((w(f6), q6));
            num_quad = Some((w(f5), q5));
        }
        let zero = Complex::new(0.0, 0.0);
        let mut poles = [zero; MAX_POLES];
        let len = 2 * quads.len();
        for (m, &(om, q)) in quads.iter().enumerate() {
            let (re, im) = (om * (1.0 - 1.0 / (4.0 * q * q)).sqrt(), om / (2.0 * q));
            poles[2 * m] = Complex::new(re, im);
            poles[2 * m + 1] = Complex::new(-re, im);
        }
        let gain = self.k * w2 * w2 * w4 * w4;
        let numerator = |s: Complex| {
            let mut n = s * s * (Complex::new(1.0, 0.0) + s / w3) * gain;
            if let Some((om, q)) = num_quad {
                n *= s * s + s * (om / q) + om * om;
            }
            n
        };
        let i = Complex::new(0.0, 1.0);
        let i_n = (0..len).fold(Complex::new(1.0, 0.0), |acc, _| acc * i);
        let mut residues = [zero; MAX_POLES];
        for j in 0..len {
            let mut den = i_n;
            for l in (0..len).filter(|&l| l != j) {
                den *= poles[j] - poles[l];
            }
            residues[j] = numerator(i * poles[j]) / den;
        }
        PoleForm { len, poles, residues }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    // The Annex B values are checked in tests/ride.rs (with the worst deviation).

    /// The pole–residue form equals the product form [`Weighting::at`] to
    /// 1e-12 relative on a log grid over 0.01–1000 Hz, beyond the rounding
    /// that any sum of the partial fractions carries (4ε·Σ_j |ρ_j/(ω − w_j)|:
    /// below 0.03 Hz the terms cancel to |W| ≈ 10⁻⁴ Σ|terms|, so that
    /// rounding alone is 1e-12 of |W| there); its poles lie in the upper half
    /// plane, and it has no polynomial part (ω·W → 0).
    #[test]
    fn pole_form_equals_the_product_form() {
        for w in [Weighting::Wk, Weighting::Wd, Weighting::We] {
            let form = w.pole_form();
            assert_eq!(form.len, if w == Weighting::Wk { 8 } else { 6 });
            assert!(form.poles[..form.len].iter().all(|p| p.im > 0.0));
            let (mut worst, mut worst_plain) = (0.0f64, 0.0f64);
            for k in 0..=500 {
                let f = libm::pow(10.0, -2.0 + 5.0 * f64::from(k) / 500.0);
                let omega = Complex::new(2.0 * PI * f, 0.0);
                let (a, b) = (form.eval(omega), w.at(omega.re));
                let terms: f64 = (0..form.len).map(|j| (form.residues[j] / (omega - form.poles[j])).norm()).sum();
                let err = (a - b).norm();
                worst = worst.max(err / (1e-12 * b.norm() + 4.0 * f64::EPSILON * terms));
                worst_plain = worst_plain.max(err / b.norm());
            }
            assert!(worst <= 1.0, "{}: {worst} of the tolerance (relative {worst_plain:e})", w.name());
            let big = 1e9;
            assert!(form.eval(Complex::new(big, 0.0)).norm() * big < 1e-6, "{}: polynomial part", w.name());
        }
    }

    /// The upward step's low-frequency gain is (f₅/f₆)² ≈ 0.5005 (the trap
    /// of an inverted factor would make Wk 4× too large); Wk peaks near 1.054
    /// at about 6.2 Hz.
    #[test]
    fn wk_shape() {
        let (peak_f, peak) = (200..1500)
            .map(|i| f64::from(i) * 0.01)
            .map(|f| (f, Weighting::Wk.gain(f)))
            .fold((0.0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
        assert!((peak - 1.054).abs() < 0.005 && (peak_f - 6.2).abs() < 0.5, "{peak} at {peak_f} Hz");
        assert!(Weighting::Wk.gain(2.0) < 0.6);
    }
}
