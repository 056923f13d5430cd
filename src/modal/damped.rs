//! The exact damped modes: the eight eigenvalues of `Q(λ) = K + λC + λ²M`
//! (the roots of det Q), without eq. (14)'s decoupling, from the real Schur
//! form of the state matrix or, faster, from the undamped modes by the
//! Rayleigh-functional iteration, and grouped into four modes.

use super::rayleigh::rayleigh_eigenpairs;
use super::ModalAnalysis;
use crate::error::{Error, Result};
use crate::model::SystemMatrices;
use crate::numerics::{cabs, max_num, Complex};
use nalgebra::{Matrix4, SMatrix, Vector4};

/// Eigenvalues smaller than this fraction of the largest are refined.
const REFINE_BELOW: f64 = 1e-2;

/// One exact damped mode of the coupled system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// Undamped-equivalent frequency |λ|, rad/s (for an overdamped pair √(λ₁λ₂)).
    pub omega_n_rad_s: f64,
    /// Damped natural frequency Im λ, rad/s (0 for an overdamped pair).
    pub omega_d_rad_s: f64,
    /// True damping ratio −Re λ / |λ| (for an overdamped pair −(λ₁+λ₂)/(2√(λ₁λ₂)) ≥ 1).
    pub zeta: f64,
}

/// Exact damped modes: the eight eigenvalues λ_k of the state-space form
/// `[0 I; −M⁻¹K −M⁻¹C]` (roots of det(K + λC + λ²M) = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct DampedModes {
    /// The eight eigenvalues λ_k, 1/s (Re λ < 0 for this passive system).
    pub eigenvalues: [Complex; 8],
    /// Four modes sorted by `omega_n_rad_s`.
    pub modes: [DampedMode; 4],
    /// Null vectors u_k of `Q(λ_k)` (`Q(λ_k) u_k = 0`, largest entry 1), in
    /// the order of `eigenvalues`, when they were computed
    /// ([`DampedModes::from_modal`]); `None` from the Schur path.
    pub vectors: Option<[Vector4<Complex>; 8]>,
}

impl DampedModes {
    /// Eigenvalues of the state matrix (real Schur form). These are accurate
    /// to ~ε·max|λ| absolutely, so eigenvalues much smaller than the largest
    /// (heavily overdamped modes, widely spread frequencies) are refined by
    /// Newton steps on det Q(λ), Q(λ) = K + λC + λ²M, which is evaluated
    /// accurately near them; for ordinary vehicles no refinement is needed.
    pub fn new(sys: &SystemMatrices) -> Result<Self> {
        let s = mass_scaled(sys);
        let a = SMatrix::<f64, 8, 8>::from_fn(|i, j| match (i < 4, j < 4) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(j - 4 == i)),
            (false, true) => -s.0[(i - 4, j)],
            (false, false) => -s.1[(i - 4, j - 4)],
        });
        let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)
            .ok_or_else(|| Error::numerical("damped modes", "Schur decomposition did not converge"))?;
        let ev = schur.complex_eigenvalues();
        let mut eigenvalues = [Complex::new(0.0, 0.0); 8];
        eigenvalues.copy_from_slice(ev.as_slice());
        let largest = eigenvalues.iter().map(|l| cabs(*l)).fold(0.0, max_num);
        for l in eigenvalues.iter_mut() {
            if cabs(*l) < REFINE_BELOW * largest {
                *l = super::quadratic::refine_quadratic_eigenvalue(sys, *l);
            }
        }
        if eigenvalues.iter().any(|l| !(l.re.is_finite() && l.im.is_finite()) || l.re >= 0.0) {
            return Err(Error::numerical("damped modes", "an eigenvalue is not stable and finite"));
        }
        // Canonical order (also makes the pole set independent of the solver's order).
        eigenvalues.sort_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()).then(a.im.total_cmp(&b.im)));
        let modes = pair_modes(&eigenvalues)?;
        Ok(DampedModes { eigenvalues, modes, vectors: None })
    }

    /// The same eigenvalues, with their null vectors, found from the
    /// undamped modes by a Rayleigh-functional iteration on `Q(λ)`, several
    /// times cheaper than the 8 × 8 Schur decomposition. Each modal pole
    /// (eq. 14's λ = −ζ_jω_j ± iω_j√(1 − ζ_j²)), corrected to second order in
    /// the off-diagonal modal damping ([`perturbed_start`]), starts
    /// `u ← Q(λ)⁻¹Q'(λ)u`, then λ ← the root of `uᵀQ(λ)u = 0` nearest λ
    /// (the symmetric problem's Rayleigh functional). The result is accepted
    /// only if every residual `‖Q(λ)u‖` is at rounding level and the eight
    /// eigenvalues (four and their conjugates, or both real roots of an
    /// overdamped mode) are distinct: eight distinct roots of the degree-8
    /// polynomial det Q are all of them. Otherwise [`DampedModes::new`] is used.
    ///
    /// [`perturbed_start`]: super::rayleigh::perturbed_start
    pub fn from_modal(sys: &SystemMatrices, modal: &ModalAnalysis) -> Result<Self> {
        match rayleigh_eigenpairs(sys, modal) {
            Some((eigenvalues, vectors)) => {
                let modes = pair_modes(&eigenvalues)?;
                Ok(DampedModes { eigenvalues, modes, vectors: Some(vectors) })
            }
            None => Self::new(sys),
        }
    }
}

