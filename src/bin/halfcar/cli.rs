//! The command-line interface (native only).

use halfcar::config::{Config, Whole, MAX_JSON_BYTES};
use halfcar::error::clip;
use halfcar::output::{IntervalOutput, MeanVehicle, PaperOutput, RunOutput, SensitivityOutput, SweepOutput};
use halfcar::road::Band;
use halfcar::spectral::Method;
use halfcar::sweep::Speeds;
use halfcar::{sensitivity, study, Error};
use std::ffi::{OsStr, OsString};
use std::io::{Read, Write};
use std::path::Path;
use std::process::ExitCode;

// `halfcar explain` and `halfcar modes`, `halfcar presets`: in files of their own.
#[path = "explain.rs"]
mod explain;
#[path = "presets.rs"]
mod presets;

const USAGE: &str = "\
halfcar — Monte-Carlo stochastic half-car model

USAGE:
  halfcar run --config FILE [--threads N] [--json]
      Run a configuration (JSON, see README) and print one JSON object:
      {\"samples\", \"seed\", \"outputs\": {NAME: {\"mean\", \"std\", \"min\", \"max\", \"p05\", \"p50\", \"p95\", ...}}, ...}
      Honours every input model: parameters.P.distribution, correlation,
      geometry.wheelbase and sampling (random | lhs | sobol).
      A config's \"target\" stops the run after the first batch of 1000 at which
      an output's statistic reaches its relative standard error (\"samples\" is
      then the maximum; the result's \"target\" says met and at what N); its
      \"limits\" add \"exceedance\": P(output > threshold) with a Wilson 95 % interval.
  halfcar paper [--samples N] [--seed S] [--threads N] [--method modal|exact]
                [--band LO HI] [--json]
      Run the paper's study (Tables 2 and 3: n = 0, each parameter alone with
      n = 0.1, all with n = 0.1) and print it beside the paper's values. It
      takes no config: always the paper's inputs (independent truncated
      normals, free wheelbase, random sampling).
  halfcar report --config FILE --out FILE.html [--threads N] [--study] [--interval K] [--sobol]
                 [--baseline RESULTS] [--speeds LO:HI:N] [--date TEXT]
      Run a configuration and write a self-contained HTML report (inline SVG,
      no scripts; the same renderer as the page's \"Download report\").
      --study adds the paper's Tables 2 and 3 (run with the config's band,
      method, N and seed); --interval K adds bounds over mean ± K·σ; --sobol
      the Sobol indices (N·14 model runs); --baseline compares the run with
      the results of another (a results JSON of `halfcar run` or a report);
      --speeds writes the report of a speed sweep instead (see sweep).
  halfcar sensitivity --config FILE [--threads N] [--json]
      Sobol first-order and total indices of every output (Saltelli sampling,
      base size N = the config's samples, N·14 model runs) with asymptotic
      95 % intervals (delta method), and the FOSM (perturbation) mean and std. Honours
      parameters.P.distribution; rejects correlation, geometry.wheelbase =
      fixed (both need independent inputs) and sampling other than random
      (the Saltelli design is its own), and a \"target\" or \"limits\" (N is the
      config's samples).
  halfcar interval --config FILE [--k K] [--threads N] [--json]
      Bounds of every output over the box mean ± K·σ (default K = 1) by the
      vertex method (all 4096 corners), checked by interior sampling. The box
      is mean ± K·σ whatever the distribution; rejects correlation,
      geometry.wheelbase = fixed, sampling other than random, and a
      \"target\" or \"limits\".
  halfcar sweep --config FILE --speeds LO:HI:N [--threads N] [--json]
      The run repeated at N equally spaced speeds from LO to HI m/s (N from 2
      to 200), with the same seed, so the same vehicles at every speed: a table
      of the ride outputs against speed, or with --json one object
      {\"speeds\": [...], \"runs\": [{\"speed\", \"outputs\", \"rms\", \"comfort\", ...}]}.
      Refuses a config with \"target\" or \"limits\" (the same N vehicles at every speed).
  halfcar simulate --config FILE [--duration S] [--dt S] [--vehicle mean|INDEX] [--json | --csv]
      A ride in the time domain: one road realisation from the config's road
      (class or A_b, speed, rear input; seeded by its seed, limited to its
      band) and the equations of motion integrated over it (exact steps with
      the road linear between samples) for the mean vehicle or sample INDEX
      of the run. Prints each output's r.m.s. beside the exact method's
      spectral value (--json: {\"duration\", \"dt\", \"steps\", \"seed\", \"vehicle\",
      \"band_hz\", \"outputs\": {NAME: {\"rms\", \"spectral_rms\", \"unit\"}}}), or
      with --csv the traces. Defaults: 60 s, 1 ms (less where the band's upper
      edge needs it: four steps per its period; the step used is
      duration/N with N the power of two of steps at or below it).
  halfcar mean [--config FILE]
      Deterministic analysis of the mean vehicle (matrices of eq. 8, modes,
      damped modes, mean squares by both methods) as JSON.
  halfcar presets [--json | KEY]
      The vehicle presets (the paper's vehicle, a compact car, an SUV, a bus,
      a race car; docs/presets.md): the list, or with KEY that preset's config
      document, usable as --config (halfcar presets suv > suv.json).
  halfcar explain [--config FILE] [--json]
      The paper's chain for the mean vehicle with the numbers filled in
      (eq. 8 matrices, eq. 13 modes, eq. 14 damping, eq. 17 transfer
      functions, eq. 9 road PSD, eq. 18 mean squares), each step with its
      equation, values and what they mean: the page's Explain tab.
  halfcar modes [--config FILE] [--mode 1-4] [--kind undamped|damped|exact] [--frames F] [--periods P]
      The free motion of one mode of the mean vehicle as the page animates
      it (JSON: frames of [x_s, θ, x_u1, x_u2], the points, their phases,
      the slow-motion factor). Defaults: mode 1, undamped, 60 frames per
      period, 12 periods.
  halfcar --help | --version

--threads defaults to all cores; results never depend on it.
Band edges are in rad/s (default 0.5–80 Hz = [3.1416, 502.65] rad/s).";

pub fn main() -> ExitCode {
    // Before anything opens a file: with the standard output closed, the
    // next file opened would take its descriptor, and Rust's stdout drops
    // writes to a closed descriptor silently.
    let out = match Output::open() {
        Ok(out) => out,
        Err(e) => return fail(1, &format!("cannot write the output: {e}")),
    };
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    match dispatch(&args) {
        Ok(text) => out.print(&text).err().unwrap_or(ExitCode::SUCCESS),
        Err(CliError::Usage(msg)) => {
            let _ = writeln!(std::io::stderr(), "halfcar: {msg}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(CliError::Input(e)) => fail(2, &e),
        Err(CliError::Output(e)) => fail(1, &e),
        Err(CliError::Numerical(e)) => fail(3, &e),
        Err(CliError::Internal(e)) => fail(4, &e),
        Err(CliError::Stopped { document, message }) => match out.print(&document) {
            Ok(()) => fail(3, &message),
            Err(code) => code,
        },
    }
}

/// `halfcar: error: MESSAGE` on stderr, and the exit status.
fn fail(status: u8, message: &str) -> ExitCode {
    let _ = writeln!(std::io::stderr(), "halfcar: error: {message}");
    ExitCode::from(status)
}

/// The standard output, written through a duplicate of its descriptor so
/// that every failure to write is seen (Rust's `Stdout` ignores a closed one).
struct Output(Box<dyn Write>);

impl Output {
    #[cfg(unix)]
    fn open() -> std::io::Result<Self> {
        use std::os::fd::AsFd;
        let closed = || std::io::Error::other("the standard output is closed");
        if stdout_was_closed() {
            return Err(closed());
        }
        let fd = std::io::stdout().as_fd().try_clone_to_owned().map_err(|e| {
            if e.raw_os_error() == Some(9) {
                closed()
            } else {
                e
            }
        })?;
        Ok(Output(Box::new(std::fs::File::from(fd))))
    }

    #[cfg(not(unix))]
    fn open() -> std::io::Result<Self> {
        Ok(Output(Box::new(std::io::stdout())))
    }

    /// Print `text` and a newline. A closed pipe (`halfcar … | head`) ends
    /// quietly with status 141, as a Unix tool stopped by SIGPIPE does; any
    /// other failure (a full disk) is an error with status 1.
    fn print(mut self, text: &str) -> std::result::Result<(), ExitCode> {
        match writeln!(self.0, "{text}").and_then(|()| self.0.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(ExitCode::from(141)),
            Err(e) => Err(fail(1, &format!("cannot write the output: {e}"))),
        }
    }
}

/// Whether the standard output was closed when the program started. Rust's
/// runtime reopens a closed standard descriptor on `/dev/null` (read-write)
/// before `main`, so writes would vanish with status 0; once reopened it
/// cannot be told from a `/dev/null` the caller opened read-write itself
/// (`1<>/dev/null`, Python's `subprocess.DEVNULL`), which is a legitimate
/// place to send the output. So the descriptor is looked at before the
/// runtime touches it, by a function the loader runs first ([`STDOUT_AT_LOAD`]).
#[cfg(target_os = "linux")]
fn stdout_was_closed() -> bool {
    STDOUT_CLOSED_AT_LOAD.load(std::sync::atomic::Ordering::Relaxed)
}

#[cfg(target_os = "linux")]
static STDOUT_CLOSED_AT_LOAD: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Run by the dynamic loader (`.init_array`) before the C `main` that starts
/// Rust's runtime, hence before the runtime reopens closed descriptors:
/// duplicating descriptor 1 fails (EBADF) exactly when it is closed.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static STDOUT_AT_LOAD: extern "C" fn() = {
    extern "C" fn record() {
        use std::os::fd::AsFd;
        let closed = std::io::stdout().as_fd().try_clone_to_owned().is_err_and(|e| e.raw_os_error() == Some(9));
        STDOUT_CLOSED_AT_LOAD.store(closed, std::sync::atomic::Ordering::Relaxed);
    }
    record
};

#[cfg(all(unix, not(target_os = "linux")))]
fn stdout_was_closed() -> bool {
    false
}

enum CliError {
    Usage(String),
    Input(String),
    /// A file that cannot be written (status 1, as the standard output's).
    Output(String),
    Numerical(String),
    Internal(String),
    /// A run that stopped at a sample outside the supported range: its
    /// document (the samples before it, with `stopped`) goes to the standard
    /// output, then the message to stderr, with status 3 as a numerical failure.
    Stopped {
        document: String,
        message: String,
    },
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
/// Arguments need not be UTF-8: paths are taken as the system gives them,
/// other values must be text.
struct Options<'a> {
    args: &'a [OsString],
    used: Vec<bool>,
}

impl<'a> Options<'a> {
    fn new(args: &'a [OsString]) -> Self {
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

    fn values(&mut self, name: &str, count: usize) -> Result<Option<Vec<&'a OsStr>>, CliError> {
        let Some(i) = self.args.iter().position(|a| a == name) else { return Ok(None) };
        let is_flag = |a: &OsString| a.as_encoded_bytes().starts_with(b"--");
        if i + count >= self.args.len() || self.args[i + 1..=i + count].iter().any(is_flag) {
            return Err(CliError::Usage(format!("{name} needs {count} value(s)")));
        }
        for u in &mut self.used[i..=i + count] {
            *u = true;
        }
        Ok(Some(self.args[i + 1..=i + count].iter().map(OsString::as_os_str).collect()))
    }

    /// The value of `name` as a path (any bytes the system accepts).
    fn path(&mut self, name: &str) -> Result<Option<&'a Path>, CliError> {
        Ok(self.values(name, 1)?.map(|v| Path::new(v[0])))
    }

    /// The value of `name` as text.
    fn value(&mut self, name: &str) -> Result<Option<&'a str>, CliError> {
        match self.values(name, 1)? {
            None => Ok(None),
            Some(v) => text_of(name, v[0]).map(Some),
        }
    }

    fn texts(&mut self, name: &str, count: usize) -> Result<Option<Vec<&'a str>>, CliError> {
        match self.values(name, count)? {
            None => Ok(None),
            Some(v) => v.into_iter().map(|x| text_of(name, x)).collect::<Result<Vec<_>, _>>().map(Some),
        }
    }

    fn number<T: std::str::FromStr>(&mut self, name: &str, what: &str) -> Result<Option<T>, CliError> {
        match self.value(name)? {
            None => Ok(None),
            Some(v) => {
                v.parse().map(Some).map_err(|_| CliError::Input(format!("{name} = {}: must be {what}", clip(v))))
            }
        }
    }

    /// The value of `name` as a whole number, by the rule of a config's
    /// numbers ([`Whole::parse`]: `1000`, `1e3` and `1000.0` alike); one too
    /// large for an integer is kept as given, for the range check that refuses it.
    fn whole(&mut self, name: &str) -> Result<Option<Whole>, CliError> {
        let Some(v) = self.value(name)? else { return Ok(None) };
        match Whole::parse(v) {
            Some(Ok(w)) => Ok(Some(w)),
            Some(Err(why)) => Err(CliError::Input(format!("{name} = {}: {why}", clip(v)))),
            None => Err(CliError::Input(format!("{name} = {}: must be a whole number", clip(v)))),
        }
    }

    /// [`Options::whole`] as a count of at most `max`, or the error "`name` = value: must be `what`".
    fn count(&mut self, name: &str, max: u64, what: &str) -> Result<Option<usize>, CliError> {
        let Some(w) = self.whole(name)? else { return Ok(None) };
        match w.at_most(max).and_then(|n| usize::try_from(n).ok()) {
            Some(n) => Ok(Some(n)),
            None => Err(CliError::Input(format!("{name} = {}: must be {what}", clip(&w.to_string())))),
        }
    }

    fn finish(&self) -> Result<(), CliError> {
        match self.args.iter().zip(&self.used).find(|(_, u)| !**u) {
            Some((a, _)) => Err(CliError::Usage(format!("unexpected argument '{}'", clip(&a.to_string_lossy())))),
            None => Ok(()),
        }
    }
}

fn text_of<'a>(name: &str, v: &'a OsStr) -> Result<&'a str, CliError> {
    v.to_str().ok_or_else(|| CliError::Input(format!("{name} = {}: must be UTF-8 text", clip(&v.to_string_lossy()))))
}

