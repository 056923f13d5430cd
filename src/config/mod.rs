//! The JSON configuration shared by the CLI (`--config FILE`), the wasm
//! bindings and the page (URL hash, import/export).
//!
//! ```json
//! {"parameters": {"ms": {"mean": 1794.4, "cov": 0.1}},
//!  "road": {"a_b": 1.4e-5, "speed": 50.0, "rear_input": "independent"},
//!  "seat": {"x": 0.0},
//!  "band_rad_s": [3.14159, 502.65], "method": "modal", "samples": 10000, "seed": 1}
//! ```
//! Every field is optional: means default to Table 1, CoVs to 0, the road to
//! the paper's (`road.class`, an ISO 8608 class "A" … "H", instead of
//! `road.a_b`), the seat to the centre of gravity, the band to 0.5–80 Hz, the
//! method to `modal`, 10 000 samples, seed 1. Unknown fields are errors, so
//! that a typo is never ignored.

use crate::convergence::{Limits, Target};
use crate::error::{Error, Num, Result, Rule};
use crate::inputs::{Correlation, Wheelbase};
use crate::montecarlo::{Distribution, ParamSpec, RunSpec, Uncertainty, MAX_SAMPLES, MAX_SEED};
use crate::params::Param;
use crate::ride::Seat;
use crate::road::{Band, RearInput, Road, RoadClass};
use crate::sampling::Scheme;
use crate::spectral::Method;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub mod options;
pub mod text;
pub use text::{MAX_JSON_BYTES, MAX_JSON_DEPTH};
mod whole;
pub use whole::{NotWhole, Whole};

/// One parameter's entry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamEntry {
    /// Mean (default: Table 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// Coefficient of variation σ/μ (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cov: Option<f64>,
    /// Distribution (default normal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<Distribution>,
}

/// The parameter entries, keyed by the paper's names (`ms`, `Is`, …, `l2`);
/// a parameter without an entry takes its Table 1 mean and CoV 0.
pub type ParamEntries = BTreeMap<Param, ParamEntry>;

/// Road entry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadEntry {
    /// A_b, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_b: Option<f64>,
    /// Speed v, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// ISO 8608 class, instead of `a_b` (giving both is an error).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub class: Option<RoadClass>,
    /// `independent` (the paper) or `delayed` (the rear wheel on the front's track).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rear_input: Option<RearInput>,
}

/// Geometry entry (the input models' constraint on the axle distances).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryEntry {
    /// `free` (default: l1 and l2 drawn independently) or `fixed` (l1 + l2 =
    /// mean(l1) + mean(l2); l2 = L − l1, its cov 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheelbase: Option<Wheelbase>,
}

/// Seat entry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatEntry {
    /// x, m from the centre of gravity, positive forward (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
}

/// The configuration document as written by users.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Parameter means and CoVs (serialised in [`Param::ALL`] order, the map's order).
    #[serde(default)]
    pub parameters: ParamEntries,
    /// Correlations of the parameters' underlying normals (Gaussian copula);
    /// pairs not listed are 0. Echoed only when not empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub correlation: Vec<Correlation>,
    /// The wheelbase constraint (echoed only when not `free`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<GeometryEntry>,
    /// Sampling scheme: `random` (default), `lhs` or `sobol` (echoed only when not `random`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling: Option<Scheme>,
    /// Road.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadEntry>,
    /// Seat position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatEntry>,
    /// Integration band [lo, hi], rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_rad_s: Option<[f64; 2]>,
    /// `modal` or `exact`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<Method>,
    /// Number of samples ([`Whole`]: a too large one is kept as given, for its message).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Whole>,
    /// Seed ([`Whole`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<Whole>,
    /// Convergence target (`samples` is then the maximum): [`crate::convergence`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Target>,
    /// Exceedance thresholds by output name: [`crate::convergence`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<Limits>,
}

/// Every field error of `config` (empty when it is valid): the whole form's
/// errors at once, for the page to show at their fields. See [`Config::validate`].
pub fn validate_config(config: &Config) -> Vec<Error> {
    config.validate().err().unwrap_or_default()
}

impl Config {
    /// Parse JSON text ([`text::parse_json`]: bounded, duplicate keys refused);
    /// errors name the field (`parameters.ms.cov: invalid type …`).
    pub fn from_json(text: &str) -> Result<Self> {
        Self::from_value(text::parse_json(text)?)
    }

