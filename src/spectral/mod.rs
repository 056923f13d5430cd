//! Random response to the road: response PSDs (eqs. 16–17) and mean squares
//! over a band (eqs. 18–21), by two methods.
//!
//! - [`Method::Modal`]: the paper's modal superposition, receptance
//!   `Σ_j φ_j φ_jᵀ H_j(ω)` with `H_j = 1/(ω_j² − ω² + 2iζ_jω_jω)` (eq. 17)
//!   and the decoupled modal damping of eq. (14).
//! - [`Method::Exact`]: the direct receptance `(K − ω²M + iωC)⁻¹`, no
//!   damping approximation.
//!
//! Both transfer functions are rational in ω. Written in pole–residue form
//! `T(ω) = d + Σ_k r_k/(ω − q_k)` (eight poles q_k in the upper half plane),
//! the band integral of `|T(ω)|² S(ω)` has a closed form in complex
//! logarithms (partial fractions), exact up to rounding. Where two poles
//! nearly coincide (critical damping, repeated modes) the partial fractions
//! lose accuracy and an adaptive Gauss–Kronrod quadrature of the directly
//! evaluated PSD is used instead.

use crate::error::{Error, Result};
use crate::modal::{DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::{adaptive_gk15, max_num, min_num, Complex};
use crate::params::{Param, ParamValues};
use crate::road::{Band, Road};
use nalgebra::{Matrix3, Matrix4, Vector4};
use serde::{Deserialize, Serialize};

/// How the response is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Modal superposition with decoupled modal damping (the paper).
    #[default]
    Modal,
    /// Direct frequency response, exact damping.
    Exact,
}

impl Method {
    /// Config name (`"modal"`, `"exact"`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Modal => "modal",
            Method::Exact => "exact",
        }
    }

    /// Parse a config name.
    pub fn from_name(s: &str) -> Option<Method> {
        match s {
            "modal" => Some(Method::Modal),
            "exact" => Some(Method::Exact),
            _ => None,
        }
    }
}

/// Number of mean-square responses.
pub const N_RESPONSES: usize = 12;

/// A mean-square response quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Response {
    /// Body bounce at the centre of gravity x_s (eq. 20), m².
    Body,
    /// Body pitch θ (eq. 21), rad².
    Pitch,
    /// Front wheel x_u1, m².
    FrontWheel,
    /// Rear wheel x_u2, m².
    RearWheel,
    /// Front suspension deflection x_s1 − x_u1 (rattle space), m².
    FrontSuspension,
    /// Rear suspension deflection x_s2 − x_u2, m².
    RearSuspension,
    /// Front tyre deflection x_u1 − x_r1, m².
    FrontTyre,
    /// Rear tyre deflection x_u2 − x_r2, m².
    RearTyre,
    /// Front dynamic tyre load k_t1 (x_u1 − x_r1), N².
    FrontTyreLoad,
    /// Rear dynamic tyre load k_t2 (x_u2 − x_r2), N².
    RearTyreLoad,
    /// Body vertical acceleration ẍ_s at the centre of gravity, (m/s²)².
    BodyAccel,
    /// Body pitch acceleration θ̈, (rad/s²)².
    PitchAccel,
}

/// Static description of a response, for tables and plots.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ResponseInfo {
    /// Output name (`body`, `front_tyre_load`, …).
    pub key: &'static str,
    /// Plain-language meaning.
    pub label: &'static str,
    /// Unit of the mean square.
    pub unit: &'static str,
}

/// How a response is formed from `z`, the road and frequency:
/// `y = c·z + d·x_r` (displacement type) or `ÿ` of `c·z` (acceleration type).
struct OutputMap {
    c: Vector4<f64>,
    d: [f64; 2],
    acceleration: bool,
    /// `Some((base, factor))` when this mean square is exactly `factor` times
    /// another's (tyre load = k_t² · tyre deflection), computed that way.
    derived_from: Option<(usize, f64)>,
}

/// Fill the derived mean squares from their base responses.
fn fill_derived(ms: &mut [f64; N_RESPONSES], maps: &[OutputMap; N_RESPONSES]) {
    for (k, m) in maps.iter().enumerate() {
        if let Some((base, factor)) = m.derived_from {
            ms[k] = factor * ms[base];
        }
    }
}

impl Response {
    /// All responses, in output order (the declaration order, so `r as usize`
    /// is the index in this array).
    pub const ALL: [Response; N_RESPONSES] = [
        Response::Body,
        Response::Pitch,
        Response::FrontWheel,
        Response::RearWheel,
        Response::FrontSuspension,
        Response::RearSuspension,
        Response::FrontTyre,
        Response::RearTyre,
        Response::FrontTyreLoad,
        Response::RearTyreLoad,
        Response::BodyAccel,
        Response::PitchAccel,
    ];

    /// Key, meaning and unit.
    pub fn info(self) -> ResponseInfo {
        let (key, label, unit) = match self {
            Response::Body => ("body", "body bounce x_s at the CG", "m²"),
            Response::Pitch => ("pitch", "body pitch angle θ", "rad²"),
            Response::FrontWheel => ("front_wheel", "front wheel x_u1", "m²"),
            Response::RearWheel => ("rear_wheel", "rear wheel x_u2", "m²"),
            Response::FrontSuspension => ("front_suspension", "front suspension deflection x_s1 − x_u1", "m²"),
            Response::RearSuspension => ("rear_suspension", "rear suspension deflection x_s2 − x_u2", "m²"),
            Response::FrontTyre => ("front_tyre", "front tyre deflection x_u1 − x_r1", "m²"),
            Response::RearTyre => ("rear_tyre", "rear tyre deflection x_u2 − x_r2", "m²"),
            Response::FrontTyreLoad => ("front_tyre_load", "front dynamic tyre load k_t1(x_u1 − x_r1)", "N²"),
            Response::RearTyreLoad => ("rear_tyre_load", "rear dynamic tyre load k_t2(x_u2 − x_r2)", "N²"),
            Response::BodyAccel => ("body_accel", "body vertical acceleration at the CG", "(m/s²)²"),
            Response::PitchAccel => ("pitch_accel", "body pitch acceleration", "(rad/s²)²"),
        };
        ResponseInfo { key, label, unit }
    }

