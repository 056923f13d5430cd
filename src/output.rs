//! What halfcar prints: the typed output documents of the CLI and the page.
//!
//! Every document the tool emits as JSON is one struct here, so that
//! `halfcar run` and `window.halfcar.run`, `halfcar mean` and the page's
//! mean-vehicle view, `halfcar paper --json`, `halfcar sensitivity --json` and
//! `halfcar interval --json` share their shape by construction. This module
//! sits above the physics and the uncertainty layers (it calls them) and
//! below the bindings, the CLI and the report (which only serialise it).

pub use crate::changes::{changed_inputs, ChangedInput};
use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::{z_to_paper, PaperMatrices, SystemMatrices};
use crate::montecarlo::{RunSpec, RunSummary};
use crate::params::Param;
use crate::road::Band;
use crate::sampling::Scheme;
use crate::sensitivity::{FosmOutput, IntervalResult, OutputIndices, SobolResult};
use crate::spectral::{response_psd, Method, Options, Response, ResponseAnalysis, N_RESPONSES};
use crate::stats::Summary;
use crate::study::StudyRow;
use serde::{Deserialize, Serialize};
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
    /// Notes on the run's settings ([`RunSpec::warnings`]: a Sobol' design
    /// at N not a power of two); left out when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

impl RunOutput {
    /// Bundle a summary with its run's configuration.
    pub fn new(spec: &RunSpec, summary: RunSummary) -> Self {
        RunOutput { version: crate::VERSION, config: Config::from_spec(spec), summary, warnings: spec.warnings() }
    }
}

/// A speed sweep, as `halfcar sweep --json` prints it: the run of `config`
/// repeated at each speed with the same seed (so the same sampled vehicles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepOutput {
    /// Tool version.
    pub version: String,
    /// The configuration of every run but its `road.speed` (left out).
    pub config: Config,
    /// The speeds, m/s, ascending.
    pub speeds: Vec<f64>,
    /// One run per speed, in the order of `speeds`.
    pub runs: Vec<SweepRun>,
    /// The comfort verdicts across the speeds in one sentence ([`crate::sweep::comfort_reading`]);
    /// absent from a document written before it (issue 29), empty without verdicts.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub comfort_reading: String,
}

/// One speed of a [`SweepOutput`]: the statistics of [`RunSummary`] that vary with speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRun {
    /// Speed v, m/s.
    pub speed: f64,
    /// Per-output statistics (as [`RunSummary::outputs`]).
    pub outputs: BTreeMap<String, Summary>,
    /// The r.m.s. of each mean square (as [`RunSummary::rms`]).
    pub rms: BTreeMap<String, Summary>,
    /// ISO 2631-1 comfort (as [`RunSummary::comfort`]).
    pub comfort: BTreeMap<String, crate::ride::Comfort>,
    /// Samples whose band integrals used the quadrature fallback.
    pub quadrature_fallbacks: u64,
    /// Samples whose modal analysis coupled close modes.
    pub modal_coupled: u64,
}

impl SweepOutput {
    /// Assemble a sweep from its complete runs, one per speed in ascending
    /// order (the CLI's and the page's runs alike, so both print the same
    /// document). Every run must have the same configuration but its speed.
    pub fn from_runs(runs: Vec<RunOutput>) -> Result<Self> {
        if !crate::sweep::SPEEDS_RANGE.contains(&runs.len()) {
            return Err(Error::invalid(
                "runs",
                runs.len(),
                format!(
                    "a sweep has {} to {} runs",
                    crate::sweep::SPEEDS_RANGE.start(),
                    crate::sweep::SPEEDS_RANGE.end()
                ),
            ));
        }
        let without_speed = |c: &Config| {
            let mut c = c.clone();
            if let Some(r) = c.road.as_mut() {
                r.speed = None;
            }
            c
        };
        let config = without_speed(&runs[0].config);
        let mut speeds = Vec::with_capacity(runs.len());
        let mut out = Vec::with_capacity(runs.len());
        for (i, r) in runs.into_iter().enumerate() {
            let speed = r
                .config
                .road
                .and_then(|road| road.speed)
                .ok_or_else(|| Error::internal("sweep", format!("run {i} has no speed in its config")))?;
            if r.config.target.is_some() || r.config.limits.is_some() {
                return Err(Error::invalid(
                    format!("runs[{i}].config.{}", if r.config.target.is_some() { "target" } else { "limits" }),
                    "(given)",
                    "a sweep takes neither a target nor limits: it runs the same N vehicles at every speed",
                ));
            }
            if without_speed(&r.config) != config {
                return Err(Error::invalid(
                    format!("runs[{i}].config"),
                    "(differs)",
                    "every run of a sweep has the same configuration but its speed",
                ));
            }
            if speeds.last().is_some_and(|&last| speed <= last) {
                return Err(Error::invalid(format!("runs[{i}].speed"), crate::error::Num(speed), "speeds must ascend"));
            }
            if let Some(st) = &r.summary.stopped {
                // A sweep compares the same N vehicles at every speed: one speed's fewer would not.
                return Err(Error::numerical(
                    format!("the run at {} m/s", crate::error::Num(speed)),
                    format!(
                        "stopped at sample {}: {}",
                        st.sample,
                        st.reason.trim_end_matches(" (outside the supported range)")
                    ),
                ));
            }
            speeds.push(speed);
            let s = r.summary;
            out.push(SweepRun {
                speed,
                outputs: s.outputs,
                rms: s.rms,
                comfort: s.comfort,
                quadrature_fallbacks: s.quadrature_fallbacks,
                modal_coupled: s.modal_coupled,
            });
        }
        let verdicts: Vec<Option<&str>> =
            out.iter().map(|r| r.comfort.get("ride_av").map(|c| c.verdict.as_str())).collect();
        let comfort_reading = crate::sweep::comfort_reading(&speeds, &verdicts);
        Ok(SweepOutput { version: crate::VERSION.to_string(), config, speeds, runs: out, comfort_reading })
    }

    /// Run `spec` at each of `speeds` on `threads` native threads.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run(spec: &RunSpec, speeds: &crate::sweep::Speeds, threads: usize) -> Result<Self> {
        let runs = speeds
            .values()
            .into_iter()
            .map(|v| {
                let s = crate::sweep::at_speed(spec, v)?;
                let acc = s.run(threads)?;
                Ok(RunOutput::new(&s, acc.summary(s.seed)))
            })
            .collect::<Result<Vec<_>>>()?;
        Self::from_runs(runs)
    }

    /// The configuration at the first speed (to describe the vehicle and road).
    pub fn spec_at(&self, speed_m_s: f64) -> Result<RunSpec> {
        let mut c = self.config.clone();
        c.road.get_or_insert_with(Default::default).speed = Some(speed_m_s);
        c.to_spec()
    }
}