/// `(M^{-1/2} K M^{-1/2}, M^{-1/2} C M^{-1/2})`.
fn mass_scaled(sys: &SystemMatrices) -> (Matrix4<f64>, Matrix4<f64>) {
    let d = sys.mass_diag.map(|m| 1.0 / m.sqrt());
    (
        Matrix4::from_fn(|i, j| sys.stiffness[(i, j)] * d[i] * d[j]),
        Matrix4::from_fn(|i, j| sys.damping[(i, j)] * d[i] * d[j]),
    )
}

/// Group eight eigenvalues into four modes: complex-conjugate pairs, then the
/// real eigenvalues two by two in order of magnitude (overdamped modes).
fn pair_modes(ev: &[Complex; 8]) -> Result<[DampedMode; 4]> {
    group_modes(ev).try_into().map_err(|_| Error::numerical("damped modes", "eigenvalues do not form four modes"))
}

/// The modes of any set of eigenvalues closed under conjugation, as
/// [`pair_modes`] groups them, sorted by `omega_n_rad_s`.
pub(super) fn group_modes(ev: &[Complex]) -> Vec<DampedMode> {
    let mut modes = Vec::with_capacity(ev.len() / 2);
    let mut reals = Vec::new();
    for l in ev {
        let tol = 1e-9 * cabs(*l);
        if l.im > tol {
            let n = cabs(*l);
            modes.push(DampedMode { omega_n_rad_s: n, omega_d_rad_s: l.im, zeta: -l.re / n });
        } else if l.im.abs() <= tol {
            reals.push(l.re);
        }
    }
    reals.sort_by(|a, b| b.total_cmp(a));
    for pair in reals.chunks(2) {
        if let [a, b] = pair {
            let n = (a * b).sqrt();
            modes.push(DampedMode { omega_n_rad_s: n, omega_d_rad_s: 0.0, zeta: -(a + b) / (2.0 * n) });
        }
    }
    modes.sort_by(|a, b| a.omega_n_rad_s.total_cmp(&b.omega_n_rad_s));
    modes
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::params::ParamValues;

    /// With damping scaled to zero the exact damped modes tend to the
    /// undamped ones, and with light proportional-like damping the true ζ
    /// approach the modal ζ of eq. (14).
    #[test]
    fn damped_modes_reduce_to_modal_for_light_damping() {
        let p = ParamValues::table1();
        let mut light = *p.as_array();
        light[crate::params::Param::Cs1.index()] *= 1e-3;
        light[crate::params::Param::Cs2.index()] *= 1e-3;
        let sys = SystemMatrices::new(&ParamValues::new(light).unwrap());
        let modal = ModalAnalysis::new(&sys).unwrap();
        let exact = DampedModes::new(&sys).unwrap();
        for j in 0..4 {
            let e = exact.modes[j];
            assert!((e.omega_n_rad_s - modal.omega_rad_s[j]).abs() < 1e-5 * modal.omega_rad_s[j]);
            assert!((e.zeta - modal.zeta[j]).abs() < 1e-3 * modal.zeta[j] + 1e-9, "{} vs {}", e.zeta, modal.zeta[j]);
        }
    }

    #[test]
    fn eigenvalues_are_roots_of_the_quadratic_problem() {
        let sys = SystemMatrices::new(&ParamValues::table1());
        let exact = DampedModes::new(&sys).unwrap();
        for l in exact.eigenvalues {
            let q = crate::modal::quadratic_matrix(&sys, l);
            // Smallest singular value relative to the largest: ~ machine precision.
            let sv = q.singular_values();
            assert!(sv.min() < 1e-12 * sv.max(), "{l}: {}", sv.min() / sv.max());
        }
    }
}
