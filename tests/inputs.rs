//! The input models of issue 18 end to end: distributions, the Gaussian
//! copula, the fixed wheelbase and the sampling schemes, through the config
//! reader, the draw and the CLI; with their statistical checks against
//! closed forms and their bad-input messages.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{halfcar, write_config};
use halfcar::config::Config;
use halfcar::montecarlo::RunSpec;
use halfcar::params::Param;
use halfcar::stats::Moments;

fn spec(text: &str) -> RunSpec {
    Config::from_json(text).and_then(|c| c.to_spec()).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn error(text: &str) -> halfcar::Error {
    match Config::from_json(text).and_then(|c| c.to_spec()) {
        Ok(_) => panic!("{text} was accepted"),
        Err(e) => e,
    }
}

/// The twelve parameters with CoV `cov` and `extra` entries merged in.
fn all_cov(cov: f64, distribution: &str) -> String {
    Param::ALL
        .iter()
        .map(|p| format!("\"{}\":{{\"cov\":{cov},\"distribution\":\"{distribution}\"}}", p.key()))
        .collect::<Vec<_>>()
        .join(",")
}

fn draws(s: &RunSpec, n: u64) -> Vec<[f64; 12]> {
    let sampler = s.sampler();
    (0..n).map(|i| *sampler.draw(i).unwrap().0.as_array()).collect()
}

fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let syy: f64 = y.iter().map(|b| (b - my) * (b - my)).sum();
    sxy / (sxx * syy).sqrt()
}

fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    for (k, &i) in idx.iter().enumerate() {
        r[i] = k as f64;
    }
    r
}

fn column(d: &[[f64; 12]], p: Param) -> Vec<f64> {
    d.iter().map(|x| x[p.index()]).collect()
}

