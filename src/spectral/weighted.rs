//! The band integrals of the frequency-weighted outputs (ISO 2631-1's Wk at
//! the seat, We on pitch) in closed form.
//!
//! A weighted output per wheel is `F_i(ω) = W(ω)·G_i(ω)`, with the vehicle
//! output `G_i(ω) = Σ_k s_ik/(ω − q_k)` (acceleration type, `iωT`:
//! `s_ik = i q_k c·R_ik`, [`PoleResidue::residue`]) and the weighting
//! `W(ω) = Σ_j ρ_j/(ω − w_j)` ([`PoleForm`]), both strictly proper with simple
//! poles in the upper half plane. Its partial fractions on {q_k} ∪ {w_j} are
//! `F_i = Σ_k s_ik W(q_k)/(ω − q_k) + Σ_j ρ_j G_i(w_j)/(ω − w_j)` (no
//! polynomial part: `W·G = O(ω⁻⁴)`); [`coefficients`] gives them.
//!
//! The mean square needs only `∫_a^b |W|²·R dω` with `R = Σ_i |G_i|²`, and is
//! summed here over the residues of that real rational function rather than
//! as a Hermitian form of the `F_i` (which costs twice as much per sample).
//! With `f*(ω) = conj f(ω̄)` (so `f* = conj f` on the real axis),
//! `R = Σ_i G_i G_i*` has the residue `e_k = Σ_i s_ik conj G_i(q̄_k)` at `q_k`
//! and `ē_k` at `q̄_k`; `|W|² = W W*` has `α_j = ρ_j conj W(w̄_j)` at `w_j` and
//! `ᾱ_j` at `w̄_j`. The product `|W|²R = O(ω⁻⁸)` has simple poles only, so
//! `∫_a^b f = Σ_p res_p·(Log(b − p) − Log(a − p))` gives
//!
//! `∫_a^b |W|²R dω = 2 Re[Σ_k e_k |W|²(q_k) L_k + Σ_j α_j R(w_j) L_j]`,
//!
//! with `|W|²(q_k) = W(q_k)·conj W(q̄_k)`, `R(w_j) = Σ_k (e_k/(w_j − q_k) +
//! ē_k/(w_j − q̄_k))` and `L_p = Log(b − p) − Log(a − p)` (the vehicle's from
//! [`BandKernel`], the weightings' once per band and thread, [`BandPart`]).
//!
//! With the delayed rear input the PSD gains `|W|²·2 Re{conj(G₁)G₂e^{−iωτ}}`;
//! `P = W W* G₁* G₂` has simple poles at q_k, q̄_k, w_j, w̄_j, so its band
//! integral against `e^{−iωτ}` is `Σ_p res_p F(p)` with the delay kernel's
//! `F(p) = ∫_a^b e^{−iωτ}/(ω − p) dω` ([`DelayKernel`]; [`cross_term`]).
//!
//! Rounding: every term above carries ~ε of its own size, so the sum carries
//! ~ε·B with `B = 2 Σ_p |res_p||L_p|`, which is formed beside it; `B/value`
//! above [`MAX_CANCELLATION`] (or a result not finite and positive) sends the
//! weighted outputs to the quadrature of their PSDs. That happens where a
//! vehicle pole comes close to a weighting pole (Wk's sit at 0.4–100 Hz,
//! among the vehicle's modes): `W(q_k)` and `R(w_j)` grow as the inverse of
//! the distance and the two residues cancel.

use super::delay::DelayKernel;
use super::kernel::BandKernel;
use super::pole_residue::{ModalResidues, PoleResidue, Residues};
use super::response::{OutputMap, N_RESPONSES};
use super::tau_table::PoleTable;
use super::weighting::{PoleForm, Weighting, MAX_POLES};
use super::{rdot, CVec4, I, MAX_CANCELLATION};
use crate::numerics::Complex;
use crate::road::Band;
use std::cell::RefCell;

/// Distinct poles of all weightings together (Wk 8, Wd and We 2 more each:
/// the band limits ω₁, ω₂ are common to all three).
const MAX_UNION: usize = 12;

const ALL_WEIGHTINGS: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::We];

fn bit(w: Weighting) -> u8 {
    1 << (w as u8)
}

/// The weightings' side of the integrals: everything that depends only on
/// the band and the weightings in use, computed once per thread and band.
struct BandPart {
    /// The band's edges (bits) and the set of weightings (bit per [`Weighting`]).
    key: (u64, u64, u8),
    /// `ln(b/a)`, as [`BandKernel`] forms it.
    ln_ba: f64,
    /// Number of united poles.
    n: usize,
    /// The united poles `w_u` of the weightings in use.
    poles: [Complex; MAX_UNION],
    /// `L_u = Log(b − w_u) − Log(a − w_u)`.
    l: [Complex; MAX_UNION],
    /// The mirror image `−w̄_u` of each pole (its index): the weightings are real.
    mirror: [usize; MAX_UNION],
    /// `Λ_u = L_u − conj L_ũ` (ũ the mirror), the paired sums' logarithm.
    lam: [Complex; MAX_UNION],
    /// `|L_u|₁ + |L_ũ|₁`, for the paired sums' rounding bound.
    lam_abs: [f64; MAX_UNION],
    /// Per weighting, the index in the union of each of its poles.
    index: [[usize; MAX_POLES]; 3],
    /// Per weighting, `α_j = ρ_j conj W(w̄_j)`: the residues of `|W|²` at its poles.
    alpha: [[Complex; MAX_POLES]; 3],
    /// The delay values `F(w_u) − F(0)`, `F(w̄_u) − F(0)` of the united poles
    /// as Chebyshev series in τ (the delayed rear input's weighted outputs).
    tau_table: PoleTable<{ 4 * MAX_UNION }>,
}

