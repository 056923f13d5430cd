//! Which parameter matters? Variance-based (Sobol) indices, first-order
//! second-moment (FOSM) perturbation estimates, and interval bounds by the
//! vertex method — the modern answer and the paper's closing suggestion,
//! on the same model.

mod blockers; // every reason a config cannot run Sobol, and the nearest one it can
mod fosm; // first-order second-moment estimates
mod interval; // interval bounds by the vertex method
mod sobol; // Sobol indices on a Saltelli design, with delta-method intervals
#[cfg(not(target_arch = "wasm32"))]
mod threads; // the native thread loop of the Sobol and interval runs

pub use blockers::{sobol_blockers, sobol_check, sobol_supported, Blocker, SobolSupported};
pub use fosm::{fosm, FosmOutput};
#[cfg(not(target_arch = "wasm32"))]
pub use interval::interval;
pub use interval::{
    interval_point, interval_result, interval_sequential, IntervalBox, IntervalResult, OutputBounds, INTERVAL_INTERIOR,
};
pub use sobol::{
    OutputIndices, SaltelliEstimates, SaltelliMoments, SobolAccumulator, SobolBatch, SobolPlan, SobolResult,
    SOBOL_BATCH, SOBOL_CHECKED_BASE, SOBOL_MAX_BASE, Z_95,
};

/// The methods of this module, for [`accepts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// Sobol indices on a Saltelli design ([`SobolPlan`]).
    Sobol,
    /// First-order second-moment estimates ([`fosm`]).
    Fosm,
    /// Interval bounds over mean ± k·σ ([`IntervalBox::from_sigma`]).
    Interval,
}

/// Whether `analysis` can honour the input models of `spec`, else the
/// clear error for the option it cannot (named by its field).
///
/// | option | Sobol | FOSM | interval |
/// | --- | --- | --- | --- |
/// | `distribution` | honoured (the draws of A and B go through each marginal) | honoured (it uses σ = CoV·μ, every family's standard deviation) | honoured (the box is μ ± kσ) |
/// | `correlation` | rejected: the indices assume independent inputs | rejected: its variance has no covariance terms | rejected: a box has no correlation, it would be ignored |
/// | `geometry.wheelbase = fixed` | rejected: l2 = L − l1 is not an independent input | rejected: its derivatives move l1 and l2 apart | rejected: the box's corners stretch the car |
/// | `sampling` ≠ random | rejected: the Saltelli matrices are its own random draws | not used (no samples) | rejected: the interior check draws its own uniform points |
pub fn accepts(spec: &crate::montecarlo::RunSpec, analysis: Analysis) -> crate::Result<()> {
    use crate::error::Error;
    use crate::inputs::Wheelbase;
    use crate::sampling::Scheme;
    let u = &spec.uncertainty;
    let (name, why_pairs, why_wheelbase) = match analysis {
        Analysis::Sobol => (
            "Sobol indices",
            "they assume independent inputs (with correlated inputs the variance shares are not defined as usual)",
            "they assume independent inputs, and l2 = L − l1 depends on l1",
        ),
        Analysis::Fosm => (
            "FOSM estimates",
            "their variance Σ (∂f/∂x_i σ_i)² assumes independent inputs (no covariance terms)",
            "their derivatives move l1 and l2 separately, and l2 = L − l1 depends on l1",
        ),
        Analysis::Interval => (
            "interval bounds",
            "the box mean ± k·σ has no correlation: it would be ignored",
            "the box's corners move l1 and l2 separately (the car would stretch)",
        ),
    };
    if !u.correlation().is_empty() {
        return Err(Error::invalid(
            "correlation",
            u.correlation().iter().map(|c| format!("{}–{}", c.a.key(), c.b.key())).collect::<Vec<_>>().join(", "),
            format!("{name} do not take correlated inputs: {why_pairs}; remove `correlation`"),
        ));
    }
    if u.wheelbase() == Wheelbase::Fixed {
        return Err(Error::invalid(
            "geometry.wheelbase",
            "fixed",
            format!("{name} do not take a fixed wheelbase: {why_wheelbase}; use \"free\""),
        ));
    }
    if spec.sampling != Scheme::Random && analysis != Analysis::Fosm {
        let own = match analysis {
            Analysis::Sobol => "the Saltelli design draws its own random matrices A and B",
            _ => "the interior check draws its own uniform points",
        };
        return Err(Error::invalid(
            "sampling",
            spec.sampling.key(),
            format!("{name} do not use a sampling scheme ({own}): remove `sampling` or set it to \"random\""),
        ));
    }
    Ok(())
}