/// Response PSDs of the mean vehicle with the Monte-Carlo spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsdBand {
    /// Log-spaced circular frequencies across the band, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Samples used for the quantiles.
    pub samples: usize,
    /// Per response key: the curves.
    pub responses: BTreeMap<String, PsdCurves>,
}

/// Two-sided PSD curves of one response (units of the mean square per rad/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    let mean = response_psd(&spec.uncertainty.mean_vehicle(), &spec.road, spec.method, &spec.seat, &omegas)?;
    let n = samples.min(spec.samples as usize);
    let mut per_sample = Vec::with_capacity(n);
    let sampler = spec.sampler();
    for i in 0..n as u64 {
        let (p, _) = sampler.draw(i)?;
        per_sample.push(response_psd(&p, &spec.road, spec.method, &spec.seat, &omegas)?);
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
        responses.insert(info.key.to_string(), curves);
    }
    Ok(PsdBand { omega_rad_s: omegas, samples: n, responses })
}

impl PsdBand {
    /// Whether these are the PSDs `psd_band(spec, points, samples)` gives for
    /// `spec` in shape: the same frequencies (recomputed, exactly), the same
    /// samples, every response with curves of that length. (The page hands
    /// its PSDs to the report rather than computing them again.)
    pub fn check(&self, spec: &RunSpec, samples: usize) -> Result<()> {
        let bad = |rule: String| Err(Error::invalid("psd", "the PSDs given", rule));
        if self.omega_rad_s != log_grid(&spec.band, self.omega_rad_s.len()) {
            return bad("must be at the log-spaced frequencies of the config's band".into());
        }
        if self.samples != samples.min(spec.samples as usize) {
            return bad(format!("must be over the first {} samples", samples.min(spec.samples as usize)));
        }
        let n = self.omega_rad_s.len();
        let keys: Vec<&str> = Response::ALL.iter().map(|r| r.info().key).collect();
        if !self
            .responses
            .keys()
            .map(String::as_str)
            .eq(keys.iter().copied().collect::<std::collections::BTreeSet<_>>())
        {
            return bad("must have a curve of every response".into());
        }
        if self.responses.values().any(|c| [&c.mean_vehicle, &c.p05, &c.p50, &c.p95].iter().any(|v| v.len() != n)) {
            return bad(format!("every curve must have {n} points"));
        }
        Ok(())
    }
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
        let options = Options { damped_modes: false, seat: spec.seat };
        let wider = ResponseAnalysis::with_options(p, &spec.road, &halved, spec.method, &options)?;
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
        let modal = ResponseAnalysis::with_options(
            &p,
            &spec.road,
            &spec.band,
            Method::Modal,
            &Options { damped_modes: true, seat: spec.seat },
        )?;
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
    /// The Sobol result's notes ([`SobolResult::warnings`]; not written when empty).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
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
            warnings: sobol.warnings,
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

// ---- a results document read back, and two runs compared ------------------------------

/// `e` with its field under `prefix` (`config.parameters.ms.cov`; `config` for the document itself).
pub(crate) fn under(prefix: &str, e: Error) -> Error {
    let path = |f: &str| if f.is_empty() || f == "." { prefix.to_string() } else { format!("{prefix}.{f}") };
    match e {
        Error::Invalid { field, value, rule, check } => Error::Invalid { field: path(&field), value, rule, check },
        Error::Parse { field, message, check } => Error::Parse { field: path(&field), message, check },
        other => other,
    }
}

impl RunOutput {
    /// A results document read back: what `halfcar run` prints, the page's
    /// "Results JSON", or the run embedded in a report. Read strictly (the
    /// shape of [`RunOutput`], every field required, no unknown field), then
    /// checked against its own config, so that numbers which do not belong
    /// to it do not pass silently:
    ///
    /// - `version` is this build's (another version may give other numbers:
    ///   its config can be re-run, its results are not restored);
    /// - `config` is a valid config;
    /// - `samples` and `seed` are the config's (a complete run), and
    ///   `quantile_samples` is min(N, [`crate::montecarlo::KEEP_CAP`]);
    /// - `outputs` has exactly the outputs of the config's method, and
    ///   `redraws` exactly the twelve parameters;
    /// - every output's statistics are consistent with one another: finite,
    ///   std ≥ 0, min ≤ 5 % ≤ 50 % ≤ 95 % ≤ max, the mean within [min, max],
    ///   `cov` = std/|mean| and `se_mean` = std/√N exactly as the core
    ///   computes them, `se_std` present exactly when N ≥ 4 and std > 0;
    /// - the r.m.s.: its extremes and quantiles the square roots of the mean
    ///   square's, mean(r.m.s.)² + its population variance the mean square's mean;
    /// - `target` and `exceedance` against the config ([`check_target`], [`check_exceedance`]);
    /// - the counters: `quadrature_fallbacks`, `modal_coupled` ≤ N, `redraws`
    ///   within what each parameter's draw can give ([`check_counts`]);
    /// - `comfort`: the published bands, shares that are counts of the kept
    ///   samples and fit the bands' overlaps, the verdict one its shares give
    ///   ([`check_comfort`]).
    ///
    /// What cannot be checked without the samples: that the moments are
    /// those of this config's draws (only a re-run shows that), and where
    /// the bands overlap, which of the verdicts the shares allow is the one.
    pub fn from_document(doc: serde_json::Value) -> Result<RunOutput> {
        let serde_json::Value::Object(mut map) = doc else {
            return Err(Error::parse(".", "a results document is a JSON object"));
        };
        let version =
            map.remove("version").ok_or_else(|| Error::parse(".", "not a results document (no `version`)"))?;
        match version.as_str() {
            Some(v) if v == crate::VERSION => {}
            Some(v) => {
                return Err(Error::invalid(
                    "version",
                    v,
                    format!(
                        "results written by halfcar {v} are not restored by halfcar {}: re-run its config",
                        crate::VERSION
                    ),
                ))
            }
            None => return Err(Error::parse("version", "expected the version as a string")),
        }
        let config =
            map.remove("config").ok_or_else(|| Error::parse(".", "a results document without its `config`"))?;
        let spec = Config::from_value(config).and_then(|c| c.to_spec()).map_err(|e| under("config", e))?;
        // The warnings follow from the config: read back, they are made again.
        if let Some(w) = map.remove("warnings") {
            if !w.is_array() {
                return Err(Error::parse("warnings", "expected a list of texts"));
            }
        }
        let summary: RunSummary = serde_path_to_error::deserialize(serde_json::Value::Object(map))
            .map_err(|e| Error::parse(e.path().to_string(), e.into_inner().to_string().replace('\n', " ")))?;
        check_summary(&spec, &summary)?;
        Ok(RunOutput::new(&spec, summary))
    }
}

/// The checks of [`RunOutput::from_document`] on a summary and its run.
fn check_summary(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    use crate::error::Num;
    check_target(spec, s)?;
    check_stopped(spec, s)?;
    if spec.target.is_none() && s.stopped.is_none() && s.samples != spec.samples {
        return Err(Error::invalid(
            "samples",
            s.samples,
            format!("must be the config's N = {} (only a complete run's results are restored)", spec.samples),
        ));
    }
    if s.seed != spec.seed {
        return Err(Error::invalid("seed", s.seed, format!("must be the config's seed {}", spec.seed)));
    }
    let kept = (s.samples as usize).min(crate::montecarlo::KEEP_CAP) as u64;
    if s.quantile_samples != kept {
        return Err(Error::invalid(
            "quantile_samples",
            s.quantile_samples,
            format!("must be {kept} for N = {}", s.samples),
        ));
    }
    let want: Vec<String> = crate::montecarlo::outputs(spec.method).into_iter().map(|o| o.key).collect();
    let missing: Vec<&str> = want.iter().filter(|k| !s.outputs.contains_key(*k)).map(String::as_str).collect();
    if !missing.is_empty() {
        return Err(Error::invalid(
            "outputs",
            missing.join(", "),
            format!("missing: the {} method has these outputs", spec.method.name()),
        ));
    }
    let extra: Vec<&str> = s.outputs.keys().filter(|k| !want.contains(k)).map(String::as_str).collect();
    if !extra.is_empty() {
        return Err(Error::invalid(
            "outputs",
            extra.join(", "),
            format!("not outputs of the {} method", spec.method.name()),
        ));
    }
    if !s
        .redraws
        .keys()
        .map(String::as_str)
        .eq(Param::ALL.iter().map(|p| p.key()).collect::<std::collections::BTreeSet<_>>())
    {
        return Err(Error::invalid(
            "redraws",
            s.redraws.keys().cloned().collect::<Vec<_>>().join(", "),
            "must name the twelve parameters",
        ));
    }
    let n = s.samples;
    for (key, o) in &s.outputs {
        check_stats(&format!("outputs.{key}"), o, n, spec.sampling == Scheme::Random)?;
    }
    let responses: Vec<&str> = Response::ALL.iter().map(|r| r.info().key).collect();
    if !s.rms.keys().map(String::as_str).eq(responses.iter().copied().collect::<std::collections::BTreeSet<_>>()) {
        return Err(Error::invalid(
            "rms",
            s.rms.keys().cloned().collect::<Vec<_>>().join(", "),
            format!("must name the {N_RESPONSES} mean-square outputs"),
        ));
    }
    check_exceedance(spec, s)?;
    check_counts(spec, s)?;
    check_comfort(spec, s)?;
    for (key, r) in &s.rms {
        check_stats(&format!("rms.{key}"), r, n, spec.sampling == Scheme::Random)?;
        // √ is increasing and correctly rounded: the extremes and quantiles of
        // the r.m.s. are the square roots of the mean square's, to the bit.
        let ms = &s.outputs[key];
        // rms² is the mean square: mean(rms)² + the population variance of rms = mean(mean square).
        let second = r.mean * r.mean + r.std * r.std * (n as f64 - 1.0) / n as f64;
        if (second - ms.mean).abs() > 1e-9 * ms.mean.abs() {
            return Err(Error::invalid(
                format!("rms.{key}.mean"),
                Num(r.mean),
                format!(
                    "with rms.{key}.std, must give mean(r.m.s.²) = outputs.{key}.mean = {} (got {})",
                    Num(ms.mean),
                    Num(second)
                ),
            ));
        }
        for (stat, got, of) in [
            ("min", r.min, ms.min),
            ("max", r.max, ms.max),
            ("p05", r.p05, ms.p05),
            ("p50", r.p50, ms.p50),
            ("p95", r.p95, ms.p95),
        ] {
            if got != of.max(0.0).sqrt() {
                return Err(Error::invalid(
                    format!("rms.{key}.{stat}"),
                    Num(got),
                    format!("must be the square root of outputs.{key}.{stat} = {}", Num(of)),
                ));
            }
        }
    }
    Ok(())
}

/// The counters of a results document: fallbacks and coupled samples at
/// most N, each parameter's redraws at most what its draw can give
/// ([`crate::montecarlo::Uncertainty::max_redraws`]: 0 but for a normal
/// parameter with a CoV > 0 under the paper's draw).
fn check_counts(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    for (field, k) in [("quadrature_fallbacks", s.quadrature_fallbacks), ("modal_coupled", s.modal_coupled)] {
        if k > s.samples {
            return Err(Error::invalid(field, k, format!("counts samples: at most N = {}", s.samples)));
        }
    }
    for p in Param::ALL {
        let (r, most) = (s.redraws[p.key()], spec.uncertainty.max_redraws(p, spec.sampling, s.samples));
        if r > most {
            return Err(Error::invalid(
                format!("redraws.{}", p.key()),
                r,
                if most == 0 {
                    "must be 0: only a normal parameter with a CoV > 0 under random sampling (the paper's draw) is redrawn"
                        .to_string()
                } else {
                    format!("must be at most {most} for N = {}", s.samples)
                },
            ));
        }
    }
    Ok(())
}

/// A results document's comfort against what its shares allow: the one
/// entry `ride_av` (once a sample is kept), ISO 2631-1's six bands as
/// published ([`crate::ride::COMFORT_SCALE`]), each share a count of the
/// `quantile_samples` kept (k/n exactly), the shares adding up to at least 1
/// (the bands cover every a_v) within what the overlaps allow, and the
/// verdict one that [`crate::ride::verdict`] gives for some a_v consistent
/// with the shares. The bands overlap, so the counts below each upper limit
/// are known exactly only for the two mildest; for the others the verdict is
/// checked against their range.
fn check_comfort(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    use crate::ride::{verdict_words, COMFORT_SCALE};
    let n = s.quantile_samples;
    if n == 0 && s.comfort.is_empty() {
        return Ok(());
    }
    let Some(c) = s.comfort.get("ride_av").filter(|_| s.comfort.len() == 1) else {
        return Err(Error::invalid(
            "comfort",
            s.comfort.keys().cloned().collect::<Vec<_>>().join(", "),
            "must be the comfort of ride_av alone",
        ));
    };
    let scale_ok = c.bands.len() == COMFORT_SCALE.len()
        && c.bands.iter().zip(COMFORT_SCALE).all(|(b, r)| {
            b.reaction == r.words && b.lo == r.lo_m_s2 && b.hi == r.hi_m_s2.is_finite().then_some(r.hi_m_s2)
        });
    if !scale_ok {
        return Err(Error::invalid(
            "comfort.ride_av.bands",
            "(changed)",
            "must be ISO 2631-1's six reactions with their published limits",
        ));
    }
    let mut b = [0u64; 6];
    for (k, band) in c.bands.iter().enumerate() {
        let count = (band.share * n as f64).round();
        if !(band.share >= 0.0 && band.share <= 1.0) || count / n as f64 != band.share {
            return Err(Error::invalid(
                format!("comfort.ride_av.bands[{k}].share"),
                crate::error::Num(band.share),
                format!("must be a share in [0, 1] of the {n} kept samples (a count / {n})"),
            ));
        }
        b[k] = count as u64;
    }
    // Elementary intervals between the limits; a = I3, b = I5, c = I7, d = I9 (the overlaps)
    // with a + b + c + d = S = Σ shares·n − n; x1 = a, x2 = a + b, x3 = a + b + c.
    let sum: u64 = b.iter().sum();
    let inconsistent = || {
        Err(Error::invalid(
            "comfort.ride_av.bands",
            c.bands.iter().map(|x| crate::error::Num(x.share).to_string()).collect::<Vec<_>>().join(", "),
            "the shares must fit bands that overlap as published: every a_v in at least one band, \
             in two only where two bands overlap",
        ))
    };
    if sum < n {
        return inconsistent();
    }
    let overlap = sum - n;
    if overlap > b[1] + b[3] + b[5] || overlap > b[2] + b[4] {
        return inconsistent();
    }
    let range = |lo: u64, hi: u64| (lo <= hi).then_some((lo, hi));
    let (Some(x1), Some(x2), Some(x3)) = (
        range(0, b[1].min(b[2]).min(overlap)),
        range(overlap.saturating_sub(b[4]), b[2].min(overlap)),
        range(overlap.saturating_sub(b[5]), overlap),
    ) else {
        return inconsistent();
    };
    let prefix = |k: usize| b[..k].iter().sum::<u64>();
    let below_hi = [
        (b[0], b[0]),
        (prefix(2), prefix(2)),
        (prefix(3) - x1.1.min(prefix(3)), prefix(3).saturating_sub(x1.0)),
        (prefix(4) - x2.1.min(prefix(4)), prefix(4).saturating_sub(x2.0)),
        (prefix(5) - x3.1.min(prefix(5)), prefix(5).saturating_sub(x3.0)),
    ];
    let reach = |v: u64| v as f64 >= 0.95 * n as f64;
    let road = crate::ride::road_words(&spec.road);
    let mut verdicts = Vec::new();
    let mut earlier_below = true;
    for (k, &(lo, hi)) in below_hi.iter().enumerate() {
        if earlier_below && reach(hi) {
            let first = (lo..=hi).find(|&v| reach(v)).unwrap_or(hi);
            verdicts.extend(((100 * first) / n..=(100 * hi) / n).map(|pct| verdict_words(Some(k), pct, &road)));
        }
        earlier_below &= !reach(lo);
    }
    if earlier_below {
        verdicts.push(verdict_words(None, ((100 * b[5]) / n).max(1), &road));
    }
    if !verdicts.contains(&c.verdict) {
        return Err(Error::invalid(
            "comfort.ride_av.verdict",
            &c.verdict,
            format!("must be the verdict of its shares: {}", verdicts.join(" or ")),
        ));
    }
    Ok(())
}

/// A results document's `stopped` against its run: a run stops after whole
/// batches (at least one) below the config's N, at a sample of the next
/// batch, and not after its target was met (the run would have ended there).
fn check_stopped(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    let Some(st) = &s.stopped else { return Ok(()) };
    let batch = crate::montecarlo::BATCH_SIZE as u64;
    if s.samples < batch || !s.samples.is_multiple_of(batch) || s.samples >= spec.samples {
        return Err(Error::invalid(
            "samples",
            s.samples,
            format!(
                "a run that stopped keeps a whole number of batches of {batch}, at least one, below the config's N = {}",
                spec.samples
            ),
        ));
    }
    if !(s.samples..(s.samples + batch).min(spec.samples)).contains(&st.sample) {
        return Err(Error::invalid(
            "stopped.sample",
            st.sample,
            format!("must be in the batch after the {} samples kept", s.samples),
        ));
    }
    if st.reason.trim().is_empty() {
        return Err(Error::invalid("stopped.reason", "(empty)", "must say why the run stopped"));
    }
    if s.target.as_ref().is_some_and(|t| t.met) {
        return Err(Error::invalid(
            "stopped",
            "(given)",
            "a run whose target was met ended there, not at a later sample",
        ));
    }
    Ok(())
}

/// A results document's `target` against its config's: there exactly when the
/// config has one, the same target, its `samples` the document's, N below the
/// maximum only where the target was met (and then after whole batches), `met`
/// exactly when se/|estimate| ≤ `relative_se`, and for the mean and the std
/// the summary's own estimate and standard error.
fn check_target(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    use crate::convergence::Statistic;
    use crate::error::Num;
    let (t, o) = match (&spec.target, &s.target) {
        (None, None) => return Ok(()),
        (None, Some(_)) => return Err(Error::invalid("target", "(given)", "the config has no target")),
        (Some(_), None) => {
            return Err(Error::invalid("target", "(missing)", "the config has a target: its outcome is missing"))
        }
        (Some(t), Some(o)) => (t, o),
    };
    if o.output != t.output || o.statistic != t.statistic || o.relative_se != t.relative_se {
        return Err(Error::invalid(
            "target",
            format!("{} {} {}", o.output, o.statistic.name(), Num(o.relative_se)),
            format!("must be the config's target ({} {} {})", t.output, t.statistic.name(), Num(t.relative_se)),
        ));
    }
    if o.samples != s.samples {
        return Err(Error::invalid(
            "target.samples",
            o.samples,
            format!("must be the document's samples, {}", s.samples),
        ));
    }
    let whole = s.samples >= 1
        && s.samples <= spec.samples
        && (s.samples == spec.samples || s.samples.is_multiple_of(crate::montecarlo::BATCH_SIZE as u64));
    if (!o.met && s.stopped.is_none() && s.samples != spec.samples) || !whole {
        return Err(Error::invalid(
            "samples",
            s.samples,
            format!(
                "must be the config's N = {} or, where the target was met, a whole number of batches of {} below it",
                spec.samples,
                crate::montecarlo::BATCH_SIZE
            ),
        ));
    }
    let met = matches!((o.estimate, o.se), (Some(x), Some(se)) if x != 0.0 && se / x.abs() <= t.relative_se);
    if o.met != met || o.estimate.is_some_and(|x| !x.is_finite()) || o.se.is_some_and(|x| !(x.is_finite() && x >= 0.0))
    {
        return Err(Error::invalid("target.met", o.met, "must say whether se/|estimate| ≤ relative_se"));
    }
    let summary = s
        .outputs
        .get(&t.output)
        .or_else(|| Response::ALL.iter().find(|r| r.info().rms_key == t.output).and_then(|r| s.rms.get(r.info().key)));
    let own = summary.map(|m| match t.statistic {
        Statistic::Mean => (Some(m.mean), m.se_mean),
        Statistic::Std => (Some(m.std), m.se_std),
        Statistic::P95 => (Some(m.p95), o.se),
    });
    if own.is_some_and(|(x, se)| (x, se) != (o.estimate, o.se)) {
        return Err(Error::invalid(
            "target.estimate",
            opt_num(o.estimate),
            format!("must be the summary's {} of {} and its standard error", t.statistic.name(), t.output),
        ));
    }
    Ok(())
}

/// A results document's `exceedance` against its config's `limits`: the same
/// names and thresholds, k ≤ N, the probability k/N and Wilson's interval of
/// (k, N) as the core computes them (null for LHS and Sobol' designs).
fn check_exceedance(spec: &RunSpec, s: &RunSummary) -> Result<()> {
    use crate::error::Num;
    if !s.exceedance.keys().eq(spec.limits.keys()) {
        return Err(Error::invalid(
            "exceedance",
            s.exceedance.keys().cloned().collect::<Vec<_>>().join(", "),
            format!("must name the config's limits ({})", spec.limits.keys().cloned().collect::<Vec<_>>().join(", ")),
        ));
    }
    for (key, e) in &s.exceedance {
        let field = |f: &str| format!("exceedance.{key}.{f}");
        if e.threshold != spec.limits[key] {
            return Err(Error::invalid(field("threshold"), Num(e.threshold), "must be the config's limit"));
        }
        if e.count > s.samples {
            return Err(Error::invalid(field("count"), e.count, format!("must be at most N = {}", s.samples)));
        }
        let independent = spec.sampling == Scheme::Random;
        if crate::convergence::Exceedance::new(e.threshold, e.count, s.samples, independent).as_ref() != Some(e) {
            return Err(Error::invalid(
                field("probability"),
                Num(e.probability),
                if independent {
                    "must be count/N with Wilson's 95 % interval of (count, N)"
                } else {
                    "must be count/N, its interval null (not available for an LHS or Sobol' design)"
                },
            ));
        }
    }
    Ok(())
}

/// The statistics of one output (or one r.m.s.) of `n` samples, consistent
/// with each other; `prefix` names them (`outputs.body`).
/// `independent`: random sampling (the standard errors are then s/√N and the
/// delta method's; for LHS and Sobol' they must be null).
fn check_stats(prefix: &str, o: &crate::stats::Summary, n: u64, independent: bool) -> Result<()> {
    use crate::error::Num;
    let field = |stat: &str| format!("{prefix}.{stat}");
    let values = [
        ("mean", o.mean),
        ("std", o.std),
        ("min", o.min),
        ("max", o.max),
        ("p05", o.p05),
        ("p50", o.p50),
        ("p95", o.p95),
    ];
    if let Some((stat, x)) = values.iter().find(|(_, x)| !x.is_finite()) {
        return Err(Error::invalid(field(stat), Num(*x), "must be a finite number"));
    }
    if o.std < 0.0 || (n < 2 && o.std != 0.0) {
        return Err(Error::invalid(field("std"), Num(o.std), "must be ≥ 0 (and 0 for N = 1)"));
    }
    if !(o.min <= o.p05 && o.p05 <= o.p50 && o.p50 <= o.p95 && o.p95 <= o.max) {
        return Err(Error::invalid(
            field("p05"),
            format!(
                "min {}, 5 % {}, 50 % {}, 95 % {}, max {}",
                Num(o.min),
                Num(o.p05),
                Num(o.p50),
                Num(o.p95),
                Num(o.max)
            ),
            "must be in ascending order",
        ));
    }
    // The mean of equal values may differ from them in the last digit.
    let slack = 1e-12 * o.min.abs().max(o.max.abs());
    if o.mean < o.min - slack || o.mean > o.max + slack {
        return Err(Error::invalid(
            field("mean"),
            Num(o.mean),
            format!("must lie within [min, max] = [{}, {}]", Num(o.min), Num(o.max)),
        ));
    }
    let cov = (o.mean != 0.0).then(|| o.std / o.mean.abs());
    if o.cov != cov {
        return Err(Error::invalid(field("cov"), opt_num(o.cov), "must be std/|mean| of this output"));
    }
    if !independent {
        if o.se_mean.is_some() || o.se_std.is_some() {
            let (stat, x) = if o.se_mean.is_some() { ("se_mean", o.se_mean) } else { ("se_std", o.se_std) };
            return Err(Error::invalid(
                field(stat),
                opt_num(x),
                "must be null: not available for an LHS or Sobol' design",
            ));
        }
        return Ok(());
    }
    let se_mean = (n >= 2).then(|| o.std / (n as f64).sqrt());
    if o.se_mean != se_mean {
        return Err(Error::invalid(field("se_mean"), opt_num(o.se_mean), format!("must be std/√N with N = {n}")));
    }
    let se_std_expected = n >= 4 && o.std > 0.0;
    match o.se_std {
        Some(x) if se_std_expected && x.is_finite() && x >= 0.0 => {}
        None if !se_std_expected => {}
        other => {
            return Err(Error::invalid(
                field("se_std"),
                opt_num(other),
                "must be a number ≥ 0 exactly when N ≥ 4 and std > 0 (else null)",
            ))
        }
    }
    Ok(())
}

fn opt_num(x: Option<f64>) -> String {
    x.map_or_else(|| "null".to_string(), |v| crate::error::Num(v).to_string())
}

/// One statistic of one output in two runs: the difference `current −
/// baseline`, the same relative to |baseline| in per cent, the ratio, and
/// where both runs give a standard error for it (mean, std) the standard
/// error of the difference √(se_b² + se_c²) (independent runs) and the
/// difference in those standard errors, `z = Δ/√(se_b² + se_c²)`: |z| above
/// about 2 is unlikely to be sampling noise alone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StatComparison {
    /// The baseline's value.
    pub baseline: f64,
    /// The current run's value.
    pub current: f64,
    /// `current − baseline`.
    pub difference: f64,
    /// `100·(current − baseline)/|baseline|` (None when the baseline is 0).
    pub percent: Option<f64>,
    /// `current/baseline` (None when the baseline is 0).
    pub ratio: Option<f64>,
    /// √(se_b² + se_c²) (None where either run has no standard error for this statistic).
    pub se: Option<f64>,
    /// `difference/se` (None without `se`, or when it is 0).
    pub z: Option<f64>,
}

