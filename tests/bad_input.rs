//! Every class of bad input is answered by an error naming the field, never
//! a panic or a NaN; and extreme but accepted vehicles either give accurate
//! answers (checked residuals) or a clear "outside the supported range" error.
#![cfg(not(target_arch = "wasm32"))]

use halfcar::config::Config;
use halfcar::modal::ModalAnalysis;
use halfcar::model::SystemMatrices;
use halfcar::params::{Param, ParamValues};
use halfcar::road::{Band, Road};
use halfcar::spectral::{mean_squares_by_quadrature, Method, ResponseAnalysis};
use halfcar::Error;

/// Bad JSON values for a number field, as JSON text.
const BAD_NUMBERS: [&str; 12] =
    ["\"\"", "\"abc\"", "null", "true", "[]", "{}", "-1", "0", "1e300", "1e-300", "-1e-300", "1e999"];

fn check(text: &str, field: &str, tried: &mut usize) {
    *tried += 1;
    let r = std::panic::catch_unwind(|| Config::from_json(text).and_then(|c| c.to_spec()));
    let r = r.unwrap_or_else(|_| panic!("panicked on {text}"));
    match r {
        Ok(_) => {}
        Err(e) => {
            assert!(e.field().starts_with(field) || e.field() == ".", "{text}: error {e} should name {field}");
            assert!(!e.to_string().is_empty());
        }
    }
}

/// Each bad value in each field must either be rejected naming that field or
/// (for the few that are legal, like CoV 0 or seed 0) never be accepted
/// silently as something else; `null` is refused everywhere (7f22fba).
#[test]
fn table_of_bad_values_for_every_field() {
    let mut tried = 0;
    let mut rejected = 0;
    type Make = Box<dyn Fn(&str) -> String>;
    // (field, document maker, values of BAD_NUMBERS that are legal there)
    let mut fields: Vec<(String, Make, &[&str])> = Vec::new();
    for p in Param::ALL {
        let k = p.key();
        fields.push((
            format!("parameters.{k}.mean"),
            Box::new(move |v: &str| format!("{{\"parameters\":{{\"{k}\":{{\"mean\":{v}}}}}}}")),
            &[],
        ));
        fields.push((
            format!("parameters.{k}.cov"),
            Box::new(move |v: &str| format!("{{\"parameters\":{{\"{k}\":{{\"cov\":{v}}}}}}}")),
            &["0", "1e-300"],
        ));
    }
    fields.push(("road.a_b".into(), Box::new(|v: &str| format!("{{\"road\":{{\"a_b\":{v}}}}}")), &[]));
    fields.push(("road.speed".into(), Box::new(|v: &str| format!("{{\"road\":{{\"speed\":{v}}}}}")), &[]));
    fields.push(("band_rad_s".into(), Box::new(|v: &str| format!("{{\"band_rad_s\":[{v}, 100]}}")), &[]));
    fields.push(("band_rad_s".into(), Box::new(|v: &str| format!("{{\"band_rad_s\":[1, {v}]}}")), &[]));
    fields.push(("samples".into(), Box::new(|v: &str| format!("{{\"samples\":{v}}}")), &[]));
    fields.push(("seed".into(), Box::new(|v: &str| format!("{{\"seed\":{v}}}")), &["0"]));
    for (field, make, legal) in &fields {
        for v in BAD_NUMBERS {
            let text = make(v);
            check(&text, field, &mut tried);
            let accepted = Config::from_json(&text).and_then(|c| c.to_spec());
            match accepted {
                Err(_) => rejected += 1,
                Ok(_) => assert!(legal.contains(&v), "{text} was accepted"),
            }
        }
    }
    // Structural and other cases.
    for (text, field) in [
        ("{\"method\":\"Modal\"}", "method"),
        ("{\"method\":3}", "method"),
        ("{\"samples\":10000001}", "samples"),
        ("{\"samples\":1.5}", "samples"),
        ("{\"seed\":-3}", "seed"),
        ("{\"seed\":9007199254740992}", "seed"),
        ("{\"band_rad_s\":[10,1]}", "band_rad_s"),
        ("{\"band_rad_s\":[5,5]}", "band_rad_s"),
        ("{\"band_rad_s\":[1,2,3]}", "band_rad_s"),
        ("{\"band_rad_s\":\"1-2\"}", "band_rad_s"),
        ("{\"parameters\":{\"ms\":{\"cov\":1}}}", "parameters.ms.cov"),
        ("{\"parameters\":{\"ms\":{\"mean\":1e7}}}", "parameters.ms.mean"),
        ("{\"parameters\":{\"ms\":{\"distribution\":\"cauchy\"}}}", "parameters.ms.distribution"),
        ("{\"parameters\":{\"ms\":{\"sigma\":3}}}", "parameters.ms"),
        ("{\"parameters\":{\"<script>\":{}}}", "parameters"),
        ("{\"parameters\":[1,2]}", "parameters"),
        ("{\"road\":[1]}", "road"),
        ("[]", "."),
        ("\"x\"", "."),
        ("{", "."),
        ("{\"samples\":10}{\"samples\":11}", "."),
    ] {
        check(text, field, &mut tried);
        assert!(Config::from_json(text).and_then(|c| c.to_spec()).is_err(), "{text} accepted");
        rejected += 1;
    }
    eprintln!("bad-input table: {tried} inputs tried, {rejected} rejected with the field named");
    assert!(tried >= 380, "{tried}");
}

