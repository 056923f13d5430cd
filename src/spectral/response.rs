//! The mean-square outputs: body bounce and pitch at the centre of gravity
//! (eqs. 20–21), the wheels, suspension and tyre deflections, dynamic tyre
//! loads and body accelerations, each as a linear map of the response `z(ω)`
//! and the road under each wheel.

use super::weighting::Weighting;
use crate::params::{Param, ParamValues};
use crate::ride::Seat;
use nalgebra::Vector4;
use serde::Serialize;

/// Number of mean-square responses.
pub const N_RESPONSES: usize = 16;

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
    /// Vertical acceleration of the seat, ẍ_s + x·θ̈ (x: [`Seat`]), (m/s²)².
    SeatAccel,
    /// The seat's vertical acceleration weighted by ISO 2631-1's Wk, (m/s²)².
    SeatAccelWk,
    /// Body pitch acceleration weighted by ISO 2631-1's We, (rad/s²)².
    PitchAccelWe,
    /// The square of ISO 2631-1's point vibration total value,
    /// `a_v² = a_wz² + (0.40 m/rad)²·a_wθ²` (seat Wk, pitch We), (m/s²)².
    RideAvSq,
}

/// ISO 2631-1's comfort multiplying factor for pitch of a seated person, m/rad.
pub const PITCH_COMFORT_FACTOR_M_RAD: f64 = 0.40;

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
    /// Key of the r.m.s. output (`body_rms`, …; `ride_av` for a_v).
    pub rms_key: &'static str,
}

/// How a response is formed from `z`, the road and frequency:
/// `y = c·z + d·x_r` (displacement type) or `ÿ` of `c·z` (acceleration type).
pub(super) struct OutputMap {
    pub(super) c: Vector4<f64>,
    pub(super) d: [f64; 2],
    pub(super) acceleration: bool,
    /// The frequency weighting applied to the output, if any.
    pub(super) weighting: Option<Weighting>,
    /// `Some([(b₁, f₁), (b₂, f₂)])` when this mean square is exactly
    /// `f₁·ms[b₁] + f₂·ms[b₂]` (tyre load = k_t² · tyre deflection; a_v² from
    /// the weighted seat and pitch), computed that way.
    pub(super) derived_from: Option<[(usize, f64); 2]>,
}

/// Fill the derived mean squares from their base responses (never derived themselves).
pub(super) fn fill_derived(ms: &mut [f64; N_RESPONSES], maps: &[OutputMap; N_RESPONSES]) {
    for (k, m) in maps.iter().enumerate() {
        if let Some([(b1, f1), (b2, f2)]) = m.derived_from {
            ms[k] = f1 * ms[b1] + f2 * ms[b2];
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
        Response::SeatAccel,
        Response::SeatAccelWk,
        Response::PitchAccelWe,
        Response::RideAvSq,
    ];

    /// Key, meaning and unit.
    pub fn info(self) -> ResponseInfo {
        let (key, label, unit, rms_unit, rms_key) = match self {
            Response::Body => ("body", "body bounce x_s at the CG", "m²", "m", "body_rms"),
            Response::Pitch => ("pitch", "body pitch angle θ", "rad²", "rad", "pitch_rms"),
            Response::FrontWheel => ("front_wheel", "front wheel x_u1", "m²", "m", "front_wheel_rms"),
            Response::RearWheel => ("rear_wheel", "rear wheel x_u2", "m²", "m", "rear_wheel_rms"),
            Response::FrontSuspension => {
                ("front_suspension", "front suspension deflection x_s1 − x_u1", "m²", "m", "front_suspension_rms")
            }
            Response::RearSuspension => {
                ("rear_suspension", "rear suspension deflection x_s2 − x_u2", "m²", "m", "rear_suspension_rms")
            }
            Response::FrontTyre => ("front_tyre", "front tyre deflection x_u1 − x_r1", "m²", "m", "front_tyre_rms"),
            Response::RearTyre => ("rear_tyre", "rear tyre deflection x_u2 − x_r2", "m²", "m", "rear_tyre_rms"),
            Response::FrontTyreLoad => {
                ("front_tyre_load", "front dynamic tyre load k_t1(x_u1 − x_r1)", "N²", "N", "front_tyre_load_rms")
            }
            Response::RearTyreLoad => {
                ("rear_tyre_load", "rear dynamic tyre load k_t2(x_u2 − x_r2)", "N²", "N", "rear_tyre_load_rms")
            }
            Response::BodyAccel => {
                ("body_accel", "body vertical acceleration at the CG", "(m/s²)²", "m/s²", "body_accel_rms")
            }
            Response::PitchAccel => {
                ("pitch_accel", "body pitch acceleration", "(rad/s²)²", "rad/s²", "pitch_accel_rms")
            }
            Response::SeatAccel => {
                ("seat_accel", "seat vertical acceleration (unweighted)", "(m/s²)²", "m/s²", "seat_accel_rms")
            }
            Response::SeatAccelWk => {
                ("seat_accel_wk", "seat vertical acceleration, Wk-weighted", "(m/s²)²", "m/s²", "seat_accel_wk_rms")
            }
            Response::PitchAccelWe => {
                ("pitch_accel_we", "body pitch acceleration, We-weighted", "(rad/s²)²", "rad/s²", "pitch_accel_we_rms")
            }
            Response::RideAvSq => (
                "ride_av_sq",
                "point vibration total value a_v, from a_v² = a_wz² + (0.40 m/rad · a_wθ)²",
                "(m/s²)²",
                "m/s²",
                "ride_av",
            ),
        };
        ResponseInfo { key, label, unit, rms_unit, rms_key }
    }

    pub(super) fn map(self, p: &ParamValues, seat: &Seat) -> OutputMap {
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
            Response::SeatAccel | Response::SeatAccelWk => (v(1.0, seat.x_m, 0.0, 0.0), [0.0, 0.0], true),
            Response::PitchAccelWe => (v(0.0, 1.0, 0.0, 0.0), [0.0, 0.0], true),
            // Derived below; its map is never integrated.
            Response::RideAvSq => (v(0.0, 0.0, 0.0, 0.0), [0.0, 0.0], true),
        };
        let weighting = match self {
            Response::SeatAccelWk => Some(Weighting::Wk),
            Response::PitchAccelWe => Some(Weighting::We),
            _ => None,
        };
        let k2 = PITCH_COMFORT_FACTOR_M_RAD * PITCH_COMFORT_FACTOR_M_RAD;
        let derived_from = match self {
            Response::FrontTyreLoad => Some([(Response::FrontTyre as usize, kt1 * kt1), (0, 0.0)]),
            Response::RearTyreLoad => Some([(Response::RearTyre as usize, kt2 * kt2), (0, 0.0)]),
            Response::RideAvSq => Some([(Response::SeatAccelWk as usize, 1.0), (Response::PitchAccelWe as usize, k2)]),
            _ => None,
        };
        OutputMap { c, d, acceleration, weighting, derived_from }
    }
}
