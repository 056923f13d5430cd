//! The four-degree-of-freedom half car of the paper's section 2.
//!
//! Two coordinate sets are used:
//! - the paper's `X = [x_s1, x_u1, x_s2, x_u2]` (body at the front and rear
//!   suspension points, front and rear wheel), in which eq. (8) writes
//!   non-symmetric [M], [C], [K];
//! - the equivalent symmetric form in `z = [x_s, θ, x_u1, x_u2]` (body bounce
//!   at the centre of gravity in m, pitch in rad, wheels in m), related by the
//!   constraints (5), (6): `x_s1 = x_s + l1·θ`, `x_s2 = x_s − l2·θ`. There the
//!   mass matrix is diagonal and [K], [C] are symmetric, which the modal
//!   analysis needs (see the reading notes of the paper).

use crate::params::{Param, ParamValues};
use nalgebra::{Matrix4, Vector4};

/// Index of body bounce `x_s` in `z`.
pub const Z_BOUNCE: usize = 0;
/// Index of pitch `θ` in `z`.
pub const Z_PITCH: usize = 1;
/// Index of the front wheel `x_u1` in `z`.
pub const Z_FRONT_WHEEL: usize = 2;
/// Index of the rear wheel `x_u2` in `z`.
pub const Z_REAR_WHEEL: usize = 3;

/// Mass, damping and stiffness of the half car in symmetric coordinates `z`,
/// with the road forcing. Equations of motion:
/// `M z̈ + C ż + K z = Σ_i f_i x_ri` (eqs. 1–4 in `z`).
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMatrices {
    /// Diagonal of [M]: `[m_s (kg), I_s (kg m²), m_u1 (kg), m_u2 (kg)]`.
    pub mass_diag: Vector4<f64>,
    /// Damping [C] (N s/m, N s, N m s/rad), symmetric.
    pub damping: Matrix4<f64>,
    /// Stiffness [K] (N/m, N, N m/rad), symmetric positive definite.
    pub stiffness: Matrix4<f64>,
    /// Force per unit road displacement under wheel i: `f_1 = k_t1 e_3`,
    /// `f_2 = k_t2 e_4` (the non-zero entries of {P} in eq. 8), N/m.
    pub road_force: [Vector4<f64>; 2],
}

impl SystemMatrices {
    /// Assemble [M], [C], [K] in `z` coordinates from the potential energy
    /// `V = ½k_s1(x_s + l1θ − x_u1)² + ½k_s2(x_s − l2θ − x_u2)² + ½k_t1(x_u1 − x_r1)² + ½k_t2(x_u2 − x_r2)²`
    /// and the analogous dissipation function.
    pub fn new(p: &ParamValues) -> Self {
        let l1 = p.get(Param::L1);
        let l2 = p.get(Param::L2);
        let kt1 = p.get(Param::Kt1);
        let kt2 = p.get(Param::Kt2);
        let suspension = |a: f64, b: f64, t1: f64, t2: f64| {
            Matrix4::new(
                a + b,
                a * l1 - b * l2,
                -a,
                -b,
                a * l1 - b * l2,
                a * l1 * l1 + b * l2 * l2,
                -a * l1,
                b * l2,
                -a,
                -a * l1,
                a + t1,
                0.0,
                -b,
                b * l2,
                0.0,
                b + t2,
            )
        };
        SystemMatrices {
            mass_diag: Vector4::new(p.get(Param::Ms), p.get(Param::Is), p.get(Param::Mu1), p.get(Param::Mu2)),
            damping: suspension(p.get(Param::Cs1), p.get(Param::Cs2), 0.0, 0.0),
            stiffness: suspension(p.get(Param::Ks1), p.get(Param::Ks2), kt1, kt2),
            road_force: [Vector4::new(0.0, 0.0, kt1, 0.0), Vector4::new(0.0, 0.0, 0.0, kt2)],
        }
    }

    /// [M] as a full matrix.
    pub fn mass(&self) -> Matrix4<f64> {
        Matrix4::from_diagonal(&self.mass_diag)
    }
}

/// The paper's eq. (8) matrices in `X = [x_s1, x_u1, x_s2, x_u2]`, exactly as
/// printed (rows 1–2 are the force and moment equations (1), (2), so the
/// matrices are not symmetric).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperMatrices {
    /// [M] of eq. (8).
    pub mass: Matrix4<f64>,
    /// [C] of eq. (8).
    pub damping: Matrix4<f64>,
    /// [K] of eq. (8).
    pub stiffness: Matrix4<f64>,
}

