//! The twelve vehicle parameters of the paper (section 2, Table 1), with
//! their SI units and the validation every value passes once, at construction.

use crate::error::{Error, Num, Result};
use serde::{Deserialize, Serialize};

/// Number of vehicle parameters.
pub const N_PARAMS: usize = 12;

/// One of the twelve random parameters, in the paper's order.
/// Serialised as its config key; ordered as in [`Param::ALL`] (so a map keyed
/// by `Param` lists the parameters in the paper's order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Param {
    /// Body (sprung) mass m_s, kg.
    #[serde(rename = "ms")]
    Ms,
    /// Body pitch moment of inertia I_s about the centre of gravity, kg m².
    #[serde(rename = "Is")]
    Is,
    /// Front wheel (unsprung) mass m_u1, kg.
    #[serde(rename = "mu1")]
    Mu1,
    /// Rear wheel (unsprung) mass m_u2, kg.
    #[serde(rename = "mu2")]
    Mu2,
    /// Front suspension damping c_s1, N s/m.
    #[serde(rename = "cs1")]
    Cs1,
    /// Rear suspension damping c_s2, N s/m.
    #[serde(rename = "cs2")]
    Cs2,
    /// Front suspension stiffness k_s1, N/m.
    #[serde(rename = "ks1")]
    Ks1,
    /// Rear suspension stiffness k_s2, N/m.
    #[serde(rename = "ks2")]
    Ks2,
    /// Front tyre stiffness k_t1 (k_r1 in eqs. 3, 8), N/m.
    #[serde(rename = "kt1")]
    Kt1,
    /// Rear tyre stiffness k_t2 (k_r2 in eq. 8), N/m.
    #[serde(rename = "kt2")]
    Kt2,
    /// Distance l_1 from the centre of gravity to the front axle, m.
    #[serde(rename = "l1")]
    L1,
    /// Distance l_2 from the centre of gravity to the rear axle, m.
    #[serde(rename = "l2")]
    L2,
}

/// From its config key; an unknown key is an error that lists the known ones.
impl<'de> Deserialize<'de> for Param {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let key = String::deserialize(d)?;
        Param::from_key(&key).ok_or_else(|| {
            let known: Vec<&str> = Param::ALL.iter().map(|p| p.key()).collect();
            serde::de::Error::custom(format!("unknown parameter `{key}`, expected one of {}", known.join(", ")))
        })
    }
}

/// Static description of a parameter, for tables, forms and reports.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ParamInfo {
    /// Config key (`ms`, `Is`, …).
    pub key: &'static str,
    /// Symbol as typeset in the paper (`m_s`).
    pub symbol: &'static str,
    /// Plain-language meaning.
    pub label: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Table 1 mean value.
    pub table1: f64,
    /// Smallest mean value accepted: a bound on physically plausible road
    /// vehicles (from a small trailer to a heavy truck), which also keeps the
    /// eigenproblem well conditioned.
    pub min: f64,
    /// Largest mean value accepted.
    pub max: f64,
}

impl Param {
    /// All parameters in the paper's (and the random stream's) order.
    pub const ALL: [Param; N_PARAMS] = [
        Param::Ms,
        Param::Is,
        Param::Mu1,
        Param::Mu2,
        Param::Cs1,
        Param::Cs2,
        Param::Ks1,
        Param::Ks2,
        Param::Kt1,
        Param::Kt2,
        Param::L1,
        Param::L2,
    ];

