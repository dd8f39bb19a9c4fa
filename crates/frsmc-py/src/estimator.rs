//! The core's estimators as functions (`kalman_filter`, `complementary_filter`,
//! `check_observability`): the design functions call them to design and check a filter, and
//! the tests compare them with independent computations (python-control, SciPy, NumPy).

use frsmc_core::estimator::{
    check_detectable, Complementary, DisturbanceModel, EstimatorStage, Kalman, KalmanGain, Measurement,
};
use frsmc_core::EstimatorConfig;
use nalgebra::{SMatrix, SVector};
use numpy::ndarray::{Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{config_error, core_error};

/// The largest block the functions accept (the vehicles' blocks have 3 states).
const MAX_BLOCK: usize = 6;

/// Dispatches `$body` on the block's order `$n` (a const generic).
macro_rules! by_order {
    ($py:expr, $value:expr, $n:ident => $body:expr) => {
        by_order!(@arms $py, $value, $n => $body; 1 2 3 4 5 6)
    };
    (@arms $py:expr, $value:expr, $n:ident => $body:expr; $($lit:literal)*) => {
        match $value {
            $($lit => {
                const $n: usize = $lit;
                $body
            })*
            n => Err(config_error(
                $py,
                &format!("a: expected an n x n block with 1 <= n <= {MAX_BLOCK}, got {n} rows"),
                "a",
            )),
        }
    };
}

fn matrix<const N: usize>(py: Python<'_>, name: &str, m: &[Vec<f64>]) -> PyResult<SMatrix<f64, N, N>> {
    if m.len() != N || m.iter().any(|r| r.len() != N) {
        return Err(config_error(py, &format!("{name}: expected {N} x {N} (the block's order)"), name));
    }
    Ok(SMatrix::from_fn(|i, j| m[i][j]))
}

fn vector<const N: usize>(py: Python<'_>, name: &str, v: &[f64]) -> PyResult<SVector<f64, N>> {
    if v.len() != N {
        return Err(config_error(py, &format!("{name}: expected length {N}, got {}", v.len()), name));
    }
    Ok(SVector::from_fn(|i, _| v[i]))
}

fn measurements<const N: usize>(
    py: Python<'_>,
    rows: &[Vec<f64>],
    variances: &[f64],
    periods: &[f64],
) -> PyResult<Vec<Measurement<N>>> {
    if variances.len() != rows.len() || periods.len() != rows.len() {
        return Err(config_error(py, "variances, periods: expected one per row of c", "variances"));
    }
    rows.iter()
        .zip(variances.iter().zip(periods))
        .enumerate()
        .map(|(i, (c, (var, period)))| {
            Ok(Measurement { c: vector::<N>(py, &format!("c[{i}]"), c)?, var: *var, period: *period })
        })
        .collect()
}

/// A record of measurements: `y[k][i]` at sample `k`, used when `arrived[k][i]`.
struct Record {
    u: Vec<f64>,
    y: Vec<Vec<f64>>,
    arrived: Vec<Vec<bool>>,
}

impl Record {
    fn check(&self, py: Python<'_>, m: usize) -> PyResult<()> {
        let k = self.u.len();
        if self.y.len() != k || self.arrived.len() != k {
            return Err(config_error(py, "y, arrived: expected one row per sample of u", "y"));
        }
        if self.y.iter().any(|r| r.len() != m) || self.arrived.iter().any(|r| r.len() != m) {
            return Err(config_error(py, "y, arrived: expected one column per measurement", "y"));
        }
        Ok(())
    }
}

/// The filter's design: the block discretised at `sample_time` (``phi``, ``gamma``, the
/// process noise ``q_d``), the a-priori covariance ``p`` at the pattern's first sample (the
/// steady one, or ``initial_covariance``), the steady gains ``gains[phase, i, :]`` (NaN where
/// measurement ``i`` does not arrive at that phase; all NaN when time-varying) and
/// ``due[phase, i]``. With ``u``, ``y`` and ``arrived`` (a record of ``K`` samples), also
/// ``x_hat`` (K, n): the estimate after each sample's updates, before its prediction. With
/// ``disturbance=(g, c_d, noise)`` (a disturbance state, ``x' = A x + b u + g d``, ``y_i = c_i
/// x + c_d[i] d``, ``d`` a random walk of density ``noise``), every output is the augmented
/// block's (order n + 1, ``d`` last).
#[pyfunction]
#[pyo3(signature = (a, b, process_noise, c, variances, periods, sample_time, *, time_varying=false,
                    initial_covariance=None, x0=None, u=None, y=None, arrived=None, disturbance=None,
                    field="estimator"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn kalman_filter<'py>(
    py: Python<'py>,
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    process_noise: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    variances: Vec<f64>,
    periods: Vec<f64>,
    sample_time: f64,
    time_varying: bool,
    initial_covariance: Option<Vec<Vec<f64>>>,
    x0: Option<Vec<f64>>,
    u: Option<Vec<f64>>,
    y: Option<Vec<Vec<f64>>>,
    arrived: Option<Vec<Vec<bool>>>,
    disturbance: Option<(Vec<f64>, Vec<f64>, f64)>,
    field: &str,
) -> PyResult<Bound<'py, PyDict>> {
    if disturbance.is_some() && initial_covariance.is_some() {
        return Err(config_error(
            py,
            "initial_covariance: not with a disturbance state (its filter starts from the steady covariance)",
            "initial_covariance",
        ));
    }
    let record = match (u, y, arrived) {
        (Some(u), Some(y), Some(arrived)) => Some(Record { u, y, arrived }),
        (None, None, None) => None,
        _ => return Err(config_error(py, "u, y, arrived: give all three or none", "u")),
    };
    let out = PyDict::new(py);
    by_order!(py, a.len(), N => {
        let a = matrix::<N>(py, "a", &a)?;
        let b = vector::<N>(py, "b", &b)?;
        let q = matrix::<N>(py, &format!("{field}.process_noise"), &process_noise)?;
        let meas = measurements::<N>(py, &c, &variances, &periods)?;
        let p0 = initial_covariance.map(|p| matrix::<N>(py, "initial_covariance", &p)).transpose()?;
        let gain = if time_varying { KalmanGain::TimeVarying } else { KalmanGain::Steady };
        if let Some((g, c_d, noise)) = disturbance {
            let dist = DisturbanceModel { g: vector::<N>(py, "disturbance[0]", &g)?, c: c_d, noise };
            let f = Kalman::try_new_with_disturbance(&a, &b, &q, &meas, sample_time, gain, &dist, None, field)
                .map_err(|e| core_error(py, &e))?;
            return augmented_outputs::<N>(py, &out, f, meas.len(), record, x0).map(|()| out);
        }
        let mut f = Kalman::try_new(&a, &b, &q, &meas, sample_time, gain, p0, field).map_err(|e| core_error(py, &e))?;
        let (phi, gamma, qd) = f.discrete();
        let to2 = |m: &SMatrix<f64, N, N>| Array2::from_shape_fn((N, N), |(i, j)| m[(i, j)]);
        out.set_item("phi", to2(phi).into_pyarray(py))?;
        out.set_item("gamma", gamma.iter().copied().collect::<Vec<_>>().into_pyarray(py))?;
        out.set_item("q_d", to2(qd).into_pyarray(py))?;
        out.set_item("p", to2(f.prior_covariance()).into_pyarray(py))?;
        let h = f.schedule().len();
        let m = meas.len();
        let gains = Array3::from_shape_fn((h, m, N), |(p, i, j)| f.steady_gain(p, i).map_or(f64::NAN, |k| k[j]));
        out.set_item("gains", gains.into_pyarray(py))?;
        out.set_item("due", Array2::from_shape_fn((h, m), |(p, i)| f.schedule().arrives(p, i)).into_pyarray(py))?;
        if let Some(r) = record {
            r.check(py, m)?;
            let x0 = x0.map(|x| vector::<N>(py, "x0", &x)).transpose()?.unwrap_or_default();
            let x_hat = py.detach(|| {
                f.reset(&x0);
                let mut x_hat = Array2::<f64>::zeros((r.u.len(), N));
                for (k, u) in r.u.iter().enumerate() {
                    for i in 0..m {
                        if r.arrived[k][i] {
                            f.update(i, r.y[k][i]);
                        }
                    }
                    for j in 0..N {
                        x_hat[(k, j)] = f.estimate()[j];
                    }
                    f.predict(*u);
                }
                x_hat
            });
            out.set_item("x_hat", x_hat.into_pyarray(py))?;
        }
        Ok(())
    })?;
    Ok(out)
}

