//! The vehicle half of `frsmc._frsmc`: the REMUS 100 and NPS AUV II derivatives (one state, or
//! many at once) and layouts, and the vehicle runs (open loop, the zigzag, the baseline
//! autopilot's flight) as runs of the core's one stepper, the GIL released around every loop.

use frsmc_core::autopilot::{BaselineConfig, BASELINE_SIGNALS};
use frsmc_core::config::{BaselineLaw, SystemChannel};
use frsmc_core::vehicle::{
    check_run_length, nps_auv2, NpsAuv2, NpsAuv2Config, Remus100, Vehicle, VehicleConfig, COMMANDS, COMMAND_NAMES,
    STATES, STATE_NAMES,
};
use frsmc_core::Dynamics;
use frsmc_core::{run_each, simulate_system, Error, RecordFields, RunContext, RunOutput, SystemConfig, Trajectory};
use nalgebra::SVector;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{config_error, core_error};
use crate::{from_py, interrupt, workers_arg};

fn internal(e: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(format!("internal: {e}"))
}

fn vector<const N: usize>(py: Python<'_>, a: &PyReadonlyArray1<'_, f64>, field: &str) -> PyResult<SVector<f64, N>> {
    let view = a.as_array();
    if view.len() != N {
        return Err(config_error(py, &format!("{field}: expected shape ({N},), got ({},)", view.len()), field));
    }
    Ok(SVector::<f64, N>::from_iterator(view.iter().copied()))
}

/// A validated vehicle (REMUS 100 by default); parameter errors name the field as given.
#[pyclass(frozen, module = "frsmc._frsmc", name = "NativeVehicle")]
struct PyVehicle {
    inner: Remus100,
}

#[pymethods]
impl PyVehicle {
    #[new]
    fn new(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        // Named as the caller wrote them, `Remus100(mass=...)`: the bare field.
        let cfg: VehicleConfig = from_py(config, "")?;
        let inner = Remus100::with_prefix(&cfg, "").map_err(|e| core_error(py, &e))?;
        Ok(PyVehicle { inner })
    }

    /// The state derivative (15,) at one state (15,) and command (3,).
    fn deriv<'py>(
        &self,
        py: Python<'py>,
        state: PyReadonlyArray1<'py, f64>,
        command: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        deriv_one(py, &self.inner, &state, &command)
    }

    /// Derivatives (N, 15) at N states (N, 15) and commands (N, 3).
    fn deriv_many<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        commands: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        deriv_many(py, &self.inner, &states, &commands)
    }

    /// Why `state` lies outside the model's domain (pitch at +-90 deg, a non-finite entry), or None.
    fn domain_error(&self, py: Python<'_>, state: PyReadonlyArray1<'_, f64>) -> PyResult<Option<String>> {
        domain_error(py, &self.inner, &state)
    }

    /// The full configuration (defaults filled in) as a dict.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        pythonize::pythonize(py, self.inner.config()).map_err(internal)
    }

    /// The derived constants: mass, inertia, added_mass, M, M_inv, M_rb, damping, omega_roll,
    /// omega_pitch, weight, buoyancy, hull_area, cd_0, cl_alpha, cd_2d, limits.
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.derived();
        let out = PyDict::new(py);
        let mat = |m: &nalgebra::Matrix6<f64>| -> Vec<Vec<f64>> {
            (0..6).map(|i| (0..6).map(|j| m[(i, j)]).collect()).collect()
        };
        out.set_item("mass", d.mass)?;
        out.set_item("inertia", d.inertia.to_vec())?;
        out.set_item("added_mass", d.added_mass.as_slice().to_vec())?;
        out.set_item("M", mat(&d.m_total))?;
        out.set_item("M_inv", mat(&d.m_inv))?;
        out.set_item("M_rb", mat(&d.m_rb))?;
        out.set_item("damping", d.damping.as_slice().to_vec())?;
        out.set_item("omega_roll", d.omega_roll)?;
        out.set_item("omega_pitch", d.omega_pitch)?;
        out.set_item("weight", d.weight)?;
        out.set_item("buoyancy", d.buoyancy)?;
        out.set_item("hull_area", d.hull_area)?;
        out.set_item("cd_0", d.cd_0)?;
        out.set_item("cl_alpha", d.cl_alpha)?;
        out.set_item("cd_2d", d.cd_2d)?;
        out.set_item("x_rudder", d.x_rudder)?;
        out.set_item("x_stern", d.x_stern)?;
        out.set_item("limits", self.inner.limits().to_vec())?;
        Ok(out)
    }
}

