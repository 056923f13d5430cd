//! Helpers shared by the integration tests.

// Not every test crate that includes this module uses every helper.
#![allow(dead_code)]

/// Bit-for-bit comparison that names the first differing field.
pub fn assert_same(got: &serde_json::Value, want: &serde_json::Value, path: &str) {
    match (got, want) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "keys of {path}");
            for (k, v) in a {
                assert_same(v, &b[k], &format!("{path}.{k}"));
            }
        }
        (serde_json::Value::Number(a), serde_json::Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!(x.to_bits() == y.to_bits(), "{path}: {x:e} != {y:e}");
        }
        (serde_json::Value::Array(a), serde_json::Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "length of {path}");
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                assert_same(x, y, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(got, want, "{path}"),
    }
}

/// The symmetric vehicle: l1 = l2 = 1.5 m, I_s = m_s l1 l2, equal axles but
/// for the dampers (cs1 = 500, cs2 = 3000 N s/m): both pairs of natural
/// frequencies coincide and the modal method keeps them coupled.
pub fn symmetric() -> halfcar::params::ParamValues {
    use halfcar::params::{Param, ParamValues};
    let mut p = ParamValues::table1();
    for (q, v) in [
        (Param::L1, 1.5),
        (Param::L2, 1.5),
        (Param::Ms, 1500.0),
        (Param::Is, 3375.0),
        (Param::Mu1, 100.0),
        (Param::Mu2, 100.0),
        (Param::Ks1, 30000.0),
        (Param::Ks2, 30000.0),
        (Param::Kt1, 200000.0),
        (Param::Kt2, 200000.0),
        (Param::Cs1, 500.0),
        (Param::Cs2, 3000.0),
    ] {
        p = p.with(q, v).unwrap();
    }
    p
}

/// Run the `halfcar` binary: (exit status, stdout, stderr).
#[cfg(not(target_arch = "wasm32"))]
pub fn halfcar(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_halfcar")).args(args).output().expect("run halfcar");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// This test process's own temporary folder (created).
#[cfg(not(target_arch = "wasm32"))]
pub fn temp_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("halfcar-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path for `name` in [`temp_dir`].
#[cfg(not(target_arch = "wasm32"))]
pub fn temp_path(name: &str) -> String {
    temp_dir().join(name).to_string_lossy().into_owned()
}

/// Write `text` to [`temp_path`]`(name)` and return the path.
#[cfg(not(target_arch = "wasm32"))]
pub fn write_config(name: &str, text: &str) -> String {
    let p = temp_path(name);
    std::fs::write(&p, text).unwrap();
    p
}
