//! WebAssembly bindings: a thin layer over the core for the page and its
//! workers. Config objects come in through serde (the same shape as the
//! CLI's `--config`), numbers go out as typed arrays or plain objects, and
//! every error becomes a JS `Error` that keeps its structure: besides the
//! message it carries `kind`, `field`, `value`, `rule`, `context` and
//! `check`, the rule as data ([`ErrorInfo`], [`Rule`]), so the page never
//! parses a message or a rule.
//! No maths here.

use crate::config::{self, Config};
use crate::error::{ErrorInfo, Rule};
use crate::montecarlo::{self, Accumulator as CoreAccumulator, BatchResult, RunSpec};
use crate::output::{self, MeanVehicle, RunOutput};
use crate::params::{Param, N_PARAMS};
use crate::spectral::{Method, Response};
use crate::stats::Moments;
use crate::study::{self, Varied};
use crate::Error;
use js_sys::{Array, Float64Array, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// What every binding throws: a JS `Error` whose message is the CLI's, with
/// the parts of [`ErrorInfo`] as properties.
fn js_err(e: Error) -> JsValue {
    let info = ErrorInfo::from(&e);
    let err = js_sys::Error::new(&info.message);
    let opt = |v: &Option<String>| v.as_deref().map_or(JsValue::NULL, JsValue::from_str);
    for (key, value) in [
        ("kind", JsValue::from_str(info.kind)),
        ("field", JsValue::from_str(&info.field)),
        ("value", opt(&info.value)),
        ("rule", JsValue::from_str(&info.rule)),
        ("context", opt(&info.context)),
        // A rule is plain data (numbers, texts, lists): its conversion cannot fail.
        ("check", info.check.as_ref().map_or(JsValue::NULL, |c| to_js(c).unwrap_or(JsValue::NULL))),
    ] {
        // Setting a property on a fresh Error object cannot fail.
        let _ = Reflect::set(&err, &JsValue::from_str(key), &value);
    }
    err.into()
}

fn unknown_output(key: &str) -> JsValue {
    js_err(Error::invalid("output", key, "is not an output of this run"))
}

/// A fault of the bindings themselves (a bug, not the input).
fn internal(context: &str, message: impl std::fmt::Display) -> JsValue {
    js_err(Error::internal(context, message.to_string()))
}

fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| internal("bindings", format!("cannot convert the result: {e}")))
}

/// A JS value as the JSON document `JSON.stringify` would make of it, read
/// strictly, so that every entry point accepts exactly what `halfcar run
/// --config` accepts, with the same messages: plain objects (prototype
/// `Object.prototype` or `null`) and arrays only, their own enumerable
/// string keys only (nothing inherited), properties that are `undefined`
/// left out and array elements that are `undefined` read as `null` (as
/// `JSON.stringify` does), integral numbers as integers; the same size and
/// depth limits as a document. Refused where `JSON.stringify` would quietly
/// drop or change something: functions and symbols, `NaN` and infinities,
/// Maps, Dates and other objects. A `BigInt` is read as the integer it is
/// (the form passes whole numbers typed beyond 2⁵³ that way, so a message
/// shows what was typed).
struct JsonReader {
    /// Bytes of JSON text still allowed (an estimate of what `JSON.stringify` would write).
    budget: usize,
    object_prototype: JsValue,
}

impl JsonReader {
    fn new() -> Self {
        let object_prototype = js_sys::Object::get_prototype_of(&js_sys::Object::new().into()).into();
        JsonReader { budget: config::MAX_JSON_BYTES, object_prototype }
    }

    fn spend(&mut self, bytes: usize) -> Result<(), Error> {
        self.budget = self
            .budget
            .checked_sub(bytes)
            .ok_or_else(|| Error::parse(".", format!("document larger than {} bytes", config::MAX_JSON_BYTES)))?;
        Ok(())
    }

    fn read(&mut self, v: &JsValue, path: &str, depth: usize) -> Result<serde_json::Value, Error> {
        use serde_json::Value;
        let at = |p: &str| if p.is_empty() { ".".to_string() } else { p.to_string() };
        if v.is_null() {
            self.spend(4)?;
            return Ok(Value::Null);
        }
        if let Some(b) = v.as_bool() {
            self.spend(5)?;
            return Ok(Value::Bool(b));
        }
        if let Some(x) = v.as_f64() {
            self.spend(24)?;
            if !x.is_finite() {
                return Err(Error::invalid(at(path), crate::error::Num(x), "must be a finite number"));
            }
            // Whole numbers as integers, as JSON.stringify writes them (below 1e21).
            if let Some(n) = config::whole_number(x) {
                return Ok(Value::Number(n));
            }
            return serde_json::Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| Error::internal("bindings", "a finite number has no JSON form"));
        }
        if let Some(text) = v.as_string() {
            self.spend(text.len() + 2)?;
            return Ok(Value::String(text));
        }
        if v.is_bigint() {
            let digits: String = js_sys::BigInt::from(v.clone())
                .to_string(10)
                .map_err(|_| Error::internal("bindings", "a BigInt has no decimal form"))?
                .into();
            self.spend(digits.len())?;
            // Beyond u64 and i64, the number a document's digits give (a float), so that a
            // whole-number field refuses it by its own range rule, as it does a config's.
            return digits
                .parse::<u64>()
                .map(Into::into)
                .or_else(|_| digits.parse::<i64>().map(Into::into))
                .ok()
                .or_else(|| digits.parse::<f64>().ok().and_then(serde_json::Number::from_f64))
                .map(Value::Number)
                .ok_or_else(|| Error::invalid(at(path), digits, "is out of range"));
        }
        if v.is_undefined() || v.is_function() || v.is_symbol() || !v.is_object() {
            let what = if v.is_undefined() {
                "undefined"
            } else if v.is_function() {
                "a function"
            } else if v.is_symbol() {
                "a symbol"
            } else {
                "a value JSON cannot hold"
            };
            return Err(Error::parse(at(path), format!("expected a JSON value, found {what}")));
        }
        if depth >= config::MAX_JSON_DEPTH {
            return Err(Error::parse(".", format!("nested deeper than {} levels", config::MAX_JSON_DEPTH)));
        }
        let get =
            |key: &JsValue| Reflect::get(v, key).map_err(|_| Error::parse(at(path), "a property could not be read"));
        if Array::is_array(v) {
            let len = Array::from(v).length();
            self.spend(2)?;
            let mut items = Vec::new();
            for i in 0..len {
                let item = get(&JsValue::from(i))?;
                let child = format!("{path}[{i}]");
                items.push(if item.is_undefined() { Value::Null } else { self.read(&item, &child, depth + 1)? });
                self.spend(1)?;
            }
            return Ok(Value::Array(items));
        }
        let proto: JsValue = js_sys::Object::get_prototype_of(v).into();
        if !(proto.is_null() || js_sys::Object::is(&proto, &self.object_prototype)) {
            let name = Reflect::get(&proto, &"constructor".into())
                .ok()
                .and_then(|c| Reflect::get(&c, &"name".into()).ok())
                .and_then(|n| n.as_string())
                .filter(|n| !n.is_empty())
                .map_or_else(|| "an object with another prototype".to_string(), |n| format!("a {n}"));
            return Err(Error::parse(at(path), format!("expected a plain object, found {name}")));
        }
        self.spend(2)?;
        let mut out = serde_json::Map::new();
        for key in js_sys::Object::keys(v.unchecked_ref::<js_sys::Object>()).iter() {
            let name = key.as_string().unwrap_or_default();
            let value = get(&key)?;
            if value.is_undefined() {
                continue;
            }
            self.spend(name.len() + 4)?;
            let child = if path.is_empty() { name.clone() } else { format!("{path}.{name}") };
            let value = self.read(&value, &child, depth + 1)?;
            out.insert(name, value);
        }
        Ok(Value::Object(out))
    }
}

