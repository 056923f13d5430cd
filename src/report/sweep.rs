//! The report of a speed sweep: its inputs, one chart per ride output against
//! speed (mean and 5–95 % band of the sampled vehicles; for a_v the ISO 2631-1
//! comfort bands behind), the comfort verdict at each speed, and the sweep's
//! JSON embedded (as `halfcar sweep --json` prints it).

use super::{esc, joined, nice_ticks, num, road_sentence, tick_label, DATA_ID, STYLE};
use crate::error::{Error, Result};
use crate::output::SweepOutput;
use crate::ride::COMFORT_SCALE;
use crate::spectral::Response;
use std::fmt::Write;

/// The outputs charted, as r.m.s. values (their mean-square keys).
const CHARTED: [Response; 8] = [
    Response::RideAvSq,
    Response::SeatAccelWk,
    Response::PitchAccelWe,
    Response::SeatAccel,
    Response::FrontSuspension,
    Response::RearSuspension,
    Response::FrontTyreLoad,
    Response::RearTyreLoad,
];

/// The whole report as one HTML document (no scripts, inline SVG).
pub fn render_sweep(doc: &SweepOutput, generated: &str) -> Result<String> {
    let first = *doc.speeds.first().ok_or_else(|| Error::internal("sweep report", "no speeds"))?;
    let spec = doc.spec_at(first)?;
    let mut h = String::with_capacity(128 * 1024);
    let title = format!(
        "halfcar speed sweep — {} speeds from {} to {} m/s, N = {}, seed {}",
        doc.speeds.len(),
        num(first),
        num(*doc.speeds.last().unwrap_or(&first)),
        spec.samples,
        spec.seed
    );
    let _ = write!(
        h,
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta http-equiv=\"Content-Security-Policy\" \
         content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{}</title><style>{}</style></head><body>\
         <header><h1>Stochastic half-car model — speed sweep</h1>\
         <p class=\"meta\">Generated {} by halfcar {} · {} samples per speed · seed {} (the same vehicles at every \
         speed) · method <b>{}</b> · band {}–{} Hz</p></header>",
        esc(&title),
        joined(STYLE),
        esc(generated),
        esc(crate::VERSION),
        spec.samples,
        spec.seed,
        spec.method.name(),
        num(spec.band.hz()[0]),
        num(spec.band.hz()[1]),
    );
    // The inputs as every report lists them: means as typed, CoVs, distributions, the input models.
    let _ = write!(
        h,
        "<section><h2>Inputs</h2>{}<p>{} The speed varies; everything else is the same at every speed.</p>{}\
         <p>Weighted accelerations (ISO 2631-1: W<sub>k</sub> vertical at the seat, \
         W<sub>e</sub> pitch) and a<sub>v</sub> = √(a<sub>wz</sub>² + (0.40 m/rad · a<sub>wθ</sub>)²) are \
         integrated over the run's band.</p></section>",
        super::parameters_table(&spec),
        road_sentence(&spec).replace(&format!("v = {} m/s; ", num(first)), ""),
        super::model_inputs(&spec),
    );
    h.push_str("<section><h2>Against speed</h2><div class=\"grid\">");
    for r in CHARTED {
        let info = r.info();
        let name = if r == Response::RideAvSq { "a_v (ride_av)".to_string() } else { format!("{} r.m.s.", info.key) };
        let _ = write!(
            h,
            "<figure>{}<figcaption>{} — {} ({})</figcaption></figure>",
            sweep_chart(doc, info.key, &name, info.rms_unit, r == Response::RideAvSq),
            esc(&name),
            esc(info.label),
            esc(info.rms_unit)
        );
    }
    h.push_str("</div><p>Line: mean over the sampled vehicles; band: their 5 % to 95 % quantiles.</p></section>");
    h.push_str(
        "<section><h2>Ride comfort at each speed (ISO 2631-1 Annex C)</h2><table><thead><tr><th>v (m/s)</th>\
         <th>a<sub>v</sub> mean (m/s²)</th><th>5 %</th><th>95 %</th>",
    );
    for b in COMFORT_SCALE {
        let _ = write!(h, "<th>{}</th>", esc(b.words));
    }
    h.push_str("<th>verdict</th></tr></thead><tbody>");
    for run in &doc.runs {
        let av = run.rms.get(Response::RideAvSq.info().key);
        let _ = write!(
            h,
            "<tr><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>",
            num(run.speed),
            av.map_or("–".into(), |s| num(s.mean)),
            av.map_or("–".into(), |s| num(s.p05)),
            av.map_or("–".into(), |s| num(s.p95)),
        );
        let comfort = run.comfort.get("ride_av");
        for k in 0..COMFORT_SCALE.len() {
            let share =
                comfort.and_then(|c| c.bands.get(k)).map_or("–".into(), |b| format!("{} %", num(100.0 * b.share)));
            let _ = write!(h, "<td class=\"n\">{share}</td>");
        }
        let _ = write!(h, "<td>{}</td></tr>", comfort.map_or(String::new(), |c| esc(&c.verdict)));
    }
    h.push_str("</tbody></table>");
    if !doc.comfort_reading.is_empty() {
        let _ = write!(h, "<p class=\"reading\">{}</p>", esc(&doc.comfort_reading));
    }
    h.push_str("</section>");
    h.push_str(&super::terms_section());
    let json = serde_json::to_string(doc)
        .map_err(|e| Error::internal("sweep report", format!("cannot serialise the embedded data: {e}")))?;
    let _ = writeln!(
        h,
        "<script type=\"application/json\" id=\"{DATA_ID}\">{}</script></body></html>",
        json.replace('<', "\\u003c")
    );
    Ok(h)
}

