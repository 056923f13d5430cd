//! The delayed rear input (the rear wheel on the front wheel's track,
//! `x_r2(t) = x_r1(t − τ)`, `τ = (l1 + l2)/v`): every mean square against
//! computations that share nothing with the closed form's partial fractions
//! and exponential integrals:
//!
//! (a) a dense Simpson rule (with Richardson extrapolation) in ln ω of
//!     `A_b·v·|T₁ + T₂e^{−iωτ}|²/ω²` (times ω⁴ for accelerations, |W|² for
//!     the weighted outputs), with the transfer functions evaluated here from
//!     `direct_transfer` and the outputs' maps written here;
//! (b) the whole-axis state-space covariance `P = q[X₁₁ + X₂₂ + e^{Aτ}X₁₂ +
//!     X₁₂ᵀe^{Aᵀτ}]` (Lyapunov and Sylvester equations by Kronecker products,
//!     nalgebra's matrix exponential) for the outputs that converge without a
//!     band, against the band [1e-6, 1e7] rad/s;
//! (c) the dynamic-index-1 vehicle (I_s = m_s l1 l2), whose body point above
//!     the front axle is a quarter car whatever the rear does: its closed form;
//! (d) property tests over the parameter range and 1–100 m/s, both methods,
//!     against the adaptive quadrature of the directly evaluated delayed PSD;
//! (e) τ → ∞: the delayed mean squares tend to the independent ones, the
//!     difference given by the oscillatory integral's endpoint term;
//! (f) the delayed run is reproducible and independent of the thread count
//!     (the independent input's bit-identity is tests/determinism.rs's fixture).
//!
//! Each test prints its worst figure.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::symmetric;
use halfcar::config::{Config, RoadEntry};
use halfcar::modal::{DampedModes, ModalAnalysis};
use halfcar::model::SystemMatrices;
use halfcar::numerics::Complex;
use halfcar::params::{Param, ParamValues};
use halfcar::ride::Seat;
use halfcar::road::{Band, RearInput, Road};
use halfcar::spectral::{
    direct_transfer, mean_squares_by_quadrature, response_psd, Method, Options, Response, ResponseAnalysis, Weighting,
    N_RESPONSES,
};
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector4};
use proptest::prelude::*;

type M8 = SMatrix<f64, 8, 8>;
type V8 = SVector<f64, 8>;

fn delayed(speed: f64) -> Road {
    Road { speed, rear_input: RearInput::Delayed, ..Road::default() }
}

fn analysis(p: &ParamValues, road: &Road, band: &Band, method: Method, seat: Seat) -> ResponseAnalysis {
    let options = Options { damped_modes: method == Method::Exact, seat };
    ResponseAnalysis::with_options(p, road, band, method, &options).unwrap()
}

fn key(k: usize) -> &'static str {
    Response::ALL[k].info().key
}

/// An output as this test writes it: `y = c·z + d·x_r`, or `ÿ` of `c·z`,
/// optionally frequency-weighted. (The code's own maps are not used.)
struct Map {
    c: Vector4<f64>,
    d: [f64; 2],
    acceleration: bool,
    weighting: Option<Weighting>,
}

/// The maps of every output but the derived ones (tyre loads = k_t² · tyre
/// deflection and a_v² = Wk seat + 0.4² We pitch, formed from these).
fn maps(p: &ParamValues, seat: Seat) -> Vec<(Response, Map)> {
    let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
    let m = |c: [f64; 4], d: [f64; 2], acceleration: bool, weighting: Option<Weighting>| Map {
        c: Vector4::from(c),
        d,
        acceleration,
        weighting,
    };
    vec![
        (Response::Body, m([1.0, 0.0, 0.0, 0.0], [0.0, 0.0], false, None)),
        (Response::Pitch, m([0.0, 1.0, 0.0, 0.0], [0.0, 0.0], false, None)),
        (Response::FrontWheel, m([0.0, 0.0, 1.0, 0.0], [0.0, 0.0], false, None)),
        (Response::RearWheel, m([0.0, 0.0, 0.0, 1.0], [0.0, 0.0], false, None)),
        (Response::FrontSuspension, m([1.0, l1, -1.0, 0.0], [0.0, 0.0], false, None)),
        (Response::RearSuspension, m([1.0, -l2, 0.0, -1.0], [0.0, 0.0], false, None)),
        (Response::FrontTyre, m([0.0, 0.0, 1.0, 0.0], [-1.0, 0.0], false, None)),
        (Response::RearTyre, m([0.0, 0.0, 0.0, 1.0], [0.0, -1.0], false, None)),
        (Response::BodyAccel, m([1.0, 0.0, 0.0, 0.0], [0.0, 0.0], true, None)),
        (Response::PitchAccel, m([0.0, 1.0, 0.0, 0.0], [0.0, 0.0], true, None)),
        (Response::SeatAccel, m([1.0, seat.x_m, 0.0, 0.0], [0.0, 0.0], true, None)),
        (Response::SeatAccelWk, m([1.0, seat.x_m, 0.0, 0.0], [0.0, 0.0], true, Some(Weighting::Wk))),
        (Response::PitchAccelWe, m([0.0, 1.0, 0.0, 0.0], [0.0, 0.0], true, Some(Weighting::We))),
    ]
}

