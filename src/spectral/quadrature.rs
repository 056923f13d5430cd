//! The quadrature fallback: adaptive Gauss–Kronrod integration of the
//! directly evaluated PSD over the band (eq. 18), for vehicles whose poles
//! nearly coincide or whose partial fractions cancel too much. With the
//! delayed rear input the PSD carries `2 Re{conj(G₁)G₂e^{−iωτ}}`, which
//! oscillates with period 2π/τ in ω: break points every π/τ (half a period)
//! where the response is large keep every Gauss–Kronrod panel on less than
//! one oscillation there.

use super::pole_residue::PoleResidue;
use super::response::{OutputMap, Response, N_RESPONSES};
use super::transfer::{delay_of, psd_of, psd_unit, Receptance};
use super::Method;
use crate::error::Result;
use crate::modal::{Coupling, DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::{adaptive_gk15, Complex};
use crate::params::ParamValues;
use crate::ride::Seat;
use crate::road::{Band, Road};

/// Relative tolerance of the fallback quadrature.
const QUADRATURE_TOL: f64 = 1e-10;

/// Most break points placed for the delay's oscillation: beyond it (very
/// low speeds with wide bands) the adaptive bisection resolves the rest.
const MAX_OSCILLATION_BREAKS: usize = 20_000;

/// The band integrals of one receptance's PSD (the pole–residue form's poles
/// place the break points), with the rear input delayed by `tau` if given.
pub(super) fn quadrature_mean_squares(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    pr: &PoleResidue,
    maps: &[OutputMap; N_RESPONSES],
    band: &Band,
    kind: Receptance,
    tau: Option<f64>,
) -> [f64; N_RESPONSES] {
    integrate(&mut |w| psd_of(sys, modal, kind, maps, w, tau), &pr.poles, band, tau)
}

/// Adaptive Gauss–Kronrod over the band, with break points at the octaves
/// and around every pole, and for a delay τ every π/τ up to 16 times the
/// largest pole modulus (where the response, and with it the oscillating
/// cross term, has fallen by orders of magnitude), at most
/// [`MAX_OSCILLATION_BREAKS`] of them.
fn integrate(
    psd: &mut impl FnMut(f64) -> [f64; N_RESPONSES],
    poles: &[Complex],
    band: &Band,
    tau: Option<f64>,
) -> [f64; N_RESPONSES] {
    let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
    let mut breaks = vec![a, b];
    let mut x = a;
    while x < b {
        breaks.push(x);
        x *= 2.0;
    }
    for q in poles {
        for m in [0.0, 0.5, 1.0, 2.0, 4.0, 8.0] {
            breaks.push(q.re + m * q.im);
            breaks.push(q.re - m * q.im);
        }
    }
    if let Some(tau) = tau {
        let step = std::f64::consts::PI / tau;
        let top = poles.iter().map(|q| 16.0 * crate::numerics::cabs(*q)).fold(a, crate::numerics::max_num);
        let top = crate::numerics::min_num(top, b);
        let mut k = 1.0;
        while a + k * step < top && breaks.len() < MAX_OSCILLATION_BREAKS {
            breaks.push(a + k * step);
            k += 1.0;
        }
    }
    breaks.retain(|&x| x >= a && x <= b);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    adaptive_gk15(psd, &breaks, QUADRATURE_TOL)
}

/// Mean squares by adaptive quadrature of the directly evaluated PSD only
/// (no partial fractions; with the delayed rear input the PSD
/// `|G₁ + G₂e^{−iωτ}|²`): an independent check used by the tests. For the
/// modal method with coupled clusters, the share-weighted PSD of the
/// partitions, with break points at the poles of every partition.
pub fn mean_squares_by_quadrature(
    p: &ParamValues,
    road: &Road,
    band: &Band,
    method: Method,
    seat: &Seat,
) -> Result<[f64; N_RESPONSES]> {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys)?;
    let mut poles = match method {
        Method::Modal => PoleResidue::modal(&sys, &modal)?.poles.to_vec(),
        Method::Exact => PoleResidue::exact(&sys, &DampedModes::new(&sys)?)?.poles.to_vec(),
    };
    if let (Method::Modal, Some(c)) = (method, &modal.coupling) {
        for level in c.levels().iter().filter(|l| l.joined != 0) {
            let sys_p = Coupling::system(&sys, level);
            poles.extend(PoleResidue::exact(&sys_p, &DampedModes::new(&sys_p)?)?.poles);
        }
    }
    let maps = Response::ALL.map(|r| r.map(p, seat));
    let tau = delay_of(p, road);
    let ms = integrate(&mut |w| psd_unit(&sys, &modal, method, &maps, w, tau), &poles, band, tau);
    Ok(ms.map(|x| x * 2.0 * road.velocity_psd()))
}