impl StatComparison {
    /// `baseline` and `current` with their standard errors, if any.
    pub fn new(baseline: f64, current: f64, se_baseline: Option<f64>, se_current: Option<f64>) -> Self {
        let difference = current - baseline;
        let nonzero = baseline != 0.0;
        let se = se_baseline.zip(se_current).map(|(a, b)| (a * a + b * b).sqrt());
        StatComparison {
            baseline,
            current,
            difference,
            percent: nonzero.then(|| 100.0 * difference / baseline.abs()),
            ratio: nonzero.then(|| current / baseline),
            se,
            z: se.filter(|s| *s > 0.0).map(|s| difference / s),
        }
    }
}

/// Statistics compared per output, in the order of a summary's columns.
pub const COMPARED_STATS: [&str; 6] = ["mean", "std", "cov", "p05", "p50", "p95"];

/// Two runs side by side (`compareRuns` on the page): the inputs that
/// differ and, for every output both runs have, each statistic of
/// [`COMPARED_STATS`] compared ([`StatComparison`]; `cov` only where both
/// runs have one; only the mean and std have standard errors).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Inputs that differ ([`changed_inputs`]).
    pub changed: Vec<ChangedInput>,
    /// Whether sample i of both runs takes the same random numbers
    /// ([`crate::montecarlo::common_random_numbers`]): their differences are
    /// then correlated, and Δ/√(se_b² + se²) understates how clear they are.
    pub common_random_numbers: bool,
    /// Output key → statistic → comparison; the r.m.s. of each mean square
    /// under its r.m.s. key (`body_rms`, …, `ride_av`).
    pub outputs: BTreeMap<String, BTreeMap<&'static str, StatComparison>>,
    /// Outputs of the baseline only (e.g. the exact method's damped modes).
    pub only_baseline: Vec<String>,
    /// Outputs of the current run only.
    pub only_current: Vec<String>,
}