/// A number argument: a JS number only. A string, `null` or a boolean is an
/// error, not converted (wasm-bindgen's `f64` parameters would convert `"2"`
/// to 2 and `null` to 0).
fn number_arg(name: &str, v: &JsValue) -> Result<f64, JsValue> {
    v.as_f64().ok_or_else(|| {
        let shown = if let Some(s) = v.as_string() {
            format!("\"{s}\" (text)")
        } else if v.is_null() {
            "null".into()
        } else if v.is_undefined() {
            "undefined".into()
        } else if let Some(b) = v.as_bool() {
            b.to_string()
        } else {
            "an object".into()
        };
        js_err(Error::invalid(name, shown, "must be a number"))
    })
}

/// A config given as a JS object, read as [`JsonReader`] does and then as the
/// CLI reads a document ([`Config::from_value`]).
fn parse_config(v: JsValue) -> Result<Config, Error> {
    Config::from_value(JsonReader::new().read(&v, "", 0)?)
}

fn parse_spec(v: JsValue) -> Result<RunSpec, JsValue> {
    parse_config(v).and_then(|c| c.to_spec()).map_err(js_err)
}

/// Tool version.
#[wasm_bindgen]
pub fn version() -> String {
    crate::VERSION.to_string()
}

/// The complete default configuration (Table 1, CoV 0, the paper's road,
/// 0.5–80 Hz band, modal, N = 10 000, seed 1).
#[wasm_bindgen(js_name = defaultConfig)]
pub fn default_config() -> Result<JsValue, JsValue> {
    let spec = Config::default().to_spec().map_err(js_err)?;
    to_js(&Config::from_spec(&spec))
}

/// Validate a config and return `{config, errors}`: `config` complete (every
/// field explicit) when it is valid, else `null`; `errors` every field error
/// at once ([`crate::config::validate_config`]), each `{kind, field, value, rule,
/// context, message}`, or the one parse error when the document's shape is wrong.
#[wasm_bindgen(js_name = validateConfig)]
pub fn validate_config(config: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Validated {
        config: Option<Config>,
        errors: Vec<ErrorInfo>,
    }
    let out = match parse_config(config) {
        Err(e) => Validated { config: None, errors: vec![ErrorInfo::from(&e)] },
        Ok(c) => match c.validate() {
            Ok(spec) => Validated { config: Some(Config::from_spec(&spec)), errors: Vec::new() },
            Err(errors) => Validated { config: None, errors: errors.iter().map(ErrorInfo::from).collect() },
        },
    };
    to_js(&out)
}

/// Validate a config and return it complete (every field explicit).
#[wasm_bindgen(js_name = normalizeConfig)]
pub fn normalize_config(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&Config::from_spec(&parse_spec(config)?))
}

/// Largest document the page imports (a config, a results file, a report), bytes.
#[wasm_bindgen(js_name = maxImportBytes)]
pub fn max_import_bytes() -> usize {
    crate::report::MAX_IMPORT_BYTES
}

/// The text of a file's bytes, decoded as every entry point decodes a
/// document: UTF-8 (a byte-order mark allowed) or UTF-16 with its byte-order mark.
#[wasm_bindgen(js_name = decodeDocument)]
pub fn decode_document(bytes: &[u8]) -> Result<String, JsValue> {
    config::text::decode_text(bytes).map_err(js_err)
}

/// The config of an imported document, validated and complete:
/// `{config, source}` with `source` `config`, `results` (a results file's
/// config) or `report` (a report's embedded config).
#[wasm_bindgen(js_name = importDocument)]
pub fn import_document(text: &str) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Imported {
        config: Config,
        source: crate::report::Source,
    }
    let (config, source) = crate::report::import_document(text).map_err(js_err)?;
    let spec = config.to_spec().map_err(js_err)?;
    to_js(&Imported { config: Config::from_spec(&spec), source })
}

/// Parse and validate a config given as JSON text (the URL hash).
#[wasm_bindgen(js_name = parseConfigJson)]
pub fn parse_config_json(text: &str) -> Result<JsValue, JsValue> {
    let spec = Config::from_json(text).and_then(|c| c.to_spec()).map_err(js_err)?;
    to_js(&Config::from_spec(&spec))
}

/// A config given as JSON text, read strictly but not validated: every
/// field explicit, the values given kept as given ([`Config::filled`]), so
/// that a link refused for a value fills the form, which shows each error at
/// its field. Throws only when the document's shape is wrong (a parse error).
#[wasm_bindgen(js_name = readConfigJson)]
pub fn read_config_json(text: &str) -> Result<JsValue, JsValue> {
    to_js(&Config::from_json(text).and_then(|c| c.filled()).map_err(js_err)?)
}

/// A link refused by [`parse_config_json`], taken back as far as the form can
/// show it ([`Config::recover_json`]): `{config, invalid}`, `invalid` the
/// values by field (`road.class`, `seat.x`) that the form puts back at their
/// fields. Read strictly (a key given twice is refused whole); throws when
/// the document's shape is wrong elsewhere.
#[wasm_bindgen(js_name = recoverConfigJson)]
pub fn recover_config_json(text: &str) -> Result<JsValue, JsValue> {
    to_js(&Config::recover_json(text).map_err(js_err)?)
}

/// Key, symbol, meaning, unit, Table 1 value and accepted range of each parameter.
#[wasm_bindgen(js_name = parameterInfo)]
pub fn parameter_info() -> Result<JsValue, JsValue> {
    to_js(&Param::ALL.map(|p| p.info()))
}

