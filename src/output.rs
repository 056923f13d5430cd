//! What halfcar prints: the typed output documents of the CLI and the page.
//!
//! Every document the tool emits as JSON is one struct here, so that
//! `halfcar run` and `window.halfcar.run`, `halfcar mean` and the page's
//! mean-vehicle view, `halfcar paper --json`, `halfcar sensitivity --json` and
//! `halfcar interval --json` share their shape by construction. This module
//! sits above the physics and the uncertainty layers (it calls them) and
//! below the bindings, the CLI and the report (which only serialise it).

use crate::config::Config;
use crate::error::Result;
use crate::model::{z_to_paper, PaperMatrices, SystemMatrices};
use crate::montecarlo::{RunSpec, RunSummary};
use crate::params::Param;
use crate::road::Band;
use crate::sensitivity::{FosmOutput, IntervalResult, OutputIndices, SobolResult};
use crate::spectral::{response_psd, Method, Response, ResponseAnalysis};
use crate::stats::Summary;
use crate::stream::SampleStreams;
use crate::study::StudyRow;
use serde::Serialize;
use std::collections::BTreeMap;

/// Everything `halfcar run` prints: tool version, the complete configuration
/// and the statistics. The page's `window.halfcar.run` resolves to the same shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOutput {
    /// Tool version.
    pub version: &'static str,
    /// The complete configuration (defaults filled in).
    pub config: Config,
    /// Statistics.
    #[serde(flatten)]
    pub summary: RunSummary,
}

impl RunOutput {
    /// Bundle a summary with its run's configuration.
    pub fn new(spec: &RunSpec, summary: RunSummary) -> Self {
        RunOutput { version: crate::VERSION, config: Config::from_spec(spec), summary }
    }
}

/// Response PSDs of the mean vehicle with the Monte-Carlo spread.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdBand {
    /// Log-spaced circular frequencies across the band, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Samples used for the quantiles.
    pub samples: usize,
    /// Per response key: the curves.
    pub responses: BTreeMap<&'static str, PsdCurves>,
}

/// Two-sided PSD curves of one response (units of the mean square per rad/s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdCurves {
    /// Unit of the PSD.
    pub unit: String,
    /// The mean vehicle's PSD.
    pub mean_vehicle: Vec<f64>,
    /// 5 % quantile over the samples at each frequency.
    pub p05: Vec<f64>,
    /// Median.
    pub p50: Vec<f64>,
    /// 95 % quantile.
    pub p95: Vec<f64>,
}

/// `points` log-spaced frequencies across `band`, rad/s.
pub fn log_grid(band: &Band, points: usize) -> Vec<f64> {
    let (lo, hi) = (band.lo_rad_s(), band.hi_rad_s());
    let n = points.max(2);
    (0..n).map(|i| if i + 1 == n { hi } else { lo * libm::pow(hi / lo, i as f64 / (n - 1) as f64) }).collect()
}

/// PSDs of the mean vehicle and their 5/50/95 % quantiles over the first
/// `samples` Monte-Carlo samples of `spec` (same draws as the run).
pub fn psd_band(spec: &RunSpec, points: usize, samples: usize) -> Result<PsdBand> {
    let omegas = log_grid(&spec.band, points);
    let mean = response_psd(&spec.uncertainty.mean_vehicle(), &spec.road, spec.method, &omegas)?;
    let n = samples.min(spec.samples as usize);
    let mut per_sample = Vec::with_capacity(n);
    let streams = SampleStreams::new(spec.seed);
    for i in 0..n as u64 {
        let (p, _) = spec.uncertainty.draw_from(&streams, i)?;
        per_sample.push(response_psd(&p, &spec.road, spec.method, &omegas)?);
    }
    let mut responses = BTreeMap::new();
    for (r_idx, r) in Response::ALL.iter().enumerate() {
        let info = r.info();
        let mut curves = PsdCurves {
            unit: format!("{}/(rad/s)", info.unit),
            mean_vehicle: mean.iter().map(|row| row[r_idx]).collect(),
            p05: Vec::with_capacity(omegas.len()),
            p50: Vec::with_capacity(omegas.len()),
            p95: Vec::with_capacity(omegas.len()),
        };
        for f in 0..omegas.len() {
            let col: Vec<f64> = per_sample.iter().map(|s| s[f][r_idx]).collect();
            let [a, b, c] = if col.is_empty() { [curves.mean_vehicle[f]; 3] } else { Summary::quantiles(&col) };
            curves.p05.push(a);
            curves.p50.push(b);
            curves.p95.push(c);
        }
        responses.insert(info.key, curves);
    }
    Ok(PsdBand { omega_rad_s: omegas, samples: n, responses })
}

