//! The native thread loop shared by the Sobol batches, the Sobol outputs and
//! the interval points (not built for wasm32, where the page's workers do
//! this).

use crate::error::{Error, Result};

/// `f(0) … f(n − 1)` on `threads` native threads, handed out in order as
/// threads free up: the results in index order, or the error of the lowest
/// index that failed (whatever the thread timing).
pub(super) fn map_on_threads<T: Send>(
    n: usize,
    threads: usize,
    what: &str,
    f: impl Fn(usize) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let done = std::sync::Mutex::new((0..n).map(|_| None).collect::<Vec<Option<Result<T>>>>());
    std::thread::scope(|sc| {
        for _ in 0..threads.clamp(1, 256) {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let r = f(i);
                if let Ok(mut d) = done.lock() {
                    d[i] = Some(r);
                }
            });
        }
    });
    let done = done.into_inner().map_err(|_| Error::internal(what, "a worker thread panicked"))?;
    done.into_iter().map(|r| r.unwrap_or_else(|| Err(Error::internal(what, "a result is missing")))).collect()
}
