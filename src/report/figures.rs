//! The report's figures besides the histograms, as inline SVG: the mean
//! vehicle's mode shapes drawn as the half car, and the response PSDs of the
//! mean vehicle with the Monte-Carlo 5–95 % band. Only drawing: the numbers
//! come from [`MeanVehicle`] and [`PsdBand`].

use super::{esc, num};
use crate::output::{MeanVehicle, PsdBand, PsdCurves};
use std::fmt::Write;

const W: f64 = 340.0;
const H: f64 = 200.0;
const GROUND: f64 = 186.0;
const WHEEL_Y: f64 = 150.0;
const WHEEL_R: f64 = 15.0;
const BODY_Y: f64 = 70.0;
/// Pixels of the largest component of a mode shape.
const AMP: f64 = 30.0;

/// A spring between (x, y0) and (x, y1) as polyline points.
fn zigzag(x: f64, y0: f64, y1: f64, turns: usize, half: f64) -> String {
    let lead = (y1 - y0) * 0.15;
    let step = (y1 - y0 - 2.0 * lead) / (2 * turns) as f64;
    let mut pts = vec![(x, y0), (x, y0 + lead)];
    for i in 0..2 * turns {
        pts.push((x + if i % 2 == 0 { half } else { -half }, y0 + lead + step * (i as f64 + 0.5)));
    }
    pts.push((x, y1 - lead));
    pts.push((x, y1));
    pts.iter().map(|(a, b)| format!("{a:.1},{b:.1}")).collect::<Vec<_>>().join(" ")
}

/// The half car with offsets `d` (pixels, down positive) of [front body,
/// front wheel, rear body, rear wheel]; `moved` draws it solid, else dashed.
fn car(xr: f64, xf: f64, d: [f64; 4], moved: bool) -> String {
    let [bf, wf, br, wr] = d;
    let mut s = String::new();
    let (body, wheel) = if moved {
        (
            "stroke=\"#0072B2\" stroke-width=\"10\" stroke-linecap=\"round\"",
            "fill=\"#333\" stroke=\"#000\" stroke-width=\"2\"",
        )
    } else {
        (
            "stroke=\"#9aa0a8\" stroke-width=\"10\" stroke-dasharray=\"6 5\" stroke-linecap=\"round\"",
            "fill=\"none\" stroke=\"#9aa0a8\" stroke-width=\"2\" stroke-dasharray=\"4 4\"",
        )
    };
    let _ =
        write!(s, "<line x1=\"{xr:.1}\" y1=\"{:.1}\" x2=\"{xf:.1}\" y2=\"{:.1}\" {body}/>", BODY_Y + br, BODY_Y + bf);
    if moved {
        for (x, top, w) in [(xf, bf, wf), (xr, br, wr)] {
            let _ = write!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#D55E00\" stroke-width=\"2.2\"/>\
                 <polyline points=\"{}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.8\"/>",
                zigzag(x, BODY_Y + top + 5.0, WHEEL_Y + w - WHEEL_R, 5, 7.0),
                zigzag(x, WHEEL_Y + w + WHEEL_R, GROUND, 3, 5.0)
            );
        }
    }
    for (x, w) in [(xf, wf), (xr, wr)] {
        let _ = write!(s, "<circle cx=\"{x:.1}\" cy=\"{:.1}\" r=\"{WHEEL_R}\" {wheel}/>", WHEEL_Y + w);
    }
    s
}

/// The four mode shapes of the mean vehicle, one figure each: undeformed
/// (dashed) and displaced by the mass-normalised shape, scaled to be visible.
pub fn mode_shapes(mv: &MeanVehicle) -> String {
    let (l1, l2) = (mv.parameters["l1"], mv.parameters["l2"]);
    let span = W - 90.0;
    let xr = 45.0;
    let xf = xr + span;
    let xcg = xr + l2 * span / (l1 + l2);
    let mut s = String::from("<div class=\"grid modes\">");
    for (j, shape) in mv.shapes_paper.iter().enumerate() {
        let big = shape.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let k = if big > 0.0 { AMP / big } else { 0.0 };
        let d = shape.map(|v| -v * k);
        let desc = format!(
            "Mode {} shape (x_s1, x_u1, x_s2, x_u2) = ({})",
            j + 1,
            shape.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", ")
        );
        let _ = write!(
            s,
            "<figure><svg viewBox=\"0 0 {W} {H}\" role=\"img\" aria-label=\"{d0}\"><title>{d0}</title>\
             <line x1=\"10\" y1=\"{GROUND}\" x2=\"{}\" y2=\"{GROUND}\" stroke=\"#666\" stroke-width=\"2\"/>{}{}\
             <path d=\"M{:.1},{:.1} L{:.1},{:.1} L{xcg:.1},{:.1} Z\" fill=\"#E69F00\"/>\
             <text x=\"{xcg:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\">CG</text>\
             <text x=\"{xr}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">rear</text>\
             <text x=\"{xf}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">front</text></svg>\
             <figcaption><b>Mode {}</b> · f = {} Hz · ω = {} rad/s · ζ = {}</figcaption></figure>",
            W - 10.0,
            car(xr, xf, [0.0; 4], false),
            car(xr, xf, d, true),
            xcg - 6.0,
            BODY_Y - 14.0,
            xcg + 6.0,
            BODY_Y - 14.0,
            BODY_Y - 6.0,
            BODY_Y - 18.0,
            j + 1,
            num(mv.frequency_hz[j]),
            num(mv.omega_rad_s[j]),
            num(mv.zeta[j]),
            d0 = esc(&desc),
        );
    }
    s.push_str("</div>");
    s
}