    fn map(self, p: &ParamValues) -> OutputMap {
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        let (kt1, kt2) = (p.get(Param::Kt1), p.get(Param::Kt2));
        let v = Vector4::new;
        let (c, d, acceleration) = match self {
            Response::Body => (v(1.0, 0.0, 0.0, 0.0), [0.0, 0.0], false),
            Response::Pitch => (v(0.0, 1.0, 0.0, 0.0), [0.0, 0.0], false),
            Response::FrontWheel => (v(0.0, 0.0, 1.0, 0.0), [0.0, 0.0], false),
            Response::RearWheel => (v(0.0, 0.0, 0.0, 1.0), [0.0, 0.0], false),
            Response::FrontSuspension => (v(1.0, l1, -1.0, 0.0), [0.0, 0.0], false),
            Response::RearSuspension => (v(1.0, -l2, 0.0, -1.0), [0.0, 0.0], false),
            Response::FrontTyre => (v(0.0, 0.0, 1.0, 0.0), [-1.0, 0.0], false),
            Response::RearTyre => (v(0.0, 0.0, 0.0, 1.0), [0.0, -1.0], false),
            Response::FrontTyreLoad => (v(0.0, 0.0, kt1, 0.0), [-kt1, 0.0], false),
            Response::RearTyreLoad => (v(0.0, 0.0, 0.0, kt2), [0.0, -kt2], false),
            Response::BodyAccel => (v(1.0, 0.0, 0.0, 0.0), [0.0, 0.0], true),
            Response::PitchAccel => (v(0.0, 1.0, 0.0, 0.0), [0.0, 0.0], true),
        };
        let derived_from = match self {
            Response::FrontTyreLoad => Some((Response::FrontTyre as usize, kt1 * kt1)),
            Response::RearTyreLoad => Some((Response::RearTyre as usize, kt2 * kt2)),
            _ => None,
        };
        OutputMap { c, d, acceleration, derived_from }
    }
}

type CVec4 = Vector4<Complex>;

const I: Complex = Complex::new(0.0, 1.0);

/// Pole–residue form of the response `z(ω)` to a unit road displacement under
/// wheel i: `z(ω) = Σ_k R_ik/(ω − q_k)`, plus its static value `z(0) = K⁻¹ f_i`.
#[derive(Debug, Clone)]
pub struct PoleResidue {
    /// Poles q_k in the ω-plane (Im q_k > 0), rad/s.
    pub poles: [Complex; 8],
    residues: Residues,
    static_z: [Vector4<f64>; 2],
}

/// The residues `R_ik`, in the factored form each method produces them in.
/// The per-sample closed forms use the factors directly, so the 16 residue
/// vectors are only assembled ([`PoleResidue::residue`]) for the adjugate
/// path's integrals ([`pole_basis_integrals`]), [`PoleResidue::transfer`] and
/// the tests.
// Built once per sample on the stack, never stored in bulk: boxing the
// larger variants (wasm32's usize makes them differ more) would allocate per sample.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Residues {
    /// Modal (eq. 17's superposition).
    Modal(ModalResidues),
    /// Exact, from the damped modes' vectors (rank one).
    RankOne(RankOne),
    /// Exact, from the adjugate of `Q(λ_k)` (Schur eigenvalues without vectors).
    Full([[CVec4; 8]; 2]),
}

/// Modal residues `R_{i,2j} = −φ_j a_ij/(q_j⁺ − q_j⁻)`, `R_{i,2j+1} = +φ_j a_ij/(q_j⁺ − q_j⁻)`.
#[derive(Debug, Clone)]
struct ModalResidues {
    /// Mode shapes φ_j (columns).
    shapes: Matrix4<f64>,
    /// `a_ij = φ_j·f_i`, the modal load of mode j per unit road displacement
    /// under wheel i (f_i has one non-zero entry, k_ti at index 2 + i).
    a: [[f64; 4]; 2],
    /// `1/(q_j⁺ − q_j⁻)`.
    inv_split: [Complex; 4],
}

/// `R_ik = u_k ξ_ik`: the residue of `Q(s)⁻¹` at a simple eigenvalue is
/// `u_k u_kᵀ/(u_kᵀQ'(λ_k)u_k)` (Q symmetric), so every output's weight is
/// `(c·u_k)` times a factor that does not depend on the output.
#[derive(Debug, Clone)]
struct RankOne {
    u: [CVec4; 8],
    xi: [[Complex; 8]; 2],
    /// `(k, k')` with `λ_k' = λ̄_k` and `u_k' = ū_k` exactly, when all eight
    /// eigenvalues come in such pairs (no overdamped mode): then `c·u_k' =
    /// conj(c·u_k)` for every output and the forms need only four weights.
    pairs: Option<[(usize, usize); 4]>,
}

