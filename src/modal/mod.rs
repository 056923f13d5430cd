//! Modal analysis (paper eqs. 12–14) and the exact damped modes.
//!
//! Undamped modes come from the symmetric eigenproblem
//! `M^{-1/2} K M^{-1/2} ψ = ω² ψ` (M diagonal, so this is exact and stable);
//! `φ = M^{-1/2} ψ` are mass-normalised (`φᵀ M φ = 1`). Modal damping ratios
//! follow eq. (14) with the off-diagonal modal damping dropped, which is the
//! paper's decoupling assumption. The exact damped modes are the eigenvalues
//! of the first-order (state-space) form, without that assumption.
//!
//! Where natural frequencies come close, eq. (14)'s decoupling depends on
//! the arbitrary basis inside their eigenspace; [`cluster`] decides which
//! modes are kept coupled there and what ζ_j then means.
//!
//! The quadratic matrix `Q(λ) = K + λC + λ²M`, whose eigenvalues the damped
//! modes are, is formed here too, for them and for the exact method's
//! residues and receptance in [`crate::spectral`].

pub mod cluster; // close modes: the coupling measure ε, the clusters kept coupled, their ζ
mod damped; // the exact damped modes: Schur, or Rayleigh iteration from the modes
mod quadratic; // Q(λ) and its products with complex vectors, Newton refinement
mod rayleigh; // the Rayleigh-functional iteration for the damped modes

pub use cluster::{Coupling, Level};
pub use damped::{DampedMode, DampedModes};
pub(crate) use quadratic::{mass_mul, quadratic_matrix, rmul};

use crate::error::{Error, Result};
use crate::model::SystemMatrices;
use crate::numerics::{max_num, min_num};
use nalgebra::{Matrix4, SymmetricEigen, Vector4};

/// Largest accepted ratio ω_max²/ω_min² (relative accuracy of ω_min² ≈ 1e-16 × ratio).
pub const MAX_EIGEN_RATIO: f64 = 1e10;

/// Undamped modes with the paper's modal damping ratios.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Undamped natural frequencies ω_j, rad/s, ascending (eq. 13).
    pub omega_rad_s: [f64; 4],
    /// Mass-normalised mode shapes φ_j in `z = [x_s, θ, x_u1, x_u2]`,
    /// one per column, `Φᵀ M Φ = I`; sign chosen so the largest-magnitude
    /// entry of each column is positive.
    pub shapes: Matrix4<f64>,
    /// Modal damping ratios: eq. (14)'s ζ_j = φ_jᵀ C φ_j / (2 ω_j) (φᵀMφ = 1)
    /// wherever no cluster is coupled (then equal to `zeta_diagonal` bit for
    /// bit); with a coupled cluster the share-weighted ratios of
    /// [`Coupling::zeta`], which do not depend on the basis inside it.
    pub zeta: [f64; 4],
    /// Eq. (14) for the computed shapes, φ_jᵀ C φ_j / (2 ω_j): the ratios of
    /// the decoupled superposition (eq. 17). Inside a cluster of coincident
    /// frequencies they depend on the basis the eigen-solver returned.
    pub zeta_diagonal: [f64; 4],
    /// The coupled clusters of close modes, `None` when every gap's ε is
    /// below [`cluster::COUPLING_ONSET`] (the paper's decoupled method).
    /// Boxed: it is rare, and inline it would make every copy of the
    /// analysis five times larger.
    pub coupling: Option<Box<Coupling>>,
}

