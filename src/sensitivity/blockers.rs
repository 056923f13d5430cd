//! Every reason a config cannot run the Sobol analysis, at once and in the
//! page form's words, and the nearest config it can run.
//!
//! [`super::accepts`] and [`crate::montecarlo::refuse`] stop at the first
//! refusal, in config-file words (`sampling = lhs`): an engineer with a
//! correlated, fixed-wheelbase LHS config needed three tries. Here each
//! refusal is one [`Blocker`] naming the form's input, what it is set to and
//! what Sobol needs; [`sobol_check`] joins them into one error for the CLI,
//! and [`sobol_supported`] lifts them all, saying what it changed
//! ([`crate::changes::changed_inputs`]).

use super::sobol::SOBOL_MAX_BASE;
use crate::changes::{changed_inputs, ChangedInput};
use crate::config::Config;
use crate::error::{Error, Num, Result};
use crate::inputs::Wheelbase;
use crate::montecarlo::{RunSpec, Uncertainty};
use crate::sampling::Scheme;
use serde::Serialize;

/// One reason a config cannot run the Sobol analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Blocker {
    /// The config field (`correlation`, `geometry.wheelbase`, `sampling`, `samples`, `target`, `limits.body`).
    pub field: String,
    /// The form's input (`Correlations`, `Fixed wheelbase`, `Sampling`).
    pub input: String,
    /// What it is set to, in the form's words (`Latin hypercube`).
    pub setting: String,
    /// What Sobol needs instead (`random sampling`).
    pub needs: String,
    /// Why.
    pub why: String,
    /// The whole reason as one sentence for the page.
    pub text: String,
    /// The same reason in config-file words, for the CLI's error.
    #[serde(skip)]
    pub error: Error,
}

impl Blocker {
    fn new(error: Error, input: &str, setting: String, needs: &str, why: &str) -> Self {
        let text = format!("{input} is set to {setting}: Sobol needs {needs} ({why}).");
        Blocker {
            field: error.field().to_string(),
            input: input.into(),
            setting,
            needs: needs.into(),
            why: why.into(),
            text,
            error,
        }
    }
}

/// The sampling scheme as the form's Sampling menu names it.
fn scheme_words(s: Scheme) -> &'static str {
    match s {
        Scheme::Random => "random",
        Scheme::Lhs => "Latin hypercube",
        Scheme::Sobol => "Sobol′",
    }
}

/// An output's label and unit by its key (a column of any method, or an r.m.s.); the key itself if unknown.
fn output_words(key: &str) -> (String, String) {
    crate::montecarlo::outputs(crate::spectral::Method::Exact)
        .into_iter()
        .chain(crate::montecarlo::rms_outputs())
        .find(|o| o.key == key)
        .map_or_else(|| (key.to_string(), String::new()), |o| (o.label, o.unit))
}

/// Every reason `spec` cannot run the Sobol analysis, in the order of the
/// form (correlations, wheelbase, samples N, sampling, target, thresholds);
/// empty when it can.
pub fn sobol_blockers(spec: &RunSpec) -> Vec<Blocker> {
    blockers_of(spec, "the Sobol analysis")
}

