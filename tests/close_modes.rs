//! The modal method at repeated and nearly repeated natural frequencies.
//!
//! A symmetric vehicle with I_s = m_s l1 l2 is two identical quarter cars
//! joined by the body: bounce and pitch share one frequency, and so do the
//! two wheel hops. Inside such a pair the mode shapes are arbitrary up to a
//! rotation, so eq. (14)'s decoupled damping (the diagonal of ΦᵀCΦ) depends
//! on which shapes the eigen-solver returns; the modal method keeps such
//! clusters coupled (`halfcar::modal::cluster`). The references here are
//! written independently of that code: the receptance of each cluster's
//! invariant subspace, `Φ_S (Ω_S² − ω²I + iωC̃_SS)⁻¹ Φ_Sᵀ`, evaluated by a
//! direct complex solve at each frequency, with the outputs' maps written
//! out below and a composite Simpson rule in ln ω.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::symmetric;
use halfcar::modal::cluster::{COUPLING_FULL, COUPLING_ONSET, OVERLAP_FLOOR};
use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::montecarlo::{evaluate, outputs};
use halfcar::numerics::Complex;
use halfcar::params::{Param, ParamValues};
use halfcar::road::{Band, Road};
use halfcar::spectral::{mean_squares_by_quadrature, Method, Response, ResponseAnalysis, Weighting, N_RESPONSES};
use nalgebra::{DMatrix, DVector};

fn scaled(p: &ParamValues, q: Param, factor: f64) -> ParamValues {
    p.with(q, p.get(q) * factor).unwrap()
}

/// All modal outputs of one vehicle (ω, ζ, mean squares), as a run has them.
fn modal_outputs(p: &ParamValues) -> (Vec<f64>, bool) {
    let mut out = vec![0.0; outputs(Method::Modal).len()];
    let spec = halfcar::config::Config::default().to_spec().unwrap();
    let notes = evaluate(p, &spec, &mut out).unwrap();
    (out, notes.modal_coupled)
}

fn max_rel(a: &[f64], b: &[f64]) -> (f64, usize) {
    a.iter().zip(b).enumerate().map(|(i, (x, y))| ((x - y).abs() / y.abs(), i)).fold((0.0, 0), |m, v| {
        if v.0 > m.0 {
            v
        } else {
            m
        }
    })
}

// ---------------------------------------------------------------------------
// The independent reference.

/// ε_g of the three gaps, from the formula of validation.md §6.
fn gap_epsilon(sys: &SystemMatrices, m: &ModalAnalysis) -> [f64; 3] {
    let c = m.shapes.transpose() * sys.damping * m.shapes;
    let w = m.omega_rad_s;
    std::array::from_fn(|g| {
        let mut s = 0.0;
        for j in 0..=g {
            for k in g + 1..4 {
                let d = w[k] * w[k] - w[j] * w[j];
                s += w[k] * w[k] * (c[(j, k)].powi(2) + OVERLAP_FLOOR.powi(2) * c[(j, j)] * c[(k, k)]) / (d * d);
            }
        }
        s.sqrt()
    })
}