fn threads(o: &mut Options) -> Result<usize, CliError> {
    let default = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rule = "a whole number from 1 to 256";
    match o.count("--threads", 256, rule)? {
        None => Ok(default),
        Some(0) => Err(CliError::Input(format!("--threads = 0: must be {rule}"))),
        Some(t) => Ok(t),
    }
}

/// Read a config file: at most [`MAX_JSON_BYTES`] bytes are read (a larger
/// file, `/dev/zero` included, is refused without being read whole), then
/// decoded and parsed as every entry point does ([`Config::from_bytes`]).
fn read_config(path: Option<&Path>) -> Result<Config, CliError> {
    let Some(path) = path else { return Ok(Config::default()) };
    let shown = path.display();
    let cannot = |e: std::io::Error| CliError::Input(format!("cannot read config file '{shown}': {e}"));
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_JSON_BYTES as u64 + 1).read_to_end(&mut bytes))
        .map_err(cannot)?;
    if bytes.len() > MAX_JSON_BYTES {
        return Err(CliError::Input(format!("config file '{shown}': larger than {MAX_JSON_BYTES} bytes")));
    }
    Config::from_bytes(&bytes).map_err(|e| CliError::Input(format!("config file '{shown}': {e}")))
}

fn to_json<T: serde::Serialize>(v: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(v).map_err(|e| CliError::Internal(format!("cannot write JSON: {e}")))
}

