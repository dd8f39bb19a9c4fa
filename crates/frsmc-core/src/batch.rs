//! Many independent runs in parallel. Each run is computed by the same sequential code on one
//! thread, so its numbers are bit-identical whatever the thread count.

use rayon::prelude::*;

use crate::config::{SimConfig, SystemConfig};
use crate::error::{Error, Result};
use crate::sim::{simulate_system, simulate_with, RunContext, RunOutput};

/// Runs every configuration, on `workers` threads (`None`: one per core). The outer error is a
/// bad worker count; each run has its own result, so a diverging run does not stop the others.
pub fn run_batch(configs: &[SimConfig], workers: Option<usize>) -> Result<Vec<Result<RunOutput>>> {
    run_batch_with(configs, workers, &RunContext::default())
}

/// As [`run_batch`], with an interrupt hook shared by every run: once it returns `true`, the
/// running runs stop within [`crate::POLL_STEPS`] steps and the others end at their first.
pub fn run_batch_with(
    configs: &[SimConfig],
    workers: Option<usize>,
    ctx: &RunContext<'_>,
) -> Result<Vec<Result<RunOutput>>> {
    run_each(configs, workers, ctx, simulate_with)
}

/// As [`run_batch_with`] for the general form ([`SystemConfig`]: any plant, vehicles
/// included, with one or more channels).
pub fn run_system_batch_with(
    configs: &[SystemConfig],
    workers: Option<usize>,
    ctx: &RunContext<'_>,
) -> Result<Vec<Result<RunOutput>>> {
    run_each(configs, workers, ctx, simulate_system)
}

/// `f` of every item, in order, on `workers` threads (`None`: one per core): the
/// bindings' check of a batch's configurations (`prepare_batch`), which would otherwise be the
/// serial part of a parallel batch. The outer error is a bad worker count.
pub fn map_each<T: Send, R: Send>(
    items: &mut [T],
    workers: Option<usize>,
    f: impl Fn(&mut T) -> R + Sync,
) -> Result<Vec<R>> {
    let pool = pool(workers, items.len())?;
    Ok(pool.install(|| items.par_iter_mut().map(&f).collect()))
}

/// A pool of `workers` threads, never more than `items` (`None`: one per core).
fn pool(workers: Option<usize>, items: usize) -> Result<rayon::ThreadPool> {
    if workers == Some(0) {
        return Err(Error::invalid("workers", 0, "must be >= 1"));
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(w) = workers {
        // More threads than runs would do nothing but cost their start-up (a huge count would
        // take minutes to spawn); every run's numbers are the same on any thread.
        builder = builder.num_threads(w.min(items.max(1)));
    }
    builder.build().map_err(|e| {
        Error::invalid("workers", format!("{workers:?}"), &format!("could not start the thread pool: {e}"))
    })
}

/// Runs `run` on every item on `workers` threads (`None`: one per core), for callers holding
/// runs of mixed forms.
pub fn run_each<T: Sync>(
    items: &[T],
    workers: Option<usize>,
    ctx: &RunContext<'_>,
    run: impl Fn(&T, &RunContext<'_>) -> Result<RunOutput> + Sync,
) -> Result<Vec<Result<RunOutput>>> {
    let pool = pool(workers, items.len())?;
    Ok(pool.install(|| items.par_iter().map(|c| run(c, ctx)).collect()))
}