impl BandPart {
    fn new(key: (u64, u64, u8), band: &Band) -> Self {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        let zero = Complex::new(0.0, 0.0);
        let mut part = BandPart {
            key,
            ln_ba: libm::log(b / a),
            n: 0,
            poles: [zero; MAX_UNION],
            l: [zero; MAX_UNION],
            mirror: [0; MAX_UNION],
            lam: [zero; MAX_UNION],
            lam_abs: [0.0; MAX_UNION],
            index: [[0; MAX_POLES]; 3],
            alpha: [[zero; MAX_POLES]; 3],
            tau_table: PoleTable::new(&[], band),
        };
        for w in ALL_WEIGHTINGS.into_iter().filter(|w| key.2 & bit(*w) != 0) {
            let form = w.pole_form();
            for j in 0..form.len {
                let p = form.poles[j];
                // Shared poles come from the same formula and constants: equal bit for bit.
                let u = match part.poles[..part.n].iter().position(|&q| q == p) {
                    Some(u) => u,
                    None => {
                        part.poles[part.n] = p;
                        part.n += 1;
                        part.n - 1
                    }
                };
                part.index[w as usize][j] = u;
                let mut w_conj = zero; // W(w̄_j)
                for m in 0..form.len {
                    w_conj += form.residues[m] / (p.conj() - form.poles[m]);
                }
                part.alpha[w as usize][j] = form.residues[j] * w_conj.conj();
            }
        }
        for u in 0..part.n {
            let p = part.poles[u];
            part.l[u] = log_ratio(Complex::new(b, 0.0) - p, Complex::new(a, 0.0) - p);
            // PoleForm puts each pole beside its mirror, exactly negated.
            part.mirror[u] = part.poles[..part.n]
                .iter()
                .position(|&m| m == Complex::new(-p.re, p.im))
                .expect("the weightings' poles come in mirror pairs");
        }
        for u in 0..part.n {
            let m = part.mirror[u];
            part.lam[u] = part.l[u] - part.l[m].conj();
            part.lam_abs[u] = abs1(part.l[u]) + abs1(part.l[m]);
        }
        part.tau_table = PoleTable::new(&part.poles[..part.n], band);
        part
    }
}

/// `Log z₁ − Log z₂` for z₁, z₂ in the open lower half plane, as
/// [`BandKernel`] forms it (one logarithm, one atan2).
fn log_ratio(z1: Complex, z2: Complex) -> Complex {
    let p = z1 * z2.conj();
    Complex::new(0.5 * libm::log(z1.norm_sqr() / z2.norm_sqr()), libm::atan2(p.im, p.re))
}

/// `|re| + |im|`: an upper bound of |z| within √2, for the rounding bounds
/// (no square root per term).
#[inline]
fn abs1(z: Complex) -> f64 {
    z.re.abs() + z.im.abs()
}

/// `1/z` with one division.
#[inline]
/// 1/(q_a − w_u) and 1/(q̄_a − w_u) for the four modes' poles q_a against the
/// band part's first `n` weighting poles w_u (the paired and the modal sums
/// share them), written into `du` and `dl` (1.5 kB returned by value was
/// copied by memcpy).
fn pole_reciprocals(
    q: &[Complex; 4],
    part: &BandPart,
    n: usize,
    du: &mut [[Complex; MAX_UNION]; 4],
    dl: &mut [[Complex; MAX_UNION]; 4],
) {
    for a in 0..4 {
        for u in 0..n {
            du[a][u] = recip(q[a] - part.poles[u]);
            dl[a][u] = recip(q[a].conj() - part.poles[u]);
        }
    }
}

fn recip(z: Complex) -> Complex {
    let t = 1.0 / z.norm_sqr();
    Complex::new(z.re * t, -z.im * t)
}

thread_local! {
    /// The last band's [`BandPart`]: a run integrates every sample over one band.
    static BAND_PART: RefCell<Option<Box<BandPart>>> = const { RefCell::new(None) };
}

/// The band integrals `Σ_i ∫_a^b |W(ω) G_i(ω)|² dω` of the weighted outputs
/// of `maps` (written into `out` at their indices; the others are left as
/// they are), from the pole–residue form `pr` and its band kernel. Returns
/// false when some weighted output's sum is not trusted (see the module
/// doc): the caller then integrates the weighted PSDs by quadrature instead.
pub(super) fn weighted_integrals(
    pr: &PoleResidue,
    kernel: &BandKernel,
    delay: Option<(&DelayKernel<8>, f64)>,
    maps: &[OutputMap; N_RESPONSES],
    band: &Band,
    out: &mut [f64; N_RESPONSES],
) -> bool {
    let mask = maps.iter().filter_map(|m| m.weighting).fold(0u8, |m, w| m | bit(w));
    if mask == 0 {
        return true;
    }
    let key = (band.lo_rad_s().to_bits(), band.hi_rad_s().to_bits(), mask);
    BAND_PART.with(|cell| {
        let mut cell = cell.borrow_mut();
        if cell.as_ref().is_none_or(|p| p.key != key) {
            *cell = Some(Box::new(BandPart::new(key, band)));
        }
        let part = cell.as_mut().expect("just filled");
        let delay = delay.map(|(vehicle, tau)| Delay::new(vehicle, &pr.poles, part, tau));
        let part = &**part;
        if let (Residues::Modal(m), None) = (&pr.residues, &delay) {
            if modal_pairs(pr, m) {
                return modal_integrals(pr, m, kernel, part, maps, out);
            }
        }
        match mirror_pairs(&pr.poles) {
            Some(pairs) => paired_integrals(pr, kernel, part, &pairs, delay.as_ref(), maps, out),
            None => general_integrals(pr, kernel, part, delay.as_ref(), maps, out),
        }
    })
}

/// `(k, k̃)` with `q_k̃ = −q̄_k` exactly and `Re q_k > 0`, when all eight poles
/// come in such pairs: every underdamped modal pole pair, and the exact
/// method's conjugate eigenpairs ([`RankOne::pairs`]). Not when a mode is
/// overdamped (its poles lie on the imaginary axis, each its own mirror).
///
/// [`RankOne::pairs`]: super::pole_residue::RankOne
fn mirror_pairs(q: &[Complex; 8]) -> Option<[(usize, usize); 4]> {
    let mut pairs = [(0, 0); 4];
    let mut n = 0;
    for k in 0..8 {
        if q[k].re > 0.0 {
            let m = (0..8).find(|&m| q[m] == Complex::new(-q[k].re, q[k].im))?;
            *pairs.get_mut(n)? = (k, m);
            n += 1;
        }
    }
    (n == 4).then_some(pairs)
}