impl ModalAnalysis {
    /// Solve the undamped eigenproblem of `sys`.
    pub fn new(sys: &SystemMatrices) -> Result<Self> {
        let inv_sqrt_m = sys.mass_diag.map(|m| 1.0 / m.sqrt());
        let scaled = Matrix4::from_fn(|i, j| sys.stiffness[(i, j)] * inv_sqrt_m[i] * inv_sqrt_m[j]);
        let eig = SymmetricEigen::try_new(scaled, f64::EPSILON, 1000)
            .ok_or_else(|| Error::numerical("modal analysis", "symmetric eigen-solver did not converge"))?;
        // Eigenvalues are accurate to ~ε·λ_max absolutely, so ω₁² loses
        // relative accuracy as λ_max/λ_min grows; refuse beyond ~1e-6 relative.
        let (lmin, lmax) =
            eig.eigenvalues.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &l| (min_num(a, l), max_num(b, l)));
        if lmin > 0.0 && lmax / lmin > MAX_EIGEN_RATIO {
            return Err(Error::numerical(
                "modal analysis",
                format!("the highest and lowest natural frequencies differ by a factor {:.1e} (more than {:.0e}): the lowest cannot be computed accurately", (lmax / lmin).sqrt(), MAX_EIGEN_RATIO.sqrt()),
            ));
        }
        let mut order = [0usize, 1, 2, 3];
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let mut omega = [0.0; 4];
        let mut zeta = [0.0; 4];
        let mut c_diagonal = [0.0; 4];
        let mut omega2 = [0.0; 4];
        let mut shapes = Matrix4::zeros();
        for (j, &k) in order.iter().enumerate() {
            let lambda = eig.eigenvalues[k];
            if !(lambda.is_finite() && lambda > 0.0) {
                return Err(Error::numerical(
                    "modal analysis",
                    format!("eigenvalue ω² = {lambda:e} is not positive: the stiffness matrix is singular to working precision"),
                ));
            }
            let mut phi: Vector4<f64> = eig.eigenvectors.column(k).component_mul(&inv_sqrt_m);
            let imax = phi.iamax();
            if phi[imax] < 0.0 {
                phi = -phi;
            }
            omega[j] = lambda.sqrt();
            omega2[j] = lambda;
            c_diagonal[j] = phi.dot(&(sys.damping * phi));
            zeta[j] = c_diagonal[j] / (2.0 * omega[j]);
            shapes.set_column(j, &phi);
        }
        let coupling = if cluster::may_couple(&c_diagonal, &omega2) {
            Coupling::new(sys, &shapes, &omega, &zeta)?.map(Box::new)
        } else {
            None
        };
        let reported = coupling.as_ref().map_or(zeta, |c| c.zeta());
        Ok(ModalAnalysis { omega_rad_s: omega, shapes, zeta: reported, zeta_diagonal: zeta, coupling })
    }

    /// ε_g of the gaps between modes (1, 2), (2, 3), (3, 4)
    /// ([`cluster::gap_epsilon`]), computed whether or not any is coupled.
    pub fn gap_epsilon(&self, sys: &SystemMatrices) -> [f64; 3] {
        cluster::gap_epsilon(&(self.shapes.transpose() * sys.damping * self.shapes), &self.omega_rad_s)
    }

    /// Recompose the stiffness from the modes: `K = M Φ Ω² Φᵀ M`
    /// (since `Φᵀ M Φ = I` gives `Φ⁻¹ = Φᵀ M`). Tests compare it with [K].
    pub fn recompose_stiffness(&self, sys: &SystemMatrices) -> Matrix4<f64> {
        let m = sys.mass();
        let omega2 = Matrix4::from_diagonal(&Vector4::from(self.omega_rad_s.map(|w| w * w)));
        m * self.shapes * omega2 * self.shapes.transpose() * m
    }

    /// Largest relative eigen residual `‖Kφ_j − ω_j² M φ_j‖ / (‖K‖ ‖φ_j‖)`.
    pub fn residual(&self, sys: &SystemMatrices) -> f64 {
        let knorm = sys.stiffness.norm();
        (0..4)
            .map(|j| {
                let phi = self.shapes.column(j);
                let w2 = self.omega_rad_s[j] * self.omega_rad_s[j];
                (sys.stiffness * phi - (sys.mass_diag.component_mul(&phi)) * w2).norm() / (knorm * phi.norm())
            })
            .fold(0.0, f64::max)
    }

    /// Largest entry of `|Φᵀ M Φ − I|` (mass-orthonormality defect).
    pub fn orthonormality_error(&self, sys: &SystemMatrices) -> f64 {
        let g = self.shapes.transpose() * sys.mass() * self.shapes;
        (g - Matrix4::identity()).abs().max()
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::model::PaperMatrices;
    use crate::params::ParamValues;

    #[test]
    fn invariants_hold_for_the_mean_vehicle() {
        let sys = SystemMatrices::new(&ParamValues::table1());
        let m = ModalAnalysis::new(&sys).unwrap();
        assert!(m.residual(&sys) < 1e-13, "{}", m.residual(&sys));
        assert!(m.orthonormality_error(&sys) < 1e-13);
        let k = m.recompose_stiffness(&sys);
        assert!((k - sys.stiffness).abs().max() < 1e-10 * sys.stiffness.abs().max());
        assert!(m.omega_rad_s.windows(2).all(|w| w[0] < w[1]));
    }

    /// Table 2, row n = 0, to the four printed decimals.
    #[test]
    fn table2_deterministic_frequencies() {
        let m = ModalAnalysis::new(&SystemMatrices::new(&ParamValues::table1())).unwrap();
        let paper = [4.6806, 6.3951, 29.2741, 44.2143];
        for (w, p) in m.omega_rad_s.iter().zip(paper) {
            assert!((w - p).abs() < 0.5e-4, "{w} vs {p}");
        }
    }

    /// The non-symmetric eq. (8) has the same eigenvalues: ω² are the
    /// eigenvalues of M_paper⁻¹ K_paper.
    #[test]
    fn paper_form_gives_the_same_frequencies() {
        let p = ParamValues::table1();
        let m = ModalAnalysis::new(&SystemMatrices::new(&p)).unwrap();
        let pm = PaperMatrices::new(&p);
        let a = pm.mass.try_inverse().unwrap() * pm.stiffness;
        let mut w: Vec<f64> = a
            .complex_eigenvalues()
            .iter()
            .map(|c| {
                assert!(c.im.abs() < 1e-9 * c.re.abs());
                c.re.sqrt()
            })
            .collect();
        w.sort_by(f64::total_cmp);
        for (a, b) in w.iter().zip(m.omega_rad_s) {
            assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
        }
    }
}
