//! The explain view's document (`src/explain.rs`, `halfcar explain`): the
//! numbers it shares with the mean vehicle are the library's `MeanVehicle`
//! bit for bit; what it adds is checked independently — |z(ω)| against a
//! 4×4 complex inverse of (K − ω²M + iωC) done here with nalgebra's LU, the
//! modal column against eq. (17) summed here, S(ω) = A_b·v/ω² by hand.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, write_config};
use halfcar::config::Config;
use halfcar::explain::{step_of_output, Explanation, Table, STEP_IDS};
use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::montecarlo::outputs;
use halfcar::numerics::Complex;
use halfcar::output::MeanVehicle;
use halfcar::spectral::{Method, Response};
use nalgebra::{Matrix4, Vector4};

const CONFIG: &str = r#"{"parameters":{"ks1":{"cov":0.1},"cs2":{"mean":1400}},
 "road":{"a_b":2.5e-5,"speed":20},"samples":100,"seed":7}"#;

fn explanation(text: &str) -> (Explanation, MeanVehicle, halfcar::montecarlo::RunSpec) {
    let spec = Config::from_json(text).unwrap().to_spec().unwrap();
    (Explanation::new(&spec).unwrap(), MeanVehicle::new(&spec).unwrap(), spec)
}

fn value(t: &Table, row: usize, col: usize) -> f64 {
    t.rows[row].values[col].expect("finite")
}

#[test]
fn steps_come_in_the_papers_order_with_their_ids() {
    let (e, ..) = explanation(CONFIG);
    let ids: Vec<&str> = e.steps.iter().map(|s| s.id).collect();
    assert_eq!(ids, STEP_IDS);
    for s in &e.steps {
        assert!(!s.equations.is_empty() && !s.meaning.is_empty() && !s.title.is_empty(), "{}", s.id);
        for t in &s.tables {
            for r in &t.rows {
                assert_eq!(r.values.len() + 1, t.columns.len(), "{} {}", s.id, t.key);
            }
        }
    }
    assert!(e.inputs.contains("A_b = 2.500e-5 m") && e.inputs.contains("v = 20.00 m/s"), "{}", e.inputs);
}

/// The numbers that are the mean vehicle's: bit for bit.
#[test]
fn shared_numbers_are_the_mean_vehicles() {
    let (e, mv, _) = explanation(CONFIG);
    let same = |a: f64, b: f64, what: &str| assert_eq!(a.to_bits(), b.to_bits(), "{what}: {a} vs {b}");
    let m = e.step("explain-step-matrices").unwrap();
    for (key, mat) in [
        ("paper_mass", &mv.paper_matrices.mass),
        ("paper_damping", &mv.paper_matrices.damping),
        ("paper_stiffness", &mv.paper_matrices.stiffness),
        ("symmetric_mass", &mv.symmetric_matrices.mass),
        ("symmetric_damping", &mv.symmetric_matrices.damping),
        ("symmetric_stiffness", &mv.symmetric_matrices.stiffness),
    ] {
        let t = m.table(key).unwrap();
        for (i, r) in mat.iter().enumerate() {
            for (j, v) in r.iter().enumerate() {
                same(value(t, i, j), *v, key);
            }
        }
    }
    let modes = e.step("explain-step-modes").unwrap();
    let t = modes.table("modes").unwrap();
    for j in 0..4 {
        same(value(t, j, 0), mv.omega_rad_s[j], "ω");
        same(value(t, j, 1), mv.frequency_hz[j], "f");
        for k in 0..4 {
            same(value(t, j, 2 + k), mv.shapes_z[j][k], "φ");
        }
    }
    same(modes.fact("eigen_residual").unwrap(), mv.eigen_residual, "residual");
    // Energy shares of a mass-normalised mode sum to 1.
    let shares = modes.table("energy_shares").unwrap();
    for j in 0..4 {
        let s: f64 = (0..4).map(|k| value(shares, j, k)).sum();
        assert!((s - 1.0).abs() < 1e-12, "mode {j}: {s}");
    }
    let d = e.step("explain-step-damping").unwrap().table("damping").unwrap();
    for j in 0..4 {
        same(value(d, j, 0), mv.zeta[j], "ζ");
        same(value(d, j, 1), mv.damped_modes[j].zeta, "ζ exact");
    }
    let ms = e.step("explain-step-mean-squares").unwrap().table("mean_squares").unwrap();
    for (i, r) in Response::ALL.iter().enumerate() {
        let key = r.info().key;
        same(value(ms, i, 0), mv.mean_square_modal[key], key);
        same(value(ms, i, 1), mv.mean_square_exact[key], key);
        let rel = (mv.mean_square_modal[key] - mv.mean_square_exact[key]) / mv.mean_square_exact[key];
        assert!((value(ms, i, 2) - rel).abs() <= 1e-15 * rel.abs().max(1e-300), "{key}");
        assert_eq!(ms.rows[i].key, Some(key));
        // Words, not the code name (issue 29: "front<sub>wheel</sub>" on the page).
        assert!(ms.rows[i].label.starts_with(&format!("mean square of {}", r.info().label)), "{}", ms.rows[i].label);
        assert!(!ms.rows[i].label.contains(key) || !key.contains('_'), "{}", ms.rows[i].label);
    }
}