impl Comparison {
    /// Compare `current` with `baseline`.
    pub fn new(baseline: &RunOutput, current: &RunOutput) -> Result<Self> {
        let (a, b) = (baseline.config.to_spec()?, current.config.to_spec()?);
        let (sa, sb) = (&baseline.summary.outputs, &current.summary.outputs);
        // The r.m.s. of each mean square beside the outputs, under its r.m.s. key (`body_rms`, `ride_av`).
        let rms_keyed = |r: &RunOutput| -> BTreeMap<String, Summary> {
            Response::ALL
                .iter()
                .filter_map(|q| r.summary.rms.get(q.info().key).map(|v| (q.info().rms_key.to_string(), v.clone())))
                .collect()
        };
        let (ra, rb) = (rms_keyed(baseline), rms_keyed(current));
        let mut outputs = BTreeMap::new();
        for (key, x) in sa.iter().chain(&ra) {
            let Some(y) = sb.get(key).or_else(|| rb.get(key)) else { continue };
            let mut stats = BTreeMap::new();
            stats.insert("mean", StatComparison::new(x.mean, y.mean, x.se_mean, y.se_mean));
            stats.insert("std", StatComparison::new(x.std, y.std, x.se_std, y.se_std));
            if let (Some(cx), Some(cy)) = (x.cov, y.cov) {
                stats.insert("cov", StatComparison::new(cx, cy, None, None));
            }
            stats.insert("p05", StatComparison::new(x.p05, y.p05, None, None));
            stats.insert("p50", StatComparison::new(x.p50, y.p50, None, None));
            stats.insert("p95", StatComparison::new(x.p95, y.p95, None, None));
            outputs.insert(key.clone(), stats);
        }
        Ok(Comparison {
            changed: changed_inputs(&a, &b),
            common_random_numbers: crate::montecarlo::common_random_numbers(
                (&a, &baseline.summary),
                (&b, &current.summary),
            ),
            outputs,
            only_baseline: sa.keys().filter(|k| !sb.contains_key(*k)).cloned().collect(),
            only_current: sb.keys().filter(|k| !sa.contains_key(*k)).cloned().collect(),
        })
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::stats::Summary;

    fn spec(text: &str) -> RunSpec {
        Config::from_json(text).unwrap().to_spec().unwrap()
    }

    fn run(text: &str) -> RunOutput {
        let s = spec(text);
        let acc = s.run(1).unwrap();
        RunOutput::new(&s, acc.summary(s.seed))
    }

    fn doc(r: &RunOutput) -> serde_json::Value {
        serde_json::to_value(r).unwrap()
    }

    /// The ride inputs are compared as inputs: a class by its name, the rear
    /// input and the seat; the r.m.s. values (a_v among them) as outputs.
    #[test]
    fn ride_inputs_and_rms_are_compared() {
        let fields = |a: &str, b: &str| -> Vec<String> {
            changed_inputs(&spec(a), &spec(b)).into_iter().map(|c| c.field).collect()
        };
        assert_eq!(fields(r#"{"road":{"class":"C"}}"#, r#"{"road":{"class":"D"}}"#), ["road.class"]);
        assert_eq!(fields(r#"{"road":{"class":"C"}}"#, r#"{"road":{"a_b":1e-5}}"#), ["road.a_b", "road.class"]);
        assert_eq!(
            fields(r#"{"seat":{"x":0.3}}"#, r#"{"road":{"rear_input":"delayed"}}"#),
            ["road.rear_input", "seat.x"]
        );
        assert!(fields(r#"{"road":{"class":"B"}}"#, r#"{"road":{"class":"B"}}"#).is_empty());
        let a = run(r#"{"parameters":{"ms":{"cov":0.1}},"samples":40}"#);
        let b = run(r#"{"parameters":{"ms":{"cov":0.1}},"seat":{"x":1.0},"samples":40}"#);
        let c = Comparison::new(&a, &b).unwrap();
        let av = &c.outputs["ride_av"]["mean"];
        assert_eq!((av.baseline, av.current), (a.summary.rms["ride_av_sq"].mean, b.summary.rms["ride_av_sq"].mean));
        assert!(c.outputs.contains_key("body_rms") && c.outputs.contains_key("ride_av_sq"));
        assert_eq!(c.changed.iter().map(|x| x.field.as_str()).collect::<Vec<_>>(), ["seat.x"]);
    }

    #[test]
    fn a_results_document_reads_back_to_the_same_run() {
        for text in [
            r#"{"parameters":{"ms":{"cov":0.1},"cs2":{"cov":0.2}},"samples":1500,"seed":4}"#,
            r#"{"parameters":{"kt1":{"cov":0.1}},"method":"exact","samples":5,"seed":2}"#,
            r#"{"samples":3}"#,
            r#"{"samples":1}"#,
            // Comfort spread over the overlapping bands, redraws, designs: all read back.
            r#"{"parameters":{"ms":{"cov":0.3},"ks1":{"cov":0.3},"cs1":{"cov":0.3}},"road":{"class":"E","speed":30},"samples":800,"seed":5}"#,
            r#"{"parameters":{"ms":{"cov":0.5}},"road":{"class":"D"},"samples":400}"#,
            r#"{"parameters":{"ks2":{"cov":0.4}},"road":{"class":"F"},"samples":300}"#,
            r#"{"road":{"class":"H"},"samples":50}"#,
            r#"{"parameters":{"ms":{"cov":0.2}},"sampling":"lhs","road":{"class":"E"},"samples":100}"#,
        ] {
            let r = run(text);
            let json = serde_json::to_string_pretty(&r).unwrap();
            let back = RunOutput::from_document(crate::config::text::parse_json(&json).unwrap()).unwrap();
            assert_eq!(back, r, "{text}");
        }
    }

    /// A document with one field changed by `edit`: the error's field and a piece of its rule.
    fn refused(r: &RunOutput, edit: impl FnOnce(&mut serde_json::Value)) -> Error {
        let mut v = doc(r);
        edit(&mut v);
        RunOutput::from_document(v).unwrap_err()
    }

    #[test]
    fn numbers_that_do_not_belong_to_the_config_are_refused() {
        let r = run(r#"{"parameters":{"ms":{"cov":0.1}},"samples":600,"seed":4}"#);
        type Edit = Box<dyn FnOnce(&mut serde_json::Value)>;
        let cases: Vec<(Edit, &str, &str)> = vec![
            (Box::new(|v| v["version"] = "0.0.1".into()), "version", "not restored"),
            (Box::new(|v| v["samples"] = 500.into()), "samples", "complete run"),
            (Box::new(|v| v["seed"] = 5.into()), "seed", "config's seed"),
            (Box::new(|v| v["config"]["samples"] = 700.into()), "samples", "N = 700"),
            (Box::new(|v| v["config"]["parameters"]["ms"]["cov"] = 2.0.into()), "config.parameters.ms.cov", "[0, 1)"),
            (Box::new(|v| v["quantile_samples"] = 10.into()), "quantile_samples", "600"),
            (
                Box::new(|v| {
                    v["outputs"].as_object_mut().unwrap().remove("body");
                }),
                "outputs",
                "missing",
            ),
            (
                Box::new(|v| v["outputs"]["omega_damped_1"] = v["outputs"]["body"].clone()),
                "outputs",
                "not outputs of the modal",
            ),
            (Box::new(|v| v["config"]["method"] = "exact".into()), "outputs", "missing"),
            (Box::new(|v| v["outputs"]["body"]["mean"] = (-1.0).into()), "outputs.body.mean", "[min, max]"),
            (Box::new(|v| v["outputs"]["body"]["p95"] = 1.0.into()), "outputs.body.p05", "ascending"),
            (Box::new(|v| v["outputs"]["body"]["std"] = 1.0.into()), "outputs.body.cov", "std/|mean|"),
            (Box::new(|v| v["outputs"]["body"]["se_mean"] = 1.0.into()), "outputs.body.se_mean", "√N"),
            (Box::new(|v| v["outputs"]["body"]["se_std"] = serde_json::Value::Null), "outputs.body.se_std", "N ≥ 4"),
            (Box::new(|v| v["outputs"]["body"]["extra"] = 1.into()), "outputs.body.extra", "unknown field"),
            (Box::new(|v| v["extra"] = 1.into()), "extra", "unknown field"),
            (
                Box::new(|v| {
                    v.as_object_mut().unwrap().remove("redraws");
                }),
                ".",
                "missing field `redraws`",
            ),
            (Box::new(|v| v["outputs"]["body"]["mean"] = "abc".into()), "outputs.body.mean", "invalid type"),
            (
                Box::new(|v| {
                    v["redraws"].as_object_mut().unwrap().remove("ms");
                }),
                "redraws",
                "twelve",
            ),
            (
                Box::new(|v| {
                    v["rms"].as_object_mut().unwrap().remove("pitch");
                }),
                "rms",
                "16 mean-square",
            ),
            (
                Box::new(|v| {
                    v["rms"]["body"]["p50"] = (v["rms"]["body"]["p50"].as_f64().unwrap() * (1.0 + 1e-12)).into()
                }),
                "rms.body.p50",
                "square root",
            ),
            (Box::new(|v| v["rms"]["body"]["std"] = 1.0.into()), "rms.body.cov", "std/|mean|"),
            (
                Box::new(|v| {
                    let m = v["rms"]["body"]["mean"].as_f64().unwrap() * 1.001;
                    v["rms"]["body"]["mean"] = m.into();
                    v["rms"]["body"]["cov"] = (v["rms"]["body"]["std"].as_f64().unwrap() / m).into();
                }),
                "rms.body.mean",
                "mean(r.m.s.²)",
            ),
            (Box::new(|v| v["modal_coupled"] = 1_000_000_000u64.into()), "modal_coupled", "at most N = 600"),
            (Box::new(|v| v["quadrature_fallbacks"] = 601.into()), "quadrature_fallbacks", "at most N = 600"),
            (Box::new(|v| v["redraws"]["ks1"] = 1.into()), "redraws.ks1", "must be 0"),
            (Box::new(|v| v["redraws"]["ms"] = 6_000_001.into()), "redraws.ms", "at most 6000000 for N = 600"),
            (
                Box::new(|v| v["comfort"]["ride_av"]["bands"][0]["share"] = 7.5.into()),
                "comfort.ride_av.bands[0].share",
                "[0, 1]",
            ),
            (
                Box::new(|v| v["comfort"]["ride_av"]["bands"][0]["share"] = (1.0 / 7.0).into()),
                "comfort.ride_av.bands[0].share",
                "a count / 600",
            ),
            (
                Box::new(|v| v["comfort"]["ride_av"]["bands"][5]["share"] = 0.5.into()),
                "comfort.ride_av.bands",
                "overlap as published",
            ),
            (
                Box::new(|v| v["comfort"]["ride_av"]["bands"][1]["reaction"] = "fine".into()),
                "comfort.ride_av.bands",
                "six reactions",
            ),
            (
                Box::new(|v| {
                    let t = v["comfort"]["ride_av"]["verdict"]
                        .as_str()
                        .unwrap()
                        .replace("“uncomfortable” or better", "“not uncomfortable”");
                    v["comfort"]["ride_av"]["verdict"] = t.into()
                }),
                "comfort.ride_av.verdict",
                "verdict of its shares",
            ),
            (
                Box::new(|v| {
                    let t = v["comfort"]["ride_av"]["verdict"].as_str().unwrap().replace("100 %", "50 %");
                    v["comfort"]["ride_av"]["verdict"] = t.into()
                }),
                "comfort.ride_av.verdict",
                "verdict of its shares",
            ),
            (
                Box::new(|v| {
                    v["comfort"].as_object_mut().unwrap().remove("ride_av");
                }),
                "comfort",
                "ride_av alone",
            ),
        ];
        for (edit, field, rule) in cases {
            let e = refused(&r, edit);
            assert!(e.field() == field && e.to_string().contains(rule), "{field}: {e}");
        }
        assert!(RunOutput::from_document(serde_json::json!([1])).is_err());
        assert!(RunOutput::from_document(serde_json::json!({"config": {}}))
            .unwrap_err()
            .to_string()
            .contains("version"));
    }

    /// The common-random-numbers rule against the draws themselves: where it
    /// holds and the input models are the same, sample i is the same vehicle
    /// in both runs; where it fails, the vehicles differ.
    #[test]
    fn common_random_numbers_only_where_the_draws_are_the_same() {
        let vehicles = |text: &str, n: u64| -> Vec<crate::params::ParamValues> {
            let s = spec(text);
            let sampler = s.sampler();
            (0..n).map(|i| sampler.draw(i).unwrap().0).collect()
        };
        let crn = |a: &str, b: &str| {
            let (x, y) = (run(a), run(b));
            crate::montecarlo::common_random_numbers(
                (&x.config.to_spec().unwrap(), &x.summary),
                (&y.config.to_spec().unwrap(), &y.summary),
            )
        };
        let m = r#""parameters":{"ms":{"cov":0.1},"ks2":{"cov":0.1}}"#;
        for (a, b, n, same) in [
            // The same seed and scheme; another N (random, Sobol'): the first samples shared.
            (format!("{{{m},\"samples\":40}}"), format!("{{{m},\"samples\":40}}"), 40, true),
            (format!("{{{m},\"samples\":40}}"), format!("{{{m},\"samples\":20}}"), 20, true),
            (
                format!("{{{m},\"sampling\":\"sobol\",\"samples\":64}}"),
                format!("{{{m},\"sampling\":\"sobol\",\"samples\":32}}"),
                32,
                true,
            ),
            (
                format!("{{{m},\"sampling\":\"lhs\",\"samples\":64}}"),
                format!("{{{m},\"sampling\":\"lhs\",\"samples\":64}}"),
                64,
                true,
            ),
            // Another scheme, another LHS N, another seed: other numbers.
            (format!("{{{m},\"samples\":64}}"), format!("{{{m},\"sampling\":\"sobol\",\"samples\":64}}"), 64, false),
            (
                format!("{{{m},\"sampling\":\"lhs\",\"samples\":64}}"),
                format!("{{{m},\"sampling\":\"lhs\",\"samples\":32}}"),
                32,
                false,
            ),
            (format!("{{{m},\"samples\":40}}"), format!("{{{m},\"samples\":40,\"seed\":2}}"), 40, false),
        ] {
            assert_eq!(crn(&a, &b), same, "{a} vs {b}");
            assert_eq!(crn(&b, &a), same, "{b} vs {a}: the rule is symmetric");
            assert_eq!(vehicles(&a, n) == vehicles(&b, n), same, "{a} vs {b}: the vehicles");
        }
        // Other inputs map the same numbers to other vehicles: still common.
        assert!(crn(
            r#"{"parameters":{"ms":{"cov":0.1}},"samples":40}"#,
            r#"{"parameters":{"ms":{"cov":0.1},"cs2":{"mean":1500}},"correlation":[{"a":"ms","b":"Is","rho":0.3}],"method":"exact","samples":40}"#
        ));
        // A redraw moves a sample's later parameters onto other numbers.
        let wide = r#"{"parameters":{"ms":{"cov":0.5}},"samples":400}"#;
        assert!(run(wide).summary.redraws["ms"] > 0, "this run redraws");
        assert!(!crn(wide, r#"{"parameters":{"ms":{"cov":0.1}},"samples":400}"#));
        // The report and the comparison say so only then.
        let (a, b) = (run(r#"{"samples":40}"#), run(r#"{"sampling":"sobol","samples":40}"#));
        assert!(!Comparison::new(&a, &b).unwrap().common_random_numbers);
        let c = run(r#"{"parameters":{"cs2":{"mean":1500}},"samples":40}"#);
        assert!(Comparison::new(&a, &c).unwrap().common_random_numbers);
    }

    fn summary(mean: f64, std: f64, se_mean: f64, se_std: f64) -> Summary {
        Summary {
            mean,
            std,
            min: 0.0,
            max: 10.0,
            p05: mean - 1.0,
            p50: mean,
            p95: mean + 1.0,
            cov: Some(std / mean),
            se_mean: Some(se_mean),
            se_std: Some(se_std),
        }
    }

    #[test]
    fn differences_ratios_and_differences_in_standard_errors() {
        let mut a = run(r#"{"samples":2,"seed":1}"#);
        let mut b = run(r#"{"parameters":{"cs2":{"mean":1500}},"samples":2,"seed":1}"#);
        a.summary.outputs = [("body".to_string(), summary(2.0, 0.5, 0.03, 0.01))].into();
        b.summary.outputs = [("body".to_string(), summary(2.5, 0.4, 0.04, 0.02))].into();
        b.summary.outputs.insert("pitch".into(), summary(1.0, 0.1, 0.01, 0.01));
        let c = Comparison::new(&a, &b).unwrap();
        let close = |x: f64, want: f64| assert!((x - want).abs() <= 1e-12 * want.abs().max(1.0), "{x} vs {want}");
        let m = &c.outputs["body"]["mean"];
        // By hand: Δ = 0.5, 25 % of 2, ratio 1.25, se √(0.03² + 0.04²) = 0.05, z = 10.
        close(m.difference, 0.5);
        close(m.percent.unwrap(), 25.0);
        close(m.ratio.unwrap(), 1.25);
        close(m.se.unwrap(), 0.05);
        close(m.z.unwrap(), 10.0);
        let s = &c.outputs["body"]["std"];
        // Δ = −0.1, −20 %, ratio 0.8, se √(0.01² + 0.02²) = √5·0.01, z = −0.1/(√5·0.01) = −2√5.
        close(s.difference, -0.1);
        close(s.percent.unwrap(), -20.0);
        close(s.ratio.unwrap(), 0.8);
        close(s.se.unwrap(), 5f64.sqrt() * 0.01);
        close(s.z.unwrap(), -2.0 * 5f64.sqrt());
        // Quantiles and the CoV have no standard error here.
        assert_eq!((c.outputs["body"]["p95"].se, c.outputs["body"]["p95"].z), (None, None));
        close(c.outputs["body"]["cov"].difference, 0.4 / 2.5 - 0.25);
        assert_eq!(c.only_current, ["pitch"]);
        assert!(c.only_baseline.is_empty());
        assert_eq!(
            c.changed,
            [ChangedInput {
                field: "parameters.cs2.mean".into(),
                label: "Rear suspension damping, mean".into(),
                baseline: 1000.0.into(),
                current: 1500.0.into(),
                baseline_text: "1000 N s/m".into(),
                current_text: "1500 N s/m".into(),
            }]
        );
        // A zero baseline has no percentage or ratio; a zero se no z.
        let z = StatComparison::new(0.0, 1.0, Some(0.0), Some(0.0));
        assert_eq!((z.percent, z.ratio, z.se, z.z), (None, None, Some(0.0), None));
    }

    #[test]
    fn changed_inputs_are_listed_in_config_order() {
        let a = spec(r#"{"samples":100}"#);
        let b = spec(
            r#"{"parameters":{"ms":{"cov":0.1},"l2":{"mean":1.5}},"road":{"speed":40},"band_rad_s":[1,500],"method":"exact","samples":200,"seed":9}"#,
        );
        let fields: Vec<String> = changed_inputs(&a, &b).into_iter().map(|c| c.field).collect();
        assert_eq!(
            fields,
            ["parameters.ms.cov", "parameters.l2.mean", "road.speed", "band_rad_s", "method", "samples", "seed"]
        );
        assert!(changed_inputs(&a, &a).is_empty());
    }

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
            let psd = crate::spectral::response_psd(&p, &spec.road, method, &Default::default(), &omegas).unwrap();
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
