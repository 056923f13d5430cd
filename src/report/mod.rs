//! Single-file HTML reports: one renderer for the CLI (`halfcar report`) and
//! the page ("Download report"), so the two cannot drift apart.
//!
//! The report needs no script and no network: tables and inline SVG charts
//! (vector, so they print sharply), print styles for A4/Letter, a strict
//! Content-Security-Policy, and the config and summary embedded as JSON so
//! that the calculator can import the report, restore its results and
//! reproduce the run. A report may carry a baseline run beside its own (a
//! comparison of two designs), the mode shapes and PSDs of the mean vehicle,
//! the FOSM estimates and, when they were computed, the Sobol indices.

use crate::config::Config;
use crate::error::{Error, Num, Result};
use crate::montecarlo::{outputs, Accumulator, OutputInfo, RunSpec};
use crate::output::{psd_band, Comparison, MeanVehicle, PsdBand, RunOutput};
use crate::params::Param;
use crate::sensitivity::{FosmOutput, IntervalResult};
use crate::stats::Histogram;
use crate::study::RowComparison;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

mod figures;
mod sweep;
pub use sweep::render_sweep;

/// Frequencies of the PSD figures (the page draws the same curves).
pub const PSD_POINTS: usize = 160;
/// Samples whose PSDs give the 5–95 % band of the PSD figures (at most N).
pub const PSD_SAMPLES: usize = 500;

/// Bins of the report's histograms.
pub const REPORT_BINS: usize = 40;

/// Id of the embedded JSON block.
const DATA_ID: &str = "halfcar-data";

/// Everything a report shows.
pub struct ReportInput<'a> {
    /// The run.
    pub spec: &'a RunSpec,
    /// Its merged results.
    pub acc: &'a Accumulator,
    /// When it was made (ISO 8601 text supplied by the caller; the core has no clock).
    pub generated: &'a str,
    /// The paper study's comparison rows, when the study was run.
    pub study: Option<&'a [RowComparison]>,
    /// Interval bounds, when computed.
    pub interval: Option<IntervalReport<'a>>,
    /// A baseline run to compare this one with (a comparison report).
    pub baseline: Option<&'a RunOutput>,
    /// The PSDs of the figures, when the caller has them (`psd_band(spec,
    /// PSD_POINTS, min(PSD_SAMPLES, N))`); computed when absent.
    pub psd: Option<&'a PsdBand>,
    /// Sobol indices, when they were computed for this config.
    pub sobol: Option<&'a SobolReport>,
}

impl<'a> ReportInput<'a> {
    /// A report of the run `acc` of `spec`, generated at `generated`, with
    /// nothing else (no study, bounds, baseline or Sobol indices).
    pub fn new(spec: &'a RunSpec, acc: &'a Accumulator, generated: &'a str) -> Self {
        ReportInput { spec, acc, generated, study: None, interval: None, baseline: None, psd: None, sobol: None }
    }
}

/// Sobol indices as the report shows them: per output, the first-order
/// and total index of each parameter with their 95 % intervals
/// (`halfcar sensitivity --json`'s `outputs`, the page's Sobol result).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SobolReport {
    /// Base sample size N.
    pub base_samples: u64,
    /// Model evaluations, N·14.
    pub evaluations: u64,
    /// Output key → its indices.
    pub outputs: BTreeMap<String, SobolIndices>,
    /// The result's notes (an N below the one the intervals were checked at).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// One output's Sobol indices, keyed by parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SobolIndices {
    /// First-order indices S_i.
    pub first_order: BTreeMap<String, f64>,
    /// Total indices S_Ti.
    pub total: BTreeMap<String, f64>,
    /// 95 % intervals of S_i (delta method; bootstrap before issue 20, same field).
    pub first_order_ci: BTreeMap<String, [f64; 2]>,
    /// 95 % intervals of S_Ti.
    pub total_ci: BTreeMap<String, [f64; 2]>,
    /// Variance of the output.
    pub variance: f64,
}

impl SobolReport {
    /// The report's form of a Sobol result.
    pub fn from_result(r: &crate::sensitivity::SobolResult) -> Result<Self> {
        let v = serde_json::to_value(r).map_err(|e| Error::internal("report", format!("Sobol indices: {e}")))?;
        Self::from_value(v)
    }

    /// Read Sobol indices given as JSON (the page passes its result).
    pub fn from_value(v: serde_json::Value) -> Result<Self> {
        serde_path_to_error::deserialize(v).map_err(|e| {
            let at = e.path().to_string();
            crate::output::under("sobol", Error::parse(at, e.into_inner().to_string()))
        })
    }
}

/// Interval bounds over mean ± k·σ for the report.
#[derive(Clone, Copy, Serialize)]
pub struct IntervalReport<'a> {
    /// The k of the box.
    pub k: f64,
    /// The vertex-method result.
    pub result: &'a IntervalResult,
}

/// The JSON embedded in a report.
#[derive(Serialize)]
struct Embedded<'a> {
    format: &'static str,
    generated: &'a str,
    #[serde(flatten)]
    run: RunOutput,
    #[serde(skip_serializing_if = "Option::is_none")]
    study: Option<&'a [RowComparison]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    interval: Option<IntervalReport<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    baseline: Option<&'a RunOutput>,
}

/// Keys of the embedded data that are the report's, not the run's.
const REPORT_KEYS: [&str; 5] = ["format", "generated", "study", "interval", "baseline"];

/// Text in which identifiers such as x_s1, k_t1 or ω_d get their subscript,
/// escaped: `x<sub>s1</sub>`.
pub fn rich(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let sub_start = i + 2;
        let starts = i + 1 < chars.len() && chars[i + 1] == '_' && (c.is_ascii_alphabetic() || "ωζθλ".contains(c));
        let mut j = sub_start;
        while starts && j < chars.len() && chars[j].is_ascii_alphanumeric() {
            j += 1;
        }
        if starts && j > sub_start {
            out.push_str(&esc(&c.to_string()));
            out.push_str("<sub>");
            out.push_str(&esc(&chars[sub_start..j].iter().collect::<String>()));
            out.push_str("</sub>");
            i = j;
        } else {
            out.push_str(&esc(&c.to_string()));
            i += 1;
        }
    }
    out
}

/// An output's name as the report shows it: its label (with subscripts)
/// and, small beside it, its key.
fn output_name(o: &OutputInfo) -> String {
    format!("{} <small class=\"key\">{}</small>", rich(&o.label), esc(&o.key))
}

/// Escape text for HTML element content and attribute values.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// A number for tables: 5 significant digits, scientific outside [1e-3, 1e5).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        "–".into()
    } else if a == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let d = (4 - libm::floor(libm::log10(a)) as i32).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.4e}")
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or("–".into(), num)
}

