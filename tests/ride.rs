//! The ride-comfort outputs: the ISO 2631-1 weightings, the seat and the
//! weighted mean squares, each against a reference that shares nothing with
//! the closed forms:
//! - ISO 8041-1 Annex B values of |W| (the shared standards note);
//! - dense Simpson quadrature, written here, of `|W(iω)|²·Σ_i|G_i(ω)|²·S(ω)`
//!   with `G_i` from `direct_transfer` (a 4 × 4 solve per frequency, no
//!   pole–residue form) and W from its product form;
//! - the dynamic-index-1 identity: with `I_s = m_s l1 l2` the body point over
//!   an axle moves as a quarter car (closed form of the note, §4);
//! - exact algebraic relations (a_v², the seat as a quadratic in x).
#![cfg(not(target_arch = "wasm32"))]

use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::numerics::Complex;
use halfcar::params::{Param, ParamValues};
use halfcar::ride::Seat;
use halfcar::road::{Band, RearInput, Road};
use halfcar::spectral::{direct_transfer, response_psd, Method, Options, Response, ResponseAnalysis, Weighting};
use proptest::prelude::*;

const SEAT: usize = Response::SeatAccel as usize;
const SEAT_WK: usize = Response::SeatAccelWk as usize;
const PITCH_WE: usize = Response::PitchAccelWe as usize;

fn analysis(p: &ParamValues, band: &Band, method: Method, x: f64) -> ResponseAnalysis {
    analysis_on(&Road::default(), p, band, method, x)
}

fn analysis_on(road: &Road, p: &ParamValues, band: &Band, method: Method, x: f64) -> ResponseAnalysis {
    let options = Options { seat: Seat { x_m: x }, ..Options::default() };
    ResponseAnalysis::with_options(p, road, band, method, &options).unwrap()
}

fn delayed(speed: f64) -> Road {
    Road { speed, rear_input: RearInput::Delayed, ..Road::default() }
}

/// Composite Simpson in u = ln ω (dω = ω du) over the band, `n` panels, of
/// every component of `f(ω)`; times 2 for the two-sided band (ω and −ω).
fn simpson_log<const N: usize>(band: &Band, n: usize, mut f: impl FnMut(f64) -> [f64; N]) -> [f64; N] {
    let (ua, ub) = (band.lo_rad_s().ln(), band.hi_rad_s().ln());
    let h = (ub - ua) / n as f64;
    let mut sum = [0.0; N];
    for i in 0..=n {
        let w = (ua + h * i as f64).exp();
        let weight = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for (s, v) in sum.iter_mut().zip(f(w)) {
            *s += weight * v * w;
        }
    }
    sum.map(|s| 2.0 * s * h / 3.0)
}

/// `[seat Wk, pitch We]` mean squares by Simpson of the weighted PSD with
/// `direct_transfer` (the decoupled receptance for the modal method: only for
/// vehicles without coupled close modes).
fn weighted_by_direct_transfer(p: &ParamValues, band: &Band, method: Method, x: f64) -> [f64; 2] {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    assert!(method == Method::Exact || modal.coupling.is_none(), "direct_transfer is the decoupled receptance");
    let s0 = Road::default().velocity_psd();
    simpson_log(band, 200_000, |w| {
        let (mut seat, mut pitch) = (0.0, 0.0);
        for i in 0..2 {
            let z = direct_transfer(&sys, &modal, method, i, w);
            // Acceleration per unit road displacement: −ω²z; S = A_b·v/ω².
            seat += (z[0] + z[1] * x).norm_sqr();
            pitch += z[1].norm_sqr();
        }
        let (wk, we) = (Weighting::Wk.at(w).norm_sqr(), Weighting::We.at(w).norm_sqr());
        [wk * seat * w * w * s0, we * pitch * w * w * s0]
    })
}