/// Output columns (key, label, unit, group) for a method name.
#[wasm_bindgen(js_name = outputInfo)]
pub fn output_info(method: &str) -> Result<JsValue, JsValue> {
    let m =
        Method::from_name(method).ok_or_else(|| js_err(Error::invalid("method", method, "must be modal or exact")))?;
    to_js(&montecarlo::outputs(m))
}

/// The r.m.s. of each mean square (key, label, unit, group `rms`): the
/// `rms` part of a summary.
#[wasm_bindgen(js_name = rmsInfo)]
pub fn rms_info() -> Result<JsValue, JsValue> {
    to_js(&montecarlo::rms_outputs())
}

/// The config's limits as thresholds on its histograms (which are of the
/// columns): `{COLUMN: threshold}`, an r.m.s. limit t at t² on its mean
/// square's ([`crate::convergence::histogram_thresholds`]).
#[wasm_bindgen(js_name = histogramThresholds)]
pub fn histogram_thresholds(config: JsValue) -> Result<JsValue, JsValue> {
    let spec = parse_spec(config)?;
    to_js(&crate::convergence::histogram_thresholds(spec.method, &spec.limits))
}

/// The statistics a convergence target takes (`mean`, `std`, `p95`).
#[wasm_bindgen(js_name = targetStatistics)]
pub fn target_statistics() -> Vec<String> {
    crate::convergence::Statistic::ALL.iter().map(|s| s.name().to_string()).collect()
}

/// Samples per batch.
#[wasm_bindgen(js_name = batchSize)]
pub fn batch_size() -> usize {
    montecarlo::BATCH_SIZE
}

/// Largest number of samples accepted.
#[wasm_bindgen(js_name = maxSamples)]
pub fn max_samples() -> f64 {
    montecarlo::MAX_SAMPLES as f64
}

/// Samples kept per output for quantiles, histograms and CSV export.
#[wasm_bindgen(js_name = keepCap)]
pub fn keep_cap() -> usize {
    montecarlo::KEEP_CAP
}

/// A fresh random seed in [0, 2⁵³ − 1], from the platform's entropy.
#[wasm_bindgen(js_name = newSeed)]
pub fn new_seed() -> Result<f64, JsValue> {
    let mut b = [0u8; 8];
    getrandom::fill(&mut b).map_err(|e| internal("new seed", format!("the platform gave no entropy: {e}")))?;
    Ok((u64::from_le_bytes(b) & montecarlo::MAX_SEED) as f64)
}

/// Computes batches of one run (used inside a worker).
#[wasm_bindgen]
pub struct Runner {
    spec: RunSpec,
}

/// One computed batch, handed to the main thread.
#[wasm_bindgen(getter_with_clone)]
pub struct Batch {
    /// Batch number.
    pub index: usize,
    /// Samples in the batch.
    pub count: usize,
    /// `nOutputs × count` values, column-major (output by output).
    pub values: Float64Array,
    /// Redraws per parameter.
    pub redraws: Float64Array,
    /// The batch's moments, seven numbers each ([`Moments::to_parts`]): every
    /// output column's, then every mean square's r.m.s.
    pub moments: Float64Array,
    /// Values above each limit's threshold (the config's limits by name).
    pub exceedances: Float64Array,
    /// Samples that used the quadrature fallback.
    #[wasm_bindgen(js_name = quadratureFallbacks)]
    pub quadrature_fallbacks: f64,
    /// Samples whose modal analysis coupled a cluster of close modes.
    #[wasm_bindgen(js_name = modalCoupled)]
    pub modal_coupled: f64,
    /// A stop instead of samples ([`BatchResult::stopped`]): the sample outside
    /// the supported range (undefined for a batch of results).
    #[wasm_bindgen(js_name = stoppedSample)]
    pub stopped_sample: Option<f64>,
    /// The core's message for that sample (undefined with no stop).
    #[wasm_bindgen(js_name = stoppedReason)]
    pub stopped_reason: Option<String>,
}

#[wasm_bindgen]
impl Runner {
    /// Validate the config; throws with the field named.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<Runner, JsValue> {
        Ok(Runner { spec: parse_spec(config)? })
    }

    /// Number of batches of the run.
    #[wasm_bindgen(getter, js_name = nBatches)]
    pub fn n_batches(&self) -> usize {
        self.spec.n_batches()
    }

    /// Number of output columns.
    #[wasm_bindgen(getter, js_name = nOutputs)]
    pub fn n_outputs(&self) -> usize {
        self.spec.n_outputs()
    }

    /// Compute batch `index`.
    #[wasm_bindgen(js_name = runBatch)]
    pub fn run_batch(&self, index: usize) -> Result<Batch, JsValue> {
        let b = self.spec.run_batch(index).map_err(js_err)?;
        Ok(Batch {
            index: b.index,
            count: b.count,
            values: Float64Array::from(b.values.as_slice()),
            redraws: Float64Array::from(b.redraws.map(|r| r as f64).as_slice()),
            moments: Float64Array::from(b.moments.iter().flat_map(|m| m.to_parts()).collect::<Vec<_>>().as_slice()),
            exceedances: Float64Array::from(b.exceedances.iter().map(|&k| k as f64).collect::<Vec<_>>().as_slice()),
            quadrature_fallbacks: b.quadrature_fallbacks as f64,
            modal_coupled: b.modal_coupled as f64,
            stopped_sample: b.stopped.as_ref().map(|s| s.sample as f64),
            stopped_reason: b.stopped.map(|s| s.reason),
        })
    }
}

/// Merges batches in batch order whatever the arrival order: a run's on the
/// main thread, or a study row computed and summarised whole in a worker
/// ([`Accumulator::compute_batch`]).
#[wasm_bindgen]
pub struct Accumulator {
    spec: RunSpec,
    acc: CoreAccumulator,
}