/// Fill the derived mean squares from the others, as their definitions say.
fn with_derived(p: &ParamValues, mut ms: [f64; N_RESPONSES]) -> [f64; N_RESPONSES] {
    let (kt1, kt2) = (p.get(Param::Kt1), p.get(Param::Kt2));
    ms[Response::FrontTyreLoad as usize] = kt1 * kt1 * ms[Response::FrontTyre as usize];
    ms[Response::RearTyreLoad as usize] = kt2 * kt2 * ms[Response::RearTyre as usize];
    ms[Response::RideAvSq as usize] =
        ms[Response::SeatAccelWk as usize] + 0.4 * 0.4 * ms[Response::PitchAccelWe as usize];
    ms
}

/// `|T₁ + T₂e^{−iωτ}|²` (or `|T₁|² + |T₂|²` without a delay) per unit road
/// velocity PSD, i.e. the PSD divided by A_b·v, of every mapped output at ω.
fn unit_psd(
    sys: &SystemMatrices,
    modal: &ModalAnalysis,
    method: Method,
    outputs: &[(Response, Map)],
    tau: Option<f64>,
    w: f64,
) -> Vec<f64> {
    let z = [direct_transfer(sys, modal, method, 0, w), direct_transfer(sys, modal, method, 1, w)];
    outputs
        .iter()
        .map(|(_, m)| {
            let t: [Complex; 2] = std::array::from_fn(|i| {
                let cz = m.c.map(|x| Complex::new(x, 0.0)).dot(&z[i]);
                cz + m.d[i]
            });
            let t2 = match tau {
                Some(tau) => (t[0] + t[1] * Complex::new((w * tau).cos(), -(w * tau).sin())).norm_sqr(),
                None => t[0].norm_sqr() + t[1].norm_sqr(),
            };
            let g2 = if m.acceleration { w * w } else { 1.0 / (w * w) };
            t2 * g2 * m.weighting.map_or(1.0, |wt| wt.at(w).norm_sqr())
        })
        .collect()
}