/// [`general_integrals`] for a vehicle whose poles come in mirror pairs
/// ([`mirror_pairs`]): the system is real, so every function here is real in
/// time (`f(−ω̄) = conj f(ω)`) and a pole's mirror carries the mirrored
/// residue (`s_k̃ = −s̄_k`, `e_k̃ = −ē_k`, `W(q_k̃) = conj W(q_k)`,
/// `R(w_j̃) = conj R(w_j)`). Each pair's two terms then sum to
/// `2 Re[res_k (L_k − conj L_k̃)]`: half the residues, half the divisions.
fn paired_integrals(
    pr: &PoleResidue,
    kernel: &BandKernel,
    part: &BandPart,
    pairs: &[(usize, usize); 4],
    delay: Option<&Delay>,
    maps: &[OutputMap; N_RESPONSES],
    out: &mut [f64; N_RESPONSES],
) -> bool {
    let zero = Complex::new(0.0, 0.0);
    let n = part.n;
    let q: [Complex; 4] = pairs.map(|(k, _)| pr.poles[k]);
    // The delay's F − F(0) paired as the logarithms are: Φ_a = F_a − conj F_ã, and its bound.
    let paired_f = |f: (Complex, Complex), fm: (Complex, Complex)| {
        ((f.0 - fm.0.conj(), abs1(f.0) + abs1(fm.0)), (f.1 - fm.1.conj(), abs1(f.1) + abs1(fm.1)))
    };
    let phi_v = delay.map(|d| pairs.map(|(k, m)| paired_f(d.vehicle[k], d.vehicle[m])));
    // L_k from the kernel (see general_integrals), then Λ_k = L_k − conj L_k̃ and its bound.
    let l_of = |k: usize| kernel.v[k].conj() * pr.poles[k] + part.ln_ba;
    let (mut lam, mut lam_abs) = ([zero; 4], [0.0; 4]);
    for (a, &(k, m)) in pairs.iter().enumerate() {
        let (lk, lm) = (l_of(k), l_of(m));
        lam[a] = lk - lm.conj();
        lam_abs[a] = abs1(lk) + abs1(lm);
    }
    // G(q̄_a) = Σ_b (s_b/(q̄_a − q_b) + s_b̃/(q̄_a − q_b̃)), s_b̃ = −s̄_b, q̄_a − q_b̃ = q̄_a + q̄_b.
    let mut m1 = [[zero; 4]; 4];
    let mut m2 = [[zero; 4]; 4];
    for a in 0..4 {
        for b in 0..4 {
            m1[a][b] = recip(q[a].conj() - q[b]);
            if b >= a {
                m2[a][b] = recip(q[a].conj() + q[b].conj());
                m2[b][a] = m2[a][b];
            }
        }
    }
    let (mut du, mut dl) = ([[zero; MAX_UNION]; 4], [[zero; MAX_UNION]; 4]);
    pole_reciprocals(&q, part, n, &mut du, &mut dl);
    let res: [[CVec4; 4]; 2] = std::array::from_fn(|i| std::array::from_fn(|a| pr.residue(i, pairs[a].0) * (I * q[a])));
    let mut ok = true;
    for (o, map) in out.iter_mut().zip(maps) {
        let Some(weighting) = map.weighting else { continue };
        let form = weighting.pole_form();
        let (idx, alpha) = (&part.index[weighting as usize], &part.alpha[weighting as usize]);
        let nw = form.len;
        let mut e = [zero; 4];
        let (mut s, mut g) = ([[zero; 4]; 2], [[zero; 4]; 2]); // s_ia, G_i(q̄_a)
        for (i, wheel) in res.iter().enumerate() {
            s[i] = std::array::from_fn(|a| rdot(&map.c, &wheel[a]));
            for a in 0..4 {
                for b in 0..4 {
                    g[i][a] += s[i][b] * m1[a][b] - s[i][b].conj() * m2[a][b];
                }
                e[a] += s[i][a] * g[i][a].conj();
            }
        }
        let (mut sum, mut bound) = (zero, 0.0);
        for a in 0..4 {
            let (mut wu, mut wl) = (zero, zero); // W(q_a), W(q̄_a)
            for j in 0..nw {
                wu += form.residues[j] * du[a][idx[j]];
                wl += form.residues[j] * dl[a][idx[j]];
            }
            let v = wu * wl.conj();
            let t = e[a] * v;
            sum += t * lam[a];
            bound += abs1(t) * lam_abs[a];
            if let Some(phi) = &phi_v {
                // Residues of W W* G₁* G₂ at q_a and q̄_a (see cross_term).
                let ((fu, fu_abs), (fl, fl_abs)) = phi[a];
                let ru = s[1][a] * v * g[0][a].conj();
                let rl = s[0][a].conj() * v.conj() * g[1][a];
                sum += ru * fu + rl * fl;
                bound += abs1(ru) * fu_abs + abs1(rl) * fl_abs;
            }
        }
        // PoleForm's even poles are the ones with Re w > 0, each followed by its mirror.
        for j in (0..nw).step_by(2) {
            let (u, um) = (idx[j], idx[j + 1]);
            let mut r = zero; // −R(w_j)
            for a in 0..4 {
                r += e[a] * du[a][u] + e[a].conj() * dl[a][u] + (e[a] * du[a][um] + e[a].conj() * dl[a][um]).conj();
            }
            let t = -(alpha[j] * r);
            sum += t * part.lam[u];
            bound += abs1(t) * part.lam_abs[u];
            if let Some(d) = delay {
                // G_i(w_j) = −Σ_a (s_ia du_aj + conj(s_ia du_aj̃)),
                // G_i(w̄_j) = −Σ_a (s_ia conj dl_aj + conj(s_ia) dl_aj̃).
                let (mut gu, mut gl) = ([zero; 2], [zero; 2]);
                for i in 0..2 {
                    for a in 0..4 {
                        gu[i] -= s[i][a] * du[a][u] + (s[i][a] * du[a][um]).conj();
                        gl[i] -= s[i][a] * dl[a][u].conj() + s[i][a].conj() * dl[a][um];
                    }
                }
                let ((fu, fu_abs), (fl, fl_abs)) = paired_f(d.weighting[u], d.weighting[um]);
                let ru = alpha[j] * gl[0].conj() * gu[1];
                let rl = alpha[j].conj() * gu[0].conj() * gl[1];
                sum += ru * fu + rl * fl;
                bound += abs1(ru) * fu_abs + abs1(rl) * fl_abs;
            }
        }
        let value = 2.0 * sum.re;
        *o = value;
        ok &= value.is_finite() && value > 0.0 && 2.0 * bound <= MAX_CANCELLATION * value;
    }
    ok
}

/// True when every mode of the modal form `m` is underdamped, so that its
/// poles `q_2j = (ω_dj, ζ_jω_j)`, `q_2j+1 = −q̄_2j` are mirror pairs and its
/// `1/(q_j⁺ − q_j⁻) = 1/(2ω_dj)` is real: [`modal_integrals`]' premises.
fn modal_pairs(pr: &PoleResidue, m: &ModalResidues) -> bool {
    (0..4).all(|j| {
        let (q, qm) = (pr.poles[2 * j], pr.poles[2 * j + 1]);
        q.re > 0.0 && qm == Complex::new(-q.re, q.im) && m.inv_split[j].im == 0.0
    })
}