#[wasm_bindgen]
impl Accumulator {
    /// An empty accumulator for a config.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<Accumulator, JsValue> {
        let spec = parse_spec(config)?;
        Ok(Accumulator { acc: CoreAccumulator::new(&spec), spec })
    }

    /// Add one batch (as produced by [`Runner::run_batch`]: its fields in order;
    /// a stop has both `stopped_sample` and `stopped_reason`, a batch of results neither).
    #[wasm_bindgen(js_name = addBatch)]
    #[allow(clippy::too_many_arguments)]
    pub fn add_batch(
        &mut self,
        index: usize,
        count: usize,
        values: Vec<f64>,
        redraws: Vec<f64>,
        quadrature_fallbacks: f64,
        modal_coupled: f64,
        moments: Vec<f64>,
        exceedances: Vec<f64>,
        stopped_sample: Option<f64>,
        stopped_reason: Option<String>,
    ) -> Result<(), JsValue> {
        let mut r = [0u64; N_PARAMS];
        if redraws.len() != N_PARAMS {
            return Err(internal("batch", format!("redraws must have {N_PARAMS} entries, not {}", redraws.len())));
        }
        for (t, x) in r.iter_mut().zip(&redraws) {
            *t = *x as u64;
        }
        let bad_moments = || internal("batch", "moments must be groups of seven numbers with a whole count");
        if !moments.len().is_multiple_of(7) {
            return Err(bad_moments());
        }
        let stopped = match (stopped_sample, stopped_reason) {
            (None, None) => None,
            (Some(sample), Some(reason)) if sample >= 0.0 && sample.fract() == 0.0 => {
                Some(montecarlo::Stopped { sample: sample as u64, reason })
            }
            _ => return Err(internal("batch", "a stop needs its sample (a whole number) and its reason")),
        };
        let moments = moments
            .chunks_exact(7)
            .map(|p| Moments::from_parts([p[0], p[1], p[2], p[3], p[4], p[5], p[6]]))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(bad_moments)?;
        self.acc
            .add(BatchResult {
                index,
                count,
                values,
                moments,
                exceedances: exceedances.iter().map(|&k| k as u64).collect(),
                redraws: r,
                quadrature_fallbacks: quadrature_fallbacks as u64,
                modal_coupled: modal_coupled as u64,
                stopped,
            })
            .map_err(js_err)
    }

    /// Compute batch `index` of this accumulator's own run and add it, without
    /// the values leaving wasm: a worker reducing a whole run itself (the paper
    /// study's rows) needs no `Runner` and no copies through JS. The same
    /// numbers as [`Runner::run_batch`] then [`Accumulator::add_batch`].
    #[wasm_bindgen(js_name = computeBatch)]
    pub fn compute_batch(&mut self, index: usize) -> Result<(), JsValue> {
        let b = self.spec.run_batch(index).map_err(js_err)?;
        self.acc.add(b).map_err(js_err)
    }

    /// Number of batches of the run (what [`Runner::n_batches`] gives for the same config).
    #[wasm_bindgen(getter, js_name = nBatches)]
    pub fn n_batches(&self) -> usize {
        self.spec.n_batches()
    }

    /// Samples merged so far.
    #[wasm_bindgen(getter, js_name = mergedSamples)]
    pub fn merged_samples(&self) -> f64 {
        self.acc.merged_samples() as f64
    }

    /// True once every batch is merged.
    #[wasm_bindgen(getter, js_name = isComplete)]
    pub fn is_complete(&self) -> bool {
        self.acc.is_complete()
    }

    /// Everything `halfcar run` prints, for the samples merged so far.
    pub fn summary(&self) -> Result<JsValue, JsValue> {
        to_js(&RunOutput::new(&self.spec, self.acc.summary(self.spec.seed)))
    }

    /// Histogram `{edges, counts}` of one output over the kept samples.
    pub fn histogram(&self, key: &str, bins: usize) -> Result<JsValue, JsValue> {
        let h = self.acc.histogram(key, bins.clamp(1, 1000)).ok_or_else(|| unknown_output(key))?;
        to_js(&h)
    }

    /// Bring one output's quantiles and `bins`-bin histogram up to date
    /// (`Accumulator::refresh` of the core): the page refreshes its outputs a
    /// few at a time between frames, so no task works through all of them.
    pub fn refresh(&self, key: &str, bins: usize) -> Result<(), JsValue> {
        if self.acc.refresh(key, bins.clamp(1, 1000)) {
            Ok(())
        } else {
            Err(unknown_output(key))
        }
    }

    /// [`Accumulator::summary`] while a run goes on: current moments, each
    /// output's quantiles as last refreshed.
    #[wasm_bindgen(js_name = progressSummary)]
    pub fn progress_summary(&self) -> Result<JsValue, JsValue> {
        to_js(&RunOutput::new(&self.spec, self.acc.progress_summary(self.spec.seed)))
    }

    /// [`Accumulator::histogram`] as last refreshed.
    #[wasm_bindgen(js_name = progressHistogram)]
    pub fn progress_histogram(&self, key: &str, bins: usize) -> Result<JsValue, JsValue> {
        let h = self.acc.progress_histogram(key, bins.clamp(1, 1000)).ok_or_else(|| unknown_output(key))?;
        to_js(&h)
    }

    /// The running estimate of one output (an output or r.m.s. key): after
    /// each merged batch, `{output, samples, mean, mean_lo, mean_hi, std,
    /// std_lo, std_hi}` (the 95 % intervals ± 1.96 se; null where there is no
    /// standard error), for the convergence chart.
    pub fn trace(&self, key: &str) -> Result<JsValue, JsValue> {
        to_js(&self.acc.trace(key).ok_or_else(|| unknown_output(key))?)
    }

    /// Kept samples as CSV text.
    #[wasm_bindgen(js_name = samplesCsv)]
    pub fn samples_csv(&self) -> String {
        self.acc.samples_csv()
    }

    /// The single-file HTML report of this run (same renderer as
    /// `halfcar report`). `generated` is the date text to print; `study` is
    /// optionally the array of the `comparison` parts of
    /// [`Accumulator::study_row`] over a paper study's rows, to include Tables 2 and 3.
    /// `interval_k`, when given, adds interval bounds over mean ± k·σ (a
    /// table and whiskers on the histograms).
    #[wasm_bindgen(js_name = renderReport)]
    pub fn render_report(&self, generated: &str, study: JsValue, interval_k: Option<f64>) -> Result<String, JsValue> {
        let rows: Option<Vec<study::RowComparison>> = if study.is_undefined() || study.is_null() {
            None
        } else {
            Some(serde_wasm_bindgen::from_value(study).map_err(|e| js_err(Error::parse("study", e.to_string())))?)
        };
        let bounds = match interval_k {
            None => None,
            Some(k) => {
                let bx = crate::sensitivity::IntervalBox::from_sigma(&self.spec, k).map_err(js_err)?;
                Some((k, crate::sensitivity::interval_sequential(&self.spec, &bx).map_err(js_err)?))
            }
        };
        let interval = bounds.as_ref().map(|(k, r)| crate::report::IntervalReport { k: *k, result: r });
        crate::report::render(&crate::report::ReportInput {
            study: rows.as_deref(),
            interval,
            ..crate::report::ReportInput::new(&self.spec, &self.acc, generated)
        })
        .map_err(js_err)
    }

    /// `{comparison, summary}` for a study row (`none`, a parameter key or
    /// `all`): the comparison with the paper's Tables 2 and 3 and
    /// [`Accumulator::summary`], both from one summary.
    #[wasm_bindgen(js_name = studyRow)]
    pub fn study_row(&self, varied: &str) -> Result<JsValue, JsValue> {
        #[derive(serde::Serialize)]
        struct Row {
            comparison: study::RowComparison,
            summary: RunOutput,
        }
        let summary = self.acc.summary(self.spec.seed);
        let v = Varied::from_name(varied).map_err(js_err)?;
        study::complete(v, &summary).map_err(js_err)?;
        let comparison = study::compare(v, &summary);
        to_js(&Row { comparison, summary: RunOutput::new(&self.spec, summary) })
    }
}