fn dispatch(args: &[OsString]) -> Result<String, CliError> {
    let Some((cmd, rest)) = args.split_first() else { return Err(CliError::Usage("missing command".into())) };
    let mut o = Options::new(rest);
    match cmd.to_str().unwrap_or("") {
        "--help" | "-h" | "help" => Ok(USAGE.to_string()),
        "--version" | "-V" => Ok(format!("halfcar {}", halfcar::VERSION)),
        "run" => run(&mut o),
        "paper" => paper(&mut o)?.print(),
        "report" => report(&mut o),
        "sensitivity" => sensitivity(&mut o)?.print(),
        "interval" => interval(&mut o)?.print(),
        "mean" => mean(&mut o)?.print(),
        "sweep" => sweep(&mut o)?.print(),
        "simulate" => simulate(&mut o),
        "presets" => presets::command(rest),
        "explain" => explain::explain(&mut o)?.print(),
        "modes" => explain::modes(&mut o)?.print(),
        _ => Err(CliError::Usage(format!("unknown command '{}'", clip(&cmd.to_string_lossy())))),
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
fn run(o: &mut Options) -> Result<String, CliError> {
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("run needs --config FILE".into()))?;
    o.flag("--json"); // the document is JSON either way; accepted as the other commands take it
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    let acc = spec.run(t)?;
    finish_run(&spec, &acc, Printed::json(RunOutput::new(&spec, acc.summary(spec.seed))).print()?)
}

/// `document` as the command's output, or, for a run that stopped at a
/// sample outside the supported range, with the note saying where and why
/// on stderr and status 3 ([`CliError::Stopped`]).
fn finish_run(
    spec: &halfcar::montecarlo::RunSpec,
    acc: &halfcar::montecarlo::Accumulator,
    document: String,
) -> Result<String, CliError> {
    match acc.stopped() {
        None => Ok(document),
        Some(st) => Err(CliError::Stopped {
            message: format!(
                "the run stopped at sample {} of N = {}; the results are those of the {} samples before it \
                 (`stopped` in the document): {}",
                st.sample,
                spec.samples,
                acc.merged_samples(),
                st.reason
            ),
            document,
        }),
    }
}

/// `halfcar paper [--samples N] [--seed S] [--method M] [--band LO HI] [--json] [--threads N]`.
fn paper(o: &mut Options) -> Result<Printed<PaperOutput>, CliError> {
    let samples = o.whole("--samples")?;
    let seed = o.whole("--seed")?;
    let method = match o.value("--method")? {
        None => Method::Modal,
        Some(m) => {
            Method::from_name(m).ok_or_else(|| CliError::Input(format!("--method = {m}: must be modal or exact")))?
        }
    };
    let band = match o.texts("--band", 2)? {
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
    // N and seed by the same rules as a config file's (and its defaults, 10 000 and 1).
    let spec = Config { samples, seed, ..Config::default() }.to_spec()?;
    let (samples, seed) = (spec.samples, spec.seed);
    let rows = study::run(band, method, samples, seed, t)?;
    let doc = PaperOutput::new(band, method, samples, seed, rows);
    Ok(Printed::either(doc, json, |d| study::render_text(&d.rows, band, method, samples, seed)))
}

/// `halfcar report --config FILE --out FILE.html [--study] [--interval K] [--sobol] [--baseline FILE] [--date TEXT] [--threads N]`:
/// writes the file and says so.
fn report(o: &mut Options) -> Result<String, CliError> {
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("report needs --config FILE".into()))?;
    let out = o.path("--out")?.ok_or_else(|| CliError::Usage("report needs --out FILE.html".into()))?;
    let with_study = o.flag("--study");
    let with_sobol = o.flag("--sobol");
    let interval_k: Option<f64> = o.number("--interval", "a number (k of mean ± k·σ)")?;
    let baseline_path = o.path("--baseline")?;
    let date = o.value("--date")?.map(str::to_string).unwrap_or_else(now_utc);
    let speeds = o.value("--speeds")?.map(Speeds::parse).transpose()?;
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    if let Some(speeds) = speeds {
        halfcar::montecarlo::refuse(&spec, "halfcar report --speeds")?;
        if with_study || with_sobol || interval_k.is_some() || baseline_path.is_some() {
            return Err(CliError::Usage(
                "a sweep report (--speeds) takes none of --study, --sobol, --interval, --baseline".into(),
            ));
        }
        let file = OutFile::open(out)?;
        let html = halfcar::report::render_sweep(&SweepOutput::run(&spec, &speeds, t)?, &date)?;
        return file.write(&html);
    }
    // The added sections are computed at the config's samples as N: a target
    // (which may stop the run earlier) is refused with them, as `halfcar
    // sensitivity` and `interval` refuse it; limits only add to the run's section.
    let sections = [(with_study, "--study"), (with_sobol, "--sobol"), (interval_k.is_some(), "--interval")];
    if let Some((_, flag)) = sections.iter().find(|(on, _)| *on) {
        halfcar::montecarlo::refuse_target(&spec, &format!("halfcar report {flag}"))?;
    }
    // Every input checked before the work: the baseline, the box, the Sobol design, then the output file.
    let baseline = baseline_path.map(read_baseline).transpose()?;
    let interval_box =
        interval_k.map(|k| sensitivity::IntervalBox::from_sigma(&spec, k).map(|b| (k, b))).transpose()?;
    let sobol_plan = with_sobol.then(|| sensitivity::SobolPlan::new(&spec, spec.samples)).transpose()?;
    let file = OutFile::open(out)?;
    let acc = spec.run(t)?;
    let study_rows = if with_study {
        let rows = study::run(spec.band, spec.method, spec.samples, spec.seed, t)?;
        Some(rows.iter().map(|r| study::compare(r.varied, &r.summary)).collect::<Vec<_>>())
    } else {
        None
    };
    let bounds = match interval_box {
        None => None,
        Some((k, bx)) => Some((k, sensitivity::interval(&spec, &bx, t)?)),
    };
    let interval = bounds.as_ref().map(|(k, r)| halfcar::report::IntervalReport { k: *k, result: r });
    let sobol = match sobol_plan {
        Some(plan) => Some(halfcar::report::SobolReport::from_result(&plan.run(t)?)?),
        None => None,
    };
    let html = halfcar::report::render(&halfcar::report::ReportInput {
        study: study_rows.as_deref(),
        interval,
        baseline: baseline.as_ref(),
        sobol: sobol.as_ref(),
        ..halfcar::report::ReportInput::new(&spec, &acc, &date)
    })?;
    let done = file.write(&html)?;
    finish_run(&spec, &acc, done)
}

/// A file a command writes its result to (`report --out`), opened before the
/// work so that a path that cannot be written (a missing directory, no
/// permission) fails at once, not after minutes of computing. It is opened
/// without truncating: an existing file keeps its contents until the result
/// replaces them, and one this run created is removed again if the run
/// fails, so a failed run leaves the path as it found it.
struct OutFile<'a> {
    path: &'a Path,
    file: Option<std::fs::File>,
    created: bool,
}