/// [`paired_integrals`] for the modal form with independent inputs
/// ([`modal_pairs`]), as one short form per output over the vehicle's modes.
///
/// With `x_a = c·φ_a` and `a_ia = φ_a·f_i` the acceleration residues are
/// `s_{i,2a} = x_a a_ia σ_a`, `σ_a = −i q_a/(q_a⁺ − q_a⁻)`, and their mirrors
/// `s_{i,2a+1} = −s̄_{i,2a}` (x, a real). So everything in the paired sum that
/// is linear in the residues factors into per-vehicle matrices and the
/// output's four `x_a`:
///
/// - `G_i(q̄_a) = Σ_b x_b a_ib M_ab`, `M_ab = σ_b/(q̄_a − q_b) − σ̄_b/(q̄_a + q̄_b)`;
/// - `e_a = Σ_i s_ia conj G_i(q̄_a) = x_a Σ_b x_b N_ab`,
///   `N_ab = σ_a (Σ_i a_ia a_ib) conj M_ab`;
/// - the paired sum `Re[Σ_a e_a |W|²(q_a) Λ_a − Σ_j α_j R(w_j) Λ_j]` is, with
///   `R(w_j) = −Σ_a (e_a P_aj + ē_a Q_aj)` (`P_aj = du_aj + conj dl_aj̃`,
///   `Q_aj = dl_aj + conj du_aj̃`), `Re Σ_a e_a C_a` with the per-vehicle,
///   per-weighting `C_a = |W|²(q_a) Λ_a − Σ_j (α_jΛ_j P_aj + conj(α_jΛ_j Q_aj))`.
///
/// An output then costs 16 real-by-complex products for `e` and four complex
/// ones for the sum, where the paired sum forms the residues, `G_i` per wheel
/// and the weights per output. The rounding bound is
/// `B = Σ_a |e_a|₁ D_a`, `D_a = |W|²(q_a)|₁ (|L_a|₁ + |L_ã|₁) +
/// Σ_j |α_j|₁ (|L_j|₁ + |L_j̃|₁)(|du_aj|₁ + |dl_aj̃|₁ + |dl_aj|₁ + |du_aj̃|₁)`,
/// by `|zw|₁ ≤ |z|₁|w|₁` never below the paired sum's (so this sum falls
/// back to the quadrature wherever that one does, and at most slightly more
/// often). Same integrals as [`paired_integrals`], other rounding (≤ 1e-13
/// relative in the tests).
// A mode index addresses several tables at once: index loops say it plainly.
#[allow(clippy::needless_range_loop)]
#[inline(never)]
fn modal_integrals(
    pr: &PoleResidue,
    m: &ModalResidues,
    kernel: &BandKernel,
    part: &BandPart,
    maps: &[OutputMap; N_RESPONSES],
    out: &mut [f64; N_RESPONSES],
) -> bool {
    let zero = Complex::new(0.0, 0.0);
    let n = part.n;
    let q: [Complex; 4] = std::array::from_fn(|a| pr.poles[2 * a]);
    let sigma: [Complex; 4] = std::array::from_fn(|a| -m.inv_split[a].re * (I * q[a]));
    // Λ_a = L_a − conj L_ã from the kernel (as in paired_integrals), and its bound.
    let l_of = |k: usize| kernel.v[k].conj() * pr.poles[k] + part.ln_ba;
    let (mut lam, mut lam_abs) = ([zero; 4], [0.0; 4]);
    for a in 0..4 {
        let (lk, lm) = (l_of(2 * a), l_of(2 * a + 1));
        lam[a] = lk - lm.conj();
        lam_abs[a] = abs1(lk) + abs1(lm);
    }
    // M_ab, then N_ab = σ_a F_ab conj M_ab with F_ab = Σ_i a_ia a_ib.
    let mut big_m = [[zero; 4]; 4];
    for a in 0..4 {
        for b in a..4 {
            let m2 = recip(q[a].conj() + q[b].conj()); // symmetric in a, b
            big_m[a][b] = sigma[b] * recip(q[a].conj() - q[b]) - sigma[b].conj() * m2;
            if b > a {
                big_m[b][a] = sigma[a] * recip(q[b].conj() - q[a]) - sigma[a].conj() * m2;
            }
        }
    }
    let f = |a: usize, b: usize| m.a[0][a] * m.a[0][b] + m.a[1][a] * m.a[1][b];
    let big_n: [[Complex; 4]; 4] =
        std::array::from_fn(|a| std::array::from_fn(|b| sigma[a] * f(a, b) * big_m[a][b].conj()));
    let (mut du, mut dl) = ([[zero; MAX_UNION]; 4], [[zero; MAX_UNION]; 4]);
    pole_reciprocals(&q, part, n, &mut du, &mut dl);
    // C_a and D_a of each weighting in use, formed on its first output.
    let mut per_weighting: [Option<([Complex; 4], [f64; 4])>; 3] = [None; 3];
    let mut ok = true;
    for (o, map) in out.iter_mut().zip(maps) {
        let Some(weighting) = map.weighting else { continue };
        let (c, d) = *per_weighting[weighting as usize].get_or_insert_with(|| {
            let form = weighting.pole_form();
            let (idx, alpha) = (&part.index[weighting as usize], &part.alpha[weighting as usize]);
            // PoleForm's even poles are the ones with Re w > 0, each followed by its mirror:
            // with β_j = α_jΛ_j the pair's part of C_a is β_j du_aj + β̄_j du_aj̃ + β_j conj dl_aj̃
            // + β̄_j conj dl_aj, so pole u carries γ_u on du_au and γ_ũ on conj dl_au.
            let (mut gamma, mut gamma_mirror, mut weight) = ([zero; MAX_POLES], [zero; MAX_POLES], [0.0; MAX_POLES]);
            for j in (0..form.len).step_by(2) {
                let beta = alpha[j] * part.lam[idx[j]];
                (gamma[j], gamma[j + 1]) = (beta, beta.conj());
                (gamma_mirror[j], gamma_mirror[j + 1]) = (beta.conj(), beta);
                weight[j] = abs1(alpha[j]) * part.lam_abs[idx[j]];
                weight[j + 1] = weight[j];
            }
            let (mut c, mut d) = ([zero; 4], [0.0; 4]);
            for a in 0..4 {
                let (mut wu, mut wl) = (zero, zero); // W(q_a), W(q̄_a)
                let (mut r, mut rb) = (zero, 0.0);
                for j in 0..form.len {
                    let (x, y) = (du[a][idx[j]], dl[a][idx[j]]);
                    wu += form.residues[j] * x;
                    wl += form.residues[j] * y;
                    r += gamma[j] * x + gamma_mirror[j] * y.conj();
                    rb += weight[j] * (abs1(x) + abs1(y));
                }
                let v = wu * wl.conj();
                c[a] = v * lam[a] - r;
                d[a] = abs1(v) * lam_abs[a] + rb;
            }
            (c, d)
        });
        let x: [f64; 4] = std::array::from_fn(|a| map.c.dot(&m.shapes.column(a)));
        let (mut sum, mut bound) = (0.0, 0.0);
        for a in 0..4 {
            let mut e = zero;
            for b in 0..4 {
                e += big_n[a][b] * x[b];
            }
            e *= x[a];
            sum += (e * c[a]).re;
            bound += abs1(e) * d[a];
        }
        let value = 2.0 * sum;
        *o = value;
        ok &= value.is_finite() && value > 0.0 && 2.0 * bound <= MAX_CANCELLATION * value;
    }
    ok
}

