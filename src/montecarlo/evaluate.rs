//! One vehicle's outputs, and one batch's results.

use super::*;

/// What the evaluation of one vehicle reports besides its outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SampleNotes {
    /// The band integrals fell back to adaptive quadrature.
    pub quadrature: bool,
    /// The modal analysis coupled a cluster of close modes
    /// ([`crate::modal::Coupling`]): the ζ outputs, and with the modal method
    /// the mean squares, are then not eq. (14)'s decoupled ones.
    pub modal_coupled: bool,
}

/// Evaluate one vehicle: write its outputs (in [`outputs`] order) into `out`,
/// which holds [`n_outputs`] values. Returns whether the band integrals fell
/// back to quadrature and whether a cluster of close modes was coupled.
pub fn evaluate(p: &ParamValues, spec: &RunSpec, out: &mut [f64]) -> Result<SampleNotes> {
    let method = spec.method;
    let options = Options { damped_modes: method == Method::Exact, seat: spec.seat };
    let a = ResponseAnalysis::with_options(p, &spec.road, &spec.band, method, &options)?;
    out[Quantity::Omega.columns()].copy_from_slice(&a.modal.omega_rad_s);
    out[Quantity::Zeta.columns()].copy_from_slice(&a.modal.zeta);
    out[Quantity::MeanSquare.columns()].copy_from_slice(&a.mean_square);
    if let Some(d) = &a.damped {
        for (x, m) in out[Quantity::OmegaDamped.columns()].iter_mut().zip(&d.modes) {
            *x = m.omega_d_rad_s;
        }
        for (x, m) in out[Quantity::ZetaExact.columns()].iter_mut().zip(&d.modes) {
            *x = m.zeta;
        }
    }
    if let Some(bad) = out.iter().position(|x| !x.is_finite()) {
        return Err(Error::numerical(format!("output {}", outputs(method)[bad].key), "result is not finite"));
    }
    Ok(SampleNotes { quadrature: a.used_quadrature, modal_coupled: a.modal_coupled() })
}

/// Outputs of one batch of samples, reduced where they were computed (a
/// thread, a worker): the merge in batch order then adds each column's
/// moments and copies values only while the run keeps samples.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchResult {
    /// Batch number.
    pub index: usize,
    /// Samples in this batch.
    pub count: usize,
    /// `n_outputs × count` values, column-major: output `c` of sample `k`
    /// at `c·count + k`, so that merging copies each output's values
    /// contiguously. Only for a batch that starts below [`KEEP_CAP`]
    /// ([`keeps_values`]); empty after it, where no value is kept (the
    /// moments carry the batch).
    pub values: Vec<f64>,
    /// [`Moments::of_values`] of each output column, then of each mean
    /// square's r.m.s. √max(0, x) in [`Response::ALL`] order: `n_outputs +
    /// N_RESPONSES` entries.
    pub moments: Vec<Moments>,
    /// Values above each limit's threshold, in the order of the run's limits
    /// (the config's, by name).
    pub exceedances: Vec<u64>,
    /// Redraws per parameter, in [`Param::ALL`] order.
    pub redraws: [u64; N_PARAMS],
    /// Samples whose band integrals used the quadrature fallback.
    pub quadrature_fallbacks: u64,
    /// Samples whose modal analysis coupled a cluster of close modes.
    pub modal_coupled: u64,
    /// A stop instead of results ([`RunSpec::run_batch`]): a sample of this
    /// batch is outside the supported range, so the run ends after the
    /// batches before it. Such a batch has no samples (`count` 0).
    pub stopped: Option<Stopped>,
}

/// Why a run ended before its N: the first sample the core refused (outside
/// the supported range, an [`Error::Numerical`]) and the core's message. The
/// run keeps the whole batches before that sample's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stopped {
    /// The sample refused (0-based, as `simulate --vehicle` counts).
    pub sample: u64,
    /// The core's message for it (with the sample's drawn parameters).
    pub reason: String,
}

/// Whether batch `index` carries its values: the run keeps the first
/// [`KEEP_CAP`] samples for quantiles, and batches merge in order, so a
/// batch starting at or after the cap has none to give.
pub fn keeps_values(index: usize) -> bool {
    index * BATCH_SIZE < KEEP_CAP
}

/// The moments of a batch's columns and of its mean squares' r.m.s., as
/// [`BatchResult::moments`] holds them.
pub(super) fn batch_moments(values: &[f64], count: usize, n_out: usize) -> Vec<Moments> {
    let mean_squares = Quantity::MeanSquare.columns();
    let columns: Vec<&[f64]> = values.chunks_exact(count.max(1)).take(n_out).collect();
    let mut moments: Vec<Moments> = columns.iter().map(|c| Moments::of_values(c.iter().copied())).collect();
    let mut rms = Vec::with_capacity(count);
    for column in &columns[mean_squares] {
        // Rooted once into a buffer, as `of_values` reads its values twice.
        rms.clear();
        rms.extend(column.iter().map(|&x| rms_of(x)));
        moments.push(Moments::of_values(rms.iter().copied()));
    }
    moments
}
