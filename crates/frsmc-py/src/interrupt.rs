//! Ctrl-C during a GIL-released run. Python runs its signal handlers only on the main thread
//! and only when asked (`PyErr_CheckSignals`), so the binding asks on the core's behalf: a
//! single run polls from the calling thread through the core's interrupt hook (every
//! `frsmc_core::POLL_STEPS` steps); a batch runs on a scoped thread while the calling thread
//! watches for signals and raises the flag the rayon workers poll. Either way a signal seen
//! during the run, or still pending when it ends (a run that diverged after Ctrl-C), is raised
//! as Python's `KeyboardInterrupt` instead of the run's own result.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use frsmc_core::RunContext;
use pyo3::prelude::*;

/// How often the watching thread of a batch looks for signals.
const WATCH_PERIOD: Duration = Duration::from_millis(20);

/// Whether the calling thread is Python's main thread, the only one signals are delivered to.
/// (Polling from another thread would take the GIL for nothing, in contention with the
/// threads that hold it.)
fn on_main_thread(py: Python<'_>) -> bool {
    let check = || -> PyResult<bool> {
        let threading = py.import("threading")?;
        let main = threading.call_method0("main_thread")?;
        let current = threading.call_method0("current_thread")?;
        Ok(main.is(&current))
    };
    check().unwrap_or(false)
}

/// The pending signal's exception, if a handler raised one.
fn pending(py: Python<'_>, slot: &Mutex<Option<PyErr>>) -> PyResult<()> {
    if let Some(e) = slot.lock().ok().and_then(|mut g| g.take()) {
        return Err(e);
    }
    py.check_signals()
}

/// Runs `f` with the GIL released, polling for signals from this thread through the hook.
/// The outer error is the signal's exception; the inner result is the run's.
pub(crate) fn run_polling<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&RunContext<'_>) -> frsmc_core::Result<T> + Send,
) -> PyResult<frsmc_core::Result<T>> {
    let slot: Mutex<Option<PyErr>> = Mutex::new(None);
    let hook = || -> bool {
        Python::attach(|py| match py.check_signals() {
            Ok(()) => false,
            Err(e) => {
                if let Ok(mut g) = slot.lock() {
                    *g = Some(e);
                }
                true
            }
        })
    };
    let main = on_main_thread(py);
    let out = py.detach(|| {
        let ctx = RunContext { interrupt: if main { Some(&hook) } else { None } };
        f(&ctx)
    });
    pending(py, &slot)?;
    Ok(out)
}

/// Runs `f` (a batch) with the GIL released on a scoped thread while this thread watches for
/// signals and, on one, raises the flag every run polls.
pub(crate) fn run_watched<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&RunContext<'_>) -> frsmc_core::Result<T> + Send,
) -> PyResult<frsmc_core::Result<T>> {
    if !on_main_thread(py) {
        return Ok(py.detach(|| f(&RunContext::default())));
    }
    let stop = AtomicBool::new(false);
    let slot: Mutex<Option<PyErr>> = Mutex::new(None);
    let out = py.detach(|| {
        let flag = || stop.load(Ordering::Relaxed);
        let watcher = std::thread::current();
        std::thread::scope(|s| {
            let worker = s.spawn(|| {
                let out = f(&RunContext { interrupt: Some(&flag) });
                watcher.unpark();
                out
            });
            while !worker.is_finished() {
                std::thread::park_timeout(WATCH_PERIOD);
                if stop.load(Ordering::Relaxed) {
                    continue;
                }
                let signal = Python::attach(|py| py.check_signals().err());
                if let Some(e) = signal {
                    if let Ok(mut g) = slot.lock() {
                        *g = Some(e);
                    }
                    stop.store(true, Ordering::Relaxed);
                }
            }
            worker.join()
        })
    });
    pending(py, &slot)?;
    match out {
        Ok(r) => Ok(r),
        Err(_) => Err(pyo3::exceptions::PyRuntimeError::new_err("internal: the batch thread panicked")),
    }
}