impl<'a> OutFile<'a> {
    fn open(path: &'a Path) -> Result<Self, CliError> {
        let cannot = |e: std::io::Error| CliError::Output(format!("cannot write '{}': {e}", path.display()));
        let mut options = std::fs::OpenOptions::new();
        options.write(true);
        let (file, created) = match options.clone().create_new(true).open(path) {
            Ok(f) => (f, true),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => (options.open(path).map_err(cannot)?, false),
            Err(e) => return Err(cannot(e)),
        };
        Ok(OutFile { path, file: Some(file), created })
    }

    /// Replace the file's contents by `text`, and say so.
    fn write(mut self, text: &str) -> Result<String, CliError> {
        let shown = self.path.display();
        let cannot = |e: std::io::Error| CliError::Output(format!("cannot write '{shown}': {e}"));
        let mut file = self.file.take().expect("written once");
        // A regular file is emptied first (it may be longer than `text`); a
        // device (`/dev/stdout`, `/dev/full`) cannot be truncated and needs not.
        if file.metadata().map_err(cannot)?.is_file() {
            file.set_len(0).map_err(cannot)?;
        }
        file.write_all(text.as_bytes()).and_then(|()| file.flush()).map_err(cannot)?;
        self.created = false; // written: kept, whatever happens next
        Ok(format!("halfcar: wrote {shown} ({} bytes)", text.len()))
    }
}

