//! The merge of batch results in batch order into a run's summary.

use super::*;

/// Merges batch results in batch order, whatever order they arrive in.
#[derive(Debug, Clone)]
pub struct Accumulator {
    pub(super) keys: Vec<String>,
    pub(super) samples: u64,
    pub(super) n_batches: usize,
    pub(super) next: usize,
    pub(super) pending: BTreeMap<usize, BatchResult>,
    pub(super) moments: Vec<Moments>,
    /// Moments of the r.m.s. √(mean square) of each mean-square column, in
    /// [`Response::ALL`] order, over every sample.
    pub(super) rms_moments: Vec<Moments>,
    pub(super) kept: Vec<Vec<f64>>,
    pub(super) redraws: [u64; N_PARAMS],
    pub(super) fallbacks: u64,
    pub(super) coupled: u64,
    pub(super) merged_samples: u64,
    /// Quantiles and histogram counts of the kept samples, with the number
    /// of kept samples they were computed from. Once the keep cap is reached
    /// the kept samples no longer change, so the summaries and histograms a
    /// page redraws during a long run only recompute the moments' parts.
    pub(super) cache: RefCell<KeptCache>,
    /// The road in a comfort verdict's words ([`crate::ride::road_words`]).
    pub(super) road_words: String,
    /// Whether the samples are independent (random sampling): the standard
    /// errors s/√N and the delta method's hold only then, so LHS and Sobol'
    /// runs report them as not available (null).
    pub(super) independent: bool,
    /// The convergence target, the exceedance counts and the running estimates.
    pub(super) monitor: crate::convergence::Monitor,
    /// Set when the next batch in order was a stop ([`BatchResult::stopped`]):
    /// the run ends with the batches merged before it.
    pub(super) stopped: Option<Stopped>,
}

/// Whether a summary of the kept samples must describe all of them now or
/// may be the one last computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Fresh {
    Now,
    AsRefreshed,
}

#[derive(Debug, Clone, Default)]
pub(super) struct KeptCache {
    quantiles: BTreeMap<usize, (usize, [f64; 3])>,
    comfort: Option<(usize, Option<Comfort>)>,
    histograms: BTreeMap<(usize, usize), (usize, Histogram)>,
}

/// Results of a run, in the shape printed by `halfcar run` (read back
/// strictly by [`crate::output::RunOutput::from_document`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSummary {
    /// Samples merged so far (N when the run is complete).
    pub samples: u64,
    /// Seed of the run.
    pub seed: u64,
    /// Per-output statistics.
    pub outputs: BTreeMap<String, Summary>,
    /// The r.m.s. √(mean square) of each mean-square output (`body`, …), in
    /// m, rad, m/s², rad/s², N: mean, std, min, max and their errors of the
    /// r.m.s. over every sample (its own statistics, not the square roots of
    /// the mean square's), and quantiles that are the square roots of the
    /// mean square's (√ is increasing, so P(r.m.s. ≤ √q) = P(mean square ≤ q)).
    pub rms: BTreeMap<String, Summary>,
    /// Redraws per parameter caused by truncating normal draws at zero.
    pub redraws: BTreeMap<String, u64>,
    /// Samples whose band integrals used the adaptive-quadrature fallback.
    pub quadrature_fallbacks: u64,
    /// Samples whose modal analysis coupled a cluster of close modes
    /// (ε_g above [`crate::modal::cluster::COUPLING_ONSET`]): their ζ, and
    /// with the modal method their mean squares, are not eq. (14)'s decoupled ones.
    pub modal_coupled: u64,
    /// Samples used for quantiles (at most [`KEEP_CAP`]).
    pub quantile_samples: u64,
    /// ISO 2631-1 comfort of the point vibration total value (`ride_av`):
    /// the share of the kept samples in each reaction band and the verdict
    /// (empty before any sample is merged).
    #[serde(default)]
    pub comfort: BTreeMap<String, Comfort>,
    /// The convergence target's outcome (only with a `target`): met or not,
    /// at how many samples (= `samples`), the estimate and its standard error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<crate::convergence::TargetOutcome>,
    /// P(output > threshold) of each limit over every sample, with its Wilson
    /// 95 % interval and count (only with `limits`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub exceedance: BTreeMap<String, crate::convergence::Exceedance>,
    /// Why the run ended before the config's N (only then): the sample
    /// outside the supported range and the core's message; `samples` are the
    /// whole batches before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped: Option<Stopped>,
}

