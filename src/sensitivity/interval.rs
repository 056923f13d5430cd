//! Interval bounds of every output over a box of parameters by the vertex
//! method (all 2¹² corners), checked by uniform interior samples.

#[cfg(not(target_arch = "wasm32"))]
use super::threads::map_on_threads;
use crate::error::{Error, Num, Result};
use crate::montecarlo::{evaluate, outputs, RunSpec};
use crate::params::{Param, ParamValues, N_PARAMS};
use rand::RngExt;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::collections::BTreeMap;

/// Interval box of the parameters: `[lo_i, hi_i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalBox {
    lo: [f64; N_PARAMS],
    hi: [f64; N_PARAMS],
}

impl IntervalBox {
    /// `mean ± k·σ` for each parameter (σ = CoV·mean); every lower edge must stay > 0.
    pub fn from_sigma(spec: &RunSpec, k: f64) -> Result<Self> {
        super::accepts(spec, super::Analysis::Interval)?;
        if !(k.is_finite() && (0.0..=10.0).contains(&k)) {
            return Err(Error::invalid("k", Num(k), "must be a number from 0 to 10"));
        }
        let mut lo = [0.0; N_PARAMS];
        let mut hi = [0.0; N_PARAMS];
        for p in Param::ALL {
            let s = spec.uncertainty.spec(p);
            let half = k * s.cov * s.mean;
            lo[p.index()] = s.mean - half;
            hi[p.index()] = s.mean + half;
        }
        Self::new(lo, hi)
    }

    /// Explicit bounds, validated: finite, 0 < lo ≤ hi.
    pub fn new(lo: [f64; N_PARAMS], hi: [f64; N_PARAMS]) -> Result<Self> {
        for p in Param::ALL {
            let (a, b) = (lo[p.index()], hi[p.index()]);
            if !(a.is_finite() && b.is_finite() && a > 0.0 && a <= b) {
                return Err(Error::invalid(
                    format!("interval.{}", p.key()),
                    format!("[{}, {}]", Num(a), Num(b)),
                    "needs 0 < lower ≤ upper (reduce k or the CoV)",
                ));
            }
        }
        Ok(IntervalBox { lo, hi })
    }

    /// Corner `m` (bit i set: parameter i at its upper bound).
    pub fn corner(&self, m: u32) -> Result<ParamValues> {
        ParamValues::new(std::array::from_fn(|i| if m >> i & 1 == 1 { self.hi[i] } else { self.lo[i] }))
    }

    /// Uniform point of the box from a uniform vector in [0, 1)¹².
    pub fn point(&self, u: &[f64; N_PARAMS]) -> Result<ParamValues> {
        ParamValues::new(std::array::from_fn(|i| self.lo[i] + u[i] * (self.hi[i] - self.lo[i])))
    }
}

/// Bounds of one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputBounds {
    /// Lower bound by the vertex method.
    pub lower: f64,
    /// Upper bound by the vertex method.
    pub upper: f64,
    /// Corner giving the lower bound: `"lo"`/`"hi"` per parameter.
    pub lower_corner: BTreeMap<&'static str, &'static str>,
    /// Corner giving the upper bound.
    pub upper_corner: BTreeMap<&'static str, &'static str>,
    /// Smallest value over dense interior sampling.
    pub sampled_min: f64,
    /// Largest value over dense interior sampling.
    pub sampled_max: f64,
    /// False where an interior sample falls outside the vertex bounds: the
    /// output is not monotone in the box and the vertex bounds are not exact.
    pub vertex_exact: bool,
    /// Reported lower bound: the vertex bound, widened to the sampled
    /// minimum where the vertex method is not exact.
    pub bound_lower: f64,
    /// Reported upper bound (likewise).
    pub bound_upper: f64,
}

/// Interval analysis result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntervalResult {
    /// Corners evaluated (2¹²).
    pub corners: u32,
    /// Interior samples evaluated.
    pub interior_samples: u32,
    /// Per output.
    pub outputs: BTreeMap<String, OutputBounds>,
}

/// Interior samples used to check the vertex method.
pub const INTERVAL_INTERIOR: u32 = 4096;

/// Vertex method over all 2¹² corners, checked by uniform interior sampling.
#[cfg(not(target_arch = "wasm32"))]
pub fn interval(spec: &RunSpec, bx: &IntervalBox, threads: usize) -> Result<IntervalResult> {
    let n_out = outputs(spec.method).len();
    let total = (1usize << N_PARAMS) + INTERVAL_INTERIOR as usize;
    let rows = map_on_threads(total, threads, "interval", |m| {
        let mut row = vec![0.0; n_out];
        evaluate(&interval_point(spec, bx, m as u32)?, spec, &mut row)?;
        Ok(row)
    })?;
    Ok(interval_result(spec, &rows.concat()))
}

/// The vertex method on one thread (the wasm build, and reports).
pub fn interval_sequential(spec: &RunSpec, bx: &IntervalBox) -> Result<IntervalResult> {
    let n_out = outputs(spec.method).len();
    let total = (1u32 << N_PARAMS) + INTERVAL_INTERIOR;
    let mut values = vec![0.0; total as usize * n_out];
    for (m, row) in values.chunks_mut(n_out).enumerate() {
        let p = interval_point(spec, bx, m as u32)?;
        evaluate(&p, spec, row)?;
    }
    Ok(interval_result(spec, &values))
}

/// Point `m` of the interval plan: corners first (m < 2¹²), then interior
/// samples drawn from the seed.
pub fn interval_point(spec: &RunSpec, bx: &IntervalBox, m: u32) -> Result<ParamValues> {
    let corners = 1u32 << N_PARAMS;
    if m < corners {
        bx.corner(m)
    } else {
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed ^ 0x1A7E_7A15);
        rng.set_stream(u64::from(m - corners));
        let u: [f64; N_PARAMS] = std::array::from_fn(|_| rng.random::<f64>());
        bx.point(&u)
    }
}

/// Reduce the evaluated plan (`(2¹² + interior) × n_outputs` values) to bounds.
pub fn interval_result(spec: &RunSpec, values: &[f64]) -> IntervalResult {
    let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
    let n_out = keys.len();
    let corners = 1usize << N_PARAMS;
    let rows: Vec<&[f64]> = values.chunks(n_out).collect();
    let corner_map = |m: usize| -> BTreeMap<&'static str, &'static str> {
        Param::ALL.iter().map(|p| (p.key(), if m >> p.index() & 1 == 1 { "hi" } else { "lo" })).collect()
    };
    let mut out = BTreeMap::new();
    for (c, key) in keys.iter().enumerate() {
        let (mut lo, mut hi, mut lo_m, mut hi_m) = (f64::INFINITY, f64::NEG_INFINITY, 0, 0);
        for (m, r) in rows.iter().take(corners).enumerate() {
            if r[c] < lo {
                lo = r[c];
                lo_m = m;
            }
            if r[c] > hi {
                hi = r[c];
                hi_m = m;
            }
        }
        let (smin, smax) =
            rows[corners..].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r[c]), b.max(r[c])));
        let tol = 1e-12 * lo.abs().max(hi.abs());
        out.insert(
            key.clone(),
            OutputBounds {
                lower: lo,
                upper: hi,
                lower_corner: corner_map(lo_m),
                upper_corner: corner_map(hi_m),
                sampled_min: smin,
                sampled_max: smax,
                vertex_exact: smin >= lo - tol && smax <= hi + tol,
                bound_lower: lo.min(smin),
                bound_upper: hi.max(smax),
            },
        );
    }
    IntervalResult { corners: corners as u32, interior_samples: (rows.len() - corners) as u32, outputs: out }
}