impl Drop for OutFile<'_> {
    fn drop(&mut self) {
        if self.created {
            drop(self.file.take());
            let _ = std::fs::remove_file(self.path);
        }
    }
}

/// The run of `--baseline FILE`: a results file of `halfcar run` (or the
/// page's "Results JSON") or a halfcar report, read back strictly
/// ([`RunOutput::from_document`]).
fn read_baseline(path: &Path) -> Result<RunOutput, CliError> {
    let shown = path.display();
    let cannot = |e: std::io::Error| CliError::Input(format!("cannot read baseline file '{shown}': {e}"));
    let limit = halfcar::report::MAX_IMPORT_BYTES;
    let mut bytes = Vec::new();
    std::fs::File::open(path).and_then(|f| f.take(limit as u64 + 1).read_to_end(&mut bytes)).map_err(cannot)?;
    if bytes.len() > limit {
        return Err(CliError::Input(format!("baseline file '{shown}': larger than {limit} bytes")));
    }
    let text = halfcar::config::text::decode_text(&bytes)
        .map_err(|e| CliError::Input(format!("baseline file '{shown}': {e}")))?;
    let imported =
        halfcar::report::import_run(&text).map_err(|e| CliError::Input(format!("baseline file '{shown}': {e}")))?;
    match imported.run {
        Some(run) => run.map_err(|e| CliError::Input(format!("baseline file '{shown}': {e}"))),
        None => Err(CliError::Input(format!(
            "baseline file '{shown}': a config, not results (give the results of `halfcar run` or a report)"
        ))),
    }
}

