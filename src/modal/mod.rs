//! Modal analysis (paper eqs. 12–14) and the exact damped modes.
//!
//! Undamped modes come from the symmetric eigenproblem
//! `M^{-1/2} K M^{-1/2} ψ = ω² ψ` (M diagonal, so this is exact and stable);
//! `φ = M^{-1/2} ψ` are mass-normalised (`φᵀ M φ = 1`). Modal damping ratios
//! follow eq. (14) with the off-diagonal modal damping dropped, which is the
//! paper's decoupling assumption. The exact damped modes are the eigenvalues
//! of the first-order (state-space) form, without that assumption.

use crate::error::{Error, Result};
use crate::model::SystemMatrices;
use crate::numerics::{cabs, max_num, min_num, Complex};
use nalgebra::{Matrix4, SMatrix, SymmetricEigen, Vector4};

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
    /// Modal damping ratios ζ_j = φ_jᵀ C φ_j / (2 ω_j) (eq. 14, φᵀMφ = 1).
    pub zeta: [f64; 4],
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
            zeta[j] = phi.dot(&(sys.damping * phi)) / (2.0 * omega[j]);
            shapes.set_column(j, &phi);
        }
        Ok(ModalAnalysis { omega_rad_s: omega, shapes, zeta })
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
                *l = crate::numerics::refine_quadratic_eigenvalue(sys, *l);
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

/// Largest accepted relative residual `‖Q(λ)u‖ / ((‖K‖ + |λ|‖C‖ + |λ|²‖M‖)‖u‖)`.
const MAX_RAYLEIGH_RESIDUAL: f64 = 1e-12;
/// Smallest accepted separation of two eigenvalues, relative to the largest.
const MIN_RAYLEIGH_SEPARATION: f64 = 1e-6;

/// See [`DampedModes::from_modal`]; `None` when any check fails.
fn rayleigh_eigenpairs(sys: &SystemMatrices, modal: &ModalAnalysis) -> Option<([Complex; 8], [Vector4<Complex>; 8])> {
    // Modal damping matrix C̃ = ΦᵀCΦ: its off-diagonal terms are what the
    // modal poles leave out; a perturbation step in them starts each
    // iteration closer (one step fewer).
    let ct = modal.shapes.transpose() * sys.damping * modal.shapes;
    let mut pairs: Vec<(Complex, Vector4<Complex>)> = Vec::with_capacity(8);
    for j in 0..4 {
        let (w, z) = (modal.omega_rad_s[j], modal.zeta[j]);
        if z < 1.0 {
            let (l0, u0) = perturbed_start(modal, &ct, j, Complex::new(-z * w, w * (1.0 - z * z).sqrt()));
            let (l, u) = rayleigh_iteration(sys, l0, u0)?;
            pairs.push((l, u));
            pairs.push((l.conj(), u.map(|x| x.conj())));
        } else {
            let r = (z * z - 1.0).sqrt();
            for l0 in [-w * (z + r), -w / (z + r)] {
                let (l0, u0) = perturbed_start(modal, &ct, j, Complex::new(l0, 0.0));
                pairs.push(rayleigh_iteration(sys, l0, u0)?);
            }
        }
    }
    let scale2 = pairs.iter().map(|(l, _)| l.norm_sqr()).fold(0.0, max_num);
    for a in 0..8 {
        if !(pairs[a].0.re < 0.0 && pairs[a].0.im.is_finite()) {
            return None;
        }
        for b in a + 1..8 {
            if !((pairs[a].0 - pairs[b].0).norm_sqr() >= MIN_RAYLEIGH_SEPARATION * MIN_RAYLEIGH_SEPARATION * scale2) {
                return None;
            }
        }
    }
    // Canonical order, as DampedModes::new.
    pairs.sort_by(|a, b| a.0.norm_sqr().total_cmp(&b.0.norm_sqr()).then(a.0.im.total_cmp(&b.0.im)));
    Some((std::array::from_fn(|k| pairs[k].0), std::array::from_fn(|k| pairs[k].1)))
}

