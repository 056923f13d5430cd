//! The animated mode shapes' frames (`src/modes.rs`): each kind is a free
//! motion of its equations, checked by means that do not share its code —
//! the undamped eigen-residual, the modal equation by finite differences,
//! and for the exact kind the state-space matrix exponential e^{At} (an
//! independent integrator of M z̈ + C ż + K z = 0) from the same initial
//! state, plus its phases against the Rayleigh path's complex null vectors.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use halfcar::modal::{DampedModes, ModalAnalysis};
use halfcar::model::{paper_to_z, SystemMatrices};
use halfcar::modes::{ModeMotion, MotionKind, DECAYED};
use halfcar::numerics::Complex;
use halfcar::params::{Param, ParamValues};
use halfcar::Error;
use nalgebra::{SMatrix, SVector, Vector4};

fn vehicle() -> ParamValues {
    ParamValues::table1()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// Undamped: every frame is a multiple of φ_j, K x = ω² M x to rounding
/// (relative 1e-12), periodic with the period 2π/ω, the largest point 1.
#[test]
fn undamped_frames_are_the_eigenvector_in_time() {
    let p = vehicle();
    let sys = SystemMatrices::new(&p);
    let knorm = sys.stiffness.norm();
    for mode in 1..=4 {
        let m = ModeMotion::new(&p, mode, MotionKind::Undamped, 60, 2).unwrap();
        assert_eq!(m.frames.len(), 120);
        assert_eq!(m.zeta, 0.0);
        assert_eq!(m.omega_d_rad_s, m.omega_rad_s);
        assert!((m.period_s - 2.0 * std::f64::consts::PI / m.omega_rad_s).abs() < 1e-15 * m.period_s);
        let w2 = m.omega_rad_s * m.omega_rad_s;
        for f in &m.frames {
            let x = Vector4::from(*f);
            let r = (sys.stiffness * x - sys.mass() * x * w2).norm();
            assert!(r <= 1e-12 * knorm * x.norm().max(1e-300) + 1e-300, "mode {mode}: residual {r:e}");
        }
        // One period later the same frame (cos is 2π-periodic), to rounding.
        for k in 0..4 {
            assert!((m.frames[60][k] - m.frames[0][k]).abs() < 1e-12, "mode {mode}");
        }
        assert!((max_abs(&m.points[0]) - 1.0).abs() < 1e-15);
        assert!((max_abs(&m.amplitude) - 1.0).abs() < 1e-15);
        // In phase or in opposition.
        assert!(m.phase_deg.iter().all(|d| *d == 0.0 || *d == 180.0), "{:?}", m.phase_deg);
        // The points are x_s1 = x_s + l1θ, x_s2 = x_s − l2θ, x_u1, x_u2.
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        for (z, x) in m.frames.iter().zip(&m.points) {
            assert!((x[0] - (z[0] + l1 * z[1])).abs() < 1e-15 && (x[1] - (z[0] - l2 * z[1])).abs() < 1e-15);
        }
    }
}

/// Damped (modal): the frames are φ_j q(t) with q̈ + 2ζωq̇ + ω²q = 0 by
/// central differences (relative to ω²|q|max, tolerance 2e-3 at 120 frames per
/// period: the differences' error is (ωΔt)²/12 ≈ 2.3e-4), ζ from eq. (14), and
/// they stop when the envelope falls below DECAYED.
#[test]
fn damped_frames_solve_the_modal_equation_and_stop_when_decayed() {
    let p = vehicle();
    let modal = ModalAnalysis::new(&SystemMatrices::new(&p)).unwrap();
    for mode in 1..=4 {
        let m = ModeMotion::new(&p, mode, MotionKind::Damped, 120, 50).unwrap();
        let j = mode - 1;
        assert_eq!(m.zeta.to_bits(), modal.zeta[j].to_bits());
        let wd = modal.omega_rad_s[j] * (1.0 - modal.zeta[j].powi(2)).sqrt();
        assert!((m.omega_d_rad_s - wd).abs() < 1e-14 * wd);
        // q(t) from the largest-magnitude z entry (all entries are φ q).
        let k = (0..4).max_by(|a, b| m.frames[0][*a].abs().total_cmp(&m.frames[0][*b].abs())).unwrap();
        let q: Vec<f64> = m.frames.iter().map(|f| f[k] / m.frames[0][k]).collect();
        for f in &m.frames {
            for i in 0..4 {
                assert!((f[i] - m.frames[0][i] * f[k] / m.frames[0][k]).abs() < 1e-12, "not a multiple of φ");
            }
        }
        let (w, z, dt) = (modal.omega_rad_s[j], modal.zeta[j], m.dt_s);
        for n in 1..q.len() - 1 {
            let acc = (q[n + 1] - 2.0 * q[n] + q[n - 1]) / (dt * dt);
            let vel = (q[n + 1] - q[n - 1]) / (2.0 * dt);
            let r = acc + 2.0 * z * w * vel + w * w * q[n];
            assert!(r.abs() < 2e-3 * w * w, "mode {mode} frame {n}: {r:e}");
        }
        // Decayed: the last frame's envelope is above DECAYED, the next below it.
        let next = (-z * w * (q.len() as f64) * dt).exp();
        assert!(m.final_envelope >= DECAYED && next < DECAYED, "mode {mode}: {} {next}", m.final_envelope);
    }
}

/// The state-space matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]].
fn state_matrix(sys: &SystemMatrices) -> SMatrix<f64, 8, 8> {
    let mut a = SMatrix::<f64, 8, 8>::zeros();
    for i in 0..4 {
        a[(i, 4 + i)] = 1.0;
        for j in 0..4 {
            a[(4 + i, j)] = -sys.stiffness[(i, j)] / sys.mass_diag[i];
            a[(4 + i, 4 + j)] = -sys.damping[(i, j)] / sys.mass_diag[i];
        }
    }
    a
}

/// Exact: from the complex amplitude the document states (amplitude and
/// phase of each point, mapped back to z by eqs. 5–6) and λ = −ζω_n + iω_d,
/// the state at t = 0 is [Re û, Re(λû)]; e^{A t_n} of it (nalgebra's Padé
/// matrix exponential, not an eigen-decomposition) must give every frame to
/// 1e-9 of the largest displacement. And M z̈ + C ż + K z = 0 by central
/// differences along the frames (tolerance 3e-3 of ‖K‖·max|z|).
#[test]
fn exact_frames_are_the_free_response_of_the_full_equations() {
    let p = vehicle();
    let sys = SystemMatrices::new(&p);
    let a = state_matrix(&sys);
    let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
    for mode in 1..=4 {
        let m = ModeMotion::new(&p, mode, MotionKind::Exact, 120, 3).unwrap();
        let ux: Vector4<Complex> = Vector4::from_fn(|k, _| {
            // points are [x_s1, x_s2, x_u1, x_u2]; paper_to_z wants [x_s1, x_u1, x_s2, x_u2].
            let order = [0, 2, 1, 3];
            let i = order[k];
            Complex::from_polar(m.amplitude[i], m.phase_deg[i].to_radians())
        });
        let re = paper_to_z(&ux.map(|c| c.re), l1, l2);
        let im = paper_to_z(&ux.map(|c| c.im), l1, l2);
        let wn = m.omega_d_rad_s / (1.0 - m.zeta * m.zeta).sqrt();
        let lambda = Complex::new(-m.zeta * wn, m.omega_d_rad_s);
        let mut s0 = SVector::<f64, 8>::zeros();
        for k in 0..4 {
            let u = Complex::new(re[k], im[k]);
            s0[k] = u.re;
            s0[4 + k] = (lambda * u).re;
        }
        let scale = m.frames.iter().map(|f| max_abs(f)).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for (n, f) in m.frames.iter().enumerate() {
            let s = (a * (n as f64 * m.dt_s)).exp() * s0;
            for k in 0..4 {
                assert!((s[k] - f[k]).abs() < 1e-9 * scale, "mode {mode} frame {n} z{k}: {} vs {}", s[k], f[k]);
                worst = worst.max((s[k] - f[k]).abs() / scale);
            }
        }
        eprintln!("mode {mode}: frames against e^(At) s0, largest error {worst:.1e} of the largest displacement");
        let knorm = sys.stiffness.norm();
        let dt = m.dt_s;
        let mut fd_worst: f64 = 0.0;
        for n in 1..m.frames.len() - 1 {
            let x = |i: usize| Vector4::from(m.frames[i]);
            let acc = (x(n + 1) - x(n) * 2.0 + x(n - 1)) / (dt * dt);
            let vel = (x(n + 1) - x(n - 1)) / (2.0 * dt);
            let r = sys.mass() * acc + sys.damping * vel + sys.stiffness * x(n);
            assert!(r.norm() < 3e-3 * knorm * scale, "mode {mode} frame {n}: {:e}", r.norm() / (knorm * scale));
            fd_worst = fd_worst.max(r.norm() / (knorm * scale));
        }
        eprintln!("mode {mode}: M z'' + C z' + K z by central differences, largest {fd_worst:.1e} of ||K|| max|z|");
    }
}

/// The phases against the Rayleigh path's null vectors u_k of Q(λ_k)
/// (`DampedModes::from_modal`, another computation than the adjugate the
/// motion uses): the points T u, relative to the largest, to 1e-6 degrees
/// and amplitudes to 1e-9; and ω_d, ζ equal to the damped mode's.
#[test]
fn exact_phases_are_those_of_the_complex_mode() {
    let p = vehicle();
    let sys = SystemMatrices::new(&p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    let damped = DampedModes::from_modal(&sys, &modal).unwrap();
    let vectors = damped.vectors.expect("the Rayleigh path succeeds for Table 1");
    let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
    let mut some_phase_not_0_or_180 = false;
    for mode in 1..=4 {
        let m = ModeMotion::new(&p, mode, MotionKind::Exact, 60, 1).unwrap();
        let d = damped.modes[mode - 1];
        assert!((m.omega_d_rad_s - d.omega_d_rad_s).abs() < 1e-12 * d.omega_d_rad_s);
        assert!((m.zeta - d.zeta).abs() < 1e-12);
        let idx = damped
            .eigenvalues
            .iter()
            .position(|l| (l.im - d.omega_d_rad_s).abs() < 1e-9 * d.omega_d_rad_s && l.im > 0.0)
            .unwrap();
        let u = vectors[idx];
        let pts = [u[0] + u[1] * l1, u[0] - u[1] * l2, u[2], u[3]];
        let big = (0..4).max_by(|a, b| pts[*a].norm().total_cmp(&pts[*b].norm())).unwrap();
        for k in 0..4 {
            let r = pts[k] / pts[big];
            assert!((r.norm() - m.amplitude[k]).abs() < 1e-9, "mode {mode} point {k}");
            let deg = r.arg().to_degrees();
            let diff = (deg - m.phase_deg[k] + 540.0).rem_euclid(360.0) - 180.0;
            // Tiny amplitudes have ill-defined phases: compare where the point moves.
            if m.amplitude[k] > 1e-6 {
                assert!(diff.abs() < 1e-6, "mode {mode} point {k}: {deg} vs {}", m.phase_deg[k]);
            }
            if m.amplitude[k] > 1e-3 && (m.phase_deg[k].abs() % 180.0) > 1.0 && (m.phase_deg[k].abs() % 180.0) < 179.0 {
                some_phase_not_0_or_180 = true;
            }
        }
        assert_eq!(m.phase_deg[big], 0.0);
    }
    assert!(some_phase_not_0_or_180, "the exact modes of Table 1 are not all in phase");
}

/// `halfcar modes --json` is the library's `ModeMotion` of the config's mean vehicle.
#[test]
fn cli_prints_the_motion() {
    let cfg = common::write_config("modes.json", r#"{"parameters":{"cs1":{"mean":1500}},"samples":10}"#);
    let (code, out, err) =
        common::halfcar(&["modes", "--config", &cfg, "--mode", "3", "--kind", "damped", "--frames", "24"]);
    assert_eq!(code, 0, "{err}");
    let spec = halfcar::config::Config::from_json(&std::fs::read_to_string(&cfg).unwrap()).unwrap().to_spec().unwrap();
    let want = ModeMotion::new(&spec.uncertainty.mean_vehicle(), 3, MotionKind::Damped, 24, 12).unwrap();
    assert_eq!(serde_json::from_str::<serde_json::Value>(&out).unwrap(), serde_json::to_value(&want).unwrap());
    let (code, _, err) = common::halfcar(&["modes", "--config", &cfg, "--kind", "sideways"]);
    assert_eq!(code, 2);
    assert!(err.contains("kind"), "{err}");
}

/// Invalid requests are typed errors with their field.
#[test]
fn bad_requests_are_refused_with_their_field() {
    let p = vehicle();
    let field = |e: Error| match e {
        Error::Invalid { field, .. } => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(ModeMotion::new(&p, 0, MotionKind::Undamped, 60, 1).unwrap_err()), "mode");
    assert_eq!(field(ModeMotion::new(&p, 5, MotionKind::Undamped, 60, 1).unwrap_err()), "mode");
    assert_eq!(field(ModeMotion::new(&p, 1, MotionKind::Undamped, 2, 1).unwrap_err()), "frames_per_period");
    assert_eq!(field(ModeMotion::new(&p, 1, MotionKind::Undamped, 60, 0).unwrap_err()), "periods");
    assert_eq!(field(MotionKind::from_name("sideways").unwrap_err()), "kind");
    for k in MotionKind::ALL {
        assert_eq!(MotionKind::from_name(k.name()).unwrap(), k);
    }
}

/// Heavy damping: an overdamped mode is a numerical error with a message, not NaN frames.
#[test]
fn an_overdamped_mode_is_an_error_not_nan() {
    let p = vehicle();
    let mut v = *p.as_array();
    v[Param::Cs1.index()] *= 60.0;
    v[Param::Cs2.index()] *= 60.0;
    let heavy = ParamValues::new(v).unwrap();
    let mut refused = 0;
    for mode in 1..=4 {
        for kind in [MotionKind::Damped, MotionKind::Exact] {
            match ModeMotion::new(&heavy, mode, kind, 60, 4) {
                Ok(m) => assert!(m.frames.iter().flatten().all(|x| x.is_finite())),
                Err(Error::Numerical { message, .. }) => {
                    assert!(message.contains("overdamped"), "{message}");
                    refused += 1;
                }
                Err(e) => panic!("{e:?}"),
            }
        }
    }
    assert!(refused > 0, "60× the damping overdamps some mode");
}