/// Render the report as one self-contained HTML document.
pub fn render(input: &ReportInput) -> Result<String> {
    let spec = input.spec;
    let summary = input.acc.summary(spec.seed);
    let run = RunOutput::new(spec, summary.clone());
    let mean = MeanVehicle::new(spec)?;
    let infos = outputs(spec.method);
    let computed_psd;
    let psd = match input.psd {
        Some(p) => {
            p.check(spec, PSD_SAMPLES)?;
            p
        }
        None => {
            computed_psd = psd_band(spec, PSD_POINTS, PSD_SAMPLES.min(spec.samples as usize))?;
            &computed_psd
        }
    };
    // FOSM refuses some input models (correlation, a fixed wheelbase): the
    // report then says why in its place; any other failure is the report's.
    let fosm = match crate::sensitivity::fosm(spec) {
        Ok(f) => Ok(f),
        Err(Error::Invalid { rule, .. }) => Err(rule),
        Err(e) => return Err(e),
    };
    let comparison = input.baseline.map(|b| Comparison::new(b, &run)).transpose()?;
    let mut h = String::with_capacity(256 * 1024);
    let title = format!(
        "halfcar report — N = {}, seed {}, {} method{}",
        summary.samples,
        spec.seed,
        spec.method.name(),
        if input.baseline.is_some() { ", compared with a baseline" } else { "" }
    );
    let _ = write!(
        h,
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta http-equiv=\"Content-Security-Policy\" \
         content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{}</title><style>{}</style></head><body>",
        esc(&title),
        joined(STYLE)
    );
    let _ = write!(
        h,
        "<header><h1>Stochastic half-car model — Monte-Carlo report</h1>\
         <p class=\"meta\">Generated {} by halfcar {} · {} samples · seed {} · method <b>{}</b> · \
         band {}–{} rad/s ({}–{} Hz)</p></header>",
        esc(input.generated),
        esc(crate::VERSION),
        summary.samples,
        spec.seed,
        spec.method.name(),
        num(spec.band.lo_rad_s()),
        num(spec.band.hi_rad_s()),
        num(spec.band.hz()[0]),
        num(spec.band.hz()[1]),
    );
    // A run stopped by its target is complete at fewer samples than the maximum;
    // one stopped at a sample outside the supported range says where and why.
    if let Some(st) = &summary.stopped {
        let _ = write!(
            h,
            "<p class=\"warn\">Stopped at sample {} of {}: {}. The results are those of the {} samples before it.</p>",
            st.sample,
            spec.samples,
            esc(&st.reason),
            summary.samples
        );
    } else if summary.samples != spec.samples && !summary.target.as_ref().is_some_and(|t| t.met) {
        let _ = write!(h, "<p class=\"warn\">Partial run: {} of {} samples merged.</p>", summary.samples, spec.samples);
    }

    if let (Some(c), Some(b)) = (&comparison, input.baseline) {
        h.push_str(&comparison_intro(c, b));
    }

    // Inputs.
    h.push_str("<section><h2>Inputs</h2>");
    h.push_str(&parameters_table(spec));
    let _ = write!(
        h,
        "<p>{} Band of integration {}–{} rad/s. Method: {}. N = {}, \
         seed {}. Redraws from truncation at zero: {}. Samples whose band integrals used the quadrature \
         fallback: {}. Samples whose modal analysis kept a cluster of close modes coupled (see the notes): \
         {}.</p>",
        road_sentence(spec),
        num(spec.band.lo_rad_s()),
        num(spec.band.hi_rad_s()),
        if spec.method == crate::spectral::Method::Modal {
            "modal superposition with decoupled modal damping (the paper, eqs. 14–18)"
        } else {
            "exact direct frequency response (K − ω²M + iωC)⁻¹"
        },
        spec.samples,
        spec.seed,
        summary.redraws.values().sum::<u64>(),
        summary.quadrature_fallbacks,
        summary.modal_coupled
    );

    h.push_str(&model_inputs(spec));
    h.push_str("</section>");
    h.push_str(&controls_inputs(spec, &summary));

    if let Some(c) = summary.comfort.get("ride_av") {
        h.push_str(&comfort_section(c, spec));
    }

    // Mean vehicle.
    h.push_str(
        "<section><h2>Mean vehicle</h2><table><thead><tr><th>mode</th><th>ω (rad/s)</th><th>f (Hz)</th>\
         <th>ζ modal (eq. 14)</th><th>ω<sub>d</sub> exact (rad/s)</th><th>ζ exact</th></tr></thead><tbody>",
    );
    for j in 0..4 {
        let d = mean.damped_modes.get(j);
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            j + 1,
            num(mean.omega_rad_s[j]),
            num(mean.frequency_hz[j]),
            num(mean.zeta[j]),
            opt(d.map(|x| x.omega_d_rad_s)),
            opt(d.map(|x| x.zeta))
        );
    }
    h.push_str("</tbody></table>");
    let coupled: Vec<String> = mean
        .modal_coupling
        .gaps
        .iter()
        .filter(|g| g.weight > 0.0)
        .map(|g| {
            let eps = if g.epsilon.is_infinite() { "∞".to_string() } else { num(g.epsilon) };
            format!("modes {} and {} (ε = {eps}, weight {})", g.modes[0], g.modes[1], num(g.weight))
        })
        .collect();
    if !coupled.is_empty() {
        let _ = write!(
            h,
            "<p>Close modes: the modal method keeps {} coupled; their ζ are the cluster's true damping ratios, \
             ascending.</p>",
            esc(&coupled.join(", "))
        );
    }
    h.push_str("<h3>Mode shapes</h3><p class=\"note\">Undeformed (dashed) and displaced by each mass-normalised mode shape, scaled to be visible; front on the right.</p>");
    h.push_str(&figures::mode_shapes(&mean));
    h.push_str("</section>");

    // Results.
    h.push_str(
        "<section><h2>Results</h2><table class=\"results\"><thead><tr><th>output</th><th>unit</th><th>mean</th><th>std (N−1)</th>\
         <th>CoV</th><th>5 %</th><th>50 %</th><th>95 %</th><th>s.e. of mean</th></tr></thead><tbody>",
    );
    for o in &infos {
        if let Some(s) = summary.outputs.get(&o.key) {
            let _ = write!(
                h,
                "<tr><td>{}</td><td class=\"u\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
                 <td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
                 <td class=\"n\">{}</td></tr>",
                output_name(o),
                esc(&o.unit),
                num(s.mean),
                num(s.std),
                opt(s.cov),
                num(s.p05),
                num(s.p50),
                num(s.p95),
                opt(s.se_mean)
            );
        }
    }
    let _ = write!(
        h,
        "</tbody></table><p class=\"note\">CoV = std/|mean|; 5 %, 50 %, 95 %: the values below which 5 %, half and \
         95 % of the sampled vehicles lie. Quantiles and histograms use the first {} samples.</p></section>",
        summary.quantile_samples
    );

    h.push_str(&exceedance_table(&summary, spec));
    h.push_str(&convergence_section(input.acc, spec));

    if let Some(c) = &comparison {
        let with_rms: Vec<OutputInfo> = infos.iter().cloned().chain(crate::montecarlo::rms_outputs()).collect();
        h.push_str(&comparison_tables(c, &with_rms));
    }

    // Histograms.
    h.push_str("<section><h2>Distributions</h2><div class=\"grid\">");
    let thresholds = crate::convergence::histogram_thresholds(spec.method, &spec.limits);
    for o in &infos {
        if let Some(hist) = input.acc.histogram(&o.key, REPORT_BINS) {
            let bounds = input
                .interval
                .and_then(|iv| iv.result.outputs.get(&o.key))
                .map(|b| (b.bound_lower, b.bound_upper, b.vertex_exact));
            let _ = write!(
                h,
                "<figure>{}<figcaption>{}</figcaption></figure>",
                histogram_svg_with(&hist, o, bounds, thresholds.get(&o.key).copied()),
                output_name(o)
            );
        }
    }
    h.push_str("</div></section>");

    // PSDs.
    let _ = write!(
        h,
        "<section><h2>Response PSDs of the mean vehicle</h2><p class=\"note\">Two-sided PSDs per rad/s at {} \
         log-spaced frequencies across the band; shaded: 5–95 % over the first {} samples, dashed: their median, \
         black: the mean vehicle.</p><div class=\"grid\">",
        psd.omega_rad_s.len(),
        psd.samples
    );
    for r in crate::spectral::Response::ALL {
        let info = r.info();
        if let Some(c) = psd.responses.get(info.key) {
            let _ = write!(
                h,
                "<figure>{}<figcaption>{} <small class=\"key\">{}</small></figcaption></figure>",
                figures::psd_figure(psd, c, info.key),
                rich(info.label),
                esc(info.key)
            );
        }
    }
    h.push_str("</div></section>");

    match &fosm {
        Ok(f) => h.push_str(&fosm_table(f, &summary, &infos)),
        Err(why) => {
            let _ = write!(
                h,
                "<section><h2>Perturbation (FOSM) beside the Monte Carlo</h2><p class=\"note\">Not computed: {}.</p></section>",
                esc(why)
            );
        }
    }
    if let Some(sobol) = input.sobol {
        h.push_str(&sobol_table(sobol, &infos));
    }

    if let Some(iv) = input.interval {
        h.push_str(&interval_table(iv, &infos));
    }
    if let Some(rows) = input.study {
        h.push_str(&study_tables(rows));
    }

    h.push_str(&joined(NOTES));
    h.push_str(&terms_section());
    let data = Embedded {
        format: "halfcar-report-1",
        generated: input.generated,
        run,
        study: input.study,
        interval: input.interval,
        baseline: input.baseline,
    };
    let json = serde_json::to_string(&data)
        .map_err(|e| Error::internal("report", format!("cannot serialise the embedded data: {e}")))?;
    // `<` is escaped so the JSON cannot close the element it sits in.
    let _ = writeln!(
        h,
        "<script type=\"application/json\" id=\"{DATA_ID}\">{}</script></body></html>",
        json.replace('<', "\\u003c")
    );
    Ok(h)
}

