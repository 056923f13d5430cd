//! The closed-form band integrals `∫ Σ_i |G_i(ω)|² dω` of the mean squares
//! (eqs. 18–21) from the pole–residue form and the band kernel, in the form
//! the residues came in: the modal basis (modal method), the rank-one form
//! (exact method, damped modes with vectors) and the general pole basis
//! (exact method after the Schur fallback, and the tests' reference), each
//! with the bound on how much rounding its cancellation amplifies.
//!
//! With the delayed rear input each form takes the cross term's integrals from
//! the [`DelayKernel`] of the same poles: `2 Re ∫ conj(G₁)G₂e^{−iωτ}` is one
//! more quadratic form in the same weights (modal: real 4 × 4, added to the
//! independent one; exact: added to the Hermitian 8 × 8 as its Hermitian
//! part), so an output costs what it costs without the delay, and the bound
//! `Σ_i B_i²` becomes `(B₁ + B₂)²`.

use super::delay::DelayKernel;
use super::kernel::BandKernel;
use super::pole_residue::{ModalResidues, PoleResidue, RankOne};
use super::response::{OutputMap, N_RESPONSES};
use super::{rdot, CVec4, I};
use crate::numerics::{max_num, Complex};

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
    /// The delayed rear input's cross Gram matrices, if delayed.
    delayed: Option<ModalCross>,
}

/// The cross term of the delayed input in the modal basis: with
/// `G_i = γ_i/(iω) + Σ_j β_ij E_j` (real γ, β),
/// `2 Re ∫ conj(G₁)G₂e^{−iωτ} = 2 Σ_jl β_1j β_2l R_jl + 2γ₁γ₂ Re D
/// + 2 Σ_j (γ₁ β_2j y_j + γ₂ β_1j z_j)`.
struct ModalCross {
    /// `R_jl = Re ∫ conj(E_j)E_l e^{−iωτ} = Re Σ_{p∈j, q∈l} σ̄_p σ_q X_pq`, per kind (not symmetric).
    gram: [[[f64; 4]; 4]; 2],
    /// `y_j = Re ∫ i E_j e^{−iωτ}/ω = −Im Σ_{q∈j} σ_q Y_q` (displacement basis).
    y: [f64; 4],
    /// `z_j = Re ∫ −i conj(E_j) e^{−iωτ}/ω = Im Σ_{p∈j} σ̄_p Z_p` (displacement basis).
    z: [f64; 4],
    /// `Re D = Re ∫ e^{−iωτ}/ω²`.
    d: f64,
}

impl ModalGram {
    /// `poles` and `inv_split` are [`PoleResidue::modal`]'s (mode j's poles
    /// at 2j and 2j + 1); `delay` the delay kernel of the same poles, if delayed.
    fn new(
        poles: &[Complex; 8],
        inv_split: &[Complex; 4],
        kernel: &BandKernel,
        delay: Option<&DelayKernel<8>>,
    ) -> Self {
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
        let delayed = delay.map(|dk| ModalCross::new(&sigma, dk));
        ModalGram { gram, cross, bounds, delayed }
    }
}

