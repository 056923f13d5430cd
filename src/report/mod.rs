//! Single-file HTML reports: one renderer for the CLI (`halfcar report`) and
//! the page ("Download report"), so the two cannot drift apart.
//!
//! The report needs no script and no network: tables and inline SVG charts
//! (vector, so they print sharply), print styles for A4/Letter, a strict
//! Content-Security-Policy, and the config and summary embedded as JSON so
//! that the calculator can import the report and reproduce the run.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::montecarlo::{outputs, Accumulator, OutputInfo, RunSpec};
use crate::output::{MeanVehicle, RunOutput};
use crate::params::Param;
use crate::sensitivity::IntervalResult;
use crate::stats::Histogram;
use crate::study::RowComparison;
use serde::Serialize;
use std::fmt::Write;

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
    let mut h = String::with_capacity(256 * 1024);
    let title = format!("halfcar report — N = {}, seed {}, {} method", spec.samples, spec.seed, spec.method.name());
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
    if summary.samples != spec.samples {
        let _ = write!(h, "<p class=\"warn\">Partial run: {} of {} samples merged.</p>", summary.samples, spec.samples);
    }

    // Inputs.
    h.push_str(
        "<section><h2>Inputs</h2><table><thead><tr><th>parameter</th><th>meaning</th><th>mean</th><th>CoV σ/μ</th>\
         <th>unit</th><th>distribution</th></tr></thead><tbody>",
    );
    for p in Param::ALL {
        let i = p.info();
        let s = spec.uncertainty.spec(p);
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td>\
             <td>normal, truncated &gt; 0</td></tr>",
            esc(i.symbol),
            esc(i.label),
            num(s.mean),
            num(s.cov),
            esc(i.unit)
        );
    }
    let _ = write!(
        h,
        "</tbody></table><p>Road: two-sided displacement PSD S(ω) = A<sub>b</sub>·v/ω² with A<sub>b</sub> = {} m, \
         v = {} m/s; front and rear tracks independent. Band of integration {}–{} rad/s. Method: {}. N = {}, \
         seed {}. Redraws from truncation at zero: {}. Samples whose band integrals used the quadrature \
         fallback: {}. Samples whose modal analysis kept a cluster of close modes coupled (see the notes): \
         {}.</p></section>",
        num(spec.road.a_b),
        num(spec.road.speed),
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
    h.push_str("</section>");

    // Results.
    h.push_str(
        "<section><h2>Results</h2><table><thead><tr><th>output</th><th>unit</th><th>mean</th><th>std (N−1)</th>\
         <th>CoV</th><th>5 %</th><th>50 %</th><th>95 %</th><th>s.e. of mean</th></tr></thead><tbody>",
    );
    for o in &infos {
        if let Some(s) = summary.outputs.get(&o.key) {
            let _ = write!(
                h,
                "<tr><td title=\"{}\">{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
                 <td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
                 <td class=\"n\">{}</td></tr>",
                esc(&o.label),
                esc(&o.key),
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
        "</tbody></table><p class=\"note\">Quantiles and histograms use the first {} samples.</p></section>",
        summary.quantile_samples
    );

    // Histograms.
    h.push_str("<section><h2>Distributions</h2><div class=\"grid\">");
    for o in &infos {
        if let Some(hist) = input.acc.histogram(&o.key, REPORT_BINS) {
            let bounds = input
                .interval
                .and_then(|iv| iv.result.outputs.get(&o.key))
                .map(|b| (b.bound_lower, b.bound_upper, b.vertex_exact));
            let _ = write!(
                h,
                "<figure>{}<figcaption>{} — {}</figcaption></figure>",
                histogram_svg(&hist, o, bounds),
                esc(&o.key),
                esc(&o.label)
            );
        }
    }
    h.push_str("</div></section>");

    if let Some(iv) = input.interval {
        h.push_str(&interval_table(iv, &infos));
    }
    if let Some(rows) = input.study {
        h.push_str(&study_tables(rows));
    }

    h.push_str(&joined(NOTES));
    let data = Embedded {
        format: "halfcar-report-1",
        generated: input.generated,
        run,
        study: input.study,
        interval: input.interval,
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

/// The config of a document the page imports, read as strictly as `halfcar
/// run --config` reads one: a config, a results document (its `config`), or a
/// halfcar report (the config embedded in it, [`extract_config`]).
pub fn import_document(text: &str) -> Result<(Config, Source)> {
    let body = text.trim_start_matches(['\u{feff}', ' ', '\t', '\r', '\n']);
    if body.starts_with('<') {
        return Ok((extract_config(body)?, Source::Report));
    }
    let v = crate::config::text::parse_json_limited(body, MAX_IMPORT_BYTES)?;
    match v.get("version") {
        Some(_) => {
            let cfg = v
                .get("config")
                .cloned()
                .ok_or_else(|| Error::parse(".", "a results document (it has a `version`) without its `config`"))?;
            Ok((Config::from_value(cfg).map_err(|e| prefixed("config", e))?, Source::Results))
        }
        None if body.len() > crate::config::MAX_JSON_BYTES => {
            Err(Error::parse(".", format!("document larger than {} bytes", crate::config::MAX_JSON_BYTES)))
        }
        None => Ok((Config::from_value(v)?, Source::Config)),
    }
}

/// `e` with its field under `prefix` (`config.parameters.ms.cov`).
fn prefixed(prefix: &str, e: Error) -> Error {
    let under = |f: &str| if f.is_empty() || f == "." { prefix.to_string() } else { format!("{prefix}.{f}") };
    match e {
        Error::Invalid { field, value, rule } => Error::Invalid { field: under(&field), value, rule },
        Error::Parse { field, message } => Error::Parse { field: under(&field), message },
        other => other,
    }
}

/// Read the embedded config back out of a report (for "import report").
pub fn extract_config(html: &str) -> Result<Config> {
    let marker = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let bad = |m: &str| Error::parse("report", m);
    let start = html.find(&marker).ok_or_else(|| bad("no embedded halfcar data: not a halfcar report"))? + marker.len();
    let end = html[start..].find("</script>").ok_or_else(|| bad("the embedded data is not terminated"))? + start;
    let v = crate::config::text::parse_json_limited(&html[start..end], MAX_IMPORT_BYTES)
        .map_err(|e| bad(&format!("embedded data: {e}")))?;
    if v.get("format").and_then(|f| f.as_str()) != Some("halfcar-report-1") {
        return Err(bad("unknown report format"));
    }
    let cfg = v.get("config").cloned().ok_or_else(|| bad("the embedded data has no config"))?;
    Config::from_value(cfg)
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
                    None => ("na", "units unknown".into()),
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
        let _ = write!(
            s,
            "<line x1=\"{0:.2}\" y1=\"{1}\" x2=\"{0:.2}\" y2=\"{2}\" stroke=\"#333\"/>\
             <text x=\"{0:.2}\" y=\"{3}\" text-anchor=\"middle\" font-size=\"11\">{4}</text>",
            xs(*t),
            mt + ph,
            mt + ph + 4.0,
            mt + ph + 16.0,
            esc(&tick_label(*t, step))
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

    #[test]
    fn report_round_trips_its_config_and_has_no_external_references() {
        let (spec, acc) = small();
        let html = render(&ReportInput {
            spec: &spec,
            acc: &acc,
            generated: "2026-01-01T00:00:00Z",
            study: None,
            interval: None,
        })
        .unwrap();
        assert_eq!(extract_config(&html).unwrap().to_spec().unwrap(), spec);
        for bad in ["http://", "https://", "src=", "<script src", "@import", "url("] {
            assert!(!html.contains(bad), "report references {bad}");
        }
        assert_eq!(html.matches("<svg").count(), outputs(spec.method).len());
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
            spec: &spec,
            acc: &acc,
            generated: "g",
            study: None,
            interval: Some(IntervalReport { k: 1.0, result: &threaded }),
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
        let html =
            render(&ReportInput { spec: &spec, acc: &acc, generated: "g", study: None, interval: None }).unwrap();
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

    #[test]
    fn text_is_escaped() {
        assert_eq!(esc("<img src=x onerror=alert(1)>&\""), "&lt;img src=x onerror=alert(1)&gt;&amp;&quot;");
        let (spec, acc) = small();
        let html = render(&ReportInput {
            spec: &spec,
            acc: &acc,
            generated: "<script>alert(1)</script>",
            study: None,
            interval: None,
        })
        .unwrap();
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