/// Deterministic analysis of a configuration's mean vehicle, for the page's
/// matrices / modes view and `halfcar mean`.
#[derive(Debug, Clone, Serialize)]
pub struct MeanVehicle {
    /// Parameter values by key.
    pub parameters: BTreeMap<&'static str, f64>,
    /// [M], [C], [K] of eq. (8) in X = [x_s1, x_u1, x_s2, x_u2], row by row.
    pub paper_matrices: MatrixSet,
    /// The symmetric form in z = [x_s, θ, x_u1, x_u2], row by row.
    pub symmetric_matrices: MatrixSet,
    /// Undamped natural frequencies, rad/s.
    pub omega_rad_s: [f64; 4],
    /// Undamped natural frequencies, Hz.
    pub frequency_hz: [f64; 4],
    /// Modal damping ratios (eq. 14; a coupled cluster's true ratios, ascending).
    pub zeta: [f64; 4],
    /// How close the modes are, and which the modal method keeps coupled.
    pub modal_coupling: ModalCouplingOut,
    /// Mass-normalised mode shapes in z (one array per mode).
    pub shapes_z: [[f64; 4]; 4],
    /// The same shapes in the paper's X coordinates.
    pub shapes_paper: [[f64; 4]; 4],
    /// Exact damped modes (state-space eigenvalues).
    pub damped_modes: Vec<DampedModeOut>,
    /// Band of the mean squares, rad/s.
    pub band_rad_s: [f64; 2],
    /// Mean squares by the modal method.
    pub mean_square_modal: BTreeMap<&'static str, f64>,
    /// Mean squares by the exact method.
    pub mean_square_exact: BTreeMap<&'static str, f64>,
    /// Largest relative eigen residual ‖Kφ − ω²Mφ‖/(‖K‖‖φ‖).
    pub eigen_residual: f64,
    /// Largest |ΦᵀMΦ − I| entry.
    pub orthonormality_error: f64,
    /// What halving the band's lower edge does to each mean square (the
    /// config's method), or none when half the edge is below the accepted band.
    pub band_effect: Option<BandEffect>,
}

/// Each mean square of the mean vehicle with the band's lower edge halved,
/// over its value with the band as given: > 1 for the displacements, which
/// grow without limit as the edge goes to 0 (S ∝ 1/ω²), ≈ 1 for the outputs
/// that converge (deflections, tyre loads, accelerations).
#[derive(Debug, Clone, Serialize)]
pub struct BandEffect {
    /// The lower edge as given, rad/s.
    pub lo_rad_s: f64,
    /// Half of it, rad/s.
    pub halved_lo_rad_s: f64,
    /// Mean square with the halved edge / mean square as given, per output.
    pub ratio: BTreeMap<&'static str, f64>,
}

impl BandEffect {
    /// For the mean vehicle `p` of `spec`, whose mean squares over the
    /// band are `as_given` (in [`Response::ALL`] order).
    fn new(spec: &RunSpec, p: &crate::params::ParamValues, as_given: &[f64]) -> Result<Option<Self>> {
        let (lo, hi) = (spec.band.lo_rad_s(), spec.band.hi_rad_s());
        let Ok(halved) = Band::new(lo / 2.0, hi) else { return Ok(None) };
        let wider = ResponseAnalysis::new(p, &spec.road, &halved, spec.method)?;
        let ratio = Response::ALL
            .iter()
            .zip(wider.mean_square.iter().zip(as_given))
            .map(|(r, (w, g))| (r.info().key, w / g))
            .collect();
        Ok(Some(BandEffect { lo_rad_s: lo, halved_lo_rad_s: lo / 2.0, ratio }))
    }
}

/// The neglected modal coupling across each gap between adjacent modes
/// ([`crate::modal::cluster`]).
#[derive(Debug, Clone, Serialize)]
pub struct ModalCouplingOut {
    /// True when some gap's weight is positive: the modal method then keeps
    /// those modes coupled, and ζ of a coupled cluster are its true ratios.
    pub coupled: bool,
    /// ε below which a gap is decoupled (eq. 14 exactly).
    pub onset: f64,
    /// ε from which a gap is fully coupled.
    pub full: f64,
    /// The gaps between modes (1, 2), (2, 3), (3, 4).
    pub gaps: [GapCouplingOut; 3],
}

