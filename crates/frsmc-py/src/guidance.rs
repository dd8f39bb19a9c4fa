//! The native guidance of a mission (`frsmc._frsmc.NativeGuidance`): the core's
//! [`Guidance`], checked once from the mission's configuration, stepped sample by sample from
//! Python (for studies and tests of the guidance alone), and its metrics as a dict.

use frsmc_core::guidance::{Guidance, GuidanceConfig, GuidedOutput, LegMetrics, MissionMetrics};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::core_error;
use crate::{check_depth, from_py};

#[pyclass(module = "frsmc._frsmc", name = "NativeGuidance")]
pub(crate) struct PyGuidance {
    inner: Guidance,
}

fn leg_dict<'py>(py: Python<'py>, m: &LegMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("started", m.started)?;
    d.set_item("duration", m.duration)?;
    d.set_item("time_to_acquire", m.time_to_acquire)?;
    d.set_item("completed", m.completed)?;
    d.set_item("progress", m.progress)?;
    d.set_item("samples", m.samples)?;
    d.set_item("cross_track_max", m.cross_track_max)?;
    d.set_item("cross_track_rms", m.cross_track_rms())?;
    d.set_item("vertical_max", m.vertical_max)?;
    d.set_item("vertical_rms", m.vertical_rms())?;
    Ok(d)
}

/// A mission's metrics as a dict: `legs` (one dict a leg) and the totals.
pub(crate) fn metrics_dict<'py>(py: Python<'py>, m: &MissionMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let legs = PyList::empty(py);
    for l in &m.legs {
        legs.append(leg_dict(py, l)?)?;
    }
    d.set_item("legs", legs)?;
    d.set_item("legs_completed", m.legs_completed)?;
    d.set_item("cross_track_max", m.cross_track_max)?;
    d.set_item("cross_track_rms", m.cross_track_rms)?;
    d.set_item("vertical_max", m.vertical_max)?;
    d.set_item("vertical_rms", m.vertical_rms)?;
    Ok(d)
}

/// The mission columns of a batch: per run (`None`: a failed run, NaN and ""), the pooled
/// cross-track and vertical RMS and max (every leg's samples from `metrics_from` along it),
/// the legs completed, the status and its time (the completion time of a completed mission).
/// `None` when no run flew a mission.
pub(crate) fn batch_columns<'py>(
    py: Python<'py>,
    runs: &[Option<&GuidedOutput>],
) -> PyResult<Option<Bound<'py, PyDict>>> {
    if runs.iter().all(Option::is_none) {
        return Ok(None);
    }
    let d = PyDict::new(py);
    let column =
        |f: &dyn Fn(&GuidedOutput) -> f64| -> Vec<f64> { runs.iter().map(|r| r.map_or(f64::NAN, f)).collect() };
    #[allow(clippy::cast_precision_loss)]
    let columns: [(&str, Vec<f64>); 6] = [
        ("cross_track_rms", column(&|g| g.metrics.cross_track_rms)),
        ("cross_track_max", column(&|g| g.metrics.cross_track_max)),
        ("vertical_rms", column(&|g| g.metrics.vertical_rms)),
        ("vertical_max", column(&|g| g.metrics.vertical_max)),
        ("legs_completed", column(&|g| g.metrics.legs_completed as f64)),
        ("status_time", column(&|g| g.status_time)),
    ];
    for (name, values) in columns {
        d.set_item(name, values.into_pyarray(py))?;
    }
    let status: Vec<&str> = runs.iter().map(|r| r.map_or("", |g| g.status.name())).collect();
    d.set_item("status", status)?;
    Ok(Some(d))
}

/// A guided run's guidance output: the record's series as arrays, the metrics, the status.
pub(crate) fn output_dict(py: Python<'_>, g: GuidedOutput) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let r = g.record;
    for (name, series) in [
        ("psi_d", r.psi_d),
        ("z_d", r.z_d),
        ("along", r.along),
        ("cross", r.cross),
        ("vertical", r.vertical),
        ("leg", r.leg),
        ("estimate", r.estimate),
        ("rpm", r.rpm),
        ("crab", r.crab),
    ] {
        d.set_item(name, series.into_pyarray(py))?;
    }
    d.set_item("metrics", metrics_dict(py, &g.metrics)?)?;
    d.set_item("status", g.status.name())?;
    d.set_item("status_time", g.status_time)?;
    d.set_item("crab_source", g.crab_source.name())?;
    Ok(d)
}

#[pymethods]
impl PyGuidance {
    #[new]
    fn new(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        check_depth(config, "")?;
        let cfg: GuidanceConfig = from_py(config, "")?;
        let inner = Guidance::new(&cfg).map_err(|e| core_error(py, &e))?;
        Ok(PyGuidance { inner })
    }

    /// The legs: one dict each (start, end, azimuth, length, depth, rpm).
    fn legs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for l in self.inner.legs() {
            let d = PyDict::new(py);
            d.set_item("start", l.start.to_vec())?;
            d.set_item("end", l.end.to_vec())?;
            d.set_item("azimuth", l.azimuth)?;
            d.set_item("length", l.length)?;
            d.set_item("depth", l.depth.to_vec())?;
            d.set_item("rpm", l.rpm)?;
            out.append(d)?;
        }
        Ok(out)
    }

    #[getter]
    fn acquire_band(&self) -> f64 {
        self.inner.acquire_band()
    }

    fn start(&mut self, t0: f64, psi: f64, depth: f64) {
        self.inner.start(t0, psi, depth);
    }

    /// The crab angle (rad) the next update reads: atan2(v, u) over the ground, as a
    /// bottom-locked DVL measures it (only the DVL-fed ALOS reads it).
    fn measure_crab(&mut self, beta: f64) {
        self.inner.measure_crab(beta);
    }

    /// One sample: (psi_d, r_d, psi_los, z_d, rpm, along, cross, vertical, leg, estimate,
    /// status).
    #[allow(clippy::type_complexity)]
    fn update(
        &mut self,
        t: f64,
        north: f64,
        east: f64,
        depth: f64,
        h: f64,
    ) -> (f64, f64, f64, f64, f64, f64, f64, f64, usize, f64, &'static str) {
        let o = self.inner.update(t, north, east, depth, h);
        let e = o.errors;
        (o.psi_d, o.r_d, o.psi_los, o.z_d, o.rpm, e.along, e.cross, e.vertical, o.leg, o.estimate, o.status.name())
    }

    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.inner.metrics())
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGuidance>()
}