/// [`sobol_blockers`], with `command` naming the analysis in the errors of a target and thresholds
/// (`halfcar sensitivity`), as [`crate::montecarlo::refuse`] names it.
fn blockers_of(spec: &RunSpec, command: &str) -> Vec<Blocker> {
    let u = &spec.uncertainty;
    let mut out = Vec::new();
    // Each blocker's config-words error is the one the single-reason checks give, so a config with one
    // reason is refused exactly as before.
    let first_error = |check: &dyn Fn(&RunSpec) -> Result<()>, s: &RunSpec| check(s).err();
    if !u.correlation().is_empty() {
        let pairs = u
            .correlation()
            .iter()
            .map(|c| format!("{}–{} ρ = {}", c.a.key(), c.b.key(), Num(c.rho)))
            .collect::<Vec<_>>();
        let alone = with_only(spec, Only::Correlation);
        if let Some(e) = first_error(&|s| super::accepts(s, super::Analysis::Sobol), &alone) {
            out.push(Blocker::new(
                e,
                "Correlations",
                pairs.join(", "),
                "uncorrelated parameters",
                "its variance shares assume independent inputs",
            ));
        }
    }
    if u.wheelbase() == Wheelbase::Fixed {
        let alone = with_only(spec, Only::Wheelbase);
        if let Some(e) = first_error(&|s| super::accepts(s, super::Analysis::Sobol), &alone) {
            out.push(Blocker::new(
                e,
                "Fixed wheelbase",
                "on".into(),
                "it off",
                "with a fixed wheelbase, l2 = L − l1 is not an independent input",
            ));
        }
    }
    if !(2..=SOBOL_MAX_BASE).contains(&spec.samples) {
        out.push(Blocker::new(
            Error::invalid(
                "samples",
                spec.samples,
                format!("Sobol base sample size must be from 2 to {SOBOL_MAX_BASE}"),
            ),
            "Samples N",
            spec.samples.to_string(),
            &format!("N from 2 to {SOBOL_MAX_BASE}"),
            &format!("N is its base sample size: N·14 model runs, at most {SOBOL_MAX_BASE}·14"),
        ));
    }
    if spec.sampling != Scheme::Random {
        let alone = with_only(spec, Only::Sampling);
        if let Some(e) = first_error(&|s| super::accepts(s, super::Analysis::Sobol), &alone) {
            out.push(Blocker::new(
                e,
                "Sampling",
                scheme_words(spec.sampling).into(),
                "random sampling",
                "its Saltelli design draws its own random sample matrices",
            ));
        }
    }
    if let Some(t) = &spec.target {
        if let Err(e) = crate::montecarlo::refuse_target(spec, command) {
            out.push(Blocker::new(
                e,
                "Convergence target",
                format!(
                    "{} of {} to a relative SE ≤ {}",
                    t.statistic.name(),
                    output_words(&t.output).0,
                    Num(t.relative_se)
                ),
                "none",
                "it runs exactly N base samples",
            ));
        }
    }
    for (name, &x) in &spec.limits {
        out.push(Blocker::new(
            Error::invalid(
                format!("limits.{name}"),
                Num(x),
                format!("{command} computes no exceedance probabilities: remove `limits`"),
            ),
            &format!("Threshold on {}", output_words(name).0),
            format!("{} {}", Num(x), output_words(name).1).trim_end().to_string(),
            "no thresholds",
            "it computes no exceedance probabilities",
        ));
    }
    out
}

/// Which single blocker a copy of a spec keeps (the others lifted), to ask the
/// existing checks for that blocker's own error.
enum Only {
    Correlation,
    Wheelbase,
    Sampling,
}

fn with_only(spec: &RunSpec, only: Only) -> RunSpec {
    let u = &spec.uncertainty;
    let mut s = spec.clone();
    let (corr, wb) = match only {
        Only::Correlation => (u.correlation().to_vec(), Wheelbase::Free),
        Only::Wheelbase => (Vec::new(), u.wheelbase()),
        Only::Sampling => (Vec::new(), Wheelbase::Free),
    };
    // The spec's own laws, already valid, with less of the model: cannot fail, and if it did the
    // original stays (its first error is still a refusal).
    if let Ok(x) = Uncertainty::with_model(*u.specs(), &corr, wb) {
        s.uncertainty = x;
    }
    if !matches!(only, Only::Sampling) {
        s.sampling = Scheme::Random;
    }
    s
}

/// Every blocker of `spec` as one error in config-file words, `command`
/// naming the analysis (`halfcar sensitivity`): the one blocker's own error
/// when there is one, else the first's field and value with every reason in its rule.
pub fn sobol_check(spec: &RunSpec, command: &str) -> Result<()> {
    let blockers = blockers_of(spec, command);
    let mut errors = blockers.into_iter().map(|b| b.error);
    let Some(first) = errors.next() else { return Ok(()) };
    let rest: Vec<String> = errors.map(|e| e.to_string()).collect();
    if rest.is_empty() {
        return Err(first);
    }
    match first {
        // The rule now states more than the first error's: words only.
        Error::Invalid { field, value, rule, .. } => Err(Error::Invalid {
            field,
            value,
            rule: format!("{rule}; and {} more: {}", rest.len(), rest.join("; ")),
            check: None,
        }),
        other => Err(other),
    }
}

/// The nearest config the Sobol analysis can run, and what was changed.
#[derive(Debug, Clone, Serialize)]
pub struct SobolSupported {
    /// The supported config, complete.
    pub config: Config,
    /// Its differences from the given config, in words.
    pub changes: Vec<ChangedInput>,
    /// One sentence of the changes ("Ran with: …"); empty when nothing changed.
    pub text: String,
    /// The supported spec (for Rust callers).
    #[serde(skip)]
    pub spec: RunSpec,
}