/// Reference (a): 2∫_a^b S_y dω by composite Simpson in u = ln ω on N and 2N
/// panels, Richardson-extrapolated; N from the finest scale to resolve:
/// the delay's half period π/τ at the top of the band (≥ 60 panels per half
/// period there) and the narrowest resonance (≥ 20 panels per half-width).
/// Returns the mean squares and the largest relative Richardson correction.
fn simpson_reference(
    p: &ParamValues,
    road: &Road,
    band: &Band,
    method: Method,
    seat: Seat,
) -> ([f64; N_RESPONSES], f64) {
    let sys = SystemMatrices::new(p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    assert!(method == Method::Exact || modal.coupling.is_none(), "direct_transfer is the decoupled modal transfer");
    let tau = road.delay_s(p.get(Param::L1) + p.get(Param::L2));
    let outputs = maps(p, seat);
    let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
    let damped = DampedModes::new(&sys).unwrap();
    let min_width = damped.eigenvalues.iter().map(|l| l.re.abs() / l.norm()).fold(f64::INFINITY, f64::min);
    let du_osc = tau.map_or(f64::INFINITY, |t| std::f64::consts::PI / (60.0 * t * b));
    let du = du_osc.min(min_width / 20.0).min(1e-3);
    let n = 2 * (((b / a).ln() / du / 2.0).ceil() as usize).max(50);
    let h = (b / a).ln() / (2 * n) as f64;
    // Simpson on 2n panels of width h and on n panels of width 2h (the even nodes), summed as we go.
    let (mut fine, mut coarse) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
    let weight = |i: usize, last: usize| {
        if i == 0 || i == last {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    for i in 0..=2 * n {
        let w = a * (h * i as f64).exp();
        let v = unit_psd(&sys, &modal, method, &outputs, tau, w);
        let wf = weight(i, 2 * n);
        let wc = if i % 2 == 0 { weight(i / 2, n) } else { 0.0 };
        for k in 0..outputs.len() {
            fine[k] += wf * v[k] * w;
            coarse[k] += wc * v[k] * w;
        }
    }
    let mut ms = [0.0; N_RESPONSES];
    let mut correction = 0.0f64;
    for (k, (r, _)) in outputs.iter().enumerate() {
        let (f, c) = (fine[k] * h / 3.0, coarse[k] * 2.0 * h / 3.0);
        let x = f + (f - c) / 15.0;
        correction = correction.max(((f - c) / 15.0).abs() / x);
        ms[*r as usize] = 2.0 * road.velocity_psd() * x;
    }
    (with_derived(p, ms), correction)
}

fn max_rel(a: &[f64; N_RESPONSES], b: &[f64; N_RESPONSES]) -> (f64, usize) {
    (0..N_RESPONSES).map(|k| ((a[k] - b[k]).abs() / b[k].abs(), k)).fold((0.0, 0), |m, v| if v.0 > m.0 { v } else { m })
}

/// A few vehicles: Table 1, light and heavy damping, a long wheelbase with a
/// heavy rear, and the seat ahead of the centre of gravity.
fn fixed_vehicles() -> Vec<(&'static str, ParamValues, Seat)> {
    let m = ParamValues::table1();
    let scale = |p: ParamValues, q: Param, f: f64| p.with(q, p.get(q) * f).unwrap();
    vec![
        ("table 1", m, Seat::default()),
        ("light damping", scale(scale(m, Param::Cs1, 0.3), Param::Cs2, 0.3), Seat { x_m: 0.5 }),
        ("heavy damping", scale(scale(m, Param::Cs1, 4.0), Param::Cs2, 5.0), Seat::default()),
        (
            "long, rear-heavy",
            scale(scale(scale(m, Param::L1, 1.6), Param::L2, 1.3), Param::Mu2, 1.8),
            Seat { x_m: -1.0 },
        ),
    ]
}

/// (a) Every mean square with the delayed input, both methods, 1–100 m/s, two
/// bands, against the dense Simpson reference: ≤ 1e-6 relative (and the
/// reference converged to ≤ 1e-9 by its own Richardson correction).
#[test]
fn delayed_mean_squares_match_a_dense_simpson_rule() {
    let mut worst = (0.0f64, String::new());
    let mut worst_correction = 0.0f64;
    for (name, p, seat) in fixed_vehicles() {
        for method in [Method::Modal, Method::Exact] {
            for band in [Band::iso2631(), Band::new(0.2, 1500.0).unwrap()] {
                for speed in [1.0, 4.0, 20.0, 100.0] {
                    let road = delayed(speed);
                    let got = analysis(&p, &road, &band, method, seat);
                    let (want, correction) = simpson_reference(&p, &road, &band, method, seat);
                    worst_correction = worst_correction.max(correction);
                    assert!(
                        correction < 1e-9,
                        "{name} {method:?} {speed} m/s: reference not converged ({correction:e})"
                    );
                    let (err, k) = max_rel(&got.mean_square, &want);
                    if err > worst.0 {
                        worst = (err, format!("{name} {method:?} {band:?} {speed} m/s {}", key(k)));
                    }
                    assert!(
                        err < 1e-6,
                        "{name} {method:?} {band:?} {speed} m/s {}: {} vs {}",
                        key(k),
                        got.mean_square[k],
                        want[k]
                    );
                }
            }
        }
    }
    println!(
        "(a) delayed vs dense Simpson: worst {:.1e} ({}); reference corrections ≤ {worst_correction:.1e}",
        worst.0, worst.1
    );
}

/// The PSDs shown (response_psd) are `A_b·v·|T₁ + T₂e^{−iωτ}|²·…` pointwise,
/// and show the wheelbase filter's notches: where the two wheels' inputs are
/// in antiphase (ωτ = π) the body's bounce falls far below its
/// independent-input PSD (at 20 m/s, τ = 0.15 s, ω = 21 rad/s: 0.08–0.15 of
/// it), and where they are in phase (ωτ = 2π) its pitch (at 8 m/s, ω = 17
/// rad/s: 0.1). How deep a notch is depends on how alike the two wheels'
/// transfer functions are there (near the wheel hops they are not).
#[test]
fn response_psd_shows_the_wheelbase_filter() {
    let p = ParamValues::table1();
    let seat = Seat { x_m: 0.3 };
    let sys = SystemMatrices::new(&p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    let outputs = maps(&p, seat);
    let l = p.get(Param::L1) + p.get(Param::L2);
    let omegas: Vec<f64> = (0..400).map(|i| 0.5 * 1.015f64.powi(i)).collect();
    let pi = std::f64::consts::PI;
    for method in [Method::Modal, Method::Exact] {
        let road = delayed(20.0);
        let psd = response_psd(&p, &road, method, &seat, &omegas).unwrap();
        for (w, row) in omegas.iter().zip(&psd) {
            let want = unit_psd(&sys, &modal, method, &outputs, Some(l / 20.0), *w);
            for ((r, _), x) in outputs.iter().zip(want) {
                let got = row[*r as usize];
                let x = x * road.velocity_psd();
                assert!((got - x).abs() <= 1e-12 * x, "{method:?} ω {w} {}: {got} vs {x}", r.info().key);
            }
        }
        let ratio = |k: Response, speed: f64, w: f64| {
            let at = |road: &Road| response_psd(&p, road, method, &seat, &[w]).unwrap()[0][k as usize];
            at(&delayed(speed)) / at(&Road { speed, ..Road::default() })
        };
        let bounce = ratio(Response::Body, 20.0, pi * 20.0 / l);
        let pitch = ratio(Response::Pitch, 8.0, 2.0 * pi * 8.0 / l);
        println!("{method:?}: delayed/independent PSD, bounce at ωτ = π (20 m/s) {bounce:.3}, pitch at ωτ = 2π (8 m/s) {pitch:.3}");
        assert!(bounce < 0.2 && pitch < 0.2, "{method:?}: {bounce} {pitch}");
    }
}

/// The state space of reference (b): `x = [u; ż]` with `u = z − Σ_i z_s,i x_ri`
/// (z_s,i = K⁻¹f_i, the rigid static response: every deflection and the
/// accelerations are linear in x), driven by the road velocities w_i:
/// `ẋ = A x + B₁w₁ + B₂w₂`, `A = [0 I; −M⁻¹K −M⁻¹C]` (Hurwitz), `B_i = [−z_s,i; 0]`.
fn state_space(sys: &SystemMatrices, damping: &nalgebra::Matrix4<f64>) -> (M8, [V8; 2]) {
    let minv = nalgebra::Matrix4::from_diagonal(&sys.mass_diag.map(|m| 1.0 / m));
    let mut a = M8::zeros();
    a.fixed_view_mut::<4, 4>(0, 4).copy_from(&nalgebra::Matrix4::identity());
    a.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-minv * sys.stiffness));
    a.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-minv * damping));
    let k_lu = sys.stiffness.lu();
    let b = std::array::from_fn(|i| {
        let zs = k_lu.solve(&sys.road_force[i]).unwrap();
        let mut v = V8::zeros();
        v.fixed_rows_mut::<4>(0).copy_from(&(-zs));
        v
    });
    (a, b)
}

