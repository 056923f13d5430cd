//! The quadrature fallback: adaptive Gauss–Kronrod integration of the
//! directly evaluated PSD over the band (eq. 18), for vehicles whose poles
//! nearly coincide or whose partial fractions cancel too much.

use super::pole_residue::PoleResidue;
use super::response::{OutputMap, Response, N_RESPONSES};
use super::transfer::psd_unit;
use super::Method;
use crate::error::Result;
use crate::modal::{DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::adaptive_gk15;
use crate::params::ParamValues;
use crate::road::{Band, Road};

/// Relative tolerance of the fallback quadrature.
const QUADRATURE_TOL: f64 = 1e-10;

pub(super) fn quadrature_mean_squares(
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
