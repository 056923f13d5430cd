//! First-order second-moment (perturbation) estimates: the mean and standard
//! deviation of every output from its derivatives at the mean vehicle.

use crate::error::Result;
use crate::montecarlo::{evaluate, outputs, RunSpec};
use crate::params::{Param, ParamValues, N_PARAMS};
use serde::Serialize;
use std::collections::BTreeMap;

/// First-order second-moment estimate of one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FosmOutput {
    /// f(μ): the first-order mean.
    pub mean: f64,
    /// f(μ) + ½ Σ ∂²f/∂x_i² σ_i²: the mean with the diagonal second-order correction.
    pub mean_second_order: f64,
    /// √(Σ (∂f/∂x_i)² σ_i²): the first-order standard deviation (independent inputs).
    pub std: f64,
    /// ∂f/∂x_i at the mean, per parameter (units of the output per unit of the parameter).
    pub gradient: BTreeMap<&'static str, f64>,
    /// Share of the first-order variance from each parameter, (∂f/∂x_i σ_i)² / Σ.
    pub variance_share: BTreeMap<&'static str, f64>,
}

/// FOSM estimates of every output: derivatives by central differences with
/// relative step h = 10⁻³ and Richardson extrapolation (h, h/2), error O(h⁴).
pub fn fosm(spec: &RunSpec) -> Result<BTreeMap<String, FosmOutput>> {
    super::accepts(spec, super::Analysis::Fosm)?;
    let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
    let n_out = keys.len();
    let mu = spec.uncertainty.mean_vehicle();
    let eval = |p: &ParamValues| -> Result<Vec<f64>> {
        let mut o = vec![0.0; n_out];
        evaluate(p, spec, &mut o)?;
        Ok(o)
    };
    let f0 = eval(&mu)?;
    let mut grad = vec![[0.0; N_PARAMS]; n_out];
    let mut curv = vec![[0.0; N_PARAMS]; n_out];
    for p in Param::ALL {
        let x = mu.get(p);
        let h = 1e-3 * x;
        let at = |d: f64| eval(&mu.with(p, x + d)?);
        let (fp, fm, fp2, fm2) = (at(h)?, at(-h)?, at(h / 2.0)?, at(-h / 2.0)?);
        for c in 0..n_out {
            let d1 = (fp[c] - fm[c]) / (2.0 * h);
            let d2 = (fp2[c] - fm2[c]) / h;
            grad[c][p.index()] = (4.0 * d2 - d1) / 3.0;
            let c1 = (fp[c] - 2.0 * f0[c] + fm[c]) / (h * h);
            let c2 = (fp2[c] - 2.0 * f0[c] + fm2[c]) / (h * h / 4.0);
            curv[c][p.index()] = (4.0 * c2 - c1) / 3.0;
        }
    }
    let sigma = Param::ALL.map(|p| {
        let s = spec.uncertainty.spec(p);
        s.cov * s.mean
    });
    let mut out = BTreeMap::new();
    for (c, key) in keys.iter().enumerate() {
        let contrib: Vec<f64> = (0..N_PARAMS).map(|i| (grad[c][i] * sigma[i]).powi(2)).collect();
        let var: f64 = contrib.iter().sum();
        let second: f64 = (0..N_PARAMS).map(|i| 0.5 * curv[c][i] * sigma[i] * sigma[i]).sum();
        let names = Param::ALL.map(|p| p.key());
        out.insert(
            key.clone(),
            FosmOutput {
                mean: f0[c],
                mean_second_order: f0[c] + second,
                std: var.sqrt(),
                gradient: names.iter().zip(&grad[c]).map(|(k, g)| (*k, *g)).collect(),
                variance_share: names
                    .iter()
                    .zip(&contrib)
                    .map(|(k, x)| (*k, if var > 0.0 { x / var } else { 0.0 }))
                    .collect(),
            },
        );
    }
    Ok(out)
}