impl Accumulator {
    /// An empty accumulator for `spec`.
    pub fn new(spec: &RunSpec) -> Self {
        let keys: Vec<String> = outputs(spec.method).into_iter().map(|o| o.key).collect();
        let n = keys.len();
        Accumulator {
            keys,
            samples: spec.samples,
            n_batches: spec.n_batches(),
            next: 0,
            pending: BTreeMap::new(),
            moments: vec![Moments::default(); n],
            rms_moments: vec![Moments::default(); N_RESPONSES],
            // Reserved once: growing by doubling would copy every kept value again.
            kept: (0..n).map(|_| Vec::with_capacity((spec.samples as usize).min(KEEP_CAP))).collect(),
            redraws: [0; N_PARAMS],
            fallbacks: 0,
            coupled: 0,
            merged_samples: 0,
            cache: RefCell::default(),
            road_words: road_words(&spec.road),
            independent: spec.sampling == Scheme::Random,
            monitor: crate::convergence::Monitor::new(spec.method, spec.target.as_ref(), &spec.limits),
            stopped: None,
        }
    }

    /// Add a batch; it is merged once all earlier batches are in.
    /// A batch of the wrong shape, a duplicate or an out-of-range index is rejected.
    /// Once a target is met or a stop merged, later batches are accepted and
    /// discarded (the workers computing ahead of the stop may deliver a few).
    /// A stop is a batch of no samples naming a sample of its own batch, not
    /// the first (batch 0 fails instead: nothing would be kept).
    pub fn add(&mut self, batch: BatchResult) -> Result<()> {
        let n_out = self.keys.len();
        let start = batch.index * BATCH_SIZE;
        let full = BATCH_SIZE.min(self.samples as usize - start.min(self.samples as usize));
        let expected = match &batch.stopped {
            Some(s) if batch.index > 0 && (start as u64..(start + full) as u64).contains(&s.sample) => 0,
            Some(_) => usize::MAX,
            None => full,
        };
        let n_values = if keeps_values(batch.index) { batch.count * n_out } else { 0 };
        if batch.index >= self.n_batches
            || batch.count != expected
            || batch.values.len() != n_values
            || batch.moments.len() != n_out + N_RESPONSES
            || batch.moments.iter().any(|m| m.count() != batch.count as u64)
            || batch.exceedances.len() != self.monitor.n_limits()
        {
            return Err(Error::invalid("batch", batch.index, "does not belong to this run"));
        }
        if batch.index < self.next || self.pending.contains_key(&batch.index) {
            return Err(Error::invalid("batch", batch.index, "was already added"));
        }
        if self.monitor.met_after().is_some() || self.stopped.is_some() {
            return Ok(());
        }
        self.pending.insert(batch.index, batch);
        while let Some(b) = self.pending.remove(&self.next) {
            if let Some(s) = b.stopped {
                // `next` stays: the batches merged are those before the stop.
                self.stopped = Some(s);
                self.pending.clear();
                break;
            }
            self.merge(b);
            self.next += 1;
            if self.monitor.after_merge(self.next, self.merged_samples, &self.moments, &self.rms_moments, &self.kept) {
                self.pending.clear();
                break;
            }
        }
        Ok(())
    }

    fn merge(&mut self, b: BatchResult) {
        let n_out = self.keys.len();
        let (columns, rms) = b.moments.split_at(n_out);
        for (m, o) in self.moments.iter_mut().zip(columns).chain(self.rms_moments.iter_mut().zip(rms)) {
            m.merge(o);
        }
        self.monitor.add_exceedances(&b.exceedances);
        for (kept, column) in self.kept.iter_mut().zip(b.values.chunks_exact(b.count.max(1))) {
            let room = KEEP_CAP.saturating_sub(kept.len());
            kept.extend_from_slice(&column[..room.min(column.len())]);
        }
        for (t, r) in self.redraws.iter_mut().zip(b.redraws) {
            *t += r;
        }
        self.fallbacks += b.quadrature_fallbacks;
        self.coupled += b.modal_coupled;
        self.merged_samples += b.count as u64;
    }

