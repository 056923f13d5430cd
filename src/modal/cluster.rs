//! Close natural frequencies and eq. (14): which modes the modal method keeps
//! coupled, and what ζ_j then means.
//!
//! Eq. (14) keeps only the diagonal of the modal damping matrix
//! `C̃ = ΦᵀCΦ` (1/s for mass-normalised φ_j): `c̃_jj = 2ζ_jω_j`. Inside a
//! group of coincident natural frequencies the mode shapes are arbitrary up
//! to a rotation, and the diagonal of C̃, hence ζ_j and the decoupled
//! receptance `Σ_j φ_jφ_jᵀ H_j(ω)` of eq. (17), depends on which rotation the
//! eigen-solver returned; close to a coincidence it depends on the
//! parameters steeply. What the decoupling drops, for modes j < k
//! (ω_j ≤ ω_k, rad/s), is measured by
//!
//! `ε_jk = |c̃_jk| ω_k / (ω_k² − ω_j²)`,
//!
//! the first-order change of mode j's resonance by its damping coupling to
//! mode k. For each gap g between the ascending modes g and g + 1 the
//! coupling across it is
//!
//! `ε_g² = Σ_{j ≤ g < k} ω_k² (c̃_jk² + η² c̃_jj c̃_kk) / (ω_k² − ω_j²)²`:
//!
//! the root sum of squares of ε_jk over the pairs the gap separates, plus a
//! floor `η √(c̃_jj c̃_kk) ω_k/(ω_k² − ω_j²) ≈ η √(ζ_jζ_k) ω/Δω` ([`OVERLAP_FLOOR`],
//! a modal-overlap factor) that makes ε_g grow without bound as the gap
//! closes even where the damping coupling vanishes. Sums over coincident
//! modes are traces, so ε_g does not depend on the basis inside any group of
//! coincident modes on either side, and it is continuous wherever
//! ω_g < ω_{g+1}.
//!
//! The gap's weight `w_g` is 0 up to ε_g = [`COUPLING_ONSET`], 1 from
//! [`COUPLING_FULL`] on, and the smoothstep `3t² − 2t³` of
//! `t = ln(ε_g/ε_on)/ln(ε_full/ε_on)` between. For `s ∈ (0, 1]` the gaps with
//! `w_g ≥ s` join their modes into clusters (runs of consecutive modes); the
//! modal method's result is the integral over s of the result for that
//! partition ([`Level`]: at most four distinct partitions), in which each
//! cluster S keeps its block of C̃ — the receptance
//! `Φ_S (Ω_S² − ω²I + iωC̃_SS)⁻¹ Φ_Sᵀ` of the cluster's invariant subspace,
//! which does not depend on the basis inside it — and C̃ between clusters is
//! dropped as in eq. (14). With a single active gap this is
//! `(1 − w)·decoupled + w·coupled`. Every partition's damping
//! `M Φ C̃_P Φᵀ M` is the Schur product of C̃ with a positive semidefinite 0/1
//! block pattern, so it stays positive semidefinite (a passive vehicle).
//! When every weight is 0, nothing is coupled and the method is eq. (14)'s,
//! computed exactly as before.
//!
//! A partition's ζ_j are eq. (14)'s for single modes and, for a cluster, its
//! block's true damping ratios `−Re λ/|λ|` (λ the roots of
//! `det(λ²I + λC̃_SS + Ω_S²) = 0`; for an overdamped pair of real roots
//! `−(λ₁ + λ₂)/(2√(λ₁λ₂))`) in ascending order: inside a cluster a damping
//! ratio belongs to no single undamped mode, and sorted values are the
//! continuous way to list a set. The reported ζ_j are the same integral over
//! s of the partitions' ζ_j.

use super::damped::group_modes;
use crate::error::{Error, Result};
use crate::model::SystemMatrices;
use crate::numerics::Complex;
use nalgebra::{DMatrix, Matrix4};

/// ε_g below which a gap is not coupled at all (eq. 14 exactly). The paper's
/// study (Table 1 means, CoV 0.1, N = 10 000, seed 1) reaches 1.53.
pub const COUPLING_ONSET: f64 = 2.0;
/// ε_g from which a gap is fully coupled.
pub const COUPLING_FULL: f64 = 10.0;
/// η of the modal-overlap floor in ε_g.
pub const OVERLAP_FLOOR: f64 = 0.01;

/// Gaps between the four ascending modes.
const N_GAPS: usize = 3;