/// One output's r.m.s. against speed as inline SVG: the 5–95 % band, the mean,
/// and with `comfort` the ISO 2631-1 reaction limits as shaded bands behind.
fn sweep_chart(doc: &SweepOutput, key: &str, name: &str, unit: &str, comfort: bool) -> String {
    let (w, h) = (360.0, 230.0);
    let (ml, mr, mt, mb) = (56.0, 14.0, 10.0, 40.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let pts: Vec<(f64, f64, f64, f64)> = doc
        .runs
        .iter()
        .filter_map(|r| r.rms.get(key).map(|s| (r.speed, s.p05, s.mean, s.p95)))
        .filter(|p| p.1.is_finite() && p.2.is_finite() && p.3.is_finite())
        .collect();
    let mut s = format!("<svg viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"{} against speed\">", esc(name));
    if pts.len() < 2 {
        let _ = write!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">no values</text></svg>", w / 2.0, h / 2.0);
        return s;
    }
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    let ymax = pts.iter().map(|p| p.3).fold(0.0, f64::max) * 1.08;
    let ymax = if ymax > 0.0 { ymax } else { 1.0 };
    let xs = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
    let ys = |y: f64| mt + ph - (y / ymax).clamp(0.0, 1.0) * ph;
    if comfort {
        // Shade alternately up to each reaction's upper limit, labelled at the right.
        let mut lo = 0.0;
        for (k, r) in COMFORT_SCALE.iter().enumerate() {
            let hi = r.hi_m_s2.min(ymax);
            if lo >= ymax {
                break;
            }
            let fill = if k % 2 == 0 { "#f3f3f3" } else { "#e6e6e6" };
            let height = ys(lo) - ys(hi);
            let _ = write!(
                s,
                "<rect x=\"{ml}\" y=\"{:.1}\" width=\"{pw}\" height=\"{height:.1}\" fill=\"{fill}\"/>",
                ys(hi)
            );
            // Labelled where the band is tall enough for a line of text (the limits, up to a_v < hi).
            if height >= 12.0 {
                let _ = write!(
                    s,
                    "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"9\" fill=\"#555\">{}</text>",
                    ml + pw - 3.0,
                    ys(hi) + 10.0,
                    esc(r.words)
                );
            }
            lo = r.hi_m_s2;
        }
    }
    super::y_grid(&mut s, &nice_ticks(0.0, ymax, 5), ymax, ys, ml, pw, "#ddd");
    let xt = nice_ticks(x0, x1, 5);
    let xstep = if xt.len() > 1 { xt[1] - xt[0] } else { x1 - x0 };
    for x in &xt {
        let anchor = if xs(*x) > ml + pw - 12.0 { "end" } else { "middle" };
        let _ = write!(
            s,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"{anchor}\" font-size=\"11\">{}</text>",
            xs(*x),
            mt + ph + 15.0,
            tick_label(*x, xstep)
        );
    }
    let upper: Vec<String> = pts.iter().map(|p| format!("{:.1},{:.1}", xs(p.0), ys(p.3))).collect();
    let lower: Vec<String> = pts.iter().rev().map(|p| format!("{:.1},{:.1}", xs(p.0), ys(p.1))).collect();
    let mean: Vec<String> = pts.iter().map(|p| format!("{:.1},{:.1}", xs(p.0), ys(p.2))).collect();
    let _ = write!(
        s,
        "<polygon points=\"{} {}\" fill=\"#56B4E9\" fill-opacity=\"0.35\" stroke=\"#56B4E9\" stroke-width=\"0.8\"/>\
         <polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.8\"/>\
         <g stroke=\"#333\"><line x1=\"{ml}\" y1=\"{b}\" x2=\"{r}\" y2=\"{b}\"/><line x1=\"{ml}\" y1=\"{mt}\" x2=\"{ml}\" y2=\"{b}\"/></g>\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">speed v (m/s)</text>\
         <text transform=\"translate(12 {}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">{} ({})</text></svg>",
        upper.join(" "),
        lower.join(" "),
        mean.join(" "),
        ml + pw / 2.0,
        h - 6.0,
        mt + ph / 2.0,
        esc(name),
        esc(unit),
        b = mt + ph,
        r = ml + pw,
    );
    s
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::super::tests::{inputs_of, TYPED};
    use super::*;
    use crate::config::Config;

    /// The sweep report's inputs as every report's: the means as typed, the CoVs and the
    /// distributions (issue 29: it listed only the CoVs), and the input models.
    #[test]
    fn the_sweep_report_lists_means_covs_and_distributions() {
        let spec = Config::from_json(&TYPED.replace("300", "40")).unwrap().to_spec().unwrap();
        let doc = SweepOutput::run(&spec, &crate::sweep::Speeds::new(10.0, 20.0, 2).unwrap(), 1).unwrap();
        let html = render_sweep(&doc, "g").unwrap();
        let inputs = inputs_of(&html);
        for cell in ["<td class=\"n\">3443.05</td>", "<td class=\"n\">123456.7</td>", "<td class=\"n\">0.0123456</td>"]
        {
            assert!(inputs.contains(cell), "{cell} in {inputs}");
        }
        assert!(inputs.contains("lognormal (σ<sub>ln</sub>²") && inputs.contains("uniform on μ ± √3·σ"));
        assert!(inputs.contains("normal, truncated &gt; 0"), "the others' family");
        assert!(inputs.contains("Sampling: random") && inputs.contains("Wheelbase: free"));
        // The comfort verdicts read in one sentence under their table.
        assert!(doc.comfort_reading.starts_with("The comfort verdict "), "{}", doc.comfort_reading);
        assert!(html.contains(&format!("<p class=\"reading\">{}</p>", esc(&doc.comfort_reading))));
        // The terms it uses, in the page's words.
        assert!(
            html.contains("<h2>Terms</h2>") && html.contains("<dt id=\"term-rms\">r.m.s.</dt><dd>root mean square")
        );
    }
}
