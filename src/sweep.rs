//! Speed sweeps: one run repeated at several speeds with the same seed, so
//! that every speed sees the same sampled vehicles (common random numbers)
//! and the curves against speed are smooth.

use crate::error::{Error, Num, Result};
use crate::montecarlo::RunSpec;
use crate::road::{Road, MAX_SPEED_M_S, MIN_SPEED_M_S};

/// Fewest and most speeds of a sweep.
pub const SPEEDS_RANGE: std::ops::RangeInclusive<usize> = 2..=200;

/// `n` equally spaced speeds from `lo` to `hi`, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Speeds {
    lo_m_s: f64,
    hi_m_s: f64,
    n: usize,
}

impl Speeds {
    /// Validated: `0 < lo < hi`, both within the road's accepted speeds, `n` in [`SPEEDS_RANGE`].
    /// Errors name the field `speeds`.
    pub fn new(lo_m_s: f64, hi_m_s: f64, n: usize) -> Result<Self> {
        let shown = format!("{}:{}:{n}", Num(lo_m_s), Num(hi_m_s));
        if !(lo_m_s.is_finite() && lo_m_s > 0.0) {
            return Err(Error::invalid("speeds", shown, "the lowest speed LO must be a number > 0 (m/s)"));
        }
        if !(hi_m_s.is_finite() && hi_m_s > lo_m_s) {
            return Err(Error::invalid("speeds", shown, "the highest speed HI must be a number above LO (m/s)"));
        }
        if !SPEEDS_RANGE.contains(&n) {
            return Err(Error::invalid(
                "speeds",
                shown,
                format!(
                    "the number of speeds N must be a whole number from {} to {}",
                    SPEEDS_RANGE.start(),
                    SPEEDS_RANGE.end()
                ),
            ));
        }
        if lo_m_s < MIN_SPEED_M_S || hi_m_s > MAX_SPEED_M_S {
            return Err(Error::invalid(
                "speeds",
                shown,
                format!("speeds must lie within [{MIN_SPEED_M_S:e}, {MAX_SPEED_M_S:e}] m/s, as road.speed"),
            ));
        }
        Ok(Speeds { lo_m_s, hi_m_s, n })
    }

    /// As [`Speeds::new`] with N given as a number (from JavaScript): N must be whole.
    pub fn from_numbers(lo_m_s: f64, hi_m_s: f64, n: f64) -> Result<Self> {
        if !(n.fract() == 0.0 && (0.0..=1e6).contains(&n)) {
            return Err(Error::invalid(
                "speeds",
                format!("{}:{}:{}", Num(lo_m_s), Num(hi_m_s), Num(n)),
                format!(
                    "the number of speeds N must be a whole number from {} to {}",
                    SPEEDS_RANGE.start(),
                    SPEEDS_RANGE.end()
                ),
            ));
        }
        Speeds::new(lo_m_s, hi_m_s, n as usize)
    }

    /// Parse `LO:HI:N` (as `--speeds` takes it).
    pub fn parse(text: &str) -> Result<Self> {
        let parts: Vec<&str> = text.split(':').collect();
        let bad =
            |why: &str| Error::invalid("speeds", text, format!("{why}: give LO:HI:N, e.g. 10:40:7 (m/s, N speeds)"));
        let [lo, hi, n] = parts[..] else { return Err(bad("three parts separated by ':' expected")) };
        let num = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
        let (Some(lo), Some(hi)) = (num(lo), num(hi)) else { return Err(bad("LO and HI must be numbers")) };
        // N by the rule of every whole number (`7`, `7.0`, `7e0`: config::Whole).
        let n = match crate::config::Whole::parse(n.trim()) {
            Some(Ok(w)) => w.at_most(1_000_000),
            _ => return Err(bad("N must be a whole number")),
        };
        let Some(n) = n else {
            let (a, b) = (SPEEDS_RANGE.start(), SPEEDS_RANGE.end());
            return Err(bad(&format!("N must be a whole number from {a} to {b}")));
        };
        Speeds::new(lo, hi, n as usize)
    }

    /// The speeds, m/s: `lo + (hi − lo)·i/(n − 1)`, the last exactly `hi`.
    pub fn values(&self) -> Vec<f64> {
        let step = (self.hi_m_s - self.lo_m_s) / (self.n - 1) as f64;
        (0..self.n).map(|i| if i + 1 == self.n { self.hi_m_s } else { self.lo_m_s + step * i as f64 }).collect()
    }
}

/// The run of `spec` at `speed_m_s` (everything else, the seed included, the same).
pub fn at_speed(spec: &RunSpec, speed_m_s: f64) -> Result<RunSpec> {
    let road = Road { speed: speed_m_s, ..spec.road };
    if let Some(e) = road.errors().into_iter().next() {
        return Err(e);
    }
    Ok(RunSpec { road, ..spec.clone() })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn speeds() {
        assert_eq!(Speeds::parse("10:30:3").unwrap().values(), [10.0, 20.0, 30.0]);
        let v = Speeds::parse("1:100:7").unwrap().values();
        assert_eq!((v.len(), v[0], v[6]), (7, 1.0, 100.0));
        assert!(v.windows(2).all(|w| w[1] > w[0]));
        for bad in [
            "",
            "10:30",
            "10:30:3:4",
            "a:30:3",
            "0:30:3",
            "-5:30:3",
            "30:10:3",
            "10:10:3",
            "10:30:1",
            "10:30:201",
            "10:30:2.5",
            "10:3000:3",
            "nan:30:3",
            "10:inf:3",
        ] {
            let e = Speeds::parse(bad).unwrap_err();
            assert_eq!(e.field(), "speeds", "{bad}: {e}");
        }
        let e = Speeds::from_numbers(10.0, 30.0, 2.5).unwrap_err();
        assert!(e.to_string().contains("10:30:2.5") && e.to_string().contains("whole number"), "{e}");
        assert_eq!(Speeds::from_numbers(10.0, 30.0, 3.0).unwrap(), Speeds::parse("10:30:3").unwrap());
        assert!(Speeds::parse("10:30:200").is_ok() && Speeds::parse(" 10 : 30 : 2 ").is_ok());
    }
}