/// The density sketch of one parameter's marginal for the page's table:
/// `{param, unit, distribution, x, pdf, mean, std}` ([`Config::marginal_sketch`]:
/// only that parameter's entry must be valid).
#[wasm_bindgen(js_name = marginalDensity)]
pub fn marginal_density(config: JsValue, param: &str, points: usize) -> Result<JsValue, JsValue> {
    let p = Param::from_key(param).ok_or_else(|| js_err(Error::invalid("param", param, "is not a parameter key")))?;
    to_js(&parse_config(config).and_then(|c| c.marginal_sketch(p, points)).map_err(js_err)?)
}

/// Deterministic analysis of the config's mean vehicle: eq. (8) matrices,
/// modes, damped modes, mean squares by both methods.
#[wasm_bindgen(js_name = meanVehicle)]
pub fn mean_vehicle(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&MeanVehicle::new(&parse_spec(config)?).map_err(js_err)?)
}

/// Response PSDs of the mean vehicle and the Monte-Carlo 5–50–95 % band
/// over the first `samples` samples, on `points` log-spaced frequencies
/// across the config's band.
#[wasm_bindgen(js_name = psdBand)]
pub fn psd_band(config: JsValue, points: usize, samples: usize) -> Result<JsValue, JsValue> {
    let spec = parse_spec(config)?;
    to_js(&output::psd_band(&spec, points.clamp(2, 2000), samples.min(2000)).map_err(js_err)?)
}

/// The study's 14 rows as complete configs: `[{varied, config}]` (titles come with `studyRow`).
#[wasm_bindgen(js_name = paperStudyRows)]
pub fn paper_study_rows(config: JsValue) -> Result<JsValue, JsValue> {
    let base = parse_spec(config)?;
    let out = Array::new();
    for v in study::rows() {
        let spec = study::row_spec(v, base.band, base.method, base.samples, base.seed).map_err(js_err)?;
        let o = js_sys::Object::new();
        Reflect::set(&o, &"varied".into(), &v.name().into())
            .map_err(|_| internal("study rows", "cannot build a row"))?;
        Reflect::set(&o, &"config".into(), &to_js(&Config::from_spec(&spec))?)
            .map_err(|_| internal("study rows", "cannot build a row"))?;
        out.push(&o);
    }
    Ok(out.into())
}

/// The config of `window.halfcar.study(config)`, validated and complete:
/// only the fields the study uses ([`study::config_of`]); any other is
/// refused by name. (The Paper study view takes the form's band, method, N
/// and seed from the whole config, which [`paper_study_rows`] reads.)
#[wasm_bindgen(js_name = studyConfig)]
pub fn study_config(config: JsValue) -> Result<JsValue, JsValue> {
    let value = JsonReader::new().read(&config, "", 0).map_err(js_err)?;
    to_js(&study::config_of(value).map_err(js_err)?)
}

/// The options of a `window.halfcar` call (`call`: run, study, sensitivity,
/// sweep or simulate), read as strictly as a config
/// ([`config::options::read`]): `undefined` is no options; an unknown name,
/// a value of another type, or options that are not an object throw,
/// naming it. Returns the options given, typed.
#[wasm_bindgen(js_name = callOptions)]
pub fn call_options(call: &str, options: JsValue) -> Result<JsValue, JsValue> {
    let value = if options.is_undefined() {
        serde_json::Value::Object(Default::default())
    } else {
        JsonReader::new().read(&options, "", 0).map_err(js_err)?
    };
    to_js(&config::options::read(call, &value).map_err(js_err)?)
}

/// Keys, labels and units of the mean-square responses.
#[wasm_bindgen(js_name = responseInfo)]
pub fn response_info() -> Result<JsValue, JsValue> {
    to_js(&Response::ALL.map(|r| r.info()))
}

/// Every reason the config cannot run the Sobol analysis, at once, in the
/// form's words: `[{field, input, setting, needs, why, text}]`, empty when it
/// can ([`crate::sensitivity::sobol_blockers`]).
#[wasm_bindgen(js_name = sobolBlockers)]
pub fn sobol_blockers(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&crate::sensitivity::sobol_blockers(&parse_spec(config)?))
}

/// The nearest config the Sobol analysis can run: `{config, changes, text}`,
/// `changes` as [`config_changes`] gives them, `text` one sentence of them
/// ([`crate::sensitivity::sobol_supported`]).
#[wasm_bindgen(js_name = sobolSupported)]
pub fn sobol_supported(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&crate::sensitivity::sobol_supported(&parse_spec(config)?).map_err(js_err)?)
}

/// Computes Sobol batches of one run (used inside a worker). The base
/// sample size N is the config's `samples`; N·14 model evaluations. Each
/// batch leaves the worker reduced to its estimator moments.
#[wasm_bindgen]
pub struct SobolRunner {
    plan: crate::sensitivity::SobolPlan,
}

/// One Sobol batch: `nOutputs × 309` values (each output's `SaltelliMoments`, packed).
#[wasm_bindgen(getter_with_clone)]
pub struct SobolBatchOut {
    /// Batch number.
    pub index: usize,
    /// Base rows in the batch.
    pub count: usize,
    /// Values.
    pub values: Float64Array,
}

#[wasm_bindgen]
impl SobolRunner {
    /// Validate the config; throws with the field named.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<SobolRunner, JsValue> {
        let spec = parse_spec(config)?;
        // Every reason at once (sobolBlockers lists them in the form's words).
        crate::sensitivity::sobol_check(&spec, "the Sobol analysis").map_err(js_err)?;
        Ok(SobolRunner { plan: crate::sensitivity::SobolPlan::new(&spec, spec.samples).map_err(js_err)? })
    }

    /// Number of batches.
    #[wasm_bindgen(getter, js_name = nBatches)]
    pub fn n_batches(&self) -> usize {
        self.plan.n_batches()
    }

    /// Model evaluations in total.
    #[wasm_bindgen(getter)]
    pub fn evaluations(&self) -> f64 {
        self.plan.evaluations() as f64
    }

    /// Compute batch `index`.
    #[wasm_bindgen(js_name = runBatch)]
    pub fn run_batch(&self, index: usize) -> Result<SobolBatchOut, JsValue> {
        let b = self.plan.run_batch(index).map_err(js_err)?;
        Ok(SobolBatchOut { index: b.index, count: b.count, values: Float64Array::from(b.values.as_slice()) })
    }
}