/// |z(ω)| per unit road under each wheel: exact against nalgebra's LU
/// inverse of Q(iω) = K − ω²M + iωC times f_i (1e-10 relative), modal
/// against Σ_j φ_j (φ_j·f_i)/(ω_j² − ω² + 2iζ_jω_jω) summed here (1e-12).
#[test]
fn transfer_functions_against_a_direct_complex_solve() {
    let (e, _, spec) = explanation(CONFIG);
    let p = spec.uncertainty.mean_vehicle();
    let sys = SystemMatrices::new(&p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    let step = e.step("explain-step-transfer").unwrap();
    for (i, key) in [(0usize, "transfer_front"), (1, "transfer_rear")] {
        let t = step.table(key).unwrap();
        assert!(t.rows.len() >= 3);
        for r in 0..t.rows.len() {
            let w = value(t, r, 0);
            let q = Matrix4::from_fn(|a, b| {
                Complex::new(sys.stiffness[(a, b)] - w * w * sys.mass()[(a, b)], w * sys.damping[(a, b)])
            });
            let f = sys.road_force[i].map(|x| Complex::new(x, 0.0));
            let z = q.try_inverse().unwrap() * f;
            let mut zm = Vector4::<Complex>::zeros();
            for j in 0..4 {
                let (wj, zj) = (modal.omega_rad_s[j], modal.zeta_diagonal[j]);
                let h = Complex::new(1.0, 0.0) / Complex::new(wj * wj - w * w, 2.0 * zj * wj * w);
                let phi = modal.shapes.column(j);
                zm += phi.map(|x| Complex::new(x * phi.dot(&sys.road_force[i]), 0.0)) * h;
            }
            for k in 0..4 {
                let (exact, modal_v) = (value(t, r, 2 + 2 * k), value(t, r, 3 + 2 * k));
                assert!(
                    (exact - z[k].norm()).abs() <= 1e-10 * z[k].norm(),
                    "{key} ω={w} z{k}: {exact} vs {}",
                    z[k].norm()
                );
                assert!((modal_v - zm[k].norm()).abs() <= 1e-12 * zm[k].norm(), "{key} ω={w} z{k} modal");
            }
        }
    }
    // The resonance peaks 1/(2ζ_jω_j²), by hand.
    let peaks = step.table("resonance_peaks").unwrap();
    for j in 0..4 {
        let want = 1.0 / (2.0 * modal.zeta_diagonal[j] * modal.omega_rad_s[j].powi(2));
        assert!((value(peaks, j, 0) - want).abs() <= 1e-15 * want);
    }
}

/// S(ω) = A_b·v/ω² with A_b = 2.5e-5 m, v = 20 m/s, at every tabled ω, and the
/// band's edges 0.5 Hz and 80 Hz (the default band) as its first and last rows.
#[test]
fn road_psd_by_hand() {
    let (e, ..) = explanation(CONFIG);
    let step = e.step("explain-step-road").unwrap();
    assert_eq!(step.fact("a_b"), Some(2.5e-5));
    assert_eq!(step.fact("speed"), Some(20.0));
    assert_eq!(step.fact("velocity_psd"), Some(2.5e-5 * 20.0));
    assert_eq!(step.fact("delay"), None, "independent inputs have no delay");
    let t = step.table("road_psd").unwrap();
    let pi = std::f64::consts::PI;
    assert!((value(t, 0, 0) - pi).abs() < 1e-15 && (value(t, t.rows.len() - 1, 1) - 80.0).abs() < 1e-12);
    for r in 0..t.rows.len() {
        let w = value(t, r, 0);
        assert!((value(t, r, 2) - 2.5e-5 * 20.0 / (w * w)).abs() <= 1e-15 * value(t, r, 2));
    }
}

/// The delayed rear input states τ = L/v (L = l1 + l2 = 2.987 m of Table 1).
#[test]
fn delayed_rear_input_states_the_delay() {
    let (e, ..) = explanation(r#"{"road":{"class":"C","speed":25,"rear_input":"delayed"},"samples":10}"#);
    let step = e.step("explain-step-road").unwrap();
    assert!((step.fact("delay").unwrap() - (1.271 + 1.716) / 25.0).abs() < 1e-15);
    assert!(step.meaning.contains("later"), "{}", step.meaning);
    assert!(e.inputs.contains("ISO 8608 class C"));
}

/// Close modes (l1 = l2, I_s = m_s l1 l2: coincident pairs): the damping
/// step says which modes the code keeps coupled.
#[test]
fn coupled_close_modes_are_named() {
    let cfg = r#"{"parameters":{"l1":{"mean":1.5},"l2":{"mean":1.5},"ms":{"mean":1500},"Is":{"mean":3375},
      "mu1":{"mean":100},"mu2":{"mean":100},"ks1":{"mean":30000},"ks2":{"mean":30000},
      "kt1":{"mean":200000},"kt2":{"mean":200000},"cs1":{"mean":500},"cs2":{"mean":3000}},"samples":10}"#;
    let (e, mv, _) = explanation(cfg);
    assert!(mv.modal_coupling.coupled);
    let step = e.step("explain-step-damping").unwrap();
    assert!(step.meaning.contains("keeps modes"), "{}", step.meaning);
}