    /// Samples merged so far.
    pub fn merged_samples(&self) -> u64 {
        self.merged_samples
    }

    /// True when every batch has been merged, the target was met, or the
    /// run stopped at a sample outside the supported range.
    pub fn is_complete(&self) -> bool {
        self.next == self.n_batches || self.monitor.met_after().is_some() || self.stopped.is_some()
    }

    /// True when the run ended (target met, or stopped) before batch `b`:
    /// batch `b` is then one the run never needed, and its failure none of the run's.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn ended_before(&self, b: usize) -> bool {
        self.is_complete() && self.next <= b
    }

    /// Why the run ended before its N at a sample outside the supported range (None otherwise).
    pub fn stopped(&self) -> Option<&Stopped> {
        self.stopped.as_ref()
    }

    /// The running mean and std of output `key` (an output or r.m.s. name)
    /// with their 95 % intervals after each merged batch (None for an unknown key).
    pub fn trace(&self, key: &str) -> Option<crate::convergence::Trace> {
        self.monitor.trace(key)
    }

    /// Output keys in column order.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// Kept samples of one output (sample order).
    pub fn kept(&self, key: &str) -> Option<&[f64]> {
        self.keys.iter().position(|k| k == key).map(|c| self.kept[c].as_slice())
    }

    /// Moments of one output.
    pub fn moments(&self, key: &str) -> Option<&Moments> {
        self.keys.iter().position(|k| k == key).map(|c| &self.moments[c])
    }

    /// Histogram of one output's kept samples with a fitted normal curve.
    /// The fitted normal uses the mean and standard deviation of all samples.
    pub fn histogram(&self, key: &str, bins: usize) -> Option<Histogram> {
        let c = self.column(key)?;
        Some(self.histogram_of(c, bins, Fresh::Now))
    }

    /// Summary of everything merged so far.
    pub fn summary(&self, seed: u64) -> RunSummary {
        self.summary_with(seed, Fresh::Now)
    }

    /// Bring output `key`'s quantiles and `bins`-bin histogram up to date with
    /// the samples merged so far. A page refreshes its outputs one at a time
    /// between frames while a run goes on, so that no single task works
    /// through every output's kept samples; [`Accumulator::progress_summary`]
    /// and [`Accumulator::progress_histogram`] then show what was refreshed,
    /// and [`Accumulator::summary`] after refreshing every output costs only
    /// the moments. Returns false for an unknown key.
    pub fn refresh(&self, key: &str, bins: usize) -> bool {
        let Some(c) = self.column(key) else { return false };
        self.quantiles(c, Fresh::Now);
        self.histogram_of(c, bins, Fresh::Now);
        if c == Quantity::MeanSquare.columns().start + Response::RideAvSq as usize {
            self.comfort(Fresh::Now);
        }
        true
    }

    /// [`Accumulator::summary`] for showing a run's progress: the moments of
    /// everything merged, the quantiles as last computed for each output
    /// (computed now only for an output that has none yet).
    /// `quantile_samples` is then the fewest samples any output's quantiles used.
    pub fn progress_summary(&self, seed: u64) -> RunSummary {
        self.summary_with(seed, Fresh::AsRefreshed)
    }

    /// [`Accumulator::histogram`] as last computed for these bins (computed now
    /// only when there is none yet); the normal curve uses the moments of
    /// everything merged.
    pub fn progress_histogram(&self, key: &str, bins: usize) -> Option<Histogram> {
        let c = self.column(key)?;
        Some(self.histogram_of(c, bins, Fresh::AsRefreshed))
    }

    fn column(&self, key: &str) -> Option<usize> {
        self.keys.iter().position(|k| k == key)
    }

    /// `s` with its standard errors removed unless the samples are independent.
    fn honest(&self, mut s: Summary) -> Summary {
        if !self.independent {
            s.se_mean = None;
            s.se_std = None;
        }
        s
    }

    fn summary_with(&self, seed: u64, fresh: Fresh) -> RunSummary {
        let mut quantile_samples = self.kept.first().map_or(0, |k| k.len() as u64);
        let outputs = self
            .keys
            .iter()
            .enumerate()
            .map(|(c, k)| {
                let (used, q) = self.quantiles(c, fresh);
                quantile_samples = quantile_samples.min(used as u64);
                (k.clone(), self.honest(Summary::with_quantiles(&self.moments[c], q)))
            })
            .collect();
        let start = Quantity::MeanSquare.columns().start;
        let rms = Response::ALL
            .iter()
            .enumerate()
            .map(|(r, resp)| {
                let (_, q) = self.quantiles(start + r, fresh);
                (
                    resp.info().key.to_string(),
                    self.honest(Summary::with_quantiles(&self.rms_moments[r], q.map(f64::sqrt))),
                )
            })
            .collect();
        RunSummary {
            samples: self.merged_samples,
            seed,
            outputs,
            rms,
            redraws: Param::ALL.iter().map(|p| (p.key().to_string(), self.redraws[p.index()])).collect(),
            quadrature_fallbacks: self.fallbacks,
            comfort: self.comfort(fresh).map(|c| ("ride_av".to_string(), c)).into_iter().collect(),
            modal_coupled: self.coupled,
            quantile_samples,
            target: self.monitor.outcome(),
            exceedance: self.monitor.exceedance(self.merged_samples, self.independent),
            stopped: self.stopped.clone(),
        }
    }

    /// Quantiles of output `c`'s kept samples and how many samples they used:
    /// recomputed only when the kept samples changed (or, `AsRefreshed`, only
    /// when there are none yet).
    fn quantiles(&self, c: usize, fresh: Fresh) -> (usize, [f64; 3]) {
        let len = self.kept[c].len();
        let mut cache = self.cache.borrow_mut();
        match cache.quantiles.get(&c) {
            Some(&(n, q)) if n == len || fresh == Fresh::AsRefreshed => (n, q),
            _ => {
                let q = Summary::quantiles(&self.kept[c]);
                cache.quantiles.insert(c, (len, q));
                (len, q)
            }
        }
    }

    /// The comfort shares of the kept a_v² samples, recomputed as the quantiles are.
    fn comfort(&self, fresh: Fresh) -> Option<Comfort> {
        let c = Quantity::MeanSquare.columns().start + Response::RideAvSq as usize;
        let kept = &self.kept[c];
        let mut cache = self.cache.borrow_mut();
        match &cache.comfort {
            Some((n, comfort)) if *n == kept.len() || fresh == Fresh::AsRefreshed => comfort.clone(),
            _ => {
                let comfort = Comfort::from_squares(kept, &self.road_words);
                cache.comfort = Some((kept.len(), comfort.clone()));
                comfort
            }
        }
    }

    fn histogram_of(&self, c: usize, bins: usize, fresh: Fresh) -> Histogram {
        let m = &self.moments[c];
        let kept = &self.kept[c];
        let mut cache = self.cache.borrow_mut();
        let (used, h) = match cache.histograms.get(&(c, bins)) {
            Some((len, h)) if *len == kept.len() || fresh == Fresh::AsRefreshed => (*len, h.clone()),
            _ => {
                let h = histogram(kept, bins);
                cache.histograms.insert((c, bins), (kept.len(), h.clone()));
                (kept.len(), h)
            }
        };
        h.with_normal_fit(used as u64, m.mean(), m.std())
    }

    /// Kept samples as CSV: a header of output keys, one row per sample.
    pub fn samples_csv(&self) -> String {
        let mut s = String::from("sample,");
        s.push_str(&self.keys.join(","));
        s.push('\n');
        let rows = self.kept.first().map_or(0, Vec::len);
        for i in 0..rows {
            s.push_str(&i.to_string());
            for c in &self.kept {
                s.push(',');
                s.push_str(&format!("{:e}", c[i]));
            }
            s.push('\n');
        }
        s
    }
}
