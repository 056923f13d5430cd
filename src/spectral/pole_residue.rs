//! The pole–residue form `z(ω) = Σ_k R_ik/(ω − q_k)` of the response to a
//! unit road displacement under wheel i, for the modal superposition of
//! eq. (17) (two poles per mode, eq. 14's damping) and for the exact
//! receptance (the eight eigenvalues of `Q(λ) = K + λC + λ²M`), with the
//! static response `K⁻¹ f_i`.

use super::{CVec4, I};
use crate::error::{Error, Result};
use crate::modal::{DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::{max_num, min_num, Complex};
use nalgebra::{Matrix3, Matrix4, Vector4};

/// Pole–residue form of the response `z(ω)` to a unit road displacement under
/// wheel i: `z(ω) = Σ_k R_ik/(ω − q_k)`, plus its static value `z(0) = K⁻¹ f_i`.
#[derive(Debug, Clone)]
pub struct PoleResidue {
    /// Poles q_k in the ω-plane (Im q_k > 0), rad/s.
    pub poles: [Complex; 8],
    pub(super) residues: Residues,
    pub(super) static_z: [Vector4<f64>; 2],
}

/// The residues `R_ik`, in the factored form each method produces them in.
/// The per-sample closed forms use the factors directly, so the 16 residue
/// vectors are only assembled ([`PoleResidue::residue`]) for the adjugate
/// path's integrals ([`pole_basis_integrals`]), [`PoleResidue::transfer`] and
/// the tests.
///
/// [`pole_basis_integrals`]: super::integrals::pole_basis_integrals
// Built once per sample on the stack, never stored in bulk: boxing the
// larger variants (wasm32's usize makes them differ more) would allocate per sample.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub(super) enum Residues {
    /// Modal (eq. 17's superposition).
    Modal(ModalResidues),
    /// Exact, from the damped modes' vectors (rank one).
    RankOne(RankOne),
    /// Exact, from the adjugate of `Q(λ_k)` (Schur eigenvalues without vectors).
    Full([[CVec4; 8]; 2]),
}

/// Modal residues `R_{i,2j} = −φ_j a_ij/(q_j⁺ − q_j⁻)`, `R_{i,2j+1} = +φ_j a_ij/(q_j⁺ − q_j⁻)`.
#[derive(Debug, Clone)]
pub(super) struct ModalResidues {
    /// Mode shapes φ_j (columns).
    pub(super) shapes: Matrix4<f64>,
    /// `a_ij = φ_j·f_i`, the modal load of mode j per unit road displacement
    /// under wheel i (f_i has one non-zero entry, k_ti at index 2 + i).
    pub(super) a: [[f64; 4]; 2],
    /// `1/(q_j⁺ − q_j⁻)`.
    pub(super) inv_split: [Complex; 4],
}

/// `R_ik = u_k ξ_ik`: the residue of `Q(s)⁻¹` at a simple eigenvalue is
/// `u_k u_kᵀ/(u_kᵀQ'(λ_k)u_k)` (Q symmetric), so every output's weight is
/// `(c·u_k)` times a factor that does not depend on the output.
#[derive(Debug, Clone)]
pub(super) struct RankOne {
    pub(super) u: [CVec4; 8],
    pub(super) xi: [[Complex; 8]; 2],
    /// `(k, k')` with `λ_k' = λ̄_k` and `u_k' = ū_k` exactly, when all eight
    /// eigenvalues come in such pairs (no overdamped mode): then `c·u_k' =
    /// conj(c·u_k)` for every output and the forms need only four weights.
    pub(super) pairs: Option<[(usize, usize); 4]>,
}

impl PoleResidue {
    /// Modal form: each mode's `H_j = −1/((ω − q_j⁺)(ω − q_j⁻))` has poles
    /// `q_j^± = iζ_jω_j ± ω_j√(1−ζ_j²)` (both on the imaginary axis when ζ_j > 1),
    /// residues `∓1/(q_j⁺ − q_j⁻)`.
    pub fn modal(sys: &SystemMatrices, modal: &ModalAnalysis) -> Result<Self> {
        let mut poles = [Complex::new(0.0, 0.0); 8];
        let mut inv_split = [Complex::new(0.0, 0.0); 4];
        for j in 0..4 {
            let (w, z) = (modal.omega_rad_s[j], modal.zeta_diagonal[j]);
            let (qp, qm) = if z < 1.0 {
                let wd = w * (1.0 - z * z).sqrt();
                (Complex::new(wd, z * w), Complex::new(-wd, z * w))
            } else {
                // ω(ζ − √(ζ²−1)) written as ω/(ζ + √(ζ²−1)) to avoid cancellation.
                let r = (z * z - 1.0).sqrt();
                (Complex::new(0.0, w * (z + r)), Complex::new(0.0, w / (z + r)))
            };
            poles[2 * j] = qp;
            poles[2 * j + 1] = qm;
            inv_split[j] = Complex::new(1.0, 0.0) / (qp - qm);
        }
        let a = std::array::from_fn(|i| std::array::from_fn(|j| modal.shapes[(2 + i, j)] * sys.road_force[i][2 + i]));
        let residues = Residues::Modal(ModalResidues { shapes: modal.shapes, a, inv_split });
        Ok(PoleResidue { poles, residues, static_z: static_response(sys)? })
    }