fn max_rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// (a) |W| at the exact one-third-octave centres 10^(k/10) Hz against ISO
/// 8041-1 Annex B (the shared note's values), within ±0.5 %; the worst
/// deviation is about 4e-4 (as the note says the formula reproduces them).
#[test]
fn weightings_match_iso_8041_annex_b() {
    let cases: [(Weighting, &[(f64, f64)]); 3] = [
        (
            Weighting::Wk,
            &[
                (-10.0, 0.03121),
                (-3.0, 0.4188),
                (0.0, 0.4825),
                (3.0, 0.5308),
                (6.0, 0.9648),
                (8.0, 1.054),
                (10.0, 0.9884),
                (12.0, 0.7743),
                (15.0, 0.4031),
                (19.0, 0.1339),
            ],
        ),
        (Weighting::Wd, &[(0.0, 1.011), (6.0, 0.5143), (12.0, 0.1266)]),
        (Weighting::We, &[(-1.0, 0.9423), (0.0, 0.8798), (9.0, 0.1263)]),
    ];
    let mut worst = 0.0f64;
    for (w, values) in cases {
        for &(k, expected) in values {
            let f = 10f64.powf(k / 10.0);
            let dev = (w.gain(f) / expected - 1.0).abs();
            assert!(dev < 5e-3, "{} at {f} Hz: {} vs {expected}", w.name(), w.gain(f));
            worst = worst.max(dev);
        }
    }
    assert!(worst < 1e-3, "worst deviation {worst:e}: the formula should reproduce Annex B to ~4e-4");
    eprintln!("Annex B: worst relative deviation {worst:e}");
}

/// (b) The weighted outputs against Simpson of the directly evaluated
/// weighted PSD, both methods, the seat at, ahead of and behind the CG, the
/// comfort band and wider and narrower ones, light to heavy damping.
#[test]
fn weighted_outputs_match_the_direct_weighted_psd() {
    let m = ParamValues::table1();
    let mut worst = 0.0f64;
    for (damper_scale, x) in [(1.0, 0.0), (0.3, 1.0), (3.0, -1.5)] {
        let p = m.with(Param::Cs1, m.get(Param::Cs1) * damper_scale).unwrap();
        let p = p.with(Param::Cs2, m.get(Param::Cs2) * damper_scale).unwrap();
        for band in [Band::iso2631(), Band::new(0.3, 2000.0).unwrap(), Band::new(5.0, 40.0).unwrap()] {
            for method in [Method::Modal, Method::Exact] {
                let a = analysis(&p, &band, method, x);
                let [seat, pitch] = weighted_by_direct_transfer(&p, &band, method, x);
                for (key, got, want) in [
                    ("seat_accel_wk", a.mean_square[SEAT_WK], seat),
                    ("pitch_accel_we", a.mean_square[PITCH_WE], pitch),
                ] {
                    let err = max_rel(got, want);
                    assert!(err < 1e-8, "{method:?} {band:?} scale {damper_scale} x {x} {key}: {got:e} vs {want:e}");
                    worst = worst.max(err);
                }
            }
        }
    }
    eprintln!("weighted vs direct Simpson: worst relative difference {worst:e}");
}

/// The quarter car of the note (§4): sprung mass `ms`, unsprung `mu`,
/// suspension `ks`, `cs`, tyre `kt`; body acceleration per unit road
/// displacement, `−ω² x_s(ω)`, from its 2 × 2 dynamic stiffness.
fn quarter_car_accel(ms: f64, mu: f64, ks: f64, cs: f64, kt: f64, w: f64) -> Complex {
    let c = Complex::new(ks, w * cs);
    let a11 = Complex::new(ks - w * w * ms, w * cs);
    let a22 = Complex::new(ks + kt - w * w * mu, w * cs);
    // [a11, −c; −c, a22] [x_s; x_u] = [0; kt]  ⇒  x_s = c·kt / (a11·a22 − c²).
    let xs = c * kt / (a11 * a22 - c * c);
    -xs * (w * w)
}