/// Collects Sobol batches on the main thread, merging them in batch order
/// as they arrive (whatever the order); the indices and their delta-method
/// intervals come from [`SobolCollector::finish`] at once.
#[wasm_bindgen]
pub struct SobolCollector {
    acc: crate::sensitivity::SobolAccumulator,
}

#[wasm_bindgen]
impl SobolCollector {
    /// An empty collector for a config.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<SobolCollector, JsValue> {
        let spec = parse_spec(config)?;
        // Every reason at once (sobolBlockers lists them in the form's words).
        crate::sensitivity::sobol_check(&spec, "the Sobol analysis").map_err(js_err)?;
        let plan = crate::sensitivity::SobolPlan::new(&spec, spec.samples).map_err(js_err)?;
        Ok(SobolCollector { acc: crate::sensitivity::SobolAccumulator::new(&plan) })
    }

    /// Add one batch.
    pub fn add(&mut self, index: usize, count: usize, values: Vec<f64>) -> Result<(), JsValue> {
        self.acc.add(crate::sensitivity::SobolBatch { index, count, values }).map_err(js_err)
    }

    /// Batches added.
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> usize {
        self.acc.done()
    }

    /// `{base_samples, evaluations, outputs: {NAME: {first_order, total, first_order_ci, total_ci, variance}}}`.
    pub fn finish(&self) -> Result<JsValue, JsValue> {
        to_js(&self.acc.finish().map_err(js_err)?)
    }

    /// Output keys in column order (the `outputs` of [`SobolCollector::finish`]).
    #[wasm_bindgen(js_name = outputKeys)]
    pub fn output_keys(&self) -> Vec<String> {
        self.acc.keys()
    }

    /// `base_samples` of the result (N).
    #[wasm_bindgen(getter, js_name = baseSamples)]
    pub fn base_samples(&self) -> f64 {
        self.acc.base_samples() as f64
    }

    /// `evaluations` of the result (N·14).
    #[wasm_bindgen(getter)]
    pub fn evaluations(&self) -> f64 {
        self.acc.evaluations() as f64
    }
}

/// First-order second-moment estimates of every output (instant).
#[wasm_bindgen]
pub fn fosm(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&crate::sensitivity::fosm(&parse_spec(config)?).map_err(js_err)?)
}

/// Interval bounds over mean ± k·σ by the vertex method (4096 corners and
/// 4096 interior checks; run it in a worker).
#[wasm_bindgen(js_name = intervalBounds)]
pub fn interval_bounds(config: JsValue, k: JsValue) -> Result<JsValue, JsValue> {
    use crate::sensitivity::{interval_sequential, IntervalBox};
    let k = number_arg("k", &k)?;
    let spec = parse_spec(config)?;
    crate::montecarlo::refuse(&spec, "the interval bounds").map_err(js_err)?;
    let bx = IntervalBox::from_sigma(&spec, k).map_err(js_err)?;
    to_js(&interval_sequential(&spec, &bx).map_err(js_err)?)
}

// ---- the Calculator as a workbench: runs read back and compared, reports with more ----------

/// A run's results given as a JS object (what [`Accumulator::summary`] or
/// [`import_run`] gave), read back strictly ([`RunOutput::from_document`]);
/// errors name their field under `field` (`baseline.outputs.body.mean`).
fn parse_run(v: &JsValue, field: &str) -> Result<RunOutput, JsValue> {
    JsonReader::new().read(v, "", 0).and_then(RunOutput::from_document).map_err(|e| js_err(output::under(field, e)))
}

/// Two runs compared ([`output::Comparison`]): `{changed: [{field, label,
/// baseline, current, baseline_text, current_text}], common_random_numbers, outputs: {KEY: {STAT: {baseline, current, difference, percent,
/// ratio, se, z}}}, only_baseline, only_current}` for `current` against
/// `baseline`, both results as `summary()` gives them.
#[wasm_bindgen(js_name = compareRuns)]
pub fn compare_runs(baseline: JsValue, current: JsValue) -> Result<JsValue, JsValue> {
    let (b, c) = (parse_run(&baseline, "baseline")?, parse_run(&current, "current")?);
    to_js(&output::Comparison::new(&b, &c).map_err(js_err)?)
}

/// The inputs in which config `b` differs from config `a`, in config order:
/// `[{field, label, baseline, current, baseline_text, current_text}]` ([`output::changed_inputs`]).
#[wasm_bindgen(js_name = configChanges)]
pub fn config_changes(a: JsValue, b: JsValue) -> Result<JsValue, JsValue> {
    to_js(&output::changed_inputs(&parse_spec(a)?, &parse_spec(b)?))
}

/// An imported document with its results: `{config, source, run,
/// run_error, baseline, baseline_error}`. `config` as [`import_document`]
/// gives it; `run` the results of a results file or a report, read back and
/// checked against its config ([`RunOutput::from_document`]), or null with
/// `run_error` saying why not (`{kind, field, value, rule, context,
/// message}`); `baseline` likewise for a comparison report.
#[wasm_bindgen(js_name = importRun)]
pub fn import_run(text: &str) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Imported {
        config: Config,
        source: crate::report::Source,
        run: Option<RunOutput>,
        run_error: Option<ErrorInfo>,
        baseline: Option<RunOutput>,
        baseline_error: Option<ErrorInfo>,
    }
    let i = crate::report::import_run(text).map_err(js_err)?;
    let spec = i.config.to_spec().map_err(js_err)?;
    let split = |r: Option<crate::Result<RunOutput>>| match r {
        None => (None, None),
        Some(Ok(run)) => (Some(run), None),
        Some(Err(e)) => (None, Some(ErrorInfo::from(&e))),
    };
    let (run, run_error) = split(i.run);
    let (baseline, baseline_error) = split(i.baseline);
    to_js(&Imported { config: Config::from_spec(&spec), source: i.source, run, run_error, baseline, baseline_error })
}