    /// Parse a document's bytes: [`text::decode_text`], then [`Config::from_json`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        Self::from_json(&text::decode_text(bytes)?)
    }

    /// Build from a JSON value (the wasm bindings convert the JS object to
    /// one, as `JSON.stringify` would). Objects are required where the schema
    /// has objects: serde would otherwise accept an array as a positional struct.
    /// `null` is refused anywhere (leaving a field out gives its default; a
    /// `null` would silently do the same, and it is what `JSON.stringify`
    /// writes for NaN), and a whole number written as a float (`1e3`,
    /// `1000.0`) counts as that integer, as the page's numbers do.
    pub fn from_value(mut value: serde_json::Value) -> Result<Self> {
        require_objects(&value)?;
        whole_numbers_without_nulls(&mut value, "")?;
        serde_path_to_error::deserialize(value).map_err(|e| {
            let field = e.path().to_string();
            Error::parse(field, e.into_inner().to_string().replace('\n', " "))
        })
    }

    /// Validate and complete with defaults; the first of [`Config::validate`]'s errors.
    pub fn to_spec(&self) -> Result<RunSpec> {
        self.validate().map_err(|errors| errors.into_iter().next().expect("validate returns at least one error"))
    }

    /// Validate the whole config and complete it with defaults, or return
    /// every field error, in field order (parameters in [`Param::ALL`] order,
    /// mean before CoV; road; seat; band; samples; seed), at most one per field.
    pub fn validate(&self) -> std::result::Result<RunSpec, Vec<Error>> {
        let specs = Param::ALL.map(|p| {
            let e = self.parameters.get(&p).copied().unwrap_or_default();
            ParamSpec {
                mean: e.mean.unwrap_or(p.info().table1),
                cov: e.cov.unwrap_or(0.0),
                distribution: e.distribution.unwrap_or_default(),
            }
        });
        let wheelbase = self.geometry.and_then(|g| g.wheelbase).unwrap_or_default();
        let given = |w: &Option<Whole>, default: u64| w.clone().unwrap_or(Whole::Int(default));
        let samples_given = given(&self.samples, 10_000);
        let samples_ok = samples_given.at_most(MAX_SAMPLES).filter(|&n| n >= 1);
        // The fixed wheelbase's rule depends on N (0 = no run, where N itself is refused below).
        let mut errors = Uncertainty::model_errors(&specs, &self.correlation, wheelbase, samples_ok.unwrap_or(0));
        let r = self.road.unwrap_or_default();
        let d = Road::default();
        if let (Some(a_b), Some(class)) = (r.a_b, r.class) {
            errors.push(Error::invalid(
                "road.class",
                format!("{} with road.a_b = {}", class.name(), Num(a_b)),
                "give either road.a_b or road.class, not both",
            ));
        }
        let road = Road {
            a_b: r.class.map_or(r.a_b.unwrap_or(d.a_b), RoadClass::a_b_m),
            speed: r.speed.unwrap_or(d.speed),
            rear_input: r.rear_input.unwrap_or_default(),
            class: r.class,
        };
        errors.extend(road.errors());
        let seat = Seat { x_m: self.seat.and_then(|s| s.x).unwrap_or(0.0) };
        // The wheelbase the seat must lie within is the mean vehicle's, if its means are valid.
        if let Ok(mean) = crate::params::ParamValues::new(specs.map(|s| s.mean)) {
            errors.extend(seat.errors(&mean));
        } else if !seat.x_m.is_finite() {
            errors.extend(seat.errors(&crate::params::ParamValues::table1()));
        }
        let band = match self.band_rad_s {
            Some([lo, hi]) => Band::new(lo, hi).map_err(|e| errors.push(e)).ok(),
            None => Some(Band::iso2631()),
        };
        let samples = match samples_ok {
            Some(n) => n,
            None => {
                errors.push(
                    Error::invalid("samples", samples_given, format!("must be an integer from 1 to {MAX_SAMPLES}"))
                        .with(Rule::Integer { lo: 1, hi: Some(MAX_SAMPLES) }),
                );
                0
            }
        };
        let seed = given(&self.seed, 1);
        let seed = match seed.at_most(MAX_SEED) {
            Some(n) => n,
            None => {
                errors.push(
                    Error::invalid("seed", seed, format!("must be an integer from 0 to {MAX_SEED} (2^53 − 1)"))
                        .with(Rule::Integer { lo: 0, hi: Some(MAX_SEED) }),
                );
                0
            }
        };
        let (target, limits) = self.output_controls(&mut errors);
        let sampling = self.sampling.unwrap_or_default();
        if let (Some(t), true) = (&target, sampling != crate::sampling::Scheme::Random) {
            errors.push(Error::invalid(
                "target",
                format!("{:?} of {}", t.statistic, t.output).to_lowercase(),
                format!(
                    "needs random sampling: it stops on standard errors, which are not available for a {} design \
                     (use sampling \"random\" with a target, or {} with a fixed N)",
                    sampling.key(),
                    sampling.key()
                ),
            ));
        }
        match (band, errors.is_empty()) {
            (Some(band), true) => {
                let uncertainty = Uncertainty::with_model(specs, &self.correlation, wheelbase).map_err(|e| vec![e])?;
                Ok(RunSpec {
                    uncertainty,
                    road,
                    seat,
                    band,
                    method: self.method.unwrap_or_default(),
                    samples,
                    seed,
                    sampling,
                    target,
                    limits,
                })
            }
            _ => Err(errors),
        }
    }

    /// The convergence target and the exceedance limits, their errors
    /// appended to `errors` (after every other field's: `target.output`,
    /// `target.relative_se`, `limits.NAME` by name).
    fn output_controls(&self, errors: &mut Vec<Error>) -> (Option<Target>, Limits) {
        let limits = self.limits.clone().unwrap_or_default();
        errors.extend(crate::convergence::errors(self.method.unwrap_or_default(), self.target.as_ref(), &limits));
        (self.target.clone(), limits)
    }

    /// The complete configuration of a validated run (every field explicit).
    pub fn from_spec(spec: &RunSpec) -> Self {
        let parameters = Param::ALL
            .into_iter()
            .map(|p| {
                let s = spec.uncertainty.spec(p);
                (p, ParamEntry { mean: Some(s.mean), cov: Some(s.cov), distribution: Some(s.distribution) })
            })
            .collect();
        let u = &spec.uncertainty;
        Config {
            parameters,
            // The input models' keys are echoed only when not their defaults,
            // so that the documents of runs without them are unchanged.
            correlation: u.correlation().to_vec(),
            geometry: (u.wheelbase() != Wheelbase::Free).then_some(GeometryEntry { wheelbase: Some(u.wheelbase()) }),
            sampling: (spec.sampling != Scheme::Random).then_some(spec.sampling),
            road: Some(RoadEntry {
                // A class is echoed as the class (the A_b it means is not a second input).
                a_b: if spec.road.class.is_some() { None } else { Some(spec.road.a_b) },
                speed: Some(spec.road.speed),
                class: spec.road.class,
                rear_input: Some(spec.road.rear_input),
            }),
            seat: Some(SeatEntry { x: Some(spec.seat.x_m) }),
            band_rad_s: Some([spec.band.lo_rad_s(), spec.band.hi_rad_s()]),
            method: Some(spec.method),
            samples: Some(spec.samples.into()),
            seed: Some(spec.seed.into()),
            // Echoed only when given, so that a run without them prints what it printed before.
            target: spec.target.clone(),
            limits: (!spec.limits.is_empty()).then(|| spec.limits.clone()),
        }
    }
}