/// The derivative of any vehicle at one state and command, shapes checked.
fn deriv_one<'py, V: Dynamics<N, M>, const N: usize, const M: usize>(
    py: Python<'py>,
    vehicle: &V,
    state: &PyReadonlyArray1<'py, f64>,
    command: &PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = vector::<N>(py, state, "state")?;
    let u = vector::<M>(py, command, "command")?;
    Ok(vehicle.deriv(0.0, &x, &u).as_slice().to_vec().into_pyarray(py))
}

/// Derivatives (K, N) of any vehicle at K states (K, N) and commands (K, M), the GIL released.
fn deriv_many<'py, V: Dynamics<N, M>, const N: usize, const M: usize>(
    py: Python<'py>,
    vehicle: &V,
    states: &PyReadonlyArray2<'py, f64>,
    commands: &PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (s, c) = (states.shape(), commands.shape());
    if s[1] != N {
        return Err(config_error(py, &format!("states: expected shape (N, {N}), got {s:?}"), "states"));
    }
    if c[1] != M || c[0] != s[0] {
        return Err(config_error(py, &format!("commands: expected shape ({}, {M}), got {c:?}", s[0]), "commands"));
    }
    let xs = states.as_array().to_owned();
    let us = commands.as_array().to_owned();
    let n = s[0];
    let out: Vec<f64> = py.detach(|| {
        let mut out = Vec::with_capacity(n * N);
        for k in 0..n {
            let x = SVector::<f64, N>::from_iterator(xs.row(k).iter().copied());
            let u = SVector::<f64, M>::from_iterator(us.row(k).iter().copied());
            out.extend_from_slice(vehicle.deriv(0.0, &x, &u).as_slice());
        }
        out
    });
    Ok(Array2::from_shape_vec((n, N), out).map_err(internal)?.into_pyarray(py))
}

/// Why `state` lies outside any vehicle's domain, or None.
fn domain_error<V: Dynamics<N, M>, const N: usize, const M: usize>(
    py: Python<'_>,
    vehicle: &V,
    state: &PyReadonlyArray1<'_, f64>,
) -> PyResult<Option<String>> {
    Ok(vehicle.domain_error(&vector::<N>(py, state, "state")?))
}

/// A validated NPS AUV II; errors name the field as given.
#[pyclass(frozen, module = "frsmc._frsmc", name = "NativeNpsAuv2")]
struct PyNpsAuv2 {
    inner: NpsAuv2,
}

#[pymethods]
impl PyNpsAuv2 {
    #[new]
    fn new(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let cfg: NpsAuv2Config = from_py(config, "vehicle")?;
        let inner = NpsAuv2::with_prefix(&cfg, "").map_err(|e| core_error(py, &e))?;
        Ok(PyNpsAuv2 { inner })
    }

    /// The state derivative (17,) at one state (17,) and command (5,).
    fn deriv<'py>(
        &self,
        py: Python<'py>,
        state: PyReadonlyArray1<'py, f64>,
        command: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        deriv_one(py, &self.inner, &state, &command)
    }

    /// Derivatives (N, 17) at N states (N, 17) and commands (N, 5).
    fn deriv_many<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        commands: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        deriv_many(py, &self.inner, &states, &commands)
    }

    /// Why `state` lies outside the model's domain (pitch at +-90 deg, a non-finite entry, the
    /// propeller model's Ct + 1 < 0), or None.
    fn domain_error(&self, py: Python<'_>, state: PyReadonlyArray1<'_, f64>) -> PyResult<Option<String>> {
        domain_error(py, &self.inner, &state)
    }

    /// The full configuration (defaults filled in) as a dict.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        pythonize::pythonize(py, self.inner.config()).map_err(internal)
    }

    /// The derived constants: mass, M, limits.
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        let m = self.inner.mass_matrix();
        let rows: Vec<Vec<f64>> = (0..6).map(|i| (0..6).map(|j| m[(i, j)]).collect()).collect();
        out.set_item("mass", self.inner.mass())?;
        out.set_item("M", rows)?;
        out.set_item("limits", self.inner.limits().to_vec())?;
        Ok(out)
    }
}

