//! The replay of a recorded run through a controller file (`frsmc_sil::replay`, the law
//! crate's runtime): the records in, per channel the samples and how the commands compare
//! out. `frsmc.sil.replay` reads the run's files and names the channels.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::config_error;

fn slice<'a, T: numpy::Element>(py: Python<'_>, a: &'a PyReadonlyArray1<'_, T>, field: &str) -> PyResult<&'a [T]> {
    a.as_slice().map_err(|_| config_error(py, &format!("{field}: not a contiguous array"), field))
}

fn slice2<'a, T: numpy::Element>(py: Python<'_>, a: &'a PyReadonlyArray2<'_, T>, field: &str) -> PyResult<&'a [T]> {
    a.as_slice().map_err(|_| config_error(py, &format!("{field}: not a C-contiguous array"), field))
}

/// One channel's records: its reference and command (N,), and with an estimator its
/// readings (m, N) and their arrived flags (m, N).
type Channel<'py> = (
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    Option<PyReadonlyArray2<'py, f64>>,
    Option<PyReadonlyArray2<'py, bool>>,
);

/// Steps the controller file `controller` on a run's records at every integration step:
/// `t` (N,), the absolute states `x` (n, N), the plant's command count, the integration steps per sample, and per channel in the file's order `(y_ref, u,
/// measurements, measured)`. Returns per channel ``samples``, ``identical``,
/// ``first_difference`` (a sample number or None) and ``max_difference``.
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::needless_pass_by_value)]
fn replay_controller<'py>(
    py: Python<'py>,
    controller: &[u8],
    t: PyReadonlyArray1<'py, f64>,
    x: PyReadonlyArray2<'py, f64>,
    n_commands: usize,
    steps_per_sample: usize,
    channels: Vec<Channel<'py>>,
) -> PyResult<Bound<'py, PyList>> {
    let mut recorded = Vec::with_capacity(channels.len());
    for (j, (y_ref, u, m, a)) in channels.iter().enumerate() {
        let measurements = match (m, a) {
            (Some(m), Some(a)) => Some((
                slice2(py, m, &format!("channels[{j}].measurements"))?,
                slice2(py, a, &format!("channels[{j}].measured"))?,
            )),
            _ => None,
        };
        recorded.push(frsmc_sil::replay::RecordedChannel {
            y_ref: slice(py, y_ref, &format!("channels[{j}].y_ref"))?,
            u: slice(py, u, &format!("channels[{j}].u"))?,
            measurements,
        });
    }
    let rec = frsmc_sil::replay::Recording {
        t: slice(py, &t, "t")?,
        x: slice2(py, &x, "x")?,
        n_states: x.shape()[0],
        n_commands,
        steps_per_sample,
        channels: recorded,
    };
    let out = py.detach(|| frsmc_sil::replay::replay(controller, &rec)).map_err(|e| {
        // "field: reason" names the field; the controller's own reasons name the file
        let field = e.split_once(": ").map_or("controller", |(f, _)| if f.contains(' ') { "controller" } else { f });
        config_error(py, &e, field)
    })?;
    let list = PyList::empty(py);
    for c in out {
        let d = PyDict::new(py);
        d.set_item("samples", c.samples)?;
        d.set_item("identical", c.identical())?;
        d.set_item("first_difference", c.first_difference)?;
        d.set_item("max_difference", c.max_difference)?;
        list.append(d)?;
    }
    Ok(list)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(replay_controller, m)?)
}