/// The solution X of `A X + X Aᵀ + Q = 0` by the Kronecker form
/// `(I ⊗ A + A ⊗ I) vec X = −vec Q` (column-major vec).
fn lyapunov(a: &M8, q: &M8) -> M8 {
    let n = 8;
    let mut k = DMatrix::<f64>::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for l in 0..n {
                k[(row, l + n * j)] += a[(i, l)]; // (I ⊗ A): A acting on column j
                k[(row, i + n * l)] += a[(j, l)]; // (A ⊗ I): X Aᵀ
            }
        }
    }
    let rhs = DVector::from_iterator(n * n, q.iter().map(|x| -x));
    let x = k.lu().solve(&rhs).unwrap();
    M8::from_iterator(x.iter().copied())
}

/// (b) The outputs that converge over the whole axis (suspension and tyre
/// deflections, tyre loads, body, pitch and seat accelerations), both methods
/// (modal: the decoupled damping M Φ diag(2ζω) Φᵀ M), several speeds, against
/// the state-space covariance with the delay: the band [1e-3, 1e7] rad/s plus
/// its tails, below it `2∫_0^a S_y` (S_y is smooth there: Simpson on three
/// points) and above it the tyre deflections' `2A_b v/b`.
///
/// (A band from 1e-6 rad/s would make the displacement outputs' static
/// terms, ~1/a, cancel against the delayed ones for pitch by a factor beyond
/// the closed form's cancellation limit, and the quadrature would be tested
/// instead.)
#[test]
fn convergent_outputs_match_the_state_space_covariance_with_delay() {
    let band = Band::new(1e-3, 1e7).unwrap();
    let mut fallbacks = 0;
    let convergent = [
        Response::FrontSuspension,
        Response::RearSuspension,
        Response::FrontTyre,
        Response::RearTyre,
        Response::FrontTyreLoad,
        Response::RearTyreLoad,
        Response::BodyAccel,
        Response::PitchAccel,
        Response::SeatAccel,
    ];
    let mut worst = (0.0f64, String::new());
    for (name, p, seat) in fixed_vehicles() {
        let sys = SystemMatrices::new(&p);
        let modal = ModalAnalysis::new(&sys).unwrap();
        let mass = sys.mass();
        let modal_damping = mass
            * modal.shapes
            * nalgebra::Matrix4::from_diagonal(&Vector4::from_fn(|j, _| {
                2.0 * modal.zeta_diagonal[j] * modal.omega_rad_s[j]
            }))
            * modal.shapes.transpose()
            * mass;
        for (method, damping) in [(Method::Exact, sys.damping), (Method::Modal, modal_damping)] {
            let (a, b) = state_space(&sys, &damping);
            let x = |i: usize, j: usize| lyapunov(&a, &(b[i] * b[j].transpose()));
            let (x11, x22, x12) = (x(0, 0), x(1, 1), x(0, 1));
            // The outputs as rows acting on x = [u; ż]: deflections c·u, accelerations c·ż̇ = −c M⁻¹(K u + C ż).
            let minv = nalgebra::Matrix4::from_diagonal(&sys.mass_diag.map(|m| 1.0 / m));
            let (l1, l2, kt1, kt2) = (p.get(Param::L1), p.get(Param::L2), p.get(Param::Kt1), p.get(Param::Kt2));
            let row = |r: Response| -> SMatrix<f64, 1, 8> {
                let disp = |c: [f64; 4]| {
                    let mut h = SMatrix::<f64, 1, 8>::zeros();
                    h.fixed_view_mut::<1, 4>(0, 0).copy_from(&nalgebra::RowVector4::from(c));
                    h
                };
                let acc = |c: [f64; 4]| {
                    let c = nalgebra::RowVector4::from(c);
                    let mut h = SMatrix::<f64, 1, 8>::zeros();
                    h.fixed_view_mut::<1, 4>(0, 0).copy_from(&(-c * minv * sys.stiffness));
                    h.fixed_view_mut::<1, 4>(0, 4).copy_from(&(-c * minv * damping));
                    h
                };
                match r {
                    Response::FrontSuspension => disp([1.0, l1, -1.0, 0.0]),
                    Response::RearSuspension => disp([1.0, -l2, 0.0, -1.0]),
                    Response::FrontTyre => disp([0.0, 0.0, 1.0, 0.0]),
                    Response::RearTyre => disp([0.0, 0.0, 0.0, 1.0]),
                    Response::FrontTyreLoad => disp([0.0, 0.0, kt1, 0.0]),
                    Response::RearTyreLoad => disp([0.0, 0.0, 0.0, kt2]),
                    Response::BodyAccel => acc([1.0, 0.0, 0.0, 0.0]),
                    Response::PitchAccel => acc([0.0, 1.0, 0.0, 0.0]),
                    Response::SeatAccel => acc([1.0, seat.x_m, 0.0, 0.0]),
                    _ => unreachable!(),
                }
            };
            for speed in [1.0, 5.0, 25.0, 100.0] {
                let road = delayed(speed);
                let tau = (l1 + l2) / speed;
                // Two-sided white road velocity of PSD A_b·v has intensity q = 2π A_b v.
                let q = 2.0 * std::f64::consts::PI * road.velocity_psd();
                let e = (a * tau).exp();
                let cov = (x11 + x22 + e * x12 + x12.transpose() * e.transpose()) * q;
                let got = analysis(&p, &road, &band, method, seat);
                fallbacks += usize::from(got.used_quadrature);
                let a0 = band.lo_rad_s();
                let psd = |w: f64| unit_psd(&sys, &modal, method, &maps(&p, seat), Some(tau), w);
                let (s0, s1, s2) = (psd(1e-6 * a0), psd(0.5 * a0), psd(a0));
                for r in convergent {
                    let h = row(r);
                    let want = (h * cov * h.transpose())[(0, 0)];
                    // Above the band a tyre deflection's transfer is −1 + O(1/ω²) from its
                    // own wheel's input (the wheel stands still), so the band leaves out
                    // 2∫_b^∞ A_b v/ω² dω = 2A_b v/b (times k_t² for the load); the other
                    // outputs' tails are below 1e-12 relative.
                    let tail = 2.0 * road.velocity_psd() / band.hi_rad_s();
                    let tail = match r {
                        Response::FrontTyre | Response::RearTyre => tail,
                        Response::FrontTyreLoad => tail * kt1 * kt1,
                        Response::RearTyreLoad => tail * kt2 * kt2,
                        _ => 0.0,
                    };
                    // The low tail of the maps' outputs (tyre loads: k_t² × deflection).
                    let base = match r {
                        Response::FrontTyreLoad => (Response::FrontTyre, kt1 * kt1),
                        Response::RearTyreLoad => (Response::RearTyre, kt2 * kt2),
                        _ => (r, 1.0),
                    };
                    let k = maps(&p, seat).iter().position(|(x, _)| *x == base.0).unwrap();
                    let low = base.1 * 2.0 * road.velocity_psd() * a0 / 6.0 * (s0[k] + 4.0 * s1[k] + s2[k]);
                    let value = got.mean_square[r as usize] + tail + low;
                    let err = (value - want).abs() / want;
                    if err > worst.0 {
                        worst = (err, format!("{name} {method:?} {speed} m/s {}", r.info().key));
                    }
                    assert!(err < 1e-10, "{name} {method:?} {speed} m/s {}: {value:e} vs {want:e}", r.info().key);
                }
            }
        }
    }
    println!(
        "(b) delayed vs state-space covariance: worst {:.1e} ({}); {fallbacks} cases fell back to quadrature",
        worst.0, worst.1
    );
    assert_eq!(fallbacks, 0, "the closed forms are what is tested");
}