/// Second-order perturbation of the modal pole `λ⁰` of mode j by the modal
/// damping's off-diagonal terms. In modal coordinates the problem is
/// `(λ²I + λC̃ + Ω²)η = 0`; with `D_l(λ) = λ² + λc̃_ll + ω_l²` and
/// `η = e_j + Σ_{l≠j} ε_l e_l`: `ε_l ≈ −λc̃_lj/D_l(λ)` and
/// `λ ≈ λ⁰ + Σ_{l≠j} (λ⁰c̃_jl)²/D_l(λ⁰) / D_j'(λ⁰)`. Returns (λ, Φη).
fn perturbed_start(modal: &ModalAnalysis, ct: &Matrix4<f64>, j: usize, l0: Complex) -> (Complex, Vector4<Complex>) {
    let d = |l: usize, lam: Complex| lam * lam + lam * ct[(l, l)] + modal.omega_rad_s[l] * modal.omega_rad_s[l];
    let mut shift = Complex::new(0.0, 0.0);
    for l in (0..4).filter(|&l| l != j) {
        let t = l0 * ct[(j, l)];
        shift += t * t / d(l, l0);
    }
    let lam = l0 + shift / (l0 * 2.0 + ct[(j, j)]);
    let phi = |l: usize| -> Vector4<Complex> { modal.shapes.column(l).map(|x| Complex::new(x, 0.0)) };
    let mut u = phi(j);
    for l in (0..4).filter(|&l| l != j) {
        let eps = -(lam * ct[(l, j)]) / d(l, lam);
        u += phi(l) * eps;
    }
    if lam.re.is_finite() && lam.im.is_finite() && u.iter().all(|x| x.re.is_finite() && x.im.is_finite()) {
        (lam, u)
    } else {
        (l0, phi(j))
    }
}

/// One eigenpair of `Q(λ) = K + λC + λ²M` from a nearby start (see
/// [`DampedModes::from_modal`]); `None` if it does not converge to a
/// rounding-level residual within a few steps.
fn rayleigh_iteration(
    sys: &SystemMatrices,
    lambda0: Complex,
    u0: Vector4<Complex>,
) -> Option<(Complex, Vector4<Complex>)> {
    let (mut lambda, mut u) = (lambda0, u0);
    // K u, C u and M u of the current u: for the next step's right-hand side,
    // the Rayleigh quadratic and the final residual.
    let products = |u: &Vector4<Complex>| (rmul(&sys.stiffness, u), rmul(&sys.damping, u), mass_mul(sys, u));
    let (mut ku, mut cu, mut mu) = products(&u);
    for _ in 0..MAX_RAYLEIGH_STEPS {
        let q = crate::numerics::quadratic_matrix(sys, lambda);
        let Some(next) = crate::numerics::solve4(&q, &(cu + mu * (2.0 * lambda))) else { break };
        let big =
            next.iter().fold(Complex::new(0.0, 0.0), |acc, x| if x.norm_sqr() > acc.norm_sqr() { *x } else { acc });
        if !(big.norm_sqr() > 0.0 && big.norm_sqr().is_finite()) {
            break; // Q(λ) singular to working precision: λ is as good as it gets
        }
        u = next / big;
        (ku, cu, mu) = products(&u);
        // uᵀQ(λ)u = a λ² + b λ + c (transposes, not conjugates).
        let (a, b, c) = (u.dot(&mu), u.dot(&cu), u.dot(&ku));
        let d = crate::numerics::csqrt(b * b - a * c * 4.0);
        let r1 = if (-b + d).norm_sqr() >= (-b - d).norm_sqr() { (-b + d) / (a * 2.0) } else { (-b - d) / (a * 2.0) };
        let r2 = c / (a * r1);
        let next_lambda = if (r1 - lambda).norm_sqr() <= (r2 - lambda).norm_sqr() { r1 } else { r2 };
        let step = (next_lambda - lambda).norm_sqr();
        lambda = next_lambda;
        // The iteration converges at least quadratically, so after a step of
        // 1e-9 relative the error is at rounding level; the residual check
        // below verifies it.
        if step <= 1e-18 * lambda.norm_sqr() {
            break;
        }
    }
    let l = lambda.norm_sqr().sqrt();
    let scale = sys.stiffness.norm() + l * sys.damping.norm() + l * l * sys.mass_diag.norm();
    let residual = ku + cu * lambda + mu * (lambda * lambda);
    (residual.norm() <= MAX_RAYLEIGH_RESIDUAL * scale * u.norm() && lambda.re.is_finite() && lambda.im.is_finite())
        .then_some((lambda, u))
}

