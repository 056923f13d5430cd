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
//!
//! With the delayed rear input (`road.rear_input = "delayed"`, τ = (l1 + l2)/v
//! per vehicle) every PSD gains the cross term `2 Re{conj(G₁)G₂e^{−iωτ}}`;
//! its band integral is closed form too, in exponential integrals of complex
//! argument (`delay.rs`), on every path above.

mod delay; // the wheelbase delay's cross term: its band integrals in closed form
mod integrals; // the closed-form band integrals, one form per kind of residues
mod kernel; // the band kernel of a pole set
mod pole_residue; // the pole–residue form of either method
mod quadrature; // the fallback: adaptive quadrature of the PSD
mod response; // the outputs, as maps of z and the road
mod tau_table; // fixed poles' delay values as Chebyshev series in τ
mod transfer; // transfer functions and PSDs evaluated directly
mod weighted; // the weighted outputs' band integrals in closed form
mod weighting; // ISO 2631-1 frequency weightings

pub use pole_residue::PoleResidue;
pub use quadrature::mean_squares_by_quadrature;
pub use response::{Response, ResponseInfo, N_RESPONSES};
use transfer::{delay_of, Receptance};
pub use transfer::{direct_transfer, response_psd};
pub use weighting::Weighting;

use crate::error::{Error, Result};
use crate::modal::{Coupling, DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::Complex;
use crate::params::ParamValues;
use crate::ride::Seat;
use crate::road::{Band, Road};
use delay::DelayKernel;
use integrals::{modal_basis_integrals, pole_basis_integrals, rank_one_integrals};
use kernel::BandKernel;
use nalgebra::Vector4;
use pole_residue::Residues;
use quadrature::quadrature_mean_squares;
use response::fill_derived;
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

type CVec4 = Vector4<Complex>;

const I: Complex = Complex::new(0.0, 1.0);

/// `c·z` for real `c` and complex `z`.
#[inline]
fn rdot(c: &Vector4<f64>, z: &CVec4) -> Complex {
    Complex::new(
        c[0] * z[0].re + c[1] * z[1].re + c[2] * z[2].re + c[3] * z[3].re,
        c[0] * z[0].im + c[1] * z[1].im + c[2] * z[2].im + c[3] * z[3].im,
    )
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

/// What [`ResponseAnalysis::with_options`] computes besides the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Options {
    /// Compute the exact damped modes for the modal method too.
    pub damped_modes: bool,
    /// Where the seat-acceleration outputs are read.
    pub seat: Seat,
}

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
        Self::with_options(
            p,
            road,
            band,
            method,
            &Options { damped_modes: method == Method::Exact, ..Options::default() },
        )
    }

    /// As [`ResponseAnalysis::new`], with the seat where `options` puts it,
    /// and optionally the exact damped modes for the modal method too.
    ///
    /// The modal method with coupled clusters of close modes
    /// ([`ModalAnalysis::coupling`]) is the share-weighted sum over its
    /// partitions ([`Level`]): the decoupled partition by eq. (17) as without
    /// coupling, each other one as the exact receptance of the vehicle with
    /// that partition's damping `M Φ C̃_P Φᵀ M` (C̃ kept within clusters).
    ///
    /// [`Level`]: crate::modal::Level
    pub fn with_options(p: &ParamValues, road: &Road, band: &Band, method: Method, options: &Options) -> Result<Self> {
        let damped_modes = options.damped_modes;
        let sys = SystemMatrices::new(p);
        let modal = ModalAnalysis::new(&sys)?;
        check_damping(&modal.zeta)?;
        if let Some(c) = &modal.coupling {
            // Eq. (14)'s own ratios enter wherever a mode is decoupled in some partition.
            let used: [f64; 4] =
                std::array::from_fn(|j| if c.single_share(j) > 0.0 { modal.zeta_diagonal[j] } else { 1.0 });
            check_damping(&used)?;
        }
        let damped =
            if damped_modes || method == Method::Exact { Some(DampedModes::from_modal(&sys, &modal)?) } else { None };
        let maps = Response::ALL.map(|r| r.map(p, &options.seat));
        let scale = 2.0 * road.velocity_psd();
        let input = Input { scale, tau: delay_of(p, road) };
        let (mean_square, used_quadrature) = match (method, &modal.coupling) {
            (Method::Modal, None) => {
                let pr = PoleResidue::modal(&sys, &modal)?;
                band_mean_squares(&sys, &modal, &pr, &maps, band, Receptance::Decoupled, input)?
            }
            (Method::Modal, Some(c)) => coupled_mean_squares(&sys, &modal, c, &maps, band, input)?,
            (Method::Exact, _) => {
                let pr = PoleResidue::exact(&sys, damped.as_ref().expect("computed above"))?;
                band_mean_squares(&sys, &modal, &pr, &maps, band, Receptance::Exact, input)?
            }
        };
        Ok(ResponseAnalysis { modal, damped, mean_square, used_quadrature })
    }

    /// True when the modal analysis coupled a cluster of close modes: the
    /// ζ outputs, and for the modal method the mean squares, are then those of
    /// [`Coupling`].
    pub fn modal_coupled(&self) -> bool {
        self.modal.coupling.is_some()
    }
}