/// (c) With I_s = m_s l1 l2 the body point above the front axle moves as a
/// quarter car with sprung mass m_s l2/(l1 + l2) on the front suspension and
/// tyre, whatever the rear wheel does: its acceleration (the seat at x = l1,
/// exact method) has the quarter car's whole-axis variance
/// `π S₀ [k_t c_s/m² + k_s² M/(c_s m²)]` (M = m + m_u, S₀ = A_b v), with or
/// without the delay.
#[test]
fn dynamic_index_one_front_point_is_a_quarter_car_with_or_without_delay() {
    let band = Band::new(1e-6, 1e7).unwrap();
    let mut worst = 0.0f64;
    for (scale_rear, l1) in [(1.0, 1.271), (2.5, 0.9), (0.4, 1.9)] {
        let m = ParamValues::table1();
        let l2 = m.get(Param::L2);
        let mut p = m.with(Param::L1, l1).unwrap();
        p = p.with(Param::Is, m.get(Param::Ms) * l1 * l2).unwrap();
        // A rear axle unlike the front, to show it does not reach the front point.
        for q in [Param::Cs2, Param::Ks2, Param::Mu2] {
            p = p.with(q, m.get(q) * scale_rear).unwrap();
        }
        let ms = p.get(Param::Ms) * l2 / (l1 + l2);
        let (mu, ks, cs, kt) = (p.get(Param::Mu1), p.get(Param::Ks1), p.get(Param::Cs1), p.get(Param::Kt1));
        let total = ms + mu;
        for road in [Road::default(), delayed(50.0), delayed(3.0)] {
            let s0 = road.velocity_psd();
            let want = std::f64::consts::PI * s0 * (kt * cs / (ms * ms) + ks * ks * total / (cs * ms * ms));
            let got =
                analysis(&p, &road, &band, Method::Exact, Seat { x_m: l1 }).mean_square[Response::SeatAccel as usize];
            let err = (got - want).abs() / want;
            worst = worst.max(err);
            assert!(err < 1e-6, "rear ×{scale_rear}, l1 {l1}, {road:?}: {got:e} vs {want:e}");
        }
    }
    println!("(c) dynamic index 1, front point vs quarter car: worst {worst:.1e}");
}