impl Config {
    /// The config with every field explicit, as [`Config::from_spec`] writes a
    /// valid one, but without validating: the values given are kept as given
    /// (a ρ of 1.5 stays 1.5), the missing ones take their defaults. So that a
    /// document refused for its values (not its shape) can still fill a form,
    /// which then shows each error at its field and loses nothing.
    pub fn filled(&self) -> Result<Config> {
        let d = Config::from_spec(&Config::default().to_spec()?);
        let mut parameters = d.parameters.clone();
        for (p, given) in &self.parameters {
            let e = parameters.entry(*p).or_default();
            e.mean = given.mean.or(e.mean);
            e.cov = given.cov.or(e.cov);
            e.distribution = given.distribution.or(e.distribution);
        }
        let dr = d.road.unwrap_or_default();
        let road = self.road.map_or(dr, |r| RoadEntry {
            // A class stands for A_b: the default A_b is added only without one.
            a_b: if r.class.is_some() { r.a_b } else { r.a_b.or(dr.a_b) },
            speed: r.speed.or(dr.speed),
            class: r.class,
            rear_input: r.rear_input.or(dr.rear_input),
        });
        let seat_x = self.seat.and_then(|s| s.x).or(d.seat.and_then(|s| s.x));
        Ok(Config {
            parameters,
            correlation: self.correlation.clone(),
            geometry: self.geometry,
            sampling: self.sampling,
            road: Some(road),
            seat: Some(SeatEntry { x: seat_x }),
            band_rad_s: self.band_rad_s.or(d.band_rad_s),
            method: self.method.or(d.method),
            samples: self.samples.clone().or(d.samples),
            seed: self.seed.clone().or(d.seed),
            target: self.target.clone(),
            limits: self.limits.clone(),
        })
    }
}