impl PoleResidue {
    /// Modal form: each mode's `H_j = −1/((ω − q_j⁺)(ω − q_j⁻))` has poles
    /// `q_j^± = iζ_jω_j ± ω_j√(1−ζ_j²)` (both on the imaginary axis when ζ_j > 1),
    /// residues `∓1/(q_j⁺ − q_j⁻)`.
    pub fn modal(sys: &SystemMatrices, modal: &ModalAnalysis) -> Result<Self> {
        let mut poles = [Complex::new(0.0, 0.0); 8];
        let mut inv_split = [Complex::new(0.0, 0.0); 4];
        for j in 0..4 {
            let (w, z) = (modal.omega_rad_s[j], modal.zeta[j]);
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
            let q = crate::numerics::quadratic_matrix(sys, lam[k]);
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
struct BandKernel {
    /// `1/a − 1/b` = ∫ dω/ω².
    inv_diff: f64,
    /// `√(1/a − 1/b)` = ‖1/ω‖ on [a, b], for the cancellation bounds.
    inv_norm: f64,
    /// `(conj L_k − ln(b/a)) / conj q_k` = ∫ dω / (ω (ω − q̄_k)).
    v: [Complex; 8],
    /// `(L_k − conj L_l)/(q_k − q̄_l)` = ∫ dω / ((ω − q_k)(ω − q̄_l)), Hermitian:
    /// the Gram matrix of the functions 1/(ω − q_k) on [a, b].
    w: [[Complex; 8]; 8],
    /// `√W_kk`, the L² norms of 1/(ω − q_k) on [a, b].
    norms: [f64; 8],
}

impl BandKernel {
    fn new(poles: &[Complex; 8], band: &Band) -> Self {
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
    fn integrate_with_bound(&self, g0: Complex, s: &[Complex; 8]) -> (f64, f64) {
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

/// The modal method's band integrals in the modal basis. Each modal output is
/// `G(ω) = γ/(iω) + Σ_j β_j E_j(ω)` with real coefficients
/// `β_j = (c·φ_j)(φ_j·f_i)` and `γ = c·z_static + d_i`, and one basis function per
/// mode, `E_j = (H_j(ω) − H_j(0))/(iω)` (displacement type, `T/(iω)`) or
/// `iωH_j(ω)` (acceleration type). The real Gram matrices
/// `Γ_jl = Re ∫ E_j Ē_l dω` are the same for every output and both wheels, so
/// they are formed once per vehicle from the 8 × 8 pole Gram matrix; each
/// output's integral is then a 4 × 4 real quadratic form
/// ([`modal_basis_integrals`]) instead of two 8 × 8 complex Hermitian ones.
/// Same integrals, same cancellation bound as [`BandKernel::integrate_with_bound`].
struct ModalGram {
    /// `Γ` for the displacement and the acceleration basis.
    gram: [[[f64; 4]; 4]; 2],
    /// `x_j = Re ∫ Ē_j(ω)/(iω) dω = Im Σ_{p∈j} σ̄_p v_p`: the cross term with γ
    /// (displacement basis).
    cross: [f64; 4],
    /// `B_j = Σ_{p∈j} |σ_p| ‖1/(ω − q_p)‖`: the norm bound of each basis function, per kind.
    bounds: [[f64; 4]; 2],
}

impl ModalGram {
    /// `poles` and `inv_split` are [`PoleResidue::modal`]'s (mode j's poles
    /// at 2j and 2j + 1).
    fn new(poles: &[Complex; 8], inv_split: &[Complex; 4], kernel: &BandKernel) -> Self {
        // Partial-fraction coefficients σ_p of E_j: H_j's residues ∓1/(q⁺ − q⁻)
        // times −i/q_p (displacement) or i q_p (acceleration).
        let mut sigma = [[Complex::new(0.0, 0.0); 8]; 2];
        for (j, &inv) in inv_split.iter().enumerate() {
            for (p, rho) in [(2 * j, -inv), (2 * j + 1, inv)] {
                sigma[0][p] = rho * (-I / poles[p]);
                sigma[1][p] = rho * (I * poles[p]);
            }
        }
        let mut gram = [[[0.0; 4]; 4]; 2];
        let mut bounds = [[0.0; 4]; 2];
        for kind in 0..2 {
            let s = &sigma[kind];
            for j in 0..4 {
                // The symmetric fill writes Γ_jl and Γ_lj: an index loop says it plainly.
                #[allow(clippy::needless_range_loop)]
                for l in j..4 {
                    let mut g = 0.0;
                    for p in [2 * j, 2 * j + 1] {
                        for q in [2 * l, 2 * l + 1] {
                            g += (s[p] * s[q].conj() * kernel.w[p][q]).re;
                        }
                    }
                    gram[kind][j][l] = g;
                    gram[kind][l][j] = g;
                }
                bounds[kind][j] = s[2 * j].norm_sqr().sqrt() * kernel.norms[2 * j]
                    + s[2 * j + 1].norm_sqr().sqrt() * kernel.norms[2 * j + 1];
            }
        }
        let cross = std::array::from_fn(|j| {
            (sigma[0][2 * j].conj() * kernel.v[2 * j] + sigma[0][2 * j + 1].conj() * kernel.v[2 * j + 1]).im
        });
        ModalGram { gram, cross, bounds }
    }
}

/// Pole separation below which the partial fractions are not trusted.
const MIN_POLE_SEPARATION: f64 = 1e-4;
/// Largest accepted ratio of the terms' norm bound to the closed-form result
/// (rounding amplification); beyond it the quadrature is used. With ε ≈ 1e-16
/// this keeps the closed form's rounding error near 1e-10 relative.
const MAX_CANCELLATION: f64 = 1e5;
/// Smallest modal damping ratio accepted for response analysis: an undamped
/// mode's resonance makes the mean squares diverge (∝ 1/ζ).
pub const MIN_MODAL_ZETA: f64 = 1e-4;
/// Largest modal damping ratio accepted: beyond it (a damper locking the
/// suspension) the two poles of a mode differ by 4ζ² and the partial
/// fractions lose accuracy; no road vehicle comes near.
pub const MAX_MODAL_ZETA: f64 = 50.0;
/// Relative tolerance of the fallback quadrature.
const QUADRATURE_TOL: f64 = 1e-10;

/// Everything computed for one vehicle.
#[derive(Debug, Clone)]
pub struct ResponseAnalysis {
    /// Undamped modes and modal damping (eqs. 12–14).
    pub modal: ModalAnalysis,
    /// Exact damped modes (computed for [`Method::Exact`], or on request).
    pub damped: Option<DampedModes>,
    /// Mean squares in [`Response::ALL`] order (eqs. 18–21 and beyond).
    pub mean_square: [f64; N_RESPONSES],
    /// True when the band integrals fell back to adaptive quadrature.
    pub used_quadrature: bool,
}

impl ResponseAnalysis {
    /// Modal analysis and mean-square responses of one vehicle.
    pub fn new(p: &ParamValues, road: &Road, band: &Band, method: Method) -> Result<Self> {
        Self::with_options(p, road, band, method, method == Method::Exact)
    }

    /// As [`ResponseAnalysis::new`], optionally computing the exact damped
    /// modes for the modal method too.
    pub fn with_options(p: &ParamValues, road: &Road, band: &Band, method: Method, damped_modes: bool) -> Result<Self> {
        let sys = SystemMatrices::new(p);
        let modal = ModalAnalysis::new(&sys)?;
        if let Some(j) = modal.zeta.iter().position(|z| !(*z >= MIN_MODAL_ZETA)) {
            return Err(Error::numerical(
                "mean squares",
                format!("mode {} is practically undamped (ζ = {:.1e} < {MIN_MODAL_ZETA:e}): its resonance makes the mean squares arbitrarily large", j + 1, modal.zeta[j]),
            ));
        }
        if let Some(j) = modal.zeta.iter().position(|z| *z > MAX_MODAL_ZETA) {
            return Err(Error::numerical(
                "mean squares",
                format!("mode {} is overdamped {:.1e}-fold (ζ > {MAX_MODAL_ZETA}): its poles spread too far apart to be resolved accurately", j + 1, modal.zeta[j]),
            ));
        }
        let damped =
            if damped_modes || method == Method::Exact { Some(DampedModes::from_modal(&sys, &modal)?) } else { None };
        let pr = match method {
            Method::Modal => PoleResidue::modal(&sys, &modal)?,
            Method::Exact => PoleResidue::exact(&sys, damped.as_ref().expect("computed above"))?,
        };
        let maps = Response::ALL.map(|r| r.map(p));
        let scale = 2.0 * road.velocity_psd();
        let mut mean_square = [0.0; N_RESPONSES];
        let mut ok = pr.min_relative_separation() >= MIN_POLE_SEPARATION;
        if ok {
            let kernel = BandKernel::new(&pr.poles, band);
            // The integral form follows the form the residues came in.
            let (ms, worst) = match &pr.residues {
                Residues::Modal(m) => modal_basis_integrals(&pr, m, &kernel, &maps),
                Residues::RankOne(r) => rank_one_integrals(&pr, r, &kernel, &maps),
                Residues::Full(_) => pole_basis_integrals(&pr, &kernel, &maps),
            };
            mean_square = ms.map(|x| scale * x);
            fill_derived(&mut mean_square, &maps);
            ok = mean_square.iter().all(|x| x.is_finite() && *x > 0.0) && worst <= MAX_CANCELLATION;
        }
        let used_quadrature = !ok;
        if !ok {
            mean_square = quadrature_mean_squares(&sys, &modal, &pr, &maps, band, method);
            for (x, r) in mean_square.iter_mut().zip(Response::ALL) {
                *x *= scale;
                if !(x.is_finite() && *x >= 0.0) {
                    return Err(Error::numerical(
                        format!("mean square of {}", r.info().key),
                        "the band integral is not finite",
                    ));
                }
            }
        }
        Ok(ResponseAnalysis { modal, damped, mean_square, used_quadrature })
    }
}

/// `(value, cancellation bound)` of every independent output's band integral
/// (derived ones left 0), and the largest ratio bound / value among them.
fn each_output(
    maps: &[OutputMap; N_RESPONSES],
    mut integral: impl FnMut(&OutputMap) -> (f64, f64),
) -> ([f64; N_RESPONSES], f64) {
    let mut out = [0.0; N_RESPONSES];
    let mut worst = 0.0f64;
    for (o, map) in out.iter_mut().zip(maps) {
        if map.derived_from.is_some() {
            continue;
        }
        let (value, bound) = integral(map);
        worst = max_num(worst, bound / value);
        *o = value;
    }
    (out, worst)
}

/// `γ_i = c·z_static,i + d_i`, the static gain of a displacement output per
/// wheel (the coefficient of 1/(iω)); 0 for acceleration outputs.
fn static_gains(pr: &PoleResidue, map: &OutputMap) -> [f64; 2] {
    if map.acceleration {
        [0.0; 2]
    } else {
        std::array::from_fn(|i| map.c.dot(&pr.static_z[i]) + map.d[i])
    }
}

/// Band integrals `∫ Σ_i |G_i|² dω` of the independent outputs (derived ones
/// left 0) by [`ModalGram`] (modal method only), and the largest cancellation
/// ratio (bound / value) among them. With `β_ij = (c·φ_j) a_ij`,
/// `a_ij = φ_j·f_i`, the sum over both wheels is one 4 × 4 form per output:
/// `Σ_i β_iᵀΓβ_i = Σ_jl (c·φ_j)(c·φ_l) Γ_jl Σ_i a_ij a_il`.
fn modal_basis_integrals(
    pr: &PoleResidue,
    m: &ModalResidues,
    kernel: &BandKernel,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let gram = ModalGram::new(&pr.poles, &m.inv_split, kernel);
    let a = &m.a;
    // Γ_jl Σ_i a_ij a_il per kind, upper triangle with the off-diagonal doubled.
    let mut summed = [[[0.0; 4]; 4]; 2];
    for (kind, g) in gram.gram.iter().enumerate() {
        for j in 0..4 {
            for l in j..4 {
                let w = if l == j { 1.0 } else { 2.0 };
                summed[kind][j][l] = w * g[j][l] * (a[0][j] * a[0][l] + a[1][j] * a[1][l]);
            }
        }
    }
    each_output(maps, |map| {
        let kind = usize::from(map.acceleration);
        let c_phi: [f64; 4] = std::array::from_fn(|j| map.c.dot(&m.shapes.column(j)));
        let sg = &summed[kind];
        let mut sum = 0.0;
        for j in 0..4 {
            let mut row = 0.0;
            for l in j..4 {
                row += sg[j][l] * c_phi[l];
            }
            sum += c_phi[j] * row;
        }
        let gamma = static_gains(pr, map);
        if !map.acceleration {
            let mut cross = 0.0;
            for j in 0..4 {
                cross += c_phi[j] * gram.cross[j] * (gamma[0] * a[0][j] + gamma[1] * a[1][j]);
            }
            sum += (gamma[0] * gamma[0] + gamma[1] * gamma[1]) * kernel.inv_diff + 2.0 * cross;
        }
        let mut bound = 0.0;
        for i in 0..2 {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for j in 0..4 {
                b += (c_phi[j] * a[i][j]).abs() * gram.bounds[kind][j];
            }
            bound += b * b;
        }
        (sum, bound)
    })
}

/// As [`pole_basis_integrals`], with rank-one residues `R_ik = u_k ξ_ik`
/// ([`RankOne`]): every weight is `s_ik = y_k ξ_ik κ_k` with `y_k = c·u_k` and
/// the kind's pole factor κ_k (−i/q_k or i q_k), so the sum over both wheels is
/// one Hermitian form `Re Σ y_k ȳ_m H_km` with
/// `H_km = W_km κ_k κ̄_m Σ_i ξ_ik ξ̄_im`, formed once per vehicle: one 8 × 8
/// form per output instead of one per (output, wheel).
fn rank_one_integrals(
    pr: &PoleResidue,
    r: &RankOne,
    kernel: &BandKernel,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let kappa: [[Complex; 8]; 2] = [pr.poles.map(|q| -I / q), pr.poles.map(|q| I * q)];
    let mut h = [[[Complex::new(0.0, 0.0); 8]; 8]; 2];
    // t_ik = |ξ_ik κ_k| ‖1/(ω − q_k)‖ for the bound; e_ik = −i conj(ξ_ik κ_k) v_k for the static cross term.
    let mut t = [[[0.0; 8]; 2]; 2];
    let mut e = [[Complex::new(0.0, 0.0); 8]; 2];
    for kind in 0..2 {
        let g: [[Complex; 8]; 2] = std::array::from_fn(|i| std::array::from_fn(|k| r.xi[i][k] * kappa[kind][k]));
        for k in 0..8 {
            for m in k..8 {
                let x = kernel.w[k][m] * (g[0][k] * g[0][m].conj() + g[1][k] * g[1][m].conj());
                h[kind][k][m] = x;
                h[kind][m][k] = x.conj();
            }
            for i in 0..2 {
                t[kind][i][k] = g[i][k].norm_sqr().sqrt() * kernel.norms[k];
                if kind == 0 {
                    e[i][k] = -I * g[i][k].conj() * kernel.v[k];
                }
            }
        }
    }
    if let Some(pairs) = r.pairs {
        return paired_integrals(pr, r, &pairs, &h, &t, &e, kernel, maps);
    }
    each_output(maps, |map| {
        let kind = usize::from(map.acceleration);
        let y: [Complex; 8] = std::array::from_fn(|k| rdot(&map.c, &r.u[k]));
        let hk = &h[kind];
        let mut quad = 0.0;
        for k in 0..8 {
            quad += y[k].norm_sqr() * hk[k][k].re;
            let mut row = Complex::new(0.0, 0.0);
            for m in k + 1..8 {
                row += y[m].conj() * hk[k][m];
            }
            quad += 2.0 * (y[k] * row).re;
        }
        let gamma = static_gains(pr, map);
        let mut sum = quad;
        if !map.acceleration {
            let mut cross = Complex::new(0.0, 0.0);
            for k in 0..8 {
                cross += y[k].conj() * (e[0][k] * gamma[0] + e[1][k] * gamma[1]);
            }
            sum += (gamma[0] * gamma[0] + gamma[1] * gamma[1]) * kernel.inv_diff + 2.0 * cross.re;
        }
        let ynorm: [f64; 8] = y.map(|x| x.norm_sqr().sqrt());
        let mut bound = 0.0;
        for i in 0..2 {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for k in 0..8 {
                b += ynorm[k] * t[kind][i][k];
            }
            bound += b * b;
        }
        (sum, bound)
    })
}

/// [`rank_one_integrals`] when the eigenpairs come in conjugate pairs
/// `(k, k')`: with `y_k' = ȳ_k`, `Re Σ_km y_k ȳ_m H_km` over the eight poles is
/// `Re Σ_ab (y_a ȳ_b E_ab + y_a y_b F_ab)` over the four pairs, with
/// `E_ab = H_{k_a k_b} + conj H_{k'_a k'_b}` (Hermitian) and
/// `F_ab = H_{k_a k'_b} + conj H_{k'_a k_b}` (symmetric): two 4 × 4 forms per
/// output instead of one 8 × 8, and four weights `y` instead of eight.
#[allow(clippy::too_many_arguments)]
fn paired_integrals(
    pr: &PoleResidue,
    r: &RankOne,
    pairs: &[(usize, usize); 4],
    h: &[[[Complex; 8]; 8]; 2],
    t: &[[[f64; 8]; 2]; 2],
    e: &[[Complex; 8]; 2],
    kernel: &BandKernel,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let zero = Complex::new(0.0, 0.0);
    let mut ef = [[[(zero, zero); 4]; 4]; 2];
    let mut tp = [[[0.0; 4]; 2]; 2];
    for kind in 0..2 {
        let hk = &h[kind];
        for (a, &(ka, ka2)) in pairs.iter().enumerate() {
            for (b, &(kb, kb2)) in pairs.iter().enumerate().skip(a) {
                let w = if a == b { 1.0 } else { 2.0 }; // off-diagonal terms of the symmetric sums, twice
                ef[kind][a][b] = ((hk[ka][kb] + hk[ka2][kb2].conj()) * w, (hk[ka][kb2] + hk[ka2][kb].conj()) * w);
            }
            for i in 0..2 {
                tp[kind][i][a] = t[kind][i][ka] + t[kind][i][ka2];
            }
        }
    }
    each_output(maps, |map| {
        let kind = usize::from(map.acceleration);
        let y: [Complex; 4] = std::array::from_fn(|a| rdot(&map.c, &r.u[pairs[a].0]));
        let mut quad = 0.0;
        for a in 0..4 {
            let (mut herm, mut symm) = (zero, zero);
            for b in a..4 {
                let (eab, fab) = ef[kind][a][b];
                herm += y[b].conj() * eab;
                symm += y[b] * fab;
            }
            quad += (y[a] * (herm + symm)).re;
        }
        let gamma = static_gains(pr, map);
        let mut sum = quad;
        if !map.acceleration {
            let mut cross = zero;
            for (a, &(ka, ka2)) in pairs.iter().enumerate() {
                cross += y[a].conj() * (e[0][ka] * gamma[0] + e[1][ka] * gamma[1])
                    + y[a] * (e[0][ka2] * gamma[0] + e[1][ka2] * gamma[1]);
            }
            sum += (gamma[0] * gamma[0] + gamma[1] * gamma[1]) * kernel.inv_diff + 2.0 * cross.re;
        }
        let mut bound = 0.0;
        for i in 0..2 {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for a in 0..4 {
                b += y[a].norm_sqr().sqrt() * tp[kind][i][a];
            }
            bound += b * b;
        }
        (sum, bound)
    })
}

/// The band integrals for any pole–residue form: one 8 × 8 Hermitian form per
/// (output, wheel). Used by the exact method when its residues come from the
/// adjugate (the Schur fallback), and by the tests as the reference for the
/// faster forms above.
fn pole_basis_integrals(
    pr: &PoleResidue,
    kernel: &BandKernel,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let scaled = ScaledResidues::new(pr);
    each_output(maps, |map| {
        let (mut sum, mut bound) = (0.0, 0.0);
        for i in 0..2 {
            let (g0, s) = weights(pr, &scaled, map, i);
            let (v, b) = kernel.integrate_with_bound(g0, &s);
            sum += v;
            bound += b;
        }
        (sum, bound)
    })
}

/// Partial-fraction weights of `G(ω)` for one output and input:
/// displacement type `G = T/(iω) = g₀/ω + Σ s_k/(ω − q_k)` with `g₀ = T(0)/i`,
/// `s_k = r_k/(i q_k)`; acceleration type `G = iωT = Σ (i q_k r_k)/(ω − q_k)`
/// (the constant `iΣr_k` vanishes because `T = O(ω⁻²)`).
fn weights(pr: &PoleResidue, scaled: &ScaledResidues, map: &OutputMap, i: usize) -> (Complex, [Complex; 8]) {
    let vectors = if map.acceleration { &scaled.acceleration[i] } else { &scaled.displacement[i] };
    let s = std::array::from_fn(|k| rdot(&map.c, &vectors[k]));
    let g0 = if map.acceleration { Complex::new(0.0, 0.0) } else { -I * static_gains(pr, map)[i] };
    (g0, s)
}

/// `c·z` for real `c` and complex `z`.
#[inline]
fn rdot(c: &Vector4<f64>, z: &CVec4) -> Complex {
    Complex::new(
        c[0] * z[0].re + c[1] * z[1].re + c[2] * z[2].re + c[3] * z[3].re,
        c[0] * z[0].im + c[1] * z[1].im + c[2] * z[2].im + c[3] * z[3].im,
    )
}

/// The z-residues premultiplied by each output kind's pole factor, once per
/// vehicle: `−iR_ik/q_k` (displacement, `T/(iω)`) and `i q_k R_ik` (acceleration, `iωT`).
struct ScaledResidues {
    displacement: [[CVec4; 8]; 2],
    acceleration: [[CVec4; 8]; 2],
}

impl ScaledResidues {
    fn new(pr: &PoleResidue) -> Self {
        let inv: [Complex; 8] = pr.poles.map(|q| -I / q);
        let mul: [Complex; 8] = pr.poles.map(|q| I * q);
        ScaledResidues {
            displacement: std::array::from_fn(|i| std::array::from_fn(|k| pr.residue(i, k) * inv[k])),
            acceleration: std::array::from_fn(|i| std::array::from_fn(|k| pr.residue(i, k) * mul[k])),
        }
    }
}

/// Response transfer `z(ω)` per unit road displacement under wheel `i`,
/// evaluated directly (no pole–residue form): exact `(K − ω²M + iωC)⁻¹ f_i`, or
/// modal `Σ_j φ_j (φ_j·f_i) H_j(ω)` (eq. 17).
pub fn direct_transfer(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    method: Method,
    i: usize,
    omega_rad_s: f64,
) -> CVec4 {
    direct_transfers(sys, modal, method, omega_rad_s)[i]
}

/// [`direct_transfer`] for both wheels at once, per frequency: one
/// elimination of `Q(iω)` with both right-hand sides ([`solve4_many`],
/// exact) or one set of modal receptances `H_j(ω)` (modal).
///
/// [`solve4_many`]: crate::numerics::solve4_many
fn direct_transfers(sys: &SystemMatrices, modal: &ModalAnalysis, method: Method, omega_rad_s: f64) -> [CVec4; 2] {
    let f = &sys.road_force;
    match method {
        Method::Exact => {
            let q = crate::numerics::quadratic_matrix(sys, Complex::new(0.0, omega_rad_s));
            let rhs = f.map(|fi| fi.map(|x| Complex::new(x, 0.0)));
            crate::numerics::solve4_many(&q, rhs).unwrap_or([CVec4::repeat(Complex::new(f64::NAN, f64::NAN)); 2])
        }
        Method::Modal => {
            let mut z = [CVec4::zeros(); 2];
            for j in 0..4 {
                let (w, zeta) = (modal.omega_rad_s[j], modal.zeta[j]);
                let h = Complex::new(1.0, 0.0)
                    / Complex::new(w * w - omega_rad_s * omega_rad_s, 2.0 * zeta * w * omega_rad_s);
                let phi = modal.shapes.column(j);
                for (zi, fi) in z.iter_mut().zip(f) {
                    let a = phi.dot(fi);
                    *zi += phi.map(|x| Complex::new(x * a, 0.0)) * h;
                }
            }
            z
        }
    }
}

/// `Σ_i |G_i(ω)|²` for every response at one frequency, from [`direct_transfer`];
/// times `A_b·v` this is the two-sided response PSD `S_y(ω)` (eq. 16).
fn psd_unit(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    method: Method,
    maps: &[OutputMap; N_RESPONSES],
    omega: f64,
) -> [f64; N_RESPONSES] {
    let z = direct_transfers(sys, modal, method, omega);
    // |T/(iω)|² = |T|²/ω² (displacement type), |iωT|² = ω²|T|² (acceleration type).
    let (disp, accel) = (1.0 / (omega * omega), omega * omega);
    let mut out = [0.0; N_RESPONSES];
    for (o, map) in out.iter_mut().zip(maps) {
        let t2: f64 = (0..2).map(|i| (rdot(&map.c, &z[i]) + map.d[i]).norm_sqr()).sum();
        *o = t2 * if map.acceleration { accel } else { disp };
    }
    out
}

fn quadrature_mean_squares(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    pr: &PoleResidue,
    maps: &[OutputMap; N_RESPONSES],
    band: &Band,
    method: Method,
) -> [f64; N_RESPONSES] {
    let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
    let mut breaks = vec![a, b];
    let mut x = a;
    while x < b {
        breaks.push(x);
        x *= 2.0;
    }
    for q in &pr.poles {
        for m in [0.0, 0.5, 1.0, 2.0, 4.0, 8.0] {
            breaks.push(q.re + m * q.im);
            breaks.push(q.re - m * q.im);
        }
    }
    breaks.retain(|&x| x >= a && x <= b);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    adaptive_gk15(&mut |w| psd_unit(sys, modal, method, maps, w), &breaks, QUADRATURE_TOL)
}

/// Two-sided response PSDs `S_y(ω)` (eq. 16; units of the mean square per
/// rad/s) of every response at each frequency in `omegas_rad_s`.
pub fn response_psd(
    p: &ParamValues,
    road: &Road,
    method: Method,
    omegas_rad_s: &[f64],
) -> Result<Vec<[f64; N_RESPONSES]>> {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys)?;
    let maps = Response::ALL.map(|r| r.map(p));
    Ok(omegas_rad_s
        .iter()
        .map(|&w| psd_unit(&sys, &modal, method, &maps, w).map(|x| x * road.velocity_psd()))
        .collect())
}

/// Mean squares by adaptive quadrature of the directly evaluated PSD only
/// (no partial fractions): an independent check used by the tests.
pub fn mean_squares_by_quadrature(
    p: &ParamValues,
    road: &Road,
    band: &Band,
    method: Method,
) -> Result<[f64; N_RESPONSES]> {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys)?;
    let pr = match method {
        Method::Modal => PoleResidue::modal(&sys, &modal)?,
        Method::Exact => PoleResidue::exact(&sys, &DampedModes::new(&sys)?)?,
    };
    let maps = Response::ALL.map(|r| r.map(p));
    Ok(quadrature_mean_squares(&sys, &modal, &pr, &maps, band, method).map(|x| x * 2.0 * road.velocity_psd()))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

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

    #[test]
    fn closed_form_matches_quadrature_for_the_mean_vehicle() {
        for method in [Method::Modal, Method::Exact] {
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap(), Band::new(5.0, 7.0).unwrap()] {
                let a = ResponseAnalysis::new(&mean(), &Road::default(), &band, method).unwrap();
                assert!(!a.used_quadrature);
                let q = mean_squares_by_quadrature(&mean(), &Road::default(), &band, method).unwrap();
                for (r, (x, y)) in Response::ALL.iter().zip(a.mean_square.iter().zip(q)) {
                    assert!((x - y).abs() < 1e-9 * y, "{method:?} {band:?} {}: {x} vs {y}", r.info().key);
                }
            }
        }
    }

    /// A symmetric vehicle with I_s = m_s l² has bounce and pitch at one
    /// frequency (and equal wheel hops): two modes share their poles exactly.
    /// The modal closed form only divides by each mode's own pole split, so it
    /// stays in use and agrees with the quadrature; the exact method, whose
    /// residues divide by every pole difference, falls back to the quadrature.
    #[test]
    fn coincident_modes_keep_the_modal_closed_form() {
        let m = mean();
        let l = 1.5;
        let mut p = m;
        for (param, v) in [
            (Param::L1, l),
            (Param::L2, l),
            (Param::Is, m.get(Param::Ms) * l * l),
            (Param::Mu2, m.get(Param::Mu1)),
            (Param::Ks2, m.get(Param::Ks1)),
            (Param::Cs2, m.get(Param::Cs1)),
            (Param::Kt2, m.get(Param::Kt1)),
        ] {
            p = p.with(param, v).unwrap();
        }
        let modal = ModalAnalysis::new(&SystemMatrices::new(&p)).unwrap();
        let w = modal.omega_rad_s;
        assert!((w[1] - w[0]).abs() < 1e-12 * w[1] && (w[3] - w[2]).abs() < 1e-12 * w[3], "{w:?}");
        let band = Band::iso2631();
        let a = ResponseAnalysis::new(&p, &Road::default(), &band, Method::Modal).unwrap();
        assert!(!a.used_quadrature);
        let q = mean_squares_by_quadrature(&p, &Road::default(), &band, Method::Modal).unwrap();
        for (r, (x, y)) in Response::ALL.iter().zip(a.mean_square.iter().zip(q)) {
            assert!((x - y).abs() < 1e-9 * y, "{}: {x} vs {y}", r.info().key);
        }
        assert!(ResponseAnalysis::new(&p, &Road::default(), &band, Method::Exact).unwrap().used_quadrature);
    }

    /// The modal-basis Gram form (what the modal method uses) equals the
    /// general 8 × 8 pole-basis form on the same modal pole–residue form, for
    /// light, heavy and over-critical (ζ > 1, poles on the imaginary axis) damping.
    #[test]
    fn modal_basis_equals_pole_basis() {
        for damper_scale in [0.05, 1.0, 8.0, 40.0] {
            let m = mean();
            let p = m.with(Param::Cs1, m.get(Param::Cs1) * damper_scale).unwrap();
            let p = p.with(Param::Cs2, m.get(Param::Cs2) * damper_scale * 0.7).unwrap();
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let pr = PoleResidue::modal(&sys, &modal).unwrap();
            let maps = Response::ALL.map(|r| r.map(&p));
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap()] {
                let kernel = BandKernel::new(&pr.poles, &band);
                let Residues::Modal(mr) = &pr.residues else { panic!("PoleResidue::modal gives modal residues") };
                let (a, wa) = modal_basis_integrals(&pr, mr, &kernel, &maps);
                let (b, wb) = pole_basis_integrals(&pr, &kernel, &maps);
                for k in 0..N_RESPONSES {
                    assert!(
                        (a[k] - b[k]).abs() <= 1e-12 * b[k].abs().max(1e-300),
                        "scale {damper_scale} {}: {} vs {}",
                        Response::ALL[k].info().key,
                        a[k],
                        b[k]
                    );
                }
                assert!((wa - wb).abs() <= 1e-9 * wb, "cancellation bound {wa} vs {wb}");
            }
            if damper_scale >= 40.0 {
                assert!(
                    modal.zeta.iter().any(|&z| z > 1.0),
                    "case meant to include an over-critical mode: ζ = {:?}",
                    modal.zeta
                );
            }
        }
    }

    /// The exact method's rank-one form (one Hermitian form per output, both
    /// wheels summed) equals the per-wheel pole-basis form on the same
    /// residues, and the adjugate-based residues (Schur eigenvalues) give the
    /// same mean squares, for light to heavy damping.
    #[test]
    fn rank_one_form_equals_pole_basis() {
        for damper_scale in [0.05, 1.0, 5.0] {
            let m = mean();
            let p = m.with(Param::Cs1, m.get(Param::Cs1) * damper_scale).unwrap();
            let p = p.with(Param::Cs2, m.get(Param::Cs2) * damper_scale * 0.7).unwrap();
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let pr = PoleResidue::exact(&sys, &DampedModes::from_modal(&sys, &modal).unwrap()).unwrap();
            let adj = PoleResidue::exact(&sys, &DampedModes::new(&sys).unwrap()).unwrap();
            let maps = Response::ALL.map(|r| r.map(&p));
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap()] {
                let kernel = BandKernel::new(&pr.poles, &band);
                let Residues::RankOne(r) = &pr.residues else { panic!("the damped modes came with vectors") };
                assert!(r.pairs.is_some(), "scale {damper_scale}: all modes underdamped, so paired");
                let (a, wa) = rank_one_integrals(&pr, r, &kernel, &maps);
                let unpaired = RankOne { pairs: None, ..r.clone() };
                let (a8, _) = rank_one_integrals(&pr, &unpaired, &kernel, &maps);
                let (b, wb) = pole_basis_integrals(&pr, &kernel, &maps);
                for k in 0..N_RESPONSES {
                    assert!(
                        (a[k] - a8[k]).abs() <= 1e-12 * a8[k].abs(),
                        "paired vs 8 × 8 form, {}: {} vs {}",
                        Response::ALL[k].info().key,
                        a[k],
                        a8[k]
                    );
                }
                let (c, _) = pole_basis_integrals(&adj, &BandKernel::new(&adj.poles, &band), &maps);
                for k in 0..N_RESPONSES {
                    let key = Response::ALL[k].info().key;
                    assert!(
                        (a[k] - b[k]).abs() <= 1e-12 * b[k].abs(),
                        "scale {damper_scale} {key}: {} vs {}",
                        a[k],
                        b[k]
                    );
                    assert!(
                        (a[k] - c[k]).abs() <= 1e-9 * c[k].abs(),
                        "scale {damper_scale} {key}: {} vs adjugate {}",
                        a[k],
                        c[k]
                    );
                }
                assert!((wa - wb).abs() <= 1e-9 * wb, "cancellation bound {wa} vs {wb}");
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
