//! The transfer functions evaluated directly at each frequency, without the
//! pole–residue form: the exact receptance `(K − ω²M + iωC)⁻¹` or the modal
//! superposition of eq. (17), and from them the response PSDs of eq. (16).
//! The closed forms are checked against these, and the quadrature fallback
//! integrates them. With coupled clusters of close modes the modal method's
//! PSD is the share-weighted sum of its partitions' PSDs ([`Coupling`]), each
//! the exact PSD of the vehicle with that partition's damping. With the
//! delayed rear input ([`RearInput::Delayed`]) each PSD is `|G₁ + G₂e^{−iωτ}|²`
//! instead of `|G₁|² + |G₂|²`: the wheelbase filter, whose notches show in
//! [`response_psd`].
//!
//! [`RearInput::Delayed`]: crate::road::RearInput::Delayed
//!
//! [`Coupling`]: crate::modal::Coupling

use super::response::{OutputMap, Response, N_RESPONSES};
use super::{rdot, CVec4, Method};
use crate::error::Result;
use crate::modal::{Coupling, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::{cis, Complex};
use crate::params::{Param, ParamValues};
use crate::ride::Seat;
use crate::road::Road;

/// Which receptance a transfer function uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Receptance {
    /// Eq. (17): `Σ_j φ_j φ_jᵀ H_j(ω)` with eq. (14)'s diagonal damping.
    Decoupled,
    /// `(K − ω²M + iωC)⁻¹` of the given system.
    Exact,
}

/// Response transfer `z(ω)` per unit road displacement under wheel `i`,
/// evaluated directly (no pole–residue form): exact `(K − ω²M + iωC)⁻¹ f_i`, or
/// for [`Method::Modal`] the decoupled superposition `Σ_j φ_j (φ_j·f_i) H_j(ω)`
/// of eq. (17) with eq. (14)'s ratios of the computed shapes (the modal
/// method's transfer wherever no cluster is coupled).
pub fn direct_transfer(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    method: Method,
    i: usize,
    omega_rad_s: f64,
) -> CVec4 {
    let kind = match method {
        Method::Modal => Receptance::Decoupled,
        Method::Exact => Receptance::Exact,
    };
    direct_transfers(sys, modal, kind, omega_rad_s)[i]
}

/// [`direct_transfer`] for both wheels at once, per frequency: one
/// elimination of `Q(iω)` with both right-hand sides ([`solve4_many`],
/// exact) or one set of modal receptances `H_j(ω)` (modal).
///
/// [`solve4_many`]: crate::numerics::solve4_many
fn direct_transfers(sys: &SystemMatrices, modal: &ModalAnalysis, kind: Receptance, omega_rad_s: f64) -> [CVec4; 2] {
    let f = &sys.road_force;
    match kind {
        Receptance::Exact => {
            let q = crate::modal::quadratic_matrix(sys, Complex::new(0.0, omega_rad_s));
            let rhs = f.map(|fi| fi.map(|x| Complex::new(x, 0.0)));
            crate::numerics::solve4_many(&q, rhs).unwrap_or([CVec4::repeat(Complex::new(f64::NAN, f64::NAN)); 2])
        }
        Receptance::Decoupled => {
            let mut z = [CVec4::zeros(); 2];
            for j in 0..4 {
                let (w, zeta) = (modal.omega_rad_s[j], modal.zeta_diagonal[j]);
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

/// The wheelbase delay τ = (l1 + l2)/v of vehicle `p` on `road`, s, when
/// the rear input is delayed; `None` for independent inputs.
pub(super) fn delay_of(p: &ParamValues, road: &Road) -> Option<f64> {
    road.delay_s(p.get(Param::L1) + p.get(Param::L2))
}

/// `Σ_i |G_i(ω)|²` (independent inputs, `tau` None) or `|G₁ + G₂e^{−iωτ}|²`
/// (delayed rear input) for every response at one frequency by `method`;
/// times `A_b·v` this is the two-sided response PSD `S_y(ω)` (eq. 16). For the
/// modal method with coupled clusters, the partitions' PSDs weighted by
/// their shares.
pub(super) fn psd_unit(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    method: Method,
    maps: &[OutputMap; N_RESPONSES],
    omega: f64,
    tau: Option<f64>,
) -> [f64; N_RESPONSES] {
    match (method, &modal.coupling) {
        (Method::Exact, _) => psd_of(sys, modal, Receptance::Exact, maps, omega, tau),
        (Method::Modal, None) => psd_of(sys, modal, Receptance::Decoupled, maps, omega, tau),
        (Method::Modal, Some(c)) => {
            let mut out = [0.0; N_RESPONSES];
            for level in c.levels() {
                let part = if level.joined == 0 {
                    psd_of(sys, modal, Receptance::Decoupled, maps, omega, tau)
                } else {
                    psd_of(&Coupling::system(sys, level), modal, Receptance::Exact, maps, omega, tau)
                };
                for (o, x) in out.iter_mut().zip(part) {
                    *o += level.weight * x;
                }
            }
            out
        }
    }
}

/// `Σ_i |G_i(ω)|²`, or `|G₁ + G₂e^{−iωτ}|²` with the delay `tau`, for every
/// response at one frequency, from one receptance.
pub(super) fn psd_of(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    kind: Receptance,
    maps: &[OutputMap; N_RESPONSES],
    omega: f64,
    tau: Option<f64>,
) -> [f64; N_RESPONSES] {
    let z = direct_transfers(sys, modal, kind, omega);
    // |T/(iω)|² = |T|²/ω² (displacement type), |iωT|² = ω²|T|² (acceleration type).
    let (disp, accel) = (1.0 / (omega * omega), omega * omega);
    // The rear input is the front's times e^{−iωτ}.
    let delay = tau.map(|t| cis(-omega * t));
    let mut out = [0.0; N_RESPONSES];
    for (o, map) in out.iter_mut().zip(maps) {
        let t2: f64 = match delay {
            None => (0..2).map(|i| (rdot(&map.c, &z[i]) + map.d[i]).norm_sqr()).sum(),
            Some(e) => ((rdot(&map.c, &z[0]) + map.d[0]) + (rdot(&map.c, &z[1]) + map.d[1]) * e).norm_sqr(),
        };
        let w2 = map.weighting.map_or(1.0, |w| w.at(omega).norm_sqr());
        *o = w2 * t2 * if map.acceleration { accel } else { disp };
    }
    // A derived response's PSD is the same combination of its bases' PSDs.
    super::response::fill_derived(&mut out, maps);
    out
}

/// Two-sided response PSDs `S_y(ω)` (eq. 16; units of the mean square per
/// rad/s) of every response at each frequency in `omegas_rad_s`; with the
/// delayed rear input, `A_b·v·|G₁ + G₂e^{−iωτ}|²` (the wheelbase filter's
/// notches included).
pub fn response_psd(
    p: &ParamValues,
    road: &Road,
    method: Method,
    seat: &Seat,
    omegas_rad_s: &[f64],
) -> Result<Vec<[f64; N_RESPONSES]>> {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys)?;
    let maps = Response::ALL.map(|r| r.map(p, seat));
    let tau = delay_of(p, road);
    Ok(omegas_rad_s
        .iter()
        .map(|&w| psd_unit(&sys, &modal, method, &maps, w, tau).map(|x| x * road.velocity_psd()))
        .collect())
}