/// What [`general_integrals`] forms once per vehicle for every weighted output.
struct General {
    /// The vehicle's `L_k`.
    lv: [Complex; 8],
    /// `m_kl = 1/(q̄_k − q_l)`, for `G(q̄_k)`.
    m: [[Complex; 8]; 8],
    /// `du_ku = 1/(q_k − w_u)`, `dl_ku = 1/(q̄_k − w_u)`: W at q_k, q̄_k and G, R at w_u, w̄_u.
    du: [[Complex; MAX_UNION]; 8],
    dl: [[Complex; MAX_UNION]; 8],
    /// Acceleration residues `i q_k R_ik`.
    res: [[CVec4; 8]; 2],
}

impl General {
    fn new(pr: &PoleResidue, kernel: &BandKernel, part: &BandPart) -> Self {
        let zero = Complex::new(0.0, 0.0);
        let q = &pr.poles;
        // The kernel's L_k from its v_k = (L̄_k − ln(b/a))/q̄_k: L_k = v̄_k q_k + ln(b/a),
        // without eight more logarithms (absolute rounding ~ε·max(|L_k|, ln(b/a))).
        let lv = std::array::from_fn(|k| kernel.v[k].conj() * q[k] + part.ln_ba);
        // Skew-Hermitian: m_lk = −conj m_kl.
        let mut m = [[zero; 8]; 8];
        for k in 0..8 {
            for l in k..8 {
                let x = recip(q[k].conj() - q[l]);
                m[k][l] = x;
                m[l][k] = -x.conj();
            }
        }
        let mut du = [[zero; MAX_UNION]; 8];
        let mut dl = [[zero; MAX_UNION]; 8];
        for k in 0..8 {
            for u in 0..part.n {
                du[k][u] = recip(q[k] - part.poles[u]);
                dl[k][u] = recip(q[k].conj() - part.poles[u]);
            }
        }
        let res = std::array::from_fn(|i| std::array::from_fn(|k| pr.residue(i, k) * (I * q[k])));
        General { lv, m, du, dl, res }
    }

    /// Per wheel, `s_ik` and `G_i(q̄_k) = Σ_l s_il m_kl` of the output `map`.
    fn wheels(&self, map: &OutputMap) -> ([[Complex; 8]; 2], [[Complex; 8]; 2]) {
        let s: [[Complex; 8]; 2] = std::array::from_fn(|i| std::array::from_fn(|k| rdot(&map.c, &self.res[i][k])));
        let g = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                let mut g = Complex::new(0.0, 0.0);
                for (sl, ml) in s[i].iter().zip(&self.m[k]) {
                    g += sl * ml;
                }
                g
            })
        });
        (s, g)
    }

    /// `(W(q_k), W(q̄_k))` for each vehicle pole.
    fn weights_at_poles(&self, form: &PoleForm, idx: &[usize; MAX_POLES]) -> [(Complex, Complex); 8] {
        std::array::from_fn(|k| {
            let (mut wu, mut wl) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
            for (rho, &u) in form.residues[..form.len].iter().zip(idx) {
                wu += rho * self.du[k][u];
                wl += rho * self.dl[k][u];
            }
            (wu, wl)
        })
    }
}

/// [`weighted_integrals`] once the band's weighting part is at hand, for any
/// pole set, with the delayed rear input's cross term if `delay` is given.
// A pole index addresses several tables at once: index loops say it plainly.
#[allow(clippy::needless_range_loop)]
fn general_integrals(
    pr: &PoleResidue,
    kernel: &BandKernel,
    part: &BandPart,
    delay: Option<&Delay>,
    maps: &[OutputMap; N_RESPONSES],
    out: &mut [f64; N_RESPONSES],
) -> bool {
    let zero = Complex::new(0.0, 0.0);
    let ws = General::new(pr, kernel, part);
    let mut ok = true;
    for (o, map) in out.iter_mut().zip(maps) {
        let Some(weighting) = map.weighting else { continue };
        debug_assert!(map.acceleration && map.derived_from.is_none(), "weighted outputs are accelerations");
        let form = weighting.pole_form();
        let (idx, alpha) = (&part.index[weighting as usize], &part.alpha[weighting as usize]);
        let nw = form.len;
        let (s, g) = ws.wheels(map);
        // e_k = Σ_i s_ik conj G_i(q̄_k).
        let e: [Complex; 8] = std::array::from_fn(|k| s[0][k] * g[0][k].conj() + s[1][k] * g[1][k].conj());
        let wq = ws.weights_at_poles(form, idx);
        let (mut sum, mut bound) = (zero, 0.0);
        for k in 0..8 {
            let t = e[k] * wq[k].0 * wq[k].1.conj() * ws.lv[k];
            sum += t;
            bound += abs1(t);
        }
        for j in 0..nw {
            let u = idx[j];
            let mut r = zero; // R(w_j) = −Σ_k (e_k du_kj + ē_k dl_kj)
            for k in 0..8 {
                r -= e[k] * ws.du[k][u] + e[k].conj() * ws.dl[k][u];
            }
            let t = alpha[j] * r * part.l[u];
            sum += t;
            bound += abs1(t);
        }
        if let Some(delay) = delay {
            let (c, b) = cross_term(&ws, delay, form, idx, alpha, &s, &g, &wq);
            sum += c;
            bound += b;
        }
        let value = 2.0 * sum.re;
        *o = value;
        // Written so that a NaN fails it.
        ok &= value.is_finite() && value > 0.0 && 2.0 * bound <= MAX_CANCELLATION * value;
    }
    ok
}

/// The delay's integrals `F(p) − F(0)`, `F(p) = ∫_a^b e^{−iωτ}/(ω − p) dω`
/// ([`DelayKernel`]), at every pole of the weighted outputs' integrand and
/// its conjugate: `(upper, lower)` per vehicle pole and per united weighting pole.
struct Delay {
    vehicle: [(Complex, Complex); 8],
    weighting: [(Complex, Complex); MAX_UNION],
}

impl Delay {
    /// From the vehicle's delay kernel (`y_k = (F(q_k) − F(0))/q_k`,
    /// `z_k = (F(q̄_k) − F(0))/q̄_k`) and the band part's table of the united
    /// weighting poles' values at delay `tau_s`.
    fn new(vehicle: &DelayKernel<8>, q: &[Complex; 8], part: &mut BandPart, tau_s: f64) -> Self {
        let zero = Complex::new(0.0, 0.0);
        let mut weighting = [(zero, zero); MAX_UNION];
        part.tau_table.values(tau_s, &mut weighting[..part.n]);
        Delay { vehicle: std::array::from_fn(|k| (vehicle.y[k] * q[k], vehicle.z[k] * q[k].conj())), weighting }
    }
}