#[wasm_bindgen]
impl Accumulator {
    /// [`Accumulator::render_report`] with everything a report can carry,
    /// given as one object (every property optional): `study` (as there),
    /// `intervalK`, `baseline` (a run's results, as `summary()` gives them:
    /// the report compares this run with it), `psd` (this run's `psdBand`
    /// with `PSD_POINTS` and `min(PSD_SAMPLES, N)`; computed when absent) and
    /// `sobol` (the Sobol result of this config: `{base_samples, evaluations,
    /// outputs}`).
    #[wasm_bindgen(js_name = renderReportWith)]
    pub fn render_report_with(&self, generated: &str, options: JsValue) -> Result<String, JsValue> {
        let get = |key: &str| -> Result<Option<JsValue>, JsValue> {
            if options.is_undefined() || options.is_null() {
                return Ok(None);
            }
            let v = Reflect::get(&options, &key.into()).map_err(|_| internal("report", "cannot read an option"))?;
            Ok((!v.is_undefined() && !v.is_null()).then_some(v))
        };
        let rows: Option<Vec<study::RowComparison>> = get("study")?
            .map(|v| serde_wasm_bindgen::from_value(v).map_err(|e| js_err(Error::parse("study", e.to_string()))))
            .transpose()?;
        let bounds = match get("intervalK")? {
            None => None,
            Some(k) => {
                let k = number_arg("intervalK", &k)?;
                let bx = crate::sensitivity::IntervalBox::from_sigma(&self.spec, k).map_err(js_err)?;
                Some((k, crate::sensitivity::interval_sequential(&self.spec, &bx).map_err(js_err)?))
            }
        };
        let baseline = get("baseline")?.map(|v| parse_run(&v, "baseline")).transpose()?;
        let read = |v: JsValue, field: &str| JsonReader::new().read(&v, field, 0).map_err(js_err);
        let psd: Option<output::PsdBand> = get("psd")?
            .map(|v| {
                let value = read(v, "psd")?;
                serde_json::from_value(value).map_err(|e| js_err(Error::parse("psd", e.to_string())))
            })
            .transpose()?;
        let sobol = get("sobol")?
            .map(|v| crate::report::SobolReport::from_value(read(v, "sobol")?).map_err(js_err))
            .transpose()?;
        let interval = bounds.as_ref().map(|(k, r)| crate::report::IntervalReport { k: *k, result: r });
        crate::report::render(&crate::report::ReportInput {
            study: rows.as_deref(),
            interval,
            baseline: baseline.as_ref(),
            psd: psd.as_ref(),
            sobol: sobol.as_ref(),
            ..crate::report::ReportInput::new(&self.spec, &self.acc, generated)
        })
        .map_err(js_err)
    }
}

/// The ISO 8608 road classes (w = 2): `[{class, gd_n0_m3, lower_m3, upper_m3, a_b_m}]`,
/// A first; `lower_m3` is 0 for A, `upper_m3` null for H ([`crate::road::RoadClass`]).
#[wasm_bindgen(js_name = roadClasses)]
pub fn road_classes() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct ClassOut {
        class: &'static str,
        gd_n0_m3: f64,
        lower_m3: f64,
        upper_m3: Option<f64>,
        a_b_m: f64,
    }
    let out: Vec<ClassOut> = crate::road::RoadClass::ALL
        .iter()
        .map(|c| {
            let [lower_m3, upper] = c.limits_m3();
            ClassOut {
                class: c.name(),
                gd_n0_m3: c.gd_n0_m3(),
                lower_m3,
                upper_m3: upper.is_finite().then_some(upper),
                a_b_m: c.a_b_m(),
            }
        })
        .collect();
    to_js(&out)
}

/// The ISO 8608 class a roughness A_b (m) falls in: `{class, gd_n0_m3}`;
/// throws for an A_b that `road.a_b` does not accept.
#[wasm_bindgen(js_name = roadClassOf)]
pub fn road_class_of(a_b_m: f64) -> Result<JsValue, JsValue> {
    use crate::road::{Road, RoadClass};
    #[derive(Serialize)]
    struct Of {
        class: &'static str,
        gd_n0_m3: f64,
    }
    let road = Road { a_b: a_b_m, ..Road::default() };
    if let Some(e) = road.errors().into_iter().next() {
        return Err(js_err(e));
    }
    to_js(&Of { class: RoadClass::of_a_b(a_b_m).name(), gd_n0_m3: RoadClass::gd_n0_of_a_b(a_b_m) })
}

/// The speeds of a sweep, m/s, as `halfcar sweep --speeds LO:HI:N` makes them
/// ([`crate::sweep::Speeds`]); throws its errors (field `speeds`).
#[wasm_bindgen(js_name = sweepSpeeds)]
pub fn sweep_speeds(lo_m_s: f64, hi_m_s: f64, n: f64) -> Result<Vec<f64>, JsValue> {
    Ok(crate::sweep::Speeds::from_numbers(lo_m_s, hi_m_s, n).map_err(js_err)?.values())
}

/// The sweep document `halfcar sweep --json` prints, from the complete runs
/// of its speeds in ascending order (each an `Accumulator.summary()`), read
/// back strictly ([`output::SweepOutput::from_runs`]).
#[wasm_bindgen(js_name = sweepDocument)]
pub fn sweep_document(summaries: JsValue) -> Result<JsValue, JsValue> {
    let array: Array = summaries.dyn_into().map_err(|_| js_err(Error::parse("runs", "expected an array of runs")))?;
    let runs =
        array.iter().enumerate().map(|(i, s)| parse_run(&s, &format!("runs[{i}]"))).collect::<Result<Vec<_>, _>>()?;
    to_js(&output::SweepOutput::from_runs(runs).map_err(js_err)?)
}

/// Most runs in a sweep.
const SWEEP_RUNS_MAX: usize = *crate::sweep::SPEEDS_RANGE.end();

/// The HTML report of a sweep document (as `halfcar report --speeds`), read back strictly.
#[wasm_bindgen(js_name = renderSweepReport)]
pub fn render_sweep_report(document: JsValue, generated: &str) -> Result<String, JsValue> {
    // A sweep holds up to 200 runs' statistics: a larger budget than one document's.
    let mut reader = JsonReader { budget: SWEEP_RUNS_MAX * config::MAX_JSON_BYTES / 16, ..JsonReader::new() };
    let value = reader.read(&document, "", 0).map_err(js_err)?;
    let doc: output::SweepOutput = serde_path_to_error::deserialize(value)
        .map_err(|e| js_err(Error::parse(e.path().to_string(), e.into_inner().to_string().replace('\n', " "))))?;
    if doc.version != crate::VERSION {
        return Err(js_err(Error::invalid("version", doc.version, "a sweep of another halfcar version")));
    }
    crate::report::render_sweep(&doc, generated).map_err(js_err)
}

// ---- the time-domain ride (src/simulate.rs) ----