/// `spec` with every blocker lifted: no correlation, a free wheelbase (l2
/// keeps its CoV, 0 when it was fixed: it stays at its mean), random
/// sampling, N within 2 to [`SOBOL_MAX_BASE`], no target, no thresholds.
/// Everything else (means, CoVs, distributions, road, band, method, seed) is kept.
pub fn sobol_supported(spec: &RunSpec) -> Result<SobolSupported> {
    let mut s = spec.clone();
    let u = &spec.uncertainty;
    if !u.correlation().is_empty() || u.wheelbase() != Wheelbase::Free {
        s.uncertainty = Uncertainty::with_model(*u.specs(), &[], Wheelbase::Free)?;
    }
    s.sampling = Scheme::Random;
    s.samples = spec.samples.clamp(2, SOBOL_MAX_BASE);
    s.target = None;
    s.limits.clear();
    debug_assert!(sobol_blockers(&s).is_empty());
    let changes = changed_inputs(spec, &s);
    let text = if changes.is_empty() {
        String::new()
    } else {
        format!(
            "Ran with what Sobol supports: {}.",
            changes
                .iter()
                .map(|c| format!("{} {} → {}", c.label, c.baseline_text, c.current_text))
                .collect::<Vec<_>>()
                .join("; ")
        )
    };
    Ok(SobolSupported { config: Config::from_spec(&s), changes, text, spec: s })
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn spec(json: &str) -> RunSpec {
        Config::from_json(json).and_then(|c| c.to_spec()).expect("valid config")
    }

    /// The engineer's config: correlation, fixed wheelbase and LHS.
    const ENGINEER: &str = r#"{"samples":200,"sampling":"lhs","geometry":{"wheelbase":"fixed"},
        "correlation":[{"a":"ms","b":"Is","rho":0.3}],
        "parameters":{"ms":{"cov":0.1},"Is":{"cov":0.1},"l1":{"cov":0.02}}}"#;

    #[test]
    fn three_blockers_are_three_reasons_in_the_form_words() {
        let b = sobol_blockers(&spec(ENGINEER));
        let fields: Vec<&str> = b.iter().map(|x| x.field.as_str()).collect();
        assert_eq!(fields, ["correlation", "geometry.wheelbase", "sampling"]);
        assert_eq!(b[0].text, "Correlations is set to ms–Is ρ = 0.3: Sobol needs uncorrelated parameters (its variance shares assume independent inputs).");
        assert_eq!(b[1].text, "Fixed wheelbase is set to on: Sobol needs it off (with a fixed wheelbase, l2 = L − l1 is not an independent input).");
        assert_eq!(b[2].setting, "Latin hypercube");
        assert_eq!(b[2].needs, "random sampling");
        assert!(b.iter().all(|x| !x.text.contains('`') && !x.text.contains("lhs")), "no config-file words");
    }

    #[test]
    fn one_error_holds_every_reason_and_one_reason_stays_as_it_was() {
        let e = sobol_check(&spec(ENGINEER), "halfcar sensitivity").unwrap_err().to_string();
        for part in ["correlation = ms–Is", "; and 2 more: ", "geometry.wheelbase = fixed", "sampling = lhs"] {
            assert!(e.contains(part), "{part} in {e}");
        }
        let one = spec(r#"{"samples":200,"sampling":"lhs"}"#);
        assert_eq!(
            sobol_check(&one, "x").unwrap_err(),
            super::super::accepts(&one, super::super::Analysis::Sobol).unwrap_err()
        );
        assert!(sobol_check(&spec(r#"{"samples":200}"#), "x").is_ok());
    }

    #[test]
    fn the_supported_config_passes_and_says_what_changed() {
        let s = sobol_supported(&spec(ENGINEER)).unwrap();
        assert!(sobol_blockers(&s.spec).is_empty());
        assert!(super::super::SobolPlan::new(&s.spec, s.spec.samples).is_ok());
        let labels: Vec<&str> = s.changes.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(labels, ["Correlations", "Wheelbase", "Sampling"]);
        assert_eq!(s.changes[2].baseline_text, "lhs");
        assert_eq!(s.changes[2].current_text, "random");
        assert!(s
            .text
            .starts_with("Ran with what Sobol supports: Correlations ms–Is ρ = 0.3 → none; Wheelbase fixed → free"));
        // Means, CoVs, N and seed kept.
        assert_eq!(s.spec.samples, 200);
        assert_eq!(s.spec.uncertainty.specs(), spec(ENGINEER).uncertainty.specs());
    }

    #[test]
    fn n_target_and_thresholds_are_blockers_too() {
        let sp = spec(
            r#"{"samples":200000,"target":{"output":"body","statistic":"mean","relative_se":0.01},"limits":{"body":1e-4}}"#,
        );
        let fields: Vec<String> = sobol_blockers(&sp).into_iter().map(|b| b.field).collect();
        assert_eq!(fields, ["samples", "target", "limits.body"]);
        let s = sobol_supported(&sp).unwrap();
        assert_eq!(s.spec.samples, SOBOL_MAX_BASE);
        assert!(s.spec.target.is_none() && s.spec.limits.is_empty());
        let b = sobol_blockers(&sp);
        assert_eq!(b[2].input, "Threshold on mean square of body bounce x_s at the CG");
        assert_eq!(b[2].setting, "0.0001 m²");
        assert!(b[1].setting.starts_with("mean of mean square of body"), "{}", b[1].setting);
        assert!(sobol_supported(&spec("{}")).unwrap().changes.is_empty());
    }
}