/// `fixed` with CoV 0 is the paper's draw bit for bit (it is a normal with
/// σ = 0), and a run that changes only a family keeps the other parameters'
/// values (the same normals; for CoV 0.1 the truncated inverse is μ + σz).
#[test]
fn changing_a_family_keeps_the_other_draws() {
    let base = spec(&format!("{{\"parameters\":{{{}}},\"samples\":2000,\"seed\":3}}", all_cov(0.1, "normal")));
    let fixed = spec(r#"{"parameters":{"ms":{"cov":0.1},"cs1":{"distribution":"fixed"}},"samples":10,"seed":3}"#);
    let normal0 = spec(r#"{"parameters":{"ms":{"cov":0.1},"cs1":{"cov":0}},"samples":10,"seed":3}"#);
    assert_eq!(draws(&fixed, 10), draws(&normal0, 10));
    let mut text = format!("{{\"parameters\":{{{}}},\"samples\":2000,\"seed\":3}}", all_cov(0.1, "normal"));
    text = text.replace(
        "\"ks1\":{\"cov\":0.1,\"distribution\":\"normal\"}",
        "\"ks1\":{\"cov\":0.1,\"distribution\":\"lognormal\"}",
    );
    let logn = spec(&text);
    let (a, b) = (draws(&base, 2000), draws(&logn, 2000));
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        for p in Param::ALL {
            if p != Param::Ks1 {
                assert_eq!(x[p.index()].to_bits(), y[p.index()].to_bits(), "sample {i} {}", p.key());
            }
        }
        // ks1 = exp(μ_ln + σ_ln z) for the same z: the same rank order as the normal's.
        let z = (x[Param::Ks1.index()] - 66824.4) / (0.1 * 66824.4);
        let (s2, mu) = ((1.0f64 + 0.01).ln(), 66824.4f64);
        let want = (mu.ln() - s2 / 2.0 + s2.sqrt() * z).exp();
        assert!((y[Param::Ks1.index()] / want - 1.0).abs() < 1e-12, "sample {i}");
    }
}

/// Every family has its mean and σ within 4.5 standard errors over 40 000
/// random draws, and with LHS (where the error is far smaller) within the
/// same bound.
#[test]
fn every_family_has_its_mean_and_cov() {
    for scheme in ["random", "lhs", "sobol"] {
        for d in ["normal", "lognormal", "uniform", "triangular"] {
            let n = 40_000u64;
            let s = spec(&format!(
                "{{\"parameters\":{{\"ks2\":{{\"cov\":0.3,\"distribution\":\"{d}\"}}}},\"samples\":{n},\"sampling\":\"{scheme}\",\"seed\":8}}"
            ));
            let mut m = Moments::default();
            for x in draws(&s, n) {
                m.push(x[Param::Ks2.index()]);
            }
            let marginal = s.uncertainty.marginal(Param::Ks2);
            let (mu, sigma) = (marginal.mean(), marginal.std());
            let se = sigma / (n as f64).sqrt();
            assert!((m.mean() - mu).abs() < 4.5 * se, "{scheme} {d}: mean {} vs {mu}", m.mean());
            // σ's standard error: σ √((κ − 1)/(4n)), κ ≤ 10 for these (lognormal n = 0.3: 4.6).
            assert!((m.std() - sigma).abs() < 4.5 * sigma * (9.0 / (4.0 * n as f64)).sqrt(), "{scheme} {d}: std");
            if d != "normal" {
                assert!((mu / 18615.0 - 1.0).abs() < 1e-14 && (sigma / (0.3 * 18615.0) - 1.0).abs() < 1e-13, "{d}");
            }
        }
    }
}

/// The Gaussian copula: for normal marginals ρ is the Pearson correlation;
/// for lognormal ones the correlation of the logarithms; for uniform ones
/// Spearman's ρ_S = (6/π) asin(ρ/2) (Pearson's closed form for the normal
/// scores' ranks). Each within 4.5 standard errors ((1 − ρ²)/√n) over 40 000
/// draws, for random sampling and for Sobol' points through the copula.
#[test]
fn the_copula_gives_the_requested_correlations() {
    let n = 40_000u64;
    let pairs = r#"[{"a":"ks1","b":"ks2","rho":0.6},{"a":"ms","b":"Is","rho":-0.4},{"a":"kt2","b":"ks2","rho":0.3}]"#;
    let se = |rho: f64| 4.5 * (1.0 - rho * rho) / (n as f64).sqrt();
    for scheme in ["random", "sobol"] {
        for d in ["normal", "lognormal", "uniform"] {
            let s = spec(&format!(
                "{{\"parameters\":{{{}}},\"correlation\":{pairs},\"sampling\":\"{scheme}\",\"samples\":{n},\"seed\":4}}",
                all_cov(0.1, d)
            ));
            let x = draws(&s, n);
            let cases: [(Param, Param, f64); 4] = [
                (Param::Ks1, Param::Ks2, 0.6),
                (Param::Ms, Param::Is, -0.4),
                (Param::Kt2, Param::Ks2, 0.3),
                (Param::Cs1, Param::Ks1, 0.0),
            ];
            for (a, b, rho) in cases {
                let (xa, xb) = (column(&x, a), column(&x, b));
                let (got, want) = match d {
                    "normal" => (pearson(&xa, &xb), rho),
                    "lognormal" => {
                        let ln = |v: &[f64]| v.iter().map(|t| t.ln()).collect::<Vec<_>>();
                        (pearson(&ln(&xa), &ln(&xb)), rho)
                    }
                    _ => (pearson(&ranks(&xa), &ranks(&xb)), 6.0 / std::f64::consts::PI * (rho / 2.0).asin()),
                };
                assert!((got - want).abs() < se(want), "{scheme} {d} {}–{}: {got} vs {want}", a.key(), b.key());
            }
        }
    }
}

/// A fixed wheelbase: l2 = L − l1 for every sample, the same l1 as the free
/// run's, and the errors of the rules.
#[test]
fn a_fixed_wheelbase_moves_the_centre_of_gravity() {
    let free = spec(r#"{"parameters":{"l1":{"cov":0.1}},"samples":500,"seed":2}"#);
    let fixed = spec(r#"{"parameters":{"l1":{"cov":0.1}},"geometry":{"wheelbase":"fixed"},"samples":500,"seed":2}"#);
    let wheelbase = 1.271 + 1.716;
    for (a, b) in draws(&free, 500).iter().zip(draws(&fixed, 500)) {
        assert_eq!(a[Param::L1.index()], b[Param::L1.index()]);
        assert_eq!(a[Param::L2.index()], 1.716);
        assert_eq!(b[Param::L2.index()], wheelbase - b[Param::L1.index()]);
    }
    let e = error(r#"{"parameters":{"l2":{"cov":0.1}},"geometry":{"wheelbase":"fixed"}}"#);
    assert_eq!(e.field(), "parameters.l2.cov");
    assert!(e.to_string().contains("its cov must be 0"), "{e}");
    let e = error(
        r#"{"parameters":{"l1":{"cov":0.5,"distribution":"uniform"},"l2":{"mean":0.5}},"geometry":{"wheelbase":"fixed"}}"#,
    );
    assert_eq!(e.field(), "parameters.l1.cov");
    assert!(e.to_string().contains("l1 reaches 2.371") && e.to_string().contains("≥ L = 1.771"), "{e}");
    assert_eq!(error(r#"{"geometry":{"wheelbase":"rigid"}}"#).field(), "geometry.wheelbase");
    assert!(error(r#"{"geometry":{"base":"fixed"}}"#).to_string().contains("unknown field `base`"));
    assert_eq!(error(r#"{"geometry":"fixed"}"#).field(), "geometry");
    // An unbounded l1 that reaches L in some sample: refused before the run
    // (it used to stop at that sample), with the probability. Normal l1
    // N(1.271, 0.6355²) cut at 0, L = 1.571 m: P(l1 > L) = Φ(−0.4721)/Φ(2) = 0.3259.
    let e =
        error(r#"{"parameters":{"l1":{"cov":0.5},"l2":{"mean":0.3}},"geometry":{"wheelbase":"fixed"},"samples":50}"#);
    assert_eq!(e.field(), "parameters.l1.cov");
    assert!(e.to_string().contains("normal l1 reaches L = 1.571 m (where l2 = L − l1 ≤ 0) with probability 3.3e-1 per sample, up to 1.0e0 in N = 50 samples"), "{e}");
}

/// Issue 28: a valid config must not fail late. With a fixed wheelbase and
/// an unbounded l1, P(some sample draws l1 ≥ L) ≤ N·P(l1 ≥ L) (the union
/// bound, for every scheme); a run is accepted only when that is ≤ 1e-6.
/// Normal l1 at CoV 0.2 on Table 1 (L = 2.987 m): P(l1 ≥ L) =
/// Φ(−6.7507)/Φ(5) = 7.362e-12 per sample, so 7.4e-8 at N = 10⁴ (runs) and
/// 7.4e-5 at N = 10⁷ (refused); lognormal at CoV 0.3: 1.116e-3 per sample.
#[test]
fn an_unbounded_l1_that_can_reach_a_fixed_wheelbase_is_refused_with_its_probability() {
    let cfg = |l1: &str, n: u64| {
        format!(r#"{{"parameters":{{"l1":{l1}}},"geometry":{{"wheelbase":"fixed"}},"samples":{n}}}"#)
    };
    spec(&cfg(r#"{"cov":0.2}"#, 10_000));
    let e = error(&cfg(r#"{"cov":0.2}"#, 10_000_000));
    assert_eq!(e.field(), "parameters.l1.cov");
    assert!(
        e.to_string()
            .contains("with probability 7.4e-12 per sample, up to 7.4e-5 in N = 10000000 samples (above 1e-6)"),
        "{e}"
    );
    let e = error(&cfg(r#"{"cov":0.3,"distribution":"lognormal"}"#, 1000));
    assert!(
        e.to_string().contains(
            "lognormal l1 reaches L = 2.987 m (where l2 = L − l1 ≤ 0) with probability 1.1e-3 per sample, up to 1.0e0"
        ),
        "{e}"
    );
    // The probability itself against the closed forms above.
    let u = spec(&cfg(r#"{"cov":0.2}"#, 1)).uncertainty;
    let p = u.marginal(Param::L1).upper_tail(1.271 + 1.716);
    assert!((p / 7.362255142123134e-12 - 1.0).abs() < 1e-9, "{p}");
    // The free wheelbase takes any l1 (l2 is drawn on its own).
    spec(r#"{"parameters":{"l1":{"cov":0.5}},"samples":10000000}"#);
}

/// LHS through the marginals: the values of each parameter fall once in each
/// of the N equal-probability strata of its distribution (uniform and
/// triangular have closed-form CDFs to check that with).
#[test]
fn latin_hypercube_strata_survive_the_marginals() {
    let n = 1000u64;
    let s = spec(&format!(
        "{{\"parameters\":{{\"ks1\":{{\"cov\":0.2,\"distribution\":\"uniform\"}},\"ks2\":{{\"cov\":0.2,\"distribution\":\"triangular\"}}}},\
         \"sampling\":\"lhs\",\"samples\":{n},\"seed\":6}}"
    ));
    let x = draws(&s, n);
    let (mu1, w) = (66824.4, 3f64.sqrt() * 0.2 * 66824.4);
    let (mu2, h) = (18615.0, 6f64.sqrt() * 0.2 * 18615.0);
    let tri = |v: f64| {
        if v <= mu2 {
            (v - mu2 + h).powi(2) / (2.0 * h * h)
        } else {
            1.0 - (mu2 + h - v).powi(2) / (2.0 * h * h)
        }
    };
    for (name, f) in
        [("ks1", Box::new(move |v: f64| (v - mu1 + w) / (2.0 * w)) as Box<dyn Fn(f64) -> f64>), ("ks2", Box::new(tri))]
    {
        let p = Param::from_key(name).unwrap();
        let mut hit = vec![0u32; n as usize];
        for v in column(&x, p) {
            hit[((f(v) * n as f64).floor() as usize).min(n as usize - 1)] += 1;
        }
        assert!(hit.iter().all(|&c| c == 1), "{name}: strata hit {:?}", hit.iter().filter(|&&c| c != 1).count());
    }
}

/// Every scheme with a correlation and mixed families: the same bits on 1
/// and 3 threads; the Sobol' warning at N not a power of two, none at 2^k.
#[test]
fn every_scheme_is_thread_independent_and_warns_as_documented() {
    for scheme in ["random", "lhs", "sobol"] {
        let s = spec(&format!(
            r#"{{"parameters":{{"ms":{{"cov":0.1,"distribution":"lognormal"}},"ks1":{{"cov":0.1,"distribution":"uniform"}},
               "ks2":{{"cov":0.1}},"l1":{{"cov":0.05,"distribution":"triangular"}}}},
               "correlation":[{{"a":"ks1","b":"ks2","rho":0.5}}],"geometry":{{"wheelbase":"fixed"}},
               "sampling":"{scheme}","samples":1100,"seed":9}}"#
        ));
        let a = s.run(1).unwrap().summary(s.seed);
        assert_eq!(a, s.run(3).unwrap().summary(s.seed), "{scheme}");
        assert_eq!(s.warnings().len(), usize::from(scheme == "sobol") + usize::from(scheme != "random"), "{scheme}");
        let out = halfcar::output::RunOutput::new(&s, a);
        let v = serde_json::to_value(&out).unwrap();
        assert_eq!(v["config"]["sampling"].as_str(), (scheme != "random").then_some(scheme));
        assert_eq!(v["config"]["correlation"][0]["rho"], 0.5);
        assert_eq!(v["config"]["geometry"]["wheelbase"], "fixed");
        assert_eq!(v["warnings"].is_array(), scheme != "random");
        // The i.i.d. standard errors only where the samples are independent; null otherwise.
        for block in ["outputs", "rms"] {
            for stat in ["se_mean", "se_std"] {
                assert_eq!(v[block]["body"][stat].is_null(), scheme != "random", "{scheme} {block}.body.{stat}");
            }
        }
        // The document reads back, warnings and all.
        let back = halfcar::output::RunOutput::from_document(v).unwrap();
        assert_eq!(back, out);
    }
    let w = spec(r#"{"sampling":"sobol","samples":1024}"#).warnings();
    assert!(w.len() == 1 && w[0].starts_with("standard errors are not available for a Sobol' design"), "{w:?}");
}

/// A normal cut off at 0 is said to have moved: its drawn mean and σ against
/// scipy.stats.truncnorm (μ = 1794.4 kg: CoV 0.5 → mean 1843.97 kg, +2.8 %,
/// σ 844.73 kg, −5.8 %; CoV 0.99 → 2298.69 kg, +28.1 %, σ 1413.0 kg, −20.5 %,
/// 15.6 % of the normal below 0). Nothing is said below a 0.1 % shift (CoV 0.3:
/// +0.046 %), nor for a lognormal, which keeps both moments.
#[test]
fn a_normal_moved_by_its_cut_off_is_named_with_its_drawn_moments() {
    let w = spec(
        r#"{"parameters":{"ms":{"cov":0.99},"ks1":{"cov":0.5},"kt1":{"cov":0.3},
        "cs1":{"cov":0.99,"distribution":"lognormal"}}}"#,
    )
    .warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].starts_with("parameters.ms: its normal distribution with CoV 0.99 is cut off at 0"), "{w:?}");
    for piece in ["removes 15.6 %", "mean 2299 kg (+28.1 %)", "σ 1413 kg (-20.5 %)", "not the 1794 and 1776 kg given"]
    {
        assert!(w[0].contains(piece), "{piece}: {}", w[0]);
    }
    assert!(w[1].starts_with("parameters.ks1:") && w[1].contains("(+2.8 %)") && w[1].contains("(-5.8 %)"), "{}", w[1]);
    // Within 0.1 %: no note.
    assert!(spec(r#"{"parameters":{"ms":{"cov":0.3}}}"#).warnings().is_empty());
}

/// Each new rule is refused naming its field.
#[test]
fn bad_input_models_name_their_field() {
    for (text, field, piece) in [
        (r#"{"parameters":{"ms":{"distribution":"weibull"}}}"#, "parameters.ms.distribution", "unknown variant"),
        (r#"{"parameters":{"ms":{"cov":0.7,"distribution":"uniform"}}}"#, "parameters.ms.cov", "cov must be < 0.577"),
        (
            r#"{"parameters":{"ms":{"cov":0.5,"distribution":"triangular"}}}"#,
            "parameters.ms.cov",
            "cov must be < 0.408",
        ),
        (r#"{"parameters":{"ms":{"cov":0.1,"distribution":"fixed"}}}"#, "parameters.ms.cov", "must be 0"),
        (r#"{"correlation":[{"a":"ms","b":"ms","rho":0.1}]}"#, "correlation[0].b", "itself"),
        (r#"{"correlation":[{"a":"ms","b":"zz","rho":0.1}]}"#, "correlation[0].b", "unknown parameter `zz`"),
        (r#"{"correlation":[{"a":"ms","b":"Is","rho":1}]}"#, "correlation[0].rho", "(−1, 1)"),
        (
            r#"{"correlation":[{"a":"ms","b":"Is","rho":0.2},{"a":"Is","b":"ms","rho":0.3}]}"#,
            "correlation[1]",
            "already given",
        ),
        (r#"{"correlation":[{"a":"ms","b":"Is"}]}"#, "correlation[0]", "missing field `rho`"),
        (r#"{"correlation":[{"a":"ms","b":"Is","rho":0.1,"c":1}]}"#, "correlation[0]", "unknown field `c`"),
        (r#"{"correlation":[["ms","Is",0.1]]}"#, "correlation[0]", "expected an object"),
        (r#"{"correlation":{"a":"ms"}}"#, "correlation", "expected a list"),
        (
            r#"{"correlation":[{"a":"ms","b":"Is","rho":0.9},{"a":"ms","b":"mu1","rho":0.9},{"a":"Is","b":"mu1","rho":-0.9}]}"#,
            "correlation",
            "smallest eigenvalue -8.000e-1",
        ),
        (
            r#"{"correlation":[{"a":"l1","b":"l2","rho":0.5}],"geometry":{"wheelbase":"fixed"}}"#,
            "correlation",
            "takes no correlation",
        ),
        (r#"{"sampling":"halton"}"#, "sampling", "unknown variant"),
        (r#"{"sampling":1}"#, "sampling", "invalid type"),
    ] {
        let e = error(text);
        assert!(e.field().starts_with(field), "{text}: {e} (field {})", e.field());
        assert!(e.to_string().contains(piece), "{text}: {e}");
    }
    // All at once, in field order: the form shows each at its input.
    let c = Config::from_json(
        r#"{"parameters":{"ms":{"cov":0.9,"distribution":"uniform"},"l2":{"cov":0.1}},"geometry":{"wheelbase":"fixed"},
            "correlation":[{"a":"ks1","b":"ks1","rho":0.5}]}"#,
    )
    .unwrap();
    let fields: Vec<String> = halfcar::config::validate_config(&c).iter().map(|e| e.field().to_string()).collect();
    assert_eq!(fields, ["parameters.ms.cov", "parameters.l2.cov", "correlation[0].b"]);
}

/// `sensitivity` and `interval` honour the families and refuse what they
/// cannot honour, exit 2 with the field and the reason.
#[test]
fn sensitivity_and_interval_state_what_they_refuse() {
    let ok = write_config("in-ok.json", r#"{"parameters":{"ms":{"cov":0.1,"distribution":"lognormal"}},"samples":20}"#);
    for cmd in ["sensitivity", "interval"] {
        let (code, _, err) = halfcar(&[cmd, "--config", &ok, "--json", "--threads", "1"]);
        assert_eq!(code, 0, "{cmd}: {err}");
    }
    for (name, text, field, piece) in [
        (
            "in-c.json",
            r#"{"parameters":{"ms":{"cov":0.1}},"correlation":[{"a":"ms","b":"Is","rho":0.3}],"samples":20}"#,
            "correlation",
            "remove `correlation`",
        ),
        (
            "in-w.json",
            r#"{"parameters":{"l1":{"cov":0.1}},"geometry":{"wheelbase":"fixed"},"samples":20}"#,
            "geometry.wheelbase",
            "use \"free\"",
        ),
        (
            "in-s.json",
            r#"{"parameters":{"ms":{"cov":0.1}},"sampling":"lhs","samples":20}"#,
            "sampling",
            "remove `sampling`",
        ),
    ] {
        let cfg = write_config(name, text);
        for cmd in ["sensitivity", "interval"] {
            let (code, out, err) = halfcar(&[cmd, "--config", &cfg, "--threads", "1"]);
            assert_eq!(code, 2, "{cmd} {text}: {err}");
            assert!(err.contains(field) && err.contains(piece), "{cmd} {text}: {err}");
            assert!(out.is_empty());
        }
    }
    // `run` honours all of them.
    let all = write_config(
        "in-all.json",
        r#"{"parameters":{"ms":{"cov":0.1,"distribution":"lognormal"},"l1":{"cov":0.05,"distribution":"uniform"}},
            "correlation":[{"a":"ms","b":"Is","rho":0.3}],"geometry":{"wheelbase":"fixed"},"sampling":"sobol","samples":100}"#,
    );
    let (code, out, err) = halfcar(&["run", "--config", &all, "--threads", "2"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let warnings = v["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w.as_str().unwrap().contains("power of two")), "{out}");
    // Is has CoV 0 here: the ms–Is pair is named as having no effect (issue 28).
    assert!(warnings[0].as_str().unwrap().starts_with("correlation[0]: the pair ms–Is"), "{out}");
}

/// Every family, the copula and the fixed wheelbase under each scheme give
/// the fixtures' bits (tests/wasm.rs checks the wasm build against the same
/// files). Regenerate, when a change to the draw is intended, with
/// `for s in random lhs sobol; do cargo run --release -- run --config
/// tests/fixtures/inputs_${s}_config.json > tests/fixtures/inputs_${s}_run.json; done`.
#[test]
fn input_models_match_their_fixtures() {
    for (config, run) in [
        (include_str!("fixtures/inputs_random_config.json"), include_str!("fixtures/inputs_random_run.json")),
        (include_str!("fixtures/inputs_lhs_config.json"), include_str!("fixtures/inputs_lhs_run.json")),
        (include_str!("fixtures/inputs_sobol_config.json"), include_str!("fixtures/inputs_sobol_run.json")),
    ] {
        let s = spec(config);
        let out = halfcar::output::RunOutput::new(&s, s.run(3).unwrap().summary(s.seed));
        let got = serde_json::to_value(&out).unwrap();
        let mut want: serde_json::Value = serde_json::from_str(run).unwrap();
        want["version"] = got["version"].clone();
        common::assert_same(&got, &want, s.sampling.key());
    }
}

/// A correlation with a parameter that is not drawn (CoV 0, given or
/// default, or `fixed`) changes no sample: the run says so, naming the pair,
/// in the results document (which the page and the report show). A pair of
/// drawn parameters gets no such note.
#[test]
fn a_correlation_with_a_parameter_not_drawn_is_named_in_the_warnings() {
    let s = spec(
        r#"{"parameters":{"ks1":{"cov":0.1},"ms":{"mean":1800,"distribution":"fixed"}},
            "correlation":[{"a":"ks1","b":"ks2","rho":0.5},{"a":"ks1","b":"ms","rho":-0.3},{"a":"cs1","b":"cs2","rho":0.2}],
            "samples":10,"seed":3}"#,
    );
    let notes: Vec<String> = s.warnings().into_iter().filter(|w| w.starts_with("correlation[")).collect();
    assert_eq!(notes.len(), 3, "{notes:#?}");
    assert!(
        notes[0].starts_with("correlation[0]: the pair ks1–ks2 (ρ = 0.5) has no effect: ks2 has CoV 0"),
        "{}",
        notes[0]
    );
    assert!(
        notes[1].starts_with("correlation[1]: the pair ks1–ms (ρ = -0.3) has no effect: ms has CoV 0"),
        "{}",
        notes[1]
    );
    assert!(notes[2].contains("cs1 and cs2 have CoV 0"), "{}", notes[2]);
    let drawn =
        spec(r#"{"parameters":{"ks1":{"cov":0.1},"ks2":{"cov":0.1}},"correlation":[{"a":"ks1","b":"ks2","rho":0.5}]}"#);
    assert!(drawn.warnings().is_empty(), "{:?}", drawn.warnings());
    // Through the CLI: the results document carries the note.
    let cfg = write_config(
        "corr_not_drawn.json",
        r#"{"parameters":{"ks1":{"cov":0.1}},"correlation":[{"a":"ks1","b":"ks2","rho":0.5}],"samples":10,"seed":3}"#,
    );
    let (code, out, err) = halfcar(&["run", "--config", &cfg, "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = v["warnings"].as_array().expect("warnings");
    assert!(w.iter().any(|x| x.as_str().unwrap().starts_with("correlation[0]: the pair ks1–ks2")), "{w:?}");
    // And the report's inputs section.
    let html = std::env::temp_dir().join(format!("halfcar-corr-not-drawn-{}.html", std::process::id()));
    let (code, _, err) = halfcar(&["report", "--config", &cfg, "--out", html.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&html).unwrap();
    let _ = std::fs::remove_file(&html);
    assert!(text.contains("Note: correlation[0]: the pair ks1–ks2 (ρ = 0.5) has no effect: ks2 has CoV 0"), "report");
}