/// [`kalman_filter`]'s outputs for a filter with a disturbance state: the augmented block's.
fn augmented_outputs<const N: usize>(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    mut f: Kalman<N>,
    m: usize,
    record: Option<Record>,
    x0: Option<Vec<f64>>,
) -> PyResult<()> {
    let Some(d) = f.disturbance().cloned() else { return Ok(()) };
    let (phi, gamma, qd) = f.discrete();
    let aug = |top: &SMatrix<f64, N, N>, col: &SVector<f64, N>, corner: f64| {
        Array2::from_shape_fn((N + 1, N + 1), |(i, j)| match (i < N, j < N) {
            (true, true) => top[(i, j)],
            (true, false) => col[i],
            (false, true) => col[j],
            (false, false) => corner,
        })
    };
    let mut phi_a = aug(phi, &d.g_d, 1.0);
    for j in 0..N {
        phi_a[(N, j)] = 0.0;
    }
    out.set_item("phi", phi_a.into_pyarray(py))?;
    out.set_item("gamma", gamma.iter().copied().chain([0.0]).collect::<Vec<_>>().into_pyarray(py))?;
    out.set_item("q_d", aug(qd, &d.q_xd, d.q_dd).into_pyarray(py))?;
    out.set_item("p", aug(f.prior_covariance(), &d.p0_xd, d.p0_dd).into_pyarray(py))?;
    let h = f.schedule().len();
    let gains = Array3::from_shape_fn((h, m, N + 1), |(p, i, j)| match f.steady_gain(p, i) {
        Some(k) if j < N => k[j],
        Some(_) => d.gains[p * m + i],
        None => f64::NAN,
    });
    out.set_item("gains", gains.into_pyarray(py))?;
    out.set_item("due", Array2::from_shape_fn((h, m), |(p, i)| f.schedule().arrives(p, i)).into_pyarray(py))?;
    if let Some(r) = record {
        r.check(py, m)?;
        let x0 = x0.map(|x| vector::<N>(py, "x0", &x)).transpose()?.unwrap_or_else(SVector::zeros);
        let x_hat = py.detach(|| {
            f.reset(&x0);
            let mut x_hat = Array2::<f64>::zeros((r.u.len(), N + 1));
            for (k, u) in r.u.iter().enumerate() {
                for i in 0..m {
                    if r.arrived[k][i] {
                        f.update(i, r.y[k][i]);
                    }
                }
                for j in 0..N {
                    x_hat[(k, j)] = f.estimate()[j];
                }
                x_hat[(k, N)] = f.disturbance_estimate().unwrap_or(f64::NAN);
                f.predict(*u);
            }
            x_hat
        });
        out.set_item("x_hat", x_hat.into_pyarray(py))?;
    }
    Ok(())
}

