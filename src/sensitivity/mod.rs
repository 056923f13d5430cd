//! Which parameter matters? Variance-based (Sobol) indices, first-order
//! second-moment (FOSM) perturbation estimates, and interval bounds by the
//! vertex method — the modern answer and the paper's closing suggestion,
//! on the same model.

mod fosm; // first-order second-moment estimates
mod interval; // interval bounds by the vertex method
mod sobol; // Sobol indices on a Saltelli design, with bootstrap intervals
#[cfg(not(target_arch = "wasm32"))]
mod threads; // the native thread loop of the Sobol and interval runs

pub use fosm::{fosm, FosmOutput};
#[cfg(not(target_arch = "wasm32"))]
pub use interval::interval;
pub use interval::{
    interval_point, interval_result, interval_sequential, IntervalBox, IntervalResult, OutputBounds, INTERVAL_INTERIOR,
};
pub use sobol::{
    bootstrap_seed, sobol_estimates, OutputIndices, OutputSample, SobolAccumulator, SobolBatch, SobolPlan, SobolResult,
    BOOTSTRAP, SOBOL_BATCH, SOBOL_MAX_BASE,
};