/// One gap between adjacent modes.
#[derive(Debug, Clone, Serialize)]
pub struct GapCouplingOut {
    /// The two modes, 1-based, ascending.
    pub modes: [usize; 2],
    /// ε_g, the neglected damping coupling relative to the frequency spacing
    /// (null when the frequencies coincide exactly: ε is infinite).
    pub epsilon: f64,
    /// w_g in [0, 1]: 0 decoupled, 1 fully coupled.
    pub weight: f64,
}

impl ModalCouplingOut {
    /// The mean vehicle's gaps.
    pub fn new(sys: &SystemMatrices, m: &crate::modal::ModalAnalysis) -> Self {
        use crate::modal::cluster::{weight, COUPLING_FULL, COUPLING_ONSET};
        let eps = m.gap_epsilon(sys);
        ModalCouplingOut {
            coupled: m.coupling.is_some(),
            onset: COUPLING_ONSET,
            full: COUPLING_FULL,
            gaps: std::array::from_fn(|g| GapCouplingOut {
                modes: [g + 1, g + 2],
                epsilon: eps[g],
                weight: weight(eps[g]),
            }),
        }
    }
}

/// Three 4×4 matrices, row by row.
#[derive(Debug, Clone, Serialize)]
pub struct MatrixSet {
    /// Mass matrix.
    pub mass: [[f64; 4]; 4],
    /// Damping matrix.
    pub damping: [[f64; 4]; 4],
    /// Stiffness matrix.
    pub stiffness: [[f64; 4]; 4],
}

/// One exact damped mode.
#[derive(Debug, Clone, Serialize)]
pub struct DampedModeOut {
    /// |λ|, rad/s.
    pub omega_n_rad_s: f64,
    /// Im λ, rad/s.
    pub omega_d_rad_s: f64,
    /// −Re λ/|λ|.
    pub zeta: f64,
}

fn rows_of(m: &nalgebra::Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

impl MeanVehicle {
    /// Analyse the mean vehicle of `spec` with both methods.
    pub fn new(spec: &RunSpec) -> Result<Self> {
        let p = spec.uncertainty.mean_vehicle();
        let sys = SystemMatrices::new(&p);
        let pm = PaperMatrices::new(&p);
        let modal = ResponseAnalysis::with_options(&p, &spec.road, &spec.band, Method::Modal, true)?;
        let exact = ResponseAnalysis::new(&p, &spec.road, &spec.band, Method::Exact)?;
        let m = &modal.modal;
        let shape = |j: usize| -> nalgebra::Vector4<f64> { m.shapes.column(j).into_owned() };
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        let ms =
            |a: &ResponseAnalysis| Response::ALL.iter().zip(a.mean_square).map(|(r, v)| (r.info().key, v)).collect();
        Ok(MeanVehicle {
            parameters: Param::ALL.iter().map(|q| (q.key(), p.get(*q))).collect(),
            paper_matrices: MatrixSet {
                mass: rows_of(&pm.mass),
                damping: rows_of(&pm.damping),
                stiffness: rows_of(&pm.stiffness),
            },
            symmetric_matrices: MatrixSet {
                mass: rows_of(&sys.mass()),
                damping: rows_of(&sys.damping),
                stiffness: rows_of(&sys.stiffness),
            },
            omega_rad_s: m.omega_rad_s,
            frequency_hz: m.omega_rad_s.map(|w| w / (2.0 * std::f64::consts::PI)),
            zeta: m.zeta,
            modal_coupling: ModalCouplingOut::new(&sys, m),
            shapes_z: std::array::from_fn(|j| shape(j).into()),
            shapes_paper: std::array::from_fn(|j| z_to_paper(&shape(j), l1, l2).into()),
            damped_modes: exact
                .damped
                .as_ref()
                .map(|d| {
                    d.modes
                        .iter()
                        .map(|x| DampedModeOut {
                            omega_n_rad_s: x.omega_n_rad_s,
                            omega_d_rad_s: x.omega_d_rad_s,
                            zeta: x.zeta,
                        })
                        .collect()
                })
                .unwrap_or_default(),
            band_rad_s: [spec.band.lo_rad_s(), spec.band.hi_rad_s()],
            mean_square_modal: ms(&modal),
            mean_square_exact: ms(&exact),
            eigen_residual: m.residual(&sys),
            orthonormality_error: m.orthonormality_error(&sys),
            band_effect: BandEffect::new(
                spec,
                &p,
                if spec.method == Method::Modal { &modal.mean_square } else { &exact.mean_square },
            )?,
        })
    }
}

/// `halfcar paper --json`: the paper's study, every row's statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperOutput {
    /// Tool version.
    pub version: &'static str,
    /// N per row.
    pub samples: u64,
    /// Seed of every row.
    pub seed: u64,
    /// `modal` or `exact`.
    pub method: &'static str,
    /// Band of the mean squares, rad/s.
    pub band_rad_s: [f64; 2],
    /// The 14 rows in the paper's order.
    pub rows: Vec<StudyRow>,
}

