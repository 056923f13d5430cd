//! Accuracy of the modal analysis and of the band integrals.
//!
//! References, each independent of the closed-form partial fractions:
//! - adaptive Gauss–Kronrod quadrature of the directly evaluated PSD
//!   (`mean_squares_by_quadrature`: solves (K − ω²M + iωC) at each node);
//! - a composite Simpson rule on a very fine logarithmic grid, written here;
//! - values from an independent NumPy/SciPy implementation
//!   (tools/reference/halfcar_ref.py, stored in tools/reference/reference_values.json).
#![cfg(not(target_arch = "wasm32"))]

use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::params::{Param, ParamValues};
use halfcar::road::{Band, Road};
use halfcar::spectral::{mean_squares_by_quadrature, response_psd, Method, Response, ResponseAnalysis};
use proptest::prelude::*;

/// Largest relative difference over the twelve mean squares.
fn max_rel(a: &[f64], b: &[f64]) -> (f64, usize) {
    a.iter().zip(b).enumerate().map(|(i, (x, y))| ((x - y).abs() / y.abs(), i)).fold((0.0, 0), |m, v| {
        if v.0 > m.0 {
            v
        } else {
            m
        }
    })
}

/// Composite Simpson on a log grid (ω = e^u, dω = ω du): 2·10⁵ panels.
fn simpson_log(p: &ParamValues, band: &Band, method: Method) -> Vec<f64> {
    let n = 200_000; // even
    let (ua, ub) = (band.lo_rad_s().ln(), band.hi_rad_s().ln());
    let h = (ub - ua) / n as f64;
    let omegas: Vec<f64> = (0..=n).map(|i| (ua + h * i as f64).exp()).collect();
    let psd = response_psd(p, &Road::default(), method, &Default::default(), &omegas).unwrap();
    let mut sum = [0.0; 12];
    for (i, (w, row)) in omegas.iter().zip(&psd).enumerate() {
        let wt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for (s, v) in sum.iter_mut().zip(row) {
            *s += wt * v * w;
        }
    }
    sum.iter().map(|s| 2.0 * s * h / 3.0).collect()
}

#[test]
fn closed_form_matches_a_fine_simpson_grid() {
    let p = ParamValues::table1();
    for method in [Method::Modal, Method::Exact] {
        for band in [Band::iso2631(), Band::new(0.5, 2000.0).unwrap()] {
            let a = ResponseAnalysis::new(&p, &Road::default(), &band, method).unwrap();
            let s = simpson_log(&p, &band, method);
            let (err, i) = max_rel(&a.mean_square, &s);
            assert!(err < 1e-9, "{method:?} {band:?}: {} off by {err:e}", Response::ALL[i].info().key);
        }
    }
}

fn reference_values() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tools/reference/reference_values.json"))
        .expect("tools/reference/reference_values.json (regenerate with tools/reference/halfcar_ref.py)");
    serde_json::from_str(&text).unwrap()
}

/// Output names of the reference script → ours.
const REFERENCE_KEYS: [(&str, Response); 12] = [
    ("body_disp", Response::Body),
    ("pitch", Response::Pitch),
    ("front_wheel", Response::FrontWheel),
    ("rear_wheel", Response::RearWheel),
    ("front_susp_defl", Response::FrontSuspension),
    ("rear_susp_defl", Response::RearSuspension),
    ("front_tyre_defl", Response::FrontTyre),
    ("rear_tyre_defl", Response::RearTyre),
    ("front_tyre_load", Response::FrontTyreLoad),
    ("rear_tyre_load", Response::RearTyreLoad),
    ("body_acc", Response::BodyAccel),
    ("pitch_acc", Response::PitchAccel),
];

fn reference_vehicle(v: &serde_json::Value) -> ParamValues {
    ParamValues::new(std::array::from_fn(|i| v["params"][Param::ALL[i].key()].as_f64().unwrap())).unwrap()
}

