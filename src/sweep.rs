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

/// One sentence reading the comfort verdicts of a sweep across its speeds
/// (ascending): the reaction each verdict names (what 95 % of the vehicles
/// ride, or better), speeds of the same reaction side by side taken together.
/// `verdicts[i]` is the verdict at `speeds[i]`, None where a run has none;
/// empty when no speed has one.
///
/// "The comfort verdict goes from “not uncomfortable” at 10–15 m/s to “a
/// little uncomfortable” from 20 m/s up."
pub fn comfort_reading(speeds: &[f64], verdicts: &[Option<&str>]) -> String {
    let words = |k: usize| crate::ride::COMFORT_SCALE[k].words;
    // (reaction, first speed, last speed, count) of each run of equal reactions.
    let mut groups: Vec<(usize, f64, f64, usize)> = Vec::new();
    for (&v, verdict) in speeds.iter().zip(verdicts) {
        let Some(k) = verdict.and_then(crate::ride::verdict_reaction) else { continue };
        match groups.last_mut() {
            Some(g) if g.0 == k => {
                g.2 = v;
                g.3 += 1;
            }
            _ => groups.push((k, v, v, 1)),
        }
    }
    let lead = "The comfort verdict";
    let at = |g: &(usize, f64, f64, usize), last: bool| match g.3 {
        1 => format!("at {} m/s", Num(g.1)),
        _ if last => format!("from {} m/s up", Num(g.1)),
        _ => format!("at {}–{} m/s", Num(g.1), Num(g.2)),
    };
    match groups.as_slice() {
        [] => String::new(),
        [g] => format!(
            "{lead} is “{}” at every speed{}.",
            words(g.0),
            if g.3 > 1 { format!(" from {} to {} m/s", Num(g.1), Num(g.2)) } else { format!(" ({} m/s)", Num(g.1)) }
        ),
        [first, middle @ .., last] => {
            let mut s = format!("{lead} goes from “{}” {}", words(first.0), at(first, false));
            for g in middle {
                let _ = std::fmt::Write::write_fmt(&mut s, format_args!(", to “{}” {}", words(g.0), at(g, false)));
            }
            let _ = std::fmt::Write::write_fmt(
                &mut s,
                format_args!(
                    "{} to “{}” {}.",
                    if middle.is_empty() { "" } else { " and" },
                    words(last.0),
                    at(last, true)
                ),
            );
            s
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// The reading of the verdicts across speeds: runs of one reaction taken together, the last
    /// "from … up"; one reaction "at every speed"; none, nothing.
    #[test]
    fn comfort_reading_names_each_reaction_with_its_speeds() {
        let v = |k: usize| {
            format!("95 % of these vehicles ride “{}” or better on a road", crate::ride::COMFORT_SCALE[k].words)
        };
        let (a, b, c) = (v(0), v(1), v(2));
        let speeds = [10.0, 15.0, 20.0, 25.0, 30.0];
        assert_eq!(
            comfort_reading(&speeds, &[Some(&a), Some(&a), Some(&b), Some(&b), Some(&b)]),
            "The comfort verdict goes from “not uncomfortable” at 10–15 m/s to “a little uncomfortable” from 20 m/s up."
        );
        assert_eq!(
            comfort_reading(&speeds, &[Some(&a), Some(&b), Some(&b), Some(&c), Some(&c)]),
            "The comfort verdict goes from “not uncomfortable” at 10 m/s, to “a little uncomfortable” at 15–20 m/s \
             and to “fairly uncomfortable” from 25 m/s up."
        );
        assert_eq!(
            comfort_reading(&speeds[..2], &[Some(&a), Some(&b)]),
            "The comfort verdict goes from “not uncomfortable” at 10 m/s to “a little uncomfortable” at 15 m/s."
        );
        assert_eq!(
            comfort_reading(&speeds[..3], &[Some(&c), Some(&c), Some(&c)]),
            "The comfort verdict is “fairly uncomfortable” at every speed from 10 to 20 m/s."
        );
        // “uncomfortable” alone is its own reaction, not the tail of “a little uncomfortable”.
        assert_eq!(crate::ride::verdict_reaction(&v(3)), Some(3));
        assert_eq!(comfort_reading(&speeds[..2], &[None, None]), "");
    }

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