/// `halfcar sensitivity --config FILE [--json] [--threads N]`.
fn sensitivity(o: &mut Options) -> Result<Printed<SensitivityOutput>, CliError> {
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("sensitivity needs --config FILE".into()))?;
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    // Every reason at once (correlation, wheelbase, N, sampling, target, limits), not one per try.
    sensitivity::sobol_check(&spec, "halfcar sensitivity")?;
    let sobol = sensitivity::SobolPlan::new(&spec, spec.samples)?.run(t)?;
    let fosm = sensitivity::fosm(&spec)?;
    Ok(Printed::either(SensitivityOutput::new(&spec, sobol, fosm), json, render_sensitivity))
}

/// `halfcar interval --config FILE [--k K] [--json] [--threads N]`.
fn interval(o: &mut Options) -> Result<Printed<IntervalOutput>, CliError> {
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("interval needs --config FILE".into()))?;
    let k: f64 = o.number("--k", "a number")?.unwrap_or(1.0);
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    halfcar::montecarlo::refuse(&spec, "halfcar interval")?;
    let bx = sensitivity::IntervalBox::from_sigma(&spec, k)?;
    let r = sensitivity::interval(&spec, &bx, t)?;
    Ok(Printed::either(IntervalOutput::new(&spec, k, r), json, render_interval))
}