/// The NPS AUV II parameters (the core's defaults) as a plain dict.
#[pyfunction]
fn default_nps_auv2_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    pythonize::pythonize(py, &NpsAuv2Config::default()).map_err(internal)
}

/// The REMUS 100 parameters (the core's defaults) as a plain dict.
#[pyfunction]
fn default_vehicle_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    pythonize::pythonize(py, &VehicleConfig::default()).map_err(internal)
}

/// A vehicle run's record limits named as the vehicle functions' settings (`record_every`,
/// `max_record_bytes`): the run is the one stepper's, its settings the caller's.
fn vehicle_error(e: Error) -> Error {
    match e {
        Error::TooLarge { samples, bytes, limit, .. } => {
            Error::TooLarge { samples, bytes, limit, names: RecordFields::VEHICLE }
        }
        Error::OutOfMemory { bytes, .. } => Error::OutOfMemory { bytes, names: RecordFields::VEHICLE },
        e => e,
    }
}

/// The trajectory of a vehicle run, or an internal error (the runs always record).
fn trajectory(out: &mut RunOutput) -> PyResult<Trajectory> {
    out.trajectory.take().ok_or_else(|| internal("the vehicle run recorded nothing"))
}

/// A run's states and plant inputs: `t` (S,), `x` (N, S), `u` (M, S), `steps`.
fn run_series<'py>(py: Python<'py>, out: &mut RunOutput) -> PyResult<(Bound<'py, PyDict>, Trajectory, usize)> {
    let mut tr = trajectory(out)?;
    let d = PyDict::new(py);
    let s = tr.len();
    let (n, m) = (tr.n, tr.m);
    d.set_item("t", std::mem::take(&mut tr.t).into_pyarray(py))?;
    d.set_item("x", Array2::from_shape_vec((n, s), std::mem::take(&mut tr.x)).map_err(internal)?.into_pyarray(py))?;
    d.set_item(
        "u",
        Array2::from_shape_vec((m, s), std::mem::take(&mut tr.inputs)).map_err(internal)?.into_pyarray(py),
    )?;
    d.set_item("steps", out.steps)?;
    Ok((d, tr, s))
}

fn run_dict<'py>(py: Python<'py>, mut out: RunOutput) -> PyResult<Bound<'py, PyDict>> {
    let (d, _, _) = run_series(py, &mut out)?;
    d.set_item("switches", std::mem::take(&mut out.switches).into_pyarray(py))?;
    Ok(d)
}

/// An open-loop (or zigzag) run of the one stepper, checked as a vehicle run first.
fn vehicle_run(cfg: &SystemConfig, ctx: &RunContext<'_>) -> frsmc_core::Result<RunOutput> {
    check_run_length(cfg.solver.t_final, cfg.solver.dt, "dt", cfg.solver.dt)?;
    simulate_system(cfg, ctx).map_err(vehicle_error)
}

/// One vehicle run of the one stepper (a `SystemConfig` of zero channels and command
/// profiles, or the zigzag channel), the GIL released: ``t`` (S,), ``x`` (N, S), ``u`` (M, S),
/// ``steps``, ``switches`` (the zigzag's rudder switch times). Ctrl-C stops the run and
/// raises `KeyboardInterrupt`.
#[pyfunction]
fn run_vehicle<'py>(py: Python<'py>, config: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let cfg: SystemConfig = from_py(config, "")?;
    let out = interrupt::run_polling(py, |ctx| vehicle_run(&cfg, ctx))?.map_err(|e| core_error(py, &e))?;
    run_dict(py, out)
}