/// The smoothstep weight of validation.md §6.
fn weight(eps: f64) -> f64 {
    let t = ((eps / COUPLING_ONSET).ln() / (COUPLING_FULL / COUPLING_ONSET).ln()).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// z(ω) per unit road displacement under each wheel for the partition into
/// the runs of modes `clusters` (inclusive, 0-based): every cluster's block
/// receptance on its own subspace, C̃ between clusters dropped.
fn partition_transfer(
    sys: &SystemMatrices,
    m: &ModalAnalysis,
    clusters: &[(usize, usize)],
    w: f64,
) -> [DVector<Complex>; 2] {
    let c = m.shapes.transpose() * sys.damping * m.shapes;
    let mut z = [DVector::from_element(4, Complex::new(0.0, 0.0)), DVector::from_element(4, Complex::new(0.0, 0.0))];
    for &(a, b) in clusters {
        let n = b - a + 1;
        let block = DMatrix::from_fn(n, n, |r, s| {
            let (j, k) = (a + r, a + s);
            let stiff = if j == k { m.omega_rad_s[j].powi(2) - w * w } else { 0.0 };
            Complex::new(stiff, w * c[(j, k)])
        });
        let lu = block.lu();
        for (i, zi) in z.iter_mut().enumerate() {
            let load = DVector::from_fn(n, |r, _| Complex::new(m.shapes.column(a + r).dot(&sys.road_force[i]), 0.0));
            let q = lu.solve(&load).expect("a damped block is regular on the real axis");
            for (r, qr) in q.iter().enumerate() {
                for (dof, zd) in zi.iter_mut().enumerate() {
                    *zd += qr * m.shapes[(dof, a + r)];
                }
            }
        }
    }
    z
}

/// The outputs' PSDs (all N_RESPONSES of them) per unit A_b·v at ω from z (Response::ALL order):
/// y = c·z + d_i for a unit road under wheel i, displacement PSD |y|²/ω²,
/// acceleration PSD ω²|z_dof|².
fn psd(p: &ParamValues, z: &[DVector<Complex>; 2], w: f64) -> [f64; N_RESPONSES] {
    let (l1, l2, kt1, kt2) = (p.get(Param::L1), p.get(Param::L2), p.get(Param::Kt1), p.get(Param::Kt2));
    let one = Complex::new(1.0, 0.0);
    let mut out = [0.0; N_RESPONSES];
    for (i, zi) in z.iter().enumerate() {
        let road = |wheel: usize| if wheel == i { one } else { Complex::new(0.0, 0.0) };
        let y = [
            zi[0],
            zi[1],
            zi[2],
            zi[3],
            zi[0] + zi[1] * l1 - zi[2],
            zi[0] - zi[1] * l2 - zi[3],
            zi[2] - road(0),
            zi[3] - road(1),
            (zi[2] - road(0)) * kt1,
            (zi[3] - road(1)) * kt2,
        ];
        for (o, v) in out.iter_mut().zip(y) {
            *o += v.norm_sqr() / (w * w);
        }
        out[10] += zi[0].norm_sqr() * w * w;
        out[11] += zi[1].norm_sqr() * w * w;
    }
    // The seat at the CG; the weighted accelerations and a_v² = a_wz² + 0.4²·a_wθ².
    out[12] = out[10];
    out[13] = Weighting::Wk.at(w).norm_sqr() * out[10];
    out[14] = Weighting::We.at(w).norm_sqr() * out[11];
    out[15] = out[13] + 0.16 * out[14];
    out
}

/// Mean squares of a partition over the ISO band, Simpson in ln ω with 2·10⁵ panels.
fn partition_mean_squares(p: &ParamValues, clusters: &[(usize, usize)]) -> [f64; N_RESPONSES] {
    let sys = SystemMatrices::new(p);
    let m = ModalAnalysis::new(&sys).unwrap();
    let band = Band::iso2631();
    let n = 200_000;
    let (ua, ub) = (band.lo_rad_s().ln(), band.hi_rad_s().ln());
    let h = (ub - ua) / n as f64;
    let mut sum = [0.0; N_RESPONSES];
    for i in 0..=n {
        let w = (ua + h * i as f64).exp();
        let f = psd(p, &partition_transfer(&sys, &m, clusters, w), w);
        let wt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for (s, v) in sum.iter_mut().zip(f) {
            *s += wt * v * w;
        }
    }
    let scale = 2.0 * Road::default().velocity_psd();
    sum.map(|s| scale * s * h / 3.0)
}

const DECOUPLED: [(usize, usize); 4] = [(0, 0), (1, 1), (2, 2), (3, 3)];

// ---------------------------------------------------------------------------

/// l1 perturbed by 0, ±1e-14 and ±1e-9 relative: every modal output (ω, ζ,
/// every mean square) is the same to 1e-6, although eq. (14)'s
/// diagonal ratios of the computed shapes swing by tens of per cent.
#[test]
fn the_symmetric_vehicle_is_continuous_across_its_coincidence() {
    let p0 = symmetric();
    let (reference, coupled) = modal_outputs(&p0);
    assert!(coupled, "both pairs of the symmetric vehicle coincide");
    let mut diagonal_spread = 0.0f64;
    let mut largest = 0.0f64;
    let z0 = ModalAnalysis::new(&SystemMatrices::new(&p0)).unwrap().zeta_diagonal;
    for d in [1e-14, -1e-14, 1e-9, -1e-9] {
        let p = scaled(&p0, Param::L1, 1.0 + d);
        let (got, coupled) = modal_outputs(&p);
        assert!(coupled);
        let (err, i) = max_rel(&got, &reference);
        assert!(err < 1e-6, "l1 × (1 + {d:e}): {} differs by {err:e}", outputs(Method::Modal)[i].key);
        largest = largest.max(err);
        let z = ModalAnalysis::new(&SystemMatrices::new(&p)).unwrap().zeta_diagonal;
        diagonal_spread = diagonal_spread.max(max_rel(&z, &z0).0);
    }
    // What the decoupled method would have reported: the test above could fail.
    assert!(diagonal_spread > 0.1, "eq. (14)'s diagonal moved only {diagonal_spread:e}");
    eprintln!("largest relative change of a modal output {largest:.1e}; of eq. (14)'s diagonal {diagonal_spread:.2}");
}

/// Sweeps through the coincidence in fine steps (l1 across l2, I_s across
/// m_s l1 l2), through the fully coupled, blended and decoupled ranges of
/// ε: no step of any modal output jumps. A jump shows as a step much larger
/// than the steps a little further away; a smooth output's steps change slowly.
#[test]
fn sweeps_through_the_coincidence_have_no_jump() {
    let p0 = symmetric();
    for (param, span) in [(Param::L1, 0.1), (Param::Is, 0.3)] {
        let n = 800;
        let mut rows = Vec::with_capacity(n + 1);
        let mut regimes = [0usize; 3];
        for i in 0..=n {
            let d = span * (2.0 * i as f64 / n as f64 - 1.0);
            let p = scaled(&p0, param, 1.0 + d);
            let sys = SystemMatrices::new(&p);
            let w = weight(gap_epsilon(&sys, &ModalAnalysis::new(&sys).unwrap())[0]);
            regimes[if w == 0.0 {
                0
            } else if w < 1.0 {
                1
            } else {
                2
            }] += 1;
            rows.push(modal_outputs(&p).0);
        }
        let mut worst = 0.0f64;
        for c in 0..rows[0].len() {
            let steps: Vec<f64> = rows.windows(2).map(|w| w[1][c] - w[0][c]).collect();
            let size = rows.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            // Steps 2 to 4 away on either side: a jump spread over up to three
            // steps (an odd point in the middle) still stands out.
            for i in 4..steps.len() - 4 {
                let around =
                    [i - 4, i - 3, i - 2, i + 2, i + 3, i + 4].map(|j| steps[j].abs()).into_iter().fold(0.0, f64::max);
                if steps[i].abs() > 1e-9 * size {
                    worst = worst.max(steps[i].abs() / around);
                }
                assert!(
                    steps[i].abs() <= 4.0 * around + 1e-9 * size,
                    "{param:?} step {i} of {}: {:e}, the steps 2 to 4 away at most {around:e}",
                    outputs(Method::Modal)[c].key,
                    steps[i],
                );
            }
        }
        assert!(regimes.iter().all(|&r| r >= 20), "{param:?}: decoupled, blended, coupled steps {regimes:?}");
        eprintln!(
            "{param:?}: steps decoupled/blended/coupled {regimes:?}, largest step / the largest 2 to 4 away {worst:.2}"
        );
    }
}

/// A coupled cluster against the independent block receptance: the
/// symmetric vehicle (both pairs fully coupled), the same with l1 1e-3 off
/// (still fully coupled), and one in the blend, against
/// (1 − w)·decoupled + w·coupled with w from ε computed here.
#[test]
fn coupled_clusters_match_an_independent_block_receptance() {
    let p0 = symmetric();
    for p in [p0, scaled(&p0, Param::L1, 1.0 + 1e-3)] {
        let a = ResponseAnalysis::new(&p, &Road::default(), &Band::iso2631(), Method::Modal).unwrap();
        let want = partition_mean_squares(&p, &[(0, 1), (2, 3)]);
        let (err, i) = max_rel(&a.mean_square, &want);
        assert!(err < 1e-8, "{}: {err:e}", Response::ALL[i].info().key);
        eprintln!("coupled: largest relative difference to the block receptance {err:.1e}");
    }
    // l1 1.8 % off: ε of the body pair ≈ 6, inside the blend.
    let p = scaled(&p0, Param::L1, 1.018);
    let sys = SystemMatrices::new(&p);
    let eps = gap_epsilon(&sys, &ModalAnalysis::new(&sys).unwrap());
    let (w_body, w_wheel) = (weight(eps[0]), weight(eps[2]));
    assert!(w_body > 0.05 && w_body < 0.95 && weight(eps[1]) == 0.0 && w_wheel == 1.0, "ε = {eps:?}");
    let coupled = partition_mean_squares(&p, &[(0, 1), (2, 3)]);
    let decoupled_body = partition_mean_squares(&p, &[(0, 0), (1, 1), (2, 3)]);
    let want: Vec<f64> = coupled.iter().zip(decoupled_body).map(|(c, d)| w_body * c + (1.0 - w_body) * d).collect();
    let a = ResponseAnalysis::new(&p, &Road::default(), &Band::iso2631(), Method::Modal).unwrap();
    let (err, i) = max_rel(&a.mean_square, &want);
    assert!(err < 1e-8, "blend w = {w_body}: {} off by {err:e}", Response::ALL[i].info().key);
    eprintln!("blend w = {w_body:.3}: largest relative difference {err:.1e}");
    // The blend is not trivially one end: the two partitions differ.
    assert!(max_rel(&coupled, &decoupled_body).0 > 1e-3);
    // The decoupled reference is eq. (17) itself where nothing is coupled.
    let t = ParamValues::table1();
    let a = ResponseAnalysis::new(&t, &Road::default(), &Band::iso2631(), Method::Modal).unwrap();
    assert!(a.modal.coupling.is_none());
    assert!(max_rel(&a.mean_square, &partition_mean_squares(&t, &DECOUPLED)).0 < 1e-8);
}

/// The runs of modes that the gaps in `joined` put together (test-side).
fn runs(joined: [bool; 3]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    // Mode 4 ends the last run: no gap after it.
    for (j, &next) in joined.iter().chain(&[false]).enumerate() {
        if !next {
            out.push((start, j));
            start = j + 1;
        }
    }
    out
}

/// Clusters of three and four modes (body and wheel modes close: extreme
/// vehicles of the accepted range, heavily damped), several partitions at
/// once: the closed form against the share-weighted independent reference,
/// the shares worked out here from ε.
#[test]
fn clusters_of_three_and_four_modes_match_the_reference() {
    let vehicles = [
        [
            89.33830165093363,
            6645.604930820143,
            194.06072297974606,
            15.134382271843236,
            1069.9962232385906,
            16977.997331275954,
            45748.02448126207,
            995.588395529525,
            19298.07782121721,
            1554821.4974353334,
            0.25358662368706375,
            3.5701355135957917,
        ],
        [
            185.10044947052467,
            10690.260279548615,
            5.294999851215517,
            126.07498179130697,
            10993.529679160352,
            19500.52105323664,
            4223.307619063192,
            39894.45026528242,
            8643.859197599873,
            244389.79808504073,
            11.077969553354434,
            0.9873482441654178,
        ],
    ];
    let mut largest = 0;
    for v in vehicles {
        let p = ParamValues::new(v).unwrap();
        let sys = SystemMatrices::new(&p);
        let w = gap_epsilon(&sys, &ModalAnalysis::new(&sys).unwrap()).map(weight);
        let mut levels: Vec<f64> = w.iter().copied().filter(|&x| x > 0.0).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        let mut want = [0.0; N_RESPONSES];
        let mut below = 0.0;
        for &s in levels.iter().chain(std::iter::once(&1.0)) {
            let clusters = runs(std::array::from_fn(|g| w[g] >= s));
            largest = largest.max(clusters.iter().map(|(a, b)| b - a + 1).max().unwrap());
            let ms = partition_mean_squares(&p, &clusters);
            for (x, m) in want.iter_mut().zip(ms) {
                *x += (s - below) * m;
            }
            below = s;
        }
        let a = ResponseAnalysis::new(&p, &Road::default(), &Band::iso2631(), Method::Modal).unwrap();
        let (err, i) = max_rel(&a.mean_square, &want);
        assert!(err < 1e-8, "weights {w:?}: {} off by {err:e}", Response::ALL[i].info().key);
        eprintln!("weights {w:.3?}: largest relative difference {err:.1e}");
    }
    assert_eq!(largest, 4, "a cluster of all four modes was exercised");
}

/// The quadrature of the directly evaluated, share-weighted PSD
/// (`mean_squares_by_quadrature`) agrees with the closed form for coupled
/// and blended vehicles.
#[test]
fn coupled_closed_form_matches_quadrature() {
    let p0 = symmetric();
    for p in [p0, scaled(&p0, Param::L1, 1.0 + 1e-9), scaled(&p0, Param::L1, 1.018)] {
        let a = ResponseAnalysis::new(&p, &Road::default(), &Band::iso2631(), Method::Modal).unwrap();
        let q = mean_squares_by_quadrature(&p, &Road::default(), &Band::iso2631(), Method::Modal, &Default::default())
            .unwrap();
        let (err, i) = max_rel(&a.mean_square, &q);
        assert!(err < 1e-8, "{}: {err:e}", Response::ALL[i].info().key);
    }
}

/// As damping → 0 the modal method tends to the exact one at a coincidence
/// too: what it still drops (between the body and the wheel clusters) has a
/// small ε. Eq. (14) alone would not: its diagonal damping in an arbitrary
/// basis of the coincident pair stays wrong however light the damping.
#[test]
fn modal_tends_to_exact_as_damping_vanishes_at_a_coincidence() {
    for p0 in [symmetric(), scaled(&symmetric(), Param::L1, 1.0 + 1e-9)] {
        let diff = |s: f64| {
            let p = scaled(&scaled(&p0, Param::Cs1, s), Param::Cs2, s);
            let band = Band::iso2631();
            let m = ResponseAnalysis::new(&p, &Road::default(), &band, Method::Modal).unwrap();
            let e = ResponseAnalysis::new(&p, &Road::default(), &band, Method::Exact).unwrap();
            assert!(m.modal_coupled());
            max_rel(&m.mean_square, &e.mean_square).0
        };
        let d: Vec<f64> = [1.0, 0.1, 0.01].iter().map(|&s| diff(s)).collect();
        eprintln!("modal − exact at dampers ×1, ×0.1, ×0.01: {:.1e}, {:.1e}, {:.1e}", d[0], d[1], d[2]);
        assert!(d[1] < 0.3 * d[0] && d[2] < 0.3 * d[1], "modal − exact: {d:?}");
    }
}

/// The paper's study (Table 1 means, CoV 0.1, N = 10 000, seed 1, all 14
/// rows) couples no sample: its largest ε (1.47, in the all-parameter row)
/// is below the onset, so its numbers are eq. (14)'s.
#[test]
fn the_paper_study_couples_no_sample() {
    let mut largest = 0.0f64;
    for v in halfcar::study::rows() {
        let spec = halfcar::study::row_spec(v, Band::iso2631(), Method::Modal, 10_000, 1).unwrap();
        for i in 0..spec.samples {
            let (p, _) = spec.uncertainty.draw(spec.seed, i).unwrap();
            let sys = SystemMatrices::new(&p);
            let m = ModalAnalysis::new(&sys).unwrap();
            assert!(m.coupling.is_none(), "row {v}, sample {i}");
            largest = largest.max(gap_epsilon(&sys, &m).into_iter().fold(0.0, f64::max));
        }
    }
    assert!(largest < 0.75 * COUPLING_ONSET, "largest ε {largest}");
    eprintln!("the paper study's largest ε: {largest:.3}");
}