/// The modal method's mean squares with coupled clusters: the partitions'
/// share-weighted sum (see [`ResponseAnalysis::with_options`]), and whether
/// any partition used the quadrature. Kept out of line: it is the rare path.
#[cold]
#[inline(never)]
fn coupled_mean_squares(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    coupling: &Coupling,
    maps: &[response::OutputMap; N_RESPONSES],
    band: &Band,
    input: Input,
) -> Result<([f64; N_RESPONSES], bool)> {
    let mut sum = [0.0; N_RESPONSES];
    let mut any_quadrature = false;
    for level in coupling.levels() {
        let (ms, quadrature) = if level.joined == 0 {
            let pr = PoleResidue::modal(sys, modal)?;
            band_mean_squares(sys, modal, &pr, maps, band, Receptance::Decoupled, input)?
        } else {
            let sys_p = Coupling::system(sys, level);
            let pr = PoleResidue::exact(&sys_p, &DampedModes::from_modal(&sys_p, modal)?)?;
            band_mean_squares(&sys_p, modal, &pr, maps, band, Receptance::Exact, input)?
        };
        for (s, x) in sum.iter_mut().zip(ms) {
            *s += level.weight * x;
        }
        any_quadrature |= quadrature;
    }
    Ok((sum, any_quadrature))
}

/// Refuse damping ratios outside [[`MIN_MODAL_ZETA`], [`MAX_MODAL_ZETA`]].
fn check_damping(zeta: &[f64; 4]) -> Result<()> {
    if let Some(j) = zeta.iter().position(|z| !(*z >= MIN_MODAL_ZETA)) {
        return Err(Error::numerical(
            "mean squares",
            format!("mode {} is practically undamped (ζ = {:.1e} < {MIN_MODAL_ZETA:e}): its resonance makes the mean squares arbitrarily large", j + 1, zeta[j]),
        ));
    }
    if let Some(j) = zeta.iter().position(|z| *z > MAX_MODAL_ZETA) {
        return Err(Error::numerical(
            "mean squares",
            format!("mode {} is overdamped {:.1e}-fold (ζ > {MAX_MODAL_ZETA}): its poles spread too far apart to be resolved accurately", j + 1, zeta[j]),
        ));
    }
    Ok(())
}

/// The road input of one vehicle: `scale` = 2·A_b·v (both signs of ω times
/// the road velocity's PSD) and the wheelbase delay τ, s, if the rear input
/// is delayed.
#[derive(Debug, Clone, Copy)]
struct Input {
    scale: f64,
    tau: Option<f64>,
}