/// Every run output links to a step: frequencies to the modes, damping to eq. (14), the rest to eq. (18).
#[test]
fn every_output_has_its_step() {
    for o in outputs(Method::Exact) {
        let s = step_of_output(&o.key);
        assert!(STEP_IDS.contains(&s), "{}", o.key);
        let want = if o.key.starts_with("omega_damped") || o.key.starts_with("zeta") {
            "explain-step-damping"
        } else if o.key.starts_with("omega_") {
            "explain-step-modes"
        } else {
            "explain-step-mean-squares"
        };
        assert_eq!(s, want, "{}", o.key);
    }
}

/// `halfcar explain --json` prints the document; without --json the text has every step.
#[test]
fn cli_prints_the_document() {
    let cfg = write_config("explain.json", CONFIG);
    let (code, out, err) = halfcar(&["explain", "--config", &cfg, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (e, ..) = explanation(CONFIG);
    assert_eq!(v, serde_json::to_value(&e).unwrap());
    let (code, text, _) = halfcar(&["explain", "--config", &cfg]);
    assert_eq!(code, 0);
    for id in STEP_IDS {
        assert!(text.contains(id), "{id}");
    }
    let (code, _, err) = halfcar(&["explain", "--config", &cfg, "--bogus"]);
    assert_ne!(code, 0);
    assert!(err.contains("--bogus"), "{err}");
}