/// The cross term `∫_a^b |W|²·2 Re{conj(G₁)G₂e^{−iωτ}} dω` of one weighted
/// output, halved (its `Σ res·(F − F(0))`, whose real part doubled is the
/// term), and the rounding bound of that sum. `P = W W* G₁* G₂ = O(ω⁻⁸)` has the
/// simple poles q_k (residue `s₂ₖ |W|²(q_k) conj G₁(q̄_k)`), q̄_k
/// (`s̄₁ₖ conj(|W|²(q_k)) G₂(q̄_k)`), w_j (`α_j conj G₁(w̄_j) G₂(w_j)`) and w̄_j
/// (`ᾱ_j conj G₁(w_j) G₂(w̄_j)`), so `∫ P e^{−iωτ} = Σ_p res_p F(p)`; the
/// residues sum to 0, so `F(0)` drops out.
#[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
fn cross_term(
    ws: &General,
    delay: &Delay,
    form: &PoleForm,
    idx: &[usize; MAX_POLES],
    alpha: &[Complex; MAX_POLES],
    s: &[[Complex; 8]; 2],
    g: &[[Complex; 8]; 2],
    wq: &[(Complex, Complex); 8],
) -> (Complex, f64) {
    let zero = Complex::new(0.0, 0.0);
    let (mut sum, mut bound) = (zero, 0.0);
    for k in 0..8 {
        let v = wq[k].0 * wq[k].1.conj();
        let (fu, fl) = delay.vehicle[k];
        let ru = s[1][k] * v * g[0][k].conj();
        let rl = s[0][k].conj() * v.conj() * g[1][k];
        sum += ru * fu + rl * fl;
        bound += abs1(ru) * abs1(fu) + abs1(rl) * abs1(fl);
    }
    for j in 0..form.len {
        let u = idx[j];
        // G_i(w_j) = −Σ_k s_ik du_kj, G_i(w̄_j) = −Σ_k s_ik conj dl_kj.
        let (mut gu, mut gl) = ([zero; 2], [zero; 2]);
        for i in 0..2 {
            for k in 0..8 {
                gu[i] -= s[i][k] * ws.du[k][u];
                gl[i] -= s[i][k] * ws.dl[k][u].conj();
            }
        }
        let (fu, fl) = delay.weighting[u];
        let ru = alpha[j] * gl[0].conj() * gu[1];
        let rl = alpha[j].conj() * gu[0].conj() * gl[1];
        sum += ru * fu + rl * fl;
        bound += abs1(ru) * abs1(fu) + abs1(rl) * abs1(fl);
    }
    (sum, bound)
}

