//! The damped modes' eigenpairs by a Rayleigh-functional iteration on
//! `Q(λ) = K + λC + λ²M`, started from eq. (14)'s modal poles corrected by
//! perturbation in the off-diagonal modal damping, with the checks that
//! decide whether its result is used ([`DampedModes::from_modal`]).
//!
//! [`DampedModes::from_modal`]: super::DampedModes::from_modal

use super::quadratic::{mass_mul, quadratic_matrix, rmul};
use super::ModalAnalysis;
use crate::model::SystemMatrices;
use crate::numerics::{max_num, Complex};
use nalgebra::{Matrix4, Vector4};

/// Largest accepted relative residual `‖Q(λ)u‖ / ((‖K‖ + |λ|‖C‖ + |λ|²‖M‖)‖u‖)`.
const MAX_RAYLEIGH_RESIDUAL: f64 = 1e-12;
/// Smallest accepted separation of two eigenvalues, relative to the largest.
const MIN_RAYLEIGH_SEPARATION: f64 = 1e-6;

/// See [`DampedModes::from_modal`]; `None` when any check fails.
///
/// [`DampedModes::from_modal`]: super::DampedModes::from_modal
pub(super) fn rayleigh_eigenpairs(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
) -> Option<([Complex; 8], [Vector4<Complex>; 8])> {
    // Modal damping matrix C̃ = ΦᵀCΦ: its off-diagonal terms are what the
    // modal poles leave out; a perturbation step in them starts each
    // iteration closer (one step fewer).
    let ct = modal.shapes.transpose() * sys.damping * modal.shapes;
    let mut pairs: Vec<(Complex, Vector4<Complex>)> = Vec::with_capacity(8);
    for j in 0..4 {
        let (w, z) = (modal.omega_rad_s[j], modal.zeta_diagonal[j]);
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
pub(super) fn perturbed_start(
    modal: &ModalAnalysis,
    ct: &Matrix4<f64>,
    j: usize,
    l0: Complex,
) -> (Complex, Vector4<Complex>) {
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
///
/// [`DampedModes::from_modal`]: super::DampedModes::from_modal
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
        let q = quadratic_matrix(sys, lambda);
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

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::modal::DampedModes;
    use crate::params::ParamValues;

    /// The perturbation start is an order of magnitude closer to the exact
    /// eigenvalue than the modal pole (Table 1 vehicle, all four modes).
    #[test]
    fn perturbed_start_improves_on_the_modal_pole() {
        let sys = SystemMatrices::new(&ParamValues::table1());
        let modal = ModalAnalysis::new(&sys).unwrap();
        let exact = DampedModes::new(&sys).unwrap();
        let ct = modal.shapes.transpose() * sys.damping * modal.shapes;
        for j in 0..4 {
            let (w, z) = (modal.omega_rad_s[j], modal.zeta_diagonal[j]);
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
                let r = crate::modal::quadratic_matrix(&sys, a) * vector;
                let qn = sys.stiffness.norm() + a.norm() * sys.damping.norm() + a.norm_sqr() * sys.mass_diag.norm();
                assert!(r.norm() <= 1e-12 * qn * vector.norm(), "scale {scale}: residual {}", r.norm() / qn);
            }
            for j in 0..4 {
                assert!((fast.modes[j].zeta - schur.modes[j].zeta).abs() <= 1e-10 * schur.modes[j].zeta);
            }
        }
    }
}
