//! The run's specification `RunSpec`: its batches and samples.

use super::*;
use crate::simulate::{SimSpec, VehicleChoice};

/// A complete, validated Monte-Carlo run description.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Parameter means, CoVs and distributions.
    pub uncertainty: Uncertainty,
    /// Road roughness, speed and rear input.
    pub road: Road,
    /// Seat position (the seat-acceleration outputs).
    pub seat: Seat,
    /// Integration band.
    pub band: Band,
    /// Response method.
    pub method: Method,
    /// Number of samples N, 1 ≤ N ≤ [`MAX_SAMPLES`].
    pub samples: u64,
    /// Seed, 0 ≤ seed ≤ [`MAX_SEED`].
    pub seed: u64,
    /// Sampling scheme (config key `sampling`): random, LHS or Sobol'.
    pub sampling: Scheme,
    /// Convergence target: stop after the first batch at which it is met
    /// (`samples` is then the maximum); see [`crate::convergence`].
    pub target: Option<crate::convergence::Target>,
    /// Exceedance thresholds by output name: P(output > threshold) with its
    /// Wilson interval ([`crate::convergence`]).
    pub limits: crate::convergence::Limits,
}

/// Whether sample i of two runs takes the same random numbers (common
/// random numbers), so that their differences are correlated rather than
/// independent. Each run is its spec and its summary (for the redraws).
///
/// The rule, from how sample i is drawn ([`Uncertainty`], [`Sampler`]):
/// - the same seed and the same scheme (random, LHS and Sobol' place their
///   points differently);
/// - for LHS the same N: its strata and their pairing depend on N. Random
///   streams and the Sobol' sequence do not (point i is a function of the
///   seed and i alone), so runs of different N share their first samples;
/// - no redraws in either run: the paper's draw takes the k-th normal of the
///   stream for parameter k only until a draw is redrawn at x ≤ 0, which
///   shifts every later parameter of that sample onto other numbers.
///
/// Everything else (means, CoVs, families, correlation, wheelbase, road,
/// seat, band, method) maps the same random numbers to other vehicles: the
/// numbers stay common (the paper's draw and the copula's path both take
/// the first twelve normals of the stream; LHS and Sobol' the design point).
pub fn common_random_numbers(a: (&RunSpec, &RunSummary), b: (&RunSpec, &RunSummary)) -> bool {
    let ((sa, ra), (sb, rb)) = (a, b);
    let redrew = |r: &RunSummary| r.redraws.values().any(|&n| n > 0);
    sa.seed == sb.seed
        && sa.sampling == sb.sampling
        && (sa.sampling != Scheme::Lhs || sa.samples == sb.samples)
        && !redrew(ra)
        && !redrew(rb)
}

impl RunSpec {
    /// Number of output columns.
    pub fn n_outputs(&self) -> usize {
        n_outputs(self.method)
    }

    /// Number of batches.
    pub fn n_batches(&self) -> usize {
        (self.samples as usize).div_ceil(BATCH_SIZE)
    }