/// Many vehicle runs in parallel; one result dict or exception instance each.
#[pyfunction]
#[pyo3(signature = (configs, workers=None))]
fn run_vehicle_batch<'py>(
    py: Python<'py>,
    configs: &Bound<'py, PyList>,
    workers: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let workers = workers_arg(workers)?;
    let mut cfgs: Vec<SystemConfig> = Vec::with_capacity(configs.len());
    for (i, c) in configs.iter().enumerate() {
        cfgs.push(from_py(&c, &format!("configs[{i}]"))?);
    }
    let results = interrupt::run_watched(py, |ctx| run_each(&cfgs, workers, ctx, vehicle_run))?
        .map_err(|e| core_error(py, &e))?;
    let out = PyList::empty(py);
    for r in results {
        match r {
            Ok(o) => out.append(run_dict(py, o)?)?,
            Err(e) => out.append(core_error(py, &e).value(py))?,
        }
    }
    Ok(out)
}

/// The baseline autopilot's published gains as a plain dict ``{"depth": {...}, "heading": {...}}``.
#[pyfunction]
fn default_baseline_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    pythonize::pythonize(py, &BaselineConfig::default()).map_err(internal)
}

/// Validates baseline gains; the `ConfigError` names `depth.<gain>` or `heading.<gain>`.
#[pyfunction]
fn check_baseline_config(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<()> {
    let cfg: BaselineConfig = from_py(config, "autopilot")?;
    cfg.validate().map_err(|e| core_error(py, &e))
}

/// One flight of the baseline autopilot's channels through the one stepper (a `SystemConfig`
/// of `baseline_heading` and `baseline_depth` channels, the propeller on a profile, RK4 or
/// the reference stepping), the GIL released: ``t`` (S,), ``x`` (N, S), ``u`` (M, S),
/// ``signals`` (5, S) named ``signal_names`` (z_d, theta_d, psi_d, r_d, sigma_psi),
/// ``steps``, ``dt``, ``metrics`` (``{channel: {metric: value}}``, the channels named
/// ``heading`` and ``depth``).
#[pyfunction]
fn fly_baseline<'py>(py: Python<'py>, config: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let cfg: SystemConfig = from_py(config, "")?;
    let kinds: Vec<Option<&BaselineLaw>> = cfg
        .channels
        .iter()
        .map(|c| match c {
            SystemChannel::Baseline(b) => Some(&b.law),
            _ => None,
        })
        .collect();
    let sample_time = cfg.channels.iter().find_map(|c| match c {
        SystemChannel::Baseline(b) => Some(b.sample_time),
        _ => None,
    });
    let run = |ctx: &RunContext<'_>| -> frsmc_core::Result<RunOutput> {
        check_run_length(cfg.solver.t_final, sample_time.unwrap_or(cfg.solver.dt), "sample_time", cfg.solver.dt)?;
        simulate_system(&cfg, ctx).map_err(vehicle_error)
    };
    let mut out = interrupt::run_polling(py, run)?.map_err(|e| core_error(py, &e))?;
    let (d, tr, s) = run_series(py, &mut out)?;
    // The autopilot's signals in BASELINE_SIGNALS order, from its channels' own signals
    // (heading: psi_d, r_d; depth: z_d, theta_d) and the heading channel's sigma.
    let mut signals = vec![0.0; BASELINE_SIGNALS.len() * s];
    let metrics = PyDict::new(py);
    for (j, kind) in kinds.iter().enumerate() {
        let row = |r: usize| &tr.law_signals[(2 * j + r) * s..(2 * j + r + 1) * s];
        let (name, rows) = match kind {
            Some(BaselineLaw::Depth(_)) => ("depth", [0, 1]),
            Some(BaselineLaw::Heading(_)) => ("heading", [2, 3]),
            None => continue,
        };
        for (r, dst) in rows.iter().enumerate() {
            signals[dst * s..(dst + 1) * s].copy_from_slice(row(r));
        }
        if name == "heading" {
            signals[4 * s..5 * s].copy_from_slice(&tr.sigma[j * s..(j + 1) * s]);
        }
        let m = &out.channel_metrics[j];
        let md = PyDict::new(py);
        for (k, v) in [
            ("settling_time", m.settling_time),
            ("overshoot", m.overshoot),
            ("iae", m.iae),
            ("max_abs_fin", m.max_abs_fin),
            ("fin_total_variation", m.fin_total_variation),
            ("saturation_time", m.saturation_time),
            ("final_value", m.final_value),
        ] {
            md.set_item(k, v)?;
        }
        metrics.set_item(name, md)?;
    }
    let k = BASELINE_SIGNALS.len();
    d.set_item("signals", Array2::from_shape_vec((k, s), signals).map_err(internal)?.into_pyarray(py))?;
    d.set_item("signal_names", BASELINE_SIGNALS.to_vec())?;
    d.set_item("dt", cfg.solver.dt)?;
    d.set_item("metrics", metrics)?;
    Ok(d)
}