/// A link's document taken back as far as a form can show it: the config,
/// every field explicit with the values given kept as given
/// ([`Config::filled`]), and the values that a field cannot hold as typed
/// (`road.class` not a class, `seat.x` not a number) taken out and handed
/// back by field, for the form to put at their fields with their messages.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recovered {
    /// The rest of the document, filled.
    pub config: Config,
    /// Field path → the value given there (a string or a number), taken out.
    pub invalid: BTreeMap<String, serde_json::Value>,
}

impl Config {
    /// Read a link's document as [`Config::from_json`] does (strictly: a key
    /// given twice, `{"seat": {"x": 5, "x": 0.5}}`, is refused whole, as
    /// everywhere), but keep a document refused only for its values: see
    /// [`Recovered`]. Errors when the document's shape is wrong elsewhere.
    pub fn recover_json(text: &str) -> Result<Recovered> {
        let mut value = text::parse_json(text)?;
        let mut invalid = BTreeMap::new();
        loop {
            match Config::from_value(value.clone()) {
                Ok(c) => return Ok(Recovered { config: c.filled()?, invalid }),
                Err(e) => {
                    let (holder, key) = match e.field() {
                        "road.class" if e.kind() == "parse" => ("road", "class"),
                        "seat.x" if e.kind() == "parse" => ("seat", "x"),
                        _ => return Err(e),
                    };
                    let taken = value.get_mut(holder).and_then(|h| h.as_object_mut()).and_then(|h| h.remove(key));
                    match taken {
                        Some(v @ (serde_json::Value::String(_) | serde_json::Value::Number(_)))
                            if !invalid.contains_key(e.field()) =>
                        {
                            invalid.insert(e.field().to_string(), v);
                        }
                        _ => return Err(e),
                    }
                }
            }
        }
    }
}

impl Config {
    /// The density sketch of parameter `p`'s marginal ([`crate::inputs::DensitySketch`],
    /// `points` points) from its entry alone, so that a row of the page's
    /// table is drawn while other fields are still being edited: its mean
    /// and CoV must pass their rules (the first error, at its field).
    pub fn marginal_sketch(&self, p: Param, points: usize) -> Result<crate::inputs::DensitySketch> {
        let e = self.parameters.get(&p).copied().unwrap_or_default();
        let spec = ParamSpec {
            mean: e.mean.unwrap_or(p.info().table1),
            cov: e.cov.unwrap_or(0.0),
            distribution: e.distribution.unwrap_or_default(),
        };
        let mut specs =
            Param::ALL.map(|q| ParamSpec { mean: q.info().table1, cov: 0.0, distribution: Distribution::Normal });
        specs[p.index()] = spec;
        if let Some(e) = Uncertainty::errors(&specs).into_iter().next() {
            return Err(e);
        }
        let m = crate::inputs::Marginal::new(p, spec.distribution, spec.mean, spec.cov)?;
        crate::inputs::DensitySketch::new(p, &m, spec.distribution, points)
    }
}

fn require_objects(v: &serde_json::Value) -> Result<()> {
    let need = |field: &str, v: &serde_json::Value| {
        if v.is_object() {
            Ok(())
        } else {
            Err(Error::parse(field, format!("expected an object, found {}", kind(v))))
        }
    };
    need(".", v)?;
    if let Some(p) = v.get("parameters") {
        need("parameters", p)?;
        for (k, e) in p.as_object().into_iter().flatten() {
            need(&format!("parameters.{k}"), e)?;
        }
    }
    for key in ["road", "seat", "geometry", "target", "limits"] {
        if let Some(r) = v.get(key) {
            need(key, r)?;
        }
    }
    if let Some(c) = v.get("correlation") {
        let serde_json::Value::Array(pairs) = c else {
            return Err(Error::parse("correlation", format!("expected a list of pairs, found {}", kind(c))));
        };
        for (i, e) in pairs.iter().enumerate() {
            need(&format!("correlation[{i}]"), e)?;
        }
    }
    Ok(())
}