    /// The source of this run's samples ([`Sampler`]): what [`RunSpec::run_batch`]
    /// evaluates, whatever the scheme, input models and wheelbase.
    pub fn sampler(&self) -> Sampler<'_> {
        Sampler::new(&self.uncertainty, self.sampling, self.seed, self.samples)
    }

    /// The run's sample `index`: the vehicle [`RunSpec::run_batch`] evaluates
    /// as sample `index` (its scheme's point, not the random stream's, under
    /// LHS and Sobol'). For one sample; a loop over many takes
    /// [`RunSpec::sampler`] once (the same draws).
    pub fn sample(&self, index: u64) -> Result<ParamValues> {
        Ok(self.sampler().draw(index)?.0)
    }

    /// Notes on this run's settings that its results should carry: normals
    /// whose cut-off at 0 moves their mean ([`Uncertainty::warnings`]); a Sobol'
    /// design whose N is not a power of two (its balance, and so its
    /// convergence benefit, holds only at powers of two); for LHS and Sobol',
    /// that the standard errors are not available.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.uncertainty.warnings();
        w.extend(crate::sampling::warning(self.sampling, self.samples));
        if self.sampling != Scheme::Random {
            w.push(format!(
                "standard errors are not available for a {} design (se_mean and se_std are null: the formulas \
                 for independent samples do not apply, and its error is usually much smaller, docs/validation.md, \
                 section 8); to measure it, repeat the run with other seeds",
                if self.sampling == Scheme::Lhs { "Latin hypercube" } else { "Sobol'" }
            ));
        }
        w
    }

    /// Compute batch `index` (samples `index·BATCH_SIZE …`).
    pub fn run_batch(&self, index: usize) -> Result<BatchResult> {
        if index >= self.n_batches() {
            return Err(Error::invalid("batch", index, format!("must be below {}", self.n_batches())));
        }
        let start = index * BATCH_SIZE;
        let count = BATCH_SIZE.min(self.samples as usize - start);
        let n_out = self.n_outputs();
        let mut values = vec![0.0; count * n_out];
        let mut row = vec![0.0; n_out];
        let mut redraws = [0u64; N_PARAMS];
        let mut fallbacks = 0;
        let mut coupled = 0;
        let sampler = self.sampler();
        for k in 0..count {
            let i = (start + k) as u64;
            let drawn = sampler.draw(i).and_then(|(p, r)| {
                let notes = evaluate(&p, self, &mut row).map_err(|e| annotate_sample(e, i, &p))?;
                Ok((r, notes))
            });
            let (r, notes) = match drawn {
                Ok(x) => x,
                // Batch 0 has nothing before it to keep: the run fails.
                Err(e @ Error::Numerical { .. }) if index > 0 => return Ok(self.stop_batch(index, i, &e)),
                Err(e) => return Err(e),
            };
            for (t, x) in redraws.iter_mut().zip(r) {
                *t += u64::from(x);
            }
            fallbacks += u64::from(notes.quadrature);
            coupled += u64::from(notes.modal_coupled);
            for (c, &x) in row.iter().enumerate() {
                values[c * count + k] = x;
            }
        }
        let moments = batch_moments(&values, count, n_out);
        let exceedances = crate::convergence::exceedances(self.method, &self.limits, &values, count);
        if !keeps_values(index) {
            values = Vec::new();
        }
        Ok(BatchResult {
            index,
            count,
            values,
            moments,
            exceedances,
            redraws,
            quadrature_fallbacks: fallbacks,
            modal_coupled: coupled,
            stopped: None,
        })
    }

    /// The batch that stands for a stop at sample `i` of batch `index` (no
    /// samples: the run keeps the whole batches before it).
    fn stop_batch(&self, index: usize, i: u64, e: &Error) -> BatchResult {
        BatchResult {
            index,
            count: 0,
            values: Vec::new(),
            moments: vec![Moments::default(); self.n_outputs() + N_RESPONSES],
            exceedances: vec![0; self.limits.len()],
            redraws: [0; N_PARAMS],
            quadrature_fallbacks: 0,
            modal_coupled: 0,
            stopped: Some(Stopped { sample: i, reason: e.to_string() }),
        }
    }

    /// Run every batch on `threads` native threads and accumulate in batch
    /// order. The result does not depend on `threads`: it is that of taking
    /// the batches in order and stopping at the first that fails or after
    /// which the target is met. Threads take batch indices in increasing
    /// order and stop taking them once the target is met or beyond a failed
    /// batch, so every batch before either point is computed; batches
    /// computed beyond the stop are discarded by the accumulator, and a
    /// failure beyond it is not an error of the run.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run(&self, threads: usize) -> Result<Accumulator> {
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        use std::sync::Mutex;
        let n = self.n_batches();
        let next = AtomicUsize::new(0);
        let done = AtomicBool::new(false);
        let acc = Mutex::new(Accumulator::new(self));
        let failed: Mutex<Option<(usize, Error)>> = Mutex::new(None);
        let first_failure = || failed.lock().map(|f| f.as_ref().map(|(i, _)| *i)).unwrap_or(Some(0));
        std::thread::scope(|s| {
            for _ in 0..threads.clamp(1, 256) {
                s.spawn(|| loop {
                    let b = next.fetch_add(1, Ordering::Relaxed);
                    // Indices only grow: once past a failure or the stop, so is every later one.
                    if b >= n || done.load(Ordering::Relaxed) || first_failure().is_some_and(|i| b > i) {
                        break;
                    }
                    let result = self.run_batch(b).and_then(|r| {
                        let mut a = acc.lock().map_err(|_| Error::internal("Monte Carlo", "accumulator poisoned"))?;
                        a.add(r)?;
                        if a.is_complete() {
                            done.store(true, Ordering::Relaxed);
                        }
                        Ok(())
                    });
                    if let Err(e) = result {
                        if let Ok(mut f) = failed.lock() {
                            // Keep the first failure in sample order, whatever the thread timing.
                            if f.as_ref().is_none_or(|(i, _)| b < *i) {
                                *f = Some((b, e));
                            }
                        }
                    }
                });
            }
        });
        let acc = acc.into_inner().map_err(|_| Error::internal("Monte Carlo", "a worker thread panicked"))?;
        if let Some((b, e)) = failed.into_inner().ok().flatten() {
            // Every batch before `b` was merged: a stop before it makes `b` one never needed.
            if !acc.ended_before(b) {
                return Err(e);
            }
        }
        Ok(acc)
    }
}