/// What generic Python code may know of a vehicle (from the core's [`Vehicle`] trait): names,
/// the states and commands by role, what a trim solves for.
fn layout<'py, V: Vehicle<N, M>, const N: usize, const M: usize>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("state_names", V::STATE_NAMES.to_vec())?;
    d.set_item("command_names", V::COMMAND_NAMES.to_vec())?;
    d.set_item("actuators", (0..M).filter_map(V::actuator_of).collect::<Vec<_>>())?;
    d.set_item("trim_free", V::TRIM_FREE.to_vec())?;
    let r = V::ROLES;
    let roles = PyDict::new(py);
    for (name, i) in [
        ("depth", r.depth),
        ("pitch", r.pitch),
        ("heading", r.heading),
        ("surge", r.surge),
        ("heave", r.heave),
        ("pitch_rate", r.pitch_rate),
        ("yaw_rate", r.yaw_rate),
    ] {
        roles.set_item(name, i)?;
    }
    d.set_item("state_roles", roles)?;
    let commands = PyDict::new(py);
    for (name, i) in [("rudder", r.rudder), ("stern_plane", r.stern_plane), ("propeller", r.propeller)] {
        commands.set_item(name, i)?;
    }
    d.set_item("command_roles", commands)?;
    Ok(d)
}

/// Adds the vehicle functions and class to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyVehicle>()?;
    m.add_class::<PyNpsAuv2>()?;
    m.add_function(wrap_pyfunction!(default_nps_auv2_config, m)?)?;
    m.add("NPS_AUV2_STATE_NAMES", nps_auv2::STATE_NAMES.to_vec())?;
    let layouts = PyDict::new(m.py());
    layouts.set_item(<Remus100 as Vehicle<STATES, COMMANDS>>::NAME, layout::<Remus100, STATES, COMMANDS>(m.py())?)?;
    layouts.set_item(
        <NpsAuv2 as Vehicle<{ nps_auv2::STATES }, { nps_auv2::COMMANDS }>>::NAME,
        layout::<NpsAuv2, { nps_auv2::STATES }, { nps_auv2::COMMANDS }>(m.py())?,
    )?;
    m.add("VEHICLE_LAYOUTS", layouts)?;
    m.add("NPS_AUV2_COMMAND_NAMES", nps_auv2::COMMAND_NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(default_vehicle_config, m)?)?;
    m.add_function(wrap_pyfunction!(run_vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(run_vehicle_batch, m)?)?;
    m.add_function(wrap_pyfunction!(default_baseline_config, m)?)?;
    m.add_function(wrap_pyfunction!(fly_baseline, m)?)?;
    m.add_function(wrap_pyfunction!(check_baseline_config, m)?)?;
    m.add("VEHICLE_STATE_NAMES", STATE_NAMES.to_vec())?;
    m.add("VEHICLE_COMMAND_NAMES", COMMAND_NAMES.to_vec())?;
    Ok(())
}