/// A ride in the time domain, as `halfcar simulate` (same config, duration,
/// step and vehicle give the same numbers): `{doc, dt, steps, l1, l2, speed, road_front,
/// road_rear, traces: {KEY: Float64Array}, running: {KEY: {t, rms}}}` with
/// `doc` the CLI's `--json` document, the traces per step and the running
/// r.m.s. of each at `points` times (for the convergence plot). `vehicle`
/// is `"mean"` or a sample index as text; `dt_s` `undefined` for the
/// default step ([`crate::simulate::default_dt_s`]).
#[wasm_bindgen(js_name = simulateRide)]
pub fn simulate_ride(
    config: JsValue,
    duration_s: JsValue,
    dt_s: JsValue,
    vehicle: &str,
    points: usize,
) -> Result<JsValue, JsValue> {
    use crate::montecarlo::of_run;
    use crate::simulate::{default_dt_s, SimulationOutput, Trace, VehicleChoice};
    let spec = parse_spec(config)?;
    let duration_s = number_arg("duration", &duration_s)?;
    // No step given (the Ride view gives none): the CLI's default for the band.
    let dt_s = if dt_s.is_undefined() { default_dt_s(&spec.band) } else { number_arg("dt", &dt_s)? };
    let choice = VehicleChoice::parse(vehicle, spec.samples).map_err(js_err)?;
    let sim_spec = of_run(&spec, choice, duration_s, dt_s).map_err(js_err)?;
    let sim = sim_spec.run().map_err(js_err)?;
    let fail = || internal("simulateRide", "cannot build the result");
    let o = js_sys::Object::new();
    let set = |obj: &js_sys::Object, key: &str, value: &JsValue| {
        Reflect::set(obj, &key.into(), value).map(|_| ()).map_err(|_| fail())
    };
    set(&o, "doc", &to_js(&SimulationOutput::new(&sim_spec, choice, &sim))?)?;
    set(&o, "dt", &sim.dt_s.into())?;
    set(&o, "steps", &(sim.steps as f64).into())?;
    // For the drawing: the vehicle's geometry and the speed.
    set(&o, "l1", &sim_spec.vehicle.get(Param::L1).into())?;
    set(&o, "l2", &sim_spec.vehicle.get(Param::L2).into())?;
    set(&o, "speed", &sim_spec.road.speed.into())?;
    set(&o, "road_front", &Float64Array::from(&sim.road[0][..]).into())?;
    set(&o, "road_rear", &Float64Array::from(&sim.road[1][..]).into())?;
    let traces = js_sys::Object::new();
    let running = js_sys::Object::new();
    for t in Trace::ALL {
        let key = t.key_unit().0;
        set(&traces, key, &Float64Array::from(&sim.traces[t as usize][..]).into())?;
        let r = sim.running_rms(t, points.clamp(2, 4000));
        let pair = js_sys::Object::new();
        set(&pair, "t", &Float64Array::from(&r.iter().map(|p| p.0).collect::<Vec<_>>()[..]).into())?;
        set(&pair, "rms", &Float64Array::from(&r.iter().map(|p| p.1).collect::<Vec<_>>()[..]).into())?;
        set(&running, key, &pair.into())?;
    }
    set(&o, "traces", &traces.into())?;
    set(&o, "running", &running.into())?;
    Ok(o.into())
}

// ---- vehicle presets (src/presets.rs) ----

/// The vehicle presets: `[{key, title, summary, config}]`, `config` the
/// preset's document validated and complete (as `normalizeConfig` gives it),
/// `summary` one line from its mean vehicle ([`crate::presets::Preset::summary`]).
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct PresetOut {
        key: &'static str,
        title: &'static str,
        summary: String,
        config: Config,
    }
    let out = crate::presets::ALL
        .iter()
        .map(|p| {
            let spec = p.config()?.to_spec()?;
            Ok(PresetOut { key: p.key, title: p.title, summary: p.summary()?, config: Config::from_spec(&spec) })
        })
        .collect::<Result<Vec<_>, Error>>()
        .map_err(js_err)?;
    to_js(&out)
}

// ---- the animated mode shapes and the explain view (src/modes.rs, src/explain.rs) ----

/// A whole-number argument from `lo` to `hi`: a JS number only (as [`number_arg`]), and no fraction.
fn whole_arg(name: &str, v: &JsValue, lo: usize, hi: usize) -> Result<usize, JsValue> {
    let x = number_arg(name, v)?;
    if x.fract() == 0.0 && x >= lo as f64 && x <= hi as f64 {
        Ok(x as usize)
    } else {
        Err(js_err(
            Error::invalid(name, crate::error::Num(x), format!("must be a whole number from {lo} to {hi}"))
                .with(Rule::Integer { lo: lo as u64, hi: Some(hi as u64) }),
        ))
    }
}

/// The free motion of mode `mode` (1–4) of the config's mean vehicle, of
/// kind `"undamped"`, `"damped"` or `"exact"`, sampled `framesPerPeriod`
/// times a period over at most `periods` periods: the document of
/// [`crate::modes::ModeMotion`] (`frames`, `points`, `phase_deg`, `slow_factor`, …).
#[wasm_bindgen(js_name = modeMotion)]
pub fn mode_motion(
    config: JsValue,
    mode: JsValue,
    kind: &str,
    frames_per_period: JsValue,
    periods: JsValue,
) -> Result<JsValue, JsValue> {
    use crate::modes::{ModeMotion, MotionKind, FRAMES_PER_PERIOD, PERIODS};
    let spec = parse_spec(config)?;
    let mode = whole_arg("mode", &mode, 1, 4)?;
    let kind = MotionKind::from_name(kind).map_err(js_err)?;
    let fpp = whole_arg("frames_per_period", &frames_per_period, *FRAMES_PER_PERIOD.start(), *FRAMES_PER_PERIOD.end())?;
    let periods = whole_arg("periods", &periods, *PERIODS.start(), *PERIODS.end())?;
    let p = spec.uncertainty.mean_vehicle();
    to_js(&ModeMotion::new(&p, mode, kind, fpp, periods).map_err(js_err)?)
}

/// The explain view's document for the config's mean vehicle, as `halfcar explain --json` prints it.
#[wasm_bindgen]
pub fn explain(config: JsValue) -> Result<JsValue, JsValue> {
    to_js(&crate::explain::Explanation::new(&parse_spec(config)?).map_err(js_err)?)
}

/// The plain definitions of mean square, r.m.s., CoV, PSD and the band:
/// `[{key, term, definition}]` ([`crate::explain::GLOSSARY`]), for the page's
/// `data-term` toggletips.
#[wasm_bindgen]
pub fn glossary() -> Result<JsValue, JsValue> {
    to_js(&crate::explain::glossary())
}

/// The id of the explain step that computes run output `key` (the calculator's "how is this computed?" links).
#[wasm_bindgen(js_name = explainStepOf)]
pub fn explain_step_of(key: &str) -> String {
    crate::explain::step_of_output(key).to_string()
}