/// Refuse `null` at any depth (naming its field) and turn floats that hold
/// a whole number into integers ([`whole_number`], the rule by which the wasm
/// bindings read a JS number), so that the CLI and the page accept the same
/// documents.
fn whole_numbers_without_nulls(v: &mut serde_json::Value, path: &str) -> Result<()> {
    use serde_json::Value;
    let at = |p: &str| if p.is_empty() { ".".to_string() } else { p.to_string() };
    match v {
        Value::Null => Err(Error::parse(at(path), "null is not a value here: leave the field out for its default")),
        Value::Number(n) => {
            if let Some(whole) = n.as_f64().filter(|_| n.is_f64()).and_then(whole_number) {
                *v = Value::Number(whole);
            }
            Ok(())
        }
        Value::Array(items) => {
            items.iter_mut().enumerate().try_for_each(|(i, x)| whole_numbers_without_nulls(x, &format!("{path}[{i}]")))
        }
        Value::Object(map) => map.iter_mut().try_for_each(|(k, x)| {
            whole_numbers_without_nulls(x, &if path.is_empty() { k.clone() } else { format!("{path}.{k}") })
        }),
        Value::Bool(_) | Value::String(_) => Ok(()),
    }
}

/// `x` as a JSON integer when it holds a whole number below 1e21 in magnitude
/// (as `JSON.stringify` writes one): how both the CLI's documents and the
/// page's JS numbers are read, so that `1e3` is the integer 1000 in both.
/// Only when the integer holds it exactly: 2^64 and beyond stay floats (a
/// cast would saturate them to 2^64 − 1, and a message echo that).
pub(crate) fn whole_number(x: f64) -> Option<serde_json::Number> {
    const TWO_64: f64 = 18_446_744_073_709_551_616.0;
    if !(x.fract() == 0.0 && x.abs() < 1e21) {
        None
    } else if (0.0..TWO_64).contains(&x) {
        Some((x as u64).into())
    } else if (i64::MIN as f64..0.0).contains(&x) {
        Some((x as i64).into())
    } else {
        None
    }
}