/// `halfcar sweep --config FILE --speeds LO:HI:N [--threads N] [--json]`.
fn sweep(o: &mut Options) -> Result<Printed<SweepOutput>, CliError> {
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("sweep needs --config FILE".into()))?;
    let speeds = o.value("--speeds")?.ok_or_else(|| CliError::Usage("sweep needs --speeds LO:HI:N".into()))?;
    let speeds = Speeds::parse(speeds)?;
    let json = o.flag("--json");
    let t = threads(o)?;
    o.finish()?;
    let spec = read_config(Some(path))?.to_spec()?;
    halfcar::montecarlo::refuse(&spec, "halfcar sweep")?;
    Ok(Printed::either(SweepOutput::run(&spec, &speeds, t)?, json, render_sweep))
}

/// The sweep as a table: per speed the ride outputs' mean and 5–95 % range, and the verdict.
fn render_sweep(d: &SweepOutput) -> String {
    let keys = [("seat_accel_wk", "a_wz seat (Wk)"), ("pitch_accel_we", "a_wθ (We)"), ("ride_av_sq", "a_v")];
    let mut s = String::from("Speed sweep: r.m.s. values, mean [5 %, 95 %] over the sampled vehicles\n");
    s.push_str(&format!("{:>9}", "v (m/s)"));
    for (_, label) in keys {
        s.push_str(&format!("  {label:>28}"));
    }
    s.push('\n');
    for r in &d.runs {
        s.push_str(&format!("{:>9.4}", r.speed));
        for (key, _) in keys {
            let cell =
                r.rms.get(key).map_or("–".to_string(), |m| format!("{:.4} [{:.4}, {:.4}]", m.mean, m.p05, m.p95));
            s.push_str(&format!("  {cell:>28}"));
        }
        s.push('\n');
    }
    s.push_str("a_wz, a_v in m/s², a_wθ in rad/s²; ISO 2631-1 comfort at each speed:\n");
    for r in &d.runs {
        if let Some(c) = r.comfort.get("ride_av") {
            s.push_str(&format!("  {:>9.4} m/s: {}\n", r.speed, c.verdict));
        }
    }
    if !d.comfort_reading.is_empty() {
        s.push_str(&format!("{}\n", d.comfort_reading));
    }
    s
}