/// The partial-fraction coefficients of `F_i = W·G_i` on the poles
/// `q_0..q_7, w_0..w_{n−1}` of the vehicle and of `weighting`:
/// `s_ik W(q_k)` and `ρ_j G_i(w_j)`, for `s[k] = s_ik` (module doc). Where
/// two of those poles nearly coincide these grow without bound (and cancel).
#[cfg_attr(any(not(test), target_arch = "wasm32"), allow(dead_code))] // the tests' Hermitian-form reference
pub(super) fn coefficients(
    q: &[Complex; 8],
    s: &[Complex; 8],
    weighting: Weighting,
) -> ([Complex; 8 + MAX_POLES], [Complex; 8 + MAX_POLES], usize) {
    let form = weighting.pole_form();
    let zero = Complex::new(0.0, 0.0);
    let (mut poles, mut c) = ([zero; 8 + MAX_POLES], [zero; 8 + MAX_POLES]);
    for k in 0..8 {
        let mut w = zero;
        for j in 0..form.len {
            w += form.residues[j] / (q[k] - form.poles[j]);
        }
        poles[k] = q[k];
        c[k] = s[k] * w;
    }
    for j in 0..form.len {
        let mut g = zero;
        for k in 0..8 {
            g += s[k] / (form.poles[j] - q[k]);
        }
        poles[8 + j] = form.poles[j];
        c[8 + j] = form.residues[j] * g;
    }
    (poles, c, 8 + form.len)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::modal::{DampedModes, ModalAnalysis};
    use crate::model::SystemMatrices;
    use crate::params::{Param, ParamValues};
    use crate::ride::Seat;
    use crate::road::Road;
    use crate::spectral::quadrature::quadrature_mean_squares;
    use crate::spectral::transfer::Receptance;
    use crate::spectral::{mean_squares_by_quadrature, Method, Response, ResponseAnalysis};

    fn vehicle(damper_scale: f64, x_seat: f64) -> (ParamValues, [OutputMap; N_RESPONSES]) {
        let m = ParamValues::table1();
        let p = m.with(Param::Cs1, m.get(Param::Cs1) * damper_scale).unwrap();
        let p = p.with(Param::Cs2, m.get(Param::Cs2) * damper_scale * 0.7).unwrap();
        (p, Response::ALL.map(|r| r.map(&p, &Seat { x_m: x_seat })))
    }

    /// The three pole–residue forms of one vehicle: modal, exact rank-one, exact adjugate.
    fn forms(p: &ParamValues) -> [(PoleResidue, Receptance); 3] {
        let sys = SystemMatrices::new(p);
        let modal = ModalAnalysis::new(&sys).unwrap();
        [
            (PoleResidue::modal(&sys, &modal).unwrap(), Receptance::Decoupled),
            (PoleResidue::exact(&sys, &DampedModes::from_modal(&sys, &modal).unwrap()).unwrap(), Receptance::Exact),
            (PoleResidue::exact(&sys, &DampedModes::new(&sys).unwrap()).unwrap(), Receptance::Exact),
        ]
    }

    /// `Σ_i ∫|F_i|²` as the Hermitian form `Σ_mn c_m c̄_n Γ_mn` of the partial
    /// fractions ([`coefficients`]) on the united poles, with its own logarithms:
    /// the same integral by other algebra (no residues of |W|²R).
    fn hermitian_reference(pr: &PoleResidue, map: &OutputMap, band: &Band) -> f64 {
        let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
        let mut total = 0.0;
        for i in 0..2 {
            let s: [Complex; 8] = std::array::from_fn(|k| rdot(&map.c, &(pr.residue(i, k) * (I * pr.poles[k]))));
            let (poles, c, n) = coefficients(&pr.poles, &s, map.weighting.unwrap());
            let l: Vec<Complex> =
                poles[..n].iter().map(|&p| log_ratio(Complex::new(b, 0.0) - p, Complex::new(a, 0.0) - p)).collect();
            let mut sum = Complex::new(0.0, 0.0);
            for m in 0..n {
                for k in 0..n {
                    sum += c[m] * c[k].conj() * (l[m] - l[k].conj()) / (poles[m] - poles[k].conj());
                }
            }
            total += sum.re;
        }
        total
    }

    fn weighted_keys() -> impl Iterator<Item = usize> {
        Response::ALL
            .iter()
            .enumerate()
            .filter(|(_, r)| matches!(r, Response::SeatAccelWk | Response::PitchAccelWe))
            .map(|(k, _)| k)
    }

    /// The paired and the general residue sums and the Hermitian form agree
    /// for every residue form, light to over-critical damping (ζ > 1: no
    /// mirror pairs, so the general sum), seat ahead of and behind the CG and
    /// narrow to very wide bands; the vehicle's L_k recovered from the kernel
    /// equal the logarithms formed directly.
    #[test]
    fn paired_general_and_hermitian_forms_agree() {
        let (mut paired_cases, mut modal_cases) = (0, 0);
        for (scale, x) in [(0.05, 0.0), (1.0, 0.8), (8.0, -1.2), (40.0, 0.3)] {
            let (p, maps) = vehicle(scale, x);
            for (pr, _) in forms(&p) {
                for band in [
                    Band::iso2631(),
                    Band::new(0.1, 1000.0).unwrap(),
                    Band::new(1e-3, 1e5).unwrap(),
                    Band::new(5.0, 7.0).unwrap(),
                ] {
                    let kernel = BandKernel::new(&pr.poles, &band);
                    let (lo, hi) = (band.lo_rad_s(), band.hi_rad_s());
                    for k in 0..8 {
                        let direct =
                            log_ratio(Complex::new(hi, 0.0) - pr.poles[k], Complex::new(lo, 0.0) - pr.poles[k]);
                        let recovered = kernel.v[k].conj() * pr.poles[k] + libm::log(hi / lo);
                        assert!(
                            (direct - recovered).norm() < 1e-14 * (1.0 + libm::log(hi / lo)),
                            "L_{k}: {direct} vs {recovered}"
                        );
                    }
                    let mask = bit(Weighting::Wk) | bit(Weighting::We);
                    let part = BandPart::new((lo.to_bits(), hi.to_bits(), mask), &band);
                    let mut general = [0.0; N_RESPONSES];
                    assert!(
                        general_integrals(&pr, &kernel, &part, None, &maps, &mut general),
                        "scale {scale} {band:?}"
                    );
                    let mut dispatched = [0.0; N_RESPONSES];
                    assert!(weighted_integrals(&pr, &kernel, None, &maps, &band, &mut dispatched));
                    let pairs = mirror_pairs(&pr.poles);
                    let modal = match &pr.residues {
                        Residues::Modal(m) if modal_pairs(&pr, m) => Some(m),
                        _ => None,
                    };
                    if let Some(pairs) = pairs {
                        let mut paired = [0.0; N_RESPONSES];
                        assert!(paired_integrals(&pr, &kernel, &part, &pairs, None, &maps, &mut paired));
                        if let Some(m) = modal {
                            let mut by_modes = [0.0; N_RESPONSES];
                            assert!(modal_integrals(&pr, m, &kernel, &part, &maps, &mut by_modes));
                            assert_eq!(by_modes, dispatched);
                            for k in weighted_keys() {
                                let (x, y) = (by_modes[k], paired[k]);
                                assert!(
                                    (x - y).abs() < 1e-13 * y,
                                    "scale {scale} {band:?}: modal {x:e} vs paired {y:e}"
                                );
                            }
                            modal_cases += 1;
                        } else {
                            assert_eq!(paired, dispatched);
                        }
                        paired_cases += 1;
                    } else {
                        assert_eq!(general, dispatched);
                    }
                    for k in weighted_keys() {
                        let h = hermitian_reference(&pr, &maps[k], &band);
                        let key = Response::ALL[k].info().key;
                        for (what, v) in [("general", general[k]), ("dispatched", dispatched[k])] {
                            assert!((v - h).abs() < 1e-11 * h, "scale {scale} {band:?} {key} {what}: {v:e} vs {h:e}");
                        }
                    }
                }
            }
            if scale >= 40.0 {
                let sys = SystemMatrices::new(&p);
                assert!(mirror_pairs(&PoleResidue::modal(&sys, &ModalAnalysis::new(&sys).unwrap()).unwrap().poles)
                    .is_none());
            }
        }
        assert!(paired_cases >= 20, "the paired sum ran in only {paired_cases} cases");
        assert!(modal_cases >= 8, "the modal sum ran in only {modal_cases} cases");
    }

    /// The modal form's sum ([`modal_integrals`]) against the paired one it
    /// factors, on 2000 random vehicles (all twelve parameters at CoV 0.2, the
    /// seat anywhere on the body): the same values to rounding, and where the
    /// paired sum trusts its result the modal one does too unless its bound,
    /// never below the paired one's, is near the limit.
    #[test]
    fn modal_sum_equals_the_paired_sum_on_random_vehicles() {
        let u = crate::montecarlo::Uncertainty::table1_with_cov(0.2).unwrap();
        let band = Band::iso2631();
        let mask = bit(Weighting::Wk) | bit(Weighting::We);
        let part = BandPart::new((band.lo_rad_s().to_bits(), band.hi_rad_s().to_bits(), mask), &band);
        let (mut worst, mut cases) = (0.0f64, 0);
        for i in 0..2000u64 {
            let (p, _) = u.draw(11, i).unwrap();
            let x_seat = -1.5 + 3.0 * (i as f64) / 2000.0;
            let maps = Response::ALL.map(|r| r.map(&p, &Seat { x_m: x_seat }));
            let sys = SystemMatrices::new(&p);
            let Ok(modal) = ModalAnalysis::new(&sys) else { continue };
            let pr = PoleResidue::modal(&sys, &modal).unwrap();
            let Residues::Modal(m) = &pr.residues else { unreachable!() };
            let (Some(pairs), true) = (mirror_pairs(&pr.poles), modal_pairs(&pr, m)) else { continue };
            let kernel = BandKernel::new(&pr.poles, &band);
            let (mut a, mut b) = ([0.0; N_RESPONSES], [0.0; N_RESPONSES]);
            let ok_modal = modal_integrals(&pr, m, &kernel, &part, &maps, &mut a);
            let ok_paired = paired_integrals(&pr, &kernel, &part, &pairs, None, &maps, &mut b);
            assert!(ok_modal == ok_paired, "vehicle {i}: trusted {ok_modal} vs {ok_paired}");
            for k in weighted_keys() {
                worst = worst.max((a[k] - b[k]).abs() / b[k]);
            }
            cases += 1;
        }
        eprintln!("modal vs paired weighted sums: worst {worst:.1e} over {cases} vehicles");
        assert!(cases > 1900 && worst < 1e-13, "{cases} vehicles, worst {worst:e}");
    }

    /// Against the adaptive quadrature (tolerance 1e-10) of the directly
    /// evaluated weighted PSD `|W(iω)|²·Σ_i|G_i|²`, product form of W.
    #[test]
    fn matches_quadrature_of_the_weighted_psd() {
        for (scale, x) in [(0.3, 0.0), (1.0, 1.0), (3.0, -1.5), (40.0, 0.0)] {
            let (p, maps) = vehicle(scale, x);
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            for (pr, kind) in forms(&p) {
                for band in [Band::iso2631(), Band::new(0.2, 3000.0).unwrap()] {
                    let mut closed = [0.0; N_RESPONSES];
                    assert!(weighted_integrals(
                        &pr,
                        &BandKernel::new(&pr.poles, &band),
                        None,
                        &maps,
                        &band,
                        &mut closed
                    ));
                    let quad = quadrature_mean_squares(&sys, &modal, &pr, &maps, &band, kind, None);
                    for k in weighted_keys() {
                        let key = Response::ALL[k].info().key;
                        assert!(
                            (closed[k] - quad[k]).abs() < 1e-8 * quad[k],
                            "{scale} {band:?} {key}: {:e} vs {:e}",
                            closed[k],
                            quad[k]
                        );
                    }
                }
            }
        }
    }

    /// A modal pole placed on one of Wk's poles (body bounce moved to
    /// f₆ = 3.35 Hz with ζ = 1/(2Q₆)) makes the partial fractions singular:
    /// the closed form refuses, the sample falls back to the quadrature, and
    /// the outputs equal the independent quadrature. A pole 1e-4 … 1e-2
    /// (relative) away gives the same outputs whichever path it takes.
    #[test]
    fn vehicle_pole_on_a_weighting_pole_falls_back() {
        let target = Weighting::Wk.pole_form().poles[6]; // ω₆ = 2π·3.35 Hz, Q₆ = 0.91
        let m = ParamValues::table1();
        let modal0 = ModalAnalysis::new(&SystemMatrices::new(&m)).unwrap();
        let (w0, z0) = (modal0.omega_rad_s[0], modal0.zeta_diagonal[0]);
        let (w_t, z_t) = (target.norm(), target.im / target.norm());
        let band = Band::iso2631();
        for offset in [0.0, 1e-4, 1e-3, 1e-2] {
            let alpha = w_t / w0 * (1.0 + offset);
            let beta = z_t / z0;
            let mut p = m;
            for k in [Param::Ks1, Param::Ks2, Param::Kt1, Param::Kt2] {
                p = p.with(k, m.get(k) * alpha * alpha).unwrap();
            }
            for c in [Param::Cs1, Param::Cs2] {
                p = p.with(c, m.get(c) * alpha * beta).unwrap();
            }
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let pr = PoleResidue::modal(&sys, &modal).unwrap();
            let gap = pr.poles.iter().map(|q| (q - target).norm() / target.norm()).fold(f64::INFINITY, f64::min);
            assert!(gap < 2.0 * offset + 1e-12, "offset {offset}: the pole is {gap:e} from Wk's");
            let maps = Response::ALL.map(|r| r.map(&p, &Seat::default()));
            let mut closed = [0.0; N_RESPONSES];
            let trusted = weighted_integrals(&pr, &BandKernel::new(&pr.poles, &band), None, &maps, &band, &mut closed);
            if offset == 0.0 {
                assert!(!trusted, "a coincident pole must not be trusted: {closed:?}");
            }
            let a = ResponseAnalysis::new(&p, &Road::default(), &band, Method::Modal).unwrap();
            assert_eq!(a.used_quadrature, !trusted);
            let q = mean_squares_by_quadrature(&p, &Road::default(), &band, Method::Modal, &Seat::default()).unwrap();
            for (k, r) in Response::ALL.iter().enumerate() {
                let (x, y) = (a.mean_square[k], q[k]);
                assert!(
                    (x - y).abs() < 1e-8 * y,
                    "offset {offset} {}: {x:e} vs {y:e} (closed form trusted: {trusted})",
                    r.info().key
                );
            }
        }
    }

    /// The delayed rear input: the weighted outputs with the cross term
    /// against the adaptive quadrature of the directly evaluated delayed
    /// weighted PSD `|W|²·|G₁ + G₂e^{−iωτ}|²`, every residue form, speeds
    /// 1–100 m/s (τ from 0.03 to 3 s), seat at and off the CG.
    #[test]
    fn delayed_matches_quadrature_of_the_weighted_psd() {
        let mut worst = 0.0f64;
        let mut paired_cases = 0;
        for (scale, x) in [(1.0, 0.0), (0.3, 1.0), (40.0, -1.0)] {
            let (p, maps) = vehicle(scale, x);
            let sys = SystemMatrices::new(&p);
            let modal = ModalAnalysis::new(&sys).unwrap();
            let wheelbase = p.get(Param::L1) + p.get(Param::L2);
            for (pr, kind) in forms(&p) {
                for band in [Band::iso2631(), Band::new(0.2, 3000.0).unwrap()] {
                    for speed in [1.0, 5.0, 20.0, 100.0] {
                        let tau = wheelbase / speed;
                        let kernel = BandKernel::new(&pr.poles, &band);
                        let vehicle = DelayKernel::new(&pr.poles, &band, tau);
                        let mut closed = [0.0; N_RESPONSES];
                        let trusted =
                            weighted_integrals(&pr, &kernel, Some((&vehicle, tau)), &maps, &band, &mut closed);
                        assert!(trusted, "scale {scale} {band:?} v {speed}: {closed:?}");
                        // The general sum on the same vehicle (the paired one ran where the poles pair).
                        let mask = bit(Weighting::Wk) | bit(Weighting::We);
                        let mut part =
                            BandPart::new((band.lo_rad_s().to_bits(), band.hi_rad_s().to_bits(), mask), &band);
                        let delay = Delay::new(&vehicle, &pr.poles, &mut part, tau);
                        let mut general = [0.0; N_RESPONSES];
                        assert!(general_integrals(&pr, &kernel, &part, Some(&delay), &maps, &mut general));
                        paired_cases += usize::from(mirror_pairs(&pr.poles).is_some());
                        let quad = quadrature_mean_squares(&sys, &modal, &pr, &maps, &band, kind, Some(tau));
                        for k in weighted_keys() {
                            let key = Response::ALL[k].info().key;
                            let err = (closed[k] - quad[k]).abs() / quad[k];
                            assert!((closed[k] - general[k]).abs() < 1e-11 * general[k], "{key}: paired vs general");
                            assert!(err < 1e-8, "{scale} {band:?} v {speed} {key}: {:e} vs {:e}", closed[k], quad[k]);
                            worst = worst.max(err);
                        }
                    }
                }
            }
        }
        eprintln!("delayed weighted vs quadrature: worst {worst:e}");
        assert!(paired_cases >= 20, "the paired delayed sum ran in only {paired_cases} cases");
    }
}