    /// Position in [`Param::ALL`] and in [`ParamValues`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Metadata: key, symbol, meaning, unit, Table 1 value and accepted range.
    pub fn info(self) -> ParamInfo {
        let (key, symbol, label, unit, table1, min, max) = match self {
            Param::Ms => ("ms", "m_s", "body mass", "kg", 1794.4, 10.0, 1.0e5),
            Param::Is => ("Is", "I_s", "body pitch inertia", "kg m²", 3443.05, 1.0, 1.0e6),
            Param::Mu1 => ("mu1", "m_u1", "front wheel mass", "kg", 87.15, 1.0, 1.0e4),
            Param::Mu2 => ("mu2", "m_u2", "rear wheel mass", "kg", 140.4, 1.0, 1.0e4),
            Param::Cs1 => ("cs1", "c_s1", "front suspension damping", "N s/m", 1190.0, 10.0, 1.0e6),
            Param::Cs2 => ("cs2", "c_s2", "rear suspension damping", "N s/m", 1000.0, 10.0, 1.0e6),
            Param::Ks1 => ("ks1", "k_s1", "front suspension stiffness", "N/m", 66824.4, 100.0, 1.0e8),
            Param::Ks2 => ("ks2", "k_s2", "rear suspension stiffness", "N/m", 18615.0, 100.0, 1.0e8),
            Param::Kt1 => ("kt1", "k_t1", "front tyre stiffness", "N/m", 101115.0, 100.0, 1.0e8),
            Param::Kt2 => ("kt2", "k_t2", "rear tyre stiffness", "N/m", 101115.0, 100.0, 1.0e8),
            Param::L1 => ("l1", "l_1", "CG to front axle", "m", 1.271, 0.05, 20.0),
            Param::L2 => ("l2", "l_2", "CG to rear axle", "m", 1.716, 0.05, 20.0),
        };
        ParamInfo { key, symbol, label, unit, table1, min, max }
    }

    /// Config key of the parameter.
    pub fn key(self) -> &'static str {
        self.info().key
    }

    /// Parse a config key (`"ms"`, `"Is"`, …).
    pub fn from_key(key: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.key() == key)
    }
}

/// Twelve parameter values indexed by [`Param`], all finite and > 0.
///
/// Constructed only through [`ParamValues::new`], so any `ParamValues` is a
/// physically meaningful vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamValues([f64; N_PARAMS]);

impl ParamValues {
    /// Table 1 of the paper: the mean vehicle.
    pub fn table1() -> Self {
        ParamValues(Param::ALL.map(|p| p.info().table1))
    }

    /// Validate: every value finite and strictly positive. The error names
    /// the parameter, its value and the rule.
    pub fn new(values: [f64; N_PARAMS]) -> Result<Self> {
        for p in Param::ALL {
            let v = values[p.index()];
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(format!("parameters.{}", p.key()), Num(v), "must be finite and > 0"));
            }
        }
        Ok(ParamValues(values))
    }

    /// Value of one parameter.
    #[inline]
    pub fn get(&self, p: Param) -> f64 {
        self.0[p.index()]
    }

    /// All values in [`Param::ALL`] order.
    pub fn as_array(&self) -> &[f64; N_PARAMS] {
        &self.0
    }

    /// A copy with one parameter changed (validated).
    pub fn with(&self, p: Param, value: f64) -> Result<Self> {
        let mut v = self.0;
        v[p.index()] = value;
        ParamValues::new(v)
    }
}

impl Default for ParamValues {
    fn default() -> Self {
        Self::table1()
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_and_order_is_stable() {
        for (i, p) in Param::ALL.iter().enumerate() {
            assert_eq!(p.index(), i);
            assert_eq!(Param::from_key(p.key()), Some(*p));
        }
        assert_eq!(Param::from_key("MS"), None);
    }

    #[test]
    fn rejects_non_positive_and_non_finite() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = ParamValues::table1().with(Param::Kt2, bad).unwrap_err();
            assert_eq!(e.field(), "parameters.kt2");
            assert!(e.to_string().contains("must be finite and > 0"), "{e}");
        }
    }

    #[test]
    fn table1_is_within_its_accepted_range() {
        for p in Param::ALL {
            let i = p.info();
            assert!(i.min <= i.table1 && i.table1 <= i.max, "{}", i.key);
        }
    }
}