fn annotate_sample(e: Error, i: u64, p: &ParamValues) -> Error {
    match e {
        Error::Numerical { context, message } => Error::Numerical {
            context: format!("sample {i} ({context})"),
            message: format!(
                "{message}; drawn parameters: {}",
                Param::ALL.iter().map(|q| format!("{}={:.6e}", q.key(), p.get(*q))).collect::<Vec<_>>().join(", ")
            ),
        },
        other => other,
    }
}

/// Refuse a target or limits in the config of `command` (`halfcar
/// sensitivity`, `halfcar interval`, `halfcar sweep` and their page
/// equivalents): Sobol indices, interval bounds and a sweep use a fixed N and
/// report no exceedance, so neither would be honoured.
pub fn refuse(spec: &RunSpec, command: &str) -> crate::error::Result<()> {
    refuse_target(spec, command)?;
    if let Some(name) = spec.limits.keys().next() {
        return Err(Error::invalid(
            format!("limits.{name}"),
            Num(spec.limits[name]),
            format!("{command} computes no exceedance probabilities: remove `limits`"),
        ));
    }
    Ok(())
}

/// Refuse a target in the config of `command`, whose results are at the
/// config's samples as N: with a target the run would stop at another N.
/// [`refuse`] for the analyses that also have no use for limits; alone for
/// the sections of `halfcar report` (`--study`, `--sobol`, `--interval`)
/// that would otherwise sit at the config's N beside a run stopped earlier,
/// while limits concern the run's own section, where they are honoured.
pub fn refuse_target(spec: &RunSpec, command: &str) -> crate::error::Result<()> {
    match &spec.target {
        Some(t) => Err(Error::invalid(
            "target",
            format!("{} {} {}", t.output, t.statistic.name(), Num(t.relative_se)),
            format!("{command} takes no convergence target (it uses the config's samples as N): remove it"),
        )),
        None => Ok(()),
    }
}

/// The simulation of a run's config: its road, band, seat and seed, one
/// vehicle. Here, above the physics, so that `simulate` drives a vehicle
/// without knowing the run it came from.
pub fn of_run(spec: &RunSpec, vehicle: VehicleChoice, duration_s: f64, dt_s: f64) -> Result<SimSpec> {
    let p = match vehicle {
        VehicleChoice::Mean => spec.uncertainty.mean_vehicle(),
        VehicleChoice::Sample(i) => spec.sample(i)?,
    };
    Ok(SimSpec { vehicle: p, road: spec.road, band: spec.band, seat: spec.seat, seed: spec.seed, duration_s, dt_s })
}