    /// Exact form: with λ_k the eigenvalues of `Q(λ) = K + λC + λ²M`,
    /// `Q(s)⁻¹ = Σ_k adj Q(λ_k) / (det M · Π_{l≠k}(λ_k − λ_l)) / (s − λ_k)`;
    /// at `s = iω`, `1/(iω − λ_k) = −i/(ω − q_k)` with `q_k = −iλ_k`.
    ///
    /// When `damped` carries the null vectors u_k, the residues come from the
    /// rank-one form instead: `Q(s)⁻¹ ≈ u_k u_kᵀ/((s − λ_k) u_kᵀQ'(λ_k)u_k)`
    /// near λ_k, `Q' = C + 2λM`, so `R_ik = −i u_k (u_k·f_i)/(u_kᵀQ'(λ_k)u_k)`.
    pub fn exact(sys: &SystemMatrices, damped: &DampedModes) -> Result<Self> {
        let lam = damped.eigenvalues;
        if let Some(u) = &damped.vectors {
            let mut poles = [Complex::new(0.0, 0.0); 8];
            let mut xi = [[Complex::new(0.0, 0.0); 8]; 2];
            for k in 0..8 {
                poles[k] = -I * lam[k];
                let uk = &u[k];
                let dq_u = crate::modal::rmul(&sys.damping, uk) + crate::modal::mass_mul(sys, uk) * (2.0 * lam[k]);
                let norm = uk.dot(&dq_u);
                for (i, f) in sys.road_force.iter().enumerate() {
                    xi[i][k] = -I * uk[2 + i] * f[2 + i] / norm; // f_i = k_ti e_{2+i}
                }
            }
            let pairs = conjugate_pairs(&lam, u);
            return Ok(PoleResidue {
                poles,
                residues: Residues::RankOne(RankOne { u: *u, xi, pairs }),
                static_z: static_response(sys)?,
            });
        }
        let det_m: f64 = sys.mass_diag.iter().product();
        let mut poles = [Complex::new(0.0, 0.0); 8];
        let mut residues = [[CVec4::zeros(); 8]; 2];
        for k in 0..8 {
            poles[k] = -I * lam[k];
            let mut den = Complex::new(det_m, 0.0);
            for (l, ll) in lam.iter().enumerate() {
                if l != k {
                    den *= lam[k] - ll;
                }
            }
            let q = crate::modal::quadratic_matrix(sys, lam[k]);
            for (i, f) in sys.road_force.iter().enumerate() {
                let w = 2 + i; // the only non-zero entry of f_i
                let col = adjugate_column(&q, w) * Complex::new(f[w], 0.0);
                residues[i][k] = col * (-I / den);
            }
        }
        Ok(PoleResidue { poles, residues: Residues::Full(residues), static_z: static_response(sys)? })
    }

    /// Residue vector `R_ik` (wheel `i`, pole `k`).
    pub fn residue(&self, i: usize, k: usize) -> CVec4 {
        match &self.residues {
            Residues::Modal(m) => {
                let j = k / 2;
                let r = if k.is_multiple_of(2) { -m.inv_split[j] } else { m.inv_split[j] } * m.a[i][j];
                m.shapes.column(j).map(|x| r * x)
            }
            Residues::RankOne(r) => r.u[k] * r.xi[i][k],
            Residues::Full(res) => res[i][k],
        }
    }

    /// Smallest separation, relative to the largest pole magnitude, of the
    /// poles whose closeness the residues divide by: for the modal form the
    /// two poles of each mode (the residues carry 1/(q_j⁺ − q_j⁻); poles of
    /// different modes may coincide, the Gram matrix's denominators
    /// q_k − q̄_l stay ≥ Im q_k + Im q_l), for the exact forms every pair.
    pub fn min_relative_separation(&self) -> f64 {
        // Squared moduli (no hypot in this per-sample check).
        let scale2 = self.poles.iter().map(|q| q.norm_sqr()).fold(0.0, max_num);
        let mut sep2 = f64::INFINITY;
        if let Residues::Modal(_) = self.residues {
            for j in 0..4 {
                sep2 = min_num(sep2, (self.poles[2 * j] - self.poles[2 * j + 1]).norm_sqr());
            }
        } else {
            for k in 0..8 {
                for l in k + 1..8 {
                    sep2 = min_num(sep2, (self.poles[k] - self.poles[l]).norm_sqr());
                }
            }
        }
        (sep2 / scale2).sqrt()
    }