/// A vehicle of dynamic index 1 (`I_s = m_s l1 l2`): the body points over the
/// axles decouple into two quarter cars with sprung masses `m_s l2/L` (front)
/// and `m_s l1/L` (rear).
fn index_one() -> ParamValues {
    let m = ParamValues::table1();
    m.with(Param::Is, m.get(Param::Ms) * m.get(Param::L1) * m.get(Param::L2)).unwrap()
}

/// (c) The dynamic-index-1 identity, exact method: the seat over the front
/// (x = l1) or rear (x = −l2) axle has the quarter car's body acceleration.
/// Unweighted, over 1e-4 … 1e5 rad/s, against the note's whole-axis closed
/// form `σ² = π S₀ [k_t c_s/m_s² + k_s² M/(c_s m_s²)]`, `M = m_s + m_u`
/// (the band's tails are below 1e-12 of it); Wk-weighted, against Simpson of
/// the quarter car's weighted PSD (its own 2 × 2 solve).
#[test]
fn seat_over_an_axle_is_a_quarter_car_at_dynamic_index_one() {
    let p = index_one();
    let g = |k: Param| p.get(k);
    let l = g(Param::L1) + g(Param::L2);
    let s0 = Road::default().velocity_psd();
    let wide = Band::new(1e-4, 1e5).unwrap();
    let axles = [
        (g(Param::L1), g(Param::Ms) * g(Param::L2) / l, g(Param::Mu1), g(Param::Ks1), g(Param::Cs1), g(Param::Kt1)),
        (-g(Param::L2), g(Param::Ms) * g(Param::L1) / l, g(Param::Mu2), g(Param::Ks2), g(Param::Cs2), g(Param::Kt2)),
    ];
    for (x, ms, mu, ks, cs, kt) in axles {
        let big_m = ms + mu;
        let closed = std::f64::consts::PI * s0 * (kt * cs / (ms * ms) + ks * ks * big_m / (cs * ms * ms));
        let a = analysis(&p, &wide, Method::Exact, x);
        let err = max_rel(a.mean_square[SEAT], closed);
        assert!(err < 1e-9, "x = {x}: seat_accel {:e} vs quarter car {closed:e} ({err:e})", a.mean_square[SEAT]);
        // Each quarter car sees one track, delayed or not: the same variance.
        for speed in [3.0, 30.0] {
            let road = Road { a_b: Road::default().a_b * Road::default().speed / speed, ..delayed(speed) };
            let a = analysis_on(&road, &p, &wide, Method::Exact, x);
            let err = max_rel(a.mean_square[SEAT], closed);
            assert!(err < 1e-9, "x = {x}, delayed at {speed} m/s: {:e} vs {closed:e}", a.mean_square[SEAT]);
            let band = Band::iso2631();
            let plain = analysis(&p, &band, Method::Exact, x).mean_square[SEAT_WK];
            let a = analysis_on(&road, &p, &band, Method::Exact, x);
            let err = max_rel(a.mean_square[SEAT_WK], plain);
            assert!(err < 1e-9, "x = {x}, delayed at {speed} m/s: weighted {:e} vs {plain:e}", a.mean_square[SEAT_WK]);
        }
        eprintln!("index 1, x = {x}: seat_accel vs closed form {err:e} (quadrature used: {})", a.used_quadrature);
        for band in [Band::iso2631(), Band::new(0.05, 5000.0).unwrap()] {
            let a = analysis(&p, &band, Method::Exact, x);
            let [want] = simpson_log(&band, 200_000, |w| {
                [Weighting::Wk.at(w).norm_sqr() * quarter_car_accel(ms, mu, ks, cs, kt, w).norm_sqr() * s0 / (w * w)]
            });
            let err = max_rel(a.mean_square[SEAT_WK], want);
            assert!(err < 1e-8, "x = {x} {band:?}: seat_accel_wk {:e} vs quarter car {want:e}", a.mean_square[SEAT_WK]);
            eprintln!("index 1, x = {x} {:?} Hz: seat_accel_wk vs quarter car {err:e}", band.hz());
        }
    }
}

