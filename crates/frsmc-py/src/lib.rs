//! The native module `frsmc._frsmc`: a thin layer over frsmc-core. Python values are turned
//! into owned core configurations first (serde, with the path of any bad field), the GIL is
//! released around every run, and core errors become the exception classes of `frsmc.errors`
//! in one place ([`errors`]).

use frsmc_core::{FuzzyTuner, Metrics, RunOutput, SimConfig, TunerConfig};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::de::DeserializeOwned;

mod errors;
mod vehicle;

use errors::{config_error, core_error};

/// Deserialises a plain Python structure (dicts, lists, floats) into a core type, naming the
/// path of the first bad field and, when the deserialiser's message does not show it (Python's
/// "can't convert negative int to unsigned"), the value found there.
fn from_py<T: DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let mut de = pythonize::Depythonizer::from_object(obj);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." { what.to_string() } else { format!("{what}.{path}") };
        let mut message = format!("{field}: {}", e.inner());
        if let Some(value) = value_at(obj, e.path()) {
            if !message.contains(&value) {
                message.push_str(&format!(", got {value}"));
            }
        }
        config_error(obj.py(), &message, &field)
    })
}

/// The short `repr` of the value at `path` inside `obj`, if it can be reached.
fn value_at(obj: &Bound<'_, PyAny>, path: &serde_path_to_error::Path) -> Option<String> {
    use serde_path_to_error::Segment;
    let mut cur = obj.clone();
    for seg in path {
        cur = match seg {
            Segment::Seq { index } => cur.get_item(*index).ok()?,
            Segment::Map { key } => cur.get_item(key.as_str()).ok()?,
            Segment::Enum { .. } | Segment::Unknown => return None,
        };
    }
    let repr = cur.repr().ok()?.to_string();
    (repr.chars().count() <= 80).then_some(repr)
}

fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in Metrics::NAMES.iter().zip(m.values()) {
        d.set_item(name, value)?;
    }
    Ok(d)
}

fn output_dict<'py>(py: Python<'py>, out: RunOutput) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("metrics", metrics_dict(py, &out.metrics)?)?;
    d.set_item("steps", out.steps)?;
    if let Some(tr) = out.trajectory {
        let len = tr.t.len();
        let x = Array2::from_shape_vec((tr.n, len), tr.x)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: state buffer shape: {e}")))?;
        d.set_item("t", tr.t.into_pyarray(py))?;
        d.set_item("x", x.into_pyarray(py))?;
        d.set_item("y", tr.y.into_pyarray(py))?;
        d.set_item("y_ref", tr.y_ref.into_pyarray(py))?;
        d.set_item("u", tr.u.into_pyarray(py))?;
        d.set_item("u_nominal", tr.u_nominal.into_pyarray(py))?;
        d.set_item("u_switch", tr.u_switch.into_pyarray(py))?;
        d.set_item("sigma", tr.sigma.into_pyarray(py))?;
        d.set_item("k", tr.k.into_pyarray(py))?;
    }
    Ok(d)
}

/// Checks a configuration without running it; returns the run's sizes.
#[pyfunction]
fn validate<'py>(py: Python<'py>, config: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let cfg: SimConfig = from_py(config, "config")?;
    let plan = cfg.validate().map_err(|e| core_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("n", plan.n)?;
    d.set_item("steps", plan.steps)?;
    d.set_item("steps_per_sample", plan.steps_per_sample)?;
    d.set_item("samples", plan.samples)?;
    Ok(d)
}

/// Runs one configuration with the GIL released; returns a dict of arrays and metrics.
#[pyfunction]
fn simulate<'py>(py: Python<'py>, config: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let cfg: SimConfig = from_py(config, "config")?;
    let out = py.detach(|| frsmc_core::simulate(&cfg)).map_err(|e| core_error(py, &e))?;
    output_dict(py, out)
}

/// Runs many configurations in parallel with the GIL released. Returns one entry per
/// configuration: the result dict, or the exception instance of a run that failed.
/// A configuration that cannot be read at all raises before anything runs.
#[pyfunction]
#[pyo3(signature = (configs, workers=None))]
fn simulate_batch<'py>(
    py: Python<'py>,
    configs: &Bound<'py, PyList>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let mut cfgs: Vec<SimConfig> = Vec::with_capacity(configs.len());
    for (i, c) in configs.iter().enumerate() {
        cfgs.push(from_py(&c, &format!("configs[{i}]"))?);
    }
    let results = py.detach(|| frsmc_core::run_batch(&cfgs, workers)).map_err(|e| core_error(py, &e))?;
    let out = PyList::empty(py);
    for r in results {
        match r {
            Ok(o) => out.append(output_dict(py, o)?)?,
            Err(e) => out.append(core_error(py, &e).value(py))?,
        }
    }
    Ok(out)
}

/// The paper's tuner configuration (Table 2, notes section 4) as a plain dict.
#[pyfunction]
fn default_tuner_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    pythonize::pythonize(py, &TunerConfig::default())
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: {e}")))
}

/// Metric names, in the core's order.
#[pyfunction]
fn metric_names() -> Vec<&'static str> {
    Metrics::NAMES.to_vec()
}

/// A validated fuzzy tuner (eqs. 14-16).
#[pyclass(frozen, module = "frsmc._frsmc", name = "NativeTuner")]
struct PyTuner {
    inner: FuzzyTuner,
}

#[pymethods]
impl PyTuner {
    #[new]
    fn new(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let cfg: TunerConfig = from_py(config, "tuner")?;
        let inner = FuzzyTuner::new(&cfg).map_err(|e| core_error(py, &e))?;
        Ok(PyTuner { inner })
    }

    /// Normalised DK for normalised inputs; 1-D arrays of one length.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        g: PyReadonlyArray1<'py, f64>,
        dg: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if g.len() != dg.len() {
            return Err(config_error(
                py,
                &format!("dg: expected length {} (as g), got length {}", g.len(), dg.len()),
                "dg",
            ));
        }
        let g = g.as_array().to_vec();
        let dg = dg.as_array().to_vec();
        let tuner = self.inner;
        let out: Vec<f64> = py.detach(|| g.iter().zip(&dg).map(|(a, b)| tuner.evaluate(*a, *b)).collect());
        Ok(out.into_pyarray(py))
    }

    /// delta k (physical units) from |sigma| and delta|sigma|.
    fn delta_k(&self, abs_sigma: f64, delta_abs_sigma: f64) -> f64 {
        self.inner.delta_k(abs_sigma, delta_abs_sigma)
    }
}

#[pymodule]
fn _frsmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(default_tuner_config, m)?)?;
    m.add_function(wrap_pyfunction!(metric_names, m)?)?;
    m.add_class::<PyTuner>()?;
    vehicle::register(m)?;
    m.add("MAX_ORDER", frsmc_core::MAX_ORDER)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