/// The complementary filter run on a record: ``x_hat`` (K, n) as in :func:`kalman_filter`,
/// each row of ``c`` a unit vector and ``crossover[i]`` its frequency (rad/s; ``inf``: the
/// reading taken as the state).
#[pyfunction]
#[pyo3(signature = (a, b, c, periods, crossover, sample_time, u, y, arrived, *, x0=None, field="estimator"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn complementary_filter<'py>(
    py: Python<'py>,
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<Vec<f64>>,
    periods: Vec<f64>,
    crossover: Vec<f64>,
    sample_time: f64,
    u: Vec<f64>,
    y: Vec<Vec<f64>>,
    arrived: Vec<Vec<bool>>,
    x0: Option<Vec<f64>>,
    field: &str,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let r = Record { u, y, arrived };
    let variances = vec![1.0; c.len()];
    by_order!(py, a.len(), N => {
        let a = matrix::<N>(py, "a", &a)?;
        let b = vector::<N>(py, "b", &b)?;
        let meas = measurements::<N>(py, &c, &variances, &periods)?;
        let mut f =
            Complementary::try_new(&a, &b, &meas, &crossover, sample_time, field).map_err(|e| core_error(py, &e))?;
        r.check(py, meas.len())?;
        let x0 = x0.map(|x| vector::<N>(py, "x0", &x)).transpose()?.unwrap_or_default();
        f.reset(&x0);
        let mut x_hat = Array2::<f64>::zeros((r.u.len(), N));
        for (k, u) in r.u.iter().enumerate() {
            for i in 0..meas.len() {
                if r.arrived[k][i] {
                    f.update(i, r.y[k][i]);
                }
            }
            for j in 0..N {
                x_hat[(k, j)] = f.estimate()[j];
            }
            f.predict(*u);
        }
        Ok(x_hat.into_pyarray(py))
    })
}

