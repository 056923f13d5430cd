//! The quadratic matrix `Q(λ) = K + λC + λ²M` of the damped system
//! (complex symmetric, M diagonal), products of its parts with complex
//! vectors, and Newton refinement of its eigenvalues.

use crate::model::SystemMatrices;
use crate::numerics::{cabs, Complex};
use nalgebra::{Matrix4, Vector4};

/// The quadratic matrix `Q(λ) = K + λC + λ²M` (complex symmetric).
pub(crate) fn quadratic_matrix(sys: &SystemMatrices, lambda: Complex) -> Matrix4<Complex> {
    let l2 = lambda * lambda;
    Matrix4::from_fn(|i, j| {
        let m = if i == j { sys.mass_diag[i] } else { 0.0 };
        Complex::new(sys.stiffness[(i, j)], 0.0) + lambda * sys.damping[(i, j)] + l2 * m
    })
}

/// Newton refinement of an eigenvalue of the quadratic problem:
/// `λ ← λ − 1 / tr(Q(λ)⁻¹ Q'(λ))`, since `d ln det Q / dλ = tr(Q⁻¹ Q')` with
/// `Q' = C + 2λM`. Up to three steps; a step that does not reduce |det Q| is undone.
pub(super) fn refine_quadratic_eigenvalue(sys: &SystemMatrices, lambda0: Complex) -> Complex {
    let mut lambda = lambda0;
    let mut det = cabs(quadratic_matrix(sys, lambda).determinant());
    for _ in 0..3 {
        let q = quadratic_matrix(sys, lambda);
        let Some(qinv) = q.try_inverse() else { break };
        let dq = Matrix4::from_fn(|i, j| {
            let m = if i == j { sys.mass_diag[i] } else { 0.0 };
            Complex::new(sys.damping[(i, j)], 0.0) + lambda * (2.0 * m)
        });
        let tr = (qinv * dq).trace();
        if !(cabs(tr) > 0.0 && cabs(tr).is_finite()) {
            break;
        }
        let next = lambda - Complex::new(1.0, 0.0) / tr;
        let next_det = cabs(quadratic_matrix(sys, next).determinant());
        if next_det.is_finite() && next_det < det {
            lambda = next;
            det = next_det;
        } else {
            break;
        }
    }
    lambda
}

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