    /// `z(ω)` for a unit road displacement under wheel `i` (0 front, 1 rear).
    pub fn transfer(&self, i: usize, omega_rad_s: f64) -> CVec4 {
        let mut z = CVec4::zeros();
        for k in 0..8 {
            z += self.residue(i, k) / (Complex::new(omega_rad_s, 0.0) - self.poles[k]);
        }
        z
    }
}

/// The pairing of [`RankOne::pairs`], or `None` if some eigenpair has no
/// exactly conjugate partner (a real eigenvalue of an overdamped mode).
fn conjugate_pairs(lam: &[Complex; 8], u: &[CVec4; 8]) -> Option<[(usize, usize); 4]> {
    let mut pairs = [(0, 0); 4];
    let mut n = 0;
    for k in 0..8 {
        if lam[k].im > 0.0 {
            let m = (0..8).find(|&m| lam[m] == lam[k].conj() && u[m] == u[k].map(|x| x.conj()))?;
            *pairs.get_mut(n)? = (k, m);
            n += 1;
        }
    }
    (n == 4).then_some(pairs)
}

/// `K⁻¹ f_i`: static response to unit road displacement under each wheel.
fn static_response(sys: &SystemMatrices) -> Result<[Vector4<f64>; 2]> {
    let chol = sys
        .stiffness
        .cholesky()
        .ok_or_else(|| Error::numerical("static response", "stiffness matrix is not positive definite"))?;
    Ok([chol.solve(&sys.road_force[0]), chol.solve(&sys.road_force[1])])
}

/// Column `w` of the adjugate of a complex symmetric 4×4 matrix:
/// `adj(Q)[r][w] = (−1)^{r+w} det(Q without row w and column r)`.
fn adjugate_column(q: &nalgebra::Matrix4<Complex>, w: usize) -> CVec4 {
    let mut out = CVec4::zeros();
    // The three indices other than `k`, without allocating.
    let others = |k: usize| -> [usize; 3] {
        let mut o = [0; 3];
        for (slot, x) in o.iter_mut().zip((0..4).filter(|&x| x != k)) {
            *slot = x;
        }
        o
    };
    let rows = others(w);
    for r in 0..4 {
        let cols = others(r);
        let minor = Matrix3::from_fn(|a, b| q[(rows[a], cols[b])]);
        let sign = if (r + w).is_multiple_of(2) { 1.0 } else { -1.0 };
        out[r] = minor.determinant() * sign;
    }
    out
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::params::ParamValues;
    use crate::spectral::{direct_transfer, Method};

    fn mean() -> ParamValues {
        ParamValues::table1()
    }

    /// The pole–residue forms reproduce the directly evaluated transfer functions.
    #[test]
    fn pole_residue_matches_direct_evaluation() {
        let sys = SystemMatrices::new(&mean());
        let modal = ModalAnalysis::new(&sys).unwrap();
        let exact = PoleResidue::exact(&sys, &DampedModes::new(&sys).unwrap()).unwrap();
        let rank_one = PoleResidue::exact(&sys, &DampedModes::from_modal(&sys, &modal).unwrap()).unwrap();
        assert!(matches!(exact.residues, Residues::Full(_)) && matches!(rank_one.residues, Residues::RankOne(_)));
        let modal_pr = PoleResidue::modal(&sys, &modal).unwrap();
        for &w in &[0.3, 4.7, 6.4, 20.0, 29.3, 44.2, 300.0] {
            for i in 0..2 {
                for (pr, m) in [(&exact, Method::Exact), (&rank_one, Method::Exact), (&modal_pr, Method::Modal)] {
                    let a = pr.transfer(i, w);
                    let b = direct_transfer(&sys, &modal, m, i, w);
                    assert!((a - b).norm() < 1e-10 * b.norm(), "{m:?} ω={w} i={i}: {a} vs {b}");
                }
            }
        }
    }

    /// Static gains: the body follows the road at ω → 0 and tyre and
    /// suspension deflections vanish, so their mean squares converge.
    #[test]
    fn static_limits() {
        let sys = SystemMatrices::new(&mean());
        let z = static_response(&sys).unwrap();
        let l = 1.271 + 1.716;
        assert!((z[0][0] - 1.716 / l).abs() < 1e-12 && (z[1][0] - 1.271 / l).abs() < 1e-12);
        assert!((z[0][2] - 1.0).abs() < 1e-12 && z[0][3].abs() < 1e-12);
    }
}