/// Independent NumPy/SciPy values (tools/reference/halfcar_ref.py): band
/// integrals by Gauss–Legendre in ln ω, cross-checked there against SciPy's quad.
#[test]
fn matches_the_independent_numpy_reference() {
    let r = reference_values();
    let mut compared = 0;
    for (name, v) in r["vehicles"].as_object().expect("vehicles") {
        let p = reference_vehicle(v);
        let m = ModalAnalysis::new(&SystemMatrices::new(&p)).unwrap();
        for j in 0..4 {
            let (w, z) = (v["natural_frequencies_rad_s"][j].as_f64().unwrap(), v["modal_zeta"][j].as_f64().unwrap());
            assert!((m.omega_rad_s[j] - w).abs() < 1e-12 * w, "{name} ω{}", j + 1);
            assert!((m.zeta[j] - z).abs() < 1e-12 * z, "{name} ζ{}", j + 1);
        }
        for (bname, b) in v["bands"].as_object().unwrap() {
            let band = Band::new(b["band_rad_s"][0].as_f64().unwrap(), b["band_rad_s"][1].as_f64().unwrap()).unwrap();
            for method in [Method::Modal, Method::Exact] {
                let a = ResponseAnalysis::new(&p, &Road::default(), &band, method).unwrap();
                for (key, resp) in REFERENCE_KEYS {
                    let want = b[method.name()][key].as_f64().unwrap();
                    let got = a.mean_square[Response::ALL.iter().position(|x| *x == resp).unwrap()];
                    assert!((got - want).abs() <= 1e-9 * want, "{name} {bname} {method:?} {key}: {got:e} vs {want:e}");
                    compared += 1;
                }
            }
        }
    }
    assert!(compared >= 4 * 3 * 2 * 12, "only {compared} reference values");
}

/// Outputs that converge without a band (deflections, tyre loads,
/// accelerations) against the reference's Lyapunov-equation values (state
/// space, no frequency integral at all), using a very wide band [10⁻⁶, 10⁷] rad/s.
#[test]
fn convergent_outputs_match_the_lyapunov_full_band_values() {
    let r = reference_values();
    let band = Band::new(1e-6, 1e7).unwrap();
    let mut compared = 0;
    for (name, v) in r["vehicles"].as_object().unwrap() {
        let p = reference_vehicle(v);
        for method in [Method::Modal, Method::Exact] {
            let a = ResponseAnalysis::new(&p, &Road::default(), &band, method).unwrap();
            for (key, resp) in REFERENCE_KEYS {
                let Some(want) = v["full_band_lyapunov"][method.name()][key].as_f64() else { continue };
                let got = a.mean_square[Response::ALL.iter().position(|x| *x == resp).unwrap()];
                // The band leaves out tails of order 1/ω_max relative (tyre deflection ~ 1/ω² PSD).
                assert!((got - want).abs() <= 1e-6 * want, "{name} {method:?} {key}: {got:e} vs {want:e}");
                compared += 1;
            }
        }
    }
    assert!(compared >= 4 * 2 * 8, "only {compared} Lyapunov values");
}