/// Refuses a block whose measurements (rows of ``c``) cannot estimate it: a mode they do not
/// observe that does not decay faster than ``min_decay`` (1/s). ``ConfigError`` naming
/// ``field``, the state (``names``) and what would measure it (``hints``).
#[pyfunction]
#[pyo3(signature = (a, c, names, measured, hints, min_decay, field="estimator"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_observability(
    py: Python<'_>,
    a: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    names: Vec<String>,
    measured: Vec<String>,
    hints: Vec<String>,
    min_decay: f64,
    field: &str,
) -> PyResult<()> {
    by_order!(py, a.len(), N => {
        let a = matrix::<N>(py, "a", &a)?;
        let rows = c.iter().enumerate().map(|(i, r)| vector::<N>(py, &format!("c[{i}]"), r)).collect::<PyResult<Vec<_>>>()?;
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let measured: Vec<&str> = measured.iter().map(String::as_str).collect();
        let hints: Vec<&str> = hints.iter().map(String::as_str).collect();
        check_detectable(&a, &rows, &names, &measured, &hints, min_decay, field).map_err(|e| core_error(py, &e))
    })
}

/// Builds a channel's estimator stage from its configuration (the schema's
/// ``EstimatorConfig``) on the block ``(a, b)`` at the law's ``sample_time``, as a run would:
/// ``ConfigError`` naming the field. Returns ``None`` without instruments, else a dict with
/// ``kind`` and, for the Kalman filter, its steady a-priori covariance ``p`` at the pattern's
/// first sample, its discretisation ``phi``, ``gamma``, ``q_d``, and the steady error
/// statistics: the mean a-posteriori covariance ``p_post`` and the mean covariance ``d`` of
/// the error's increment from one sample to the next.
#[pyfunction]
#[pyo3(signature = (config, a, b, sample_time, field="estimator"))]
pub(crate) fn estimator_design<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    sample_time: f64,
    field: &str,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let cfg: EstimatorConfig = crate::from_py(config, field)?;
    by_order!(py, a.len(), N => {
        let a = matrix::<N>(py, "a", &a)?;
        let b = vector::<N>(py, "b", &b)?;
        let Some(stage) = EstimatorStage::try_new(&cfg, &a, &b, sample_time, field).map_err(|e| core_error(py, &e))?
        else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        out.set_item("kind", format!("{:?}", cfg.kind).to_lowercase())?;
        if let Some(f) = stage.kalman() {
            let to2 = |m: &SMatrix<f64, N, N>| Array2::from_shape_fn((N, N), |(i, j)| m[(i, j)]);
            let (phi, gamma, qd) = f.discrete();
            out.set_item("p", to2(f.prior_covariance()).into_pyarray(py))?;
            out.set_item("phi", to2(phi).into_pyarray(py))?;
            out.set_item("gamma", gamma.iter().copied().collect::<Vec<_>>().into_pyarray(py))?;
            out.set_item("q_d", to2(qd).into_pyarray(py))?;
            let (p_post, d) = f.error_statistics();
            out.set_item("p_post", to2(&p_post).into_pyarray(py))?;
            out.set_item("d", to2(&d).into_pyarray(py))?;
        }
        Ok(Some(out))
    })
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(kalman_filter, m)?)?;
    m.add_function(wrap_pyfunction!(complementary_filter, m)?)?;
    m.add_function(wrap_pyfunction!(check_observability, m)?)?;
    m.add_function(wrap_pyfunction!(estimator_design, m)?)?;
    Ok(())
}