/// `halfcar simulate --config FILE [--duration S] [--dt S] [--vehicle mean|INDEX] [--json | --csv]`.
fn simulate(o: &mut Options) -> Result<String, CliError> {
    use halfcar::montecarlo::of_run;
    use halfcar::simulate::{SimulationOutput, Trace, VehicleChoice};
    let path = o.path("--config")?.ok_or_else(|| CliError::Usage("simulate needs --config FILE".into()))?;
    let duration: f64 = o.number("--duration", "a number of seconds")?.unwrap_or(60.0);
    let dt: Option<f64> = o.number("--dt", "a number of seconds")?;
    let vehicle = o.value("--vehicle")?.unwrap_or("mean");
    let (json, csv) = (o.flag("--json"), o.flag("--csv"));
    o.finish()?;
    if json && csv {
        return Err(CliError::Usage("simulate takes --json or --csv, not both".into()));
    }
    let spec = read_config(Some(path))?.to_spec()?;
    let choice = VehicleChoice::parse(vehicle, spec.samples)?;
    // Without --dt, 1 ms or what the band's upper edge needs (the page's default too).
    let dt = dt.unwrap_or_else(|| halfcar::simulate::default_dt_s(&spec.band));
    let sim_spec = of_run(&spec, choice, duration, dt)?;
    let sim = sim_spec.run()?;
    if csv {
        return Ok(sim.csv().trim_end().to_string());
    }
    let doc = SimulationOutput::new(&sim_spec, choice, &sim);
    if json {
        return to_json(&doc);
    }
    let mut s = format!(
        "Time-domain ride: {:.3} s in {} steps of {:.4e} s, road seed {}, vehicle {}, band {:.3}–{:.3} Hz\n",
        doc.duration, doc.steps, doc.dt, doc.seed, doc.vehicle, doc.band_hz[0], doc.band_hz[1]
    );
    s.push_str(&format!("{:<18} {:>14} {:>14} {:>8}\n", "output", "r.m.s.", "spectral", "ratio"));
    for t in Trace::ALL {
        let (key, unit) = t.key_unit();
        let r = &doc.outputs[key];
        s.push_str(&format!(
            "{key:<18} {:>14.6e} {:>14.6e} {:>8.4}  {unit}\n",
            r.rms,
            r.spectral_rms,
            r.rms / r.spectral_rms
        ));
    }
    s.push_str("spectral: the exact method's band r.m.s. of the same vehicle and road.");
    Ok(s)
}

/// `halfcar mean [--config FILE]`.
fn mean(o: &mut Options) -> Result<Printed<MeanVehicle>, CliError> {
    let path = o.path("--config")?;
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
        "Sobol indices (Saltelli/Jansen estimators, N = {}, {} model runs; delta-method 95 % intervals) and FOSM\n",
        d.base_samples, d.evaluations
    );
    for w in &d.warnings {
        let _ = writeln!(s, "Note: {w}.");
    }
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