/// Parameter sets across the supported physical range: each parameter
/// between 1/3 and 3 times its Table 1 value (log-uniform).
fn vehicles() -> impl Strategy<Value = ParamValues> {
    proptest::array::uniform12(-1.0986f64..1.0986).prop_map(|u| {
        let v: [f64; 12] = std::array::from_fn(|i| Param::ALL[i].info().table1 * u[i].exp());
        ParamValues::new(v).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Eigen invariants and finite, positive outputs for every vehicle.
    #[test]
    fn modal_invariants_hold(p in vehicles()) {
        let sys = SystemMatrices::new(&p);
        let m = ModalAnalysis::new(&sys).unwrap();
        prop_assert!(m.residual(&sys) < 1e-12, "residual {}", m.residual(&sys));
        prop_assert!(m.orthonormality_error(&sys) < 1e-12);
        prop_assert!(m.omega_rad_s.windows(2).all(|w| w[0] <= w[1]));
        let k = m.recompose_stiffness(&sys);
        prop_assert!((k - sys.stiffness).abs().max() < 1e-9 * sys.stiffness.abs().max());
    }

    /// Closed form against adaptive quadrature of the direct PSD, both methods.
    #[test]
    fn closed_form_matches_quadrature(p in vehicles(), exact in any::<bool>()) {
        let method = if exact { Method::Exact } else { Method::Modal };
        let band = Band::iso2631();
        let a = ResponseAnalysis::new(&p, &Road::default(), &band, method).unwrap();
        let q = mean_squares_by_quadrature(&p, &Road::default(), &band, method, &Default::default()).unwrap();
        let (err, i) = max_rel(&a.mean_square, &q);
        prop_assert!(err < 1e-7, "{:?} {}: {err:e}", method, Response::ALL[i].info().key);
        prop_assert!(a.mean_square.iter().all(|x| x.is_finite() && *x > 0.0));
    }

    /// As damping → 0 the modal (decoupled) damping approximation becomes
    /// exact: the relative modal–exact difference shrinks with the damping.
    /// What it neglects, the off-diagonal modal damping c̃_jk = φ_jᵀCφ_k,
    /// matters in proportion to ε = max |c̃_jk| ω_k / |ω_k² − ω_j²| (first-order
    /// perturbation of mode j's resonance by mode k), so the difference only
    /// falls once ε is small: for two nearly coincident wheel-hop modes
    /// (0.4 % apart) it stays ~20 % down to ζ ≈ 10⁻³. The vehicle's dampers
    /// are therefore scaled to ε = 0.03 (by at most 0.1) and to ten times
    /// less. The difference mostly falls as the square of the scale (the
    /// first-order term is odd about each resonance), but in some vehicles a
    /// linear part of the opposite sign makes one output's difference cross
    /// zero near ε = 0.03; the larger difference at the first scale and at
    /// twice it is the reference. Over 5480 evaluated cases the ratio was 0.003 in the median
    /// and 0.10 at worst (limit 0.3); 9 % were skipped, refused as undamped.
    #[test]
    fn modal_tends_to_exact_as_damping_vanishes(p in vehicles()) {
        let sys = SystemMatrices::new(&p);
        let modes = ModalAnalysis::new(&sys).unwrap();
        let c = modes.shapes.transpose() * sys.damping * modes.shapes;
        let w = modes.omega_rad_s;
        let mut eps = 0.0f64;
        for j in 0..4 {
            for k in 0..4 {
                if j != k {
                    eps = eps.max(c[(j, k)].abs() * w[k] / (w[k] * w[k] - w[j] * w[j]).abs());
                }
            }
        }
        let s1 = (0.03 / eps).min(0.1);
        if s1 <= 0.0 {
            return Ok(()); // coincident modes (ε infinite): no damping scale makes the coupling small
        }
        let diff = |scale: f64| -> Option<f64> {
            let v = p.with(Param::Cs1, p.get(Param::Cs1) * scale).unwrap();
            let v = v.with(Param::Cs2, v.get(Param::Cs2) * scale).unwrap();
            let band = Band::iso2631();
            // Vehicles whose lightest mode falls below the supported ζ are refused; skip them.
            let m = ResponseAnalysis::new(&v, &Road::default(), &band, Method::Modal).ok()?;
            let e = ResponseAnalysis::new(&v, &Road::default(), &band, Method::Exact).ok()?;
            Some(max_rel(&m.mean_square, &e.mean_square).0)
        };
        let (Some(d1a), Some(d1b), Some(d2)) = (diff(s1), diff(2.0 * s1), diff(s1 / 10.0)) else { return Ok(()) };
        let d1 = d1a.max(d1b);
        prop_assert!(d2 < 0.3 * d1.max(1e-12) || d2 < 1e-6, "difference did not shrink: {d1a:e}, {d1b:e} -> {d2:e} (ε = {eps:e} at the vehicle's own damping, scales {s1:e} and twice, {:e})", s1 / 10.0);
    }
}

/// Near-critical and over-critical damping: the pole pairs merge, the
/// closed form hands over to quadrature, and the answers stay continuous.
#[test]
fn heavy_damping_stays_accurate() {
    for scale in [10.0, 30.0, 60.0, 100.0, 300.0] {
        let p = ParamValues::table1();
        let p = p.with(Param::Cs1, p.get(Param::Cs1) * scale).unwrap();
        let p = p.with(Param::Cs2, p.get(Param::Cs2) * scale).unwrap();
        for method in [Method::Modal, Method::Exact] {
            let a = ResponseAnalysis::new(&p, &Road::default(), &Band::iso2631(), method).unwrap();
            let q = mean_squares_by_quadrature(&p, &Road::default(), &Band::iso2631(), method, &Default::default())
                .unwrap();
            let (err, i) = max_rel(&a.mean_square, &q);
            assert!(err < 1e-7, "scale {scale} {method:?} {}: {err:e}", Response::ALL[i].info().key);
        }
    }
}