/// A power of ten as a tick label: `1e-3`, `0.01`, `1`, `100`, `1e4`.
fn decade_label(e: i32) -> String {
    if (-2..=3).contains(&e) {
        let x = libm::pow(10.0, e as f64);
        if e < 0 {
            format!("{x:.*}", (-e) as usize)
        } else {
            format!("{x:.0}")
        }
    } else {
        format!("1e{e}")
    }
}

/// One response's PSD on log–log axes: the 5–95 % band over the first
/// samples (shaded), their median (dashed) and the mean vehicle (black).
pub fn psd_figure(psd: &PsdBand, c: &PsdCurves, key: &str) -> String {
    let (w, h) = (360.0, 230.0);
    let (ml, mr, mt, mb) = (52.0, 14.0, 10.0, 40.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let om = &psd.omega_rad_s;
    let positive = |v: &f64| v.is_finite() && *v > 0.0;
    let all = || c.p05.iter().chain(&c.p95).chain(&c.mean_vehicle).chain(&c.p50).copied().filter(positive);
    let (ymin, ymax) = all().fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
    let mut s = String::new();
    let _ =
        write!(s, "<svg viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"power spectral density of {}\">", esc(key));
    if om.len() < 2 || !(ymax > ymin) || !positive(&om[0]) {
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\">no positive PSD to draw</text></svg>",
            w / 2.0,
            h / 2.0
        );
        return s;
    }
    let (x0, x1) = (libm::log10(om[0]), libm::log10(om[om.len() - 1]));
    let (y0, y1) = (libm::floor(libm::log10(ymin)), libm::ceil(libm::log10(ymax)));
    let y1 = if y1 > y0 { y1 } else { y0 + 1.0 };
    let xs = |x: f64| ml + (libm::log10(x) - x0) / (x1 - x0) * pw;
    let ys = |y: f64| mt + ph - (libm::log10(y) - y0) / (y1 - y0) * ph;
    let line = |v: &[f64]| -> String {
        om.iter()
            .zip(v)
            .filter(|(_, y)| positive(y))
            .map(|(x, y)| format!("{:.1},{:.1}", xs(*x), ys(*y)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    // Grid and ticks at the decades (every k-th labelled when there are many).
    let ydec: Vec<i32> = (y0 as i32..=y1 as i32).collect();
    let ky = ydec.len().div_ceil(6);
    for (i, e) in ydec.iter().enumerate() {
        let y = mt + ph - (*e as f64 - y0) / (y1 - y0) * ph;
        let _ = write!(s, "<line x1=\"{ml}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#e3e3e3\"/>", ml + pw);
        if i % ky == 0 {
            let _ = write!(
                s,
                "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"11\">{}</text>",
                ml - 5.0,
                y + 4.0,
                decade_label(*e)
            );
        }
    }
    for e in libm::ceil(x0) as i32..=libm::floor(x1) as i32 {
        let x = ml + (e as f64 - x0) / (x1 - x0) * pw;
        let anchor = if x > ml + pw - 12.0 { "end" } else { "middle" };
        let _ = write!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{mt}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#e3e3e3\"/>\
             <text x=\"{x:.1}\" y=\"{}\" text-anchor=\"{anchor}\" font-size=\"11\">{}</text>",
            mt + ph,
            mt + ph + 15.0,
            decade_label(e)
        );
    }
    // The band: p95 forwards, p05 backwards.
    let upper = line(&c.p95);
    let lower: Vec<String> = om
        .iter()
        .zip(&c.p05)
        .rev()
        .filter(|(_, y)| positive(y))
        .map(|(x, y)| format!("{:.1},{:.1}", xs(*x), ys(*y)))
        .collect();
    let _ = write!(
        s,
        "<polygon points=\"{upper} {}\" fill=\"#56B4E9\" fill-opacity=\"0.35\" stroke=\"#56B4E9\" stroke-width=\"0.8\"/>\
         <polyline points=\"{}\" fill=\"none\" stroke=\"#E69F00\" stroke-width=\"1.8\" stroke-dasharray=\"6 4\"/>\
         <polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.8\"/>",
        lower.join(" "),
        line(&c.p50),
        line(&c.mean_vehicle)
    );
    let _ = write!(
        s,
        "<g stroke=\"#333\"><line x1=\"{ml}\" y1=\"{b}\" x2=\"{r}\" y2=\"{b}\"/><line x1=\"{ml}\" y1=\"{mt}\" x2=\"{ml}\" y2=\"{b}\"/></g>\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">ω (rad/s)</text>\
         <text transform=\"translate(12 {}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">PSD ({})</text></svg>",
        ml + pw / 2.0,
        h - 6.0,
        mt + ph / 2.0,
        esc(&c.unit),
        b = mt + ph,
        r = ml + pw,
    );
    s
}

/// A running estimate against N (the report's convergence chart, as the
/// page draws it): the estimate after each merged batch (a line) inside its
/// 95 % interval (shaded), with `label` on the y axis. The points without an
/// interval (N < 2 for the mean, N < 4 for the std) are drawn without band.
pub fn trace_figure(samples: &[u64], value: &[f64], lo: &[Option<f64>], hi: &[Option<f64>], label: &str) -> String {
    let (w, h) = (360.0, 220.0);
    let (ml, mr, mt, mb) = (62.0, 14.0, 10.0, 40.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let mut s = String::new();
    let _ = write!(s, "<svg viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"running {} against N\">", esc(label));
    let finite = |v: &f64| v.is_finite();
    let all = value.iter().chain(lo.iter().flatten()).chain(hi.iter().flatten()).copied().filter(finite);
    let (ymin, ymax) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if samples.is_empty() || !ymin.is_finite() {
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\">no batch merged</text></svg>",
            w / 2.0,
            h / 2.0
        );
        return s;
    }
    let (x0, x1) = (0.0, samples[samples.len() - 1] as f64);
    let pad = if ymax > ymin { 0.05 * (ymax - ymin) } else { 0.5 * ymin.abs().max(1e-300) };
    let (y0, y1) = (ymin - pad, ymax + pad);
    let xs = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
    let ys = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
    let banded: Vec<(f64, f64, f64)> =
        samples.iter().zip(lo.iter().zip(hi)).filter_map(|(&n, (a, b))| Some((n as f64, (*a)?, (*b)?))).collect();
    if banded.len() > 1 {
        let upper: Vec<String> = banded.iter().map(|(n, _, b)| format!("{:.1},{:.1}", xs(*n), ys(*b))).collect();
        let lower: Vec<String> = banded.iter().rev().map(|(n, a, _)| format!("{:.1},{:.1}", xs(*n), ys(*a))).collect();
        let _ = write!(
            s,
            "<polygon points=\"{} {}\" fill=\"#56B4E9\" fill-opacity=\"0.35\" stroke=\"#56B4E9\" stroke-width=\"0.8\"/>",
            upper.join(" "),
            lower.join(" ")
        );
    }
    let line: Vec<String> =
        samples.iter().zip(value).map(|(&n, v)| format!("{:.1},{:.1}", xs(n as f64), ys(*v))).collect();
    if line.len() == 1 {
        let _ = write!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"#000\"/>", xs(x1), ys(value[0]));
    } else {
        let _ =
            write!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.6\"/>", line.join(" "));
    }
    super::y_grid(&mut s, &super::nice_ticks(y0, y1, 4), y1 - y0, ys, ml, pw, "#e3e3e3");
    let xt = super::nice_ticks(x0, x1, 4);
    let xstep = if xt.len() > 1 { xt[1] - xt[0] } else { x1 };
    for t in &xt {
        let x = xs(*t);
        let anchor = if x > ml + pw - 12.0 { "end" } else { "middle" };
        let _ = write!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{b}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#333\"/>\
             <text x=\"{x:.1}\" y=\"{}\" text-anchor=\"{anchor}\" font-size=\"11\">{}</text>",
            mt + ph + 4.0,
            mt + ph + 16.0,
            esc(&super::tick_label(*t, xstep)),
            b = mt + ph,
        );
    }
    let _ = write!(
        s,
        "<g stroke=\"#333\"><line x1=\"{ml}\" y1=\"{b}\" x2=\"{r}\" y2=\"{b}\"/><line x1=\"{ml}\" y1=\"{mt}\" x2=\"{ml}\" y2=\"{b}\"/></g>\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">N (samples merged)</text>\
         <text transform=\"translate(12 {}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">{}</text></svg>",
        ml + pw / 2.0,
        h - 6.0,
        mt + ph / 2.0,
        esc(label),
        b = mt + ph,
        r = ml + pw,
    );
    s
}
