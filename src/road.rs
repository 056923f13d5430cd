//! The random road of the paper (eq. 9), its ISO 8608 classes, how the rear
//! wheel's input relates to the front's, and the frequency band of integration.

use crate::error::{Error, Num, Result, Rule};
use serde::{Deserialize, Serialize};

/// Slowest accepted speed, m/s.
pub const MIN_SPEED_M_S: f64 = 1e-3;
/// Fastest accepted speed, m/s.
pub const MAX_SPEED_M_S: f64 = 1e3;

/// How the rear wheel's road input relates to the front wheel's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RearInput {
    /// Independent random inputs with the same PSD under each wheel (the
    /// paper's eq. 10, no cross-spectrum).
    #[default]
    Independent,
    /// The rear wheel runs on the front wheel's track, delayed by the
    /// wheelbase: `x_r2(t) = x_r1(t − τ)`, `τ = (l1 + l2)/v` (per sample).
    Delayed,
}

impl RearInput {
    /// Config name (`"independent"`, `"delayed"`).
    pub fn name(self) -> &'static str {
        match self {
            RearInput::Independent => "independent",
            RearInput::Delayed => "delayed",
        }
    }
}

/// ISO 8608 spatial frequency of reference n₀, cycles/m.
pub const ISO8608_N0_CYCLES_M: f64 = 0.1;

/// An ISO 8608 road class, A (very good) … H (very poor), with waviness w = 2.
///
/// A class is named by the geometric mean of its displacement PSD at n₀,
/// `Gd(n₀) = 16·4^k · 10⁻⁶ m³` (k = 0 for A); its limits are half and twice
/// that (A has no lower limit, H no upper one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum RoadClass {
    /// Gd(n₀) = 16·10⁻⁶ m³.
    A,
    /// 64·10⁻⁶ m³.
    B,
    /// 256·10⁻⁶ m³.
    C,
    /// 1024·10⁻⁶ m³.
    D,
    /// 4096·10⁻⁶ m³.
    E,
    /// 16384·10⁻⁶ m³.
    F,
    /// 65536·10⁻⁶ m³.
    G,
    /// 262144·10⁻⁶ m³.
    H,
}

impl RoadClass {
    /// All classes, A first.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// The class letter.
    pub fn name(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }

    /// Parse a class letter (`"A"` … `"H"`).
    pub fn from_name(s: &str) -> Option<RoadClass> {
        RoadClass::ALL.into_iter().find(|c| c.name() == s)
    }

    /// Geometric mean `Gd(n₀)` of the class, m³ (ISO 8608, w = 2).
    pub fn gd_n0_m3(self) -> f64 {
        16e-6 * f64::from(1u32 << (2 * self as u32))
    }

    /// Lower and upper class limits of `Gd(n₀)`, m³ (0 and ∞ at the ends).
    pub fn limits_m3(self) -> [f64; 2] {
        let g = self.gd_n0_m3();
        let lo = if self == RoadClass::A { 0.0 } else { 0.5 * g };
        let hi = if self == RoadClass::H { f64::INFINITY } else { 2.0 * g };
        [lo, hi]
    }

    /// The A_b of the class's geometric mean, m: with w = 2 the one-sided
    /// spatial PSD `Gd(n) = Gd(n₀)(n/n₀)⁻²` at speed v is the two-sided
    /// temporal PSD `S(ω) = π n₀² Gd(n₀) v/ω²`, so `A_b = π n₀² Gd(n₀)`.
    pub fn a_b_m(self) -> f64 {
        std::f64::consts::PI * ISO8608_N0_CYCLES_M * ISO8608_N0_CYCLES_M * self.gd_n0_m3()
    }

    /// `Gd(n₀) = A_b/(π n₀²)`, m³, of a roughness A_b in m.
    pub fn gd_n0_of_a_b(a_b_m: f64) -> f64 {
        a_b_m / (std::f64::consts::PI * ISO8608_N0_CYCLES_M * ISO8608_N0_CYCLES_M)
    }

    /// The class whose limits hold the roughness `a_b_m` (lower limit
    /// inclusive): the paper's 1.4·10⁻⁵ m (Gd = 446·10⁻⁶ m³) is class C.
    pub fn of_a_b(a_b_m: f64) -> RoadClass {
        let gd = Self::gd_n0_of_a_b(a_b_m);
        RoadClass::ALL.into_iter().find(|c| gd < c.limits_m3()[1]).unwrap_or(RoadClass::H)
    }
}

/// Road roughness: two-sided displacement PSD `S(ω) = A_b·v/ω²` (eq. 9), the
/// same for the front and rear tracks; the rear track independent of the
/// front (the paper's eq. 10) or the front's, delayed ([`RearInput`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Roughness coefficient A_b, m (paper: 1.4e-5 m; of a class: [`RoadClass::a_b_m`]).
    pub a_b: f64,
    /// Vehicle speed v, m/s (paper: 50 m/s).
    pub speed: f64,
    /// The rear wheel's input (paper: independent).
    #[serde(default)]
    pub rear_input: RearInput,
    /// The ISO 8608 class A_b was given by, if it was.
    #[serde(default)]
    pub class: Option<RoadClass>,
}

