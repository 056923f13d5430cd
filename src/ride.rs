//! Ride comfort: where the occupant sits on the body.

use crate::error::{Error, Num};
use crate::params::{Param, ParamValues};

/// The seat's position along the body, m from the centre of gravity,
/// positive forward (towards the front axle). Its vertical acceleration is
/// `ẍ_s + x·θ̈` (the body's bounce and pitch, eqs. 5–6 read at x).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Seat {
    /// x, m (default 0: at the centre of gravity).
    pub x_m: f64,
}

impl Seat {
    /// Every rule the seat breaks for the mean vehicle `mean`: x must be
    /// finite and within the wheelbase, `−l2 ≤ x ≤ l1`. A sampled vehicle
    /// whose own wheelbase does not reach the seat is not an error: the seat
    /// is on the body, which extends beyond the axles.
    pub fn errors(&self, mean: &ParamValues) -> Vec<Error> {
        let (l1, l2) = (mean.get(Param::L1), mean.get(Param::L2));
        if !self.x_m.is_finite() {
            vec![Error::invalid("seat.x", Num(self.x_m), "must be a finite number of metres")]
        } else if self.x_m < -l2 || self.x_m > l1 {
            vec![Error::invalid(
                "seat.x",
                Num(self.x_m),
                format!("must lie within the mean vehicle's wheelbase, [−l2, l1] = [{}, {}] m", Num(-l2), Num(l1)),
            )]
        } else {
            Vec::new()
        }
    }
}