impl PaperMatrices {
    /// Build eq. (8) for a parameter set.
    pub fn new(p: &ParamValues) -> Self {
        let (ms, is, mu1, mu2) = (p.get(Param::Ms), p.get(Param::Is), p.get(Param::Mu1), p.get(Param::Mu2));
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        let l = l1 + l2;
        let coupling = |a: f64, b: f64, t1: f64, t2: f64| {
            Matrix4::new(a, -a, b, -b, l1 * a, -l1 * a, -l2 * b, l2 * b, -a, a + t1, 0.0, 0.0, 0.0, 0.0, -b, b + t2)
        };
        PaperMatrices {
            mass: Matrix4::new(
                l2 * ms / l,
                0.0,
                l1 * ms / l,
                0.0,
                is / l,
                0.0,
                -is / l,
                0.0,
                0.0,
                mu1,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                mu2,
            ),
            damping: coupling(p.get(Param::Cs1), p.get(Param::Cs2), 0.0, 0.0),
            stiffness: coupling(p.get(Param::Ks1), p.get(Param::Ks2), p.get(Param::Kt1), p.get(Param::Kt2)),
        }
    }
}

/// Map a vector in `z = [x_s, θ, x_u1, x_u2]` to the paper's
/// `X = [x_s1, x_u1, x_s2, x_u2]` by the constraints (5), (6).
pub fn z_to_paper(z: &Vector4<f64>, l1: f64, l2: f64) -> Vector4<f64> {
    Vector4::new(z[0] + l1 * z[1], z[2], z[0] - l2 * z[1], z[3])
}

/// Inverse of [`z_to_paper`]: `x_s = (l2 x_s1 + l1 x_s2)/l` (5), `θ = (x_s1 − x_s2)/l` (6).
pub fn paper_to_z(x: &Vector4<f64>, l1: f64, l2: f64) -> Vector4<f64> {
    let l = l1 + l2;
    Vector4::new((l2 * x[0] + l1 * x[2]) / l, (x[0] - x[2]) / l, x[1], x[3])
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn symmetric_form_is_symmetric_and_positive_definite() {
        let s = SystemMatrices::new(&ParamValues::table1());
        assert_eq!(s.stiffness, s.stiffness.transpose());
        assert_eq!(s.damping, s.damping.transpose());
        assert!(s.stiffness.cholesky().is_some());
    }

    #[test]
    fn coordinate_maps_are_inverse() {
        let z = Vector4::new(0.1, -0.02, 0.3, 0.4);
        let back = paper_to_z(&z_to_paper(&z, 1.271, 1.716), 1.271, 1.716);
        assert!((back - z).norm() < 1e-15);
    }

    /// The paper's eq. (8) is the symmetric form seen through the constraint
    /// map T (X = T z): rows 1–2 of eq. (8) are eqs. (1), (2), i.e. the
    /// z-equations for bounce and pitch, so `K_paper · T = K_z` row by row
    /// (and likewise for [C] and [M]).
    #[test]
    fn paper_matrices_are_the_symmetric_form_in_other_coordinates() {
        let p = ParamValues::table1();
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        let s = SystemMatrices::new(&p);
        let pm = PaperMatrices::new(&p);
        // T: columns are images of unit z vectors.
        let mut t = Matrix4::zeros();
        for j in 0..4 {
            let mut e = Vector4::zeros();
            e[j] = 1.0;
            t.set_column(j, &z_to_paper(&e, l1, l2));
        }
        // Eq. (8) row 1 is eq. (1) with m_s x_s'' = m_s (l2 x_s1'' + l1 x_s2'')/l;
        // row 2 is eq. (2) with I_s θ'' = I_s (x_s1'' − x_s2'')/l; rows 3–4 the wheels.
        for (paper, sym) in [(pm.stiffness, s.stiffness), (pm.damping, s.damping), (pm.mass, s.mass())] {
            let lhs = paper * t;
            let scale = sym.abs().max();
            for j in 0..4 {
                assert!((lhs[(0, j)] - sym[(0, j)]).abs() <= 1e-12 * scale, "bounce row");
                assert!((lhs[(1, j)] - sym[(1, j)]).abs() <= 1e-12 * scale, "pitch row");
                assert!((lhs[(2, j)] - sym[(2, j)]).abs() <= 1e-12 * scale, "front wheel row");
                assert!((lhs[(3, j)] - sym[(3, j)]).abs() <= 1e-12 * scale, "rear wheel row");
            }
        }
    }
}
