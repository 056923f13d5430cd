//! Monte-Carlo simulation (paper section 3): random vehicles, batches, and
//! the accumulation of their outputs.
//!
//! Reproducibility: sample `i` draws its parameters from its own ChaCha8
//! stream (key from the seed, stream number `i`: [`crate::stream`]), always
//! twelve draws in [`Param::ALL`] order, so a sample's values depend only on
//! `(seed, i)`.
//! Samples are grouped in batches of [`BATCH_SIZE`]; batch statistics are
//! merged in batch order. Results are therefore bit-identical for any number
//! of threads or web workers, and between native and wasm builds (all
//! transcendental functions come from the `libm` crate).

use crate::error::{Error, Num, Result};
use crate::inputs::marginal::four_digits as sig4;
use crate::inputs::{Copula, Correlation, Marginal, Wheelbase};
use crate::params::{Param, ParamValues, N_PARAMS};
use crate::ride::{road_words, Comfort, Seat};
use crate::road::{Band, Road};
use crate::sampling::{Design, Scheme};
use crate::spectral::Options;
use crate::spectral::{Method, Response, ResponseAnalysis, N_RESPONSES};
use crate::stats::{histogram, Histogram, Moments, Summary};
use crate::stream::{SampleStream, SampleStreams};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeMap;

mod accumulate;
mod evaluate;
mod spec;
mod uncertainty;

pub use crate::catalogue::{n_outputs, outputs, rms_of, rms_outputs, OutputInfo, Quantity};
pub use crate::inputs::Distribution;
pub use accumulate::*;
pub use evaluate::*;
pub use spec::*;
pub use uncertainty::*;

/// Samples per batch (fixed: part of the reproducibility contract). 1000
/// keeps the per-batch cost of a page worker (messages, typed arrays, the
/// merge on the main thread) near 1 % of a batch (3 ms modal, 10 ms exact).
pub const BATCH_SIZE: usize = 1000;
/// Largest accepted number of samples.
pub const MAX_SAMPLES: u64 = 10_000_000;
/// Largest seed: 2⁵³ − 1, so that JavaScript numbers carry it exactly.
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Samples kept per output for quantiles, histograms and export; beyond
/// this, quantiles use the first `KEEP_CAP` samples (moments use all).
pub const KEEP_CAP: usize = 200_000;
/// Redraws allowed for one parameter of one sample before giving up: never
/// reached by a config that validates. A draw x = μ + σz is ≤ 0 with
/// p = Φ(−1/CoV) < Φ(−1) = 0.1587 for every accepted CoV < 1, so one
/// parameter of one sample fails with p^(MAX_REDRAWS + 1) < 10^−7992 and a
/// run of 12 parameters × [`MAX_SAMPLES`] with less than 10^−7984
/// (`tests::redraws_never_run_out`); a sample that succeeds today used fewer.
const MAX_REDRAWS: u32 = 10_000;

/// Largest accepted probability that a run stops at a sample its laws
/// allow but the run cannot take (an unbounded l1 reaching a fixed
/// wheelbase's L): one run in a million.
pub const MAX_RUN_FAILURE: f64 = 1e-6;

/// A truncated normal whose mean moves up by more than this fraction of the
/// given mean gets a note ([`Uncertainty::warnings`]).
const TRUNCATION_NOTE: f64 = 1e-3;

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