/// Largest document the page imports (a report, a results file), bytes.
pub const MAX_IMPORT_BYTES: usize = 16 << 20;

/// Where an imported config came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// A config document.
    Config,
    /// A results document of `halfcar run` or the page (`{version, config, …}`): its config.
    Results,
    /// A halfcar report: its embedded config.
    Report,
}

/// A document the page imports: its config and, for a results document or
/// a report, its results read back ([`RunOutput::from_document`]) or why
/// they were not (the config is still loaded: it reproduces the run).
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The config, as strictly read as `halfcar run --config` reads one.
    pub config: Config,
    /// What the document was.
    pub source: Source,
    /// The run's results (results documents and reports; None for a config).
    pub run: Option<Result<RunOutput>>,
    /// A comparison report's baseline run.
    pub baseline: Option<Result<RunOutput>>,
}

/// Read a document the page imports: a config, a results document (`halfcar
/// run`'s output or the page's "Results JSON") or a halfcar report (its
/// embedded data), with the results they carry.
pub fn import_run(text: &str) -> Result<Imported> {
    let body = text.trim_start_matches(['\u{feff}', ' ', '\t', '\r', '\n']);
    if body.starts_with('<') {
        let data = embedded_data(body)?;
        let cfg =
            data.get("config").cloned().ok_or_else(|| Error::parse("report", "the embedded data has no config"))?;
        let config = Config::from_value(cfg)?;
        let mut run = data.as_object().cloned().unwrap_or_default();
        run.retain(|k, _| !REPORT_KEYS.contains(&k.as_str()));
        let baseline = data
            .get("baseline")
            .map(|b| RunOutput::from_document(b.clone()).map_err(|e| crate::output::under("baseline", e)));
        return Ok(Imported {
            config,
            source: Source::Report,
            run: Some(RunOutput::from_document(serde_json::Value::Object(run))),
            baseline,
        });
    }
    let v = crate::config::text::parse_json_limited(body, MAX_IMPORT_BYTES)?;
    match v.get("version") {
        Some(_) => {
            let cfg = v
                .get("config")
                .cloned()
                .ok_or_else(|| Error::parse(".", "a results document (it has a `version`) without its `config`"))?;
            let config = Config::from_value(cfg).map_err(|e| crate::output::under("config", e))?;
            Ok(Imported { config, source: Source::Results, run: Some(RunOutput::from_document(v)), baseline: None })
        }
        None if body.len() > crate::config::MAX_JSON_BYTES => {
            Err(Error::parse(".", format!("document larger than {} bytes", crate::config::MAX_JSON_BYTES)))
        }
        None => Ok(Imported { config: Config::from_value(v)?, source: Source::Config, run: None, baseline: None }),
    }
}

/// The config of a document the page imports, read as strictly as `halfcar
/// run --config` reads one: a config, a results document (its `config`), or a
/// halfcar report (the config embedded in it, [`extract_config`]).
pub fn import_document(text: &str) -> Result<(Config, Source)> {
    import_run(text).map(|i| (i.config, i.source))
}

/// The JSON embedded in a report, its format checked.
fn embedded_data(html: &str) -> Result<serde_json::Value> {
    let marker = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let bad = |m: &str| Error::parse("report", m);
    let start = html.find(&marker).ok_or_else(|| bad("no embedded halfcar data: not a halfcar report"))? + marker.len();
    let end = html[start..].find("</script>").ok_or_else(|| bad("the embedded data is not terminated"))? + start;
    let v = crate::config::text::parse_json_limited(&html[start..end], MAX_IMPORT_BYTES)
        .map_err(|e| bad(&format!("embedded data: {e}")))?;
    if v.get("format").and_then(|f| f.as_str()) != Some("halfcar-report-1") {
        return Err(bad("unknown report format"));
    }
    Ok(v)
}

/// Read the embedded config back out of a report (for "import report").
pub fn extract_config(html: &str) -> Result<Config> {
    let v = embedded_data(html)?;
    let cfg = v.get("config").cloned().ok_or_else(|| Error::parse("report", "the embedded data has no config"))?;
    Config::from_value(cfg)
}

/// The road, the rear input and the seat in words (HTML), for the inputs of a report.
pub fn road_sentence(spec: &RunSpec) -> String {
    use crate::road::{RearInput, RoadClass};
    let r = &spec.road;
    let class = RoadClass::of_a_b(r.a_b);
    let roughness = match r.class {
        Some(c) => format!(
            "ISO 8608 class {} (its geometric mean G<sub>d</sub>(n<sub>0</sub>) = {}·10⁻⁶ m³, w = 2), \
             so A<sub>b</sub> = π n<sub>0</sub>² G<sub>d</sub>(n<sub>0</sub>) = {} m",
            c.name(),
            num(c.gd_n0_m3() * 1e6),
            num(r.a_b)
        ),
        None => format!(
            "A<sub>b</sub> = {} m (G<sub>d</sub>(n<sub>0</sub>) = {}·10⁻⁶ m³: ISO 8608 class {})",
            num(r.a_b),
            num(RoadClass::gd_n0_of_a_b(r.a_b) * 1e6),
            class.name()
        ),
    };
    let rear = match r.rear_input {
        RearInput::Independent => "front and rear tracks independent (the paper)".to_string(),
        RearInput::Delayed => format!(
            "the rear wheel on the front wheel's track, τ = (l1 + l2)/v later ({} s for the mean vehicle)",
            num((spec.uncertainty.mean_vehicle().get(Param::L1) + spec.uncertainty.mean_vehicle().get(Param::L2))
                / r.speed)
        ),
    };
    format!(
        "Road: two-sided displacement PSD S(ω) = A<sub>b</sub>·v/ω² with {roughness}, v = {} m/s; {rear}. \
         Seat {} m {} of the centre of gravity (its acceleration ẍ<sub>s</sub> + x·θ̈).",
        num(r.speed),
        num(spec.seat.x_m.abs()),
        if spec.seat.x_m < 0.0 { "behind" } else { "ahead" }
    )
}

/// ISO 2631-1 Annex C: each reaction band's share of the vehicles, and the verdict.
fn comfort_section(c: &crate::ride::Comfort, spec: &RunSpec) -> String {
    let mut h = String::from(
        "<section><h2>Ride comfort (ISO 2631-1)</h2><p>Point vibration total value \
         a<sub>v</sub> = √(a<sub>wz</sub>² + (0.40 m/rad · a<sub>wθ</sub>)²) at the seat: the vertical \
         acceleration weighted by W<sub>k</sub>, the pitch acceleration by W<sub>e</sub>",
    );
    let [lo, hi] = spec.band.hz();
    let _ = write!(
        h,
        ", integrated over the run's band {}–{} Hz (ISO 2631-1's comfort range is 0.5–80 Hz). The reaction \
         bands overlap as the standard publishes them.</p><table><thead><tr><th>reaction</th>\
         <th>a<sub>v</sub> (m/s²)</th><th>share of the vehicles</th></tr></thead><tbody>",
        num(lo),
        num(hi)
    );
    for b in &c.bands {
        let range = match b.hi {
            Some(hi) => format!("{} – {}", num(b.lo), num(hi)),
            None => format!("&gt; {}", num(b.lo)),
        };
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"n\">{range}</td><td class=\"n\">{} %</td></tr>",
            esc(&b.reaction),
            num(100.0 * b.share)
        );
    }
    let _ = write!(h, "</tbody></table><p><b>{}.</b></p></section>", esc(&c.verdict));
    h
}

/// A signed number for a difference: `+1.2345e-4`, `−0.5`.
fn signed(x: f64) -> String {
    let t = num(x.abs());
    if x < 0.0 {
        format!("−{t}")
    } else {
        format!("+{t}")
    }
}

/// The comparison's opening: what the baseline is and which inputs differ.
fn comparison_intro(c: &Comparison, b: &RunOutput) -> String {
    let mut h = format!(
        "<section class=\"compare\"><h2>Compared with a baseline</h2><p>Baseline: N = {}, seed {}, {} method. \
         Inputs that differ from it:</p>",
        b.summary.samples,
        b.summary.seed,
        b.config.method.map_or("modal", |m| m.name())
    );
    if c.changed.is_empty() {
        h.push_str("<p>none (the same inputs).</p>");
    } else {
        h.push_str("<table><thead><tr><th>input</th><th>baseline</th><th>this run</th></tr></thead><tbody>");
        for ch in &c.changed {
            let _ = write!(
                h,
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                rich(&ch.label),
                esc(&ch.baseline_text),
                esc(&ch.current_text)
            );
        }
        h.push_str("</tbody></table>");
    }
    h.push_str("</section>");
    h
}