/// The delayed rear input: the weighted outputs against Simpson of
/// `|W|²·|G₁ + G₂e^{−iωτ}|²·S` with `direct_transfer`, both methods, seat off
/// the CG, speeds 2–50 m/s (τ = 1.5 … 0.06 s), on a grid fine enough for the
/// oscillation (≥ 80 points per period of e^{−iωτ} at the band's top).
#[test]
fn delayed_weighted_outputs_match_the_direct_weighted_psd() {
    let p = ParamValues::table1();
    let (x, band) = (0.6, Band::iso2631());
    let sys = SystemMatrices::new(&p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    let mut worst = 0.0f64;
    for speed in [2.0, 10.0, 50.0] {
        let road = delayed(speed);
        let tau = (p.get(Param::L1) + p.get(Param::L2)) / speed;
        for method in [Method::Modal, Method::Exact] {
            let a = analysis_on(&road, &p, &band, method, x);
            let [seat, pitch] = simpson_log(&band, 400_000, |w| {
                let z: [_; 2] = std::array::from_fn(|i| direct_transfer(&sys, &modal, method, i, w));
                let delay = Complex::new((w * tau).cos(), -(w * tau).sin());
                let seat = (z[0][0] + z[0][1] * x) + (z[1][0] + z[1][1] * x) * delay;
                let pitch = z[0][1] + z[1][1] * delay;
                let s = road.velocity_psd() * w * w;
                [
                    Weighting::Wk.at(w).norm_sqr() * seat.norm_sqr() * s,
                    Weighting::We.at(w).norm_sqr() * pitch.norm_sqr() * s,
                ]
            });
            for (key, got, want) in
                [("seat_accel_wk", a.mean_square[SEAT_WK], seat), ("pitch_accel_we", a.mean_square[PITCH_WE], pitch)]
            {
                let err = max_rel(got, want);
                assert!(err < 1e-8, "{method:?} v = {speed} {key}: {got:e} vs {want:e}");
                worst = worst.max(err);
            }
            assert!(!a.used_quadrature, "{method:?} v = {speed}: the closed form should be trusted");
        }
    }
    eprintln!("delayed weighted vs direct Simpson: worst relative difference {worst:e}");
}

/// (d) `ride_av_sq = seat_accel_wk + 0.40²·pitch_accel_we`, bit for bit, in
/// every method.
#[test]
fn ride_av_sq_is_the_point_vibration_total_value() {
    let k2 = 0.40f64 * 0.40;
    assert!((k2 - 0.16).abs() < 1e-16);
    for method in [Method::Modal, Method::Exact] {
        for x in [0.0, 1.0, -1.7] {
            let a = analysis(&ParamValues::table1(), &Band::iso2631(), method, x);
            let ms = a.mean_square;
            assert_eq!(ms[Response::RideAvSq as usize], ms[SEAT_WK] + k2 * ms[PITCH_WE], "{method:?} x = {x}");
        }
    }
}

/// (e) The seat's acceleration `ẍ_s + x θ̈` has the mean square
/// `A + 2Bx + Cx²` with A = body_accel, C = pitch_accel: three seat
/// positions fix B, a fourth must follow; the Wk-weighted one is a quadratic
/// in x too (its fourth point predicted from three).
#[test]
fn seat_mean_square_is_quadratic_in_x() {
    let p = ParamValues::table1();
    for method in [Method::Modal, Method::Exact] {
        let band = Band::iso2631();
        let at = |x: f64| analysis(&p, &band, method, x).mean_square;
        let (m, z, pl) = (at(-1.0), at(0.0), at(1.0));
        let (a, c) = (z[Response::BodyAccel as usize], z[Response::PitchAccel as usize]);
        assert!(max_rel(z[SEAT], a) < 1e-13, "{method:?}: seat at the CG {} vs body {a}", z[SEAT]);
        let curvature = (pl[SEAT] + m[SEAT] - 2.0 * z[SEAT]) / 2.0;
        assert!(max_rel(curvature, c) < 1e-9, "{method:?}: curvature {curvature:e} vs pitch_accel {c:e}");
        let b = (pl[SEAT] - m[SEAT]) / 4.0;
        let x4 = 1.2;
        let predicted = a + 2.0 * b * x4 + c * x4 * x4;
        assert!(max_rel(at(x4)[SEAT], predicted) < 1e-10, "{method:?}: seat at {x4}");
        // Wk: the same quadratic through its own three points.
        let (wm, wz, wp) = (m[SEAT_WK], z[SEAT_WK], pl[SEAT_WK]);
        let (cw, bw) = ((wp + wm - 2.0 * wz) / 2.0, (wp - wm) / 4.0);
        let predicted = wz + 2.0 * bw * x4 + cw * x4 * x4;
        assert!(max_rel(at(x4)[SEAT_WK], predicted) < 1e-10, "{method:?}: weighted seat at {x4}");
    }
}

/// Parameter sets across the supported physical range (as tests/accuracy.rs):
/// each parameter between 1/3 and 3 times its Table 1 value (log-uniform).
fn vehicles() -> impl Strategy<Value = ParamValues> {
    proptest::array::uniform12(-1.0986f64..1.0986).prop_map(|u| {
        let v: [f64; 12] = std::array::from_fn(|i| Param::ALL[i].info().table1 * u[i].exp());
        ParamValues::new(v).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// The weighted outputs for any vehicle, seat within its wheelbase and band
    /// (0.05–2 Hz to 20–200 Hz), both methods, independent or delayed rear
    /// input at 5–100 m/s, against Simpson of the weighted PSD: the unweighted
    /// seat and pitch PSDs of `response_psd` (directly evaluated, coupled close
    /// modes and the delay included) times |W|² of the product form, on a grid
    /// of ≥ 100 points per period of e^{−iωτ}.
    #[test]
    fn weighted_outputs_match_quadrature(
        p in vehicles(),
        exact in any::<bool>(),
        seat in 0.0f64..1.0,
        lo_hz in 0.05f64..2.0,
        hi_hz in 20.0f64..200.0,
        delay in any::<bool>(),
        speed in 5.0f64..100.0,
    ) {
        let method = if exact { Method::Exact } else { Method::Modal };
        let road = if delay { delayed(speed) } else { Road::default() };
        let x = -p.get(Param::L2) + seat * (p.get(Param::L1) + p.get(Param::L2));
        let band = Band::new(2.0 * std::f64::consts::PI * lo_hz, 2.0 * std::f64::consts::PI * hi_hz).unwrap();
        let a = analysis_on(&road, &p, &band, method, x);
        let n = if delay { 400_000 } else { 100_000 };
        let (ua, ub) = (band.lo_rad_s().ln(), band.hi_rad_s().ln());
        let omegas: Vec<f64> = (0..=n).map(|i| (ua + (ub - ua) / n as f64 * i as f64).exp()).collect();
        let psd = response_psd(&p, &road, method, &Seat { x_m: x }, &omegas).unwrap();
        let mut k = 0;
        let [seat_ref, pitch_ref] = simpson_log(&band, n, |w| {
            let row = psd[k];
            k += 1;
            [Weighting::Wk.at(w).norm_sqr() * row[SEAT], Weighting::We.at(w).norm_sqr() * row[Response::PitchAccel as usize]]
        });
        for (key, got, want) in [("seat_accel_wk", a.mean_square[SEAT_WK], seat_ref), ("pitch_accel_we", a.mean_square[PITCH_WE], pitch_ref)] {
            prop_assert!(max_rel(got, want) < 1e-7, "{:?} delayed {} {}: {:e} vs {:e} (quadrature used: {})", method, delay, key, got, want, a.used_quadrature);
        }
    }
}
