//! The quadrature fallback: adaptive Gauss–Kronrod integration of the
//! directly evaluated PSD over the band (eq. 18), for vehicles whose poles
//! nearly coincide or whose partial fractions cancel too much.

use super::pole_residue::PoleResidue;
use super::response::{OutputMap, Response, N_RESPONSES};
use super::transfer::{psd_of, psd_unit, Receptance};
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

/// The band integrals of one receptance's PSD (the pole–residue form's poles
/// place the break points).
pub(super) fn quadrature_mean_squares(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    pr: &PoleResidue,
    maps: &[OutputMap; N_RESPONSES],
    band: &Band,
    kind: Receptance,
) -> [f64; N_RESPONSES] {
    integrate(&mut |w| psd_of(sys, modal, kind, maps, w), &pr.poles, band)
}

/// Adaptive Gauss–Kronrod over the band, with break points at the octaves
/// and around every pole.
fn integrate(psd: &mut impl FnMut(f64) -> [f64; N_RESPONSES], poles: &[Complex], band: &Band) -> [f64; N_RESPONSES] {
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
    breaks.retain(|&x| x >= a && x <= b);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    adaptive_gk15(psd, &breaks, QUADRATURE_TOL)
}

/// Mean squares by adaptive quadrature of the directly evaluated PSD only
/// (no partial fractions): an independent check used by the tests. For the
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
    let ms = integrate(&mut |w| psd_unit(&sys, &modal, method, &maps, w), &poles, band);
    Ok(ms.map(|x| x * 2.0 * road.velocity_psd()))
}