/// The baseline and this run side by side, for the mean and the standard
/// deviation of every output both have.
fn comparison_tables(c: &Comparison, infos: &[OutputInfo]) -> String {
    let mut h = String::from(
        "<section class=\"compare\"><h2>Results beside the baseline</h2><p class=\"note\">Δ = this run − baseline; \
         % of the baseline; ratio = this run / baseline; Δ/SE: the difference in standard errors \
         Δ/√(se<sub>b</sub>² + se²), as for two independent runs. |Δ/SE| &gt; 2 (the shaded rows) is unlikely to be \
         sampling noise alone; below it the difference may be chance.",
    );
    if c.common_random_numbers {
        h.push_str(
            " Both runs take the same random numbers (the same seed and sampling, no redraws): sample i of one is \
             sample i of the other with the inputs changed (common random numbers), so the true standard error of Δ \
             is smaller than √(se<sub>b</sub>² + se²), and Δ/SE understates how significant a difference is.",
        );
    }
    h.push_str("</p>");
    for (stat, title) in [("mean", "Means"), ("std", "Standard deviations")] {
        let _ = write!(
            h,
            "<h3>{title}</h3><table class=\"results\"><thead><tr><th>output</th><th>unit</th><th>baseline</th>\
             <th>this run</th><th>Δ</th><th>Δ %</th><th>ratio</th><th>Δ/SE</th></tr></thead><tbody>"
        );
        for o in infos {
            let Some(s) = c.outputs.get(&o.key).and_then(|m| m.get(stat)) else { continue };
            let flag = if s.z.is_some_and(|z| z.abs() > 2.0) { " class=\"sig\"" } else { "" };
            let _ = write!(
                h,
                "<tr{flag}><td>{}</td><td class=\"u\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
                 <td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                output_name(o),
                esc(&o.unit),
                num(s.baseline),
                num(s.current),
                signed(s.difference),
                s.percent.map_or("–".into(), |p| format!("{} %", signed(p))),
                s.ratio.map_or("–".into(), num),
                s.z.map_or("–".into(), |z| format!("{z:+.1}").replace('-', "−")),
            );
        }
        h.push_str("</tbody></table>");
    }
    let only = |keys: &[String], who: &str| {
        if keys.is_empty() {
            String::new()
        } else {
            format!("<p class=\"note\">Only in {who}: {}.</p>", esc(&keys.join(", ")))
        }
    };
    h.push_str(&only(&c.only_baseline, "the baseline"));
    h.push_str(&only(&c.only_current, "this run"));
    h.push_str("</section>");
    h
}

/// The FOSM estimates beside the Monte-Carlo mean and std.
fn fosm_table(
    fosm: &BTreeMap<String, FosmOutput>,
    summary: &crate::montecarlo::RunSummary,
    infos: &[OutputInfo],
) -> String {
    let mut h = String::from(
        "<section><h2>Perturbation (FOSM) beside the Monte Carlo</h2><p class=\"note\">The output and its gradient \
         at the mean vehicle (no sampling): first-order mean f(μ), with the second-order term \
         f(μ) + ½ Σ ∂²f/∂x<sub>i</sub>² σ<sub>i</sub>², and first-order std √Σ (∂f/∂x<sub>i</sub> σ<sub>i</sub>)². Where they \
         differ much from the Monte Carlo, the linearisation at the mean does not hold.</p><table class=\"results\">\
         <thead><tr><th>output</th><th>unit</th><th>MC mean</th><th>FOSM mean f(μ)</th><th>with 2nd-order term</th>\
         <th>MC std</th><th>FOSM std</th></tr></thead><tbody>",
    );
    for o in infos {
        let (Some(f), Some(m)) = (fosm.get(&o.key), summary.outputs.get(&o.key)) else { continue };
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"u\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            output_name(o),
            esc(&o.unit),
            num(m.mean),
            num(f.mean),
            num(f.mean_second_order),
            num(m.std),
            num(f.std)
        );
    }
    h.push_str("</tbody></table></section>");
    h
}

/// A Sobol index with two decimals (`0.44`, `−0.01`; never `-0.00`).
fn index(v: f64) -> String {
    let t = format!("{v:.2}");
    if t == "-0.00" {
        "0.00".into()
    } else {
        t.replace('-', "−")
    }
}

/// Total Sobol indices (outputs × parameters), shaded, with the first-order index beside each.
fn sobol_table(r: &SobolReport, infos: &[OutputInfo]) -> String {
    let mut h = format!(
        "<section><h2>Sobol indices</h2><p class=\"note\">Total index S<sub>T</sub> (the share of the output's \
         variance in which the parameter takes part, alone or through interactions) and, small, the first-order \
         index S (the parameter alone); base sample N = {}, {} model runs (95 % intervals, delta method: the page's \
         Sensitivity view and <code>halfcar sensitivity</code>). Estimates: with small N they can be slightly negative or \
         above 1. The intervals hold the true index about 95 % of the time for indices of 0.1 or more; for total \
         indices below about 0.01, and for ω<sub>3</sub>, ω<sub>4</sub> and the damping ratios, they can be far too \
         narrow (a rare vehicle whose wheel-hop modes swap order carries much of such an index): read those as small, \
         not as bounds.</p>",
        r.base_samples, r.evaluations
    );
    for w in &r.warnings {
        let _ = write!(h, "<p class=\"warn\">Note: {}.</p>", esc(w));
    }
    h.push_str("<table class=\"sobol\"><thead><tr><th>output</th>");
    for p in Param::ALL {
        let _ = write!(h, "<th>{}</th>", rich(p.info().symbol));
    }
    h.push_str("</tr></thead><tbody>");
    for o in infos {
        let Some(x) = r.outputs.get(&o.key) else { continue };
        let _ = write!(h, "<tr><td>{}</td>", output_name(o));
        for p in Param::ALL {
            let (t, f) = (x.total.get(p.key()).copied(), x.first_order.get(p.key()).copied());
            let level = t.map_or(0, |v| (v.clamp(0.0, 0.999) * 5.0) as usize);
            let _ = write!(
                h,
                "<td class=\"n s{level}\">{}<br><small>{}</small></td>",
                t.map_or("–".into(), index),
                f.map_or("–".into(), index)
            );
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table></section>");
    h
}

fn interval_table(iv: IntervalReport, infos: &[OutputInfo]) -> String {
    let mut h = format!(
        "<section><h2>Interval bounds (mean ± {}·σ)</h2><p>Vertex method over all {} corners of the box, checked by \
         {} interior samples; where an interior sample falls outside the corners' range the bounds are widened to it \
         and marked. In the histograms the bounds are the red whiskers.</p>\
         <table><thead><tr><th>output</th><th>unit</th><th>lower</th><th>upper</th><th>vertex method exact</th></tr>\
         </thead><tbody>",
        num(iv.k),
        iv.result.corners,
        iv.result.interior_samples
    );
    for o in infos {
        if let Some(b) = iv.result.outputs.get(&o.key) {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
                esc(&o.key),
                esc(&o.unit),
                num(b.bound_lower),
                num(b.bound_upper),
                if b.vertex_exact { "yes" } else { "no: widened to interior samples" }
            );
        }
    }
    h.push_str("</tbody></table></section>");
    h
}

fn study_tables(rows: &[RowComparison]) -> String {
    let mut h = String::from(
        "<section class=\"study\"><h2>The paper's study</h2><p>Computed ± standard error, the paper's printed value, \
         and Δ = (computed − printed)/√(2se² + u²) (u: the printed rounding). |Δ| ≤ 2: agrees; &gt; 3: does not (see \
         the validation notes).</p>",
    );
    for (t, title, keys) in [
        (2, "Table 2 — natural frequencies (rad/s)", &crate::study::TABLE2_KEYS),
        (3, "Table 3 — mean squares (SI)", &crate::study::TABLE3_KEYS),
    ] {
        let _ = write!(h, "<h3>{}</h3><table class=\"cmp\"><thead><tr><th>row</th>", esc(title));
        for k in keys.iter() {
            let _ = write!(h, "<th>{} mean</th><th>{} std</th>", esc(k), esc(k));
        }
        h.push_str("</tr></thead><tbody>");
        for r in rows {
            let cells = if t == 2 { &r.table2 } else { &r.table3 };
            if cells.is_empty() {
                continue;
            }
            let _ = write!(h, "<tr><th>{}</th>", esc(&r.title));
            for c in cells {
                let (cls, d) = match c.deviation {
                    Some(d) if d.abs() <= 2.0 => ("ok", format!("Δ {d:+.1}")),
                    Some(d) if d.abs() <= 3.0 => ("warn", format!("Δ {d:+.1}")),
                    Some(d) => ("bad", format!("Δ {d:+.1}")),
                    None if c.paper_si.is_none() => ("na", "units unknown".into()),
                    None => ("na", "no Δ (N too small for a standard error)".into()),
                };
                let _ = write!(
                    h,
                    "<td class=\"{cls}\">{}<br><small>paper {} · {}</small></td>",
                    num(c.computed),
                    esc(&c.printed.to_string()),
                    esc(&d)
                );
            }
            h.push_str("</tr>");
        }
        h.push_str("</tbody></table>");
    }
    h.push_str("</section>");
    h
}

// ---- convergence target and exceedance limits ------------------------------------------------

/// The output named `key` (an output or an r.m.s.) as the report names outputs.
fn named_output(method: crate::spectral::Method, key: &str) -> String {
    outputs(method)
        .into_iter()
        .chain(crate::montecarlo::rms_outputs())
        .find(|o| o.key == key)
        .map_or_else(|| esc(key), |o| output_name(&o))
}

/// The parameters' table of every report's inputs (run, study, sensitivity,
/// sweep): each mean and CoV as the config holds it (the shortest digits of
/// the typed number, [`Num`]: 3443.05 stays 3443.05, where the results' 5
/// significant digits would print 3443.0), its unit and its distribution.
pub(crate) fn parameters_table(spec: &RunSpec) -> String {
    let mut h = String::from(
        "<table class=\"inputs\"><thead><tr><th>parameter</th><th>meaning</th><th>mean</th><th>CoV σ/μ</th>\
         <th>unit</th><th>distribution</th></tr></thead><tbody>",
    );
    for p in Param::ALL {
        let i = p.info();
        let s = spec.uncertainty.spec(p);
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td>\
             <td>{}</td></tr>",
            rich(i.symbol),
            esc(i.label),
            Num(s.mean),
            Num(s.cov),
            esc(i.unit),
            distribution_words(s.distribution)
        );
    }
    h.push_str("</tbody></table>");
    h
}

