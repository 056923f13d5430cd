//! Ride comfort: where the occupant sits on the body, and ISO 2631-1's
//! comfort scale for the point vibration total value a_v.

use crate::error::{Error, Num, Rule};
use crate::params::{Param, ParamValues};
use crate::road::{RearInput, Road, RoadClass};
use serde::{Deserialize, Serialize};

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
            )
            .with(Rule::Wheelbase { lo: -l2, hi: l1 })]
        } else {
            Vec::new()
        }
    }
}

/// One reaction of ISO 2631-1 Annex C to a point vibration total value a_v:
/// `lo ≤ a_v < hi` m/s² (`hi` = ∞ for the last). The ranges overlap as the
/// standard publishes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    /// The reaction's words.
    pub words: &'static str,
    /// Lower limit, m/s².
    pub lo_m_s2: f64,
    /// Upper limit, m/s² (∞ for "extremely uncomfortable").
    pub hi_m_s2: f64,
}

/// ISO 2631-1 Annex C: likely reactions of passengers in public transport to
/// the overall vibration total value, mildest first.
pub const COMFORT_SCALE: [Reaction; 6] = [
    Reaction { words: "not uncomfortable", lo_m_s2: 0.0, hi_m_s2: 0.315 },
    Reaction { words: "a little uncomfortable", lo_m_s2: 0.315, hi_m_s2: 0.63 },
    Reaction { words: "fairly uncomfortable", lo_m_s2: 0.5, hi_m_s2: 1.0 },
    Reaction { words: "uncomfortable", lo_m_s2: 0.8, hi_m_s2: 1.6 },
    Reaction { words: "very uncomfortable", lo_m_s2: 1.25, hi_m_s2: 2.5 },
    Reaction { words: "extremely uncomfortable", lo_m_s2: 2.0, hi_m_s2: f64::INFINITY },
];

/// The share of sampled vehicles in each band of the comfort scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComfortBand {
    /// The reaction ([`Reaction::words`]).
    pub reaction: String,
    /// Lower limit of a_v, m/s².
    pub lo: f64,
    /// Upper limit of a_v, m/s² (`null`: none).
    pub hi: Option<f64>,
    /// Share of the vehicles with `lo ≤ a_v < hi`, of those kept for quantiles.
    pub share: f64,
}

/// The comfort verdict of a run: the shares and a plain sentence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comfort {
    /// One entry per reaction of [`COMFORT_SCALE`], in its order.
    pub bands: Vec<ComfortBand>,
    /// E.g. "95 % of these vehicles ride “a little uncomfortable” or better on a class C road at 20 m/s".
    pub verdict: String,
}

impl Comfort {
    /// From sampled values of a_v² ((m/s²)², the `ride_av_sq` output) and the
    /// words for the road (`"on a class C road at 20 m/s"`); `None` without samples.
    ///
    /// The verdict names the mildest reaction whose upper limit at least 95 %
    /// of the vehicles stay below, with that share rounded down to a whole
    /// per cent (so it never overstates); if none does, the share in the last band.
    pub fn from_squares(av_squared: &[f64], road_words: &str) -> Option<Comfort> {
        if av_squared.is_empty() {
            return None;
        }
        let n = av_squared.len() as f64;
        // a_v by the correctly rounded square root, compared with the published limits.
        let mut in_band = [0u64; 6];
        let mut below_hi = [0u64; 6];
        for &x in av_squared {
            let av = x.sqrt();
            for (k, r) in COMFORT_SCALE.iter().enumerate() {
                in_band[k] += u64::from(av >= r.lo_m_s2 && av < r.hi_m_s2);
                below_hi[k] += u64::from(av < r.hi_m_s2);
            }
        }
        let bands = COMFORT_SCALE
            .iter()
            .zip(in_band)
            .map(|(r, c)| ComfortBand {
                reaction: r.words.into(),
                lo: r.lo_m_s2,
                hi: r.hi_m_s2.is_finite().then_some(r.hi_m_s2),
                share: c as f64 / n,
            })
            .collect();
        let verdict = verdict(&below_hi, in_band[COMFORT_SCALE.len() - 1], av_squared.len() as u64, road_words);
        Some(Comfort { bands, verdict })
    }
}