/// The mean squares of one receptance (eqs. 18–21) times `input.scale` = 2·A_b·v:
/// closed form from its pole–residue form `pr` (with the delay's cross term
/// if `input.tau`), or adaptive quadrature of its PSD when the poles nearly
/// coincide or the partial fractions cancel too much; and whether the
/// quadrature was used.
fn band_mean_squares(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    pr: &PoleResidue,
    maps: &[response::OutputMap; N_RESPONSES],
    band: &Band,
    kind: Receptance,
    input: Input,
) -> Result<([f64; N_RESPONSES], bool)> {
    let Input { scale, tau } = input;
    let mut mean_square = [0.0; N_RESPONSES];
    let mut ok = pr.min_relative_separation() >= MIN_POLE_SEPARATION;
    let mut weighted_fallback = false;
    if ok {
        let kernel = BandKernel::new(&pr.poles, band);
        let delay = tau.map(|t| DelayKernel::new(&pr.poles, band, t));
        let delay = delay.as_ref();
        // The integral form follows the form the residues came in.
        let (mut ms, worst) = match &pr.residues {
            Residues::Modal(m) => modal_basis_integrals(pr, m, &kernel, delay, maps),
            Residues::RankOne(r) => rank_one_integrals(pr, r, &kernel, delay, maps),
            Residues::Full(_) => pole_basis_integrals(pr, &kernel, delay, maps),
        };
        // The weighted outputs on the poles of vehicle and weighting together; where
        // those partial fractions are not trusted, by quadrature of their PSDs.
        let weighted_delay = delay.zip(tau);
        weighted_fallback = !weighted::weighted_integrals(pr, &kernel, weighted_delay, maps, band, &mut ms);
        mean_square = ms.map(|x| scale * x);
        if weighted_fallback {
            weighted_by_quadrature(sys, modal, pr, maps, band, kind, input, &mut mean_square);
        }
        fill_derived(&mut mean_square, maps);
        ok = mean_square.iter().all(|x| x.is_finite() && *x > 0.0) && worst <= MAX_CANCELLATION;
    }
    if !ok {
        mean_square = quadrature_mean_squares(sys, modal, pr, maps, band, kind, tau);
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
    Ok((mean_square, !ok || weighted_fallback))
}

/// The frequency-weighted outputs by adaptive quadrature of their PSDs (with
/// the delay's cross term and its break points, if delayed): the fallback
/// where their closed form ([`weighted::weighted_integrals`]) is not trusted.
#[allow(clippy::too_many_arguments)]
fn weighted_by_quadrature(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    pr: &PoleResidue,
    maps: &[response::OutputMap; N_RESPONSES],
    band: &Band,
    kind: Receptance,
    input: Input,
    mean_square: &mut [f64; N_RESPONSES],
) {
    let q = quadrature_mean_squares(sys, modal, pr, maps, band, kind, input.tau);
    for ((x, m), y) in mean_square.iter_mut().zip(maps).zip(q) {
        if m.weighting.is_some() {
            *x = input.scale * y;
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::params::Param;

    fn mean() -> ParamValues {
        ParamValues::table1()
    }

    #[test]
    fn closed_form_matches_quadrature_for_the_mean_vehicle() {
        for method in [Method::Modal, Method::Exact] {
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap(), Band::new(5.0, 7.0).unwrap()] {
                let a = ResponseAnalysis::new(&mean(), &Road::default(), &band, method).unwrap();
                assert!(!a.used_quadrature);
                let q =
                    mean_squares_by_quadrature(&mean(), &Road::default(), &band, method, &Default::default()).unwrap();
                for (r, (x, y)) in Response::ALL.iter().zip(a.mean_square.iter().zip(q)) {
                    assert!((x - y).abs() < 1e-9 * y, "{method:?} {band:?} {}: {x} vs {y}", r.info().key);
                }
            }
        }
    }

    /// The delayed rear input: closed form against the adaptive quadrature of
    /// the directly evaluated delayed PSD, both methods, speeds 1–100 m/s.
    #[test]
    fn delayed_closed_form_matches_quadrature_for_the_mean_vehicle() {
        let mut worst = 0.0f64;
        for method in [Method::Modal, Method::Exact] {
            for band in [Band::iso2631(), Band::new(0.1, 1000.0).unwrap(), Band::new(5.0, 7.0).unwrap()] {
                for speed in [1.0, 7.0, 50.0, 100.0] {
                    let road = Road { speed, rear_input: crate::road::RearInput::Delayed, ..Road::default() };
                    let a = ResponseAnalysis::new(&mean(), &road, &band, method).unwrap();
                    assert!(!a.used_quadrature);
                    let q = mean_squares_by_quadrature(&mean(), &road, &band, method, &Default::default()).unwrap();
                    let indep =
                        ResponseAnalysis::new(&mean(), &Road { speed, ..Road::default() }, &band, method).unwrap();
                    for (r, (x, y)) in Response::ALL.iter().zip(a.mean_square.iter().zip(q)) {
                        let err = (x - y).abs() / y;
                        worst = worst.max(err);
                        assert!(err < 1e-9, "{method:?} {band:?} {speed} m/s {}: {x} vs {y}", r.info().key);
                    }
                    let pitch = Response::Pitch as usize;
                    assert!(a.mean_square[pitch] != indep.mean_square[pitch]);
                }
            }
        }
        println!("delayed closed form vs quadrature: worst {worst:.1e}");
    }

    /// A symmetric vehicle with I_s = m_s l² and equal axles (dampers too)
    /// has bounce and pitch at one frequency, and equal wheel hops: both pairs
    /// coincide and are coupled. Their damping blocks are multiples of the
    /// identity, so the clusters' damped poles coincide too and the band
    /// integrals fall back to the quadrature; the result is the quadrature's
    /// and, since such a block is the same in every basis, eq. (17)'s
    /// decoupled superposition of the computed shapes too.
    #[test]
    fn coincident_modes_with_equal_dampers_are_coupled() {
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
        let sys = SystemMatrices::new(&p);
        let modal = ModalAnalysis::new(&sys).unwrap();
        let w = modal.omega_rad_s;
        assert!((w[1] - w[0]).abs() < 1e-12 * w[1] && (w[3] - w[2]).abs() < 1e-12 * w[3], "{w:?}");
        let c = modal.coupling.as_ref().expect("coincident pairs are coupled");
        assert_eq!((c.levels().len(), c.levels()[0].joined), (1, 0b101), "{c:?}");
        for (a, b) in [(0, 1), (2, 3)] {
            assert!((modal.zeta[a] - modal.zeta[b]).abs() < 1e-9 * modal.zeta[a], "{:?}", modal.zeta);
            assert!((modal.zeta[a] - modal.zeta_diagonal[a]).abs() < 1e-9 * modal.zeta[a]);
        }
        let band = Band::iso2631();
        let a = ResponseAnalysis::new(&p, &Road::default(), &band, Method::Modal).unwrap();
        assert!(a.used_quadrature && a.modal_coupled());
        let q = mean_squares_by_quadrature(&p, &Road::default(), &band, Method::Modal, &Default::default()).unwrap();
        let pr = PoleResidue::modal(&sys, &modal).unwrap();
        let maps = Response::ALL.map(|r| r.map(&p, &Seat::default()));
        let (decoupled, _) = band_mean_squares(
            &sys,
            &modal,
            &pr,
            &maps,
            &band,
            Receptance::Decoupled,
            Input { scale: 2.0 * Road::default().velocity_psd(), tau: None },
        )
        .unwrap();
        for (k, r) in Response::ALL.iter().enumerate() {
            let (x, y, z) = (a.mean_square[k], q[k], decoupled[k]);
            assert!((x - y).abs() < 1e-9 * y && (x - z).abs() < 1e-9 * y, "{}: {x} vs {y}, {z}", r.info().key);
        }
        assert!(ResponseAnalysis::new(&p, &Road::default(), &band, Method::Exact).unwrap().used_quadrature);
    }
}