/// A parameter's family as the inputs table names it (HTML): every family
/// keeps the mean μ and σ = n·μ (README, `parameters.P.distribution`).
fn distribution_words(d: crate::inputs::Distribution) -> &'static str {
    use crate::inputs::Distribution as D;
    match d {
        D::Normal => "normal, truncated &gt; 0",
        D::Lognormal => "lognormal (σ<sub>ln</sub>² = ln(1 + n²), μ<sub>ln</sub> = ln μ − σ<sub>ln</sub>²/2)",
        D::Uniform => "uniform on μ ± √3·σ",
        D::Triangular => "symmetric triangular on μ ± √6·σ",
        D::Fixed => "fixed (the mean)",
    }
}

/// The inputs section's part on the input models: the sampling scheme, the
/// wheelbase, the correlations of the underlying normals, and the run's
/// warnings ([`RunSpec::warnings`]).
pub(crate) fn model_inputs(spec: &RunSpec) -> String {
    use crate::inputs::Wheelbase;
    use crate::sampling::Scheme;
    let u = &spec.uncertainty;
    let sampling = match spec.sampling {
        Scheme::Random => "random (independent samples)",
        Scheme::Lhs => "Latin hypercube",
        Scheme::Sobol => "scrambled Sobol′ points",
    };
    let wheelbase = match u.wheelbase() {
        Wheelbase::Free => "free: l<sub>1</sub> and l<sub>2</sub> drawn independently (the paper)".to_string(),
        Wheelbase::Fixed => format!(
            "fixed: l<sub>2</sub> = L − l<sub>1</sub> with L = {} m (the CG moves, the car does not stretch)",
            num(u.spec(Param::L1).mean + u.spec(Param::L2).mean)
        ),
    };
    let pairs: Vec<String> = u
        .correlation()
        .iter()
        .map(|c| format!("{}–{} ρ = {}", rich(c.a.info().symbol), rich(c.b.info().symbol), Num(c.rho)))
        .collect();
    let mut h = format!(
        "<p>Sampling: {sampling}. Wheelbase: {wheelbase}. Correlations of the parameters' underlying normals \
         (Gaussian copula; pairs not listed uncorrelated): {}.</p>",
        if pairs.is_empty() { "none".to_string() } else { pairs.join(", ") }
    );
    for w in spec.warnings() {
        let _ = write!(h, "<p class=\"warn\">Note: {}.</p>", esc(w.trim_end_matches('.')));
    }
    h
}

/// The inputs section's part on the target and the limits (nothing without them).
fn controls_inputs(spec: &RunSpec, summary: &crate::montecarlo::RunSummary) -> String {
    if spec.target.is_none() && spec.limits.is_empty() {
        return String::new();
    }
    let mut h = String::from("<section><h2>Convergence target and limits</h2>");
    if let (Some(t), Some(o)) = (&spec.target, &summary.target) {
        let se = |x: Option<f64>| x.map_or_else(|| "–".to_string(), num);
        let _ = write!(
            h,
            "<p>Target: the relative standard error of the {} of {} at most {}, checked after every batch of {} \
             samples (N = {} at most). <b>{}</b> at N = {}: estimate {}, standard error {}.</p>",
            esc(t.statistic.name()),
            named_output(spec.method, &t.output),
            num(t.relative_se),
            crate::montecarlo::BATCH_SIZE,
            spec.samples,
            if o.met { "Met" } else { "Not met" },
            o.samples,
            se(o.estimate),
            se(o.se)
        );
    }
    if !spec.limits.is_empty() {
        h.push_str("<p>Limits (P(output &gt; threshold) in the results): ");
        let items: Vec<String> =
            spec.limits.iter().map(|(k, x)| format!("{} &gt; {}", named_output(spec.method, k), num(*x))).collect();
        h.push_str(&items.join("; "));
        h.push_str(".</p>");
    }
    h.push_str(
        "<p class=\"note\">Standard errors: mean s/√N; std by the delta method from the fourth moment; \
         95 % quantile from its distribution-free order-statistic interval, (x<sub>(u)</sub> − x<sub>(l)</sub>)/(2·1.96).</p></section>",
    );
    h
}

/// The exceedance probabilities with their Wilson intervals (nothing without limits).
fn exceedance_table(summary: &crate::montecarlo::RunSummary, spec: &RunSpec) -> String {
    if summary.exceedance.is_empty() {
        return String::new();
    }
    let mut h = String::from(
        "<section><h2>Exceedance probabilities</h2><table><thead><tr><th>output</th><th>threshold</th>\
         <th>P(output &gt; threshold)</th><th>95 % interval (Wilson)</th><th>count</th></tr></thead><tbody>",
    );
    for (k, e) in &summary.exceedance {
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{} of {}</td></tr>",
            named_output(spec.method, k),
            num(e.threshold),
            num(e.probability),
            e.ci95.map_or_else(
                || "n/a (not independent samples)".to_string(),
                |[lo, hi]| format!("[{}, {}]", num(lo), num(hi))
            ),
            e.count,
            summary.samples
        );
    }
    h.push_str(
        "</tbody></table><p class=\"note\">Counted over every sample (not only those kept for quantiles); \
         Wilson's score interval for a binomial proportion at z = 1.96.</p></section>",
    );
    h
}

/// The outputs whose running estimate a report (and the page, by default)
/// draws: the target's, then each limited one, or with neither `body`.
pub fn convergence_outputs(spec: &RunSpec) -> Vec<String> {
    let mut keys: Vec<String> = spec.target.iter().map(|t| t.output.clone()).collect();
    for k in spec.limits.keys() {
        if !keys.contains(k) {
            keys.push(k.clone());
        }
    }
    if keys.is_empty() {
        keys.push("body".into());
    }
    keys
}