impl Default for Road {
    fn default() -> Self {
        Road { a_b: 1.4e-5, speed: 50.0, rear_input: RearInput::Independent, class: None }
    }
}

impl Road {
    /// The paper's road with roughness `a_b` and speed `speed` (independent inputs, no class).
    pub fn paper(a_b: f64, speed: f64) -> Self {
        Road { a_b, speed, ..Road::default() }
    }

    /// Wheelbase delay τ = L/v, s, for a vehicle of wheelbase `wheelbase_m`
    /// when the rear input is delayed; `None` for independent inputs.
    pub fn delay_s(&self, wheelbase_m: f64) -> Option<f64> {
        match self.rear_input {
            RearInput::Independent => None,
            RearInput::Delayed => Some(wheelbase_m / self.speed),
        }
    }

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
            [("road.a_b", self.a_b, 1e-12, 1.0, "m"), ("road.speed", self.speed, MIN_SPEED_M_S, MAX_SPEED_M_S, "m/s")]
        {
            if !(v.is_finite() && v > 0.0) {
                errors.push(Error::invalid(name, Num(v), "must be finite and > 0").with(Rule::Positive));
            } else if v < lo || v > hi {
                errors.push(
                    Error::invalid(name, Num(v), format!("must lie within [{lo:e}, {hi:e}] {unit}")).with(
                        Rule::Range { lo, hi, lo_open: false, hi_open: false, unit: unit.into(), supported: false },
                    ),
                );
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
            return Err(Error::invalid("band_rad_s", shown, "both edges must be finite numbers").with(Rule::Finite));
        }
        if lo_rad_s <= 0.0 {
            return Err(Error::invalid(
                "band_rad_s",
                shown,
                "the lower edge must be > 0 (displacement mean squares diverge at ω → 0)",
            )
            .with(Rule::Positive));
        }
        if lo_rad_s >= hi_rad_s {
            return Err(
                Error::invalid("band_rad_s", shown, "the lower edge must be below the upper edge").with(Rule::Ordered)
            );
        }
        if lo_rad_s < BAND_MIN_RAD_S || hi_rad_s > BAND_MAX_RAD_S {
            return Err(Error::invalid(
                "band_rad_s",
                shown,
                format!("edges must lie within [{BAND_MIN_RAD_S:e}, {BAND_MAX_RAD_S:e}] rad/s"),
            )
            .with(Rule::Range {
                lo: BAND_MIN_RAD_S,
                hi: BAND_MAX_RAD_S,
                lo_open: false,
                hi_open: false,
                unit: "rad/s".into(),
                supported: false,
            }));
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

    /// ISO 8608 (w = 2): class C's geometric mean 256·10⁻⁶ m³ is A_b = π·0.01·256e-6
    /// = 8.04e-6 m; limits are half and twice the mean; the paper's A_b is class C.
    #[test]
    fn road_classes() {
        assert!((RoadClass::C.a_b_m() - 8.0425e-6).abs() < 1e-9);
        assert_eq!(RoadClass::C.gd_n0_m3(), 256e-6);
        assert_eq!(RoadClass::H.gd_n0_m3(), 262144e-6);
        assert_eq!(RoadClass::of_a_b(1.4e-5), RoadClass::C);
        for c in RoadClass::ALL {
            assert_eq!(RoadClass::of_a_b(c.a_b_m()), c);
            assert_eq!(RoadClass::from_name(c.name()), Some(c));
            let [lo, hi] = c.limits_m3();
            if lo > 0.0 {
                // The lower limit belongs to the class, just below it to the one before.
                let a_b = c.a_b_m() / 2.0;
                assert_eq!(RoadClass::of_a_b(a_b), c);
                assert_eq!(RoadClass::of_a_b(a_b * (1.0 - 1e-12)) as usize, c as usize - 1);
            }
            assert!(hi > lo);
        }
        assert_eq!(RoadClass::of_a_b(1.0), RoadClass::H);
        assert_eq!(RoadClass::from_name("I"), None);
    }

    #[test]
    fn delay() {
        let r = Road { rear_input: RearInput::Delayed, speed: 20.0, ..Road::default() };
        assert_eq!(r.delay_s(3.0), Some(0.15));
        assert_eq!(Road::default().delay_s(3.0), None);
    }

    #[test]
    fn road_rules() {
        assert!(Road::default().validated().is_ok());
        assert_eq!(Road::paper(-1.0, 50.0).validated().unwrap_err().field(), "road.a_b");
        assert_eq!(Road::paper(1e-5, f64::NAN).validated().unwrap_err().field(), "road.speed");
        assert!((Road::default().psd(2.0) - 1.4e-5 * 50.0 / 4.0).abs() < 1e-20);
    }
}