/// Parameters across the accepted physical range: each between 1/3 and 3
/// times its Table 1 value (log-uniform), as tests/accuracy.rs.
fn vehicles() -> impl Strategy<Value = ParamValues> {
    proptest::array::uniform12(-1.0986f64..1.0986).prop_map(|u| {
        let v: [f64; 12] = std::array::from_fn(|i| Param::ALL[i].info().table1 * u[i].exp());
        ParamValues::new(v).unwrap()
    })
}

/// Parameters anywhere in their accepted ranges (log-uniform between each
/// parameter's min and max): most such vehicles are absurd, and those whose
/// damping ratios fall outside [1e-4, 50] are refused and skipped.
fn extreme_vehicles() -> impl Strategy<Value = ParamValues> {
    proptest::array::uniform12(0.0f64..1.0).prop_map(|u| {
        let v: [f64; 12] = std::array::from_fn(|i| {
            let info = Param::ALL[i].info();
            (info.min.ln() + u[i] * (info.max / info.min).ln()).exp()
        });
        ParamValues::new(v).unwrap()
    })
}

/// (d) closed form vs the adaptive quadrature of the directly evaluated
/// delayed PSD (`mean_squares_by_quadrature`, which resolves the oscillation).
fn check_against_quadrature(
    p: &ParamValues,
    speed: f64,
    exact: bool,
    x_frac: f64,
) -> Result<(f64, bool), TestCaseError> {
    let method = if exact { Method::Exact } else { Method::Modal };
    let seat = Seat { x_m: x_frac * p.get(Param::L1) };
    let band = Band::iso2631();
    let road = delayed(speed);
    let options = Options { damped_modes: exact, seat };
    let Ok(a) = ResponseAnalysis::with_options(p, &road, &band, method, &options) else {
        return Ok((0.0, false)); // refused (damping ratio outside the supported range): not this test's business
    };
    let q = mean_squares_by_quadrature(p, &road, &band, method, &seat).unwrap();
    let (err, k) = max_rel(&a.mean_square, &q);
    prop_assert!(err < 1e-6, "{method:?} {speed} m/s {}: {} vs {} ({err:e})", key(k), a.mean_square[k], q[k]);
    prop_assert!(a.mean_square.iter().all(|x| x.is_finite() && *x > 0.0));
    Ok((err, a.used_quadrature))
}