/// The running mean and std against N, with their 95 % intervals, of
/// [`convergence_outputs`].
fn convergence_section(acc: &Accumulator, spec: &RunSpec) -> String {
    let mut h = String::from(
        "<section><h2>Convergence</h2><p class=\"note\">The running mean and standard deviation after each merged \
         batch, shaded: their 95 % intervals (± 1.96 standard errors).</p><div class=\"grid\">",
    );
    let units: std::collections::BTreeMap<String, String> =
        outputs(spec.method).into_iter().chain(crate::montecarlo::rms_outputs()).map(|o| (o.key, o.unit)).collect();
    for key in convergence_outputs(spec) {
        let Some(t) = acc.trace(&key) else { continue };
        let unit = units.get(&key).map_or("", String::as_str);
        for (what, v, lo, hi) in [("mean", &t.mean, &t.mean_lo, &t.mean_hi), ("std", &t.std, &t.std_lo, &t.std_hi)] {
            let _ = write!(
                h,
                "<figure>{}<figcaption>running {what} of {}</figcaption></figure>",
                figures::trace_figure(&t.samples, v, lo, hi, &format!("{what} of {key} ({unit})")),
                named_output(spec.method, &key)
            );
        }
    }
    h.push_str("</div></section>");
    h
}

/// "Nice" tick values covering [lo, hi] (1, 2, 5 × 10ᵏ steps).
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(hi > lo) || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = libm::pow(10.0, libm::floor(libm::log10(raw)));
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let first = libm::ceil(lo / step) * step;
    (0..).map(|i| first + step * i as f64).take_while(|x| *x <= hi + step * 1e-9).take(50).collect()
}

/// The grid lines (colour `stroke`) across `[ml, ml + pw]` and the labels at
/// the left of a linear y axis, at `ticks` ([`nice_ticks`]; `ys` maps a value to
/// its y pixel; `span` stands in for the step when there is one tick).
fn y_grid(s: &mut String, ticks: &[f64], span: f64, ys: impl Fn(f64) -> f64, ml: f64, pw: f64, stroke: &str) {
    use std::fmt::Write;
    let step = if ticks.len() > 1 { ticks[1] - ticks[0] } else { span };
    for &t in ticks {
        let _ = write!(
            s,
            "<line x1=\"{ml}\" y1=\"{0:.1}\" x2=\"{1}\" y2=\"{0:.1}\" stroke=\"{stroke}\"/>\
             <text x=\"{2}\" y=\"{3:.1}\" text-anchor=\"end\" font-size=\"11\">{4}</text>",
            ys(t),
            ml + pw,
            ml - 5.0,
            ys(t) + 4.0,
            esc(&tick_label(t, step))
        );
    }
}

fn tick_label(x: f64, step: f64) -> String {
    let a = x.abs().max(step);
    if x == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let d = (-libm::floor(libm::log10(step)) as i32).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.1e}")
    }
}

/// A histogram with its fitted normal curve as inline SVG (Okabe–Ito colours),
/// and optional interval bounds `(lower, upper, vertex_exact)` as whiskers
/// (the axis widens to show them).
pub fn histogram_svg(hist: &Histogram, info: &OutputInfo, bounds: Option<(f64, f64, bool)>) -> String {
    histogram_svg_with(hist, info, bounds, None)
}

/// [`histogram_svg`] with an exceedance threshold drawn as a dashed vertical
/// line (when it lies within the axis).
pub fn histogram_svg_with(
    hist: &Histogram,
    info: &OutputInfo,
    bounds: Option<(f64, f64, bool)>,
    threshold: Option<f64>,
) -> String {
    let (w, hgt) = (360.0, 220.0);
    let (ml, mr, mt, mb) = (46.0, 10.0, 10.0, 42.0);
    let (pw, ph) = (w - ml - mr, hgt - mt - mb);
    let mut s = String::new();
    let _ = write!(s, "<svg viewBox=\"0 0 {w} {hgt}\" role=\"img\" aria-label=\"histogram of {}\">", esc(&info.key));
    let (mut lo, mut hi) = (hist.edges.first().copied().unwrap_or(0.0), hist.edges.last().copied().unwrap_or(0.0));
    if let Some((bl, bu, _)) = bounds {
        if hi > lo && bl.is_finite() && bu.is_finite() {
            lo = lo.min(bl);
            hi = hi.max(bu);
        }
    }
    let ymax =
        hist.counts.iter().map(|&c| c as f64).chain(hist.normal_counts.iter().copied()).fold(0.0, f64::max).max(1.0);
    if !(hi > lo) {
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\">all samples equal {} {}</text></svg>",
            w / 2.0,
            hgt / 2.0,
            esc(&num(lo)),
            esc(&info.unit)
        );
        return s;
    }
    let xs = |x: f64| ml + (x - lo) / (hi - lo) * pw;
    let ys = |y: f64| mt + ph - y / ymax * ph;
    for (k, &c) in hist.counts.iter().enumerate() {
        let (x0, x1) = (xs(hist.edges[k]), xs(hist.edges[k + 1]));
        let _ = write!(
            s,
            "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" \
             fill=\"#56B4E9\" stroke=\"#0072B2\" stroke-width=\"0.5\"/>",
            x0,
            ys(c as f64),
            (x1 - x0).max(0.0),
            ph - (ys(c as f64) - mt)
        );
    }
    if !hist.normal_counts.is_empty() {
        let pts: Vec<String> = hist
            .normal_counts
            .iter()
            .enumerate()
            .map(|(k, &y)| format!("{:.2},{:.2}", xs(0.5 * (hist.edges[k] + hist.edges[k + 1])), ys(y)))
            .collect();
        let _ =
            write!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"#D55E00\" stroke-width=\"1.8\"/>", pts.join(" "));
    }
    if let Some(t) = threshold.filter(|t| (lo..=hi).contains(t)) {
        let _ = write!(
            s,
            "<line x1=\"{0:.2}\" y1=\"{mt}\" x2=\"{0:.2}\" y2=\"{1}\" stroke=\"#009E73\" stroke-width=\"1.8\" \
             stroke-dasharray=\"5 3\"><title>threshold {2}</title></line>",
            xs(t),
            mt + ph,
            esc(&num(t))
        );
    }
    if let Some((bl, bu, exact)) = bounds {
        let y = mt + 6.0;
        let dash = if exact { "" } else { " stroke-dasharray=\"4 3\"" };
        let _ = write!(
            s,
            "<g stroke=\"#CC0000\" stroke-width=\"1.6\"{dash}>\
             <line x1=\"{0:.2}\" y1=\"{y}\" x2=\"{1:.2}\" y2=\"{y}\"/>\
             <line x1=\"{0:.2}\" y1=\"{2}\" x2=\"{0:.2}\" y2=\"{3}\"/>\
             <line x1=\"{1:.2}\" y1=\"{2}\" x2=\"{1:.2}\" y2=\"{3}\"/></g>",
            xs(bl),
            xs(bu),
            y - 5.0,
            y + 5.0
        );
    }
    // Axes.
    let _ = write!(
        s,
        "<g stroke=\"#333\" stroke-width=\"1\"><line x1=\"{ml}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\
         <line x1=\"{ml}\" y1=\"{mt}\" x2=\"{ml}\" y2=\"{}\"/></g>",
        mt + ph,
        ml + pw,
        mt + ph,
        mt + ph
    );
    let xt = nice_ticks(lo, hi, 5);
    let step = if xt.len() > 1 { xt[1] - xt[0] } else { hi - lo };
    for t in &xt {
        let label = tick_label(*t, step);
        // A label is about 6.2 px per character at 11 px: the last ones end at the axis's end, not beyond the figure.
        let half = 3.1 * label.chars().count() as f64;
        let x = xs(*t);
        let anchor = if x + half > w - 2.0 { "end" } else { "middle" };
        let _ = write!(
            s,
            "<line x1=\"{0:.2}\" y1=\"{1}\" x2=\"{0:.2}\" y2=\"{2}\" stroke=\"#333\"/>\
             <text x=\"{0:.2}\" y=\"{3}\" text-anchor=\"{5}\" font-size=\"11\">{4}</text>",
            x,
            mt + ph,
            mt + ph + 4.0,
            mt + ph + 16.0,
            esc(&label),
            anchor
        );
    }
    let yt = nice_ticks(0.0, ymax, 4);
    let ystep = if yt.len() > 1 { yt[1] - yt[0] } else { ymax };
    for t in &yt {
        let _ = write!(
            s,
            "<line x1=\"{}\" y1=\"{1:.2}\" x2=\"{ml}\" y2=\"{1:.2}\" stroke=\"#333\"/>\
             <text x=\"{2}\" y=\"{3:.2}\" text-anchor=\"end\" font-size=\"11\">{4}</text>",
            ml - 4.0,
            ys(*t),
            ml - 6.0,
            ys(*t) + 4.0,
            esc(&tick_label(*t, ystep))
        );
    }
    let _ = write!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{} ({})</text>",
        ml + pw / 2.0,
        hgt - 6.0,
        esc(&info.key),
        esc(&info.unit)
    );
    let _ = write!(
        s,
        "<text transform=\"translate(12 {}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">samples</text>",
        mt + ph / 2.0
    );
    s.push_str("</svg>");
    s
}