impl PaperOutput {
    /// The document for the rows of a study run with these settings.
    pub fn new(band: Band, method: Method, samples: u64, seed: u64, rows: Vec<StudyRow>) -> Self {
        PaperOutput {
            version: crate::VERSION,
            samples,
            seed,
            method: method.name(),
            band_rad_s: [band.lo_rad_s(), band.hi_rad_s()],
            rows,
        }
    }
}

/// `halfcar sensitivity --json`: Sobol indices and FOSM estimates of a config.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityOutput {
    /// Tool version.
    pub version: &'static str,
    /// The complete configuration.
    pub config: Config,
    /// Base sample size N.
    pub base_samples: u64,
    /// Model evaluations, N·14.
    pub evaluations: u64,
    /// Sobol indices per output.
    pub outputs: BTreeMap<String, OutputIndices>,
    /// First-order second-moment mean and std per output.
    pub fosm: BTreeMap<String, FosmOutput>,
}

impl SensitivityOutput {
    /// Bundle a Sobol result and the FOSM estimates with their configuration.
    pub fn new(spec: &RunSpec, sobol: SobolResult, fosm: BTreeMap<String, FosmOutput>) -> Self {
        SensitivityOutput {
            version: crate::VERSION,
            config: Config::from_spec(spec),
            base_samples: sobol.base_samples,
            evaluations: sobol.evaluations,
            outputs: sobol.outputs,
            fosm,
        }
    }
}

/// `halfcar interval --json`: bounds over mean ± k·σ by the vertex method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntervalOutput {
    /// Tool version.
    pub version: &'static str,
    /// The complete configuration.
    pub config: Config,
    /// Half-width of the box in standard deviations.
    pub k: f64,
    /// The bounds.
    pub result: IntervalResult,
}

impl IntervalOutput {
    /// Bundle interval bounds with their configuration and k.
    pub fn new(spec: &RunSpec, k: f64, result: IntervalResult) -> Self {
        IntervalOutput { version: crate::VERSION, config: Config::from_spec(spec), k, result }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::config::Config;

    /// What halving the lower edge adds, against Simpson's rule on the
    /// directly evaluated PSD over [lo/2, lo] (independent of the closed forms).
    #[test]
    fn band_effect_is_the_integral_over_the_added_band() {
        for method in [Method::Modal, Method::Exact] {
            let spec = Config { method: Some(method), ..Config::default() }.to_spec().unwrap();
            let mv = MeanVehicle::new(&spec).unwrap();
            let effect = mv.band_effect.as_ref().expect("half of 0.5 Hz is within the accepted band");
            let given = if method == Method::Modal { &mv.mean_square_modal } else { &mv.mean_square_exact };
            let p = spec.uncertainty.mean_vehicle();
            let (a, b) = (effect.halved_lo_rad_s, effect.lo_rad_s);
            // Simpson on a log grid: ∫ f dω = ∫ f(e^u) e^u du.
            let n = 2000;
            let h = (b.ln() - a.ln()) / n as f64;
            let omegas: Vec<f64> = (0..=n).map(|i| (a.ln() + h * i as f64).exp()).collect();
            let psd = crate::spectral::response_psd(&p, &spec.road, method, &omegas).unwrap();
            for (k, r) in Response::ALL.iter().enumerate() {
                let key = r.info().key;
                let added: f64 = (0..=n)
                    .map(|i| {
                        let wgt = if i == 0 || i == n {
                            1.0
                        } else if i % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        };
                        wgt * psd[i][k] * omegas[i]
                    })
                    .sum::<f64>()
                    * h
                    / 3.0
                    * 2.0; // two-sided: both signs of ω
                let want = (given[key] + added) / given[key];
                let got = effect.ratio[key];
                assert!((got - want).abs() <= 1e-8 * want, "{method:?} {key}: {got} vs {want}");
            }
            assert!(effect.ratio["body"] > 1.1, "the body's displacement grows: {}", effect.ratio["body"]);
            assert!((effect.ratio["front_tyre_load"] - 1.0).abs() < 0.01, "a tyre load converges");
        }
        // Half of the smallest accepted edge is not a band: no effect given.
        let tiny = Config { band_rad_s: Some([crate::road::BAND_MIN_RAD_S, 10.0]), ..Config::default() };
        assert!(MeanVehicle::new(&tiny.to_spec().unwrap()).unwrap().band_effect.is_none());
    }
}