fn kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn empty_config_is_the_paper() {
        let s = Config::from_json("{}").unwrap().to_spec().unwrap();
        assert_eq!(s.samples, 10_000);
        assert_eq!(s.seed, 1);
        assert_eq!(s.method, Method::Modal);
        assert_eq!(s.uncertainty.mean_vehicle(), crate::params::ParamValues::table1());
        assert_eq!(s.road, Road::default());
    }

    /// `null` is refused at its field, never read as "the default"; whole
    /// numbers written as floats are the integers (as the page reads them),
    /// other floats stay refused where an integer is needed.
    #[test]
    fn nulls_are_refused_and_whole_floats_are_integers() {
        for (text, field) in [
            (r#"{"parameters":{"ms":{"mean":null}}}"#, "parameters.ms.mean"),
            (r#"{"samples":null}"#, "samples"),
            (r#"{"method":null}"#, "method"),
            (r#"{"band_rad_s":[3,null]}"#, "band_rad_s[1]"),
            (r#"{"limits":{"body":null}}"#, "limits.body"),
            (r#"{"correlation":[{"a":"ms","b":"Is","rho":null}]}"#, "correlation[0].rho"),
        ] {
            let e = Config::from_json(text).unwrap_err();
            assert_eq!(e.field(), field, "{text}");
            assert!(e.to_string().contains("null is not a value here"), "{e}");
        }
        let s = Config::from_json(r#"{"samples":1e3,"seed":7.0,"parameters":{"ms":{"mean":1.5e3}}}"#)
            .unwrap()
            .to_spec()
            .unwrap();
        assert_eq!((s.samples, s.seed), (1000, 7));
        assert_eq!(s.uncertainty.spec(Param::Ms).mean, 1500.0);
        for text in [r#"{"samples":2.5}"#, r#"{"seed":-1}"#, r#"{"seed":-1.0}"#] {
            let e = Config::from_json(text).unwrap_err();
            assert!(matches!(e.field(), "samples" | "seed"), "{text}: {e}");
        }
    }

    /// `filled` keeps every value given, valid or not, and adds the defaults
    /// that `from_spec` writes; of a valid document it is the validated one.
    #[test]
    fn filled_keeps_the_values_given_and_adds_the_defaults() {
        let valid = r#"{"parameters":{"ms":{"mean":1500,"cov":0.2}},"road":{"class":"C"},"samples":50}"#;
        let c = Config::from_json(valid).unwrap();
        assert_eq!(c.filled().unwrap(), Config::from_spec(&c.to_spec().unwrap()));
        let bad =
            r#"{"parameters":{"ms":{"cov":2}},"correlation":[{"a":"ms","b":"Is","rho":1.5}],"seat":{"x":9},"seed":4}"#;
        let f = Config::from_json(bad).unwrap().filled().unwrap();
        let ms = f.parameters[&Param::Ms];
        assert_eq!((ms.mean, ms.cov), (Some(Param::Ms.info().table1), Some(2.0)));
        assert_eq!(f.correlation[0].rho, 1.5);
        assert_eq!(
            (f.seat.unwrap().x, f.seed.clone(), f.samples.clone()),
            (Some(9.0), Some(4.into()), Some(10_000.into()))
        );
        let road = f.road.unwrap();
        assert_eq!((road.a_b, road.speed), (Some(Road::default().a_b), Some(Road::default().speed)));
        assert_eq!(f.parameters.len(), 12);
        // Its errors are the document's, every one at its field.
        let fields: Vec<String> = validate_config(&f).iter().map(|e| e.field().to_string()).collect();
        assert_eq!(fields, ["parameters.ms.cov", "correlation[0].rho", "seat.x"]);
    }

    /// A link's recovery reads as strictly as every document: a key given
    /// twice is refused whole, also at the two fields whose bad values are
    /// taken out for the form (`seat.x`, `road.class`).
    #[test]
    fn recovery_refuses_a_key_given_twice_and_takes_out_what_a_field_cannot_hold() {
        for (text, field) in [
            (r#"{"seat":{"x":5,"x":0.5}}"#, "seat.x"),
            (r#"{"road":{"class":"Z","class":"C"}}"#, "road.class"),
            (r#"{"road":{"class":"C","class":"Z"}}"#, "road.class"),
            (r#"{"samples":0,"samples":100}"#, "samples"),
        ] {
            let e = Config::recover_json(text).expect_err(text);
            assert_eq!(e.field(), field, "{text}: {e}");
            assert!(e.to_string().contains("duplicate key"), "{text}: {e}");
        }
        let r = Config::recover_json(r#"{"seat":{"x":"abc"},"road":{"class":"Z","speed":30},"samples":0}"#).unwrap();
        assert_eq!(r.invalid["seat.x"], serde_json::json!("abc"));
        assert_eq!(r.invalid["road.class"], serde_json::json!("Z"));
        assert_eq!((r.config.samples, r.config.road.unwrap().speed), (Some(Whole::Int(0)), Some(30.0)));
        let t =
            Config::recover_json(r#"{"target":{"output":"body_rsm","statistic":"mean","relative_se":0.01}}"#).unwrap();
        assert_eq!(t.config.target.unwrap().output, "body_rsm");
        assert!(Config::recover_json(r#"{"method":"fast"}"#).is_err());
    }

    #[test]
    fn round_trips_through_from_spec() {
        let text = r#"{"parameters":{"ms":{"mean":1500,"cov":0.2},"l2":{"cov":0.05}},"band_rad_s":[1,500],"method":"exact","samples":123,"seed":9}"#;
        let s = Config::from_json(text).unwrap().to_spec().unwrap();
        let back = Config::from_spec(&s);
        let json = serde_json::to_string(&back).unwrap();
        assert_eq!(Config::from_json(&json).unwrap().to_spec().unwrap(), s);
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            (r#"{"samplez": 3}"#, "samplez"),
            (r#"{"parameters":{"mss":{}}}"#, "parameters"),
            (r#"{"parameters":{"ms":{"cov":"x"}}}"#, "parameters.ms.cov"),
            (r#"{"parameters":{"ms":{"mean":-1}}}"#, "parameters.ms.mean"),
            (r#"{"parameters":{"kt1":{"cov":1.0}}}"#, "parameters.kt1.cov"),
            (r#"{"method":"fast"}"#, "method"),
            (r#"{"samples":0}"#, "samples"),
            (r#"{"samples":2.5}"#, "samples"),
            (r#"{"samples":-4}"#, "samples"),
            (r#"{"seed":9007199254740992}"#, "seed"),
            (r#"{"band_rad_s":[5,1]}"#, "band_rad_s"),
            (r#"{"band_rad_s":[1]}"#, "band_rad_s"),
            (r#"{"road":{"speed":0}}"#, "road.speed"),
        ];
        for (text, field) in cases {
            let e = Config::from_json(text).and_then(|c| c.to_spec()).unwrap_err();
            assert!(e.field().starts_with(field), "{text}: {e} (field {:?})", e.field());
        }
    }

    /// Every field error at once, in field order; the first is `to_spec`'s.
    #[test]
    fn validate_returns_every_field_error() {
        let text = r#"{"parameters":{"ms":{"mean":-1,"cov":2},"kt2":{"mean":1e12},"l2":{"cov":-0.1}},
            "road":{"a_b":0,"speed":1e9},"band_rad_s":[5,1],"samples":0,"seed":9007199254740992}"#;
        let c = Config::from_json(text).unwrap();
        let errors = validate_config(&c);
        let fields: Vec<&str> = errors.iter().map(Error::field).collect();
        assert_eq!(
            fields,
            [
                "parameters.ms.mean",
                "parameters.ms.cov",
                "parameters.kt2.mean",
                "parameters.l2.cov",
                "road.a_b",
                "road.speed",
                "band_rad_s",
                "samples",
                "seed"
            ]
        );
        assert_eq!(c.to_spec().unwrap_err(), errors[0]);
        assert!(validate_config(&Config::default()).is_empty());
        // One bad field among good ones: exactly that one.
        let one = Config::from_json(r#"{"parameters":{"cs2":{"cov":1}}}"#).unwrap();
        assert_eq!(validate_config(&one).iter().map(Error::field).collect::<Vec<_>>(), ["parameters.cs2.cov"]);
    }

    #[test]
    fn an_unknown_parameter_lists_the_known_ones() {
        let e = Config::from_json(r#"{"parameters":{"mz":{"mean":1}}}"#).unwrap_err();
        assert!(e.field().starts_with("parameters"), "{e}");
        let text = e.to_string();
        assert!(text.contains("unknown parameter `mz`") && text.contains("ms, Is, mu1"), "{text}");
    }

    /// A row's sketch needs only its own entry to be valid.
    #[test]
    fn a_sketch_reads_one_entry() {
        let c = Config::from_json(r#"{"parameters":{"ms":{"mean":-1},"ks1":{"cov":0.2,"distribution":"triangular"}}}"#)
            .unwrap();
        let s = c.marginal_sketch(Param::Ks1, 40).unwrap();
        assert_eq!((s.param, s.unit, s.x.len()), ("ks1", "N/m", 42));
        assert!((s.std / (0.2 * 66824.4) - 1.0).abs() < 1e-14);
        assert_eq!(c.marginal_sketch(Param::Ms, 40).unwrap_err().field(), "parameters.ms.mean");
        let bad = Config::from_json(r#"{"parameters":{"l1":{"cov":0.9,"distribution":"uniform"}}}"#).unwrap();
        assert_eq!(bad.marginal_sketch(Param::L1, 40).unwrap_err().field(), "parameters.l1.cov");
    }

    #[test]
    fn hostile_documents_are_rejected_cleanly() {
        let deep = "[".repeat(100_000);
        assert!(Config::from_json(&deep).is_err());
        assert!(Config::from_json("").is_err());
        assert!(Config::from_json("not json").is_err());
        assert_eq!(Config::from_json(r#"{"parameters": []}"#).unwrap_err().field(), "parameters");
        assert_eq!(Config::from_json(r#"{"parameters": {"ms": [1, 0.1]}}"#).unwrap_err().field(), "parameters.ms");
        assert!(Config::from_json("[]").is_err());
        assert!(Config::from_json(r#"{"seed": 1} trailing"#).is_err());
        assert!(Config::from_json(&"x".repeat(MAX_JSON_BYTES + 1)).is_err());
    }
}