/// The coupled gaps of one vehicle and the partitions the modal method
/// averages over (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// ε_g of the gaps between modes (1, 2), (2, 3), (3, 4).
    pub gap_epsilon: [f64; N_GAPS],
    /// w_g of those gaps, in [0, 1], at least one positive.
    pub gap_weight: [f64; N_GAPS],
    levels: [Level; 4],
    n_levels: usize,
}

/// One partition of the modes into clusters, with its share of the result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Share in (0, 1]; the shares of a vehicle's levels sum to 1.
    pub weight: f64,
    /// Bit g set: modes g and g + 1 (0-based, ascending) are in one cluster;
    /// 0 is the decoupled partition of eq. (14).
    pub joined: u8,
    /// The partition's damping in z: `M Φ C̃_P Φᵀ M`, C̃ kept within clusters only
    /// (units of [C]).
    pub damping: Matrix4<f64>,
    /// The partition's damping ratios (eq. 14 for single modes, a cluster's
    /// true ratios ascending).
    pub zeta: [f64; 4],
}

impl Coupling {
    /// The gaps' ε and weights and, if any weight is positive, the levels.
    /// `omega` ascending (rad/s), `zeta_diagonal` eq. (14)'s.
    pub(super) fn new(
        sys: &SystemMatrices,
        shapes: &Matrix4<f64>,
        omega: &[f64; 4],
        zeta_diagonal: &[f64; 4],
    ) -> Result<Option<Coupling>> {
        let ct = shapes.transpose() * sys.damping * shapes;
        let gap_epsilon = gap_epsilon(&ct, omega);
        let gap_weight = gap_epsilon.map(weight);
        if gap_weight.iter().all(|&w| w == 0.0) {
            return Ok(None);
        }
        let mut levels = [Level { weight: 0.0, joined: 0, damping: Matrix4::zeros(), zeta: [0.0; 4] }; 4];
        let mut n_levels = 0;
        // Distinct positive weights, ascending: v_1 < … < v_m. Level i covers
        // s ∈ (v_{i−1}, v_i] and joins the gaps with w_g ≥ v_i; s ∈ (v_m, 1]
        // joins none.
        let mut values: Vec<f64> = gap_weight.iter().copied().filter(|&w| w > 0.0).collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        let mut below = 0.0;
        for &v in &values {
            let joined = (0..N_GAPS).filter(|&g| gap_weight[g] >= v).fold(0u8, |m, g| m | 1 << g);
            levels[n_levels] = level(sys, shapes, &ct, omega, zeta_diagonal, v - below, joined)?;
            n_levels += 1;
            below = v;
        }
        if below < 1.0 {
            levels[n_levels] = level(sys, shapes, &ct, omega, zeta_diagonal, 1.0 - below, 0)?;
            n_levels += 1;
        }
        Ok(Some(Coupling { gap_epsilon, gap_weight, levels, n_levels }))
    }

    /// The partitions and their shares.
    pub fn levels(&self) -> &[Level] {
        &self.levels[..self.n_levels]
    }

    /// The reported damping ratios: the levels' ζ weighted by their shares.
    pub fn zeta(&self) -> [f64; 4] {
        let mut z = [0.0; 4];
        for l in self.levels() {
            for (zj, lj) in z.iter_mut().zip(l.zeta) {
                *zj += l.weight * lj;
            }
        }
        z
    }

    /// Total share of the partitions in which mode `j` (0-based) is a cluster
    /// of its own, so that eq. (14)'s ζ_j enters the result.
    pub fn single_share(&self, j: usize) -> f64 {
        let alone = |joined: u8| (j == 0 || joined & 1 << (j - 1) == 0) && (j == 3 || joined & 1 << j == 0);
        self.levels().iter().filter(|l| alone(l.joined)).map(|l| l.weight).sum()
    }

    /// `sys` with the damping of a level's partition.
    pub fn system(sys: &SystemMatrices, level: &Level) -> SystemMatrices {
        SystemMatrices { damping: level.damping, ..sys.clone() }
    }
}

