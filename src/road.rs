//! The random road of the paper (eq. 9) and the frequency band of integration.

use crate::error::{Error, Num, Result};
use serde::{Deserialize, Serialize};

/// Road roughness: two-sided displacement PSD `S(ω) = A_b·v/ω²` (eq. 9), the
/// same for the front and rear tracks, which are taken as independent
/// (the paper's eq. 10 has no cross-spectrum).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Roughness coefficient A_b, m (paper: 1.4e-5 m).
    pub a_b: f64,
    /// Vehicle speed v, m/s (paper: 50 m/s).
    pub speed: f64,
}

impl Default for Road {
    fn default() -> Self {
        Road { a_b: 1.4e-5, speed: 50.0 }
    }
}

impl Road {
    /// Validate: A_b within [1e-12, 1] m and v within [1e-3, 1000] m/s
    /// (finite, positive, and far beyond any real road or speed at both ends).
    /// The first of [`Road::errors`].
    pub fn validated(self) -> Result<Self> {
        match self.errors().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(self),
        }
    }

    /// Every rule the road breaks, one error per field (`road.a_b`, `road.speed`).
    pub fn errors(&self) -> Vec<Error> {
        let mut errors = Vec::new();
        for (name, v, lo, hi, unit) in
            [("road.a_b", self.a_b, 1e-12, 1.0, "m"), ("road.speed", self.speed, 1e-3, 1e3, "m/s")]
        {
            if !(v.is_finite() && v > 0.0) {
                errors.push(Error::invalid(name, Num(v), "must be finite and > 0"));
            } else if v < lo || v > hi {
                errors.push(Error::invalid(name, Num(v), format!("must lie within [{lo:e}, {hi:e}] {unit}")));
            }
        }
        errors
    }

    /// `A_b·v`, m²/s: the two-sided PSD of the road *velocity* `ẋ_r`, which is white.
    pub fn velocity_psd(&self) -> f64 {
        self.a_b * self.speed
    }

    /// Two-sided displacement PSD S(ω) at `omega_rad_s`, m²/(rad/s) (eq. 9).
    pub fn psd(&self, omega_rad_s: f64) -> f64 {
        self.velocity_psd() / (omega_rad_s * omega_rad_s)
    }
}

/// Band `[lo, hi]` of circular frequency over which mean squares are
/// integrated: `E[y²] = ∫_{−hi}^{−lo} + ∫_{lo}^{hi} S_y(ω) dω = 2∫_{lo}^{hi} S_y(ω) dω`.
///
/// The paper integrates over −∞…∞, but with `S ∝ 1/ω²` the displacement mean
/// squares diverge as `lo → 0`, so a band must be chosen. The default is
/// ISO 2631-1's ride band 0.5–80 Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    lo_rad_s: f64,
    hi_rad_s: f64,
}

/// Largest accepted upper band edge, rad/s (far above any mode; wide bands
/// let the convergent outputs approach their full-band values).
pub const BAND_MAX_RAD_S: f64 = 1.0e7;
/// Smallest accepted lower band edge, rad/s.
pub const BAND_MIN_RAD_S: f64 = 1.0e-6;

impl Band {
    /// Validated band: `BAND_MIN_RAD_S ≤ lo < hi ≤ BAND_MAX_RAD_S`, both finite.
    pub fn new(lo_rad_s: f64, hi_rad_s: f64) -> Result<Self> {
        let shown = format!("[{}, {}]", Num(lo_rad_s), Num(hi_rad_s));
        if !(lo_rad_s.is_finite() && hi_rad_s.is_finite()) {
            return Err(Error::invalid("band_rad_s", shown, "both edges must be finite numbers"));
        }
        if lo_rad_s <= 0.0 {
            return Err(Error::invalid(
                "band_rad_s",
                shown,
                "the lower edge must be > 0 (displacement mean squares diverge at ω → 0)",
            ));
        }
        if lo_rad_s >= hi_rad_s {
            return Err(Error::invalid("band_rad_s", shown, "the lower edge must be below the upper edge"));
        }
        if lo_rad_s < BAND_MIN_RAD_S || hi_rad_s > BAND_MAX_RAD_S {
            return Err(Error::invalid(
                "band_rad_s",
                shown,
                format!("edges must lie within [{BAND_MIN_RAD_S:e}, {BAND_MAX_RAD_S:e}] rad/s"),
            ));
        }
        Ok(Band { lo_rad_s, hi_rad_s })
    }

    /// ISO 2631-1 ride band, 0.5–80 Hz, in rad/s.
    pub fn iso2631() -> Self {
        let two_pi = 2.0 * std::f64::consts::PI;
        Band { lo_rad_s: 0.5 * two_pi, hi_rad_s: 80.0 * two_pi }
    }

    /// Lower edge, rad/s.
    pub fn lo_rad_s(&self) -> f64 {
        self.lo_rad_s
    }

    /// Upper edge, rad/s.
    pub fn hi_rad_s(&self) -> f64 {
        self.hi_rad_s
    }

    /// Band edges in Hz.
    pub fn hz(&self) -> [f64; 2] {
        let two_pi = 2.0 * std::f64::consts::PI;
        [self.lo_rad_s / two_pi, self.hi_rad_s / two_pi]
    }
}

impl Default for Band {
    fn default() -> Self {
        Band::iso2631()
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn band_rules() {
        assert!(Band::new(1.0, 2.0).is_ok());
        for (lo, hi) in
            [(0.0, 1.0), (-1.0, 1.0), (2.0, 1.0), (1.0, 1.0), (f64::NAN, 1.0), (1.0, f64::INFINITY), (1.0, 1e9)]
        {
            let e = Band::new(lo, hi).unwrap_err();
            assert_eq!(e.field(), "band_rad_s");
        }
        let [lo, hi] = Band::iso2631().hz();
        assert!((lo - 0.5).abs() < 1e-15 && (hi - 80.0).abs() < 1e-12);
    }

    #[test]
    fn road_rules() {
        assert!(Road::default().validated().is_ok());
        assert_eq!(Road { a_b: -1.0, speed: 50.0 }.validated().unwrap_err().field(), "road.a_b");
        assert_eq!(Road { a_b: 1e-5, speed: f64::NAN }.validated().unwrap_err().field(), "road.speed");
        assert!((Road::default().psd(2.0) - 1.4e-5 * 50.0 / 4.0).abs() < 1e-20);
    }
}