/// Hostile documents: huge, deeply nested, long strings, HTML in keys.
#[test]
fn hostile_documents() {
    let cases = [
        "[".repeat(1_000_000),
        format!("{{\"x\":\"{}\"}}", "<".repeat(100_000)),
        format!("{{\"band_rad_s\":[{}]}}", vec!["1"; 100_000].join(",")),
        "{\"parameters\":{\"ms\":{\"mean\":\"<img src=x onerror=alert(1)>\"}}}".to_string(),
    ];
    for c in &cases {
        let e = Config::from_json(c).and_then(|c| c.to_spec()).unwrap_err();
        assert!(e.to_string().len() < 2000, "error message too long");
    }
}

/// Corners of the accepted range: every parameter at its smallest or largest
/// accepted mean, in 256 combinations (a deterministic subset of the 2¹²),
/// plus the Table 1 vehicle with one parameter at an extreme. Each either
/// fails with a numerical error or gives finite outputs whose eigen
/// residuals are at working precision and whose closed-form mean squares
/// agree with quadrature.
#[test]
fn extreme_vehicles_are_accurate_or_refused() {
    let mut vehicles = Vec::new();
    for m in 0u32..256 {
        let bits = m.wrapping_mul(2654435761) ^ (m << 7);
        vehicles.push(std::array::from_fn(|i| {
            let info = Param::ALL[i].info();
            if bits >> i & 1 == 1 {
                info.max
            } else {
                info.min
            }
        }));
    }
    for p in Param::ALL {
        for x in [p.info().min, p.info().max] {
            let mut v = *ParamValues::table1().as_array();
            v[p.index()] = x;
            vehicles.push(v);
        }
    }
    let (mut ok, mut refused) = (0, 0);
    for v in vehicles {
        let p = ParamValues::new(v).unwrap();
        let band = Band::iso2631();
        match ResponseAnalysis::new(&p, &Road::default(), &band, Method::Exact) {
            Err(Error::Numerical { .. }) => refused += 1,
            Err(e) => panic!("unexpected error kind: {e}"),
            Ok(a) => {
                let sys = SystemMatrices::new(&p);
                let m = ModalAnalysis::new(&sys).unwrap();
                assert!(m.residual(&sys) < 1e-10, "{v:?}: residual {}", m.residual(&sys));
                assert!(a.mean_square.iter().all(|x| x.is_finite() && *x > 0.0));
                assert!(a.modal.omega_rad_s.iter().chain(&a.modal.zeta).all(|x| x.is_finite() && *x > 0.0));
                let q = mean_squares_by_quadrature(&p, &Road::default(), &band, Method::Exact, &Default::default())
                    .unwrap();
                for (x, y) in a.mean_square.iter().zip(q) {
                    assert!((x - y).abs() <= 1e-6 * y, "{v:?}: closed form {x:e} vs quadrature {y:e}");
                }
                ok += 1;
            }
        }
    }
    eprintln!("extreme vehicles: {ok} answered accurately, {refused} refused as outside the supported range");
    assert!(ok > 0);
}