/// True unless the bound `|c̃_jk| ≤ √(c̃_jj c̃_kk)` (C̃ is positive
/// semidefinite) shows every ε_g below [`COUPLING_ONSET`]: each of the six
/// pairs' terms `(1 + η²) c̃_jj c̃_kk ω_k²/(ω_k² − ω_j²)²` below a sixth of
/// ε_on², so that any gap's sum is below ε_on². Needs only eq. (14)'s
/// diagonal and ω² (ascending), without divisions: the per-sample test that
/// keeps the decoupled path as fast as before.
pub(super) fn may_couple(c_diagonal: &[f64; 4], omega2: &[f64; 4]) -> bool {
    let limit = COUPLING_ONSET * COUPLING_ONSET / (6.0 * (1.0 + OVERLAP_FLOOR * OVERLAP_FLOOR));
    for j in 0..4 {
        for k in j + 1..4 {
            let d = omega2[k] - omega2[j];
            // `!(a < b)` so that a NaN takes the full computation.
            if !(c_diagonal[j] * c_diagonal[k] * omega2[k] < limit * d * d) {
                return true;
            }
        }
    }
    false
}

/// ε_g of the three gaps from C̃ and ω (ascending, rad/s); infinite for a gap
/// of exactly coincident frequencies.
pub fn gap_epsilon(ct: &Matrix4<f64>, omega: &[f64; 4]) -> [f64; N_GAPS] {
    let eta2 = OVERLAP_FLOOR * OVERLAP_FLOOR;
    let mut pair = [[0.0; 4]; 4];
    for j in 0..4 {
        for k in j + 1..4 {
            let (wj2, wk2) = (omega[j] * omega[j], omega[k] * omega[k]);
            let d = wk2 - wj2;
            let num = wk2 * (ct[(j, k)] * ct[(j, k)] + eta2 * ct[(j, j)] * ct[(k, k)]);
            pair[j][k] = if d > 0.0 { num / (d * d) } else { f64::INFINITY };
        }
    }
    std::array::from_fn(|g| {
        let mut s = 0.0;
        for row in pair.iter().take(g + 1) {
            for x in &row[g + 1..] {
                s += x;
            }
        }
        s.sqrt()
    })
}

/// w(ε): 0 up to ε_on, 1 from ε_full, the smoothstep of ln ε between
/// (continuous with its first derivative). NaN gives 1 (coupled).
pub fn weight(eps: f64) -> f64 {
    if eps <= COUPLING_ONSET {
        return 0.0;
    }
    if !(eps < COUPLING_FULL) {
        return 1.0;
    }
    let t = libm::log(eps / COUPLING_ONSET) / libm::log(COUPLING_FULL / COUPLING_ONSET);
    t * t * (3.0 - 2.0 * t)
}

/// The runs of consecutive modes that `joined` puts together, as inclusive
/// (first, last) pairs (0-based), single modes included.
pub fn clusters(joined: u8) -> impl Iterator<Item = (usize, usize)> {
    let mut start = 0;
    (0..4).filter_map(move |j| {
        if j < 3 && joined & 1 << j != 0 {
            return None;
        }
        let run = (start, j);
        start = j + 1;
        Some(run)
    })
}

/// The partition `joined` with share `weight`: its damping and its ζ.
fn level(
    sys: &SystemMatrices,
    shapes: &Matrix4<f64>,
    ct: &Matrix4<f64>,
    omega: &[f64; 4],
    zeta_diagonal: &[f64; 4],
    weight: f64,
    joined: u8,
) -> Result<Level> {
    let mut kept = Matrix4::zeros();
    let mut zeta = *zeta_diagonal;
    for (a, b) in clusters(joined) {
        for j in a..=b {
            for k in a..=b {
                kept[(j, k)] = ct[(j, k)];
            }
        }
        if b > a {
            zeta[a..=b].copy_from_slice(&cluster_zeta(ct, omega, a, b)?);
        }
    }
    let m_phi = Matrix4::from_fn(|i, j| sys.mass_diag[i] * shapes[(i, j)]);
    let c = m_phi * kept * m_phi.transpose();
    let damping = (c + c.transpose()) * 0.5;
    Ok(Level { weight, joined, damping, zeta })
}