impl ModalCross {
    /// From the basis functions' partial-fraction coefficients σ (per kind) and the delay kernel.
    fn new(sigma: &[[Complex; 8]; 2], dk: &DelayKernel<8>) -> Self {
        let gram = sigma.map(|s| {
            std::array::from_fn(|j| {
                std::array::from_fn(|l| {
                    let mut g = Complex::new(0.0, 0.0);
                    for p in [2 * j, 2 * j + 1] {
                        let mut row = Complex::new(0.0, 0.0);
                        for q in [2 * l, 2 * l + 1] {
                            row += s[q] * dk.x[p][q];
                        }
                        g += s[p].conj() * row;
                    }
                    g.re
                })
            })
        });
        let s = &sigma[0];
        let y = std::array::from_fn(|j| -(s[2 * j] * dk.y[2 * j] + s[2 * j + 1] * dk.y[2 * j + 1]).im);
        let z = std::array::from_fn(|j| (s[2 * j].conj() * dk.z[2 * j] + s[2 * j + 1].conj() * dk.z[2 * j + 1]).im);
        ModalCross { gram, y, z, d: dk.d.re }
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
        if map.derived_from.is_some() || map.weighting.is_some() {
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
///
/// With the delay ([`ModalCross`]) the cross term's `2 Σ_jl β_1j β_2l R_jl` is
/// `Σ_jl (c·φ_j)(c·φ_l) (T_jl + T_lj)` with `T_jl = a_1j a_2l R_jl`, added to the
/// same 4 × 4 form.
pub(super) fn modal_basis_integrals(
    pr: &PoleResidue,
    m: &ModalResidues,
    kernel: &BandKernel,
    delay: Option<&DelayKernel<8>>,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let gram = ModalGram::new(&pr.poles, &m.inv_split, kernel, delay);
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
    if let Some(x) = &gram.delayed {
        for (kind, r) in x.gram.iter().enumerate() {
            for j in 0..4 {
                for l in j..4 {
                    let w = if l == j { 1.0 } else { 2.0 };
                    summed[kind][j][l] += w * (a[0][j] * a[1][l] * r[j][l] + a[0][l] * a[1][j] * r[l][j]);
                }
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
            if let Some(x) = &gram.delayed {
                let mut delayed = gamma[0] * gamma[1] * x.d;
                for j in 0..4 {
                    delayed += c_phi[j] * (gamma[0] * a[1][j] * x.y[j] + gamma[1] * a[0][j] * x.z[j]);
                }
                sum += 2.0 * delayed;
            }
        }
        let b: [f64; 2] = std::array::from_fn(|i| {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for j in 0..4 {
                b += (c_phi[j] * a[i][j]).abs() * gram.bounds[kind][j];
            }
            b
        });
        (sum, wheel_bound(b, gram.delayed.is_some()))
    })
}

/// The cancellation bound from the wheels' norm bounds `B_i`: `B₁² + B₂²`
/// for independent inputs, `(B₁ + B₂)²` with the delay's cross term.
#[inline]
fn wheel_bound(b: [f64; 2], delayed: bool) -> f64 {
    if delayed {
        (b[0] + b[1]) * (b[0] + b[1])
    } else {
        b[0] * b[0] + b[1] * b[1]
    }
}

/// As [`pole_basis_integrals`], with rank-one residues `R_ik = u_k ξ_ik`
/// ([`RankOne`]): every weight is `s_ik = y_k ξ_ik κ_k` with `y_k = c·u_k` and
/// the kind's pole factor κ_k (−i/q_k or i q_k), so the sum over both wheels is
/// one Hermitian form `Re Σ y_k ȳ_m H_km` with
/// `H_km = W_km κ_k κ̄_m Σ_i ξ_ik ξ̄_im`, formed once per vehicle: one 8 × 8
/// form per output instead of one per (output, wheel).
///
/// With the delay, the cross term `2 Re Σ_km ȳ_k y_m C_km`,
/// `C_km = X_km ḡ_1k g_2m` (`g_ik = ξ_ik κ_k`), enters `H` as its Hermitian
/// part `C_mk + conj C_km`, and the static terms' `e_ik` gain the delayed
/// wheel's `Y`, `Z` terms.
pub(super) fn rank_one_integrals(
    pr: &PoleResidue,
    r: &RankOne,
    kernel: &BandKernel,
    delay: Option<&DelayKernel<8>>,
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
        if let Some(dk) = delay {
            let c: [[Complex; 8]; 8] =
                std::array::from_fn(|k| std::array::from_fn(|m| dk.x[k][m] * g[0][k].conj() * g[1][m]));
            for k in 0..8 {
                for m in k..8 {
                    let x = h[kind][k][m] + c[m][k] + c[k][m].conj();
                    h[kind][k][m] = x;
                    h[kind][m][k] = x.conj();
                }
                if kind == 0 {
                    e[0][k] += -I * (g[1][k] * dk.y[k]).conj();
                    e[1][k] += -I * g[0][k].conj() * dk.z[k];
                }
            }
        }
    }
    let delay_d = delay.map(|dk| dk.d.re);
    if let Some(pairs) = r.pairs {
        return paired_integrals(pr, r, &pairs, &h, &t, &e, kernel, delay_d, maps);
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
            if let Some(d) = delay_d {
                sum += 2.0 * gamma[0] * gamma[1] * d;
            }
        }
        let ynorm: [f64; 8] = y.map(|x| x.norm_sqr().sqrt());
        let b: [f64; 2] = std::array::from_fn(|i| {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for k in 0..8 {
                b += ynorm[k] * t[kind][i][k];
            }
            b
        });
        (sum, wheel_bound(b, delay_d.is_some()))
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
    delay_d: Option<f64>,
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
            if let Some(d) = delay_d {
                sum += 2.0 * gamma[0] * gamma[1] * d;
            }
        }
        let b: [f64; 2] = std::array::from_fn(|i| {
            let mut b = gamma[i].abs() * kernel.inv_norm;
            for a in 0..4 {
                b += y[a].norm_sqr().sqrt() * tp[kind][i][a];
            }
            b
        });
        (sum, wheel_bound(b, delay_d.is_some()))
    })
}