/// Runs a property test of (d) with proptest's runner and prints the worst
/// error, the refused vehicles and the quadrature fallbacks.
fn run_property(name: &str, cases: u32, strategy: impl Strategy<Value = (ParamValues, f64, bool, f64)>) {
    use std::cell::RefCell;
    let stats = RefCell::new((0.0f64, 0u32, 0u32, 0u32)); // worst, evaluated, refused, fallbacks
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig { cases, ..ProptestConfig::default() });
    let result = runner.run(&strategy, |(p, speed, exact, x)| {
        let (err, fallback) = check_against_quadrature(&p, speed, exact, x)?;
        let mut s = stats.borrow_mut();
        if err == 0.0 && !fallback {
            s.2 += 1;
        } else {
            s.0 = s.0.max(err);
            s.1 += 1;
            s.3 += u32::from(fallback);
        }
        Ok(())
    });
    let (worst, evaluated, refused, fallbacks) = *stats.borrow();
    println!("(d) {name}: worst {worst:.1e} over {evaluated} vehicles ({fallbacks} by the quadrature fallback), {refused} refused");
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// (d) Table 1 ± a factor 3 in every parameter, any speed in 1–100 m/s, seat anywhere on the front half.
#[test]
fn delayed_closed_form_matches_quadrature() {
    run_property("×1/3…×3 vehicles", 64, (vehicles(), 1.0f64..100.0, any::<bool>(), -1.0f64..1.0));
}

/// (d) Every parameter anywhere in its accepted range, 1–100 m/s (log-uniform).
#[test]
fn delayed_closed_form_matches_quadrature_over_the_accepted_ranges() {
    let speeds = (0.0f64..4.605).prop_map(f64::exp);
    run_property("accepted ranges", 64, (extreme_vehicles(), speeds, any::<bool>(), Just(0.5)));
}

/// (d) as fixed cases, printing the worst error: the Table 1 vehicle and its
/// damping variants, both methods, 1–100 m/s.
#[test]
fn delayed_fixed_cases_match_quadrature() {
    let (mut worst, mut fallbacks) = (0.0f64, 0);
    for (_, p, _) in fixed_vehicles() {
        for exact in [false, true] {
            for speed in [1.0, 2.0, 5.0, 12.0, 33.0, 100.0] {
                let (err, fallback) = check_against_quadrature(&p, speed, exact, 0.4).unwrap();
                worst = worst.max(err);
                fallbacks += usize::from(fallback);
            }
        }
    }
    println!("(d) delayed vs adaptive quadrature, fixed cases: worst {worst:.1e}; {fallbacks} fell back to quadrature");
    assert_eq!(fallbacks, 0);
}

/// (d) The modal method with coupled clusters (fully coupled, and in the
/// blend: l1 × 1.018) with the delay: the partitions' closed forms against
/// the quadrature of the share-weighted delayed PSD.
#[test]
fn delayed_coupled_clusters_match_quadrature() {
    let p0 = symmetric();
    let mut worst = 0.0f64;
    for p in [p0, p0.with(Param::L1, 1.5 * (1.0 + 1e-3)).unwrap(), p0.with(Param::L1, 1.5 * 1.018).unwrap()] {
        for speed in [2.0, 20.0, 60.0] {
            let road = delayed(speed);
            let a = ResponseAnalysis::new(&p, &road, &Band::iso2631(), Method::Modal).unwrap();
            assert!(a.modal_coupled() && !a.used_quadrature);
            let q = mean_squares_by_quadrature(&p, &road, &Band::iso2631(), Method::Modal, &Seat::default()).unwrap();
            let (err, k) = max_rel(&a.mean_square, &q);
            worst = worst.max(err);
            assert!(err < 1e-8, "l1 {} {speed} m/s {}: {err:e}", p.get(Param::L1), key(k));
        }
    }
    println!("(d) coupled clusters, delayed: worst {worst:.1e} against quadrature");
}