/// The report's stylesheet (`report.css`, put on one line by [`joined`]).
/// Sections scroll sideways where their tables are wider than the window (a
/// phone); printed, they are laid out in full.
const STYLE: &str = include_str!("report.css");

/// The terms every report uses, defined in the words of the page's "?" buttons ([`crate::explain::GLOSSARY`]).
pub(crate) fn terms_section() -> String {
    let mut h = String::from("<section><h2>Terms</h2><dl class=\"terms\">");
    for t in crate::explain::glossary() {
        let _ = write!(h, "<dt id=\"term-{}\">{}</dt><dd>{}</dd>", t.key, esc(t.term), rich(t.definition));
    }
    h.push_str("</dl></section>");
    h
}

/// The notes that close every report (`notes.html`, put on one line by [`joined`]).
const NOTES: &str = include_str!("notes.html");

/// An asset file as one line: each line's line break and leading whitespace
/// are dropped, as a `\` at the end of a line does in a Rust string. The files
/// are laid out one rule or element per line, indented, for reading; a line
/// break never stands for a space, so lines break only between rules or elements.
fn joined(asset: &str) -> String {
    asset.lines().map(str::trim_start).collect()
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn small() -> (RunSpec, Accumulator) {
        let spec = Config::from_json(r#"{"parameters":{"ms":{"cov":0.1},"l1":{"cov":0.1}},"samples":300,"seed":3}"#)
            .unwrap()
            .to_spec()
            .unwrap();
        let acc = spec.run(1).unwrap();
        (spec, acc)
    }

    /// The bus's body mass as typed, a CoV of many digits and a family (issue 29: the inputs were
    /// printed at 5 significant digits, 3443.05 as 3443.0).
    pub(crate) const TYPED: &str = r#"{"parameters":{"ms":{"mean":3443.05,"cov":0.1,"distribution":"lognormal"},
        "ks1":{"mean":123456.7,"cov":0.0123456},"l1":{"cov":0.05,"distribution":"uniform"}},"samples":300,"seed":3}"#;

    /// The inputs section of a report: the text between its heading and the section's end.
    pub(crate) fn inputs_of(html: &str) -> &str {
        let inputs = html.split("<h2>Inputs</h2>").nth(1).expect("an inputs section");
        &inputs[..inputs.find("</section>").unwrap()]
    }

    /// Means as typed, CoVs and distributions in the inputs of a run report, with the Sobol and
    /// study sections too (the sensitivity and study reports share the section).
    #[test]
    fn the_inputs_list_the_means_as_typed_covs_and_distributions() {
        let spec = Config::from_json(TYPED).unwrap().to_spec().unwrap();
        let acc = spec.run(1).unwrap();
        let plan = crate::sensitivity::SobolPlan::new(&spec, 20).unwrap();
        let sobol = SobolReport::from_result(&plan.run(1).unwrap()).unwrap();
        let mut input = ReportInput::new(&spec, &acc, "g");
        let plain = render(&input).unwrap();
        input.sobol = Some(&sobol);
        let with_sobol = render(&input).unwrap();
        assert!(with_sobol.contains("Sobol"));
        for html in [&plain, &with_sobol] {
            let inputs = inputs_of(html);
            for cell in
                ["<td class=\"n\">3443.05</td>", "<td class=\"n\">123456.7</td>", "<td class=\"n\">0.0123456</td>"]
            {
                assert!(inputs.contains(cell), "{cell} in {inputs}");
            }
            assert!(!inputs.contains("3443.1<") && !inputs.contains("1.2346e5"), "not rounded to 5 digits");
            assert!(inputs.contains("lognormal (σ<sub>ln</sub>²") && inputs.contains("uniform on μ ± √3·σ"));
            assert!(inputs.contains("<td class=\"n\">0.05</td>"), "l1's CoV");
        }
    }

    #[test]
    fn report_round_trips_its_config_and_has_no_external_references() {
        let (spec, acc) = small();
        let html = render(&ReportInput::new(&spec, &acc, "2026-01-01T00:00:00Z")).unwrap();
        assert_eq!(extract_config(&html).unwrap().to_spec().unwrap(), spec);
        for bad in ["http://", "https://", "src=", "<script src", "@import", "url("] {
            assert!(!html.contains(bad), "report references {bad}");
        }
        assert_eq!(html.matches("aria-label=\"histogram of").count(), outputs(spec.method).len());
        assert_eq!(html.matches("aria-label=\"Mode ").count(), 4, "the mode shapes");
        assert_eq!(
            html.matches("aria-label=\"power spectral density of").count(),
            crate::spectral::N_RESPONSES,
            "a PSD per response"
        );
        assert!(html.contains("Perturbation (FOSM)") && !html.contains("<h2>Sobol indices"));
        // Names with their symbols, the code name small beside them.
        assert!(html.contains("mean square of body bounce x<sub>s</sub> at the CG <small class=\"key\">body</small>"));
    }

    #[test]
    fn a_report_restores_its_run_and_a_comparison_report_its_baseline() {
        let (spec, acc) = small();
        let plain = render(&ReportInput::new(&spec, &acc, "g")).unwrap();
        let i = import_run(&plain).unwrap();
        let run = RunOutput::new(&spec, acc.summary(spec.seed));
        assert_eq!(
            (i.source, i.run.clone().unwrap().unwrap(), i.baseline.is_none()),
            (Source::Report, run.clone(), true)
        );
        // A baseline with a stiffer rear damper.
        let other = Config::from_json(
            r#"{"parameters":{"ms":{"cov":0.1},"l1":{"cov":0.1},"cs2":{"mean":1500}},"samples":300,"seed":3}"#,
        )
        .unwrap()
        .to_spec()
        .unwrap();
        let base = RunOutput::new(&other, other.run(1).unwrap().summary(other.seed));
        let html = render(&ReportInput { baseline: Some(&base), ..ReportInput::new(&spec, &acc, "g") }).unwrap();
        assert!(html.contains("Compared with a baseline") && html.contains("Results beside the baseline"));
        assert!(
            html.contains(
                "<td>Rear suspension damping, mean</td><td class=\"n\">1500 N s/m</td><td class=\"n\">1000 N s/m</td>"
            ),
            "the changed input"
        );
        assert!(html.contains("Δ/SE"));
        let back = import_run(&html).unwrap();
        assert_eq!(back.run.unwrap().unwrap(), run);
        assert_eq!(back.baseline.unwrap().unwrap(), base);
        // A results document restores its run; a config has none.
        let json = serde_json::to_string(&run).unwrap();
        assert_eq!(import_run(&json).unwrap().run.unwrap().unwrap(), run);
        assert_eq!(import_run(r#"{"samples": 5}"#).unwrap().run, None);
        // Results that do not belong to their config: the config still loads, the run says why not.
        let mut bad = serde_json::to_value(&run).unwrap();
        bad["samples"] = 299.into();
        let i = import_run(&bad.to_string()).unwrap();
        assert_eq!(i.config.samples, Some(300.into()));
        assert_eq!(i.run.unwrap().unwrap_err().field(), "samples");
    }

    #[test]
    fn numbers_do_not_wrap_and_the_last_tick_label_ends_inside_the_chart() {
        let (spec, acc) = small();
        let html = render(&ReportInput::new(&spec, &acc, "g")).unwrap();
        assert!(STYLE.contains("td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"));
        let hist = acc.histogram("body", REPORT_BINS).unwrap();
        let info = outputs(spec.method).into_iter().find(|o| o.key == "body").unwrap();
        let svg = histogram_svg(&hist, &info, None);
        // Every x tick label's right end (middle-anchored: x + half its width) is within the 360-wide box.
        for m in svg.match_indices("text-anchor=\"middle\" font-size=\"11\">") {
            let before = &svg[..m.0];
            let x: f64 = before[before.rfind("<text x=\"").unwrap() + 9..].split('"').next().unwrap().parse().unwrap();
            let label = svg[m.0 + m.1.len()..].split('<').next().unwrap();
            assert!(x + 3.1 * label.chars().count() as f64 <= 360.0, "{label} at {x}");
        }
        assert!(html.contains("text-anchor=\"end\" font-size=\"11\""));
    }

    #[test]
    fn interval_bounds_appear_as_a_table_whiskers_and_embedded_data() {
        use crate::sensitivity::{interval, interval_sequential, IntervalBox};
        let (spec, acc) = small();
        let bx = IntervalBox::from_sigma(&spec, 1.0).unwrap();
        let threaded = interval(&spec, &bx, 2).unwrap();
        // The page (one thread, wasm) and the CLI (threads) compute the same bounds.
        assert_eq!(interval_sequential(&spec, &bx).unwrap(), threaded);
        let html = render(&ReportInput {
            interval: Some(IntervalReport { k: 1.0, result: &threaded }),
            ..ReportInput::new(&spec, &acc, "g")
        })
        .unwrap();
        assert!(html.contains("Interval bounds (mean ± 1.0000·σ)"));
        assert!(html.matches("stroke=\"#CC0000\"").count() >= 12, "whiskers on the histograms that vary");
        let start = html.find("id=\"halfcar-data\">").unwrap() + "id=\"halfcar-data\">".len();
        let end = html[start..].find("</script>").unwrap() + start;
        let v: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
        assert_eq!(v["interval"]["result"], serde_json::to_value(&threaded).unwrap());
    }

    /// A vehicle with coincident modes: the report counts the coupled
    /// samples, names the coupled pairs of the mean vehicle, and its notes
    /// give the thresholds the code uses.
    #[test]
    fn coupled_clusters_are_stated() {
        use crate::modal::cluster::{COUPLING_FULL, COUPLING_ONSET};
        let spec = Config::from_json(
            r#"{"parameters":{"l1":{"mean":1.5},"l2":{"mean":1.5},"ms":{"mean":1500},"Is":{"mean":3375},
                "mu1":{"mean":100},"mu2":{"mean":100},"ks1":{"mean":30000},"ks2":{"mean":30000},
                "kt1":{"mean":200000},"kt2":{"mean":200000},"cs1":{"mean":500},"cs2":{"mean":3000}},"samples":20}"#,
        )
        .unwrap()
        .to_spec()
        .unwrap();
        let acc = spec.run(1).unwrap();
        assert_eq!(acc.summary(spec.seed).modal_coupled, 20);
        let html = render(&ReportInput::new(&spec, &acc, "g")).unwrap();
        assert!(html.contains("kept a cluster of close modes coupled (see the notes): 20."));
        // ε is ~1e13 or infinite: the frequencies coincide to rounding.
        let close = html.split("Close modes: the modal method keeps ").nth(1).unwrap();
        let close = &close[..close.find("coupled").unwrap()];
        assert!(
            close.starts_with("modes 1 and 2 (ε = ") && close.contains("weight 1.0000), modes 3 and 4 (ε = "),
            "{close}"
        );
        assert!(
            html.contains(&format!("exceeds {COUPLING_ONSET}")) && html.contains(&format!("from ε = {COUPLING_FULL}"))
        );
    }

    /// Every input model in the inputs section: each parameter's family,
    /// the sampling, the wheelbase (L = 1.271 + 1.716 m, Table 1), the
    /// correlations and the run's warnings; a config without them says so.
    #[test]
    fn the_inputs_section_states_the_input_models() {
        let spec = Config::from_json(
            r#"{"parameters":{"ms":{"cov":0.1,"distribution":"lognormal"},"ks1":{"cov":0.1},
                "ks2":{"cov":0.1,"distribution":"lognormal"},"cs1":{"cov":0.2,"distribution":"uniform"},
                "cs2":{"cov":0.2,"distribution":"triangular"},"kt1":{"distribution":"fixed"},"l1":{"cov":0.05}},
                "correlation":[{"a":"ks1","b":"ks2","rho":0.5},{"a":"cs1","b":"cs2","rho":-0.3}],
                "geometry":{"wheelbase":"fixed"},"sampling":"sobol","samples":300,"seed":3}"#,
        )
        .unwrap()
        .to_spec()
        .unwrap();
        let acc = spec.run(1).unwrap();
        let html = render(&ReportInput::new(&spec, &acc, "g")).unwrap();
        let inputs = html.split("<h2>Inputs</h2>").nth(1).unwrap();
        let inputs = &inputs[..inputs.find("</section>").unwrap()];
        let family = |sym: &str| {
            let row = inputs.split(&format!("<tr><td>{sym}</td>")).nth(1).unwrap();
            let row = &row[..row.find("</tr>").unwrap()];
            row.rsplit("<td>").next().unwrap().trim_end_matches("</td>").to_string()
        };
        assert!(family("m<sub>s</sub>").starts_with("lognormal (σ<sub>ln</sub>² = ln(1 + n²)"));
        assert_eq!(family("c<sub>s1</sub>"), "uniform on μ ± √3·σ");
        assert_eq!(family("c<sub>s2</sub>"), "symmetric triangular on μ ± √6·σ");
        assert_eq!(family("k<sub>t1</sub>"), "fixed (the mean)");
        assert_eq!(family("k<sub>s1</sub>"), "normal, truncated &gt; 0");
        assert!(inputs.contains("Sampling: scrambled Sobol′ points."));
        assert!(inputs.contains("Wheelbase: fixed: l<sub>2</sub> = L − l<sub>1</sub> with L = 2.9870 m"));
        assert!(inputs.contains(
            "(Gaussian copula; pairs not listed uncorrelated): k<sub>s1</sub>–k<sub>s2</sub> ρ = 0.5, \
             c<sub>s1</sub>–c<sub>s2</sub> ρ = -0.3."
        ));
        // 300 is not a power of two, and a design has no standard errors: two notes.
        assert_eq!(inputs.matches("<p class=\"warn\">Note: ").count(), 2, "{inputs}");
        assert!(inputs.contains("power of two") && inputs.contains("standard errors are not available"));
        // FOSM takes no correlated inputs: its section says so instead of failing the report.
        assert!(html.contains("<h2>Perturbation (FOSM) beside the Monte Carlo</h2><p class=\"note\">Not computed: FOSM estimates do not take correlated inputs"));
        assert!(!inputs.contains(".."), "no doubled full stops");

        let (spec, acc) = small();
        let html = render(&ReportInput::new(&spec, &acc, "g")).unwrap();
        assert!(html.contains(
            "<p>Sampling: random (independent samples). Wheelbase: free: l<sub>1</sub> and l<sub>2</sub> drawn \
             independently (the paper). Correlations of the parameters' underlying normals (Gaussian copula; pairs \
             not listed uncorrelated): none.</p></section>"
        ));
        assert!(!html.contains("Note: "));
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(esc("<img src=x onerror=alert(1)>&\""), "&lt;img src=x onerror=alert(1)&gt;&amp;&quot;");
        let (spec, acc) = small();
        let html = render(&ReportInput::new(&spec, &acc, "<script>alert(1)</script>")).unwrap();
        assert!(!html.contains("<script>alert"));
        assert!(html.contains("\\u003cscript>alert(1)\\u003c/script>"), "embedded JSON must not close its element");
    }

    #[test]
    fn extract_rejects_other_documents() {
        assert!(extract_config("<html></html>").is_err());
        assert!(extract_config("<script type=\"application/json\" id=\"halfcar-data\">{\"format\":\"x\"}</script>")
            .is_err());
    }

    #[test]
    fn nice_ticks_are_round_and_cover_the_range() {
        assert_eq!(nice_ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = nice_ticks(4.31, 5.07, 5);
        assert!(t.first().unwrap() >= &4.31 && t.last().unwrap() <= &5.07 && t.len() >= 3);
    }
}