/// The band integrals for any pole–residue form: one 8 × 8 Hermitian form per
/// (output, wheel). Used by the exact method when its residues come from the
/// adjugate (the Schur fallback), and by the tests as the reference for the
/// faster forms above. With the delay, plus each output's cross term from
/// [`DelayKernel::cross`] (bound `2B₁B₂`).
pub(super) fn pole_basis_integrals(
    pr: &PoleResidue,
    kernel: &BandKernel,
    delay: Option<&DelayKernel<8>>,
    maps: &[OutputMap; N_RESPONSES],
) -> ([f64; N_RESPONSES], f64) {
    let scaled = ScaledResidues::new(pr);
    each_output(maps, |map| {
        let (mut sum, mut bound) = (0.0, 0.0);
        let w = [weights(pr, &scaled, map, 0), weights(pr, &scaled, map, 1)];
        for (g0, s) in &w {
            let (v, b) = kernel.integrate_with_bound(*g0, s);
            sum += v;
            bound += b;
        }
        if let Some(dk) = delay {
            let (v, b) = dk.cross([w[0].0, w[1].0], [&w[0].1, &w[1].1], &kernel.norms, kernel.inv_norm);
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

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::modal::{DampedModes, ModalAnalysis};
    use crate::model::SystemMatrices;
    use crate::params::{Param, ParamValues};
    use crate::road::Band;
    use crate::spectral::pole_residue::Residues;
    use crate::spectral::Response;

    fn mean() -> ParamValues {
        ParamValues::table1()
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
            let maps = Response::ALL.map(|r| r.map(&p, &crate::ride::Seat::default()));
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap()] {
                let kernel = BandKernel::new(&pr.poles, &band);
                let Residues::Modal(mr) = &pr.residues else { panic!("PoleResidue::modal gives modal residues") };
                let (a, wa) = modal_basis_integrals(&pr, mr, &kernel, None, &maps);
                let (b, wb) = pole_basis_integrals(&pr, &kernel, None, &maps);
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
            let maps = Response::ALL.map(|r| r.map(&p, &crate::ride::Seat::default()));
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap()] {
                let kernel = BandKernel::new(&pr.poles, &band);
                let Residues::RankOne(r) = &pr.residues else { panic!("the damped modes came with vectors") };
                assert!(r.pairs.is_some(), "scale {damper_scale}: all modes underdamped, so paired");
                let (a, wa) = rank_one_integrals(&pr, r, &kernel, None, &maps);
                let unpaired = RankOne { pairs: None, ..r.clone() };
                let (a8, _) = rank_one_integrals(&pr, &unpaired, &kernel, None, &maps);
                let (b, wb) = pole_basis_integrals(&pr, &kernel, None, &maps);
                for k in 0..N_RESPONSES {
                    assert!(
                        (a[k] - a8[k]).abs() <= 1e-12 * a8[k].abs(),
                        "paired vs 8 × 8 form, {}: {} vs {}",
                        Response::ALL[k].info().key,
                        a[k],
                        a8[k]
                    );
                }
                let (c, _) = pole_basis_integrals(&adj, &BandKernel::new(&adj.poles, &band), None, &maps);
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

    /// With the delayed rear input, the modal-basis and rank-one forms (the
    /// cross term folded into their per-vehicle matrices) equal the general
    /// pole-basis form with each output's cross term from
    /// [`DelayKernel::cross`], and the rank-one form the adjugate residues',
    /// for light, heavy and over-critical damping and delays from 100 m/s to 1 m/s.
    #[test]
    fn delayed_forms_equal_the_pole_basis() {
        let mut worst = 0.0f64;
        for damper_scale in [0.05, 1.0, 8.0, 40.0] {
            let m = mean();
            let p = m.with(Param::Cs1, m.get(Param::Cs1) * damper_scale).unwrap();
            let p = p.with(Param::Cs2, m.get(Param::Cs2) * damper_scale * 0.7).unwrap();
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let maps = Response::ALL.map(|r| r.map(&p, &crate::ride::Seat { x_m: 0.6 }));
            let modal_pr = PoleResidue::modal(&sys, &modal).unwrap();
            let exact = (damper_scale <= 8.0).then(|| {
                let pr = PoleResidue::exact(&sys, &DampedModes::from_modal(&sys, &modal).unwrap()).unwrap();
                let adj = PoleResidue::exact(&sys, &DampedModes::new(&sys).unwrap()).unwrap();
                (pr, adj)
            });
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap()] {
                for tau in [0.03, 0.3, 3.0] {
                    let mut compare = |a: &[f64; N_RESPONSES], b: &[f64; N_RESPONSES], tol: f64, what: &str| {
                        for k in 0..N_RESPONSES {
                            let err = (a[k] - b[k]).abs() / b[k].abs().max(1e-300);
                            worst = worst.max(err);
                            assert!(
                                err <= tol,
                                "{what}, scale {damper_scale} τ {tau} {}: {} vs {}",
                                Response::ALL[k].info().key,
                                a[k],
                                b[k]
                            );
                        }
                    };
                    let kernel = BandKernel::new(&modal_pr.poles, &band);
                    let dk = DelayKernel::new(&modal_pr.poles, &band, tau);
                    let Residues::Modal(mr) = &modal_pr.residues else { panic!("modal residues") };
                    let (a, wa) = modal_basis_integrals(&modal_pr, mr, &kernel, Some(&dk), &maps);
                    let (b, wb) = pole_basis_integrals(&modal_pr, &kernel, Some(&dk), &maps);
                    compare(&a, &b, 1e-11, "modal basis");
                    assert!((wa - wb).abs() <= 1e-9 * wb, "cancellation bound {wa} vs {wb}");
                    // The delay changes the results (the cross term is there).
                    let (indep, _) = modal_basis_integrals(&modal_pr, mr, &kernel, None, &maps);
                    assert!((a[Response::Pitch as usize] - indep[Response::Pitch as usize]).abs() > 1e-6 * indep[1]);
                    if let Some((pr, adj)) = &exact {
                        let kernel = BandKernel::new(&pr.poles, &band);
                        let dk = DelayKernel::new(&pr.poles, &band, tau);
                        let Residues::RankOne(r) = &pr.residues else { panic!("rank one") };
                        let (a, wa) = rank_one_integrals(pr, r, &kernel, Some(&dk), &maps);
                        let unpaired = RankOne { pairs: None, ..r.clone() };
                        let (a8, _) = rank_one_integrals(pr, &unpaired, &kernel, Some(&dk), &maps);
                        let (b, wb) = pole_basis_integrals(pr, &kernel, Some(&dk), &maps);
                        compare(&a, &a8, 1e-11, "paired vs 8 × 8");
                        compare(&a, &b, 1e-11, "rank one");
                        assert!((wa - wb).abs() <= 1e-9 * wb, "cancellation bound {wa} vs {wb}");
                        let adj_kernel = BandKernel::new(&adj.poles, &band);
                        let (c, _) = pole_basis_integrals(
                            adj,
                            &adj_kernel,
                            Some(&DelayKernel::new(&adj.poles, &band, tau)),
                            &maps,
                        );
                        compare(&a, &c, 1e-8, "adjugate");
                    }
                }
            }
        }
        println!("delayed forms: worst relative difference {worst:.1e}");
    }
}