/// The verdict of `n` vehicles of which `below_hi[k]` have a_v below the upper
/// limit of reaction k of [`COMFORT_SCALE`] and `in_last` lie in the last band.
pub fn verdict(below_hi: &[u64; 6], in_last: u64, n: u64, road_words: &str) -> String {
    let last = COMFORT_SCALE.len() - 1;
    match (0..last).find(|&k| below_hi[k] as f64 >= 0.95 * n as f64) {
        Some(k) => verdict_words(Some(k), (100 * below_hi[k]) / n, road_words),
        None => verdict_words(None, ((100 * in_last) / n).max(1), road_words),
    }
}

/// The verdict's sentence: `percent` % ride reaction `k` (None: the last
/// band's share) "or better" where k is neither the mildest nor the last.
pub fn verdict_words(k: Option<usize>, percent: u64, road_words: &str) -> String {
    let last = COMFORT_SCALE.len() - 1;
    match k {
        Some(0) => format!("{percent} % of these vehicles ride “{}” {road_words}", COMFORT_SCALE[0].words),
        Some(k) if k < last => {
            format!("{percent} % of these vehicles ride “{}” or better {road_words}", COMFORT_SCALE[k].words)
        }
        _ => format!("{percent} % of these vehicles ride “{}” {road_words}", COMFORT_SCALE[last].words),
    }
}

/// The reaction of [`COMFORT_SCALE`] a verdict of [`verdict_words`] names
/// (its quoted words), if any.
pub fn verdict_reaction(verdict: &str) -> Option<usize> {
    COMFORT_SCALE.iter().position(|r| verdict.contains(&format!("“{}”", r.words)))
}

/// Words for a road in a verdict: "on a class C road at 20 m/s", or with a
/// free A_b "on a road of A_b = 1.4e-5 m (class C) at 50 m/s"; "with the rear
/// wheel on the front's track" when the rear input is delayed.
pub fn road_words(road: &Road) -> String {
    let surface = match road.class {
        Some(c) => format!("on a class {} road", c.name()),
        None => format!("on a road of A_b = {} m (class {})", Num(road.a_b), RoadClass::of_a_b(road.a_b).name()),
    };
    let rear = match road.rear_input {
        RearInput::Delayed => ", the rear wheel on the front's track,",
        RearInput::Independent => "",
    };
    format!("{surface}{rear} at {} m/s", Num(road.speed))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn shares_and_verdict() {
        // a_v = 0.1, 0.4, 0.55, 0.9 and sixteen at 0.2: 20 vehicles.
        let mut sq: Vec<f64> = [0.1f64, 0.4, 0.55, 0.9].iter().map(|a| a * a).collect();
        sq.extend(std::iter::repeat_n(0.04, 16));
        let road = Road { class: Some(RoadClass::C), a_b: RoadClass::C.a_b_m(), speed: 20.0, ..Road::default() };
        let c = Comfort::from_squares(&sq, &road_words(&road)).unwrap();
        let shares: Vec<f64> = c.bands.iter().map(|b| b.share).collect();
        assert_eq!(shares, [17.0 / 20.0, 2.0 / 20.0, 2.0 / 20.0, 1.0 / 20.0, 0.0, 0.0]);
        // 17 of 20 (85 %) below 0.315, 19 of 20 (95 %) below 0.63.
        assert_eq!(
            c.verdict,
            "95 % of these vehicles ride “a little uncomfortable” or better on a class C road at 20 m/s"
        );
        // 18 of 19 (94.7 %) below 0.63: not enough; 19 of 19 below 1.0.
        let c = Comfort::from_squares(&sq[1..], "here").unwrap();
        assert_eq!(c.verdict, "100 % of these vehicles ride “fairly uncomfortable” or better here");
        assert_eq!(c.bands[5].hi, None);
        assert!(Comfort::from_squares(&[], "x").is_none());
        let smooth = Comfort::from_squares(&[0.01; 10], "on a road").unwrap();
        assert_eq!(smooth.verdict, "100 % of these vehicles ride “not uncomfortable” on a road");
        let rough = Comfort::from_squares(&[9.0; 3], "there").unwrap();
        assert_eq!(rough.verdict, "100 % of these vehicles ride “extremely uncomfortable” there");
    }

    #[test]
    fn words_for_the_road() {
        assert_eq!(road_words(&Road::default()), "on a road of A_b = 1.4e-5 m (class C) at 50 m/s");
        let r = Road { rear_input: RearInput::Delayed, ..Road::default() };
        assert!(road_words(&r).contains(", the rear wheel on the front's track, at 50 m/s"));
    }
}