/// Largest number of Rayleigh steps (two, rarely three, suffice from the perturbed start).
const MAX_RAYLEIGH_STEPS: usize = 8;

/// `M u` for the diagonal mass matrix and complex `u`.
#[inline]
pub(crate) fn mass_mul(sys: &SystemMatrices, u: &Vector4<Complex>) -> Vector4<Complex> {
    u.component_mul(&sys.mass_diag.map(|m| Complex::new(m, 0.0)))
}

/// `A u` for real `A` and complex `u`, as two real products.
#[inline]
pub(crate) fn rmul(a: &Matrix4<f64>, u: &Vector4<Complex>) -> Vector4<Complex> {
    let re = a * u.map(|x| x.re);
    let im = a * u.map(|x| x.im);
    Vector4::from_fn(|i, _| Complex::new(re[i], im[i]))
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
    let mut modes = Vec::with_capacity(4);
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
    modes.try_into().map_err(|_| Error::numerical("damped modes", "eigenvalues do not form four modes"))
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
            let q = crate::numerics::quadratic_matrix(&sys, l);
            // Smallest singular value relative to the largest: ~ machine precision.
            let sv = q.singular_values();
            assert!(sv.min() < 1e-12 * sv.max(), "{l}: {}", sv.min() / sv.max());
        }
    }

    /// The perturbation start is an order of magnitude closer to the exact
    /// eigenvalue than the modal pole (Table 1 vehicle, all four modes).
    #[test]
    fn perturbed_start_improves_on_the_modal_pole() {
        let sys = SystemMatrices::new(&ParamValues::table1());
        let modal = ModalAnalysis::new(&sys).unwrap();
        let exact = DampedModes::new(&sys).unwrap();
        let ct = modal.shapes.transpose() * sys.damping * modal.shapes;
        for j in 0..4 {
            let (w, z) = (modal.omega_rad_s[j], modal.zeta[j]);
            let l0 = Complex::new(-z * w, w * (1.0 - z * z).sqrt());
            let nearest = |l: Complex| exact.eigenvalues.iter().map(|e| (e - l).norm()).fold(f64::INFINITY, f64::min);
            let (l1, _) = perturbed_start(&modal, &ct, j, l0);
            assert!(nearest(l1) < 0.1 * nearest(l0), "mode {j}: {} vs {}", nearest(l1), nearest(l0));
        }
    }

    /// The Rayleigh-functional eigenpairs equal the Schur eigenvalues, have
    /// rounding-level residuals, and are used (not the fallback) for light,
    /// typical and heavy suspension damping. At 40× the dampers the modal
    /// poles are too far from the exact ones, several iterations converge to
    /// the same root, and the distinctness check must hand over to Schur.
    #[test]
    fn rayleigh_eigenpairs_equal_schur() {
        use crate::params::Param;
        let p = ParamValues::table1();
        for scale in [1e-3, 0.3, 1.0, 5.0, 40.0] {
            let q = p.with(Param::Cs1, p.get(Param::Cs1) * scale).unwrap();
            let q = q.with(Param::Cs2, p.get(Param::Cs2) * scale * 0.8).unwrap();
            let sys = SystemMatrices::new(&q);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let schur = DampedModes::new(&sys).unwrap();
            let fast = DampedModes::from_modal(&sys, &modal).unwrap();
            if scale > 10.0 {
                assert!(fast.vectors.is_none(), "scale {scale}: expected the Schur fallback");
                assert_eq!(fast, schur);
                continue;
            }
            let vectors = fast.vectors.expect("Rayleigh path taken");
            let big = schur.eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
            for (k, vector) in vectors.iter().enumerate() {
                let (a, b) = (fast.eigenvalues[k], schur.eigenvalues[k]);
                assert!((a - b).norm() <= 1e-11 * big, "scale {scale}, λ_{k}: {a} vs {b}");
                let r = crate::numerics::quadratic_matrix(&sys, a) * vector;
                let qn = sys.stiffness.norm() + a.norm() * sys.damping.norm() + a.norm_sqr() * sys.mass_diag.norm();
                assert!(r.norm() <= 1e-12 * qn * vector.norm(), "scale {scale}: residual {}", r.norm() / qn);
            }
            for j in 0..4 {
                assert!((fast.modes[j].zeta - schur.modes[j].zeta).abs() <= 1e-10 * schur.modes[j].zeta);
            }
        }
    }
}