/// The true damping ratios of the cluster of modes `a..=b`, ascending: the
/// eigenvalues of its block's state matrix `[0 I; −Ω_S² −C̃_SS]` (real Schur
/// form), grouped into modes as the exact damped modes are.
fn cluster_zeta(ct: &Matrix4<f64>, omega: &[f64; 4], a: usize, b: usize) -> Result<Vec<f64>> {
    let n = b - a + 1;
    let state = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => {
            if i - n == j {
                -omega[a + j] * omega[a + j]
            } else {
                0.0
            }
        }
        (false, false) => -ct[(a + i - n, a + j - n)],
    });
    let schur = nalgebra::linalg::Schur::try_new(state, f64::EPSILON, 10_000)
        .ok_or_else(|| Error::numerical("modal analysis", "the Schur decomposition of a cluster did not converge"))?;
    let ev: Vec<Complex> = schur.complex_eigenvalues().iter().copied().collect();
    let modes = group_modes(&ev);
    if modes.len() != n || modes.iter().any(|m| !(m.zeta.is_finite() && m.zeta > 0.0)) {
        return Err(Error::numerical(
            "modal analysis",
            format!("the cluster of modes {}–{} does not form {n} damped modes", a + 1, b + 1),
        ));
    }
    let mut z: Vec<f64> = modes.iter().map(|m| m.zeta).collect();
    z.sort_by(f64::total_cmp);
    Ok(z)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::modal::{DampedModes, ModalAnalysis};
    use crate::params::{Param, ParamValues};

    /// Two identical quarter cars joined by the body (I_s = m_s l1 l2) with
    /// different dampers: both pairs of frequencies coincide.
    fn symmetric() -> ParamValues {
        let mut p = ParamValues::table1();
        for (q, v) in [
            (Param::L1, 1.5),
            (Param::L2, 1.5),
            (Param::Ms, 1500.0),
            (Param::Is, 3375.0),
            (Param::Mu1, 100.0),
            (Param::Mu2, 100.0),
            (Param::Ks1, 30000.0),
            (Param::Ks2, 30000.0),
            (Param::Kt1, 200000.0),
            (Param::Kt2, 200000.0),
            (Param::Cs1, 500.0),
            (Param::Cs2, 3000.0),
        ] {
            p = p.with(q, v).unwrap();
        }
        p
    }

    fn all_levels(sys: &SystemMatrices, m: &ModalAnalysis, joined: u8) -> Level {
        let ct = m.shapes.transpose() * sys.damping * m.shapes;
        level(sys, &m.shapes, &ct, &m.omega_rad_s, &m.zeta_diagonal, 1.0, joined).unwrap()
    }

    /// Rotating the computed shapes inside each coincident pair (any basis is
    /// as good there) changes eq. (14)'s diagonal but not ε, a partition's
    /// damping or its ζ: they are invariant by construction.
    #[test]
    fn a_rotation_inside_a_coincident_pair_changes_nothing_but_eq14() {
        let sys = SystemMatrices::new(&symmetric());
        let m = ModalAnalysis::new(&sys).unwrap();
        let (c, s) = (0.6f64, 0.8f64);
        let mut rotated = m.shapes;
        for (a, b) in [(0, 1), (2, 3)] {
            let (pa, pb) = (m.shapes.column(a).into_owned(), m.shapes.column(b).into_owned());
            rotated.set_column(a, &(pa * c + pb * s));
            rotated.set_column(b, &(pb * c - pa * s));
        }
        let r = ModalAnalysis { shapes: rotated, ..m.clone() };
        let ct = |m: &ModalAnalysis| m.shapes.transpose() * sys.damping * m.shapes;
        let diag = |m: &ModalAnalysis| std::array::from_fn::<f64, 4, _>(|j| ct(m)[(j, j)]);
        assert!((diag(&m)[0] - diag(&r)[0]).abs() > 0.1 * diag(&m)[0], "eq. (14) depends on the basis");
        let (e, f) = (gap_epsilon(&ct(&m), &m.omega_rad_s), gap_epsilon(&ct(&r), &r.omega_rad_s));
        assert!((e[1] - f[1]).abs() < 1e-12 * e[1] && e[0] > 1e10 && f[0] > 1e10, "{e:?} vs {f:?}");
        let rz: [f64; 4] = std::array::from_fn(|j| diag(&r)[j] / (2.0 * r.omega_rad_s[j]));
        let r = ModalAnalysis { zeta_diagonal: rz, ..r };
        let (a, b) = (all_levels(&sys, &m, 0b101), all_levels(&sys, &r, 0b101));
        assert!((a.damping - b.damping).abs().max() < 1e-12 * sys.damping.abs().max());
        for j in 0..4 {
            assert!((a.zeta[j] - b.zeta[j]).abs() < 1e-12, "ζ{}: {} vs {}", j + 1, a.zeta[j], b.zeta[j]);
        }
    }

    /// The partitions' damping and ζ against the vehicle's own: all modes in
    /// one cluster is the true damping [C]; the decoupled partition's exact
    /// damped modes are eq. (14)'s; a cluster's ζ are the damped modes of the
    /// vehicle with its partition's damping (8 × 8 Schur, another code path).
    /// Each partition's damping is positive semidefinite.
    #[test]
    fn partitions_reproduce_the_damping_they_keep() {
        for p in [ParamValues::table1(), symmetric()] {
            let sys = SystemMatrices::new(&p);
            let m = ModalAnalysis::new(&sys).unwrap();
            let all = all_levels(&sys, &m, 0b111);
            assert!((all.damping - sys.damping).abs().max() < 1e-12 * sys.damping.abs().max());
            for joined in [0u8, 0b001, 0b101, 0b011, 0b111] {
                let l = all_levels(&sys, &m, joined);
                let eig = nalgebra::SymmetricEigen::new(l.damping).eigenvalues;
                assert!(eig.iter().all(|&x| x > -1e-12 * sys.damping.abs().max()), "{joined:b}: {eig:?}");
                let exact = DampedModes::new(&Coupling::system(&sys, &l)).unwrap();
                let mut want: Vec<f64> = exact.modes.iter().map(|d| d.zeta).collect();
                let mut got = l.zeta.to_vec();
                want.sort_by(f64::total_cmp);
                got.sort_by(f64::total_cmp);
                for (g, w) in got.iter().zip(&want) {
                    assert!((g - w).abs() < 1e-9 * w, "{joined:b}: ζ {got:?} vs the partition's damped modes {want:?}");
                }
                for (a, b) in clusters(joined) {
                    assert!(l.zeta[a..=b].windows(2).all(|w| w[0] <= w[1]), "{joined:b}: {:?}", l.zeta);
                }
            }
        }
    }

    /// Shares are positive and sum to 1; the cheap bound never misses a
    /// coupled gap (random vehicles, each parameter ×1/3…×3, and vehicles
    /// near the symmetric coincidence).
    #[test]
    fn shares_sum_to_one_and_the_bound_is_safe() {
        let mut rng = 0x2545f4914f6cdd1du64;
        let mut uniform = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut coupled = 0;
        for i in 0..4000 {
            let base = if i % 2 == 0 { ParamValues::table1() } else { symmetric() };
            let spread = if i % 2 == 0 { 1.0986 } else { 0.05 };
            let v: [f64; 12] = std::array::from_fn(|k| base.as_array()[k] * (spread * (2.0 * uniform() - 1.0)).exp());
            let Ok(p) = ParamValues::new(v) else { continue };
            let sys = SystemMatrices::new(&p);
            let m = ModalAnalysis::new(&sys).unwrap();
            let eps = m.gap_epsilon(&sys);
            assert_eq!(m.coupling.is_some(), eps.iter().any(|&e| e > COUPLING_ONSET), "{eps:?}");
            if let Some(c) = &m.coupling {
                coupled += 1;
                let total: f64 = c.levels().iter().map(|l| l.weight).sum();
                assert!((total - 1.0).abs() < 1e-15 && c.levels().iter().all(|l| l.weight > 0.0));
            }
        }
        assert!(coupled > 100, "only {coupled} coupled vehicles");
    }

    #[test]
    fn weight_is_continuous_and_monotone() {
        assert_eq!(weight(COUPLING_ONSET), 0.0);
        assert_eq!(weight(COUPLING_FULL), 1.0);
        assert_eq!(weight(f64::INFINITY), 1.0);
        assert_eq!(weight(f64::NAN), 1.0);
        let n = 10_000;
        let mut last = 0.0;
        for i in 0..=n {
            let e = COUPLING_ONSET * (COUPLING_FULL / COUPLING_ONSET).powf(i as f64 / n as f64);
            let w = weight(e);
            assert!(w >= last && w - last < 2e-4, "ε = {e}: {last} -> {w}");
            last = w;
        }
        assert!((last - 1.0).abs() < 1e-12);
    }

    #[test]
    fn clusters_are_runs_of_joined_gaps() {
        let runs = |m: u8| clusters(m).collect::<Vec<_>>();
        assert_eq!(runs(0), vec![(0, 0), (1, 1), (2, 2), (3, 3)]);
        assert_eq!(runs(0b001), vec![(0, 1), (2, 2), (3, 3)]);
        assert_eq!(runs(0b101), vec![(0, 1), (2, 3)]);
        assert_eq!(runs(0b011), vec![(0, 2), (3, 3)]);
        assert_eq!(runs(0b111), vec![(0, 3)]);
    }
}