/// (e) As τ grows (3, 30, 300 s: 1 m/s down to 1 cm/s), ∫ f e^{−iωτ} over the band
/// vanishes like its endpoint term `[f(ω)e^{−iωτ}/(−iτ)]_a^b` (f = the cross
/// term's conj(T₁)T₂·…; the poles' contributions decay like e^{−τ Im q}):
/// delayed − independent equals that term up to O(1/τ²), so it tends to 0
/// like 1/τ, not monotonically (the term's phases turn with τ). Both methods.
#[test]
fn long_delays_tend_to_the_independent_input_like_the_endpoint_term() {
    let p = ParamValues::table1();
    let seat = Seat::default();
    let band = Band::iso2631();
    let sys = SystemMatrices::new(&p);
    let modal = ModalAnalysis::new(&sys).unwrap();
    let outputs = maps(&p, seat);
    let l = p.get(Param::L1) + p.get(Param::L2);
    let mut worst = 0.0f64;
    for method in [Method::Modal, Method::Exact] {
        // The weighted outputs are left out: they are integrated by quadrature
        // here, which this test is not about.
        for speed in [1.0, 0.1, 0.01] {
            let tau = l / speed;
            let d = analysis(&p, &delayed(speed), &band, method, seat);
            let i = analysis(&p, &Road { speed, ..Road::default() }, &band, method, seat);
            // The endpoint term of 2·2Re∫ conj(T₁)T₂ e^{−iωτ}·g dω, times A_b v.
            let cross_f = |w: f64| -> Vec<Complex> {
                let z = [direct_transfer(&sys, &modal, method, 0, w), direct_transfer(&sys, &modal, method, 1, w)];
                outputs
                    .iter()
                    .map(|(_, m)| {
                        let t: [Complex; 2] =
                            std::array::from_fn(|k| m.c.map(|x| Complex::new(x, 0.0)).dot(&z[k]) + m.d[k]);
                        let g2 = if m.acceleration { w * w } else { 1.0 / (w * w) };
                        t[0].conj() * t[1] * g2 * m.weighting.map_or(1.0, |wt| wt.at(w).norm_sqr())
                    })
                    .collect()
            };
            let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
            let (fa, fb) = (cross_f(a), cross_f(b));
            let e = |w: f64| Complex::new((w * tau).cos(), -(w * tau).sin());
            let mut rel_diff = 0.0f64;
            for (k, (r, m)) in outputs.iter().enumerate() {
                if m.weighting.is_some() {
                    continue;
                }
                let endpoint = (fb[k] * e(b) - fa[k] * e(a)) / Complex::new(0.0, -tau);
                let want = 2.0 * road_scale(speed) * 2.0 * endpoint.re;
                let diff = d.mean_square[*r as usize] - i.mean_square[*r as usize];
                let scale = i.mean_square[*r as usize];
                // delayed − independent = endpoint term + O(1/τ²), relative to the mean square.
                let err = (diff - want).abs() / scale;
                worst = worst.max(err * tau * tau);
                assert!(err * tau * tau < 50.0, "{method:?} τ {tau} {}: {diff:e} vs endpoint {want:e}", r.info().key);
                rel_diff = rel_diff.max(diff.abs() / scale);
            }
            println!("(e) {method:?} τ = {tau:.0} s: max |delayed − independent|/independent {rel_diff:.1e}");
        }
    }
    println!("(e) delayed − independent − endpoint term: ≤ {worst:.1} /τ² of the mean square");
}

/// `A_b·v` at `speed` (the default A_b).
fn road_scale(speed: f64) -> f64 {
    Road { speed, ..Road::default() }.velocity_psd()
}

/// (f) A delayed run is reproducible and does not depend on the thread count.
#[test]
fn delayed_runs_are_reproducible_and_thread_independent() {
    let config = Config {
        road: Some(RoadEntry { rear_input: Some(RearInput::Delayed), speed: Some(15.0), ..RoadEntry::default() }),
        samples: Some(600.into()),
        ..Config::from_json(include_str!("fixtures/small_config.json")).unwrap()
    };
    let spec = config.to_spec().unwrap();
    let reference = spec.run(1).unwrap().summary(spec.seed);
    for t in [2, 3] {
        assert_eq!(spec.run(t).unwrap().summary(spec.seed), reference, "threads = {t}");
    }
}
