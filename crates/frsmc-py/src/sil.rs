//! Software-in-the-loop (docs/deploy.md): a run whose FRSMC channels' law runs in a controller
//! process over UDP (`frsmc_sil::run`), and the controller process's own loop, so that the
//! wheel is a controller process too (`python -m frsmc.sil`, the default controller).

use std::ffi::OsString;
use std::time::Duration;

use frsmc_core::model::link::Degradation;
use frsmc_core::SystemConfig;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{config_error, core_error};
use crate::{from_py, interrupt, output_dict};

fn seconds(py: Python<'_>, field: &str, s: f64) -> PyResult<Duration> {
    match Duration::try_from_secs_f64(s) {
        Ok(d) if s > 0.0 => Ok(d),
        _ => Err(config_error(py, &format!("{field}: must be a finite number of seconds > 0, got {s}"), field)),
    }
}

/// Runs a general-form vehicle configuration with its law in the controller process
/// `controller` (a command line; `--controller FILE --parent ADDR` appended), lossless and in
/// lock-step or with `latency` samples and a `loss` probability (seeded by `seed`), and the
/// same configuration in process. Returns ``result`` and ``in_process`` (run dicts),
/// ``identical`` and per channel ``samples``, ``lost``, ``missed`` and ``held`` (the samples
/// numbers that held the last command).
#[pyfunction]
#[pyo3(signature = (config, controller, latency=0, loss=0.0, seed=0, timeout=2.0, startup=60.0))]
#[allow(clippy::too_many_arguments)]
fn sil_run<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    controller: Vec<String>,
    latency: usize,
    loss: f64,
    seed: u64,
    timeout: f64,
    startup: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg: SystemConfig = from_py(config, "")?;
    let opts = frsmc_sil::SilOptions {
        controller: controller.into_iter().map(OsString::from).collect(),
        degradation: Degradation { latency, loss, seed },
        timeout: seconds(py, "timeout", timeout)?,
        startup: seconds(py, "startup", startup)?,
        compare: true,
    };
    let out = interrupt::run_polling(py, |ctx| frsmc_sil::run(&cfg, ctx, &opts))?.map_err(|e| core_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("identical", out.identical)?;
    d.set_item("samples", &out.report.samples)?;
    d.set_item("lost", &out.report.lost)?;
    d.set_item("missed", &out.report.missed)?;
    d.set_item("held", &out.report.held)?;
    d.set_item("result", output_dict(py, out.output)?)?;
    if let Some(b) = out.in_process {
        d.set_item("in_process", output_dict(py, b)?)?;
    }
    Ok(d)
}

/// The controller process's loop (`frsmc-sil-controller`'s, with its arguments), with the
/// GIL released; returns why it ended (``stopped``, ``idle``, ``parent gone``).
#[pyfunction]
fn sil_serve(py: Python<'_>, args: Vec<String>) -> PyResult<&'static str> {
    let opts = frsmc_sil::serve::parse_args(&args).map_err(|e| config_error(py, &e, "args"))?;
    let ended = py.detach(|| frsmc_sil::serve::serve(&opts));
    match ended {
        Ok((e, _)) => Ok(match e {
            frsmc_sil::serve::Ended::Stopped => "stopped",
            frsmc_sil::serve::Ended::Idle => "idle",
            frsmc_sil::serve::Ended::ParentGone => "parent gone",
            frsmc_sil::serve::Ended::ExitAfter => "exit after",
        }),
        Err(e) => Err(config_error(py, &e, "controller")),
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sil_run, m)?)?;
    m.add_function(wrap_pyfunction!(sil_serve, m)?)
}
