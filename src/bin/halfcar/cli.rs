//! The command-line interface (native only).

use halfcar::config::Config;
use halfcar::output::{IntervalOutput, MeanVehicle, PaperOutput, RunOutput, SensitivityOutput};
use halfcar::road::Band;
use halfcar::spectral::Method;
use halfcar::{sensitivity, study, Error};
use std::process::ExitCode;

const USAGE: &str = "\
halfcar — Monte-Carlo stochastic half-car model

USAGE:
  halfcar run --config FILE [--threads N]
      Run a configuration (JSON, see README) and print one JSON object:
      {\"samples\", \"seed\", \"outputs\": {NAME: {\"mean\", \"std\", \"min\", \"max\", \"p05\", \"p50\", \"p95\", ...}}, ...}
  halfcar paper [--samples N] [--seed S] [--threads N] [--method modal|exact]
                [--band LO HI] [--json]
      Run the paper's study (Tables 2 and 3: n = 0, each parameter alone with
      n = 0.1, all with n = 0.1) and print it beside the paper's values.
  halfcar report --config FILE --out FILE.html [--threads N] [--study] [--interval K] [--date TEXT]
      Run a configuration and write a self-contained HTML report (inline SVG,
      no scripts; the same renderer as the page's \"Download report\").
      --study adds the paper's Tables 2 and 3 (run with the config's band,
      method, N and seed); --interval K adds bounds over mean ± K·σ.
  halfcar sensitivity --config FILE [--threads N] [--json]
      Sobol first-order and total indices of every output (Saltelli sampling,
      base size N = the config's samples, N·14 model runs) with bootstrap
      95 % intervals, and the FOSM (perturbation) mean and std.
  halfcar interval --config FILE [--k K] [--threads N] [--json]
      Bounds of every output over the box mean ± K·σ (default K = 1) by the
      vertex method (all 4096 corners), checked by interior sampling.
  halfcar mean [--config FILE]
      Deterministic analysis of the mean vehicle (matrices of eq. 8, modes,
      damped modes, mean squares by both methods) as JSON.
  halfcar --help | --version

--threads defaults to all cores; results never depend on it.
Band edges are in rad/s (default 0.5–80 Hz = [3.1416, 502.65] rad/s).";

pub fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match dispatch(&args) {
        Ok(text) => {
            println!("{text}");
            ExitCode::SUCCESS
        }
        Err(CliError::Usage(msg)) => {
            eprintln!("halfcar: {msg}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(CliError::Input(e)) => {
            eprintln!("halfcar: error: {e}");
            ExitCode::from(2)
        }
        Err(CliError::Numerical(e)) => {
            eprintln!("halfcar: error: {e}");
            ExitCode::from(3)
        }
        Err(CliError::Internal(e)) => {
            eprintln!("halfcar: error: {e}");
            ExitCode::from(4)
        }
    }
}

enum CliError {
    Usage(String),
    Input(String),
    Numerical(String),
    Internal(String),
}

impl From<Error> for CliError {
    fn from(e: Error) -> Self {
        match e {
            Error::Numerical { .. } => CliError::Numerical(e.to_string()),
            Error::Internal { .. } => CliError::Internal(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

/// Parsed `--flag value` options; positional arguments are not accepted.
struct Options<'a> {
    args: &'a [String],
    used: Vec<bool>,
}

impl<'a> Options<'a> {
    fn new(args: &'a [String]) -> Self {
        Options { args, used: vec![false; args.len()] }
    }

    fn flag(&mut self, name: &str) -> bool {
        let mut found = false;
        for (i, a) in self.args.iter().enumerate() {
            if a == name {
                self.used[i] = true;
                found = true;
            }
        }
        found
    }

    fn values(&mut self, name: &str, count: usize) -> Result<Option<Vec<&'a str>>, CliError> {
        let Some(i) = self.args.iter().position(|a| a == name) else { return Ok(None) };
        if i + count >= self.args.len() || self.args[i + 1..=i + count].iter().any(|a| a.starts_with("--")) {
            return Err(CliError::Usage(format!("{name} needs {count} value(s)")));
        }
        for u in &mut self.used[i..=i + count] {
            *u = true;
        }
        Ok(Some(self.args[i + 1..=i + count].iter().map(String::as_str).collect()))
    }

    fn value(&mut self, name: &str) -> Result<Option<&'a str>, CliError> {
        Ok(self.values(name, 1)?.map(|v| v[0]))
    }

    fn number<T: std::str::FromStr>(&mut self, name: &str, what: &str) -> Result<Option<T>, CliError> {
        match self.value(name)? {
            None => Ok(None),
            Some(v) => v.parse().map(Some).map_err(|_| CliError::Input(format!("{name} = {v}: must be {what}"))),
        }
    }

    fn finish(&self) -> Result<(), CliError> {
        match self.args.iter().zip(&self.used).find(|(_, u)| !**u) {
            Some((a, _)) => Err(CliError::Usage(format!("unexpected argument '{a}'"))),
            None => Ok(()),
        }
    }
}

fn threads(o: &mut Options) -> Result<usize, CliError> {
    let default = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t: usize = o.number("--threads", "a whole number from 1 to 256")?.unwrap_or(default);
    if !(1..=256).contains(&t) {
        return Err(CliError::Input(format!("--threads = {t}: must be a whole number from 1 to 256")));
    }
    Ok(t)
}

fn read_config(path: Option<&str>) -> Result<Config, CliError> {
    let Some(path) = path else { return Ok(Config::default()) };
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::Input(format!("cannot read config file '{path}': {e}")))?;
    Config::from_json(&text).map_err(|e| CliError::Input(format!("config file '{path}': {e}")))
}

fn to_json<T: serde::Serialize>(v: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(v).map_err(|e| CliError::Internal(format!("cannot write JSON: {e}")))
}

fn dispatch(args: &[String]) -> Result<String, CliError> {
    let Some((cmd, rest)) = args.split_first() else { return Err(CliError::Usage("missing command".into())) };
    let mut o = Options::new(rest);
    match cmd.as_str() {
        "--help" | "-h" | "help" => Ok(USAGE.to_string()),
        "--version" | "-V" => Ok(format!("halfcar {}", halfcar::VERSION)),
        "run" => run(&mut o)?.print(),
        "paper" => paper(&mut o)?.print(),
        "report" => report(&mut o),
        "sensitivity" => sensitivity(&mut o)?.print(),
        "interval" => interval(&mut o)?.print(),
        "mean" => mean(&mut o)?.print(),
        other => Err(CliError::Usage(format!("unknown command '{other}'"))),
    }
}

/// A subcommand's typed document and, unless `--json` asked for the
/// document itself, its text rendering.
struct Printed<T> {
    doc: T,
    text: Option<String>,
}

impl<T: serde::Serialize> Printed<T> {
    fn json(doc: T) -> Self {
        Printed { doc, text: None }
    }

    /// The document as JSON when `json`, else `text(&doc)`.
    fn either(doc: T, json: bool, text: impl FnOnce(&T) -> String) -> Self {
        let text = (!json).then(|| text(&doc));
        Printed { doc, text }
    }

    fn print(self) -> Result<String, CliError> {
        match self.text {
            Some(t) => Ok(t),
            None => to_json(&self.doc),
        }
    }
}

/// `halfcar run --config FILE [--threads N]`.
fn run(o: &mut Options) -> Result<Printed<RunOutput>, CliError> {
    let path = o.value("--config")?.ok_or_else(|| CliError::Usage("run needs --config FILE".into()))?;
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    let acc = spec.run(t)?;
    Ok(Printed::json(RunOutput::new(&spec, acc.summary(spec.seed))))
}

/// `halfcar paper [--samples N] [--seed S] [--method M] [--band LO HI] [--json] [--threads N]`.
fn paper(o: &mut Options) -> Result<Printed<PaperOutput>, CliError> {
    let samples: u64 = o.number("--samples", "a whole number")?.unwrap_or(10_000);
    let seed: u64 = o.number("--seed", "a whole number")?.unwrap_or(1);
    let method = match o.value("--method")? {
        None => Method::Modal,
        Some(m) => {
            Method::from_name(m).ok_or_else(|| CliError::Input(format!("--method = {m}: must be modal or exact")))?
        }
    };
    let band = match o.values("--band", 2)? {
        None => Band::iso2631(),
        Some(v) => {
            let p = |s: &str| {
                s.parse::<f64>().map_err(|_| CliError::Input(format!("--band = {s}: must be a number (rad/s)")))
            };
            Band::new(p(v[0])?, p(v[1])?)?
        }
    };
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    // Validate N and seed through the same rules as a config file.
    Config { samples: Some(samples), seed: Some(seed), ..Config::default() }.to_spec()?;
    let rows = study::run(band, method, samples, seed, t)?;
    let doc = PaperOutput::new(band, method, samples, seed, rows);
    Ok(Printed::either(doc, json, |d| study::render_text(&d.rows, band, method, samples, seed)))
}

/// `halfcar report --config FILE --out FILE.html [--study] [--interval K] [--date TEXT] [--threads N]`:
/// writes the file and says so.
fn report(o: &mut Options) -> Result<String, CliError> {
    let path = o.value("--config")?.ok_or_else(|| CliError::Usage("report needs --config FILE".into()))?;
    let out = o.value("--out")?.ok_or_else(|| CliError::Usage("report needs --out FILE.html".into()))?;
    let with_study = o.flag("--study");
    let interval_k: Option<f64> = o.number("--interval", "a number (k of mean ± k·σ)")?;
    let date = o.value("--date")?.map(str::to_string).unwrap_or_else(now_utc);
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    let acc = spec.run(t)?;
    let study_rows = if with_study {
        let rows = study::run(spec.band, spec.method, spec.samples, spec.seed, t)?;
        Some(rows.iter().map(|r| study::compare(r.varied, &r.summary)).collect::<Vec<_>>())
    } else {
        None
    };
    let bounds = match interval_k {
        None => None,
        Some(k) => Some((k, sensitivity::interval(&spec, &sensitivity::IntervalBox::from_sigma(&spec, k)?, t)?)),
    };
    let interval = bounds.as_ref().map(|(k, r)| halfcar::report::IntervalReport { k: *k, result: r });
    let html = halfcar::report::render(&halfcar::report::ReportInput {
        spec: &spec,
        acc: &acc,
        generated: &date,
        study: study_rows.as_deref(),
        interval,
    })?;
    std::fs::write(out, html.as_bytes()).map_err(|e| CliError::Input(format!("cannot write '{out}': {e}")))?;
    Ok(format!("halfcar: wrote {out} ({} bytes)", html.len()))
}

/// `halfcar sensitivity --config FILE [--json] [--threads N]`.
fn sensitivity(o: &mut Options) -> Result<Printed<SensitivityOutput>, CliError> {
    let path = o.value("--config")?.ok_or_else(|| CliError::Usage("sensitivity needs --config FILE".into()))?;
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    let sobol = sensitivity::SobolPlan::new(&spec, spec.samples)?.run(t)?;
    let fosm = sensitivity::fosm(&spec)?;
    Ok(Printed::either(SensitivityOutput::new(&spec, sobol, fosm), json, render_sensitivity))
}

/// `halfcar interval --config FILE [--k K] [--json] [--threads N]`.
fn interval(o: &mut Options) -> Result<Printed<IntervalOutput>, CliError> {
    let path = o.value("--config")?.ok_or_else(|| CliError::Usage("interval needs --config FILE".into()))?;
    let k: f64 = o.number("--k", "a number")?.unwrap_or(1.0);
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    let bx = sensitivity::IntervalBox::from_sigma(&spec, k)?;
    let r = sensitivity::interval(&spec, &bx, t)?;
    Ok(Printed::either(IntervalOutput::new(&spec, k, r), json, render_interval))
}

/// `halfcar mean [--config FILE]`.
fn mean(o: &mut Options) -> Result<Printed<MeanVehicle>, CliError> {
    let path = o.value("--config")?;
    o.finish()?;
    let spec = read_config(path)?.to_spec()?;
    Ok(Printed::json(MeanVehicle::new(&spec)?))
}

fn render_interval(d: &IntervalOutput) -> String {
    let r = &d.result;
    let mut s = format!(
        "Interval bounds over mean ± {}·σ (vertex method, {} corners; {} interior samples check it)\n",
        d.k, r.corners, r.interior_samples
    );
    for (key, b) in &r.outputs {
        s.push_str(&format!(
            "  {key:<18} [{:.6e}, {:.6e}]{}\n",
            b.lower,
            b.upper,
            if b.vertex_exact {
                String::new()
            } else {
                format!("  NOT exact: interior samples reach [{:.6e}, {:.6e}]", b.sampled_min, b.sampled_max)
            }
        ));
    }
    s
}

/// Current UTC time as RFC 3339 (seconds).
fn now_utc() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()
}

fn render_sensitivity(d: &SensitivityOutput) -> String {
    use std::fmt::Write;
    let mut s = format!(
        "Sobol indices (Saltelli/Jansen estimators, N = {}, {} model runs; bootstrap 95 % intervals) and FOSM\n",
        d.base_samples, d.evaluations
    );
    for (key, o) in &d.outputs {
        let mut ranked: Vec<(&str, f64)> = o.total.iter().map(|(k, v)| (*k, *v)).collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
        let _ = write!(s, "{key}:");
        if o.variance == 0.0 {
            let _ = writeln!(s, " does not vary");
            continue;
        }
        for (p, st) in ranked.iter().take(4) {
            let ci = o.total_ci[p];
            let _ = write!(s, "  {p} S_T={st:.3} [{:.3},{:.3}] S={:.3}", ci[0], ci[1], o.first_order[p]);
        }
        if let Some(f) = d.fosm.get(key) {
            let _ = write!(s, "   | FOSM mean {:.5e} std {:.5e}", f.mean, f.std);
        }
        s.push('\n');
    }
    s
}
