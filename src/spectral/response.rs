//! The mean-square outputs: body bounce and pitch at the centre of gravity
//! (eqs. 20–21), the wheels, suspension and tyre deflections, dynamic tyre
//! loads and body accelerations, each as a linear map of the response `z(ω)`
//! and the road under each wheel.

use crate::params::{Param, ParamValues};
use nalgebra::Vector4;
use serde::Serialize;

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
    /// Unit of the r.m.s. (the square root of the mean square).
    pub rms_unit: &'static str,
}

/// How a response is formed from `z`, the road and frequency:
/// `y = c·z + d·x_r` (displacement type) or `ÿ` of `c·z` (acceleration type).
pub(super) struct OutputMap {
    pub(super) c: Vector4<f64>,
    pub(super) d: [f64; 2],
    pub(super) acceleration: bool,
    /// `Some((base, factor))` when this mean square is exactly `factor` times
    /// another's (tyre load = k_t² · tyre deflection), computed that way.
    pub(super) derived_from: Option<(usize, f64)>,
}

/// Fill the derived mean squares from their base responses.
pub(super) fn fill_derived(ms: &mut [f64; N_RESPONSES], maps: &[OutputMap; N_RESPONSES]) {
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
        let (key, label, unit, rms_unit) = match self {
            Response::Body => ("body", "body bounce x_s at the CG", "m²", "m"),
            Response::Pitch => ("pitch", "body pitch angle θ", "rad²", "rad"),
            Response::FrontWheel => ("front_wheel", "front wheel x_u1", "m²", "m"),
            Response::RearWheel => ("rear_wheel", "rear wheel x_u2", "m²", "m"),
            Response::FrontSuspension => ("front_suspension", "front suspension deflection x_s1 − x_u1", "m²", "m"),
            Response::RearSuspension => ("rear_suspension", "rear suspension deflection x_s2 − x_u2", "m²", "m"),
            Response::FrontTyre => ("front_tyre", "front tyre deflection x_u1 − x_r1", "m²", "m"),
            Response::RearTyre => ("rear_tyre", "rear tyre deflection x_u2 − x_r2", "m²", "m"),
            Response::FrontTyreLoad => ("front_tyre_load", "front dynamic tyre load k_t1(x_u1 − x_r1)", "N²", "N"),
            Response::RearTyreLoad => ("rear_tyre_load", "rear dynamic tyre load k_t2(x_u2 − x_r2)", "N²", "N"),
            Response::BodyAccel => ("body_accel", "body vertical acceleration at the CG", "(m/s²)²", "m/s²"),
            Response::PitchAccel => ("pitch_accel", "body pitch acceleration", "(rad/s²)²", "rad/s²"),
        };
        ResponseInfo { key, label, unit, rms_unit }
    }

    pub(super) fn map(self, p: &ParamValues) -> OutputMap {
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
